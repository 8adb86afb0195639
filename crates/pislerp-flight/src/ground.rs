//! The ground phase: a kinematic model of the aircraft on its wheels (idle, taxi, take-off roll and
//! rotation, landing roll-out), and the hand-overs to and from the 6-DOF at lift-off and touchdown.
//!
//! **Model.** On the ground the aircraft moves along its course `chi` at ground speed `V` on a
//! level runway at the ground height: velocity `V (cos chi, sin chi, 0)` plus a vertical speed that
//! is only non-zero in the first instants after touchdown. Its attitude is roll, pitch and a yaw
//! offset from the course, each a critically damped second-order response with rate and
//! acceleration limits ([`Tracker`]), so attitude and body rates are continuous: roll 0, pitch the
//! airframe's ground attitude (`[aircraft] ground_pitch_deg`, default 0: a tricycle undercarriage)
//! or the rotation attitude, yaw equal to the course. Rates and specific force follow from these
//! kinematics exactly: body rates from the Euler-angle rates, specific force
//! `f = R^T (a_ned - (0, 0, g))` with `a_ned = dV/dt t + V dchi/dt n + (0, 0, dv_d/dt)`
//! (`t`, `n` the horizontal unit vectors along and across the course).
//!
//! - **Speed**: taxi, idle and roll-out follow a speed target with an acceleration limit and a jerk
//!   limit (so the along-track specific force is continuous), ending in an exact stop. The take-off
//!   roll is physical instead: `m dV/dt = F_t - mu N`, with `F_t` the along-track component of the
//!   airframe's aerodynamic and propeller force at the wind-relative velocity (same model as in
//!   flight), `N = max(0, m g + F_down)` the wheels' normal force and `mu` = [`ROLLING_FRICTION`].
//! - **Course**: follows a target course at no more than a steering rate, only while rolling
//!   (above [`STEER_MIN_SPEED_M_S`]); heading follows the course (no skid), crosswind is taken by
//!   the wheels.
//! - **Lift-off**: during the rotation the pitch rises towards the rotation attitude; when lift
//!   balances weight (`N` reaches 0) the state is handed to the 6-DOF: same position, velocity,
//!   attitude and body rates, so attitude, rates and the vertical and along-track specific force are
//!   continuous (the along-track force loses only the vanishing friction `mu N`); the lateral
//!   specific force jumps by the crosswind's side force the wheels were carrying. The autopilot's
//!   integrators are preset so that its pitch and throttle outputs continue from the ground values
//!   (bumpless transfer).
//! - **Touchdown**: when the aircraft reaches the ground height in a `landing`, the 6-DOF state is
//!   taken over: course, speed, along-track acceleration and course rate, attitude and Euler-angle
//!   rates are kept, then roll and yaw offset settle to 0 and pitch to the ground attitude. The
//!   sink rate is stopped at a constant deceleration over [`GEAR_STROKE_S`] (the undercarriage's
//!   compression): a vertical specific-force bump of `sink / 0.1 s` (3-5 m/s^2 for a 0.3-0.5 m/s
//!   touchdown), the one step a wheel contact gives.
//!
//! **Limits.** No turbulence on the ground (the Dryden states are zero on the ground and start from
//! zero at lift-off); steady wind only, which sets the airspeed (wind-relative speed). The runway
//! is level and flat at `origin.ground_alt_m`; the heights after touchdown stay at most a few
//! centimetres below it (the gear stroke). No tyre dynamics, no wheel vibration (engine
//! vibration is separate, see [`crate::engine`]), no ground effect on lift. Steering and braking
//! are kinematic laws, not forces.

use glam::{DQuat, DVec3};

use crate::earth;
use crate::sample::quat_from_euler_rad;

/// Rolling friction coefficient of the take-off roll (a paved or short-grass strip: 0.02-0.1).
pub const ROLLING_FRICTION: f64 = 0.04;
/// Below this ground speed (m/s) the aircraft does not steer.
pub const STEER_MIN_SPEED_M_S: f64 = 0.5;
/// Ground acceleration limit of taxi speed changes (m/s^2).
pub const TAXI_ACCEL_M_S2: f64 = 1.0;
/// Braking deceleration of the landing roll-out (m/s^2).
pub const BRAKE_DECEL_M_S2: f64 = 1.5;
/// Jerk limit of ground speed changes (m/s^3).
pub const GROUND_JERK_M_S3: f64 = 2.0;
/// Time over which the touchdown sink rate is stopped (s): the gear stroke.
pub const GEAR_STROKE_S: f64 = 0.1;
/// Natural frequency of the attitude settling on the ground (rad/s).
pub const ATTITUDE_WN_RAD_S: f64 = 3.0;
/// Attitude rate limit on the ground, except the rotation (rad/s): 20 deg/s.
pub const ATTITUDE_RATE_MAX_RAD_S: f64 = 0.349_065_850_398_865_9;
/// Attitude acceleration limit on the ground (rad/s^2): 30 deg/s^2.
pub const ATTITUDE_ACCEL_MAX_RAD_S2: f64 = std::f64::consts::FRAC_PI_6;
/// Pitch rate of the take-off rotation (rad/s): 5 deg/s.
pub const ROTATION_RATE_RAD_S: f64 = 0.087_266_462_599_716_48;
/// Rotation attitude above the ground attitude (rad): 10 deg. Lift-off usually happens before it is
/// reached; if not, the pitch holds there and the aircraft accelerates until it lifts off.
pub const ROTATION_PITCH_RAD: f64 = 0.174_532_925_199_432_95;
/// Natural frequency of the course steering (rad/s).
pub const STEER_WN_RAD_S: f64 = 1.0;
/// Course acceleration limit on the ground (rad/s^2): 20 deg/s^2.
pub const STEER_ACCEL_MAX_RAD_S2: f64 = 0.349_065_850_398_865_9;

