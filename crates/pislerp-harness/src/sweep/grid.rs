//! The grid file of `pislerp sweep` (TOML; every key in `configs/README.md`): what to score on
//! (`[data]`), the estimator with its fixed parameters (`[estimator]`) and the parameters to vary
//! (`[grid]`), and the parameter sets of the grid (the full Cartesian product of the axes).
//!
//! ```toml
//! [data]
//! broad = "../../../shared/data/broad"   # a BROAD directory (relative to this file), and/or
//! run_configs = ["../smoke.toml"]        # run configs: simulated flights
//! [estimator]
//! name = "pi-slerp"                      # one [[estimators]] entry of a run config
//! bias_tau_s = 300                       # fixed for the whole grid
//! [grid]
//! tau_s = [5, 10, 20, 40]                # a list of values ...
//! acc_lowpass_tau_s = { start = 0.5, stop = 2.0, step = 0.5 }   # ... or a range, stop included
//! ```
//!
//! The axes keep the order of the file (the first two are the heat map's x and y); the product is
//! enumerated with the last axis varying fastest, as nested loops in file order would.
//!
//! Checked before any work: every `[grid]` key is a parameter of the estimator (else the error
//! names the key and lists the valid ones), no key is both fixed and varied, no axis is empty, a
//! range has a finite `step > 0` and `stop >= start`; and, by [`Grid::specs`], every parameter
//! set builds (a value out of range is named with its set).

use std::path::{Path, PathBuf};

use pislerp_estimator::Initialisation;
use serde::Deserialize;
use toml::de::{DeTable, DeValue};

use crate::error::CliError;
use crate::estimation::estimators::EstimatorSpec;
use crate::estimation::params_table::{field_names, pi_slerp_keys};
use crate::io::one_line;
use pislerp_estimator::{GyroOnlyParams, MadgwickParams, MahonyParams};

/// Most values one `{start, stop, step}` range may expand to (a typo guard).
pub const MAX_RANGE_VALUES: usize = 10_000;

/// The parameters a grid may vary, per estimator kind: every key of the kind's `[[estimators]]`
/// entry except `name` and `label`, read from the estimator crate's parameter types (as the
/// estimator entries themselves are), so the list cannot drift from the keys an entry accepts.
pub fn valid_parameters(kind: &str) -> Vec<String> {
    let names = |fields: &[&str]| fields.iter().map(|f| f.to_string()).collect::<Vec<_>>();
    match kind {
        "gyro-only" => names(field_names::<GyroOnlyParams>()),
        "pi-slerp" => std::iter::once("preset".to_string()).chain(pi_slerp_keys().iter().cloned()).collect(),
        "mahony" => names(field_names::<MahonyParams>()),
        "madgwick" => names(field_names::<MadgwickParams>()),
        _ => Vec::new(),
    }
}

/// The estimator kinds a grid may name (`pi-slerp-paper` is `pi-slerp` with `preset = "paper"`).
pub const KINDS: [&str; 5] = ["gyro-only", "pi-slerp", "pi-slerp-paper", "mahony", "madgwick"];

/// The file as written.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct GridFileToml {
    data: DataToml,
    estimator: toml::Table,
    grid: toml::Table,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct DataToml {
    broad: Option<PathBuf>,
    trials: Option<Vec<String>>,
    #[serde(default)]
    run_configs: Vec<PathBuf>,
}

/// `[data]`: what every parameter set is scored on (paths resolved against the grid file's
/// directory).
#[derive(Debug, Clone, PartialEq)]
pub struct DataSet {
    /// A directory of BROAD `.mat` trials.
    pub broad: Option<PathBuf>,
    /// Only these trials of `broad` (names without `.mat`); `None`: every trial.
    pub trials: Option<Vec<String>>,
    /// Run configs whose flights (every Monte Carlo run) are scored; their `[[estimators]]` are
    /// ignored.
    pub run_configs: Vec<PathBuf>,
}

/// One varied parameter and its values, in the order given.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    /// The estimator key.
    pub name: String,
    /// Its values (numbers, strings or booleans, as the key takes).
    pub values: Vec<toml::Value>,
}

