//! BROAD's error metrics, exactly as the benchmark defines them (Laidig et al. 2021,
//! doi:10.3390/data6070072, and its reference code `example_code/broad_utils.py`:
//! `calculateErrorQuatEarth`, `calculateTotalError`, `calculateHeadingError`,
//! `calculateInclinationError`, `calculateRMSE`).
//!
//! Both attitudes are taken back to BROAD's own frames first (FLU/z-up sensor -> ENU earth, with
//! [`enu_flu_from_ned_frd`]), then `q_err = q_est * conj(q_true)` (the error in the earth frame)
//! and, per sample:
//! - total error `2 acos(|w|)`,
//! - heading error `2 atan(|z / w|)` (the rotation about the vertical),
//! - inclination error `2 acos(sqrt(w^2 + z^2))` (the rest, about a horizontal axis).
//!
//! The RMSE of each is taken over movement samples only; samples whose truth is missing (BROAD
//! writes NaN where optical tracking was lost; the reference code skips them with `nanmean`) are
//! skipped and counted.
//!
//! Heading offset: the reference code removes no heading offset between estimate and truth
//! (`calculateRMSE` scores `q_est * conj(q_true)` as it is). BROAD's optical frame is already
//! aligned with the IMU's magnetic-north-based ENU frame when the data set is built, so the score
//! of a magnetometer-aided filter is meaningful as is; we do the same, so our figures compare
//! with the published ones. A filter without magnetometer (gyro-only) gets a large heading error,
//! as in BROAD.
//!
//! Numerics: the `acos` arguments are clipped to `[0, 1]` (rounding can push `|w|` a hair above
//! one), as the reference code does; `atan(|z/w|)` with `w = 0` is `atan(inf) = pi/2`, a 180 deg
//! heading error, which is the right limit.

use glam::DQuat;
use pislerp_quat::enu_flu_from_ned_frd;
use serde::Serialize;

/// The three BROAD errors of one sample, degrees.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BroadError {
    /// Total rotation angle of the error, deg.
    pub total_deg: f64,
    /// Heading (about the vertical) part, deg.
    pub heading_deg: f64,
    /// Inclination (about a horizontal axis) part, deg.
    pub inclination_deg: f64,
}

/// BROAD's errors of one estimate against one truth, both FRD body -> NED earth.
pub fn broad_error(q_est_ned_frd: DQuat, q_true_ned_frd: DQuat) -> BroadError {
    let est = enu_flu_from_ned_frd(q_est_ned_frd.normalize());
    let truth = enu_flu_from_ned_frd(q_true_ned_frd.normalize());
    let e = (est * truth.conjugate()).normalize();
    let (w, z) = (e.w, e.z);
    BroadError {
        total_deg: (2.0 * w.abs().clamp(0.0, 1.0).acos()).to_degrees(),
        heading_deg: (2.0 * (z / w).abs().atan()).to_degrees(),
        inclination_deg: (2.0 * (w * w + z * z).sqrt().clamp(0.0, 1.0).acos()).to_degrees(),
    }
}

/// One trial's BROAD score.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct BroadScore {
    /// RMSE of the total error over the scored samples, deg (NaN when none is scored).
    pub total_rmse_deg: f64,
    /// RMSE of the heading error, deg.
    pub heading_rmse_deg: f64,
    /// RMSE of the inclination error, deg.
    pub inclination_rmse_deg: f64,
    /// Movement samples scored.
    #[serde(skip)]
    pub scored_samples: u64,
    /// Movement samples skipped because their truth is missing.
    #[serde(skip)]
    pub missing_truth_samples: u64,
}

/// Scores `estimates` against `truth` over the samples where `movement` is true. The three slices
/// are read up to the shortest one's length. Estimates that are not finite count as errors of
/// 180 deg (an estimator that broke is not excused).
pub fn score(estimates: &[DQuat], truth: &[Option<DQuat>], movement: &[bool]) -> BroadScore {
    let (mut total, mut heading, mut incl) = (0.0, 0.0, 0.0);
    let (mut scored, mut missing) = (0u64, 0u64);
    for ((q, t), m) in estimates.iter().zip(truth).zip(movement) {
        if !*m {
            continue;
        }
        let Some(t) = t else {
            missing += 1;
            continue;
        };
        let e = if q.is_finite() && q.length_squared() > 0.0 {
            broad_error(*q, *t)
        } else {
            BroadError { total_deg: 180.0, heading_deg: 180.0, inclination_deg: 180.0 }
        };
        total += e.total_deg * e.total_deg;
        heading += e.heading_deg * e.heading_deg;
        incl += e.inclination_deg * e.inclination_deg;
        scored += 1;
    }
    let rms = |sum: f64| if scored == 0 { f64::NAN } else { (sum / scored as f64).sqrt() };
    BroadScore {
        total_rmse_deg: rms(total),
        heading_rmse_deg: rms(heading),
        inclination_rmse_deg: rms(incl),
        scored_samples: scored,
        missing_truth_samples: missing,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec3;

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() < 1e-9
    }

    #[test]
    fn a_pure_heading_error_is_heading_only() {
        let truth = DQuat::from_rotation_y(0.3) * DQuat::from_rotation_x(-0.5);
        // 10 deg about the NED vertical (earth frame), i.e. about ENU z.
        let est = DQuat::from_rotation_z(10f64.to_radians()) * truth;
        let e = broad_error(est, truth);
        assert!(close(e.total_deg, 10.0) && close(e.heading_deg, 10.0), "{e:?}");
        assert!(e.inclination_deg.abs() < 1e-6, "{e:?}");
    }

    #[test]
    fn a_pure_tilt_error_is_inclination_only() {
        let truth = DQuat::from_rotation_z(2.0) * DQuat::from_rotation_x(0.4);
        let est = DQuat::from_axis_angle(DVec3::new(1.0, 1.0, 0.0).normalize(), 5f64.to_radians()) * truth;
        let e = broad_error(est, truth);
        assert!(close(e.total_deg, 5.0) && close(e.inclination_deg, 5.0), "{e:?}");
        assert!(e.heading_deg.abs() < 1e-6, "{e:?}");
        // Sign of the quaternion does not matter.
        assert_eq!(broad_error(-est, truth), e);
    }

    #[test]
    fn rmse_over_movement_only_and_missing_truth_counted() {
        let truth = DQuat::IDENTITY;
        let small = DQuat::from_rotation_x(3f64.to_radians());
        let big = DQuat::from_rotation_x(40f64.to_radians());
        let est = [big, small, small, small];
        let t = [Some(truth), Some(truth), None, Some(truth)];
        let m = [false, true, true, true];
        let s = score(&est, &t, &m);
        assert_eq!((s.scored_samples, s.missing_truth_samples), (2, 1));
        assert!(close(s.total_rmse_deg, 3.0) && close(s.inclination_rmse_deg, 3.0), "{s:?}");
        let none = score(&est, &t, &[false; 4]);
        assert!(none.total_rmse_deg.is_nan());
        let broken = score(&[DQuat::from_xyzw(f64::NAN, 0.0, 0.0, 1.0)], &[Some(truth)], &[true]);
        assert!(close(broken.total_rmse_deg, 180.0));
    }
}
