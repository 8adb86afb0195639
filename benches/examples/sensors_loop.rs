//! One full 9-axis sample of `pislerp-sensors` (the `sensors` bench's every-term profile), for
//! instruction counts and a best-of timing that tolerates a loaded machine.
//!
//! ```sh
//! cargo build --release -p pislerp-benches --example sensors_loop
//! # instructions per sample (only `run_samples` is counted; divide by the sample count):
//! valgrind --tool=callgrind --toggle-collect='*run_samples*' target/release/examples/sensors_loop 100000
//! # best of 3000 runs of 1024 samples, ns per sample:
//! target/release/examples/sensors_loop 0
//! # the same with profile lines dropped (e.g. the random terms):
//! target/release/examples/sensors_loop 0 noise_density noise_std bias_rw bias_gm turn_on
//! # the slow bias terms at another update interval (s; 0 = every sample; default 0.1 s):
//! target/release/examples/sensors_loop 0 interval=0
//! ```

use std::hint::black_box;
use std::time::Instant;

use pislerp_sensors::{SensorModel, SensorProfile, TrueSensors};

#[path = "../benches/common/sensors_profile.rs"]
mod sensors_profile;

/// `n` samples over the 1024 seeded inputs, as the bench loops them.
#[inline(never)]
fn run_samples(model: &mut SensorModel, inputs: &[TrueSensors], n: usize) {
    for i in 0..n {
        black_box(model.measure(black_box(&inputs[i & 1023])));
    }
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let n: usize = args.first().and_then(|a| a.parse().ok()).expect("usage: sensors_loop N [DROP...]");
    let interval = args[1..].iter().find_map(|a| a.strip_prefix("interval=")).map(|v| {
        let v: f64 = v.parse().expect("interval=SECONDS");
        v
    });
    let drop: Vec<&str> =
        args[1..].iter().map(String::as_str).filter(|a| !a.starts_with("interval=")).collect();
    let mut profile = SensorProfile::from_toml_str(&sensors_profile::profile_without(&drop), "sensors_loop")
        .expect("profile");
    profile.drift_update_interval_s = interval;
    let mut model = SensorModel::new(&profile, 42, 100.0).expect("model");
    let inputs = sensors_profile::truths(1024);
    if n > 0 {
        run_samples(&mut model, &inputs, n);
        return;
    }
    let mut best = f64::INFINITY;
    for _ in 0..3000 {
        let t = Instant::now();
        run_samples(&mut model, &inputs, 1024);
        best = best.min(t.elapsed().as_secs_f64() / 1024.0);
    }
    println!("best of 3000 x 1024 samples: {:.1} ns per sample", best * 1e9);
}
