//! The drift of `gyro-only`'s two gyro steps over a day of a noise-free constant rate.
//!
//! A body turns at the constant rate `(0.1, 0.1, 0.1)` rad/s (9.9 deg/s about `(1, 1, 1)/sqrt(3)`)
//! for 24 h, sampled at 100 Hz (8,640,000 steps), the gyro reading the exact rate; the truth is
//! `q0 exp(omega t / 2)` in closed form. `GyroOnly` in f64 integrates it with the paper's small
//! rotations (eq. 5, `GyroStep::SmallRotations`, the default) and with the exact exponential map
//! (`GyroStep::Exact`). The small rotations about x, then y, then z are not the rotation about
//! their sum: each step adds a second-order rotation `theta^2 / 2 (1, -1, 1)` (theta = 1 mrad here),
//! whose part along the axis of rotation, `theta^2 / (2 sqrt(3))` per step, adds up: 142.9 deg
//! over the day by that estimate. The printed figures
//! (`cargo test -p pislerp-benches --test gyro_step_drift -- --nocapture`) are the ones the doc of
//! `GyroStep::SmallRotations` quotes.

use glam::{DQuat, DVec3};
use pislerp_estimator::GyroStep;
use pislerp_estimator::{AttitudeEstimator, GyroOnly, GyroOnlyParams, Initialisation, Sample};

const RATE_HZ: f64 = 100.0;
const STEPS: u64 = 24 * 3600 * 100;

/// The largest and the final rotation angle (deg) between `GyroOnly` with `step` and the truth.
fn day_drift_deg(step: GyroStep) -> (f64, f64) {
    let omega = DVec3::splat(0.1);
    let q0 = DQuat::from_euler(glam::EulerRot::ZYX, 0.5, 0.2, -0.1);
    let params = GyroOnlyParams { gyro_step: step, ..GyroOnlyParams::default() };
    let mut est = GyroOnly::<f64>::new(params, Initialisation::Given(q0)).expect("valid parameters");
    let sample = Sample::new(1.0 / RATE_HZ, omega, DVec3::new(0.0, 0.0, -9.80665));
    let mut worst = 0.0f64;
    let mut last = 0.0;
    for k in 1..=STEPS {
        est.update(&sample);
        // Every simulated minute (and at the end): the error's rotation angle.
        if k % 6000 == 0 || k == STEPS {
            let truth = q0 * DQuat::from_scaled_axis(omega * (k as f64 / RATE_HZ));
            last = est.attitude().angle_between(truth).to_degrees();
            worst = worst.max(last);
        }
    }
    (worst, last)
}

#[test]
fn small_rotations_drift_about_143_deg_a_day_where_the_exact_step_stays_exact() {
    let (small_max, small_end) = day_drift_deg(GyroStep::SmallRotations);
    let (exact_max, exact_end) = day_drift_deg(GyroStep::Exact);
    println!(
        "24 h at 100 Hz, (0.1, 0.1, 0.1) rad/s: small rotations {small_end:.3} deg at the end \
         (largest {small_max:.3}), exact {exact_end:.2e} deg (largest {exact_max:.2e})"
    );
    // The second-order estimate is 142.9 deg; a changed step formula moves it far off.
    assert!((135.0..155.0).contains(&small_end), "small rotations: {small_end} deg");
    assert!(small_max < small_end + 1.0, "the drift grows with time: {small_max} >> {small_end}");
    assert!(exact_max < 1e-4, "exact step: {exact_max} deg");
}
