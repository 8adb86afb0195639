//! [`PiSlerpParams`]: the PI-SLERP filter's parameters (physical units, documented defaults), and
//! the per-step coefficients derived from them and the sample interval.

use pislerp_quat::{
    Quaternion, Real, Vector3, exp, gyro_step_exact, gyro_step_small_rotations, small_rotations,
};

use crate::centripetal::CentripetalModel;
use crate::error::{ConfigError, in_range, non_negative, positive};
use crate::input::STANDARD_GRAVITY_M_S2;

use super::coarse_gyro::CoarseGyro;
use super::hard_iron::HardIron;
use super::heading_trust::HeadingTrust;
use super::mag_calibration::MagCalibration;

/// How the proportional and integral gains are given.
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(rename_all = "snake_case", deny_unknown_fields)
)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Gains {
    /// The paper's per-sample gains: `kp` is the SLERP fraction of each step (eqs. 20-23, 29),
    /// `ki` the fraction of the error angle added to the integral each step (eqs. 26-28). The
    /// filter's behaviour then depends on the sample rate (a `kp` tuned at 60 Hz corrects twice as
    /// fast at 120 Hz).
    PerSample {
        /// SLERP fraction per step, in [0, 1]. 0: gyro only; 1: the accelerometer/magnetometer
        /// attitude.
        kp: f64,
        /// Integral gain per step, in [0, 1). 0: no bias correction.
        ki: f64,
    },
    /// Rate-independent time constants (the improvement): the proportional part is a first-order
    /// low-pass towards the accelerometer/magnetometer attitude with time constant `tau_s`
    /// (`kp = 1 - exp(-dt/tau_s)`), and the integral gain is `dt^2 / (tau_s bias_tau_s)` per step
    /// (`K_i` of the paper), so the continuous-time loop `s^2 + s/tau + 1/(tau tau_b)` is the same
    /// at every sample rate. Its slow root is about `-1/bias_tau_s` (the bias estimate converges
    /// with that time constant) and its damping ratio `sqrt(bias_tau_s / tau_s) / 2`.
    TimeConstants {
        /// Correction time constant, s (> 0). Longer: smoother, trusts the gyro longer; shorter:
        /// follows the accelerometer/magnetometer (and their errors) more closely.
        tau_s: f64,
        /// Bias-estimation time constant, s, at least `tau_s` (checked when the filter is built),
        /// or infinity for no bias estimation.
        ///
        /// **Stability.** The error `e` obeys `e'' + e'/tau + e/(tau tau_b) = 0`, damping ratio
        /// `zeta = sqrt(tau_b / tau) / 2`. Below `tau_b = tau` (`zeta < 0.5`, 16 % overshoot)
        /// the integral runs faster than the proportional loop it sits in: the bias estimate
        /// overshoots, the error it leaves is what the error-dependent speed-up
        /// (`error_gain_ref_deg`) answers by speeding the loop up further, and the loop rings
        /// into a runaway (measured on a consumer stream with `tau_s` 150 and `bias_tau_s` 100:
        /// 73 deg total RMSE). So `bias_tau_s < tau_s` is a `ConfigError` naming both keys. The
        /// speed-ups keep the condition: the rate gain shortens only `tau` (damping grows), the
        /// error gain shortens both by the same factor (damping kept). Sampled at the correction
        /// interval `T`, the loop is `z^2 - (2 - kp - kb) z + (1 - kp)` with `kb = T^2 s^2 / (tau
        /// tau_b)` at speed-up `s`; it is stable for `kb < 4 - 2 kp` (Jury), which the clamp of
        /// the error speed-up at `s <= tau / T` (`adaptive_gain.rs`: `kp <= 1 - 1/e`,
        /// `kb <= tau / tau_b <= 1`) guarantees.
        bias_tau_s: f64,
    },
}

/// Which vector the accelerometer/magnetometer attitude matches exactly (section 4.3).
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize), serde(rename_all = "kebab-case"))]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Construction {
    /// The paper: the magnetic field first, then gravity about it. Magnetometer errors tilt roll
    /// and pitch.
    FieldFirst,
    /// The improvement: gravity first, then the field about the vertical. Magnetometer errors only
    /// turn the heading.
    GravityFirst,
}

/// The gyro propagation formula.
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize), serde(rename_all = "kebab-case"))]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GyroStep {
    /// The paper's eq. 5: successive small rotations about x, y, z (three `sin_cos`).
    ///
    /// The product of the three is not the rotation about their sum: each step adds a
    /// second-order rotation of `theta^2 / 2` per pair of axes, and its part along a steady
    /// rotation's axis adds up. With a noise-free constant rate of (0.1, 0.1, 0.1) rad/s
    /// (9.9 deg/s about (1, 1, 1)/sqrt(3)) at 100 Hz, `gyro-only` in f64 with this step is
    /// 142.9 deg off the truth after 24 h, where [`GyroStep::Exact`] stays within 3e-6 deg
    /// (`cargo test -p pislerp-benches --test gyro_step_drift -- --nocapture`). At the
    /// rates and spans of a flight the difference is small (it grows with the square of the
    /// step's rotation).
    SmallRotations,
    /// The exact exponential map of `omega dt` (series below 0.05 rad: no trigonometry).
    Exact,
}

impl GyroStep {
    /// Propagates `q` by the body rates `omega_rad_s` over `dt_s` with this formula.
    #[inline]
    pub fn apply<Q: Quaternion>(self, q: Q, omega_rad_s: Q::Vec3, dt_s: Q::Real) -> Q {
        match self {
            Self::Exact => gyro_step_exact(q, omega_rad_s, dt_s),
            Self::SmallRotations => gyro_step_small_rotations(q, omega_rad_s, dt_s),
        }
    }

    /// The step of the samples between two corrections (`correction_interval_s`): the same
    /// increment without the renormalisation, while the step's rotation `|omega dt|` is below
    /// [`Real::SERIES_MAX_ANGLE`] (0.25 rad in f32, 0.05 rad in f64: 15 and 3 rad/s at 60 Hz), where
    /// the increment is a unit quaternion to within a few ulp: the exact step's `exp` takes its
    /// Taylor series (no trigonometry; first omitted term `theta^8 / 10321920`, below 1.6e-12 at
    /// 0.25 rad), the small rotations the crate's minimax `sin_cos` (within 1.6 ulp). A product of
    /// two quaternions of norms `1 + a` and `1 + b` has the norm `1 + a + b` plus a few ulp of
    /// rounding, so the norm walks by a few ulp per step (measured, `lean_steps_keep_the_norm`:
    /// f32 within 5e-6 for the exact step and 2e-5 for the small rotations after 10,000 steps of
    /// up to 0.17 rad; a correction interval spans at most 1 s, 1,000 steps at 1 kHz). Every
    /// correction renormalises (the correction's
    /// final `try_normalize`, or the full step when the correction is deferred), so the walk spans
    /// at most one correction interval. A larger rotation (or an overflowing one) takes the full
    /// step [`GyroStep::apply`] (libm's `sin_cos`, renormalised, unchanged `q` for a non-finite
    /// result), so the result is always finite.
    #[inline]
    pub(crate) fn apply_between_corrections<Q: Quaternion>(
        self,
        q: Q,
        omega_rad_s: Q::Vec3,
        dt_s: Q::Real,
    ) -> Q {
        let theta = omega_rad_s * dt_s;
        // `false` for an infinite or NaN rotation: those take the checked step.
        if Self::within_series_range(theta) {
            match self {
                Self::Exact => q * exp(theta),
                Self::SmallRotations => q * small_rotations(theta),
            }
        } else {
            self.apply_large(q, omega_rad_s, dt_s)
        }
    }