/// A parsed, checked grid.
#[derive(Debug, Clone)]
pub struct Grid {
    /// The grid file (for messages and the summary).
    pub origin: String,
    /// The data set.
    pub data: DataSet,
    /// The `[estimator]` table (with `pi-slerp-paper` spelt out as `pi-slerp`, `preset = "paper"`).
    pub estimator: toml::Table,
    /// The estimator's kind (`name`).
    pub kind: String,
    /// The varied parameters, in file order.
    pub axes: Vec<Axis>,
}

/// Text of a TOML value for tables, CSV cells and labels: numbers as written, strings bare.
pub fn value_text(v: &toml::Value) -> String {
    match v {
        toml::Value::String(s) => s.clone(),
        toml::Value::Float(f) => {
            let mut b = ryu::Buffer::new();
            let s = b.format(*f);
            s.strip_suffix(".0").unwrap_or(s).to_string()
        }
        other => other.to_string(),
    }
}

impl Grid {
    /// Reads and checks the grid file at `path`.
    pub fn load(path: &Path) -> Result<Self, CliError> {
        let origin = path.display().to_string();
        let text = crate::io::text_file::read_text(path)?;
        let base = path.parent().map(Path::to_path_buf).unwrap_or_default();
        Self::parse(&text, &origin, &base)
    }

    /// Parses and checks a grid from its text; `origin` names it in errors, relative paths start
    /// from `base`.
    pub fn parse(text: &str, origin: &str, base: &Path) -> Result<Self, CliError> {
        let err = |m: String| CliError::new(format!("{origin}: {m}"));
        let file: GridFileToml = toml::from_str(text).map_err(|e| err(one_line(&e.to_string())))?;
        let resolve = |p: PathBuf| if p.is_absolute() { p } else { base.join(p) };
        let data = DataSet {
            broad: file.data.broad.map(resolve),
            trials: file.data.trials,
            run_configs: file.data.run_configs.into_iter().map(resolve).collect(),
        };
        if data.trials.is_some() && data.broad.is_none() {
            return Err(err("[data] trials: needs `broad`, the directory they are in".into()));
        }
        if let Some(t) = &data.trials {
            if t.is_empty() {
                return Err(err("[data] trials: empty list (leave it out to score every trial)".into()));
            }
            if let Some(d) = t.iter().enumerate().find(|(i, n)| t[..*i].contains(n)) {
                return Err(err(format!("[data] trials: `{}` is listed twice", d.1)));
            }
        }
        let mut estimator = file.estimator;
        let kind = match estimator.get("name") {
            Some(toml::Value::String(s)) => s.clone(),
            _ => {
                return Err(err(format!("[estimator] name: expected one of {}", KINDS.join(", "))));
            }
        };
        if !KINDS.contains(&kind.as_str()) {
            return Err(err(format!(
                "[estimator] name: unknown estimator `{kind}` (expected one of {})",
                KINDS.join(", ")
            )));
        }
        let kind = if kind == "pi-slerp-paper" {
            estimator.insert("name".into(), "pi-slerp".into());
            estimator.entry("preset").or_insert_with(|| "paper".into());
            estimator.entry("label").or_insert_with(|| "pi-slerp-paper".into());
            "pi-slerp".to_string()
        } else {
            kind
        };
        let valid = valid_parameters(&kind);
        for key in estimator.keys().filter(|k| *k != "name" && *k != "label") {
            if !valid.contains(key) {
                return Err(err(format!(
                    "[estimator] {key}: not a parameter of `{kind}` (valid: {})",
                    valid.join(", ")
                )));
            }
        }
        let order = grid_key_order(text);
        let mut keys: Vec<&String> = file.grid.keys().collect();
        keys.sort_by_key(|k| order.iter().position(|o| o == *k).unwrap_or(usize::MAX));
        if keys.is_empty() {
            return Err(err("[grid]: no parameter to vary (add e.g. `tau_s = [5, 10, 20]`)".into()));
        }
        let mut axes = Vec::with_capacity(keys.len());
        for key in keys {
            if !valid.contains(key) {
                return Err(err(format!(
                    "[grid] {key}: not a parameter of `{kind}` (valid: {})",
                    valid.join(", ")
                )));
            }
            if estimator.contains_key(key) {
                return Err(err(format!("[grid] {key}: also fixed in [estimator]; set it in one place")));
            }
            let values = axis_values(&file.grid[key]).map_err(|m| err(format!("[grid] {key}: {m}")))?;
            axes.push(Axis { name: key.clone(), values });
        }
        Ok(Self { origin: origin.to_string(), data, estimator, kind, axes })
    }

