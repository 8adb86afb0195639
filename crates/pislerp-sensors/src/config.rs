//! The sensor profile file: `[gyroscope]`, `[accelerometer]`, `[magnetometer]` tables in TOML.
//!
//! Every key carries its unit in its name (`bias_deg_s`, `noise_std_nt`, ...). A key left out is
//! zero, which switches that error term off; a file with three empty tables is the ideal sensor.
//! Numbers are per axis: one number applies to all three axes, an array `[x, y, z]` gives one value
//! per axis (see [`PerAxis`]).
//!
//! Loading goes in two passes: the text is first read as a plain TOML table and every key is checked
//! against the schema (so an unknown key, or a key written without its unit such as `bias`, is an
//! error that names it and lists what is accepted); then serde fills the structs below, which also
//! carry `deny_unknown_fields`. Value checks (negative deviations, NaN, conflicting keys) happen when
//! a model is built, in [`crate::spec`], because some depend on the sample rate.

use serde::{Deserialize, Serialize};

use crate::airspeed::{AIRSPEED_KEYS, AirspeedConfig};
use crate::error::ConfigError;
use crate::per_axis::PerAxis;

/// How the signs of the configured constant errors (bias, scale factor, misalignment angles) are
/// chosen.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SignMode {
    /// Every value is used exactly as written (the default; the paper's Table 1 read literally: the
    /// same positive value on each axis).
    #[default]
    AsGiven,
    /// Each axis's bias, scale factor and misalignment angle keeps its magnitude but gets a sign drawn
    /// from the seed (its own stream, see [`crate::streams`]). Models a part whose errors have the
    /// datasheet's typical size but an unknown direction.
    Seeded,
}

/// Errors of a gyroscope. Units: degrees per second at the edges; the model works in rad/s.
///
/// The white noise is given by at most one of `noise_std_deg_s`, `arw_deg_sqrt_h` and
/// `noise_density_deg_s_sqrt_hz`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct GyroscopeConfig {
    /// Scale-factor error in percent (K = I + diag(e), e = value / 100). Paper Table 1: 0.10 %.
    pub scale_factor_percent: PerAxis,
    /// The three non-orthogonality angles in degrees `[a_x, a_y, a_z]` (see [`crate::misalignment`]).
    /// Paper Table 1: 0.05 deg.
    pub misalignment_deg: PerAxis,
    /// Constant bias in deg/s. Paper Table 1: 1.657e-2 deg/s.
    pub bias_deg_s: PerAxis,
    /// White noise as the standard deviation of one sample at the simulated rate, deg/s (the
    /// paper's way). Paper Table 1: 1.221e-4 deg/s.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub noise_std_deg_s: Option<PerAxis>,
    /// White noise as angle random walk N, deg/sqrt(h); per-sample std = N (pi/180) / 60 * sqrt(rate).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub arw_deg_sqrt_h: Option<PerAxis>,
    /// White noise as a datasheet rate-noise density, (deg/s)/sqrt(Hz); per-sample std =
    /// density * sqrt(rate). Equal to the ARW in deg/sqrt(s).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub noise_density_deg_s_sqrt_hz: Option<PerAxis>,
    /// Standard deviation of the turn-on bias, drawn once per run, deg/s.
    pub turn_on_bias_std_deg_s: PerAxis,
    /// Bias random walk (rate random walk) K, (deg/s)/sqrt(s): the bias changes by N(0, K^2 dt) each
    /// step; Allan deviation K sqrt(tau/3).
    pub bias_rw_deg_s_sqrt_s: PerAxis,
    /// Bias instability as a first-order Gauss-Markov process: its steady-state standard deviation,
    /// deg/s. Needs `bias_gm_tau_s`.
    pub bias_gm_std_deg_s: PerAxis,
    /// Correlation time of the Gauss-Markov bias, s (> 0).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub bias_gm_tau_s: Option<PerAxis>,
    /// Quantisation step (one LSB), deg/s; 0 = no quantisation.
    pub lsb_deg_s: PerAxis,
    /// Measurement range: outputs are clamped to +-range, deg/s; absent = no saturation.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub range_deg_s: Option<PerAxis>,
    /// How the signs of bias, scale factor and misalignment are chosen.
    pub signs: SignMode,
}

