//! The default run (`pislerp run` on the built-in paper config) against a pinned copy of its
//! summary (`fixtures/paper_run_summary.json`, see `fixtures/PAPER_RUN_SUMMARY.md`): every figure
//! equal to the digits the table prints, and the estimate CSVs read back giving the same errors
//! to those digits.

use std::collections::HashMap;

mod common;
use common::{pislerp, repo};

/// As the run table prints a figure (3 decimals).
fn printed(x: f64) -> String {
    format!("{x:.3}")
}

const AXES: [&str; 4] = ["roll", "pitch", "yaw", "total"];

/// RMSE and largest absolute value of the `err_*_deg` columns of an estimate CSV, per axis.
fn errors_of_csv(text: &str) -> HashMap<&'static str, (f64, f64)> {
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let cols: Vec<usize> =
        AXES.iter().map(|a| header.iter().position(|h| *h == format!("err_{a}_deg")).unwrap()).collect();
    let (mut sum_sq, mut max_abs, mut n) = ([0.0f64; 4], [0.0f64; 4], 0u64);
    for line in lines {
        let fields: Vec<&str> = line.split(',').collect();
        for (k, &c) in cols.iter().enumerate() {
            let x: f64 = fields[c].parse().unwrap();
            sum_sq[k] += x * x;
            max_abs[k] = max_abs[k].max(x.abs());
        }
        n += 1;
    }
    AXES.iter().enumerate().map(|(k, a)| (*a, ((sum_sq[k] / n as f64).sqrt(), max_abs[k]))).collect()
}

#[test]
fn default_run_matches_the_pinned_summary_and_its_csvs_read_back() {
    let dir = tempfile::tempdir().unwrap();
    let out = pislerp().args(["run", "--out"]).arg(dir.path()).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let read = |p: &std::path::Path| -> serde_json::Value {
        serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap()
    };
    let pinned = read(std::path::Path::new(&repo("fixtures/paper_run_summary.json")));
    let got = read(&dir.path().join("summary.json"));
    assert_eq!(got["samples"], pinned["samples"]);
    let (p, g) = (pinned["estimators"].as_object().unwrap(), got["estimators"].as_object().unwrap());
    assert_eq!(p.keys().collect::<Vec<_>>(), g.keys().collect::<Vec<_>>(), "the same estimators, in order");
    for (label, pe) in p {
        let ge = &g[label];
        assert_eq!(ge["rejected_samples"], pe["rejected_samples"], "{label}");
        for key in ["rmse_deg", "max_abs_deg"] {
            for axis in AXES {
                let (a, b) = (ge[key][axis].as_f64().unwrap(), pe[key][axis].as_f64().unwrap());
                assert_eq!(printed(a), printed(b), "{label} {key} {axis}: {a} against pinned {b}");
            }
        }
        let csv = dir.path().join(format!("estimates_{label}.csv"));
        if let Ok(text) = std::fs::read_to_string(&csv) {
            for (axis, (rmse, max_abs)) in errors_of_csv(&text) {
                let (r, m) =
                    (ge["rmse_deg"][axis].as_f64().unwrap(), ge["max_abs_deg"][axis].as_f64().unwrap());
                assert_eq!(printed(rmse), printed(r), "{label} rmse {axis} read back: {rmse} against {r}");
                assert_eq!(
                    printed(max_abs),
                    printed(m),
                    "{label} max {axis} read back: {max_abs} against {m}"
                );
            }
        }
    }
}
