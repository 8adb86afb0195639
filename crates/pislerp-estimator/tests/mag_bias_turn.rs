//! The magnetometer-bias loop's heading-ambiguous part learnt per degree turned
//! (`PiSlerpParams::mag_bias_turn_deg`) and started from the start attitude
//! (`PiSlerpParams::mag_bias_from_start`), the coarse-gyro switch's magnetometer settings.

mod common;

use common::{MAG_REF, coordinated_turn, turn_start};
use glam::{DQuat, DVec3};
use pislerp_estimator::{AttitudeEstimator, Initialisation, PiSlerp, PiSlerpParams, Sample};

/// A hard iron of 2000 nT per axis, the consumer class of the flight family.
const OFFSET_NT: DVec3 = DVec3::new(2000.0, -2000.0, 2000.0);

/// `samples` with the hard iron added to every magnetometer reading.
fn with_offset(samples: Vec<(Sample<f64>, DQuat)>) -> Vec<(Sample<f64>, DQuat)> {
    samples
        .into_iter()
        .map(|(mut s, q)| {
            s.mag_nt = s.mag_nt.map(|m| m + OFFSET_NT);
            (s, q)
        })
        .collect()
}

/// The consumer gains without the sphere fit (so the loop alone meets the offset), the loop
/// learning per degree turned (`turn_deg`, `None`: per second), not started from the attitude.
fn params(turn_deg: Option<f64>) -> PiSlerpParams {
    PiSlerpParams {
        hard_iron: None,
        mag_bias_turn_deg: turn_deg,
        mag_bias_from_start: false,
        ..PiSlerpParams::consumer()
    }
}

/// The unit body direction a heading error moves the reading along, at attitude `q`.
fn heading_direction(q: DQuat) -> DVec3 {
    (q.conjugate() * DVec3::new(-MAG_REF.y, MAG_REF.x, 0.0)).normalize()
}

/// Ten minutes of straight and level flight, heading north, started 3 deg off in heading, with a
/// consumer gyro's 0.3 deg/s of yaw bias (a heading error that persists while the integral learns
/// it): the magnetometer cannot tell the offset's component along the heading-error direction
/// (at the filter's attitude) from that error. Learnt per degree turned, the loop takes 61 nT of
/// it (the turn the filter sees while its bias estimate is wrong); learnt per second (the
/// control), 637 nT of a mixture of heading error and offset.
#[test]
fn a_calm_cruise_that_never_turns_learns_no_heading_offset() {
    let bias = DVec3::new(0.0, 0.0, 0.3f64.to_radians());
    let samples = with_offset(coordinated_turn(0.0, 25.0, 600.0, 60.0, bias));
    let start = DQuat::from_rotation_z(3f64.to_radians());
    let along_nt = |turn_deg: Option<f64>| {
        let mut f = PiSlerp::<f64>::new(params(turn_deg), 1.0 / 60.0, Initialisation::Given(start)).unwrap();
        for (s, _) in &samples {
            f.update(s);
        }
        f.state().mag_bias_nt().dot(heading_direction(f.attitude()))
    };
    let held = along_nt(Some(720.0));
    assert!(held.abs() < 100.0, "learnt {held} nT along the heading direction without a turn");
    let per_second = along_nt(None);
    assert!(per_second.abs() > 500.0, "the control learnt only {per_second} nT");
}

/// A level turn at 25 deg of bank and 25 m/s (10.5 deg/s), started at the true attitude with the
/// estimate at zero: the loop learns the 2000 nT per axis within 200 nT in 206 s (6.0 turns, 3
/// times `mag_bias_turn_deg` 720), and keeps it within that from then on.
#[test]
fn a_turning_flight_finds_a_2000_nt_hard_iron() {
    let bank = 25f64.to_radians();
    let samples = with_offset(coordinated_turn(bank, 25.0, 600.0, 60.0, DVec3::ZERO));
    let mut f = PiSlerp::<f64>::new(params(Some(720.0)), 1.0 / 60.0, Initialisation::Given(turn_start(bank)))
        .unwrap();
    let mut found_at_s = None;
    for (i, (s, _)) in samples.iter().enumerate() {
        f.update(s);
        let within = (f.state().mag_bias_nt() - OFFSET_NT).length() < 200.0;
        match (within, found_at_s) {
            (true, None) => found_at_s = Some((i + 1) as f64 / 60.0),
            (false, Some(_)) => found_at_s = None,
            _ => {}
        }
    }
    let at = found_at_s.expect("the offset was not found");
    assert!((150.0..=260.0).contains(&at), "found after {at} s");
}

/// Started from a given attitude, the loop takes the offset that makes its first reading agree
/// with it: the whole hard iron, at the first correction, in straight flight.
#[test]
fn started_from_the_attitude_the_offset_is_known_at_once() {
    let samples = with_offset(coordinated_turn(0.0, 25.0, 1.0, 60.0, DVec3::ZERO));
    let p = PiSlerpParams { mag_bias_from_start: true, ..params(Some(720.0)) };
    let mut f = PiSlerp::<f64>::new(p, 1.0 / 60.0, Initialisation::Given(DQuat::IDENTITY)).unwrap();
    for (s, _) in &samples {
        f.update(s);
    }
    let err = (f.state().mag_bias_nt() - OFFSET_NT).length();
    assert!(err < 1.0, "{err} nT off");
    // The control: without it the loop has hardly moved in that second.
    let mut g =
        PiSlerp::<f64>::new(params(Some(720.0)), 1.0 / 60.0, Initialisation::Given(DQuat::IDENTITY)).unwrap();
    for (s, _) in &samples {
        g.update(s);
    }
    assert!((g.state().mag_bias_nt() - OFFSET_NT).length() > 2500.0);
}

/// The fixed-wing set with a consumer gyro (0.3 deg/s per axis) in straight flight: when the
/// coarse-gyro switch turns on, the estimate is set to the offset the first reading gave (the
/// attitude then was the given one, before the fixed-wing gains let the consumer gyro drift).
#[test]
fn the_coarse_switch_takes_the_start_offset() {
    let bias = DVec3::splat(0.3f64.to_radians());
    let samples = with_offset(coordinated_turn(0.0, 25.0, 120.0, 60.0, bias));
    let p = PiSlerpParams { hard_iron: None, ..PiSlerpParams::fixed_wing() };
    let mut f = PiSlerp::<f64>::new(p, 1.0 / 60.0, Initialisation::Given(DQuat::IDENTITY)).unwrap();
    let mut at_switch = None;
    for (s, _) in &samples {
        f.update(s);
        if at_switch.is_none() && f.state().coarse_gyro() {
            at_switch = Some(f.state().mag_bias_nt());
        }
    }
    let b = at_switch.expect("the switch never turned on");
    // The first reading's offset (noise-free readings, the attitude exact then: within rounding
    // and the first correction's 0.3 s of gyro drift, 0.09 deg, about 40 nT here).
    assert!((b - OFFSET_NT).length() < 100.0, "{b}");
}
