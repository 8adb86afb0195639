//! The airspeed sensor of a profile and the real-log profile.

mod common;

use glam::DVec3;
use pislerp_sensors::{SensorKind, SensorModel, SensorProfile, builtin_profile};

fn real_log() -> SensorProfile {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../configs/sensors/real-log.toml");
    SensorProfile::from_file(std::path::Path::new(path)).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn real_log_pitot_reads_a_few_m_s_and_sometimes_negative_at_rest() {
    let mut m = SensorModel::new(&real_log(), 5, 60.0).unwrap();
    let n = 36_000;
    let at_rest: Vec<f64> = (0..n).map(|_| m.measure_airspeed(0.0).unwrap()).collect();
    let mean = at_rest.iter().sum::<f64>() / n as f64;
    let std = (at_rest.iter().map(|y| (y - mean).powi(2)).sum::<f64>() / n as f64).sqrt();
    let negative = at_rest.iter().filter(|y| **y < 0.0).count() as f64 / n as f64;
    eprintln!(
        "real-log pitot at rest: mean {mean:.3} m/s, std {std:.3} m/s, {:.1} % negative",
        100.0 * negative
    );
    assert!((mean - 1.5).abs() < 0.03 && (std - 1.0).abs() < 0.02, "{mean} {std}");
    assert!(negative > 0.03 && negative < 0.15, "{negative}");
    // In cruise: 3 % low plus the offset.
    let cruise = (0..n).map(|_| m.measure_airspeed(25.0).unwrap()).sum::<f64>() / n as f64;
    assert!((cruise - (25.0 * 0.97 + 1.5)).abs() < 0.03, "{cruise}");
}

#[test]
fn real_log_has_a_large_hard_iron_and_a_1_deg_s_gyro_bias() {
    let m = SensorModel::new(&real_log(), 5, 60.0).unwrap();
    let (_, c_mag) = m.triad(SensorKind::Magnetometer).affine();
    assert!(c_mag.length() > 60_000.0, "hard iron {} nT", c_mag.length());
    let (_, c_gyr) = m.triad(SensorKind::Gyroscope).affine();
    for b in c_gyr.to_array() {
        assert!((b.to_degrees().abs() - 0.9).abs() < 0.25, "gyro bias {} deg/s", b.to_degrees());
    }
}

#[test]
fn no_airspeed_section_no_airspeed_sensor_and_the_imu_unchanged() {
    let base = builtin_profile("paper-table1").unwrap();
    let mut without = SensorModel::new(&base, 9, 60.0).unwrap();
    assert_eq!(without.measure_airspeed(20.0), None);
    let with_pitot = SensorProfile {
        airspeed: Some(pislerp_sensors::AirspeedConfig {
            bias_m_s: 2.0,
            noise_std_m_s: 0.5,
            ..Default::default()
        }),
        ..base
    };
    let mut with = SensorModel::new(&with_pitot, 9, 60.0).unwrap();
    let truth = common::static_truth();
    for _ in 0..1000 {
        let (a, b) = (without.measure(&truth), with.measure(&truth));
        assert_eq!(a, b);
        assert!(with.measure_airspeed(20.0).unwrap().is_finite());
    }
    let _ = DVec3::ZERO;
}

#[test]
fn airspeed_keys_are_checked() {
    let e = SensorProfile::from_toml_str("[airspeed]\nbias = 1.0\n", "t").unwrap_err().to_string();
    assert!(e.contains("airspeed.bias") && e.contains("airspeed.bias_m_s"), "{e}");
    let e = SensorProfile::from_toml_str("[airspeed]\nlag_s = 1.0\n", "t").unwrap_err().to_string();
    assert!(e.contains("airspeed.lag_s"), "{e}");
    let p = SensorProfile::from_toml_str("[airspeed]\nnoise_std_m_s = -0.1\n", "t").unwrap();
    let e = p.validate(60.0).unwrap_err().to_string();
    assert!(e.contains("airspeed.noise_std_m_s"), "{e}");
    assert!(SensorModel::new(&p, 1, 60.0).is_err());
}