    /// Whether the step between corrections takes the series increment: the step's rotation
    /// vector `theta_rad` (`omega dt`) shorter than [`Real::SERIES_MAX_ANGLE`] (`false` for an
    /// infinite or NaN one).
    #[inline(always)]
    pub(crate) fn within_series_range<V: Vector3>(theta_rad: V) -> bool {
        let limit = V::Real::SERIES_MAX_ANGLE;
        theta_rad.length_squared() < limit * limit
    }

    /// [`apply`](Self::apply) out of line, for the rare large rotation between corrections: kept
    /// out of the usual step, whose code it would otherwise fill with the registers and stack
    /// space of the trigonometric step.
    #[cold]
    #[inline(never)]
    fn apply_large<Q: Quaternion>(self, q: Q, omega_rad_s: Q::Vec3, dt_s: Q::Real) -> Q {
        self.apply(q, omega_rad_s, dt_s)
    }
}

/// Magnetometer gate: a reading whose norm or dip angle disagrees with the reference field is not
/// used for heading (a magnetic disturbance); the step then corrects tilt only.
///
/// A field that stays different for longer than `max_rejection_s` is taken as the new normal (a
/// local anomaly, a reference that does not fit the site, a new magnetic environment indoors):
/// the gate then judges later readings against that field (its norm and dip, from the reading
/// rotated to the earth frame by the predicted attitude) instead of the reference, as VQF's
/// magnetic disturbance rejection does. Without this a gate that never agrees would leave the
/// heading to the gyro forever. The construction keeps using the reference's horizontal direction.
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize), serde(deny_unknown_fields))]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MagGate {
    /// Largest accepted `| |m| / |m_ref| - 1 |`, dimensionless (default 0.05, i.e. 5 %; chosen by
    /// the sweep in `configs/sweeps/pi-slerp-defaults.md`). Only meaningful when the
    /// magnetometer is calibrated in the reference's unit (nT) or the reference is the filter's
    /// own (first reading).
    pub max_norm_error: f64,
    /// Largest accepted difference between the measured and reference dip angles (the angle
    /// between gravity and field), deg (default 5).
    pub max_dip_error_deg: f64,
    /// Longest continuous rejection, s (default 60; infinity: never give up): after it the
    /// current field becomes the gate's reference.
    pub max_rejection_s: f64,
}

impl Default for MagGate {
    fn default() -> Self {
        Self { max_norm_error: 0.05, max_dip_error_deg: 5.0, max_rejection_s: 60.0 }
    }
}

/// Rest detection: while the gyro and accelerometer say the vehicle is still, and its airspeed
/// says it is not flying, the filter corrects faster and takes the gyro reading itself as its
/// bias.
///
/// The conditions are judged at each correction on the interval's mean readings
/// (`PiSlerpParams::correction_interval_s`, a box-car over 0.3 s by default), so that an engine's
/// vibration on the IMU, at tens of hertz, averages out of them: the thresholds are those of a
/// vehicle on the ground with its engine running, not of a sensor on a desk.
///
/// **An aircraft with airspeed is not at rest.** In steady cruise in calm air the gyro reads a
/// fraction of a degree per second and the accelerometer 1 g: to the gyro and accelerometer alone
/// it looks like rest, and a rest detector would learn the slow turn rate as gyro bias. So rest is
/// never declared while the sample's airspeed exceeds `max_airspeed_m_s`. Without an airspeed in
/// the sample the estimator cannot tell cruise from rest: `needs_airspeed` says what it then
/// does (the fixed-wing set: no rest at all, so a slow turn is never learnt as bias; the
/// hand-held set: rest from the gyro and accelerometer alone).
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize), serde(deny_unknown_fields))]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RestDetection {
    /// Largest norm of the interval's mean gyro at rest, deg/s (default 2: above a MEMS gyro's
    /// bias of about 1 deg/s, below any turn that matters).
    pub max_gyro_deg_s: f64,
    /// Largest `| |a| - g |` of the interval's mean accelerometer at rest, m/s^2 (default 0.5).
    pub max_acc_error_m_s2: f64,
    /// Largest change of the accelerometer while the conditions hold, m/s^2 (default 0.8; `inf`
    /// in the hand-held set: off). The change is that of the interval's mean reading low-passed
    /// over 1 s (body frame) from the first correction at which the other conditions held, against
    /// that correction's reading (judged only while they hold: no cost in flight). A vehicle that
    /// starts to roll on the ground speeds up along its horizontal: its accelerometer's norm
    /// hardly moves (a take-off roll's 2 m/s^2 changes `|a|` by 0.2 m/s^2, within
    /// `max_acc_error_m_s2`), its direction does, and without the check the tilt followed the
    /// acceleration at the rest's time constant. An acceleration that lasts passes for rest again
    /// once the low-pass has settled on it, since the accelerometer alone cannot tell it from a
    /// tilt. On the flight family's trainer circuit (Table 1) 0.316 -> 0.206 deg total from the
    /// true attitude, 1.520 -> 1.429 from the first sample; with the consumer part 1.979 -> 2.006
    /// and 6.984 -> 6.140 (`configs/sweeps/family.md`); at 0.2 m/s^2 the consumer trainer
    /// worsened (1.979 -> 4.099 deg). Larger: only harder accelerations end a rest. `inf`: the
    /// norm alone.
    pub max_acc_change_m_s2: f64,
    /// How long the conditions must hold before rest is declared, s (default 1.5).
    pub min_duration_s: f64,
    /// Correction time constant at rest, s (default 10; 0.5 in the hand-held and consumer sets).
    pub tau_s: f64,
    /// Whether the heading corrects at rest with `tau_s` too (default `false`: at rest only the
    /// tilt corrects, and the heading is held where the gyro keeps it, since the vehicle does not
    /// turn, the gyro's bias is being learnt, and rest says nothing of the magnetometer's
    /// calibration: on the flight family's ground starts a Table 1 magnetometer's 400 nT offset,
    /// a degree of heading, was followed within seconds at the rest's time constant, and by half
    /// a degree in 3 minutes of idle at the flight's 300 s; `true` in the hand-held set, where
    /// BROAD's mean is 3.09 deg with it and 3.92 without).
    pub heading_at_rest: bool,
    /// Time constant of the bias estimate at rest (low-pass of the interval's mean gyro), s
    /// (default 60; 2 in the consumer set, 4 in the hand-held set). An engine's vibration aliased
    /// into the gyro readings leaves a 2 s estimate a few hundredths of a degree per second off,
    /// which a Table 1 gyro's heading then carries into the flight (the flight family's ground
    /// starts, `configs/sweeps/family.md`). Judged on the interval's mean, a slow or
    /// back-and-forth motion of a hand-held sensor can pass for rest for a correction or two: the
    /// estimate then takes in the motion's rate as bias, at 4 s half as much of it as at 2 s,
    /// while a still sensor's bias is still learnt in about 12 s (BROAD's mean 3.20 deg against
    /// 3.38 at 2 s, `configs/sweeps/pi-slerp-hand-held-rest.md`; with `bias_holdback_s`, which
    /// discards what a rest's last seconds learnt, 3.09 against 3.08).
    pub bias_tau_s: f64,
    /// Largest airspeed at rest, m/s (default 5: a pitot at rest reads a few m/s of offset and
    /// noise, even negative ones, and a small aircraft lifts off at 10-15 m/s). A sample whose
    /// airspeed is above it is never at rest, whatever the gyro and accelerometer say.
    pub max_airspeed_m_s: f64,
    /// How much of the bias learnt just before a rest ends is discarded, s (default 2; 0: none).
    /// A vehicle starts to move more slowly than the rest conditions see (the creep at the end of
    /// a taxi turn, a take-off roll's first seconds, a hand lifting a sensor), and the bias
    /// estimate takes that motion in: when the rest ends the estimate goes back to its value
    /// between `bias_holdback_s` and twice that before the end (`rest_holdback.rs`). Larger:
    /// more of a slow start discarded, more of a short rest's learning lost. On the flight
    /// family's trainer circuit (Table 1, from the true attitude) 0.475 -> 0.316 deg total,
    /// BROAD's mean (hand-held set) 3.20 -> 3.09 deg (`configs/sweeps/family.md`).
    pub bias_holdback_s: f64,
    /// Whether rest needs an airspeed reading below `max_airspeed_m_s` (default `true`, the
    /// fixed-wing set: without an airspeed the vehicle may be cruising, so no rest is declared;
    /// `false` in [`PiSlerpParams::hand_held`]: a sample without an airspeed is judged by the gyro
    /// and accelerometer alone). A non-finite airspeed counts as none.
    pub needs_airspeed: bool,
}

