//! The PI-SLERP filter [`PiSlerp`] (its docs give the step with the paper's equation numbers),
//! its state [`PiSlerpState`] and its parameters [`PiSlerpParams`].

mod adaptive_gain;
mod air_motion;
mod coarse_gyro;
mod correction;
#[cfg(test)]
mod fast_path_tests;
mod hard_iron;
mod heading_trust;
mod mag_bias;
mod mag_calibration;
mod mag_gate;
mod params;
mod rest;
mod rest_holdback;
mod state;
#[cfg(test)]
mod state_tests;

pub use coarse_gyro::CoarseGyro;
pub use hard_iron::HardIron;
pub(crate) use hard_iron::HardIronState;
pub use heading_trust::HeadingTrust;
pub use mag_calibration::MagCalibration;
pub use params::{Construction, Gains, GyroStep, MagGate, PiSlerpParams, RestDetection};
pub use state::PiSlerpState;

use params::Coefficients;
use pislerp_quat::{Quaternion, Real, Vector3};

use crate::error::ConfigError;
use crate::estimator::{AttitudeEstimator, Initialisation};
use crate::init::start;
use crate::input::{Checked, check, usable};
use crate::sample::{Sample, Status};

/// The PI-SLERP attitude filter (`pi-slerp`).
///
/// The paper's PI-SLERP filter (sections 3-5) and its improvements, each a switch in
/// [`PiSlerpParams`].
///
/// One step, with the paper's equation numbers:
/// 1. **Propagation** (eq. 5): `q_pred = q * dq((omega + c) dt)`, `c` the integral's bias
///    correction (body frame, rad/s), `dq` the paper's successive small rotations or the exact
///    exponential map.
/// 2. **Centripetal correction** (eqs. 8, 15): `a' = a - omega x v`, `v = (V, 0, 0)` the airspeed
///    along the body x axis (or the flow-angle-aware velocity).
/// 3. **Gate**: `a'` is used only while `0.8 g <= |a'| <= 1.2 g` (improved: the earth-frame
///    low-pass of `a'` is gated instead, and the magnetometer is used only while its norm and dip
///    agree with the reference).
/// 4. **Accelerometer/magnetometer attitude** `q_am` (section 4.3, eqs. 9-19): field first then
///    gravity about it (paper), or gravity first (improved). Without a usable magnetometer:
///    `q_pred` tilted onto the accelerometer (heading kept).
/// 5. **Error** (eqs. 24-25): `q_e = conj(q_pred) q_am`, the error as a body-frame rotation vector
///    `e = log(q_e)`, its angle `|e| = 2 acos(|w_e|)`. (Eq. 24 writes the earth-frame error
///    `q_am conj(q_pred)`; it has the same angle, and the body-frame form is what the integral
///    needs, since a gyro bias lives in the body frame.)
/// 6. **Integral** (eqs. 26-28): the integral quaternion is rotated by `K_i` times the error each
///    step. Written as a rate, `c <- c + (K_i/dt) e`: the per-step integral rotation
///    `q_I = exp(c dt)` is then composed with the gyro increment in step 1.
/// 7. **SLERP** (eqs. 20-23, 29): `q = slerp(q_pred, q_am, K_p)`, evaluated as
///    `q_pred exp(K_p e)`, the same rotation (`slerp(a, b, t) = a (conj(a) b)^t`) without a
///    second trigonometric call. Improved (`adaptive_gain.rs`): the fraction grows with the
///    rotation rate, `K_p (1 + |omega| / rate_gain_ref)`, since the gyro's scale and
///    misalignment errors add attitude error in proportion to the rotation, and the whole loop
///    speeds up while the error persists (a gyro falling behind).
///
/// Before step 4 the improved filter also removes the magnetometer's hard iron (the sphere fit of
/// `hard_iron.rs` and the bias loop against the given reference of `mag_bias.rs`) and the
/// accelerometer's estimated bias.
///
/// ## Multi-rate correction (`correction_interval_s`, `correction_max_rotation_deg`)
/// Steps 2-7 and the estimators around them (accelerometer bias, angle of attack, magnetometer
/// gate, hard-iron fit, rest detection) run once per correction: at most `correction_interval_s`
/// apart (default 0.3 s; 0: every sample, the paper's filter, bit for bit the filter before this
/// option), and sooner once the gyro has turned by `correction_max_rotation_deg` (default 2 deg)
/// since the last one. Every sample takes step 1 (without renormalisation between corrections,
/// `GyroStep::apply_between_corrections`) and adds its accelerometer, gyro and magnetometer
/// readings to the interval's sums; the first sample with a usable accelerometer once a
/// correction is due corrects with the interval's mean readings (turned to its own body frame)
/// and with every gain computed for the elapsed time, so the filter's time constants keep their
/// meaning in seconds. Those samples report `Status::correction_skipped`. The usual step between
/// corrections takes a short path straight from the sample (`propagate_from_sample`, bit for
/// bit the checked path); it costs about an eighth of a correction step (benches/README.md).
/// Why the rotation trigger: the mean of the accelerometer stands for gravity at the interval's
/// middle only to first order in the interval's rotation, so a fixed long interval loses
/// accuracy in fast rotation (BROAD's fast trials), while slow flight needs no more than a few
/// corrections a second. The accuracy of each setting is measured in
/// `configs/sweeps/pi-slerp-correction-rotation.md` (and, for the interval alone, with the
/// magnetometer reading of the correction's sample instead of the mean,
/// `configs/sweeps/pi-slerp-correction-interval.md`).
///
/// ## How eqs. 28-29 are read
/// In the available text the PI law's equations are garbled. Read as written in the rest of the
/// paper, the proportional part is the SLERP fraction `t = K_p` of each step (a first-order
/// correction of noise, scale and misalignment effects towards `q_am`), and the integral part is
/// the accumulated rotation `q_I`, "rotated by K_i times the error each step" (eq. 27), that is
/// applied with every gyro step (eq. 28). This is the only reading in which the integral removes a
/// constant gyro bias: at steady state the error is zero on average and `q_I` is the rotation
/// `exp(-b dt)` that cancels the bias `b` each step (the crate's tests show a constant bias being
/// removed). A reading where the integral only increases the SLERP fraction would still leave a
/// steady error of `b dt / K_p` per step against a constant bias.
#[derive(Debug, Clone)]
pub struct PiSlerp<R: Real> {
    params: PiSlerpParams,
    coefficients: Coefficients<R>,
    initialisation: Initialisation<R::Quat>,
    state: PiSlerpState<R>,
    status: Status,
}

