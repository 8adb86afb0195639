//! The ground phase: idle, taxi, take-off and landing fly; the hand-overs at lift-off and
//! touchdown are continuous; the truth stays self-consistent on the wheels.

use glam::DVec3;
use pislerp_flight::{FlightPlan, TruthSample, simulate};

/// A ground start: idle, taxi with a turn, line-up, take-off, one left circuit, landing, idle.
fn circuit(aircraft: &str, wind: &str, engine: &str) -> String {
    format!(
        "output_rate_hz = 60.0\nseed = 4\n[origin]\nlat_deg = 47.4\nlon_deg = 8.5\nalt_m = 450.0\n\
         [aircraft]\nmodel = \"{aircraft}\"\n{engine}\n[wind]\n{wind}\n\
         [[segment]]\nkind = \"ground_idle\"\nduration_s = 30.0\n\
         [[segment]]\nkind = \"taxi\"\nduration_s = 25.0\ncourse_deg = 90.0\n\
         [[segment]]\nkind = \"taxi\"\nduration_s = 15.0\ncourse_deg = 0.0\n\
         [[segment]]\nkind = \"ground_idle\"\nduration_s = 5.0\n\
         [[segment]]\nkind = \"takeoff\"\nalt_m = 510.0\n\
         [[segment]]\nkind = \"turn\"\nbank_deg = -25.0\nheading_change_deg = 180.0\n\
         [[segment]]\nkind = \"straight_and_level\"\nduration_s = 30.0\n\
         [[segment]]\nkind = \"turn\"\nbank_deg = -25.0\nheading_change_deg = 180.0\n\
         [[segment]]\nkind = \"landing\"\n\
         [[segment]]\nkind = \"ground_idle\"\nduration_s = 20.0\n"
    )
}

fn fly(text: &str) -> Vec<TruthSample> {
    let plan = FlightPlan::from_toml_str(text).unwrap_or_else(|e| panic!("{e}"));
    simulate(&plan).unwrap_or_else(|e| panic!("{e}"))
}

/// Index of the lift-off (first airborne sample) and of the touchdown (first sample back on the
/// wheels after it).
fn hand_overs(s: &[TruthSample]) -> (usize, usize) {
    let lift = s.iter().position(|x| !x.on_ground).expect("lifts off");
    let touch = lift + s[lift..].iter().position(|x| x.on_ground).expect("touches down");
    (lift, touch)
}

/// Largest sample-to-sample change of a quantity over `range`.
fn max_step(s: &[TruthSample], range: std::ops::Range<usize>, f: impl Fn(&TruthSample) -> DVec3) -> f64 {
    range.map(|i| (f(&s[i]) - f(&s[i - 1])).length()).fold(0.0, f64::max)
}

