//! `pislerp run`: the whole scenario, end to end, and its outputs.

mod pipeline;

use pipeline::PipelineRun;
pub use pipeline::run_while_flying;

use std::time::Instant;

use rayon::prelude::*;

use crate::cli::RunArgs;
use crate::error::CliError;
use crate::estimation::drive::{EstimatorRun, unusable_airspeed_rows};
use crate::io::progress::Progress;
use crate::io::{OutputFile, check_distinct, clean_leftover_temps, create_output_dir, write_atomically};
use crate::report::error_table::error_table;
use crate::report::output::{Summary, write_estimates_at};
use crate::report::plots::PLOT_FILES;
use crate::scenario::{EstimatesCsv, LoadedConfig, Scenario, load_config};

/// One Monte Carlo run: its scenario and every estimator's result.
struct RunResult {
    scenario: Scenario,
    runs: Vec<EstimatorRun>,
    /// Time of the estimators (all, in parallel, while flying), s.
    estimators_s: f64,
}

/// Each estimator's total-error RMSE per axis `[roll, pitch, yaw, total]`, deg (None without truth).
type RunRmse = Vec<Option<[f64; 4]>>;

/// Monte Carlo run `index`: the whole result of run 0 (its outputs are written), only the scores
/// of the others (so memory is one run's per core, whatever `[run] runs` is).
fn run_scored(cfg: &LoadedConfig, index: u32) -> Result<(Option<RunResult>, RunRmse), CliError> {
    let result = run_once(cfg, index)?;
    let rmse = result
        .runs
        .iter()
        .map(|r| r.stats.map(|s| s.rmse()).map(|r| [r.roll, r.pitch, r.yaw, r.total]))
        .collect();
    Ok(((index == 0).then_some(result), rmse))
}

fn run_once(cfg: &LoadedConfig, index: u32) -> Result<RunResult, CliError> {
    let init_from_truth = cfg.config.run.init == "truth";
    let PipelineRun { scenario, mut runs, estimators_s } =
        run_while_flying(cfg, index, &cfg.config.estimators, init_from_truth)?;
    if index > 0 {
        // Only run 0 is written and plotted; the others give their statistics.
        for run in &mut runs {
            run.estimates = Vec::new();
            run.errors = Vec::new();
        }
    }
    Ok(RunResult { scenario, runs, estimators_s })
}

