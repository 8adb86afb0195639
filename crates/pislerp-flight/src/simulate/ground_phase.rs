//! The ground phases of a simulated flight: which ground command each leg gives, the physical
//! take-off roll, the hand-overs at lift-off and touchdown, the landing flare, and the samples on
//! the wheels. The ground model itself (kinematics, limits) is [`crate::ground`].

use glam::DVec3;

use super::{Flight, roll_pitch_rad};
use crate::aerosonde::{AirData, AircraftParams, Controls};
use crate::autopilot::{Autopilot, wrap_pi};
use crate::dynamics::{self, ACT, ALT, DRYDEN, LAT, LON, OMEGA, QUAT, VEL};
use crate::earth;
use crate::error::FlightError;
use crate::ground::{
    ATTITUDE_RATE_MAX_RAD_S, BRAKE_DECEL_M_S2, Ground, GroundCommand, ROLLING_FRICTION, ROTATION_PITCH_RAD,
    ROTATION_RATE_RAD_S, TAXI_ACCEL_M_S2,
};
use crate::plan::Phase;
use crate::sample::TruthSample;

/// Throttle while taxiing (sets only the engine's vibration frequency: taxi speed is kinematic).
pub const TAXI_THROTTLE: f64 = 0.1;
/// Time over which the take-off throttle is advanced (s).
pub const THROTTLE_ADVANCE_S: f64 = 2.0;
/// A take-off roll that has not lifted off after this long (s) is an error.
pub const TAKEOFF_TIMEOUT_S: f64 = 120.0;
/// A flare that has not touched down after this long (s) is an error.
pub const FLARE_TIMEOUT_S: f64 = 60.0;
/// The flare aims this fraction of the flare height below the ground, so it touches down with a
/// sink rate of about this fraction of the approach's.
pub const FLARE_AIM_FRACTION: f64 = 0.15;
/// Settling allowed just after lift-off (m).
pub const LIFT_OFF_SETTLE_M: f64 = 1.0;
/// A touchdown sinking faster than this (m/s) is a crash.
pub const HARD_LANDING_SINK_M_S: f64 = 3.0;

/// The take-off throttle of an airframe: the throttle at which the propeller model (B&M eq. 4.14)
/// gives a thrust of 0.3 g per unit mass at 1.3 stall speeds. The same for every scaled airframe
/// (0.33 for the Aerosonde: static thrust 0.68 g, 0.29 g at its 20 m/s lift-off).
pub fn takeoff_throttle(p: &AircraftParams, stall_m_s: f64, g: f64) -> f64 {
    let v = 1.3 * stall_m_s;
    let k2 = 0.3 * p.mass_kg * g / (0.5 * p.rho_kg_m3 * p.prop_area_m2 * p.c_prop) + v * v;
    (k2.sqrt() / p.k_motor).clamp(0.0, 1.0)
}

/// Forces of the take-off roll.
struct RollForces {
    /// Along-track acceleration (m/s^2), friction included.
    accel_m_s2: f64,
    /// Wheels' normal force (N); lift-off when it reaches 0.
    normal_n: f64,
    /// Wind-relative airspeed (m/s).
    airspeed_m_s: f64,
}

impl Flight {
    /// The current leg's landing flare height, when it is a landing.
    pub(super) fn flare_height_m(&self) -> Option<f64> {
        match self.legs.get(self.leg) {
            Some(l) if !self.holding => match l.phase {
                Phase::Landing { flare_height_m } => Some(flare_height_m),
                _ => None,
            },
            _ => None,
        }
    }

    /// Altitude-command change of a landing over one step: the approach ramp to the flare height,
    /// then an exponential flare that starts at the approach's sink rate and aims
    /// [`FLARE_AIM_FRACTION`] of the flare height below the ground.
    pub(super) fn landing_altitude_step(&mut self, flare_m: f64, target: f64, rate: f64, h: f64) -> f64 {
        if !self.flaring && self.h_cmd_m <= self.ground_alt_m + flare_m + 1e-9 {
            self.flaring = true;
            self.flare_started_s = self.t_s;
        }
        if self.flaring {
            let below = FLARE_AIM_FRACTION * flare_m;
            let tau = (flare_m + below) / rate.max(1e-3);
            -(self.h_cmd_m - (self.ground_alt_m - below)) * h / tau
        } else {
            (target - self.h_cmd_m).clamp(-rate * h, rate * h)
        }
    }

    /// How far below the ground height the 6-DOF may go before it is ground contact (m): 0, except
    /// in a take-off's climb-out, where the aircraft may settle by up to [`LIFT_OFF_SETTLE_M`] just
    /// after lift-off (the wheels are below the centre of mass, whose height the truth reports).
    pub(super) fn ground_clearance_m(&self) -> f64 {
        match self.legs.get(self.leg) {
            Some(l) if !self.holding && matches!(l.phase, Phase::Takeoff { .. }) => LIFT_OFF_SETTLE_M,
            _ => 0.0,
        }
    }

