//! The magnetometer calibration of PI-SLERP (`PiSlerpParams::mag_calibration`): an
//! online least-squares fit of the reading against the field the attitude expects, with a
//! matrix part (soft iron, scale and misalignment) besides the offset.
//!
//! The reading is modelled as `m = (I + E) m_b + c`, `m_b = R^T m_ref` the body-frame field the
//! predicted attitude `R` expects. The residual `m - m_b = E m_b + c` is linear in the twelve
//! unknowns: with the regressor `phi = (m_b / F, 1)` (`F = |m_ref|`, so `phi` is of order one) it is
//! `sum_i theta_i phi_i`, `theta_0..2` the columns of `E` times `F` and `theta_3 = c`, all in nT.
//! The three outputs share the regressor, so one 4x4 matrix `P` serves them: recursive least
//! squares with exponential forgetting (`lambda = exp(-dt/window)`),
//! `k = P phi / (lambda + phi^T P phi)`, `theta_i += k_i (r - sum theta_j phi_j)`,
//! `P = (P - k (P phi)^T) / lambda`, its trace held at most at the start's (so the directions
//! that straight flight does not excite do not wind up).
//!
//! Why a matrix: the bias loop (`mag_bias.rs`) learns an offset, but scale, soft iron and
//! misalignment make an error `E m_b` that changes with the attitude. At high dip a 0.5 deg
//! misalignment about a horizontal body axis moves the heading by up to `0.5 tan(dip)` deg as the
//! vehicle turns (2.3 deg at 78 deg dip): an offset loop fast enough to follow it also takes the
//! gyro's heading errors for offset, one slow enough not to lags it after every turn. The fit
//! tells them apart by the attitudes the readings were taken at: a heading error is the same
//! rotation at every heading, `E m_b` is fixed in the body.
//!
//! What it cannot tell: in level flight a heading error `psi` makes the residual
//! `psi e_z x m_b`, the same as an `E = psi [e_z]x`; only tilt separates them. That direction is
//! held at what the start gave it (the prior: `E = 0`, `c` the first readings' offset).
//!
//! The corrected reading is `(I + E)^-1 (m - c)`, to first order in `E`: `m - c - E (m - c)`.

use pislerp_quat::{Real, Vector3};

use super::PiSlerpState;
use super::mag_bias::reading_offset;
use crate::body_to_earth::BodyToEarth;
use crate::error::{ConfigError, non_negative, positive};

/// The magnetometer calibration of PI-SLERP ([`PiSlerpParams::mag_calibration`](super::PiSlerpParams::mag_calibration)): the reading
/// modelled as `m = (I + E) m_b + c`, `m_b` the body-frame field the predicted attitude expects,
/// `E` (scale, soft iron, misalignment) and `c` (offset) fitted by recursive least squares with
/// exponential forgetting (the derivation: `pi_slerp/mag_calibration.rs`).
///
/// Why: at high dip a magnetometer misaligned by 0.5 deg about a horizontal body axis moves the
/// heading by up to `0.5 tan(dip)` deg as the vehicle turns; the offset loop
/// (`mag_bias_tau_s`) either lags that after every turn or, fast enough to follow it, takes the
/// gyro's heading errors for offset. The fit tells the two apart by the attitudes its readings
/// were taken at. What level flight cannot tell (a rotation about the vertical is a heading
/// error) stays at the start's value. Chosen on the flight family's Table 1 tuning half
/// (`configs/sweeps/family.md`).
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize), serde(deny_unknown_fields))]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MagCalibration {
    /// Forgetting time constant of the fit, s (default 1800). Longer: more readings, slower to
    /// follow a changed installation.
    pub window_s: f64,
    /// Prior variance of the matrix part, relative to the readings' noise (default 0.01: the
    /// prior `E = 0` weighs as much as 100 readings, 30 s of corrections). Smaller: the matrix
    /// is learnt more slowly, and the start's offset holds longer. (0.001 fits the family's
    /// Table 1 flights better and the independent calm stream worse: the record.)
    pub matrix_prior: f64,
    /// Time from the first reading after which the fit's corrected reading replaces the bias
    /// loop's, s (default 60). Meanwhile the fit learns and the loop corrects; a coarse-gyro
    /// switch that turns on before then ([`PiSlerpParams::coarse_gyro`](super::PiSlerpParams::coarse_gyro)) keeps the loop (the
    /// fit's start, taken against a drifting consumer gyro's attitude, is not trusted); the
    /// switch's gains have no calibration. Without the switch a consumer gyro's drift enters
    /// the fit: on the synthetic turn of `tests/coarse_gyro.rs` (0.3 deg/s of bias, no switch)
    /// the last minute's error is 8.8 deg with the calibration, 2.9 without. The fit trusts the
    /// filter's attitude, so attitude errors that follow the attitude enter it too: a tumbling
    /// body read by a gyro with a 0.5 % scale error (`tests/pi_slerp.rs`) ends at 12.5 deg
    /// with it, 8.5 without.
    pub start_s: f64,
}

