//! The airframes a plan can fly (`[aircraft] model = ...`): the Aerosonde of Beard & McLain and two
//! speed classes derived from it by dynamically similar scaling.
//!
//! | model | mass | span | wing area | cruise (default `start.airspeed_m_s`) | 1-g stall | default max airspeed |
//! | --- | --- | --- | --- | --- | --- | --- |
//! | `aerosonde` | 13.5 kg | 2.896 m | 0.550 m^2 | 25 m/s | 15.25 m/s | 35 m/s |
//! | `trainer` | 1.5 kg | 1.609 m | 0.170 m^2 | 15 m/s | 9.15 m/s | 21 m/s |
//! | `fast` | 8.0 kg | 1.393 m | 0.127 m^2 | 40 m/s | 24.4 m/s | 56 m/s |
//!
//! **Scaling** (for `trainer` and `fast`). A mass `M` and a cruise speed `V = v V_0` (`V_0` = 25 m/s,
//! the Aerosonde's) fix a length scale `L` by asking that lift balance weight at the same angle of
//! attack, i.e. the same lift coefficient: `M g = 1/2 rho (v V_0)^2 (L^2 S_0) C_L`, so
//! `L^2 = (M / M_0) / v^2`. Then: span, chord x `L`; wing and propeller disc areas x `L^2`; the
//! moments and product of inertia x `(M / M_0) L^2`; the motor constant `k_motor` (the propeller's
//! exit speed per unit throttle) x `v`, so thrust scales like drag and the trim throttle is the
//! Aerosonde's; every dimensionless coefficient (lift, drag, moment, stability and control
//! derivatives, stall model, Oswald factor, propeller efficiency) is the Aerosonde's (B&M Table
//! E.2). A scaled airframe therefore trims at the Aerosonde's angle of attack, elevator and throttle
//! at its own cruise speed, and its stall speed is `v` times the Aerosonde's. The autopilot gains
//! are designed for each airframe by the same B&M chapter 6 method at its start trim.
//!
//! **Limits of the scaling.** It is not Froude scaling (which needs `v^2 = L` and would give a
//! 0.63 kg trainer): the trainer's rotational modes are relatively faster and its turns at a given
//! bank slower than the Aerosonde's, as for real small models. The trainer keeps the Aerosonde's
//! aspect ratio (15.2; a real foam trainer has 6-8, so its induced drag is lower here) and its
//! wing loading comes out at 8.8 kg/m^2 (real foam trainers 3-6). The fast airframe's 63 kg/m^2
//! is that of a jet model or target drone. These are airframes "of that class" for attitude
//! estimation (what matters is speed, rates, load factors and their frequencies), not models of a
//! particular aircraft.

use serde::Deserialize;

use crate::aerosonde::AircraftParams;

/// Aerosonde mass (kg), B&M Table E.2: the reference of the scaling.
const AEROSONDE_MASS_KG: f64 = 13.5;
/// Aerosonde cruise speed (m/s): the speed the B&M parameters are used at (and this crate's default).
const AEROSONDE_CRUISE_M_S: f64 = 25.0;
/// Aerosonde default highest airspeed (m/s).
const AEROSONDE_MAX_AIRSPEED_M_S: f64 = 35.0;

/// Which airframe a plan flies.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum AircraftModel {
    /// The Aerosonde of B&M Appendix E (default): 13.5 kg, 25 m/s.
    #[default]
    Aerosonde,
    /// A 1.5 kg trainer at 15 m/s (scaled Aerosonde).
    Trainer,
    /// An 8 kg fast airframe at 40 m/s (scaled Aerosonde).
    Fast,
}

impl AircraftModel {
    /// Mass (kg) and cruise speed (m/s) of the model.
    fn mass_and_cruise(self) -> (f64, f64) {
        match self {
            Self::Aerosonde => (AEROSONDE_MASS_KG, AEROSONDE_CRUISE_M_S),
            Self::Trainer => (1.5, 15.0),
            Self::Fast => (8.0, 40.0),
        }
    }

    /// Airframe parameters (the Aerosonde's own for `aerosonde`, scaled for the others).
    pub fn params(self) -> AircraftParams {
        match self {
            Self::Aerosonde => AircraftParams::aerosonde(),
            other => {
                let (m, v) = other.mass_and_cruise();
                scaled_aerosonde(m, v / AEROSONDE_CRUISE_M_S)
            }
        }
    }

