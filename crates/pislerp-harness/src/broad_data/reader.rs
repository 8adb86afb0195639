//! Reading one BROAD trial (MATLAB v5 `.mat`, Laidig et al. 2021, doi:10.3390/data6070072) into
//! the project's conventions, once, here.
//!
//! BROAD stores `imu_gyr`, `imu_acc`, `imu_mag` (N x 3, rad/s, m/s^2, microtesla, z-up sensor
//! frame), `opt_quat` (N x 4, w x y z, sensor -> ENU earth, NaN where optical tracking was lost),
//! `movement` (N x 1 uint8) and `sampling_rate` (1 x 1, Hz). The conversions (CONVENTIONS.md):
//! - vectors: the z-up sensor frame is taken as FLU and turned into FRD with
//!   [`flu_to_frd`] `(x, y, z) -> (x, -y, -z)`;
//! - magnetic field: microtesla -> nanotesla (x 1000);
//! - truth: [`ned_frd_from_enu_flu`], FRD body -> NED earth, canonical sign (`w >= 0`);
//! - time: `t_s = k / sampling_rate`.
//!
//! A file that does not parse (truncated, not a MATLAB v5 file) or lacks a variable, or holds it
//! with the wrong shape or type, is an error naming the file and the variable; so is a
//! `sampling_rate` outside (0, 100 kHz] and an `opt_quat` without a single finite quaternion.

use std::path::Path;

use glam::{DQuat, DVec3};
use matfile::{MatFile, NumericData};
use pislerp_quat::{canonical, flu_to_frd, ned_frd_from_enu_flu};

use crate::error::CliError;
use crate::io::limits::{MAX_DATA_INPUT_BYTES, MAX_STREAM_SAMPLES, check_input_file};
use crate::io::stream::StreamRow;

/// The highest sampling rate accepted, Hz (BROAD records at 286 Hz; an IMU at 100 kHz is already
/// far beyond any attitude estimation).
pub const MAX_SAMPLING_RATE_HZ: f64 = 100_000.0;

/// Microtesla to nanotesla.
const NT_PER_UT: f64 = 1000.0;

/// One BROAD trial in the project's frames and units.
#[derive(Debug, Clone)]
pub struct BroadTrial {
    /// Trial name: the file name without `.mat`.
    pub name: String,
    /// Sampling rate, Hz.
    pub sampling_rate_hz: f64,
    /// The samples: FRD body vectors, nT, truth FRD -> NED (`None` where BROAD's is NaN).
    pub rows: Vec<StreamRow>,
    /// `true` where the sample belongs to a movement phase (errors are scored there only).
    pub movement: Vec<bool>,
}

/// Reads the trial at `path`.
pub fn read_trial(path: &Path) -> Result<BroadTrial, CliError> {
    let file = path.display().to_string();
    check_input_file(path, MAX_DATA_INPUT_BYTES)?;
    let bytes = std::fs::read(path).map_err(|e| CliError::new(format!("{file}: cannot read: {e}")))?;
    let name = path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
    parse_trial(&bytes, &name, &file)
}

