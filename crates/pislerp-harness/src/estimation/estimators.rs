//! Estimators by name, with their parameters from TOML (`[[estimators]]` entries of a config, or
//! the `--config` file of `pislerp estimate`). Every key is documented in `configs/README.md`; the
//! keys are the fields of the estimator crate's parameter types, read by
//! [`params_table`](super::params_table).

use glam::DQuat;
use pislerp_estimator::{
    AttitudeEstimator, GyroOnly, GyroOnlyParams, Initialisation, Madgwick, MadgwickParams, Mahony,
    MahonyParams, PiSlerp, PiSlerpParams,
};
use serde::de::Error as _;
use serde::{Deserialize, Deserializer};
use toml::{Table, Value};

pub use super::params_table::{PAPER_DEFAULT_KI, PAPER_DEFAULT_KP};
use super::params_table::{flat_params, pi_slerp_params};
use crate::error::CliError;

// The estimator kinds a `name` may give: the estimator crate's list.
use pislerp_estimator::ESTIMATOR_NAMES as KINDS;

/// One configured estimator: its kind (`name`), an optional `label` naming it in outputs (to run
/// one kind twice with different parameters) and its parameters.
#[derive(Debug, Clone, PartialEq)]
pub enum EstimatorSpec {
    /// `gyro-only`.
    GyroOnly {
        /// Name in outputs (default `gyro-only`).
        label: Option<String>,
        /// Its parameters.
        params: GyroOnlyParams,
    },
    /// `pi-slerp`.
    PiSlerp(Box<PiSlerpSpec>),
    /// `mahony`.
    Mahony {
        /// Name in outputs (default `mahony`).
        label: Option<String>,
        /// Its parameters.
        params: MahonyParams,
    },
    /// `madgwick`.
    Madgwick {
        /// Name in outputs (default `madgwick`).
        label: Option<String>,
        /// Its parameters.
        params: MadgwickParams,
    },
}

/// A `pi-slerp` entry: a preset and the keys that override single parameters of it.
#[derive(Debug, Clone, PartialEq)]
pub struct PiSlerpSpec {
    /// Name in outputs (default `pi-slerp`).
    pub label: Option<String>,
    /// The starting set; `None`: fixed-wing for flights and streams, hand-held for BROAD trials.
    pub preset: Option<Preset>,
    /// The entry's other keys, as written.
    pub overrides: Table,
    /// The resulting parameters (over the fixed-wing set when `preset` is `None`).
    pub params: PiSlerpParams,
}

/// `pi-slerp` starting points.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Preset {
    /// [`PiSlerpParams::default`], the same as `fixed-wing`.
    Improved,
    /// [`PiSlerpParams::fixed_wing`].
    FixedWing,
    /// [`PiSlerpParams::hand_held`].
    HandHeld,
    /// [`PiSlerpParams::consumer`].
    Consumer,
    /// [`PiSlerpParams::paper`] with [`PAPER_DEFAULT_KP`] and [`PAPER_DEFAULT_KI`].
    Paper,
}

impl Preset {
    /// The parameter set this preset names.
    pub fn params(self) -> PiSlerpParams {
        match self {
            Self::Paper => PiSlerpParams::paper(PAPER_DEFAULT_KP, PAPER_DEFAULT_KI),
            Self::HandHeld => PiSlerpParams::hand_held(),
            Self::Consumer => PiSlerpParams::consumer(),
            Self::FixedWing | Self::Improved => PiSlerpParams::fixed_wing(),
        }
    }
}

impl PiSlerpSpec {
    /// The spec of `preset` (fixed-wing when `None`) with `overrides`; `Err` is one line.
    pub fn new(label: Option<String>, preset: Option<Preset>, overrides: Table) -> Result<Self, String> {
        let params = pi_slerp_params(&preset.unwrap_or(Preset::FixedWing).params(), &overrides)?;
        Ok(Self { label, preset, overrides, params })
    }
}

impl<'de> Deserialize<'de> for EstimatorSpec {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        Self::from_table(Table::deserialize(d)?).map_err(D::Error::custom)
    }
}

