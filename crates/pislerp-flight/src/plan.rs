//! Flight plans: the TOML schema (serde, `deny_unknown_fields`, unit-suffixed keys), the built-in
//! plans of `configs/flights/` (embedded with `include_str!`), and the build-time checks that turn
//! an unflyable segment into a [`ConfigError`] naming it.
//!
//! A plan is a start state (`[origin]`, `[start]`), environment (`[wind]`), limits (`[limits]`)
//! and an ordered list of `[[segment]]` tables. Each segment has a `kind` and only the keys that
//! kind uses (a key that does not apply is an error). Angles in degrees, positive bank / turn
//! rate / `direction = "right"` turn clockwise seen from above. See `configs/flights/paper.toml`
//! for a commented example.

use serde::Deserialize;

use crate::airframes::AircraftModel;
use crate::earth::STANDARD_GRAVITY_M_S2;
use crate::engine::EngineConfig;
use crate::error::ConfigError;
use crate::wind::TurbulenceIntensity;

/// Date of the flight, for the geomagnetic model: decimal year (`2013.5`) or ISO date
/// (`"2013-07-01"`), as the project conventions require.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(untagged)]
pub enum PlanDate {
    /// Decimal year, e.g. 2013.5.
    DecimalYear(f64),
    /// ISO `YYYY-MM-DD`.
    Iso(String),
}

impl PlanDate {
    /// Decimal year: for an ISO date `year + (day_of_year - 1) / days_in_year` (the IGRF/WMM
    /// convention, 0h UTC of that day). `None` if the ISO string is malformed.
    pub fn decimal_year(&self) -> Option<f64> {
        match self {
            Self::DecimalYear(y) => y.is_finite().then_some(*y),
            Self::Iso(s) => {
                let mut it = s.trim().splitn(3, '-');
                let y: i32 = it.next()?.parse().ok()?;
                let m: u32 = it.next()?.parse().ok()?;
                let d: u32 = it.next()?.parse().ok()?;
                let leap = (y % 4 == 0 && y % 100 != 0) || y % 400 == 0;
                let days = [31, if leap { 29 } else { 28 }, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31];
                if !(1..=12).contains(&m) || d == 0 || d > days[m as usize - 1] {
                    return None;
                }
                let doy: u32 = days[..m as usize - 1].iter().sum::<u32>() + d;
                let n = if leap { 366.0 } else { 365.0 };
                Some(y as f64 + (doy as f64 - 1.0) / n)
            }
        }
    }
}

impl Default for PlanDate {
    fn default() -> Self {
        Self::DecimalYear(2013.5)
    }
}

/// Gravity model of the simulation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum GravityModel {
    /// Constant 9.80665 m/s^2 (default; the project convention).
    #[default]
    Standard,
    /// WGS84 normal gravity with free-air correction ([`crate::earth::normal_gravity_m_s2`]).
    Wgs84Normal,
}

/// Where the flight starts (also the reference point for the geomagnetic model).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Origin {
    /// Geodetic latitude (deg, WGS84). Required.
    pub lat_deg: f64,
    /// Longitude (deg, east positive). Required.
    pub lon_deg: f64,
    /// Height of the aircraft above the WGS84 ellipsoid at t = 0 (m). Required.
    pub alt_m: f64,
    /// Ground height (m above the ellipsoid) for turbulence scales and ground-contact check.
    /// Default: `alt_m` (start on the ground level).
    pub ground_alt_m: Option<f64>,
}

/// Initial flight state.
#[derive(Debug, Clone, PartialEq, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct Start {
    /// True heading at t = 0 (deg, clockwise from north). Default 0.
    #[serde(default)]
    pub heading_deg: f64,
    /// Airspeed at t = 0 (m/s), trimmed straight and level. Default: the airframe's cruise speed
    /// (25 m/s for the Aerosonde). Autopilot gains are designed at this airspeed, also for a plan
    /// that starts on the ground (which starts at rest).
    pub airspeed_m_s: Option<f64>,
}

/// `[aircraft]`: which airframe flies the plan.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AircraftConfig {
    /// `aerosonde` (default), `trainer` or `fast` (see [`crate::airframes`]).
    #[serde(default)]
    pub model: AircraftModel,
    /// Pitch attitude standing on the wheels (deg). Default 0 (tricycle undercarriage).
    #[serde(default)]
    pub ground_pitch_deg: f64,
    /// Whether the autopilot's rudder also damps the yaw rate (a yaw damper,
    /// [`crate::autopilot`]). Default true; false flies the coordinator alone, as flights made
    /// before 2026-12-17 were (in severe turbulence their dutch roll could run into a limit cycle).
    #[serde(default = "default_yaw_damper")]
    pub yaw_damper: bool,
}

impl Default for AircraftConfig {
    fn default() -> Self {
        Self { model: AircraftModel::default(), ground_pitch_deg: 0.0, yaw_damper: default_yaw_damper() }
    }
}

fn default_yaw_damper() -> bool {
    true
}

/// Steady wind and turbulence.
#[derive(Debug, Clone, PartialEq, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct WindConfig {
    /// Steady wind velocity, north component (m/s, the direction the air moves *to*). Default 0.
    #[serde(default)]
    pub north_m_s: f64,
    /// Steady wind, east component (m/s). Default 0.
    #[serde(default)]
    pub east_m_s: f64,
    /// Steady wind, down component (m/s). Default 0.
    #[serde(default)]
    pub down_m_s: f64,
    /// Dryden turbulence intensity: `none` (default), `light`, `moderate`, `severe`.
    #[serde(default)]
    pub turbulence: TurbulenceIntensity,
}

/// Flight envelope used to reject unflyable plans.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Limits {
    /// Largest bank angle a segment may ask for, including the bank an orbit needs at the highest
    /// ground speed (deg). Default 50. The autopilot also saturates its bank command here.
    #[serde(default = "default_max_bank")]
    pub max_bank_deg: f64,
    /// Lowest airspeed in straight flight (m/s). Default: 1.2 times the computed 1-g stall speed
    /// (18.3 m/s for the Aerosonde: stall 15.25 m/s). In a turn of bank phi the limit is multiplied by
    /// `1/sqrt(cos phi)` (stall speed grows with the square root of the load factor).
    pub min_airspeed_m_s: Option<f64>,
    /// Highest airspeed (m/s). Default: 35 for the Aerosonde, scaled with the cruise speed for the
    /// other airframes (21 trainer, 56 fast).
    pub max_airspeed_m_s: Option<f64>,
    /// Steepest climb or descent flight-path angle (deg). Default 12.
    #[serde(default = "default_max_climb")]
    pub max_climb_angle_deg: f64,
    /// Lowest height above ground a segment may target (m). Default 20.
    #[serde(default = "default_min_agl")]
    pub min_agl_m: f64,
}

