//! The flight simulation: plan -> autopilot -> 6-DOF airframe -> decimated truth samples.
//!
//! Timing: the integration step is `h = T_out / n_sub` with `T_out = 1 / output_rate_hz` and
//! `n_sub = ceil(internal_rate_hz / output_rate_hz)`, so the internal rate is at least the
//! requested one (default 120 Hz -> 2 RK4 steps per 60 Hz sample) and each output sample is an
//! integration instant (no interpolation). The autopilot, guidance and turbulence noise update
//! once per integration step and are held over it (zero-order hold).
//!
//! Body rates in the output: [`TruthSample::omega_body_rad_s`] is the instantaneous rate at the
//! sample time; [`TruthSample::omega_increment_body_rad_s`] is the interval-average rate that
//! reproduces the attitude increment exactly. See the crate docs for the integration bounds.

use glam::DVec3;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

use crate::aerosonde::AircraftParams;
use crate::autopilot::{Autopilot, Commands, Gains, Measured, wrap_pi};
use crate::dynamics::{self, ACT, ALT, LAT, LON, OMEGA, QUAT, State, StepInputs, VEL};
use crate::earth;
use crate::engine::Engine;
use crate::error::{ConfigError, FlightError};
use crate::ground::Ground;
use crate::plan::{End, FlightPlan, GravityModel, Lateral, Leg};
use crate::sample::{TruthSample, euler_rad, quat_from_euler_rad};
use crate::trim::{Trim, trim};
use crate::wind::{TurbulenceIntensity, dryden_scales};

mod ground_phase;

/// Gain of the orbit-following course law `chi_c = gamma + lambda (pi/2 + atan(k (d - r)/r))`
/// (B&M eq. 10.13).
const K_ORBIT: f64 = 2.0;
/// Lead (s) on the course captured at the start of a course-holding leg, so rolling out of a turn
/// does not overshoot by the course turned during the roll-out.
const COURSE_CAPTURE_LEAD_S: f64 = 0.5;

/// Simulate a whole plan into a vector of samples.
pub fn simulate(plan: &FlightPlan) -> Result<Vec<TruthSample>, FlightError> {
    let sim = Simulation::new(plan)?;
    let mut out = Vec::with_capacity(sim.expected_samples().unwrap_or(0));
    for s in sim {
        out.push(s?);
    }
    Ok(out)
}

/// Streaming simulation: an iterator of samples. After an error it yields nothing more.
pub struct Simulation {
    inner: Inner,
    /// Samples emitted so far.
    k: usize,
    /// Sample count when known in advance.
    n_samples: Option<usize>,
    /// Output period (s).
    dt_out_s: f64,
    done: bool,
}

enum Inner {
    Parked(Box<TruthSample>),
    Flying(Box<Flight>),
}

struct Flight {
    p: AircraftParams,
    legs: Vec<Leg>,
    leg: usize,
    leg_t_s: f64,
    /// Holding after the last leg (when the plan's duration outlasts the segments).
    holding: bool,
    legs_done: bool,
    x: State,
    t_s: f64,
    h_s: f64,
    n_sub: usize,
    dt_out_s: f64,
    rng: ChaCha8Rng,
    ap: Autopilot,
    trim0: Trim,
    turbulence: TurbulenceIntensity,
    wind_ned: DVec3,
    gravity_const: Option<f64>,
    ground_alt_m: f64,
    earth_rate: bool,
    max_bank_rad: f64,
    h_cmd_m: f64,
    va_cmd_m_s: f64,
    course_ref_rad: f64,
    course_acc_rad: f64,
    circle_acc_rad: f64,
    /// Course turned on the completed circles of a figure eight (rad).
    completed_circles_rad: f64,
    orbit_center_ne_m: (f64, f64),
    orbit_dir: f64,
    pos_ne_m: (f64, f64),
    last_course_rad: f64,
    last_q: glam::DQuat,
    stall_alpha_rad: f64,
    /// Dryden scales, updated from the height above ground when it has changed by 0.5 m.
    scales: crate::wind::DrydenScales,
    /// Height above ground (m) at which `scales` were computed.
    scales_agl_m: f64,
    /// Shaping filters for the current step.
    dryden: crate::wind::DrydenFilter,
    /// Inertia constants.
    gammas: crate::aerosonde::InertiaGammas,
    /// Aerodynamic constants.
    aero: crate::aerosonde::AeroConstants,
    /// Held radii of curvature for the current step.
    radii_m: (f64, f64),
    /// On the wheels: the kinematic ground model replaces the 6-DOF (see [`crate::ground`]).
    pub(crate) ground: Option<Ground>,
    /// The engine's shaft phase (vibration).
    engine: Engine,
    /// Pitch attitude on the wheels (rad).
    pub(crate) ground_pitch_rad: f64,
    /// Throttle of the take-off roll.
    pub(crate) takeoff_throttle: f64,
    /// The take-off rotation has begun.
    pub(crate) rotating: bool,
    /// The landing flare has begun.
    flaring: bool,
    /// Time the flare began (s).
    flare_started_s: f64,
}