#[test]
fn every_ground_segment_flies_for_each_airframe() {
    for aircraft in ["trainer", "aerosonde", "fast"] {
        let s = fly(&circuit(aircraft, "", ""));
        let (lift, touch) = hand_overs(&s);
        let dt = 1.0 / 60.0;
        // At rest at first: exact zeros and gravity only.
        for x in &s[..30 * 60] {
            assert_eq!(x.omega_body_rad_s, DVec3::ZERO, "{aircraft}");
            assert_eq!(x.omega_increment_body_rad_s, DVec3::ZERO, "{aircraft}");
            assert_eq!(x.vel_ned_m_s, DVec3::ZERO, "{aircraft}");
            assert_eq!(x.specific_force_body_m_s2, DVec3::new(0.0, 0.0, -9.80665), "{aircraft}");
            assert!(x.on_ground);
        }
        // The taxi turned to east and back to north at about 3 m/s.
        let taxi = &s[(30 * 60 + 20 * 60)..(30 * 60 + 25 * 60)];
        assert!(taxi.iter().all(|x| (x.vel_ned_m_s.length() - 3.0).abs() < 0.05), "{aircraft} taxi speed");
        assert!(taxi.iter().all(|x| (x.euler_deg().2 - 90.0).abs() < 1.0), "{aircraft} taxi heading");
        // Lift-off after the line-up, climbs to 510 m, lands and stops.
        assert!(s[lift].t_s > 75.0, "{aircraft} lift-off at {}", s[lift].t_s);
        let top = s.iter().map(|x| x.alt_m).fold(f64::MIN, f64::max);
        assert!((top - 510.0).abs() < 3.0, "{aircraft} top {top}");
        let last = s.last().unwrap();
        assert!(last.on_ground && last.vel_ned_m_s == DVec3::ZERO, "{aircraft} stopped: {last:?}");
        assert!((last.alt_m - 450.0).abs() < 0.05, "{aircraft} on the runway: {}", last.alt_m);
        let roll_out_s = last.t_s - s[touch].t_s - 20.0;
        eprintln!(
            "{aircraft}: lift-off {:.1} s at {:.1} m/s, touchdown {:.1} s at {:.1} m/s sinking {:.2} m/s, roll-out {roll_out_s:.1} s",
            s[lift].t_s,
            s[lift].airspeed_m_s(),
            s[touch].t_s,
            s[touch - 1].airspeed_m_s(),
            s[touch - 1].vel_ned_m_s.z
        );
        // Ground speed along the heading on the wheels (no skid) after the roll-out's first second.
        for x in s[touch + 60..].iter() {
            let v = x.vel_ned_m_s;
            if v.truncate().length() > 0.5 {
                let yaw = x.euler_deg().2.to_radians();
                let across = -v.x * yaw.sin() + v.y * yaw.cos();
                assert!(across.abs() < 1e-6 * v.length().max(1.0), "{aircraft} skid {across}");
            }
        }
        assert!(s.iter().all(|x| x.t_s >= 0.0 && x.alt_m > 449.9), "{aircraft} never below the runway");
        let _ = dt;
    }
}

#[test]
fn lift_off_and_touchdown_are_continuous() {
    let s = fly(&circuit("trainer", "", ""));
    let (lift, touch) = hand_overs(&s);
    // Attitude: the angle between successive samples stays what the rates give, no jump.
    let angle = |i: usize| s[i - 1].q_body_to_ned.angle_between(s[i].q_body_to_ned).to_degrees();
    for (name, at) in [("lift-off", lift), ("touchdown", touch)] {
        let around = (at - 30)..(at + 30);
        let max_angle = around.clone().map(angle).fold(0.0, f64::max);
        let max_rate_step = max_step(&s, around.clone(), |x| x.omega_body_rad_s).to_degrees();
        let max_force_step = max_step(&s, around.clone(), |x| x.specific_force_body_m_s2);
        let rate_at = (s[at].omega_body_rad_s - s[at - 1].omega_body_rad_s).length().to_degrees();
        let force_at = (s[at].specific_force_body_m_s2 - s[at - 1].specific_force_body_m_s2).length();
        eprintln!(
            "{name}: attitude step <= {max_angle:.4} deg, rate step <= {max_rate_step:.3} deg/s ({rate_at:.3} at the hand-over), specific-force step <= {max_force_step:.3} m/s^2 ({force_at:.3} at the hand-over)"
        );
        assert!(max_angle < 0.25, "{name}: attitude step {max_angle} deg");
        assert!(max_rate_step < 2.0, "{name}: rate step {max_rate_step} deg/s");
        // Lift-off: no wheel force to lose; touchdown: the gear stroke's bump (sink / 0.1 s).
        let bound = if name == "lift-off" { 0.5 } else { 3.0 };
        assert!(force_at < bound, "{name}: specific-force step {force_at} m/s^2");
    }
}

