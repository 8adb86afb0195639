//! pislerp-flight: simulated seconds per wall second.
//!
//! `flight/smoke_60s` flies the built-in 60 s smoke plan (light turbulence, turns, a climbing
//! turn) at the default 60 Hz output / 240 Hz integration; criterion's throughput is in simulated
//! seconds per second ("elem/s"). `flight/paper_300s` flies the first 300 s of the built-in paper
//! plan (the default run's flight: moderate turbulence, climb and turns); the 50-minute paper
//! flight takes about 3000 / throughput seconds.

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use pislerp_flight::{FlightPlan, simulate};

fn bench_flight(c: &mut Criterion) {
    let plan = FlightPlan::builtin("smoke").expect("built-in plan");
    let mut g = c.benchmark_group("flight");
    g.measurement_time(Duration::from_secs(3)).warm_up_time(Duration::from_secs(1)).sample_size(20);
    g.throughput(Throughput::Elements(60));
    g.bench_function("smoke_60s", |b| b.iter(|| simulate(black_box(&plan)).expect("flyable")));
    let mut paper = FlightPlan::builtin("paper").expect("built-in plan");
    paper.duration_s = Some(300.0);
    g.throughput(Throughput::Elements(300));
    g.bench_function("paper_300s", |b| b.iter(|| simulate(black_box(&paper)).expect("flyable")));
    g.finish();
}

criterion_group!(benches, bench_flight);
criterion_main!(benches);
