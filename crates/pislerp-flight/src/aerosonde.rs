//! The Aerosonde small UAV: mass properties, aerodynamic coefficients and propulsion model of
//! Beard & McLain, *Small Unmanned Aircraft: Theory and Practice*, Princeton University Press, 2012
//! (hereafter "B&M"), Appendix E.2 (Table E.2, "Aerosonde UAV"), with the force and moment model of
//! chapter 4 (eqs. 4.18-4.20) and the nonlinear lift/drag of section 4.4 (eqs. 4.9-4.11).
//!
//! Every coefficient below is the Table E.2 value (also used, with the same numbers, by the book's
//! companion `mavsim` code, file `aerosonde_parameters`). Angles in radians, SI units.

use glam::DVec3;

/// Control surface and throttle deflections.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Controls {
    /// Elevator (rad), B&M sign: positive trailing edge down gives nose-down moment (`C_m_delta_e < 0`).
    pub elevator_rad: f64,
    /// Aileron (rad), positive gives positive (right-wing-down) rolling moment.
    pub aileron_rad: f64,
    /// Rudder (rad), B&M sign (`C_n_delta_r < 0`).
    pub rudder_rad: f64,
    /// Throttle, 0..1 (B&M `delta_t`).
    pub throttle: f64,
}

/// Airframe parameters. `Default` is the Aerosonde of B&M Table E.2.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AircraftParams {
    /// Mass (kg). Table E.2: 13.5.
    pub mass_kg: f64,
    /// Inertia about body x (kg m^2). Table E.2: 0.8244.
    pub jx_kg_m2: f64,
    /// Inertia about body y (kg m^2). Table E.2: 1.135.
    pub jy_kg_m2: f64,
    /// Inertia about body z (kg m^2). Table E.2: 1.759.
    pub jz_kg_m2: f64,
    /// Product of inertia x-z (kg m^2). Table E.2: 0.1204.
    pub jxz_kg_m2: f64,
    /// Wing area (m^2). Table E.2: 0.55.
    pub wing_area_m2: f64,
    /// Wing span (m). Table E.2: 2.8956.
    pub span_m: f64,
    /// Mean aerodynamic chord (m). Table E.2: 0.18994.
    pub chord_m: f64,
    /// Propeller disc area (m^2). Table E.2: 0.2027.
    pub prop_area_m2: f64,
    /// Air density (kg/m^3). Table E.2: 1.2682.
    pub rho_kg_m3: f64,
    /// Motor constant `k_motor` (m/s per unit throttle). Table E.2: 80.
    pub k_motor: f64,
    /// Propeller torque constant `k_T_P`. Table E.2: 0.
    pub k_t_p: f64,
    /// Propeller speed constant `k_Omega`. Table E.2: 0.
    pub k_omega: f64,
    /// Oswald efficiency `e`. Table E.2: 0.9.
    pub oswald_e: f64,
    /// Propeller efficiency `C_prop`. Table E.2: 1.0.
    pub c_prop: f64,
    /// Stall blending transition rate `M`. Table E.2: 50.
    pub stall_m: f64,
    /// Stall angle `alpha_0` (rad). Table E.2: 0.4712.
    pub alpha0_rad: f64,
    /// Parasitic drag `C_D_p`. Table E.2: 0.0437.
    pub c_d_p: f64,
    /// `C_L_0`. Table E.2: 0.28.
    pub c_l_0: f64,
    /// `C_L_alpha` (1/rad). Table E.2: 3.45.
    pub c_l_alpha: f64,
    /// `C_L_q`. Table E.2: 0.
    pub c_l_q: f64,
    /// `C_L_delta_e`. Table E.2: -0.36.
    pub c_l_delta_e: f64,
    /// `C_D_0` (linear drag model, used only by the autopilot gain design). Table E.2: 0.03.
    pub c_d_0: f64,
    /// `C_D_alpha` (linear drag model, autopilot design only). Table E.2: 0.30.
    pub c_d_alpha: f64,
    /// `C_D_q`. Table E.2: 0.
    pub c_d_q: f64,
    /// `C_D_delta_e`. Table E.2: 0.
    pub c_d_delta_e: f64,
    /// `C_m_0`. Table E.2: -0.02338.
    pub c_m_0: f64,
    /// `C_m_alpha`. Table E.2: -0.38.
    pub c_m_alpha: f64,
    /// `C_m_q`. Table E.2: -3.6.
    pub c_m_q: f64,
    /// `C_m_delta_e`. Table E.2: -0.5.
    pub c_m_delta_e: f64,
    /// `C_Y_0`. Table E.2: 0.
    pub c_y_0: f64,
    /// `C_Y_beta`. Table E.2: -0.98.
    pub c_y_beta: f64,
    /// `C_Y_p`. Table E.2: 0.
    pub c_y_p: f64,
    /// `C_Y_r`. Table E.2: 0.
    pub c_y_r: f64,
    /// `C_Y_delta_a`. Table E.2: 0.
    pub c_y_delta_a: f64,
    /// `C_Y_delta_r`. Table E.2: -0.17.
    pub c_y_delta_r: f64,
    /// `C_ell_0`. Table E.2: 0.
    pub c_ell_0: f64,
    /// `C_ell_beta`. Table E.2: -0.12.
    pub c_ell_beta: f64,
    /// `C_ell_p`. Table E.2: -0.26.
    pub c_ell_p: f64,
    /// `C_ell_r`. Table E.2: 0.14.
    pub c_ell_r: f64,
    /// `C_ell_delta_a`. Table E.2: 0.08.
    pub c_ell_delta_a: f64,
    /// `C_ell_delta_r`. Table E.2: 0.105.
    pub c_ell_delta_r: f64,
    /// `C_n_0`. Table E.2: 0.
    pub c_n_0: f64,
    /// `C_n_beta`. Table E.2: 0.25.
    pub c_n_beta: f64,
    /// `C_n_p`. Table E.2: 0.022.
    pub c_n_p: f64,
    /// `C_n_r`. Table E.2: -0.35.
    pub c_n_r: f64,
    /// `C_n_delta_a`. Table E.2: 0.06.
    pub c_n_delta_a: f64,
    /// `C_n_delta_r`. Table E.2: -0.032.
    pub c_n_delta_r: f64,
}

