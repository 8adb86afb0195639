//! `pislerp sweep GRID.toml [--out DIR] [--max-runs N] [--broad DIR]`: every parameter set of a
//! grid ([`grid`]) scored on every trial and flight of its data set, and the best
//! common parameter set.
//!
//! Scores, deg: a BROAD trial's is BROAD's total RMSE over movement samples, exactly as
//! `pislerp broad` computes it (each estimator started from the first accelerometer and
//! magnetometer sample, no reference field); a flight's is the total RMSE over the whole run as
//! `pislerp run` reports it (start and reference field as the run config says). The mean is over
//! all trials and flights, unweighted. The best common parameter set is the one with the lowest
//! mean (BROAD's TAGP: one parameter set for all trials); a set whose mean is not finite (a
//! trial with no scored sample, an estimator that broke) is never the best; ties go to the first
//! set in grid order.
//!
//! Work: trials and flights are loaded one at a time (so memory is one trial's), and all
//! parameter sets run on it in parallel (rayon, all cores) with a progress bar (hidden off a
//! terminal). Outputs, each written atomically into DIR: `summary.json` (the grid, the data, the
//! best set with its per-trial and per-group scores, and `files`: the other two with their sizes;
//! written last), `grid.csv` (one row per parameter set) and
//! `heatmap.png` ([`plot`]).
//!
//! Parts: [`grid`] (the grid file: axes, Cartesian product, checks), [`result`] (scores and the
//! best set), [`plot`] (the heat map).

pub mod grid;
pub(crate) mod plot;
pub(crate) mod result;

use std::collections::BTreeMap;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::Instant;

use glam::DQuat;
use pislerp_estimator::Initialisation;
use rayon::prelude::*;
use serde_json::{Value, json};

use crate::broad_data::reader::read_trial;
use crate::broad_data::score::score;
use crate::broad_data::trials::{Groups, read_groups, trial_files};
use crate::cli::SweepArgs;
use crate::error::CliError;
use crate::estimation::drive::run_estimator;
use crate::estimation::estimators::EstimatorSpec;
use crate::io::limits::MAX_SWEEP_RUNS;
use crate::io::progress::Progress;
use crate::io::table::{Align, Table};
use crate::io::{
    OutputFile, check_distinct, clean_leftover_temps, create_output_dir, replace_atomically, write_atomically,
};
use crate::scenario::{LoadedConfig, load_config};
use crate::sweep::grid::{Grid, value_text};
use crate::sweep::result::SweepResult;

/// Most estimator runs (parameter sets x trials and flights) without an explicit `--max-runs`.
pub const DEFAULT_MAX_RUNS: u64 = 1000;

/// Where the items of the data set come from, before they are loaded.
enum Source {
    /// A BROAD trial file.
    Trial(PathBuf),
    /// Monte Carlo run `index` of a run config; `name` names it in outputs.
    Flight { config: usize, index: u32, name: String },
}