impl RestDetection {
    /// The quick rest: `tau_s` 0.5 s, `bias_tau_s` 2 s (a consumer gyro's bias of a degree per
    /// second is learnt within seconds; the values of the consumer set and the coarse-gyro
    /// switch), otherwise the defaults. The hand-held set takes it with `bias_tau_s` 4 s.
    pub fn quick() -> Self {
        Self { tau_s: 0.5, bias_tau_s: 2.0, ..Self::default() }
    }
}

impl Default for RestDetection {
    fn default() -> Self {
        Self {
            max_gyro_deg_s: 2.0,
            max_acc_error_m_s2: 0.5,
            max_acc_change_m_s2: 0.8,
            min_duration_s: 1.5,
            tau_s: 10.0,
            heading_at_rest: false,
            bias_tau_s: 60.0,
            max_airspeed_m_s: 5.0,
            bias_holdback_s: 2.0,
            needs_airspeed: true,
        }
    }
}

/// Parameters of the PI-SLERP filter. [`Default`] is the improved filter; [`PiSlerpParams::paper`]
/// the paper-faithful one. All in physical units, independent of the sample rate except the
/// paper's [`Gains::PerSample`].
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize), serde(deny_unknown_fields))]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PiSlerpParams {
    /// Gains (default: time constants, `tau_s` 300 s, `bias_tau_s` 600 s, with the rate-dependent
    /// speed-up of `rate_gain_ref_deg_s`: chosen on the tuning half of the flight family's
    /// Table 1 flights, `configs/sweeps/family.md`, for the paper's sensor class; the hand-held
    /// set keeps 150 s and 300 s, chosen on BROAD; a consumer-grade gyro with tenths of a degree
    /// per second of bias and percent scale errors wants 30 s, [`PiSlerpParams::consumer`]).
    pub gains: Gains,
    /// Construction order of the accelerometer/magnetometer attitude (default: gravity first).
    pub construction: Construction,
    /// Centripetal correction model (default: flow angles when known, else body x; paper: body x).
    pub centripetal: CentripetalModel,
    /// Time constant of the angle-of-attack estimate used by the centripetal correction when the
    /// samples carry no flow angles, s (default 30; paper: none, the airspeed along body x).
    /// See `air_motion.rs`: a gradient step on the accelerometer residual during rotations.
    pub alpha_estimation_tau_s: Option<f64>,
    /// Time constant of the low-pass whose derivative is the airspeed's rate, s (default 1;
    /// paper: none). The rate times the air velocity's direction is removed from the
    /// accelerometer with the centripetal term (the acceleration of a speed change).
    pub airspeed_rate_tau_s: Option<f64>,
    /// Gyro propagation (default: exact; paper: small rotations).
    pub gyro_step: GyroStep,
    /// Accelerometer gate, lower bound of the corrected norm, in g (default 0.8, the paper's). With
    /// `acc_lowpass_tau_s` set, the gate judges the low-passed vector, not each reading.
    pub acc_gate_min_g: f64,
    /// Accelerometer gate, upper bound, in g (default 1.2, the paper's).
    pub acc_gate_max_g: f64,
    /// Magnetometer gate (default: on, [`MagGate::default`]; paper: none).
    pub mag_gate: Option<MagGate>,
    /// Rest detection (default: on, [`RestDetection::default`]; paper: none).
    pub rest: Option<RestDetection>,
    /// Online hard-iron estimation, a sphere fit of the magnetometer readings
    /// ([`HardIron`]; default: on, [`HardIron::default`]; paper: none). Its offset is subtracted
    /// from every reading once the readings have spread enough to determine it.
    pub hard_iron: Option<HardIron>,
    /// Low-pass time constant of the corrected accelerometer in the earth frame, s (default 4,
    /// from the sweep in `configs/sweeps/pi-slerp-rate-gain.md`; paper: none). Each corrected reading is rotated to the earth frame with the predicted
    /// attitude, low-passed there (so the filter's own rotation does not smear it, as VQF does)
    /// and rotated back. It removes the accelerations of turbulence and of the short-period and
    /// Dutch-roll motions, which the centripetal model cannot know and which are large next to
    /// gravity, before the nonlinear construction of the accelerometer/magnetometer attitude.
    pub acc_lowpass_tau_s: Option<f64>,
    /// Accelerometer-bias estimation time constant, s (default 800, from the flight family,
    /// `configs/sweeps/family.md`; 200 in the hand-held set, from
    /// `configs/sweeps/pi-slerp-defaults.md`, and in the coarse-gyro gains; paper: none). In level
    /// flight a bias cannot be told from tilt, so the estimate takes part of every tilt error
    /// that outlasts its time constant. With Table 1's accelerometer (a bias of 0.002 m/s^2,
    /// 0.01 deg of tilt, not worth learning) 200 s left three times the pitch error on the
    /// family's loiters (0.34 against 0.12 deg on `loiter-saocarlos`). The filter
    /// keeps a body-frame accelerometer bias estimate, subtracted from every reading, and moves it
    /// towards the residual between the (low-passed, corrected) accelerometer and the gravity the
    /// predicted attitude expects. A body-fixed bias is told apart from a tilt error by the
    /// vehicle's rotations (in straight flight the two are indistinguishable and the estimate
    /// holds). The estimate is limited to 1 m/s^2.
    pub acc_bias_tau_s: Option<f64>,
    /// Rotation rate at which the correction runs twice as fast, deg/s (default 10, from the
    /// flight family, `configs/sweeps/family.md`; 20 in the hand-held and consumer sets, from
    /// `configs/sweeps/pi-slerp-rate-gain.md`; paper: none, the gain does not depend on the
    /// motion). The proportional fraction of each
    /// step is `kp (1 + |omega| / rate_gain_ref)`: the gyro's scale-factor and misalignment errors
    /// grow the attitude error in proportion to the rotation rate, so the correction that keeps
    /// up with them must too, while in slow flight the long `tau_s` averages out the
    /// accelerations the centripetal model cannot know (turbulence).
    pub rate_gain_ref_deg_s: Option<f64>,
    /// Persistent error at which the correction runs twice as fast, deg (default 2, from the
    /// sweep in `configs/sweeps/pi-slerp-adaptive-gain.md` and the flight family,
    /// `configs/sweeps/family.md`: without it the fixed-wing set does slightly better with Table 1
    /// sensors, worst tuning flight 1.05 against 1.17 deg, but runs to 100 deg and more with
    /// consumer sensors, where a gyro's errors outrun the 300 s loop; paper: none). The loop runs
    /// `1 + (|e_lp| / error_gain_ref)^2` times faster, `e_lp` the error low-passed with
    /// `error_gain_tau_s` (`adaptive_gain.rs`): a gyro whose errors outrun the slow correction
    /// makes the filter faster; turbulence, whose errors average out, does not.
    pub error_gain_ref_deg: Option<f64>,
    /// Low-pass time constant of the error that `error_gain_ref_deg` judges, s (default 30).
    pub error_gain_tau_s: f64,
    /// Without the centripetal correction (no airspeed in the sample), the error-dependent
    /// speed-up acts only below this rotation rate, deg/s (default 5; from the sweep in
    /// `configs/sweeps/pi-slerp-adaptive-gain.md`). In a turn whose acceleration the filter cannot
    /// remove the accelerometer's attitude is persistently tilted, and speeding up would follow it.
    /// Infinity: at any rate.
    pub error_gain_max_rate_deg_s: f64,
    /// Speed-up of the correction at the filter's start, times (default: none; the consumer set:
    /// 3; hand-held and paper sets: none). The loop runs this many times faster at the first
    /// correction, and the factor falls linearly to 1 over `start_speed_up_s`: both time
    /// constants shrink alike (`kp` times the factor, the integral's gain times its square, as
    /// the error speed-up does, `adaptive_gain.rs`), so the loop's damping is kept, and the
    /// product with the other speed-ups is clamped at the sampled loop's stability limit. At the
    /// start the gyro's bias is unknown; a consumer gyro's tenths of a degree per second tilt
    /// the attitude by degrees before the 60 s integral has learnt them, and at a high dip a
    /// degree of tilt turns the magnetometer's heading by `tan(dip)` degrees. On the flight
    /// family's consumer flights, 3 over 60 s (with a 20 s `heading_tau_s`) improved the consumer
    /// set's medians on both halves with no consumer flight worse; with Table 1 sensors it is not
    /// used (in the fixed-wing set it more than doubled the worst Table 1 check flight: a bias
    /// learnt from turbulence; figures: `configs/sweeps/family.md`). Must be >= 1.
    pub start_speed_up: Option<f64>,
    /// Time over which `start_speed_up` falls to 1, s (default 60; counted at corrections, rest
    /// included).
    pub start_speed_up_s: f64,
    /// Magnetometer-bias estimation time constant, s (default 60, from the sweep in
    /// `configs/sweeps/pi-slerp-adaptive-gain.md`; paper: none). The filter keeps a body-frame
    /// magnetometer offset estimate, subtracted from every reading, and moves it towards the
    /// residual between the reading and the reference field the predicted attitude expects
    /// (see `mag_bias.rs`); only when the samples carry a reference field. It takes out what the
    /// hard-iron sphere fit leaves (a fit needs readings spread over a sphere; level flight gives
    /// a circle).
    pub mag_bias_tau_s: Option<f64>,
    /// Heading turn over which the magnetometer-bias loop learns the part of the residual that
    /// a heading error also makes, deg (default: none, that part learns with `mag_bias_tau_s`
    /// like the rest; the consumer set and the coarse-gyro switch: 720; paper: none). A heading error moves the reading along one body direction,
    /// `R^T (down x m_ref)`; in straight flight a body-fixed offset along it cannot be told from
    /// that error, and the loop at `mag_bias_tau_s` takes the attitude's error for offset. With
    /// this set, that component of the residual enters with the fraction `x / (1 + x)`,
    /// `x = |heading turned| / mag_bias_turn_deg`, so it is learnt per degree turned (and held in
    /// straight flight); the two other components keep `mag_bias_tau_s` (`mag_bias.rs`).
    pub mag_bias_turn_deg: Option<f64>,
    /// Whether the magnetometer-bias loop starts at the offset that makes its first reading agree
    /// with the filter's attitude (default: false; the consumer set: true; paper: false). The
    /// first reading `m` with a reference gives `b = m - R^T m_ref` (limited like the loop's
    /// estimate): with a given start attitude (`Initialisation::Given`) that is the whole
    /// offset, the part along the heading-error direction included, which straight flight
    /// cannot reveal later (`mag_bias.rs`); from a first-sample start the heading came from the
    /// magnetometer and the estimate takes only what the heading did not absorb. A wrong given
    /// attitude is taken as offset, to be unlearnt in turns.
    pub mag_bias_from_start: bool,
    /// The magnetometer calibration (default: on, [`MagCalibration::default`]; the hand-held,
    /// consumer and paper sets and the coarse-gyro switch: none): a least-squares fit of the
    /// reading's scale, soft-iron and misalignment errors and offset against the reference
    /// field, which replaces the bias loop's offset `start_s` after the first reading
    /// (`mag_calibration.rs`). Only when the samples carry a reference field.
    pub mag_calibration: Option<MagCalibration>,
    /// The heading's trust in a given start attitude (default: on, [`HeadingTrust::default`];
    /// the hand-held, consumer and paper sets and the coarse-gyro switch: none): from a given
    /// start (`Initialisation::Given`) the heading correction is scaled by
    /// `sigma^2 / (sigma^2 + m^2)`, `sigma` how far the gyro's heading can have drifted since
    /// the start and `m` the magnetometer heading's lasting error (`heading_trust.rs`).
    pub heading_trust: Option<HeadingTrust>,
    /// Heading correction time constant, s (default: none, the heading corrects with `tau_s` like
    /// the tilt; paper: none). The correction's earth-frame error is split into its tilt part
    /// (about the horizontal axes, from the accelerometer) and its heading part (about the
    /// vertical, from the magnetometer); with this set the heading part corrects with this time
    /// constant instead of `tau_s` (and its integral with `bias_tau_s` scaled alike, so the
    /// heading loop has the tilt loop's damping). A gyro whose heading drift is slower than the
    /// magnetometer's calibration errors (hard and soft iron left by the calibration: a 400 nT
    /// offset is a degree of heading under a 20 uT horizontal field) wants a longer heading time
    /// constant than its tilt's, as VQF separates `tauAcc` and `tauMag`. The rate- and
    /// error-dependent speed-ups scale both parts alike; at rest both correct with the rest's.
    pub heading_tau_s: Option<f64>,
    /// Largest bias correction, deg/s (default 5; paper: none). Anti-windup: the integral cannot
    /// run away during a long magnetic disturbance.
    pub max_bias_deg_s: Option<f64>,
    /// Largest time step integrated, s (default 0.5): a longer gap is bounded and flagged.
    pub max_dt_s: f64,
    /// Gravity, m/s^2 (default 9.80665): the unit `g` of the accelerometer gate.
    pub gravity_m_s2: f64,
    /// Longest time between two accelerometer/magnetometer corrections, s, in [0, 1] (default 0.3,
    /// with `correction_max_rotation_deg` 2, from the sweep in
    /// `configs/sweeps/pi-slerp-correction-rotation.md`; 0: a correction at every sample, the
    /// paper's filter). Every sample propagates the attitude with the gyro and the
    /// integral's bias correction (eqs. 5, 28); the rest of the step (centripetal correction,
    /// gates, low-pass, the accelerometer/magnetometer attitude, error, integral, SLERP, the
    /// accelerometer-bias and angle-of-attack estimates, the magnetometer gate, the hard-iron fit,
    /// rest detection) runs at the first sample with a usable accelerometer once this interval has
    /// elapsed (within half a sample, so 0.3 s at 60 Hz is every 18th sample) or the gyro has turned
    /// by `correction_max_rotation_deg`, on the interval's
    /// mean accelerometer, gyro and magnetometer readings (an anti-aliasing box-car, turned to the
    /// sample's body frame; the airspeed of the sample itself), with every gain computed for the time elapsed since the last correction (at
    /// most `max(correction_interval_s, dt)`: the time of an accelerometer outage adds no gain,
    /// as it adds none at every-sample correction). Time-constant gains are then
    /// `1 - exp(-elapsed/tau)` and rate gains `elapsed/(tau tau_b)`, so the behaviour in seconds
    /// does not depend on the interval, only the sampling of the corrections does. Rest detection
    /// still judges every sample's readings (its timer advances at corrections). With the
    /// paper's [`Gains::PerSample`] `kp` and `ki` become gains per correction. Samples between
    /// corrections report `Status::correction_skipped`. Why: the correction is 5-10 times the cost
    /// of the gyro step, and the attitude errors it removes (gyro bias, noise walk) grow over
    /// seconds, not samples.
    pub correction_interval_s: f64,
    /// Largest rotation between two corrections, deg (default 2, from the sweep in
    /// `configs/sweeps/pi-slerp-correction-rotation.md`; infinity: the interval
    /// alone decides). A correction is also due, before `correction_interval_s` has elapsed, once
    /// the gyro readings summed since the last correction, times the sample interval, make a
    /// rotation vector longer than this: the interval's mean accelerometer stands for gravity at
    /// the interval's middle only to first order in that rotation (`interval_readings` in
    /// `mod.rs`), so a fast rotation corrects more often and a slow one no more than the interval
    /// asks. (The sum holds the samples with a usable accelerometer; it is a trigger, not a
    /// measurement.) No effect at `correction_interval_s == 0`.
    pub correction_max_rotation_deg: f64,
    /// The coarse-gyro switch (default: on, [`CoarseGyro::default`]; the hand-held, consumer and
    /// paper sets: none): once the bias estimate shows a consumer-grade gyro, the correction
    /// takes the consumer set's gains.
    pub coarse_gyro: Option<CoarseGyro>,
}

