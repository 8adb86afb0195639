//! What the aircraft's motion through the air adds to the accelerometer, beyond the paper's
//! `omega x (V, 0, 0)` (improvements).
//!
//! With the air-relative velocity `v` fixed in the body and a steady wind, the body-frame inertial
//! acceleration is `omega x v + dv/dt` (the wind drops out), so the accelerometer reads
//! `a = g_body + omega x v + dv/dt`. The paper keeps `v = (V, 0, 0)` and drops `dv/dt`. Two terms
//! it leaves matter on a fixed-wing flight:
//!
//! - **The angle of attack** `alpha`: `v = V (cos alpha, 0, sin alpha)`, and `omega x v` gains
//!   `V sin(alpha) (q, -p, 0)`. In a 30 deg turn at 22 m/s with 7 deg of angle of attack that is
//!   0.24 m/s^2 along x (1.4 deg of pitch). Without an angle-of-attack sensor the filter estimates
//!   `alpha` from the accelerometer residual: with `s = d(omega x v)/d alpha = V omega x
//!   (-sin alpha, 0, cos alpha)` and `r` the body-frame residual of the low-passed corrected
//!   accelerometer against the gravity the predicted attitude expects, a normalised gradient step
//!   `alpha += k s.r / (|s|^2 + s_0^2)` with `k = 1 - exp(-dt/tau)` and `s_0 = V * 0.05 rad/s`
//!   (so straight flight, `s` near 0, leaves it unchanged). `omega` there is low-passed like the
//!   accelerometer, so slow turns are matched with the slow residual. Turbulence shakes the rates
//!   and correlates them with gust accelerations that are no angle of attack: the step is
//!   multiplied by `1 / (1 + roughness / (0.01 rad/s)^2)`, `roughness` the low-passed
//!   `|omega - omega_lp|^2` (on the paper flight in moderate turbulence this all but stops the
//!   estimate; in calm air it runs at full speed). Only rotation makes `alpha` observable; the
//!   estimate is limited to +-20 deg.
//! - **The airspeed's rate** `dV/dt` along `v`: 0.5 m/s^2 in a speed change (3 deg of pitch). It is
//!   taken as the derivative of a first-order low-pass of the airspeed, `(V - V_lp) / tau`, which
//!   lags by `tau` and passes a pitot's white noise `sigma` as about `sigma / tau` before the
//!   accelerometer's own low-pass.
//!
//! When the sample carries the flow angles and the model is `FlowAngles`, they are used as given.

use pislerp_quat::{Real, Vector3};

use crate::centripetal::CentripetalModel;
use crate::sample::FlowAngles;

/// The largest angle-of-attack estimate, rad (20 deg).
const MAX_ALPHA_RAD: f64 = 0.349_065_850_398_865_9;

/// The flow angles the model uses: the sample's, when the model is `FlowAngles` and both angles
/// are finite (`None`: the angle of attack is the estimate, the sideslip 0).
#[inline]
pub(crate) fn given_flow<R: Real>(
    model: CentripetalModel,
    flow: Option<FlowAngles<R>>,
) -> Option<FlowAngles<R>> {
    flow.filter(|f| {
        model == CentripetalModel::FlowAngles && f.alpha_rad.is_finite() && f.beta_rad.is_finite()
    })
}

/// The air-relative velocity in body axes, m/s, for the airspeed `speed_m_s`: from the flow angles
/// `given_flow` returned, else `V (cos alpha, 0, sin alpha)` with the estimated angle of attack,
/// given as its `(sin, cos)` (`(0, 1)`: the paper's `(V, 0, 0)` exactly). `None` with the model
/// off.
#[inline]
pub(crate) fn air_velocity<V: Vector3>(
    model: CentripetalModel,
    speed_m_s: V::Real,
    flow: Option<FlowAngles<V::Real>>,
    alpha_sin_cos: (V::Real, V::Real),
) -> Option<V> {
    match (model, flow) {
        (CentripetalModel::Off, _) => None,
        (_, Some(f)) => {
            let (sa, ca) = f.alpha_rad.sin_cos();
            let (sb, cb) = f.beta_rad.sin_cos();
            Some(V::new(ca * cb, sb, sa * cb) * speed_m_s)
        }
        _ => Some(V::new(alpha_sin_cos.1 * speed_m_s, V::Real::ZERO, alpha_sin_cos.0 * speed_m_s)),
    }
}

