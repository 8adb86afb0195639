//! The sensor-stream CSV (CONVENTIONS.md): reading, with columns found by name, and writing.
//!
//! Reading never drops a row silently. A bad row is an error naming the file, line and column,
//! unless the caller asked to skip bad rows: then it is kept as a [`RowProblem`] and counted. Bad
//! rows: a field that does not parse, more cells than the header has, a `t_s` that is not finite
//! or not after the previous row's (the contract: strictly increasing), a truth quaternion that
//! is not finite or not of unit norm (within 1e-3). Sensor values that parse but are NaN,
//! infinite or absurd are data: the estimators reject or skip them and the harness counts them
//! (`rejected_samples`, `acc_rejected_samples`, ...). The header must name each column once; a
//! file is read only if it is a regular file within
//! [`MAX_DATA_INPUT_BYTES`], and at most
//! [`MAX_STREAM_SAMPLES`] rows are read.

use std::io::{Read, Write};
use std::path::Path;

use glam::{DQuat, DVec3};

use crate::error::CliError;
use crate::io::csv_numbers::{ColumnClass, NumberWriter, Precision};
use crate::io::limits::{MAX_DATA_INPUT_BYTES, MAX_STREAM_SAMPLES, check_input_file};

/// How far a truth quaternion's norm may be from 1 (files hold at least 6 significant digits).
const TRUTH_NORM_TOLERANCE: f64 = 1e-3;

/// One row of a sensor stream, in the project's frames and units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StreamRow {
    /// Sample time, s.
    pub t_s: f64,
    /// Gyroscope, body, rad/s.
    pub gyr_rad_s: DVec3,
    /// Accelerometer specific force, body, m/s^2.
    pub acc_m_s2: DVec3,
    /// Magnetometer, body, nT.
    pub mag_nt: Option<DVec3>,
    /// True airspeed, m/s.
    pub airspeed_m_s: Option<f64>,
    /// Geodetic position: latitude deg, longitude deg, height above the ellipsoid m.
    pub position: Option<[f64; 3]>,
    /// Ground-truth attitude, body -> NED.
    pub truth: Option<DQuat>,
    /// True NED velocity, m/s (written by `pislerp simulate`, ignored by the estimators).
    pub vel_ned_m_s: Option<DVec3>,
    /// A reference attitude that is not truth, body -> NED: an autopilot's own estimate, written
    /// by the importers (`ref_q*` columns); errors are scored against it when there is no truth.
    pub reference: Option<DQuat>,
    /// GNSS NED velocity, m/s (`gps_vel_*` columns, written by the importers, ignored by the
    /// estimators).
    pub gps_vel_ned_m_s: Option<DVec3>,
    /// Date of the row as a decimal year (`decimal_year` column): dates the geomagnetic model
    /// when `--date` is not given.
    pub decimal_year: Option<f64>,
}

/// A row that could not be read, kept when bad rows are skipped.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RowProblem {
    /// 1-based line number in the file (the header is line 1).
    pub line: u64,
    /// What was wrong, naming the column.
    pub reason: String,
}

/// A whole stream read from CSV.
#[derive(Debug, Clone, Default)]
pub struct Stream {
    /// The rows that parsed, in file order.
    pub rows: Vec<StreamRow>,
    /// Rows skipped as unreadable (only with `skip_bad_rows`).
    pub skipped: Vec<RowProblem>,
}

impl Stream {
    /// `true` when every row carries a ground-truth attitude.
    pub fn has_truth(&self) -> bool {
        !self.rows.is_empty() && self.rows.iter().all(|r| r.truth.is_some())
    }
}

const REQUIRED: [&str; 7] =
    ["t_s", "gyr_x_rad_s", "gyr_y_rad_s", "gyr_z_rad_s", "acc_x_m_s2", "acc_y_m_s2", "acc_z_m_s2"];

/// Column indices found in the header.
struct Columns {
    t: usize,
    gyr: [usize; 3],
    acc: [usize; 3],
    mag: Option<[usize; 3]>,
    airspeed: Option<usize>,
    position: Option<[usize; 3]>,
    truth: Option<[usize; 4]>,
    vel: Option<[usize; 3]>,
    reference: Option<[usize; 4]>,
    gps_vel: Option<[usize; 3]>,
    decimal_year: Option<usize>,
}

