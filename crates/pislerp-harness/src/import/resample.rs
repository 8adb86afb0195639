//! Slower sensors placed onto the IMU rows, each by its own staleness rule (CONVENTIONS.md,
//! "Sensor stream CSV"):
//!
//! - [`events_onto`] (magnetometer): each reading goes to the first IMU row at or after its
//!   sample time and the other rows stay empty, so a reading is never repeated as if new (two
//!   readings on one row: the later wins);
//! - [`held_onto`] (airspeed): the latest reading at or before the row, while it is at most
//!   `max_age_s` old; empty after that;
//! - [`interpolated_onto`] (position, GNSS velocity): linear between the readings around the
//!   row, the first reading before it and the last after it;
//! - [`slerped_onto`] (reference attitude): spherical interpolation between the samples around
//!   the row when they are at most `max_gap_s` apart; empty outside the samples and across
//!   longer gaps.
//!
//! Readings are `(t_s, value)` in increasing time; the IMU times are increasing.

use glam::DQuat;

/// One sensor's readings: sample times (s, increasing) and values.
#[derive(Debug, Clone, PartialEq)]
pub struct Readings<T> {
    /// Sample times, s.
    pub t_s: Vec<f64>,
    /// The reading at each time.
    pub values: Vec<T>,
}

impl<T> Default for Readings<T> {
    fn default() -> Self {
        Self { t_s: Vec::new(), values: Vec::new() }
    }
}

impl<T> Readings<T> {
    /// Adds a reading; one at or before the last time (a repeated or out-of-order sample) is
    /// dropped and counted as `false`.
    pub fn push(&mut self, t_s: f64, value: T) -> bool {
        if !t_s.is_finite() || self.t_s.last().is_some_and(|&last| t_s <= last) {
            return false;
        }
        self.t_s.push(t_s);
        self.values.push(value);
        true
    }

    /// Number of readings.
    pub fn len(&self) -> usize {
        self.t_s.len()
    }

    /// `true` with no reading.
    pub fn is_empty(&self) -> bool {
        self.t_s.is_empty()
    }
}

/// Each reading on the first IMU row at or after its time; `None` elsewhere.
pub fn events_onto<T: Copy>(imu_t_s: &[f64], readings: &Readings<T>) -> Vec<Option<T>> {
    let mut out = vec![None; imu_t_s.len()];
    let mut row = 0;
    for (&t, &v) in readings.t_s.iter().zip(&readings.values) {
        while row < imu_t_s.len() && imu_t_s[row] < t {
            row += 1;
        }
        if row == imu_t_s.len() {
            break;
        }
        out[row] = Some(v);
    }
    out
}

/// The latest reading at or before each row while it is at most `max_age_s` old.
pub fn held_onto<T: Copy>(imu_t_s: &[f64], readings: &Readings<T>, max_age_s: f64) -> Vec<Option<T>> {
    let mut next = 0;
    imu_t_s
        .iter()
        .map(|&t| {
            while next < readings.len() && readings.t_s[next] <= t {
                next += 1;
            }
            let latest = next.checked_sub(1)?;
            (t - readings.t_s[latest] <= max_age_s).then_some(readings.values[latest])
        })
        .collect()
}

/// The index `i` with `t[i] <= x < t[i + 1]` for each row, walked forward (`None`: before the
/// first reading).
fn bracket_walk(readings_t_s: &[f64], imu_t_s: &[f64]) -> Vec<Option<usize>> {
    let mut next = 0;
    imu_t_s
        .iter()
        .map(|&t| {
            while next < readings_t_s.len() && readings_t_s[next] <= t {
                next += 1;
            }
            next.checked_sub(1)
        })
        .collect()
}

