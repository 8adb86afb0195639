//! pislerp-sensors: one full 9-axis sample with every error term on (target < 60 ns), the slow bias
//! terms (random walk, Gauss-Markov) at the default update interval (0.1 s) and, as a second row,
//! at interval 0 (every sample, the model before the interval existed).
//!
//! `cargo bench -p pislerp-benches --bench sensors`

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use pislerp_sensors::{SensorModel, SensorProfile};

#[path = "common/sensors_profile.rs"]
mod sensors_profile;
use sensors_profile::{EVERY_TERM, profile_without, truths};

fn bench_sensors(c: &mut Criterion) {
    let profile = SensorProfile::from_toml_str(EVERY_TERM, "bench").expect("bench profile");
    let mut model = SensorModel::new(&profile, 42, 100.0).expect("bench model");
    let inputs = truths(1024);
    let mut i = 0usize;
    let mut group = c.benchmark_group("sensors");
    group.measurement_time(Duration::from_secs(3)).warm_up_time(Duration::from_secs(1));
    group.bench_function("measure_9axis_every_term", |b| {
        b.iter(|| {
            i = (i + 1) & 1023;
            black_box(model.measure(black_box(&inputs[i])))
        })
    });
    // The same with the slow terms updated every sample (`drift_update_interval_s = 0`).
    let mut every_sample = profile.clone();
    every_sample.drift_update_interval_s = Some(0.0);
    let mut m0 = SensorModel::new(&every_sample, 42, 100.0).expect("interval-0 model");
    group.bench_function("measure_9axis_every_term_interval_0", |b| {
        b.iter(|| {
            i = (i + 1) & 1023;
            black_box(m0.measure(black_box(&inputs[i])))
        })
    });
    // Breakdown: the same profile with some terms removed (their lines dropped from the TOML).
    for (name, drop) in [
        ("without_random_terms", &["noise_density", "noise_std", "bias_rw", "bias_gm", "turn_on"][..]),
        ("without_random_walk_and_gauss_markov", &["bias_rw", "bias_gm"][..]),
        ("without_quantisation_and_saturation", &["lsb", "range"][..]),
    ] {
        let p = SensorProfile::from_toml_str(&profile_without(drop), name).expect("breakdown profile");
        let mut m = SensorModel::new(&p, 42, 100.0).expect("breakdown model");
        group.bench_function(name, |b| {
            b.iter(|| {
                i = (i + 1) & 1023;
                black_box(m.measure(black_box(&inputs[i])))
            })
        });
    }
    group.finish();
}

/// The floor of the full sample: with every term on, a sample needs 27 standard-normal draws
/// (white noise, random walk and Gauss-Markov, 3 axes, 3 sensors), each from a ChaCha8 stream: the
/// crate's 32-bit ziggurat uses one `u32` word per draw (`ziggurat32_fill_x27`; `chacha8_u32_x27` is
/// the generator alone, one call per word; `chacha8_read_64_words` one read as `NormalStream` makes
/// it, 27/64 of which a sample uses); `rand_distr`'s `StandardNormal` (the sampler before) one `u64`.
fn bench_floor(c: &mut Criterion) {
    use pislerp_sensors::{NormalStream, SensorKind, Stream, stream_rng};
    use rand_distr::Distribution;
    let mut rng = stream_rng(1, SensorKind::Gyroscope, Stream::WhiteNoise);
    let mut normals = NormalStream::new(1, SensorKind::Gyroscope, Stream::WhiteNoise);
    let mut group = c.benchmark_group("sensors_floor");
    group.measurement_time(Duration::from_secs(3)).warm_up_time(Duration::from_secs(1));
    group.bench_function("chacha8_u32_x27", |b| {
        b.iter(|| {
            let mut s = 0u32;
            for _ in 0..27 {
                s = s.wrapping_add(rand::Rng::next_u32(&mut rng));
            }
            black_box(s)
        })
    });
    // What `NormalStream` asks of ChaCha8: one read of 64 words (256 bytes, one `rand_chacha`
    // refill of 4 blocks); a full sample uses 27/64 of a read.
    let mut reads = stream_rng(1, SensorKind::Gyroscope, Stream::GaussMarkov);
    group.bench_function("chacha8_read_64_words", |b| {
        let mut bytes = [0u8; 256];
        b.iter(|| {
            rand::Rng::fill_bytes(&mut reads, black_box(&mut bytes));
            black_box(bytes[255])
        })
    });
    group.bench_function("ziggurat32_fill_x27", |b| {
        let mut out = [0.0; 27];
        b.iter(|| {
            normals.fill(black_box(&mut out));
            black_box(out[26])
        })
    });
    group.bench_function("rand_distr_standard_normal_x27", |b| {
        b.iter(|| {
            let mut s = 0.0;
            for _ in 0..27 {
                let x: f64 = rand_distr::StandardNormal.sample(&mut rng);
                s += x;
            }
            black_box(s)
        })
    });
    group.finish();
}

criterion_group!(benches, bench_sensors, bench_floor);
criterion_main!(benches);
