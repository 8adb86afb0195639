//! `pislerp field`: the geomagnetic field at one point (printed as a short table), or at every
//! row of a CSV (`--points IN.csv --out OUT.csv`), from `pislerp-igrf`.
//!
//! CSV in: header row; columns `lat_deg`, `lon_deg`, `alt_m`, `decimal_year` found by name in
//! any order, extra columns ignored (and copied to the output). `decimal_year` holds a decimal
//! year or an ISO date; when the column is absent, `--date` dates every row. CSV out: every input
//! column, then `north_nt,east_nt,down_nt,horizontal_nt,total_nt,declination_deg,inclination_deg`
//! (nT with 3 decimals, degrees with 6). A malformed row or a point outside the model's domain
//! stops the command with one line naming the file, line and column, and removes the partial
//! output file.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::Path;

use pislerp_igrf::{FieldElements, FieldEvaluator, GeodeticPoint, GeomagError, GeomagneticModel, parse_date};

use crate::CliError;
use crate::cli::FieldArgs;
use crate::io::limits::{MAX_DATA_INPUT_BYTES, check_input_file};
use crate::io::{check_distinct, create_parent_dir, replace_atomically};

/// Columns appended to the output CSV, in order.
pub const OUTPUT_COLUMNS: [&str; 7] =
    ["north_nt", "east_nt", "down_nt", "horizontal_nt", "total_nt", "declination_deg", "inclination_deg"];

/// Runs `pislerp field` with parsed arguments.
pub fn run(args: &FieldArgs) -> Result<(), CliError> {
    let model = GeomagneticModel::by_name(&args.model).ok_or_else(|| {
        CliError::new(format!("--model: unknown model `{}` (expected igrf14 or wmm2025)", args.model))
    })?;
    match (&args.points, &args.out) {
        (Some(input), Some(out)) => {
            if args.lat.is_some() || args.lon.is_some() || args.alt_m.is_some() {
                return Err(CliError::new(
                    "--points takes positions from the CSV; do not also give --lat/--lon/--alt-m",
                ));
            }
            let date = args
                .date
                .as_deref()
                .map(|d| parse_date(d).map_err(|e| CliError::new(format!("--date: {e}"))))
                .transpose()?;
            check_distinct(&[("--points", input.as_path())], &[("--out", out.as_path())])?;
            check_input_file(input, MAX_DATA_INPUT_BYTES)?;
            create_parent_dir(out, "--out")?;
            // Written beside the output and renamed into place: a failed or interrupted run leaves
            // the previous output as it was. Errors name the output, not its temporary file.
            let rows = replace_atomically(out, |tmp| {
                points_csv(&model, input, tmp, date).map_err(|e| {
                    CliError::new(e.message.replace(&tmp.display().to_string(), &out.display().to_string()))
                })
            })?;
            eprintln!(
                "pislerp field: {rows} points from {} written to {} ({})",
                input.display(),
                out.display(),
                model.name()
            );
            Ok(())
        }
        (Some(_), None) => Err(CliError::new("--points needs --out OUT.csv")),
        (None, Some(_)) => Err(CliError::new("--out is only for --points IN.csv")),
        (None, None) => one_point(&model, args),
    }
}

fn one_point(model: &GeomagneticModel, args: &FieldArgs) -> Result<(), CliError> {
    let missing = |flag: &str| {
        CliError::new(format!(
            "missing {flag} (one point needs --lat, --lon, --alt-m and --date; or give --points IN.csv --out OUT.csv)"
        ))
    };
    let lat = args.lat.ok_or_else(|| missing("--lat"))?;
    let lon = args.lon.ok_or_else(|| missing("--lon"))?;
    let alt = args.alt_m.ok_or_else(|| missing("--alt-m"))?;
    let date_text = args.date.as_deref().ok_or_else(|| missing("--date"))?;
    let year = parse_date(date_text).map_err(|e| CliError::new(format!("--date: {e}")))?;
    let point = GeodeticPoint::new(lat, lon, alt);
    let e = FieldEvaluator::new(model)
        .field(&point, year)
        .map_err(|e| CliError::new(format!("{}: {e}", flag_of(&e))))?;
    print!("{}", format_elements(model.name(), &point, year, &e));
    Ok(())
}

