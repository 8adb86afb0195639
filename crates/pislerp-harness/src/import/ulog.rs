//! PX4 ULog flight logs (`.ulg`) read with the `px4-ulog` crate into a [`SensorLog`].
//!
//! Topics, in order of preference (instance 0 of each):
//! - IMU: `sensor_combined` (`gyro_rad`, `accelerometer_m_s2`, at its `timestamp`): required;
//! - magnetometer: `vehicle_magnetometer.magnetometer_ga`, else `sensor_mag` (`x, y, z`), else
//!   the `magnetometer_ga` fields of older `sensor_combined` layouts (at `timestamp +
//!   magnetometer_timestamp_relative`; a repeated time is the same reading, dropped); gauss x
//!   100,000 = nT;
//! - airspeed: `airspeed.true_airspeed_m_s`, else `airspeed_validated.true_airspeed_m_s`;
//! - position and velocity: `vehicle_gps_position`, else `sensor_gps`, fixes of type 3 (3D) or
//!   better: `lat`/`lon` (1e-7 deg) or `latitude_deg`/`longitude_deg`; height above the
//!   ellipsoid `alt_ellipsoid` (mm) or `altitude_ellipsoid_m`, else the altitude above mean sea
//!   level; `vel_n_m_s, vel_e_m_s, vel_d_m_s`; the date from the first `time_utc_usec`;
//! - reference attitude: `vehicle_attitude.q` (EKF2's body FRD -> NED, scalar first: our
//!   convention, taken as it is).
//!
//! Times: `timestamp_sample` when the topic has it, else `timestamp`, microseconds since boot,
//! written as seconds since boot. PX4 logs body rates and specific force in FRD, so no axis
//! changes. `sensor_combined.gyro_rad` is the mean rate over the sample's `gyro_integral_dt`,
//! which is the stream's gyro convention when the topic is logged at the IMU's full rate (both
//! fixtures are); a log that subsamples it has rows whose gyro covers only the last part of the
//! interval since the previous row.

use std::collections::HashMap;
use std::path::Path;

use glam::{DQuat, DVec3};
use pislerp_igrf::decimal_year_from_ymd;
use px4_ulog::full_parser::{Completeness, MultiId, SomeVec, read_file};

use super::sensor_log::{ImuSample, SensorLog};
use crate::error::CliError;

/// Gauss to nanotesla.
const NT_PER_GAUSS: f64 = 1e5;
/// PX4's marker of a relative timestamp that holds no sample.
const RELATIVE_TIMESTAMP_INVALID: f64 = 2_147_483_647.0;

type Fields = HashMap<String, SomeVec>;

/// A log read: the sensors, the topics they came from, and a warning when the file is
/// incomplete.
#[derive(Debug, Clone)]
pub struct UlogImport {
    /// The sensors.
    pub log: SensorLog,
    /// `sensor -> topic` lines for the report.
    pub sources: Vec<(String, String)>,
    /// One line when the log ends early (its valid prefix is imported).
    pub warning: Option<String>,
}