impl<R: Real> PiSlerp<R> {
    /// A filter for samples `nominal_dt_s` apart (s; coefficients are recomputed if a sample's
    /// interval differs). `Err` names the first invalid parameter.
    pub fn new(
        params: PiSlerpParams,
        nominal_dt_s: f64,
        initialisation: Initialisation<R::Quat>,
    ) -> Result<Self, ConfigError> {
        params.validate()?;
        crate::error::positive("nominal_dt_s", nominal_dt_s)?;
        let initialisation = crate::init::checked_initialisation(initialisation)?;
        let mut filter = Self {
            params,
            coefficients: Coefficients::new(&params, nominal_dt_s),
            initialisation,
            state: Self::initial_state(initialisation),
            status: Status::default(),
        };
        filter.status.initialising = !filter.state.initialised;
        Ok(filter)
    }

    fn initial_state(initialisation: Initialisation<R::Quat>) -> PiSlerpState<R> {
        let (attitude, initialised) = start(initialisation);
        PiSlerpState {
            attitude,
            bias_correction_rad_s: R::Vec3::ZERO,
            initialised,
            own_mag_ref_ned: None,
            rest_time_s: R::ZERO,
            rest_holdback: rest_holdback::RestHoldback::starting(R::Vec3::ZERO),
            rest_acc_lp_m_s2: R::Vec3::ZERO,
            rest_acc_start_m_s2: R::Vec3::ZERO,
            acc_lowpass_ned_m_s2: None,
            acc_bias_m_s2: R::Vec3::ZERO,
            mag_rejected_s: R::ZERO,
            mag_gate_ref_ned: None,
            hard_iron: None,
            alpha_rad: R::ZERO,
            alpha_sin_cos: (R::ZERO, R::ONE),
            airspeed_lp_m_s: None,
            gyr_lp_rad_s: R::Vec3::ZERO,
            gyr_roughness_rad2_s2: R::ZERO,
            mag_bias_nt: R::Vec3::ZERO,
            mag_bias_started: false,
            mag_bias_start_nt: None,
            mag_calibration: None,
            heading_trust_elapsed_s: R::ZERO,
            heading_turned_rad: R::ZERO,
            heading_trust_error_lp_ned_rad: R::Vec3::ZERO,
            error_lp_ned_rad: R::Vec3::ZERO,
            since_correction_s: R::ZERO,
            acc_sum_m_s2: R::Vec3::ZERO,
            gyr_sum_rad_s: R::Vec3::ZERO,
            readings_since_correction: 0,
            mag_sum_nt: R::Vec3::ZERO,
            mag_readings_since_correction: 0,
            coarse_gyro: false,
            start_elapsed_s: R::ZERO,
        }
    }

