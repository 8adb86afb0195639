//! gyro-only, Mahony and Madgwick: convergence, heading, 6-axis fallback, config errors.

mod common;

use common::*;
use glam::{DQuat, DVec3};
use pislerp_estimator::{
    AttitudeEstimator, GyroOnly, GyroOnlyParams, Initialisation, Madgwick, MadgwickParams, Mahony,
    MahonyParams,
};
use pislerp_quat::{angle_between, to_euler_zyx};

/// Each baseline with the steady error it can reach on exact data (deg). Madgwick's step is a
/// *normalised* gradient, so even at the solution each step moves by `beta dt` (0.08 rad/s x
/// 0.01 s = 0.046 deg) in the direction of the rounding residue: it jitters at that level.
/// Mahony runs with its proportional part alone here: the default integral (0.001 1/s^2, a 700 s
/// slow root with `kp` 0.7) takes part of a start error for a bias and gives it back over many
/// minutes; the integral has its own test (`mahony_integral_removes_a_constant_gyro_bias`).
fn all_baselines(init: Initialisation<DQuat>) -> Vec<(&'static str, Box<dyn AttitudeEstimator<f64>>, f64)> {
    let madgwick_jitter_deg = 2.0 * (MadgwickParams::default().beta_rad_s * 0.01).to_degrees();
    let mahony_p = MahonyParams { ki_per_s2: 0.0, ..MahonyParams::default() };
    vec![
        ("mahony", Box::new(Mahony::new(mahony_p, init).unwrap()), 1e-6),
        ("madgwick", Box::new(Madgwick::new(MadgwickParams::default(), init).unwrap()), madgwick_jitter_deg),
    ]
}

#[test]
fn baselines_converge_to_the_true_attitude_from_an_error() {
    let q = DQuat::from_rotation_z(2.0) * DQuat::from_rotation_y(-0.3) * DQuat::from_rotation_x(0.6);
    let samples = stationary(q, 120.0, 100.0, DVec3::ZERO);
    let start = q * DQuat::from_rotation_x(0.3) * DQuat::from_rotation_z(0.4);
    for (name, mut est, tol_deg) in all_baselines(Initialisation::Given(start)) {
        let err = run(est.as_mut(), &samples);
        assert!(err[0] > 0.3, "{name}");
        let last = err.last().unwrap().to_degrees();
        assert!(last < tol_deg.max(0.01), "{name}: {last} deg");
    }
}

#[test]
fn baselines_use_true_north_from_the_reference_field() {
    let q = DQuat::from_rotation_z(-0.7);
    let samples = stationary(q, 2.0, 100.0, DVec3::ZERO);
    for (name, mut est, tol_deg) in all_baselines(Initialisation::FirstSample) {
        let err = run(est.as_mut(), &samples);
        let last = err.last().unwrap().to_degrees();
        assert!(last < tol_deg, "{name}: {last} deg");
    }
}

#[test]
fn baselines_fall_back_to_six_axes_without_a_magnetometer() {
    let q = DQuat::from_rotation_z(1.0) * DQuat::from_rotation_x(0.2);
    let mut samples = stationary(q, 60.0, 100.0, DVec3::ZERO);
    for (s, _) in samples.iter_mut() {
        s.mag_nt = None;
    }
    // Start with a tilt error and a heading error: tilt is corrected, heading is kept.
    let start = DQuat::from_rotation_z(1.3) * DQuat::from_rotation_x(0.3);
    for (name, mut est, tol_deg) in all_baselines(Initialisation::Given(start)) {
        run(est.as_mut(), &samples);
        let (e, t) = (to_euler_zyx(est.attitude()), to_euler_zyx(q));
        let roll_err = (e.roll_rad - t.roll_rad).abs().to_degrees();
        assert!(roll_err < tol_deg.max(0.01), "{name} roll error {roll_err} deg");
        assert!((e.yaw_rad - 1.3).abs().to_degrees() < 0.5, "{name} yaw {}", e.yaw_rad.to_degrees());
    }
}