impl Columns {
    fn from_header(header: &csv::StringRecord, file: &str) -> Result<Self, CliError> {
        for (i, name) in header.iter().enumerate() {
            if let Some(j) = header.iter().skip(i + 1).position(|h| h.trim() == name.trim()) {
                return Err(CliError::new(format!(
                    "{file}: line 1: column `{}` appears twice (columns {} and {})",
                    name.trim(),
                    i + 1,
                    i + j + 2
                )));
            }
        }
        let find = |name: &str| header.iter().position(|h| h.trim() == name);
        for name in REQUIRED {
            if find(name).is_none() {
                return Err(CliError::new(format!("{file}: line 1: missing required column `{name}`")));
            }
        }
        let req = |name: &str| find(name).unwrap_or(0);
        // Optional groups must be complete: three magnetometer axes, all of a position, ...
        let group = |names: &[&str]| -> Result<Option<Vec<usize>>, CliError> {
            let found: Vec<Option<usize>> = names.iter().map(|n| find(n)).collect();
            match found.iter().filter(|f| f.is_some()).count() {
                0 => Ok(None),
                n if n == names.len() => Ok(Some(found.into_iter().flatten().collect())),
                _ => {
                    let missing =
                        names.iter().zip(&found).find(|(_, f)| f.is_none()).map(|(n, _)| *n).unwrap_or("");
                    Err(CliError::new(format!(
                        "{file}: line 1: incomplete column group, missing `{missing}`"
                    )))
                }
            }
        };
        let v3 = |v: Vec<usize>| [v[0], v[1], v[2]];
        Ok(Self {
            t: req("t_s"),
            gyr: [req("gyr_x_rad_s"), req("gyr_y_rad_s"), req("gyr_z_rad_s")],
            acc: [req("acc_x_m_s2"), req("acc_y_m_s2"), req("acc_z_m_s2")],
            mag: group(&["mag_x_nt", "mag_y_nt", "mag_z_nt"])?.map(v3),
            airspeed: find("airspeed_m_s"),
            position: group(&["lat_deg", "lon_deg", "alt_m"])?.map(v3),
            truth: group(&["true_qw", "true_qx", "true_qy", "true_qz"])?.map(|v| [v[0], v[1], v[2], v[3]]),
            vel: group(&["true_vel_n_m_s", "true_vel_e_m_s", "true_vel_d_m_s"])?.map(v3),
            reference: group(&["ref_qw", "ref_qx", "ref_qy", "ref_qz"])?.map(|v| [v[0], v[1], v[2], v[3]]),
            gps_vel: group(&["gps_vel_n_m_s", "gps_vel_e_m_s", "gps_vel_d_m_s"])?.map(v3),
            decimal_year: find("decimal_year"),
        })
    }
}

/// Parses one field; NaN and infinities are accepted (they are data, judged by the estimators).
fn field(record: &csv::StringRecord, index: usize, header: &csv::StringRecord) -> Result<f64, String> {
    let name = header.get(index).unwrap_or("?").trim();
    let text = record.get(index).ok_or_else(|| format!("column `{name}`: missing field"))?.trim();
    text.parse::<f64>().map_err(|_| format!("column `{name}`: expected a number, got `{text}`"))
}

fn parse_row(
    record: &csv::StringRecord,
    c: &Columns,
    header: &csv::StringRecord,
) -> Result<StreamRow, String> {
    if record.len() > header.len() {
        return Err(format!("{} cells, the header has {}", record.len(), header.len()));
    }
    let f = |i: usize| field(record, i, header);
    let v3 = |ix: [usize; 3]| -> Result<DVec3, String> { Ok(DVec3::new(f(ix[0])?, f(ix[1])?, f(ix[2])?)) };
    let opt_f = |i: usize| -> Result<Option<f64>, String> {
        // An empty optional field means "not known" for that row.
        if record.get(i).is_some_and(|t| t.trim().is_empty()) { Ok(None) } else { f(i).map(Some) }
    };
    let opt_v3 = |ix: Option<[usize; 3]>| -> Result<Option<DVec3>, String> {
        match ix {
            Some(ix) if ix.iter().all(|&i| record.get(i).is_some_and(|t| t.trim().is_empty())) => Ok(None),
            Some(ix) => v3(ix).map(Some),
            None => Ok(None),
        }
    };
    Ok(StreamRow {
        t_s: f(c.t)?,
        gyr_rad_s: v3(c.gyr)?,
        acc_m_s2: v3(c.acc)?,
        mag_nt: opt_v3(c.mag)?,
        airspeed_m_s: match c.airspeed {
            Some(i) => opt_f(i)?,
            None => None,
        },
        position: opt_v3(c.position)?.map(|p| p.to_array()),
        truth: match c.truth {
            Some([w, x, y, z]) => Some(DQuat::from_xyzw(f(x)?, f(y)?, f(z)?, f(w)?)),
            None => None,
        },
        vel_ned_m_s: opt_v3(c.vel)?,
        reference: match c.reference {
            // An empty reference means the log's estimator had no attitude for that row.
            Some([w, ..]) if record.get(w).is_some_and(|t| t.trim().is_empty()) => None,
            Some([w, x, y, z]) => Some(DQuat::from_xyzw(f(x)?, f(y)?, f(z)?, f(w)?)),
            None => None,
        },
        gps_vel_ned_m_s: opt_v3(c.gps_vel)?,
        decimal_year: match c.decimal_year {
            Some(i) => opt_f(i)?,
            None => None,
        },
    })
}

