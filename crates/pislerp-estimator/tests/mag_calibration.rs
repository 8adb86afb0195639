//! The magnetometer calibration (`PiSlerpParams::mag_calibration`): a reading with scale and
//! misalignment errors, whose heading error changes as the vehicle turns, against the offset
//! loop alone.

mod common;

use common::{coordinated_turn, turn_start};
use glam::{DQuat, DVec3};
use pislerp_estimator::{AttitudeEstimator, Initialisation, MagCalibration, PiSlerp, PiSlerpParams, Sample};

/// `samples` with the reading misaligned by 0.5 deg about each body axis and scaled by 0.5 %
/// (Table 1's magnetometer), no offset.
fn misaligned(samples: Vec<(Sample<f64>, DQuat)>) -> Vec<(Sample<f64>, DQuat)> {
    let tilt = DQuat::from_scaled_axis(DVec3::splat(0.5f64.to_radians()));
    samples
        .into_iter()
        .map(|(mut s, q)| {
            s.mag_nt = s.mag_nt.map(|m| tilt * m * 1.005);
            (s, q)
        })
        .collect()
}

/// The heading error, deg, between `q` and the truth `truth` (the rotation about the vertical).
fn heading_error_deg(q: DQuat, truth: DQuat) -> f64 {
    let e = q * truth.conjugate();
    (2.0 * e.z.atan2(e.w)).to_degrees()
}

/// Root mean square of the heading error over the last `last_s` seconds of `samples`.
fn heading_rmse_deg(
    params: PiSlerpParams,
    samples: &[(Sample<f64>, DQuat)],
    start: DQuat,
    last_s: f64,
) -> f64 {
    let mut f = PiSlerp::<f64>::new(params, 1.0 / 60.0, Initialisation::Given(start)).unwrap();
    let from = samples.len() - (last_s * 60.0) as usize;
    let mut sum = 0.0;
    for (i, (s, truth)) in samples.iter().enumerate() {
        f.update(s);
        if i >= from {
            sum += heading_error_deg(f.attitude(), *truth).powi(2);
        }
    }
    (sum / (samples.len() - from) as f64).sqrt()
}

/// Twenty minutes of a level turn at 25 deg of bank and 25 m/s (10.5 deg/s), a noise-free gyro
/// and a misaligned, mis-scaled magnetometer, from the true attitude: the offset loop alone
/// (`mag_calibration: None`, the control) follows the error as it turns through the body and
/// leaves 0.69 deg of heading error over the last ten minutes; the calibration fits it and
/// leaves 0.36 deg (measured; the test asks for less than 70 % of the loop's).
#[test]
fn a_misaligned_magnetometer_is_fitted_in_turns() {
    let bank = 25f64.to_radians();
    let samples = misaligned(coordinated_turn(bank, 25.0, 1200.0, 60.0, DVec3::ZERO));
    let start = turn_start(bank);
    let with = heading_rmse_deg(PiSlerpParams::default(), &samples, start, 600.0);
    let without = heading_rmse_deg(
        PiSlerpParams { mag_calibration: None, ..PiSlerpParams::default() },
        &samples,
        start,
        600.0,
    );
    eprintln!(
        "heading RMSE over the last 10 min: calibration {with:.4} deg, offset loop alone {without:.4} deg"
    );
    assert!(with < 0.7 * without, "calibration {with} deg, loop alone {without} deg");
}

/// The calibration's parameters are checked when the filter is built, each by its name.
#[test]
fn invalid_calibration_parameters_are_refused() {
    let with = |c: MagCalibration| PiSlerpParams { mag_calibration: Some(c), ..PiSlerpParams::default() };
    let d = MagCalibration::default();
    for (params, name) in [
        (with(MagCalibration { window_s: 0.0, ..d }), "mag_calibration.window_s"),
        (with(MagCalibration { matrix_prior: f64::NAN, ..d }), "mag_calibration.matrix_prior"),
        (with(MagCalibration { start_s: -1.0, ..d }), "mag_calibration.start_s"),
    ] {
        let err = PiSlerp::<f64>::new(params, 0.01, Initialisation::FirstSample).unwrap_err();
        assert_eq!(err.name, name);
    }
}
