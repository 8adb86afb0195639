//! Profile and run-config loading: exact Table 1 values, key checks with the key named in the error.

mod common;

use pislerp_sensors::config::DEFAULT_DRIFT_UPDATE_INTERVAL_S;
use pislerp_sensors::{
    ConfigError, PerAxis, SensorModel, SensorProfile, SensorsSection, SignMode, builtin_profile, load_profile,
};

fn err(text: &str) -> ConfigError {
    match SensorProfile::from_toml_str(text, "test") {
        Ok(p) => p.validate(60.0).expect_err("expected an error"),
        Err(e) => e,
    }
}

#[test]
fn paper_table1_is_exactly_table_1() {
    let p = builtin_profile("paper-table1").unwrap();
    let a = &p.accelerometer;
    assert_eq!(a.scale_factor_percent, PerAxis::splat(0.10));
    assert_eq!(a.misalignment_deg, PerAxis::splat(0.2));
    assert_eq!(a.bias_m_s2, PerAxis::splat(1.962e-3));
    assert_eq!(a.noise_std_m_s2, Some(PerAxis::splat(9.54e-2)));
    let g = &p.gyroscope;
    assert_eq!(g.scale_factor_percent, PerAxis::splat(0.10));
    assert_eq!(g.misalignment_deg, PerAxis::splat(0.05));
    assert_eq!(g.bias_deg_s, PerAxis::splat(1.221e-4));
    assert_eq!(g.noise_std_deg_s, Some(PerAxis::splat(1.657e-2)));
    let m = &p.magnetometer;
    assert_eq!(m.scale_factor_percent, PerAxis::splat(0.50));
    assert_eq!(m.misalignment_deg, PerAxis::splat(0.5));
    assert_eq!(m.bias_nt, PerAxis::splat(400.0));
    assert_eq!(m.noise_std_nt, Some(PerAxis::splat(125.0)));
    // Nothing beyond the paper is switched on.
    for s in [g.signs, a.signs, m.signs] {
        assert_eq!(s, SignMode::AsGiven);
    }
    assert!(
        g.turn_on_bias_std_deg_s.is_zero()
            && g.bias_rw_deg_s_sqrt_s.is_zero()
            && g.bias_gm_std_deg_s.is_zero()
    );
    assert!(g.range_deg_s.is_none() && g.lsb_deg_s.is_zero());
    assert!(m.hard_iron_nt.is_zero() && m.soft_iron_matrix.is_none());
}

#[test]
fn every_builtin_profile_loads_and_builds() {
    for (name, _) in pislerp_sensors::BUILTIN_PROFILES {
        let p = builtin_profile(name).unwrap();
        p.validate(60.0).unwrap();
        SensorModel::from_builtin(name, 1, 200.0).unwrap();
    }
    assert_eq!(builtin_profile("ideal").unwrap().gyroscope, Default::default());
}

#[test]
fn builtin_files_match_the_repository_files() {
    // The embedded text is the file itself (include_str!), so a profile on disk loads identically.
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../configs/sensors");
    for (name, _) in pislerp_sensors::BUILTIN_PROFILES {
        let from_file = load_profile(&format!("{name}.toml"), Some(&dir)).unwrap();
        assert_eq!(from_file, builtin_profile(name).unwrap());
    }
}

#[test]
fn bias_first_reading_of_table1_swaps_bias_and_noise() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../configs/sensors");
    let alt = load_profile("paper-table1-bias-first.toml", Some(&dir)).unwrap();
    let table1 = builtin_profile("paper-table1").unwrap();
    alt.validate(60.0).unwrap();
    assert_eq!(Some(alt.accelerometer.bias_m_s2), table1.accelerometer.noise_std_m_s2);
    assert_eq!(alt.accelerometer.noise_std_m_s2, Some(table1.accelerometer.bias_m_s2));
    assert_eq!(Some(alt.gyroscope.bias_deg_s), table1.gyroscope.noise_std_deg_s);
    assert_eq!(alt.gyroscope.noise_std_deg_s, Some(table1.gyroscope.bias_deg_s));
    assert_eq!(Some(alt.magnetometer.bias_nt), table1.magnetometer.noise_std_nt);
    assert_eq!(alt.magnetometer.noise_std_nt, Some(table1.magnetometer.bias_nt));
    assert_eq!(alt.gyroscope.scale_factor_percent, table1.gyroscope.scale_factor_percent);
}

#[test]
fn unknown_profile_lists_the_builtins() {
    let e = builtin_profile("paper").unwrap_err();
    assert!(e.to_string().contains("paper-table1, consumer-mems, ideal"), "{e}");
    assert!(matches!(load_profile("no-such", None), Err(ConfigError::UnknownProfile { .. })));
    assert!(matches!(load_profile("/no/such/file.toml", None), Err(ConfigError::Io { .. })));
}

