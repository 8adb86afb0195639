//! `pislerp family FAMILY.toml`: a family of flights, each a run config with a sensor class and a
//! half (`tuning` or `check`), flown with N Monte Carlo seeds in parallel; every estimator scored
//! on every flight; a row per flight and the median and worst figure per estimator, per sensor
//! class and half, printed and written to `summary.json`.
//!
//! Why a family: a default chosen on one flight is tuned to that flight. The defaults are chosen
//! on the `tuning` half and the `check` half is reported beside it, so that over-fitting shows.

mod config;
mod report;

use config::{FamilyFile, FamilyFlight};
use report::{FlightResult, aggregates};

use std::path::{Path, PathBuf};
use std::time::Instant;

use pislerp_estimator::Initialisation;
use rayon::prelude::*;

use crate::cli::FamilyArgs;
use crate::error::CliError;
use crate::estimation::drive::run_estimator;
use crate::estimation::estimators::EstimatorSpec;
use crate::estimation::metrics::AxisValues;
use crate::io::progress::Progress;
use crate::io::{check_distinct, create_output_dir, write_atomically};
use crate::scenario::LoadedConfig;

/// One flight's scores over its runs: per estimator, per run, the RMSE per axis, deg.
type RunScores = Vec<Vec<AxisValues>>;

/// The command.
pub fn run(args: &FamilyArgs) -> Result<(), CliError> {
    let started = Instant::now();
    let family = FamilyFile::load(&args.family)?;
    let specs = match &args.config {
        Some(path) => config::estimators_file(path)?,
        None => family.estimators.clone(),
    };
    let runs = args.runs.unwrap_or(family.runs);
    if runs == 0 {
        return Err(CliError::new("--runs: at least one run per flight is needed"));
    }
    let configs: Vec<LoadedConfig> =
        family.flights.iter().map(FamilyFlight::load).collect::<Result<_, _>>()?;
    let out = args.out.clone().unwrap_or_else(|| config::default_out(&args.family));
    let summary_path = out.join("summary.json");
    check_outputs(args, &family, &configs, &out, &summary_path)?;
    let labels: Vec<String> = specs.iter().map(EstimatorSpec::label).collect();
    let jobs: Vec<(usize, u32)> = (0..configs.len()).flat_map(|f| (0..runs).map(move |r| (f, r))).collect();
    println!(
        "pislerp family: {}: {} flights x {runs} runs, {} estimators ({})",
        args.family.display(),
        configs.len(),
        specs.len(),
        labels.join(", ")
    );
    let progress = Progress::new(jobs.len() as u64, "family");
    let scored: Result<Vec<(usize, Vec<AxisValues>)>, CliError> = jobs
        .par_iter()
        .map(|&(f, r)| {
            let scores = score_flight(&configs[f], r, &specs);
            progress.inc();
            scores.map(|s| (f, s))
        })
        .collect();
    progress.finish();
    let mut per_flight: Vec<RunScores> = vec![vec![Vec::new(); specs.len()]; configs.len()];
    for (f, scores) in scored? {
        for (k, s) in scores.into_iter().enumerate() {
            per_flight[f][k].push(s);
        }
    }
    let results: Vec<FlightResult> = family
        .flights
        .iter()
        .zip(per_flight)
        .map(|(flight, scores)| FlightResult::new(flight, &scores))
        .collect();
    let aggregates = aggregates(&results, &labels);
    print!("{}", report::table(&results, &labels, &aggregates));
    create_output_dir(&out, "--out")?;
    let wall_s = started.elapsed().as_secs_f64();
    let summary = report::summary_json(&args.family, runs, &labels, &results, &aggregates, wall_s);
    let path = summary_path;
    write_atomically(&path, |w| {
        serde_json::to_writer_pretty(&mut *w, &summary).map_err(std::io::Error::other)?;
        w.write_all(b"\n")
    })?;
    println!("summary in {}; {wall_s:.1} s wall", path.display());
    Ok(())
}

/// Refuses an output (the `--out` directory or its summary.json) that is one of the inputs: the
/// family file, `--config`, a flight's run config or its flight plan.
fn check_outputs(
    args: &FamilyArgs,
    family: &FamilyFile,
    configs: &[LoadedConfig],
    out: &Path,
    summary: &Path,
) -> Result<(), CliError> {
    let plans: Vec<PathBuf> = configs.iter().filter_map(LoadedConfig::plan_path).collect();
    let mut inputs: Vec<(&str, &Path)> = vec![("FAMILY", args.family.as_path())];
    inputs.extend(args.config.as_deref().map(|c| ("--config", c)));
    inputs.extend(family.flights.iter().map(|f| ("a flight's config", f.config.as_path())));
    inputs.extend(plans.iter().map(|p| ("a flight's [flight] plan", p.as_path())));
    check_distinct(&inputs, &[("--out", out), ("--out's summary.json", summary)])
}

/// Flies run `index` of one flight and scores every spec on it (total RMSE over the whole run,
/// from the configured start: `[run] init`).
fn score_flight(
    cfg: &LoadedConfig,
    index: u32,
    specs: &[EstimatorSpec],
) -> Result<Vec<AxisValues>, CliError> {
    let scenario = cfg.scenario(index)?;
    let init = match cfg.config.run.init.as_str() {
        "truth" => Initialisation::Given(scenario.truth[0].q_body_to_ned),
        _ => Initialisation::FirstSample,
    };
    specs
        .par_iter()
        .map(|spec| {
            let run = run_estimator(spec, &scenario.rows, &scenario.mag_ref_ned_nt, init)
                .map_err(|e| CliError::new(format!("{}: {}", cfg.origin, e.message)))?;
            run.stats.map(|s| s.rmse()).ok_or_else(|| {
                CliError::new(format!("{}: the flight has no truth to score against", cfg.origin))
            })
        })
        .collect()
}
