//! Successive-loop-closure autopilot of Beard & McLain (2012), chapter 6: roll attitude hold with
//! ailerons (section 6.3.1), course hold closing the roll loop (6.3.2), sideslip hold with the rudder
//! (6.3.3), pitch attitude hold with the elevator (6.4.1), altitude hold closing the pitch loop
//! (6.4.2), and airspeed hold with throttle (6.4.4).
//!
//! Gains are designed as in the book from the transfer-function coefficients of chapter 5
//! (eqs. 5.23-5.38) evaluated at the trim of the plan's start airspeed: each inner loop gets its
//! proportional gain from the actuator saturation `delta_max / e_max` (eq. 6.7 and analogues), its
//! natural frequency from that gain, and its derivative gain from the damping ratio; each outer loop
//! has a bandwidth `W` times lower (eqs. 6.12, 6.23). Feed-forward terms (trim surfaces, the
//! coordinated-turn bank of an orbit, the pitch and throttle of a climb or a banked turn) keep the
//! integrators small. Integrators stop integrating while their loop output saturates (anti-windup,
//! B&M section 6.5).
//!
//! Rudder: the book's sideslip hold (section 6.3.3, `delta_r` from `beta`) would hold `beta = 0`,
//! but with the rudder deflected against the yaw damping of a steady turn (`C_n_r r`), its side
//! force (`C_Y_delta_r = -0.17`) leaves a lateral specific force, so the turn is not coordinated in
//! the pilot's sense ("ball centred") and `tan(phi) = V psi_dot / g` is off by several percent. This
//! autopilot therefore closes the rudder loop on the lateral specific force `f_y` (a turn
//! coordinator): `delta_r = k_p f_y + k_i int f_y` (positive rudder lowers `f_y` through both its
//! side force and, via the yaw moment `C_n_delta_r < 0`, the sideslip), `k_p = 0.1 rad/(m/s^2)`,
//! `k_i = 0.2 rad/(m/s)`, chosen by simulation (steady-state sideslip in a 30 deg turn about 0.5 deg,
//! dutch roll well damped). Sideslip is thus damped by the rudder and comes out of the aerodynamics.
//!
//! Yaw damper: the rudder also takes the washed-out yaw rate, `delta_r += k_r (r - r_lp)` (`r_lp`
//! the yaw rate low-passed over [`YAW_DAMPER_WASHOUT_S`], so a steady turn's rate is not fought),
//! with `k_r = 0.3 (b / 2 V) (C_n_r / C_n_delta_r)`: the rudder adds 0.3 times the airframe's own
//! yaw damping `C_n_r` at the design airspeed `V` (`k_r` = 0.19 s for the Aerosonde, 0.057 s for
//! the fast airframe). Without it, severe turbulence set off a dutch roll that the coordinator
//! could not hold: roll swinging +-25 deg at 1.5 Hz (Aerosonde) and +-35 deg at 2.5 Hz (fast,
//! body rates up to 613 deg/s), a limit cycle that no real autopilot flies. Simulated with the
//! 20 ms servo lag, the fast airframe stays free of it for `k_r` from 0.05 to 0.1 s and oscillates
//! again from 0.15 s (its dutch roll is 3.3 times the Aerosonde's frequency, so the lag costs
//! more phase); the Aerosonde at 0.1, 0.2 and 0.3 s (measurements: `configs/sweeps/family.md`,
//! "the autopilot's yaw damper"). `[aircraft] yaw_damper = false` flies without it.

use crate::aerosonde::{AircraftParams, Controls};
use crate::trim::Trim;

/// Elevator, aileron and rudder saturation (rad): 30 deg.
pub const SURFACE_LIMIT_RAD: f64 = std::f64::consts::FRAC_PI_6;
/// Slew-rate limit of the bank command (rad/s): 45 deg/s, a typical small-UAV autopilot roll-in
/// rate (the bare roll loop of B&M would reverse a 30 deg bank at up to 170 deg/s with saturated
/// ailerons).
pub const BANK_SLEW_RAD_S: f64 = std::f64::consts::FRAC_PI_4;
/// Washout time constant of the yaw damper (s): the yaw rate low-passed over this is a steady
/// turn's, which the damper leaves alone.
pub const YAW_DAMPER_WASHOUT_S: f64 = 1.0;
/// The yaw damper's share of the airframe's own yaw damping (`C_n_r`) at the design airspeed.
const YAW_DAMPER_SHARE: f64 = 0.3;
/// Pitch command limits (rad): -15 .. +20 deg.
pub const PITCH_LIMITS_RAD: (f64, f64) = (-0.261_799_387_799_149_4, 0.349_065_850_398_865_9);