/// The one-point report: aligned `key value unit` lines, secular variation beside each element.
pub fn format_elements(model: &str, p: &GeodeticPoint, year: f64, e: &FieldElements) -> String {
    let mut s = format!(
        "model {model}\nlat_deg {}  lon_deg {}  alt_m {}  decimal_year {year:.6}{}\n",
        p.lat_deg,
        p.lon_deg,
        p.height_m,
        if e.extrapolated { "  (extrapolated)" } else { "" }
    );
    s.push_str(&format!("{:<16} {:>14} {:>14}\n", "element", "value", "per year"));
    let rows: [(&str, f64, f64, usize); 7] = [
        ("north_nt", e.north_nt, e.north_sv_nt_yr, 1),
        ("east_nt", e.east_nt, e.east_sv_nt_yr, 1),
        ("down_nt", e.down_nt, e.down_sv_nt_yr, 1),
        ("horizontal_nt", e.horizontal_nt, e.horizontal_sv_nt_yr, 1),
        ("total_nt", e.total_nt, e.total_sv_nt_yr, 1),
        ("declination_deg", e.declination_deg, e.declination_sv_deg_yr, 3),
        ("inclination_deg", e.inclination_deg, e.inclination_sv_deg_yr, 3),
    ];
    for (name, v, sv, d) in rows {
        s.push_str(&format!("{name:<16} {v:>14.d$} {sv:>14.d2$}\n", d = d, d2 = d + 1));
    }
    s
}

/// The command-line flag an evaluation error is about.
fn flag_of(e: &GeomagError) -> &'static str {
    match e {
        GeomagError::DateOutOfRange { .. } => "--date",
        GeomagError::LatitudeOutOfRange { .. } => "--lat",
        GeomagError::LongitudeOutOfRange { .. } => "--lon",
        GeomagError::HeightOutOfRange { .. } => "--alt-m",
        GeomagError::RadiusOutOfRange { .. } => "--alt-m",
        GeomagError::NonFinite { what } => match *what {
            "latitude" => "--lat",
            "longitude" => "--lon",
            "height" => "--alt-m",
            _ => "--date",
        },
    }
}

/// The CSV column an evaluation error is about.
fn column_of(e: &GeomagError) -> &'static str {
    match e {
        GeomagError::DateOutOfRange { .. } => "decimal_year",
        GeomagError::LatitudeOutOfRange { .. } => "lat_deg",
        GeomagError::LongitudeOutOfRange { .. } => "lon_deg",
        GeomagError::HeightOutOfRange { .. } | GeomagError::RadiusOutOfRange { .. } => "alt_m",
        GeomagError::NonFinite { what } => match *what {
            "latitude" => "lat_deg",
            "longitude" => "lon_deg",
            "height" => "alt_m",
            _ => "decimal_year",
        },
    }
}

/// Where the needed columns are in a row.
#[derive(Debug, Clone, Copy)]
struct Columns {
    lat: usize,
    lon: usize,
    alt: usize,
    /// `None`: every row is dated by `--date`.
    year: Option<usize>,
    /// Fields per row (the header's).
    width: usize,
    date: f64,
}

/// Rows per parallel block: bounded memory whatever the file size.
const BLOCK_BYTES: usize = 8 << 20;

