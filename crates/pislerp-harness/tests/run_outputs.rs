//! What `pislerp run`, `simulate` and `estimate` write and print: which estimate CSVs
//! (`[output] estimates_csv`), the digits of their numbers (`--precision`), the plots, and a table
//! that stays in line with long labels.

use std::path::Path;

mod common;
use common::{one_error_line, pislerp};

/// A label of 40 characters.
const LONG_LABEL: &str = "pi-slerp-a-label-of-exactly-forty-chars-";

/// A 20-second smoke run config with `extra` appended.
fn config(dir: &Path, extra: &str) -> std::path::PathBuf {
    let cfg = dir.join("c.toml");
    let text = format!(
        "[flight]\nplan = \"smoke\"\nduration_s = 20.0\n[sensors]\nprofile = \"paper-table1\"\nseed = 3\n{extra}"
    );
    std::fs::write(&cfg, text).unwrap();
    cfg
}

fn run(cfg: &Path, out: &Path, more: &[&str]) -> String {
    let o = pislerp().arg("run").arg(cfg).arg("--out").arg(out).args(more).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn csv_files(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".csv"))
        .collect();
    names.sort();
    names
}

const FIVE: &str = "[[estimators]]\nname = \"gyro-only\"\n[[estimators]]\nname = \"pi-slerp\"\n[[estimators]]\nname = \"pi-slerp\"\nlabel = \"pi-slerp-paper\"\npreset = \"paper\"\n[[estimators]]\nname = \"mahony\"\n[[estimators]]\nname = \"madgwick\"\n";

/// The estimate CSVs of [`FIVE`] with `estimates_csv = "all"`.
const ALL: [&str; 5] = [
    "estimates_gyro-only.csv",
    "estimates_madgwick.csv",
    "estimates_mahony.csv",
    "estimates_pi-slerp-paper.csv",
    "estimates_pi-slerp.csv",
];

#[test]
fn estimates_csv_chooses_the_files_and_the_summary_stays_complete() {
    for (choice, expected) in [
        ("", vec!["estimates_gyro-only.csv", "estimates_pi-slerp.csv"]),
        ("estimates_csv = \"plotted\"\n", vec!["estimates_gyro-only.csv", "estimates_pi-slerp.csv"]),
        ("estimates_csv = \"all\"\n", ALL.to_vec()),
        ("estimates_csv = true\n", ALL.to_vec()),
        ("estimates_csv = \"none\"\n", vec![]),
        ("estimates_csv = false\n", vec![]),
    ] {
        let d = tempfile::tempdir().unwrap();
        let cfg = config(d.path(), &format!("{FIVE}[output]\nplots = false\n{choice}"));
        let out = d.path().join("o");
        run(&cfg, &out, &[]);
        assert_eq!(csv_files(&out), expected, "{choice}");
        let s: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
        assert_eq!(s["estimators"].as_object().unwrap().len(), 5, "{choice}");
    }
}

#[test]
fn a_bad_estimates_csv_value_is_one_clear_line() {
    let d = tempfile::tempdir().unwrap();
    let cfg = config(d.path(), "[output]\nestimates_csv = \"some\"\n");
    let o = pislerp().arg("run").arg(&cfg).arg("--out").arg(d.path().join("o")).output().unwrap();
    let err = one_error_line(&o);
    assert!(err.contains("c.toml") && err.contains("estimates_csv") && err.contains("plotted"), "{err}");
}

