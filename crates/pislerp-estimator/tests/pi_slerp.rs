//! The PI-SLERP filter: the paper's behaviour, the integral against a constant gyro bias, each
//! improvement, and the paper-faithful setting against an independent transcription of the paper.

mod common;

use common::*;
use glam::{DQuat, DVec3};
use pislerp_estimator::{
    AttitudeEstimator, CentripetalModel, Gains, GyroStep, HardIron, Initialisation, MagGate, PiSlerp,
    PiSlerpParams, RestDetection, Sample, field_first, gravity_first,
};
use pislerp_quat::{angle_between, log, slerp, small_rotations, to_euler_zyx};

/// The correction time constants these tests' durations were written for (the defaults' before the
/// slower, rate-dependent correction; the tests check mechanisms, not the defaults' tuning).
const TAU_20_S: Gains = Gains::TimeConstants { tau_s: 20.0, bias_tau_s: 300.0 };

fn given(q: DQuat) -> Initialisation<DQuat> {
    Initialisation::Given(q)
}

#[test]
fn integral_removes_a_constant_gyro_bias() {
    let q0 = DQuat::from_rotation_z(0.4) * DQuat::from_rotation_y(0.1);
    let bias = DVec3::new(0.01, -0.02, 0.005); // rad/s, ~1 deg/s: far above Table 1
    let samples = stationary(q0, 600.0, 60.0, bias);
    // A fast loop (5 s, 60 s) so the bias settles within the 10 minutes.
    let fast = Gains::TimeConstants { tau_s: 5.0, bias_tau_s: 60.0 };
    let params = PiSlerpParams {
        gains: fast,
        rest: None,
        acc_bias_tau_s: None,
        mag_bias_tau_s: None,
        error_gain_ref_deg: None,
        // The rate gain reads the bias as rotation: off, so the steady error below is `|b| tau`.
        rate_gain_ref_deg_s: None,
        mag_calibration: None,
        // The heading's trust in the start slows the heading integral once the error is within
        // the magnetometer's: `tests/heading_trust.rs` has the bias with it on.
        heading_trust: None,
        ..PiSlerpParams::default()
    };
    let mut f = PiSlerp::<f64>::new(params, 1.0 / 60.0, given(q0)).unwrap();
    let err = run(&mut f, &samples);
    // Bias estimate converged, and the attitude error at the end is tiny.
    assert!((f.gyro_bias_rad_s() - bias).length() < 1e-5, "{:?}", f.gyro_bias_rad_s());
    assert!(err.last().unwrap().to_degrees() < 1e-3);

    // Without the integral the same bias leaves a steady error of |b| tau.
    let no_i =
        PiSlerpParams { gains: Gains::TimeConstants { tau_s: 5.0, bias_tau_s: f64::INFINITY }, ..params };
    let mut p = PiSlerp::<f64>::new(no_i, 1.0 / 60.0, given(q0)).unwrap();
    let err_p = run(&mut p, &samples);
    let steady = *err_p.last().unwrap();
    assert!((steady - bias.length() * 5.0).abs() < 0.1 * bias.length() * 5.0, "{steady}");
}

#[test]
fn paper_integral_removes_a_constant_gyro_bias() {
    let q0 = DQuat::from_rotation_z(-1.0);
    let bias = DVec3::new(-0.004, 0.003, 0.006);
    let samples = stationary(q0, 600.0, 60.0, bias);
    let mut f = PiSlerp::<f64>::new(PiSlerpParams::paper(0.01, 1e-4), 1.0 / 60.0, given(q0)).unwrap();
    let err = run(&mut f, &samples);
    assert!((f.gyro_bias_rad_s() - bias).length() < 1e-5);
    assert!(err.last().unwrap().to_degrees() < 1e-3);
}

/// The paper's filter transcribed independently, step by step, from the crate docs' reading.
struct PaperReference {
    q: DQuat,
    c: DVec3,
    kp: f64,
    ki: f64,
}

impl PaperReference {
    fn step(&mut self, s: &Sample<f64>) {
        let dt = s.dt_s;
        // eq. 5: successive small rotations with the integral's correction.
        let q_pred = (self.q * small_rotations((s.gyr_rad_s + self.c) * dt)).normalize();
        // eqs. 8, 15: centripetal correction along body x.
        let v = DVec3::new(s.airspeed_m_s.unwrap_or(0.0), 0.0, 0.0);
        let a = s.acc_m_s2 - s.gyr_rad_s.cross(v);
        // 0.8 g to 1.2 g gate.
        if a.length() < 0.8 * G || a.length() > 1.2 * G {
            self.q = q_pred;
            return;
        }
        // eqs. 9-19: field first, then gravity about it.
        let q_am =
            field_first(a, s.mag_nt.unwrap(), DVec3::new(0.0, 0.0, -1.0), s.mag_ref_ned_nt.unwrap()).unwrap();
        // eqs. 24-25, 26-28, 20-23/29.
        let e = log(q_pred.conjugate() * q_am);
        self.c += e * (self.ki / dt);
        self.q = slerp(q_pred, q_am, self.kp).normalize();
    }
}

#[test]
fn paper_setting_equals_the_paper_transcription() {
    let mut samples = coordinated_turn(0.5, 25.0, 120.0, 60.0, DVec3::new(0.002, -0.001, 0.003));
    samples.extend(stationary(DQuat::from_rotation_z(0.3), 30.0, 60.0, DVec3::new(0.002, -0.001, 0.003)));
    let (kp, ki) = (0.02, 2e-4);
    let q0 = turn_start(0.5);
    let mut f = PiSlerp::<f64>::new(PiSlerpParams::paper(kp, ki), 1.0 / 60.0, given(q0)).unwrap();
    let mut r = PaperReference { q: q0, c: DVec3::ZERO, kp, ki };
    for (s, _) in &samples {
        f.update(s);
        r.step(s);
        assert!(angle_between(f.attitude(), r.q) < 1e-12, "{:?} vs {:?}", f.attitude(), r.q);
    }
    assert!((-f.state().gyro_bias_rad_s() - r.c).length() < 1e-12);
}

#[test]
fn time_constant_gains_do_not_depend_on_the_sample_rate() {
    let q_true = DQuat::IDENTITY;
    let q0 = DQuat::from_rotation_x(0.2); // start 11 deg off
    let errors_at_10s = |rate: f64, params: PiSlerpParams| {
        let samples = stationary(q_true, 10.0, rate, DVec3::ZERO);
        let mut f = PiSlerp::<f64>::new(params, 1.0 / rate, given(q0)).unwrap();
        *run(&mut f, &samples).last().unwrap()
    };
    let tc = PiSlerpParams {
        gains: Gains::TimeConstants { tau_s: 5.0, bias_tau_s: f64::INFINITY },
        rest: None,
        acc_lowpass_tau_s: None,
        acc_bias_tau_s: None,
        error_gain_ref_deg: None,
        mag_bias_tau_s: None,
        mag_calibration: None,
        ..PiSlerpParams::default()
    };
    let (e60, e240) = (errors_at_10s(60.0, tc), errors_at_10s(240.0, tc));
    assert!((e60 - e240).abs() < 0.01 * e60, "{e60} vs {e240}");
    // The same with the bias loop and the accelerometer low-pass on (all rate-independent).
    let full = PiSlerpParams { rest: None, ..PiSlerpParams::default() };
    let (f60, f240) = (errors_at_10s(60.0, full), errors_at_10s(240.0, full));
    assert!((f60 - f240).abs() < 0.02 * f60, "{f60} vs {f240}");
    // exp(-10/5) of the initial error, as a first-order low-pass.
    assert!((e60 - 0.2 * (-2.0f64).exp()).abs() < 0.02 * e60, "{e60}");
    // The paper's per-sample gains converge four times faster at four times the rate.
    let paper = PiSlerpParams::paper(0.005, 0.0);
    let (p60, p240) = (errors_at_10s(60.0, paper), errors_at_10s(240.0, paper));
    assert!(p240 < 0.1 * p60, "{p60} vs {p240}");
}