/// Errors of an accelerometer. Units: m/s^2.
///
/// The white noise is given by at most one of `noise_std_m_s2`, `vrw_m_s_sqrt_h` and
/// `noise_density_m_s2_sqrt_hz`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct AccelerometerConfig {
    /// Scale-factor error in percent. Paper Table 1: 0.10 %.
    pub scale_factor_percent: PerAxis,
    /// Non-orthogonality angles in degrees `[a_x, a_y, a_z]`. Paper Table 1: 0.2 deg.
    pub misalignment_deg: PerAxis,
    /// Constant bias, m/s^2. Paper Table 1: 9.54e-2 m/s^2.
    pub bias_m_s2: PerAxis,
    /// White noise, standard deviation of one sample at the simulated rate, m/s^2. Paper Table 1:
    /// 1.962e-3 m/s^2.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub noise_std_m_s2: Option<PerAxis>,
    /// White noise as velocity random walk, (m/s)/sqrt(h); per-sample std = VRW / 60 * sqrt(rate).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub vrw_m_s_sqrt_h: Option<PerAxis>,
    /// White noise as a datasheet noise density, (m/s^2)/sqrt(Hz) (a datasheet's ug/sqrt(Hz) times
    /// 9.80665e-6); per-sample std = density * sqrt(rate).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub noise_density_m_s2_sqrt_hz: Option<PerAxis>,
    /// Standard deviation of the turn-on bias, m/s^2.
    pub turn_on_bias_std_m_s2: PerAxis,
    /// Bias random walk, (m/s^2)/sqrt(s).
    pub bias_rw_m_s2_sqrt_s: PerAxis,
    /// Gauss-Markov bias steady-state standard deviation, m/s^2. Needs `bias_gm_tau_s`.
    pub bias_gm_std_m_s2: PerAxis,
    /// Correlation time of the Gauss-Markov bias, s (> 0).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub bias_gm_tau_s: Option<PerAxis>,
    /// Quantisation step, m/s^2; 0 = none.
    pub lsb_m_s2: PerAxis,
    /// Range, m/s^2; absent = no saturation.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub range_m_s2: Option<PerAxis>,
    /// How the signs of bias, scale factor and misalignment are chosen.
    pub signs: SignMode,
}

/// Errors of a magnetometer, including the vehicle's hard- and soft-iron distortion. Units: nT.
///
/// The white noise is given by at most one of `noise_std_nt` and `noise_density_nt_sqrt_hz`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MagnetometerConfig {
    /// Scale-factor error in percent. Paper Table 1: 0.50 %.
    pub scale_factor_percent: PerAxis,
    /// Non-orthogonality angles in degrees `[a_x, a_y, a_z]`. Paper Table 1: 0.5 deg.
    pub misalignment_deg: PerAxis,
    /// Constant bias, nT. Paper Table 1: 125 nT.
    pub bias_nt: PerAxis,
    /// White noise, standard deviation of one sample at the simulated rate, nT. Paper Table 1: 400 nT.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub noise_std_nt: Option<PerAxis>,
    /// White noise as a density, nT/sqrt(Hz); per-sample std = density * sqrt(rate).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub noise_density_nt_sqrt_hz: Option<PerAxis>,
    /// Standard deviation of the turn-on bias, nT.
    pub turn_on_bias_std_nt: PerAxis,
    /// Bias random walk, nT/sqrt(s).
    pub bias_rw_nt_sqrt_s: PerAxis,
    /// Gauss-Markov bias steady-state standard deviation, nT. Needs `bias_gm_tau_s`.
    pub bias_gm_std_nt: PerAxis,
    /// Correlation time of the Gauss-Markov bias, s (> 0).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub bias_gm_tau_s: Option<PerAxis>,
    /// Quantisation step, nT; 0 = none.
    pub lsb_nt: PerAxis,
    /// Range, nT; absent = no saturation.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub range_nt: Option<PerAxis>,
    /// Hard-iron offset: a field fixed to the body (magnetised parts of the vehicle), nT, body axes.
    pub hard_iron_nt: PerAxis,
    /// Soft-iron matrix S (dimensionless, rows of the matrix, row-major): the field at the sensor is
    /// `S * B_true + hard_iron`. Absent = identity.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub soft_iron_matrix: Option<[[f64; 3]; 3]>,
    /// How the signs of bias, scale factor and misalignment are chosen.
    pub signs: SignMode,
}

