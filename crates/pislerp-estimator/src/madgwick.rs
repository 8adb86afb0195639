//! The gradient-descent baseline [`Madgwick`] (its docs give the step) and its parameters.

use pislerp_quat::{Quaternion, Real, Vector3};

use crate::earth_field::{reference_direction, unit};
use crate::error::{ConfigError, non_negative, positive};
use crate::estimator::{AttitudeEstimator, Initialisation};
use crate::init::{acc_ref_ned, begin_update, start};
use crate::sample::{Sample, Status};

/// Parameters of [`Madgwick`].
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(default, deny_unknown_fields)
)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MadgwickParams {
    /// Gradient step, rad/s (default 0.08: the best common value on the 12 BROAD trials,
    /// `configs/sweeps/madgwick-broad.md`; Madgwick's `betaDef` is 0.1): the rate at which the
    /// estimate is pulled towards the accelerometer/magnetometer solution. Higher: faster,
    /// noisier.
    pub beta_rad_s: f64,
    /// Use the magnetometer when given (default true).
    pub use_mag: bool,
    /// Largest time step integrated, s (default 0.5).
    pub max_dt_s: f64,
}

impl Default for MadgwickParams {
    fn default() -> Self {
        Self { beta_rad_s: 0.08, use_mag: true, max_dt_s: 0.5 }
    }
}

/// Madgwick's filter (`madgwick`).
///
/// `madgwick`: Madgwick's gradient-descent orientation filter (Madgwick, Harrison and Vaidyanathan,
/// 2011; internal report 2010), 9-axis with a 6-axis fallback, in its corrected form.
///
/// Each step: `q_dot = q (0, omega)/2 - beta grad/|grad|`, `q <- normalise(q + q_dot dt)`, where
/// `grad = J_g^T f_g + J_b^T f_b` is the gradient of the objective functions (report eqs. 25-26,
/// general form `f(q, d, s) = q* d q - s` for an earth reference `d` and a body measurement `s`):
/// gravity `d_g = (0, 0, -1)` (the "up" specific force in NED) against the unit accelerometer,
/// and the field `d_b` of `reference_direction` against the unit magnetometer.
///
/// **The corrected form.** The widely copied C implementation (MadgwickAHRS.c) builds the field
/// reference as `_2bx = sqrt(hx^2 + hy^2)` and `_2bz = hz`, i.e. `b` itself where `2 b` is meant,
/// so its magnetometer objective compares the measurement with a half-length reference (BROAD
/// bug report "\[bug\] in Madgwick -> update_marg"). Here the objective is written for a general
/// unit `d`, with `b` computed as a unit vector, so the factor cannot go wrong; a test checks the
/// Jacobian against finite differences.
#[derive(Debug, Clone)]
pub struct Madgwick<R: Real> {
    params: MadgwickParams,
    beta: R,
    initialisation: Initialisation<R::Quat>,
    attitude: R::Quat,
    initialised: bool,
    status: Status,
}

/// `J^T f` for the objective `f(q, d, s) = q* d q - s` (report eqs. 25-26), `q = (q0, q1, q2, q3)`
/// scalar first, as a quaternion `[w, x, y, z]`.
#[inline]
pub(crate) fn objective_gradient<Q: Quaternion>(q: Q, d: Q::Vec3, s: Q::Vec3) -> [Q::Real; 4] {
    let two = Q::Real::TWO;
    let four = two + two;
    let half = Q::Real::HALF;
    let [q0, q1, q2, q3] = q.to_wxyz();
    let (dx, dy, dz) = (d.x(), d.y(), d.z());
    let f1 = two * dx * (half - q2 * q2 - q3 * q3)
        + two * dy * (q0 * q3 + q1 * q2)
        + two * dz * (q1 * q3 - q0 * q2)
        - s.x();
    let f2 = two * dx * (q1 * q2 - q0 * q3)
        + two * dy * (half - q1 * q1 - q3 * q3)
        + two * dz * (q0 * q1 + q2 * q3)
        - s.y();
    let f3 = two * dx * (q0 * q2 + q1 * q3)
        + two * dy * (q2 * q3 - q0 * q1)
        + two * dz * (half - q1 * q1 - q2 * q2)
        - s.z();
    let j = jacobian::<Q>(q0, q1, q2, q3, dx, dy, dz, two, four);
    [
        j[0][0] * f1 + j[1][0] * f2 + j[2][0] * f3,
        j[0][1] * f1 + j[1][1] * f2 + j[2][1] * f3,
        j[0][2] * f1 + j[1][2] * f2 + j[2][2] * f3,
        j[0][3] * f1 + j[1][3] * f2 + j[2][3] * f3,
    ]
}

