//! The `pislerp` command-line grammar (clap derive), as fixed by `CONVENTIONS.md`.

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand};

use crate::io::csv_numbers::Precision;

/// Attitude estimation for fixed-wing UAVs with a MEMS IMU and magnetometer (PI-SLERP filter).
///
/// With no command, `pislerp` runs the built-in default scenario (the paper's experiment), as
/// `pislerp run` does.
#[derive(Debug, Parser)]
#[command(name = "pislerp", version, propagate_version = true)]
pub struct Cli {
    /// The job to do; none means `run` with the built-in default scenario.
    #[command(subcommand)]
    pub command: Option<Command>,
}

/// One `pislerp` job.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// The whole scenario: flight truth, sensors, every configured estimator, metrics and plots.
    Run(RunArgs),
    /// Truth and simulated sensors written as a sensor-stream CSV (with truth columns).
    Simulate(SimulateArgs),
    /// One estimator over a recorded sensor-stream CSV.
    Estimate(EstimateArgs),
    /// Geomagnetic field at one point, or at every point of a CSV.
    Field(FieldArgs),
    /// Every BROAD `.mat` trial in a directory, scored as BROAD defines it.
    Broad(BroadArgs),
    /// A parameter grid of one estimator over BROAD trials and/or simulated flights: the best
    /// common parameter set, the whole grid as CSV and as a heat map.
    Sweep(SweepArgs),
    /// A family of flights (run configs with a sensor class and a tuning or check half), each
    /// flown with N Monte Carlo seeds: every estimator's figures per flight, and its median and
    /// worst flight per class and half.
    Family(FamilyArgs),
    /// A flight log converted to a sensor-stream CSV: PX4 ULog, or any CSV through a column map.
    #[command(subcommand)]
    Import(ImportCommand),
}