/// Loop gains.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gains {
    /// Roll: `delta_a = kp (phi_c - phi) + ki int - kd p`.
    pub roll_kp: f64,
    /// Roll integral gain (1/s).
    pub roll_ki: f64,
    /// Roll rate gain (s).
    pub roll_kd: f64,
    /// Course: `phi_c = phi_ff + kp (chi_c - chi) + ki int`.
    pub course_kp: f64,
    /// Course integral gain (1/s).
    pub course_ki: f64,
    /// Turn-coordination (rudder) gain on the lateral specific force (rad per m/s^2):
    /// `delta_r = kp f_y + ki int f_y`.
    pub beta_kp: f64,
    /// Turn-coordination integral gain (rad per m/s).
    pub beta_ki: f64,
    /// Yaw damper: rudder per unit washed-out yaw rate (rad per rad/s, i.e. s); 0: none.
    pub yaw_damper_s: f64,
    /// Pitch: `delta_e = delta_e_ff + kp (theta_c - theta) - kd q`.
    pub pitch_kp: f64,
    /// Pitch rate gain (s).
    pub pitch_kd: f64,
    /// Altitude: `theta_c = theta_ff + kp (h_c - h) + ki int` (rad/m).
    pub alt_kp: f64,
    /// Altitude integral gain (rad/(m s)).
    pub alt_ki: f64,
    /// Airspeed: `delta_t = delta_t_ff + kp (V_c - V) + ki int` (1/(m/s)).
    pub airspeed_kp: f64,
    /// Airspeed integral gain.
    pub airspeed_ki: f64,
}

impl Gains {
    /// B&M chapter 6 design at trim `t` with gravity `g`.
    pub fn design(p: &AircraftParams, t: &Trim, g: f64) -> Self {
        let va = t.airspeed_m_s;
        let rho = p.rho_kg_m3;
        let s = p.wing_area_m2;
        let (b, c) = (p.span_m, p.chord_m);
        let gamma = p.jx_kg_m2 * p.jz_kg_m2 - p.jxz_kg_m2 * p.jxz_kg_m2;
        let g3 = p.jz_kg_m2 / gamma;
        let g4 = p.jxz_kg_m2 / gamma;
        let c_p_p = g3 * p.c_ell_p + g4 * p.c_n_p;
        let c_p_da = g3 * p.c_ell_delta_a + g4 * p.c_n_delta_a;
        // Roll (B&M eq. 5.23 coefficients, design eqs. 6.7-6.9), e_phi_max = 15 deg, zeta = 0.9.
        let a_phi1 = -0.5 * rho * va * va * s * b * c_p_p * b / (2.0 * va);
        let a_phi2 = 0.5 * rho * va * va * s * b * c_p_da;
        let e_phi_max = 15f64.to_radians();
        let roll_kp = SURFACE_LIMIT_RAD / e_phi_max * a_phi2.signum();
        let wn_phi = (a_phi2.abs() * SURFACE_LIMIT_RAD / e_phi_max).sqrt();
        let roll_kd = (2.0 * 0.9 * wn_phi - a_phi1) / a_phi2;
        // Course (eq. 6.12-6.13), bandwidth separation W_chi = 25, zeta = 1.
        let wn_chi = wn_phi / 25.0;
        let course_kp = 2.0 * 1.0 * wn_chi * va / g;
        let course_ki = wn_chi * wn_chi * va / g;
        // Pitch (eqs. 5.29, 6.21-6.22), e_theta_max = 10 deg, zeta = 0.9.
        let qbar_cs_2jy = rho * va * va * c * s / (2.0 * p.jy_kg_m2);
        let a_th1 = -qbar_cs_2jy * p.c_m_q * c / (2.0 * va);
        let a_th2 = -qbar_cs_2jy * p.c_m_alpha;
        let a_th3 = qbar_cs_2jy * p.c_m_delta_e;
        let e_th_max = 10f64.to_radians();
        let pitch_kp = SURFACE_LIMIT_RAD / e_th_max * a_th3.signum();
        let wn_th = (a_th2 + SURFACE_LIMIT_RAD / e_th_max * a_th3.abs()).sqrt();
        let pitch_kd_book = (2.0 * 0.9 * wn_th - a_th1) / a_th3;
        let k_th_dc = pitch_kp * a_th3 / (a_th2 + pitch_kp * a_th3);
        // Altitude (eqs. 6.23-6.24), W_h = 15, zeta = 1.
        let wn_h = wn_th / 15.0;
        let alt_ki = wn_h * wn_h / (k_th_dc * va);
        let alt_kp = 2.0 * wn_h / (k_th_dc * va);
        // Airspeed with throttle (eqs. 5.36-5.37, 6.29-6.30), wn_V = 1 rad/s, zeta = 1.
        let a_v1 = rho * va * s / p.mass_kg
            * (p.c_d_0 + p.c_d_alpha * t.alpha_rad + p.c_d_delta_e * t.elevator_rad)
            + rho * p.prop_area_m2 * p.c_prop * va / p.mass_kg;
        let a_v2 = rho * p.prop_area_m2 * p.c_prop * p.k_motor * p.k_motor * t.throttle / p.mass_kg;
        let wn_v = 1.0;
        let airspeed_ki = wn_v * wn_v / a_v2;
        let airspeed_kp = (2.0 * wn_v - a_v1) / a_v2;
        // Yaw damper (module docs): the rudder's yaw moment per unit yaw rate is the share of the
        // aerodynamic yaw damping `C_n_r b / 2V`.
        let yaw_damper_s = YAW_DAMPER_SHARE * b / (2.0 * va) * p.c_n_r / p.c_n_delta_r;
        Self {
            roll_kp,
            roll_ki: 0.1 * roll_kp.abs(),
            roll_kd,
            course_kp,
            course_ki,
            beta_kp: 0.1,
            beta_ki: 0.2,
            yaw_damper_s,
            pitch_kp,
            // The book's pitch kd is negative with kp (a_th3 < 0): delta_e = kp e - kd q with kd < 0.
            pitch_kd: pitch_kd_book,
            alt_kp,
            alt_ki,
            airspeed_kp,
            airspeed_ki,
        }
    }
}

