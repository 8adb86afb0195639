//! The run config (`pislerp run` and `pislerp simulate`): flight, field, sensors, estimators,
//! output. Every key is documented in `configs/README.md`; unknown keys are errors naming them.
//!
//! The default config, `configs/paper.toml`, is embedded in the binary: the paper's experiment
//! runs with no files.
//!
//! [`reference`](mod@reference): the reference field of a recorded stream (`pislerp estimate`, `pislerp import
//! csv`), from the same geomagnetic model.

pub(crate) mod reference;

use std::path::{Path, PathBuf};
use std::time::Instant;

use glam::{DQuat, DVec3};
use pislerp_flight::{FlightPlan, PlanDate, Simulation, TruthSample};
use pislerp_igrf::{CachedField, GeodeticPoint, GeomagneticModel};
use pislerp_sensors::{SensorsSection, TrueSensors};
use serde::Deserialize;

use crate::error::CliError;
use crate::estimation::estimators::EstimatorSpec;
use crate::io::limits::{MAX_MONTE_CARLO_RUNS, check_flight_samples};
use crate::io::one_line;
use crate::io::stream::StreamRow;
use crate::io::text_file::read_text;

/// The built-in default: the paper's setup.
pub const DEFAULT_CONFIG: &str = include_str!("../../../../configs/paper.toml");

/// A whole run config.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunConfig {
    /// The true trajectory.
    pub flight: FlightSection,
    /// The geomagnetic reference.
    #[serde(default)]
    pub field: FieldSection,
    /// The sensor errors: `profile` and `seed` (read by pislerp-sensors).
    pub sensors: toml::Table,
    /// The estimators, in output order. Default: gyro-only, pi-slerp, pi-slerp-paper, mahony,
    /// madgwick.
    #[serde(default = "default_estimators")]
    pub estimators: Vec<EstimatorSpec>,
    /// What to write.
    #[serde(default)]
    pub output: OutputSection,
    /// Monte Carlo repetitions and the estimators' start.
    #[serde(default)]
    pub run: RunSection,
}

fn default_estimators() -> Vec<EstimatorSpec> {
    ["gyro-only", "pi-slerp", "pi-slerp-paper", "mahony", "madgwick"]
        .iter()
        .filter_map(|n| EstimatorSpec::by_name(n).ok())
        .collect()
}

/// `[flight]`: a flight plan and overrides.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FlightSection {
    /// Built-in plan (`paper`, `smoke`, `stationary`) or a path to a plan TOML (relative to the
    /// config file).
    pub plan: String,
    /// Override of the plan's duration, s.
    pub duration_s: Option<f64>,
    /// Override of the plan's output (sensor) rate, Hz.
    pub rate_hz: Option<f64>,
    /// Override of the start latitude, deg.
    pub lat_deg: Option<f64>,
    /// Override of the start longitude, deg.
    pub lon_deg: Option<f64>,
    /// Override of the start height above the ellipsoid, m.
    pub alt_m: Option<f64>,
    /// Override of the date: decimal year or ISO date.
    pub date: Option<toml::Value>,
    /// Override of the turbulence seed.
    pub seed: Option<u64>,
}

/// `[field]`: the geomagnetic model giving the reference field along the track.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FieldSection {
    /// `igrf14` (default) or `wmm2025`.
    #[serde(default = "default_model")]
    pub model: String,
    /// Largest change of the field before it is re-evaluated along the track, nT (default 1).
    #[serde(default = "default_tolerance")]
    pub tolerance_nt: f64,
}

fn default_model() -> String {
    "igrf14".into()
}
fn default_tolerance() -> f64 {
    1.0
}

impl Default for FieldSection {
    fn default() -> Self {
        Self { model: default_model(), tolerance_nt: default_tolerance() }
    }
}

/// `[output]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OutputSection {
    /// Write the PNG plots (default true).
    #[serde(default = "yes")]
    pub plots: bool,
    /// Which `estimates_<label>.csv` to write (default: those of the plotted estimators).
    #[serde(default)]
    pub estimates_csv: EstimatesCsv,
}

fn yes() -> bool {
    true
}

