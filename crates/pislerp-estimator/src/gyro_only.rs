//! `gyro-only`: integration of the gyroscope from the initial attitude (the paper's comparison
//! curve in its figures 5-7).

use pislerp_quat::{Quaternion, Real};

use crate::error::{ConfigError, positive};
use crate::estimator::{AttitudeEstimator, Initialisation};
use crate::init::{begin_update, start};
use crate::pi_slerp::GyroStep;
use crate::sample::{Sample, Status};

/// Parameters of [`GyroOnly`].
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(default, deny_unknown_fields)
)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GyroOnlyParams {
    /// Propagation formula (default: the paper's small rotations, eq. 5).
    pub gyro_step: GyroStep,
    /// Largest time step integrated, s (default 0.5): a longer gap is bounded and flagged.
    pub max_dt_s: f64,
}

impl Default for GyroOnlyParams {
    fn default() -> Self {
        Self { gyro_step: GyroStep::SmallRotations, max_dt_s: 0.5 }
    }
}

/// Pure gyro integration. With [`Initialisation::FirstSample`] the start comes from the first
/// valid accelerometer sample, with the heading of its magnetometer reading (against the sample's
/// reference field, or magnetic north without one; heading 0 without a magnetometer); after that
/// those sensors are ignored.
#[derive(Debug, Clone)]
pub struct GyroOnly<R: Real> {
    params: GyroOnlyParams,
    initialisation: Initialisation<R::Quat>,
    attitude: R::Quat,
    initialised: bool,
    status: Status,
}

impl<R: Real> GyroOnly<R> {
    /// A gyro integrator; `Err` names an invalid parameter.
    pub fn new(params: GyroOnlyParams, initialisation: Initialisation<R::Quat>) -> Result<Self, ConfigError> {
        positive("max_dt_s", params.max_dt_s)?;
        let initialisation = crate::init::checked_initialisation(initialisation)?;
        let mut g = Self {
            params,
            initialisation,
            attitude: R::Quat::IDENTITY,
            initialised: false,
            status: Status::default(),
        };
        g.reset();
        Ok(g)
    }
}

impl<R: Real> AttitudeEstimator<R> for GyroOnly<R> {
    fn update(&mut self, sample: &Sample<R>) {
        let c = match begin_update(
            sample,
            self.params.max_dt_s,
            // The magnetometer sets the start's heading (the paper's comparison curve starts from
            // the accelerometer/magnetometer attitude); the integration ignores it.
            true,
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
        self.attitude = self.params.gyro_step.apply(self.attitude, c.gyr_rad_s, c.dt_s);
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
        self.status = Status { initialising: !self.initialised, ..Status::default() };
    }
}
