//! Interrupted runs: a child `pislerp run` is killed (SIGKILL) at seeded random points while it
//! overwrites the outputs of an earlier run with a different seed. After every kill each output
//! is either the old file or the new one, whole; a `summary.json` from the new run implies that
//! every file it lists is the new one (it is written last); the temporary files a kill leaves are
//! removed by the next run, which completes the new outputs.

use std::collections::BTreeMap;
use std::path::Path;
use std::process::Stdio;
use std::time::{Duration, Instant};

mod common;
use common::pislerp;

/// Every file of a directory by name (temporary ones included), with its bytes; `summary.json`
/// without its timing fields, which differ from run to run.
fn snapshot(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| {
            let e = e.unwrap();
            let name = e.file_name().to_string_lossy().into_owned();
            let bytes = std::fs::read(e.path()).unwrap();
            let bytes = if name == "summary.json" { without_timing(&bytes) } else { bytes };
            (name, bytes)
        })
        .collect()
}

fn without_timing(json: &[u8]) -> Vec<u8> {
    let mut v: serde_json::Value = serde_json::from_slice(json).expect("summary.json is whole JSON");
    if let Some(m) = v["estimators"].as_object_mut() {
        for e in m.values_mut() {
            e.as_object_mut().map(|o| o.remove("ns_per_step"));
        }
    }
    serde_json::to_vec(&v).unwrap()
}

fn config(dir: &Path, seed: u64) -> std::path::PathBuf {
    let path = dir.join(format!("seed{seed}.toml"));
    std::fs::write(
        &path,
        format!("[flight]\nplan = \"smoke\"\n[sensors]\nprofile = \"paper-table1\"\nseed = {seed}\n"),
    )
    .unwrap();
    path
}

fn run_to_end(cfg: &Path, out: &Path) -> Duration {
    let started = Instant::now();
    let o = pislerp().arg("run").arg(cfg).arg("--out").arg(out).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    started.elapsed()
}

/// SplitMix64 step: the kill points' generator (seeded, so a failure can be replayed).
fn next(state: &mut u64) -> u64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

#[test]
fn a_killed_run_leaves_old_or_new_whole_files_and_the_next_run_cleans_up() {
    let tmp = tempfile::tempdir().unwrap();
    let (old_cfg, new_cfg) = (config(tmp.path(), 1), config(tmp.path(), 2));
    let (old_dir, new_dir, work) = (tmp.path().join("old"), tmp.path().join("new"), tmp.path().join("work"));
    run_to_end(&old_cfg, &old_dir);
    let full = run_to_end(&new_cfg, &new_dir);
    let (old, new) = (snapshot(&old_dir), snapshot(&new_dir));
    assert_eq!(old.keys().collect::<Vec<_>>(), new.keys().collect::<Vec<_>>());
    // The files the two seeds change (not the track: the flight is the same); the others must
    // simply stay whole.
    let differ: Vec<&String> = old.keys().filter(|n| old[*n] != new[*n]).collect();
    assert!(differ.len() >= 6, "the two runs must differ in the CSVs and summary.json: {differ:?}");
    let mut rng = 0x6B11_u64;
    let mut seen = (0, 0, 0); // kills leaving: all old, a mix, all new
    for _ in 0..10 {
        std::fs::create_dir_all(&work).unwrap();
        for name in old.keys() {
            std::fs::copy(old_dir.join(name), work.join(name)).unwrap();
        }
        // A point in the whole run, the writing of the outputs included (most of the time).
        let at = full.mul_f64(0.2 + 0.9 * (next(&mut rng) % 1000) as f64 / 1000.0);
        let mut child = pislerp()
            .arg("run")
            .arg(&new_cfg)
            .arg("--out")
            .arg(&work)
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap();
        std::thread::sleep(at);
        let _ = child.kill(); // SIGKILL; an error means it had finished
        child.wait().unwrap();
        let now = snapshot(&work);
        let mut n_new = 0;
        for (name, bytes) in &now {
            if name.starts_with('.') {
                continue; // a temporary file of the killed run
            }
            assert!(old.contains_key(name), "unexpected output {name}");
            let is_new = *bytes == new[name];
            assert!(
                is_new || *bytes == old[name],
                "{name} is neither the old nor the new file (killed at {at:?})"
            );
            n_new += usize::from(is_new);
        }
        for name in old.keys() {
            assert!(now.contains_key(name), "{name} vanished");
        }
        let n_new_differing = differ.iter().filter(|n| now[**n] == new[**n]).count();
        if now["summary.json"] == new["summary.json"] {
            assert_eq!(n_new, old.len(), "a new summary.json beside old files");
        }
        match n_new_differing {
            0 => seen.0 += 1,
            n if n == differ.len() => seen.2 += 1,
            _ => seen.1 += 1,
        }
        // The next run completes the new outputs and removes what the kill left.
        run_to_end(&new_cfg, &work);
        assert_eq!(snapshot(&work), new, "after the next run (killed at {at:?})");
        std::fs::remove_dir_all(&work).unwrap();
    }
    eprintln!("kills leaving all old / a mix / all new: {seen:?}");
}
