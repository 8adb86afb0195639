//! Estimators by name, with their parameters from TOML (`[[estimators]]` entries of a config, or
//! the `--config` file of `pislerp estimate`). Every key is documented in `configs/README.md`.

use glam::DQuat;
use pislerp_estimator::pi_slerp::{Construction, Gains, GyroStep, HardIron, MagGate, RestDetection};
use pislerp_estimator::{
    AttitudeEstimator, CentripetalModel, GyroOnly, GyroOnlyParams, Initialisation, Madgwick, MadgwickParams,
    Mahony, MahonyParams, PiSlerp, PiSlerpParams,
};
use serde::Deserialize;

use crate::error::CliError;

/// One configured estimator: its kind (`name`), an optional `label` naming it in outputs (to run
/// one kind twice with different parameters) and its parameters.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(tag = "name", rename_all = "kebab-case")]
pub enum EstimatorSpec {
    /// `gyro-only`.
    GyroOnly(GyroOnlySpec),
    /// `pi-slerp`.
    PiSlerp(Box<PiSlerpSpec>),
    /// `mahony`.
    Mahony(MahonySpec),
    /// `madgwick`.
    Madgwick(MadgwickSpec),
}

/// `gyro-only` keys.
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GyroOnlySpec {
    /// Name in outputs (default `gyro-only`).
    pub label: Option<String>,
    /// `"small-rotations"` (default, the paper's eq. 5) or `"exact"`.
    pub gyro_step: Option<GyroStepName>,
    /// Largest integrated step, s (default 0.5).
    pub max_dt_s: Option<f64>,
}

/// Gyro step formulas by name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum GyroStepName {
    /// The paper's successive small rotations.
    SmallRotations,
    /// The exponential map.
    Exact,
}

impl From<GyroStepName> for GyroStep {
    fn from(n: GyroStepName) -> Self {
        match n {
            GyroStepName::SmallRotations => GyroStep::SmallRotations,
            GyroStepName::Exact => GyroStep::Exact,
        }
    }
}

/// `pi-slerp` keys. `preset = "paper"` starts from the paper's filter, else from the improved
/// defaults; the other keys override single parameters.
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PiSlerpSpec {
    /// Name in outputs (default `pi-slerp`).
    pub label: Option<String>,
    /// `"fixed-wing"` (default for flights and streams), `"hand-held"` (default for BROAD trials),
    /// `"consumer"` (consumer-grade sensors) or `"paper"`; `"improved"` is `"fixed-wing"`.
    pub preset: Option<Preset>,
    /// Paper per-sample SLERP fraction (with `ki`: selects per-sample gains).
    pub kp: Option<f64>,
    /// Paper per-sample integral gain.
    pub ki: Option<f64>,
    /// Correction time constant, s (selects time-constant gains).
    pub tau_s: Option<f64>,
    /// Bias time constant, s; `inf` for none.
    pub bias_tau_s: Option<f64>,
    /// `"gravity-first"` or `"field-first"`.
    pub construction: Option<ConstructionName>,
    /// `"off"`, `"body-x"` or `"flow-angles"`.
    pub centripetal: Option<CentripetalName>,
    /// `"small-rotations"` or `"exact"`.
    pub gyro_step: Option<GyroStepName>,
    /// Accelerometer gate, g.
    pub acc_gate_min_g: Option<f64>,
    /// Accelerometer gate, g.
    pub acc_gate_max_g: Option<f64>,
    /// Magnetometer gate on/off.
    pub mag_gate: Option<bool>,
    /// Magnetometer gate: norm tolerance (fraction).
    pub mag_gate_max_norm_error: Option<f64>,
    /// Magnetometer gate: dip tolerance, deg.
    pub mag_gate_max_dip_error_deg: Option<f64>,
    /// Magnetometer gate: longest continuous rejection before the field is adopted, s (`inf`: never).
    pub mag_gate_max_rejection_s: Option<f64>,
    /// Angle-of-attack estimation time constant, s; 0 for none.
    pub alpha_estimation_tau_s: Option<f64>,
    /// Airspeed-rate low-pass time constant, s; 0 for none.
    pub airspeed_rate_tau_s: Option<f64>,
    /// Rest detection on/off.
    pub rest: Option<bool>,
    /// Rest detection: largest airspeed at rest, m/s (`inf`: any).
    pub rest_max_airspeed_m_s: Option<f64>,
    /// Rest detection: whether rest needs an airspeed reading (fixed-wing `true`, hand-held `false`).
    pub rest_needs_airspeed: Option<bool>,
    /// Rest detection: correction time constant at rest, s.
    pub rest_tau_s: Option<f64>,
    /// Rest detection: time constant of the bias estimate at rest, s.
    pub rest_bias_tau_s: Option<f64>,
    /// Hard-iron estimation on/off.
    pub hard_iron: Option<bool>,
    /// Hard-iron fit: time constant of its averages, s.
    pub hard_iron_window_s: Option<f64>,
    /// Hard-iron fit: smallest accepted spread of the readings, fraction of the field.
    pub hard_iron_min_spread: Option<f64>,
    /// Hard-iron fit: largest accepted rms distance from the sphere, fraction of its radius.
    pub hard_iron_max_residual: Option<f64>,
    /// Earth-frame accelerometer low-pass time constant, s; 0 for none.
    pub acc_lowpass_tau_s: Option<f64>,
    /// Accelerometer-bias estimation time constant, s; 0 for none.
    pub acc_bias_tau_s: Option<f64>,
    /// Bias limit, deg/s; 0 for none.
    pub max_bias_deg_s: Option<f64>,
    /// Heading correction time constant, s; 0 for the tilt's.
    pub heading_tau_s: Option<f64>,
    /// Rotation rate at which the correction runs twice as fast, deg/s; 0 for none.
    pub rate_gain_ref_deg_s: Option<f64>,
    /// Persistent error at which the correction runs twice as fast, deg; 0 for none.
    pub error_gain_ref_deg: Option<f64>,
    /// Low-pass time constant of the error the error gain judges, s.
    pub error_gain_tau_s: Option<f64>,
    /// Rotation rate below which the error speed-up acts without the centripetal correction, deg/s.
    pub error_gain_max_rate_deg_s: Option<f64>,
    /// Magnetometer-bias estimation time constant, s; 0 for none.
    pub mag_bias_tau_s: Option<f64>,
    /// Largest integrated step, s.
    pub max_dt_s: Option<f64>,
    /// Time between accelerometer/magnetometer corrections, s (0: every sample).
    pub correction_interval_s: Option<f64>,
    /// Largest rotation between corrections, deg (`inf`: the interval alone decides).
    pub correction_max_rotation_deg: Option<f64>,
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
    /// [`PiSlerpParams::paper`].
    Paper,
}

