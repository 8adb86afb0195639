//! The state of [`PiSlerp`](super::PiSlerp): what changes from step to step, read through
//! accessors and restored whole ([`PiSlerp::state`](super::PiSlerp::state),
//! [`PiSlerp::set_state`](super::PiSlerp::set_state)).

use pislerp_quat::{Real, Vector3};

use super::HardIronState;

/// The filter's state: everything that changes from step to step. Readable and restorable
/// ([`PiSlerp::state`](super::PiSlerp::state), [`PiSlerp::set_state`](super::PiSlerp::set_state)).
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct PiSlerpState<R: Real> {
    /// Attitude, body (FRD) -> earth (NED), unit quaternion.
    pub(crate) attitude: R::Quat,
    /// The integral's correction added to the gyro, body frame, rad/s (minus the estimated bias).
    pub(crate) bias_correction_rad_s: R::Vec3,
    /// `false` until the first attitude has been set.
    pub(crate) initialised: bool,
    /// The reference field in use when samples carry none (NED, the magnetometer's unit): built
    /// from the first magnetometer sample, so heading is then relative to magnetic north.
    pub(crate) own_mag_ref_ned: Option<R::Vec3>,
    /// How long the rest conditions have held, s.
    pub(crate) rest_time_s: R,
    /// The bias estimate's snapshots during a rest (`RestDetection::bias_holdback_s`).
    pub(crate) rest_holdback: super::rest_holdback::RestHoldback<R>,
    /// The interval's mean accelerometer low-passed for rest detection, body frame, m/s^2, and
    /// its reading when the rest conditions began to hold (`RestDetection::max_acc_change_m_s2`;
    /// both taken afresh at the first correction of each run of the conditions, so they mean
    /// something only while `rest_time_s` is above zero).
    pub(crate) rest_acc_lp_m_s2: R::Vec3,
    pub(crate) rest_acc_start_m_s2: R::Vec3,
    /// The low-passed corrected accelerometer in the earth frame, m/s^2 (with
    /// `acc_lowpass_tau_s`; `None` until the first accepted reading).
    pub(crate) acc_lowpass_ned_m_s2: Option<R::Vec3>,
    /// The accelerometer-bias estimate, body frame, m/s^2 (with `acc_bias_tau_s`).
    pub(crate) acc_bias_m_s2: R::Vec3,
    /// How long the magnetometer gate has rejected every reading, s.
    pub(crate) mag_rejected_s: R,
    /// The field the magnetometer gate judges against once a rejection outlasted
    /// `MagGate::max_rejection_s` (NED, the magnetometer's unit); `None`: the reference.
    pub(crate) mag_gate_ref_ned: Option<R::Vec3>,
    /// The hard-iron fit (with `hard_iron`; `None` until the first magnetometer reading).
    pub(crate) hard_iron: Option<HardIronState<R>>,
    /// The angle-of-attack estimate of the centripetal correction, rad (with
    /// `alpha_estimation_tau_s`; 0 otherwise).
    pub(crate) alpha_rad: R,
    /// `(sin, cos)` of `alpha_rad`, carried along with it.
    pub(crate) alpha_sin_cos: (R, R),
    /// The low-passed airspeed whose derivative is the airspeed's rate, m/s (with
    /// `airspeed_rate_tau_s`; `None` until the first airspeed).
    pub(crate) airspeed_lp_m_s: Option<R>,
    /// The body rates low-passed like the accelerometer (with `acc_lowpass_tau_s`), rad/s: the
    /// angle-of-attack estimate correlates them with the low-passed accelerometer residual.
    pub(crate) gyr_lp_rad_s: R::Vec3,
    /// The low-passed `|gyr - gyr_lp|^2`, (rad/s)^2: how rough the air is (turbulence shakes the
    /// rates); the angle-of-attack estimate slows down by `1 / (1 + roughness / (0.01 rad/s)^2)`.
    pub(crate) gyr_roughness_rad2_s2: R,
    /// The magnetometer-bias estimate, body frame, the magnetometer's unit (with
    /// `mag_bias_tau_s`; zero otherwise).
    pub(crate) mag_bias_nt: R::Vec3,
    /// Whether the magnetometer-bias loop has taken its first reading.
    pub(crate) mag_bias_started: bool,
    /// The offset that made the loop's first reading agree with the filter's attitude, body
    /// frame, the magnetometer's unit, kept for the coarse-gyro switch
    /// ([`CoarseGyro::mag_bias_from_start`](crate::CoarseGyro::mag_bias_from_start)) until it
    /// turns on (`None`: not taken, or used).
    pub(crate) mag_bias_start_nt: Option<R::Vec3>,
    /// The magnetometer calibration's fit (`mag_calibration_window_s`; `None` until its first
    /// reading).
    pub(crate) mag_calibration: Option<super::mag_calibration::MagCalibrationState<R>>,
    /// Time since a given start, s, and heading turned since, rad (`heading_trust`).
    pub(crate) heading_trust_elapsed_s: R,
    pub(crate) heading_turned_rad: R,
    /// The earth-frame error low-passed for the trust's check, rad (`heading_trust`).
    pub(crate) heading_trust_error_lp_ned_rad: R::Vec3,
    /// The earth-frame error low-passed with `error_gain_tau_s`, rad (with `error_gain_ref_deg`;
    /// zero otherwise): how far the gyro has persistently fallen behind.
    pub(crate) error_lp_ned_rad: R::Vec3,
    /// Time since the last correction, s (`correction_interval_s`; the samples since then have
    /// propagated with the gyro only).
    pub(crate) since_correction_s: R,
    /// Sum of the usable accelerometer readings since the last correction, body frame, m/s^2.
    pub(crate) acc_sum_m_s2: R::Vec3,
    /// Sum of the gyro readings of those samples, body frame, rad/s.
    pub(crate) gyr_sum_rad_s: R::Vec3,
    /// How many readings the two sums hold.
    pub(crate) readings_since_correction: u32,
    /// Sum of the usable magnetometer readings since the last correction, body frame, the
    /// magnetometer's unit.
    pub(crate) mag_sum_nt: R::Vec3,
    /// How many readings `mag_sum_nt` holds.
    pub(crate) mag_readings_since_correction: u32,
    /// Whether the coarse-gyro switch's gains apply ([`PiSlerpParams::coarse_gyro`]).
    ///
    /// [`PiSlerpParams::coarse_gyro`]: crate::PiSlerpParams::coarse_gyro
    pub(crate) coarse_gyro: bool,
    /// Time since the first correction, s, counted up to `start_speed_up_s` (zero without
    /// [`PiSlerpParams::start_speed_up`]).
    ///
    /// [`PiSlerpParams::start_speed_up`]: crate::PiSlerpParams::start_speed_up
    pub(crate) start_elapsed_s: R,
}

