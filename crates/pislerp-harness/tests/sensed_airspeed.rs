//! The scenario's airspeed column: the profile's pitot reading when the profile has an
//! `[airspeed]` section, the true airspeed otherwise; engine vibration reaches the IMU only.

use pislerp_harness::scenario::load_config;

fn repo(path: &str) -> String {
    format!("{}/../../{path}", env!("CARGO_MANIFEST_DIR"))
}

fn scenario(profile: &str) -> pislerp_harness::scenario::Scenario {
    let dir = std::env::temp_dir().join(format!("pislerp-sensed-airspeed-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let cfg = dir.join(format!("{}.toml", profile.replace(['/', '.'], "_")));
    std::fs::write(
        &cfg,
        format!(
            "[flight]\nplan = \"{}\"\nduration_s = 200.0\n[sensors]\nprofile = \"{profile}\"\nseed = 3\n",
            repo("configs/flights/trainer-circuit.toml")
        ),
    )
    .unwrap();
    load_config(Some(&cfg)).unwrap().scenario(0).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn the_pitot_is_read_when_the_profile_has_one() {
    let with = scenario(&repo("configs/sensors/real-log.toml"));
    // 180 s at idle in a 4 m/s wind: the pitot reads the wind-relative speed, 3 % low, plus its
    // 1.5 m/s offset and 1 m/s noise.
    let at_rest: Vec<f64> = with
        .rows
        .iter()
        .zip(&with.truth)
        .filter(|(_, t)| t.t_s < 170.0)
        .map(|(r, _)| r.airspeed_m_s.unwrap())
        .collect();
    let mean = at_rest.iter().sum::<f64>() / at_rest.len() as f64;
    assert!((mean - (1.5 + 0.97 * with.truth[10].airspeed_m_s())).abs() < 0.05, "{mean}");
    let spread = (at_rest.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / at_rest.len() as f64).sqrt();
    assert!((spread - 1.0).abs() < 0.05, "{spread}");
    let without = scenario("paper-table1");
    for (r, t) in without.rows.iter().zip(&without.truth) {
        assert_eq!(r.airspeed_m_s, Some(t.airspeed_m_s()));
    }
    // The plan's engine vibration is in the IMU stream, not in the truth: at rest the true rate is
    // exactly zero while the Table 1 gyro shows the 1 deg/s vibration.
    let t = &without.truth[600];
    assert_eq!(t.omega_increment_body_rad_s, glam::DVec3::ZERO);
    let gyro = without.rows[600].gyr_rad_s.length().to_degrees();
    assert!(gyro > 0.3 && gyro < 1.2, "{gyro}");
}