/// The command.
pub fn run(args: &SweepArgs) -> Result<(), CliError> {
    let started = Instant::now();
    let mut grid = Grid::load(&args.grid)?;
    if let Some(dir) = &args.broad {
        grid.data.broad = Some(dir.clone());
    }
    let configs: Vec<LoadedConfig> =
        grid.data.run_configs.iter().map(|p| load_config(Some(p))).collect::<Result<_, _>>()?;
    let sources = sources(&grid, &configs)?;
    let sets = grid.len();
    let limit = args.max_runs.unwrap_or(DEFAULT_MAX_RUNS);
    if limit > MAX_SWEEP_RUNS {
        return Err(CliError::new(format!(
            "--max-runs {limit}: at most {MAX_SWEEP_RUNS} (the results of every run are held in memory)"
        )));
    }
    let runs = match grid.checked_len().and_then(|n| (n as u64).checked_mul(sources.len() as u64)) {
        Some(runs) => runs,
        None => {
            return Err(CliError::new(format!(
                "{}: the grid is {} parameter sets ({}) x {} trials/flights, more than 2^64 runs; the limit is {limit}",
                grid.origin,
                grid.approximate_len(),
                grid.shape(),
                sources.len()
            )));
        }
    };
    if runs > limit {
        return Err(CliError::new(format!(
            "{}: the grid is {} = {} parameter sets x {} trials/flights = {runs} runs, more than {} {limit}; pass --max-runs {runs} (or more) to run it",
            grid.origin,
            grid.shape(),
            sets,
            sources.len(),
            if args.max_runs.is_some() { "--max-runs" } else { "the default limit" },
        )));
    }
    let specs = grid.specs()?;
    let out = args.out.clone().unwrap_or_else(|| default_out(&args.grid));
    let outputs = ["summary.json", "grid.csv", "heatmap.png"].map(|n| out.join(n));
    let mut inputs: Vec<(&str, &Path)> = vec![("GRID", args.grid.as_path())];
    inputs.extend(grid.data.run_configs.iter().map(|p| ("a [data] run config", p.as_path())));
    let plans: Vec<PathBuf> = configs.iter().filter_map(LoadedConfig::plan_path).collect();
    inputs.extend(plans.iter().map(|p| ("a [flight] plan", p.as_path())));
    let trials: Vec<PathBuf> = sources
        .iter()
        .filter_map(|s| match s {
            Source::Trial(f) => Some(f.clone()),
            _ => None,
        })
        .collect();
    inputs.extend(trials.iter().map(|p| ("a BROAD trial", p.as_path())));
    check_distinct(&inputs, &outputs.each_ref().map(|p| ("an output of --out", p.as_path())))?;
    create_output_dir(&out, "--out")?;
    clean_leftover_temps(&out);
    let groups = match &grid.data.broad {
        Some(dir) => read_groups(dir)?,
        None => Vec::new(),
    };
    println!(
        "pislerp sweep: {}: `{}` over {}: {} parameter sets ({}), {runs} runs",
        grid.origin,
        grid.label(),
        data_description(&sources),
        specs.len(),
        grid.axes.iter().map(|a| format!("{} {}", a.name, a.values.len())).collect::<Vec<_>>().join(" x "),
    );
    let progress = Progress::new(runs, "sweep");
    let result = score_all(&specs, &sources, &configs, &progress, groups);
    progress.finish();
    let result = result?;
    let best = result.best();
    write_atomically(&out.join("grid.csv"), |w| write_csv(w, &grid, &result))?;
    replace_atomically(&out.join("heatmap.png"), |tmp| plot::write_heatmap(tmp, &grid, &result))?;
    let mut summary = summary_json(&grid, &result, best, runs);
    // Written last, listing the files of this sweep (a reader can tell an interrupted one).
    let files = ["grid.csv", "heatmap.png"]
        .map(|n| OutputFile::of(&out, n))
        .into_iter()
        .collect::<Result<Vec<_>, _>>()?;
    summary["files"] = serde_json::to_value(files).unwrap_or_default();
    write_atomically(&out.join("summary.json"), |w| {
        serde_json::to_writer_pretty(&mut *w, &summary).map_err(std::io::Error::other)?;
        w.write_all(b"\n")
    })?;
    print!("{}", report(&grid, &result, best));
    println!(
        "outputs in {}: summary.json, grid.csv, heatmap.png; {:.1} s wall",
        out.display(),
        started.elapsed().as_secs_f64()
    );
    match best {
        Some(_) => Ok(()),
        None => Err(CliError::new(format!(
            "{}: no parameter set has a finite mean score (see {})",
            grid.origin,
            out.join("grid.csv").display()
        ))),
    }
}

/// `out/sweep-<grid file stem>`.
fn default_out(grid: &Path) -> PathBuf {
    let stem = grid.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_else(|| "grid".into());
    PathBuf::from("out").join(format!("sweep-{stem}"))
}

/// The data set's items: BROAD trials (sorted, or the chosen ones in the order given), then every
/// Monte Carlo run of every run config.
fn sources(grid: &Grid, configs: &[LoadedConfig]) -> Result<Vec<Source>, CliError> {
    let mut out = Vec::new();
    if let Some(dir) = &grid.data.broad {
        let files = trial_files(dir)?;
        match &grid.data.trials {
            None => out.extend(files.into_iter().map(Source::Trial)),
            Some(names) => {
                for n in names {
                    let f = files.iter().find(|f| f.file_stem().is_some_and(|s| s.to_string_lossy() == *n));
                    let f = f.ok_or_else(|| {
                        CliError::new(format!(
                            "{}: [data] trials: no trial `{n}` ({n}.mat) in {}",
                            grid.origin,
                            dir.display()
                        ))
                    })?;
                    out.push(Source::Trial(f.clone()));
                }
            }
        }
    }
    let mut names: Vec<String> = Vec::new();
    for (c, cfg) in configs.iter().enumerate() {
        let stem =
            Path::new(&cfg.origin).file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
        let stem = if names.contains(&stem) { format!("{stem}-{c}") } else { stem };
        names.push(stem.clone());
        let n = cfg.config.run.runs;
        for index in 0..n {
            let name = if n > 1 { format!("{stem}-run{index}") } else { stem.clone() };
            out.push(Source::Flight { config: c, index, name });
        }
    }
    if out.is_empty() {
        return Err(CliError::new(format!(
            "{}: [data]: nothing to score on: give `broad` (a BROAD directory) and/or `run_configs` (run configs), or --broad DIR",
            grid.origin
        )));
    }
    Ok(out)
}

