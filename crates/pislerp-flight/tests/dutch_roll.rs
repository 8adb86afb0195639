//! The yaw damper (`[aircraft] yaw_damper`, `autopilot.rs`): in severe turbulence the fast
//! airframe's dutch roll stays damped with it, and without it runs into the limit cycle (roll
//! swinging at 2-3 Hz, body rates of several hundred deg/s) that it was added against.

use pislerp_flight::{FlightPlan, simulate};

/// A minute straight and level at the fast airframe's cruise (40 m/s) in severe turbulence with
/// a 12 m/s wind: the start of the family's `fast-s-turns` flights.
fn severe_cruise(seed: u64, yaw_damper: bool) -> String {
    format!(
        "output_rate_hz = 60.0\nseed = {seed}\n[origin]\nlat_deg = 0.4\nlon_deg = 9.5\nalt_m = 400.0\n\
         ground_alt_m = 10.0\n[aircraft]\nmodel = \"fast\"\nyaw_damper = {yaw_damper}\n\
         [wind]\nnorth_m_s = -10.0\neast_m_s = 6.6\nturbulence = \"severe\"\n\
         [[segment]]\nkind = \"straight_and_level\"\nduration_s = 60.0\n"
    )
}

/// The largest body rate of the flight, deg/s.
fn max_rate_deg_s(seed: u64, yaw_damper: bool) -> f64 {
    let plan = FlightPlan::from_toml_str(&severe_cruise(seed, yaw_damper)).unwrap_or_else(|e| panic!("{e}"));
    let s = simulate(&plan).unwrap_or_else(|e| panic!("seed {seed}, damper {yaw_damper}: {e}"));
    s.iter().map(|x| x.omega_body_rad_s.length().to_degrees()).fold(0.0, f64::max)
}

#[test]
fn the_yaw_damper_keeps_severe_turbulence_free_of_a_dutch_roll_limit_cycle() {
    let seeds = 1..=5;
    let with: Vec<f64> = seeds.clone().map(|s| max_rate_deg_s(s, true)).collect();
    let without: Vec<f64> = seeds.map(|s| max_rate_deg_s(s, false)).collect();
    eprintln!("largest body rate per seed, deg/s: with the damper {with:.0?}, without {without:.0?}");
    // Measured: 57-79 deg/s with it; 130-341 without (the limit cycle on seed 5).
    assert!(with.iter().all(|&r| r < 120.0), "with the damper: {with:?}");
    assert!(without.iter().any(|&r| r > 250.0), "without the damper: {without:?}");
}