#[test]
fn truth_stays_self_consistent_on_the_wheels() {
    let s = fly(&circuit("aerosonde", "north_m_s = -3.0\neast_m_s = 2.0", ""));
    let dt = 1.0 / 60.0;
    // Integrating the increment rates reproduces the attitude (ground and air alike).
    let mut q = s[0].q_body_to_ned;
    for x in &s[1..] {
        let w = x.omega_increment_body_rad_s * dt;
        q = (q * glam::DQuat::from_scaled_axis(w)).normalize();
    }
    // The angle from the difference's vector part with atan2: `angle_between` (an `acos` of the
    // dot product) cannot resolve less than about 2e-6 deg, one rounding step of a unit dot.
    let d = q.conjugate() * s.last().unwrap().q_body_to_ned;
    let err = (2.0 * DVec3::new(d.x, d.y, d.z).length().atan2(d.w.abs())).to_degrees();
    assert!(err < 1e-7, "integrated attitude off by {err} deg");
    // f = R^T (dv/dt - g) by central differences, on the wheels away from the touchdown bump.
    let (lift, touch) = hand_overs(&s);
    let (mut worst, mut worst_at) = (0.0, 0.0);
    for i in (1..s.len() - 1).filter(|&i| s[i].on_ground && s[i + 1].on_ground && s[i - 1].on_ground) {
        if i + 1 >= lift && i <= lift + 1 || (touch..touch + 12).contains(&i) {
            continue;
        }
        let dv = (s[i + 1].vel_ned_m_s - s[i - 1].vel_ned_m_s) / (2.0 * dt);
        let f = s[i].q_body_to_ned.inverse() * (dv - DVec3::new(0.0, 0.0, 9.80665));
        let e = (f - s[i].specific_force_body_m_s2).length();
        if e > worst {
            worst = e;
            worst_at = s[i].t_s;
        }
    }
    eprintln!("ground specific force vs. velocity differences: {worst:.2e} m/s^2 (at {worst_at:.2} s)");
    assert!(worst < 0.02, "{worst}");
    // Airspeed on the ground is the wind-relative speed.
    let at_rest = &s[10];
    assert!((at_rest.airspeed_m_s() - 13f64.sqrt()).abs() < 1e-12, "{}", at_rest.airspeed_m_s());
}

#[test]
fn engine_vibration_is_imu_side_only() {
    let engine = "[engine]\nvibration_acc_m_s2 = 2.0\nvibration_gyro_deg_s = 2.0\nidle_hz = 60.0\nfull_throttle_hz = 140.0";
    let calm = fly(&circuit("trainer", "", ""));
    let shaking = fly(&circuit("trainer", "", engine));
    assert_eq!(calm.len(), shaking.len());
    let mut peak_acc: f64 = 0.0;
    for (a, b) in calm.iter().zip(&shaking) {
        assert_eq!(a.q_body_to_ned, b.q_body_to_ned);
        assert_eq!(a.omega_increment_body_rad_s, b.omega_increment_body_rad_s);
        assert_eq!(a.specific_force_body_m_s2, b.specific_force_body_m_s2);
        assert_eq!(a.vibration_acc_m_s2, DVec3::ZERO);
        peak_acc = peak_acc.max(b.vibration_acc_m_s2.length());
        assert!(b.vibration_gyro_rad_s.length() <= 2f64.to_radians() * 1.05);
    }
    assert!(peak_acc > 1.5 && peak_acc <= 2.0 * 1.05, "{peak_acc}");
    // At idle the shaft turns at 60 Hz: at 60 Hz output every sample sees the same phase of the
    // 1x component (aliased to 0 Hz) and the 2x component too, so the idle vibration is constant.
    let idle = &shaking[60..600];
    assert!(idle.iter().all(|x| (x.vibration_acc_m_s2 - idle[0].vibration_acc_m_s2).length() < 1e-6));
}