impl EstimatorSpec {
    /// The spec of one `[[estimators]]` table (`name`, optional `label`, the kind's keys); `Err`
    /// is one line naming the key.
    pub fn from_table(mut t: Table) -> Result<Self, String> {
        let name = match t.remove("name") {
            Some(Value::String(s)) => s,
            _ => return Err(format!("`name`: expected one of {}", KINDS.join(", "))),
        };
        let label = match t.remove("label") {
            None => None,
            Some(Value::String(s)) => Some(s),
            Some(other) => return Err(format!("`label`: expected a string, got {other}")),
        };
        let kind = name.as_str();
        let in_kind = |e: String| format!("{kind}: {e}");
        match kind {
            "gyro-only" => Ok(Self::GyroOnly { label, params: flat_params(t).map_err(in_kind)? }),
            "mahony" => Ok(Self::Mahony { label, params: flat_params(t).map_err(in_kind)? }),
            "madgwick" => Ok(Self::Madgwick { label, params: flat_params(t).map_err(in_kind)? }),
            "pi-slerp" => {
                let preset = match t.remove("preset") {
                    None => None,
                    Some(v) => Some(Preset::deserialize(v).map_err(|e| {
                        format!("pi-slerp: `preset`: {}", crate::io::one_line(&e.to_string()))
                    })?),
                };
                Ok(Self::PiSlerp(Box::new(PiSlerpSpec::new(label, preset, t).map_err(in_kind)?)))
            }
            other => Err(format!("unknown estimator `{other}` (expected one of {})", KINDS.join(", "))),
        }
    }

    /// The spec of an estimator by its name with default parameters.
    pub fn by_name(name: &str) -> Result<Self, CliError> {
        let preset = |label: &str, preset: Preset| {
            PiSlerpSpec::new(Some(label.into()), Some(preset), Table::new())
                .map(|s| Self::PiSlerp(Box::new(s)))
                .map_err(CliError::new)
        };
        match name {
            "gyro-only" => Ok(Self::GyroOnly { label: None, params: GyroOnlyParams::default() }),
            "pi-slerp" => PiSlerpSpec::new(None, None, Table::new())
                .map(|s| Self::PiSlerp(Box::new(s)))
                .map_err(CliError::new),
            "pi-slerp-paper" => preset("pi-slerp-paper", Preset::Paper),
            "pi-slerp-hand-held" => preset("pi-slerp-hand-held", Preset::HandHeld),
            "pi-slerp-consumer" => preset("pi-slerp-consumer", Preset::Consumer),
            "mahony" => Ok(Self::Mahony { label: None, params: MahonyParams::default() }),
            "madgwick" => Ok(Self::Madgwick { label: None, params: MadgwickParams::default() }),
            other => Err(CliError::new(format!(
                "unknown estimator `{other}` (expected gyro-only, pi-slerp, pi-slerp-hand-held, pi-slerp-consumer, pi-slerp-paper, mahony or madgwick)"
            ))),
        }
    }