/// Default of [`SensorProfile::drift_update_interval_s`], s: the slow bias terms (random walk and
/// Gauss-Markov) are propagated every 0.1 s and held in between (see [`crate::triad`] for the exact
/// discretisation, what the hold changes, and why 0.1 s).
pub const DEFAULT_DRIFT_UPDATE_INTERVAL_S: f64 = 0.1;

/// A complete sensor profile: the three sensors of a 9-axis unit.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SensorProfile {
    /// Free text: what the profile is and where its figures come from.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
    /// Update interval of the two slow bias terms (bias random walk and Gauss-Markov bias
    /// instability) of all three sensors, s (>= 0, finite). Absent = [`DEFAULT_DRIFT_UPDATE_INTERVAL_S`]
    /// (0.1 s). The terms are propagated with the exact discretisation for the interval and held
    /// (zero-order hold) between updates; the interval is rounded to the nearest whole number of
    /// samples, and anything below 1.5 samples (including 0) means every sample, which is the
    /// sample-by-sample model bit for bit. Profiles without either term are not affected at all.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub drift_update_interval_s: Option<f64>,
    /// Gyroscope errors.
    pub gyroscope: GyroscopeConfig,
    /// Accelerometer errors.
    pub accelerometer: AccelerometerConfig,
    /// Magnetometer errors.
    pub magnetometer: MagnetometerConfig,
    /// Airspeed sensor errors; absent = no airspeed sensor (the harness passes the true airspeed).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub airspeed: Option<AirspeedConfig>,
}

/// Keys accepted in `[gyroscope]`.
pub const GYROSCOPE_KEYS: &[&str] = &[
    "scale_factor_percent",
    "misalignment_deg",
    "bias_deg_s",
    "noise_std_deg_s",
    "arw_deg_sqrt_h",
    "noise_density_deg_s_sqrt_hz",
    "turn_on_bias_std_deg_s",
    "bias_rw_deg_s_sqrt_s",
    "bias_gm_std_deg_s",
    "bias_gm_tau_s",
    "lsb_deg_s",
    "range_deg_s",
    "signs",
];

/// Keys accepted in `[accelerometer]`.
pub const ACCELEROMETER_KEYS: &[&str] = &[
    "scale_factor_percent",
    "misalignment_deg",
    "bias_m_s2",
    "noise_std_m_s2",
    "vrw_m_s_sqrt_h",
    "noise_density_m_s2_sqrt_hz",
    "turn_on_bias_std_m_s2",
    "bias_rw_m_s2_sqrt_s",
    "bias_gm_std_m_s2",
    "bias_gm_tau_s",
    "lsb_m_s2",
    "range_m_s2",
    "signs",
];

/// Keys accepted in `[magnetometer]`.
pub const MAGNETOMETER_KEYS: &[&str] = &[
    "scale_factor_percent",
    "misalignment_deg",
    "bias_nt",
    "noise_std_nt",
    "noise_density_nt_sqrt_hz",
    "turn_on_bias_std_nt",
    "bias_rw_nt_sqrt_s",
    "bias_gm_std_nt",
    "bias_gm_tau_s",
    "lsb_nt",
    "range_nt",
    "hard_iron_nt",
    "soft_iron_matrix",
    "signs",
];

/// Top-level keys of a profile file.
pub const PROFILE_KEYS: &[&str] =
    &["description", "drift_update_interval_s", "gyroscope", "accelerometer", "magnetometer", "airspeed"];

/// The words a unit suffix is made of.
const UNIT_TOKENS: &[&str] = &["deg", "s", "s2", "m", "nt", "sqrt", "h", "hz", "percent"];

