//! Every command's output goes into a folder it creates, with any missing parents: `--out` (and
//! `estimate --summary`) may name a file in folders that do not exist yet. A folder that cannot
//! be created (here: a path through a regular file) is one error line naming the option and the
//! folder, and nothing is computed.

use std::path::{Path, PathBuf};
use std::process::Command;

mod common;
use common::{one_error_line, pislerp, repo};

/// Runs `cmd`, asserting success, and returns its standard output.
fn succeeds(cmd: &mut Command) -> String {
    let o = cmd.output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// `dir/a/b/c/name`: three folders that do not exist.
fn nested(dir: &Path, name: &str) -> PathBuf {
    let p = dir.join("a/b/c").join(name);
    assert!(!dir.join("a").exists());
    p
}

/// `dir/plain.txt/sub/name`, under a regular file `dir/plain.txt`: a folder no one can create.
fn under_a_file(dir: &Path, name: &str) -> PathBuf {
    let file = dir.join("plain.txt");
    std::fs::write(&file, "a file, not a folder").unwrap();
    file.join("sub").join(name)
}

/// The one error line of a run whose `option` names a file under a regular file.
fn refused_folder(cmd: &mut Command, option: &str, out: &Path) {
    let err = one_error_line(&cmd.output().unwrap());
    let folder = out.parent().unwrap().display().to_string();
    assert!(err.contains(&format!("{option}: cannot create its folder {folder}")), "{err}");
}

fn simulate(out: &Path) -> Command {
    let mut c = pislerp();
    c.args(["simulate", &repo("configs/smoke.toml"), "--out"]).arg(out);
    c
}

#[test]
fn simulate_creates_the_folders_of_out() {
    let dir = tempfile::tempdir().unwrap();
    let out = nested(dir.path(), "stream.csv");
    succeeds(&mut simulate(&out));
    assert!(std::fs::read_to_string(&out).unwrap().starts_with("t_s,"));
    let blocked = under_a_file(dir.path(), "stream.csv");
    refused_folder(&mut simulate(&blocked), "--out", &blocked);
}

#[test]
fn estimate_creates_the_folders_of_out_and_summary() {
    let dir = tempfile::tempdir().unwrap();
    let stream = dir.path().join("stream.csv");
    succeeds(&mut simulate(&stream));
    let estimate = |out: &Path, summary: &Path| {
        let mut c = pislerp();
        c.args(["estimate", "--estimator", "gyro-only", "--input"]).arg(&stream);
        c.arg("--out").arg(out).arg("--summary").arg(summary);
        c
    };
    let (out, summary) = (nested(dir.path(), "estimates.csv"), dir.path().join("s/t/summary.json"));
    succeeds(&mut estimate(&out, &summary));
    assert!(out.is_file() && summary.is_file());
    let blocked = under_a_file(dir.path(), "estimates.csv");
    refused_folder(&mut estimate(&blocked, &summary), "--out", &blocked);
    let blocked_summary = dir.path().join("plain.txt/sub/summary.json");
    refused_folder(&mut estimate(&out, &blocked_summary), "--summary", &blocked_summary);
}

#[test]
fn import_ulog_creates_the_folders_of_out() {
    let dir = tempfile::tempdir().unwrap();
    let import = |out: &Path| {
        let mut c = pislerp();
        c.args(["import", "ulog", &repo("fixtures/ulog/sample.ulg"), "--out"]).arg(out);
        c
    };
    let out = nested(dir.path(), "flight.csv");
    succeeds(&mut import(&out));
    assert!(out.is_file());
    let blocked = under_a_file(dir.path(), "flight.csv");
    refused_folder(&mut import(&blocked), "--out", &blocked);
}

#[test]
fn import_csv_creates_the_folders_of_out() {
    let dir = tempfile::tempdir().unwrap();
    let log = dir.path().join("log.csv");
    let rows: String = (0..20).map(|k| format!("{},0.01,0,0,0,0,-9.8\n", f64::from(k) * 0.01)).collect();
    std::fs::write(&log, format!("t,gx,gy,gz,ax,ay,az\n{rows}")).unwrap();
    let map = dir.path().join("map.toml");
    std::fs::write(
        &map,
        "[time]\ncolumn = \"t\"\nunit = \"s\"\n[gyro]\ncolumns = [\"gx\", \"gy\", \"gz\"]\nunit = \"rad/s\"\n\
         [acc]\ncolumns = [\"ax\", \"ay\", \"az\"]\nunit = \"m/s2\"\n",
    )
    .unwrap();
    let import = |out: &Path| {
        let mut c = pislerp();
        c.args(["import", "csv"]).arg(&log).arg("--map").arg(&map).arg("--out").arg(out);
        c
    };
    let out = nested(dir.path(), "log_stream.csv");
    succeeds(&mut import(&out));
    assert!(out.is_file());
    let blocked = under_a_file(dir.path(), "log_stream.csv");
    refused_folder(&mut import(&blocked), "--out", &blocked);
}

#[test]
fn broad_creates_the_folders_of_out() {
    let dir = tempfile::tempdir().unwrap();
    let trials = dir.path().join("trials");
    std::fs::create_dir(&trials).unwrap();
    let excerpt = "01_undisturbed_slow_rotation_A_excerpt.mat";
    std::fs::copy(repo(&format!("fixtures/broad_excerpt/{excerpt}")), trials.join(excerpt)).unwrap();
    let broad = |out: &Path| {
        let mut c = pislerp();
        c.arg("broad").arg(&trials).args(["--estimator", "gyro-only", "--out"]).arg(out);
        c
    };
    let out = nested(dir.path(), "broad.json");
    succeeds(&mut broad(&out));
    assert!(out.is_file());
    let blocked = under_a_file(dir.path(), "broad.json");
    refused_folder(&mut broad(&blocked), "--out", &blocked);
}

#[test]
fn field_creates_the_folders_of_out() {
    let dir = tempfile::tempdir().unwrap();
    let points = dir.path().join("points.csv");
    std::fs::write(&points, "lat_deg,lon_deg,alt_m\n-22.0,-47.9,850\n45.0,7.5,0\n").unwrap();
    let field = |out: &Path| {
        let mut c = pislerp();
        c.args(["field", "--date", "2013.5", "--points"]).arg(&points).arg("--out").arg(out);
        c
    };
    let out = nested(dir.path(), "field.csv");
    succeeds(&mut field(&out));
    assert_eq!(std::fs::read_to_string(&out).unwrap().lines().count(), 3);
    let blocked = under_a_file(dir.path(), "field.csv");
    refused_folder(&mut field(&blocked), "--out", &blocked);
}