#[test]
fn gravity_first_keeps_tilt_under_a_magnetometer_error() {
    let q = DQuat::from_rotation_z(0.8) * DQuat::from_rotation_x(0.3);
    let (acc, mag) = readings(q, DVec3::ZERO);
    // Magnetometer misaligned by 3 deg about the body y axis.
    let bad_mag = DQuat::from_rotation_y(3f64.to_radians()) * mag;
    let up = DVec3::new(0.0, 0.0, -1.0);
    let gf = gravity_first(acc, bad_mag, up, MAG_REF).unwrap();
    let ff = field_first(acc, bad_mag, up, MAG_REF).unwrap();
    let tilt = |a: DQuat| {
        let (e, t) = (to_euler_zyx(a), to_euler_zyx(q));
        ((e.roll_rad - t.roll_rad).abs().max((e.pitch_rad - t.pitch_rad).abs())).to_degrees()
    };
    assert!(tilt(gf) < 1e-9, "gravity first tilts by {}", tilt(gf));
    assert!(tilt(ff) > 0.5, "field first should tilt, got {}", tilt(ff));
    // With exact readings both constructions give the true attitude.
    assert!(angle_between(gravity_first(acc, mag, up, MAG_REF).unwrap(), q) < 1e-12);
    assert!(angle_between(field_first(acc, mag, up, MAG_REF).unwrap(), q) < 1e-12);
}

#[test]
fn centripetal_correction_is_what_keeps_roll_in_a_coordinated_turn() {
    // 25 deg bank: 1.10 g, inside the 0.8-1.2 g gate even uncorrected.
    let bank = 25f64.to_radians();
    let samples = coordinated_turn(bank, 25.0, 180.0, 60.0, DVec3::ZERO);
    let q0 = turn_start(bank);
    let roll_rmse = |model: CentripetalModel| {
        let params = PiSlerpParams {
            centripetal: model,
            gains: Gains::TimeConstants { tau_s: 5.0, bias_tau_s: 60.0 },
            rest: None,
            ..PiSlerpParams::default()
        };
        let mut f = PiSlerp::<f64>::new(params, 1.0 / 60.0, given(q0)).unwrap();
        rms(&run(&mut f, &samples)).to_degrees()
    };
    let with = roll_rmse(CentripetalModel::BodyX);
    let without = roll_rmse(CentripetalModel::Off);
    assert!(with < 0.01, "with correction: {with} deg");
    // Uncorrected, the filter pulls towards the apparent vertical, 25 deg off.
    assert!(without > 10.0, "without correction: {without} deg");
}

#[test]
fn acc_gate_rejects_a_sustained_turn_without_correction() {
    // 60 deg bank: 2 g in the turn, outside the paper's gate without the correction.
    let samples = coordinated_turn(60f64.to_radians(), 25.0, 2.0, 60.0, DVec3::ZERO);
    // A correction at every sample, so the first sample's flags show the gate.
    let params = PiSlerpParams {
        centripetal: CentripetalModel::Off,
        correction_interval_s: 0.0,
        ..PiSlerpParams::default()
    };
    let mut f = PiSlerp::<f64>::new(params, 1.0 / 60.0, given(turn_start(60f64.to_radians()))).unwrap();
    f.update(&samples[0].0);
    assert!(f.status().acc_rejected);
    // Gyro-only over the rejected stretch: the exact rates keep the exact attitude.
    let err = run(&mut f, &samples[1..]);
    assert!(err.iter().all(|e| *e < 1e-9));
}

#[test]
fn gate_judges_the_low_passed_accelerometer_under_vibration() {
    // A still body shaken along x at the Nyquist rate: every reading is +-8 m/s^2 off gravity,
    // 1.29 g in norm (outside the 0.8-1.2 g gate), but the shaking averages to zero.
    let q = DQuat::from_rotation_z(0.4);
    let mut samples = stationary(q, 20.0, 60.0, DVec3::ZERO);
    for (k, (s, _)) in samples.iter_mut().enumerate() {
        let shake = if k % 2 == 0 { 8.0 } else { -8.0 };
        s.acc_m_s2 += DVec3::new(shake, 0.0, 0.0);
    }
    let start = DQuat::from_rotation_x(5f64.to_radians()) * q;
    let final_error_deg = |acc_lowpass_tau_s: Option<f64>| {
        let params = PiSlerpParams {
            gains: Gains::TimeConstants { tau_s: 2.0, bias_tau_s: f64::INFINITY },
            acc_lowpass_tau_s,
            acc_bias_tau_s: None,
            rest: None,
            // Every reading into the low-pass (a correction every 6th sample would see one phase
            // of this Nyquist-rate shaking only).
            correction_interval_s: 0.0,
            // The gate alone: the heading's trust in the start would hold part of the correction.
            heading_trust: None,
            ..PiSlerpParams::default()
        };
        let mut f = PiSlerp::<f64>::new(params, 1.0 / 60.0, given(start)).unwrap();
        let err = run(&mut f, &samples);
        (err.last().unwrap().to_degrees(), f.status().acc_rejected)
    };
    // Gating each raw reading (the paper's gate, no low-pass): all rejected, the tilt stays.
    let (raw_deg, raw_rejected) = final_error_deg(None);
    assert!(raw_rejected);
    assert!((raw_deg - 5.0).abs() < 1e-6, "raw gate: {raw_deg} deg");
    // Gating the low-passed vector: accepted, the tilt converges (20 s = 10 tau).
    let (lp_deg, lp_rejected) = final_error_deg(Some(0.5));
    assert!(!lp_rejected);
    assert!(lp_deg < 0.2, "low-passed gate: {lp_deg} deg");
}

#[test]
fn mag_gate_rejects_a_disturbed_field_and_keeps_heading() {
    let q = DQuat::from_rotation_z(1.2);
    let mut samples = stationary(q, 5.0, 60.0, DVec3::ZERO);
    for (s, _) in samples.iter_mut() {
        s.mag_nt = Some(s.mag_nt.unwrap() * 1.3 + DVec3::new(3000.0, 0.0, 0.0));
    }
    let params = PiSlerpParams {
        gains: TAU_20_S,
        mag_gate: Some(MagGate::default()),
        rest: None,
        // Without the gate the disturbance must turn the heading: the trust in the given start
        // would hold it for these 5 s.
        heading_trust: None,
        ..PiSlerpParams::default()
    };
    let mut f = PiSlerp::<f64>::new(params, 1.0 / 60.0, given(q)).unwrap();
    let mut err = Vec::new();
    for (i, (s, truth)) in samples.iter().enumerate() {
        f.update(s);
        err.push(angle_between(f.attitude(), *truth));
        // Every correction (the samples between corrections do not judge the field) rejects it.
        let st = f.status();
        assert!(st.correction_skipped || st.mag_rejected, "sample {i}: {st:?}");
    }
    assert!(err.iter().all(|e| *e < 1e-9));
    // (5 s: well within the gate's default 60 s rejection limit.)
    // Without the gate the disturbance turns the heading.
    let mut ungated =
        PiSlerp::<f64>::new(PiSlerpParams { mag_gate: None, rest: None, ..params }, 1.0 / 60.0, given(q))
            .unwrap();
    let err_u = run(&mut ungated, &samples);
    assert!(!ungated.status().mag_rejected);
    assert!(err_u.last().unwrap().to_degrees() > 1.0);
}

