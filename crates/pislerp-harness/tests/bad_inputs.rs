//! The bad-input corpus, generated here: one test per class of hostile input. Each asserts the
//! exit status, the one error line naming the file, line or key, and that no input file changed
//! (every file of the test directory compared byte for byte before and after).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Output;

mod common;
use common::{one_error_line, pislerp};

/// Every file under `dir` with its bytes.
fn files(dir: &Path) -> BTreeMap<PathBuf, Vec<u8>> {
    let mut out = BTreeMap::new();
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            out.extend(files(&p));
        } else {
            out.insert(p.clone(), std::fs::read(&p).unwrap());
        }
    }
    out
}

/// Runs `pislerp args` in `dir` and asserts exit status 1, one error line holding every one of
/// `expect`, and every file of `dir` unchanged; returns the line.
fn refused(dir: &Path, args: &[&str], expect: &[&str]) -> String {
    let before = files(dir);
    let o: Output = pislerp().current_dir(dir).args(args).output().unwrap();
    assert_eq!(o.status.code(), Some(1), "{args:?}: {}", String::from_utf8_lossy(&o.stderr));
    let line = one_error_line(&o);
    for e in expect {
        assert!(line.contains(e), "{args:?}: `{e}` not in: {line}");
    }
    let after = files(dir);
    assert_eq!(before.keys().collect::<Vec<_>>(), after.keys().collect::<Vec<_>>(), "{args:?}: files");
    for (p, b) in &before {
        assert!(after[p] == *b, "{args:?}: {} changed", p.display());
    }
    line
}

const HEADER: &str = "t_s,gyr_x_rad_s,gyr_y_rad_s,gyr_z_rad_s,acc_x_m_s2,acc_y_m_s2,acc_z_m_s2,mag_x_nt,mag_y_nt,mag_z_nt,airspeed_m_s,true_qw,true_qx,true_qy,true_qz";

