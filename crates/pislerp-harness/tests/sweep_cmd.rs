//! End-to-end tests of `pislerp sweep` on the BROAD excerpt in `fixtures/` and the 60 s smoke
//! flight (`configs/smoke.toml`), and of its error paths.

use std::path::{Path, PathBuf};
use std::process::Output;

mod common;
use common::{one_error_line, pislerp};

fn repo(path: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../").join(path)
}

const EXCERPT: &str = "01_undisturbed_slow_rotation_A_excerpt";

/// A temp dir holding `trials/` (the excerpt) and the grid file `grid.toml` with `text`.
fn setup(text: &str) -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let trials = dir.path().join("trials");
    std::fs::create_dir(&trials).unwrap();
    std::fs::copy(
        repo(&format!("fixtures/broad_excerpt/{EXCERPT}.mat")),
        trials.join(format!("{EXCERPT}.mat")),
    )
    .unwrap();
    let grid = dir.path().join("grid.toml");
    std::fs::write(&grid, text).unwrap();
    (dir, grid)
}

fn sweep(grid: &Path, out: &Path, extra: &[&str]) -> Output {
    pislerp().arg("sweep").arg(grid).arg("--out").arg(out).args(extra).output().unwrap()
}

fn json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

#[test]
fn trial_and_flight_grid_writes_summary_csv_and_heatmap() {
    let smoke = repo("configs/smoke.toml");
    let (dir, grid) = setup(&format!(
        "[data]\nbroad = \"trials\"\nrun_configs = [{smoke:?}]\n[estimator]\nname = \"pi-slerp\"\nbias_tau_s = 300\n[grid]\ntau_s = [5, 20]\nacc_lowpass_tau_s = {{ start = 0, stop = 4, step = 4 }}\nrest = [true, false]\n"
    ));
    let out = dir.path().join("out");
    let o = sweep(&grid, &out, &[]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(
        stdout.contains("8 parameter sets (tau_s 2 x acc_lowpass_tau_s 2 x rest 2), 16 runs"),
        "{stdout}"
    );
    assert!(stdout.contains("best common parameter set"), "{stdout}");

    let csv = std::fs::read_to_string(out.join("grid.csv")).unwrap();
    let rows: Vec<Vec<&str>> = csv.lines().map(|l| l.split(',').collect()).collect();
    assert_eq!(
        rows[0],
        [
            "tau_s",
            "acc_lowpass_tau_s",
            "rest",
            "mean_total_rmse_deg",
            &format!("{EXCERPT}_total_rmse_deg"),
            "smoke_total_rmse_deg"
        ]
    );
    assert_eq!(rows.len(), 9, "one row per parameter set");
    assert_eq!(rows[1][..3], ["5", "0", "true"]);
    assert_eq!(rows[8][..3], ["20", "4", "false"]);
    let means: Vec<f64> = rows[1..].iter().map(|r| r[3].parse().unwrap()).collect();
    for r in &rows[1..] {
        let (m, a, b): (f64, f64, f64) =
            (r[3].parse().unwrap(), r[4].parse().unwrap(), r[5].parse().unwrap());
        assert!(a.is_finite() && b.is_finite() && a > 0.0 && b > 0.0 && a < 30.0 && b < 30.0, "{r:?}");
        assert!((m - (a + b) / 2.0).abs() < 1e-9, "{r:?}");
    }
    let best = means.iter().copied().enumerate().min_by(|a, b| a.1.total_cmp(&b.1)).unwrap();

    let s = json(&out.join("summary.json"));
    assert_eq!(s["parameter_sets"], 8);
    assert_eq!(s["runs"], 16);
    let files: Vec<&str> =
        s["files"].as_array().unwrap().iter().map(|f| f["name"].as_str().unwrap()).collect();
    assert_eq!(files, ["grid.csv", "heatmap.png"]);
    assert_eq!(s["files"][0]["bytes"], std::fs::metadata(out.join("grid.csv")).unwrap().len());
    assert_eq!(s["data"]["items"], serde_json::json!([EXCERPT, "smoke"]));
    assert_eq!(s["best"]["mean_total_rmse_deg"].as_f64().unwrap(), best.1);
    let row = &rows[best.0 + 1];
    assert_eq!(s["best"]["parameters"]["tau_s"].to_string(), row[0]);
    assert_eq!(s["best"]["parameters"]["acc_lowpass_tau_s"].to_string(), row[1]);
    assert_eq!(s["best"]["parameters"]["rest"].to_string(), row[2]);
    assert_eq!(s["best"]["trials"]["smoke"].as_f64().unwrap(), row[5].parse::<f64>().unwrap());

    let png = std::fs::read(out.join("heatmap.png")).unwrap();
    assert!(png.starts_with(b"\x89PNG") && png.len() > 5_000);
    assert!(
        std::fs::read_dir(&out).unwrap().all(|f| !f.unwrap().file_name().to_string_lossy().starts_with('.'))
    );
}

/// A trial's score is `pislerp broad`'s total RMSE, a flight's is `pislerp run`'s, to the bit.
#[test]
fn scores_are_those_of_broad_and_run() {
    let (dir, grid) = setup(
        "[data]\nbroad = \"trials\"\n[estimator]\nname = \"madgwick\"\n[grid]\nbeta_rad_s = [0.08, 0.2]\n",
    );
    let o = sweep(&grid, &dir.path().join("s"), &[]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let b = pislerp()
        .arg("broad")
        .arg(dir.path().join("trials"))
        .args(["--estimator", "madgwick", "--out"])
        .arg(dir.path().join("b.json"))
        .output()
        .unwrap();
    assert!(b.status.success());
    let broad = json(&dir.path().join("b.json"))["estimators"]["madgwick"]["mean"]["total_rmse_deg"]
        .as_f64()
        .unwrap();
    let s = json(&dir.path().join("s/summary.json"));
    let csv = std::fs::read_to_string(dir.path().join("s/grid.csv")).unwrap();
    let first: f64 = csv.lines().nth(1).unwrap().split(',').nth(1).unwrap().parse().unwrap();
    assert_eq!(first, broad, "beta 0.08 is madgwick's default");
    assert!(s["best"]["mean_total_rmse_deg"].as_f64().unwrap() <= broad);

    let smoke = repo("configs/smoke.toml");
    std::fs::write(
        &grid,
        format!(
            "[data]\nrun_configs = [{smoke:?}]\n[estimator]\nname = \"pi-slerp\"\n[grid]\ntau_s = [300]\n"
        ),
    )
    .unwrap();
    let o = sweep(&grid, &dir.path().join("f"), &[]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let r = pislerp().arg("run").arg(&smoke).arg("--out").arg(dir.path().join("r")).output().unwrap();
    assert!(r.status.success());
    let run = json(&dir.path().join("r/summary.json"))["estimators"]["pi-slerp"]["rmse_deg"]["total"]
        .as_f64()
        .unwrap();
    let s = json(&dir.path().join("f/summary.json"));
    assert_eq!(s["best"]["trials"]["smoke"].as_f64().unwrap(), run, "tau_s 300 is pi-slerp's default");
}

#[test]
fn run_limit_and_broad_override() {
    let (dir, grid) = setup(
        "[data]\nbroad = \"trials\"\n[estimator]\nname = \"mahony\"\n[grid]\nkp_per_s = [0.5, 1]\nki_per_s2 = [0, 0.01]\n",
    );
    let err = one_error_line(&sweep(&grid, &dir.path().join("o"), &["--max-runs", "3"]));
    assert!(
        err.contains("2 x 2 = 4 parameter sets x 1 trials/flights = 4 runs, more than --max-runs 3"),
        "{err}"
    );
    assert!(!dir.path().join("o").exists(), "nothing written");
    assert!(sweep(&grid, &dir.path().join("o"), &["--max-runs", "4"]).status.success());
    // The default limit: 1200 sets on one trial.
    std::fs::write(
        &grid,
        "[data]\nbroad = \"trials\"\n[estimator]\nname = \"madgwick\"\n[grid]\nbeta_rad_s = { start = 0.001, stop = 1.2, step = 0.001 }\n",
    )
    .unwrap();
    let err = one_error_line(&sweep(&grid, &dir.path().join("o"), &[]));
    assert!(err.contains("1200 runs, more than the default limit 1000; pass --max-runs 1200"), "{err}");
    // --broad replaces the grid's directory.
    let err = one_error_line(&sweep(&grid, &dir.path().join("o"), &["--broad", "/nonexistent/broad"]));
    assert!(err.contains("/nonexistent/broad: cannot read directory"), "{err}");
}

#[test]
fn bad_grids_are_one_clear_error() {
    let cases = [
        (
            "[data]\nbroad = \"trials\"\n[estimator]\nname = \"pi-slerp\"\n[grid]\ntau = [1, 2]\n",
            "[grid] tau: not a parameter of `pi-slerp` (valid: preset, kp, ki, tau_s, bias_tau_s,",
        ),
        (
            "[data]\nbroad = \"trials\"\n[estimator]\nname = \"madgwick\"\n[grid]\nbeta_rad_s = []\n",
            "[grid] beta_rad_s: empty list",
        ),
        (
            "[data]\nbroad = \"missing\"\n[estimator]\nname = \"madgwick\"\n[grid]\nbeta_rad_s = [0.1]\n",
            "missing: cannot read directory",
        ),
        (
            "[data]\nbroad = \"trials\"\ntrials = [\"02_nope\"]\n[estimator]\nname = \"madgwick\"\n[grid]\nbeta_rad_s = [0.1]\n",
            "[data] trials: no trial `02_nope`",
        ),
        (
            "[data]\n[estimator]\nname = \"madgwick\"\n[grid]\nbeta_rad_s = [0.1]\n",
            "[data]: nothing to score on",
        ),
        (
            "[data]\nrun_configs = [\"nope.toml\"]\n[estimator]\nname = \"madgwick\"\n[grid]\nbeta_rad_s = [0.1]\n",
            "nope.toml: cannot read",
        ),
        (
            "[data]\nbroad = \"trials\"\n[estimator]\nname = \"madgwick\"\n[grid]\nbeta_rad_s = [0.1, -1]\n",
            "parameter set beta_rad_s = -1: estimator `madgwick`",
        ),
        (
            "[data]\nbroad = \"trials\"\n[estimator]\nname = \"madgwick\"\n[grid]\nbeta_rad_s = [0.1\n",
            "grid.toml",
        ),
    ];
    for (text, needle) in cases {
        let (dir, grid) = setup(text);
        let err = one_error_line(&sweep(&grid, &dir.path().join("o"), &[]));
        assert!(err.contains(needle), "`{needle}` in {err}");
    }
    let err = one_error_line(&pislerp().args(["sweep", "/nonexistent/grid.toml"]).output().unwrap());
    assert!(err.contains("/nonexistent/grid.toml: cannot read"), "{err}");
    let help = pislerp().args(["sweep", "--help"]).output().unwrap();
    assert!(help.status.success() && String::from_utf8_lossy(&help.stdout).contains("--max-runs"));
}

#[test]
fn committed_sweep_grids_parse_and_build() {
    // The grids in configs/sweeps/ that `pislerp sweep` reads, checked without their data (the
    // BROAD trials are not in the repository): parsed and every parameter set built.
    let mut seen = 0;
    for entry in std::fs::read_dir(repo("configs/sweeps")).unwrap() {
        let path = entry.unwrap().path();
        let text = std::fs::read_to_string(&path).unwrap_or_default();
        if path.extension().is_none_or(|x| x != "toml") || !text.contains("[grid]") {
            continue;
        }
        seen += 1;
        let grid = pislerp_harness::sweep::grid::Grid::load(&path).unwrap_or_else(|e| panic!("{e}"));
        let specs = grid.specs().unwrap_or_else(|e| panic!("{e}"));
        // The run configs are in the repository; the BROAD directory holds 12 trials.
        for c in &grid.data.run_configs {
            assert!(c.is_file(), "{}: {}", path.display(), c.display());
        }
        let items = 12 * u64::from(grid.data.broad.is_some()) + grid.data.run_configs.len() as u64;
        assert!(items > 0, "{}", path.display());
        assert!(specs.len() as u64 * items <= pislerp_harness::sweep::DEFAULT_MAX_RUNS, "{}", path.display());
    }
    assert!(seen >= 3, "the pi-slerp, madgwick and mahony grids");
}
