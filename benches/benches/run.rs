//! pislerp-harness: the default run's flight, sensors and estimators, in simulated seconds per
//! wall second.
//!
//! The built-in paper config (`configs/paper.toml`: seven estimators) with its flight cut to the
//! first 300 s (18,000 samples): `run/paper_300s_while_flying` runs the estimators on each piece of
//! the stream as it is flown (`pislerp run`'s way, `pislerp_harness::run_while_flying`),
//! `run/paper_300s_fly_then_estimate` flies first and then runs the seven estimators in parallel
//! over the whole stream (the way before). Outputs (CSVs, plots) are not part of it. Throughput
//! ("elem/s") is simulated seconds per wall second.

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use pislerp_estimator::Initialisation;
use pislerp_harness::scenario::load_config;
use pislerp_harness::{run_estimator, run_while_flying};
use rayon::prelude::*;

const FLIGHT_S: f64 = 300.0;

fn bench_run(c: &mut Criterion) {
    let mut cfg = load_config(None).expect("built-in config");
    cfg.config.flight.duration_s = Some(FLIGHT_S);
    let specs = cfg.config.estimators.clone();
    let mut g = c.benchmark_group("run");
    g.measurement_time(Duration::from_secs(5)).warm_up_time(Duration::from_secs(1)).sample_size(10);
    g.throughput(Throughput::Elements(FLIGHT_S as u64));
    g.bench_function("paper_300s_while_flying", |b| {
        b.iter(|| run_while_flying(black_box(&cfg), 0, &specs, true).expect("runs").runs.len())
    });
    g.bench_function("paper_300s_fly_then_estimate", |b| {
        b.iter(|| {
            let s = black_box(&cfg).scenario(0).expect("flies");
            let init = Initialisation::Given(s.truth[0].q_body_to_ned);
            let runs: Vec<_> = specs
                .par_iter()
                .map(|spec| run_estimator(spec, &s.rows, &s.mag_ref_ned_nt, init).expect("runs"))
                .collect();
            runs.len()
        })
    });
    g.finish();
}

criterion_group!(benches, bench_run);
criterion_main!(benches);