/// Parses a trial from the bytes of a `.mat` file; `file` names it in errors.
pub fn parse_trial(bytes: &[u8], name: &str, file: &str) -> Result<BroadTrial, CliError> {
    check_complete(bytes).map_err(|why| {
        CliError::new(format!("{file}: not a readable MATLAB v5 .mat file (truncated or corrupt?): {why}"))
    })?;
    // matfile reports a parse failure with a generic message; say what it most likely means.
    let mat = MatFile::parse(bytes).map_err(|e| {
        CliError::new(format!("{file}: not a readable MATLAB v5 .mat file (truncated or corrupt?): {e}"))
    })?;
    let gyr = columns(&mat, file, "imu_gyr", 3)?;
    let n = gyr.rows;
    let acc = columns(&mat, file, "imu_acc", 3)?;
    let mag = columns(&mat, file, "imu_mag", 3)?;
    let quat = columns(&mat, file, "opt_quat", 4)?;
    let movement = movement(&mat, file)?;
    for (var, rows) in
        [("imu_acc", acc.rows), ("imu_mag", mag.rows), ("opt_quat", quat.rows), ("movement", movement.len())]
    {
        if rows != n {
            return Err(CliError::new(format!(
                "{file}: variable `{var}`: {rows} rows, expected {n} (as `imu_gyr`)"
            )));
        }
    }
    let rate = sampling_rate(&mat, file)?;
    if n < 2 || n as u64 > MAX_STREAM_SAMPLES {
        return Err(CliError::new(format!(
            "{file}: variable `imu_gyr`: {n} rows, expected 2 to {MAX_STREAM_SAMPLES}"
        )));
    }
    let rows = (0..n)
        .map(|k| {
            let v = |c: &Columns| DVec3::new(c.at(k, 0), c.at(k, 1), c.at(k, 2));
            let q = [quat.at(k, 0), quat.at(k, 1), quat.at(k, 2), quat.at(k, 3)];
            let truth = if q.iter().all(|x| x.is_finite()) && q.iter().any(|x| *x != 0.0) {
                let q_enu = DQuat::from_xyzw(q[1], q[2], q[3], q[0]).normalize();
                Some(canonical(ned_frd_from_enu_flu(q_enu)))
            } else {
                None
            };
            StreamRow {
                t_s: k as f64 / rate,
                gyr_rad_s: flu_to_frd(v(&gyr)),
                acc_m_s2: flu_to_frd(v(&acc)),
                mag_nt: Some(flu_to_frd(v(&mag)) * NT_PER_UT),
                airspeed_m_s: None,
                position: None,
                truth,
                vel_ned_m_s: None,
                reference: None,
                gps_vel_ned_m_s: None,
                decimal_year: None,
            }
        })
        .collect::<Vec<StreamRow>>();
    if rows.iter().all(|r| r.truth.is_none()) {
        return Err(CliError::new(format!(
            "{file}: variable `opt_quat`: no finite quaternion on any of the {n} rows (optical tracking lost throughout): nothing to score"
        )));
    }
    Ok(BroadTrial { name: name.to_string(), sampling_rate_hz: rate, rows, movement })
}

/// MATLAB v5 layout (MathWorks, "MAT-File Format", 2019): a 128-byte header ending in the
/// endian indicator `IM` (little-endian) or `MI`, then top-level data elements, each an 8-byte tag
/// (type u32, byte count u32) and its data; uncompressed elements are padded to 8 bytes. `matfile`
/// stops quietly at a cut element and returns the variables before it, so a truncated file would
/// look like one with variables missing; walking the tags first tells the two apart (a cut exactly
/// between two elements still reads as a missing variable, named in the error).
fn check_complete(bytes: &[u8]) -> Result<(), String> {
    if bytes.len() < 128 || !bytes.starts_with(b"MATLAB 5.0") {
        return Err("no MATLAB 5.0 header".into());
    }
    let little = match &bytes[126..128] {
        b"IM" => true,
        b"MI" => false,
        _ => return Err("no endian indicator in the header".into()),
    };
    let word = |at: usize| {
        let b = [bytes[at], bytes[at + 1], bytes[at + 2], bytes[at + 3]];
        if little { u32::from_le_bytes(b) } else { u32::from_be_bytes(b) }
    };
    const MI_COMPRESSED: u32 = 15;
    let mut pos = 128usize;
    while pos < bytes.len() {
        if bytes.len() - pos < 8 {
            return Err(format!("data element at byte {pos} is cut short"));
        }
        let (kind, len) = (word(pos), word(pos + 4) as usize);
        let mut end = pos.saturating_add(8).saturating_add(len);
        if kind != MI_COMPRESSED {
            end = end.saturating_add(7) / 8 * 8;
        }
        if end > bytes.len() && !(kind != MI_COMPRESSED && pos + 8 + len == bytes.len()) {
            return Err(format!(
                "data element at byte {pos} needs {len} bytes, the file ends after {}",
                bytes.len() - pos - 8
            ));
        }
        pos = end;
    }
    Ok(())
}

/// An N x `cols` real double matrix, column-major as MATLAB stores it.
struct Columns<'a> {
    rows: usize,
    data: &'a [f64],
}

impl Columns<'_> {
    fn at(&self, row: usize, col: usize) -> f64 {
        self.data[col * self.rows + row]
    }
}

fn find<'a>(mat: &'a MatFile, file: &str, var: &str) -> Result<&'a matfile::Array, CliError> {
    mat.find_by_name(var).ok_or_else(|| {
        CliError::new(format!("{file}: variable `{var}` is missing (not a BROAD trial, or truncated?)"))
    })
}

fn columns<'a>(mat: &'a MatFile, file: &str, var: &str, cols: usize) -> Result<Columns<'a>, CliError> {
    let a = find(mat, file, var)?;
    let size = a.size();
    if size.len() != 2 || size[1] != cols {
        return Err(CliError::new(format!("{file}: variable `{var}`: shape {size:?}, expected [N, {cols}]")));
    }
    match a.data() {
        NumericData::Double { real, imag: None } if real.len() == size[0] * cols => {
            Ok(Columns { rows: size[0], data: real })
        }
        _ => Err(CliError::new(format!("{file}: variable `{var}`: expected a real double matrix"))),
    }
}

