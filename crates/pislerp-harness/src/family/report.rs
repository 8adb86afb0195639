//! The family's figures: per flight the mean over its runs of each estimator's RMSE; per sensor
//! class and half (and over both halves) the median and the worst flight of each estimator; the
//! printed table and `summary.json`.

use std::fmt::Write as _;
use std::path::Path;

use serde_json::{Value, json};

use super::config::{FamilyFlight, Half};
use crate::estimation::metrics::AxisValues;

/// One flight's figures.
#[derive(Debug, Clone, PartialEq)]
pub struct FlightResult {
    /// Name in outputs.
    pub name: String,
    /// Sensor class.
    pub class: String,
    /// Tuning or check half.
    pub half: Half,
    /// Per estimator: the RMSE per axis, mean over the runs, deg.
    pub rmse_deg: Vec<AxisValues>,
    /// Per estimator: the largest total RMSE of a run, deg.
    pub worst_run_total_deg: Vec<f64>,
}

impl FlightResult {
    /// From the per-estimator, per-run RMSEs.
    pub fn new(flight: &FamilyFlight, scores: &[Vec<AxisValues>]) -> Self {
        let mean = |runs: &Vec<AxisValues>| {
            let n = runs.len().max(1) as f64;
            let sum = |f: fn(&AxisValues) -> f64| runs.iter().map(f).sum::<f64>() / n;
            AxisValues {
                roll: sum(|a| a.roll),
                pitch: sum(|a| a.pitch),
                yaw: sum(|a| a.yaw),
                total: sum(|a| a.total),
            }
        };
        Self {
            name: flight.label(),
            class: flight.class.clone(),
            half: flight.half,
            rmse_deg: scores.iter().map(mean).collect(),
            worst_run_total_deg: scores
                .iter()
                .map(|r| r.iter().map(|a| a.total).fold(f64::NAN, f64::max))
                .collect(),
        }
    }
}

/// The median and worst flight of each estimator over one group of flights.
#[derive(Debug, Clone, PartialEq)]
pub struct Aggregate {
    /// Sensor class.
    pub class: String,
    /// The half, or `None` for both.
    pub half: Option<Half>,
    /// Flights in the group.
    pub flights: usize,
    /// Per estimator: median over the flights of the total RMSE, deg.
    pub median_total_deg: Vec<f64>,
    /// Per estimator: the worst flight's total RMSE, deg, and its name.
    pub worst: Vec<(f64, String)>,
    /// Per estimator: on how many flights it beats `gyro-only` on every axis (`None` without a
    /// `gyro-only` in the run).
    pub beats_gyro_only: Vec<Option<usize>>,
}

/// The median of `v` (the mean of the middle two for an even count); NaN for none.
pub fn median(mut v: Vec<f64>) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    let m = v.len() / 2;
    if v.len() % 2 == 1 { v[m] } else { (v[m - 1] + v[m]) / 2.0 }
}

fn beats(a: &AxisValues, b: &AxisValues) -> bool {
    a.roll < b.roll && a.pitch < b.pitch && a.yaw < b.yaw
}

/// Per class (in order of appearance), the tuning half, the check half and both.
pub fn aggregates(results: &[FlightResult], labels: &[String]) -> Vec<Aggregate> {
    let gyro = labels.iter().position(|l| l == "gyro-only");
    let mut classes: Vec<String> = Vec::new();
    for r in results {
        if !classes.contains(&r.class) {
            classes.push(r.class.clone());
        }
    }
    let mut out = Vec::new();
    for class in classes {
        for half in [Some(Half::Tuning), Some(Half::Check), None] {
            let group: Vec<&FlightResult> =
                results.iter().filter(|r| r.class == class && half.is_none_or(|h| r.half == h)).collect();
            if group.is_empty() {
                continue;
            }
            let per = |k: usize| group.iter().map(|r| r.rmse_deg[k].total).collect::<Vec<_>>();
            out.push(Aggregate {
                class: class.clone(),
                half,
                flights: group.len(),
                median_total_deg: (0..labels.len()).map(|k| median(per(k))).collect(),
                worst: (0..labels.len())
                    .map(|k| {
                        group
                            .iter()
                            .map(|r| (r.rmse_deg[k].total, r.name.clone()))
                            .max_by(|a, b| a.0.total_cmp(&b.0))
                            .unwrap_or((f64::NAN, String::new()))
                    })
                    .collect(),
                beats_gyro_only: (0..labels.len())
                    .map(|k| {
                        gyro.map(|g| group.iter().filter(|r| beats(&r.rmse_deg[k], &r.rmse_deg[g])).count())
                    })
                    .collect(),
            });
        }
    }
    out
}

fn group_name(a: &Aggregate) -> String {
    format!("{} {}", a.class, a.half.map_or("all", Half::name))
}

