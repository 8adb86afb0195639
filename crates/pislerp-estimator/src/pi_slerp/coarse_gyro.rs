//! The coarse-gyro switch of PI-SLERP ([`CoarseGyro`]): the consumer set's gains once the bias
//! estimate shows a gyro of a coarser grade than the main gains are for.

use pislerp_quat::{Real, Vector3};

use super::params::{Gains, PiSlerpParams, RestDetection};
use crate::error::{ConfigError, positive};

/// The coarse-gyro switch: the gains of a gyro of a coarser grade than the one the filter's main
/// gains were chosen for, and the bias estimate that tells the filter it has one.
///
/// The fixed-wing set's slow loop (`tau_s` 300 s) is right for a gyro like the paper's Table 1
/// (a bias of 1e-4 deg/s, 0.1 % scale errors): it trusts the gyro for minutes and averages out
/// the accelerometer's flight accelerations and the magnetometer's calibration errors. A
/// consumer 9-axis part after a rough calibration has a bias of tenths of a degree per second and
/// percent scale errors, and the same loop lets them grow for minutes; meanwhile the
/// magnetometer- and accelerometer-bias loops, faster than that loop, take the attitude error for
/// sensor offsets, and the attitude settles on its own wrong offsets (12-22 deg total RMSE on the
/// flight family's consumer flights, `configs/sweeps/family.md`). The bias gives such a gyro
/// away: the integral (eq. 28) learns it within a minute of flight (the error-dependent speed-up
/// hurries it), or within seconds at rest. Once the norm of the bias estimate exceeds
/// `min_bias_deg_s` the correction uses these gains, those of [`PiSlerpParams::consumer`] but
/// for its heading time constant and its start speed-up; below half of it, the filter's own
/// again.
///
/// The switch judges the bias only at corrections whose accelerometer was corrected for the
/// vehicle's motion (an airspeed) or at rest: without an airspeed a turn tilts the
/// accelerometer's attitude for as long as it lasts, and the integral takes part of that for
/// bias (on the paper flight without the centripetal correction, judging every correction took
/// the total error from 2.7 to 56 deg). Either set keeps the loop's stability condition
/// ([`Gains::TimeConstants`], checked for both when the filter is built).
///
/// The switch also changes the magnetometer-bias loop: its heading-ambiguous part is learnt per
/// degree turned (`mag_bias_turn_deg`), and at the switch it starts again from the offset of the
/// start attitude (`mag_bias_from_start`); the loop of the filter's own gains is unchanged.
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize), serde(deny_unknown_fields))]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CoarseGyro {
    /// Bias-estimate norm above which the coarse gains apply, deg/s (default 0.01: 80 times a
    /// Table 1 gyro's 1.2e-4 deg/s, a fiftieth of a consumer part's; no Table 1 flight of the
    /// flight family crosses it, while 0.005 is crossed in aggressive manoeuvring, where
    /// scale-factor errors look like bias). The filter's own gains apply again below half of it.
    pub min_bias_deg_s: f64,
    /// Correction time constant, s (default 30), as in [`Gains::TimeConstants`].
    pub tau_s: f64,
    /// Bias-estimation time constant, s (default 60; at least `tau_s`), as in
    /// [`Gains::TimeConstants`].
    pub bias_tau_s: f64,
    /// Heading correction time constant, s (default 10), as [`PiSlerpParams::heading_tau_s`]
    /// (not the consumer set's 20 s: with it the flight family's consumer tuning worst flight
    /// was almost twice as bad, `configs/sweeps/family.md`; the switched filter starts with the error
    /// the slow gains let grow, and the heading must catch up).
    pub heading_tau_s: f64,
    /// Rotation rate at which the correction runs twice as fast, deg/s (default 20), as
    /// [`PiSlerpParams::rate_gain_ref_deg_s`].
    pub rate_gain_ref_deg_s: f64,
    /// Persistent error at which the correction runs twice as fast, deg (default 2), as
    /// [`PiSlerpParams::error_gain_ref_deg`].
    pub error_gain_ref_deg: f64,
    /// Correction time constant at rest, s (default 0.5), as [`RestDetection::tau_s`].
    pub rest_tau_s: f64,
    /// Bias time constant at rest, s (default 2: a consumer gyro's bias is learnt within seconds
    /// on the ground), as [`RestDetection::bias_tau_s`].
    pub rest_bias_tau_s: f64,
    /// Accelerometer-bias time constant, s (default 200), as [`PiSlerpParams::acc_bias_tau_s`]
    /// (when the filter's own set has that estimate on): a consumer accelerometer's bias of
    /// 0.05 m/s^2 is 0.3 deg of tilt, worth learning in turns. With 800 s instead, the flight
    /// family's consumer flights score 2.709 / 5.539 (tuning, median / worst) against 2.677 /
    /// 5.320 deg, and the independent `aggressive_canberra_consumer` stream 3.43 against 2.48 deg
    /// (`configs/sweeps/family.md`).
    pub acc_bias_tau_s: f64,
    /// Heading turn over which the magnetometer-bias loop learns its heading-ambiguous part,
    /// deg (default 720), as [`PiSlerpParams::mag_bias_turn_deg`]. With a consumer gyro the
    /// heading error persists for tens of seconds and the loop at `mag_bias_tau_s` took it for
    /// offset in every straight leg (`climbs-tromso` of the flight family: 20-40 deg of yaw
    /// error in its first straight 150 s). 360-2880 were measured; 720 has the lowest consumer
    /// tuning median (`configs/sweeps/family.md`).
    pub mag_bias_turn_deg: f64,
    /// Whether the switch, when it first turns on, sets the magnetometer-bias estimate to the
    /// offset that made the loop's first reading agree with the filter's attitude then (default
    /// true), as [`PiSlerpParams::mag_bias_from_start`]. The first reading is the one taken
    /// with the start attitude, before the filter's own gains let a consumer gyro drift; what
    /// the loop learnt since is dropped. Taken once, at the first switch; a filter whose switch
    /// never turns on (a Table 1 gyro) keeps its own estimate, bit for bit.
    pub mag_bias_from_start: bool,
}

