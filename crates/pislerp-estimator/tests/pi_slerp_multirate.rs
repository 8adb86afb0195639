//! Multi-rate correction (`correction_interval_s`): correcting at every sample is bit for bit the
//! every-sample filter (its trajectory hashes pinned here), and a correction
//! interval keeps the behaviour in seconds.

mod common;

use common::*;
use glam::{DQuat, DVec3};
use pislerp_estimator::{
    AttitudeEstimator, CentripetalModel, Construction, Gains, GyroStep, HardIron, Initialisation, MagGate,
    PiSlerp, PiSlerpParams, RestDetection, Sample,
};
use pislerp_quat::{Quaternion, Real, Vector3, log};

/// Explicit parameters (every default improvement on, the defaults of 2026-12-13 written out, so
/// the pinned trajectory does not move when a default is retuned), correcting at every sample.
/// (`..paper()` for parameters added later: the paper's setting has every extra off.)
#[allow(clippy::needless_update)]
fn every_sample_params() -> PiSlerpParams {
    PiSlerpParams {
        gains: Gains::TimeConstants { tau_s: 20.0, bias_tau_s: 300.0 },
        construction: Construction::GravityFirst,
        centripetal: CentripetalModel::FlowAngles,
        alpha_estimation_tau_s: Some(30.0),
        airspeed_rate_tau_s: Some(1.0),
        gyro_step: GyroStep::Exact,
        acc_gate_min_g: 0.8,
        acc_gate_max_g: 1.2,
        mag_gate: Some(MagGate { max_norm_error: 0.05, max_dip_error_deg: 5.0, max_rejection_s: 60.0 }),
        rest: Some(RestDetection {
            max_gyro_deg_s: 2.0,
            max_acc_error_m_s2: 0.5,
            max_acc_change_m_s2: 0.8,
            min_duration_s: 1.5,
            tau_s: 0.5,
            bias_tau_s: 2.0,
            max_airspeed_m_s: 5.0,
            bias_holdback_s: 2.0,
            needs_airspeed: false,
            heading_at_rest: true,
        }),
        hard_iron: Some(HardIron {
            window_s: 600.0,
            min_spread: 0.2,
            max_residual: 0.05,
            sample_interval_s: 0.1,
            solve_interval_s: 1.0,
        }),
        max_bias_deg_s: Some(5.0),
        heading_tau_s: None,
        acc_lowpass_tau_s: Some(3.0),
        acc_bias_tau_s: Some(200.0),
        max_dt_s: 0.5,
        gravity_m_s2: G,
        correction_interval_s: 0.0,
        ..PiSlerpParams::paper(0.02, 1e-4)
    }
}