impl Default for OutputSection {
    fn default() -> Self {
        Self { plots: true, estimates_csv: EstimatesCsv::default() }
    }
}

/// `[output] estimates_csv`: which estimators get an `estimates_<label>.csv`. summary.json
/// always has every estimator.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum EstimatesCsv {
    /// Every estimator of the run (`"all"`, or `true`).
    All,
    /// Those of the per-axis error plots (`"plotted"`, the default): gyro-only and pi-slerp when
    /// the run has them, else the first two.
    #[default]
    Plotted,
    /// None (`"none"`, or `false`).
    None,
}

impl<'de> Deserialize<'de> for EstimatesCsv {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Choice;
        impl serde::de::Visitor<'_> for Choice {
            type Value = EstimatesCsv;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("[output] estimates_csv: \"all\", \"plotted\" or \"none\" (or true for all, false for none)")
            }
            fn visit_bool<E: serde::de::Error>(self, v: bool) -> Result<EstimatesCsv, E> {
                Ok(if v { EstimatesCsv::All } else { EstimatesCsv::None })
            }
            fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<EstimatesCsv, E> {
                match v {
                    "all" => Ok(EstimatesCsv::All),
                    "plotted" => Ok(EstimatesCsv::Plotted),
                    "none" => Ok(EstimatesCsv::None),
                    other => Err(E::invalid_value(serde::de::Unexpected::Str(other), &self)),
                }
            }
        }
        d.deserialize_any(Choice)
    }
}

/// `[run]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunSection {
    /// Monte Carlo repetitions (default 1). Run `i > 0` reseeds the sensors and the turbulence
    /// with seeds derived from the configured ones.
    #[serde(default = "one")]
    pub runs: u32,
    /// Estimators' start: `"truth"` (default, the paper's comparison from the true initial
    /// attitude) or `"first-sample"` (each aligns itself from the first accelerometer and
    /// magnetometer sample).
    #[serde(default = "truth")]
    pub init: String,
}

fn one() -> u32 {
    1
}
fn truth() -> String {
    "truth".into()
}

impl Default for RunSection {
    fn default() -> Self {
        Self { runs: 1, init: truth() }
    }
}

/// A config with where it came from (for relative paths and error messages).
#[derive(Debug, Clone)]
pub struct LoadedConfig {
    /// The parsed config.
    pub config: RunConfig,
    /// `built-in paper.toml` or the file's path.
    pub origin: String,
    /// Directory relative paths start from (None for the built-in config).
    pub base_dir: Option<PathBuf>,
}

/// Loads a run config from a file, or the built-in default.
pub fn load_config(path: Option<&Path>) -> Result<LoadedConfig, CliError> {
    let (text, origin, base_dir) = match path {
        Some(p) => (read_text(p)?, p.display().to_string(), p.parent().map(Path::to_path_buf)),
        None => (DEFAULT_CONFIG.to_string(), "built-in configs/paper.toml".to_string(), None),
    };
    let config: RunConfig = toml::from_str(&text)
        .map_err(|e| CliError::new(format!("{origin}: {}", one_line(&e.to_string()))))?;
    if config.run.runs == 0 || config.run.runs > MAX_MONTE_CARLO_RUNS {
        return Err(CliError::new(format!(
            "{origin}: [run] runs = {}: expected 1 to {MAX_MONTE_CARLO_RUNS} Monte Carlo runs",
            config.run.runs
        )));
    }
    if config.run.init != "truth" && config.run.init != "first-sample" {
        return Err(CliError::new(format!(
            "{origin}: [run] init: expected \"truth\" or \"first-sample\", got \"{}\"",
            config.run.init
        )));
    }
    if config.estimators.is_empty() {
        return Err(CliError::new(format!("{origin}: [[estimators]]: at least one estimator is needed")));
    }
    check_labels(config.estimators.iter().map(EstimatorSpec::label), &origin)?;
    // Check every estimator's parameters now, so a bad one is named before any work is done.
    for spec in &config.estimators {
        spec.build(0.01, pislerp_estimator::Initialisation::FirstSample)
            .map_err(|e| CliError::new(format!("{origin}: [[estimators]] {e}")))?;
    }
    let loaded = LoadedConfig { config, origin, base_dir };
    loaded.flight_plan(0)?; // the plan, its overrides and its size, checked before any work
    loaded.sensors()?;
    Ok(loaded)
}