impl Default for AircraftParams {
    fn default() -> Self {
        Self::aerosonde()
    }
}

/// Aerodynamic state derived from the body-frame air-relative velocity.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AirData {
    /// True airspeed (m/s).
    pub airspeed_m_s: f64,
    /// Angle of attack `atan2(w, u)` (rad).
    pub alpha_rad: f64,
    /// Sideslip `asin(v / V_a)` (rad).
    pub beta_rad: f64,
}

/// Below this airspeed the aerodynamic rate-damping terms (which divide by `V_a`) use this value
/// instead; forces themselves scale with `V_a^2` and vanish smoothly. Only reached by a vehicle at
/// rest in calm air, which the flight simulation never integrates.
pub const MIN_AIRSPEED_FOR_DAMPING_M_S: f64 = 1.0;

impl AirData {
    /// Air data of a body-frame air-relative velocity `(u_r, v_r, w_r)` (B&M eq. 2.8). A zero
    /// vector gives zero airspeed, alpha and beta (documented fallback).
    pub fn from_body_velocity(v_air_body_m_s: DVec3) -> Self {
        let va = v_air_body_m_s.length();
        if va < 1e-12 || !va.is_finite() {
            return Self { airspeed_m_s: 0.0, alpha_rad: 0.0, beta_rad: 0.0 };
        }
        Self {
            airspeed_m_s: va,
            // atan(w/u) equals atan2(w, u) for u > 0 (always in flight) and is about 3x cheaper.
            alpha_rad: if v_air_body_m_s.x > 0.0 {
                (v_air_body_m_s.z / v_air_body_m_s.x).atan()
            } else {
                v_air_body_m_s.z.atan2(v_air_body_m_s.x)
            },
            beta_rad: (v_air_body_m_s.y / va).clamp(-1.0, 1.0).asin(),
        }
    }
}

