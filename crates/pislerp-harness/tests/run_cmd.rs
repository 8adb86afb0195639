//! End-to-end tests of `pislerp run` and `pislerp simulate` on the 60 s smoke flight, and of
//! their error paths.

use std::path::Path;

mod common;
use common::{one_error_line, pislerp, repo};

#[test]
fn run_smoke_writes_every_output() {
    let dir = tempfile::tempdir().unwrap();
    let out = pislerp().args(["run", &repo("configs/smoke.toml"), "--out"]).arg(dir.path()).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let stdout = String::from_utf8_lossy(&out.stdout);
    for name in ["gyro-only", "pi-slerp", "pi-slerp-paper", "mahony", "madgwick"] {
        assert!(stdout.contains(name), "{stdout}");
        let csv = std::fs::read_to_string(dir.path().join(format!("estimates_{name}.csv"))).unwrap();
        assert_eq!(csv.lines().count(), 3601, "{name}");
    }
    for png in [
        "error_yaw.png",
        "error_pitch.png",
        "error_roll.png",
        "error_total.png",
        "track.png",
        "error_histogram.png",
    ] {
        let bytes = std::fs::read(dir.path().join(png)).unwrap();
        assert!(bytes.starts_with(b"\x89PNG") && bytes.len() > 5_000, "{png}");
    }
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("summary.json")).unwrap()).unwrap();
    assert_eq!(s["samples"], 3600);
    // summary.json, written last, lists every other file of the run with its size.
    let files = s["files"].as_array().unwrap();
    assert_eq!(files.len(), 11);
    for f in files {
        let path = dir.path().join(f["name"].as_str().unwrap());
        assert_eq!(f["bytes"], std::fs::metadata(&path).unwrap().len(), "{f}");
    }
    let e = &s["estimators"]["pi-slerp"];
    for axis in ["roll", "pitch", "yaw", "total"] {
        assert!(e["rmse_deg"][axis].as_f64().unwrap().is_finite());
        assert!(e["max_abs_deg"][axis].as_f64().unwrap() >= e["rmse_deg"][axis].as_f64().unwrap());
    }
    assert_eq!(e["rejected_samples"], 0);
    // No temp files left behind.
    assert!(
        std::fs::read_dir(dir.path()).unwrap().all(|f| !f
            .unwrap()
            .file_name()
            .to_string_lossy()
            .starts_with('.'))
    );
}

#[test]
fn run_is_deterministic() {
    let (a, b) = (tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap());
    for d in [a.path(), b.path()] {
        let cfg = d.join("c.toml");
        std::fs::write(&cfg, "[flight]\nplan = \"smoke\"\nduration_s = 10.0\n[sensors]\nprofile = \"paper-table1\"\nseed = 3\n[output]\nplots = false\n").unwrap();
        assert!(pislerp().args(["run"]).arg(&cfg).arg("--out").arg(d).output().unwrap().status.success());
    }
    let read = |d: &Path| std::fs::read_to_string(d.join("estimates_pi-slerp.csv")).unwrap();
    assert_eq!(read(a.path()), read(b.path()));
}

#[test]
fn monte_carlo_reports_the_spread() {
    let d = tempfile::tempdir().unwrap();
    let cfg = d.path().join("c.toml");
    std::fs::write(
        &cfg,
        "[flight]\nplan = \"smoke\"\nduration_s = 10.0\n[sensors]\nprofile = \"paper-table1\"\nseed = 3\n[output]\nplots = false\nestimates_csv = false\n[run]\nruns = 3\n",
    )
    .unwrap();
    let out = pislerp().args(["run"]).arg(&cfg).arg("--out").arg(d.path()).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.path().join("summary.json")).unwrap()).unwrap();
    let e = &s["estimators"]["gyro-only"];
    assert_eq!(e["runs"], 3);
    assert!(e["rmse_deg_std"]["total"].as_f64().unwrap() > 0.0, "different seeds give different runs");
}