/// Checks estimator labels: each made of `A-Z a-z 0-9 . _ -` (it becomes part of a file name,
/// `estimates_<label>.csv`, and must not leave the output directory) and none used twice.
pub fn check_labels(labels: impl Iterator<Item = String>, origin: &str) -> Result<(), CliError> {
    let mut seen: Vec<String> = Vec::new();
    for label in labels {
        let valid = !label.is_empty()
            && label.bytes().all(|b| b.is_ascii_alphanumeric() || matches!(b, b'.' | b'_' | b'-'))
            && !label.starts_with('.');
        if !valid {
            return Err(CliError::new(format!(
                "{origin}: [[estimators]] label `{label}`: expected letters, digits, `.`, `_` and `-` only, not starting with `.`"
            )));
        }
        if seen.contains(&label) {
            return Err(CliError::new(format!(
                "{origin}: [[estimators]] label `{label}` is used twice; give each entry its own `label`"
            )));
        }
        seen.push(label);
    }
    Ok(())
}

/// SplitMix64 of `seed` and `index`: the derived seed of Monte Carlo run `index` (run 0 keeps
/// the configured seed).
pub fn derived_seed(seed: u64, index: u32) -> u64 {
    if index == 0 {
        return seed;
    }
    let mut z = seed ^ (u64::from(index)).wrapping_mul(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// Everything a run produces before the estimators: truth, sensor stream, reference field.
#[derive(Debug, Clone)]
pub struct Scenario {
    /// The flight plan flown (overrides applied).
    pub plan: FlightPlan,
    /// Truth samples.
    pub truth: Vec<TruthSample>,
    /// Sensor stream rows (measured sensors plus truth columns).
    pub rows: Vec<StreamRow>,
    /// Reference field in NED at each row, nT.
    pub mag_ref_ned_nt: Vec<Option<DVec3>>,
    /// Decimal year of the flight.
    pub decimal_year: f64,
    /// Geomagnetic evaluations along the track (cache misses) and lookups.
    pub field_evaluations: (u64, u64),
    /// Wall time of the flight simulation, s.
    pub flight_s: f64,
    /// Wall time of the field along the track and the sensor simulation, s.
    pub sensors_s: f64,
}

impl LoadedConfig {
    /// The flight plan file, when `[flight] plan` is not a built-in plan.
    pub fn plan_path(&self) -> Option<PathBuf> {
        let f = &self.config.flight;
        if pislerp_flight::BUILTIN_NAMES.contains(&f.plan.as_str()) {
            return None;
        }
        Some(match &self.base_dir {
            Some(d) => d.join(&f.plan),
            None => PathBuf::from(&f.plan),
        })
    }

    /// The flight plan with the `[flight]` overrides applied, its number of samples checked
    /// against [`MAX_STREAM_SAMPLES`](crate::io::limits::MAX_STREAM_SAMPLES).
    pub fn flight_plan(&self, run_index: u32) -> Result<FlightPlan, CliError> {
        let f = &self.config.flight;
        let mut plan = if let Some(path) = self.plan_path() {
            if path.exists() {
                crate::io::limits::check_input_file(&path, crate::io::limits::MAX_TEXT_INPUT_BYTES)?;
            }
            let text = std::fs::read_to_string(&path).map_err(|e| {
                CliError::new(format!(
                    "{}: [flight] plan: `{}` is neither a built-in plan ({}) nor a readable file: {e}",
                    self.origin,
                    f.plan,
                    pislerp_flight::BUILTIN_NAMES.join(", ")
                ))
            })?;
            FlightPlan::from_toml_str(&text)
                .map_err(|e| CliError::new(format!("{}: {}", path.display(), one_line(&e.to_string()))))?
        } else {
            FlightPlan::builtin(&f.plan)
                .map_err(|e| CliError::new(format!("{}: [flight] plan `{}`: {e}", self.origin, f.plan)))?
        };
        if let Some(d) = f.duration_s {
            plan.duration_s = Some(d);
        }
        if let Some(r) = f.rate_hz {
            plan.output_rate_hz = r;
        }
        if let Some(v) = f.lat_deg {
            plan.origin.lat_deg = v;
        }
        if let Some(v) = f.lon_deg {
            plan.origin.lon_deg = v;
        }
        if let Some(v) = f.alt_m {
            plan.origin.alt_m = v;
        }
        if let Some(d) = &f.date {
            plan.date = match d {
                toml::Value::Float(y) => PlanDate::DecimalYear(*y),
                toml::Value::Integer(y) => PlanDate::DecimalYear(*y as f64),
                toml::Value::String(s) => PlanDate::Iso(s.clone()),
                other => {
                    return Err(CliError::new(format!(
                        "{}: [flight] date: expected a decimal year or an ISO date, got {other}",
                        self.origin
                    )));
                }
            };
        }
        plan.seed = derived_seed(f.seed.unwrap_or(plan.seed), run_index);
        if let Some(duration_s) = plan.planned_duration_s() {
            check_flight_samples(&format!("{}: [flight]", self.origin), duration_s, plan.output_rate_hz)?;
        }
        Ok(plan)
    }

    /// The `[sensors]` section.
    pub fn sensors(&self) -> Result<SensorsSection, CliError> {
        SensorsSection::from_table(&self.config.sensors, &self.origin).map_err(|e| {
            let message = e.to_string();
            if message.contains(&self.origin) {
                CliError::new(message)
            } else {
                CliError::new(format!("{}: {message}", self.origin))
            }
        })
    }

    /// Flies the plan, evaluates the field along the track and simulates the sensors.
    pub fn scenario(&self, run_index: u32) -> Result<Scenario, CliError> {
        self.scenario_streamed(run_index, |_| {}, |_, _| {})
    }

    /// [`Self::scenario`], handing out the stream while it is made: `on_start` gets the flight
    /// before its first sample, `on_rows` each next [`STREAM_CHUNK_ROWS`] rows (the last piece
    /// shorter) with their reference fields, in order. Errors are those of [`Self::scenario`]:
    /// the flight's first, then the sensors' (rows stop coming at the first error).
    pub fn scenario_streamed(
        &self,
        run_index: u32,
        on_start: impl FnOnce(&Simulation),
        mut on_rows: impl FnMut(&[StreamRow], &[Option<DVec3>]),
    ) -> Result<Scenario, CliError> {
        let plan = self.flight_plan(run_index)?;
        let year = match &plan.date {
            PlanDate::DecimalYear(y) => *y,
            PlanDate::Iso(s) => pislerp_igrf::parse_date(s)
                .map_err(|e| CliError::new(format!("{}: [flight] date `{s}`: {e}", self.origin)))?,
        };
        let flight_error =
            |e: pislerp_flight::FlightError| CliError::new(format!("{}: flight: {e}", self.origin));
        let started = Instant::now();
        let mut sim = Simulation::new(&plan).map_err(flight_error)?;
        let mut truth = Vec::with_capacity(sim.expected_samples().unwrap_or(0));
        let mut flight_s = started.elapsed().as_secs_f64();
        on_start(&sim);
        let started = Instant::now();
        let model = geomagnetic_model(&self.config.field.model)
            .map_err(|e| CliError::new(format!("{}: [field] {e}", self.origin)));
        // A sensor or field error is reported after the flight's own (the flight is flown first).
        let mut sensors =
            model.and_then(|m| SensorRun::new(self, &m, run_index, &plan, year, truth.capacity()));
        let mut sensors_s = started.elapsed().as_secs_f64();
        loop {
            let started = Instant::now();
            let from = truth.len();
            for s in sim.by_ref().take(STREAM_CHUNK_ROWS) {
                truth.push(s.map_err(flight_error)?);
            }
            flight_s += started.elapsed().as_secs_f64();
            if truth.len() == from {
                break;
            }
            let started = Instant::now();
            if let Ok(run) = &mut sensors {
                match run.measure(&truth[from..]) {
                    Ok(()) => on_rows(&run.rows[from..], &run.refs[from..]),
                    Err(e) => sensors = Err(e),
                }
            }
            sensors_s += started.elapsed().as_secs_f64();
        }
        let run = sensors?;
        Ok(Scenario {
            plan,
            truth,
            rows: run.rows,
            mag_ref_ned_nt: run.refs,
            decimal_year: year,
            field_evaluations: (run.cache.evaluations(), run.cache.calls()),
            flight_s,
            sensors_s,
        })
    }
}

/// Rows per piece of [`LoadedConfig::scenario_streamed`].
pub const STREAM_CHUNK_ROWS: usize = 4096;

/// The field along the track and the sensor simulation of one scenario, sample by sample.
struct SensorRun {
    origin: String,
    year: f64,
    cache: CachedField,
    imu: pislerp_sensors::SensorModel,
    rows: Vec<StreamRow>,
    refs: Vec<Option<DVec3>>,
}

impl SensorRun {
    fn new(
        cfg: &LoadedConfig,
        model: &GeomagneticModel,
        run_index: u32,
        plan: &FlightPlan,
        year: f64,
        capacity: usize,
    ) -> Result<Self, CliError> {
        let origin = &cfg.origin;
        let cache = CachedField::new(model, cfg.config.field.tolerance_nt)
            .map_err(|e| CliError::new(format!("{origin}: [field] tolerance_nt: {e}")))?;
        let mut sensors_section = cfg.sensors()?;
        sensors_section.seed = derived_seed(sensors_section.seed, run_index);
        let imu = sensors_section
            .model(cfg.base_dir.as_deref(), plan.output_rate_hz)
            .map_err(|e| CliError::new(format!("{origin}: {e}")))?;
        Ok(Self {
            origin: origin.clone(),
            year,
            cache,
            imu,
            rows: Vec::with_capacity(capacity),
            refs: Vec::with_capacity(capacity),
        })
    }

    /// The rows of the next `truth` samples.
    fn measure(&mut self, truth: &[TruthSample]) -> Result<(), CliError> {
        for s in truth {
            let point = GeodeticPoint::new(s.lat_deg, s.lon_deg, s.alt_m);
            let b = self.cache.field(&point, self.year).map_err(|e| {
                CliError::new(format!("{}: geomagnetic field at t = {} s: {e}", self.origin, s.t_s))
            })?;
            let b_ned = DVec3::new(b.north_nt, b.east_nt, b.down_nt);
            let q: DQuat = s.q_body_to_ned;
            let mut truth_in = TrueSensors {
                gyr_rad_s: s.omega_increment_body_rad_s + s.earth_rate_body_rad_s,
                acc_m_s2: s.specific_force_body_m_s2,
                mag_nt: q.conjugate() * b_ned,
            };
            // Engine vibration is an IMU-side signal of the plan (zero unless its [engine] sets one).
            if s.vibration_gyro_rad_s != DVec3::ZERO || s.vibration_acc_m_s2 != DVec3::ZERO {
                truth_in.gyr_rad_s += s.vibration_gyro_rad_s;
                truth_in.acc_m_s2 += s.vibration_acc_m_s2;
            }
            let m = self.imu.measure(&truth_in);
            let airspeed = s.airspeed_m_s();
            self.rows.push(StreamRow {
                t_s: s.t_s,
                gyr_rad_s: m.gyr_rad_s,
                acc_m_s2: m.acc_m_s2,
                mag_nt: Some(m.mag_nt),
                // The profile's pitot reading when it has an [airspeed] section, else the truth.
                airspeed_m_s: Some(self.imu.measure_airspeed(airspeed).unwrap_or(airspeed)),
                position: Some([s.lat_deg, s.lon_deg, s.alt_m]),
                truth: Some(q),
                vel_ned_m_s: Some(s.vel_ned_m_s),
                reference: None,
                gps_vel_ned_m_s: None,
                decimal_year: None,
            });
            self.refs.push(Some(b_ned));
        }
        Ok(())
    }
}

/// A geomagnetic model by name.
pub fn geomagnetic_model(name: &str) -> Result<GeomagneticModel, String> {
    match name {
        "igrf14" => Ok(GeomagneticModel::igrf14()),
        "wmm2025" => Ok(GeomagneticModel::wmm2025()),
        other => Err(format!("model: expected `igrf14` or `wmm2025`, got `{other}`")),
    }
}