/// Evaluates every row of `input` into `output`; returns the number of rows.
///
/// The file is read into memory and processed in blocks of about 8 MB; each block is split at
/// line ends among the available cores (at most 4), each with its own evaluator, and the outputs
/// are written in order. A file with quoted fields (which may hold line breaks) is processed on
/// one core.
pub fn points_csv(
    model: &GeomagneticModel,
    input: &Path,
    output: &Path,
    date: Option<f64>,
) -> Result<u64, CliError> {
    let name = input.display().to_string();
    let data = std::fs::read(input).map_err(|e| CliError::new(format!("{name}: cannot read: {e}")))?;
    let mut header_reader =
        csv::ReaderBuilder::new().has_headers(true).trim(csv::Trim::All).from_reader(&data[..]);
    let header = header_reader.byte_headers().map_err(|e| csv_error(&name, 0, &e))?.clone();
    let header_end = header_end_offset(&data);
    let find = |col: &str| header.iter().position(|h| h == col.as_bytes());
    let need = |col: &str| {
        find(col).ok_or_else(|| {
            CliError::new(format!(
                "{name}: line 1: missing column `{col}` (need lat_deg, lon_deg, alt_m, decimal_year)"
            ))
        })
    };
    let cols = Columns {
        lat: need("lat_deg")?,
        lon: need("lon_deg")?,
        alt: need("alt_m")?,
        year: match (find("decimal_year"), date) {
            (Some(i), _) => Some(i),
            (None, Some(_)) => None,
            (None, None) => {
                return Err(CliError::new(format!(
                    "{name}: line 1: missing column `decimal_year` (or give --date)"
                )));
            }
        },
        width: header.len(),
        date: date.unwrap_or_default(),
    };
    let out_name = output.display().to_string();
    let write_err = |e: std::io::Error| CliError::new(format!("{out_name}: write failed: {e}"));
    let out_file =
        File::create(output).map_err(|e| CliError::new(format!("{out_name}: cannot create: {e}")))?;
    let mut out = BufWriter::with_capacity(1 << 20, out_file);
    {
        let mut w = csv::WriterBuilder::new().from_writer(Vec::new());
        let mut out_header = header.clone();
        for c in OUTPUT_COLUMNS {
            out_header.push_field(c.as_bytes());
        }
        w.write_byte_record(&out_header).map_err(|e| CliError::new(format!("{out_name}: {e}")))?;
        out.write_all(&w.into_inner().map_err(|e| CliError::new(format!("{out_name}: {e}")))?)
            .map_err(write_err)?;
    }

    let body = &data[header_end..];
    let threads = if body.contains(&b'"') {
        1
    } else {
        std::thread::available_parallelism().map_or(1, |n| n.get()).clamp(1, 4)
    };
    let mut evaluators: Vec<FieldEvaluator> = (0..threads).map(|_| FieldEvaluator::new(model)).collect();
    let mut line = 1 + count_lines(&data[..header_end]); // line number of the next body line
    let mut rows = 0u64;
    let mut rest = body;
    while !rest.is_empty() {
        let block_len = if threads == 1 { rest.len() } else { split_at_line(rest, BLOCK_BYTES) };
        let (block, tail) = rest.split_at(block_len);
        rest = tail;
        // Split the block among the threads at line ends.
        let mut chunks: Vec<(&[u8], usize)> = Vec::with_capacity(threads);
        let mut b = block;
        for t in 0..threads {
            let len = if t + 1 == threads { b.len() } else { split_at_line(b, block.len() / threads) };
            let (c, r) = b.split_at(len);
            chunks.push((c, line));
            line += count_lines(c);
            b = r;
        }
        let name = name.as_str();
        let results: Vec<Result<(Vec<u8>, u64), CliError>> = std::thread::scope(|s| {
            let handles: Vec<_> = evaluators
                .iter_mut()
                .zip(&chunks)
                .map(|(eval, &(chunk, first_line))| {
                    s.spawn(move || process_chunk(eval, chunk, first_line, cols, name))
                })
                .collect();
            handles
                .into_iter()
                .map(|h| {
                    h.join().unwrap_or_else(|_| Err(CliError::new("internal error: a worker thread failed")))
                })
                .collect()
        });
        for r in results {
            let (bytes, n) = r?;
            out.write_all(&bytes).map_err(write_err)?;
            rows += n;
        }
    }
    out.flush().map_err(write_err)?;
    Ok(rows)
}