impl AircraftParams {
    /// The Aerosonde UAV of B&M Appendix E, Table E.2 (every value cited at its field).
    pub fn aerosonde() -> Self {
        Self {
            mass_kg: 13.5,
            jx_kg_m2: 0.8244,
            jy_kg_m2: 1.135,
            jz_kg_m2: 1.759,
            jxz_kg_m2: 0.1204,
            wing_area_m2: 0.55,
            span_m: 2.8956,
            chord_m: 0.18994,
            prop_area_m2: 0.2027,
            rho_kg_m3: 1.2682,
            k_motor: 80.0,
            k_t_p: 0.0,
            k_omega: 0.0,
            oswald_e: 0.9,
            c_prop: 1.0,
            stall_m: 50.0,
            alpha0_rad: 0.4712,
            c_d_p: 0.0437,
            c_l_0: 0.28,
            c_l_alpha: 3.45,
            c_l_q: 0.0,
            c_l_delta_e: -0.36,
            c_d_0: 0.03,
            c_d_alpha: 0.30,
            c_d_q: 0.0,
            c_d_delta_e: 0.0,
            c_m_0: -0.02338,
            c_m_alpha: -0.38,
            c_m_q: -3.6,
            c_m_delta_e: -0.5,
            c_y_0: 0.0,
            c_y_beta: -0.98,
            c_y_p: 0.0,
            c_y_r: 0.0,
            c_y_delta_a: 0.0,
            c_y_delta_r: -0.17,
            c_ell_0: 0.0,
            c_ell_beta: -0.12,
            c_ell_p: -0.26,
            c_ell_r: 0.14,
            c_ell_delta_a: 0.08,
            c_ell_delta_r: 0.105,
            c_n_0: 0.0,
            c_n_beta: 0.25,
            c_n_p: 0.022,
            c_n_r: -0.35,
            c_n_delta_a: 0.06,
            c_n_delta_r: -0.032,
        }
    }

    /// Wing aspect ratio `b^2 / S`.
    pub fn aspect_ratio(&self) -> f64 {
        self.span_m * self.span_m / self.wing_area_m2
    }

    /// Nonlinear lift coefficient `C_L(alpha)` of B&M eq. 4.9: the linear model blended into flat
    /// plate lift `2 sign(alpha) sin^2(alpha) cos(alpha)` past stall by the sigmoid `sigma` of eq. 4.10.
    pub fn lift_coefficient(&self, alpha_rad: f64) -> f64 {
        let (s, c) = alpha_rad.sin_cos();
        self.lift_coefficient_sc(&AeroConstants::new(self), alpha_rad, s, c)
    }

    /// [`Self::lift_coefficient`] with `sin(alpha)`, `cos(alpha)` already known.
    ///
    /// `sigma = (1 + e- + e+) / ((1 + e-)(1 + e+))` with `e- = exp(-M (alpha - alpha0))`,
    /// `e+ = exp(M (alpha + alpha0))`; since `e- e+ = exp(2 M alpha0)` only one exponential is
    /// evaluated. It is computed in the algebraically equal form
    /// `1/(1+e-) + 1/(1+e+) - 1/((1+e-)(1+e+))`, which stays exact when one exponential overflows
    /// to infinity (small or very large alpha).
    pub fn lift_coefficient_sc(&self, k: &AeroConstants, alpha_rad: f64, s: f64, c: f64) -> f64 {
        let a = alpha_rad;
        let e_minus = (-self.stall_m * (a - self.alpha0_rad)).exp();
        let e_plus = k.exp_2m_alpha0 / e_minus;
        let (im, ip) = (1.0 / (1.0 + e_minus), 1.0 / (1.0 + e_plus));
        let sigma = im + ip - im * ip;
        (1.0 - sigma) * (self.c_l_0 + self.c_l_alpha * a) + sigma * (2.0 * a.signum() * s * s * c)
    }

    /// Nonlinear drag coefficient `C_D(alpha) = C_D_p + (C_L_0 + C_L_alpha alpha)^2 / (pi e AR)`,
    /// B&M eq. 4.11 (parabolic polar).
    pub fn drag_coefficient(&self, alpha_rad: f64) -> f64 {
        self.drag_coefficient_k(&AeroConstants::new(self), alpha_rad)
    }

    /// [`Self::drag_coefficient`] with precomputed constants.
    pub fn drag_coefficient_k(&self, k: &AeroConstants, alpha_rad: f64) -> f64 {
        let cl_lin = self.c_l_0 + self.c_l_alpha * alpha_rad;
        self.c_d_p + cl_lin * cl_lin * k.inv_pi_e_ar
    }

    /// Aerodynamic plus propulsive force (N) and moment (N m) in the body frame, gravity excluded,
    /// B&M eqs. 4.18-4.20 (with eq. 4.14-4.17 propeller model
    /// `F_prop = 1/2 rho S_prop C_prop ((k_motor delta_t)^2 - V_a^2)` along body x).
    pub fn forces_moments(
        &self,
        v_air_body_m_s: DVec3,
        omega_body_rad_s: DVec3,
        u: &Controls,
    ) -> (DVec3, DVec3) {
        self.forces_moments_k(&AeroConstants::new(self), v_air_body_m_s, omega_body_rad_s, u)
    }