fn data_description(sources: &[Source]) -> String {
    let trials = sources.iter().filter(|s| matches!(s, Source::Trial(_))).count();
    let flights = sources.len() - trials;
    match (trials, flights) {
        (t, 0) => format!("{t} BROAD trial(s)"),
        (0, f) => format!("{f} flight(s)"),
        (t, f) => format!("{t} BROAD trial(s) and {f} flight(s)"),
    }
}

/// Loads each item in turn and runs every spec on it in parallel.
fn score_all(
    specs: &[EstimatorSpec],
    sources: &[Source],
    configs: &[LoadedConfig],
    progress: &Progress,
    groups: Groups,
) -> Result<SweepResult, CliError> {
    let mut items = Vec::with_capacity(sources.len());
    let mut columns: Vec<Vec<f64>> = Vec::with_capacity(sources.len());
    for source in sources {
        let (name, column) = match source {
            Source::Trial(path) => {
                let trial = read_trial(path)?;
                let truth: Vec<Option<DQuat>> = trial.rows.iter().map(|r| r.truth).collect();
                let column = specs
                    .par_iter()
                    .map(|spec| {
                        let run = run_estimator(spec, &trial.rows, &[], Initialisation::FirstSample)
                            .map_err(|e| CliError::new(format!("{}: {}", trial.name, e.message)));
                        progress.inc();
                        Ok(score(&run?.estimates, &truth, &trial.movement).total_rmse_deg)
                    })
                    .collect::<Result<Vec<f64>, CliError>>()?;
                (trial.name, column)
            }
            Source::Flight { config, index, name } => {
                let cfg = &configs[*config];
                let scenario = cfg.scenario(*index)?;
                let init = match cfg.config.run.init.as_str() {
                    "truth" => Initialisation::Given(scenario.truth[0].q_body_to_ned),
                    _ => Initialisation::FirstSample,
                };
                let column = specs
                    .par_iter()
                    .map(|spec| {
                        let run = run_estimator(spec, &scenario.rows, &scenario.mag_ref_ned_nt, init)
                            .map_err(|e| CliError::new(format!("{}: {}", cfg.origin, e.message)));
                        progress.inc();
                        Ok(run?.stats.map_or(f64::NAN, |s| s.rmse().total))
                    })
                    .collect::<Result<Vec<f64>, CliError>>()?;
                (name.clone(), column)
            }
        };
        items.push(name);
        columns.push(column);
    }
    let scores = (0..specs.len()).map(|k| columns.iter().map(|c| c[k]).collect()).collect();
    let groups = groups
        .into_iter()
        .map(|(g, m)| (g, m.into_iter().filter(|t| items.contains(t)).collect::<Vec<_>>()))
        .filter(|(_, m)| !m.is_empty())
        .collect();
    Ok(SweepResult { items, scores, groups })
}

/// Header of `grid.csv`: the varied parameters, `mean_total_rmse_deg`, one
/// `group_<g>_total_rmse_deg` per BROAD group, one `<item>_total_rmse_deg` per trial or flight.
pub fn csv_header(grid: &Grid, result: &SweepResult) -> Vec<String> {
    grid.axes
        .iter()
        .map(|a| a.name.clone())
        .chain(["mean_total_rmse_deg".to_string()])
        .chain(result.groups.iter().map(|(g, _)| format!("group_{g}_total_rmse_deg")))
        .chain(result.items.iter().map(|i| format!("{i}_total_rmse_deg")))
        .collect()
}

/// `grid.csv`: one row per parameter set, in grid order.
pub fn write_csv(w: &mut dyn Write, grid: &Grid, result: &SweepResult) -> std::io::Result<()> {
    let mut csv = csv::Writer::from_writer(w);
    csv.write_record(csv_header(grid, result))?;
    let mut b = ryu::Buffer::new();
    let mut num = |x: f64| if x.is_finite() { b.format(x).to_string() } else { "NaN".to_string() };
    for k in 0..result.scores.len() {
        let mut row: Vec<String> = grid.values(k).into_iter().map(value_text).collect();
        row.push(num(result.mean(k)));
        row.extend(result.group_means(k).into_iter().map(|(_, m)| num(m)));
        row.extend(result.scores[k].iter().map(|x| num(*x)));
        csv.write_record(row)?;
    }
    csv.flush()
}