impl Default for MagCalibration {
    fn default() -> Self {
        Self { window_s: 1800.0, matrix_prior: 0.01, start_s: 60.0 }
    }
}

impl MagCalibration {
    /// Checks the parameters; `Err` names the first invalid one.
    pub(crate) fn validate(&self) -> Result<(), ConfigError> {
        positive("mag_calibration.window_s", self.window_s)?;
        positive("mag_calibration.matrix_prior", self.matrix_prior)?;
        non_negative("mag_calibration.start_s", self.start_s)
    }
}

/// The calibration's coefficients for the time a correction covers.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct MagCalibrationCoefficients<R> {
    /// The forgetting factor `exp(-dt / window_s)`.
    pub lambda: R,
    /// The matrix part's prior, `P`'s diagonal for `E` at the start.
    pub matrix_prior: R,
    /// The time from the first reading after which the fit replaces the bias loop, s.
    pub start_s: R,
}

impl<R: Real> MagCalibrationCoefficients<R> {
    /// The coefficients of `params` for corrections `dt_s` apart (`None`: no calibration).
    pub(crate) fn new(params: &super::PiSlerpParams, dt_s: f64) -> Option<Self> {
        params.mag_calibration.map(|c| Self {
            lambda: R::from_f64(1.0 - super::params::low_pass_fraction(dt_s, c.window_s)),
            matrix_prior: R::from_f64(c.matrix_prior),
            start_s: R::from_f64(c.start_s),
        })
    }

    /// The largest trace of `P`: the start's (three matrix priors and the offset's 1).
    fn max_trace(&self) -> R {
        self.matrix_prior * R::from_f64(3.0) + R::ONE
    }
}

/// Updates the fit with reading `m` (unless `at_rest`) against the given reference `field_ned`
/// and the predicted attitude `r`, and returns the corrected reading once the fit is in use:
/// from `start_s` after its first reading on (before that, `None`: the bias loop's reading is
/// used). The fit starts at the first reading's offset `m - R^T m_ref` (limited to twice the
/// field's norm, as the loop's), which its first readings then average.
pub(crate) fn calibrate<R: Real>(
    state: &mut PiSlerpState<R>,
    m: R::Vec3,
    field_ned: R::Vec3,
    r: &BodyToEarth<R::Vec3>,
    c: MagCalibrationCoefficients<R>,
    dt_s: R,
    at_rest: bool,
) -> Option<R::Vec3> {
    let field_nt = field_ned.length();
    let m_b = r.rotate_to_body(field_ned);
    let fit = state.mag_calibration.get_or_insert_with(|| {
        MagCalibrationState::start(reading_offset::<R>(m, field_ned, r), c.matrix_prior, R::ONE)
    });
    if !at_rest {
        fit.update(m, m_b, field_nt, c.lambda, c.max_trace());
    }
    if !fit.in_use {
        fit.elapsed_s += dt_s;
        fit.in_use = fit.elapsed_s >= c.start_s;
    }
    fit.in_use.then(|| fit.corrected(m, field_nt))
}