impl Simulation {
    /// Build a simulation (validates the plan and trims the aircraft at the start airspeed).
    pub fn new(plan: &FlightPlan) -> Result<Self, FlightError> {
        let legs = plan.legs()?;
        let rate = plan.output_rate_hz;
        let planned = plan.planned_duration_s();
        let n_samples = planned.map(|d| ((d * rate).round() as usize).max(1));
        let g0 = plan.gravity_at_origin_m_s2();
        let q0 = quat_from_euler_rad(0.0, 0.0, plan.start.heading_deg.to_radians());
        let wind_ned = DVec3::new(plan.wind.north_m_s, plan.wind.east_m_s, plan.wind.down_m_s);
        if plan.is_parked() {
            let q = if q0.w < 0.0 { -q0 } else { q0 };
            let earth_rate = if plan.earth_rate_in_gyro {
                q.inverse() * earth::earth_rate_ned_rad_s(plan.origin.lat_deg.to_radians())
            } else {
                DVec3::ZERO
            };
            let s = TruthSample {
                t_s: 0.0,
                q_body_to_ned: q,
                omega_body_rad_s: DVec3::ZERO,
                omega_increment_body_rad_s: DVec3::ZERO,
                earth_rate_body_rad_s: earth_rate,
                specific_force_body_m_s2: DVec3::new(0.0, 0.0, -g0),
                airspeed_body_m_s: q.inverse() * (-wind_ned),
                vel_ned_m_s: DVec3::ZERO,
                lat_deg: plan.origin.lat_deg,
                lon_deg: plan.origin.lon_deg,
                alt_m: plan.origin.alt_m,
                vibration_acc_m_s2: DVec3::ZERO,
                vibration_gyro_rad_s: DVec3::ZERO,
                on_ground: true,
            };
            return Ok(Self {
                inner: Inner::Parked(Box::new(s)),
                k: 0,
                n_samples,
                dt_out_s: 1.0 / rate,
                done: false,
            });
        }
        let p = plan.aircraft.model.params();
        let va0 = plan.start_airspeed_m_s();
        let trim0 =
            trim(&p, va0, 0.0, g0).filter(|t| t.throttle > 0.0 && t.throttle < 1.0).ok_or_else(|| {
                ConfigError::Invalid {
                    key: "start.airspeed_m_s".into(),
                    reason: format!("no trim at {va0} m/s"),
                }
            })?;
        let mut gains = Gains::design(&p, &trim0, g0);
        plan.aircraft.model.scale_turn_coordinator(&mut gains);
        if !plan.aircraft.yaw_damper {
            gains.yaw_damper_s = 0.0;
        }
        let max_bank_rad = plan.limits.max_bank_deg.to_radians();
        let ap = Autopilot::new(gains, max_bank_rad, trim0.elevator_rad);
        let heading = plan.start.heading_deg.to_radians();
        let ground_pitch_rad = plan.aircraft.ground_pitch_deg.to_radians();
        let on_ground = plan.starts_on_ground();
        let (q, vel) = if on_ground {
            (quat_from_euler_rad(0.0, ground_pitch_rad, heading), DVec3::ZERO)
        } else {
            let q = quat_from_euler_rad(0.0, trim0.alpha_rad, heading);
            let v_air_body = DVec3::new(va0 * trim0.alpha_rad.cos(), 0.0, va0 * trim0.alpha_rad.sin());
            (q, q * v_air_body + wind_ned)
        };
        let mut x = [0.0; dynamics::N_STATE];
        x[LAT] = plan.origin.lat_deg.to_radians();
        x[LON] = plan.origin.lon_deg.to_radians();
        x[ALT] = plan.origin.alt_m;
        x[VEL..VEL + 3].copy_from_slice(&vel.to_array());
        x[QUAT..QUAT + 4].copy_from_slice(&[q.w, q.x, q.y, q.z]);
        x[ACT] = trim0.elevator_rad;
        x[ACT + 3] = if on_ground { 0.0 } else { trim0.throttle };
        let n_sub = (plan.internal_rate_hz / rate).ceil().max(1.0) as usize;
        let dt_out_s = 1.0 / rate;
        let course0 = if on_ground { heading } else { vel.y.atan2(vel.x) };
        let ground = on_ground.then(|| Ground::at_rest(x[LAT], x[LON], x[ALT], heading, ground_pitch_rad));
        let mut f = Flight {
            p,
            legs,
            leg: 0,
            leg_t_s: 0.0,
            holding: false,
            legs_done: false,
            x,
            t_s: 0.0,
            h_s: dt_out_s / n_sub as f64,
            n_sub,
            dt_out_s,
            rng: ChaCha8Rng::seed_from_u64(plan.seed),
            ap,
            trim0,
            turbulence: plan.wind.turbulence,
            wind_ned,
            gravity_const: match plan.gravity {
                GravityModel::Standard => Some(earth::STANDARD_GRAVITY_M_S2),
                GravityModel::Wgs84Normal => None,
            },
            ground_alt_m: plan.ground_alt_m(),
            earth_rate: plan.earth_rate_in_gyro,
            max_bank_rad,
            h_cmd_m: plan.origin.alt_m,
            va_cmd_m_s: va0,
            course_ref_rad: course0,
            course_acc_rad: 0.0,
            circle_acc_rad: 0.0,
            completed_circles_rad: 0.0,
            orbit_center_ne_m: (0.0, 0.0),
            orbit_dir: 1.0,
            pos_ne_m: (0.0, 0.0),
            last_course_rad: course0,
            last_q: q,
            stall_alpha_rad: p.alpha0_rad,
            scales: dryden_scales(plan.wind.turbulence, plan.origin.alt_m - plan.ground_alt_m()),
            scales_agl_m: plan.origin.alt_m - plan.ground_alt_m(),
            radii_m: dynamics::held_radii_m(&x),
            dryden: crate::wind::DrydenFilter::default(),
            gammas: crate::aerosonde::InertiaGammas::new(&p),
            aero: crate::aerosonde::AeroConstants::new(&p),
            ground,
            engine: Engine::new(&plan.engine),
            ground_pitch_rad,
            takeoff_throttle: ground_phase::takeoff_throttle(&p, plan.stall_speed_m_s(), g0),
            rotating: false,
            flaring: false,
            flare_started_s: 0.0,
        };
        if f.legs.is_empty() {
            f.holding = true;
        } else {
            f.start_leg();
        }
        Ok(Self { inner: Inner::Flying(Box::new(f)), k: 0, n_samples, dt_out_s, done: false })
    }