    /// The flare timeout, checked each airborne step of a landing.
    pub(super) fn check_flare_timeout(&self) -> Result<(), FlightError> {
        if self.flaring && self.t_s - self.flare_started_s > FLARE_TIMEOUT_S {
            let (number, label) = self.label();
            return Err(FlightError::Departed {
                t_s: self.t_s,
                number,
                label,
                reason: format!("no touchdown within {FLARE_TIMEOUT_S} s of the flare"),
            });
        }
        Ok(())
    }

    fn roll_forces(&self, gr: &Ground) -> RollForces {
        let q = gr.attitude();
        let v_air = q.inverse() * (gr.vel_ned_m_s() - self.wind_ned);
        let controls = Controls {
            elevator_rad: self.trim0.elevator_rad,
            aileron_rad: 0.0,
            rudder_rad: 0.0,
            throttle: gr.throttle,
        };
        let (f, _) = self.p.forces_moments_k(&self.aero, v_air, gr.omega_body_rad_s(), &controls);
        let f_ned = q * f;
        let normal = self.p.mass_kg * self.gravity() + f_ned.z;
        let (s, c) = gr.course.x.sin_cos();
        let along = f_ned.x * c + f_ned.y * s;
        RollForces {
            accel_m_s2: (along - ROLLING_FRICTION * normal.max(0.0)) / self.p.mass_kg,
            normal_n: normal,
            airspeed_m_s: v_air.length(),
        }
    }

    /// One integration step on the wheels.
    pub(super) fn ground_step(&mut self) -> Result<(), FlightError> {
        let Some(mut gr) = self.ground.take() else { return Ok(()) };
        let h = self.h_s;
        let phase = match self.legs.get(self.leg) {
            Some(l) if !self.holding => l.phase,
            _ => Phase::GroundIdle,
        };
        let mut cmd = GroundCommand {
            speed_m_s: Some(0.0),
            roll_accel_m_s2: 0.0,
            accel_max_m_s2: TAXI_ACCEL_M_S2,
            course_rad: None,
            turn_rate_max_rad_s: 0.0,
            pitch_rad: self.ground_pitch_rad,
            pitch_rate_max_rad_s: ATTITUDE_RATE_MAX_RAD_S,
            throttle: 0.0,
        };
        match phase {
            Phase::Taxi { speed_m_s, course_rad, turn_rate_max_rad_s } => {
                cmd.speed_m_s = Some(speed_m_s);
                cmd.course_rad = course_rad;
                cmd.turn_rate_max_rad_s = turn_rate_max_rad_s;
                cmd.throttle = TAXI_THROTTLE;
            }
            Phase::Landing { .. } => cmd.accel_max_m_s2 = BRAKE_DECEL_M_S2,
            Phase::Takeoff { rotation_airspeed_m_s } => {
                let roll = self.roll_forces(&gr);
                cmd.speed_m_s = None;
                cmd.roll_accel_m_s2 = roll.accel_m_s2;
                // The throttle is advanced over THROTTLE_ADVANCE_S, as a pilot does.
                cmd.throttle = self.takeoff_throttle * (self.leg_t_s / THROTTLE_ADVANCE_S).min(1.0);
                if roll.airspeed_m_s >= rotation_airspeed_m_s {
                    self.rotating = true;
                }
                if self.rotating {
                    cmd.pitch_rad = self.ground_pitch_rad + ROTATION_PITCH_RAD;
                    cmd.pitch_rate_max_rad_s = ROTATION_RATE_RAD_S;
                }
            }
            Phase::GroundIdle | Phase::Air => {}
        }
        let v_before = gr.vel_ned_m_s();
        gr.step(&cmd, h);
        let v_after = gr.vel_ned_m_s();
        self.engine.advance(gr.throttle, h);
        self.t_s += h;
        self.leg_t_s += h;
        self.pos_ne_m.0 += 0.5 * (v_before.x + v_after.x) * h;
        self.pos_ne_m.1 += 0.5 * (v_before.y + v_after.y) * h;
        self.x[LAT] = gr.lat_rad;
        self.x[LON] = gr.lon_rad;
        self.x[ALT] = gr.alt_m;
        if let Phase::Takeoff { .. } = phase {
            if self.roll_forces(&gr).normal_n <= 0.0 {
                self.lift_off(&gr);
                return Ok(());
            }
            if self.leg_t_s > TAKEOFF_TIMEOUT_S {
                let (number, label) = self.label();
                return Err(FlightError::Departed {
                    t_s: self.t_s,
                    number,
                    label,
                    reason: format!("no lift-off after {TAKEOFF_TIMEOUT_S} s of take-off roll"),
                });
            }
        }
        self.ground = Some(gr);
        Ok(())
    }