#[test]
fn mag_gate_adopts_a_field_that_persists_past_the_rejection_limit() {
    // A new magnetic environment: the field 30 % stronger and turned 10 deg about the vertical,
    // for 100 s. The gate rejects it for `max_rejection_s` (20 s here), then adopts it: heading
    // follows the (turned) field from then on; with `inf` it is rejected throughout.
    let q = DQuat::from_rotation_z(1.2);
    let turned = DQuat::from_rotation_z(10f64.to_radians());
    let mut samples = stationary(q, 100.0, 60.0, DVec3::ZERO);
    for (s, _) in samples.iter_mut() {
        s.mag_nt = Some(q.conjugate() * (turned * MAG_REF) * 1.3);
    }
    let run_with = |max_rejection_s: f64| {
        let params = PiSlerpParams {
            gains: Gains::TimeConstants { tau_s: 5.0, bias_tau_s: f64::INFINITY },
            mag_gate: Some(MagGate { max_rejection_s, ..MagGate::default() }),
            rest: None,
            mag_bias_tau_s: None,
            mag_calibration: None,
            // Every sample's gate decision in its flags.
            correction_interval_s: 0.0,
            ..PiSlerpParams::default()
        };
        let mut f = PiSlerp::<f64>::new(params, 1.0 / 60.0, given(q)).unwrap();
        let mut rejected = Vec::new();
        let err: Vec<f64> = samples
            .iter()
            .map(|(s, truth)| {
                f.update(s);
                rejected.push(f.status().mag_rejected);
                angle_between(f.attitude(), *truth).to_degrees()
            })
            .collect();
        (err, rejected, f.state())
    };
    let (err, rejected, state) = run_with(20.0);
    let at = |t_s: f64| (t_s * 60.0) as usize;
    assert!(rejected[at(1.0)..at(19.9)].iter().all(|r| *r), "rejected for the first 20 s");
    assert!(err[at(19.9)] < 1e-9, "heading held while rejecting: {} deg", err[at(19.9)]);
    assert!(rejected[at(20.1)..].iter().all(|r| !*r), "adopted after 20 s");
    assert!(state.mag_gate_field_ned_nt().is_some());
    // Adopted, the turned field sets the heading: 10 deg off the truth after 80 s = 16 tau.
    assert!((err.last().unwrap() - 10.0).abs() < 0.1, "final error {} deg", err.last().unwrap());
    let (err_inf, rejected_inf, state_inf) = run_with(f64::INFINITY);
    assert!(rejected_inf[1..].iter().all(|r| *r));
    assert!(state_inf.mag_gate_field_ned_nt().is_none());
    assert!(err_inf.iter().all(|e| *e < 1e-9));
}

/// A body tumbling slowly about every axis at a fixed point (so the accelerometer reads gravity
/// only), sampled at 100 Hz for `seconds`, its magnetometer offset by the hard iron `offset_nt`.
fn tumbling(seconds: f64, offset_nt: DVec3) -> Vec<(Sample<f64>, DQuat)> {
    let dt = 0.01;
    let attitude = |t: f64| {
        DQuat::from_euler(glam::EulerRot::ZYX, 0.5 * t, 0.5 * (0.31 * t).sin(), 0.7 * (0.23 * t).sin())
    };
    (0..(seconds / dt) as usize)
        .map(|i| {
            let (q0, q1) = (attitude(i as f64 * dt), attitude((i + 1) as f64 * dt));
            // The constant body rate taking q0 to q1 over dt (exact for the exponential step).
            let w = log(q0.conjugate() * q1) / dt;
            let (acc, mag) = readings(q1, DVec3::ZERO);
            (Sample::new(dt, w, acc).with_mag(mag + offset_nt).with_mag_reference(MAG_REF), q1)
        })
        .collect()
}

#[test]
fn hard_iron_fit_recovers_heading_under_an_offset_larger_than_the_field() {
    let offset = DVec3::new(30_000.0, -12_000.0, 20_000.0);
    let samples = tumbling(900.0, offset);
    let final_error_deg = |hard_iron: Option<HardIron>| {
        let params = PiSlerpParams {
            gains: TAU_20_S,
            hard_iron,
            mag_bias_tau_s: None,
            mag_calibration: None,
            ..PiSlerpParams::default()
        };
        let mut f = PiSlerp::<f64>::new(params, 0.01, given(samples[0].1)).unwrap();
        let err = run(&mut f, &samples);
        let last_100_s = &err[err.len() - 10_000..];
        (last_100_s.iter().fold(0.0f64, |m, e| m.max(*e)).to_degrees(), f.state())
    };
    let (with_fit_deg, state) = final_error_deg(Some(HardIron::default()));
    let fitted = state.hard_iron_offset_nt().expect("an accepted offset");
    assert!((fitted - offset).length() < 50.0, "fitted {fitted} vs {offset}");
    assert!(with_fit_deg < 0.5, "with the fit: {with_fit_deg} deg");
    // Without it the magnetometer gate rejects the offset field, gives up after 60 s and the
    // offset then turns the heading back and forth with the attitude.
    let (without_deg, _) = final_error_deg(None);
    assert!(without_deg > 10.0, "without the fit: {without_deg} deg");
}

#[test]
fn flow_angle_model_uses_alpha_and_beta() {
    // A turn flown with 6 deg angle of attack: the air-relative velocity is not along the nose.
    let bank = 30f64.to_radians();
    let alpha = 6f64.to_radians();
    let v = 25.0;
    let psi_dot = G * bank.tan() / v;
    let n = 60 * 120;
    let dt = 1.0 / 60.0;
    let att = DQuat::from_rotation_x(bank) * DQuat::from_rotation_y(0.0);
    let w_body = att.conjugate() * DVec3::new(0.0, 0.0, psi_dot);
    let v_body = DVec3::new(alpha.cos(), 0.0, alpha.sin()) * v;
    let samples: Vec<_> = (0..n)
        .map(|k| {
            let t = (k + 1) as f64 * dt;
            let q = DQuat::from_rotation_z(psi_dot * t) * att;
            let a_ned = q * w_body.cross(v_body);
            let (acc, mag) = readings(q, a_ned);
            let s = Sample::new(dt, w_body, acc)
                .with_mag(mag)
                .with_mag_reference(MAG_REF)
                .with_airspeed(v)
                .with_flow_angles(alpha, 0.0);
            (s, q)
        })
        .collect();
    let rmse = |model| {
        let p = PiSlerpParams { centripetal: model, rest: None, ..PiSlerpParams::default() };
        let mut f = PiSlerp::<f64>::new(p, dt, given(att)).unwrap();
        rms(&run(&mut f, &samples)).to_degrees()
    };
    let (flow, body_x) = (rmse(CentripetalModel::FlowAngles), rmse(CentripetalModel::BodyX));
    assert!(flow < 0.01, "{flow}");
    assert!(body_x > 5.0 * flow.max(1e-4), "{body_x}");
}

/// The coordinated turn of `flow_angle_model_uses_alpha_and_beta` (30 deg bank, 25 m/s, 6 deg
/// angle of attack), for `seconds`, with or without the flow angles in the samples.
fn turn_with_alpha(seconds: f64, with_flow: bool) -> (Vec<(Sample<f64>, DQuat)>, DQuat) {
    let (bank, alpha, v, dt) = (30f64.to_radians(), 6f64.to_radians(), 25.0, 1.0 / 60.0);
    let psi_dot = G * bank.tan() / v;
    let att = DQuat::from_rotation_x(bank);
    let w_body = att.conjugate() * DVec3::new(0.0, 0.0, psi_dot);
    let v_body = DVec3::new(alpha.cos(), 0.0, alpha.sin()) * v;
    let samples = (0..(seconds / dt) as usize)
        .map(|k| {
            let q = DQuat::from_rotation_z(psi_dot * (k + 1) as f64 * dt) * att;
            let (acc, mag) = readings(q, q * w_body.cross(v_body));
            let s = Sample::new(dt, w_body, acc).with_mag(mag).with_mag_reference(MAG_REF).with_airspeed(v);
            (if with_flow { s.with_flow_angles(alpha, 0.0) } else { s }, q)
        })
        .collect();
    (samples, att)
}