impl Default for Limits {
    fn default() -> Self {
        Self {
            max_bank_deg: default_max_bank(),
            min_airspeed_m_s: None,
            max_airspeed_m_s: None,
            max_climb_angle_deg: default_max_climb(),
            min_agl_m: default_min_agl(),
        }
    }
}

fn default_max_bank() -> f64 {
    50.0
}
fn default_max_climb() -> f64 {
    12.0
}
fn default_min_agl() -> f64 {
    20.0
}

/// Turn direction.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Direction {
    /// Clockwise seen from above (positive bank).
    Right,
    /// Counter-clockwise.
    Left,
}

impl Direction {
    /// +1 for right (clockwise), -1 for left.
    pub fn sign(self) -> f64 {
        match self {
            Self::Right => 1.0,
            Self::Left => -1.0,
        }
    }
}

/// Segment kinds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SegmentKind {
    /// Wings level, holding course (`course_deg` or the course at segment start, with a 1 s lead),
    /// altitude and airspeed. Ends after `duration_s`.
    StraightAndLevel,
    /// Coordinated level turn at `bank_deg` or `turn_rate_deg_s` (heading rate `g tan(phi) / V_a`).
    /// Ends after `duration_s` or `heading_change_deg` of course change.
    Turn,
    /// Climb at `climb_rate_m_s` to `alt_m`, holding course. Ends when the altitude command reaches
    /// `alt_m`, or after `duration_s` (then levels off at `alt_m`).
    Climb,
    /// Descent at `descent_rate_m_s` to `alt_m`; otherwise as `climb`.
    Descent,
    /// A turn (bank or rate) while climbing at `climb_rate_m_s` to `alt_m`. Ends as `climb`, or after
    /// `heading_change_deg`.
    ClimbingTurn,
    /// A turn while descending at `descent_rate_m_s` to `alt_m`.
    DescendingTurn,
    /// Circle of `radius_m` (`direction`) around a centre placed abeam the aircraft at segment
    /// start (B&M ch. 10 orbit following, bank feed-forward). Ends after `duration_s` or `turns`.
    Orbit,
    /// Two tangent circles of `radius_m` flown in opposite directions, starting with `direction`.
    /// Ends after `duration_s` or `loops` (one loop = both circles).
    FigureEight,
    /// Ramp the airspeed command to `airspeed_m_s` at `accel_m_s2` (default 0.5). Ends when the ramp
    /// reaches the target, or after `duration_s`.
    SpeedChange,
    /// Alternating level turns at `bank_deg` (signed: the first turn's direction), each of
    /// `heading_change_deg` of course change (default 90), rolling from one bank straight into the
    /// other. Ends after `turns` turns or `duration_s`.
    STurns,
    /// Vehicle at rest on the ground, level, at the start heading, engine off: zero rates, specific
    /// force (0, 0, -g). Only allowed as the sole kind of a plan (for sensor statistics; a flight
    /// with ground phases uses `ground_idle`).
    Parked,
    /// On the ground at rest with the engine at idle for `duration_s` (required); a rolling aircraft
    /// brakes to a stop first. Allowed before a `takeoff` and after a `landing`.
    GroundIdle,
    /// Taxi on the ground at `speed_m_s` (default 3) for `duration_s` (required), steering to
    /// `course_deg` (default: hold the course) at no more than `turn_rate_deg_s` (magnitude, default
    /// 20). Allowed where `ground_idle` is.
    Taxi,
    /// Take-off along the current heading: roll accelerating at the take-off throttle, rotation at
    /// `rotation_airspeed_m_s` (default 1.15 x the 1-g stall speed) to lift-off, then climb-out
    /// under the autopilot at `climb_rate_m_s` (default 0.1 x the cruise airspeed) and airspeed
    /// `airspeed_m_s` (default the start airspeed) to `alt_m` (required). Ends as `climb`.
    Takeoff,
    /// Landing: approach on the current course (or `course_deg`) at `airspeed_m_s` (default 1.3 x the
    /// 1-g stall speed) descending on a `glide_slope_deg` (default 4) path, flare from
    /// `flare_height_m` (default 3) above the ground, touchdown, roll-out braking to a stop with the
    /// engine at idle. Ends at the stop.
    Landing,
}

/// One `[[segment]]` of a plan. Keys not used by `kind` are rejected at build time.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Segment {
    /// What the segment does.
    pub kind: SegmentKind,
    /// Optional label used in error messages.
    pub name: Option<String>,
    /// Duration (s).
    pub duration_s: Option<f64>,
    /// Bank angle (deg, signed: positive right).
    pub bank_deg: Option<f64>,
    /// Heading rate (deg/s, signed: positive right).
    pub turn_rate_deg_s: Option<f64>,
    /// End a turn after this course change (deg, magnitude).
    pub heading_change_deg: Option<f64>,
    /// Climb rate (m/s, positive).
    pub climb_rate_m_s: Option<f64>,
    /// Descent rate (m/s, positive).
    pub descent_rate_m_s: Option<f64>,
    /// Target altitude (m above the ellipsoid).
    pub alt_m: Option<f64>,
    /// Airspeed command (m/s); segments without it keep the previous command.
    pub airspeed_m_s: Option<f64>,
    /// Course to hold (deg true).
    pub course_deg: Option<f64>,
    /// Orbit / figure-eight radius (m).
    pub radius_m: Option<f64>,
    /// Orbit / figure-eight (first circle) direction.
    pub direction: Option<Direction>,
    /// Number of orbit turns.
    pub turns: Option<f64>,
    /// Number of figure-eight loops.
    pub loops: Option<f64>,
    /// Airspeed ramp rate of a speed change (m/s^2). Default 0.5.
    pub accel_m_s2: Option<f64>,
    /// Taxi ground speed (m/s). Default 3.
    pub speed_m_s: Option<f64>,
    /// Take-off rotation airspeed (m/s).
    pub rotation_airspeed_m_s: Option<f64>,
    /// Landing approach path angle (deg, positive down).
    pub glide_slope_deg: Option<f64>,
    /// Landing flare height above the ground (m).
    pub flare_height_m: Option<f64>,
}

