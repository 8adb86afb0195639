//! `pislerp broad DIR [--estimator NAME ...] [--config FILE.toml] --out FILE.json`: every BROAD
//! trial (`*.mat`, sorted by name) in DIR, every chosen estimator, scored as BROAD defines it
//! ([`crate::broad_data::score`]).
//!
//! Each estimator starts from the first accelerometer and magnetometer sample
//! ([`Initialisation::FirstSample`]) with no reference field (the estimators build their own from
//! the first samples), as BROAD's evaluation runs its filters. The estimators of one trial run in
//! parallel (rayon). Output: summary.json (CONVENTIONS.md: per estimator `trials` and `mean`, plus
//! `groups` when DIR holds BROAD's `trials.json`), and a table on standard output.
//!
//! `--config` holds `[[estimators]]` entries as in a run config (`name`, optional `label`, the
//! estimator's keys); `--estimator` then picks entries by label (or, for a name not in the config,
//! the estimator with its defaults). Default set: gyro-only, pi-slerp, pi-slerp-paper, mahony,
//! madgwick.

use std::collections::BTreeMap;
use std::path::Path;

use glam::DQuat;
use pislerp_estimator::Initialisation;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::broad_data::reader::{BroadTrial, read_trial};
use crate::broad_data::score::{BroadScore, score};
use crate::broad_data::trials::{Groups, read_groups, trial_files};
use crate::cli::BroadArgs;
use crate::error::CliError;
use crate::estimation::drive::run_estimator;
use crate::estimation::estimators::EstimatorSpec;
use crate::io::table::{Align, Table};
use crate::io::{check_distinct, create_parent_dir, read_toml, write_json};
use crate::scenario::check_labels;

/// The estimators scored when neither `--estimator` nor `--config` chooses.
pub const DEFAULT_ESTIMATORS: [&str; 5] = ["gyro-only", "pi-slerp", "pi-slerp-paper", "mahony", "madgwick"];

/// The `--config` file: a list of estimators.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct BroadConfig {
    estimators: Vec<EstimatorSpec>,
}

/// The three BROAD figures, deg (a trial's, or a mean over trials).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct BroadFigures {
    /// Total error RMSE, deg.
    pub total_rmse_deg: f64,
    /// Heading error RMSE, deg.
    pub heading_rmse_deg: f64,
    /// Inclination error RMSE, deg.
    pub inclination_rmse_deg: f64,
}

impl From<BroadScore> for BroadFigures {
    fn from(s: BroadScore) -> Self {
        Self {
            total_rmse_deg: s.total_rmse_deg,
            heading_rmse_deg: s.heading_rmse_deg,
            inclination_rmse_deg: s.inclination_rmse_deg,
        }
    }
}

impl BroadFigures {
    /// The mean of each figure over `all` (NaN when empty).
    pub fn mean<'a>(all: impl IntoIterator<Item = &'a BroadFigures>) -> Self {
        let (mut n, mut t, mut h, mut i) = (0.0, 0.0, 0.0, 0.0);
        for f in all {
            n += 1.0;
            t += f.total_rmse_deg;
            h += f.heading_rmse_deg;
            i += f.inclination_rmse_deg;
        }
        Self { total_rmse_deg: t / n, heading_rmse_deg: h / n, inclination_rmse_deg: i / n }
    }
}

/// One estimator's entry of the broad summary.
#[derive(Debug, Clone, Serialize)]
pub struct BroadEstimatorSummary {
    /// Trial name (file name without `.mat`) -> figures.
    pub trials: BTreeMap<String, BroadFigures>,
    /// The figures averaged over the trials.
    pub mean: BroadFigures,
    /// Group name (from `trials.json`) -> figures averaged over the group's trials in DIR.
    #[serde(skip_serializing_if = "BTreeMap::is_empty")]
    pub groups: BTreeMap<String, BroadFigures>,
}