    /// Number of samples, when known before flying (plans with `duration_s` or only timed segments).
    pub fn expected_samples(&self) -> Option<usize> {
        self.n_samples
    }

    /// Time (s) of the `k`-th sample this iterator yields, `k * (1 / output_rate_hz)`: known
    /// before flying, so a consumer can take the whole stream's time steps in advance.
    pub fn sample_time_s(&self, k: usize) -> f64 {
        k as f64 * self.dt_out_s
    }
}

impl Iterator for Simulation {
    type Item = Result<TruthSample, FlightError>;

    fn next(&mut self) -> Option<Self::Item> {
        if self.done || self.n_samples.is_some_and(|n| self.k >= n) {
            return None;
        }
        let k = self.k;
        self.k += 1;
        let t_s = self.sample_time_s(k);
        match &mut self.inner {
            Inner::Parked(s) => {
                let mut s = **s;
                s.t_s = t_s;
                Some(Ok(s))
            }
            Inner::Flying(f) => {
                if k > 0 {
                    f.refresh_slow_inputs();
                    for _ in 0..f.n_sub {
                        if let Err(e) = f.step() {
                            self.done = true;
                            return Some(Err(e));
                        }
                    }
                    f.t_s = t_s;
                    if f.legs_done && self.n_samples.is_none() {
                        self.done = true;
                    }
                }
                Some(Ok(f.sample()))
            }
        }
    }
}