#[test]
fn ground_segments_in_the_wrong_place_are_named() {
    let base = "[origin]\nlat_deg = 0.0\nlon_deg = 0.0\nalt_m = 100.0\n";
    let e = FlightPlan::from_toml_str(&format!(
        "{base}[[segment]]\nkind = \"taxi\"\nduration_s = 5.0\nbank_deg = 3.0\n"
    ))
    .unwrap_err()
    .to_string();
    assert!(e.contains("segment 1") && e.contains("bank_deg") && e.contains("taxi"), "{e}");
    let e = FlightPlan::from_toml_str(&format!(
        "{base}[[segment]]\nkind = \"ground_idle\"\nduration_s = 5.0\n[[segment]]\nkind = \"turn\"\nbank_deg = 20.0\nduration_s = 5.0\n"
    ))
    .unwrap_err()
    .to_string();
    assert!(e.contains("segment 2") && e.contains("takeoff"), "{e}");
    let e = FlightPlan::from_toml_str(
        "[origin]\nlat_deg = 0.0\nlon_deg = 0.0\nalt_m = 200.0\nground_alt_m = 100.0\n\
         [[segment]]\nkind = \"straight_and_level\"\nduration_s = 5.0\n[[segment]]\nkind = \"taxi\"\nduration_s = 5.0\n",
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("segment 2") && e.contains("landing"), "{e}");
    let e = FlightPlan::from_toml_str(
        "[origin]\nlat_deg = 0.0\nlon_deg = 0.0\nalt_m = 200.0\nground_alt_m = 100.0\n[[segment]]\nkind = \"ground_idle\"\nduration_s = 5.0\n",
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("origin.alt_m"), "{e}");
    let e = FlightPlan::from_toml_str(&format!("{base}[[segment]]\nkind = \"takeoff\"\n"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("alt_m"), "{e}");
    let e = FlightPlan::from_toml_str(&format!(
        "{base}[[segment]]\nkind = \"taxi\"\nduration_s = 5.0\nspeed_m_s = 30.0\n"
    ))
    .unwrap_err()
    .to_string();
    assert!(e.contains("speed_m_s"), "{e}");
    let e = FlightPlan::from_toml_str(&format!(
        "{base}[engine]\nvibration_acc_m_s2 = -1.0\n[[segment]]\nkind = \"ground_idle\"\nduration_s = 5.0\n"
    ))
    .unwrap_err()
    .to_string();
    assert!(e.contains("engine.vibration_acc_m_s2"), "{e}");
    let e = FlightPlan::from_toml_str(&format!(
        "{base}[aircraft]\nmodel = \"glider\"\n[[segment]]\nkind = \"ground_idle\"\nduration_s = 5.0\n"
    ))
    .unwrap_err()
    .to_string();
    assert!(e.contains("glider") && e.contains("model"), "{e}");
    let e = FlightPlan::from_toml_str(&format!(
        "{base}[aircraft]\nmass_kg = 3.0\n[[segment]]\nkind = \"ground_idle\"\nduration_s = 5.0\n"
    ))
    .unwrap_err()
    .to_string();
    assert!(e.contains("mass_kg"), "{e}");
}

#[test]
fn a_15_m_s_wind_circuit_flies() {
    // Take-off into a 15 m/s headwind and a circuit in it (the taxi runs across it).
    let s = fly(&circuit("aerosonde", "north_m_s = -15.0\nturbulence = \"moderate\"", ""));
    let (lift, touch) = hand_overs(&s);
    let ground_speed = s[lift].vel_ned_m_s.length();
    eprintln!(
        "15 m/s headwind: lift-off at {ground_speed:.1} m/s ground speed, {:.1} m/s airspeed",
        s[lift].airspeed_m_s()
    );
    assert!(ground_speed < 10.0 && s[lift].airspeed_m_s() > 19.0, "{ground_speed}");
    assert!(s[touch..].iter().all(|x| x.on_ground) && s.last().unwrap().vel_ned_m_s == DVec3::ZERO);
}