    /// Hand the aircraft from the wheels to the 6-DOF: same position, velocity, attitude and body
    /// rates; no gust yet; the autopilot restarted with its pitch and throttle integrators preset
    /// for a bumpless transfer into the climb-out.
    fn lift_off(&mut self, gr: &Ground) {
        let q = gr.attitude();
        let omega = gr.omega_body_rad_s();
        let vel = gr.vel_ned_m_s();
        self.x[LAT] = gr.lat_rad;
        self.x[LON] = gr.lon_rad;
        self.x[ALT] = gr.alt_m;
        self.x[VEL..VEL + 3].copy_from_slice(&vel.to_array());
        self.x[QUAT..QUAT + 4].copy_from_slice(&[q.w, q.x, q.y, q.z]);
        self.x[OMEGA..OMEGA + 3].copy_from_slice(&omega.to_array());
        self.x[DRYDEN..DRYDEN + 5].copy_from_slice(&[0.0; 5]);
        self.x[ACT..ACT + 4].copy_from_slice(&[self.trim0.elevator_rad, 0.0, 0.0, gr.throttle]);
        self.radii_m = dynamics::held_radii_m(&self.x);
        let chi = wrap_pi(gr.course.x);
        self.last_course_rad = chi;
        self.course_ref_rad = chi;
        let va = AirData::from_body_velocity(q.inverse() * (vel - self.wind_ned)).airspeed_m_s;
        self.va_cmd_m_s = va;
        self.h_cmd_m = gr.alt_m;
        self.ap = Autopilot::new(self.ap.gains, self.max_bank_rad, self.trim0.elevator_rad);
        let climb_rate = self.legs.get(self.leg).map_or(0.0, |l| l.alt_rate_m_s);
        let g = self.gravity();
        let (pitch_ff, throttle_ff) = self.feed_forward(0.0, va, climb_rate, g);
        let (_, pitch) = roll_pitch_rad(q);
        self.ap.preset_longitudinal(pitch, pitch_ff, gr.throttle, throttle_ff);
        self.dryden = crate::wind::DrydenFilter::new(&self.scales, va);
    }

    /// Hand the aircraft from the 6-DOF to the wheels at touchdown (see [`crate::ground`]).
    pub(super) fn touch_down(&mut self) -> Result<(), FlightError> {
        let vel = self.vel();
        if vel.z > HARD_LANDING_SINK_M_S {
            let (number, label) = self.label();
            return Err(FlightError::Departed {
                t_s: self.t_s,
                number,
                label,
                reason: format!(
                    "hard landing: touched down sinking at {:.2} m/s (more than {HARD_LANDING_SINK_M_S} m/s)",
                    vel.z
                ),
            });
        }
        let u = self.inputs(dynamics::actuators_of(&self.x), [0.0; 3]);
        let kin = dynamics::kinetics(&self.p, &self.x, &u);
        let acc = kin.r * (kin.force_body_n / self.p.mass_kg) + DVec3::new(0.0, 0.0, self.gravity());
        self.ground = Some(Ground::at_touchdown(
            self.x[LAT],
            self.x[LON],
            self.x[ALT],
            vel,
            acc,
            dynamics::quat_of(&self.x),
            dynamics::vec_at(&self.x, OMEGA),
            self.x[ACT + 3],
        ));
        self.flaring = false;
        Ok(())
    }

    /// A truth sample on the wheels.
    pub(super) fn ground_sample(&mut self, gr: &Ground) -> TruthSample {
        let q0 = gr.attitude();
        let q = if q0.w < 0.0 { -q0 } else { q0 };
        let omega = gr.omega_body_rad_s();
        let inc = if self.t_s == 0.0 {
            omega
        } else if q == self.last_q {
            DVec3::ZERO
        } else {
            dynamics::rotation_vector(self.last_q.conjugate() * q) / self.dt_out_s
        };
        self.last_q = q;
        let vel = gr.vel_ned_m_s();
        let earth_rate =
            if self.earth_rate { q.inverse() * earth::earth_rate_ned_rad_s(gr.lat_rad) } else { DVec3::ZERO };
        let (vib_acc, vib_gyro) = self.engine.vibration();
        TruthSample {
            t_s: self.t_s,
            q_body_to_ned: q,
            omega_body_rad_s: omega,
            omega_increment_body_rad_s: inc,
            earth_rate_body_rad_s: earth_rate,
            specific_force_body_m_s2: gr.specific_force_body_m_s2(self.gravity()),
            airspeed_body_m_s: q.inverse() * (vel - self.wind_ned),
            vel_ned_m_s: vel,
            lat_deg: gr.lat_rad.to_degrees(),
            lon_deg: gr.lon_rad.to_degrees(),
            alt_m: gr.alt_m,
            vibration_acc_m_s2: vib_acc,
            vibration_gyro_rad_s: vib_gyro,
            on_ground: true,
        }
    }
}
