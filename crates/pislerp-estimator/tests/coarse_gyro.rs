//! The coarse-gyro switch of the fixed-wing set (`PiSlerpParams::coarse_gyro`) and the heading
//! held at rest (`RestDetection::heading_at_rest` false).

mod common;

use common::{MAG_REF, coordinated_turn, readings, rms, run, stationary, turn_start};
use glam::{DQuat, DVec3};
use pislerp_estimator::{
    AttitudeEstimator, CoarseGyro, Gains, Initialisation, PiSlerp, PiSlerpParams, RestDetection, Sample,
};
use pislerp_quat::angle_between;

fn given(q: DQuat) -> Initialisation<DQuat> {
    Initialisation::Given(q)
}

/// A consumer gyro's bias (0.3 deg/s per axis) in a slow turn at 25 m/s: the bias estimate
/// crosses the switch's 0.01 deg/s within the first minute and the coarse gains take over, for
/// good. (On this synthetic turn, exact readings but for the bias, they do not do better than the
/// fixed-wing gains, 3.99 against 2.87 deg in the last minute: the gain is on the flight family's
/// consumer flights, whose scale, misalignment and hard-iron errors the slow loop lets grow,
/// `configs/sweeps/family.md`.)
#[test]
fn a_consumer_bias_switches_to_the_coarse_gains() {
    let bias = DVec3::splat(0.3f64.to_radians());
    let samples = coordinated_turn(0.3, 25.0, 600.0, 60.0, bias);
    let late_rms_deg = |params: PiSlerpParams| {
        let mut f = PiSlerp::<f64>::new(params, 1.0 / 60.0, given(turn_start(0.3))).unwrap();
        let mut switched_at_s = None;
        let errors: Vec<f64> = samples
            .iter()
            .enumerate()
            .map(|(i, (s, q))| {
                f.update(s);
                if switched_at_s.is_none() && f.state().coarse_gyro() {
                    switched_at_s = Some(i as f64 / 60.0);
                }
                angle_between(f.attitude(), *q)
            })
            .collect();
        (rms(&errors[errors.len() - 3600..]).to_degrees(), switched_at_s, f.state().coarse_gyro())
    };
    let (with, at, still_on) = late_rms_deg(PiSlerpParams::fixed_wing());
    let at = at.expect("the coarse gains never took over");
    assert!(at < 60.0, "switched after {at} s");
    assert!(still_on, "switched back");
    // The switch turned on before the magnetometer calibration's start: the loop corrected
    // throughout, exactly as without the calibration.
    let (no_calibration, _, _) =
        late_rms_deg(PiSlerpParams { mag_calibration: None, ..PiSlerpParams::fixed_wing() });
    assert_eq!(with, no_calibration);
    // The control: no switch (and no calibration, which relies on the switch to keep a
    // consumer gyro's drift out of its fit).
    let (without, never, _) = late_rms_deg(PiSlerpParams {
        coarse_gyro: None,
        mag_calibration: None,
        ..PiSlerpParams::fixed_wing()
    });
    assert_eq!(never, None);
    eprintln!("last minute: {with} deg with the switch, {without} without");
    assert!(with < 5.0 && without < 5.0, "last minute: {with} deg with the switch, {without} without");
}

/// A Table 1 gyro (1.2e-4 deg/s of bias) never crosses the threshold, so the switch changes
/// nothing: the attitude is bit for bit the one of the set without it.
#[test]
fn a_table1_bias_keeps_the_fixed_wing_gains_bit_for_bit() {
    let bias = DVec3::splat(1.221e-4f64.to_radians());
    let samples = coordinated_turn(0.3, 25.0, 300.0, 60.0, bias);
    let with = PiSlerpParams::fixed_wing();
    assert!(with.coarse_gyro.is_some());
    let without = PiSlerpParams { coarse_gyro: None, ..with };
    let mut a = PiSlerp::<f64>::new(with, 1.0 / 60.0, given(turn_start(0.3))).unwrap();
    let mut b = PiSlerp::<f64>::new(without, 1.0 / 60.0, given(turn_start(0.3))).unwrap();
    for (s, _) in &samples {
        a.update(s);
        b.update(s);
        assert!(!a.state().coarse_gyro());
        assert_eq!(a.attitude(), b.attitude());
    }
}