/// A flight plan (see the module docs). Build with [`FlightPlan::from_toml_str`] or
/// [`FlightPlan::builtin`]; both validate.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FlightPlan {
    /// Name (informational). Default empty.
    #[serde(default)]
    pub name: String,
    /// Date of the flight (for the geomagnetic model). Default 2013.5.
    #[serde(default)]
    pub date: PlanDate,
    /// Total duration (s). If the segments end earlier the aircraft holds its last altitude,
    /// airspeed and course (straight and level); if later, the flight is cut. Default: the end of
    /// the last segment. Samples are at `k / output_rate_hz` for `k = 0 .. round(duration_s * rate)`
    /// (end excluded).
    pub duration_s: Option<f64>,
    /// Output (sensor) rate (Hz). Default 60; any positive rate.
    #[serde(default = "default_output_rate")]
    pub output_rate_hz: f64,
    /// Requested integration (and autopilot) rate (Hz). Default 120 (2 RK4 steps per 60 Hz
    /// sample): RK4's local error at this step stays small for the airframe's fastest mode (servo
    /// lag, 50 rad/s: `lambda h = 0.42`, relative local error `(lambda h)^5 / 120 = 1e-4` of a mode
    /// that is itself a small part of the motion; the consistency tests hold with the same bounds as
    /// at 240 Hz), and it keeps the 50-minute flight well under the 0.5 s target (0.35-0.42 s
    /// against 0.48-0.51 s at 240 Hz, `target/release/examples/fly paper`). 240, 600 or more are
    /// accepted at proportional cost. The step actually used is the output period divided by
    /// `ceil(internal_rate_hz / output_rate_hz)`, so it is at least this rate and every output
    /// sample falls on an integration step.
    #[serde(default = "default_internal_rate")]
    pub internal_rate_hz: f64,
    /// Seed of the turbulence generator (ChaCha8). Default 0. Same seed, same flight.
    #[serde(default)]
    pub seed: u64,
    /// Add the Earth rotation rate to the ideal gyro signal ([`crate::TruthSample::earth_rate_body_rad_s`]).
    /// Default false.
    #[serde(default)]
    pub earth_rate_in_gyro: bool,
    /// Gravity model: `standard` (default, 9.80665 m/s^2) or `wgs84_normal`.
    #[serde(default)]
    pub gravity: GravityModel,
    /// Start position.
    pub origin: Origin,
    /// Start state.
    #[serde(default)]
    pub start: Start,
    /// Wind and turbulence.
    #[serde(default)]
    pub wind: WindConfig,
    /// Envelope limits.
    #[serde(default)]
    pub limits: Limits,
    /// Airframe.
    #[serde(default)]
    pub aircraft: AircraftConfig,
    /// Engine vibration on the IMU.
    #[serde(default)]
    pub engine: EngineConfig,
    /// Segments, flown in order.
    #[serde(rename = "segment", default)]
    pub segments: Vec<Segment>,
}

fn default_output_rate() -> f64 {
    60.0
}
fn default_internal_rate() -> f64 {
    120.0
}

/// Built-in plan names.
pub const BUILTIN_NAMES: [&str; 3] = ["paper", "smoke", "stationary"];

/// TOML text of a built-in plan (`configs/flights/<name>.toml`, embedded at compile time).
pub fn builtin_toml(name: &str) -> Option<&'static str> {
    match name {
        "paper" => Some(include_str!("../../../configs/flights/paper.toml")),
        "smoke" => Some(include_str!("../../../configs/flights/smoke.toml")),
        "stationary" => Some(include_str!("../../../configs/flights/stationary.toml")),
        _ => None,
    }
}

/// Lateral mode of a resolved leg.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Lateral {
    /// Hold this course (rad), or the course at leg start when `None`.
    Course(Option<f64>),
    /// Fixed bank (rad, signed).
    Bank(f64),
    /// Fixed heading rate (rad/s, signed): bank `atan(V_a r / g)`.
    TurnRate(f64),
    /// Orbit of radius (m), direction sign.
    Orbit(f64, f64),
    /// Figure eight of radius (m), first direction sign.
    FigureEight(f64, f64),
    /// S-turns: bank (rad, signed: first turn) and course change per turn (rad).
    STurns(f64, f64),
}

/// Where a resolved leg is flown.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Phase {
    /// In the air, under the autopilot.
    Air,
    /// On the ground at rest, engine at idle.
    GroundIdle,
    /// Taxiing: ground speed (m/s), course (rad, or hold), steering rate limit (rad/s).
    Taxi { speed_m_s: f64, course_rad: Option<f64>, turn_rate_max_rad_s: f64 },
    /// Take-off roll from the ground, then the climb-out of the leg's altitude and airspeed.
    Takeoff { rotation_airspeed_m_s: f64 },
    /// Approach of the leg's descent rate and airspeed, flare from this height (m), roll-out.
    Landing { flare_height_m: f64 },
}

/// How a resolved leg ends.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum End {
    /// After this time (s).
    Duration(f64),
    /// When the altitude command reaches the target.
    AltitudeCommand,
    /// When the airspeed command reaches the target.
    AirspeedCommand,
    /// After this much accumulated course change (rad); nominal time (s) for the timeout.
    CourseChange(f64, f64),
    /// When the aircraft has stopped on the ground after a landing.
    Stopped,
}

/// A segment resolved into autopilot modes, SI units.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Leg {
    /// 1-based position in the plan.
    pub number: usize,
    /// ` "name"` or empty.
    pub label: String,
    pub lateral: Lateral,
    /// Target altitude (m) and ramp rate (m/s, positive).
    pub alt_target_m: f64,
    pub alt_rate_m_s: f64,
    /// Target airspeed (m/s) and ramp rate (m/s^2).
    pub airspeed_target_m_s: f64,
    pub airspeed_rate_m_s2: f64,
    pub end: End,
    pub phase: Phase,
}