/// A family of flights, each flown with N Monte Carlo seeds.
#[derive(Debug, Args)]
pub struct FamilyArgs {
    /// Family file (TOML: `runs`, `[[estimators]]`, `[[flights]]` with `config`, `class`, `half`;
    /// keys in configs/README.md).
    pub family: PathBuf,
    /// Monte Carlo runs per flight. Default: the family file's `runs`.
    #[arg(long)]
    pub runs: Option<u32>,
    /// Estimators to run instead of the family file's (TOML: `[[estimators]]` entries).
    #[arg(long)]
    pub config: Option<PathBuf>,
    /// Output directory for summary.json. Default: `out/family-<family file name without .toml>`.
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// The whole scenario: flight truth, sensors, every configured estimator, metrics and plots.
#[derive(Debug, Args)]
pub struct RunArgs {
    /// Scenario config (TOML). Default: the built-in paper scenario.
    pub config: Option<PathBuf>,
    /// Output directory for summary.json, estimate CSVs and plots. Default: `out`.
    #[arg(long, default_value = "out")]
    pub out: PathBuf,
    /// Digits of the CSV numbers: `compact` (time as given, angles in degrees to 6 decimals, every
    /// other value to 9 significant digits) or `full` (every value as the shortest text that reads
    /// back to the same f64, up to 17 digits). Default: `compact`.
    #[arg(long, value_enum, default_value_t = Precision::Compact)]
    pub precision: Precision,
}

/// Truth and simulated sensors written as a sensor-stream CSV (with truth columns).
#[derive(Debug, Args)]
pub struct SimulateArgs {
    /// Scenario config (TOML). Default: the built-in paper scenario.
    pub config: Option<PathBuf>,
    /// Sensor-stream CSV to write.
    #[arg(long)]
    pub out: PathBuf,
    /// Digits of the CSV numbers: `compact` (time as given, angles in degrees to 6 decimals, every
    /// other value to 9 significant digits) or `full` (every value as the shortest text that reads
    /// back to the same f64, up to 17 digits). Default: `compact`.
    #[arg(long, value_enum, default_value_t = Precision::Compact)]
    pub precision: Precision,
}

/// One estimator over a recorded sensor-stream CSV.
#[derive(Debug, Args)]
pub struct EstimateArgs {
    /// Sensor-stream CSV to read.
    #[arg(long)]
    pub input: PathBuf,
    /// Estimator name: `gyro-only`, `pi-slerp` (the fixed-wing set), `pi-slerp-hand-held` (rest
    /// without an airspeed: a hand-held or bench log, or a multicopter), `pi-slerp-consumer`,
    /// `pi-slerp-paper`, `mahony` or `madgwick`. Required.
    #[arg(long)]
    pub estimator: String,
    /// Estimator parameters (TOML: an `[estimator]` table, and a `[field]` table with position and
    /// date for a stream without positions; keys in configs/README.md). Default: the estimator's
    /// documented defaults, no fixed field.
    #[arg(long)]
    pub config: Option<PathBuf>,
    /// Date of the geomagnetic model, decimal year (2013.5) or ISO date (2013-07-01), for a stream
    /// with lat_deg, lon_deg, alt_m columns. Default: none (the estimators then build their own
    /// reference from the first magnetometer samples: heading from magnetic north).
    #[arg(long)]
    pub date: Option<String>,
    /// Estimate CSV to write.
    #[arg(long)]
    pub out: PathBuf,
    /// summary.json to write (errors included when the stream has truth columns, or `ref_q*`
    /// columns: against the log's estimator, `"reference": "log"`).
    #[arg(long)]
    pub summary: Option<PathBuf>,
    /// Skip rows that do not parse (each reported on stderr and counted in `rejected_samples`)
    /// instead of stopping at the first. Default: stop with an error naming the line.
    #[arg(long)]
    pub skip_bad_rows: bool,
    /// Start from the stream's first true attitude instead of the first accelerometer and
    /// magnetometer sample. Default: off.
    #[arg(long)]
    pub init_from_truth: bool,
    /// Digits of the CSV numbers: `compact` (time as given, angles in degrees to 6 decimals, every
    /// other value to 9 significant digits) or `full` (every value as the shortest text that reads
    /// back to the same f64, up to 17 digits). Default: `compact`.
    #[arg(long, value_enum, default_value_t = Precision::Compact)]
    pub precision: Precision,
    /// Score only the rows with START <= t_s <= END, s (`30:120`; an open end: `30:`, `:120`).
    /// Default: every row.
    #[arg(long)]
    pub window: Option<String>,
    /// Directory for error_roll.png, error_pitch.png and error_yaw.png against the reference
    /// (truth, or the log's estimator). Default: no plots.
    #[arg(long)]
    pub plots: Option<PathBuf>,
}

/// Geomagnetic field at one point, or at every point of a CSV.
#[derive(Debug, Args)]
pub struct FieldArgs {
    /// Geodetic latitude, degrees (WGS84), in [-90, 90].
    #[arg(long, allow_negative_numbers = true)]
    pub lat: Option<f64>,
    /// Longitude, degrees (WGS84), east positive.
    #[arg(long, allow_negative_numbers = true)]
    pub lon: Option<f64>,
    /// Height above the WGS84 ellipsoid, metres.
    #[arg(long = "alt-m", allow_negative_numbers = true)]
    pub alt_m: Option<f64>,
    /// Date, decimal year (2013.5) or ISO date (2013-07-01).
    #[arg(long)]
    pub date: Option<String>,
    /// Model: `igrf14` or `wmm2025`. Default: `igrf14`.
    #[arg(long, default_value = "igrf14")]
    pub model: String,
    /// CSV of points (`lat_deg,lon_deg,alt_m,decimal_year`) instead of one point.
    #[arg(long)]
    pub points: Option<PathBuf>,
    /// Output CSV for `--points`.
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// Every BROAD `.mat` trial in a directory, scored as BROAD defines it.
#[derive(Debug, Args)]
pub struct BroadArgs {
    /// Directory holding BROAD `.mat` trials.
    pub dir: PathBuf,
    /// Estimators to score, by name or by a label of `--config` (repeatable). Default: gyro-only,
    /// pi-slerp, pi-slerp-paper, mahony, madgwick.
    #[arg(long)]
    pub estimator: Vec<String>,
    /// Estimators with parameters (TOML: `[[estimators]]` entries as in a run config, keys in
    /// configs/README.md). Default: the default estimators with their default parameters.
    #[arg(long)]
    pub config: Option<PathBuf>,
    /// summary JSON to write (per estimator: `trials`, `mean`, `groups`).
    #[arg(long)]
    pub out: PathBuf,
}

/// A parameter grid of one estimator over BROAD trials and/or simulated flights.
#[derive(Debug, Args)]
pub struct SweepArgs {
    /// Grid file (TOML: `[data]` with `broad` and/or `run_configs`, `[estimator]`, `[grid]`; keys
    /// in configs/README.md).
    pub grid: PathBuf,
    /// Output directory for summary.json, grid.csv and heatmap.png. Default:
    /// `out/sweep-<grid file name without .toml>`.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Largest number of estimator runs (parameter sets x trials and flights) to do; a larger grid
    /// is refused. Default: 1000.
    #[arg(long)]
    pub max_runs: Option<u64>,
    /// BROAD directory to score on instead of the grid's `[data] broad` (for example other
    /// trials, to check a tuned set). Default: the grid's.
    #[arg(long)]
    pub broad: Option<PathBuf>,
}

/// The log formats `pislerp import` reads.
#[derive(Debug, Subcommand)]
pub enum ImportCommand {
    /// A PX4 ULog file (`.ulg`): IMU, magnetometer, airspeed, GNSS and EKF2's attitude (as the
    /// `ref_q*` reference columns).
    Ulog(ImportUlogArgs),
    /// Any CSV log, through a map file naming its columns, units and axes (examples in
    /// configs/import/).
    Csv(ImportCsvArgs),
}

/// `pislerp import ulog FILE.ulg --out STREAM.csv`.
#[derive(Debug, Args)]
pub struct ImportUlogArgs {
    /// The ULog file.
    pub file: PathBuf,
    /// Sensor-stream CSV to write.
    #[arg(long)]
    pub out: PathBuf,
    /// First time to keep, s since boot (the log's clock). Default: the log's start.
    #[arg(long = "start-s", allow_negative_numbers = true)]
    pub start_s: Option<f64>,
    /// Last time to keep, s since boot. Default: the log's end.
    #[arg(long = "end-s", allow_negative_numbers = true)]
    pub end_s: Option<f64>,
}

/// `pislerp import csv FILE --map MAP.toml --out STREAM.csv`.
#[derive(Debug, Args)]
pub struct ImportCsvArgs {
    /// The CSV log (the IMU's file; other sensors may name their own files in the map).
    pub file: PathBuf,
    /// The column map (TOML; keys in configs/import/README.md).
    #[arg(long)]
    pub map: PathBuf,
    /// Sensor-stream CSV to write.
    #[arg(long)]
    pub out: PathBuf,
    /// First time to keep, s on the log's clock (after the map's time unit). Default: the start.
    #[arg(long = "start-s", allow_negative_numbers = true)]
    pub start_s: Option<f64>,
    /// Last time to keep, s. Default: the end.
    #[arg(long = "end-s", allow_negative_numbers = true)]
    pub end_s: Option<f64>,
}