/// Linear interpolation of `N` numbers between readings, clamped to the first and last reading;
/// empty without readings.
pub fn interpolated_onto<const N: usize>(
    imu_t_s: &[f64],
    readings: &Readings<[f64; N]>,
) -> Vec<Option<[f64; N]>> {
    if readings.is_empty() {
        return vec![None; imu_t_s.len()];
    }
    let (t, v) = (&readings.t_s, &readings.values);
    bracket_walk(t, imu_t_s)
        .into_iter()
        .zip(imu_t_s)
        .map(|(i, &x)| {
            Some(match i {
                None => v[0],
                Some(i) if i + 1 == t.len() => v[i],
                Some(i) => {
                    let f = (x - t[i]) / (t[i + 1] - t[i]);
                    std::array::from_fn(|k| v[i][k] + f * (v[i + 1][k] - v[i][k]))
                }
            })
        })
        .collect()
}

/// Spherical interpolation between attitude samples at most `max_gap_s` apart; a row exactly on
/// a sample takes it; empty outside the samples and across longer gaps.
pub fn slerped_onto(imu_t_s: &[f64], readings: &Readings<DQuat>, max_gap_s: f64) -> Vec<Option<DQuat>> {
    let (t, q) = (&readings.t_s, &readings.values);
    bracket_walk(t, imu_t_s)
        .into_iter()
        .zip(imu_t_s)
        .map(|(i, &x)| {
            let i = i?;
            if x == t[i] {
                return Some(q[i]);
            }
            let j = i + 1;
            if j == t.len() || t[j] - t[i] > max_gap_s {
                return None;
            }
            Some(pislerp_quat::slerp(q[i], q[j], (x - t[i]) / (t[j] - t[i])))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn readings<T: Copy>(items: &[(f64, T)]) -> Readings<T> {
        let mut r = Readings::default();
        for &(t, v) in items {
            assert!(r.push(t, v));
        }
        r
    }

    #[test]
    fn an_event_lands_once_on_the_first_row_at_or_after_it() {
        let imu = [0.0, 0.01, 0.02, 0.03, 0.04];
        let mag = readings(&[(0.005, 1), (0.02, 2), (0.021, 3), (0.022, 4), (0.5, 9)]);
        assert_eq!(events_onto(&imu, &mag), vec![None, Some(1), Some(2), Some(4), None]);
    }

    #[test]
    fn a_held_value_expires() {
        let imu = [0.0, 0.1, 0.2, 0.7, 0.8];
        let speed = readings(&[(0.05, 10.0), (0.2, 11.0)]);
        assert_eq!(held_onto(&imu, &speed, 0.5), vec![None, Some(10.0), Some(11.0), Some(11.0), None]);
    }

    #[test]
    fn interpolation_is_linear_and_clamped_at_the_ends() {
        let imu = [0.0, 1.5, 2.0, 9.0];
        let pos = readings(&[(1.0, [10.0, 0.0]), (2.0, [20.0, 2.0])]);
        assert_eq!(
            interpolated_onto(&imu, &pos),
            vec![Some([10.0, 0.0]), Some([15.0, 1.0]), Some([20.0, 2.0]), Some([20.0, 2.0])]
        );
        assert_eq!(interpolated_onto::<1>(&imu, &Readings::default()), vec![None; 4]);
    }

    #[test]
    fn slerp_fills_short_gaps_only() {
        let a = DQuat::IDENTITY;
        let b = DQuat::from_rotation_z(0.2);
        let imu = [-1.0, 0.0, 0.05, 0.1, 0.15, 1.5];
        let att = readings(&[(0.0, a), (0.1, b), (1.2, a)]);
        let out = slerped_onto(&imu, &att, 0.5);
        assert_eq!(out[0], None);
        assert_eq!(out[1], Some(a));
        let mid = out[2].unwrap();
        assert!(pislerp_quat::angle_between(mid, DQuat::from_rotation_z(0.1)) < 1e-12);
        assert_eq!(out[3], Some(b));
        assert_eq!(out[4], None, "0.1 -> 1.2 is a gap longer than 0.5 s");
        assert_eq!(out[5], None, "after the last sample");
    }

    #[test]
    fn repeated_and_backward_times_are_dropped() {
        let mut r = Readings::default();
        assert!(r.push(1.0, 1));
        assert!(!r.push(1.0, 2));
        assert!(!r.push(0.5, 3));
        assert!(!r.push(f64::NAN, 4));
        assert_eq!(r.len(), 1);
    }
}