/// Runs the command.
pub fn run(args: &RunArgs) -> Result<(), CliError> {
    let started = Instant::now();
    let cfg = load_config(args.config.as_deref())?;
    let out = &args.out;
    let o = &cfg.config.output;
    let labels: Vec<String> = cfg.config.estimators.iter().map(|spec| spec.label()).collect();
    let with_csv: Vec<usize> = match o.estimates_csv {
        EstimatesCsv::All => (0..labels.len()).collect(),
        EstimatesCsv::Plotted => crate::report::plots::plotted_labels(&labels),
        EstimatesCsv::None => Vec::new(),
    };
    let csv_names: Vec<String> = with_csv.iter().map(|&k| format!("estimates_{}.csv", labels[k])).collect();
    let plot_names: Vec<&str> = if o.plots { PLOT_FILES.to_vec() } else { Vec::new() };
    let file_names: Vec<&str> = csv_names.iter().map(String::as_str).chain(plot_names).collect();
    let paths: Vec<_> = file_names.iter().map(|n| out.join(n)).chain([out.join("summary.json")]).collect();
    let mut inputs: Vec<(&str, &std::path::Path)> =
        args.config.as_deref().map(|c| ("CONFIG", c)).into_iter().collect();
    let plan = cfg.plan_path();
    inputs.extend(plan.as_deref().map(|p| ("[flight] plan", p)));
    let outputs: Vec<(&str, &std::path::Path)> =
        paths.iter().map(|p| ("an output of --out", p.as_path())).collect();
    check_distinct(&inputs, &outputs)?;
    create_output_dir(out, "--out")?;
    clean_leftover_temps(out);
    let n_runs = cfg.config.run.runs;
    let progress = Progress::new(u64::from(n_runs), "flight, sensors, estimators");
    let mut results = (0..n_runs)
        .into_par_iter()
        .map(|i| {
            let r = run_scored(&cfg, i);
            progress.inc();
            r
        })
        .collect::<Result<Vec<_>, _>>()?;
    progress.finish();
    let first = results[0].0.take().ok_or_else(|| CliError::new("run 0 kept no result"))?;
    let first = &first;
    let samples = first.scenario.rows.len() as u64;
    let airspeed = unusable_airspeed_rows(&first.scenario.rows);
    let mut summary = Summary::from_runs(samples, &first.runs, 0, airspeed);
    if n_runs > 1 {
        let scores: Vec<RunRmse> = results.into_iter().map(|(_, rmse)| rmse).collect();
        add_monte_carlo(&mut summary, &first.runs, &scores);
    }
    let writes: Vec<Box<dyn Fn() -> Result<(), CliError> + Send + Sync + '_>> = with_csv
        .iter()
        .map(|&k| {
            let r = &first.runs[k];
            let path = out.join(format!("estimates_{}.csv", r.label));
            let rows = &first.scenario.rows;
            Box::new(move || {
                write_atomically(&path, |w| {
                    write_estimates_at(w, rows, &r.estimates, &r.errors, args.precision)
                })
            }) as Box<dyn Fn() -> Result<(), CliError> + Send + Sync>
        })
        .chain(o.plots.then(|| {
            Box::new(|| crate::report::plots::write_all(out, &first.scenario, &first.runs))
                as Box<dyn Fn() -> Result<(), CliError> + Send + Sync>
        }))
        .collect();
    let outputs_started = Instant::now();
    writes.par_iter().map(|w| w()).collect::<Result<Vec<_>, _>>()?;
    // Last, listing what belongs to it: a summary.json always describes whole files of its run.
    summary.files = file_names.iter().map(|n| OutputFile::of(out, n)).collect::<Result<_, _>>()?;
    summary.write(&out.join("summary.json"))?;
    let outputs_s = outputs_started.elapsed().as_secs_f64();
    print_table(&cfg, first, n_runs);
    let s = &first.scenario;
    println!(
        "outputs in {}; {:.2} s wall: flight {:.2} s, field ({} evaluations for {} samples) and sensors {:.2} s, estimators {:.2} s (in parallel, while flying), CSVs and plots {:.2} s{}",
        out.display(),
        started.elapsed().as_secs_f64(),
        s.flight_s,
        s.field_evaluations.0,
        s.field_evaluations.1,
        s.sensors_s,
        first.estimators_s,
        outputs_s,
        if n_runs > 1 { " (run 0)" } else { "" }
    );
    Ok(())
}

/// Adds the spread over Monte Carlo runs: `runs`, and per estimator `rmse_deg_mean` and
/// `rmse_deg_std` (sample standard deviation over runs) of each axis.
fn add_monte_carlo(summary: &mut Summary, first: &[EstimatorRun], scores: &[RunRmse]) {
    for (k, label) in first.iter().map(|r| r.label.clone()).enumerate() {
        let values: Vec<[f64; 4]> = scores.iter().filter_map(|run| run[k]).collect();
        let n = values.len() as f64;
        let mean: Vec<f64> = (0..4).map(|i| values.iter().map(|v| v[i]).sum::<f64>() / n).collect();
        let std: Vec<f64> = (0..4)
            .map(|i| {
                (values.iter().map(|v| (v[i] - mean[i]).powi(2)).sum::<f64>() / (n - 1.0).max(1.0)).sqrt()
            })
            .collect();
        let axes = |v: &[f64]| serde_json::json!({"roll": v[0], "pitch": v[1], "yaw": v[2], "total": v[3]});
        if let Some(entry) = summary.estimators.get_mut(&label).and_then(|e| e.as_object_mut()) {
            entry.insert("runs".into(), serde_json::json!(values.len()));
            entry.insert("rmse_deg_mean".into(), axes(&mean));
            entry.insert("rmse_deg_std".into(), axes(&std));
        }
    }
}

fn print_table(cfg: &LoadedConfig, r: &RunResult, n_runs: u32) {
    let s = &r.scenario;
    println!(
        "pislerp run: {} ({}), flight `{}`: {} samples at {} Hz ({:.1} min), {} Monte Carlo run(s)",
        cfg.origin,
        cfg.config.field.model,
        s.plan.name,
        s.rows.len(),
        s.plan.output_rate_hz,
        s.rows.last().map_or(0.0, |r| r.t_s) / 60.0,
        n_runs
    );
    print!("{}", error_table(&r.runs));
    if n_runs > 1 {
        println!("(table: run 0; summary.json also has rmse_deg_mean and rmse_deg_std over all runs)");
    }
}