fn finite_or_null(x: f64) -> Value {
    if x.is_finite() { json!(x) } else { Value::Null }
}

/// `summary.json`: grid, data and the best common parameter set.
fn summary_json(grid: &Grid, result: &SweepResult, best: Option<usize>, runs: u64) -> Value {
    let to_json = |v: &toml::Value| serde_json::to_value(v).unwrap_or(Value::Null);
    let parameters: serde_json::Map<String, Value> = grid
        .axes
        .iter()
        .map(|a| (a.name.clone(), Value::Array(a.values.iter().map(to_json).collect())))
        .collect();
    let best_json = best.map(|k| {
        let values: serde_json::Map<String, Value> =
            grid.axes.iter().zip(grid.values(k)).map(|(a, v)| (a.name.clone(), to_json(v))).collect();
        let trials: serde_json::Map<String, Value> = result
            .items
            .iter()
            .zip(&result.scores[k])
            .map(|(i, x)| (i.clone(), finite_or_null(*x)))
            .collect();
        let groups: serde_json::Map<String, Value> =
            result.group_means(k).into_iter().map(|(g, m)| (g, finite_or_null(m))).collect();
        json!({
            "parameters": values,
            "mean_total_rmse_deg": finite_or_null(result.mean(k)),
            "trials": trials,
            "groups": groups,
        })
    });
    let groups: BTreeMap<&String, &Vec<String>> = result.groups.iter().map(|(g, m)| (g, m)).collect();
    json!({
        "grid": grid.origin,
        "estimator": serde_json::to_value(&grid.estimator).unwrap_or(Value::Null),
        "parameters": parameters,
        "data": {
            "broad": grid.data.broad.as_ref().map(|p| p.display().to_string()),
            "run_configs": grid.data.run_configs.iter().map(|p| p.display().to_string()).collect::<Vec<_>>(),
            "items": result.items,
            "groups": groups,
        },
        "score": "total RMSE, deg: BROAD's over movement samples for a trial, over the run for a flight; mean over trials and flights",
        "parameter_sets": result.scores.len(),
        "runs": runs,
        "best": best_json.unwrap_or(Value::Null),
    })
}

/// The groups shown in the printed table: BROAD's top-level split (`undisturbed`, `disturbed`)
/// when present, else every group; `grid.csv` and `summary.json` have them all.
fn printed_groups(result: &SweepResult) -> Vec<usize> {
    let top: Vec<usize> = (0..result.groups.len())
        .filter(|g| ["undisturbed", "disturbed"].contains(&result.groups[*g].0.as_str()))
        .collect();
    if top.is_empty() { (0..result.groups.len()).collect() } else { top }
}

