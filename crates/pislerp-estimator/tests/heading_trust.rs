//! The heading's trust in a given start (`PiSlerpParams::heading_trust`): a magnetometer whose
//! heading is off by a degree, against a Table 1 gyro from the true start.

mod common;

use common::{coordinated_turn, stationary, turn_start};
use glam::{DQuat, DVec3};
use pislerp_estimator::{
    AttitudeEstimator, Gains, HeadingTrust, Initialisation, PiSlerp, PiSlerpParams, Sample,
};

/// Twenty minutes of straight and level flight with Table 1's gyro bias (1.2e-4 deg/s per axis)
/// and a magnetometer turned by 0.4 deg about the body's vertical (within the trust's 0.5 deg), the offset estimates off (so the
/// magnetometer's heading is 0.4 deg off throughout).
fn calm_flight() -> Vec<(Sample<f64>, DQuat)> {
    let bias = DVec3::splat(1.2e-4f64.to_radians());
    let turn = DQuat::from_rotation_z(0.4f64.to_radians());
    coordinated_turn(0.0, 25.0, 1200.0, 60.0, bias)
        .into_iter()
        .map(|(mut s, q)| {
            s.mag_nt = s.mag_nt.map(|m| turn * m);
            (s, q)
        })
        .collect()
}

fn params(trust: bool) -> PiSlerpParams {
    let p = PiSlerpParams {
        mag_bias_tau_s: None,
        mag_calibration: None,
        hard_iron: None,
        ..PiSlerpParams::default()
    };
    if trust { p } else { PiSlerpParams { heading_trust: None, ..p } }
}

/// The heading error, deg, at the end of `samples`.
fn final_heading_error_deg(
    params: PiSlerpParams,
    start: Initialisation<DQuat>,
    samples: &[(Sample<f64>, DQuat)],
) -> f64 {
    let mut f = PiSlerp::<f64>::new(params, 1.0 / 60.0, start).unwrap();
    for (s, _) in samples {
        f.update(s);
    }
    let e = f.attitude() * samples.last().unwrap().1.conjugate();
    (2.0 * e.z.atan2(e.w)).to_degrees().abs()
}

/// From the true start the gyro's heading is better than the magnetometer's for the whole 20
/// minutes: with the trust the heading error at the end is 0.072 deg (measured), without it the
/// correction has taken 0.473 deg, the magnetometer's error (the test asks for below 0.15 and
/// above 0.35).
#[test]
fn a_given_start_keeps_the_gyro_heading_in_calm_flight() {
    let samples = calm_flight();
    let start = Initialisation::Given(turn_start(0.0));
    let with = final_heading_error_deg(params(true), start, &samples);
    let without = final_heading_error_deg(params(false), start, &samples);
    eprintln!("heading error after 20 min: {with:.3} deg with the trust, {without:.3} without");
    assert!(with < 0.15, "{with} deg with the trust");
    assert!(without > 0.35, "{without} deg without it");
}

/// From a first-sample start the heading came from the magnetometer: the trust changes nothing,
/// bit for bit.
#[test]
fn a_first_sample_start_is_not_trusted() {
    let samples = calm_flight();
    let mut a = PiSlerp::<f64>::new(params(true), 1.0 / 60.0, Initialisation::FirstSample).unwrap();
    let mut b = PiSlerp::<f64>::new(params(false), 1.0 / 60.0, Initialisation::FirstSample).unwrap();
    for (s, _) in &samples[..6000] {
        a.update(s);
        b.update(s);
        assert_eq!(a.attitude(), b.attitude());
    }
}

/// A gyro bias far above the model's (about 1 deg/s per axis, Table 1's is 1.2e-4) makes an
/// error the model cannot explain: the trust follows the error (the floor `e^2 - m^2`), the
/// heading integral learns the bias (within 3 %, measured), and the heading error ends at about
/// the magnetometer's `m` = 0.5 deg (0.52 deg worst in the last minute, measured; the test asks
/// for below 0.6): below that the trust holds the correction, as it should for a given start.
#[test]
fn a_bias_far_above_the_model_is_still_learnt() {
    let q0 = DQuat::from_rotation_z(0.4) * DQuat::from_rotation_y(0.1);
    let bias = DVec3::new(0.01, -0.02, 0.005);
    let samples = stationary(q0, 600.0, 60.0, bias);
    let params = PiSlerpParams {
        gains: Gains::TimeConstants { tau_s: 5.0, bias_tau_s: 60.0 },
        rest: None,
        acc_bias_tau_s: None,
        mag_bias_tau_s: None,
        mag_calibration: None,
        rate_gain_ref_deg_s: None,
        ..PiSlerpParams::default()
    };
    assert!(params.heading_trust.is_some());
    let mut f = PiSlerp::<f64>::new(params, 1.0 / 60.0, Initialisation::Given(q0)).unwrap();
    let mut worst_late_deg = 0.0f64;
    for (k, (s, q)) in samples.iter().enumerate() {
        f.update(s);
        if k >= samples.len() - 3600 {
            worst_late_deg = worst_late_deg.max(f.attitude().angle_between(*q).to_degrees());
        }
    }
    let b = f.gyro_bias_rad_s();
    eprintln!("bias {b:?}, worst error in the last minute {worst_late_deg:.3} deg");
    assert!((b - bias).length() < 0.05 * bias.length(), "{b:?}");
    assert!(worst_late_deg < 0.6, "{worst_late_deg} deg");
}

/// The trust's parameters are checked when the filter is built, each by its name (zero is a
/// valid gyro error; the magnetometer's error must be above zero, or the factor is 0 / 0).
#[test]
fn invalid_trust_parameters_are_refused() {
    let with = |t: HeadingTrust| PiSlerpParams { heading_trust: Some(t), ..PiSlerpParams::default() };
    let d = HeadingTrust::default();
    for (params, name) in [
        (with(HeadingTrust { gyro_noise_deg_sqrt_s: -0.1, ..d }), "heading_trust.gyro_noise_deg_sqrt_s"),
        (with(HeadingTrust { gyro_bias_deg_s: f64::NAN, ..d }), "heading_trust.gyro_bias_deg_s"),
        (with(HeadingTrust { gyro_scale_error: f64::INFINITY, ..d }), "heading_trust.gyro_scale_error"),
        (with(HeadingTrust { mag_heading_error_deg: 0.0, ..d }), "heading_trust.mag_heading_error_deg"),
    ] {
        let err = PiSlerp::<f64>::new(params, 0.01, Initialisation::FirstSample).unwrap_err();
        assert_eq!(err.name, name);
    }
    let zero_gyro =
        HeadingTrust { gyro_noise_deg_sqrt_s: 0.0, gyro_bias_deg_s: 0.0, gyro_scale_error: 0.0, ..d };
    assert!(PiSlerp::<f64>::new(with(zero_gyro), 0.01, Initialisation::FirstSample).is_ok());
}