/// What the autopilot measures (truth: the simulation gives it the true state).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Measured {
    /// Roll (rad).
    pub roll_rad: f64,
    /// Pitch (rad).
    pub pitch_rad: f64,
    /// Course over ground (rad).
    pub course_rad: f64,
    /// Body rates (rad/s).
    pub p_rad_s: f64,
    /// Pitch rate (rad/s).
    pub q_rad_s: f64,
    /// Altitude (m).
    pub alt_m: f64,
    /// Airspeed (m/s).
    pub airspeed_m_s: f64,
    /// Sideslip (rad).
    pub beta_rad: f64,
    /// Lateral specific force `f_y` (m/s^2): the "ball" of a turn coordinator.
    pub lateral_specific_force_m_s2: f64,
    /// Yaw rate (rad/s, body z).
    pub r_rad_s: f64,
}

/// Commands to the autopilot for one step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Commands {
    /// Course command (rad) or `None` to fly `bank_rad` directly.
    pub course_rad: Option<f64>,
    /// Bank feed-forward (rad), or the bank command itself when `course_rad` is `None`.
    pub bank_rad: f64,
    /// Altitude command (m).
    pub alt_m: f64,
    /// Pitch feed-forward (rad).
    pub pitch_ff_rad: f64,
    /// Airspeed command (m/s).
    pub airspeed_m_s: f64,
    /// Throttle feed-forward.
    pub throttle_ff: f64,
}

/// Autopilot integrator state.
#[derive(Debug, Clone, PartialEq)]
pub struct Autopilot {
    /// Gains.
    pub gains: Gains,
    /// Bank command limit (rad).
    pub max_bank_rad: f64,
    /// Trim elevator used as feed-forward (rad).
    pub elevator_trim_rad: f64,
    i_roll: f64,
    i_course: f64,
    i_beta: f64,
    i_alt: f64,
    i_speed: f64,
    bank_cmd_rad: f64,
    /// The yaw damper's low-passed yaw rate (rad/s): the steady part it leaves alone.
    r_steady_rad_s: f64,
}

