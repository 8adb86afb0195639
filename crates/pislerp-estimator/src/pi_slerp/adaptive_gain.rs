//! The improved filter's correction gains: how fast it pulls towards the
//! accelerometer/magnetometer attitude is not fixed but follows two measured signs that the gyro
//! is falling behind (`PiSlerpParams::rate_gain_ref_deg_s`, `error_gain_ref_deg`).
//!
//! The time-constant gains of [`Gains::TimeConstants`](super::Gains) give the loop
//! `s^2 + s/tau + 1/(tau tau_b)`: proportional fraction `kp = 1 - exp(-dt/tau)` per step, integral
//! gain `k_bias = dt/(tau tau_b)`. This file scales them per step:
//!
//! - **Rotation rate.** `kp <- kp (1 + |omega| / rate_gain_ref)`. A gyro's scale-factor and
//!   misalignment errors add attitude error in proportion to the rotation, so the correction that
//!   keeps up with them must grow with it, while in slow flight the long `tau` averages out the
//!   accelerations the centripetal model cannot know (turbulence). The integral is left as it is
//!   (these errors are not a bias).
//! - **Persistent error.** The earth-frame error `e` of each step (the rotation vector from the
//!   predicted to the accelerometer/magnetometer attitude) is low-passed with `error_gain_tau_s`
//!   to `e_lp`, and with `m = (|e_lp| / error_gain_ref)^2` the loop runs `1 + m` times faster:
//!   `kp <- kp (1 + m + rate term)`, `k_bias <- k_bias (1 + m)^2` (both time constants shrink by
//!   `1 + m`, so the loop's damping `sqrt(tau_b/tau)/2` is kept). Turbulence and noise make errors
//!   that change sign within seconds and average out of `e_lp`; a gyro whose bias or scale error
//!   outruns the slow correction makes an error that persists, and the square keeps the gain at
//!   its nominal value until that error is several times the disturbances' (at `error_gain_ref`
//!   2 deg, an `e_lp` of 0.25 deg adds 1.6 %, one of 2 deg doubles the speed, one of 6 deg makes
//!   it ten times faster).
//!
//!   The speed-up trusts the accelerometer's attitude: it acts when the step's accelerometer was
//!   corrected for the vehicle's motion (the centripetal correction, with an airspeed), or while
//!   the vehicle turns slower than `error_gain_max_rate_deg_s` (5 deg/s). Without an airspeed a
//!   sustained turn tilts the accelerometer's attitude by the bank angle for as long as it lasts,
//!   a persistent error that is not the gyro's: on the paper flight with the centripetal correction
//!   off, speeding up regardless took the total error from 6.1 to 90 deg (4 runs; with the rule,
//!   4.6), `configs/sweeps/pi-slerp-adaptive-gain.md`. The low-passed error is updated only at the
//!   steps the rule admits.
//!
//! - **Start.** With `start_speed_up` set, the loop also runs `1 + (f - 1) (1 - t / T)` times
//!   faster, `f` the factor, `t` the time since the first correction and `T` its
//!   `start_speed_up_s` (none once `t >= T`), multiplying the other speed-up: at the start the
//!   gyro's bias is unknown, and the integral learns it before it has tilted the attitude by
//!   degrees. Both time constants shrink alike, so the damping is kept.
//!
//! The fraction is limited to 1 (the accelerometer/magnetometer attitude itself). Both switches
//! off, the gains are exactly the nominal ones (factors of exactly 1).

use pislerp_quat::{Real, Vector3};

use super::PiSlerpState;
use super::params::Coefficients;

/// The step's `(kp, k_bias)`, updating the low-passed error in `state`; `motion_corrected`: the
/// step's accelerometer had the centripetal correction.
#[inline]
pub(super) fn adapted_gains<R: Real>(
    state: &mut PiSlerpState<R>,
    e_ned: R::Vec3,
    gyr_rad_s: R::Vec3,
    motion_corrected: bool,
    coeffs: &Coefficients<R>,
) -> (R, R) {
    let rate2 = gyr_rad_s.length_squared();
    let persistent = match coeffs.error_gain {
        Some((inv_ref_rad, k_lp)) if motion_corrected || rate2 < coeffs.error_gain_max_rate2 => {
            let lp = state.error_lp_ned_rad + (e_ned - state.error_lp_ned_rad) * k_lp;
            state.error_lp_ned_rad = lp;
            lp.length_squared() * inv_ref_rad * inv_ref_rad
        }
        _ => R::ZERO,
    };
    // The start speed-up falls linearly to none over its time (`start_speed_up_s`).
    let speed_up = match coeffs.start_speed_up {
        Some((extra, duration_s)) => {
            let left = (R::ONE - state.start_elapsed_s / duration_s).max(R::ZERO);
            (R::ONE + persistent) * (R::ONE + extra * left)
        }
        None => R::ONE + persistent,
    };
    // Clamped at `tau / dt`: the sampled loop's stability (`Gains::TimeConstants`).
    let speed_up = speed_up.min(coeffs.max_speed_up);
    let kp = coeffs.kp * (speed_up + rate2.sqrt() * coeffs.inv_rate_gain_ref_s);
    (kp.min(R::ONE), coeffs.k_bias * speed_up * speed_up)
}