/// The printed table: a row per flight (total RMSE per estimator, mean over runs), then per group
/// the median, the worst flight and how many flights beat gyro-only on every axis. Column widths
/// follow the longest label.
pub fn table(results: &[FlightResult], labels: &[String], aggregates: &[Aggregate]) -> String {
    let name_w = results
        .iter()
        .map(|r| r.name.len() + r.class.len() + 9)
        .chain(aggregates.iter().map(|a| group_name(a).len() + 10))
        .max()
        .unwrap_or(10)
        .max(6);
    let col_w = labels.iter().map(String::len).max().unwrap_or(0).max(9);
    let mut s = String::new();
    let _ = write!(s, "{:<name_w$}", "flight (class, half): total RMSE, deg");
    s.truncate(s.trim_end().len());
    let _ = writeln!(s);
    let _ = write!(s, "{:<name_w$}", "");
    for l in labels {
        let _ = write!(s, " {l:>col_w$}");
    }
    let _ = writeln!(s);
    for r in results {
        let _ = write!(s, "{:<name_w$}", format!("{} ({}, {})", r.name, r.class, r.half.name()));
        for v in &r.rmse_deg {
            let _ = write!(s, " {:>col_w$.3}", v.total);
        }
        let _ = writeln!(s);
    }
    for a in aggregates {
        let g = group_name(a);
        let _ = write!(s, "{:<name_w$}", format!("{g} median"));
        for v in &a.median_total_deg {
            let _ = write!(s, " {v:>col_w$.3}");
        }
        let _ = writeln!(s);
        let _ = write!(s, "{:<name_w$}", format!("{g} worst"));
        for (v, _) in &a.worst {
            let _ = write!(s, " {v:>col_w$.3}");
        }
        let _ = writeln!(s);
        if a.beats_gyro_only.iter().any(Option::is_some) {
            let _ = write!(s, "{:<name_w$}", format!("{g} > gyro"));
            for b in &a.beats_gyro_only {
                let cell = b.map_or_else(|| "-".to_string(), |n| format!("{n}/{}", a.flights));
                let _ = write!(s, " {cell:>col_w$}");
            }
            let _ = writeln!(s);
        }
    }
    s
}

fn axes(a: &AxisValues) -> Value {
    json!({"roll": a.roll, "pitch": a.pitch, "yaw": a.yaw, "total": a.total})
}

/// `summary.json`: the flights with their figures per estimator, and the groups.
pub fn summary_json(
    family: &Path,
    runs: u32,
    labels: &[String],
    results: &[FlightResult],
    aggregates: &[Aggregate],
    wall_s: f64,
) -> Value {
    let flights: Vec<Value> = results
        .iter()
        .map(|r| {
            let est: serde_json::Map<String, Value> = labels
                .iter()
                .enumerate()
                .map(|(k, l)| {
                    (l.clone(), json!({"rmse_deg": axes(&r.rmse_deg[k]), "worst_run_total_deg": r.worst_run_total_deg[k]}))
                })
                .collect();
            json!({"name": r.name, "class": r.class, "half": r.half.name(), "estimators": est})
        })
        .collect();
    let groups: Vec<Value> = aggregates
        .iter()
        .map(|a| {
            let est: serde_json::Map<String, Value> = labels
                .iter()
                .enumerate()
                .map(|(k, l)| {
                    (
                        l.clone(),
                        json!({
                            "median_total_deg": a.median_total_deg[k],
                            "worst_total_deg": a.worst[k].0,
                            "worst_flight": a.worst[k].1,
                            "flights_beating_gyro_only_on_every_axis": a.beats_gyro_only[k],
                        }),
                    )
                })
                .collect();
            json!({"class": a.class, "half": a.half.map_or("all", Half::name), "flights": a.flights, "estimators": est})
        })
        .collect();
    json!({
        "family": family.display().to_string(),
        "runs_per_flight": runs,
        "score": "total RMSE over the whole run, deg, mean over the runs of a flight; median and worst over the flights of a group",
        "wall_s": wall_s,
        "flights": flights,
        "groups": groups,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn median_of_odd_and_even_counts() {
        assert_eq!(median(vec![3.0, 1.0, 2.0]), 2.0);
        assert_eq!(median(vec![4.0, 1.0, 2.0, 3.0]), 2.5);
        assert!(median(Vec::new()).is_nan());
    }

    fn result(name: &str, half: Half, totals: [f64; 2]) -> FlightResult {
        let a = |t: f64| AxisValues { roll: t / 2.0, pitch: t / 2.0, yaw: t, total: t };
        FlightResult {
            name: name.into(),
            class: "table1".into(),
            half,
            rmse_deg: totals.iter().map(|t| a(*t)).collect(),
            worst_run_total_deg: totals.to_vec(),
        }
    }

    #[test]
    fn groups_give_median_worst_and_wins() {
        let labels = vec!["gyro-only".to_string(), "a-forty-character-long-estimator-label-x".to_string()];
        let results = vec![
            result("f1", Half::Tuning, [1.0, 0.5]),
            result("f2", Half::Tuning, [1.0, 2.0]),
            result("f3", Half::Check, [3.0, 0.25]),
        ];
        let g = aggregates(&results, &labels);
        assert_eq!(g.len(), 3);
        assert_eq!((g[0].half, g[0].flights), (Some(Half::Tuning), 2));
        assert_eq!(g[0].median_total_deg[1], 1.25);
        assert_eq!(g[0].worst[1], (2.0, "f2".to_string()));
        assert_eq!(g[0].beats_gyro_only[1], Some(1));
        assert_eq!(g[2].beats_gyro_only[1], Some(2));
        assert_eq!(g[2].worst[0], (3.0, "f3".to_string()));
        // Every row of the table is as wide as the header: the columns line up.
        let t = table(&results, &labels, &g);
        let widths: Vec<usize> = t.lines().skip(1).map(str::len).collect();
        assert!(widths.iter().all(|w| *w == widths[0]), "{t}");
    }
}