    /// The kind's name (`gyro-only`, `pi-slerp`, `mahony`, `madgwick`).
    pub fn kind(&self) -> &'static str {
        match self {
            Self::GyroOnly { .. } => "gyro-only",
            Self::PiSlerp(_) => "pi-slerp",
            Self::Mahony { .. } => "mahony",
            Self::Madgwick { .. } => "madgwick",
        }
    }

    /// The spec for hand-held data (BROAD's trials): a `pi-slerp` without a `preset` takes the
    /// hand-held set ([`PiSlerpParams::hand_held`]: rest without an airspeed) under its keys;
    /// every other spec is returned as it is.
    pub fn for_hand_held(&self) -> Result<Self, CliError> {
        match self {
            Self::PiSlerp(s) if s.preset.is_none() => {
                PiSlerpSpec::new(s.label.clone(), Some(Preset::HandHeld), s.overrides.clone())
                    .map(|s| Self::PiSlerp(Box::new(s)))
                    .map_err(|e| CliError::new(format!("estimator `{}`: {e}", self.label())))
            }
            other => Ok(other.clone()),
        }
    }

    /// The name in outputs: the label, or the kind's name.
    pub fn label(&self) -> String {
        let label = match self {
            Self::GyroOnly { label, .. } | Self::Mahony { label, .. } | Self::Madgwick { label, .. } => label,
            Self::PiSlerp(s) => &s.label,
        };
        label.clone().unwrap_or_else(|| self.kind().to_string())
    }

    /// Builds the estimator for samples `nominal_dt_s` apart, starting from `init`.
    pub fn build(
        &self,
        nominal_dt_s: f64,
        init: Initialisation<DQuat>,
    ) -> Result<Box<dyn AttitudeEstimator<f64> + Send>, CliError> {
        let label = self.label();
        let err = |e: pislerp_estimator::ConfigError| CliError::new(format!("estimator `{label}`: {e}"));
        Ok(match self {
            Self::GyroOnly { params, .. } => Box::new(GyroOnly::new(*params, init).map_err(err)?),
            Self::PiSlerp(s) => Box::new(PiSlerp::new(s.params, nominal_dt_s, init).map_err(err)?),
            Self::Mahony { params, .. } => Box::new(Mahony::new(*params, init).map_err(err)?),
            Self::Madgwick { params, .. } => Box::new(Madgwick::new(*params, init).map_err(err)?),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, Deserialize)]
    #[serde(deny_unknown_fields)]
    struct List {
        estimators: Vec<EstimatorSpec>,
    }

    #[test]
    fn specs_parse_from_toml() {
        let l: List = toml::from_str(
            r#"
            [[estimators]]
            name = "pi-slerp"
            tau_s = 3.0
            construction = "field-first"
            [[estimators]]
            name = "pi-slerp"
            label = "pi-slerp-paper"
            preset = "paper"
            [[estimators]]
            name = "mahony"
            kp_per_s = 2.0
            "#,
        )
        .unwrap();
        assert_eq!(l.estimators.len(), 3);
        assert_eq!(l.estimators[1].label(), "pi-slerp-paper");
        let EstimatorSpec::PiSlerp(s) = &l.estimators[0] else { panic!() };
        let p = Value::try_from(s.params).unwrap();
        assert_eq!(p["gains"]["time_constants"]["tau_s"].as_float(), Some(3.0));
        assert_eq!(p["gains"]["time_constants"]["bias_tau_s"].as_float(), Some(600.0));
        assert_eq!(p["construction"].as_str(), Some("field-first"));
        let EstimatorSpec::PiSlerp(s) = &l.estimators[1] else { panic!() };
        assert_eq!(s.params, PiSlerpParams::paper(PAPER_DEFAULT_KP, PAPER_DEFAULT_KI));
    }

    #[test]
    fn unknown_key_and_unknown_name_are_errors() {
        let e = toml::from_str::<List>("[[estimators]]\nname = \"pi-slerp\"\ntau = 3.0\n").unwrap_err();
        assert!(e.to_string().contains("tau"), "{e}");
        let e = toml::from_str::<List>("[[estimators]]\nname = \"kalman\"\n").unwrap_err();
        assert!(e.to_string().contains("kalman"), "{e}");
        assert!(EstimatorSpec::by_name("vqf").is_err());
    }

    #[test]
    fn invalid_parameter_is_named_when_built() {
        let s = EstimatorSpec::from_table(toml::from_str("name = \"pi-slerp\"\ntau_s = -2.0\n").unwrap())
            .unwrap();
        let e = s.build(0.01, Initialisation::FirstSample).err().unwrap();
        assert_eq!(e.message, "estimator `pi-slerp`: parameter `tau_s`: a finite value > 0 (got -2)");
    }

    #[test]
    fn paper_default_gains_match_the_improved_time_constants_at_60_hz() {
        let dt: f64 = 1.0 / 60.0;
        assert!((PAPER_DEFAULT_KP - (1.0 - (-dt / 20.0).exp())).abs() < 1e-9);
        assert!((PAPER_DEFAULT_KI - dt * dt / (20.0 * 300.0)).abs() < 1e-14);
    }
}