/// A 60 s, 100 Hz flight: a slow tumble with noisy, biased sensors, a hard-iron offset, the
/// airspeed, a stretch without the reference field, and bad samples (non-finite accelerometer and
/// magnetometer, a zero accelerometer, a rejected gyro, a gap).
fn pinned_flight() -> Vec<Sample<f64>> {
    let dt = 0.01;
    let mut state = 0x2545_f491_4f6c_dd1d_u64;
    let mut noise = move || {
        state = state.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
        (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    let attitude = |t: f64| {
        DQuat::from_euler(glam::EulerRot::ZYX, 0.3 * t, 0.4 * (0.31 * t).sin(), 0.6 * (0.23 * t).sin())
    };
    (0..6000)
        .map(|i| {
            let (q0, q1) = (attitude(i as f64 * dt), attitude((i + 1) as f64 * dt));
            let w = log(q0.conjugate() * q1) / dt;
            let (acc, mag) = readings(q1, DVec3::ZERO);
            let mut n3 = |s: f64| DVec3::new(noise(), noise(), noise()) * s;
            let gyr = w + DVec3::new(0.004, -0.003, 0.002) + n3(0.01);
            let acc = acc + n3(0.4);
            let mag = mag + DVec3::new(3_000.0, -1_000.0, 2_000.0) + n3(300.0);
            let mut s = Sample::new(dt, gyr, acc).with_mag(mag).with_airspeed(20.0 + noise());
            if !(2000..2500).contains(&i) {
                s = s.with_mag_reference(MAG_REF);
            }
            match i % 997 {
                10 => s.acc_m_s2 = DVec3::NAN,
                20 => s.mag_nt = Some(DVec3::INFINITY),
                30 => s.acc_m_s2 = DVec3::ZERO,
                40 => s.gyr_rad_s = DVec3::NAN,
                50 => s.dt_s = 0.8,
                _ => {}
            }
            s
        })
        .collect()
}

/// FNV-1a over the bits of every step's attitude, bias correction and status flags.
fn trajectory_hash<R: Real>(f: &mut PiSlerp<R>, samples: &[Sample<R>]) -> u64 {
    let mut h = 0xcbf2_9ce4_8422_2325_u64;
    let mut mix = |v: u64| {
        h ^= v;
        h = h.wrapping_mul(0x100_0000_01b3);
    };
    for s in samples {
        f.update(s);
        let q = f.attitude().to_wxyz();
        for x in q {
            mix(x.to_f64().to_bits());
        }
        let c = -f.state().gyro_bias_rad_s();
        for x in [c.x(), c.y(), c.z()] {
            mix(x.to_f64().to_bits());
        }
        let st = f.status();
        let flags = [
            st.sample_rejected,
            st.acc_rejected,
            st.mag_rejected,
            st.gap_bounded,
            st.initialising,
            st.at_rest,
        ];
        mix(flags.iter().fold(0u64, |b, &x| b << 1 | x as u64));
    }
    h
}

fn hashes() -> [u64; 4] {
    let samples = pinned_flight();
    let samples32: Vec<Sample<f32>> = samples.iter().map(to_f32).collect();
    let init = Initialisation::FirstSample;
    let mut out = [0; 4];
    for (j, params) in [every_sample_params(), PiSlerpParams::paper(0.02, 1e-4)].into_iter().enumerate() {
        let mut f = PiSlerp::<f64>::new(params, 0.01, init).unwrap();
        out[2 * j] = trajectory_hash(&mut f, &samples);
        let mut g = PiSlerp::<f32>::new(params, 0.01, Initialisation::FirstSample).unwrap();
        out[2 * j + 1] = trajectory_hash(&mut g, &samples32);
    }
    out
}

fn to_f32(s: &Sample<f64>) -> Sample<f32> {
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

/// The trajectories of the every-sample filter (pinned from commit d607644, the same
/// parameters, corrected at every sample): default-like improved f64,
/// f32, then the paper's filter f64, f32.
const PINNED: [u64; 4] =
    [0x2397_ec02_86b9_a4fc, 0x8d3b_9d41_5a08_0dfd, 0xd63d_80d8_b655_0bdf, 0xd65f_6eff_2241_a965];

#[test]
fn every_sample_correction_is_the_filter_before_the_multi_rate_change_bit_for_bit() {
    assert_eq!(hashes(), PINNED);
}

#[test]
fn every_sample_correction_never_skips() {
    let samples = pinned_flight();
    for params in [every_sample_params(), PiSlerpParams::paper(0.02, 1e-4)] {
        let mut f = PiSlerp::<f64>::new(params, 0.01, Initialisation::FirstSample).unwrap();
        for s in &samples {
            f.update(s);
            assert!(!f.status().correction_skipped);
        }
    }
}

fn with_interval(interval_s: f64) -> PiSlerpParams {
    PiSlerpParams { correction_interval_s: interval_s, ..every_sample_params() }
}

#[test]
fn corrects_once_per_interval_and_defers_past_an_unusable_accelerometer() {
    let q0 = DQuat::from_rotation_z(0.3);
    let samples = stationary(q0, 10.0, 60.0, DVec3::ZERO);
    let mut f =
        PiSlerp::<f32>::new(with_interval(0.1), 1.0 / 60.0, Initialisation::Given(q0.as_quat())).unwrap();
    let samples32: Vec<Sample<f32>> = samples.iter().map(|(s, _)| to_f32(s)).collect();
    let mut corrected = Vec::new();
    for (i, s) in samples32.iter().enumerate() {
        // Sample 299 would be due (every 6th: 5, 11, ..., 299): its accelerometer is unusable.
        let mut s = *s;
        if i == 299 {
            s.acc_m_s2 = glam::Vec3::NAN;
        }
        f.update(&s);
        let st = f.status();
        if !st.correction_skipped {
            corrected.push(i);
        }
        if i == 299 {
            assert!(st.correction_skipped && st.acc_rejected, "{st:?}");
        } else {
            assert!(!st.acc_rejected && !st.mag_rejected && !st.sample_rejected, "{i} {st:?}");
        }
    }
    // 0.1 s at 60 Hz: every 6th sample, whatever the rounding of the sum of six f32 intervals;
    // the deferred correction at the next sample, and from there every 6th again.
    let expected: Vec<usize> =
        (0..600).filter(|i| if *i < 299 { i % 6 == 5 } else { *i >= 300 && (i - 300) % 6 == 0 }).collect();
    assert_eq!(corrected, expected);
    assert!(f.state().since_correction_s() < 0.1);
}

#[test]
fn the_integral_removes_a_gyro_bias_at_every_interval_in_the_same_time() {
    let q0 = DQuat::from_rotation_z(0.4) * DQuat::from_rotation_y(0.1);
    let bias = DVec3::new(0.01, -0.02, 0.005);
    let samples = stationary(q0, 300.0, 100.0, bias);
    let fast = Gains::TimeConstants { tau_s: 5.0, bias_tau_s: 60.0 };
    // The bias estimate after 60 s (one bias time constant: about 1 - 1/e of the way, the loop's
    // damping aside) and after 300 s, for each interval.
    let run_with = |interval_s: f64| {
        let params = PiSlerpParams {
            gains: fast,
            rest: None,
            acc_bias_tau_s: None,
            // The loop alone (the error-dependent speed-up, the magnetometer-bias loop and the
            // calibration, which on a still body take part of a heading error for an offset, off).
            error_gain_ref_deg: None,
            mag_bias_tau_s: None,
            mag_calibration: None,
            correction_interval_s: interval_s,
            ..PiSlerpParams::default()
        };
        let mut f = PiSlerp::<f64>::new(params, 0.01, Initialisation::Given(q0)).unwrap();
        let mut at_60 = DVec3::ZERO;
        for (i, (s, _)) in samples.iter().enumerate() {
            f.update(s);
            if i == 5999 {
                at_60 = f.gyro_bias_rad_s();
            }
        }
        (at_60, f.gyro_bias_rad_s(), angle_between_q(f.attitude(), q0))
    };
    let (ref_60, ref_end, ref_err) = run_with(0.0);
    // Intervals up to a tenth of `tau_s` (at 1 s, a fifth, the bias at 60 s is 3.4 % ahead: the
    // error a correction sees has grown over the interval).
    for interval_s in [0.05, 0.2, 0.5] {
        let (b60, end, err) = run_with(interval_s);
        // The same loop in seconds: within a few percent of the every-sample trajectory.
        assert!((b60 - ref_60).length() < 0.03 * bias.length(), "{interval_s}: {b60} vs {ref_60}");
        assert!((end - ref_end).length() < 0.01 * bias.length(), "{interval_s}: {end} vs {ref_end}");
        assert!((end - bias).length() < 0.02 * bias.length(), "{interval_s}: {end}");
        // The residual bias (5e-5 rad/s, still converging) times tau: 0.02-0.03 deg at every
        // interval.
        assert!((err - ref_err).abs() < 0.015f64.to_radians(), "{interval_s}: {err} vs {ref_err}");
    }
}

fn angle_between_q(a: DQuat, b: DQuat) -> f64 {
    pislerp_quat::angle_between(a, b)
}

#[test]
fn correction_interval_is_checked() {
    for bad in [-0.1, 1.5, f64::NAN, f64::INFINITY] {
        let e = PiSlerp::<f64>::new(with_interval(bad), 0.01, Initialisation::FirstSample).unwrap_err();
        assert_eq!(e.name, "correction_interval_s");
    }
    assert!(PiSlerp::<f64>::new(with_interval(1.0), 0.01, Initialisation::FirstSample).is_ok());
}

#[test]
fn between_corrections_the_attitude_stays_unit_and_follows_the_gyro() {
    // Rates of up to 20 rad/s at 100 Hz (f32 series limit 0.25 rad: 25 rad/s) and beyond it.
    let samples = pinned_flight();
    for interval_s in [0.2, 1.0] {
        let mut f =
            PiSlerp::<f32>::new(with_interval(interval_s), 0.01, Initialisation::FirstSample).unwrap();
        let mut worst = 0.0f32;
        for (i, s) in samples.iter().enumerate() {
            let mut s = to_f32(s);
            if i % 7 == 3 {
                s.gyr_rad_s = s.gyr_rad_s * 200.0 + glam::Vec3::splat(if i % 2 == 0 { 30.0 } else { 1e30 });
            }
            f.update(&s);
            let q = f.attitude();
            assert!(q.is_finite());
            worst = worst.max((q.length() - 1.0).abs());
        }
        assert!(worst < 2e-6, "{interval_s}: {worst}");
    }
}

#[test]
fn interval_mean_tracks_a_tumbling_body_like_every_sample_correction() {
    // A body turning at up to 0.6 rad/s with noisy sensors, started 5 deg off in roll: with a
    // fast loop (2 s) the interval's mean readings, turned to the sample's body frame, correct
    // as well as every sample's readings.
    let dt = 0.01;
    let attitude = |t: f64| {
        DQuat::from_euler(glam::EulerRot::ZYX, 0.3 * t, 0.4 * (0.31 * t).sin(), 0.6 * (0.23 * t).sin())
    };
    let mut state = 0x1357_9bdf_2468_ace0_u64;
    let mut noise = move || {
        state = state.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
        (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    let samples: Vec<(Sample<f64>, DQuat)> = (0..3000)
        .map(|i| {
            let (q0, q1) = (attitude(i as f64 * dt), attitude((i + 1) as f64 * dt));
            let w = log(q0.conjugate() * q1) / dt;
            let (acc, mag) = readings(q1, DVec3::ZERO);
            let acc = acc + DVec3::new(noise(), noise(), noise()) * 0.5;
            (Sample::new(dt, w, acc).with_mag(mag).with_mag_reference(MAG_REF), q1)
        })
        .collect();
    let start = DQuat::from_rotation_x(5f64.to_radians()) * samples[0].1;
    let final_error_deg = |interval_s: f64| {
        let params = PiSlerpParams {
            gains: Gains::TimeConstants { tau_s: 2.0, bias_tau_s: f64::INFINITY },
            acc_lowpass_tau_s: Some(0.5),
            correction_interval_s: interval_s,
            ..PiSlerpParams::default()
        };
        let mut f = PiSlerp::<f64>::new(params, dt, Initialisation::Given(start)).unwrap();
        let err = run(&mut f, &samples);
        let last = &err[err.len() - 500..];
        last.iter().fold(0.0f64, |m, e| m.max(*e)).to_degrees()
    };
    let every = final_error_deg(0.0);
    for interval_s in [0.05, 0.1, 0.2] {
        let e = final_error_deg(interval_s);
        assert!(e < every + 0.1, "{interval_s}: {e} deg, every sample {every} deg");
    }
    assert!(every < 0.5, "{every}");
}

/// A level body spinning about the vertical at `rate_rad_s`, sampled at 100 Hz for `seconds`,
/// exact readings.
fn spinning(rate_rad_s: f64, seconds: f64) -> Vec<(Sample<f64>, DQuat)> {
    let dt = 0.01;
    (0..(seconds / dt) as usize)
        .map(|i| {
            let q = DQuat::from_rotation_z(rate_rad_s * (i + 1) as f64 * dt);
            let (acc, mag) = readings(q, DVec3::ZERO);
            let gyr = DVec3::new(0.0, 0.0, rate_rad_s);
            (Sample::new(dt, gyr, acc).with_mag(mag).with_mag_reference(MAG_REF), q)
        })
        .collect()
}

#[test]
fn a_fast_rotation_corrects_before_the_interval_is_over() {
    let samples = spinning(20f64.to_radians(), 10.0);
    let corrected_at = |max_rotation_deg: f64| {
        let params = PiSlerpParams { correction_max_rotation_deg: max_rotation_deg, ..with_interval(1.0) };
        let mut f = PiSlerp::<f64>::new(params, 0.01, Initialisation::Given(DQuat::IDENTITY)).unwrap();
        let mut at = Vec::new();
        for (i, (s, _)) in samples.iter().enumerate() {
            f.update(s);
            if !f.status().correction_skipped {
                at.push(i);
            }
        }
        at
    };
    // 20 deg/s at 100 Hz is 0.2 deg a sample: the 10th sample since a correction makes 2 deg,
    // past the 1.9 deg trigger; without the trigger, every 100th sample (the 1 s interval).
    assert_eq!(corrected_at(1.9), (0..1000).filter(|i| i % 10 == 9).collect::<Vec<_>>());
    assert_eq!(corrected_at(f64::INFINITY), (0..1000).filter(|i| i % 100 == 99).collect::<Vec<_>>());
}

#[test]
fn the_correction_takes_the_interval_mean_of_the_magnetometer() {
    // A still, level body; its magnetometer reads the field plus 1 uT along body y on even
    // samples and minus it on odd ones. A correction every 0.2 s at 100 Hz covers 20 readings,
    // whose mean is the field: the heading stays. The correcting sample's own reading (always an
    // odd one) would turn the heading by about 1000 / 17884 rad, 3.2 deg.
    let q0 = DQuat::from_rotation_z(0.3);
    let mut samples = stationary(q0, 60.0, 100.0, DVec3::ZERO);
    for (i, (s, _)) in samples.iter_mut().enumerate() {
        let d = if i % 2 == 0 { 1000.0 } else { -1000.0 };
        s.mag_nt = s.mag_nt.map(|m| m + DVec3::new(0.0, d, 0.0));
    }
    let params = PiSlerpParams {
        gains: Gains::TimeConstants { tau_s: 2.0, bias_tau_s: 60.0 },
        mag_gate: None,
        hard_iron: None,
        ..with_interval(0.2)
    };
    let mut f = PiSlerp::<f64>::new(params, 0.01, Initialisation::Given(q0)).unwrap();
    let err = run(&mut f, &samples);
    let worst_last_10_s = err[err.len() - 1000..].iter().fold(0.0f64, |m, e| m.max(*e));
    assert!(worst_last_10_s < 0.05f64.to_radians(), "{} deg", worst_last_10_s.to_degrees());
}

#[test]
fn correction_max_rotation_is_checked() {
    for bad in [0.0, -1.0, f64::NAN] {
        let params = PiSlerpParams { correction_max_rotation_deg: bad, ..PiSlerpParams::default() };
        let e = PiSlerp::<f64>::new(params, 0.01, Initialisation::FirstSample).unwrap_err();
        assert_eq!(e.name, "correction_max_rotation_deg");
    }
    let off = PiSlerpParams { correction_max_rotation_deg: f64::INFINITY, ..PiSlerpParams::default() };
    assert!(PiSlerp::<f64>::new(off, 0.01, Initialisation::FirstSample).is_ok());
}
