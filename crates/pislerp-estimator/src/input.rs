//! Checking one [`Sample`] before an estimator uses it: the rules every estimator shares.

use pislerp_quat::{Real, Vector3};

use crate::sample::{Sample, Status};

/// Standard gravity, m/s^2 (CONVENTIONS.md).
pub const STANDARD_GRAVITY_M_S2: f64 = 9.80665;

/// The largest gyro rate an estimator accepts, rad/s (57,300 deg/s: beyond the range of any MEMS
/// gyroscope, whose full scales end at a few thousand deg/s). A larger reading is a corrupt
/// sample, not a rotation: it is rejected like a non-finite one (`Status::sample_rejected`),
/// instead of being integrated into an attitude error of tens of degrees.
pub const MAX_GYRO_RAD_S: f64 = 1000.0;

/// A sample that passed the checks: bounded time step, finite gyro, and the accelerometer and
/// magnetometer vectors where they are usable (finite and non-zero).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Checked<R: Real> {
    pub dt_s: R,
    pub gyr_rad_s: R::Vec3,
    pub acc_m_s2: Option<R::Vec3>,
    pub mag: Option<R::Vec3>,
    pub status: Status,
}

/// `true` for a vector that has a direction: finite, and squared length a normal number (two
/// comparisons: NaN fails both, and a vector too long to square is as unusable as an infinite one).
#[inline]
pub(crate) fn usable<V: Vector3>(v: V) -> bool {
    let n2 = v.length_squared();
    n2 >= V::Real::MIN_POSITIVE && n2 < V::Real::from_f64(f64::INFINITY)
}

/// The shared input rules:
/// - `dt_s` not finite or `<= 0`, or a gyro not finite or faster than [`MAX_GYRO_RAD_S`]: `Err`
///   with `sample_rejected` (the caller leaves its state unchanged).
/// - `dt_s > max_dt_s` (a gap in the data): propagate over `max_dt_s` only, flag `gap_bounded`.
///   Integrating the last rate across a long gap would invent a rotation that never happened.
/// - accelerometer or magnetometer not finite or zero: that vector is dropped, flagged.
#[inline]
pub(crate) fn check<R: Real>(s: &Sample<R>, max_dt_s: R) -> Result<Checked<R>, Status> {
    let mut status = Status::default();
    // `x - x` is 0 for a finite `x` and NaN otherwise; the squared rate is NaN or infinite for a
    // non-finite gyro, so the rate limit's one comparison also rejects those.
    #[allow(clippy::eq_op)] // `x - x` on purpose: NaN exactly for infinite or NaN `x`.
    let dt_finite = s.dt_s - s.dt_s == R::ZERO;
    let rate_ok = s.gyr_rad_s.length_squared() <= R::from_f64(MAX_GYRO_RAD_S * MAX_GYRO_RAD_S);
    if !(dt_finite && rate_ok && s.dt_s > R::ZERO) {
        status.sample_rejected = true;
        return Err(status);
    }
    let dt_s = if s.dt_s > max_dt_s {
        status.gap_bounded = true;
        max_dt_s
    } else {
        s.dt_s
    };
    let acc_m_s2 = if usable(s.acc_m_s2) {
        Some(s.acc_m_s2)
    } else {
        status.acc_rejected = true;
        None
    };
    let mag = match s.mag_nt {
        Some(m) if usable(m) => Some(m),
        Some(_) => {
            status.mag_rejected = true;
            None
        }
        None => None,
    };
    Ok(Checked { dt_s, gyr_rad_s: s.gyr_rad_s, acc_m_s2, mag, status })
}