/// Roll and pitch (rad) of `q` (the yaw-free part of [`euler_rad`]).
fn roll_pitch_rad(q: glam::DQuat) -> (f64, f64) {
    let (w, x, y, z) = (q.w, q.x, q.y, q.z);
    let (num, den) = (2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y));
    let roll = if den > 0.0 { (num / den).atan() } else { num.atan2(den) };
    let pitch = (2.0 * (w * y - z * x)).clamp(-1.0, 1.0).asin();
    (roll, pitch)
}

impl Flight {
    fn inputs(&self, command: crate::aerosonde::Controls, eta: [f64; 3]) -> StepInputs {
        StepInputs {
            command,
            eta,
            dryden: self.dryden,
            gammas: self.gammas,
            aero: self.aero,
            radii_m: self.radii_m,
            wind_ned_m_s: self.wind_ned,
            gravity_const_m_s2: self.gravity_const,
        }
    }

    fn vel(&self) -> DVec3 {
        dynamics::vec_at(&self.x, VEL)
    }

    fn course(&self) -> f64 {
        let v = self.vel();
        crate::sample::atan2_fast(v.y, v.x)
    }

    fn gravity(&self) -> f64 {
        self.gravity_const.unwrap_or_else(|| earth::normal_gravity_m_s2(self.x[LAT], self.x[ALT]))
    }

    fn start_leg(&mut self) {
        self.leg_t_s = 0.0;
        self.course_acc_rad = 0.0;
        self.circle_acc_rad = 0.0;
        self.completed_circles_rad = 0.0;
        self.ap.reset_course();
        self.rotating = false;
        self.flaring = false;
        if let Some(g) = &self.ground {
            self.course_ref_rad = wrap_pi(g.course.x);
            return;
        }
        let q = dynamics::quat_of(&self.x);
        let (roll, _, _) = euler_rad(q);
        let v = self.vel();
        let vg = v.truncate().length().max(1.0);
        let chi = self.course();
        self.course_ref_rad = wrap_pi(chi + self.gravity() * roll.tan() / vg * COURSE_CAPTURE_LEAD_S);
        let lateral = if self.holding { Lateral::Course(None) } else { self.legs[self.leg].lateral };
        if let Lateral::Orbit(r, dir) | Lateral::FigureEight(r, dir) = lateral {
            self.place_orbit_center(r, dir);
        }
        if let Lateral::STurns(..) = lateral {
            self.orbit_dir = 1.0;
        }
    }

    fn place_orbit_center(&mut self, r: f64, dir: f64) {
        let chi = self.course();
        let side = chi + dir * std::f64::consts::FRAC_PI_2;
        self.orbit_center_ne_m = (self.pos_ne_m.0 + r * side.cos(), self.pos_ne_m.1 + r * side.sin());
        self.orbit_dir = dir;
    }