    /// The parameters the filter was built with.
    pub fn params(&self) -> &PiSlerpParams {
        &self.params
    }

    /// The current state (a copy: read it through its accessors, or keep it and restore it with
    /// [`set_state`](Self::set_state)).
    pub fn state(&self) -> PiSlerpState<R> {
        self.state
    }

    /// Restores a state (e.g. one saved earlier). A zero or non-finite attitude, or any other
    /// non-finite number, is refused (`false`, state unchanged); an attitude whose squared norm is
    /// more than 1e-4 from 1 is renormalised. (Between corrections the attitude's norm walks by
    /// rounding only, a few ulp a step, in the gyro step without renormalisation: a state saved
    /// there is restored as it was, so the filter goes on bit for bit.)
    pub fn set_state(&mut self, state: PiSlerpState<R>) -> bool {
        let finite = state.is_finite();
        let near_unit = (state.attitude.length_squared() - R::ONE).abs() <= R::from_f64(1e-4);
        let attitude =
            if near_unit { Some(state.attitude) } else { pislerp_quat::try_normalize(state.attitude) };
        match attitude {
            Some(q) if finite => {
                self.state = PiSlerpState { attitude: q, ..state };
                // The restored state's gains (the coarse-gyro switch's, if it was on).
                self.coefficients = Coefficients::new(&self.active_params(), self.coefficients.dt_s.to_f64());
                true
            }
            _ => false,
        }
    }

    /// The estimated gyro bias, body frame, rad/s (`-bias_correction_rad_s`).
    pub fn gyro_bias_rad_s(&self) -> R::Vec3 {
        -self.state.bias_correction_rad_s
    }

    /// The parameters the correction's gains come from: the coarse-gyro switch's once it is on
    /// ([`PiSlerpParams::coarse_gyro`]), else the filter's own.
    fn active_params(&self) -> PiSlerpParams {
        match (self.state.coarse_gyro, self.params.coarse_gyro) {
            (true, Some(c)) => c.applied_to(&self.params),
            _ => self.params,
        }
    }

