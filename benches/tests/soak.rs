//! The one-hour soak (360,000 steps at 100 Hz in f32, `pislerp_benches::soak`) of every estimator
//! from the true start: the attitude's norm stays within 1e-5 of 1 on every step, no sample is
//! rejected, and the filters that correct with the accelerometer and magnetometer stay within a
//! bounded error (gyro-only integrates the gyro's noise and is held to its norm only). The
//! day-long version is the `soak_day` example; a short fuzz runs the long fuzz's checks.

use pislerp_benches::fuzz::run_fuzz;
use pislerp_benches::ours::our_estimators;
use pislerp_benches::soak::{SoakSettings, run_soak, start_attitude};
use pislerp_estimator::Initialisation;

#[test]
fn one_hour_soak_keeps_norm_and_error_bounded() {
    let settings = SoakSettings::hours_at_100_hz(1.0);
    let init = Initialisation::Given(start_attitude().as_quat());
    for (name, mut est) in our_estimators::<f32>(0.01, init) {
        let r = run_soak(est.as_mut(), &settings);
        assert_eq!(r.steps, 360_000);
        assert_eq!(r.non_finite_steps, 0, "{name}");
        assert_eq!(r.rejected_samples, 0, "{name}");
        assert!(r.max_norm_error < 1e-5, "{name}: norm error {}", r.max_norm_error);
        if name != "gyro-only" {
            assert!(r.rmse_total_deg < 1.0, "{name}: {r:?}");
            assert!(r.max_total_deg < 3.0, "{name}: {r:?}");
        }
    }
}

#[test]
fn short_fuzz_finds_no_bad_attitude_and_no_missed_rejection() {
    for (name, mut e) in our_estimators::<f32>(0.01, Initialisation::FirstSample) {
        let r = run_fuzz(e.as_mut(), 20_000, 0xF0);
        assert_eq!((r.bad_attitudes, r.missed_rejections), (0, 0), "{name} f32: {r:?}");
        assert!(r.rejected > 1000, "{name}: the fuzz must reach the rejection path");
    }
    for (name, mut e) in our_estimators::<f64>(0.01, Initialisation::FirstSample) {
        let r = run_fuzz(e.as_mut(), 20_000, 0xF1);
        assert_eq!((r.bad_attitudes, r.missed_rejections), (0, 0), "{name} f64: {r:?}");
    }
}