#[test]
fn simulate_writes_a_stream_that_estimate_reads() {
    let d = tempfile::tempdir().unwrap();
    let stream = d.path().join("s.csv");
    let out =
        pislerp().args(["simulate", &repo("configs/smoke.toml"), "--out"]).arg(&stream).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = std::fs::read_to_string(&stream).unwrap();
    let header = text.lines().next().unwrap();
    for col in [
        "t_s",
        "gyr_x_rad_s",
        "mag_z_nt",
        "airspeed_m_s",
        "lat_deg",
        "true_qw",
        "true_vel_n_m_s",
        "true_vel_d_m_s",
    ] {
        assert!(header.split(',').any(|c| c == col), "{col} in {header}");
    }
    assert_eq!(text.lines().count(), 3601);
    let est = d.path().join("e.csv");
    let o = pislerp()
        .args(["estimate", "--input"])
        .arg(&stream)
        .args(["--estimator", "pi-slerp", "--out"])
        .arg(&est)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

#[test]
fn stationary_table1_config_simulates() {
    let d = tempfile::tempdir().unwrap();
    let stream = d.path().join("s.csv");
    let cfg = d.path().join("short.toml");
    let text = std::fs::read_to_string(repo("configs/stationary-table1.toml"))
        .unwrap()
        .replace("duration_s = 600.0", "duration_s = 5.0");
    std::fs::write(&cfg, text).unwrap();
    let out = pislerp().arg("simulate").arg(&cfg).arg("--out").arg(&stream).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert_eq!(std::fs::read_to_string(&stream).unwrap().lines().count(), 301);
}

#[test]
fn config_errors_name_file_and_key() {
    let d = tempfile::tempdir().unwrap();
    let cfg = d.path().join("bad.toml");
    let cases = [
        ("[flight]\nplan = \"smoke\"\nspeed = 3\n[sensors]\nprofile = \"ideal\"\nseed = 1\n", "speed"),
        ("[flight]\nplan = \"moon\"\n[sensors]\nprofile = \"ideal\"\nseed = 1\n", "moon"),
        ("[flight]\nplan = \"smoke\"\n[sensors]\nprofile = \"nope\"\nseed = 1\n", "nope"),
        (
            "[flight]\nplan = \"smoke\"\n[sensors]\nprofile = \"ideal\"\nseed = 1\n[[estimators]]\nname = \"pi-slerp\"\ntau_s = -1.0\n",
            "tau_s",
        ),
        (
            "[flight]\nplan = \"smoke\"\n[sensors]\nprofile = \"ideal\"\nseed = 1\n[field]\nmodel = \"wmm1990\"\n",
            "wmm1990",
        ),
        ("[flight]\nplan = \"smoke\"\ndate = 1850.0\n[sensors]\nprofile = \"ideal\"\nseed = 1\n", "1850"),
        ("[flight]\nplan = \"smoke\"\n[sensors]\nprofile = \"ideal\"\nseed = 1\n[run]\nruns = 0\n", "runs"),
        ("[flight\nplan = 1", "bad.toml"),
    ];
    for (text, needle) in cases {
        std::fs::write(&cfg, text).unwrap();
        let out = pislerp().arg("run").arg(&cfg).arg("--out").arg(d.path().join("o")).output().unwrap();
        let err = one_error_line(&out);
        assert!(err.contains("bad.toml") || needle == "nope", "{err}");
        assert!(err.contains(needle), "{needle} in {err}");
    }
    let out = pislerp().args(["run", "/nonexistent/c.toml"]).output().unwrap();
    assert!(one_error_line(&out).contains("/nonexistent/c.toml"));
}

#[test]
fn help_documents_every_command() {
    for cmd in ["run", "simulate", "estimate", "field", "broad"] {
        let out = pislerp().args([cmd, "--help"]).output().unwrap();
        assert!(out.status.success(), "{cmd}");
        assert!(!out.stdout.is_empty());
    }
    let out = pislerp().arg("--version").output().unwrap();
    assert!(String::from_utf8_lossy(&out.stdout).starts_with("pislerp "));
    let out = pislerp().arg("frobnicate").output().unwrap();
    assert!(one_error_line(&out).contains("frobnicate"));
}