fn movement(mat: &MatFile, file: &str) -> Result<Vec<bool>, CliError> {
    let a = find(mat, file, "movement")?;
    let size = a.size();
    if size.len() != 2 || size[1] != 1 {
        return Err(CliError::new(format!("{file}: variable `movement`: shape {size:?}, expected [N, 1]")));
    }
    let values: Vec<bool> = match a.data() {
        NumericData::UInt8 { real, imag: None } => real.iter().map(|v| *v != 0).collect(),
        NumericData::Double { real, imag: None } => real.iter().map(|v| *v != 0.0).collect(),
        _ => return Err(CliError::new(format!("{file}: variable `movement`: expected a real uint8 vector"))),
    };
    if values.len() != size[0] {
        return Err(CliError::new(format!("{file}: variable `movement`: data does not match its shape")));
    }
    Ok(values)
}

fn sampling_rate(mat: &MatFile, file: &str) -> Result<f64, CliError> {
    let a = find(mat, file, "sampling_rate")?;
    match a.data() {
        NumericData::Double { real, imag: None }
            if real.len() == 1 && real[0] > 0.0 && real[0] <= MAX_SAMPLING_RATE_HZ =>
        {
            Ok(real[0])
        }
        NumericData::Double { real, imag: None } if real.len() == 1 => Err(CliError::new(format!(
            "{file}: variable `sampling_rate`: expected a rate in (0, {MAX_SAMPLING_RATE_HZ}] Hz, got {}",
            short_number(real[0])
        ))),
        _ => Err(CliError::new(format!(
            "{file}: variable `sampling_rate`: expected one value in (0, {MAX_SAMPLING_RATE_HZ}] Hz"
        ))),
    }
}

/// `x` as a short text: plain when it is of an everyday size, in exponent form otherwise (so
/// 1e300 is not written out as 301 digits).
fn short_number(x: f64) -> String {
    if x == 0.0 || (x.abs() >= 1e-6 && x.abs() < 1e9) { format!("{x}") } else { format!("{x:e}") }
}

#[cfg(test)]
mod tests {
    use super::*;

    const EXCERPT: &[u8] =
        include_bytes!("../../../../fixtures/broad_excerpt/01_undisturbed_slow_rotation_A_excerpt.mat");

    #[test]
    fn excerpt_reads_in_our_conventions() {
        let t = parse_trial(EXCERPT, "x", "x.mat").unwrap();
        assert_eq!(t.rows.len(), 4000);
        assert_eq!(t.movement.len(), 4000);
        assert_eq!(t.movement.iter().filter(|m| **m).count(), 4000 - 1656);
        assert!((t.sampling_rate_hz - 285.714_285_714).abs() < 1e-6);
        assert!((t.rows[1].t_s - 1.0 / t.sampling_rate_hz).abs() < 1e-12);
        // The sensor lies roughly still at first: specific force points up in ENU, i.e. along -z
        // of the z-down FRD body when level; and it equals q^-1 * (0, 0, -g) in NED.
        let r = &t.rows[0];
        let q = r.truth.expect("truth at the start");
        let g_body = q.conjugate() * DVec3::new(0.0, 0.0, -9.81);
        assert!((r.acc_m_s2 - g_body).length() < 0.6, "{:?} vs {:?}", r.acc_m_s2, g_body);
        // The field is tens of microtesla, here in nT, and points down (NED) in Berlin.
        let m = r.mag_nt.unwrap();
        assert!((20_000.0..80_000.0).contains(&m.length()), "{m:?}");
        assert!((q * m).z > 0.0);
    }

    #[test]
    fn truncated_and_foreign_files_are_clear_errors() {
        let e = parse_trial(&EXCERPT[..EXCERPT.len() / 2], "x", "cut.mat").unwrap_err();
        assert!(e.message.starts_with("cut.mat: not a readable MATLAB v5 .mat file"), "{e}");
        let e = parse_trial(b"hello", "x", "tiny.mat").unwrap_err();
        assert!(e.message.starts_with("tiny.mat:"), "{e}");
        let foreign = include_bytes!("../../../../fixtures/broad_excerpt/foreign.mat");
        let e = parse_trial(foreign, "x", "foreign.mat").unwrap_err();
        assert!(e.message.contains("foreign.mat: variable `imu_gyr`"), "{e}");
    }
}
