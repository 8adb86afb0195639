//! Six-degree-of-freedom rigid-body equations of motion and the RK4 step.
//!
//! State (22 numbers): geodetic latitude, longitude (rad) and ellipsoidal height (m); NED ground
//! velocity (m/s); attitude quaternion body -> NED stored (w, x, y, z); body rates relative to NED
//! (rad/s); the five Dryden filter states; the four actuator positions (elevator, aileron, rudder,
//! throttle).
//!
//! Equations ("flat-Earth" navigation equations on the WGS84 ellipsoid, as in B&M ch. 3 with
//! geodetic position kinematics of Titterton & Weston eqs. 3.79-3.81):
//! - `v_ned' = R(q) f + (0, 0, g)`, with `f = (F_aero + F_prop) / m` the specific force;
//! - `q' = q (0, omega) / 2` (Hamilton product);
//! - `J omega' = M - omega x J omega` (B&M eq. 3.17);
//! - `lat' = v_N/(R_M + h)`, `lon' = v_E/((R_N + h) cos lat)`, `h' = -v_D`;
//! - Dryden filters (see [`crate::wind`]); actuators first-order lags `x' = (u - x)/tau`.
//!
//! Neglected (and why it is safe for this truth): Coriolis and centripetal terms of the Earth's
//! rotation in the velocity equation (`2 Omega x v` is at most 3.6e-3 m/s^2 at 25 m/s, the airframe
//! and autopilot absorb it: it would shift the trajectory, not break the truth's self-consistency),
//! and the transport rate of the NED frame in the attitude equation (`v / R` = 4e-6 rad/s). The
//! truth is exactly self-consistent under these equations: `f = R^T (v' - g)` and `q' = q omega / 2`
//! hold by construction, which the tests check on the output stream.
//!
//! The actuator lags (not part of the B&M model: servo time constant 0.02 s, motor 0.1 s) make the
//! aerodynamic forces continuous in time, so the specific force has no steps at the autopilot's
//! update instants.

use glam::{DMat3, DQuat, DVec3};

use crate::aerosonde::{AeroConstants, AirData, AircraftParams, Controls, InertiaGammas};
use crate::earth;
use crate::wind::{DrydenFilter, DrydenState};

/// Number of state variables.
pub const N_STATE: usize = 22;
/// Latitude index.
pub const LAT: usize = 0;
/// Longitude index.
pub const LON: usize = 1;
/// Height index.
pub const ALT: usize = 2;
/// First NED velocity index.
pub const VEL: usize = 3;
/// First quaternion index (w, x, y, z).
pub const QUAT: usize = 6;
/// First body rate index.
pub const OMEGA: usize = 10;
/// First Dryden state index.
pub const DRYDEN: usize = 13;
/// First actuator index (elevator, aileron, rudder, throttle).
pub const ACT: usize = 18;

/// Servo time constant (s).
pub const SERVO_TAU_S: f64 = 0.02;
/// Motor (throttle) time constant (s).
pub const MOTOR_TAU_S: f64 = 0.1;

/// The state vector.
pub type State = [f64; N_STATE];

/// Inputs held constant over one integration step.
#[derive(Debug, Clone, Copy)]
pub struct StepInputs {
    /// Actuator commands.
    pub command: Controls,
    /// Dryden white-noise inputs (already scaled to `N(0, 1/dt)`).
    pub eta: [f64; 3],
    /// Dryden shaping filters for this step.
    pub dryden: DrydenFilter,
    /// Inertia constants of the airframe.
    pub gammas: InertiaGammas,
    /// Aerodynamic constants of the airframe.
    pub aero: AeroConstants,
    /// Steady wind (NED, m/s).
    pub wind_ned_m_s: DVec3,
    /// `Some(g)` for constant gravity, `None` for WGS84 normal gravity at the current position.
    pub gravity_const_m_s2: Option<f64>,
    /// `R_M + h` and `(R_N + h) cos(lat)` (m) at the start of the step, held over it (they change by
    /// about 1e-13 relative within a 1.7 ms step, far below the integration error).
    pub radii_m: (f64, f64),
}