impl Default for PiSlerpParams {
    fn default() -> Self {
        Self {
            gains: Gains::TimeConstants { tau_s: 300.0, bias_tau_s: 600.0 },
            construction: Construction::GravityFirst,
            centripetal: CentripetalModel::FlowAngles,
            alpha_estimation_tau_s: Some(30.0),
            airspeed_rate_tau_s: Some(1.0),
            gyro_step: GyroStep::Exact,
            acc_gate_min_g: 0.8,
            acc_gate_max_g: 1.2,
            mag_gate: Some(MagGate::default()),
            rest: Some(RestDetection::default()),
            hard_iron: Some(HardIron::default()),
            max_bias_deg_s: Some(5.0),
            heading_tau_s: None,
            rate_gain_ref_deg_s: Some(10.0),
            error_gain_ref_deg: Some(2.0),
            error_gain_tau_s: 30.0,
            error_gain_max_rate_deg_s: 5.0,
            start_speed_up: None,
            start_speed_up_s: 60.0,
            mag_bias_tau_s: Some(60.0),
            mag_bias_turn_deg: None,
            mag_bias_from_start: false,
            mag_calibration: Some(MagCalibration::default()),
            heading_trust: Some(HeadingTrust::default()),
            acc_lowpass_tau_s: Some(4.0),
            acc_bias_tau_s: Some(800.0),
            max_dt_s: 0.5,
            gravity_m_s2: STANDARD_GRAVITY_M_S2,
            correction_interval_s: 0.3,
            correction_max_rotation_deg: 2.0,
            coarse_gyro: Some(CoarseGyro::default()),
        }
    }
}