impl Default for CoarseGyro {
    fn default() -> Self {
        Self {
            min_bias_deg_s: 0.01,
            tau_s: 30.0,
            bias_tau_s: 60.0,
            heading_tau_s: 10.0,
            rate_gain_ref_deg_s: 20.0,
            error_gain_ref_deg: 2.0,
            rest_tau_s: 0.5,
            rest_bias_tau_s: 2.0,
            acc_bias_tau_s: 200.0,
            mag_bias_turn_deg: 720.0,
            mag_bias_from_start: true,
        }
    }
}

impl CoarseGyro {
    /// `params` with these gains in place of its own, and no switch.
    pub(crate) fn applied_to(&self, params: &PiSlerpParams) -> PiSlerpParams {
        PiSlerpParams {
            gains: Gains::TimeConstants { tau_s: self.tau_s, bias_tau_s: self.bias_tau_s },
            heading_tau_s: Some(self.heading_tau_s),
            rate_gain_ref_deg_s: Some(self.rate_gain_ref_deg_s),
            error_gain_ref_deg: Some(self.error_gain_ref_deg),
            rest: params.rest.map(|r| RestDetection {
                tau_s: self.rest_tau_s,
                bias_tau_s: self.rest_bias_tau_s,
                ..r
            }),
            acc_bias_tau_s: params.acc_bias_tau_s.map(|_| self.acc_bias_tau_s),
            mag_bias_turn_deg: Some(self.mag_bias_turn_deg),
            mag_bias_from_start: self.mag_bias_from_start || params.mag_bias_from_start,
            mag_calibration: None,
            heading_trust: None,
            coarse_gyro: None,
            ..*params
        }
    }

    /// Checks the threshold, and the gains as the set they make of `params`; `Err` names the
    /// parameter.
    pub(crate) fn validate(&self, params: &PiSlerpParams) -> Result<(), ConfigError> {
        positive("coarse_gyro.min_bias_deg_s", self.min_bias_deg_s)?;
        positive("coarse_gyro.mag_bias_turn_deg", self.mag_bias_turn_deg)?;
        self.applied_to(params).validate()
    }
}

/// The switch after a correction whose bias estimate is `bias_rad_s`: on above the threshold
/// (`min_bias2_rad2_s2`, squared), off below half of it, else as it was (`on`).
#[inline]
pub(super) fn coarse_gyro_on<V: Vector3>(on: bool, bias_rad_s: V, min_bias2_rad2_s2: V::Real) -> bool {
    let b2 = bias_rad_s.length_squared();
    if b2 > min_bias2_rad2_s2 {
        true
    } else if b2 * V::Real::from_f64(4.0) < min_bias2_rad2_s2 {
        false
    } else {
        on
    }
}
