//! End-to-end tests of `pislerp estimate` on small streams written here, including error paths.

use std::path::{Path, PathBuf};

use glam::{DQuat, DVec3};

mod common;
use common::pislerp;

const G: f64 = 9.80665;
const MAG_REF: DVec3 = DVec3::new(16_700.0, -6_400.0, -14_500.0);

/// A 60 s stream at 50 Hz: a slow yaw rotation, exact sensors, with truth columns.
fn write_stream(dir: &Path, edit: impl Fn(usize, &mut Vec<String>)) -> PathBuf {
    let mut text = String::from(
        "t_s,gyr_x_rad_s,gyr_y_rad_s,gyr_z_rad_s,acc_x_m_s2,acc_y_m_s2,acc_z_m_s2,mag_x_nt,mag_y_nt,mag_z_nt,true_qw,true_qx,true_qy,true_qz\n",
    );
    let rate = 0.1;
    let tilt = DQuat::from_rotation_x(0.2);
    for k in 0..3000 {
        let t = k as f64 * 0.02;
        let q = DQuat::from_rotation_z(rate * t) * tilt;
        let w = tilt.conjugate() * DVec3::new(0.0, 0.0, rate);
        let acc = q.conjugate() * DVec3::new(0.0, 0.0, -G);
        let mag = q.conjugate() * MAG_REF;
        let mut fields: Vec<String> =
            [t, w.x, w.y, w.z, acc.x, acc.y, acc.z, mag.x, mag.y, mag.z, q.w, q.x, q.y, q.z]
                .iter()
                .map(|v| format!("{v}"))
                .collect();
        edit(k, &mut fields);
        text.push_str(&fields.join(","));
        text.push('\n');
    }
    let path = dir.join("stream.csv");
    std::fs::write(&path, text).unwrap();
    path
}