impl PiSlerpParams {
    /// The fixed-wing set, the same as [`Default`]: rest detection needs an airspeed below
    /// [`RestDetection::max_airspeed_m_s`], so a stream without an airspeed never rests.
    pub fn fixed_wing() -> Self {
        Self::default()
    }

    /// The hand-held set (a sensor carried, or on a desk or a ground vehicle without a pitot):
    /// `tau_s` 150 s, `bias_tau_s` 300 s, the rate gain at 20 deg/s and the error gain at 2 deg
    /// (the defaults before the flight family), otherwise the defaults, with rest detected from
    /// the gyro and accelerometer alone when a sample has no airspeed
    /// ([`RestDetection::needs_airspeed`] `false`), the heading corrected at rest, and the quick
    /// rest with a 4 s bias estimate ([`RestDetection::bias_tau_s`]). Chosen with BROAD's trials
    /// (`configs/sweeps/broad-race.md`, `configs/sweeps/pi-slerp-hand-held-rest.md`). On a
    /// fixed-wing stream without an airspeed it declares rest in calm, straight cruise and learns
    /// the slow turn rate there as gyro bias: use the fixed-wing set there.
    pub fn hand_held() -> Self {
        Self {
            gains: Gains::TimeConstants { tau_s: 150.0, bias_tau_s: 300.0 },
            rate_gain_ref_deg_s: Some(20.0),
            error_gain_ref_deg: Some(2.0),
            rest: Some(RestDetection {
                needs_airspeed: false,
                heading_at_rest: true,
                bias_tau_s: 4.0,
                // A hand-held sensor's slow tilts are what its rest learns from (BROAD's mean 3.20
                // deg without the check, 3.27-3.60 with 1-0.2 m/s^2, before the hold-back).
                max_acc_change_m_s2: f64::INFINITY,
                ..RestDetection::quick()
            }),
            acc_bias_tau_s: Some(200.0),
            mag_calibration: None,
            heading_trust: None,
            coarse_gyro: None,
            ..Self::default()
        }
    }