    /// A step between corrections (`correction_interval_s`): the gyro propagation with the
    /// integral's correction (eqs. 5, 28), the readings added to the interval's sums, and rest
    /// detection's conditions judged on them. `elapsed_s` is the time since the last correction
    /// including this sample. A sample past its due time (its accelerometer unusable, so the
    /// correction is deferred) takes the renormalised full gyro step, the others the step without
    /// renormalisation ([`GyroStep::apply_between_corrections`]).
    #[inline(always)]
    fn propagate(&mut self, readings: SampleReadings<R>, elapsed_s: R, overdue: bool, status: Status) {
        let SampleReadings { dt_s, gyr_rad_s, acc_m_s2, acc_usable, mag_nt, mag_usable, airspeed_m_s } =
            readings;
        // (Stored first, `at_rest` set below: fewer values live across the step.)
        self.status = Status { correction_skipped: true, ..status };
        let coeffs = &self.coefficients;
        let omega = gyr_rad_s + self.state.bias_correction_rad_s;
        let q = self.state.attitude;
        self.state.attitude = if overdue {
            self.params.gyro_step.apply(q, omega, dt_s)
        } else {
            self.params.gyro_step.apply_between_corrections(q, omega, dt_s)
        };
        self.state.since_correction_s = elapsed_s;
        if acc_usable {
            self.state.acc_sum_m_s2 = self.state.acc_sum_m_s2 + acc_m_s2;
            self.state.gyr_sum_rad_s = self.state.gyr_sum_rad_s + gyr_rad_s;
            // (Saturating: a stream whose tiny intervals never add up to the interval must not
            // overflow; the mean is then of the last 2^32 - 1 readings' sums, still finite.)
            self.state.readings_since_correction = self.state.readings_since_correction.saturating_add(1);
        }
        if mag_usable {
            self.state.mag_sum_nt = self.state.mag_sum_nt + mag_nt;
            self.state.mag_readings_since_correction =
                self.state.mag_readings_since_correction.saturating_add(1);
        }
        // Rest is judged at corrections; between them the last judgement stands, unless this
        // sample's airspeed says the vehicle flies.
        // (With rest detection off, `min_duration_s` is infinite: no `on` test here.)
        self.status.at_rest = self.state.rest_time_s >= coeffs.rest.min_duration_s
            && !flying(airspeed_m_s, coeffs.rest.max_airspeed_m_s);
    }
}

/// One sample's readings as the step between corrections takes them ([`PiSlerp::propagate`]):
/// each vector with whether it is usable (finite, non-zero; the vector is not used otherwise), so
/// that the usual step has no `Option` to build.
#[derive(Debug, Clone, Copy)]
struct SampleReadings<R: Real> {
    /// Sample interval (bounded), s.
    dt_s: R,
    /// Gyro, rad/s (finite).
    gyr_rad_s: R::Vec3,
    /// Accelerometer, m/s^2.
    acc_m_s2: R::Vec3,
    /// Whether `acc_m_s2` is usable.
    acc_usable: bool,
    /// Magnetometer, its unit.
    mag_nt: R::Vec3,
    /// Whether a magnetometer reading was given and is usable.
    mag_usable: bool,
    /// Airspeed, m/s, if given (rest detection's airspeed condition).
    airspeed_m_s: Option<R>,
}

impl<R: Real> SampleReadings<R> {
    /// The readings of a checked sample (an unusable vector as zero, not usable).
    #[inline(always)]
    fn of(c: &Checked<R>, airspeed_m_s: Option<R>) -> Self {
        let (acc_m_s2, acc_usable) = c.acc_m_s2.map_or((R::Vec3::ZERO, false), |a| (a, true));
        let (mag_nt, mag_usable) = c.mag.map_or((R::Vec3::ZERO, false), |m| (m, true));
        Self { dt_s: c.dt_s, gyr_rad_s: c.gyr_rad_s, acc_m_s2, acc_usable, mag_nt, mag_usable, airspeed_m_s }
    }
}

/// Whether the sample's airspeed says the vehicle flies: above `RestDetection::max_airspeed_m_s`
/// (no airspeed, or a non-finite one: `false`).
#[inline(always)]
fn flying<R: Real>(airspeed_m_s: Option<R>, max_airspeed_m_s: R) -> bool {
    airspeed_m_s.is_some_and(|v| v > max_airspeed_m_s)
}

impl<R: Real> AttitudeEstimator<R> for PiSlerp<R> {
    fn update(&mut self, sample: &Sample<R>) {
        if !self.propagate_from_sample(sample) {
            self.checked_update(sample);
        }
    }

    fn attitude(&self) -> R::Quat {
        self.state.attitude
    }

    fn status(&self) -> Status {
        self.status
    }

    fn reset(&mut self) {
        self.state = Self::initial_state(self.initialisation);
        self.status = Status { initialising: !self.state.initialised, ..Status::default() };
    }
}

