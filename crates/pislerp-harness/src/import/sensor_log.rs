//! A flight log's sensors as separate timed readings in the project's frames and units (FRD,
//! SI, nT), whatever the log's format, and their assembly into sensor-stream rows at the IMU's
//! clock with each slower sensor's staleness rule (`resample`).

use glam::{DQuat, DVec3};

use super::resample::{Readings, events_onto, held_onto, interpolated_onto, slerped_onto};
use crate::error::CliError;
use crate::io::stream::StreamRow;

/// How long an airspeed reading is held on the IMU rows after its sample time, s.
pub const AIRSPEED_MAX_AGE_S: f64 = 0.5;
/// The longest gap between two reference-attitude samples that is interpolated across, s.
pub const REFERENCE_MAX_GAP_S: f64 = 0.5;

/// One IMU sample: the gyroscope (rad/s) and accelerometer (m/s^2), body FRD.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImuSample {
    /// Gyroscope, rad/s.
    pub gyr_rad_s: DVec3,
    /// Accelerometer specific force, m/s^2.
    pub acc_m_s2: DVec3,
}

/// A log's sensors, each at its own times (s on the log's clock).
#[derive(Debug, Clone, Default)]
pub struct SensorLog {
    /// The IMU: its clock sets the stream's rows.
    pub imu: Readings<ImuSample>,
    /// Magnetometer, nT, body FRD.
    pub mag_nt: Readings<DVec3>,
    /// True airspeed, m/s, as logged (a pitot reads negative at rest).
    pub airspeed_m_s: Readings<f64>,
    /// Position: latitude deg, longitude deg, height m.
    pub position: Readings<[f64; 3]>,
    /// GNSS velocity, NED, m/s.
    pub gps_vel_ned_m_s: Readings<[f64; 3]>,
    /// The log's own attitude estimate, body FRD -> NED.
    pub reference: Readings<DQuat>,
    /// The log's date, decimal year (from GNSS time or given).
    pub decimal_year: Option<f64>,
}

/// The part of a log to import: times on the log's clock, s (`None`: from the start / to the
/// end).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Window {
    /// First time kept.
    pub start_s: Option<f64>,
    /// Last time kept.
    pub end_s: Option<f64>,
}

impl SensorLog {
    /// The sensor-stream rows: one per IMU sample inside `window`, starting at the first IMU
    /// sample at or after the first magnetometer reading (when the log has one, so the filters
    /// start with a heading). `file` names the log in errors.
    pub fn rows(&self, window: Window, file: &str) -> Result<Vec<StreamRow>, CliError> {
        let first_mag = self.mag_nt.t_s.first().copied().unwrap_or(f64::NEG_INFINITY);
        let start = window.start_s.unwrap_or(f64::NEG_INFINITY).max(first_mag);
        let end = window.end_s.unwrap_or(f64::INFINITY);
        let kept: Vec<usize> =
            (0..self.imu.len()).filter(|&i| (start..=end).contains(&self.imu.t_s[i])).collect();
        if kept.len() < 2 {
            return Err(CliError::new(format!(
                "{file}: fewer than two IMU samples between {} and {} s (the log's IMU covers {})",
                fmt_s(start),
                fmt_s(end),
                self.imu_span()
            )));
        }
        let t: Vec<f64> = kept.iter().map(|&i| self.imu.t_s[i]).collect();
        let mag = events_onto(&t, &self.mag_nt);
        let airspeed = held_onto(&t, &self.airspeed_m_s, AIRSPEED_MAX_AGE_S);
        let position = interpolated_onto(&t, &self.position);
        let vel = interpolated_onto(&t, &self.gps_vel_ned_m_s);
        let reference = slerped_onto(&t, &self.reference, REFERENCE_MAX_GAP_S);
        Ok(kept
            .iter()
            .enumerate()
            .map(|(k, &i)| {
                let imu = self.imu.values[i];
                StreamRow {
                    t_s: t[k],
                    gyr_rad_s: imu.gyr_rad_s,
                    acc_m_s2: imu.acc_m_s2,
                    mag_nt: mag[k],
                    airspeed_m_s: airspeed[k],
                    position: position[k],
                    truth: None,
                    vel_ned_m_s: None,
                    reference: reference[k].map(pislerp_quat::canonical),
                    gps_vel_ned_m_s: vel[k].map(DVec3::from_array),
                    decimal_year: self.decimal_year,
                }
            })
            .collect())
    }

    /// The IMU's time span, for messages.
    fn imu_span(&self) -> String {
        match (self.imu.t_s.first(), self.imu.t_s.last()) {
            (Some(a), Some(b)) => format!("{a:.3} to {b:.3} s"),
            _ => "no sample".into(),
        }
    }
}

fn fmt_s(t: f64) -> String {
    if t.is_finite() { format!("{t:.3}") } else { "the end".into() }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn imu_log(n: usize, dt: f64) -> SensorLog {
        let mut log = SensorLog::default();
        for i in 0..n {
            log.imu.push(
                i as f64 * dt,
                ImuSample { gyr_rad_s: DVec3::ZERO, acc_m_s2: DVec3::new(0.0, 0.0, -9.8) },
            );
        }
        log
    }

    #[test]
    fn rows_start_at_the_first_magnetometer_reading_and_honour_the_window() {
        let mut log = imu_log(100, 0.01);
        log.mag_nt.push(0.105, DVec3::X);
        log.mag_nt.push(0.205, DVec3::Y);
        let rows = log.rows(Window { start_s: None, end_s: Some(0.5) }, "x").unwrap();
        assert!((rows[0].t_s - 0.11).abs() < 1e-12);
        assert_eq!(rows[0].mag_nt, Some(DVec3::X));
        assert_eq!(rows.iter().filter(|r| r.mag_nt.is_some()).count(), 2);
        assert!((rows.last().unwrap().t_s - 0.5).abs() < 1e-12);
    }

    #[test]
    fn an_empty_window_is_one_clear_error() {
        let log = imu_log(10, 0.01);
        let e = log.rows(Window { start_s: Some(5.0), end_s: None }, "f.ulg").unwrap_err();
        assert!(e.message.starts_with("f.ulg: fewer than two IMU samples between 5.000"), "{}", e.message);
    }
}