impl<R: Real> PiSlerpState<R> {
    /// Attitude, body (FRD) -> earth (NED), unit quaternion.
    pub fn attitude(&self) -> R::Quat {
        self.attitude
    }

    /// The estimated gyro bias, body frame, rad/s (the integral's correction, negated).
    pub fn gyro_bias_rad_s(&self) -> R::Vec3 {
        -self.bias_correction_rad_s
    }

    /// `false` until the first attitude has been set.
    pub fn initialised(&self) -> bool {
        self.initialised
    }

    /// The accelerometer-bias estimate, body frame, m/s^2 (zero without `acc_bias_tau_s`).
    pub fn acc_bias_m_s2(&self) -> R::Vec3 {
        self.acc_bias_m_s2
    }

    /// The hard-iron offset the sphere fit accepted, body frame, the magnetometer's unit
    /// (`None` without `hard_iron`, or until the readings have spread enough once).
    pub fn hard_iron_offset_nt(&self) -> Option<R::Vec3> {
        self.hard_iron.and_then(|h| h.offset)
    }

    /// The magnetometer-bias estimate, body frame, the magnetometer's unit (zero without
    /// `mag_bias_tau_s`).
    pub fn mag_bias_nt(&self) -> R::Vec3 {
        self.mag_bias_nt
    }