/// Altitude-change rate used when a level segment asks for a new `alt_m` (m/s).
const LEVEL_ALT_CHANGE_RATE_M_S: f64 = 2.0;
/// Airspeed ramp used when a segment other than `speed_change` sets `airspeed_m_s` (m/s^2).
const DEFAULT_ACCEL_M_S2: f64 = 0.5;

impl FlightPlan {
    /// Parse and validate a TOML plan.
    pub fn from_toml_str(text: &str) -> Result<Self, ConfigError> {
        let plan: Self = toml::from_str(text).map_err(|e| ConfigError::Toml(e.to_string()))?;
        plan.validate()?;
        Ok(plan)
    }

    /// A built-in plan by name: `paper`, `smoke` or `stationary` (see [`BUILTIN_NAMES`]).
    pub fn builtin(name: &str) -> Result<Self, ConfigError> {
        let text = builtin_toml(name).ok_or_else(|| ConfigError::UnknownBuiltin(name.to_string()))?;
        Self::from_toml_str(text)
    }

    /// The flight date as a decimal year (validated at build time, so this is `Some` for a
    /// validated plan).
    pub fn decimal_year(&self) -> Option<f64> {
        self.date.decimal_year()
    }

    /// Gravity at the origin (m/s^2) under the plan's gravity model.
    pub fn gravity_at_origin_m_s2(&self) -> f64 {
        match self.gravity {
            GravityModel::Standard => STANDARD_GRAVITY_M_S2,
            GravityModel::Wgs84Normal => {
                crate::earth::normal_gravity_m_s2(self.origin.lat_deg.to_radians(), self.origin.alt_m)
            }
        }
    }

    /// Ground height (m above the ellipsoid).
    pub fn ground_alt_m(&self) -> f64 {
        self.origin.ground_alt_m.unwrap_or(self.origin.alt_m)
    }

    /// True when the plan is a parked (stationary) vehicle.
    pub fn is_parked(&self) -> bool {
        self.segments.iter().all(|s| s.kind == SegmentKind::Parked) && !self.segments.is_empty()
    }

    /// Minimum straight-flight airspeed (m/s): the configured one or 1.2 x the 1-g stall speed.
    pub fn min_airspeed_m_s(&self) -> f64 {
        self.limits.min_airspeed_m_s.unwrap_or_else(|| 1.2 * self.stall_speed_m_s())
    }

    /// The airframe's 1-g stall speed at the origin's gravity (m/s).
    pub fn stall_speed_m_s(&self) -> f64 {
        self.aircraft.model.params().stall_speed_m_s(1.0, self.gravity_at_origin_m_s2())
    }

    /// Highest airspeed (m/s): `limits.max_airspeed_m_s` or the airframe's default.
    pub fn max_airspeed_m_s(&self) -> f64 {
        self.limits.max_airspeed_m_s.unwrap_or_else(|| self.aircraft.model.default_max_airspeed_m_s())
    }

    /// The start airspeed (m/s): `start.airspeed_m_s` or the airframe's cruise speed.
    pub fn start_airspeed_m_s(&self) -> f64 {
        self.start.airspeed_m_s.unwrap_or_else(|| self.aircraft.model.cruise_airspeed_m_s())
    }

    /// True when the first segment is flown on the ground (`ground_idle`, `taxi`, `takeoff`): the
    /// flight starts at rest on the ground.
    pub fn starts_on_ground(&self) -> bool {
        self.segments.first().is_some_and(|s| s.kind.on_ground())
    }

    /// Check everything that can be checked before flying.
    pub fn validate(&self) -> Result<(), ConfigError> {
        self.legs().map(|_| ())
    }

    /// Total duration when it is known before flying: `duration_s`, or the sum of segment
    /// durations when every segment has one (parked plans always).
    pub fn planned_duration_s(&self) -> Option<f64> {
        self.duration_s.or_else(|| self.segments.iter().map(|s| s.duration_s).sum())
    }