    /// [`Self::forces_moments`] with precomputed constants (the integrator's fast path).
    pub fn forces_moments_k(
        &self,
        k: &AeroConstants,
        v_air_body_m_s: DVec3,
        omega_body_rad_s: DVec3,
        u: &Controls,
    ) -> (DVec3, DVec3) {
        let air = AirData::from_body_velocity(v_air_body_m_s);
        self.forces_moments_with_air(k, v_air_body_m_s, &air, omega_body_rad_s, u)
    }

    /// [`Self::forces_moments_k`] with the air data of `v_air_body_m_s` already computed
    /// (`air` must be `AirData::from_body_velocity(v_air_body_m_s)`): the integrator computes it
    /// once per state and gives the same value to the autopilot's measurements.
    pub fn forces_moments_with_air(
        &self,
        k: &AeroConstants,
        v_air_body_m_s: DVec3,
        air: &AirData,
        omega_body_rad_s: DVec3,
        u: &Controls,
    ) -> (DVec3, DVec3) {
        let va = air.airspeed_m_s;
        let va_damp = va.max(MIN_AIRSPEED_FOR_DAMPING_M_S);
        let (alpha, beta) = (air.alpha_rad, air.beta_rad);
        let (p, q, r) = (omega_body_rad_s.x, omega_body_rad_s.y, omega_body_rad_s.z);
        let qbar_s = 0.5 * self.rho_kg_m3 * va * va * self.wing_area_m2;
        // sin/cos of alpha straight from the velocity components (alpha = atan2(w, u)).
        let uw = (v_air_body_m_s.x * v_air_body_m_s.x + v_air_body_m_s.z * v_air_body_m_s.z).sqrt();
        let (sa, ca) = if uw > 1e-12 { (v_air_body_m_s.z / uw, v_air_body_m_s.x / uw) } else { (0.0, 1.0) };
        let cl = self.lift_coefficient_sc(k, alpha, sa, ca);
        let cd = self.drag_coefficient_k(k, alpha);
        // Body-axis force coefficients, B&M eq. 4.19.
        let cx = -cd * ca + cl * sa;
        let cx_q = -self.c_d_q * ca + self.c_l_q * sa;
        let cx_de = -self.c_d_delta_e * ca + self.c_l_delta_e * sa;
        let cz = -cd * sa - cl * ca;
        let cz_q = -self.c_d_q * sa - self.c_l_q * ca;
        let cz_de = -self.c_d_delta_e * sa - self.c_l_delta_e * ca;
        let c_over_2v = self.chord_m / (2.0 * va_damp);
        let b_over_2v = self.span_m / (2.0 * va_damp);
        let prop = 0.5
            * self.rho_kg_m3
            * self.prop_area_m2
            * self.c_prop
            * ((self.k_motor * u.throttle).powi(2) - va * va);
        let fx = qbar_s * (cx + cx_q * c_over_2v * q + cx_de * u.elevator_rad) + prop;
        let fy = qbar_s
            * (self.c_y_0
                + self.c_y_beta * beta
                + self.c_y_p * b_over_2v * p
                + self.c_y_r * b_over_2v * r
                + self.c_y_delta_a * u.aileron_rad
                + self.c_y_delta_r * u.rudder_rad);
        let fz = qbar_s * (cz + cz_q * c_over_2v * q + cz_de * u.elevator_rad);
        let ell = qbar_s
            * self.span_m
            * (self.c_ell_0
                + self.c_ell_beta * beta
                + self.c_ell_p * b_over_2v * p
                + self.c_ell_r * b_over_2v * r
                + self.c_ell_delta_a * u.aileron_rad
                + self.c_ell_delta_r * u.rudder_rad)
            - self.k_t_p * (self.k_omega * u.throttle).powi(2);
        let m = qbar_s
            * self.chord_m
            * (self.c_m_0
                + self.c_m_alpha * alpha
                + self.c_m_q * c_over_2v * q
                + self.c_m_delta_e * u.elevator_rad);
        let n = qbar_s
            * self.span_m
            * (self.c_n_0
                + self.c_n_beta * beta
                + self.c_n_p * b_over_2v * p
                + self.c_n_r * b_over_2v * r
                + self.c_n_delta_a * u.aileron_rad
                + self.c_n_delta_r * u.rudder_rad);
        (DVec3::new(fx, fy, fz), DVec3::new(ell, m, n))
    }