/// Construction orders by name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ConstructionName {
    /// Gravity matched exactly.
    GravityFirst,
    /// The field matched exactly (the paper).
    FieldFirst,
}

/// Centripetal models by name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum CentripetalName {
    /// No correction.
    Off,
    /// Airspeed along body x (the paper).
    BodyX,
    /// Angle of attack and sideslip when known.
    FlowAngles,
}

/// `mahony` keys.
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MahonySpec {
    /// Name in outputs (default `mahony`).
    pub label: Option<String>,
    /// Proportional gain, 1/s (default 1.0).
    pub kp_per_s: Option<f64>,
    /// Integral gain, 1/s^2 (default 0).
    pub ki_per_s2: Option<f64>,
    /// Use the magnetometer (default true).
    pub use_mag: Option<bool>,
}

/// `madgwick` keys.
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MadgwickSpec {
    /// Name in outputs (default `madgwick`).
    pub label: Option<String>,
    /// Gradient step, rad/s (default 0.1).
    pub beta_rad_s: Option<f64>,
    /// Use the magnetometer (default true).
    pub use_mag: Option<bool>,
}

/// Paper per-sample gains used by `preset = "paper"` when `kp`/`ki` are not given: 20 s and 300 s
/// time constants (the first session's improved defaults; the paper filter scores about the same
/// with today's 150 s) expressed per sample at 60 Hz, `kp = 1 - exp(-dt/tau)`.
pub const PAPER_DEFAULT_KP: f64 = 8.329_862e-4;
/// See [`PAPER_DEFAULT_KP`]: `dt^2 / (tau tau_b)` at 60 Hz.
pub const PAPER_DEFAULT_KI: f64 = 4.629_630e-8;

/// A time constant or limit given in a config, where 0 switches the term off: `Some(0)` -> `None`,
/// `Some(v)` -> `Some(v)` (a negative value is kept for the estimator's check to name), absent:
/// `target` unchanged.
fn set_zero_off(target: &mut Option<f64>, given: Option<f64>) {
    if let Some(v) = given {
        *target = if v == 0.0 { None } else { Some(v) };
    }
}