    /// Validate and resolve the segments into legs.
    pub(crate) fn legs(&self) -> Result<Vec<Leg>, ConfigError> {
        let inv = |key: &str, reason: &str| ConfigError::Invalid { key: key.into(), reason: reason.into() };
        let finite = |key: &str, v: f64| {
            if v.is_finite() { Ok(()) } else { Err(inv(key, "must be a finite number")) }
        };
        finite("origin.lat_deg", self.origin.lat_deg)?;
        finite("origin.lon_deg", self.origin.lon_deg)?;
        finite("origin.alt_m", self.origin.alt_m)?;
        finite("start.heading_deg", self.start.heading_deg)?;
        if self.origin.lat_deg.abs() > 89.0 {
            return Err(inv("origin.lat_deg", "must be within +-89 deg (no polar navigation)"));
        }
        if let Some(g) = self.origin.ground_alt_m {
            finite("origin.ground_alt_m", g)?;
            if g > self.origin.alt_m {
                return Err(inv("origin.ground_alt_m", "must not be above origin.alt_m"));
            }
        }
        if self.decimal_year().is_none() {
            return Err(inv("date", "expected a decimal year (2013.5) or an ISO date (\"2013-07-01\")"));
        }
        if !(self.output_rate_hz.is_finite() && self.output_rate_hz > 0.0) {
            return Err(inv("output_rate_hz", "must be a positive number"));
        }
        if !(self.internal_rate_hz.is_finite() && self.internal_rate_hz > 0.0) {
            return Err(inv("internal_rate_hz", "must be a positive number"));
        }
        if let Some(d) = self.duration_s
            && !(d.is_finite() && d > 0.0)
        {
            return Err(inv("duration_s", "must be a positive number of seconds"));
        }
        for (k, v) in [
            ("wind.north_m_s", self.wind.north_m_s),
            ("wind.east_m_s", self.wind.east_m_s),
            ("wind.down_m_s", self.wind.down_m_s),
        ] {
            finite(k, v)?;
            if v.abs() > 20.0 {
                return Err(inv(k, "wind component beyond +-20 m/s is not flyable by this airframe"));
            }
        }
        let l = &self.limits;
        if !(l.max_bank_deg > 0.0 && l.max_bank_deg < 80.0) {
            return Err(inv("limits.max_bank_deg", "must be in (0, 80) deg"));
        }
        if !(l.max_climb_angle_deg > 0.0 && l.max_climb_angle_deg < 45.0) {
            return Err(inv("limits.max_climb_angle_deg", "must be in (0, 45) deg"));
        }
        let v_min = self.min_airspeed_m_s();
        let v_max = self.max_airspeed_m_s();
        if !(v_min > 0.0 && v_min < v_max && v_max.is_finite()) {
            return Err(inv("limits", "need 0 < min_airspeed_m_s < max_airspeed_m_s"));
        }
        if !l.min_agl_m.is_finite() {
            return Err(inv("limits.min_agl_m", "must be finite"));
        }
        if self.segments.is_empty() && self.duration_s.is_none() {
            return Err(inv("segment", "a plan needs at least one [[segment]] or a duration_s"));
        }
        let parked = self.segments.iter().filter(|s| s.kind == SegmentKind::Parked).count();
        if parked > 0 && parked != self.segments.len() {
            let i = self.segments.iter().position(|s| s.kind == SegmentKind::Parked).unwrap_or(0);
            return Err(seg_err(
                i,
                &self.segments[i],
                "`parked` must be the only kind in a plan (a stop within a flight is `ground_idle`)",
            ));
        }
        if parked == 0 {
            let va = self.start_airspeed_m_s();
            if !(va.is_finite() && va >= v_min && va <= v_max) {
                return Err(inv(
                    "start.airspeed_m_s",
                    &format!("{va} m/s outside the envelope [{v_min:.1}, {v_max:.1}] m/s"),
                ));
            }
        }
        if let Err((key, reason)) = self.engine.check() {
            return Err(inv(key, reason));
        }
        let gp = self.aircraft.ground_pitch_deg;
        if !(gp.is_finite() && (-5.0..=15.0).contains(&gp)) {
            return Err(inv("aircraft.ground_pitch_deg", "must be a number in [-5, 15] deg"));
        }
        let mut on_ground = self.starts_on_ground();
        if on_ground && self.origin.ground_alt_m.is_some_and(|g| g != self.origin.alt_m) {
            return Err(inv(
                "origin.alt_m",
                "the plan starts with a ground segment, so it starts on the ground: origin.alt_m must equal \
                 origin.ground_alt_m (or leave ground_alt_m out)",
            ));
        }
        let env = Envelope {
            g: self.gravity_at_origin_m_s2(),
            wind_h: (self.wind.north_m_s.powi(2) + self.wind.east_m_s.powi(2)).sqrt(),
            v_min,
            v_max,
        };
        let mut legs = Vec::with_capacity(self.segments.len());
        let mut alt = self.origin.alt_m;
        let mut va = self.start_airspeed_m_s();
        for (i, s) in self.segments.iter().enumerate() {
            check_segment_keys(i, s)?;
            let kind = s.kind;
            if kind == SegmentKind::Parked {
                resolve_segment(i, s, &mut alt, &mut va, self, &env)?;
                continue;
            }
            if kind.on_ground() && !on_ground {
                return Err(seg_err(
                    i,
                    s,
                    &format!(
                        "`{}` needs the aircraft on the ground, but it is flying here (land first with a `landing`)",
                        kind.name()
                    ),
                ));
            }
            if !kind.on_ground() && on_ground {
                return Err(seg_err(
                    i,
                    s,
                    &format!(
                        "`{}` flies, but the aircraft is on the ground here (take off first with a `takeoff`)",
                        kind.name()
                    ),
                ));
            }
            let leg = if kind.on_ground() || kind == SegmentKind::Landing {
                crate::plan_ground::resolve_ground_segment(
                    i,
                    s,
                    self,
                    &env,
                    &mut alt,
                    &mut va,
                    &mut on_ground,
                )?
            } else {
                match resolve_segment(i, s, &mut alt, &mut va, self, &env)? {
                    Some(l) => l,
                    None => continue,
                }
            };
            legs.push(leg);
        }
        Ok(legs)
    }
}

/// Envelope figures the segment checks share.
pub(crate) struct Envelope {
    /// Gravity at the origin (m/s^2).
    pub g: f64,
    /// Horizontal steady wind speed (m/s).
    pub wind_h: f64,
    /// Lowest straight-flight airspeed (m/s).
    pub v_min: f64,
    /// Highest airspeed (m/s).
    pub v_max: f64,
}

impl SegmentKind {
    /// True for the kinds flown on the wheels from their start: `ground_idle`, `taxi`, `takeoff`.
    pub fn on_ground(self) -> bool {
        matches!(self, Self::GroundIdle | Self::Taxi | Self::Takeoff)
    }

    /// The kind as written in a plan.
    pub fn name(self) -> &'static str {
        match self {
            Self::StraightAndLevel => "straight_and_level",
            Self::Turn => "turn",
            Self::Climb => "climb",
            Self::Descent => "descent",
            Self::ClimbingTurn => "climbing_turn",
            Self::DescendingTurn => "descending_turn",
            Self::Orbit => "orbit",
            Self::FigureEight => "figure_eight",
            Self::SpeedChange => "speed_change",
            Self::STurns => "s_turns",
            Self::Parked => "parked",
            Self::GroundIdle => "ground_idle",
            Self::Taxi => "taxi",
            Self::Takeoff => "takeoff",
            Self::Landing => "landing",
        }
    }
}

pub(crate) fn label_of(s: &Segment) -> String {
    s.name.as_ref().map(|n| format!(" \"{n}\"")).unwrap_or_default()
}

pub(crate) fn seg_err(i: usize, s: &Segment, reason: &str) -> ConfigError {
    ConfigError::Segment { number: i + 1, label: label_of(s), reason: reason.to_string() }
}

