//! The family file (`configs/family.toml`): the Monte Carlo runs per flight, the estimators, and
//! each flight's run config, sensor class and half. Keys in `configs/README.md`.

use std::path::{Path, PathBuf};

use serde::Deserialize;

use crate::error::CliError;
use crate::estimation::estimators::EstimatorSpec;
use crate::io::read_toml;
use crate::scenario::{LoadedConfig, check_labels, load_config};

/// Which half of the family a flight belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Half {
    /// Defaults are chosen on these flights.
    Tuning,
    /// Kept out of the tuning, reported beside it.
    Check,
}

impl Half {
    /// The name in outputs.
    pub fn name(self) -> &'static str {
        match self {
            Self::Tuning => "tuning",
            Self::Check => "check",
        }
    }
}

/// One `[[flights]]` entry.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FamilyFlight {
    /// The run config (`[flight]`, `[sensors]`, `[run] init`), relative to the family file.
    pub config: PathBuf,
    /// Sensor class, for the per-class figures (for example `table1`, `consumer`).
    pub class: String,
    /// `tuning` or `check`.
    pub half: Half,
    /// Name in outputs (default: the config's file name without `.toml`).
    pub name: Option<String>,
}

impl FamilyFlight {
    /// The name in outputs.
    pub fn label(&self) -> String {
        self.name.clone().unwrap_or_else(|| {
            self.config.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default()
        })
    }

    /// Loads the run config.
    pub fn load(&self) -> Result<LoadedConfig, CliError> {
        load_config(Some(&self.config))
    }
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct FamilyToml {
    #[serde(default = "one")]
    runs: u32,
    #[serde(default)]
    estimators: Vec<EstimatorSpec>,
    flights: Vec<FamilyFlight>,
}

fn one() -> u32 {
    1
}

/// The family file, paths resolved against its directory.
#[derive(Debug, Clone)]
pub struct FamilyFile {
    /// Monte Carlo runs per flight (default 1).
    pub runs: u32,
    /// The estimators (default: gyro-only, pi-slerp, pi-slerp-paper).
    pub estimators: Vec<EstimatorSpec>,
    /// The flights.
    pub flights: Vec<FamilyFlight>,
}

/// The estimators of a family without `[[estimators]]`.
const DEFAULT_ESTIMATORS: [&str; 3] = ["gyro-only", "pi-slerp", "pi-slerp-paper"];

impl FamilyFile {
    /// Reads and checks a family file.
    pub fn load(path: &Path) -> Result<Self, CliError> {
        let parsed: FamilyToml = read_toml(path)?;
        if parsed.flights.is_empty() {
            return Err(CliError::new(format!(
                "{}: [[flights]]: at least one flight is needed",
                path.display()
            )));
        }
        if parsed.runs == 0 {
            return Err(CliError::new(format!("{}: runs: at least 1 (got 0)", path.display())));
        }
        let base = path.parent().unwrap_or(Path::new(""));
        let flights: Vec<FamilyFlight> =
            parsed.flights.into_iter().map(|f| FamilyFlight { config: base.join(&f.config), ..f }).collect();
        let mut names: Vec<String> = Vec::new();
        for f in &flights {
            let n = f.label();
            if names.contains(&n) {
                return Err(CliError::new(format!(
                    "{}: [[flights]]: two flights named `{n}` (give one a `name`)",
                    path.display()
                )));
            }
            names.push(n);
        }
        let estimators = if parsed.estimators.is_empty() {
            DEFAULT_ESTIMATORS.iter().map(|n| EstimatorSpec::by_name(n)).collect::<Result<_, _>>()?
        } else {
            parsed.estimators
        };
        check_labels(estimators.iter().map(EstimatorSpec::label), &path.display().to_string())?;
        Ok(Self { runs: parsed.runs, estimators, flights })
    }
}

/// The `[[estimators]]` of a `--config` file (as for `pislerp broad`).
pub fn estimators_file(path: &Path) -> Result<Vec<EstimatorSpec>, CliError> {
    #[derive(Deserialize)]
    #[serde(deny_unknown_fields)]
    struct List {
        estimators: Vec<EstimatorSpec>,
    }
    let list: List = read_toml(path)?;
    if list.estimators.is_empty() {
        return Err(CliError::new(format!(
            "{}: [[estimators]]: at least one estimator is needed",
            path.display()
        )));
    }
    check_labels(list.estimators.iter().map(EstimatorSpec::label), &path.display().to_string())?;
    Ok(list.estimators)
}

/// `out/family-<family file stem>`.
pub fn default_out(family: &Path) -> PathBuf {
    let stem =
        family.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_else(|| "family".into());
    PathBuf::from("out").join(format!("family-{stem}"))
}