#[test]
fn compact_and_full_precision_give_the_same_errors_to_the_printed_digits() {
    let d = tempfile::tempdir().unwrap();
    let cfg = config(d.path(), "[output]\nplots = false\nestimates_csv = \"all\"\n");
    let (compact, full) = (d.path().join("compact"), d.path().join("full"));
    let table_compact = run(&cfg, &compact, &[]);
    let table_full = run(&cfg, &full, &["--precision", "full"]);
    let strip_timing = |t: &str| -> Vec<String> {
        t.lines()
            .filter(|l| !l.starts_with("outputs in"))
            .map(|l| l.rsplit_once(' ').map_or(l, |x| x.0).trim_end().to_string())
            .collect()
    };
    assert_eq!(strip_timing(&table_compact), strip_timing(&table_full));
    let row = "0.016666666666666666,";
    let c = std::fs::read_to_string(compact.join("estimates_pi-slerp.csv")).unwrap();
    let f = std::fs::read_to_string(full.join("estimates_pi-slerp.csv")).unwrap();
    assert!(c.len() * 3 < f.len() * 2, "compact {} bytes against full {}", c.len(), f.len());
    let second = |t: &str| t.lines().nth(2).unwrap().to_string();
    assert!(second(&c).starts_with(row) && second(&f).starts_with(row), "time as given");
    // Every compact number is the full one to its precision: 6 decimals of degrees, 9 of a
    // quaternion component.
    for (lc, lf) in c.lines().zip(f.lines()).skip(1) {
        for (k, (a, b)) in lc.split(',').zip(lf.split(',')).enumerate() {
            let (a, b): (f64, f64) = (a.parse().unwrap(), b.parse().unwrap());
            let tolerance = if (1..=4).contains(&k) { 5.01e-10 } else { 5.01e-7 };
            assert!((a - b).abs() <= tolerance, "column {k}: {a} against {b}");
        }
    }
}

#[test]
fn a_compact_stream_estimates_as_the_full_one_to_the_printed_digits() {
    let d = tempfile::tempdir().unwrap();
    let cfg = config(d.path(), "");
    let mut printed = Vec::new();
    for precision in ["compact", "full"] {
        let stream = d.path().join(format!("{precision}.csv"));
        let o = pislerp()
            .arg("simulate")
            .arg(&cfg)
            .arg("--out")
            .arg(&stream)
            .args(["--precision", precision])
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let o = pislerp()
            .args(["estimate", "--estimator", "pi-slerp", "--init-from-truth", "--date", "2013.5", "--input"])
            .arg(&stream)
            .arg("--out")
            .arg(d.path().join(format!("{precision}-estimates.csv")))
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let text = String::from_utf8_lossy(&o.stdout).into_owned();
        // The figures of the table, without the time per step.
        let row = text.lines().nth(3).unwrap().to_string();
        printed.push(row.rsplit_once(' ').unwrap().0.trim_end().to_string());
        printed.push(std::fs::metadata(&stream).unwrap().len().to_string());
    }
    assert_eq!(printed[0], printed[2], "compact: {} full: {}", printed[0], printed[2]);
    let (compact, full): (u64, u64) = (printed[1].parse().unwrap(), printed[3].parse().unwrap());
    assert!(compact * 3 < full * 2, "compact stream {compact} bytes against full {full}");
}

#[test]
fn the_run_table_lines_up_with_a_40_character_label() {
    let d = tempfile::tempdir().unwrap();
    let cfg = config(
        d.path(),
        &format!(
            "[[estimators]]\nname = \"gyro-only\"\n[[estimators]]\nname = \"pi-slerp\"\nlabel = \"{LONG_LABEL}\"\n[output]\nplots = false\nestimates_csv = \"none\"\n"
        ),
    );
    let text = run(&cfg, &d.path().join("o"), &[]);
    let table: Vec<&str> = text.lines().skip(1).take_while(|l| !l.starts_with("outputs in")).collect();
    assert_eq!(table.len(), 4, "{text}");
    let bars = |l: &str| -> Vec<usize> { l.match_indices(" | ").map(|(i, _)| i).collect() };
    for l in &table {
        assert_eq!(l.chars().count(), table[0].chars().count(), "{text}");
        assert_eq!(bars(l), bars(table[0]), "{text}");
    }
    assert!(table[3].starts_with(LONG_LABEL), "{text}");
}

#[test]
fn the_plots_include_the_total_error_of_every_estimator() {
    let d = tempfile::tempdir().unwrap();
    let cfg = config(d.path(), "[output]\nestimates_csv = \"none\"\n");
    let out = d.path().join("o");
    run(&cfg, &out, &[]);
    for png in [
        "error_yaw.png",
        "error_pitch.png",
        "error_roll.png",
        "error_total.png",
        "track.png",
        "error_histogram.png",
    ] {
        let bytes = std::fs::read(out.join(png)).unwrap();
        assert!(bytes.starts_with(b"\x89PNG") && bytes.len() > 5_000, "{png}");
    }
}