/// Which optional keys each kind accepts.
fn allowed_keys(kind: SegmentKind) -> &'static [&'static str] {
    use SegmentKind::*;
    match kind {
        StraightAndLevel => &["duration_s", "alt_m", "airspeed_m_s", "course_deg"],
        Turn => &["duration_s", "bank_deg", "turn_rate_deg_s", "heading_change_deg", "airspeed_m_s", "alt_m"],
        Climb => &["duration_s", "climb_rate_m_s", "alt_m", "airspeed_m_s", "course_deg"],
        Descent => &["duration_s", "descent_rate_m_s", "alt_m", "airspeed_m_s", "course_deg"],
        ClimbingTurn => &[
            "duration_s",
            "bank_deg",
            "turn_rate_deg_s",
            "heading_change_deg",
            "climb_rate_m_s",
            "alt_m",
            "airspeed_m_s",
        ],
        DescendingTurn => &[
            "duration_s",
            "bank_deg",
            "turn_rate_deg_s",
            "heading_change_deg",
            "descent_rate_m_s",
            "alt_m",
            "airspeed_m_s",
        ],
        Orbit => &["duration_s", "radius_m", "direction", "turns", "airspeed_m_s", "alt_m"],
        FigureEight => &["duration_s", "radius_m", "direction", "loops", "airspeed_m_s", "alt_m"],
        SpeedChange => &["duration_s", "airspeed_m_s", "accel_m_s2", "course_deg"],
        STurns => &["duration_s", "bank_deg", "heading_change_deg", "turns", "airspeed_m_s", "alt_m"],
        Parked | GroundIdle => &["duration_s"],
        Taxi => &["duration_s", "speed_m_s", "course_deg", "turn_rate_deg_s"],
        Takeoff => &["alt_m", "climb_rate_m_s", "airspeed_m_s", "rotation_airspeed_m_s"],
        Landing => &["airspeed_m_s", "glide_slope_deg", "flare_height_m", "course_deg"],
    }
}

fn present_keys(s: &Segment) -> Vec<&'static str> {
    let mut k = Vec::new();
    let mut add = |name: &'static str, present: bool| {
        if present {
            k.push(name);
        }
    };
    add("duration_s", s.duration_s.is_some());
    add("bank_deg", s.bank_deg.is_some());
    add("turn_rate_deg_s", s.turn_rate_deg_s.is_some());
    add("heading_change_deg", s.heading_change_deg.is_some());
    add("climb_rate_m_s", s.climb_rate_m_s.is_some());
    add("descent_rate_m_s", s.descent_rate_m_s.is_some());
    add("alt_m", s.alt_m.is_some());
    add("airspeed_m_s", s.airspeed_m_s.is_some());
    add("course_deg", s.course_deg.is_some());
    add("radius_m", s.radius_m.is_some());
    add("direction", s.direction.is_some());
    add("turns", s.turns.is_some());
    add("loops", s.loops.is_some());
    add("accel_m_s2", s.accel_m_s2.is_some());
    add("speed_m_s", s.speed_m_s.is_some());
    add("rotation_airspeed_m_s", s.rotation_airspeed_m_s.is_some());
    add("glide_slope_deg", s.glide_slope_deg.is_some());
    add("flare_height_m", s.flare_height_m.is_some());
    k
}

/// A key the segment's kind does not use is an error naming it.
fn check_segment_keys(i: usize, s: &Segment) -> Result<(), ConfigError> {
    for key in present_keys(s) {
        if !allowed_keys(s.kind).contains(&key) {
            return Err(seg_err(i, s, &format!("key `{key}` does not apply to kind `{}`", s.kind.name())));
        }
    }
    Ok(())
}

/// `Some(x)` must be a finite positive number, else an error naming `key`.
pub(crate) fn positive(i: usize, s: &Segment, key: &str, v: Option<f64>) -> Result<Option<f64>, ConfigError> {
    match v {
        Some(x) if !(x.is_finite() && x > 0.0) => {
            Err(seg_err(i, s, &format!("`{key}` must be a positive number, got {x}")))
        }
        other => Ok(other),
    }
}

