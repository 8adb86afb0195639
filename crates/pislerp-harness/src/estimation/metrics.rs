//! Attitude errors (CONVENTIONS.md) and their statistics.
//!
//! Per-axis error: the wrapped difference of Z-Y-X Euler angles, estimate minus truth, in
//! (-180, 180] deg. Total error: the rotation angle of `q_est * conj(q_true)`, `2 acos(|w|)`.

use glam::DQuat;
use pislerp_quat::{EulerZyx, angle_between, to_euler_zyx, wrap_angle};
use serde::Serialize;

/// Errors of one sample, degrees.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AttitudeError {
    /// Roll error, deg, in (-180, 180].
    pub roll_deg: f64,
    /// Pitch error, deg.
    pub pitch_deg: f64,
    /// Yaw (heading) error, deg, in (-180, 180].
    pub yaw_deg: f64,
    /// Total rotation error, deg, in [0, 180].
    pub total_deg: f64,
}

/// A true attitude with its Euler angles, computed once for every estimator scored against it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrueAttitude {
    /// The attitude, body -> NED.
    pub q: DQuat,
    /// Its Z-Y-X Euler angles, rad.
    pub euler: EulerZyx<f64>,
}

impl TrueAttitude {
    /// `q` and its Euler angles.
    pub fn of(q: DQuat) -> Self {
        Self { q, euler: to_euler_zyx(q) }
    }
}

/// The error of `q_est` against `q_true`.
pub fn attitude_error(q_est: DQuat, q_true: DQuat) -> AttitudeError {
    attitude_error_against(q_est, &TrueAttitude::of(q_true))
}

/// [`attitude_error`] against a truth whose angles are known.
pub fn attitude_error_against(q_est: DQuat, truth: &TrueAttitude) -> AttitudeError {
    let (e, t, q_true) = (to_euler_zyx(q_est), truth.euler, truth.q);
    AttitudeError {
        roll_deg: wrap_angle(e.roll_rad - t.roll_rad).to_degrees(),
        pitch_deg: wrap_angle(e.pitch_rad - t.pitch_rad).to_degrees(),
        yaw_deg: wrap_angle(e.yaw_rad - t.yaw_rad).to_degrees(),
        total_deg: angle_between(q_est, q_true).to_degrees(),
    }
}

/// Four numbers, one per error axis, deg (the `rmse_deg` and `max_abs_deg` objects of
/// summary.json).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct AxisValues {
    /// Roll.
    pub roll: f64,
    /// Pitch.
    pub pitch: f64,
    /// Yaw.
    pub yaw: f64,
    /// Total rotation.
    pub total: f64,
}

/// Running RMSE and maximum absolute error over samples.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ErrorStats {
    count: u64,
    sum_sq: [f64; 4],
    max_abs: [f64; 4],
}

impl ErrorStats {
    /// Adds one sample's error.
    pub fn add(&mut self, e: &AttitudeError) {
        let v = [e.roll_deg, e.pitch_deg, e.yaw_deg, e.total_deg];
        self.count += 1;
        for ((sum_sq, max_abs), x) in self.sum_sq.iter_mut().zip(self.max_abs.iter_mut()).zip(v) {
            *sum_sq += x * x;
            *max_abs = max_abs.max(x.abs());
        }
    }

    /// Number of samples added.
    pub fn count(&self) -> u64 {
        self.count
    }

    /// Root-mean-square error per axis, deg (zeros with no samples).
    pub fn rmse(&self) -> AxisValues {
        let n = self.count.max(1) as f64;
        let r = self.sum_sq.map(|s| (s / n).sqrt());
        AxisValues { roll: r[0], pitch: r[1], yaw: r[2], total: r[3] }
    }

    /// Largest absolute error per axis, deg.
    pub fn max_abs(&self) -> AxisValues {
        let m = self.max_abs;
        AxisValues { roll: m[0], pitch: m[1], yaw: m[2], total: m[3] }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn yaw_error_wraps_across_north() {
        let est = DQuat::from_rotation_z(179f64.to_radians());
        let truth = DQuat::from_rotation_z(-179f64.to_radians());
        let e = attitude_error(est, truth);
        assert!((e.yaw_deg + 2.0).abs() < 1e-9, "{}", e.yaw_deg);
        assert!((e.total_deg - 2.0).abs() < 1e-9);
    }

    #[test]
    fn stats_rmse_and_max() {
        let mut s = ErrorStats::default();
        for v in [3.0, -4.0] {
            s.add(&AttitudeError { roll_deg: v, pitch_deg: 0.0, yaw_deg: 0.0, total_deg: v.abs() });
        }
        assert!((s.rmse().roll - 12.5f64.sqrt()).abs() < 1e-12);
        assert_eq!(s.max_abs().roll, 4.0);
        assert_eq!(s.count(), 2);
    }
}
