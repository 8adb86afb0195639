//! The heading's trust in a given start (`PiSlerpParams::heading_trust`): the heading correction
//! scaled by how far the gyro's heading can have drifted since a known start attitude, against
//! how wrong the magnetometer's heading can be.
//!
//! Started from a given attitude (`Initialisation::Given`), the gyro's heading is exact at first
//! and its error grows: with angle random walk `n` (deg/sqrt(s)), a residual bias `b` (deg/s)
//! and a scale-factor error `k` (fraction), after `t` seconds and `Theta` degrees of heading
//! turned its variance is about `sigma^2 = n^2 t + (b t)^2 + (k Theta)^2` (the last two are
//! systematic, so their standard deviations grow linearly). The magnetometer's heading has an
//! error `m` (deg) that does not average out (calibration, misalignment). The heading part of
//! the correction is multiplied by `sigma^2 / (sigma^2 + m^2)`, a Kalman gain's ratio for one
//! measurement of variance `m^2` against a prior of variance `sigma^2`: near 0 while the gyro
//! knows the heading better than the magnetometer can, towards 1 once it does not. The modelled
//! variance only grows (the correction's own reduction of the error is not counted: the
//! magnetometer's errors are correlated from one correction to the next, so counting each as new
//! information would overstate it).
//!
//! The model is checked against the error the correction sees: `sigma^2` is at least
//! `|e_lp|^2 - m^2`, `e_lp` the earth-frame error low-passed with `error_gain_tau_s` (the trust's
//! own low-pass, updated at every correction). A gyro far worse than the model (a bias of 1 deg/s
//! where the model has Table 1's 1.2e-4) makes an error larger than `m`, the factor goes towards 1,
//! and the bias is learnt; the heading then ends within about `m` of the truth, where the floor
//! lets go (`tests/heading_trust.rs`). The low-pass is the trust's own: the speed-up's
//! (`error_gain_ref_deg`) is not updated while the speed-up is off, and with it
//! `no_accepted_parameter_set_runs_away` (`tests/pi_slerp.rs`) drifted to 167 deg.
//!
//! Without a given start (`Initialisation::FirstSample`) the heading came from the
//! magnetometer, and the factor is 1.

use pislerp_quat::{Real, Vector3};

use super::PiSlerpState;

use crate::error::{ConfigError, non_negative, positive};

/// How far the heading trusts a given start attitude
/// ([`PiSlerpParams::heading_trust`](super::PiSlerpParams::heading_trust)): the gyro's and the
/// magnetometer's heading errors.
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize), serde(deny_unknown_fields))]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HeadingTrust {
    /// The gyro's angle random walk, deg/sqrt(s) (default 0.002: Table 1's 1.657e-2 deg/s per
    /// sample at 60 Hz). Larger: the magnetometer takes over sooner.
    pub gyro_noise_deg_sqrt_s: f64,
    /// The gyro bias left after the start, deg/s (default 1.2e-4: Table 1's bias).
    pub gyro_bias_deg_s: f64,
    /// The gyro's scale-factor error, a fraction (default 0.001: Table 1's 0.1 %): heading error
    /// per degree turned.
    pub gyro_scale_error: f64,
    /// The magnetometer heading's lasting error, deg (default 0.5). Larger: the gyro's heading
    /// is kept longer.
    pub mag_heading_error_deg: f64,
}

impl Default for HeadingTrust {
    fn default() -> Self {
        Self {
            gyro_noise_deg_sqrt_s: 0.002,
            gyro_bias_deg_s: 1.2e-4,
            gyro_scale_error: 0.001,
            mag_heading_error_deg: 0.5,
        }
    }
}

impl HeadingTrust {
    /// Checks the parameters; `Err` names the first invalid one.
    pub(crate) fn validate(&self) -> Result<(), ConfigError> {
        non_negative("heading_trust.gyro_noise_deg_sqrt_s", self.gyro_noise_deg_sqrt_s)?;
        non_negative("heading_trust.gyro_bias_deg_s", self.gyro_bias_deg_s)?;
        non_negative("heading_trust.gyro_scale_error", self.gyro_scale_error)?;
        positive("heading_trust.mag_heading_error_deg", self.mag_heading_error_deg)
    }
}