fn resolve_segment(
    i: usize,
    s: &Segment,
    alt: &mut f64,
    va: &mut f64,
    plan: &FlightPlan,
    env: &Envelope,
) -> Result<Option<Leg>, ConfigError> {
    use SegmentKind::*;
    let err = |reason: String| seg_err(i, s, &reason);
    let (g, wind_h, v_min) = (env.g, env.wind_h, env.v_min);
    let pos = |key: &str, v: Option<f64>| positive(i, s, key, v);
    let duration = pos("duration_s", s.duration_s)?;
    if s.kind == Parked {
        return match duration {
            Some(_) => Ok(None),
            None => Err(err("`parked` needs `duration_s`".into())),
        };
    }
    let lim = &plan.limits;
    let max_bank = lim.max_bank_deg.to_radians();
    // Airspeed command.
    if let Some(v) = s.airspeed_m_s
        && !(v.is_finite() && v >= v_min && v <= env.v_max)
    {
        return Err(err(format!(
            "airspeed {v} m/s outside the envelope [{v_min:.1}, {:.1}] m/s (stall margin / max speed)",
            env.v_max
        )));
    }
    let va_new = s.airspeed_m_s.unwrap_or(*va);
    let accel = pos("accel_m_s2", s.accel_m_s2)?.unwrap_or(DEFAULT_ACCEL_M_S2);
    // The slower of the old and new speeds sets the stall margin in turns.
    let va_low = va.min(va_new);
    let va_high = va.max(va_new);
    // Lateral mode and the bank it needs.
    let turning = matches!(s.kind, Turn | ClimbingTurn | DescendingTurn);
    let (lateral, bank_needed) = if turning {
        match (s.bank_deg, s.turn_rate_deg_s) {
            (Some(b), None) if b.is_finite() && b != 0.0 => {
                (Lateral::Bank(b.to_radians()), b.to_radians().abs())
            }
            (None, Some(r)) if r.is_finite() && r != 0.0 => {
                let r = r.to_radians();
                let bank = (va_high * r.abs() / g).atan();
                (Lateral::TurnRate(r), bank)
            }
            (Some(_), Some(_)) => {
                return Err(err("give either `bank_deg` or `turn_rate_deg_s`, not both".into()));
            }
            (None, None) => return Err(err("a turn needs `bank_deg` or `turn_rate_deg_s`".into())),
            _ => return Err(err("bank / turn rate must be a non-zero finite number".into())),
        }
    } else if s.kind == STurns {
        let b = match s.bank_deg {
            Some(b) if b.is_finite() && b != 0.0 => b.to_radians(),
            Some(_) => return Err(err("`bank_deg` must be a non-zero finite number".into())),
            None => return Err(err("`s_turns` needs `bank_deg` (signed: the first turn)".into())),
        };
        let per_turn = pos("heading_change_deg", s.heading_change_deg)?.unwrap_or(90.0).to_radians();
        (Lateral::STurns(b, per_turn), b.abs())
    } else if matches!(s.kind, Orbit | FigureEight) {
        let r = pos("radius_m", s.radius_m)?.ok_or_else(|| err("needs `radius_m`".into()))?;
        let dir = s.direction.unwrap_or(Direction::Right).sign();
        let vg = va_high + wind_h;
        let bank = (vg * vg / (g * r)).atan();
        let lat = if s.kind == Orbit { Lateral::Orbit(r, dir) } else { Lateral::FigureEight(r, dir) };
        (lat, bank)
    } else {
        let c = match s.course_deg {
            Some(c) if !c.is_finite() => return Err(err("`course_deg` must be finite".into())),
            Some(c) => Some(c.to_radians()),
            None => None,
        };
        (Lateral::Course(c), 0.0)
    };
    if bank_needed > max_bank {
        return Err(err(format!(
            "needs {:.1} deg of bank, beyond the limit {:.1} deg (limits.max_bank_deg)",
            bank_needed.to_degrees(),
            lim.max_bank_deg
        )));
    }
    let v_stall_turn = v_min / bank_needed.cos().sqrt();
    if va_low < v_stall_turn {
        return Err(err(format!(
            "airspeed {va_low:.1} m/s is below the {v_stall_turn:.1} m/s needed at {:.1} deg bank (stall margin)",
            bank_needed.to_degrees()
        )));
    }
    // Vertical mode.
    let ground = plan.ground_alt_m();
    let (rate_key, rate) = match s.kind {
        Climb | ClimbingTurn => ("climb_rate_m_s", pos("climb_rate_m_s", s.climb_rate_m_s)?),
        Descent | DescendingTurn => ("descent_rate_m_s", pos("descent_rate_m_s", s.descent_rate_m_s)?),
        _ => ("", None),
    };
    let vertical_kind = !rate_key.is_empty();
    let alt_target = match s.alt_m {
        Some(a) if !a.is_finite() => return Err(err("`alt_m` must be finite".into())),
        Some(a) => a,
        None if vertical_kind => return Err(err("needs a target `alt_m`".into())),
        None => *alt,
    };
    if alt_target < ground + lim.min_agl_m {
        return Err(err(format!(
            "target altitude {alt_target:.1} m is below the ground ({ground:.1} m) plus limits.min_agl_m ({:.1} m)",
            lim.min_agl_m
        )));
    }
    let alt_rate = if vertical_kind {
        let r = rate.ok_or_else(|| err(format!("needs `{rate_key}`")))?;
        let climbing = matches!(s.kind, Climb | ClimbingTurn);
        if climbing && alt_target <= *alt {
            return Err(err(format!(
                "climb target {alt_target:.1} m is not above the current {:.1} m",
                *alt
            )));
        }
        if !climbing && alt_target >= *alt {
            return Err(err(format!(
                "descent target {alt_target:.1} m is not below the current {:.1} m",
                *alt
            )));
        }
        r
    } else {
        LEVEL_ALT_CHANGE_RATE_M_S
    };
    let gamma = (alt_rate / va_low).clamp(-1.0, 1.0).asin();
    if (vertical_kind || (alt_target - *alt).abs() > 0.0) && gamma > lim.max_climb_angle_deg.to_radians() {
        return Err(err(format!(
            "flight-path angle {:.1} deg (rate {alt_rate} m/s at {va_low:.1} m/s) beyond limits.max_climb_angle_deg {:.1}",
            gamma.to_degrees(),
            lim.max_climb_angle_deg
        )));
    }
    // End condition.
    let end = match (duration, s.kind) {
        (Some(d), STurns) => {
            if s.turns.is_some() {
                return Err(err("give either `duration_s` or `turns`".into()));
            }
            End::Duration(d)
        }
        (None, STurns) => {
            let n = pos("turns", s.turns)?.ok_or_else(|| err("needs `duration_s` or `turns`".into()))?;
            let per_turn = s.heading_change_deg.unwrap_or(90.0).to_radians();
            let h = n * per_turn;
            let rate = g * bank_needed.tan() / va_high.max(1.0);
            End::CourseChange(h, h / rate)
        }
        (Some(d), _) => {
            if s.heading_change_deg.is_some() || s.turns.is_some() || s.loops.is_some() {
                return Err(err(
                    "give either `duration_s` or a target (heading_change_deg / turns / loops)".into()
                ));
            }
            End::Duration(d)
        }
        (None, Turn | ClimbingTurn | DescendingTurn) if s.heading_change_deg.is_some() => {
            let h = pos("heading_change_deg", s.heading_change_deg)?.unwrap_or(0.0).to_radians();
            let rate = g * bank_needed.tan() / va_high.max(1.0);
            End::CourseChange(h, h / rate)
        }
        (None, Climb | Descent | ClimbingTurn | DescendingTurn) => End::AltitudeCommand,
        (None, Orbit) => {
            let t = pos("turns", s.turns)?.ok_or_else(|| err("needs `duration_s` or `turns`".into()))?;
            let h = t * std::f64::consts::TAU;
            End::CourseChange(h, h * s.radius_m.unwrap_or(1.0) / va_low)
        }
        (None, FigureEight) => {
            let n = pos("loops", s.loops)?.ok_or_else(|| err("needs `duration_s` or `loops`".into()))?;
            let h = 2.0 * n * std::f64::consts::TAU;
            End::CourseChange(h, h * s.radius_m.unwrap_or(1.0) / va_low)
        }
        (None, SpeedChange) => {
            if s.airspeed_m_s.is_none() {
                return Err(err("`speed_change` needs `airspeed_m_s`".into()));
            }
            End::AirspeedCommand
        }
        (None, _) => return Err(err("needs `duration_s`".into())),
    };
    *alt = alt_target;
    *va = va_new;
    Ok(Some(Leg {
        number: i + 1,
        label: label_of(s),
        lateral,
        alt_target_m: alt_target,
        alt_rate_m_s: alt_rate,
        airspeed_target_m_s: va_new,
        airspeed_rate_m_s2: accel,
        end,
        phase: Phase::Air,
    }))
}

