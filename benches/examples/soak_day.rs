//! The day-long soak: 24 h at 100 Hz (8.64e6 steps) in f32 of a body turning steadily with noisy
//! sensors (`pislerp_benches::soak`), through every estimator from the true start; prints the
//! largest norm error and the attitude errors of each. Off the test suite (it takes minutes);
//! `tests/soak.rs` runs the one-hour version in `cargo test`.
//!
//! Usage: `cargo run --release -p pislerp-benches --example soak_day [HOURS]` (default 24).

use std::process::ExitCode;

use pislerp_benches::ours::our_estimators;
use pislerp_benches::soak::{SoakSettings, run_soak, start_attitude};
use pislerp_estimator::Initialisation;

fn main() -> ExitCode {
    let hours = match std::env::args().nth(1).map(|a| a.parse::<f64>()) {
        None => 24.0,
        Some(Ok(h)) if h > 0.0 && h <= 24.0 * 30.0 => h,
        Some(_) => {
            eprintln!("soak_day: HOURS: expected a number of hours in (0, 720]");
            return ExitCode::from(2);
        }
    };
    let settings = SoakSettings::hours_at_100_hz(hours);
    println!("soak: {hours} h at 100 Hz, {} steps, f32", settings.steps);
    println!(
        "{:<16} {:>10} {:>8} {:>8} {:>8} {:>8} {:>8} {:>9}",
        "estimator", "max |q|-1", "x", "y", "z", "total", "max", "rejected"
    );
    println!("{:<16} {:>10} {:>35} {:>18}", "", "", "RMSE (deg)", "(deg)");
    let mut failed = false;
    let init = Initialisation::Given(start_attitude().as_quat());
    for (name, mut est) in our_estimators::<f32>(1.0 / settings.rate_hz, init) {
        let started = std::time::Instant::now();
        let r = run_soak(est.as_mut(), &settings);
        failed |= r.non_finite_steps > 0 || r.rejected_samples > 0 || r.max_norm_error >= 1e-5;
        println!(
            "{:<16} {:>10.2e} {:>8.3} {:>8.3} {:>8.3} {:>8.3} {:>8.3} {:>9}   ({:.0} s)",
            name,
            r.max_norm_error,
            r.rmse_axis_deg[0],
            r.rmse_axis_deg[1],
            r.rmse_axis_deg[2],
            r.rmse_total_deg,
            r.max_total_deg,
            r.rejected_samples,
            started.elapsed().as_secs_f64()
        );
    }
    if failed {
        eprintln!("soak_day: a non-finite attitude, a rejected sample or a norm error >= 1e-5");
        return ExitCode::FAILURE;
    }
    ExitCode::SUCCESS
}