    /// The consumer-sensor set: the fixed-wing set with a correction time constant of 30 s, an
    /// integral of 60 s, the rate gain at 20 deg/s and the error gain at 2 deg, the quick rest
    /// (0.5 s, 2 s) and the accelerometer bias at 200 s (the gains of [`CoarseGyro::default`]
    /// from the first sample, without the switch), a heading time constant of 20 s
    /// ([`heading_tau_s`](Self::heading_tau_s); the switch's is 10) and the loop 3 times faster
    /// at the start, falling to its own speed over 60 s
    /// ([`start_speed_up`](Self::start_speed_up));
    /// for a consumer 9-axis part after a rough calibration (gyro bias of tenths of a degree per
    /// second, percent scale errors, a hard iron of thousands of nT). Chosen on the tuning half of
    /// the flight family's consumer flights (`configs/sweeps/family.md`): with these sensors the
    /// default's 150 s lets the gyro's errors grow for too long, and the gyro's heading drifts
    /// faster than its tilt is disturbed; with Table 1 sensors this set follows the
    /// magnetometer's and accelerometer's errors instead.
    pub fn consumer() -> Self {
        Self {
            heading_tau_s: Some(20.0),
            start_speed_up: Some(3.0),
            start_speed_up_s: 60.0,
            ..CoarseGyro::default().applied_to(&Self::fixed_wing())
        }
    }

    /// The paper's filter, every improvement off: per-sample gains `kp`, `ki`, field-first
    /// construction, centripetal correction along body x, small-rotation gyro step, the 0.8-1.2 g
    /// gate, no magnetometer gate, no rest detection, no bias limit, a correction at every sample.
    pub fn paper(kp: f64, ki: f64) -> Self {
        Self {
            gains: Gains::PerSample { kp, ki },
            construction: Construction::FieldFirst,
            centripetal: CentripetalModel::BodyX,
            alpha_estimation_tau_s: None,
            airspeed_rate_tau_s: None,
            gyro_step: GyroStep::SmallRotations,
            mag_gate: None,
            rest: None,
            hard_iron: None,
            acc_lowpass_tau_s: None,
            acc_bias_tau_s: None,
            max_bias_deg_s: None,
            heading_tau_s: None,
            rate_gain_ref_deg_s: None,
            error_gain_ref_deg: None,
            mag_bias_tau_s: None,
            mag_bias_turn_deg: None,
            mag_calibration: None,
            heading_trust: None,
            correction_interval_s: 0.0,
            correction_max_rotation_deg: f64::INFINITY,
            coarse_gyro: None,
            ..Self::default()
        }
    }

    /// Checks the gain speed-ups' parameters (rate, persistent error, start); `Err` names the
    /// first invalid one.
    fn validate_speed_ups(&self) -> Result<(), ConfigError> {
        if let Some(w) = self.rate_gain_ref_deg_s {
            positive("rate_gain_ref_deg_s", w)?;
        }
        if let Some(e) = self.error_gain_ref_deg {
            positive("error_gain_ref_deg", e)?;
        }
        positive("error_gain_tau_s", self.error_gain_tau_s)?;
        if let Some(f) = self.start_speed_up {
            in_range("start_speed_up", f, 1.0, f64::MAX, "a finite factor >= 1")?;
        }
        positive("start_speed_up_s", self.start_speed_up_s)?;
        // Infinity is allowed: the speed-up at any rotation rate (also without the centripetal
        // correction).
        if !(self.error_gain_max_rate_deg_s >= 0.0) {
            return Err(ConfigError {
                name: "error_gain_max_rate_deg_s",
                expected: "a value >= 0 (inf: any rate)",
                got: self.error_gain_max_rate_deg_s,
            });
        }
        Ok(())
    }

    /// Checks every parameter; `Err` names the first invalid one.
    pub fn validate(&self) -> Result<(), ConfigError> {
        self.gains.validate()?;
        positive("acc_gate_min_g", self.acc_gate_min_g)?;
        positive("acc_gate_max_g", self.acc_gate_max_g)?;
        if self.acc_gate_max_g < self.acc_gate_min_g {
            return Err(ConfigError {
                name: "acc_gate_max_g",
                expected: "a bound >= acc_gate_min_g",
                got: self.acc_gate_max_g,
            });
        }
        if let Some(g) = self.mag_gate {
            g.validate()?;
        }
        if let Some(r) = self.rest {
            r.validate()?;
        }
        if let Some(t) = self.alpha_estimation_tau_s {
            positive("alpha_estimation_tau_s", t)?;
        }
        if let Some(t) = self.airspeed_rate_tau_s {
            positive("airspeed_rate_tau_s", t)?;
        }
        if let Some(h) = self.hard_iron {
            h.validate()?;
        }
        if let Some(t) = self.acc_lowpass_tau_s {
            positive("acc_lowpass_tau_s", t)?;
        }
        if let Some(t) = self.acc_bias_tau_s {
            positive("acc_bias_tau_s", t)?;
        }
        if let Some(b) = self.max_bias_deg_s {
            positive("max_bias_deg_s", b)?;
        }
        if let Some(t) = self.mag_bias_tau_s {
            positive("mag_bias_tau_s", t)?;
        }
        if let Some(t) = self.mag_bias_turn_deg {
            positive("mag_bias_turn_deg", t)?;
        }
        if let Some(c) = &self.mag_calibration {
            c.validate()?;
        }
        if let Some(t) = &self.heading_trust {
            t.validate()?;
        }
        if let Some(t) = self.heading_tau_s {
            positive("heading_tau_s", t)?;
        }
        self.validate_speed_ups()?;
        if let Some(c) = self.coarse_gyro {
            c.validate(self)?;
        }
        positive("max_dt_s", self.max_dt_s)?;
        positive("gravity_m_s2", self.gravity_m_s2)?;
        in_range("correction_interval_s", self.correction_interval_s, 0.0, 1.0, "an interval in [0, 1] s")?;
        // Infinity is allowed: no rotation trigger.
        if !(self.correction_max_rotation_deg > 0.0) {
            return Err(ConfigError {
                name: "correction_max_rotation_deg",
                expected: "a value > 0 (inf: no rotation trigger)",
                got: self.correction_max_rotation_deg,
            });
        }
        Ok(())
    }
}

