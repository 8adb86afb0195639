//! Rest detection (`PiSlerpParams::rest`, [`RestDetection`](super::RestDetection)): the
//! conditions judged at each correction on the interval's mean readings, how long they have held,
//! and the bias hold-back when a rest ends (`rest_holdback.rs`).

use pislerp_quat::{Real, Vector3};

use super::params::low_pass_fraction;
use super::{PiSlerpState, RestDetection, flying};

/// Time constant of the low-pass of the interval's mean accelerometer that
/// `RestDetection::max_acc_change_m_s2` judges, s: long enough to average an engine's vibration
/// aliased to a few hertz, short enough to see a take-off roll's first second.
const REST_ACC_LOWPASS_TAU_S: f64 = 1.0;

/// Rest detection's coefficients, from [`RestDetection`] and the time a correction covers.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct RestCoefficients<R> {
    /// Whether rest detection is on.
    pub on: bool,
    /// Largest squared gyro norm, (rad/s)^2.
    pub max_gyro2: R,
    /// Bounds on the squared accelerometer norm, `(g -+ max_acc_error)^2`.
    pub acc2: (R, R),
    /// The low-pass fraction of the accelerometer's 1 s low-pass and the largest squared change
    /// of it, (m/s^2)^2 (`None`: no check of the change).
    pub acc_change: Option<(R, R)>,
    /// How long the conditions must hold, s (infinite with rest detection off, so that
    /// `rest_time_s >= min_duration_s` alone says whether the filter is at rest).
    pub min_duration_s: R,
    /// Largest airspeed, m/s.
    pub max_airspeed_m_s: R,
    /// Whether a sample without an airspeed can be at rest.
    pub without_airspeed: bool,
    /// Whether the heading corrects at the rest's speed.
    pub heading: bool,
    /// The bias hold-back's block length, s (`None`: no hold-back).
    pub bias_holdback_s: Option<R>,
}

impl<R: Real> RestCoefficients<R> {
    /// The coefficients of `rest` (`None`: off) with gravity `g` (m/s^2), at corrections `dt_s`
    /// apart.
    pub(crate) fn new(rest: Option<RestDetection>, g: f64, dt_s: f64) -> Self {
        let Some(r) = rest else {
            return Self {
                on: false,
                max_gyro2: R::ZERO,
                acc2: (R::ZERO, R::ZERO),
                acc_change: None,
                min_duration_s: R::from_f64(f64::INFINITY),
                max_airspeed_m_s: R::ZERO,
                without_airspeed: false,
                heading: false,
                bias_holdback_s: None,
            };
        };
        let w = r.max_gyro_deg_s.to_radians();
        let (lo, hi) = ((g - r.max_acc_error_m_s2).max(0.0), g + r.max_acc_error_m_s2);
        let c = r.max_acc_change_m_s2;
        Self {
            on: true,
            max_gyro2: R::from_f64(w * w),
            acc2: (R::from_f64(lo * lo), R::from_f64(hi * hi)),
            acc_change: c
                .is_finite()
                .then(|| (R::from_f64(low_pass_fraction(dt_s, REST_ACC_LOWPASS_TAU_S)), R::from_f64(c * c))),
            min_duration_s: R::from_f64(r.min_duration_s),
            max_airspeed_m_s: R::from_f64(r.max_airspeed_m_s),
            without_airspeed: !r.needs_airspeed,
            heading: r.heading_at_rest,
            bias_holdback_s: (r.bias_holdback_s > 0.0).then(|| R::from_f64(r.bias_holdback_s)),
        }
    }
}

/// Rest detection's conditions on a correction's readings: the interval's mean gyro and
/// accelerometer (compared squared: the same decisions as `|gyr| <= max` and `||a| - g| <= max`
/// except within rounding of a bound) and the sample's airspeed ([`flying`]).
#[inline]
fn still<R: Real>(
    gyr: R::Vec3,
    acc: Option<R::Vec3>,
    airspeed_m_s: Option<R>,
    coeffs: &RestCoefficients<R>,
) -> bool {
    let still_gyro = gyr.length_squared() <= coeffs.max_gyro2;
    let still_acc = acc.is_some_and(|a| {
        let n2 = a.length_squared();
        n2 >= coeffs.acc2.0 && n2 <= coeffs.acc2.1
    });
    let grounded = match airspeed_m_s.filter(|v| v.is_finite()) {
        Some(_) => !flying(airspeed_m_s, coeffs.max_airspeed_m_s),
        None => coeffs.without_airspeed,
    };
    still_gyro && still_acc && grounded
}

/// Whether the accelerometer has stayed where it was when the rest conditions began
/// (`RestDetection::max_acc_change_m_s2`), called only while the other conditions hold: the
/// interval's mean `acc` low-passed over 1 s (the fraction `k`) from the first correction of the
/// current run of rest conditions (`rest_time_s` zero), compared with that correction's reading.
#[inline]
fn steady_acc<R: Real>(state: &mut PiSlerpState<R>, acc: R::Vec3, (k, max_change2): (R, R)) -> bool {
    if state.rest_time_s > R::ZERO {
        state.rest_acc_lp_m_s2 = state.rest_acc_lp_m_s2 + (acc - state.rest_acc_lp_m_s2) * k;
    } else {
        (state.rest_acc_lp_m_s2, state.rest_acc_start_m_s2) = (acc, acc);
    }
    (state.rest_acc_lp_m_s2 - state.rest_acc_start_m_s2).length_squared() <= max_change2
}

/// Rest detection at a correction: the conditions ([`still`], and with
/// `RestDetection::max_acc_change_m_s2` a steady accelerometer, [`steady_acc`]) on the interval's
/// mean readings must hold at consecutive corrections for `min_duration_s`. With
/// `RestDetection::bias_holdback_s`, the bias estimate's snapshots are taken during a rest and
/// the estimate goes back to the older one when the rest ends (`rest_holdback.rs`).
#[inline]
pub(crate) fn update_rest<R: Real>(
    state: &mut PiSlerpState<R>,
    gyr: R::Vec3,
    acc: Option<R::Vec3>,
    airspeed_m_s: Option<R>,
    dt_s: R,
    coeffs: &RestCoefficients<R>,
) -> bool {
    if !coeffs.on {
        return false;
    }
    let was_at_rest = state.rest_time_s >= coeffs.min_duration_s;
    let held = still(gyr, acc, airspeed_m_s, coeffs)
        && match (acc, coeffs.acc_change) {
            (Some(a), Some(c)) => steady_acc(state, a, c),
            _ => true,
        };
    if held {
        state.rest_time_s += dt_s;
    } else {
        state.rest_time_s = R::ZERO;
    }
    let at_rest = state.rest_time_s >= coeffs.min_duration_s;
    if let Some(h) = coeffs.bias_holdback_s {
        state.rest_holdback.advance(&mut state.bias_correction_rad_s, was_at_rest, at_rest, dt_s, h);
    }
    at_rest
}