    /// Body angular acceleration from Euler's equation `J w' = M - w x J w` for the symmetric
    /// inertia tensor with `J_xz` (B&M eq. 3.17 with the Gamma constants of eq. 3.13).
    pub fn angular_acceleration(&self, omega: DVec3, moment: DVec3) -> DVec3 {
        InertiaGammas::new(self).angular_acceleration(omega, moment)
    }

    /// Stall speed (m/s) in straight level flight at load factor `n`: `sqrt(2 n m g / (rho S C_L,max))`,
    /// with `C_L,max` the maximum of [`Self::lift_coefficient`] over 0..0.8 rad (found by a 0.5 mrad
    /// scan; 1.632 at alpha = 0.4125 rad for the Aerosonde, giving 15.25 m/s at n = 1 and standard gravity).
    pub fn stall_speed_m_s(&self, load_factor: f64, gravity_m_s2: f64) -> f64 {
        let cl_max = (0..1600).map(|i| self.lift_coefficient(i as f64 * 5e-4)).fold(0.0, f64::max);
        (2.0 * load_factor * self.mass_kg * gravity_m_s2 / (self.rho_kg_m3 * self.wing_area_m2 * cl_max))
            .sqrt()
    }
}

/// Constants of the aerodynamic model derived from [`AircraftParams`] (precomputed for speed).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AeroConstants {
    /// `exp(2 M alpha0)`: `e- e+` of the stall blending sigmoid.
    pub exp_2m_alpha0: f64,
    /// `1 / (pi e AR)` of the parabolic drag polar.
    pub inv_pi_e_ar: f64,
}

impl AeroConstants {
    /// Constants of an airframe.
    pub fn new(p: &AircraftParams) -> Self {
        Self {
            exp_2m_alpha0: (2.0 * p.stall_m * p.alpha0_rad).exp(),
            inv_pi_e_ar: 1.0 / (std::f64::consts::PI * p.oswald_e * p.aspect_ratio()),
        }
    }
}

/// The Gamma constants of B&M eq. 3.13 (precomputed: the integrator evaluates them four times per
/// step otherwise).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InertiaGammas {
    g: [f64; 8],
    inv_jy: f64,
}

impl InertiaGammas {
    /// Gammas of an airframe.
    pub fn new(p: &AircraftParams) -> Self {
        let (jx, jy, jz, jxz) = (p.jx_kg_m2, p.jy_kg_m2, p.jz_kg_m2, p.jxz_kg_m2);
        let gamma = jx * jz - jxz * jxz;
        Self {
            g: [
                jxz * (jx - jy + jz) / gamma,
                (jz * (jz - jy) + jxz * jxz) / gamma,
                jz / gamma,
                jxz / gamma,
                (jz - jx) / jy,
                jxz / jy,
                ((jx - jy) * jx + jxz * jxz) / gamma,
                jx / gamma,
            ],
            inv_jy: 1.0 / jy,
        }
    }

    /// `omega'` for body rates `omega` and moment `moment` (B&M eq. 3.17).
    pub fn angular_acceleration(&self, omega: DVec3, moment: DVec3) -> DVec3 {
        let [g1, g2, g3, g4, g5, g6, g7, g8] = self.g;
        let (p, q, r) = (omega.x, omega.y, omega.z);
        let (l, m, n) = (moment.x, moment.y, moment.z);
        DVec3::new(
            g1 * p * q - g2 * q * r + g3 * l + g4 * n,
            g5 * p * r - g6 * (p * p - r * r) + m * self.inv_jy,
            g7 * p * q - g1 * q * r + g4 * l + g8 * n,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lift_is_linear_below_stall_and_drops_after() {
        let p = AircraftParams::aerosonde();
        assert!((p.lift_coefficient(0.05) - (0.28 + 3.45 * 0.05)).abs() < 1e-6);
        assert!(p.lift_coefficient(0.7) < p.lift_coefficient(0.35));
    }

    #[test]
    fn stall_speed_is_plausible() {
        let v = AircraftParams::aerosonde().stall_speed_m_s(1.0, 9.80665);
        assert!(v > 12.0 && v < 20.0, "{v}");
    }

    #[test]
    fn zero_airspeed_gives_finite_forces() {
        let p = AircraftParams::aerosonde();
        let (f, m) = p.forces_moments(DVec3::ZERO, DVec3::new(0.1, 0.0, 0.0), &Controls::default());
        assert!(f.is_finite() && m.is_finite());
        let a = AirData::from_body_velocity(DVec3::ZERO);
        assert_eq!((a.airspeed_m_s, a.alpha_rad, a.beta_rad), (0.0, 0.0, 0.0));
    }
}
