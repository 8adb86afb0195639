//! `pislerp ... | head`: a standard output closed before the command prints ends the process
//! quietly (status 141, nothing on standard error), not with a panic.

mod common;

use std::process::Stdio;

use common::{pislerp, repo};

#[test]
fn a_closed_stdout_ends_the_run_quietly() {
    let dir = tempfile::tempdir().unwrap();
    let mut child = pislerp()
        .args(["run", &repo("configs/smoke.toml"), "--out"])
        .arg(dir.path())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // The reading end closed before the run (a simulated flight) prints its first line.
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert_eq!(out.status.code(), Some(141), "{stderr}");
}