/// Wrap an angle to (-pi, pi].
pub fn wrap_pi(a: f64) -> f64 {
    let r = (a + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI;
    if r <= -std::f64::consts::PI { r + std::f64::consts::TAU } else { r }
}

impl Autopilot {
    /// New autopilot with zeroed integrators.
    pub fn new(gains: Gains, max_bank_rad: f64, elevator_trim_rad: f64) -> Self {
        Self {
            gains,
            max_bank_rad,
            elevator_trim_rad,
            i_roll: 0.0,
            i_course: 0.0,
            i_beta: 0.0,
            i_alt: 0.0,
            i_speed: 0.0,
            bank_cmd_rad: 0.0,
            r_steady_rad_s: 0.0,
        }
    }

    /// Bumpless transfer at lift-off: preset the altitude and airspeed integrators so that, with
    /// no altitude or airspeed error, the pitch command equals `pitch_rad` (given the pitch
    /// feed-forward `pitch_ff_rad`) and the throttle equals `throttle` (given `throttle_ff`).
    pub fn preset_longitudinal(
        &mut self,
        pitch_rad: f64,
        pitch_ff_rad: f64,
        throttle: f64,
        throttle_ff: f64,
    ) {
        let k = &self.gains;
        if k.alt_ki != 0.0 {
            self.i_alt = (pitch_rad - pitch_ff_rad) / k.alt_ki;
        }
        if k.airspeed_ki != 0.0 {
            self.i_speed = (throttle - throttle_ff) / k.airspeed_ki;
        }
    }

    /// Forget the course integrator (at a change of lateral mode).
    pub fn reset_course(&mut self) {
        self.i_course = 0.0;
    }

    /// One control step of length `dt_s`: surface and throttle commands.
    pub fn step(&mut self, m: &Measured, c: &Commands, dt_s: f64) -> Controls {
        let k = &self.gains;
        // Lateral: course -> bank.
        let phi_c = match c.course_rad {
            Some(chi_c) => {
                let e = wrap_pi(chi_c - m.course_rad);
                let raw = c.bank_rad + k.course_kp * e + k.course_ki * self.i_course;
                if raw.abs() < self.max_bank_rad {
                    self.i_course += e * dt_s;
                }
                raw.clamp(-self.max_bank_rad, self.max_bank_rad)
            }
            None => {
                self.i_course = 0.0;
                c.bank_rad.clamp(-self.max_bank_rad, self.max_bank_rad)
            }
        };
        let step = BANK_SLEW_RAD_S * dt_s;
        self.bank_cmd_rad += (phi_c - self.bank_cmd_rad).clamp(-step, step);
        let e_phi = self.bank_cmd_rad - m.roll_rad;
        let da_raw = k.roll_kp * e_phi + k.roll_ki * self.i_roll - k.roll_kd * m.p_rad_s;
        if da_raw.abs() < SURFACE_LIMIT_RAD {
            self.i_roll = (self.i_roll + e_phi * dt_s).clamp(-0.2, 0.2);
        }
        let fy = m.lateral_specific_force_m_s2;
        self.r_steady_rad_s += (m.r_rad_s - self.r_steady_rad_s) * (dt_s / YAW_DAMPER_WASHOUT_S).min(1.0);
        let yaw_damping = k.yaw_damper_s * (m.r_rad_s - self.r_steady_rad_s);
        let dr_raw = k.beta_kp * fy + k.beta_ki * self.i_beta + yaw_damping;
        if dr_raw.abs() < SURFACE_LIMIT_RAD {
            self.i_beta += fy * dt_s;
        }
        // Longitudinal: altitude -> pitch -> elevator.
        let e_h = c.alt_m - m.alt_m;
        let th_raw = c.pitch_ff_rad + k.alt_kp * e_h + k.alt_ki * self.i_alt;
        let (lo, hi) = PITCH_LIMITS_RAD;
        if th_raw > lo && th_raw < hi {
            self.i_alt += e_h * dt_s;
        }
        let theta_c = th_raw.clamp(lo, hi);
        let de_raw = self.elevator_trim_rad + k.pitch_kp * (theta_c - m.pitch_rad) - k.pitch_kd * m.q_rad_s;
        // Airspeed -> throttle.
        let e_v = c.airspeed_m_s - m.airspeed_m_s;
        let dt_raw = c.throttle_ff + k.airspeed_kp * e_v + k.airspeed_ki * self.i_speed;
        if dt_raw > 0.0 && dt_raw < 1.0 {
            self.i_speed += e_v * dt_s;
        }
        Controls {
            elevator_rad: de_raw.clamp(-SURFACE_LIMIT_RAD, SURFACE_LIMIT_RAD),
            aileron_rad: da_raw.clamp(-SURFACE_LIMIT_RAD, SURFACE_LIMIT_RAD),
            rudder_rad: dr_raw.clamp(-SURFACE_LIMIT_RAD, SURFACE_LIMIT_RAD),
            throttle: dt_raw.clamp(0.0, 1.0),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wrap() {
        assert!((wrap_pi(3.5 * std::f64::consts::PI) + 0.5 * std::f64::consts::PI).abs() < 1e-12);
        assert_eq!(wrap_pi(-std::f64::consts::PI), std::f64::consts::PI);
    }

    #[test]
    fn designed_gains_have_book_signs() {
        let p = AircraftParams::aerosonde();
        let t = crate::trim::trim(&p, 25.0, 0.0, 9.80665).unwrap();
        let g = Gains::design(&p, &t, 9.80665);
        assert!(g.roll_kp > 0.0 && g.roll_kd > 0.0, "{g:?}");
        assert!(g.pitch_kp < 0.0 && g.pitch_kd < 0.0, "{g:?}");
        assert!(g.alt_kp > 0.0 && g.alt_ki > 0.0 && g.airspeed_kp > 0.0 && g.airspeed_ki > 0.0, "{g:?}");
    }
}