impl Gains {
    /// Checks the gains and their stability condition; `Err` names the parameter.
    fn validate(&self) -> Result<(), ConfigError> {
        match *self {
            Gains::PerSample { kp, ki } => {
                in_range("kp", kp, 0.0, 1.0, "a SLERP fraction in [0, 1]")?;
                in_range("ki", ki, 0.0, 0.999, "an integral gain in [0, 1)")?;
                // The loop's stability condition (see `stability` below) per sample: `ki` is
                // `dt^2 / (tau tau_b)` and `kp` about `dt / tau`, so `tau_b >= tau` is
                // `ki <= kp^2`.
                if ki > kp * kp * (1.0 + 1e-9) {
                    return Err(ConfigError {
                        name: "ki",
                        expected: "ki <= kp^2 (kp and ki together: an integral faster than the proportional loop it sits in makes the loop ring and run away)",
                        got: ki,
                    });
                }
            }
            Gains::TimeConstants { tau_s, bias_tau_s } => {
                positive("tau_s", tau_s)?;
                // Stability: `bias_tau_s >= tau_s` (NaN fails too; infinity: no integral).
                if !(bias_tau_s >= tau_s) {
                    return Err(ConfigError {
                        name: "bias_tau_s",
                        expected: "bias_tau_s >= tau_s (tau_s and bias_tau_s together: an integral faster than the proportional loop it sits in makes the loop ring and run away; inf: no bias)",
                        got: bias_tau_s,
                    });
                }
            }
        }
        Ok(())
    }
}

impl MagGate {
    /// Checks the gate's bounds; `Err` names the parameter.
    fn validate(&self) -> Result<(), ConfigError> {
        positive("mag_gate.max_norm_error", self.max_norm_error)?;
        positive("mag_gate.max_dip_error_deg", self.max_dip_error_deg)?;
        if !(self.max_rejection_s > 0.0) {
            return Err(ConfigError {
                name: "mag_gate.max_rejection_s",
                expected: "a value > 0 (inf: never)",
                got: self.max_rejection_s,
            });
        }
        Ok(())
    }
}

impl RestDetection {
    /// Checks the rest conditions and gains; `Err` names the parameter.
    fn validate(&self) -> Result<(), ConfigError> {
        positive("rest.max_gyro_deg_s", self.max_gyro_deg_s)?;
        positive("rest.max_acc_error_m_s2", self.max_acc_error_m_s2)?;
        // Infinity is allowed: no check of the change.
        if !(self.max_acc_change_m_s2 > 0.0) {
            return Err(ConfigError {
                name: "rest.max_acc_change_m_s2",
                expected: "a value > 0 (inf: no check)",
                got: self.max_acc_change_m_s2,
            });
        }
        non_negative("rest.min_duration_s", self.min_duration_s)?;
        positive("rest.tau_s", self.tau_s)?;
        positive("rest.bias_tau_s", self.bias_tau_s)?;
        non_negative("rest.bias_holdback_s", self.bias_holdback_s)?;
        // Infinity is allowed: any airspeed (rest from the gyro and accelerometer alone).
        if !(self.max_airspeed_m_s >= 0.0) {
            return Err(ConfigError {
                name: "rest.max_airspeed_m_s",
                expected: "a value >= 0 (inf: any airspeed)",
                got: self.max_airspeed_m_s,
            });
        }
        Ok(())
    }
}

/// Per-correction coefficients, computed once from the parameters and the time a correction
/// covers (the sample interval, or the time since the last correction with
/// `correction_interval_s`), and again only when that time changes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Coefficients<R> {
    /// The time these were computed for, s.
    pub dt_s: R,
    /// SLERP fraction of a normal step.
    pub kp: R,
    /// Bias-rate increment per rad of error, 1/s (`ki/dt` or `dt/(tau tau_b)`).
    pub k_bias: R,
    /// SLERP fraction at rest.
    pub kp_rest: R,
    /// Fraction of the way the bias estimate moves towards `-gyro` each step at rest.
    pub k_bias_rest: R,
    /// Step fraction of the earth-frame accelerometer low-pass (1: no filtering).
    pub k_acc_lowpass: R,
    /// Step fraction of the accelerometer-bias estimate (0: off).
    pub k_acc_bias: R,
    /// Step fraction of the angle-of-attack estimate (0: off).
    pub k_alpha: R,
    /// Step fraction of the airspeed low-pass, and its time constant, s (`None`: no rate).
    pub airspeed_rate: Option<(R, R)>,
    /// Step fraction of the hard-iron fit's averages per fit sample (0: off).
    pub k_hard_iron: R,
    /// Squared gate bounds on the corrected accelerometer, (m/s^2)^2.
    pub acc_min2: R,
    /// See `acc_min2`.
    pub acc_max2: R,
    /// `cos` of the magnetometer gate's largest dip error (capped at pi, so that any larger bound
    /// accepts every dip); 1 without a gate (unused then).
    pub cos_max_dip_error: R,
    /// Bounds on `(|m| / |m_ref|)^2` of the magnetometer gate: `(1 -+ max_norm_error)^2` (the
    /// lower one 0 for a tolerance of 1 or more), so the norm test needs no square root.
    pub mag_norm_ratio2: (R, R),
    /// Whether the magnetometer gate is on.
    pub mag_gate_on: bool,
    /// Rest detection's coefficients.
    pub rest: super::rest::RestCoefficients<R>,
    /// The gate's longest continuous rejection, s (infinity: never give up).
    pub mag_max_rejection_s: R,
    /// Gravity, m/s^2.
    pub gravity_m_s2: R,
    /// Largest step integrated, s.
    pub max_dt_s: R,
    /// Largest bias correction, rad/s (infinity without a limit).
    pub max_bias_rad_s: R,
    /// `1 / rate_gain_ref`, s/rad (0: off).
    pub inv_rate_gain_ref_s: R,
    /// `(1 / error_gain_ref` in 1/rad, the error low-pass's step fraction); `None`: off.
    pub error_gain: Option<(R, R)>,
    /// `(start_speed_up - 1, start_speed_up_s)`; `None`: off.
    pub start_speed_up: Option<(R, R)>,
    /// `tau_s / heading_tau_s`: the heading part's fraction of the tilt's (1: the same; the
    /// integral's is its square).
    pub heading_ratio: R,
    /// Largest speed-up of the error gain, `tau / dt` for these coefficients' `dt` (the loop's
    /// discrete stability, [`Gains::TimeConstants`]); infinity for per-sample gains.
    pub max_speed_up: R,
    /// `error_gain_max_rate_deg_s` squared, (rad/s)^2.
    pub error_gain_max_rate2: R,
    /// Step fraction of the magnetometer-bias loop (`None`: off).
    pub k_mag_bias: Option<R>,
    /// `1 / mag_bias_turn_deg` in 1/rad (`None`: the heading-ambiguous part learns with
    /// `k_mag_bias` too).
    pub inv_mag_bias_turn_rad: Option<R>,
    /// The magnetometer calibration's coefficients (`None`: none).
    pub mag_calibration: Option<super::mag_calibration::MagCalibrationCoefficients<R>>,
    /// The heading trust's coefficients (`None`: none).
    pub heading_trust: Option<super::heading_trust::HeadingTrustCoefficients<R>>,
    /// Time between corrections, s (`correction_interval_s`).
    pub correction_interval_s: R,
    /// `correction_max_rotation_deg` in rad, squared (infinity: off).
    pub correction_max_rotation2: R,
    /// `correction_interval_s == 0`: every sample takes the full step, whatever its
    /// accelerometer (the step of the paper's filter, bit for bit).
    pub correct_every_sample: bool,
}

