//! Every estimator of `pislerp-estimator`, built with its default parameters from one start, by
//! the names of the command line: what the soak and the long fuzz run through.

use pislerp_estimator::{
    AttitudeEstimator, GyroOnly, Initialisation, Madgwick, Mahony, PiSlerp, PiSlerpParams,
};
use pislerp_quat::Real;

/// `gyro-only`, `pi-slerp`, `pi-slerp-consumer` (`PiSlerpParams::consumer()`), `pi-slerp-paper`
/// (`PiSlerpParams::paper(0.02, 1e-4)`), `mahony` and `madgwick`, for samples `nominal_dt_s`
/// apart, each started from `init`.
///
/// # Panics
/// If `init` is a start attitude the estimators refuse (not a finite unit quaternion).
pub fn our_estimators<R: Real>(
    nominal_dt_s: f64,
    init: Initialisation<R::Quat>,
) -> Vec<(&'static str, Box<dyn AttitudeEstimator<R>>)> {
    let refused = "the start attitude is a finite unit quaternion";
    vec![
        ("gyro-only", Box::new(GyroOnly::new(Default::default(), init).expect(refused))),
        ("pi-slerp", Box::new(PiSlerp::new(PiSlerpParams::default(), nominal_dt_s, init).expect(refused))),
        (
            "pi-slerp-consumer",
            Box::new(PiSlerp::new(PiSlerpParams::consumer(), nominal_dt_s, init).expect(refused)),
        ),
        (
            "pi-slerp-paper",
            Box::new(PiSlerp::new(PiSlerpParams::paper(0.02, 1e-4), nominal_dt_s, init).expect(refused)),
        ),
        ("mahony", Box::new(Mahony::new(Default::default(), init).expect(refused))),
        ("madgwick", Box::new(Madgwick::new(Default::default(), init).expect(refused))),
    ]
}