#[test]
fn unknown_key_is_named() {
    let e = err("[gyroscope]\nbias_deg_s = 0.1\nnoisy = 3\n");
    assert!(matches!(&e, ConfigError::UnknownKey { key, .. } if key == "gyroscope.noisy"), "{e}");
    let e = err("[gyro]\n");
    assert!(matches!(&e, ConfigError::UnknownKey { key, .. } if key == "gyro"), "{e}");
}

#[test]
fn missing_unit_is_named_with_the_accepted_spelling() {
    let e = err("[gyroscope]\nbias = 0.1\n");
    assert_eq!(
        e,
        ConfigError::MissingUnit { key: "gyroscope.bias".into(), expected: "`gyroscope.bias_deg_s`".into() }
    );
    let e = err("[magnetometer]\nnoise_std = 0.1\n");
    assert!(e.to_string().contains("magnetometer.noise_std_nt"), "{e}");
    let e = err("[accelerometer]\nrange = 100\n");
    assert!(e.to_string().contains("accelerometer.range_m_s2"), "{e}");
}

#[test]
fn negative_deviation_is_named() {
    let e = err("[accelerometer]\nnoise_std_m_s2 = -0.01\n");
    assert_eq!(e, ConfigError::Negative { key: "accelerometer.noise_std_m_s2".into(), value: -0.01 });
    let e = err("[gyroscope]\nturn_on_bias_std_deg_s = [0.1, -0.2, 0.1]\n");
    assert!(matches!(&e, ConfigError::Negative { key, .. } if key == "gyroscope.turn_on_bias_std_deg_s"));
    let e = err("[magnetometer]\nbias_rw_nt_sqrt_s = -1\n");
    assert!(matches!(&e, ConfigError::Negative { key, .. } if key == "magnetometer.bias_rw_nt_sqrt_s"));
    let e = err("[gyroscope]\narw_deg_sqrt_h = -0.3\n");
    assert!(matches!(&e, ConfigError::Negative { key, .. } if key == "gyroscope.arw_deg_sqrt_h"));
    // A bias or a scale factor may be negative: it is a value, not a deviation.
    SensorProfile::from_toml_str("[gyroscope]\nbias_deg_s = -0.1\nscale_factor_percent = -1\n", "t")
        .unwrap()
        .validate(60.0)
        .unwrap();
}

#[test]
fn other_value_errors_are_named() {
    let e = err("[gyroscope]\nbias_deg_s = nan\n");
    assert!(matches!(&e, ConfigError::NotFinite { key, .. } if key == "gyroscope.bias_deg_s"), "{e}");
    let e = err("[gyroscope]\nnoise_std_deg_s = 0.1\narw_deg_sqrt_h = 0.2\n");
    assert!(
        matches!(&e, ConfigError::Conflicting { first, second }
        if first == "gyroscope.noise_std_deg_s" && second == "gyroscope.arw_deg_sqrt_h"),
        "{e}"
    );
    let e = err("[accelerometer]\nbias_gm_std_m_s2 = 0.01\n");
    assert!(matches!(&e, ConfigError::MissingKey { key, .. } if key == "accelerometer.bias_gm_tau_s"), "{e}");
    let e = err("[accelerometer]\nbias_gm_std_m_s2 = 0.01\nbias_gm_tau_s = 0\n");
    assert!(
        matches!(&e, ConfigError::NotPositive { key, .. } if key == "accelerometer.bias_gm_tau_s"),
        "{e}"
    );
    let e = err("[magnetometer]\nrange_nt = -5\n");
    assert!(matches!(&e, ConfigError::NotPositive { key, .. } if key == "magnetometer.range_nt"), "{e}");
    let e = err("[gyroscope]\nmisalignment_deg = 50\n");
    assert!(matches!(&e, ConfigError::OutOfRange { key, .. } if key == "gyroscope.misalignment_deg"), "{e}");
    let e = err("[magnetometer]\nsoft_iron_matrix = [[1, 0, 0], [0, inf, 0], [0, 0, 1]]\n");
    assert!(
        matches!(&e, ConfigError::NotFinite { key, .. } if key == "magnetometer.soft_iron_matrix"),
        "{e}"
    );
}