/// A 20 s level stream at 50 Hz at rest with truth; `edit(row, cells)` changes a row's cells.
fn stream(dir: &Path, name: &str, edit: impl Fn(usize, &mut Vec<String>)) -> PathBuf {
    let mut text = format!("{HEADER}\n");
    for k in 0..1000 {
        let t = format!("{}", k as f64 * 0.02);
        let mut cells: Vec<String> = [
            t.as_str(),
            "0",
            "0",
            "0",
            "0",
            "0",
            "-9.80665",
            "20000",
            "0",
            "40000",
            "25",
            "1",
            "0",
            "0",
            "0",
        ]
        .iter()
        .map(|c| c.to_string())
        .collect();
        edit(k, &mut cells);
        text.push_str(&cells.join(","));
        text.push('\n');
    }
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

fn estimate_args<'a>(input: &'a str, out: &'a str) -> Vec<&'a str> {
    vec!["estimate", "--input", input, "--estimator", "pi-slerp", "--out", out]
}

fn ok(dir: &Path, args: &[&str]) -> String {
    let o = pislerp().current_dir(dir).args(args).output().unwrap();
    assert!(o.status.success(), "{args:?}: {}", String::from_utf8_lossy(&o.stderr));
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn no_null(v: &serde_json::Value) -> bool {
    match v {
        serde_json::Value::Null => false,
        serde_json::Value::Object(m) => m.values().all(no_null),
        serde_json::Value::Array(a) => a.iter().all(no_null),
        serde_json::Value::Number(n) => n.as_f64().is_some_and(f64::is_finite),
        _ => true,
    }
}

#[test]
fn a_bad_start_quaternion_from_truth_is_an_input_error_naming_the_line() {
    let d = tempfile::tempdir().unwrap();
    for (name, q) in [
        ("nan.csv", ["NaN", "0", "0", "0"]),
        ("zero.csv", ["0", "0", "0", "0"]),
        ("two.csv", ["2", "0", "0", "0"]),
    ] {
        stream(d.path(), name, |k, c| {
            if k == 0 {
                c[11..15].iter_mut().zip(q).for_each(|(cell, v)| *cell = v.into());
            }
        });
        let mut args = estimate_args(name, "out.csv");
        args.push("--init-from-truth");
        refused(d.path(), &args, &[name, "line 2", "true_q"]);
    }
}

#[test]
fn absurd_sizes_are_refused_up_front_naming_key_size_and_limit() {
    let d = tempfile::tempdir().unwrap();
    let base = "[sensors]\nprofile = \"ideal\"\nseed = 1\n";
    for (name, flight, expect) in [
        ("d308.toml", "duration_s = 1e308", "duration_s = 1e308"),
        ("d12.toml", "duration_s = 1e12", "duration_s = 1e12"),
        ("r6.toml", "rate_hz = 1e6", "rate_hz = 1e6"),
        ("r9.toml", "rate_hz = 1e9", "rate_hz = 1e9"),
        ("week.toml", "duration_s = 604800.0\nrate_hz = 100.0", "duration_s = 604800"),
    ] {
        std::fs::write(d.path().join(name), format!("[flight]\nplan = \"smoke\"\n{flight}\n{base}")).unwrap();
        refused(d.path(), &["run", name, "--out", "o"], &[name, expect, "10000000"]);
        refused(d.path(), &["simulate", name, "--out", "s.csv"], &[name, expect]);
    }
    std::fs::write(
        d.path().join("runs.toml"),
        format!("[flight]\nplan = \"smoke\"\n{base}[run]\nruns = 100000000\n"),
    )
    .unwrap();
    refused(d.path(), &["run", "runs.toml", "--out", "o"], &["runs.toml", "[run] runs = 100000000", "10000"]);
    #[cfg(unix)]
    refused(d.path(), &estimate_args("/dev/zero", "out.csv"), &["/dev/zero", "not a regular file"]);
    std::fs::write(
        d.path().join("grid.toml"),
        "[data]\nrun_configs = [\"flight.toml\"]\n[estimator]\nname = \"mahony\"\n[grid]\nkp_per_s = { start = 0.0, stop = 1.0, step = 2e-4 }\nki_per_s2 = { start = 0.0, stop = 1.0, step = 2e-4 }\n",
    )
    .unwrap();
    std::fs::write(
        d.path().join("flight.toml"),
        format!("[flight]\nplan = \"smoke\"\nduration_s = 5.0\n{base}"),
    )
    .unwrap();
    refused(d.path(), &["sweep", "grid.toml", "--max-runs", "1000000000000"], &["--max-runs", "10000000"]);
}

#[test]
fn an_output_that_is_an_input_or_another_output_is_refused() {
    let d = tempfile::tempdir().unwrap();
    stream(d.path(), "in.csv", |_, _| {});
    std::fs::write(d.path().join("p.csv"), "lat_deg,lon_deg,alt_m,decimal_year\n-22,-47.9,850,2013.5\n")
        .unwrap();
    std::fs::write(
        d.path().join("c.toml"),
        "[flight]\nplan = \"smoke\"\nduration_s = 5.0\n[sensors]\nprofile = \"ideal\"\nseed = 1\n",
    )
    .unwrap();
    std::fs::create_dir(d.path().join("o")).unwrap();
    std::fs::write(
        d.path().join("o/summary.json"),
        "[flight]\nplan = \"smoke\"\nduration_s = 5.0\n[sensors]\nprofile = \"ideal\"\nseed = 1\n",
    )
    .unwrap();
    std::fs::hard_link(d.path().join("in.csv"), d.path().join("hard.csv")).unwrap();
    refused(d.path(), &estimate_args("in.csv", "in.csv"), &["--out is the same file as --input"]);
    refused(d.path(), &estimate_args("in.csv", "./o/../in.csv"), &["--out is the same file as --input"]);
    refused(d.path(), &estimate_args("in.csv", "hard.csv"), &["--out is the same file as --input"]);
    let mut a = estimate_args("in.csv", "e.csv");
    a.extend(["--summary", "in.csv"]);
    refused(d.path(), &a, &["--summary is the same file as --input"]);
    let mut a = estimate_args("in.csv", "e.csv");
    a.extend(["--summary", "e.csv"]);
    refused(d.path(), &a, &["--summary is the same file as --out"]);
    refused(d.path(), &["simulate", "c.toml", "--out", "c.toml"], &["--out is the same file as CONFIG"]);
    refused(
        d.path(),
        &["field", "--points", "p.csv", "--out", "p.csv"],
        &["--out is the same file as --points"],
    );
    refused(d.path(), &["run", "o/summary.json", "--out", "o"], &["is the same file as CONFIG"]);
}

#[test]
fn bad_truth_and_time_rows_are_errors_naming_the_line_or_skipped_and_counted() {
    let d = tempfile::tempdir().unwrap();
    stream(d.path(), "nanq.csv", |k, c| {
        if k == 500 {
            c[12] = "NaN".into();
        }
    });
    stream(d.path(), "half.csv", |k, c| {
        if k == 500 {
            c[11] = "0.5".into();
        }
    });
    stream(d.path(), "nant.csv", |k, c| {
        if k == 300 {
            c[0] = "NaN".into();
        }
    });
    stream(d.path(), "inft.csv", |k, c| {
        if k == 300 {
            c[0] = "inf".into();
        }
    });
    stream(d.path(), "back.csv", |k, c| {
        if k == 700 {
            c[0] = "1.0".into();
        }
    });
    stream(d.path(), "same.csv", |k, c| {
        if k == 700 {
            c[0] = format!("{}", 699.0 * 0.02);
        }
    });
    refused(d.path(), &estimate_args("nanq.csv", "o.csv"), &["nanq.csv", "line 502", "true_q"]);
    refused(d.path(), &estimate_args("half.csv", "o.csv"), &["half.csv", "line 502", "unit quaternion"]);
    refused(d.path(), &estimate_args("nant.csv", "o.csv"), &["nant.csv", "line 302", "t_s"]);
    refused(d.path(), &estimate_args("inft.csv", "o.csv"), &["inft.csv", "line 302", "t_s"]);
    refused(d.path(), &estimate_args("back.csv", "o.csv"), &["back.csv", "line 702", "t_s", "increase"]);
    refused(d.path(), &estimate_args("same.csv", "o.csv"), &["same.csv", "line 702", "t_s"]);
    for name in ["nanq.csv", "half.csv", "nant.csv", "back.csv"] {
        let mut a = estimate_args(name, "o.csv");
        a.extend(["--summary", "s.json", "--skip-bad-rows"]);
        let warnings = ok(d.path(), &a);
        assert!(warnings.contains("skipped"), "{warnings}");
        let s: serde_json::Value =
            serde_json::from_slice(&std::fs::read(d.path().join("s.json")).unwrap()).unwrap();
        assert!(no_null(&s), "{name}: {s}");
        assert_eq!(s["samples"], 999, "{name}");
        assert_eq!(s["estimators"]["pi-slerp"]["rejected_samples"], 1, "{name}");
        let out = std::fs::read_to_string(d.path().join("o.csv")).unwrap();
        let t: Vec<f64> =
            out.lines().skip(1).map(|l| l.split(',').next().unwrap().parse().unwrap()).collect();
        assert!(t.windows(2).all(|w| w[1] > w[0]), "{name}: output time must increase");
    }
}

#[test]
fn columns_must_be_unique_and_rows_no_wider_than_the_header() {
    let d = tempfile::tempdir().unwrap();
    let p = stream(d.path(), "dup.csv", |_, _| {});
    let text = std::fs::read_to_string(&p).unwrap().replacen("airspeed_m_s", "t_s", 1);
    std::fs::write(&p, text).unwrap();
    refused(d.path(), &estimate_args("dup.csv", "o.csv"), &["dup.csv", "line 1", "`t_s` appears twice"]);
    stream(d.path(), "wide.csv", |k, c| {
        if k == 10 {
            c.push("7".into());
        }
    });
    refused(
        d.path(),
        &estimate_args("wide.csv", "o.csv"),
        &["wide.csv", "line 12", "16 cells, the header has 15"],
    );
}

#[test]
fn a_gyro_beyond_the_mems_range_is_rejected_and_bad_sensors_are_counted() {
    let d = tempfile::tempdir().unwrap();
    stream(d.path(), "spin.csv", |k, c| {
        if k == 400 {
            c[3] = "1e6".into();
        }
        if k % 100 == 7 {
            c[4] = "NaN".into();
        }
        if k % 100 == 9 {
            c[8] = "inf".into();
        }
        if k % 250 == 3 {
            c[10] = "1e308".into();
        }
        if k % 250 == 4 {
            c[10] = "NaN".into();
        }
    });
    let mut a = estimate_args("spin.csv", "o.csv");
    a.extend(["--summary", "s.json"]);
    ok(d.path(), &a);
    let s: serde_json::Value =
        serde_json::from_slice(&std::fs::read(d.path().join("s.json")).unwrap()).unwrap();
    let e = &s["estimators"]["pi-slerp"];
    assert_eq!(e["rejected_samples"], 1, "{s}");
    assert!(e["max_abs_deg"]["total"].as_f64().unwrap() < 2.0, "the spike was not integrated: {s}");
    assert!(e["acc_rejected_samples"].as_u64().unwrap() >= 9, "{s}");
    assert!(e["mag_rejected_samples"].as_u64().unwrap() >= 9, "{s}");
    assert_eq!(s["unusable_airspeed_rows"], 4, "{s}");
}

#[test]
fn labels_must_be_file_name_safe_and_unique() {
    let d = tempfile::tempdir().unwrap();
    let base = "[flight]\nplan = \"smoke\"\nduration_s = 5.0\n[sensors]\nprofile = \"ideal\"\nseed = 1\n";
    std::fs::write(
        d.path().join("evil.toml"),
        format!("{base}[[estimators]]\nname = \"mahony\"\nlabel = \"../../evil\"\n"),
    )
    .unwrap();
    refused(d.path(), &["run", "evil.toml", "--out", "o"], &["evil.toml", "label `../../evil`"]);
    std::fs::write(
        d.path().join("twice.toml"),
        format!("{base}[[estimators]]\nname = \"mahony\"\nlabel = \"m\"\n[[estimators]]\nname = \"madgwick\"\nlabel = \"m\"\n"),
    )
    .unwrap();
    refused(d.path(), &["run", "twice.toml", "--out", "o"], &["twice.toml", "label `m` is used twice"]);
}

#[test]
fn messages_name_the_file_and_key_on_one_line() {
    let d = tempfile::tempdir().unwrap();
    stream(d.path(), "in.csv", |_, _| {});
    std::fs::write(
        d.path().join("nois.toml"),
        "[flight]\nplan = \"smoke\"\nduration_s = 5.0\n[sensors]\nprofile = \"ideal\"\nnois = 1\nseed = 1\n",
    )
    .unwrap();
    refused(d.path(), &["run", "nois.toml", "--out", "o"], &["nois.toml", "nois"]);
    std::fs::write(d.path().join("tau.toml"), "[estimator]\ntau_s = -1.0\n").unwrap();
    let mut a = estimate_args("in.csv", "o.csv");
    a.extend(["--config", "tau.toml"]);
    refused(d.path(), &a, &["tau.toml", "tau_s"]);
    std::fs::write(
        d.path().join("field.toml"),
        "[field]\nlat_deg = 95.0\nlon_deg = 0.0\nalt_m = 0.0\ndate = 2013.5\n",
    )
    .unwrap();
    let mut a = estimate_args("in.csv", "o.csv");
    a.extend(["--config", "field.toml"]);
    refused(d.path(), &a, &["field.toml: [field]", "latitude 95"]);
    std::fs::write(d.path().join("plan.toml"), "name = \"x\"\n[[segment]]\nkind = \"nope\"\n").unwrap();
    std::fs::write(
        d.path().join("c.toml"),
        "[flight]\nplan = \"plan.toml\"\n[sensors]\nprofile = \"ideal\"\nseed = 1\n",
    )
    .unwrap();
    let line = refused(d.path(), &["run", "c.toml", "--out", "o"], &["plan.toml", "line 3", "nope"]);
    assert!(!line.contains(" | "), "no quoted source line: {line}");
    let line = refused(
        d.path(),
        &["field", "--lat", "0", "--lon", "0", "--alt-m", "1e10", "--date", "2020"],
        &["--alt-m", "outside"],
    );
    assert!(!line.contains("below"), "{line}");
    refused(
        d.path(),
        &["field", "--lat", "0", "--lon", "1e300", "--alt-m", "0", "--date", "2020"],
        &["--lon", "outside"],
    );
    let one_row = format!("{HEADER}\n0,0,0,0,0,0,-9.8,1,0,1,20,1,0,0,0\n");
    std::fs::write(d.path().join("one.csv"), one_row).unwrap();
    refused(d.path(), &estimate_args("one.csv", "o.csv"), &["one.csv", "at least two"]);
}

#[test]
fn a_missing_argument_is_named_on_the_one_error_line() {
    let o = pislerp().args(["estimate", "--input", "x.csv"]).output().unwrap();
    assert_eq!(o.status.code(), Some(2), "{}", String::from_utf8_lossy(&o.stderr));
    let line = one_error_line(&o);
    assert!(line.contains("required arguments were not provided"), "{line}");
    assert!(line.contains("--estimator <ESTIMATOR>") && line.contains("--out <OUT>"), "{line}");
    assert!(!line.contains("Usage"), "{line}");
}
