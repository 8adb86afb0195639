//! Every airframe flies at its cruise speed, S-turns alternate, and plans fly from the equator to
//! 70 deg N and S and from 2000 to 2030.

use pislerp_flight::{FlightPlan, TruthSample, simulate};

fn fly(text: &str) -> Vec<TruthSample> {
    let plan = FlightPlan::from_toml_str(text).unwrap_or_else(|e| panic!("{e}"));
    simulate(&plan).unwrap_or_else(|e| panic!("{e}"))
}

fn air_start(top: &str, lat: f64, aircraft: &str, segments: &str) -> String {
    format!(
        "{top}seed = 7\n[origin]\nlat_deg = {lat}\nlon_deg = 10.0\nalt_m = 400.0\nground_alt_m = 100.0\n\
         [aircraft]\nmodel = \"{aircraft}\"\n[wind]\nnorth_m_s = 5.0\nturbulence = \"light\"\n{segments}"
    )
}

const MIX: &str = "[[segment]]\nkind = \"straight_and_level\"\nduration_s = 20.0\n\
    [[segment]]\nkind = \"turn\"\nbank_deg = 30.0\nheading_change_deg = 180.0\n\
    [[segment]]\nkind = \"climb\"\nclimb_rate_m_s = 2.0\nalt_m = 450.0\n\
    [[segment]]\nkind = \"orbit\"\nradius_m = 250.0\ndirection = \"left\"\nturns = 1.0\n";

#[test]
fn each_airframe_flies_at_its_cruise_speed() {
    for (aircraft, cruise) in [("trainer", 15.0), ("aerosonde", 25.0), ("fast", 40.0)] {
        let s = fly(&air_start("", -30.0, aircraft, MIX));
        let level = &s[10 * 60..20 * 60];
        let mean = level.iter().map(|x| x.airspeed_m_s()).sum::<f64>() / level.len() as f64;
        assert!((mean - cruise).abs() < 0.05 * cruise, "{aircraft}: mean airspeed {mean}");
        let top = s.iter().map(|x| x.alt_m).fold(f64::MIN, f64::max);
        assert!(top > 448.0, "{aircraft}: climbed to {top}");
        let left = s.iter().filter(|x| x.euler_deg().0 < -5.0).count();
        let right = s.iter().filter(|x| x.euler_deg().0 > 10.0).count();
        assert!(left > 600 && right > 300, "{aircraft}: left {left} right {right}");
    }
}

#[test]
fn s_turns_alternate_and_end_after_their_turns() {
    let seg = "[[segment]]\nkind = \"s_turns\"\nbank_deg = -30.0\nheading_change_deg = 120.0\nturns = 4\n\
               [[segment]]\nkind = \"straight_and_level\"\nduration_s = 5.0\n";
    let s = fly(&air_start("", 45.0, "fast", seg));
    // Sign changes of a bank beyond 15 deg: left, right, left, right.
    let mut signs: Vec<i32> = Vec::new();
    for x in &s {
        let r = x.euler_deg().0;
        if r.abs() > 15.0 {
            let sign = r.signum() as i32;
            if signs.last() != Some(&sign) {
                signs.push(sign);
            }
        }
    }
    assert_eq!(signs, vec![-1, 1, -1, 1], "bank sequence");
    // Four turns of 120 deg at 30 deg bank and 40 m/s: 4 * (2.094 rad) / (g tan 30 / 40) = 59 s, plus
    // roll reversals; then 5 s straight.
    let end = s.last().unwrap().t_s;
    assert!(end > 55.0 && end < 80.0, "{end}");
    let e = FlightPlan::from_toml_str(&air_start(
        "",
        45.0,
        "fast",
        "[[segment]]\nkind = \"s_turns\"\nturns = 2\n",
    ))
    .unwrap_err()
    .to_string();
    assert!(e.contains("bank_deg"), "{e}");
}

#[test]
fn places_from_the_equator_to_70_deg_and_dates_2000_to_2030_fly() {
    for (lat, date) in [(0.0, "2000-01-01"), (70.0, "2030.9"), (-70.0, "2015-06-30"), (-0.5, "2030-12-31")] {
        let top =
            if date.contains('-') { format!("date = \"{date}\"\n") } else { format!("date = {date}\n") };
        let plan = FlightPlan::from_toml_str(&air_start(&top, lat, "aerosonde", MIX)).unwrap();
        let year = plan.decimal_year().unwrap();
        assert!((2000.0..2031.0).contains(&year), "{year}");
        let s = simulate(&plan).unwrap_or_else(|e| panic!("lat {lat}: {e}"));
        assert!((s[0].lat_deg - lat).abs() < 1e-9 && s.len() > 100 * 60, "lat {lat}");
    }
}

#[test]
fn long_calm_legs_are_straight_and_level() {
    let seg = "[[segment]]\nkind = \"straight_and_level\"\nduration_s = 300.0\n";
    let text = format!(
        "[origin]\nlat_deg = 10.0\nlon_deg = 10.0\nalt_m = 400.0\nground_alt_m = 100.0\n[aircraft]\nmodel = \"trainer\"\n{seg}"
    );
    let s = fly(&text);
    assert_eq!(s.len(), 300 * 60);
    let worst_roll = s.iter().map(|x| x.euler_deg().0.abs()).fold(0.0, f64::max);
    let worst_rate = s.iter().map(|x| x.omega_body_rad_s.length().to_degrees()).fold(0.0, f64::max);
    // Calm air: wings exactly level; only the start's settling from the trim shows in the rates.
    assert!(worst_roll < 1e-6 && worst_rate < 0.01, "{worst_roll} {worst_rate}");
}

#[test]
fn example_plans_fly_to_their_end() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../configs/flights/");
    for name in ["trainer-circuit", "calm-cruise", "loiter", "fast-s-turns"] {
        let text = std::fs::read_to_string(format!("{dir}{name}.toml")).unwrap();
        let s = fly(&text);
        let end = s.last().unwrap();
        eprintln!("{name}: {} samples, {:.0} s", s.len(), end.t_s);
        assert!(end.t_s > 300.0, "{name}: ends at {}", end.t_s);
        if name == "trainer-circuit" {
            assert!(s[0].on_ground && end.on_ground && end.vel_ned_m_s == glam::DVec3::ZERO);
            assert!(s.iter().any(|x| x.vibration_acc_m_s2 != glam::DVec3::ZERO));
        }
    }
}