/// The held radii of [`StepInputs::radii_m`] at a state.
pub fn held_radii_m(x: &State) -> (f64, f64) {
    let (r_m, r_n) = earth::radii_of_curvature_m(x[LAT]);
    (r_m + x[ALT], (r_n + x[ALT]) * x[LAT].cos().abs().max(1e-9))
}

/// Quaternion of the state (normalised).
pub fn quat_of(x: &State) -> DQuat {
    DQuat::from_xyzw(x[QUAT + 1], x[QUAT + 2], x[QUAT + 3], x[QUAT]).normalize()
}

/// Vector at index `i`.
pub fn vec_at(x: &State, i: usize) -> DVec3 {
    DVec3::new(x[i], x[i + 1], x[i + 2])
}

/// Actuator positions of the state.
pub fn actuators_of(x: &State) -> Controls {
    Controls { elevator_rad: x[ACT], aileron_rad: x[ACT + 1], rudder_rad: x[ACT + 2], throttle: x[ACT + 3] }
}

/// Gravity (m/s^2) at the state under the inputs' model.
pub fn gravity_at(x: &State, u: &StepInputs) -> f64 {
    u.gravity_const_m_s2.unwrap_or_else(|| earth::normal_gravity_m_s2(x[LAT], x[ALT]))
}

/// What the outputs need at a state: rotation matrix, air-relative body velocity and its air
/// data, force and moment.
pub struct Kinetics {
    /// Body -> NED rotation.
    pub r: DMat3,
    /// Air-relative velocity in body axes (m/s).
    pub v_air_body_m_s: DVec3,
    /// Airspeed, angle of attack and sideslip of `v_air_body_m_s` (computed once, for the forces
    /// and the autopilot's measurements).
    pub air: AirData,
    /// Aero + propulsion force, body (N).
    pub force_body_n: DVec3,
    /// Moment, body (N m).
    pub moment_body_n_m: DVec3,
}

/// Air-relative velocity in body axes (m/s) at a state: `R^T (v_ned - wind) - gust_body`.
pub fn air_velocity_body(x: &State, u: &StepInputs) -> DVec3 {
    let dry: DrydenState = [x[DRYDEN], x[DRYDEN + 1], x[DRYDEN + 2], x[DRYDEN + 3], x[DRYDEN + 4]];
    let gust = u.dryden.gust_body_m_s(&dry);
    quat_of(x).inverse() * (vec_at(x, VEL) - u.wind_ned_m_s) - gust
}

/// Forces and air data at a state.
pub fn kinetics(p: &AircraftParams, x: &State, u: &StepInputs) -> Kinetics {
    let r = DMat3::from_quat(quat_of(x));
    let dry: DrydenState = [x[DRYDEN], x[DRYDEN + 1], x[DRYDEN + 2], x[DRYDEN + 3], x[DRYDEN + 4]];
    let gust = u.dryden.gust_body_m_s(&dry);
    let v_air = r.transpose_mul_vec3(vec_at(x, VEL) - u.wind_ned_m_s) - gust;
    let air = AirData::from_body_velocity(v_air);
    let (f, m) = p.forces_moments_with_air(&u.aero, v_air, &air, vec_at(x, OMEGA), &actuators_of(x));
    Kinetics { r, v_air_body_m_s: v_air, air, force_body_n: f, moment_body_n_m: m }
}

/// Time derivative of the state.
pub fn derivative(p: &AircraftParams, x: &State, u: &StepInputs) -> State {
    derivative_with(p, x, u, &kinetics(p, x, u))
}