/// The trust's coefficients, in radians.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct HeadingTrustCoefficients<R> {
    /// The low-pass fraction of the error for the time a correction covers
    /// (`error_gain_tau_s`).
    k_error_lp: R,
    noise_rad2_s: R,
    bias_rad_s: R,
    scale: R,
    mag_rad2: R,
}

impl<R: Real> HeadingTrustCoefficients<R> {
    /// The coefficients of `p.heading_trust` at corrections `dt_s` apart (`None`: no trust).
    pub(crate) fn of(p: &super::PiSlerpParams, dt_s: f64) -> Option<Self> {
        p.heading_trust.as_ref().map(|t| Self::new(t, p.error_gain_tau_s, dt_s))
    }

    /// The coefficients of `t`, the error low-passed with `error_lp_tau_s` at corrections
    /// `dt_s` apart.
    pub(crate) fn new(t: &HeadingTrust, error_lp_tau_s: f64, dt_s: f64) -> Self {
        let noise = t.gyro_noise_deg_sqrt_s.to_radians();
        Self {
            k_error_lp: R::from_f64(super::params::low_pass_fraction(dt_s, error_lp_tau_s)),
            noise_rad2_s: R::from_f64(noise * noise),
            bias_rad_s: R::from_f64(t.gyro_bias_deg_s.to_radians()),
            scale: R::from_f64(t.gyro_scale_error),
            mag_rad2: R::from_f64(
                t.mag_heading_error_deg.to_radians() * t.mag_heading_error_deg.to_radians(),
            ),
        }
    }

    /// One correction `dt_s` after the last from a given start: the trust's clocks in `state`
    /// advanced (time, and the heading turned at the rate `omega_ned_z` about the vertical,
    /// rad/s), the correction's error `e_ned` (rad) low-passed, and the factor they give.
    #[inline]
    pub(crate) fn advance(&self, state: &mut PiSlerpState<R>, e_ned: R::Vec3, omega_ned_z: R, dt_s: R) -> R {
        state.heading_trust_elapsed_s += dt_s;
        state.heading_turned_rad += omega_ned_z.abs() * dt_s;
        let lp = &mut state.heading_trust_error_lp_ned_rad;
        *lp = *lp + (e_ned - *lp) * self.k_error_lp;
        self.factor(state.heading_trust_elapsed_s, state.heading_turned_rad, lp.length())
    }

    /// The factor `sigma^2 / (sigma^2 + m^2)` after `elapsed_s` seconds and `turned_rad` of
    /// heading turned since the start, `sigma^2` at least `e^2 - m^2` for the persistent error
    /// `innovation_rad` the correction sees.
    pub(crate) fn factor(&self, elapsed_s: R, turned_rad: R, innovation_rad: R) -> R {
        let bias = self.bias_rad_s * elapsed_s;
        let scale = self.scale * turned_rad;
        let modelled = self.noise_rad2_s * elapsed_s + bias * bias + scale * scale;
        let var = modelled.max(innovation_rad * innovation_rad - self.mag_rad2);
        var / (var + self.mag_rad2)
    }
}

#[cfg(test)]
mod tests {
    use super::{HeadingTrust, HeadingTrustCoefficients};

    #[test]
    fn the_factor_grows_from_zero_with_time_and_turns() {
        let c = HeadingTrustCoefficients::<f64>::new(&HeadingTrust::default(), 30.0, 0.3);
        assert_eq!(c.factor(0.0, 0.0, 0.0), 0.0);
        // 20 minutes straight: n^2 t + (b t)^2 = (0.069 deg)^2 + (0.144 deg)^2, against 0.5 deg.
        let calm = c.factor(1200.0, 0.0, 0.0);
        assert!(calm > 0.08 && calm < 0.12, "{calm}");
        // Ten full circles more: 3.6 deg of scale error, far more than the magnetometer's.
        let loiter = c.factor(1200.0, 20.0 * std::f64::consts::PI, 0.0);
        assert!(loiter > 0.95, "{loiter}");
    }
}