#[test]
fn drift_update_interval_is_checked_and_named() {
    // Absent = the default; 0 and any finite positive value are accepted.
    let p = common::profile("[gyroscope]\nbias_rw_deg_s_sqrt_s = 1e-4\n");
    assert_eq!(p.drift_update_interval_s, None);
    let spec = pislerp_sensors::ProfileSpec::from_profile(&p, 100.0).unwrap();
    assert_eq!(spec.gyroscope.drift_update_interval_s, DEFAULT_DRIFT_UPDATE_INTERVAL_S);
    assert_eq!(DEFAULT_DRIFT_UPDATE_INTERVAL_S, 0.1);
    for text in ["drift_update_interval_s = 0\n", "drift_update_interval_s = 2.5\n"] {
        let p = common::profile(text);
        let spec = pislerp_sensors::ProfileSpec::from_profile(&p, 100.0).unwrap();
        let want = p.drift_update_interval_s.unwrap();
        for t in [&spec.gyroscope, &spec.accelerometer, &spec.magnetometer] {
            assert_eq!(t.drift_update_interval_s, want, "one interval for the three sensors");
        }
    }
    // Negative, NaN, infinite: errors naming the key.
    let e = err("drift_update_interval_s = -0.1\n");
    assert!(matches!(&e, ConfigError::OutOfRange { key, .. } if key == "drift_update_interval_s"), "{e}");
    for bad in ["nan", "inf", "-inf"] {
        let e = err(&format!("drift_update_interval_s = {bad}\n"));
        assert!(matches!(&e, ConfigError::NotFinite { key, .. } if key == "drift_update_interval_s"), "{e}");
    }
    // Without the unit, or inside a sensor section (it is a profile-wide key).
    let e = err("drift_update_interval = 0.1\n");
    assert!(
        matches!(&e, ConfigError::MissingUnit { key, expected }
        if key == "drift_update_interval" && expected.contains("drift_update_interval_s")),
        "{e}"
    );
    let e = err("[gyroscope]\ndrift_update_interval_s = 0.1\n");
    assert!(
        matches!(&e, ConfigError::UnknownKey { key, .. } if key == "gyroscope.drift_update_interval_s"),
        "{e}"
    );
    // A spec built by hand is checked too, naming the sensor.
    let spec = pislerp_sensors::TriadSpec { drift_update_interval_s: f64::NAN, ..Default::default() };
    let e = SensorModel::from_spec(
        &pislerp_sensors::ProfileSpec { accelerometer: spec, ..Default::default() },
        1,
        100.0,
    )
    .unwrap_err();
    assert!(
        matches!(&e, ConfigError::NotFinite { key, .. } if key == "accelerometer.drift_update_interval_s"),
        "{e}"
    );
}

#[test]
fn type_errors_give_a_line() {
    let e = err("[gyroscope]\n\nbias_deg_s = \"big\"\n");
    let text = e.to_string();
    assert!(text.contains("line 3"), "{text}");
    assert!(!text.contains('\n'));
    let e = err("[gyroscope]\nbias_deg_s = [1, 2]\n");
    assert!(e.to_string().contains("array of 3"), "{e}");
    let e = err("[gyroscope]\nbias_deg_s = [1, 2, 3, 4]\n");
    assert!(matches!(e, ConfigError::Toml { .. }), "{e}");
    let e = err("[gyroscope]\nsigns = \"random\"\n");
    assert!(matches!(e, ConfigError::Toml { .. }), "{e}");
    let e = err("[gyroscope\n");
    assert!(matches!(e, ConfigError::Toml { .. }), "{e}");
}

#[test]
fn bad_sample_rate_is_an_error() {
    let p = builtin_profile("paper-table1").unwrap();
    for rate in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(matches!(SensorModel::new(&p, 1, rate), Err(ConfigError::SampleRate(_))));
    }
}