/// `1 - exp(-dt/tau)`: the step fraction of a first-order low-pass with time constant `tau`.
pub(super) fn low_pass_fraction(dt_s: f64, tau_s: f64) -> f64 {
    -crate::math::exp_m1(-dt_s / tau_s)
}

impl<R: Real> Coefficients<R> {
    pub(crate) fn new(p: &PiSlerpParams, dt_s: f64) -> Self {
        let (kp, k_bias) = match p.gains {
            Gains::PerSample { kp, ki } => (kp, ki / dt_s),
            Gains::TimeConstants { tau_s, bias_tau_s } => {
                (low_pass_fraction(dt_s, tau_s), dt_s / (tau_s * bias_tau_s))
            }
        };
        let (kp_rest, k_bias_rest) = match p.rest {
            Some(r) => (low_pass_fraction(dt_s, r.tau_s), low_pass_fraction(dt_s, r.bias_tau_s)),
            None => (kp, 0.0),
        };
        let g = p.gravity_m_s2;
        Self {
            dt_s: R::from_f64(dt_s),
            kp: R::from_f64(kp),
            k_bias: R::from_f64(k_bias),
            kp_rest: R::from_f64(kp_rest),
            k_bias_rest: R::from_f64(k_bias_rest),
            k_acc_lowpass: R::from_f64(p.acc_lowpass_tau_s.map_or(1.0, |t| low_pass_fraction(dt_s, t))),
            k_acc_bias: R::from_f64(p.acc_bias_tau_s.map_or(0.0, |t| low_pass_fraction(dt_s, t))),
            k_alpha: R::from_f64(p.alpha_estimation_tau_s.map_or(0.0, |t| low_pass_fraction(dt_s, t))),
            airspeed_rate: p
                .airspeed_rate_tau_s
                .map(|t| (R::from_f64(low_pass_fraction(dt_s, t)), R::from_f64(t))),
            k_hard_iron: R::from_f64(
                p.hard_iron.map_or(0.0, |h| low_pass_fraction(h.sample_interval_s, h.window_s)),
            ),
            acc_min2: R::from_f64((p.acc_gate_min_g * g) * (p.acc_gate_min_g * g)),
            acc_max2: R::from_f64((p.acc_gate_max_g * g) * (p.acc_gate_max_g * g)),
            cos_max_dip_error: R::from_f64(p.mag_gate.map_or(1.0, |m| {
                <f64 as Real>::cos(m.max_dip_error_deg.to_radians().min(core::f64::consts::PI))
            })),
            mag_norm_ratio2: p.mag_gate.map_or((R::ZERO, R::ZERO), |m| {
                let (lo, hi) = ((1.0 - m.max_norm_error).max(0.0), 1.0 + m.max_norm_error);
                (R::from_f64(lo * lo), R::from_f64(hi * hi))
            }),
            mag_gate_on: p.mag_gate.is_some(),
            rest: super::rest::RestCoefficients::new(p.rest, g, dt_s),
            mag_max_rejection_s: R::from_f64(p.mag_gate.map_or(f64::INFINITY, |m| m.max_rejection_s)),
            gravity_m_s2: R::from_f64(g),
            max_dt_s: R::from_f64(p.max_dt_s),
            k_mag_bias: p.mag_bias_tau_s.map(|t| R::from_f64(low_pass_fraction(dt_s, t))),
            inv_mag_bias_turn_rad: p.mag_bias_turn_deg.map(|t| R::from_f64(1.0 / t.to_radians())),
            mag_calibration: super::mag_calibration::MagCalibrationCoefficients::new(p, dt_s),
            heading_trust: super::heading_trust::HeadingTrustCoefficients::of(p, dt_s),
            error_gain_max_rate2: R::from_f64(
                p.error_gain_max_rate_deg_s.to_radians() * p.error_gain_max_rate_deg_s.to_radians(),
            ),
            error_gain: p.error_gain_ref_deg.map(|e| {
                (R::from_f64(1.0 / e.to_radians()), R::from_f64(low_pass_fraction(dt_s, p.error_gain_tau_s)))
            }),
            start_speed_up: p.start_speed_up.map(|f| (R::from_f64(f - 1.0), R::from_f64(p.start_speed_up_s))),
            heading_ratio: R::from_f64(match (p.gains, p.heading_tau_s) {
                (Gains::TimeConstants { tau_s, .. }, Some(h)) => tau_s / h,
                _ => 1.0,
            }),
            max_speed_up: R::from_f64(match p.gains {
                Gains::TimeConstants { tau_s, .. } => (tau_s / dt_s).max(1.0),
                Gains::PerSample { .. } => f64::INFINITY,
            }),
            inv_rate_gain_ref_s: R::from_f64(p.rate_gain_ref_deg_s.map_or(0.0, |w| 1.0 / w.to_radians())),
            max_bias_rad_s: R::from_f64(p.max_bias_deg_s.map_or(f64::INFINITY, f64::to_radians)),
            correction_interval_s: R::from_f64(p.correction_interval_s),
            correction_max_rotation2: R::from_f64(
                p.correction_max_rotation_deg.to_radians() * p.correction_max_rotation_deg.to_radians(),
            ),
            correct_every_sample: p.correction_interval_s == 0.0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::GyroStep;
    use glam::{Quat, Vec3};

    /// The step between corrections skips the renormalisation: the norm walks by rounding only.
    #[test]
    fn lean_steps_keep_the_norm() {
        let mut state = 0x9e37_79b9_7f4a_7c15_u64;
        let mut uniform = || {
            state = state.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
            (state >> 40) as f32 / (1u64 << 24) as f32 - 0.5
        };
        for step in [GyroStep::Exact, GyroStep::SmallRotations] {
            let mut q = Quat::from_rotation_z(0.7) * Quat::from_rotation_x(0.2);
            let mut worst = 0.0f32;
            for _ in 0..10_000 {
                // Up to 10 rad/s per axis at 100 Hz: 0.17 rad per step, inside the series range.
                let w = Vec3::new(uniform(), uniform(), uniform()) * 20.0;
                q = step.apply_between_corrections(q, w, 0.01);
                worst = worst.max((q.length() - 1.0).abs());
            }
            // Measured: 5.0e-6 (exact), 1.9e-5 (small rotations).
            assert!(worst < 4e-5, "{step:?}: norm off by {worst}");
        }
    }
}