/// The airspeed's rate, m/s^2, from the low-pass `lp` (updated here with step fraction `k`; set
/// to the airspeed on its first use) and its time constant `tau_s`.
#[inline]
pub(crate) fn airspeed_rate<R: Real>(lp: &mut Option<R>, airspeed_m_s: R, k: R, tau_s: R) -> R {
    let l = lp.get_or_insert(airspeed_m_s);
    *l += (airspeed_m_s - *l) * k;
    (airspeed_m_s - *l) / tau_s
}

/// The angle-of-attack estimate after one gradient step (module docs) of fraction `gain` from the
/// body-frame residual `residual_m_s2`, the (low-passed) body rates and the airspeed; `alpha` comes with its
/// `(sin, cos)` and leaves with them updated. A step below 0.01 rad (every step but a first
/// one after a jump) turns the pair by the step's own series `sin d = d - d^3/6`,
/// `cos d = 1 - d^2/2 + d^4/24` (exact to 1e-16), so no `sin_cos` is paid per sample.
#[inline]
pub(crate) fn update_alpha<V: Vector3>(
    (alpha_rad, (sa, ca)): (V::Real, (V::Real, V::Real)),
    residual_m_s2: V,
    gyr_rad_s: V,
    airspeed_m_s: V::Real,
    gain: V::Real,
) -> (V::Real, (V::Real, V::Real)) {
    let zero = V::Real::ZERO;
    let s = gyr_rad_s.cross(V::new(-sa, zero, ca)) * airspeed_m_s;
    let s0 = airspeed_m_s * V::Real::from_f64(0.05);
    let step = gain * s.dot(residual_m_s2) / (s.length_squared() + s0 * s0);
    let max = V::Real::from_f64(MAX_ALPHA_RAD);
    let a = alpha_rad + step;
    if !a.is_finite() {
        return (alpha_rad, (sa, ca));
    }
    let a = a.max(-max).min(max);
    let d = a - alpha_rad;
    if d.abs() < V::Real::from_f64(0.01) {
        let d2 = d * d;
        let sd = d - d * d2 * V::Real::from_f64(1.0 / 6.0);
        let cd = V::Real::ONE - d2 * V::Real::HALF + d2 * d2 * V::Real::from_f64(1.0 / 24.0);
        (a, (sa * cd + ca * sd, ca * cd - sa * sd))
    } else {
        (a, a.sin_cos())
    }
}

#[cfg(test)]
mod tests {
    use super::update_alpha;
    use glam::DVec3;

    #[test]
    fn incremental_sin_cos_follows_the_angle() {
        // Many small steps: the carried (sin, cos) stays that of the angle.
        let mut state = (0.0f64, (0.0f64, 1.0f64));
        for _ in 0..100_000 {
            state = update_alpha(state, DVec3::new(0.3, 0.0, 0.0), DVec3::new(0.0, 0.2, 0.0), 25.0, 1e-4);
        }
        let (a, (s, c)) = state;
        assert!(a > 0.1, "{a}");
        assert!((s - a.sin()).abs() < 1e-12 && (c - a.cos()).abs() < 1e-12, "{a} {s} {c}");
    }

    #[test]
    fn estimate_is_limited_and_ignores_non_finite_steps() {
        let big = update_alpha(
            (0.0f64, (0.0, 1.0)),
            DVec3::new(1e9, 0.0, 0.0),
            DVec3::new(0.0, 0.2, 0.0),
            25.0,
            0.5,
        );
        assert!((big.0 - 20f64.to_radians()).abs() < 1e-12);
        assert!((big.1.0 - big.0.sin()).abs() < 1e-15);
        let nan = update_alpha((0.1f64, (0.1f64.sin(), 0.1f64.cos())), DVec3::NAN, DVec3::Y, 25.0, 0.5);
        assert_eq!(nan.0, 0.1);
    }
}