    /// Number of parameter sets (the product of the axes' lengths, saturating).
    pub fn len(&self) -> usize {
        self.axes.iter().fold(1usize, |n, a| n.saturating_mul(a.values.len()))
    }

    /// Number of parameter sets, `None` when it does not fit a `usize`.
    pub fn checked_len(&self) -> Option<usize> {
        self.axes.iter().try_fold(1usize, |n, a| n.checked_mul(a.values.len()))
    }

    /// Number of parameter sets as a float, for messages about grids too large to count
    /// (`1e36`).
    pub fn approximate_len(&self) -> String {
        format!("{:.3e}", self.axes.iter().map(|a| a.values.len() as f64).product::<f64>())
    }

    /// Always false: a checked grid has at least one set.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The axes' lengths joined by ` x ` (`4 x 3`).
    pub fn shape(&self) -> String {
        self.axes.iter().map(|a| a.values.len().to_string()).collect::<Vec<_>>().join(" x ")
    }

    /// The value index on each axis of parameter set `k` (last axis fastest).
    pub fn indices(&self, mut k: usize) -> Vec<usize> {
        let mut idx = vec![0; self.axes.len()];
        for (i, a) in self.axes.iter().enumerate().rev() {
            idx[i] = k % a.values.len();
            k /= a.values.len();
        }
        idx
    }

    /// The values of parameter set `k`, one per axis.
    pub fn values(&self, k: usize) -> Vec<&toml::Value> {
        self.indices(k).iter().zip(&self.axes).map(|(i, a)| &a.values[*i]).collect()
    }

    /// `tau_s = 10, acc_lowpass_tau_s = 1` for parameter set `k`.
    pub fn describe(&self, k: usize) -> String {
        self.axes
            .iter()
            .zip(self.values(k))
            .map(|(a, v)| format!("{} = {}", a.name, value_text(v)))
            .collect::<Vec<_>>()
            .join(", ")
    }

    /// The estimator table of parameter set `k`: `[estimator]` plus the set's values.
    pub fn table(&self, k: usize) -> toml::Table {
        let mut t = self.estimator.clone();
        for (a, v) in self.axes.iter().zip(self.values(k)) {
            t.insert(a.name.clone(), v.clone());
        }
        t
    }

    /// The estimator of parameter set `k`.
    pub fn spec(&self, k: usize) -> Result<EstimatorSpec, CliError> {
        toml::Value::Table(self.table(k)).try_into::<EstimatorSpec>().map_err(|e| {
            CliError::new(format!(
                "{}: parameter set {}: {}",
                self.origin,
                self.describe(k),
                one_line(&e.to_string())
            ))
        })
    }

    /// Every parameter set's estimator, in grid order, each built once so a bad value is named
    /// (with its set) before any work is done.
    pub fn specs(&self) -> Result<Vec<EstimatorSpec>, CliError> {
        (0..self.len())
            .map(|k| {
                let spec = self.spec(k)?;
                spec.build(0.01, Initialisation::FirstSample).map_err(|e| {
                    CliError::new(format!(
                        "{}: parameter set {}: {}",
                        self.origin,
                        self.describe(k),
                        e.message
                    ))
                })?;
                Ok(spec)
            })
            .collect()
    }

    /// The name of the estimator in outputs.
    pub fn label(&self) -> String {
        match self.estimator.get("label") {
            Some(toml::Value::String(s)) => s.clone(),
            _ => self.kind.clone(),
        }
    }
}

