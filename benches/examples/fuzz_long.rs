//! The long fuzz: 1e8 fuzzed samples (`pislerp_benches::fuzz`) split evenly over every estimator
//! in f32 and f64, each run without a reset from a first-sample start; prints per estimator the
//! steps, rejected samples, bad attitudes and missed rejections (the last two must be 0). Off the
//! test suite; the proptest fuzz of `pislerp-estimator` runs in `cargo test`.
//!
//! Usage: `cargo run --release -p pislerp-benches --example fuzz_long [TOTAL_SAMPLES]`.

use std::process::ExitCode;

use pislerp_benches::fuzz::{FuzzReport, run_fuzz};
use pislerp_benches::ours::our_estimators;
use pislerp_estimator::Initialisation;

fn main() -> ExitCode {
    let total = match std::env::args().nth(1).map(|a| a.parse::<f64>()) {
        None => 1e8,
        Some(Ok(n)) if (1.0..=1e11).contains(&n) => n,
        Some(_) => {
            eprintln!("fuzz_long: TOTAL_SAMPLES: expected a number in [1, 1e11]");
            return ExitCode::from(2);
        }
    };
    let f32s = our_estimators::<f32>(0.01, Initialisation::FirstSample);
    let f64s = our_estimators::<f64>(0.01, Initialisation::FirstSample);
    let per = (total / (f32s.len() + f64s.len()) as f64).ceil() as u64;
    println!("fuzz: {per} samples through each of {} estimator builds", f32s.len() + f64s.len());
    let started = std::time::Instant::now();
    let mut failed = false;
    let mut print = |name: &str, real: &str, r: FuzzReport| {
        failed |= r.bad_attitudes > 0 || r.missed_rejections > 0;
        println!(
            "{name:<17} {real}: {} steps, {} rejected, {} bad attitudes, {} missed rejections",
            r.steps, r.rejected, r.bad_attitudes, r.missed_rejections
        );
    };
    for (seed, (name, mut e)) in f32s.into_iter().enumerate() {
        print(name, "f32", run_fuzz(e.as_mut(), per, 0xF022_0000 + seed as u64));
    }
    for (seed, (name, mut e)) in f64s.into_iter().enumerate() {
        print(name, "f64", run_fuzz(e.as_mut(), per, 0xF064_0000 + seed as u64));
    }
    println!("{:.0} s", started.elapsed().as_secs_f64());
    if failed {
        eprintln!("fuzz_long: a bad attitude or a missed rejection");
        return ExitCode::FAILURE;
    }
    ExitCode::SUCCESS
}