/// The checks of a parsed row against the contract: finite time after the previous row's, truth
/// a finite unit quaternion.
fn check_row(row: &StreamRow, previous_t_s: Option<f64>) -> Result<(), String> {
    if !row.t_s.is_finite() {
        return Err(format!("column `t_s`: expected a finite time, got {}", row.t_s));
    }
    if let Some(t) = previous_t_s
        && !(row.t_s > t)
    {
        return Err(format!(
            "column `t_s`: {} is not after the previous row's {t} (time must increase)",
            row.t_s
        ));
    }
    if let Some(q) = row.truth {
        let n = q.length();
        if !(q.is_finite() && (n - 1.0).abs() <= TRUTH_NORM_TOLERANCE) {
            return Err(format!(
                "columns `true_q*`: expected a finite unit quaternion, got norm {n} ({}, {}, {}, {})",
                q.w, q.x, q.y, q.z
            ));
        }
    }
    Ok(())
}

/// Reads a sensor stream from `reader`; `file` names it in errors.
pub fn read_stream(reader: impl Read, file: &str, skip_bad_rows: bool) -> Result<Stream, CliError> {
    let mut csv = csv::ReaderBuilder::new().has_headers(true).flexible(true).from_reader(reader);
    let header = csv
        .headers()
        .map_err(|e| CliError::new(format!("{file}: line 1: cannot read the header: {e}")))?
        .clone();
    let columns = Columns::from_header(&header, file)?;
    let mut stream = Stream::default();
    let mut record = csv::StringRecord::new();
    loop {
        let line = csv.position().line();
        match csv.read_record(&mut record) {
            Ok(false) => break,
            Ok(true) => {}
            Err(e) => {
                let line = e.position().map_or(line, |p| p.line());
                return Err(CliError::new(format!("{file}: line {line}: {e}")));
            }
        }
        let line = record.position().map_or(line, |p| p.line());
        if record.iter().all(|f| f.trim().is_empty()) {
            continue; // blank line
        }
        if stream.rows.len() as u64 >= MAX_STREAM_SAMPLES {
            return Err(CliError::new(format!(
                "{file}: line {line}: more than {MAX_STREAM_SAMPLES} data rows, the limit of one stream"
            )));
        }
        let previous_t_s = stream.rows.last().map(|r| r.t_s);
        match parse_row(&record, &columns, &header)
            .and_then(|row| check_row(&row, previous_t_s).map(|()| row))
        {
            Ok(row) => stream.rows.push(row),
            Err(reason) if skip_bad_rows => stream.skipped.push(RowProblem { line, reason }),
            Err(reason) => return Err(CliError::new(format!("{file}: line {line}: {reason}"))),
        }
    }
    if stream.rows.len() < 2 {
        return Err(CliError::new(format!(
            "{file}: {} usable data row(s); a stream needs at least two (its time step comes from them)",
            stream.rows.len()
        )));
    }
    Ok(stream)
}

/// Reads a sensor stream from a file.
pub fn read_stream_file(path: &Path, skip_bad_rows: bool) -> Result<Stream, CliError> {
    check_input_file(path, MAX_DATA_INPUT_BYTES)?;
    let file = std::fs::File::open(path)
        .map_err(|e| CliError::new(format!("{}: cannot open: {e}", path.display())))?;
    read_stream(std::io::BufReader::new(file), &path.display().to_string(), skip_bad_rows)
}