/// summary.json of `pislerp broad`.
#[derive(Debug, Clone, Serialize)]
pub struct BroadSummary {
    /// Samples over all trials.
    pub samples: u64,
    /// Movement samples skipped over all trials because the optical truth is missing.
    pub missing_truth_samples: u64,
    /// Entries in the order the estimators were chosen.
    pub estimators: serde_json::Map<String, serde_json::Value>,
}

/// The estimators `args` chooses.
pub fn chosen_estimators(args: &BroadArgs) -> Result<Vec<EstimatorSpec>, CliError> {
    let configured = match &args.config {
        None => Vec::new(),
        Some(path) => {
            let file = path.display();
            let c: BroadConfig = read_toml(path)?;
            check_labels(c.estimators.iter().map(EstimatorSpec::label), &file.to_string())?;
            if c.estimators.is_empty() {
                return Err(CliError::new(format!(
                    "{file}: [[estimators]]: at least one estimator is needed"
                )));
            }
            c.estimators
        }
    };
    if args.estimator.is_empty() {
        if configured.is_empty() {
            return DEFAULT_ESTIMATORS.iter().map(|n| EstimatorSpec::by_name(n)).collect();
        }
        return Ok(configured);
    }
    args.estimator
        .iter()
        .map(|name| match configured.iter().find(|s| s.label() == *name) {
            Some(s) => Ok(s.clone()),
            None => EstimatorSpec::by_name(name),
        })
        .collect()
}

/// Runs every spec over one trial (in parallel) and scores it. A `pi-slerp` spec without a
/// `preset` runs with the hand-held set ([`EstimatorSpec::for_hand_held`]): BROAD's trials are a
/// hand-held sensor without an airspeed.
pub fn score_trial(specs: &[EstimatorSpec], trial: &BroadTrial) -> Result<Vec<BroadScore>, CliError> {
    let truth: Vec<Option<DQuat>> = trial.rows.iter().map(|r| r.truth).collect();
    specs
        .par_iter()
        .map(|spec| {
            let run = run_estimator(&spec.for_hand_held()?, &trial.rows, &[], Initialisation::FirstSample)
                .map_err(|e| CliError::new(format!("{}: {}", trial.name, e.message)))?;
            Ok(score(&run.estimates, &truth, &trial.movement))
        })
        .collect()
}

/// The command.
pub fn run(args: &BroadArgs) -> Result<(), CliError> {
    let specs = chosen_estimators(args)?;
    let files = trial_files(&args.dir)?;
    let trials_json = args.dir.join("trials.json");
    let mut inputs: Vec<(&str, &Path)> = files.iter().map(|f| ("a trial of DIR", f.as_path())).collect();
    inputs.push(("DIR/trials.json", &trials_json));
    inputs.extend(args.config.as_deref().map(|c| ("--config", c)));
    check_distinct(&inputs, &[("--out", &args.out)])?;
    create_parent_dir(&args.out, "--out")?;
    let groups = read_groups(&args.dir)?;
    let labels: Vec<String> = specs.iter().map(EstimatorSpec::label).collect();
    let mut per_trial: Vec<(String, Vec<BroadScore>)> = Vec::with_capacity(files.len());
    let (mut samples, mut missing) = (0u64, 0u64);
    for file in &files {
        let trial = read_trial(file)?;
        let scores = score_trial(&specs, &trial)?;
        samples += trial.rows.len() as u64;
        missing += scores.first().map_or(0, |s| s.missing_truth_samples);
        eprintln!(
            "pislerp: broad: {} ({} samples at {:.1} Hz) done",
            trial.name,
            trial.rows.len(),
            trial.sampling_rate_hz
        );
        per_trial.push((trial.name, scores));
    }
    let mut estimators = serde_json::Map::new();
    let mut summaries = Vec::with_capacity(specs.len());
    for (k, label) in labels.iter().enumerate() {
        let trials: BTreeMap<String, BroadFigures> =
            per_trial.iter().map(|(name, s)| (name.clone(), BroadFigures::from(s[k]))).collect();
        let mean = BroadFigures::mean(trials.values());
        let group_means = group_means(&groups, &trials);
        let s = BroadEstimatorSummary { trials, mean, groups: group_means };
        estimators.insert(label.clone(), serde_json::to_value(&s).unwrap_or(serde_json::Value::Null));
        summaries.push(s);
    }
    let summary = BroadSummary { samples, missing_truth_samples: missing, estimators };
    write_json(&args.out, &summary)?;
    print!("{}", table(&labels, &per_trial, &summaries, &groups));
    Ok(())
}