/// The fit's state: the coefficient vectors `theta_i` (nT) and the 4x4 matrix `P`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MagCalibrationState<R: Real> {
    /// `theta_0..2`: the columns of `E` times the field's norm; `theta_3`: the offset `c`, nT.
    pub(crate) theta_nt: [R::Vec3; 4],
    /// The fit's `P` (symmetric; unitless, scaled to the readings' noise).
    pub(crate) p: [[R; 4]; 4],
    /// The time since the first reading while not in use, s.
    pub(crate) elapsed_s: R,
    /// Whether the corrected reading replaces the bias loop's.
    pub(crate) in_use: bool,
}

impl<R: Real> MagCalibrationState<R> {
    /// The prior: `E = 0` with weight `1 / matrix_prior`, the offset `offset_nt` with weight
    /// `1 / offset_prior`.
    pub(crate) fn start(offset_nt: R::Vec3, matrix_prior: R, offset_prior: R) -> Self {
        let mut p = [[R::ZERO; 4]; 4];
        p[0][0] = matrix_prior;
        p[1][1] = matrix_prior;
        p[2][2] = matrix_prior;
        p[3][3] = offset_prior;
        Self {
            theta_nt: [R::Vec3::ZERO, R::Vec3::ZERO, R::Vec3::ZERO, offset_nt],
            p,
            elapsed_s: R::ZERO,
            in_use: false,
        }
    }

    /// Whether every number is finite.
    pub(crate) fn is_finite(&self) -> bool {
        self.theta_nt.iter().all(|t| t.is_finite())
            && self.p.iter().flatten().all(|v| v.is_finite())
            && self.elapsed_s.is_finite()
    }

    /// One least-squares step with the reading `m` and the expected body field `m_b` (norm
    /// `field_nt`), forgetting `lambda`, `P`'s trace held at most at `max_trace`.
    pub(crate) fn update(&mut self, m: R::Vec3, m_b: R::Vec3, field_nt: R, lambda: R, max_trace: R) {
        let inv_f = R::ONE / field_nt;
        let phi = [m_b.x() * inv_f, m_b.y() * inv_f, m_b.z() * inv_f, R::ONE];
        let mut p_phi = [R::ZERO; 4];
        for (i, row) in self.p.iter().enumerate() {
            p_phi[i] = row[0] * phi[0] + row[1] * phi[1] + row[2] * phi[2] + row[3] * phi[3];
        }
        let s = lambda + p_phi[0] * phi[0] + p_phi[1] * phi[1] + p_phi[2] * phi[2] + p_phi[3] * phi[3];
        let predicted = self.predicted_residual(phi);
        let e = m - m_b - predicted;
        let inv_s = R::ONE / s;
        for (t, pp) in self.theta_nt.iter_mut().zip(p_phi) {
            *t = *t + e * (pp * inv_s);
        }
        let inv_lambda = R::ONE / lambda;
        let mut trace = R::ZERO;
        for i in 0..4 {
            for j in 0..4 {
                self.p[i][j] = (self.p[i][j] - p_phi[i] * p_phi[j] * inv_s) * inv_lambda;
            }
            trace += self.p[i][i];
        }
        if trace > max_trace {
            let shrink = max_trace / trace;
            for v in self.p.iter_mut().flatten() {
                *v *= shrink;
            }
        }
    }

    fn predicted_residual(&self, phi: [R; 4]) -> R::Vec3 {
        self.theta_nt[0] * phi[0]
            + self.theta_nt[1] * phi[1]
            + self.theta_nt[2] * phi[2]
            + self.theta_nt[3] * phi[3]
    }

    /// The reading without the fitted errors: `m - c - E (m - c)`, `field_nt` the field's norm.
    pub(crate) fn corrected(&self, m: R::Vec3, field_nt: R) -> R::Vec3 {
        let v = m - self.theta_nt[3];
        let inv_f = R::ONE / field_nt;
        v - (self.theta_nt[0] * v.x() + self.theta_nt[1] * v.y() + self.theta_nt[2] * v.z()) * inv_f
    }
}