/// Byte offset just past the header line (quotes respected).
fn header_end_offset(data: &[u8]) -> usize {
    let mut in_quotes = false;
    for (i, &b) in data.iter().enumerate() {
        match b {
            b'"' => in_quotes = !in_quotes,
            b'\n' if !in_quotes => return i + 1,
            _ => {}
        }
    }
    data.len()
}

/// Length of the prefix of `data` that ends at the first line end at or after `at` (or all).
fn split_at_line(data: &[u8], at: usize) -> usize {
    if at >= data.len() {
        return data.len();
    }
    data[at..].iter().position(|&b| b == b'\n').map_or(data.len(), |p| at + p + 1)
}

fn count_lines(data: &[u8]) -> usize {
    data.iter().filter(|&&b| b == b'\n').count()
}

/// Evaluates the rows of one chunk (no header) into CSV bytes.
fn process_chunk(
    eval: &mut FieldEvaluator,
    chunk: &[u8],
    first_line: usize,
    cols: Columns,
    name: &str,
) -> Result<(Vec<u8>, u64), CliError> {
    let mut reader = csv::ReaderBuilder::new().has_headers(false).flexible(true).from_reader(chunk);
    let mut out: Vec<u8> = Vec::with_capacity(chunk.len() * 3);
    let mut record = csv::ByteRecord::new();
    let mut last_date: (Vec<u8>, f64) = (Vec::new(), f64::NAN);
    let mut rows = 0u64;
    loop {
        match reader.read_byte_record(&mut record) {
            Ok(true) => {}
            Ok(false) => break,
            Err(e) => return Err(csv_error(name, first_line - 1, &e)),
        }
        let line = first_line - 1 + record.position().map_or(1, |p| p.line() as usize);
        if record.len() != cols.width {
            return Err(CliError::new(format!(
                "{name}: line {line}: expected {} fields as in the header, found {}",
                cols.width,
                record.len()
            )));
        }
        let field = |i: usize, col: &str| -> Result<f64, CliError> {
            let bytes = record.get(i).unwrap_or_default().trim_ascii();
            std::str::from_utf8(bytes)
                .ok()
                .and_then(|t| t.parse::<f64>().ok())
                .filter(|v| v.is_finite())
                .ok_or_else(|| {
                    CliError::new(format!(
                        "{name}: line {line}, column {} (`{col}`): `{}` is not a finite number",
                        i + 1,
                        String::from_utf8_lossy(bytes)
                    ))
                })
        };
        let point = GeodeticPoint::new(
            field(cols.lat, "lat_deg")?,
            field(cols.lon, "lon_deg")?,
            field(cols.alt, "alt_m")?,
        );
        let year = match cols.year {
            None => cols.date,
            Some(i) => {
                let bytes = record.get(i).unwrap_or_default().trim_ascii();
                if bytes != last_date.0.as_slice() || last_date.1.is_nan() {
                    let text = std::str::from_utf8(bytes).unwrap_or("");
                    let y = parse_date(text).map_err(|e| {
                        CliError::new(format!("{name}: line {line}, column {} (`decimal_year`): {e}", i + 1))
                    })?;
                    last_date.0.clear();
                    last_date.0.extend_from_slice(bytes);
                    last_date.1 = y;
                }
                last_date.1
            }
        };
        let b = eval.field_vector(&point, year).map_err(|e| {
            let (col, idx) = match column_of(&e) {
                "lat_deg" => ("lat_deg", Some(cols.lat)),
                "lon_deg" => ("lon_deg", Some(cols.lon)),
                "alt_m" => ("alt_m", Some(cols.alt)),
                c => (c, cols.year),
            };
            let at = idx.map_or(String::new(), |i| format!(", column {}", i + 1));
            CliError::new(format!("{name}: line {line}{at} (`{col}`): {e}"))
        })?;
        let e = FieldElements::from_vector(b, false);
        for f in record.iter() {
            write_csv_field(&mut out, f);
            out.push(b',');
        }
        for (k, (v, decimals)) in [
            (e.north_nt, 3),
            (e.east_nt, 3),
            (e.down_nt, 3),
            (e.horizontal_nt, 3),
            (e.total_nt, 3),
            (e.declination_deg, 6),
            (e.inclination_deg, 6),
        ]
        .into_iter()
        .enumerate()
        {
            write_fixed(&mut out, v, decimals);
            out.push(if k == OUTPUT_COLUMNS.len() - 1 { b'\n' } else { b',' });
        }
        rows += 1;
    }
    Ok((out, rows))
}