impl EstimatorSpec {
    /// The spec of an estimator by its name with default parameters.
    pub fn by_name(name: &str) -> Result<Self, CliError> {
        match name {
            "gyro-only" => Ok(Self::GyroOnly(GyroOnlySpec::default())),
            "pi-slerp" => Ok(Self::PiSlerp(Box::default())),
            "pi-slerp-paper" => Ok(Self::PiSlerp(Box::new(PiSlerpSpec {
                label: Some("pi-slerp-paper".into()),
                preset: Some(Preset::Paper),
                ..Default::default()
            }))),
            "pi-slerp-hand-held" => Ok(Self::PiSlerp(Box::new(PiSlerpSpec {
                label: Some("pi-slerp-hand-held".into()),
                preset: Some(Preset::HandHeld),
                ..Default::default()
            }))),
            "pi-slerp-consumer" => Ok(Self::PiSlerp(Box::new(PiSlerpSpec {
                label: Some("pi-slerp-consumer".into()),
                preset: Some(Preset::Consumer),
                ..Default::default()
            }))),
            "mahony" => Ok(Self::Mahony(MahonySpec::default())),
            "madgwick" => Ok(Self::Madgwick(MadgwickSpec::default())),
            other => Err(CliError::new(format!(
                "unknown estimator `{other}` (expected gyro-only, pi-slerp, pi-slerp-hand-held, pi-slerp-consumer, pi-slerp-paper, mahony or madgwick)"
            ))),
        }
    }

    /// The spec for hand-held data (BROAD's trials): a `pi-slerp` without a `preset` takes the
    /// hand-held set ([`PiSlerpParams::hand_held`]: rest without an airspeed); every other spec
    /// is returned as it is.
    pub fn for_hand_held(&self) -> Self {
        match self {
            Self::PiSlerp(s) if s.preset.is_none() => {
                Self::PiSlerp(Box::new(PiSlerpSpec { preset: Some(Preset::HandHeld), ..(**s).clone() }))
            }
            other => other.clone(),
        }
    }

    /// The name in outputs: the label, or the kind's name.
    pub fn label(&self) -> String {
        let (label, kind) = match self {
            Self::GyroOnly(s) => (&s.label, "gyro-only"),
            Self::PiSlerp(s) => (&s.label, "pi-slerp"),
            Self::Mahony(s) => (&s.label, "mahony"),
            Self::Madgwick(s) => (&s.label, "madgwick"),
        };
        label.clone().unwrap_or_else(|| kind.to_string())
    }