    /// Cruise airspeed (m/s): the default of `start.airspeed_m_s` and of climb-out speeds.
    pub fn cruise_airspeed_m_s(self) -> f64 {
        self.mass_and_cruise().1
    }

    /// Default highest airspeed (m/s): 35 m/s for the Aerosonde, scaled with the cruise speed.
    pub fn default_max_airspeed_m_s(self) -> f64 {
        AEROSONDE_MAX_AIRSPEED_M_S * self.cruise_airspeed_m_s() / AEROSONDE_CRUISE_M_S
    }

    /// Length scale `L` relative to the Aerosonde (1 for the Aerosonde itself).
    pub fn length_scale(self) -> f64 {
        let (m, v) = self.mass_and_cruise();
        let ratio = v / AEROSONDE_CRUISE_M_S;
        ((m / AEROSONDE_MASS_KG) / (ratio * ratio)).sqrt()
    }

    /// Scale the turn coordinator's gains (fixed for the Aerosonde, not designed: see
    /// [`crate::autopilot`]) to the airframe. Its rudder's side force per unit mass is the same for
    /// every scaled airframe, but its yaw acceleration per unit rudder grows as `1 / L`, and the
    /// dutch roll it damps gets faster against the fixed 20 ms servo lag, so the gains are
    /// multiplied by `L^2` (`L` alone left the fast airframe's dutch roll diverging at 46 m/s in
    /// severe turbulence). Leaves the Aerosonde's gains untouched.
    pub fn scale_turn_coordinator(self, gains: &mut crate::autopilot::Gains) {
        if self != Self::Aerosonde {
            let l2 = self.length_scale().powi(2);
            gains.beta_kp *= l2;
            gains.beta_ki *= l2;
        }
    }

    /// Name as written in a plan.
    pub fn name(self) -> &'static str {
        match self {
            Self::Aerosonde => "aerosonde",
            Self::Trainer => "trainer",
            Self::Fast => "fast",
        }
    }
}

/// The Aerosonde scaled to mass `mass_kg` and speeds `speed_ratio` times its own (see the module
/// docs for the rules).
pub fn scaled_aerosonde(mass_kg: f64, speed_ratio: f64) -> AircraftParams {
    let a = AircraftParams::aerosonde();
    let mass_ratio = mass_kg / a.mass_kg;
    let area = mass_ratio / (speed_ratio * speed_ratio);
    let length = area.sqrt();
    let inertia = mass_ratio * area;
    AircraftParams {
        mass_kg,
        jx_kg_m2: a.jx_kg_m2 * inertia,
        jy_kg_m2: a.jy_kg_m2 * inertia,
        jz_kg_m2: a.jz_kg_m2 * inertia,
        jxz_kg_m2: a.jxz_kg_m2 * inertia,
        wing_area_m2: a.wing_area_m2 * area,
        span_m: a.span_m * length,
        chord_m: a.chord_m * length,
        prop_area_m2: a.prop_area_m2 * area,
        k_motor: a.k_motor * speed_ratio,
        ..a
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::trim::trim;

    #[test]
    fn scaled_airframes_trim_like_the_aerosonde_at_their_cruise() {
        let g = 9.80665;
        let base = trim(&AircraftParams::aerosonde(), 25.0, 0.0, g).unwrap();
        for model in [AircraftModel::Trainer, AircraftModel::Fast] {
            let p = model.params();
            let t = trim(&p, model.cruise_airspeed_m_s(), 0.0, g).unwrap();
            assert!((t.alpha_rad - base.alpha_rad).abs() < 1e-6, "{model:?} {t:?} {base:?}");
            assert!((t.throttle - base.throttle).abs() < 1e-6, "{model:?} {t:?} {base:?}");
            let vs = p.stall_speed_m_s(1.0, g);
            let ratio = model.cruise_airspeed_m_s() / 25.0;
            assert!((vs / (15.25 * ratio) - 1.0).abs() < 2e-3, "{model:?} stall {vs}");
        }
        assert_eq!(AircraftModel::Aerosonde.params(), AircraftParams::aerosonde());
        let t = AircraftModel::Trainer.params();
        assert!((t.span_m - 1.609).abs() < 1e-3 && (t.wing_area_m2 - 0.1697).abs() < 1e-4, "{t:?}");
    }
}