#[test]
fn angle_of_attack_is_estimated_in_a_turn_without_flow_angles() {
    let (samples, att) = turn_with_alpha(300.0, false);
    let run_with = |alpha_estimation_tau_s: Option<f64>| {
        let p = PiSlerpParams {
            gains: TAU_20_S,
            alpha_estimation_tau_s,
            acc_bias_tau_s: None,
            rest: None,
            // These gains, not the coarse-gyro switch's: the estimate's first minutes tilt the
            // attitude, and the integral takes part of that for a bias above the switch's.
            coarse_gyro: None,
            // The estimate alone: the trust in the given start holds part of the early heading
            // correction, which the estimate's first minutes couple into tilt.
            heading_trust: None,
            ..PiSlerpParams::default()
        };
        let mut f = PiSlerp::<f64>::new(p, 1.0 / 60.0, given(att)).unwrap();
        let err = run(&mut f, &samples);
        (rms(&err[err.len() - 3600..]).to_degrees(), f.state().angle_of_attack_rad().to_degrees())
    };
    let (with_deg, alpha_deg) = run_with(Some(30.0));
    assert!((alpha_deg - 6.0).abs() < 0.3, "estimated alpha {alpha_deg} deg");
    assert!(with_deg < 0.1, "last minute with the estimate: {with_deg} deg");
    // Without it the turn's omega x (0, 0, V sin alpha) tilts the estimate.
    let (without_deg, alpha0) = run_with(None);
    assert_eq!(alpha0, 0.0);
    assert!(without_deg > 0.5, "without: {without_deg} deg");
    // Given flow angles are used as they are: no estimate is made.
    let (given_samples, _) = turn_with_alpha(60.0, true);
    let mut f =
        PiSlerp::<f64>::new(PiSlerpParams { rest: None, ..PiSlerpParams::default() }, 1.0 / 60.0, given(att))
            .unwrap();
    run(&mut f, &given_samples);
    assert_eq!(f.state().angle_of_attack_rad(), 0.0);
}

#[test]
fn airspeed_rate_removes_the_acceleration_of_a_speed_change() {
    // Level, heading north, 10 s steady at 20 m/s, accelerating to 30 m/s at 1 m/s^2, then
    // steady: the accelerometer reads (dV/dt, 0, -g), an apparent 5.8 deg of pitch while
    // accelerating.
    let dt = 1.0 / 60.0;
    let q = DQuat::IDENTITY;
    let samples: Vec<_> = (0..(40.0 / dt) as usize)
        .map(|k| {
            let t = (k + 1) as f64 * dt;
            let (accel, v) = match t {
                t if t < 10.0 => (0.0, 20.0),
                t if t < 20.0 => (1.0, 10.0 + t),
                _ => (0.0, 30.0),
            };
            let (acc, mag) = readings(q, DVec3::new(accel, 0.0, 0.0));
            (Sample::new(dt, DVec3::ZERO, acc).with_mag(mag).with_mag_reference(MAG_REF).with_airspeed(v), q)
        })
        .collect();
    let max_error_deg = |airspeed_rate_tau_s: Option<f64>| {
        let p = PiSlerpParams { airspeed_rate_tau_s, rest: None, ..PiSlerpParams::default() };
        let mut f = PiSlerp::<f64>::new(p, dt, given(q)).unwrap();
        run(&mut f, &samples).iter().fold(0.0f64, |m, e| m.max(*e)).to_degrees()
    };
    let (with, without) = (max_error_deg(Some(1.0)), max_error_deg(None));
    // With it only the rate estimate's 1 s lag at the start and end of the change is left.
    assert!(with < 0.4, "with the airspeed rate: {with} deg (without {without})");
    assert!(without > 5.0 * with, "without: {without} deg");
}

#[test]
fn rest_detection_learns_the_bias_fast() {
    let q = DQuat::from_rotation_z(0.2);
    let bias = DVec3::new(0.01, 0.0, -0.01);
    // 30 s: the hand-held set's 4 s bias estimate, from rest at 1.5 s, needs about 21 s to come
    // within 1e-4 rad/s of the 0.014 rad/s bias.
    let samples = stationary(q, 30.0, 100.0, bias);
    let mut f = PiSlerp::<f64>::new(PiSlerpParams::hand_held(), 0.01, given(q)).unwrap();
    run(&mut f, &samples);
    assert!(f.status().at_rest);
    assert!((f.gyro_bias_rad_s() - bias).length() < 1e-4);
    let mut no_rest =
        PiSlerp::<f64>::new(PiSlerpParams { rest: None, ..PiSlerpParams::default() }, 0.01, given(q))
            .unwrap();
    run(&mut no_rest, &samples);
    assert!((no_rest.gyro_bias_rad_s() - bias).length() > 10.0 * (f.gyro_bias_rad_s() - bias).length());
}

/// The fixed-wing set rests on the ground, where a pitot reads its offset (here -1.5 m/s), and
/// learns the bias there as the hand-held set does.
#[test]
fn fixed_wing_rests_with_a_low_airspeed() {
    let q = DQuat::from_rotation_z(0.2);
    let bias = DVec3::new(0.01, 0.0, -0.01);
    let samples: Vec<_> =
        stationary(q, 20.0, 100.0, bias).into_iter().map(|(s, t)| (s.with_airspeed(-1.5), t)).collect();
    // The quick rest (2 s bias estimate) so that 20 s suffice; the airspeed rule is the same.
    let p = PiSlerpParams { rest: Some(RestDetection::quick()), ..PiSlerpParams::fixed_wing() };
    let mut f = PiSlerp::<f64>::new(p, 0.01, given(q)).unwrap();
    run(&mut f, &samples);
    assert!(f.status().at_rest);
    assert!((f.gyro_bias_rad_s() - bias).length() < 1e-4);
}

/// The fixed-wing set never rests without an airspeed (it cannot tell rest from calm cruise) nor
/// with one above `max_airspeed_m_s`.
#[test]
fn fixed_wing_does_not_rest_without_a_low_airspeed() {
    let q = DQuat::from_rotation_z(0.2);
    let samples = stationary(q, 20.0, 100.0, DVec3::new(0.01, 0.0, -0.01));
    for airspeed in [None, Some(5.5), Some(25.0)] {
        let mut f = PiSlerp::<f64>::new(PiSlerpParams::fixed_wing(), 0.01, given(q)).unwrap();
        for (s, _) in &samples {
            let s = match airspeed {
                Some(v) => s.with_airspeed(v),
                None => *s,
            };
            f.update(&s);
            assert!(!f.status().at_rest, "rest declared with airspeed {airspeed:?}");
        }
    }
}

/// A vehicle that starts to roll on the ground: a minute at rest (1 m/s of airspeed, gyro and
/// accelerometer still), then 3 s of a take-off roll's 2 m/s^2 forward, straight and level, then
/// 17 s at rest again. The accelerometer's norm changes by 0.20 m/s^2, within
/// `max_acc_error_m_s2`, its direction by 11.5 deg. With `max_acc_change_m_s2` (default 0.8
/// m/s^2) rest ends within the first second of the roll; judged by the norm alone (`inf`) it goes
/// on, and the tilt follows the acceleration at the rest's 10 s. Largest error measured: 1.56 deg
/// with the check, 2.31 with the norm alone (asked: below 0.8 times). Not far below: a steady
/// acceleration passes for rest again once the conditions have held for `min_duration_s` with the
/// low-pass, restarted where the last run of them broke, settled on it.
#[test]
fn rest_ends_when_the_vehicle_starts_to_roll() {
    let q = DQuat::from_rotation_z(0.7);
    let dt = 0.01;
    let forward_ned = q * DVec3::new(2.0, 0.0, 0.0);
    let samples: Vec<(Sample<f64>, DQuat)> = (0..8000)
        .map(|k| {
            let a_ned = if (6000..6300).contains(&k) { forward_ned } else { DVec3::ZERO };
            let (acc, mag) = readings(q, a_ned);
            let s = Sample::new(dt, DVec3::ZERO, acc)
                .with_mag(mag)
                .with_mag_reference(MAG_REF)
                .with_airspeed(1.0);
            (s, q)
        })
        .collect();
    let run_with = |max_acc_change_m_s2: f64| {
        let rest = RestDetection { max_acc_change_m_s2, ..RestDetection::default() };
        let p = PiSlerpParams { rest: Some(rest), ..PiSlerpParams::fixed_wing() };
        let mut f = PiSlerp::<f64>::new(p, dt, given(q)).unwrap();
        let (mut rested_before, mut rested_rolling, mut worst_deg) = (false, false, 0.0f64);
        for (k, (s, _)) in samples.iter().enumerate() {
            f.update(s);
            rested_before |= k == 5999 && f.status().at_rest;
            rested_rolling |= (6100..6150).contains(&k) && f.status().at_rest;
            worst_deg = worst_deg.max(angle_between(f.attitude(), q).to_degrees());
        }
        (rested_before, rested_rolling, worst_deg)
    };
    let (before, rolling, worst_deg) = run_with(RestDetection::default().max_acc_change_m_s2);
    let (before_n, rolling_n, worst_n_deg) = run_with(f64::INFINITY);
    assert!(before && !rolling, "rest before rolling {before}, while speeding up {rolling}");
    assert!(
        before_n && rolling_n,
        "norm alone: rest before rolling {before_n}, while speeding up {rolling_n}"
    );
    assert!(worst_deg < 0.8 * worst_n_deg, "{worst_deg} deg against {worst_n_deg}");
}