/// Reads a ULog file; errors name the file and what is wrong in one line.
pub fn read_ulog(path: &Path) -> Result<UlogImport, CliError> {
    let file = path.display().to_string();
    check_magic(path, &file)?;
    let parsed = parse_without_panic(&file)?.map_err(|e| {
        let why = e.to_string();
        let why = why.lines().next().unwrap_or("unreadable");
        CliError::new(format!("{file}: not a readable PX4 ULog file ({why})"))
    })?;
    let warning = match &parsed.completeness {
        Completeness::Complete => None,
        Completeness::Truncated => {
            Some(format!("{file}: the log is truncated; importing the data before the cut"))
        }
        Completeness::MalformedRecord(why) => {
            Some(format!("{file}: a malformed record ({why}); importing the data before it"))
        }
    };
    if parsed.messages.is_empty() && parsed.completeness.is_incomplete() {
        return Err(CliError::new(format!(
            "{file}: the log ends before its first data message (truncated ULog)"
        )));
    }
    let topic = |name: &str| parsed.messages.get(name).and_then(|m| m.get(&MultiId::new(0)));
    let mut log = SensorLog::default();
    let mut sources = Vec::new();

    let imu = topic("sensor_combined").ok_or_else(|| {
        CliError::new(format!("{file}: no sensor_combined topic (the IMU) in the log; was it logged?"))
    })?;
    let t_us = column(imu, "timestamp", &file, "sensor_combined")?;
    let gyr = vec3(imu, "gyro_rad", &file, "sensor_combined")?;
    let acc = vec3(imu, "accelerometer_m_s2", &file, "sensor_combined")?;
    let mut dropped = 0usize;
    for i in 0..t_us.len() {
        if !log.imu.push(t_us[i] / 1e6, ImuSample { gyr_rad_s: gyr[i], acc_m_s2: acc[i] }) {
            dropped += 1;
        }
    }
    sources.push((
        "IMU".into(),
        format!("sensor_combined ({} samples, {dropped} repeated times dropped)", log.imu.len()),
    ));

    if let Some(m) = topic("vehicle_magnetometer") {
        let t = sample_times(m, &file, "vehicle_magnetometer")?;
        let v = vec3(m, "magnetometer_ga", &file, "vehicle_magnetometer")?;
        fill(&mut log.mag_nt, &t, v.iter().map(|b| *b * NT_PER_GAUSS));
        sources.push(("magnetometer".into(), "vehicle_magnetometer".into()));
    } else if let Some(m) = topic("sensor_mag") {
        let t = sample_times(m, &file, "sensor_mag")?;
        let (x, y, z) = (
            column(m, "x", &file, "sensor_mag")?,
            column(m, "y", &file, "sensor_mag")?,
            column(m, "z", &file, "sensor_mag")?,
        );
        fill(&mut log.mag_nt, &t, (0..t.len()).map(|i| DVec3::new(x[i], y[i], z[i]) * NT_PER_GAUSS));
        sources.push(("magnetometer".into(), "sensor_mag".into()));
    } else if imu.contains_key("magnetometer_ga[0]") {
        let rel = column(imu, "magnetometer_timestamp_relative", &file, "sensor_combined")?;
        let v = vec3(imu, "magnetometer_ga", &file, "sensor_combined")?;
        for i in 0..t_us.len() {
            if rel[i] != RELATIVE_TIMESTAMP_INVALID {
                log.mag_nt.push((t_us[i] + rel[i]) / 1e6, v[i] * NT_PER_GAUSS);
            }
        }
        sources.push(("magnetometer".into(), "sensor_combined.magnetometer_ga".into()));
    }

    for name in ["airspeed", "airspeed_validated"] {
        if let Some(a) = topic(name).filter(|a| a.contains_key("true_airspeed_m_s")) {
            let t = sample_times(a, &file, name)?;
            let v = column(a, "true_airspeed_m_s", &file, name)?;
            fill(&mut log.airspeed_m_s, &t, v.into_iter());
            sources.push(("airspeed".into(), format!("{name}.true_airspeed_m_s")));
            break;
        }
    }

    for name in ["vehicle_gps_position", "sensor_gps"] {
        if let Some(g) = topic(name) {
            read_gps(g, &file, name, &mut log)?;
            sources.push(("position".into(), name.into()));
            break;
        }
    }

    if let Some(a) = topic("vehicle_attitude") {
        let t = sample_times(a, &file, "vehicle_attitude")?;
        let q: Vec<Vec<f64>> = (0..4)
            .map(|k| column(a, &format!("q[{k}]"), &file, "vehicle_attitude"))
            .collect::<Result<_, _>>()?;
        let quats = (0..t.len()).map(|i| DQuat::from_xyzw(q[1][i], q[2][i], q[3][i], q[0][i]));
        for (t, q) in t.iter().zip(quats) {
            // An unset estimator (all zeros) or a non-finite sample is no reference.
            if let Some(q) = pislerp_quat::try_normalize(q) {
                log.reference.push(*t, q);
            }
        }
        sources.push(("reference attitude".into(), "vehicle_attitude (EKF2)".into()));
    }
    Ok(UlogImport { log, sources, warning })
}

