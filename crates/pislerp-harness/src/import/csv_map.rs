//! Any CSV flight log read through a column map (TOML, keys in `configs/import/README.md`): which
//! column holds the time and in which unit, each sensor's columns, unit and axes, the airspeed,
//! the position and the reference attitude. A sensor may live in its own file (ArduPilot's
//! mavlogdump writes one CSV per message type) and have its own time column; a row whose time is
//! not later than the sensor's previous reading is a repeat, not a new reading (logs that repeat
//! the last value of a slow sensor on every row).

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use glam::{DQuat, DVec3};
use pislerp_igrf::parse_date;
use pislerp_quat::{EulerZyx, from_euler_zyx};
use serde::Deserialize;

use super::axes::{BodyDirection, EarthFrame, attitude_to_ned_frd, is_rotation, to_frd};
use super::mag_scale::fit_sphere;
use super::resample::Readings;
use super::sensor_log::{ImuSample, SensorLog};
use crate::error::CliError;
use crate::io::read_toml;
use crate::io::stream::StreamRow;
use crate::scenario::reference::{FieldConfig, reference_field};

const FRD: [BodyDirection; 3] = [BodyDirection::Forward, BodyDirection::Right, BodyDirection::Down];

/// The map file.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ColumnMap {
    /// Field separator, one character or `tab` (default `,`).
    delimiter: Option<String>,
    /// The log's date (decimal year or ISO date), for the geomagnetic model.
    date: Option<toml::Value>,
    time: TimeMap,
    gyro: VectorMap<GyroUnit>,
    acc: VectorMap<AccUnit>,
    mag: Option<VectorMap<MagUnit>>,
    airspeed: Option<AirspeedMap>,
    position: Option<PositionMap>,
    reference: Option<ReferenceMap>,
    /// Where and when, for `[mag] unit = "counts"` without positions and date.
    field: Option<FieldConfig>,
}