/// The rest's state (the accelerometer's low-pass and start, the bias snapshots) through 10
/// minutes of rests that begin and end (asked: more than 5 of them): 9 s of gravity, then 3 s in
/// which the accelerometer reads NaN, zero, 1e30, a 2 m/s^2 acceleration or gravity, 0.37 s each
/// in turn; a pitot that reads 1 m/s, is absent, or flickers between 1 m/s and NaN. Every number of
/// the state stays finite (the saved state is accepted back whole by `set_state`), and so does
/// the attitude.
#[test]
fn rest_state_stays_finite_through_bad_and_toggling_readings() {
    let q = DQuat::from_rotation_z(0.3);
    let (acc_g, mag) = readings(q, DVec3::ZERO);
    let dt = 0.01;
    for p in [PiSlerpParams::fixed_wing(), PiSlerpParams::consumer(), PiSlerpParams::hand_held()] {
        let mut f = PiSlerp::<f64>::new(p, dt, given(q)).unwrap();
        let (mut rests, mut was_at_rest) = (0, false);
        for k in 0..60_000usize {
            let acc = match (k / 37) % 6 {
                _ if (k / 300) % 4 != 0 => acc_g,
                0 => DVec3::splat(f64::NAN),
                1 => DVec3::ZERO,
                2 => DVec3::splat(1e30),
                3 => acc_g + q.conjugate() * DVec3::new(2.0, 0.0, 0.0),
                _ => acc_g,
            };
            let mut s = Sample::new(dt, DVec3::splat(0.002), acc).with_mag(mag).with_mag_reference(MAG_REF);
            match (k / 700) % 3 {
                0 => {}
                1 => s = s.with_airspeed(1.0),
                _ => s = s.with_airspeed(if (k / 53) % 2 == 0 { 1.0 } else { f64::NAN }),
            }
            f.update(&s);
            rests += usize::from(f.status().at_rest && !was_at_rest);
            was_at_rest = f.status().at_rest;
            let state = f.state();
            assert!(f.set_state(state), "step {k}: the state is no longer finite");
            let a = f.attitude();
            assert!(a.is_finite() && (a.length() - 1.0).abs() < 1e-6, "step {k}: {a:?}");
        }
        assert!(rests > 5, "{rests} rests: the test should make rests begin and end");
    }
}

/// `max_acc_change_m_s2` must be above zero (infinity: no check), refused by name otherwise.
#[test]
fn invalid_acc_change_is_refused() {
    let with = |c: f64| PiSlerpParams {
        rest: Some(RestDetection { max_acc_change_m_s2: c, ..RestDetection::default() }),
        ..PiSlerpParams::default()
    };
    for c in [f64::NAN, 0.0, -0.5] {
        let err = PiSlerp::<f64>::new(with(c), 0.01, Initialisation::FirstSample).unwrap_err();
        assert_eq!(err.name, "rest.max_acc_change_m_s2", "{c}");
    }
    assert!(PiSlerp::<f64>::new(with(f64::INFINITY), 0.01, Initialisation::FirstSample).is_ok());
}

#[test]
fn initialises_from_the_first_valid_sample() {
    let q = DQuat::from_rotation_z(-2.0) * DQuat::from_rotation_y(0.2) * DQuat::from_rotation_x(-0.4);
    let samples = stationary(q, 1.0, 60.0, DVec3::ZERO);
    let mut f =
        PiSlerp::<f64>::new(PiSlerpParams::default(), 1.0 / 60.0, Initialisation::FirstSample).unwrap();
    assert!(f.status().initialising);
    let mut bad = samples[0].0;
    bad.acc_m_s2 = DVec3::ZERO;
    f.update(&bad);
    assert!(f.status().initialising && f.status().acc_rejected);
    f.update(&samples[0].0);
    assert!(!f.status().initialising);
    assert!(angle_between(f.attitude(), q) < 1e-9);
}

#[test]
fn heading_relative_to_magnetic_north_without_a_reference() {
    let q = DQuat::from_rotation_z(0.5);
    let mut samples = stationary(q, 5.0, 60.0, DVec3::ZERO);
    for (s, _) in samples.iter_mut() {
        s.mag_ref_ned_nt = None;
    }
    let mut f =
        PiSlerp::<f64>::new(PiSlerpParams::default(), 1.0 / 60.0, Initialisation::FirstSample).unwrap();
    run(&mut f, &samples);
    let declination = MAG_REF.y.atan2(MAG_REF.x);
    let yaw = to_euler_zyx(f.attitude()).yaw_rad;
    assert!((yaw - (0.5 - declination)).abs() < 1e-9, "{yaw}");
}

#[test]
fn state_round_trip_and_reset() {
    let q = DQuat::from_rotation_y(0.3);
    let samples = stationary(q, 2.0, 60.0, DVec3::new(0.01, 0.0, 0.0));
    let mut f = PiSlerp::<f64>::new(PiSlerpParams::default(), 1.0 / 60.0, given(q)).unwrap();
    run(&mut f, &samples[..60]);
    let saved = f.state();
    // Saved between two corrections (its attitude's norm a few ulp off 1): restored as it was.
    assert!(saved.since_correction_s() > 0.0 && f.status().correction_skipped);
    let mut g = f.clone();
    run(&mut f, &samples[60..]);
    assert!(g.set_state(saved));
    run(&mut g, &samples[60..]);
    assert_eq!(f.attitude(), g.attitude());
    // (A state with a non-finite number or a zero attitude is refused: the unit test in
    // `pi_slerp/state_tests.rs`, which can build one.)
    g.reset();
    assert_eq!(g.attitude(), q);
    assert_eq!(g.state().gyro_bias_rad_s(), DVec3::ZERO);
}

#[test]
fn config_errors_name_the_parameter() {
    let bad = |p: PiSlerpParams| PiSlerp::<f64>::new(p, 0.01, Initialisation::FirstSample).unwrap_err().name;
    assert_eq!(
        bad(PiSlerpParams {
            gains: Gains::TimeConstants { tau_s: -1.0, bias_tau_s: 10.0 },
            ..Default::default()
        }),
        "tau_s"
    );
    assert_eq!(
        bad(PiSlerpParams {
            gains: Gains::TimeConstants { tau_s: 1.0, bias_tau_s: f64::NAN },
            ..Default::default()
        }),
        "bias_tau_s"
    );
    assert_eq!(bad(PiSlerpParams::paper(1.5, 0.0)), "kp");
    assert_eq!(bad(PiSlerpParams { acc_gate_min_g: 1.3, ..Default::default() }), "acc_gate_max_g");
    assert_eq!(bad(PiSlerpParams { max_dt_s: 0.0, ..Default::default() }), "max_dt_s");
    assert_eq!(bad(PiSlerpParams { mag_bias_tau_s: Some(-5.0), ..Default::default() }), "mag_bias_tau_s");
    assert_eq!(
        bad(PiSlerpParams { error_gain_max_rate_deg_s: f64::NAN, ..Default::default() }),
        "error_gain_max_rate_deg_s"
    );
    assert_eq!(
        bad(PiSlerpParams { error_gain_ref_deg: Some(0.0), ..Default::default() }),
        "error_gain_ref_deg"
    );
    assert_eq!(bad(PiSlerpParams { error_gain_tau_s: 0.0, ..Default::default() }), "error_gain_tau_s");
    assert_eq!(
        bad(PiSlerpParams {
            mag_gate: Some(MagGate { max_norm_error: -0.1, ..MagGate::default() }),
            ..Default::default()
        }),
        "mag_gate.max_norm_error"
    );
    assert_eq!(
        PiSlerp::<f64>::new(PiSlerpParams::default(), 0.0, Initialisation::FirstSample).unwrap_err().name,
        "nominal_dt_s"
    );
    let e =
        PiSlerp::<f64>::new(PiSlerpParams::paper(1.5, 0.0), 0.01, Initialisation::FirstSample).unwrap_err();
    assert_eq!(e.to_string(), "parameter `kp`: a SLERP fraction in [0, 1] (got 1.5)");
}

