//! [`Sample`]: one step's input, and [`Status`]: what the last step did with it.

use pislerp_quat::Real;

/// Air-relative flow angles, when the vehicle knows them (air-data vanes or a model).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlowAngles<R> {
    /// Angle of attack alpha, rad: `tan(alpha) = w/u` of the air-relative velocity in FRD body axes.
    pub alpha_rad: R,
    /// Sideslip beta, rad: `sin(beta) = v/V`.
    pub beta_rad: R,
}

/// One step of sensor data, in the project's frames (FRD body, NED earth) and SI units.
///
/// Only `dt_s`, `gyr_rad_s` and `acc_m_s2` are required; the optional parts switch on the
/// corrections that need them (magnetometer heading, centripetal correction, the reference field
/// of the geomagnetic model).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample<R: Real> {
    /// Time since the previous sample, s. Must be finite and positive, else the sample is rejected.
    pub dt_s: R,
    /// Gyroscope, body rates, rad/s. Must be finite and at most [`MAX_GYRO_RAD_S`](crate::MAX_GYRO_RAD_S)
    /// in norm, else the sample is rejected.
    pub gyr_rad_s: R::Vec3,
    /// Accelerometer specific force, m/s^2 (about `(0, 0, -9.81)` level at rest). A non-finite or
    /// zero vector skips the accelerometer correction (flagged).
    pub acc_m_s2: R::Vec3,
    /// Magnetometer, any consistent unit (nT in this project). Non-finite or zero: skipped, flagged.
    pub mag_nt: Option<R::Vec3>,
    /// True airspeed, m/s, for the centripetal correction (the paper's eqs. 8 and 15).
    pub airspeed_m_s: Option<R>,
    /// Angle of attack and sideslip, for the flow-angle-aware centripetal model.
    pub flow_angles: Option<FlowAngles<R>>,
    /// Reference magnetic field in the NED earth frame at the vehicle, nT (from the geomagnetic
    /// model). Without it the estimators use their own reference (see each estimator's docs).
    pub mag_ref_ned_nt: Option<R::Vec3>,
}

impl<R: Real> Sample<R> {
    /// A 6-axis sample: time step, gyroscope and accelerometer; nothing optional.
    pub fn new(dt_s: R, gyr_rad_s: R::Vec3, acc_m_s2: R::Vec3) -> Self {
        Self {
            dt_s,
            gyr_rad_s,
            acc_m_s2,
            mag_nt: None,
            airspeed_m_s: None,
            flow_angles: None,
            mag_ref_ned_nt: None,
        }
    }

    /// With a magnetometer reading.
    pub fn with_mag(mut self, mag_nt: R::Vec3) -> Self {
        self.mag_nt = Some(mag_nt);
        self
    }

    /// With the true airspeed, m/s.
    pub fn with_airspeed(mut self, airspeed_m_s: R) -> Self {
        self.airspeed_m_s = Some(airspeed_m_s);
        self
    }

    /// With the angle of attack and sideslip, rad.
    pub fn with_flow_angles(mut self, alpha_rad: R, beta_rad: R) -> Self {
        self.flow_angles = Some(FlowAngles { alpha_rad, beta_rad });
        self
    }

    /// With the reference field in NED, nT.
    pub fn with_mag_reference(mut self, mag_ref_ned_nt: R::Vec3) -> Self {
        self.mag_ref_ned_nt = Some(mag_ref_ned_nt);
        self
    }
}

/// What the last [`update`](crate::AttitudeEstimator::update) did. All `false` is a normal step
/// that used every sensor it was given.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Status {
    /// The sample was rejected (non-finite gyro, or `dt_s` not finite and positive): the state is
    /// unchanged.
    pub sample_rejected: bool,
    /// The accelerometer was not used: non-finite, zero, or outside the norm gate.
    pub acc_rejected: bool,
    /// A magnetometer reading was given but not used: non-finite, zero, or outside the gate.
    pub mag_rejected: bool,
    /// `dt_s` exceeded the estimator's `max_dt_s`: the propagation used `max_dt_s` instead.
    pub gap_bounded: bool,
    /// No attitude yet: waiting for a first valid accelerometer (and magnetometer) sample.
    pub initialising: bool,
    /// The rest detector judged the vehicle stationary (estimators with rest detection only; with
    /// a correction interval, the judgement of the last correction).
    pub at_rest: bool,
    /// The step propagated with the gyro only, by design: the estimator corrects with the
    /// accelerometer and magnetometer once per correction interval (`pi-slerp`'s
    /// `correction_interval_s`), and this sample fell between two corrections, or its correction
    /// was deferred to the next sample with a usable accelerometer (then also `acc_rejected`).
    /// The readings were not judged: `acc_rejected` and `mag_rejected` are set only for unusable
    /// (non-finite or zero) vectors on such a step.
    pub correction_skipped: bool,
}
