//! [`AttitudeEstimator`]: the one trait every estimator implements and the harness drives.

use pislerp_quat::Real;

use crate::sample::{Sample, Status};

/// An attitude estimator: fed one [`Sample`] at a time, it keeps the attitude of the body (FRD)
/// in the earth frame (NED) as a unit quaternion `q`, `v_ned = q v_body q*`.
///
/// `update` never fails and never panics: bad input is skipped or rejected and reported in
/// [`status`](Self::status), and the attitude is always a finite unit quaternion.
pub trait AttitudeEstimator<R: Real> {
    /// Processes one sample.
    fn update(&mut self, sample: &Sample<R>);
    /// The current attitude, body -> earth (identity while initialising without a given attitude).
    fn attitude(&self) -> R::Quat;
    /// What the last `update` did.
    fn status(&self) -> Status;
    /// Back to the state right after construction (same parameters).
    fn reset(&mut self);
}

/// How an estimator obtains its first attitude.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum Initialisation<Q> {
    /// From the first sample with a valid accelerometer (and, if given, magnetometer) reading:
    /// tilt from gravity, heading from the field (or zero heading without a magnetometer).
    #[default]
    FirstSample,
    /// Start from this attitude (body -> earth, unit quaternion). Checked when the estimator is
    /// built: a NaN, infinite, zero or non-unit quaternion (norm further than 1e-3 from 1) is a
    /// `ConfigError` of parameter `initialisation`; an accepted one is normalised.
    Given(Q),
}