#[test]
fn small_rotation_and_exact_steps_agree_on_a_slow_turn() {
    let samples = coordinated_turn(0.3, 25.0, 60.0, 60.0, DVec3::ZERO);
    let run_with = |step| {
        let p = PiSlerpParams { gyro_step: step, rest: None, ..PiSlerpParams::default() };
        let mut f = PiSlerp::<f64>::new(p, 1.0 / 60.0, given(turn_start(0.3))).unwrap();
        rms(&run(&mut f, &samples))
    };
    // The exact step follows the exact rates (what is left, 2.9e-6 rad, is the second order of
    // the interval's mean readings turned to the correction's sample, `interval_readings`, with
    // the default correction after every 2 deg of this 6.9 deg/s turn, 17 samples; 1.2e-6 rad at
    // 0.2 s, below 1e-6 at 0.05 s); eq. 5's second-order error (about 2e-7 rad a step here, always
    // the same way) is held by the correction at a steady few 1e-5 rad.
    let (exact, small) = (run_with(GyroStep::Exact), run_with(GyroStep::SmallRotations));
    assert!(exact < 4e-6, "{exact}");
    assert!(small < 5e-4 && small > exact, "{small}");
}

#[test]
fn accelerometer_bias_is_learned_in_turns() {
    // Ten minutes of a coordinated turn with a constant body-frame accelerometer bias of
    // 0.1 m/s^2 per axis (0.6 deg of tilt if taken for gravity): the body turns under the bias, so
    // it can be told from a tilt error.
    let bias = DVec3::new(0.1, -0.1, 0.1);
    let mut samples = coordinated_turn(0.4, 25.0, 600.0, 60.0, DVec3::ZERO);
    for (s, _) in samples.iter_mut() {
        s.acc_m_s2 += bias;
    }
    let run_with = |acc_bias_tau_s| {
        let p = PiSlerpParams { acc_bias_tau_s, rest: None, ..PiSlerpParams::default() };
        let mut f = PiSlerp::<f64>::new(p, 1.0 / 60.0, given(turn_start(0.4))).unwrap();
        let err = run(&mut f, &samples);
        let n = err.len();
        (rms(&err[n / 2..]).to_degrees(), f.state().acc_bias_m_s2())
    };
    let (with, learned) = run_with(Some(100.0));
    let (without, none) = run_with(None);
    assert_eq!(none, DVec3::ZERO);
    assert!((learned - bias).length() < 0.5 * bias.length(), "learned {learned:?}");
    assert!(with < 0.5 * without, "with {with} deg, without {without} deg");
}

#[test]
fn rate_dependent_gain_keeps_up_with_a_gyro_scale_error_during_rotation() {
    // The tumbling body (rates up to ~0.6 rad/s) read by a gyro with a 0.5 % scale-factor error: the
    // attitude error it adds grows with the rotation, so the correction that scales with the
    // rate holds the attitude closer than one with the same slow time constant throughout.
    let mut samples = tumbling(300.0, DVec3::ZERO);
    for (s, _) in samples.iter_mut() {
        s.gyr_rad_s *= 1.005;
    }
    let rms_last_100_s_deg = |rate_gain_ref_deg_s: Option<f64>| {
        let params = PiSlerpParams {
            gains: Gains::TimeConstants { tau_s: 150.0, bias_tau_s: f64::INFINITY },
            rate_gain_ref_deg_s,
            error_gain_ref_deg: None,
            hard_iron: None,
            rest: None,
            // The magnetometer calibration fits the attitude errors of this tumble for
            // calibration (12.5 deg with it, 8.5 without): off.
            mag_calibration: None,
            ..PiSlerpParams::default()
        };
        let mut f = PiSlerp::<f64>::new(params, 0.01, given(samples[0].1)).unwrap();
        let err = run(&mut f, &samples);
        rms(&err[err.len() - 10_000..]).to_degrees()
    };
    let fixed = rms_last_100_s_deg(None);
    let scaled = rms_last_100_s_deg(Some(20.0));
    eprintln!("rate-dependent {scaled} deg vs fixed {fixed} deg");
    assert!(scaled < 0.5 * fixed, "rate-dependent {scaled} deg vs fixed {fixed} deg");
    // About the drift (0.5 % of ~0.5 rad/s) times the shortened time constant (~60 s): ~8 deg.
    assert!(scaled < 12.0, "{scaled} deg");
}

#[test]
fn rate_dependent_gain_is_refused_unless_positive() {
    for bad in [0.0, -1.0, f64::NAN] {
        let params = PiSlerpParams { rate_gain_ref_deg_s: Some(bad), ..PiSlerpParams::default() };
        let e = PiSlerp::<f64>::new(params, 0.01, Initialisation::FirstSample).unwrap_err();
        assert!(e.to_string().contains("rate_gain_ref_deg_s"), "{e}");
    }
}

#[test]
fn mag_bias_loop_learns_a_body_fixed_offset_and_removes_its_heading_error() {
    // The tumbling body with a 4000 nT body-fixed offset (a sixth of the field) and the sphere fit
    // off: the loop finds the offset from the residual against the given reference, and the
    // heading follows the truth again; without it the offset turns the heading back and forth.
    let offset = DVec3::new(4000.0, -2500.0, 1500.0);
    let samples = tumbling(600.0, offset);
    let final_run = |mag_bias_tau_s: Option<f64>| {
        let params = PiSlerpParams {
            gains: TAU_20_S,
            mag_bias_tau_s,
            hard_iron: None,
            mag_gate: None,
            mag_calibration: None,
            ..PiSlerpParams::default()
        };
        let mut f = PiSlerp::<f64>::new(params, 0.01, given(samples[0].1)).unwrap();
        let err = run(&mut f, &samples);
        (rms(&err[err.len() - 10_000..]).to_degrees(), f.state().mag_bias_nt())
    };
    let (with_deg, learned) = final_run(Some(30.0));
    assert!((learned - offset).length() < 200.0, "learned {learned} vs {offset}");
    let (without_deg, zero) = final_run(None);
    assert_eq!(zero, DVec3::ZERO);
    assert!(with_deg < 0.5 && without_deg > 3.0 * with_deg, "with {with_deg} deg, without {without_deg} deg");
}

#[test]
fn mag_bias_loop_needs_a_reference_in_the_samples() {
    // Without a given reference the filter builds its own from the first reading (offset
    // included): the loop has nothing to compare with and stays at zero.
    let offset = DVec3::new(4000.0, 0.0, 0.0);
    let mut samples = tumbling(60.0, offset);
    for (s, _) in samples.iter_mut() {
        s.mag_ref_ned_nt = None;
    }
    let params = PiSlerpParams { mag_bias_tau_s: Some(30.0), hard_iron: None, ..PiSlerpParams::default() };
    let mut f = PiSlerp::<f64>::new(params, 0.01, given(samples[0].1)).unwrap();
    run(&mut f, &samples);
    assert_eq!(f.state().mag_bias_nt(), DVec3::ZERO);
}

