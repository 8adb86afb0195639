//! A consumer gyro's bias and a hard iron larger than the earth's field, found in flight by
//! `pi-slerp`'s consumer set with an uncalibrated-magnetometer adjustment, when the flight did not
//! start on the ground (it starts in the air,
//! from the true attitude, with no rest): how long each takes, on the paper's flight plan over
//! Sao Carlos (total field 23 uT) with a 1 deg/s gyro bias per axis and a 40 uT hard iron per axis.

use glam::{DQuat, DVec3};
use pislerp_estimator::{AttitudeEstimator, Initialisation, PiSlerp, PiSlerpParams, Sample};
use pislerp_harness::scenario::{Scenario, load_config};

const PROFILE: &str = r#"
description = "test: 1 deg/s gyro bias, 40 uT hard iron per axis, consumer noise"
[gyroscope]
bias_deg_s = 1.0
noise_density_deg_s_sqrt_hz = 0.015
[accelerometer]
noise_density_m_s2_sqrt_hz = 2.2555e-3
[magnetometer]
hard_iron_nt = 40000.0
noise_std_nt = 300.0
"#;

const CONFIG: &str = r#"
[flight]
plan = "paper"
duration_s = 1200.0
[sensors]
profile = "profile.toml"
seed = 7
[run]
init = "truth"
"#;

/// The consumer set for a magnetometer whose hard iron is larger than the earth's field: the
/// sphere fit accepts a spread of a tenth of the field (an aircraft turns mostly about its
/// vertical, and its banks spread the body-z readings by about that much), the magnetometer-bias
/// loop is off (before the fit has an offset it learns the attitude's error with the offset: with
/// it, on this flight, the fit's offset stayed 24 uT off and the bias estimate ran to its 5 deg/s
/// limit) and the gate never adopts the uncorrected field.
fn uncalibrated_magnetometer() -> PiSlerpParams {
    let mut p = PiSlerpParams::consumer();
    if let Some(h) = p.hard_iron.as_mut() {
        h.min_spread = 0.1;
    }
    if let Some(g) = p.mag_gate.as_mut() {
        g.max_rejection_s = f64::INFINITY;
    }
    p.mag_bias_tau_s = None;
    p
}

/// The scenario's rows as estimator samples (with the reference field along the track).
fn samples(scenario: &Scenario) -> Vec<Sample<f64>> {
    let mut last_t = scenario.rows[0].t_s - 1.0 / 60.0;
    scenario
        .rows
        .iter()
        .zip(&scenario.mag_ref_ned_nt)
        .map(|(row, reference)| {
            let mut s = Sample::new(row.t_s - last_t, row.gyr_rad_s, row.acc_m_s2);
            last_t = row.t_s;
            s.mag_nt = row.mag_nt;
            s.airspeed_m_s = row.airspeed_m_s;
            s.mag_ref_ned_nt = *reference;
            s
        })
        .collect()
}

/// Seconds after which `err(t)` stays below `limit` to the end (`None`: it never does).
fn settled_after(series: &[(f64, f64)], limit: f64) -> Option<f64> {
    let last_bad = series.iter().rposition(|(_, e)| *e >= limit);
    match last_bad {
        None => Some(series.first()?.0),
        Some(i) if i + 1 < series.len() => Some(series[i + 1].0),
        Some(_) => None,
    }
}

#[test]
fn consumer_set_finds_the_gyro_bias_and_the_hard_iron_in_flight() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("profile.toml"), PROFILE).unwrap();
    std::fs::write(dir.path().join("run.toml"), CONFIG).unwrap();
    let cfg = load_config(Some(&dir.path().join("run.toml"))).unwrap();
    let scenario = cfg.scenario(0).unwrap();
    let q0: DQuat = scenario.truth[0].q_body_to_ned;
    let mut f =
        PiSlerp::<f64>::new(uncalibrated_magnetometer(), 1.0 / 60.0, Initialisation::Given(q0)).unwrap();
    let bias = DVec3::splat(1f64.to_radians());
    let hard_iron = DVec3::splat(40_000.0);
    let (mut bias_err, mut iron_err) = (Vec::new(), Vec::new());
    let samples = samples(&scenario);
    for (s, row) in samples.iter().zip(&scenario.rows) {
        f.update(s);
        assert!(!f.status().at_rest, "rest declared in flight at t = {}", row.t_s);
        bias_err.push((row.t_s, (f.gyro_bias_rad_s() - bias).length().to_degrees()));
        let offset = f.state().hard_iron_offset_nt().unwrap_or(DVec3::ZERO) + f.state().mag_bias_nt();
        iron_err.push((row.t_s, (offset - hard_iron).length()));
    }
    let bias_s = settled_after(&bias_err, 0.1);
    let iron_s = settled_after(&iron_err, 2_000.0);
    eprintln!("bias within 0.1 deg/s after {bias_s:?} s; hard iron within 2000 nT after {iron_s:?} s");
    // Measured: the hard iron within 2000 nT after 430 s, the bias
    // within 0.1 deg/s after 490 s. With the consumer set as it is, neither settles in 20 minutes.
    assert!(iron_s.is_some_and(|t| t < 600.0), "hard iron: {iron_s:?}");
    assert!(bias_s.is_some_and(|t| t < 1000.0), "bias: {bias_s:?}");
    let mut plain =
        PiSlerp::<f64>::new(PiSlerpParams::consumer(), 1.0 / 60.0, Initialisation::Given(q0)).unwrap();
    for s in &samples {
        plain.update(s);
    }
    assert!(plain.state().hard_iron_offset_nt().is_none(), "the consumer set's fit accepted");
}
