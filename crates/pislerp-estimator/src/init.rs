//! The first attitude, from one accelerometer (and magnetometer) sample.

use pislerp_quat::{EulerZyx, Quaternion, Real, Vector3, from_euler_zyx};

use crate::error::ConfigError;
use crate::estimator::Initialisation;
use crate::input::{Checked, check};
use crate::sample::{Sample, Status};

use crate::vector_attitude::{gravity_first, level_from_acc};

/// The reference specific force of a body at rest in NED: straight up, `(0, 0, -1)` (unit; only
/// its direction is used).
#[inline]
pub(crate) fn acc_ref_ned<V: Vector3>() -> V {
    V::new(V::Real::ZERO, V::Real::ZERO, -V::Real::ONE)
}

/// The attitude from a valid accelerometer vector and, when given, a magnetometer vector, with
/// the reference field used (given, or built here).
///
/// - With a field reference: the gravity-first construction (gravity exact, heading from the
///   field), so the start is level-correct whatever the magnetometer's errors.
/// - With a magnetometer but no reference: the heading is taken from magnetic north. The field in
///   the levelled frame gives the reference `(H, 0, Z)` (horizontal intensity north, vertical
///   down), which is returned so the estimator keeps using it.
/// - Without a magnetometer (or when the field is parallel to gravity): roll and pitch from the
///   accelerometer, yaw 0.
pub(crate) fn initial_attitude<V: Vector3>(
    acc: V,
    mag: Option<V>,
    mag_ref: Option<V>,
) -> (V::Quat, Option<V>) {
    let (roll, pitch) = level_from_acc(acc);
    let q_level: V::Quat =
        from_euler_zyx(EulerZyx { yaw_rad: V::Real::ZERO, pitch_rad: pitch, roll_rad: roll });
    let Some(mag) = mag else { return (q_level, mag_ref) };
    let reference = mag_ref.unwrap_or_else(|| {
        let m = q_level * mag;
        V::new((m.x() * m.x() + m.y() * m.y()).sqrt(), V::Real::ZERO, m.z())
    });
    match gravity_first(acc, mag, acc_ref_ned(), reference) {
        Some(q) => (q, Some(reference)),
        None => (q_level, mag_ref),
    }
}

/// How far the norm of a given start attitude may be from 1 (a quaternion read from a file at 6
/// or more significant digits is well within it; anything further is not an attitude).
pub const START_NORM_TOLERANCE: f64 = 1e-3;

/// Checks a start attitude when an estimator is built: `Given(q)` must be finite with
/// `| |q| - 1 | <= START_NORM_TOLERANCE`, and is returned normalised unless it is unit to rounding
/// already (so the estimator starts from a unit quaternion); `FirstSample` passes as it is. A NaN, infinite, zero or
/// non-unit `q` is the `ConfigError` of parameter `initialisation` (`got`: its norm).
pub(crate) fn checked_initialisation<Q: Quaternion>(
    initialisation: Initialisation<Q>,
) -> Result<Initialisation<Q>, ConfigError> {
    let Initialisation::Given(q) = initialisation else { return Ok(initialisation) };
    let norm = q.length().to_f64();
    let bad = || ConfigError {
        name: "initialisation",
        expected: "a finite unit quaternion (norm within 1e-3 of 1)",
        got: norm,
    };
    if !q.is_finite() || !((norm - 1.0).abs() <= START_NORM_TOLERANCE) {
        return Err(bad());
    }
    if (norm - 1.0).abs() <= 4.0 * Q::Real::EPSILON.to_f64() {
        return Ok(initialisation); // unit to rounding: kept bit for bit
    }
    pislerp_quat::try_normalize(q).map(Initialisation::Given).ok_or_else(bad)
}

/// The attitude and `initialised` flag an estimator starts from (and returns to on `reset`).
pub(crate) fn start<Q: Quaternion>(initialisation: Initialisation<Q>) -> (Q, bool) {
    match initialisation {
        Initialisation::Given(q) => (q, true),
        Initialisation::FirstSample => (Q::IDENTITY, false),
    }
}

/// The shared start of an `update` (gyro-only, Mahony, Madgwick): the input rules of [`check`],
/// then, while no attitude is known, initialisation from the first valid accelerometer (and, with
/// `use_mag`, magnetometer) sample.
///
/// `Err(status)`: this update is finished (sample rejected, still initialising, or initialised on
/// this sample); the caller stores the status. `Ok(checked)`: the caller runs its step; `checked.mag`
/// is `None` when `use_mag` is off.
pub(crate) fn begin_update<R: Real>(
    sample: &Sample<R>,
    max_dt_s: f64,
    use_mag: bool,
    attitude: &mut R::Quat,
    initialised: &mut bool,
) -> Result<Checked<R>, Status> {
    let mut checked = check(sample, R::from_f64(max_dt_s)).map_err(|mut status| {
        status.initialising = !*initialised;
        status
    })?;
    if !use_mag {
        checked.mag = None;
    }
    if *initialised {
        return Ok(checked);
    }
    let mut status = checked.status;
    match checked.acc_m_s2 {
        Some(a) => {
            *attitude = initial_attitude(a, checked.mag, sample.mag_ref_ned_nt).0;
            *initialised = true;
        }
        None => status.initialising = true,
    }
    Err(status)
}