#[test]
fn error_gain_speeds_up_against_a_gyro_bias_the_slow_loop_cannot_follow() {
    // A 1.3 deg/s gyro bias (a consumer part's) against the 150 s correction: the error persists,
    // the loop speeds up and learns the bias; with the error gain off the slow loop lags far behind.
    let q0 = DQuat::from_rotation_z(0.4) * DQuat::from_rotation_y(0.1);
    let bias = DVec3::new(0.01, -0.02, 0.005);
    let samples = stationary(q0, 600.0, 60.0, bias);
    let last_minute = |error_gain_ref_deg: Option<f64>| {
        let params = PiSlerpParams {
            gains: Gains::TimeConstants { tau_s: 150.0, bias_tau_s: 300.0 },
            error_gain_ref_deg,
            rest: None,
            acc_bias_tau_s: None,
            mag_bias_tau_s: None,
            mag_calibration: None,
            ..PiSlerpParams::default()
        };
        let mut f = PiSlerp::<f64>::new(params, 1.0 / 60.0, given(q0)).unwrap();
        let err = run(&mut f, &samples);
        (rms(&err[err.len() - 3600..]).to_degrees(), (f.gyro_bias_rad_s() - bias).length())
    };
    let (adaptive_deg, adaptive_bias_err) = last_minute(Some(2.0));
    let (fixed_deg, fixed_bias_err) = last_minute(None);
    assert!(adaptive_deg < 0.25 * fixed_deg, "adaptive {adaptive_deg} deg, fixed {fixed_deg} deg");
    assert!(adaptive_bias_err < 0.25 * fixed_bias_err, "{adaptive_bias_err} vs {fixed_bias_err} rad/s");
}