/// Only the rows whose `column` equals `equals` (an instance number, say).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct Select {
    column: String,
    equals: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct TimeMap {
    column: String,
    unit: TimeUnit,
    select: Option<Select>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct VectorMap<U> {
    file: Option<PathBuf>,
    time: Option<String>,
    select: Option<Select>,
    columns: [String; 3],
    unit: U,
    axes: Option<[BodyDirection; 3]>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct AirspeedMap {
    file: Option<PathBuf>,
    time: Option<String>,
    select: Option<Select>,
    column: String,
    unit: SpeedUnit,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct PositionMap {
    file: Option<PathBuf>,
    time: Option<String>,
    select: Option<Select>,
    /// Latitude, longitude, height.
    columns: [String; 3],
    lat_lon_unit: LatLonUnit,
    alt_unit: LengthUnit,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ReferenceMap {
    file: Option<PathBuf>,
    time: Option<String>,
    select: Option<Select>,
    /// Scalar-first quaternion columns, body -> earth.
    quaternion: Option<[String; 4]>,
    /// Z-Y-X Euler angle columns: roll, pitch, yaw.
    euler: Option<[String; 3]>,
    /// Unit of the Euler angles.
    unit: Option<AngleUnit>,
    #[serde(default)]
    earth: EarthFrame,
    axes: Option<[BodyDirection; 3]>,
}

#[derive(Debug, Clone, Copy, Deserialize)]
enum TimeUnit {
    #[serde(rename = "s")]
    S,
    #[serde(rename = "ms")]
    Ms,
    #[serde(rename = "us")]
    Us,
    #[serde(rename = "ns")]
    Ns,
}

#[derive(Debug, Clone, Copy, Deserialize)]
enum GyroUnit {
    #[serde(rename = "rad/s")]
    RadS,
    #[serde(rename = "deg/s")]
    DegS,
}

#[derive(Debug, Clone, Copy, Deserialize)]
enum AccUnit {
    #[serde(rename = "m/s2")]
    MS2,
    #[serde(rename = "g")]
    G,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
enum MagUnit {
    #[serde(rename = "nt")]
    Nt,
    #[serde(rename = "ut")]
    Ut,
    #[serde(rename = "mgauss")]
    Mgauss,
    #[serde(rename = "gauss")]
    Gauss,
    /// Unscaled: scaled to the reference field's strength after a sphere fit.
    #[serde(rename = "counts")]
    Counts,
}

#[derive(Debug, Clone, Copy, Deserialize)]
enum SpeedUnit {
    #[serde(rename = "m/s")]
    MS,
    #[serde(rename = "km/h")]
    KmH,
    #[serde(rename = "knots")]
    Knots,
}

#[derive(Debug, Clone, Copy, Deserialize)]
enum LatLonUnit {
    #[serde(rename = "deg")]
    Deg,
    #[serde(rename = "1e-7deg")]
    Deg1e7,
}

#[derive(Debug, Clone, Copy, Deserialize)]
enum LengthUnit {
    #[serde(rename = "m")]
    M,
    #[serde(rename = "cm")]
    Cm,
    #[serde(rename = "mm")]
    Mm,
}

#[derive(Debug, Clone, Copy, Deserialize)]
enum AngleUnit {
    #[serde(rename = "rad")]
    Rad,
    #[serde(rename = "deg")]
    Deg,
}

fn time_scale(u: TimeUnit) -> f64 {
    match u {
        TimeUnit::S => 1.0,
        TimeUnit::Ms => 1e-3,
        TimeUnit::Us => 1e-6,
        TimeUnit::Ns => 1e-9,
    }
}

/// Standard gravity, m/s^2 per g.
const G_M_S2: f64 = 9.80665;

/// A CSV log read through its map: the sensors, where each came from, and the magnetometer's
/// scaling still to do (unit `counts`).
#[derive(Debug)]
pub struct MappedImport {
    /// The sensors.
    pub log: SensorLog,
    /// `sensor -> columns` lines for the report.
    pub sources: Vec<(String, String)>,
    /// `Some` when the magnetometer is in counts: the `[field]` table, if any, for its scaling.
    pub mag_counts: Option<Option<FieldConfig>>,
}

/// One CSV file held in memory: header and records with their line numbers.
struct Table {
    name: String,
    header: csv::StringRecord,
    records: Vec<(u64, csv::StringRecord)>,
}

impl Table {
    fn read(path: &Path, delimiter: u8) -> Result<Self, CliError> {
        let name = path.display().to_string();
        let mut reader = csv::ReaderBuilder::new()
            .delimiter(delimiter)
            .flexible(true)
            .from_path(path)
            .map_err(|e| CliError::new(format!("{name}: cannot open: {e}")))?;
        let header = reader
            .headers()
            .map_err(|e| CliError::new(format!("{name}: line 1: cannot read the header: {e}")))?
            .clone();
        let mut records = Vec::new();
        for record in reader.records() {
            let record = record.map_err(|e| {
                let line = e.position().map_or(0, |p| p.line());
                CliError::new(format!("{name}: line {line}: {e}"))
            })?;
            let line = record.position().map_or(0, |p| p.line());
            records.push((line, record));
        }
        Ok(Self { name, header, records })
    }

    fn index(&self, column: &str, map: &str, key: &str) -> Result<usize, CliError> {
        self.header.iter().position(|h| h.trim() == column).ok_or_else(|| {
            CliError::new(format!("{map}: {key}: `{column}` is not a column of {} (line 1)", self.name))
        })
    }
}

/// Where one sensor's readings are: file, time column, row filter, value columns.
struct Source<'a> {
    key: &'a str,
    file: Option<&'a PathBuf>,
    time: Option<&'a String>,
    select: Option<&'a Select>,
    /// `(map key, column)`: the key names the column in errors.
    columns: Vec<(&'a str, &'a str)>,
}

/// Reads the files a map names, each once.
struct Reader<'a> {
    map_name: String,
    log: &'a Path,
    delimiter: u8,
    time: &'a TimeMap,
    tables: HashMap<PathBuf, Table>,
}

impl Reader<'_> {
    /// The rows of a source with every value present, as `(t_s, values)`. A field that is not a
    /// number is an error naming the file, line and column.
    fn readings(&mut self, s: &Source) -> Result<Vec<(f64, Vec<f64>)>, CliError> {
        let path = match s.file {
            Some(f) => self.log.parent().unwrap_or(Path::new("")).join(f),
            None => self.log.to_path_buf(),
        };
        if !self.tables.contains_key(&path) {
            let table = Table::read(&path, self.delimiter)?;
            self.tables.insert(path.clone(), table);
        }
        let table = &self.tables[&path];
        let map = &self.map_name;
        let time_col = s.time.unwrap_or(&self.time.column);
        let t_ix = table.index(time_col, map, &format!("[{}] time", s.key))?;
        let sel = match s.select {
            Some(sel) => Some((table.index(&sel.column, map, &format!("[{}] select", s.key))?, sel.equals)),
            None => None,
        };
        let ix: Vec<usize> = s
            .columns
            .iter()
            .map(|(key, c)| table.index(c, map, &format!("[{key}] columns")))
            .collect::<Result<_, _>>()?;
        let scale = time_scale(self.time.unit);
        let number = |rec: &csv::StringRecord, line: u64, i: usize| -> Result<Option<f64>, CliError> {
            let text = rec.get(i).unwrap_or("").trim();
            if text.is_empty() {
                return Ok(None);
            }
            text.parse::<f64>().map(Some).map_err(|_| {
                let name = table.header.get(i).unwrap_or("?").trim();
                CliError::new(format!(
                    "{}: line {line}: column `{name}`: expected a number, got `{text}`",
                    table.name
                ))
            })
        };
        let mut out = Vec::with_capacity(table.records.len());
        'rows: for (line, rec) in &table.records {
            if let Some((si, want)) = sel
                && number(rec, *line, si)? != Some(want)
            {
                continue;
            }
            let Some(t) = number(rec, *line, t_ix)? else { continue };
            let mut values = Vec::with_capacity(ix.len());
            for &i in &ix {
                match number(rec, *line, i)? {
                    Some(v) => values.push(v),
                    None => continue 'rows,
                }
            }
            out.push((t * scale, values));
        }
        Ok(out)
    }
}

fn axes_matrix(axes: Option<[BodyDirection; 3]>, map: &str, key: &str) -> Result<glam::DMat3, CliError> {
    to_frd(axes.unwrap_or(FRD), &format!("{map}: [{key}]")).map_err(CliError::new)
}

fn v3(v: &[f64]) -> DVec3 {
    DVec3::new(v[0], v[1], v[2])
}

/// Reads `file` through the map `map_path`.
pub fn read_mapped_csv(file: &Path, map_path: &Path) -> Result<MappedImport, CliError> {
    let map: ColumnMap = read_toml(map_path)?;
    let map_name = map_path.display().to_string();
    let delimiter = match map.delimiter.as_deref() {
        None => b',',
        Some("tab") => b'\t',
        Some(d) if d.len() == 1 => d.as_bytes()[0],
        Some(d) => {
            return Err(CliError::new(format!(
                "{map_name}: delimiter `{d}`: expected one character or `tab`"
            )));
        }
    };
    // Every axis mapping checked before any data is read.
    let mag_axes = match &map.mag {
        Some(m) => Some(axes_matrix(m.axes, &map_name, "mag")?),
        None => None,
    };
    let mut reader =
        Reader { map_name: map_name.clone(), log: file, delimiter, time: &map.time, tables: HashMap::new() };
    let mut log = SensorLog::default();
    let mut sources = Vec::new();

    // The IMU: gyro and accelerometer on the rows of the time column.
    let (g, a) = (&map.gyro, &map.acc);
    let mut columns: Vec<(&str, &str)> = g.columns.iter().map(|c| ("gyro", c.as_str())).collect();
    columns.extend(a.columns.iter().map(|c| ("acc", c.as_str())));
    let imu_source =
        Source { key: "time", file: None, time: None, select: map.time.select.as_ref(), columns };
    let (gm, am) = (axes_matrix(g.axes, &map_name, "gyro")?, axes_matrix(a.axes, &map_name, "acc")?);
    let gyr_scale = match g.unit {
        GyroUnit::RadS => 1.0,
        GyroUnit::DegS => std::f64::consts::PI / 180.0,
    };
    let acc_scale = match a.unit {
        AccUnit::MS2 => 1.0,
        AccUnit::G => G_M_S2,
    };
    let mut repeated = 0usize;
    for (t, v) in reader.readings(&imu_source)? {
        let sample =
            ImuSample { gyr_rad_s: gm * v3(&v[..3]) * gyr_scale, acc_m_s2: am * v3(&v[3..]) * acc_scale };
        if !log.imu.push(t, sample) {
            repeated += 1;
        }
    }
    if log.imu.is_empty() {
        return Err(CliError::new(format!(
            "{}: no IMU rows (every row lacks a time, gyro or accelerometer value)",
            file.display()
        )));
    }
    sources.push(("IMU".into(), format!("{} rows ({repeated} with a repeated time dropped)", log.imu.len())));

    let mut mag_counts = None;
    if let Some(m) = &map.mag {
        let columns = m.columns.iter().map(|c| ("mag", c.as_str())).collect();
        let src = Source {
            key: "mag",
            file: m.file.as_ref(),
            time: m.time.as_ref(),
            select: m.select.as_ref(),
            columns,
        };
        let mm = mag_axes.unwrap_or(glam::DMat3::IDENTITY);
        let scale = match m.unit {
            MagUnit::Nt | MagUnit::Counts => 1.0,
            MagUnit::Ut => 1e3,
            MagUnit::Mgauss => 1e2,
            MagUnit::Gauss => 1e5,
        };
        fill(&mut log.mag_nt, reader.readings(&src)?, |v| mm * v3(v) * scale);
        if m.unit == MagUnit::Counts {
            mag_counts = Some(map.field.clone());
        }
        sources.push(("magnetometer".into(), m.columns.join(", ")));
    }
    if let Some(s) = &map.airspeed {
        let src = Source {
            key: "airspeed",
            file: s.file.as_ref(),
            time: s.time.as_ref(),
            select: s.select.as_ref(),
            columns: vec![("airspeed", s.column.as_str())],
        };
        let scale = match s.unit {
            SpeedUnit::MS => 1.0,
            SpeedUnit::KmH => 1.0 / 3.6,
            SpeedUnit::Knots => 1852.0 / 3600.0,
        };
        fill(&mut log.airspeed_m_s, reader.readings(&src)?, |v| v[0] * scale);
        sources.push(("airspeed".into(), s.column.clone()));
    }
    if let Some(p) = &map.position {
        let columns = p.columns.iter().map(|c| ("position", c.as_str())).collect();
        let src = Source {
            key: "position",
            file: p.file.as_ref(),
            time: p.time.as_ref(),
            select: p.select.as_ref(),
            columns,
        };
        let deg = match p.lat_lon_unit {
            LatLonUnit::Deg => 1.0,
            LatLonUnit::Deg1e7 => 1e-7,
        };
        let m = match p.alt_unit {
            LengthUnit::M => 1.0,
            LengthUnit::Cm => 1e-2,
            LengthUnit::Mm => 1e-3,
        };
        fill(&mut log.position, reader.readings(&src)?, |v| [v[0] * deg, v[1] * deg, v[2] * m]);
        sources.push(("position".into(), p.columns.join(", ")));
    }
    if let Some(r) = &map.reference {
        read_reference(&mut reader, r, &map_name, &mut log.reference)?;
        sources.push(("reference attitude".into(), "the map's [reference]".into()));
    }
    if let Some(d) = &map.date {
        let year = match d {
            toml::Value::Float(y) => Ok(*y),
            toml::Value::Integer(y) => Ok(*y as f64),
            toml::Value::String(s) => parse_date(s).map_err(|e| e.to_string()),
            other => Err(format!("expected a decimal year or an ISO date, got {other}")),
        }
        .map_err(|e| CliError::new(format!("{map_name}: date: {e}")))?;
        log.decimal_year = Some(year);
    }
    Ok(MappedImport { log, sources, mag_counts })
}

fn read_reference(
    reader: &mut Reader,
    r: &ReferenceMap,
    map: &str,
    out: &mut Readings<DQuat>,
) -> Result<(), CliError> {
    let body = axes_matrix(r.axes, map, "reference")?;
    if !is_rotation(body) {
        return Err(CliError::new(format!(
            "{map}: [reference] axes: a left-handed set; an attitude's body axes must be right-handed"
        )));
    }
    let (columns, euler_scale): (Vec<(&str, &str)>, Option<f64>) = match (&r.quaternion, &r.euler, r.unit) {
        (Some(q), None, _) => (q.iter().map(|c| ("reference", c.as_str())).collect(), None),
        (None, Some(e), Some(u)) => {
            let s = match u {
                AngleUnit::Rad => 1.0,
                AngleUnit::Deg => std::f64::consts::PI / 180.0,
            };
            (e.iter().map(|c| ("reference", c.as_str())).collect(), Some(s))
        }
        (None, Some(_), None) => {
            return Err(CliError::new(format!(
                "{map}: [reference]: Euler angles need `unit` (\"rad\" or \"deg\")"
            )));
        }
        _ => {
            return Err(CliError::new(format!(
                "{map}: [reference]: give exactly one of `quaternion` or `euler`"
            )));
        }
    };
    let src = Source {
        key: "reference",
        file: r.file.as_ref(),
        time: r.time.as_ref(),
        select: r.select.as_ref(),
        columns,
    };
    for (t, v) in reader.readings(&src)? {
        let q_log = match euler_scale {
            Some(s) => {
                from_euler_zyx(EulerZyx { roll_rad: v[0] * s, pitch_rad: v[1] * s, yaw_rad: v[2] * s })
            }
            None => match pislerp_quat::try_normalize(DQuat::from_xyzw(v[1], v[2], v[3], v[0])) {
                Some(q) => q,
                None => continue,
            },
        };
        out.push(t, attitude_to_ned_frd(q_log, body, r.earth));
    }
    Ok(())
}

fn fill<T>(readings: &mut Readings<T>, rows: Vec<(f64, Vec<f64>)>, convert: impl Fn(&[f64]) -> T) {
    for (t, v) in rows {
        readings.push(t, convert(&v));
    }
}

/// Scales a magnetometer in counts to nT: the sphere fitted to the rows' readings, times the
/// mean strength of the reference field (from the rows' positions and date, or `field`) over
/// its radius. Returns the report line.
pub fn scale_counts(
    rows: &mut [StreamRow],
    field: Option<&FieldConfig>,
    map: &str,
) -> Result<String, CliError> {
    let points: Vec<DVec3> = rows.iter().filter_map(|r| r.mag_nt).collect();
    let sphere =
        fit_sphere(&points).map_err(|e| CliError::new(format!("{map}: [mag] unit \"counts\": {e}")))?;
    let dated = rows.iter().all(|r| r.position.is_some() && r.decimal_year.is_some());
    let reference = reference_field(rows, None, if dated { None } else { field })
        .map_err(|e| CliError::new(format!("{map}: [mag] unit \"counts\": {}", e.message)))?;
    let strengths: Vec<f64> = reference.iter().flatten().map(|b| b.length()).collect();
    if strengths.is_empty() {
        return Err(CliError::new(format!(
            "{map}: [mag] unit \"counts\" needs the reference field's strength: map positions and a `date`, or give a [field] table"
        )));
    }
    let strength_nt = strengths.iter().sum::<f64>() / strengths.len() as f64;
    let nt_per_count = strength_nt / sphere.radius;
    for m in rows.iter_mut().filter_map(|r| r.mag_nt.as_mut()) {
        *m *= nt_per_count;
    }
    Ok(format!(
        "magnetometer in counts: sphere fit radius {:.4} counts, hard iron ({:.4}, {:.4}, {:.4}) counts; x {nt_per_count:.6} nT/count (reference field {strength_nt:.0} nT)",
        sphere.radius, sphere.centre.x, sphere.centre.y, sphere.centre.z
    ))
}
