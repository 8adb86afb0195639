//! `pislerp import`: flight logs converted once, at this edge, to the sensor-stream CSV of
//! CONVENTIONS.md (NED/FRD, SI, nT), with the log's own attitude as the `ref_q*` reference.
//!
//! - [`ulog`]: PX4 ULog files;
//! - [`csv_map`]: any CSV log through a column map ([`axes`] for its axis mapping,
//!   [`mag_scale`] for a magnetometer in counts);
//! - [`sensor_log`]: the sensors at their own times, assembled onto the IMU's rows by the
//!   staleness rules of [`resample`].

pub(crate) mod axes;
pub(crate) mod csv_map;
pub(crate) mod mag_scale;
pub(crate) mod resample;
pub mod sensor_log;
pub mod ulog;

use std::path::Path;

use crate::cli::ImportCommand;
use crate::error::CliError;
use crate::estimation::drive::nominal_dt_s;
use crate::io::stream::{StreamRow, write_stream};
use crate::io::{create_parent_dir, write_atomically};
use sensor_log::Window;

/// Runs `pislerp import ulog` or `pislerp import csv`.
pub fn run(command: &ImportCommand) -> Result<(), CliError> {
    match command {
        ImportCommand::Ulog(args) => {
            let imported = ulog::read_ulog(&args.file)?;
            if let Some(w) = &imported.warning {
                eprintln!("pislerp: warning: {w}");
            }
            let window = Window { start_s: args.start_s, end_s: args.end_s };
            let rows = imported.log.rows(window, &args.file.display().to_string())?;
            write_rows(&args.out, &rows)?;
            report(&args.out, &rows, &imported.sources);
            Ok(())
        }
        ImportCommand::Csv(args) => {
            let imported = csv_map::read_mapped_csv(&args.file, &args.map)?;
            let window = Window { start_s: args.start_s, end_s: args.end_s };
            let mut rows = imported.log.rows(window, &args.file.display().to_string())?;
            let note = match &imported.mag_counts {
                Some(field) => {
                    Some(csv_map::scale_counts(&mut rows, field.as_ref(), &args.map.display().to_string())?)
                }
                None => None,
            };
            write_rows(&args.out, &rows)?;
            report(&args.out, &rows, &imported.sources);
            if let Some(n) = note {
                println!("  {n}");
            }
            Ok(())
        }
    }
}

fn write_rows(out: &Path, rows: &[StreamRow]) -> Result<(), CliError> {
    create_parent_dir(out, "--out")?;
    write_atomically(out, |w| write_stream(rows, w))
}

/// The import's summary on stdout: rows, rate, span, and per sensor its source and the rows
/// that carry it.
fn report(out: &Path, rows: &[StreamRow], sources: &[(String, String)]) {
    let (first, last) = (rows[0].t_s, rows[rows.len() - 1].t_s);
    let rate = nominal_dt_s(rows).map_or(0.0, |dt| 1.0 / dt);
    println!(
        "{}: {} rows, {first:.3} to {last:.3} s ({:.1} s), IMU {rate:.1} Hz",
        out.display(),
        rows.len(),
        last - first
    );
    let count = |f: fn(&StreamRow) -> bool| rows.iter().filter(|r| f(r)).count();
    for (sensor, source) in sources {
        let carried = match sensor.as_str() {
            "magnetometer" => Some(count(|r| r.mag_nt.is_some())),
            "airspeed" => Some(count(|r| r.airspeed_m_s.is_some())),
            "position" => Some(count(|r| r.position.is_some())),
            "reference attitude" => Some(count(|r| r.reference.is_some())),
            _ => None,
        };
        match carried {
            Some(n) => println!("  {sensor}: {source}, on {n} rows"),
            None => println!("  {sensor}: {source}"),
        }
    }
    match rows[0].decimal_year {
        Some(y) => println!("  date: {y:.4} (decimal year, from the log)"),
        None => println!("  date: none in the log (give --date to `pislerp estimate` with positions)"),
    }
}
