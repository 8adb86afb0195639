#![doc = include_str!("../README.md")]
//!
//! # Crate overview
//!
//! pislerp-sensors: turns true body rates, specific force and magnetic field into what a MEMS
//! gyroscope, accelerometer and magnetometer would output.
//!
//! The core is the paper's model (COBEM 2013, section 6.1, eqs. 30-32), per sensor,
//! `V_M = T K V_T + b + v`: misalignment matrix T from three non-orthogonality angles
//! ([`misalignment`]), scale factor K = I + diag(e), constant bias b and white Gaussian noise v.
//! Beyond the paper, each switchable on its own: turn-on bias drawn per run, bias random walk (rate
//! random walk), bias instability as a first-order Gauss-Markov process, quantisation, saturation,
//! and the magnetometer's hard- and soft-iron distortion ([`triad`] gives the order and the exact
//! discretisations). With every term off the output equals the input bit for bit. The two slow
//! bias terms are propagated every `drift_update_interval_s` (default 0.1 s, exact for the
//! interval, held in between; 0 = every sample) to save draws.
//!
//! Determinism: a seed and a configuration give bit-identical output on every run and machine; each
//! (sensor, term) pair draws from its own ChaCha8 stream ([`streams`]), so switching one term leaves
//! every other term's draws unchanged.
//!
//! Configuration: TOML profiles whose keys carry their units ([`config`]); built-in profiles
//! `paper-table1`, `consumer-mems` and `ideal` ([`profiles`]); the `[sensors]` section of a run
//! config ([`run_config`]). The [`allan`] module holds a reusable overlapping Allan deviation.
//!
//! Examples: the quick start above.
//!
//! Depends on: `glam` (f64 vectors), `rand`/`rand_chacha` (seeded ChaCha8 streams; the normal draws
//! are this crate's 32-bit ziggurat, [`ziggurat`]), `libm` (machine-independent sin/cos/exp at build time and in the
//! ziggurat's slow paths), `serde`/`toml` (configs),
//! `thiserror` (the error type). No internal crate: the simulator only needs true sensor values.

pub mod airspeed;
pub mod allan;
pub mod config;
pub mod error;
pub mod misalignment;
pub mod model;
pub mod per_axis;
pub mod profiles;
pub mod run_config;
pub mod spec;
pub mod streams;
pub mod triad;
pub mod ziggurat;
mod ziggurat_tables;

pub use airspeed::{AirspeedConfig, AirspeedModel};
pub use allan::{
    AllanPoint, allan_deviation_curve, gauss_markov_allan_deviation, overlapping_allan_deviation,
};
pub use config::{
    AccelerometerConfig, DEFAULT_DRIFT_UPDATE_INTERVAL_S, GyroscopeConfig, MagnetometerConfig, SensorProfile,
    SignMode,
};
pub use error::ConfigError;
pub use model::{ErrorTerm, MeasuredSensors, Saturation, SaturationCounts, SensorModel, TrueSensors};
pub use per_axis::PerAxis;
pub use profiles::{BUILTIN_PROFILES, builtin_profile, load_profile};
pub use run_config::SensorsSection;
pub use spec::{ProfileSpec, SensorKind, TriadSpec};
pub use streams::{NormalStream, Stream, stream_rng};
pub use triad::TriadModel;