/// The keys of the file's `[grid]` table in the order written (the toml crate's maps are sorted).
fn grid_key_order(text: &str) -> Vec<String> {
    let Ok(doc) = DeTable::parse(text) else {
        return Vec::new();
    };
    let Some(grid) = doc.get_ref().get("grid") else {
        return Vec::new();
    };
    let DeValue::Table(t) = grid.get_ref() else {
        return Vec::new();
    };
    let mut keys: Vec<(usize, String)> =
        t.iter().map(|(k, _)| (k.span().start, k.get_ref().to_string())).collect();
    keys.sort();
    keys.into_iter().map(|(_, k)| k).collect()
}

/// The values of one `[grid]` entry: a non-empty list, or a `{start, stop, step}` range.
fn axis_values(v: &toml::Value) -> Result<Vec<toml::Value>, String> {
    match v {
        toml::Value::Array(a) if a.is_empty() => Err("empty list: give at least one value".into()),
        toml::Value::Array(a) => Ok(a.clone()),
        toml::Value::Table(t) => range_values(t),
        other => Err(format!(
            "expected a list of values (`[5, 10, 20]`) or a range (`{{ start = 5, stop = 20, step = 5 }}`), got {other}"
        )),
    }
}

fn range_values(t: &toml::Table) -> Result<Vec<toml::Value>, String> {
    for k in t.keys() {
        if !["start", "stop", "step"].contains(&k.as_str()) {
            return Err(format!("range: unknown key `{k}` (expected start, stop, step)"));
        }
    }
    let num = |k: &str| match t.get(k) {
        Some(toml::Value::Integer(i)) => Ok((*i as f64, true)),
        Some(toml::Value::Float(f)) if f.is_finite() => Ok((*f, false)),
        Some(other) => Err(format!("range: `{k}` must be a finite number, got {other}")),
        None => Err(format!("range: `{k}` is missing (a range needs start, stop and step)")),
    };
    let ((start, si), (stop, ei), (step, pi)) = (num("start")?, num("stop")?, num("step")?);
    if step <= 0.0 {
        return Err(format!("range: step must be > 0, got {step}"));
    }
    if stop < start {
        return Err(format!("range: stop ({stop}) is below start ({start}): the range is empty"));
    }
    // Stop is included when it lies on the grid, up to rounding of the division.
    let n = ((stop - start) / step + 1e-9).floor() + 1.0;
    if n > MAX_RANGE_VALUES as f64 {
        return Err(format!("range: {n} values, more than {MAX_RANGE_VALUES}"));
    }
    let integers = si && ei && pi;
    Ok((0..n as usize)
        .map(|i| {
            let x = start + i as f64 * step;
            if integers {
                toml::Value::Integer(x.round() as i64)
            } else {
                // 0.1 * 3 is 0.30000000000000004: keep 12 significant digits.
                toml::Value::Float(format!("{x:.11e}").parse().unwrap_or(x))
            }
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<Grid, CliError> {
        Grid::parse(text, "g.toml", Path::new("/base"))
    }

    /// Parsed and every set built.
    fn checked(text: &str) -> Result<Grid, CliError> {
        let g = parse(text)?;
        g.specs()?;
        Ok(g)
    }

    const HEAD: &str = "[data]\nbroad = \"trials\"\n[estimator]\nname = \"pi-slerp\"\n";

    #[test]
    fn lists_and_ranges_in_file_order_and_the_product() {
        let g = parse(&format!(
            "{HEAD}[grid]\ntau_s = [5, 10, 20, 40]\nacc_lowpass_tau_s = {{ start = 0.5, stop = 2.0, step = 0.5 }}\nbias_tau_s = {{ start = 100, stop = 300, step = 100 }}\n"
        ))
        .unwrap();
        let names: Vec<&str> = g.axes.iter().map(|a| a.name.as_str()).collect();
        assert_eq!(names, ["tau_s", "acc_lowpass_tau_s", "bias_tau_s"]);
        assert_eq!(g.axes[1].values, [0.5, 1.0, 1.5, 2.0].map(toml::Value::Float));
        assert_eq!(g.axes[2].values, [100, 200, 300].map(toml::Value::Integer));
        assert_eq!((g.len(), g.shape()), (48, "4 x 4 x 3".to_string()));
        assert_eq!(g.data.broad, Some(PathBuf::from("/base/trials")));
        // Last axis fastest.
        assert_eq!(g.indices(0), [0, 0, 0]);
        assert_eq!(g.indices(1), [0, 0, 1]);
        assert_eq!(g.indices(3), [0, 1, 0]);
        assert_eq!(g.indices(47), [3, 3, 2]);
        assert_eq!(g.describe(4), "tau_s = 5, acc_lowpass_tau_s = 1, bias_tau_s = 200");
        let all: std::collections::BTreeSet<Vec<usize>> = (0..g.len()).map(|k| g.indices(k)).collect();
        assert_eq!(all.len(), 48, "every set once");
        let EstimatorSpec::PiSlerp(s) = g.spec(4).unwrap() else { panic!() };
        let p = toml::Value::try_from(s.params).unwrap();
        let gains = &p["gains"]["time_constants"];
        assert_eq!(
            (gains["tau_s"].as_float(), s.params.acc_lowpass_tau_s, gains["bias_tau_s"].as_float()),
            (Some(5.0), Some(1.0), Some(200.0))
        );
    }

    #[test]
    fn ranges_round_and_include_stop() {
        let g = parse(&format!("{HEAD}[grid]\ntau_s = {{ start = 0.1, stop = 0.3, step = 0.1 }}\n")).unwrap();
        assert_eq!(g.axes[0].values, [0.1, 0.2, 0.3].map(toml::Value::Float));
        let g = parse(&format!("{HEAD}[grid]\ntau_s = {{ start = 1, stop = 2, step = 5 }}\n")).unwrap();
        assert_eq!(g.axes[0].values, [toml::Value::Integer(1)]);
    }

    #[test]
    fn strings_and_booleans_vary_too_and_paper_alias() {
        let g = parse(
            "[data]\nbroad = \"t\"\n[estimator]\nname = \"pi-slerp-paper\"\n[grid]\nrest = [true, false]\nconstruction = [\"gravity-first\", \"field-first\"]\n",
        )
        .unwrap();
        assert_eq!((g.kind.as_str(), g.label(), g.len()), ("pi-slerp", "pi-slerp-paper".to_string(), 4));
        assert_eq!(g.describe(1), "rest = true, construction = field-first");
        let EstimatorSpec::PiSlerp(s) = g.spec(3).unwrap() else { panic!() };
        assert_eq!(
            (s.preset, s.overrides.get("rest")),
            (Some(crate::estimation::estimators::Preset::Paper), Some(&toml::Value::Boolean(false)))
        );
        assert_eq!(s.params.rest, None);
    }

    #[test]
    fn errors_name_the_key() {
        let cases = [
            (
                format!("{HEAD}[grid]\ntau = [1, 2]\n"),
                "[grid] tau: not a parameter of `pi-slerp` (valid: preset, kp, ki, tau_s,",
            ),
            (format!("{HEAD}[grid]\ntau_s = []\n"), "[grid] tau_s: empty list"),
            (format!("{HEAD}[grid]\n"), "[grid]: no parameter to vary"),
            (format!("{HEAD}[grid]\ntau_s = 5\n"), "[grid] tau_s: expected a list"),
            (
                format!("{HEAD}[grid]\ntau_s = {{ start = 5, stop = 1, step = 1 }}\n"),
                "stop (1) is below start (5)",
            ),
            (format!("{HEAD}[grid]\ntau_s = {{ start = 1, stop = 5, step = 0 }}\n"), "step must be > 0"),
            (format!("{HEAD}[grid]\ntau_s = {{ start = 1, stop = 5 }}\n"), "`step` is missing"),
            (format!("{HEAD}[grid]\ntau_s = {{ start = 1, stop = 5, by = 1 }}\n"), "unknown key `by`"),
            (format!("{HEAD}tau_s = 3\n[grid]\ntau_s = [1, 2]\n"), "[grid] tau_s: also fixed in [estimator]"),
            (
                format!("{HEAD}[grid]\ntau_s = [10, -1]\n"),
                "parameter set tau_s = -1: estimator `pi-slerp`: parameter `tau_s`",
            ),
            (format!("{HEAD}[grid]\ntau_s = [\"fast\"]\n"), "parameter set tau_s = fast:"),
            (
                format!("{HEAD}taus = 3\n[grid]\ntau_s = [1]\n"),
                "[estimator] taus: not a parameter of `pi-slerp`",
            ),
            (
                "[data]\n[estimator]\nname = \"kalman\"\n[grid]\nx = [1]\n".into(),
                "unknown estimator `kalman`",
            ),
            (
                "[data]\n[estimator]\nname = \"madgwick\"\n[grid]\nkp_per_s = [1]\n".into(),
                "[grid] kp_per_s: not a parameter of `madgwick` (valid: beta_rad_s, use_mag, max_dt_s)",
            ),
            (
                "[data]\ntrials = [\"a\"]\n[estimator]\nname = \"madgwick\"\n[grid]\nbeta_rad_s = [1]\n"
                    .into(),
                "[data] trials: needs `broad`",
            ),
            (format!("{HEAD}[grids]\ntau_s = [1]\n"), "g.toml"),
        ];
        for (text, needle) in cases {
            let e = checked(&text).err().unwrap_or_else(|| panic!("accepted: {text}"));
            assert!(e.message.starts_with("g.toml: "), "{}", e.message);
            assert!(e.message.contains(needle), "`{needle}` in `{}`", e.message);
            assert_eq!(e.message.lines().count(), 1, "{}", e.message);
        }
    }

    /// Every key of [`valid_parameters`] is accepted by an estimator entry on its own, and an
    /// unknown key's error lists them all: the lists are the keys the entries accept.
    #[test]
    fn valid_parameters_are_the_keys_an_entry_accepts() {
        for kind in ["gyro-only", "pi-slerp", "mahony", "madgwick"] {
            let valid = valid_parameters(kind);
            assert!(valid.len() >= 2, "{kind}: {valid:?}");
            for key in &valid {
                let value = match key.as_str() {
                    "preset" => toml::Value::String("paper".into()),
                    "gyro_step" => toml::Value::String("exact".into()),
                    "construction" => toml::Value::String("field-first".into()),
                    "centripetal" => toml::Value::String("off".into()),
                    "use_mag"
                    | "mag_gate"
                    | "rest"
                    | "hard_iron"
                    | "mag_calibration"
                    | "heading_trust"
                    | "rest_needs_airspeed"
                    | "rest_heading_at_rest"
                    | "mag_bias_from_start"
                    | "coarse_gyro_mag_bias_from_start"
                    | "coarse_gyro" => toml::Value::Boolean(true),
                    "kp" => toml::Value::Float(0.01),
                    "ki" => toml::Value::Float(1e-6),
                    "bias_tau_s" | "coarse_gyro_bias_tau_s" => toml::Value::Float(1000.0),
                    _ => toml::Value::Float(0.5),
                };
                let table = toml::Table::from_iter([("name".to_string(), kind.into()), (key.clone(), value)]);
                if let Err(e) = EstimatorSpec::from_table(table) {
                    panic!("{kind}: `{key}` refused: {e}");
                }
            }
            let table = toml::Table::from_iter([
                ("name".to_string(), kind.into()),
                ("zzz_unknown".to_string(), toml::Value::Integer(1)),
            ]);
            let e = EstimatorSpec::from_table(table).unwrap_err();
            assert!(e.contains("zzz_unknown"), "{e}");
            let words: Vec<&str> = e.split(|c: char| !(c.is_alphanumeric() || c == '_')).collect();
            for key in valid.iter().filter(|k| *k != "preset") {
                assert!(words.contains(&key.as_str()), "{kind}: `{key}` not in {e}");
            }
        }
    }

    #[test]
    fn value_text_is_plain() {
        assert_eq!(value_text(&toml::Value::Float(2.0)), "2");
        assert_eq!(value_text(&toml::Value::Float(0.05)), "0.05");
        assert_eq!(value_text(&toml::Value::Integer(300)), "300");
        assert_eq!(value_text(&"exact".into()), "exact");
        assert_eq!(value_text(&toml::Value::Boolean(false)), "false");
    }
}