fn run_ok(args: &[&str]) -> String {
    let out = pislerp().args(args).output().unwrap();
    assert!(out.status.success(), "stderr: {}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8_lossy(&out.stdout).into_owned()
}

fn run_err(args: &[&str]) -> String {
    let out = pislerp().args(args).output().unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_eq!(err.trim_end().lines().count(), 1, "one error line expected: {err}");
    assert!(err.starts_with("pislerp: error: "), "{err}");
    err
}

fn summary(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

#[test]
fn every_estimator_runs_over_a_clean_stream() {
    let dir = tempfile::tempdir().unwrap();
    let input = write_stream(dir.path(), |_, _| {});
    for name in ["gyro-only", "pi-slerp", "pi-slerp-paper", "mahony", "madgwick"] {
        let out = dir.path().join(format!("{name}.csv"));
        let sum = dir.path().join(format!("{name}.json"));
        run_ok(&[
            "estimate",
            "--input",
            input.to_str().unwrap(),
            "--estimator",
            name,
            "--out",
            out.to_str().unwrap(),
            "--summary",
            sum.to_str().unwrap(),
        ]);
        let csv = std::fs::read_to_string(&out).unwrap();
        assert!(csv.starts_with("t_s,qw,qx,qy,qz,roll_deg,pitch_deg,yaw_deg,err_roll_deg,err_pitch_deg,err_yaw_deg,err_total_deg\n"));
        assert_eq!(csv.lines().count(), 3001);
        let s = summary(&sum);
        assert_eq!(s["samples"], 3000);
        let e = &s["estimators"][name];
        assert_eq!(e["rejected_samples"], 0, "{name}");
        // The stream's own field: heading relative to magnetic north, so compare tilt only.
        let pitch = e["rmse_deg"]["pitch"].as_f64().unwrap();
        assert!(pitch < 0.5, "{name}: pitch RMSE {pitch}");
    }
}

#[test]
fn nan_gyro_rows_are_counted_and_time_going_backwards_skipped_on_request() {
    let dir = tempfile::tempdir().unwrap();
    let input = write_stream(dir.path(), |k, f| {
        if k == 100 {
            f[1] = "NaN".into();
        }
        if k == 200 {
            f[0] = "1.0".into(); // back in time
        }
    });
    let sum = dir.path().join("s.json");
    let out = dir.path().join("e.csv");
    run_ok(&[
        "estimate",
        "--input",
        input.to_str().unwrap(),
        "--estimator",
        "pi-slerp",
        "--out",
        out.to_str().unwrap(),
        "--summary",
        sum.to_str().unwrap(),
        "--skip-bad-rows",
    ]);
    // The NaN gyro is rejected by the estimator, the row back in time skipped by the reader.
    assert_eq!(summary(&sum)["estimators"]["pi-slerp"]["rejected_samples"], 2);
    assert_eq!(summary(&sum)["samples"], 2999);
}

#[test]
fn malformed_row_names_line_and_column() {
    let dir = tempfile::tempdir().unwrap();
    let input = write_stream(dir.path(), |k, f| {
        if k == 9 {
            f[5] = "abc".into();
        }
    });
    let out = dir.path().join("e.csv");
    let err = run_err(&[
        "estimate",
        "--input",
        input.to_str().unwrap(),
        "--estimator",
        "pi-slerp",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(err.contains("line 11") && err.contains("acc_y_m_s2") && err.contains("abc"), "{err}");
    assert!(!out.exists());
    // With --skip-bad-rows it is reported and counted.
    let sum = dir.path().join("s.json");
    let o = pislerp()
        .args([
            "estimate",
            "--input",
            input.to_str().unwrap(),
            "--estimator",
            "mahony",
            "--out",
            out.to_str().unwrap(),
            "--summary",
            sum.to_str().unwrap(),
            "--skip-bad-rows",
        ])
        .output()
        .unwrap();
    assert!(o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("line 11"));
    assert_eq!(summary(&sum)["estimators"]["mahony"]["rejected_samples"], 1);
}

#[test]
fn bad_inputs_give_one_clear_line() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("e.csv");
    let o = out.to_str().unwrap();
    let err = run_err(&["estimate", "--input", "/nonexistent/x.csv", "--estimator", "pi-slerp", "--out", o]);
    assert!(err.contains("/nonexistent/x.csv"), "{err}");
    let input = write_stream(dir.path(), |_, _| {});
    let i = input.to_str().unwrap();
    let err = run_err(&["estimate", "--input", i, "--estimator", "kalman", "--out", o]);
    assert!(err.contains("kalman"), "{err}");
    // Missing column.
    let bad = dir.path().join("bad.csv");
    std::fs::write(&bad, "t_s,gyr_x_rad_s,gyr_y_rad_s\n0,0,0\n").unwrap();
    let err = run_err(&["estimate", "--input", bad.to_str().unwrap(), "--estimator", "pi-slerp", "--out", o]);
    assert!(err.contains("gyr_z_rad_s") && err.contains("line 1"), "{err}");
    // Empty file, header only.
    std::fs::write(&bad, "").unwrap();
    run_err(&["estimate", "--input", bad.to_str().unwrap(), "--estimator", "pi-slerp", "--out", o]);
    std::fs::write(&bad, "t_s,gyr_x_rad_s,gyr_y_rad_s,gyr_z_rad_s,acc_x_m_s2,acc_y_m_s2,acc_z_m_s2\n")
        .unwrap();
    let err = run_err(&["estimate", "--input", bad.to_str().unwrap(), "--estimator", "pi-slerp", "--out", o]);
    assert!(err.contains("0 usable data row(s)"), "{err}");
    // Config with an unknown key, and an invalid value.
    let cfg = dir.path().join("p.toml");
    std::fs::write(&cfg, "[estimator]\ntau = 2.0\n").unwrap();
    let err = run_err(&[
        "estimate",
        "--input",
        i,
        "--estimator",
        "pi-slerp",
        "--config",
        cfg.to_str().unwrap(),
        "--out",
        o,
    ]);
    assert!(err.contains("p.toml") && err.contains("tau"), "{err}");
    std::fs::write(&cfg, "[estimator]\ntau_s = -2.0\n").unwrap();
    let err = run_err(&[
        "estimate",
        "--input",
        i,
        "--estimator",
        "pi-slerp",
        "--config",
        cfg.to_str().unwrap(),
        "--out",
        o,
    ]);
    assert!(err.contains("tau_s"), "{err}");
    // Output folder that cannot be created: under a regular file (the input).
    let blocked = format!("{i}/dir/e.csv");
    let err = run_err(&["estimate", "--input", i, "--estimator", "pi-slerp", "--out", &blocked]);
    assert!(err.contains(&blocked) && err.contains("--out: cannot create its folder"), "{err}");
}

#[test]
fn config_file_sets_parameters() {
    let dir = tempfile::tempdir().unwrap();
    let input = write_stream(dir.path(), |_, _| {});
    let cfg = dir.path().join("p.toml");
    std::fs::write(&cfg, "[estimator]\ntau_s = 2.0\nconstruction = \"field-first\"\n").unwrap();
    let out = dir.path().join("e.csv");
    let stdout = run_ok(&[
        "estimate",
        "--input",
        input.to_str().unwrap(),
        "--estimator",
        "pi-slerp",
        "--config",
        cfg.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--init-from-truth",
    ]);
    assert!(stdout.starts_with("pi-slerp: 3000 samples, 0 rejected"), "{stdout}");
}

/// Adds position columns (Sao Carlos) to a stream written by `write_stream`.
fn with_positions(path: &Path) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut out = String::new();
    for (i, line) in text.lines().enumerate() {
        out.push_str(line);
        out.push_str(if i == 0 { ",lat_deg,lon_deg,alt_m\n" } else { ",-22.0,-47.9,850\n" });
    }
    std::fs::write(path, out).unwrap();
}

#[test]
fn reference_field_from_positions_and_date_or_config() {
    let dir = tempfile::tempdir().unwrap();
    let input = write_stream(dir.path(), |_, _| {});
    let (i, out) = (input.to_str().unwrap().to_string(), dir.path().join("e.csv"));
    let o = out.to_str().unwrap();
    // --date without positions: one clear line.
    let err =
        run_err(&["estimate", "--input", &i, "--estimator", "pi-slerp", "--out", o, "--date", "2013-07-01"]);
    assert!(err.contains("lat_deg"), "{err}");
    // Position and date from the config.
    let cfg = dir.path().join("f.toml");
    std::fs::write(&cfg, "[field]\nlat_deg = -22.0\nlon_deg = -47.9\nalt_m = 850.0\ndate = 2013.5\n")
        .unwrap();
    run_ok(&[
        "estimate",
        "--input",
        &i,
        "--estimator",
        "mahony",
        "--config",
        cfg.to_str().unwrap(),
        "--out",
        o,
    ]);
    std::fs::write(&cfg, "[field]\nlat_deg = -22.0\n").unwrap();
    let err = run_err(&[
        "estimate",
        "--input",
        &i,
        "--estimator",
        "mahony",
        "--config",
        cfg.to_str().unwrap(),
        "--out",
        o,
    ]);
    assert!(err.contains("[field]"), "{err}");
    // Positions in the stream and --date; a date outside IGRF-14 is an error.
    with_positions(&input);
    run_ok(&["estimate", "--input", &i, "--estimator", "pi-slerp", "--out", o, "--date", "2013.5"]);
    let err =
        run_err(&["estimate", "--input", &i, "--estimator", "pi-slerp", "--out", o, "--date", "1850-01-01"]);
    assert!(err.contains("1850") || err.contains("range"), "{err}");
    let err = run_err(&["estimate", "--input", &i, "--estimator", "pi-slerp", "--out", o, "--date", "July"]);
    assert!(err.contains("July"), "{err}");
}