    /// How long the rest conditions have held, s.
    pub fn rest_time_s(&self) -> R {
        self.rest_time_s
    }

    /// Whether the coarse-gyro switch's gains apply: the bias estimate has shown a gyro of a
    /// coarser grade than the main gains are for ([`PiSlerpParams::coarse_gyro`]).
    ///
    /// [`PiSlerpParams::coarse_gyro`]: crate::PiSlerpParams::coarse_gyro
    pub fn coarse_gyro(&self) -> bool {
        self.coarse_gyro
    }

    /// Time since the first correction, s, counted up to `start_speed_up_s`, after which the
    /// start speed-up is over (zero without [`PiSlerpParams::start_speed_up`]).
    ///
    /// [`PiSlerpParams::start_speed_up`]: crate::PiSlerpParams::start_speed_up
    pub fn start_elapsed_s(&self) -> R {
        self.start_elapsed_s
    }

    /// The angle-of-attack estimate of the centripetal correction, rad (zero without
    /// `alpha_estimation_tau_s`).
    pub fn angle_of_attack_rad(&self) -> R {
        self.alpha_rad
    }

    /// The field the magnetometer gate adopted after a rejection outlasted
    /// `MagGate::max_rejection_s` (NED, the magnetometer's unit); `None`: the gate judges
    /// against the reference.
    pub fn mag_gate_field_ned_nt(&self) -> Option<R::Vec3> {
        self.mag_gate_ref_ned
    }

    /// The earth-frame error low-passed with `error_gain_tau_s`, rad (zero without
    /// `error_gain_ref_deg`): how far the gyro has persistently fallen behind.
    pub fn persistent_error_ned_rad(&self) -> R::Vec3 {
        self.error_lp_ned_rad
    }

    /// Time since the last correction, s.
    pub fn since_correction_s(&self) -> R {
        self.since_correction_s
    }

    /// `true` when every number of the state but the attitude is finite (what
    /// [`PiSlerp::set_state`](super::PiSlerp::set_state) accepts besides a usable attitude).
    pub(crate) fn is_finite(&self) -> bool {
        self.bias_correction_rad_s.is_finite()
            && self.rest_time_s.is_finite()
            && self.rest_holdback.is_finite()
            && self.rest_acc_lp_m_s2.is_finite()
            && self.rest_acc_start_m_s2.is_finite()
            && self.acc_bias_m_s2.is_finite()
            && self.mag_bias_nt.is_finite()
            && self.error_lp_ned_rad.is_finite()
            && self.mag_rejected_s.is_finite()
            && self.alpha_rad.is_finite()
            && self.alpha_sin_cos.0.is_finite()
            && self.alpha_sin_cos.1.is_finite()
            && self.gyr_lp_rad_s.is_finite()
            && self.gyr_roughness_rad2_s2.is_finite()
            && self.since_correction_s.is_finite()
            && self.acc_sum_m_s2.is_finite()
            && self.gyr_sum_rad_s.is_finite()
            && self.mag_sum_nt.is_finite()
            && self.acc_lowpass_ned_m_s2.is_none_or(|v| v.is_finite())
            && self.airspeed_lp_m_s.is_none_or(|v| v.is_finite())
            && self.own_mag_ref_ned.is_none_or(|v| v.is_finite())
            && self.mag_gate_ref_ned.is_none_or(|v| v.is_finite())
            && self.hard_iron.is_none_or(|h| h.is_finite())
            && self.mag_bias_start_nt.is_none_or(|v| v.is_finite())
            && self.mag_calibration.is_none_or(|c| c.is_finite())
            && self.heading_trust_elapsed_s.is_finite()
            && self.start_elapsed_s.is_finite()
            && self.heading_turned_rad.is_finite()
            && self.heading_trust_error_lp_ned_rad.is_finite()
    }
}