#[cfg(test)]
mod tests {
    use super::*;

    const BASE: &str = "[origin]\nlat_deg = -22.0\nlon_deg = -47.9\nalt_m = 1000.0\nground_alt_m = 850.0\n";

    fn plan(segments: &str) -> Result<FlightPlan, ConfigError> {
        plan_with("", segments)
    }

    /// `top` holds top-level keys, which TOML needs before the first table header.
    fn plan_with(top: &str, segments: &str) -> Result<FlightPlan, ConfigError> {
        FlightPlan::from_toml_str(&format!("{top}{BASE}{segments}"))
    }

    #[test]
    fn builtins_load() {
        for name in BUILTIN_NAMES {
            FlightPlan::builtin(name).unwrap_or_else(|e| panic!("{name}: {e}"));
        }
        assert!(matches!(FlightPlan::builtin("nope"), Err(ConfigError::UnknownBuiltin(_))));
    }

    #[test]
    fn dates() {
        assert_eq!(PlanDate::Iso("2013-01-01".into()).decimal_year(), Some(2013.0));
        let y = PlanDate::Iso("2013-07-02".into()).decimal_year().unwrap();
        assert!((y - (2013.0 + 182.0 / 365.0)).abs() < 1e-12);
        assert_eq!(PlanDate::Iso("2013-02-30".into()).decimal_year(), None);
        let seg = "[[segment]]\nkind = \"straight_and_level\"\nduration_s = 1.0\n";
        let e = plan_with("date = \"yesterday\"\n", seg).unwrap_err();
        assert!(e.to_string().contains("`date`"), "{e}");
        let p = plan_with("date = \"2013-07-02\"\n", seg).unwrap();
        assert!((p.decimal_year().unwrap() - y).abs() < 1e-12);
        assert_eq!(plan_with("date = 2013.25\n", seg).unwrap().decimal_year(), Some(2013.25));
    }

    #[test]
    fn the_yaw_damper_is_on_by_default_and_its_key_takes_a_boolean() {
        let seg = "[[segment]]\nkind = \"straight_and_level\"\nduration_s = 1.0\n";
        assert!(plan(seg).unwrap().aircraft.yaw_damper);
        assert!(AircraftConfig::default().yaw_damper);
        let off = plan_with("", &format!("[aircraft]\nyaw_damper = false\n{seg}")).unwrap();
        assert!(!off.aircraft.yaw_damper);
        let e = plan_with("", &format!("[aircraft]\nyaw_damper = \"maybe\"\n{seg}")).unwrap_err();
        assert!(e.to_string().contains("yaw_damper"), "{e}");
    }

    #[test]
    fn unknown_key_is_rejected() {
        let e =
            plan("[[segment]]\nkind = \"turn\"\nbank_deg = 30.0\nduration_s = 5.0\nbank = 3\n").unwrap_err();
        assert!(e.to_string().contains("bank"), "{e}");
        let e = plan("[[segment]]\nkind = \"straight_and_level\"\nduration_s = 5.0\nbank_deg = 3.0\n")
            .unwrap_err();
        assert!(e.to_string().contains("segment 1") && e.to_string().contains("bank_deg"), "{e}");
    }

    #[test]
    fn excessive_bank_names_the_segment() {
        let e = plan(
            "[[segment]]\nkind = \"straight_and_level\"\nduration_s = 5.0\n\
             [[segment]]\nname = \"steep\"\nkind = \"turn\"\nbank_deg = -70.0\nduration_s = 5.0\n",
        )
        .unwrap_err();
        let msg = e.to_string();
        assert!(msg.contains("segment 2 \"steep\"") && msg.contains("70.0 deg of bank"), "{msg}");
    }

    #[test]
    fn stall_speed_names_the_segment() {
        let e =
            plan("[[segment]]\nname = \"slow\"\nkind = \"speed_change\"\nairspeed_m_s = 12.0\n").unwrap_err();
        assert!(e.to_string().contains("segment 1 \"slow\"") && e.to_string().contains("stall"), "{e}");
        // Flyable straight but not at 45 deg bank.
        let e = plan(
            "[[segment]]\nkind = \"speed_change\"\nairspeed_m_s = 19.0\n\
             [[segment]]\nname = \"tight\"\nkind = \"turn\"\nbank_deg = 45.0\nduration_s = 5.0\n",
        )
        .unwrap_err();
        assert!(e.to_string().contains("segment 2 \"tight\""), "{e}");
    }

    #[test]
    fn orbit_too_tight_and_climb_too_steep() {
        let e = plan("[[segment]]\nkind = \"orbit\"\nradius_m = 30.0\nturns = 1.0\n").unwrap_err();
        assert!(e.to_string().contains("bank"), "{e}");
        let e = plan("[[segment]]\nkind = \"climb\"\nclimb_rate_m_s = 10.0\nalt_m = 1200.0\n").unwrap_err();
        assert!(e.to_string().contains("flight-path angle"), "{e}");
        let e = plan("[[segment]]\nkind = \"descent\"\ndescent_rate_m_s = 2.0\nalt_m = 860.0\n").unwrap_err();
        assert!(e.to_string().contains("below the ground"), "{e}");
    }

    #[test]
    fn parked_must_be_alone_and_numbers_must_be_sane() {
        let e = plan(
            "[[segment]]\nkind = \"parked\"\nduration_s = 5.0\n[[segment]]\nkind = \"straight_and_level\"\nduration_s = 5.0\n",
        )
        .unwrap_err();
        assert!(e.to_string().contains("parked"), "{e}");
        assert!(plan("[[segment]]\nkind = \"straight_and_level\"\nduration_s = -1.0\n").is_err());
        assert!(plan("[[segment]]\nkind = \"straight_and_level\"\nduration_s = nan\n").is_err());
        let e = plan_with(
            "output_rate_hz = 0.0\n",
            "[[segment]]\nkind = \"straight_and_level\"\nduration_s = 1.0\n",
        );
        assert!(e.unwrap_err().to_string().contains("output_rate_hz"));
        assert!(plan("[[segment]]\nkind = \"turn\"\nbank_deg = 30.0\n").is_err());
    }
}