#[test]
fn error_gain_leaves_zero_mean_disturbances_to_the_slow_loop() {
    // An accelerometer shaken by a zero-mean disturbance (0.6 m/s^2, 3.5 deg of apparent tilt,
    // changing every second) on a still, bias-free body: the low-passed error stays small, so
    // the correction keeps (almost) its nominal speed and the attitude its (small) error.
    let q = DQuat::from_rotation_z(0.7);
    let mut samples = stationary(q, 300.0, 60.0, DVec3::ZERO);
    let mut state = 0x2545_f491_4f6c_dd1d_u64;
    let mut shake = DVec3::ZERO;
    for (i, (s, _)) in samples.iter_mut().enumerate() {
        if i % 60 == 0 {
            let mut next = || {
                state ^= state << 13;
                state ^= state >> 7;
                state ^= state << 17;
                (state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
            };
            shake = DVec3::new(next(), next(), 0.0) * 0.6;
        }
        s.acc_m_s2 += shake;
    }
    let run_with = |error_gain_ref_deg: Option<f64>| {
        let params = PiSlerpParams { error_gain_ref_deg, rest: None, ..PiSlerpParams::default() };
        let mut f = PiSlerp::<f64>::new(params, 1.0 / 60.0, given(q)).unwrap();
        let err = run(&mut f, &samples);
        (rms(&err).to_degrees(), f.state().persistent_error_ned_rad().length().to_degrees())
    };
    let (adaptive_deg, lp_deg) = run_with(Some(2.0));
    let (fixed_deg, _) = run_with(None);
    assert!(lp_deg < 1.0, "low-passed error {lp_deg} deg");
    assert!(adaptive_deg < 1.2 * fixed_deg, "adaptive {adaptive_deg} deg, fixed {fixed_deg} deg");
}

#[test]
fn error_gain_does_not_follow_a_turn_it_cannot_correct() {
    // Four minutes of a 30 deg coordinated turn without an airspeed: the accelerometer's attitude
    // is tilted by the bank for as long as the turn lasts, a persistent error that is not the
    // gyro's. The speed-up holds back (the turn is faster than its 5 deg/s limit), so the filter
    // drifts no further than without it; speeding up regardless follows the tilted reference.
    let mut samples = coordinated_turn(30f64.to_radians(), 25.0, 240.0, 60.0, DVec3::ZERO);
    for (s, _) in samples.iter_mut() {
        s.airspeed_m_s = None;
    }
    let final_error_deg = |error_gain_ref_deg: Option<f64>, max_rate_deg_s: f64| {
        let params = PiSlerpParams {
            error_gain_ref_deg,
            error_gain_max_rate_deg_s: max_rate_deg_s,
            ..PiSlerpParams::default()
        };
        let mut f = PiSlerp::<f64>::new(params, 1.0 / 60.0, given(turn_start(30f64.to_radians()))).unwrap();
        run(&mut f, &samples).last().unwrap().to_degrees()
    };
    let off = final_error_deg(None, 5.0);
    let held = final_error_deg(Some(2.0), 5.0);
    let regardless = final_error_deg(Some(2.0), f64::INFINITY);
    assert!(held <= 1.01 * off, "held back {held} deg, off {off} deg");
    assert!(regardless > 2.0 * held, "regardless {regardless} deg, held back {held} deg");
}

/// A slow, gentle turn in calm air (1.1 deg/s, 2.9 deg of bank at 25 m/s): to the gyro and
/// accelerometer alone it looks like rest (gyro under 2 deg/s, |a| within 0.01 g of 1 g). With an
/// airspeed above `max_airspeed_m_s` rest is never declared, so the turn rate is not learnt as
/// gyro bias.
#[test]
fn calm_cruise_is_never_rest() {
    let bias = DVec3::new(0.5f64.to_radians(), 0.0, 0.0);
    let samples = coordinated_turn(0.05, 25.0, 300.0, 60.0, bias);
    let mut f =
        PiSlerp::<f64>::new(PiSlerpParams::fixed_wing(), 1.0 / 60.0, given(turn_start(0.05))).unwrap();
    for (s, _) in &samples {
        f.update(s);
        assert!(!f.status().at_rest, "rest declared at airspeed {:?}", s.airspeed_m_s);
    }
    // The hand-held set, which judges rest without the airspeed, is fooled: the check can fail.
    let mut fooled = PiSlerp::<f64>::new(
        PiSlerpParams {
            rest: Some(RestDetection { max_airspeed_m_s: f64::INFINITY, ..RestDetection::default() }),
            ..PiSlerpParams::default()
        },
        1.0 / 60.0,
        given(turn_start(0.05)),
    )
    .unwrap();
    let rested = samples.iter().any(|(s, _)| {
        fooled.update(s);
        fooled.status().at_rest
    });
    assert!(rested, "without the airspeed condition the slow turn should look like rest");
}

/// A flight that starts on the ground: 6 minutes at rest with the pitot reading 1 m/s, where rest
/// detection learns a 0.5 deg/s gyro bias (its 60 s estimate), then 5 minutes of the slow turn of
/// [`calm_cruise_is_never_rest`] at 25 m/s. The bias learnt on the ground is kept in flight (the
/// PI integral refines it, no rest needed): within 0.05 deg/s at the end. Judged without the
/// airspeed, the turn is taken as rest and its rate (1.1 deg/s) learnt as bias.
#[test]
fn bias_learnt_on_the_ground_is_kept_in_flight() {
    let bias = DVec3::new(0.5f64.to_radians(), 0.2f64.to_radians(), -0.3f64.to_radians());
    let ground: Vec<_> = stationary(turn_start(0.05), 360.0, 60.0, bias)
        .into_iter()
        .map(|(s, q)| (s.with_airspeed(1.0), q))
        .collect();
    let flight = coordinated_turn(0.05, 25.0, 300.0, 60.0, bias);
    let bias_error_deg_s = |params: PiSlerpParams| {
        let mut f = PiSlerp::<f64>::new(params, 1.0 / 60.0, given(turn_start(0.05))).unwrap();
        run(&mut f, &ground);
        assert!(f.status().at_rest, "not at rest on the ground");
        let on_ground = (f.gyro_bias_rad_s() - bias).length().to_degrees();
        run(&mut f, &flight);
        (on_ground, (f.gyro_bias_rad_s() - bias).length().to_degrees())
    };
    let (ground_err, flight_err) = bias_error_deg_s(PiSlerpParams::fixed_wing());
    assert!(ground_err < 0.01, "bias error on the ground {ground_err} deg/s");
    assert!(flight_err < 0.05, "bias error after the flight {flight_err} deg/s");
    let no_airspeed_rule = PiSlerpParams {
        rest: Some(RestDetection { max_airspeed_m_s: f64::INFINITY, ..RestDetection::default() }),
        ..PiSlerpParams::default()
    };
    let (_, fooled) = bias_error_deg_s(no_airspeed_rule);
    assert!(fooled > 0.5, "without the airspeed condition: {fooled} deg/s");
}

/// A vehicle that starts to move more slowly than the rest conditions see: 5 minutes at rest
/// (pitot 1 m/s), then 2 s of a creep about the vertical at 1 deg/s (under the 2 deg/s
/// threshold: still rest), then a 10 deg/s turn that ends the rest. Two gyros: a 0.005 deg/s
/// bias, which the fixed-wing set's 60 s rest estimate learns, and a 0.5 deg/s one, which turns
/// the coarse-gyro switch on and is learnt by its 2 s estimate. With the hold-back (2 s, the
/// default) the estimate ends within 0.004 and 0.009 deg/s of the bias; without it the rest took
/// in the creep's rate, 0.44 and 0.57 deg/s off (the small bias's 60 s estimate took in 0.03 deg/s
/// of it, passed the switch's threshold, and the 2 s estimate then learnt the rest of the creep).
#[test]
fn a_slow_start_at_the_end_of_a_rest_is_not_learnt_as_bias() {
    let dt = 1.0 / 60.0;
    let q0 = DQuat::IDENTITY;
    let samples = |bias: DVec3| {
        let mut samples: Vec<_> =
            stationary(q0, 300.0, 60.0, bias).into_iter().map(|(s, q)| (s.with_airspeed(1.0), q)).collect();
        let mut yaw = 0.0;
        for (rate_deg_s, seconds) in [(1.0f64, 2.0), (10.0, 3.0)] {
            let rate = rate_deg_s.to_radians();
            for _ in 0..(seconds / dt) as usize {
                yaw += rate * dt;
                let q = DQuat::from_rotation_z(yaw);
                let (acc, mag) = readings(q, DVec3::ZERO);
                let s = Sample::new(dt, DVec3::new(0.0, 0.0, rate) + bias, acc)
                    .with_mag(mag)
                    .with_mag_reference(MAG_REF)
                    .with_airspeed(1.0);
                samples.push((s, q));
            }
        }
        samples
    };
    let bias_error_deg_s = |bias: DVec3, holdback_s: f64| {
        let rest = RestDetection { bias_holdback_s: holdback_s, ..RestDetection::default() };
        let params = PiSlerpParams { rest: Some(rest), ..PiSlerpParams::fixed_wing() };
        let mut f = PiSlerp::<f64>::new(params, dt, given(q0)).unwrap();
        let mut rested = false;
        for (s, _) in &samples(bias) {
            f.update(s);
            rested |= f.status().at_rest;
        }
        assert!(rested && !f.status().at_rest, "the rest should end in the turn");
        (f.gyro_bias_rad_s() - bias).length().to_degrees()
    };
    let holdback_s = RestDetection::default().bias_holdback_s;
    for (bias_deg_s, held_max, taken_in_min) in [(0.005f64, 0.01, 0.1), (0.5, 0.05, 0.4)] {
        let bias = DVec3::new(bias_deg_s.to_radians(), 0.0, 0.0);
        let held = bias_error_deg_s(bias, holdback_s);
        let taken_in = bias_error_deg_s(bias, 0.0);
        assert!(held < held_max, "bias {bias_deg_s} deg/s, with the hold-back: {held} deg/s");
        assert!(taken_in > taken_in_min, "bias {bias_deg_s} deg/s, without it: {taken_in} deg/s");
    }
}

/// The hold-back is checked when the filter is built: NaN, negative and infinite are refused by
/// name, zero (no hold-back) is accepted.
#[test]
fn invalid_bias_holdback_is_refused() {
    let with = |h: f64| PiSlerpParams {
        rest: Some(RestDetection { bias_holdback_s: h, ..RestDetection::default() }),
        ..PiSlerpParams::default()
    };
    for h in [f64::NAN, -1.0, f64::INFINITY] {
        let err = PiSlerp::<f64>::new(with(h), 0.01, Initialisation::FirstSample).unwrap_err();
        assert_eq!(err.name, "rest.bias_holdback_s", "{h}");
    }
    assert!(PiSlerp::<f64>::new(with(0.0), 0.01, Initialisation::FirstSample).is_ok());
}

/// `bias_tau_s < tau_s` (an integral faster than its proportional loop) is refused when the filter
/// is built, with a message naming both keys; so is its per-sample form `ki > kp^2`.
#[test]
fn integral_faster_than_its_loop_is_refused() {
    let p = PiSlerpParams {
        gains: Gains::TimeConstants { tau_s: 150.0, bias_tau_s: 100.0 },
        ..PiSlerpParams::default()
    };
    let e = PiSlerp::<f64>::new(p, 0.01, Initialisation::FirstSample).unwrap_err();
    assert_eq!(e.name, "bias_tau_s");
    assert!(e.to_string().contains("tau_s and bias_tau_s"), "{e}");
    let ok = PiSlerpParams {
        gains: Gains::TimeConstants { tau_s: 150.0, bias_tau_s: 150.0 },
        ..PiSlerpParams::default()
    };
    assert!(PiSlerp::<f64>::new(ok, 0.01, Initialisation::FirstSample).is_ok());
    let e = PiSlerp::<f64>::new(PiSlerpParams::paper(0.001, 2e-6), 0.01, Initialisation::FirstSample)
        .unwrap_err();
    assert!(e.to_string().contains("kp and ki together"), "{e}");
}

/// A search of parameter space for runaways: every accepted combination of the correction time
/// constant, the integral's, the error-dependent, the rate-dependent and the start speed-ups, on a 10-minute
/// 30 deg turn with a gyro of 0.1 deg/s bias per axis and 0.5 % scale, keeps the error bounded
/// (below 45 deg: the slowest accepted loop, tau 150 s without speed-ups, holds the turn's
/// effective 0.2 deg/s error near `b tau` = 30 deg; a runaway goes to 180), and every refused one is refused
/// for the stability condition.
#[test]
fn no_accepted_parameter_set_runs_away() {
    let bias = DVec3::splat(0.1f64.to_radians());
    let samples: Vec<_> = coordinated_turn(0.52, 25.0, 600.0, 60.0, bias)
        .into_iter()
        .map(|(mut s, q)| {
            s.gyr_rad_s *= 1.005;
            (s, q)
        })
        .collect();
    let q0 = turn_start(0.52);
    let mut worst = (0.0f64, String::new());
    let (mut accepted, mut refused) = (0, 0);
    for tau_s in [1.0, 5.0, 20.0, 150.0] {
        for ratio in [0.5, 1.0, 2.0, 10.0] {
            for error_gain_ref_deg in [None, Some(0.5), Some(2.0)] {
                for rate_gain_ref_deg_s in [None, Some(5.0), Some(20.0)] {
                    for start_speed_up in [None, Some(10.0)] {
                        let p = PiSlerpParams {
                            gains: Gains::TimeConstants { tau_s, bias_tau_s: tau_s * ratio },
                            error_gain_ref_deg,
                            rate_gain_ref_deg_s,
                            start_speed_up,
                            ..PiSlerpParams::default()
                        };
                        let Ok(mut f) = PiSlerp::<f64>::new(p, 1.0 / 60.0, given(q0)) else {
                            assert!(ratio < 1.0, "refused: tau {tau_s} ratio {ratio}");
                            refused += 1;
                            continue;
                        };
                        accepted += 1;
                        let max = run(&mut f, &samples).into_iter().fold(0.0, f64::max).to_degrees();
                        if max > worst.0 {
                            worst = (
                                max,
                                format!(
                                    "tau {tau_s} ratio {ratio} err {error_gain_ref_deg:?} rate {rate_gain_ref_deg_s:?} start {start_speed_up:?}"
                                ),
                            );
                        }
                    }
                }
            }
        }
    }
    assert_eq!((accepted, refused), (216, 72));
    assert!(worst.0 < 45.0, "largest error {:.1} deg with {}", worst.0, worst.1);
}