/// A critically damped second-order follower with rate and acceleration limits: value `x`, rate
/// `v`. At its target with zero rate it stays there exactly.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Tracker {
    /// Value.
    pub x: f64,
    /// Rate of the value (per s).
    pub v: f64,
}

impl Tracker {
    /// Advance by `h` s towards `target` with natural frequency `wn`, rate limit `v_max` and
    /// acceleration limit `a_max` (trapezoidal in the rate).
    pub fn step(&mut self, target: f64, wn: f64, v_max: f64, a_max: f64, h: f64) {
        let a = (wn * wn * (target - self.x) - 2.0 * wn * self.v).clamp(-a_max, a_max);
        let v_new = (self.v + a * h).clamp(-v_max, v_max);
        self.x += 0.5 * (self.v + v_new) * h;
        self.v = v_new;
    }
}

/// What the ground model is asked to do over one step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GroundCommand {
    /// Target ground speed (m/s), or `None` for the physical take-off roll with this along-track
    /// acceleration (m/s^2) given in `roll_accel_m_s2`.
    pub speed_m_s: Option<f64>,
    /// Along-track acceleration of the take-off roll (m/s^2), used when `speed_m_s` is `None`.
    pub roll_accel_m_s2: f64,
    /// Speed-change acceleration limit (m/s^2).
    pub accel_max_m_s2: f64,
    /// Target course (rad) or `None` to hold the current one.
    pub course_rad: Option<f64>,
    /// Steering rate limit (rad/s).
    pub turn_rate_max_rad_s: f64,
    /// Target pitch (rad) and its rate limit (rad/s).
    pub pitch_rad: f64,
    /// Pitch rate limit (rad/s).
    pub pitch_rate_max_rad_s: f64,
    /// Throttle command (0..1); the throttle follows with the motor lag.
    pub throttle: f64,
}

/// State of the aircraft on its wheels.
#[derive(Debug, Clone, PartialEq)]
pub struct Ground {
    /// Geodetic latitude (rad).
    pub lat_rad: f64,
    /// Longitude (rad).
    pub lon_rad: f64,
    /// Height above the ellipsoid (m).
    pub alt_m: f64,
    /// Ground speed along the course (m/s, >= 0).
    pub speed_m_s: f64,
    /// Along-track acceleration (m/s^2).
    pub accel_m_s2: f64,
    /// Course (rad, not wrapped) and its rate.
    pub course: Tracker,
    /// Roll (rad) and its rate.
    pub roll: Tracker,
    /// Pitch (rad) and its rate.
    pub pitch: Tracker,
    /// Yaw minus course (rad) and its rate.
    pub yaw_offset: Tracker,
    /// Vertical speed, down positive (m/s): the touchdown sink being stopped.
    pub sink_m_s: f64,
    /// Its rate (m/s^2, negative while stopping a sink).
    pub sink_rate_m_s2: f64,
    /// Throttle actuator (0..1).
    pub throttle: f64,
}

impl Ground {
    /// At rest at a position with heading `heading_rad` and pitch `pitch_rad`, engine at idle.
    pub fn at_rest(lat_rad: f64, lon_rad: f64, alt_m: f64, heading_rad: f64, pitch_rad: f64) -> Self {
        Self {
            lat_rad,
            lon_rad,
            alt_m,
            speed_m_s: 0.0,
            accel_m_s2: 0.0,
            course: Tracker { x: heading_rad, v: 0.0 },
            roll: Tracker::default(),
            pitch: Tracker { x: pitch_rad, v: 0.0 },
            yaw_offset: Tracker::default(),
            sink_m_s: 0.0,
            sink_rate_m_s2: 0.0,
            throttle: 0.0,
        }
    }