/// `px4-ulog`'s parser, with a panic inside it (seen on corrupted records: a slice index out of
/// range) turned into one error line instead of a crash; its message is kept off stderr.
fn parse_without_panic(file: &str) -> Result<std::io::Result<px4_ulog::full_parser::ParsedData>, CliError> {
    let previous = std::panic::take_hook();
    std::panic::set_hook(Box::new(|_| {}));
    let result = std::panic::catch_unwind(|| read_file(file));
    std::panic::set_hook(previous);
    result.map_err(|_| CliError::new(format!("{file}: a corrupted record the ULog parser cannot read")))
}

/// The first bytes of every ULog file: `ULog` and the format's magic.
const ULOG_MAGIC: [u8; 7] = [b'U', b'L', b'o', b'g', 0x01, 0x12, 0x35];

/// Opens the file and checks its magic, for a one-line error before parsing.
fn check_magic(path: &Path, file: &str) -> Result<(), CliError> {
    use std::io::Read;
    let mut head = Vec::with_capacity(7);
    std::fs::File::open(path)
        .and_then(|f| f.take(7).read_to_end(&mut head))
        .map_err(|e| CliError::new(format!("{file}: cannot read: {e}")))?;
    if head.len() < ULOG_MAGIC.len() {
        return Err(CliError::new(format!(
            "{file}: {} bytes: too short for a ULog file (truncated?)",
            head.len()
        )));
    }
    if head != ULOG_MAGIC {
        return Err(CliError::new(format!(
            "{file}: not a PX4 ULog file (it does not start with the ULog magic `ULog\\x01\\x12\\x35`)"
        )));
    }
    Ok(())
}

/// The fixes (type >= 3) of a GNSS topic: position, velocity and the date of the first UTC time.
fn read_gps(g: &Fields, file: &str, topic: &str, log: &mut SensorLog) -> Result<(), CliError> {
    let t = sample_times(g, file, topic)?;
    let fix = column(g, "fix_type", file, topic)?;
    let (lat, lon) = if g.contains_key("latitude_deg") {
        (column(g, "latitude_deg", file, topic)?, column(g, "longitude_deg", file, topic)?)
    } else {
        let scale = |v: Vec<f64>| v.into_iter().map(|x| x * 1e-7).collect::<Vec<_>>();
        (scale(column(g, "lat", file, topic)?), scale(column(g, "lon", file, topic)?))
    };
    let alt_m =
        [("altitude_ellipsoid_m", 1.0), ("alt_ellipsoid", 1e-3), ("altitude_msl_m", 1.0), ("alt", 1e-3)]
            .into_iter()
            .find(|(name, _)| g.contains_key(*name))
            .map(|(name, scale)| {
                column(g, name, file, topic).map(|v| v.into_iter().map(|x| x * scale).collect::<Vec<_>>())
            })
            .ok_or_else(|| CliError::new(format!("{file}: topic {topic}: no altitude field")))??;
    let vel: Vec<Vec<f64>> = ["vel_n_m_s", "vel_e_m_s", "vel_d_m_s"]
        .iter()
        .map(|n| column(g, n, file, topic))
        .collect::<Result<_, _>>()?;
    let utc_us = g.get("time_utc_usec").map(to_f64);
    for i in 0..t.len() {
        if fix[i] < 3.0 {
            continue;
        }
        let p = [lat[i], lon[i], alt_m[i]];
        if p.iter().all(|x| x.is_finite()) && log.position.push(t[i], p) {
            log.gps_vel_ned_m_s.push(t[i], [vel[0][i], vel[1][i], vel[2][i]]);
        }
        if log.decimal_year.is_none()
            && let Some(utc) = utc_us.as_ref().map(|u| u[i]).filter(|u| *u > 0.0)
        {
            log.decimal_year = decimal_year_of_unix_us(utc);
        }
    }
    Ok(())
}