/// Checks the keys of `table` (at `prefix`, e.g. `"gyroscope."`, or `""` at the top) against
/// `known`. An unknown key that is the beginning of a known one followed by `_` (e.g. `bias` for
/// `bias_deg_s`) is reported as a missing unit.
pub(crate) fn check_keys(table: &toml::Table, prefix: &str, known: &[&str]) -> Result<(), ConfigError> {
    for key in table.keys() {
        if known.contains(&key.as_str()) {
            continue;
        }
        let stem = format!("{key}_");
        let candidates: Vec<&str> = known.iter().copied().filter(|k| k.starts_with(&stem)).collect();
        // Prefer the spellings that add only a unit (`bias` -> `bias_deg_s`, not `bias_rw_...`).
        let unit_only: Vec<&str> = candidates
            .iter()
            .copied()
            .filter(|k| k[stem.len()..].split('_').all(|t| UNIT_TOKENS.contains(&t)))
            .collect();
        let chosen = if unit_only.is_empty() { candidates } else { unit_only };
        let with_unit: Vec<String> = chosen.iter().map(|k| format!("`{prefix}{k}`")).collect();
        if !with_unit.is_empty() {
            return Err(ConfigError::MissingUnit {
                key: format!("{prefix}{key}"),
                expected: with_unit.join(" or "),
            });
        }
        return Err(ConfigError::UnknownKey { key: format!("{prefix}{key}"), known: known.join(", ") });
    }
    Ok(())
}

/// Checks the keys of a whole profile table (top level and the three sensor tables).
pub(crate) fn check_profile_keys(table: &toml::Table, prefix: &str) -> Result<(), ConfigError> {
    check_keys(table, prefix, PROFILE_KEYS)?;
    for (section, known) in [
        ("gyroscope", GYROSCOPE_KEYS),
        ("accelerometer", ACCELEROMETER_KEYS),
        ("magnetometer", MAGNETOMETER_KEYS),
        ("airspeed", AIRSPEED_KEYS),
    ] {
        if let Some(toml::Value::Table(sub)) = table.get(section) {
            check_keys(sub, &format!("{prefix}{section}."), known)?;
        }
    }
    Ok(())
}

/// Turns a toml error into a one-line [`ConfigError::Toml`] with the line number when known.
pub(crate) fn toml_error(origin: &str, text: &str, err: &toml::de::Error) -> ConfigError {
    let line = err.span().map(|span| text[..span.start.min(text.len())].matches('\n').count() + 1);
    let message = err.message().replace('\n', " ");
    ConfigError::Toml {
        origin: origin.to_string(),
        message: match line {
            Some(line) => format!("line {line}: {message}"),
            None => message,
        },
    }
}

impl SensorProfile {
    /// Parses a profile from TOML text. `origin` names the text in error messages (a path, or
    /// `built-in profile NAME`). Checks keys (unknown key, key without unit) and types; the values
    /// themselves are checked when a model is built ([`crate::SensorModel::new`]) or by
    /// [`SensorProfile::validate`].
    pub fn from_toml_str(text: &str, origin: &str) -> Result<Self, ConfigError> {
        let table: toml::Table = toml::from_str(text).map_err(|e| toml_error(origin, text, &e))?;
        check_profile_keys(&table, "")?;
        toml::from_str(text).map_err(|e| toml_error(origin, text, &e))
    }

    /// Reads and parses a profile file.
    pub fn from_file(path: &std::path::Path) -> Result<Self, ConfigError> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| ConfigError::Io { path: path.display().to_string(), message: e.to_string() })?;
        Self::from_toml_str(&text, &path.display().to_string())
    }

    /// Checks every value (signs of deviations, finiteness, conflicting or missing keys) for a
    /// simulation at `sample_rate_hz`, the same checks [`crate::SensorModel::new`] makes.
    pub fn validate(&self, sample_rate_hz: f64) -> Result<(), ConfigError> {
        if let Some(a) = &self.airspeed {
            a.validate()?;
        }
        crate::spec::ProfileSpec::from_profile(self, sample_rate_hz).map(|_| ())
    }
}