    /// Take over a 6-DOF state at touchdown: position, NED velocity and acceleration, attitude, body
    /// rates, throttle.
    #[allow(clippy::too_many_arguments)]
    pub fn at_touchdown(
        lat_rad: f64,
        lon_rad: f64,
        alt_m: f64,
        vel_ned_m_s: DVec3,
        acc_ned_m_s2: DVec3,
        q: DQuat,
        omega_body_rad_s: DVec3,
        throttle: f64,
    ) -> Self {
        let speed = vel_ned_m_s.truncate().length();
        let chi = vel_ned_m_s.y.atan2(vel_ned_m_s.x);
        let (t, n) = (DVec3::new(chi.cos(), chi.sin(), 0.0), DVec3::new(-chi.sin(), chi.cos(), 0.0));
        let (roll, pitch, yaw) = crate::sample::euler_rad(q);
        let (p, qr, r) = (omega_body_rad_s.x, omega_body_rad_s.y, omega_body_rad_s.z);
        let (sr, cr) = roll.sin_cos();
        let roll_rate = p + (qr * sr + r * cr) * pitch.tan();
        let pitch_rate = qr * cr - r * sr;
        let yaw_rate = (qr * sr + r * cr) / pitch.cos();
        let course_rate = if speed > 1e-6 { acc_ned_m_s2.dot(n) / speed } else { 0.0 };
        let sink = vel_ned_m_s.z.max(0.0);
        Self {
            lat_rad,
            lon_rad,
            alt_m,
            speed_m_s: speed,
            accel_m_s2: acc_ned_m_s2.dot(t),
            course: Tracker { x: chi, v: course_rate },
            roll: Tracker { x: roll, v: roll_rate },
            pitch: Tracker { x: pitch, v: pitch_rate },
            yaw_offset: Tracker { x: crate::autopilot::wrap_pi(yaw - chi), v: yaw_rate - course_rate },
            sink_m_s: sink,
            sink_rate_m_s2: -sink / GEAR_STROKE_S,
            throttle,
        }
    }

    /// At rest (speed, acceleration, every rate exactly zero).
    pub fn stopped(&self) -> bool {
        self.speed_m_s == 0.0 && self.accel_m_s2 == 0.0
    }

    /// Attitude, body FRD -> NED.
    pub fn attitude(&self) -> DQuat {
        quat_from_euler_rad(self.roll.x, self.pitch.x, self.course.x + self.yaw_offset.x)
    }

    /// Body rates (rad/s) from the Euler-angle rates.
    pub fn omega_body_rad_s(&self) -> DVec3 {
        let (sr, cr) = self.roll.x.sin_cos();
        let (sp, cp) = self.pitch.x.sin_cos();
        let yaw_rate = self.course.v + self.yaw_offset.v;
        let pitch_rate = self.pitch.v;
        DVec3::new(
            self.roll.v - yaw_rate * sp,
            pitch_rate * cr + yaw_rate * cp * sr,
            yaw_rate * cp * cr - pitch_rate * sr,
        )
    }

    /// NED ground velocity (m/s).
    pub fn vel_ned_m_s(&self) -> DVec3 {
        let (s, c) = self.course.x.sin_cos();
        DVec3::new(self.speed_m_s * c, self.speed_m_s * s, self.sink_m_s)
    }

    /// NED acceleration (m/s^2) of the kinematics.
    pub fn acc_ned_m_s2(&self) -> DVec3 {
        let (s, c) = self.course.x.sin_cos();
        let along = self.accel_m_s2;
        let across = self.speed_m_s * self.course.v;
        DVec3::new(along * c - across * s, along * s + across * c, self.sink_rate_m_s2)
    }

    /// Specific force (m/s^2, body axes) for gravity `g`: `R^T (a - (0, 0, g))`.
    pub fn specific_force_body_m_s2(&self, g: f64) -> DVec3 {
        self.attitude().inverse() * (self.acc_ned_m_s2() - DVec3::new(0.0, 0.0, g))
    }