impl<R: Real> PiSlerp<R> {
    /// The usual step between two corrections, taken straight from the sample: when the filter is
    /// initialised, `dt_s` is positive and within `max_dt_s`, the correction not yet due (neither
    /// by time nor by rotation) and the step's rotation within the series range of the gyro step
    /// (which a non-finite gyro is not: `GyroStep::within_series_range` is `false` for it, so no separate
    /// finiteness test is needed), it does what [`checked_update`](Self::checked_update) would do for
    /// that sample ([`check`], then [`propagate`](Self::propagate)), bit for bit, and returns
    /// `true`; otherwise it returns `false` having changed nothing. Most steps take this path (16 in
    /// 17 on the bench's 60 Hz flight), so it skips what the general path spends on building the
    /// checked sample and choosing among its outcomes, and it has no call to the trigonometric
    /// step of a large rotation (measured with benches/step_instructions.sh and
    /// tools/callgrind_paths.py: benches/README.md).
    #[inline(always)]
    fn propagate_from_sample(&mut self, s: &Sample<R>) -> bool {
        let coeffs = &self.coefficients;
        let (dt_s, g) = (s.dt_s, s.gyr_rad_s);
        let elapsed_s = self.state.since_correction_s + dt_s;
        // A NaN `dt_s` fails the comparisons. At `correction_interval_s == 0` the time test always
        // fails.
        if !(dt_s > R::ZERO
            && dt_s <= coeffs.max_dt_s
            && self.state.initialised
            && elapsed_s + dt_s * R::HALF < coeffs.correction_interval_s
            && !self.rotation_due(g, dt_s)
            && GyroStep::within_series_range((g + self.state.bias_correction_rad_s) * dt_s))
        {
            return false;
        }
        let acc_usable = usable(s.acc_m_s2);
        let (mag, mag_usable, mag_rejected) = match s.mag_nt {
            Some(m) => {
                let u = usable(m);
                (m, u, !u)
            }
            None => (R::Vec3::ZERO, false, false),
        };
        let status = Status { acc_rejected: !acc_usable, mag_rejected, ..Status::default() };
        let readings = SampleReadings {
            dt_s,
            gyr_rad_s: g,
            acc_m_s2: s.acc_m_s2,
            acc_usable,
            mag_nt: mag,
            mag_usable,
            airspeed_m_s: s.airspeed_m_s,
        };
        self.propagate(readings, elapsed_s, false, status);
        true
    }

    /// Whether the gyro has turned by more than `correction_max_rotation_deg` since the last
    /// correction, this sample included: `|(sum of the readings) dt|` against the limit, compared
    /// squared.
    #[inline(always)]
    fn rotation_due(&self, gyr_rad_s: R::Vec3, dt_s: R) -> bool {
        (self.state.gyr_sum_rad_s + gyr_rad_s).length_squared() * (dt_s * dt_s)
            >= self.coefficients.correction_max_rotation2
    }

    /// Every step but the usual one between corrections ([`propagate_from_sample`]
    /// (Self::propagate_from_sample)): the input checks, then the step between corrections or
    /// the correction. Out of line, so that the usual step's code stays small.
    #[inline(never)]
    fn checked_update(&mut self, sample: &Sample<R>) {
        let checked = match check(sample, self.coefficients.max_dt_s) {
            Ok(c) => c,
            Err(mut status) => {
                status.initialising = !self.state.initialised;
                self.status = status;
                return;
            }
        };
        // Multi-rate correction (`correction_interval_s`): is this sample's correction due (the
        // interval elapsed, within half a sample, and the accelerometer usable)?
        let elapsed_s = self.state.since_correction_s + checked.dt_s;
        let coeffs = &self.coefficients;
        let time_due = elapsed_s + checked.dt_s * R::HALF >= coeffs.correction_interval_s
            || self.rotation_due(checked.gyr_rad_s, checked.dt_s);
        let due = coeffs.correct_every_sample || (time_due && checked.acc_m_s2.is_some());
        if self.state.initialised && !due {
            self.propagate(
                SampleReadings::of(&checked, sample.airspeed_m_s),
                elapsed_s,
                time_due,
                checked.status,
            );
            return;
        }
        self.correct(sample, checked, elapsed_s);
    }
}