/// Writes a stream as CSV with every column group that any row carries (a row without a value
/// of a group leaves its fields empty, read back as "no reading at this row"), the numbers in the
/// compact form of [`crate::io::csv_numbers`].
pub fn write_stream(rows: &[StreamRow], out: impl Write) -> std::io::Result<()> {
    write_stream_at(rows, out, Precision::Compact)
}

/// [`write_stream`] with the numbers at `precision`.
pub fn write_stream_at(rows: &[StreamRow], mut out: impl Write, precision: Precision) -> std::io::Result<()> {
    if rows.is_empty() {
        return Ok(());
    }
    let has = |f: fn(&StreamRow) -> bool| rows.iter().any(f);
    let (mag, airspeed, position) =
        (has(|r| r.mag_nt.is_some()), has(|r| r.airspeed_m_s.is_some()), has(|r| r.position.is_some()));
    let (truth, vel, reference) =
        (has(|r| r.truth.is_some()), has(|r| r.vel_ned_m_s.is_some()), has(|r| r.reference.is_some()));
    let (gps_vel, year) = (has(|r| r.gps_vel_ned_m_s.is_some()), has(|r| r.decimal_year.is_some()));
    let mut header = String::from("t_s,gyr_x_rad_s,gyr_y_rad_s,gyr_z_rad_s,acc_x_m_s2,acc_y_m_s2,acc_z_m_s2");
    for (on, names) in [
        (mag, ",mag_x_nt,mag_y_nt,mag_z_nt"),
        (airspeed, ",airspeed_m_s"),
        (position, ",lat_deg,lon_deg,alt_m"),
        (truth, ",true_qw,true_qx,true_qy,true_qz"),
        (vel, ",true_vel_n_m_s,true_vel_e_m_s,true_vel_d_m_s"),
        (reference, ",ref_qw,ref_qx,ref_qy,ref_qz"),
        (gps_vel, ",gps_vel_n_m_s,gps_vel_e_m_s,gps_vel_d_m_s"),
        (year, ",decimal_year"),
    ] {
        if on {
            header.push_str(names);
        }
    }
    writeln!(out, "{header}")?;
    let mut line = String::with_capacity(256);
    let mut numbers = NumberWriter::new(precision);
    let quat = |q: DQuat| {
        let q = pislerp_quat::canonical(q);
        [q.w, q.x, q.y, q.z]
    };
    use ColumnClass::{Degrees, Quaternion, Time, Value};
    for r in rows {
        line.clear();
        let mut group = |on: bool, values: Option<&[f64]>, classes: &[ColumnClass]| {
            push_group(&mut line, &mut numbers, on, values, classes);
        };
        group(true, Some(&[r.t_s]), &[Time]);
        group(true, Some(&r.gyr_rad_s.to_array()), &[Value; 3]);
        group(true, Some(&r.acc_m_s2.to_array()), &[Value; 3]);
        group(mag, r.mag_nt.map(|v| v.to_array()).as_ref().map(|v| &v[..]), &[Value; 3]);
        group(airspeed, r.airspeed_m_s.as_ref().map(std::slice::from_ref), &[Value]);
        group(position, r.position.as_ref().map(|p| &p[..]), &[Degrees, Degrees, Value]);
        group(truth, r.truth.map(quat).as_ref().map(|q| &q[..]), &[Quaternion; 4]);
        group(vel, r.vel_ned_m_s.map(|v| v.to_array()).as_ref().map(|v| &v[..]), &[Value; 3]);
        group(reference, r.reference.map(quat).as_ref().map(|q| &q[..]), &[Quaternion; 4]);
        group(gps_vel, r.gps_vel_ned_m_s.map(|v| v.to_array()).as_ref().map(|v| &v[..]), &[Value; 3]);
        // A date, like the time, as given (the shortest text that reads back to the same value).
        group(year, r.decimal_year.as_ref().map(std::slice::from_ref), &[Time]);
        line.pop();
        line.push('\n');
        out.write_all(line.as_bytes())?;
    }
    Ok(())
}

/// Appends one column group and its separators: the values, each in its column class's form, or
/// one empty field per class.
fn push_group(
    line: &mut String,
    numbers: &mut NumberWriter,
    on: bool,
    values: Option<&[f64]>,
    classes: &[ColumnClass],
) {
    if !on {
        return;
    }
    match values {
        Some(v) => v.iter().zip(classes).for_each(|(&x, &class)| {
            numbers.push(line, class, x);
            line.push(',');
        }),
        None => classes.iter().for_each(|_| line.push(',')),
    }
}