    /// One step of `h` s.
    pub fn step(&mut self, cmd: &GroundCommand, h: f64) {
        let v_before = self.vel_ned_m_s();
        // Speed: physical roll, or a jerk-limited follower that stops exactly.
        let accel_new = match cmd.speed_m_s {
            None => cmd.roll_accel_m_s2,
            Some(target) => {
                let e = target - self.speed_m_s;
                // Square-root law of a jerk-limited approach: the acceleration that can be brought
                // to zero within the remaining speed change at half the jerk limit (the margin lets
                // the slew-limited acceleration follow the law exactly, so it ends at zero).
                let a_c = e.signum() * (GROUND_JERK_M_S3 * e.abs()).sqrt().min(cmd.accel_max_m_s2);
                let a_c = if e == 0.0 { 0.0 } else { a_c };
                let j = GROUND_JERK_M_S3 * h;
                self.accel_m_s2 + (a_c - self.accel_m_s2).clamp(-j, j)
            }
        };
        let mut speed_new = self.speed_m_s + 0.5 * (self.accel_m_s2 + accel_new) * h;
        let mut accel_new = accel_new;
        if let Some(target) = cmd.speed_m_s {
            let crossed = (self.speed_m_s - target) * (speed_new - target) <= 0.0;
            if crossed && accel_new.abs() <= GROUND_JERK_M_S3 * h * 2.0 {
                speed_new = target;
                accel_new = 0.0;
            }
        }
        if speed_new <= 0.0 {
            speed_new = 0.0;
            accel_new = accel_new.max(0.0);
            if cmd.speed_m_s.is_some_and(|t| t <= 0.0) {
                accel_new = 0.0;
            }
        }
        self.speed_m_s = speed_new;
        self.accel_m_s2 = accel_new;
        // Course: steer only while rolling.
        let target = match cmd.course_rad {
            Some(c) if self.speed_m_s > STEER_MIN_SPEED_M_S => {
                self.course.x + crate::autopilot::wrap_pi(c - self.course.x)
            }
            _ => self.course.x,
        };
        if self.course.v != 0.0 || target != self.course.x {
            self.course.step(target, STEER_WN_RAD_S, cmd.turn_rate_max_rad_s, STEER_ACCEL_MAX_RAD_S2, h);
        }
        // Attitude.
        let rate = ATTITUDE_RATE_MAX_RAD_S;
        let acc = ATTITUDE_ACCEL_MAX_RAD_S2;
        self.roll.step(0.0, ATTITUDE_WN_RAD_S, rate, acc, h);
        self.yaw_offset.step(0.0, ATTITUDE_WN_RAD_S, rate, acc, h);
        self.pitch.step(cmd.pitch_rad, ATTITUDE_WN_RAD_S, cmd.pitch_rate_max_rad_s, acc, h);
        // Touchdown sink.
        let sink_before = self.sink_m_s;
        if self.sink_m_s > 0.0 {
            self.sink_m_s = (self.sink_m_s + self.sink_rate_m_s2 * h).max(0.0);
        }
        if self.sink_m_s == 0.0 {
            self.sink_rate_m_s2 = 0.0;
        }
        // Throttle: the motor lag of the 6-DOF.
        self.throttle += (cmd.throttle - self.throttle) * (h / crate::dynamics::MOTOR_TAU_S).min(1.0);
        // Position by the trapezoidal rule.
        let v_after = self.vel_ned_m_s();
        let (r_m, r_n) = earth::radii_of_curvature_m(self.lat_rad);
        let vn = 0.5 * (v_before.x + v_after.x);
        let ve = 0.5 * (v_before.y + v_after.y);
        self.lat_rad += vn * h / (r_m + self.alt_m);
        self.lon_rad += ve * h / ((r_n + self.alt_m) * self.lat_rad.cos().abs().max(1e-9));
        self.alt_m -= 0.5 * (sink_before + self.sink_m_s) * h;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tracker_settles_without_overshoot_and_stays_put() {
        let mut t = Tracker::default();
        let mut peak: f64 = 0.0;
        for _ in 0..1200 {
            t.step(1.0, 3.0, 10.0, 100.0, 0.01);
            peak = peak.max(t.x);
        }
        assert!((t.x - 1.0).abs() < 1e-6 && peak < 1.0 + 1e-6, "{t:?} {peak}");
        let mut rest = Tracker { x: 0.3, v: 0.0 };
        rest.step(0.3, 3.0, 1.0, 1.0, 0.01);
        assert_eq!(rest, Tracker { x: 0.3, v: 0.0 });
    }

    #[test]
    fn taxi_speed_is_reached_and_a_stop_is_exact() {
        let mut g = Ground::at_rest(0.0, 0.0, 0.0, 0.0, 0.0);
        let mut cmd = GroundCommand {
            speed_m_s: Some(3.0),
            roll_accel_m_s2: 0.0,
            accel_max_m_s2: TAXI_ACCEL_M_S2,
            course_rad: None,
            turn_rate_max_rad_s: 0.3,
            pitch_rad: 0.0,
            pitch_rate_max_rad_s: ATTITUDE_RATE_MAX_RAD_S,
            throttle: 0.1,
        };
        for _ in 0..1200 {
            g.step(&cmd, 0.01);
            assert!(g.accel_m_s2.abs() <= TAXI_ACCEL_M_S2 + 1e-12);
        }
        assert!((g.speed_m_s - 3.0).abs() < 1e-9, "{g:?}");
        cmd.speed_m_s = Some(0.0);
        for _ in 0..1200 {
            g.step(&cmd, 0.01);
        }
        assert!(g.stopped(), "{g:?}");
        assert_eq!(g.omega_body_rad_s(), DVec3::ZERO);
    }
}
