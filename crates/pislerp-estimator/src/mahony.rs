//! The complementary-filter baseline [`Mahony`] (its docs give the step) and its parameters.

use pislerp_quat::{Quaternion, Real, Vector3, gyro_step_exact};

use crate::earth_field::{reference_direction, unit};
use crate::error::{ConfigError, non_negative, positive};
use crate::estimator::{AttitudeEstimator, Initialisation};
use crate::init::{acc_ref_ned, begin_update, start};
use crate::sample::{Sample, Status};

/// Parameters of [`Mahony`].
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(default, deny_unknown_fields)
)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MahonyParams {
    /// Proportional gain, rad/s per unit direction error, i.e. 1/s (default 0.7: the best common
    /// value on the 12 BROAD trials, `configs/sweeps/mahony-broad.md`; Mahony's reference code
    /// has `twoKp = 2 * 0.5`, 1.0 read as the gain on `a x v`). Higher: trusts the accelerometer
    /// and magnetometer more.
    pub kp_per_s: f64,
    /// Integral gain, 1/s^2 (default 0.001, from the same sweep; 0: no bias estimation, as
    /// Mahony's reference code).
    pub ki_per_s2: f64,
    /// Use the magnetometer when given (default true).
    pub use_mag: bool,
    /// Largest time step integrated, s (default 0.5).
    pub max_dt_s: f64,
}

impl Default for MahonyParams {
    fn default() -> Self {
        Self { kp_per_s: 0.7, ki_per_s2: 0.001, use_mag: true, max_dt_s: 0.5 }
    }
}

/// Mahony's complementary filter (`mahony`).
///
/// `mahony`: the nonlinear complementary filter of Mahony, Hamel and Pflimlin (2008), in the
/// explicit form of Euston et al. (2008) that the paper cites, 9-axis with a 6-axis fallback.
///
/// Each step the measured directions are compared with those the estimate predicts, in the body
/// frame: `e = a_hat x v_hat + m_hat x w_hat`, with `v_hat = q* (0, 0, -1) q` the predicted
/// "up" specific force and `w_hat = q* b q` the predicted field direction (`b` from
/// `reference_direction`). The gyro is corrected by a PI law, `omega' = omega + k_p e + c`,
/// `c' = k_i e`, and integrated exactly. The accelerometer is taken for gravity: no centripetal
/// correction, no gate (the published algorithm); only unusable vectors are skipped.
#[derive(Debug, Clone)]
pub struct Mahony<R: Real> {
    params: MahonyParams,
    kp: R,
    ki: R,
    initialisation: Initialisation<R::Quat>,
    attitude: R::Quat,
    integral_rad_s: R::Vec3,
    initialised: bool,
    status: Status,
}

impl<R: Real> Mahony<R> {
    /// A Mahony filter; `Err` names an invalid parameter.
    pub fn new(params: MahonyParams, initialisation: Initialisation<R::Quat>) -> Result<Self, ConfigError> {
        non_negative("kp_per_s", params.kp_per_s)?;
        non_negative("ki_per_s2", params.ki_per_s2)?;
        positive("max_dt_s", params.max_dt_s)?;
        let initialisation = crate::init::checked_initialisation(initialisation)?;
        let mut f = Self {
            params,
            kp: R::from_f64(params.kp_per_s),
            ki: R::from_f64(params.ki_per_s2),
            initialisation,
            attitude: R::Quat::IDENTITY,
            integral_rad_s: R::Vec3::ZERO,
            initialised: false,
            status: Status::default(),
        };
        f.reset();
        Ok(f)
    }

    /// The integral term (minus the estimated gyro bias), rad/s.
    pub fn integral_rad_s(&self) -> R::Vec3 {
        self.integral_rad_s
    }
}

impl<R: Real> AttitudeEstimator<R> for Mahony<R> {
    fn update(&mut self, sample: &Sample<R>) {
        let c = match begin_update(
            sample,
            self.params.max_dt_s,
            self.params.use_mag,
            &mut self.attitude,
            &mut self.initialised,
        ) {
            Ok(c) => c,
            Err(status) => {
                self.status = status;
                return;
            }
        };
        let status = c.status;
        let q = self.attitude;
        let mut e = R::Vec3::ZERO;
        if let Some(a) = c.acc_m_s2 {
            let v_hat = q.conjugate() * acc_ref_ned::<R::Vec3>();
            e = e + unit(a).cross(v_hat);
            if let Some(m) = c.mag {
                let m = unit(m);
                let w_hat = q.conjugate() * reference_direction(q, m, sample.mag_ref_ned_nt);
                e = e + m.cross(w_hat);
            }
            if self.ki > R::ZERO {
                self.integral_rad_s = self.integral_rad_s + e * (self.ki * c.dt_s);
            }
        }
        let omega = c.gyr_rad_s + e * self.kp + self.integral_rad_s;
        self.attitude = gyro_step_exact(q, omega, c.dt_s);
        self.status = status;
    }

    fn attitude(&self) -> R::Quat {
        self.attitude
    }

    fn status(&self) -> Status {
        self.status
    }

    fn reset(&mut self) {
        (self.attitude, self.initialised) = start(self.initialisation);
        self.integral_rad_s = R::Vec3::ZERO;
        self.status = Status { initialising: !self.initialised, ..Status::default() };
    }
}