#[test]
fn mahony_integral_removes_a_constant_gyro_bias() {
    let q = DQuat::from_rotation_z(0.3);
    let bias = DVec3::new(0.01, -0.005, 0.008);
    let samples = stationary(q, 300.0, 100.0, bias);
    let params = MahonyParams { kp_per_s: 1.0, ki_per_s2: 0.1, ..MahonyParams::default() };
    let mut m = Mahony::new(params, Initialisation::Given(q)).unwrap();
    let err = run(&mut m, &samples);
    assert!((m.integral_rad_s() + bias).length() < 1e-5);
    assert!(err.last().unwrap().to_degrees() < 1e-3);
}

#[test]
fn gyro_only_integrates_exact_rates_exactly() {
    let samples = coordinated_turn(0.4, 25.0, 60.0, 60.0, DVec3::ZERO);
    for step in [pislerp_estimator::GyroStep::Exact, pislerp_estimator::GyroStep::SmallRotations] {
        let mut g = GyroOnly::new(
            GyroOnlyParams { gyro_step: step, ..Default::default() },
            Initialisation::Given(turn_start(0.4)),
        )
        .unwrap();
        let err = run(&mut g, &samples);
        assert!(*err.last().unwrap() < 1e-3, "{step:?}: {}", err.last().unwrap());
    }
    // A bias makes it drift: |b| t.
    let bias = DVec3::new(0.0, 0.0, 1e-3);
    let samples = stationary(DQuat::IDENTITY, 100.0, 60.0, bias);
    let mut g = GyroOnly::new(GyroOnlyParams::default(), Initialisation::Given(DQuat::IDENTITY)).unwrap();
    let err = run(&mut g, &samples);
    assert!((err.last().unwrap() - 0.1).abs() < 1e-6);
}

#[test]
fn baseline_config_errors_name_the_parameter() {
    let init = Initialisation::<DQuat>::FirstSample;
    assert_eq!(
        Mahony::<f64>::new(MahonyParams { kp_per_s: -1.0, ..Default::default() }, init).unwrap_err().name,
        "kp_per_s"
    );
    assert_eq!(
        Mahony::<f64>::new(MahonyParams { ki_per_s2: f64::NAN, ..Default::default() }, init)
            .unwrap_err()
            .name,
        "ki_per_s2"
    );
    assert_eq!(
        Madgwick::<f64>::new(MadgwickParams { beta_rad_s: f64::INFINITY, ..Default::default() }, init)
            .unwrap_err()
            .name,
        "beta_rad_s"
    );
    assert_eq!(
        GyroOnly::<f64>::new(GyroOnlyParams { max_dt_s: -1.0, ..Default::default() }, init).unwrap_err().name,
        "max_dt_s"
    );
}

#[test]
fn reset_returns_to_the_initial_attitude() {
    let q = DQuat::from_rotation_y(0.2);
    let samples = stationary(DQuat::IDENTITY, 1.0, 60.0, DVec3::new(0.1, 0.0, 0.0));
    for (name, mut est, _) in all_baselines(Initialisation::Given(q)) {
        run(est.as_mut(), &samples);
        assert!(angle_between(est.attitude(), q) > 1e-3, "{name}");
        est.reset();
        assert_eq!(est.attitude(), q, "{name}");
    }
}

/// Gyro-only's first-sample start takes its heading from the magnetometer, as the paper's
/// comparison curve starts from the accelerometer/magnetometer attitude (not yaw 0).
#[test]
fn gyro_only_first_sample_start_has_the_magnetometer_heading() {
    let q = DQuat::from_rotation_z(1.0) * DQuat::from_rotation_x(0.1);
    let samples = stationary(q, 1.0, 60.0, DVec3::ZERO);
    let mut g = GyroOnly::<f64>::new(GyroOnlyParams::default(), Initialisation::FirstSample).unwrap();
    g.update(&samples[0].0);
    g.update(&samples[1].0);
    let err = angle_between(g.attitude(), q).to_degrees();
    assert!(err < 0.01, "start off by {err} deg");
}