/// Appends one CSV field, quoted (RFC 4180) only when it holds a delimiter, quote or line end.
fn write_csv_field(out: &mut Vec<u8>, field: &[u8]) {
    if field.iter().any(|&b| matches!(b, b',' | b'"' | b'\n' | b'\r')) {
        out.push(b'"');
        for &b in field {
            if b == b'"' {
                out.push(b'"');
            }
            out.push(b);
        }
        out.push(b'"');
    } else {
        out.extend_from_slice(field);
    }
}

/// One line for a CSV read error, naming the file and line.
fn csv_error(name: &str, line_offset: usize, e: &csv::Error) -> CliError {
    let line = e.position().map_or(String::new(), |p| format!(": line {}", p.line() as usize + line_offset));
    let what = match e.kind() {
        csv::ErrorKind::UnequalLengths { expected_len, len, .. } => {
            format!("expected {expected_len} fields as in the header, found {len}")
        }
        csv::ErrorKind::Utf8 { err, .. } => format!("invalid UTF-8 in field {}", err.field() + 1),
        csv::ErrorKind::Io(io) => format!("read failed: {io}"),
        _ => e.to_string(),
    };
    CliError::new(format!("{name}{line}: {what}"))
}

/// Appends `x` with exactly `decimals` decimals (round half away from zero), without the
/// float-formatting machinery: the `--points` path writes millions of these. `|x|` must be
/// below 9e12 / 10^decimals (field values are < 1e6 nT and angles < 360 deg).
pub fn write_fixed(out: &mut Vec<u8>, x: f64, decimals: u32) {
    let scale = 10u64.pow(decimals);
    let scaled = (x.abs() * scale as f64).round();
    if !scaled.is_finite() || scaled >= 9.0e15 {
        let _ = write!(out, "{x:.prec$}", prec = decimals as usize);
        return;
    }
    let v = scaled as u64;
    if x < 0.0 && v != 0 {
        out.push(b'-');
    }
    let (int, frac) = (v / scale, v % scale);
    let mut digits = [0u8; 20];
    let mut i = digits.len();
    let mut n = int;
    loop {
        i -= 1;
        digits[i] = b'0' + (n % 10) as u8;
        n /= 10;
        if n == 0 {
            break;
        }
    }
    out.extend_from_slice(&digits[i..]);
    if decimals > 0 {
        out.push(b'.');
        let mut digits = [b'0'; 20];
        let mut f = frac;
        for d in (0..decimals as usize).rev() {
            digits[d] = b'0' + (f % 10) as u8;
            f /= 10;
        }
        out.extend_from_slice(&digits[..decimals as usize]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fixed_formatting() {
        let f = |x: f64, d: u32| {
            let mut v = Vec::new();
            write_fixed(&mut v, x, d);
            String::from_utf8(v).unwrap()
        };
        assert_eq!(f(1.5, 3), "1.500");
        assert_eq!(f(-29351.81234, 3), "-29351.812");
        assert_eq!(f(-0.0004, 3), "0.000");
        assert_eq!(f(0.0005, 3), "0.001");
        assert_eq!(f(179.9999995, 6), "180.000000");
        assert_eq!(f(-12.000001, 6), "-12.000001");
        assert_eq!(f(42.0, 0), "42");
        assert!(f(1e300, 3).len() > 300);
    }
}