/// The decimal year of a time in microseconds since 1970-01-01 UTC.
pub fn decimal_year_of_unix_us(unix_us: f64) -> Option<f64> {
    let days = (unix_us / 86_400e6).floor();
    let day_fraction = unix_us / 86_400e6 - days;
    // Civil date of a day count (proleptic Gregorian; H. Hinnant's days_from_civil inverse).
    let z = days as i64 + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = (doy - (153 * mp + 2) / 5 + 1) as u32;
    let month = if mp < 10 { mp + 3 } else { mp - 9 } as u32;
    let year = (yoe + era * 400 + i64::from(month <= 2)) as i32;
    let days_in_year = if pislerp_igrf::date::is_leap_year(year) { 366.0 } else { 365.0 };
    decimal_year_from_ymd(year, month, day).ok().map(|y| y + day_fraction / days_in_year)
}

/// Sample times of a topic, s: `timestamp_sample` when present, else `timestamp`.
fn sample_times(fields: &Fields, file: &str, topic: &str) -> Result<Vec<f64>, CliError> {
    let name = if fields.contains_key("timestamp_sample") { "timestamp_sample" } else { "timestamp" };
    Ok(column(fields, name, file, topic)?.into_iter().map(|us| us / 1e6).collect())
}

fn fill<T>(readings: &mut super::resample::Readings<T>, t_s: &[f64], values: impl Iterator<Item = T>) {
    for (t, v) in t_s.iter().zip(values) {
        readings.push(*t, v);
    }
}

/// A field of a topic as numbers.
fn column(fields: &Fields, name: &str, file: &str, topic: &str) -> Result<Vec<f64>, CliError> {
    fields
        .get(name)
        .map(to_f64)
        .ok_or_else(|| CliError::new(format!("{file}: topic {topic} has no field `{name}`")))
}

/// The fields `name[0..3]` of a topic as vectors.
fn vec3(fields: &Fields, name: &str, file: &str, topic: &str) -> Result<Vec<DVec3>, CliError> {
    let [x, y, z] = [0, 1, 2].map(|k| column(fields, &format!("{name}[{k}]"), file, topic));
    let (x, y, z) = (x?, y?, z?);
    Ok((0..x.len().min(y.len()).min(z.len())).map(|i| DVec3::new(x[i], y[i], z[i])).collect())
}

fn to_f64(v: &SomeVec) -> Vec<f64> {
    fn cast<T: Copy + Into<f64>>(v: &[T]) -> Vec<f64> {
        v.iter().map(|&x| x.into()).collect()
    }
    match v {
        SomeVec::Int8(v) => cast(v),
        SomeVec::UInt8(v) => cast(v),
        SomeVec::Int16(v) => cast(v),
        SomeVec::UInt16(v) => cast(v),
        SomeVec::Int32(v) => cast(v),
        SomeVec::UInt32(v) => cast(v),
        // 64-bit integers (microsecond clocks) are exact in f64 below 2^53 us (285 years).
        SomeVec::Int64(v) => v.iter().map(|&x| x as f64).collect(),
        SomeVec::UInt64(v) => v.iter().map(|&x| x as f64).collect(),
        SomeVec::Float(v) => cast(v),
        SomeVec::Double(v) => v.clone(),
        SomeVec::Bool(v) => v.iter().map(|&b| f64::from(u8::from(b))).collect(),
        SomeVec::Char(v) => v.iter().map(|&c| f64::from(u32::from(c))).collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unix_time_to_decimal_year() {
        // 2021-04-21 06:30:58 UTC (the GNSS time of the small PX4 fixture).
        let y = decimal_year_of_unix_us(1_618_986_658_600_345.0).unwrap();
        let expected = decimal_year_from_ymd(2021, 4, 21).unwrap()
            + (6.0 * 3600.0 + 30.0 * 60.0 + 58.6) / 86_400.0 / 365.0;
        assert!((y - expected).abs() < 1e-8, "{y} vs {expected}");
        assert_eq!(decimal_year_of_unix_us(0.0), Some(1970.0));
        // A leap day.
        assert_eq!(decimal_year_of_unix_us(951_782_400e6), decimal_year_from_ymd(2000, 2, 29).ok());
    }
}