/// The printed result: the best set with its group means, and the ten best sets.
fn report(grid: &Grid, result: &SweepResult, best: Option<usize>) -> String {
    let mut out = String::new();
    let shown = printed_groups(result);
    if let Some(k) = best {
        out.push_str(&format!(
            "best common parameter set (lowest mean over {} trials/flights): {}: mean total RMSE {:.3} deg",
            result.items.len(),
            grid.describe(k),
            result.mean(k)
        ));
        let g = result.group_means(k);
        if !shown.is_empty() {
            let parts: Vec<String> = shown.iter().map(|i| format!("{} {:.3}", g[*i].0, g[*i].1)).collect();
            out.push_str(&format!(" (groups: {})", parts.join(", ")));
        }
        out.push('\n');
    }
    let mut order: Vec<usize> = (0..result.scores.len()).collect();
    // Non-finite means last (a NaN's sign is not reliable for total_cmp).
    let key = |k: usize| Some(result.mean(k)).filter(|m| m.is_finite()).unwrap_or(f64::INFINITY);
    order.sort_by(|a, b| key(*a).total_cmp(&key(*b)).then(a.cmp(b)));
    let mut first = vec![("rank", Align::Right)];
    first.extend(grid.axes.iter().map(|a| (a.name.as_str(), Align::Right)));
    let mut t = Table::new().block("", &first).block("", &[("mean total RMSE (deg)", Align::Right)]);
    for i in &shown {
        t = t.block("", &[(result.groups[*i].0.as_str(), Align::Right)]);
    }
    for (rank, k) in order.iter().take(10).enumerate() {
        let mut cells = vec![(rank + 1).to_string()];
        cells.extend(grid.values(*k).into_iter().map(value_text));
        cells.push(format!("{:.3}", result.mean(*k)));
        let g = result.group_means(*k);
        cells.extend(shown.iter().map(|i| format!("{:.3}", g[*i].1)));
        t.row(cells);
    }
    out.push_str(&t.render());
    if order.len() > 10 {
        out.push_str(&format!("(the 10 best of {} parameter sets; every one in grid.csv)\n", order.len()));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sweep::result::best_index;

    fn tiny() -> (Grid, SweepResult) {
        let grid = Grid::parse(
            "[data]\nbroad = \"d\"\n[estimator]\nname = \"madgwick\"\n[grid]\nbeta_rad_s = [0.05, 0.1]\nuse_mag = [true, false]\n",
            "g.toml",
            Path::new(""),
        )
        .unwrap();
        // Sets: (0.05, true), (0.05, false), (0.1, true), (0.1, false).
        let result = SweepResult {
            items: vec!["a".into(), "b".into(), "c".into()],
            scores: vec![
                vec![3.0, 5.0, 4.0],      // 4.0
                vec![1.0, 9.0, 2.0],      // 4.0, best on a alone but not in the mean
                vec![3.5, 3.5, 3.5],      // 3.5: the best common set
                vec![0.5, 0.5, f64::NAN], // NaN: never best
            ],
            groups: vec![("first".into(), vec!["a".into(), "b".into()]), ("rest".into(), vec!["c".into()])],
        };
        (grid, result)
    }

    #[test]
    fn best_is_the_lowest_finite_mean_first_on_ties() {
        let (_, r) = tiny();
        assert_eq!(r.best(), Some(2));
        assert_eq!(best_index(&[2.0, 1.0, 1.0, f64::NAN]), Some(1));
        assert_eq!(best_index(&[f64::NAN, f64::INFINITY]), None);
        assert_eq!(best_index(&[]), None);
        assert_eq!(r.group_means(1), [("first".to_string(), 5.0), ("rest".to_string(), 2.0)]);
    }

    #[test]
    fn csv_has_parameters_mean_groups_and_items() {
        let (g, r) = tiny();
        let mut buf = Vec::new();
        write_csv(&mut buf, &g, &r).unwrap();
        let text = String::from_utf8(buf).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(
            lines[0],
            "beta_rad_s,use_mag,mean_total_rmse_deg,group_first_total_rmse_deg,group_rest_total_rmse_deg,a_total_rmse_deg,b_total_rmse_deg,c_total_rmse_deg"
        );
        assert_eq!(lines.len(), 5);
        assert_eq!(lines[3], "0.1,true,3.5,3.5,3.5,3.5,3.5,3.5");
        assert_eq!(lines[4], "0.1,false,NaN,0.5,NaN,0.5,0.5,NaN");
    }

    #[test]
    fn summary_and_report_name_the_best_set() {
        let (g, r) = tiny();
        let s = summary_json(&g, &r, r.best(), 12);
        assert_eq!(s["best"]["parameters"], json!({"beta_rad_s": 0.1, "use_mag": true}));
        assert_eq!(s["best"]["mean_total_rmse_deg"], json!(3.5));
        assert_eq!(s["best"]["groups"]["first"], json!(3.5));
        assert_eq!(s["parameters"]["use_mag"], json!([true, false]));
        assert_eq!(s["parameter_sets"], json!(4));
        let text = report(&g, &r, r.best());
        assert!(text.starts_with("best common parameter set (lowest mean over 3 trials/flights): beta_rad_s = 0.1, use_mag = true: mean total RMSE 3.500 deg (groups: first 3.500, rest 3.500)"), "{text}");
        let ranks: Vec<&str> = text.lines().skip(2).map(|l| l.split_whitespace().nth(1).unwrap()).collect();
        assert_eq!(ranks, ["0.1", "0.05", "0.05", "0.1"], "{text}");
    }

    #[test]
    fn the_report_table_lines_up_with_a_40_character_group() {
        let (g, mut r) = tiny();
        r.groups[0].0 = crate::io::table::LONG_LABEL.into();
        let text = report(&g, &r, r.best());
        crate::io::table::assert_aligned(&text, 1);
        assert!(text.lines().nth(1).unwrap().contains(crate::io::table::LONG_LABEL), "{text}");
    }
}