/// The Jacobian of `f` with respect to `(q0, q1, q2, q3)` (report eq. 26, general `d`).
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub(crate) fn jacobian<Q: Quaternion>(
    q0: Q::Real,
    q1: Q::Real,
    q2: Q::Real,
    q3: Q::Real,
    dx: Q::Real,
    dy: Q::Real,
    dz: Q::Real,
    two: Q::Real,
    four: Q::Real,
) -> [[Q::Real; 4]; 3] {
    [
        [
            two * dy * q3 - two * dz * q2,
            two * dy * q2 + two * dz * q3,
            -four * dx * q2 + two * dy * q1 - two * dz * q0,
            -four * dx * q3 + two * dy * q0 + two * dz * q1,
        ],
        [
            -two * dx * q3 + two * dz * q1,
            two * dx * q2 - four * dy * q1 + two * dz * q0,
            two * dx * q1 + two * dz * q3,
            -two * dx * q0 - four * dy * q3 + two * dz * q2,
        ],
        [
            two * dx * q2 - two * dy * q1,
            two * dx * q3 - two * dy * q0 - four * dz * q1,
            two * dx * q0 + two * dy * q3 - four * dz * q2,
            two * dx * q1 + two * dy * q2,
        ],
    ]
}

impl<R: Real> Madgwick<R> {
    /// A Madgwick filter; `Err` names an invalid parameter.
    pub fn new(params: MadgwickParams, initialisation: Initialisation<R::Quat>) -> Result<Self, ConfigError> {
        non_negative("beta_rad_s", params.beta_rad_s)?;
        positive("max_dt_s", params.max_dt_s)?;
        let initialisation = crate::init::checked_initialisation(initialisation)?;
        let mut f = Self {
            params,
            beta: R::from_f64(params.beta_rad_s),
            initialisation,
            attitude: R::Quat::IDENTITY,
            initialised: false,
            status: Status::default(),
        };
        f.reset();
        Ok(f)
    }
}

impl<R: Real> AttitudeEstimator<R> for Madgwick<R> {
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
        let half = R::HALF;
        let w = c.gyr_rad_s;
        // q_dot from the gyro: q (0, omega) / 2.
        let mut q_dot = q * R::Quat::from_wxyz(R::ZERO, w.x() * half, w.y() * half, w.z() * half);
        if let Some(a) = c.acc_m_s2 {
            let mut g = objective_gradient(q, acc_ref_ned::<R::Vec3>(), unit(a));
            if let Some(m) = c.mag {
                let m = unit(m);
                let gb = objective_gradient(q, reference_direction(q, m, sample.mag_ref_ned_nt), m);
                for (gi, bi) in g.iter_mut().zip(gb) {
                    *gi += bi;
                }
            }
            let grad = R::Quat::from_wxyz(g[0], g[1], g[2], g[3]);
            let n = grad.length();
            if n > R::ZERO && n.is_finite() {
                q_dot = q_dot - grad * (self.beta / n);
            }
        }
        let next = q + q_dot * c.dt_s;
        self.attitude = pislerp_quat::try_normalize(next).unwrap_or(q);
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

#[cfg(test)]
mod tests {
    use glam::{DQuat, DVec3};

    use super::*;

    /// `f(q, d, s)` of report eq. 25, evaluated as `q* d q - s` with the library rotation (for unit q).
    fn objective(q: DQuat, d: DVec3, s: DVec3) -> DVec3 {
        q.conjugate() * d - s
    }

    #[test]
    fn gradient_is_jacobian_transpose_times_objective_by_finite_differences() {
        // Central differences of the component formulas of f (non-normalised q, as Madgwick's J).
        let f = |q: [f64; 4], d: DVec3, s: DVec3| -> [f64; 3] {
            let [q0, q1, q2, q3] = q;
            let (dx, dy, dz) = (d.x, d.y, d.z);
            [
                2.0 * dx * (0.5 - q2 * q2 - q3 * q3)
                    + 2.0 * dy * (q0 * q3 + q1 * q2)
                    + 2.0 * dz * (q1 * q3 - q0 * q2)
                    - s.x,
                2.0 * dx * (q1 * q2 - q0 * q3)
                    + 2.0 * dy * (0.5 - q1 * q1 - q3 * q3)
                    + 2.0 * dz * (q0 * q1 + q2 * q3)
                    - s.y,
                2.0 * dx * (q0 * q2 + q1 * q3)
                    + 2.0 * dy * (q2 * q3 - q0 * q1)
                    + 2.0 * dz * (0.5 - q1 * q1 - q2 * q2)
                    - s.z,
            ]
        };
        let q = DQuat::from_euler(glam::EulerRot::ZYX, 0.7, -0.3, 1.1);
        let d = DVec3::new(0.3, -0.5, 0.8).normalize();
        let s = DVec3::new(-0.2, 0.9, 0.1).normalize();
        let q4 = q.to_wxyz();
        let fq = f(q4, d, s);
        // The component formulas are q* d q - s for a unit quaternion.
        let direct = objective(q, d, s);
        assert!((DVec3::from(fq) - direct).length() < 1e-12);
        let g = objective_gradient(q, d, s);
        let h = 1e-6;
        for k in 0..4 {
            let (mut qp, mut qm) = (q4, q4);
            qp[k] += h;
            qm[k] -= h;
            let (fp, fm) = (f(qp, d, s), f(qm, d, s));
            let col: f64 = (0..3).map(|i| (fp[i] - fm[i]) / (2.0 * h) * fq[i]).sum();
            assert!((col - g[k]).abs() < 1e-8, "column {k}: {col} vs {}", g[k]);
        }
    }
}