/// Time derivative of the state with the kinetics at `x` already computed.
pub fn derivative_with(p: &AircraftParams, x: &State, u: &StepInputs, k: &Kinetics) -> State {
    let g = gravity_at(x, u);
    let vel = vec_at(x, VEL);
    let omega = vec_at(x, OMEGA);
    let mut d = [0.0; N_STATE];
    d[LAT] = vel.x / u.radii_m.0;
    d[LON] = vel.y / u.radii_m.1;
    d[ALT] = -vel.z;
    let acc = k.r * (k.force_body_n / p.mass_kg) + DVec3::new(0.0, 0.0, g);
    d[VEL..VEL + 3].copy_from_slice(&acc.to_array());
    // q' = q (0, omega) / 2 on the unnormalised state quaternion.
    let (w, qx, qy, qz) = (x[QUAT], x[QUAT + 1], x[QUAT + 2], x[QUAT + 3]);
    let (a, b, c) = (omega.x, omega.y, omega.z);
    d[QUAT] = 0.5 * (-qx * a - qy * b - qz * c);
    d[QUAT + 1] = 0.5 * (w * a + qy * c - qz * b);
    d[QUAT + 2] = 0.5 * (w * b + qz * a - qx * c);
    d[QUAT + 3] = 0.5 * (w * c + qx * b - qy * a);
    let wdot = u.gammas.angular_acceleration(omega, k.moment_body_n_m);
    d[OMEGA..OMEGA + 3].copy_from_slice(&wdot.to_array());
    let dry: DrydenState = [x[DRYDEN], x[DRYDEN + 1], x[DRYDEN + 2], x[DRYDEN + 3], x[DRYDEN + 4]];
    let dd = u.dryden.derivative(&dry, u.eta);
    d[DRYDEN..DRYDEN + 5].copy_from_slice(&dd);
    let cmd = [u.command.elevator_rad, u.command.aileron_rad, u.command.rudder_rad, u.command.throttle];
    for i in 0..4 {
        let inv_tau = if i == 3 { 1.0 / MOTOR_TAU_S } else { 1.0 / SERVO_TAU_S };
        d[ACT + i] = (cmd[i] - x[ACT + i]) * inv_tau;
    }
    d
}

fn axpy(x: &State, h: f64, k: &State) -> State {
    std::array::from_fn(|i| x[i] + h * k[i])
}

/// One classical fourth-order Runge-Kutta step of length `h` (s), then quaternion renormalisation.
pub fn rk4_step(p: &AircraftParams, x: &State, u: &StepInputs, h: f64) -> State {
    rk4_step_with(p, x, u, h, &kinetics(p, x, u))
}

/// [`rk4_step`] with the kinetics at `x` (forces do not depend on the step's commands or noise,
/// only on the state and the Dryden filter) already computed for the autopilot's measurements.
pub fn rk4_step_with(p: &AircraftParams, x: &State, u: &StepInputs, h: f64, k0: &Kinetics) -> State {
    let k1 = derivative_with(p, x, u, k0);
    let k2 = derivative(p, &axpy(x, 0.5 * h, &k1), u);
    let k3 = derivative(p, &axpy(x, 0.5 * h, &k2), u);
    let k4 = derivative(p, &axpy(x, h, &k3), u);
    let mut out: State =
        std::array::from_fn(|i| x[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]));
    let n =
        (out[QUAT].powi(2) + out[QUAT + 1].powi(2) + out[QUAT + 2].powi(2) + out[QUAT + 3].powi(2)).sqrt();
    if n > 0.0 && n.is_finite() {
        for v in &mut out[QUAT..QUAT + 4] {
            *v /= n;
        }
    }
    out
}

/// Rotation vector (rad) of a unit quaternion, `2 atan2(|v|, w) v/|v|` (well conditioned for small
/// angles, unlike `2 acos(w)`); the shorter of `q`, `-q` is used.
pub fn rotation_vector(q: DQuat) -> DVec3 {
    let q = if q.w < 0.0 { -q } else { q };
    let v = DVec3::new(q.x, q.y, q.z);
    let s = v.length();
    if s < 1e-300 {
        return 2.0 * v;
    }
    v * (2.0 * s.atan2(q.w) / s)
}