    fn label(&self) -> (usize, String) {
        match self.legs.get(self.leg) {
            Some(l) if !self.holding => (l.number, l.label.clone()),
            _ => (self.legs.last().map_or(0, |l| l.number), " (holding after the last segment)".into()),
        }
    }

    /// Advance legs whose end condition holds.
    fn check_leg_end(&mut self) -> Result<(), FlightError> {
        if self.holding {
            return Ok(());
        }
        let leg = &self.legs[self.leg];
        let ended = match leg.end {
            End::Duration(d) => self.leg_t_s >= d - 1e-9,
            End::AltitudeCommand => (self.h_cmd_m - leg.alt_target_m).abs() < 1e-9,
            End::AirspeedCommand => (self.va_cmd_m_s - leg.airspeed_target_m_s).abs() < 1e-9,
            End::Stopped => self.ground.as_ref().is_some_and(Ground::stopped),
            End::CourseChange(h, nominal_s) => {
                // A figure eight turns both ways: count the course turned on each circle.
                let turned = if let Lateral::FigureEight(..) | Lateral::STurns(..) = leg.lateral {
                    self.completed_circles_rad + self.circle_acc_rad.abs()
                } else {
                    self.course_acc_rad.abs()
                };
                let timeout_s = 3.0 * nominal_s + 30.0;
                if self.leg_t_s > timeout_s {
                    let (number, label) = self.label();
                    return Err(FlightError::TargetNotReached { number, label, timeout_s });
                }
                turned >= h
            }
        };
        if ended {
            self.leg += 1;
            if self.leg >= self.legs.len() {
                self.leg = self.legs.len() - 1;
                self.holding = true;
                self.legs_done = true;
            }
            self.start_leg();
        }
        Ok(())
    }

    /// Slowly varying step inputs, refreshed once per output interval: Dryden scales (when the
    /// height above ground has changed by 0.5 m), the shaping filters at the airspeed command, and the
    /// radii of curvature. Holding them over 1/60 s changes them by less than 1e-4 relative.
    fn refresh_slow_inputs(&mut self) {
        let agl = self.x[ALT] - self.ground_alt_m;
        if self.turbulence != TurbulenceIntensity::None && (agl - self.scales_agl_m).abs() > 0.5 {
            self.scales = dryden_scales(self.turbulence, agl);
            self.scales_agl_m = agl;
        }
        self.radii_m = dynamics::held_radii_m(&self.x);
        self.dryden = crate::wind::DrydenFilter::new(&self.scales, self.va_cmd_m_s);
    }

