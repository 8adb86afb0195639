#![doc = include_str!("../README.md")]
//!
//! # Crate overview
//!
//! pislerp-flight: the source of flight truth for pislerp ("our X-Plane").
//!
//! A six-degree-of-freedom simulation of the Aerosonde small UAV (Beard & McLain, *Small Unmanned
//! Aircraft*, 2012, Appendix E and chapter 4) flown by a successive-loop-closure autopilot
//! (chapter 6) through a TOML flight plan, in steady wind plus MIL-F-8785C Dryden turbulence,
//! integrated by RK4 above the output rate and decimated to the sensor rate. Angle of attack,
//! sideslip and load factor come out of the aerodynamics. Also an importer for X-Plane's
//! `Data.txt` output that derives the same truth stream.
//!
//! Beyond the Aerosonde in the air: two more airframes scaled from it ([`airframes`]: a 1.5 kg
//! trainer at 15 m/s, an 8 kg fast airframe at 40 m/s), a kinematic ground phase ([`ground`]:
//! idle, taxi, take-off roll and rotation, landing roll-out) handed to and from the 6-DOF at
//! lift-off and touchdown, and engine vibration on the IMU ([`engine`]), reported beside the truth.
//!
//! Output: [`TruthSample`] per sample (time, attitude body FRD -> NED, body rates, specific force,
//! air-relative velocity, NED velocity, WGS84 position).
//!
//! Examples: the quick start above.
//!
//! Self-consistency (tests in `tests/consistency.rs`, bounds stated there and in the README):
//! integrating [`TruthSample::omega_increment_body_rad_s`] at the output rate reproduces the
//! attitude to rounding; integrating the instantaneous [`TruthSample::omega_body_rad_s`] with the
//! trapezoidal rule stays within a stated bound; the specific force equals `R^T (dv/dt - g)`; a
//! steady coordinated turn satisfies `tan(phi) = V psi_dot / g`.
//!
//! Earth rotation: off by default. The Earth rate (7.292e-5 rad/s = 4.2e-3 deg/s) is a quarter of
//! the paper's Table 1 gyro bias (1.657e-2 deg/s), so a filter that estimates the bias would absorb
//! it as a slowly rotating (with heading) bias error; plans set `earth_rate_in_gyro = true` to add
//! it to the ideal gyro signal ([`TruthSample::earth_rate_body_rad_s`]).
//!
//! Dependencies: glam (f64 vectors and quaternions), serde + toml (plans), rand / rand_chacha /
//! rand_distr (seeded turbulence), thiserror (errors). No other pislerp crate: the geomagnetic
//! reference field along the track is computed by the caller from the positions and
//! [`FlightPlan::decimal_year`].

pub mod aerosonde;
pub mod airframes;
pub mod autopilot;
pub mod dynamics;
pub mod earth;
pub mod engine;
pub mod error;
pub mod ground;
pub mod plan;
mod plan_ground;
pub mod sample;
pub mod simulate;
pub mod trim;
pub mod wind;
pub mod xplane;

pub use airframes::AircraftModel;
pub use engine::EngineConfig;
pub use error::{ConfigError, FlightError, XPlaneError};
pub use plan::{BUILTIN_NAMES, FlightPlan, PlanDate};
pub use sample::{TruthSample, euler_rad, quat_from_euler_rad};
pub use simulate::{Simulation, simulate};
pub use xplane::import_xplane_str;
