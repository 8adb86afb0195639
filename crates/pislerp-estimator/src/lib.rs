#![doc = include_str!("../README.md")]
//!
//! # Crate overview
//!
//! pislerp-estimator: attitude estimators for a MEMS IMU and magnetometer, behind one trait.
//!
//! - [`PiSlerp`] (`pi-slerp`): the filter of "Attitude estimation using MEMS IMU and
//!   magnetometer data with PI filter" (COBEM 2013): gyro propagation, an
//!   accelerometer/magnetometer attitude corrected for the centripetal acceleration of a
//!   coordinated turn, and a PI law on the angle between the two that sets the SLERP fraction
//!   merging them. [`PiSlerpParams::paper`] is the paper's filter; [`PiSlerpParams::default`] adds
//!   the improvements (gravity-first construction, time-constant gains, magnetometer gate,
//!   flow-angle-aware centripetal model, rest detection), each a switch. See [`PiSlerp`] for the
//!   equations and how the garbled eqs. 28-29 are read.
//! - [`GyroOnly`] (`gyro-only`): gyro integration, the paper's comparison curve.
//! - [`Mahony`] (`mahony`) and [`Madgwick`] (`madgwick`, the corrected form): the baselines.
//!
//! Every estimator implements [`AttitudeEstimator`]: `update` with a [`Sample`], read the
//! `attitude` (body FRD -> earth NED, unit quaternion, scalar first in every file), `reset`, and
//! the [`Status`] of the last step. `update` never fails: a non-finite gyro, one faster than
//! [`MAX_GYRO_RAD_S`] or a bad `dt` rejects the sample (state unchanged); a bad accelerometer or magnetometer vector skips that correction;
//! a long gap is bounded. Parameters and a given start attitude (finite, of unit norm) are checked
//! when an estimator is built (`Result<_, ConfigError>`).
//!
//! Generic over [`Real`](pislerp_quat::Real): the same code runs in `f32` and `f64`.
//! `#![no_std]` without the `std` feature (then with `libm`).
//!
//! Depends on `pislerp-quat` (the quaternion math of every step), `glam` (its vector types),
//! `thiserror` (the config error) and, without `std`, `libm`.

#![cfg_attr(not(feature = "std"), no_std)]
// No function longer than 80 lines (the threshold is in clippy.toml).
#![warn(clippy::too_many_lines)]

#[cfg(not(any(feature = "std", feature = "libm")))]
compile_error!("pislerp-estimator needs either the `std` feature or the `libm` feature");

mod body_to_earth;
mod centripetal;
mod earth_field;
mod error;
mod estimator;
mod gyro_only;
mod init;
mod input;
mod length_limit;
mod madgwick;
mod mahony;
mod math;
mod pi_slerp;
mod sample;
mod vector_attitude;

pub use centripetal::CentripetalModel;
pub use error::ConfigError;
pub use estimator::{AttitudeEstimator, Initialisation};
pub use gyro_only::{GyroOnly, GyroOnlyParams};
pub use init::START_NORM_TOLERANCE;
pub use input::{MAX_GYRO_RAD_S, STANDARD_GRAVITY_M_S2};
pub use madgwick::{Madgwick, MadgwickParams};
pub use mahony::{Mahony, MahonyParams};
pub use pi_slerp::{
    CoarseGyro, Construction, Gains, GyroStep, HardIron, HeadingTrust, MagCalibration, MagGate, PiSlerp,
    PiSlerpParams, PiSlerpState, RestDetection,
};
pub use sample::{FlowAngles, Sample, Status};
pub use vector_attitude::{
    field_first, gravity_first, gravity_first_ned, level_correction_ned, level_from_acc, twist_about,
};

/// The estimator names of the command line and of `summary.json` (CONVENTIONS.md).
pub const ESTIMATOR_NAMES: [&str; 4] = ["gyro-only", "pi-slerp", "mahony", "madgwick"];
