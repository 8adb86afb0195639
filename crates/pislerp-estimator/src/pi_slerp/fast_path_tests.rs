//! The usual step between corrections ([`PiSlerp::propagate_from_sample`]) against the general
//! path ([`PiSlerp::checked_update`]): on every kind of sample, the same state and status, bit for bit.

use glam::DVec3;

use super::{PiSlerp, PiSlerpParams};
use crate::estimator::{AttitudeEstimator, Initialisation};
use crate::sample::Sample;

/// Normal samples with every kind of odd one between them: a gap, a non-finite and a zero
/// accelerometer, non-finite and zero magnetometers, a missing one, a NaN and a negative `dt`, an
/// infinite gyro, a rotation too large for the series step, a huge accelerometer.
fn samples() -> Vec<Sample<f64>> {
    let mut out = Vec::new();
    let mag_ref = DVec3::new(18_000.0, -5_000.0, -14_000.0);
    for i in 0..600 {
        let t = f64::from(i) * 0.01;
        let gyr = DVec3::new(0.3 * (0.7 * t).sin(), 0.2 * (0.3 * t).cos(), 0.1);
        let acc = DVec3::new(0.2 * (1.3 * t).sin(), -0.3, -9.7);
        let mag = DVec3::new(17_000.0, -4_000.0 + 100.0 * t, -15_000.0);
        let mut s = Sample::new(0.01, gyr, acc).with_mag(mag).with_mag_reference(mag_ref).with_airspeed(25.0);
        match i % 37 {
            3 => s.dt_s = 0.9,
            5 => s.acc_m_s2 = DVec3::new(f64::NAN, 0.0, -9.8),
            7 => s.acc_m_s2 = DVec3::ZERO,
            11 => s.mag_nt = Some(DVec3::new(0.0, f64::INFINITY, 1.0)),
            13 => s.mag_nt = Some(DVec3::ZERO),
            17 => s.mag_nt = None,
            19 => s.dt_s = f64::NAN,
            23 => s.dt_s = -0.01,
            29 => s.gyr_rad_s = DVec3::new(0.0, f64::INFINITY, 0.0),
            31 => s.gyr_rad_s = DVec3::new(40.0, 0.0, 0.0),
            34 => s.acc_m_s2 = DVec3::splat(1e200),
            _ => {}
        }
        out.push(s);
    }
    out
}

fn f32_sample(s: &Sample<f64>) -> Sample<f32> {
    let v = |v: DVec3| v.as_vec3();
    Sample {
        dt_s: s.dt_s as f32,
        gyr_rad_s: v(s.gyr_rad_s),
        acc_m_s2: v(s.acc_m_s2),
        mag_nt: s.mag_nt.map(v),
        airspeed_m_s: s.airspeed_m_s.map(|a| a as f32),
        flow_angles: None,
        mag_ref_ned_nt: s.mag_ref_ned_nt.map(v),
    }
}

macro_rules! fast_path_equals_checked_path {
    ($name:ident, $real:ty, $convert:expr) => {
        #[test]
        fn $name() {
            for interval_s in [0.0, 0.05, 0.2] {
                let params = PiSlerpParams { correction_interval_s: interval_s, ..PiSlerpParams::default() };
                let mut fast = PiSlerp::<$real>::new(params, 0.01, Initialisation::FirstSample).unwrap();
                let mut checked = fast.clone();
                let mut skipped = 0;
                for (i, s) in samples().iter().map($convert).enumerate() {
                    fast.update(&s);
                    checked.checked_update(&s);
                    assert_eq!(fast.state(), checked.state(), "state, sample {i}, interval {interval_s}");
                    assert_eq!(fast.status(), checked.status(), "status, sample {i}, interval {interval_s}");
                    skipped += usize::from(fast.status().correction_skipped);
                }
                // The fast path was taken (most samples at 0.2 s), never at 0 s.
                assert_eq!(skipped == 0, interval_s == 0.0, "interval {interval_s}: {skipped} skipped");
            }
        }
    };
}

fast_path_equals_checked_path!(fast_path_equals_checked_path_f64, f64, |s: &Sample<f64>| *s);
fast_path_equals_checked_path!(fast_path_equals_checked_path_f32, f32, f32_sample);