fn group_means(groups: &Groups, trials: &BTreeMap<String, BroadFigures>) -> BTreeMap<String, BroadFigures> {
    groups
        .iter()
        .filter_map(|(g, members)| {
            let present: Vec<&BroadFigures> = members.iter().filter_map(|m| trials.get(m)).collect();
            (!present.is_empty()).then(|| (g.clone(), BroadFigures::mean(present)))
        })
        .collect()
}

/// The printed table: total / heading / inclination RMSE (deg) per trial and estimator, the
/// mean, and the group means; columns as wide as the longest trial, group or label.
fn table(
    labels: &[String],
    per_trial: &[(String, Vec<BroadScore>)],
    summaries: &[BroadEstimatorSummary],
    groups: &Groups,
) -> String {
    let figures = [("total", Align::Right), ("heading", Align::Right), ("inclination", Align::Right)];
    let mut t =
        labels.iter().fold(Table::new().block("", &[("trial", Align::Left)]), |t, l| t.block(l, &figures));
    let row = |name: String, figures: &mut dyn Iterator<Item = BroadFigures>| {
        let mut cells = vec![name];
        for f in figures {
            cells.extend(
                [f.total_rmse_deg, f.heading_rmse_deg, f.inclination_rmse_deg].map(|x| format!("{x:.2}")),
            );
        }
        cells
    };
    for (name, scores) in per_trial {
        t.row(row(name.clone(), &mut scores.iter().map(|s| BroadFigures::from(*s))));
    }
    t.row(row("mean".into(), &mut summaries.iter().map(|s| s.mean)));
    for (g, _) in groups {
        if summaries.first().is_some_and(|s| s.groups.contains_key(g)) {
            t.row(row(format!("group: {g}"), &mut summaries.iter().filter_map(|s| s.groups.get(g).copied())));
        }
    }
    format!("BROAD RMSE, deg: total / heading / inclination\n{}", t.render())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::io::table::{LONG_LABEL, assert_aligned};

    #[test]
    fn the_table_lines_up_with_40_character_labels() {
        let score = BroadScore {
            total_rmse_deg: 123.456,
            heading_rmse_deg: 2.0,
            inclination_rmse_deg: 0.5,
            scored_samples: 10,
            missing_truth_samples: 0,
        };
        let figures = BroadFigures::from(score);
        let summary = BroadEstimatorSummary {
            trials: BTreeMap::from([(LONG_LABEL.to_string(), figures)]),
            mean: figures,
            groups: BTreeMap::from([("undisturbed".to_string(), figures)]),
        };
        let labels = vec!["pi-slerp".to_string(), LONG_LABEL.to_string()];
        let per_trial =
            vec![(LONG_LABEL.to_string(), vec![score, score]), ("01_short".to_string(), vec![score, score])];
        let groups: Groups = vec![("undisturbed".to_string(), vec![LONG_LABEL.to_string()])];
        let text = table(&labels, &per_trial, &[summary.clone(), summary], &groups);
        assert_aligned(&text, 1);
        assert!(
            text.contains("group: undisturbed") && text.lines().nth(1).unwrap().contains(LONG_LABEL),
            "{text}"
        );
    }
}