    /// The PI-SLERP parameters this spec selects (for `pi-slerp` specs).
    pub fn pi_slerp_params(spec: &PiSlerpSpec) -> PiSlerpParams {
        let mut p = match spec.preset {
            Some(Preset::Paper) => PiSlerpParams::paper(PAPER_DEFAULT_KP, PAPER_DEFAULT_KI),
            Some(Preset::HandHeld) => PiSlerpParams::hand_held(),
            Some(Preset::Consumer) => PiSlerpParams::consumer(),
            Some(Preset::FixedWing | Preset::Improved) | None => PiSlerpParams::fixed_wing(),
        };
        match (spec.kp, spec.ki, spec.tau_s, spec.bias_tau_s) {
            (None, None, None, None) => {}
            (kp, ki, None, None) => {
                let (kp0, ki0) = match p.gains {
                    Gains::PerSample { kp, ki } => (kp, ki),
                    Gains::TimeConstants { .. } => (PAPER_DEFAULT_KP, PAPER_DEFAULT_KI),
                };
                p.gains = Gains::PerSample { kp: kp.unwrap_or(kp0), ki: ki.unwrap_or(ki0) };
            }
            (_, _, tau, bias_tau) => {
                let (t0, b0) = match p.gains {
                    Gains::TimeConstants { tau_s, bias_tau_s } => (tau_s, bias_tau_s),
                    Gains::PerSample { .. } => (20.0, 300.0),
                };
                p.gains =
                    Gains::TimeConstants { tau_s: tau.unwrap_or(t0), bias_tau_s: bias_tau.unwrap_or(b0) };
            }
        }
        if let Some(c) = spec.construction {
            p.construction = match c {
                ConstructionName::GravityFirst => Construction::GravityFirst,
                ConstructionName::FieldFirst => Construction::FieldFirst,
            };
        }
        if let Some(c) = spec.centripetal {
            p.centripetal = match c {
                CentripetalName::Off => CentripetalModel::Off,
                CentripetalName::BodyX => CentripetalModel::BodyX,
                CentripetalName::FlowAngles => CentripetalModel::FlowAngles,
            };
        }
        if let Some(s) = spec.gyro_step {
            p.gyro_step = s.into();
        }
        if let Some(t) = spec.alpha_estimation_tau_s {
            p.alpha_estimation_tau_s = (t > 0.0).then_some(t);
        }
        if let Some(t) = spec.airspeed_rate_tau_s {
            p.airspeed_rate_tau_s = (t > 0.0).then_some(t);
        }
        if let Some(v) = spec.acc_gate_min_g {
            p.acc_gate_min_g = v;
        }
        if let Some(v) = spec.acc_gate_max_g {
            p.acc_gate_max_g = v;
        }
        match spec.mag_gate {
            Some(false) => p.mag_gate = None,
            Some(true) if p.mag_gate.is_none() => p.mag_gate = Some(MagGate::default()),
            _ => {}
        }
        if let Some(g) = p.mag_gate.as_mut() {
            if let Some(v) = spec.mag_gate_max_norm_error {
                g.max_norm_error = v;
            }
            if let Some(v) = spec.mag_gate_max_dip_error_deg {
                g.max_dip_error_deg = v;
            }
            if let Some(v) = spec.mag_gate_max_rejection_s {
                g.max_rejection_s = v;
            }
        }
        match spec.hard_iron {
            Some(false) => p.hard_iron = None,
            Some(true) if p.hard_iron.is_none() => p.hard_iron = Some(HardIron::default()),
            _ => {}
        }
        if let Some(h) = p.hard_iron.as_mut() {
            if let Some(v) = spec.hard_iron_window_s {
                h.window_s = v;
            }
            if let Some(v) = spec.hard_iron_min_spread {
                h.min_spread = v;
            }
            if let Some(v) = spec.hard_iron_max_residual {
                h.max_residual = v;
            }
        }
        match spec.rest {
            Some(false) => p.rest = None,
            Some(true) if p.rest.is_none() => p.rest = Some(RestDetection::default()),
            _ => {}
        }
        if let Some(r) = p.rest.as_mut() {
            if let Some(v) = spec.rest_max_airspeed_m_s {
                r.max_airspeed_m_s = v;
            }
            if let Some(v) = spec.rest_needs_airspeed {
                r.needs_airspeed = v;
            }
            if let Some(v) = spec.rest_tau_s {
                r.tau_s = v;
            }
            if let Some(v) = spec.rest_bias_tau_s {
                r.bias_tau_s = v;
            }
        }
        set_zero_off(&mut p.acc_lowpass_tau_s, spec.acc_lowpass_tau_s);
        set_zero_off(&mut p.acc_bias_tau_s, spec.acc_bias_tau_s);
        set_zero_off(&mut p.max_bias_deg_s, spec.max_bias_deg_s);
        set_zero_off(&mut p.heading_tau_s, spec.heading_tau_s);
        set_zero_off(&mut p.mag_bias_tau_s, spec.mag_bias_tau_s);
        set_zero_off(&mut p.error_gain_ref_deg, spec.error_gain_ref_deg);
        if let Some(v) = spec.error_gain_tau_s {
            p.error_gain_tau_s = v;
        }
        if let Some(v) = spec.error_gain_max_rate_deg_s {
            p.error_gain_max_rate_deg_s = v;
        }
        set_zero_off(&mut p.rate_gain_ref_deg_s, spec.rate_gain_ref_deg_s);
        if let Some(v) = spec.max_dt_s {
            p.max_dt_s = v;
        }
        if let Some(v) = spec.correction_interval_s {
            p.correction_interval_s = v;
        }
        if let Some(v) = spec.correction_max_rotation_deg {
            p.correction_max_rotation_deg = v;
        }
        p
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
            Self::GyroOnly(s) => {
                let mut p = GyroOnlyParams::default();
                if let Some(g) = s.gyro_step {
                    p.gyro_step = g.into();
                }
                if let Some(v) = s.max_dt_s {
                    p.max_dt_s = v;
                }
                Box::new(GyroOnly::new(p, init).map_err(err)?)
            }
            Self::PiSlerp(s) => {
                Box::new(PiSlerp::new(Self::pi_slerp_params(s), nominal_dt_s, init).map_err(err)?)
            }
            Self::Mahony(s) => {
                let d = MahonyParams::default();
                let p = MahonyParams {
                    kp_per_s: s.kp_per_s.unwrap_or(d.kp_per_s),
                    ki_per_s2: s.ki_per_s2.unwrap_or(d.ki_per_s2),
                    use_mag: s.use_mag.unwrap_or(d.use_mag),
                    ..d
                };
                Box::new(Mahony::new(p, init).map_err(err)?)
            }
            Self::Madgwick(s) => {
                let d = MadgwickParams::default();
                let p = MadgwickParams {
                    beta_rad_s: s.beta_rad_s.unwrap_or(d.beta_rad_s),
                    use_mag: s.use_mag.unwrap_or(d.use_mag),
                    ..d
                };
                Box::new(Madgwick::new(p, init).map_err(err)?)
            }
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
        let p = EstimatorSpec::pi_slerp_params(s);
        assert_eq!(p.gains, Gains::TimeConstants { tau_s: 3.0, bias_tau_s: 600.0 });
        assert_eq!(p.construction, Construction::FieldFirst);
        let EstimatorSpec::PiSlerp(s) = &l.estimators[1] else { panic!() };
        assert_eq!(
            EstimatorSpec::pi_slerp_params(s),
            PiSlerpParams::paper(PAPER_DEFAULT_KP, PAPER_DEFAULT_KI)
        );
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
        let s = EstimatorSpec::PiSlerp(Box::new(PiSlerpSpec { tau_s: Some(-2.0), ..Default::default() }));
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