/// The consumer set is the fixed-wing set with the switch's gains from the start, but for its
/// heading time constant and its start speed-up.
#[test]
fn the_consumer_set_is_the_coarse_gains() {
    let c = CoarseGyro::default();
    let p = PiSlerpParams::consumer();
    assert_eq!(p.coarse_gyro, None);
    assert_eq!(p.gains, Gains::TimeConstants { tau_s: c.tau_s, bias_tau_s: c.bias_tau_s });
    assert_eq!((p.heading_tau_s, c.heading_tau_s), (Some(20.0), 10.0));
    assert_eq!((p.start_speed_up, p.start_speed_up_s), (Some(3.0), 60.0));
    assert_eq!(PiSlerpParams::fixed_wing().start_speed_up, None);
    assert_eq!(p.error_gain_ref_deg, Some(c.error_gain_ref_deg));
    assert_eq!(p.rate_gain_ref_deg_s, Some(c.rate_gain_ref_deg_s));
    assert_eq!(p.rest.map(|r| (r.tau_s, r.bias_tau_s)), Some((c.rest_tau_s, c.rest_bias_tau_s)));
    assert_eq!(p.mag_bias_turn_deg, Some(c.mag_bias_turn_deg));
    assert_eq!(p.mag_bias_from_start, c.mag_bias_from_start);
}

/// Coarse gains whose integral outruns their loop are refused, naming both keys.
#[test]
fn unstable_coarse_gains_are_refused() {
    let p = PiSlerpParams {
        coarse_gyro: Some(CoarseGyro { tau_s: 60.0, bias_tau_s: 30.0, ..CoarseGyro::default() }),
        ..PiSlerpParams::fixed_wing()
    };
    let e = PiSlerp::<f64>::new(p, 0.01, Initialisation::FirstSample).unwrap_err();
    assert!(e.to_string().contains("tau_s and bias_tau_s"), "{e}");
    for bad in [0.0, -1.0, f64::NAN] {
        let p = PiSlerpParams {
            coarse_gyro: Some(CoarseGyro { min_bias_deg_s: bad, ..CoarseGyro::default() }),
            ..PiSlerpParams::fixed_wing()
        };
        let e = PiSlerp::<f64>::new(p, 0.01, Initialisation::FirstSample).unwrap_err();
        assert_eq!(e.name, "coarse_gyro.min_bias_deg_s");
        let p = PiSlerpParams {
            coarse_gyro: Some(CoarseGyro { mag_bias_turn_deg: bad, ..CoarseGyro::default() }),
            ..PiSlerpParams::fixed_wing()
        };
        let e = PiSlerp::<f64>::new(p, 0.01, Initialisation::FirstSample).unwrap_err();
        assert_eq!(e.name, "coarse_gyro.mag_bias_turn_deg");
        let p = PiSlerpParams { mag_bias_turn_deg: Some(bad), ..PiSlerpParams::fixed_wing() };
        let e = PiSlerp::<f64>::new(p, 0.01, Initialisation::FirstSample).unwrap_err();
        assert_eq!(e.name, "mag_bias_turn_deg");
    }
}

/// Three minutes on the ground (pitot 1 m/s) with a magnetometer whose field is turned 3 deg
/// from the reference (a calibration error): the fixed-wing set holds the heading where it
/// started, while the tilt, started 2 deg off, is corrected. With the heading corrected at rest
/// the filter follows the magnetometer's error instead.
#[test]
fn the_heading_is_held_at_rest() {
    let truth = DQuat::from_rotation_z(0.4);
    let turned_field = DQuat::from_rotation_z(3f64.to_radians()) * MAG_REF;
    let (acc, _) = readings(truth, DVec3::ZERO);
    let mag = truth.conjugate() * turned_field;
    let samples: Vec<(Sample<f64>, DQuat)> = stationary(truth, 180.0, 60.0, DVec3::ZERO)
        .into_iter()
        .map(|(_, q)| {
            (
                Sample::new(1.0 / 60.0, DVec3::ZERO, acc)
                    .with_mag(mag)
                    .with_mag_reference(MAG_REF)
                    .with_airspeed(1.0),
                q,
            )
        })
        .collect();
    let start = truth * DQuat::from_rotation_x(2f64.to_radians());
    let heading_error_deg = |params: PiSlerpParams| {
        let mut f = PiSlerp::<f64>::new(params, 1.0 / 60.0, given(start)).unwrap();
        let errors = run(&mut f, &samples);
        assert!(f.status().at_rest);
        let e = f.attitude() * truth.conjugate();
        let (axis, angle) = e.to_axis_angle();
        let tilt_deg = (axis.x.hypot(axis.y) * angle).to_degrees();
        assert!(
            tilt_deg < 0.1,
            "tilt not corrected: {tilt_deg} deg (final {} rad)",
            errors[errors.len() - 1]
        );
        (axis.z * angle).to_degrees().abs()
    };
    let held = heading_error_deg(PiSlerpParams::fixed_wing());
    assert!(held < 0.05, "heading moved {held} deg at rest");
    let p = PiSlerpParams::fixed_wing();
    let corrected = PiSlerpParams { rest: p.rest.map(|r| RestDetection { heading_at_rest: true, ..r }), ..p };
    let followed = heading_error_deg(corrected);
    assert!(followed > 1.0, "with the heading corrected at rest: {followed} deg");
}