    fn step(&mut self) -> Result<(), FlightError> {
        self.check_leg_end()?;
        if self.ground.is_some() {
            return self.ground_step();
        }
        let h = self.h_s;
        let q = dynamics::quat_of(&self.x);
        let (roll, pitch) = roll_pitch_rad(q);
        let omega = dynamics::vec_at(&self.x, OMEGA);
        let u_prev = self.inputs(dynamics::actuators_of(&self.x), [0.0; 3]);
        let kin0 = dynamics::kinetics(&self.p, &self.x, &u_prev);
        let air = kin0.air;
        let g = self.gravity();
        // Course of the current state (computed at the end of the previous step).
        let chi = self.last_course_rad;
        let vg = self.vel().truncate().length().max(1.0);
        // Ramps of the altitude and airspeed commands.
        let (alt_target, alt_rate, va_target, va_rate, lateral) = if self.holding {
            let l = self.legs.last();
            (
                l.map_or(self.h_cmd_m, |l| l.alt_target_m),
                2.0,
                l.map_or(self.va_cmd_m_s, |l| l.airspeed_target_m_s),
                0.5,
                Lateral::Course(None),
            )
        } else {
            let l = &self.legs[self.leg];
            (l.alt_target_m, l.alt_rate_m_s, l.airspeed_target_m_s, l.airspeed_rate_m_s2, l.lateral)
        };
        let dh = match self.flare_height_m() {
            Some(flare_m) => {
                self.check_flare_timeout()?;
                self.landing_altitude_step(flare_m, alt_target, alt_rate, h)
            }
            None => (alt_target - self.h_cmd_m).clamp(-alt_rate * h, alt_rate * h),
        };
        self.h_cmd_m += dh;
        let h_dot_cmd = dh / h;
        let dv = (va_target - self.va_cmd_m_s).clamp(-va_rate * h, va_rate * h);
        self.va_cmd_m_s += dv;
        let va_c = self.va_cmd_m_s;
        // Lateral guidance.
        let (course_cmd, bank) = match lateral {
            Lateral::Course(c) => (Some(c.unwrap_or(self.course_ref_rad)), 0.0),
            Lateral::Bank(b) => (None, b),
            Lateral::TurnRate(r) => (None, (va_c * r / g).atan()),
            Lateral::STurns(b, per_turn) => {
                if self.circle_acc_rad.abs() >= per_turn {
                    self.completed_circles_rad += self.circle_acc_rad.abs();
                    self.circle_acc_rad = 0.0;
                    self.orbit_dir = -self.orbit_dir;
                }
                (None, self.orbit_dir * b)
            }
            Lateral::Orbit(r, _) | Lateral::FigureEight(r, _) => {
                if let Lateral::FigureEight(_, _) = lateral
                    && self.circle_acc_rad.abs() >= std::f64::consts::TAU
                {
                    self.completed_circles_rad += self.circle_acc_rad.abs();
                    self.circle_acc_rad = 0.0;
                    self.place_orbit_center(r, -self.orbit_dir);
                }
                let (cn, ce) = self.orbit_center_ne_m;
                let (dn, de) = (self.pos_ne_m.0 - cn, self.pos_ne_m.1 - ce);
                let d = (dn * dn + de * de).sqrt();
                let ang = de.atan2(dn);
                let lam = self.orbit_dir;
                let chi_c = ang + lam * (std::f64::consts::FRAC_PI_2 + (K_ORBIT * (d - r) / r).atan());
                (Some(chi + wrap_pi(chi_c - chi)), lam * (vg * vg / (g * r)).atan())
            }
        };
        let (pitch_ff, throttle_ff) = self.feed_forward(roll, va_c, h_dot_cmd, g);
        let meas = Measured {
            roll_rad: roll,
            pitch_rad: pitch,
            course_rad: chi,
            p_rad_s: omega.x,
            q_rad_s: omega.y,
            alt_m: self.x[ALT],
            airspeed_m_s: air.airspeed_m_s,
            beta_rad: air.beta_rad,
            lateral_specific_force_m_s2: kin0.force_body_n.y / self.p.mass_kg,
            r_rad_s: omega.z,
        };
        let cmds = Commands {
            course_rad: course_cmd,
            bank_rad: bank.clamp(-self.max_bank_rad, self.max_bank_rad),
            alt_m: self.h_cmd_m,
            pitch_ff_rad: pitch_ff,
            airspeed_m_s: va_c,
            throttle_ff,
        };
        let controls = self.ap.step(&meas, &cmds, h);
        let eta = if self.turbulence == TurbulenceIntensity::None {
            [0.0; 3]
        } else {
            let s = 1.0 / h.sqrt();
            std::array::from_fn(|_| {
                let z: f64 = StandardNormal.sample(&mut self.rng);
                z * s
            })
        };
        let u = self.inputs(controls, eta);
        let v_before = self.vel();
        self.x = dynamics::rk4_step_with(&self.p, &self.x, &u, h, &kin0);
        self.engine.advance(self.x[ACT + 3], h);
        self.t_s += h;
        self.leg_t_s += h;
        let v_after = self.vel();
        self.pos_ne_m.0 += 0.5 * (v_before.x + v_after.x) * h;
        self.pos_ne_m.1 += 0.5 * (v_before.y + v_after.y) * h;
        let chi_new = self.course();
        let dchi = wrap_pi(chi_new - self.last_course_rad);
        self.last_course_rad = chi_new;
        self.course_acc_rad += dchi;
        self.circle_acc_rad += dchi;
        // Envelope checks.
        let bad = if !self.x.iter().all(|v| v.is_finite()) {
            Some("state is no longer finite".to_string())
        } else if self.x[ALT] < self.ground_alt_m && self.flare_height_m().is_some() {
            return self.touch_down();
        } else if self.x[ALT] < self.ground_alt_m - self.ground_clearance_m() {
            Some(format!("height {:.1} m is below the ground {:.1} m", self.x[ALT], self.ground_alt_m))
        } else if air.alpha_rad > self.stall_alpha_rad {
            Some(format!("stalled: angle of attack {:.1} deg", air.alpha_rad.to_degrees()))
        } else {
            None
        };
        if let Some(reason) = bad {
            let (number, label) = self.label();
            return Err(FlightError::Departed { t_s: self.t_s, number, label, reason });
        }
        Ok(())
    }