#[test]
fn key_lists_match_the_structs() {
    // Every listed key is accepted by serde (deny_unknown_fields), and every serialised field is listed.
    use pislerp_sensors::config::{ACCELEROMETER_KEYS, GYROSCOPE_KEYS, MAGNETOMETER_KEYS};
    let full = r#"
[gyroscope]
scale_factor_percent = 0.1
misalignment_deg = 0.1
bias_deg_s = 0.1
noise_std_deg_s = 0.1
turn_on_bias_std_deg_s = 0.1
bias_rw_deg_s_sqrt_s = 0.1
bias_gm_std_deg_s = 0.1
bias_gm_tau_s = 1
lsb_deg_s = 0.1
range_deg_s = 100
signs = "seeded"
[accelerometer]
scale_factor_percent = 0.1
misalignment_deg = 0.1
bias_m_s2 = 0.1
vrw_m_s_sqrt_h = 0.1
turn_on_bias_std_m_s2 = 0.1
bias_rw_m_s2_sqrt_s = 0.1
bias_gm_std_m_s2 = 0.1
bias_gm_tau_s = 1
lsb_m_s2 = 0.1
range_m_s2 = 100
signs = "as-given"
[magnetometer]
scale_factor_percent = 0.1
misalignment_deg = 0.1
bias_nt = 0.1
noise_density_nt_sqrt_hz = 0.1
turn_on_bias_std_nt = 0.1
bias_rw_nt_sqrt_s = 0.1
bias_gm_std_nt = 0.1
bias_gm_tau_s = 1
lsb_nt = 0.1
range_nt = 100
hard_iron_nt = [1, 2, 3]
soft_iron_matrix = [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
signs = "seeded"
"#;
    let p = common::profile(full);
    p.validate(100.0).unwrap();
    let mut p2 = p.clone();
    p2.gyroscope.arw_deg_sqrt_h = Some(PerAxis::splat(1.0));
    p2.gyroscope.noise_density_deg_s_sqrt_hz = Some(PerAxis::splat(1.0));
    p2.accelerometer.noise_std_m_s2 = Some(PerAxis::splat(1.0));
    p2.accelerometer.noise_density_m_s2_sqrt_hz = Some(PerAxis::splat(1.0));
    p2.magnetometer.noise_std_nt = Some(PerAxis::splat(1.0));
    p2.description = Some("all keys".to_string());
    p2.drift_update_interval_s = Some(0.5);
    p2.airspeed = Some(pislerp_sensors::AirspeedConfig::default());
    let table: toml::Table = toml::from_str(&toml::to_string(&p2).unwrap()).unwrap();
    let top: Vec<&String> = table.keys().collect();
    assert_eq!(top.len(), pislerp_sensors::config::PROFILE_KEYS.len(), "{top:?}");
    for k in top {
        assert!(pislerp_sensors::config::PROFILE_KEYS.contains(&k.as_str()), "{k} not in the key list");
    }
    for (section, keys) in [
        ("gyroscope", GYROSCOPE_KEYS),
        ("accelerometer", ACCELEROMETER_KEYS),
        ("magnetometer", MAGNETOMETER_KEYS),
        ("airspeed", pislerp_sensors::airspeed::AIRSPEED_KEYS),
    ] {
        let serialised: Vec<&String> = table[section].as_table().unwrap().keys().collect();
        assert_eq!(serialised.len(), keys.len(), "{section}: {serialised:?}");
        for k in serialised {
            assert!(keys.contains(&k.as_str()), "{section}.{k} not in the key list");
        }
    }
    // And the serialised profile reads back to itself.
    let back = SensorProfile::from_toml_str(&toml::to_string(&p).unwrap(), "roundtrip").unwrap();
    assert_eq!(back, p);
}

#[test]
fn stationary_run_config_sensors_section() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../configs/stationary-table1.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    let s = SensorsSection::from_run_config_str(&text, "stationary-table1.toml").unwrap();
    assert_eq!(s.profile, "paper-table1");
    let model = s.model(path.parent(), 60.0).unwrap();
    assert_eq!(model.sample_rate_hz(), 60.0);
    // The flight section holds the stationary plan and its duration.
    let table: toml::Table = toml::from_str(&text).unwrap();
    let f = table["flight"].as_table().unwrap();
    assert_eq!(f["plan"].as_str(), Some("stationary"));
    assert_eq!(f["duration_s"].as_float(), Some(600.0));
    assert_eq!(f["rate_hz"].as_float(), Some(60.0));
    assert_eq!(f["lat_deg"].as_float(), Some(-22.0));
    assert_eq!(f["lon_deg"].as_float(), Some(-47.9));
    assert_eq!(f["alt_m"].as_float(), Some(850.0));
    // Errors in [sensors] name the key.
    let e = SensorsSection::from_run_config_str("[sensors]\nprofile = \"ideal\"\nseed = 1\nsed = 2\n", "x")
        .unwrap_err();
    assert!(matches!(&e, ConfigError::UnknownKey { key, .. } if key == "sensors.sed"), "{e}");
    let e =
        SensorsSection::from_run_config_str("[sensors]\nprofile = \"ideal\"\nseed = -1\n", "x").unwrap_err();
    assert!(matches!(e, ConfigError::Toml { .. }), "{e}");
    let e = SensorsSection::from_run_config_str("[flight]\n", "x").unwrap_err();
    assert!(e.to_string().contains("no [sensors] table"), "{e}");
    let e = SensorsSection::from_run_config_str("[sensors]\nseed = 1\n", "x").unwrap_err();
    assert!(e.to_string().contains("profile"), "{e}");
}