    /// Feed-forward pitch and throttle for the load factor of the bank `roll` and the flight-path
    /// angle of the climb rate `h_dot_cmd` at the airspeed command `va_c`.
    fn feed_forward(&self, roll: f64, va_c: f64, h_dot_cmd: f64, g: f64) -> (f64, f64) {
        let n = 1.0 / roll.cos().clamp(0.5, 1.0);
        let cl_trim = self.p.c_l_0 + self.p.c_l_alpha * self.trim0.alpha_rad;
        let va0 = self.trim0.airspeed_m_s;
        let cl_req = n * cl_trim * (va0 / va_c).powi(2);
        let alpha_ff = self.trim0.alpha_rad + (cl_req - cl_trim) / self.p.c_l_alpha;
        let gamma_c = (h_dot_cmd / va_c).clamp(-0.5, 0.5).asin();
        let pitch_ff = alpha_ff * roll.cos() + gamma_c;
        let rho = self.p.rho_kg_m3;
        let drag =
            0.5 * rho * va_c * va_c * self.p.wing_area_m2 * self.p.drag_coefficient_k(&self.aero, alpha_ff);
        let thrust = drag + self.p.mass_kg * g * gamma_c.sin();
        let k2 = 2.0 * thrust / (rho * self.p.prop_area_m2 * self.p.c_prop) + va_c * va_c;
        let throttle_ff = k2.max(0.0).sqrt() / self.p.k_motor;
        (pitch_ff, throttle_ff)
    }

    fn sample(&mut self) -> TruthSample {
        if let Some(gr) = self.ground.clone() {
            return self.ground_sample(&gr);
        }
        let u = self.inputs(dynamics::actuators_of(&self.x), [0.0; 3]);
        let kin = dynamics::kinetics(&self.p, &self.x, &u);
        let q = dynamics::quat_of(&self.x);
        let omega = dynamics::vec_at(&self.x, OMEGA);
        let inc = if self.t_s > 0.0 {
            dynamics::rotation_vector(self.last_q.conjugate() * q) / self.dt_out_s
        } else {
            omega
        };
        self.last_q = q;
        let earth_rate = if self.earth_rate {
            kin.r.transpose_mul_vec3(earth::earth_rate_ned_rad_s(self.x[LAT]))
        } else {
            DVec3::ZERO
        };
        let (vib_acc, vib_gyro) = self.engine.vibration();
        TruthSample {
            t_s: self.t_s,
            q_body_to_ned: if q.w < 0.0 { -q } else { q },
            omega_body_rad_s: omega,
            omega_increment_body_rad_s: inc,
            earth_rate_body_rad_s: earth_rate,
            specific_force_body_m_s2: kin.force_body_n / self.p.mass_kg,
            airspeed_body_m_s: kin.v_air_body_m_s,
            vel_ned_m_s: self.vel(),
            lat_deg: self.x[LAT].to_degrees(),
            lon_deg: self.x[LON].to_degrees(),
            alt_m: self.x[ALT],
            vibration_acc_m_s2: vib_acc,
            vibration_gyro_rad_s: vib_gyro,
            on_ground: false,
        }
    }
}
