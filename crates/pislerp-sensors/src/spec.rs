//! The error model of one sensor triad in SI units, resolved for one sample rate.
//!
//! A [`TriadSpec`] is what the model runs on: every configured quantity converted to SI (rad/s,
//! m/s^2, nT), the white noise converted to a per-sample standard deviation at the simulated rate.
//! It is built from a profile by [`ProfileSpec::from_profile`], which is where every value is checked
//! with the name of the key it came from; a program can also fill a `TriadSpec` directly, and the
//! model constructors check it again (with the field names).
//!
//! ## Noise density to per-sample deviation
//!
//! White noise of (two-sided) density `D` sampled at `f` Hz has per-sample standard deviation
//! `sigma = D sqrt(f)`, and its Allan deviation is `D / sqrt(tau)` (IEEE Std 952-1997, annex C), so
//! `D` *is* the angle (or velocity) random walk coefficient. Datasheet noise densities are read the
//! same way, as is usual for MEMS parts (the noise is taken white up to the Nyquist frequency; a part
//! whose digital low-pass cuts below `f/2` has less per-sample noise than this). Units:
//! `ARW [deg/sqrt(h)] = 60 D [(deg/s)/sqrt(Hz)]`, since sqrt(1 h) = 60 sqrt(s); likewise
//! `VRW [(m/s)/sqrt(h)] = 60 D [(m/s^2)/sqrt(Hz)]`.

use glam::{DMat3, DVec3};

use crate::config::{
    AccelerometerConfig, DEFAULT_DRIFT_UPDATE_INTERVAL_S, GyroscopeConfig, MagnetometerConfig, SensorProfile,
    SignMode,
};
use crate::error::ConfigError;
use crate::per_axis::PerAxis;

/// Degrees to radians.
pub(crate) const DEG: f64 = core::f64::consts::PI / 180.0;

/// Which sensor of the 9-axis unit.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum SensorKind {
    /// Gyroscope, rad/s.
    Gyroscope,
    /// Accelerometer (specific force), m/s^2.
    Accelerometer,
    /// Magnetometer, nT.
    Magnetometer,
}

impl SensorKind {
    /// The TOML section name (`gyroscope`, `accelerometer`, `magnetometer`).
    pub const fn section(self) -> &'static str {
        match self {
            Self::Gyroscope => "gyroscope",
            Self::Accelerometer => "accelerometer",
            Self::Magnetometer => "magnetometer",
        }
    }
}

/// One triad's errors in SI units at one sample rate. `Default` is the ideal sensor (every term off).
///
/// Units: `U` is rad/s for a gyroscope, m/s^2 for an accelerometer, nT for a magnetometer.
#[derive(Clone, Debug, PartialEq)]
pub struct TriadSpec {
    /// Scale-factor errors `e` (fraction, not percent): K = I + diag(e).
    pub scale_factor: DVec3,
    /// Non-orthogonality angles `[a_x, a_y, a_z]`, rad (see [`crate::misalignment`]).
    pub misalignment_rad: DVec3,
    /// Constant bias, U.
    pub bias: DVec3,
    /// White-noise standard deviation of one sample, U.
    pub noise_std: DVec3,
    /// Standard deviation of the per-run turn-on bias, U.
    pub turn_on_bias_std: DVec3,
    /// Bias random walk, U/sqrt(s): each step adds N(0, (value^2) dt) to the bias.
    pub bias_rw_per_sqrt_s: DVec3,
    /// Gauss-Markov bias steady-state standard deviation, U.
    pub bias_gm_std: DVec3,
    /// Gauss-Markov correlation time, s; only read on axes whose `bias_gm_std` is non-zero.
    pub bias_gm_tau_s: DVec3,
    /// Update interval of the random walk and the Gauss-Markov bias, s (finite, >= 0): rounded to
    /// `M = max(1, round(interval * rate))` samples; both terms are propagated exactly over `M`
    /// samples and held in between ([`crate::triad`]). `M = 1` (e.g. 0) = every sample. Default
    /// [`crate::config::DEFAULT_DRIFT_UPDATE_INTERVAL_S`] (0.1 s), as for a profile file.
    pub drift_update_interval_s: f64,
    /// Quantisation step, U; 0 on an axis = that axis is not quantised.
    pub lsb: DVec3,
    /// Range, U: output clamped to +-range; `f64::INFINITY` = no saturation on that axis.
    pub range: DVec3,
    /// Signs of bias, scale factor and misalignment: as given or drawn from the seed.
    pub signs: SignMode,
    /// Hard-iron offset (magnetometer only; zero otherwise), U.
    pub hard_iron: DVec3,
    /// Soft-iron matrix (magnetometer only; identity otherwise).
    pub soft_iron: DMat3,
}

impl Default for TriadSpec {
    fn default() -> Self {
        Self {
            scale_factor: DVec3::ZERO,
            misalignment_rad: DVec3::ZERO,
            bias: DVec3::ZERO,
            noise_std: DVec3::ZERO,
            turn_on_bias_std: DVec3::ZERO,
            bias_rw_per_sqrt_s: DVec3::ZERO,
            bias_gm_std: DVec3::ZERO,
            bias_gm_tau_s: DVec3::ONE,
            drift_update_interval_s: DEFAULT_DRIFT_UPDATE_INTERVAL_S,
            lsb: DVec3::ZERO,
            range: DVec3::INFINITY,
            signs: SignMode::AsGiven,
            hard_iron: DVec3::ZERO,
            soft_iron: DMat3::IDENTITY,
        }
    }
}

/// The three triads of a profile, resolved for one sample rate.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ProfileSpec {
    /// Gyroscope, rad/s.
    pub gyroscope: TriadSpec,
    /// Accelerometer, m/s^2.
    pub accelerometer: TriadSpec,
    /// Magnetometer, nT.
    pub magnetometer: TriadSpec,
}

/// Checks values of one section, naming keys as `section.key`.
struct Checker {
    section: &'static str,
}

impl Checker {
    fn key(&self, key: &str) -> String {
        format!("{}.{key}", self.section)
    }

    fn finite(&self, key: &str, v: PerAxis) -> Result<PerAxis, ConfigError> {
        if let Some(bad) = v.0.iter().find(|x| !x.is_finite()) {
            return Err(ConfigError::NotFinite { key: self.key(key), value: *bad });
        }
        Ok(v)
    }

    fn nonneg(&self, key: &str, v: PerAxis) -> Result<PerAxis, ConfigError> {
        let v = self.finite(key, v)?;
        if let Some(bad) = v.0.iter().find(|x| **x < 0.0) {
            return Err(ConfigError::Negative { key: self.key(key), value: *bad });
        }
        Ok(v)
    }

    fn positive(&self, key: &str, v: PerAxis) -> Result<PerAxis, ConfigError> {
        let v = self.finite(key, v)?;
        if let Some(bad) = v.0.iter().find(|x| **x <= 0.0) {
            return Err(ConfigError::NotPositive { key: self.key(key), value: *bad });
        }
        Ok(v)
    }

    /// Picks the one white-noise key that is set (each with its factor to a per-sample SI std).
    fn noise(&self, options: &[(&str, Option<PerAxis>, f64)]) -> Result<DVec3, ConfigError> {
        let mut chosen: Option<(&str, DVec3)> = None;
        for (key, value, factor) in options {
            let Some(value) = value else { continue };
            let value = self.nonneg(key, *value)?;
            if let Some((first, _)) = chosen {
                return Err(ConfigError::Conflicting { first: self.key(first), second: self.key(key) });
            }
            chosen = Some((key, value.to_dvec3_scaled(*factor)));
        }
        Ok(chosen.map_or(DVec3::ZERO, |(_, v)| v))
    }

    /// Gauss-Markov std and tau: tau required (and > 0) on axes whose std is non-zero.
    fn gauss_markov(
        &self,
        std_key: &str,
        std: PerAxis,
        tau: Option<PerAxis>,
        unit: f64,
    ) -> Result<(DVec3, DVec3), ConfigError> {
        let std = self.nonneg(std_key, std)?;
        let tau_s = match tau {
            None if std.is_zero() => DVec3::ONE,
            None => {
                return Err(ConfigError::MissingKey {
                    key: self.key("bias_gm_tau_s"),
                    because: self.key(std_key),
                });
            }
            Some(t) => self.positive("bias_gm_tau_s", t)?.to_dvec3_scaled(1.0),
        };
        Ok((std.to_dvec3_scaled(unit), tau_s))
    }

    /// Misalignment angles: finite and below 45 deg in magnitude (the matrix needs
    /// sin^2 a_x + sin^2 a_y < 1; see [`crate::misalignment`]).
    fn angles(&self, key: &str, v: PerAxis, unit: f64) -> Result<DVec3, ConfigError> {
        let v = self.finite(key, v)?.to_dvec3_scaled(unit);
        if let Some(bad) = v.to_array().into_iter().find(|a| a.abs() >= core::f64::consts::FRAC_PI_4) {
            return Err(ConfigError::OutOfRange {
                key: self.key(key),
                value: bad / unit,
                limit: "below 45 deg in magnitude",
            });
        }
        Ok(v)
    }

    fn range(&self, key: &str, v: Option<PerAxis>, unit: f64) -> Result<DVec3, ConfigError> {
        match v {
            None => Ok(DVec3::INFINITY),
            Some(v) => Ok(self.positive(key, v)?.to_dvec3_scaled(unit)),
        }
    }
}

/// The slow-term update interval: finite and >= 0, else an error naming `key`.
fn check_drift_interval(key: &str, interval_s: f64) -> Result<f64, ConfigError> {
    if !interval_s.is_finite() {
        return Err(ConfigError::NotFinite { key: key.to_string(), value: interval_s });
    }
    if interval_s < 0.0 {
        return Err(ConfigError::OutOfRange {
            key: key.to_string(),
            value: interval_s,
            limit: ">= 0 s (0 = every sample)",
        });
    }
    Ok(interval_s)
}

fn check_rate(sample_rate_hz: f64) -> Result<f64, ConfigError> {
    if sample_rate_hz.is_finite() && sample_rate_hz > 0.0 {
        Ok(sample_rate_hz)
    } else {
        Err(ConfigError::SampleRate(sample_rate_hz))
    }
}

impl TriadSpec {
    /// Resolves a gyroscope section for `sample_rate_hz` (checked).
    pub fn from_gyroscope(c: &GyroscopeConfig, sample_rate_hz: f64) -> Result<Self, ConfigError> {
        let rate = check_rate(sample_rate_hz)?;
        let k = Checker { section: "gyroscope" };
        let root = rate.sqrt();
        let (gm_std, gm_tau) =
            k.gauss_markov("bias_gm_std_deg_s", c.bias_gm_std_deg_s, c.bias_gm_tau_s, DEG)?;
        Ok(Self {
            scale_factor: k.finite("scale_factor_percent", c.scale_factor_percent)?.to_dvec3_scaled(0.01),
            misalignment_rad: k.angles("misalignment_deg", c.misalignment_deg, DEG)?,
            bias: k.finite("bias_deg_s", c.bias_deg_s)?.to_dvec3_scaled(DEG),
            noise_std: k.noise(&[
                ("noise_std_deg_s", c.noise_std_deg_s, DEG),
                ("arw_deg_sqrt_h", c.arw_deg_sqrt_h, DEG / 60.0 * root),
                ("noise_density_deg_s_sqrt_hz", c.noise_density_deg_s_sqrt_hz, DEG * root),
            ])?,
            turn_on_bias_std: k
                .nonneg("turn_on_bias_std_deg_s", c.turn_on_bias_std_deg_s)?
                .to_dvec3_scaled(DEG),
            bias_rw_per_sqrt_s: k
                .nonneg("bias_rw_deg_s_sqrt_s", c.bias_rw_deg_s_sqrt_s)?
                .to_dvec3_scaled(DEG),
            bias_gm_std: gm_std,
            bias_gm_tau_s: gm_tau,
            drift_update_interval_s: DEFAULT_DRIFT_UPDATE_INTERVAL_S,
            lsb: k.nonneg("lsb_deg_s", c.lsb_deg_s)?.to_dvec3_scaled(DEG),
            range: k.range("range_deg_s", c.range_deg_s, DEG)?,
            signs: c.signs,
            hard_iron: DVec3::ZERO,
            soft_iron: DMat3::IDENTITY,
        })
    }

    /// Resolves an accelerometer section for `sample_rate_hz` (checked).
    pub fn from_accelerometer(c: &AccelerometerConfig, sample_rate_hz: f64) -> Result<Self, ConfigError> {
        let rate = check_rate(sample_rate_hz)?;
        let k = Checker { section: "accelerometer" };
        let root = rate.sqrt();
        let (gm_std, gm_tau) =
            k.gauss_markov("bias_gm_std_m_s2", c.bias_gm_std_m_s2, c.bias_gm_tau_s, 1.0)?;
        Ok(Self {
            scale_factor: k.finite("scale_factor_percent", c.scale_factor_percent)?.to_dvec3_scaled(0.01),
            misalignment_rad: k.angles("misalignment_deg", c.misalignment_deg, DEG)?,
            bias: k.finite("bias_m_s2", c.bias_m_s2)?.to_dvec3_scaled(1.0),
            noise_std: k.noise(&[
                ("noise_std_m_s2", c.noise_std_m_s2, 1.0),
                ("vrw_m_s_sqrt_h", c.vrw_m_s_sqrt_h, root / 60.0),
                ("noise_density_m_s2_sqrt_hz", c.noise_density_m_s2_sqrt_hz, root),
            ])?,
            turn_on_bias_std: k
                .nonneg("turn_on_bias_std_m_s2", c.turn_on_bias_std_m_s2)?
                .to_dvec3_scaled(1.0),
            bias_rw_per_sqrt_s: k.nonneg("bias_rw_m_s2_sqrt_s", c.bias_rw_m_s2_sqrt_s)?.to_dvec3_scaled(1.0),
            bias_gm_std: gm_std,
            bias_gm_tau_s: gm_tau,
            drift_update_interval_s: DEFAULT_DRIFT_UPDATE_INTERVAL_S,
            lsb: k.nonneg("lsb_m_s2", c.lsb_m_s2)?.to_dvec3_scaled(1.0),
            range: k.range("range_m_s2", c.range_m_s2, 1.0)?,
            signs: c.signs,
            hard_iron: DVec3::ZERO,
            soft_iron: DMat3::IDENTITY,
        })
    }

    /// Resolves a magnetometer section for `sample_rate_hz` (checked).
    pub fn from_magnetometer(c: &MagnetometerConfig, sample_rate_hz: f64) -> Result<Self, ConfigError> {
        let rate = check_rate(sample_rate_hz)?;
        let k = Checker { section: "magnetometer" };
        let root = rate.sqrt();
        let (gm_std, gm_tau) = k.gauss_markov("bias_gm_std_nt", c.bias_gm_std_nt, c.bias_gm_tau_s, 1.0)?;
        let soft_iron = match c.soft_iron_matrix {
            None => DMat3::IDENTITY,
            Some(rows) => {
                for row in rows {
                    k.finite("soft_iron_matrix", PerAxis(row))?;
                }
                // Rows in the file; glam stores columns.
                DMat3::from_cols_array_2d(&rows).transpose()
            }
        };
        Ok(Self {
            scale_factor: k.finite("scale_factor_percent", c.scale_factor_percent)?.to_dvec3_scaled(0.01),
            misalignment_rad: k.angles("misalignment_deg", c.misalignment_deg, DEG)?,
            bias: k.finite("bias_nt", c.bias_nt)?.to_dvec3_scaled(1.0),
            noise_std: k.noise(&[
                ("noise_std_nt", c.noise_std_nt, 1.0),
                ("noise_density_nt_sqrt_hz", c.noise_density_nt_sqrt_hz, root),
            ])?,
            turn_on_bias_std: k.nonneg("turn_on_bias_std_nt", c.turn_on_bias_std_nt)?.to_dvec3_scaled(1.0),
            bias_rw_per_sqrt_s: k.nonneg("bias_rw_nt_sqrt_s", c.bias_rw_nt_sqrt_s)?.to_dvec3_scaled(1.0),
            bias_gm_std: gm_std,
            bias_gm_tau_s: gm_tau,
            drift_update_interval_s: DEFAULT_DRIFT_UPDATE_INTERVAL_S,
            lsb: k.nonneg("lsb_nt", c.lsb_nt)?.to_dvec3_scaled(1.0),
            range: k.range("range_nt", c.range_nt, 1.0)?,
            signs: c.signs,
            hard_iron: k.finite("hard_iron_nt", c.hard_iron_nt)?.to_dvec3_scaled(1.0),
            soft_iron,
        })
    }

    /// Checks a spec filled by hand (the constructors from a config already guarantee all this):
    /// every field finite (except `range`, which may be `+inf`), deviations, LSB >= 0, correlation
    /// times and ranges > 0. Errors name the field as `section.field`.
    pub fn check(&self, kind: SensorKind) -> Result<(), ConfigError> {
        let k = Checker { section: kind.section() };
        let axes = |v: DVec3| PerAxis(v.to_array());
        k.finite("scale_factor", axes(self.scale_factor))?;
        k.angles("misalignment_rad", axes(self.misalignment_rad), 1.0)?;
        k.finite("bias", axes(self.bias))?;
        k.nonneg("noise_std", axes(self.noise_std))?;
        k.nonneg("turn_on_bias_std", axes(self.turn_on_bias_std))?;
        k.nonneg("bias_rw_per_sqrt_s", axes(self.bias_rw_per_sqrt_s))?;
        k.nonneg("bias_gm_std", axes(self.bias_gm_std))?;
        check_drift_interval(&k.key("drift_update_interval_s"), self.drift_update_interval_s)?;
        for i in 0..3 {
            if self.bias_gm_std[i] != 0.0
                && !(self.bias_gm_tau_s[i].is_finite() && self.bias_gm_tau_s[i] > 0.0)
            {
                return Err(ConfigError::NotPositive {
                    key: k.key("bias_gm_tau_s"),
                    value: self.bias_gm_tau_s[i],
                });
            }
            if self.range[i].is_nan() || self.range[i] <= 0.0 {
                return Err(ConfigError::NotPositive { key: k.key("range"), value: self.range[i] });
            }
        }
        k.nonneg("lsb", axes(self.lsb))?;
        k.finite("hard_iron", axes(self.hard_iron))?;
        k.finite("soft_iron", PerAxis(self.soft_iron.x_axis.to_array()))?;
        k.finite("soft_iron", PerAxis(self.soft_iron.y_axis.to_array()))?;
        k.finite("soft_iron", PerAxis(self.soft_iron.z_axis.to_array()))?;
        Ok(())
    }
}

impl ProfileSpec {
    /// Resolves and checks a whole profile for `sample_rate_hz`.
    /// The profile's `drift_update_interval_s` (absent = the default) goes to all three triads.
    pub fn from_profile(profile: &SensorProfile, sample_rate_hz: f64) -> Result<Self, ConfigError> {
        let interval_s = check_drift_interval(
            "drift_update_interval_s",
            profile.drift_update_interval_s.unwrap_or(DEFAULT_DRIFT_UPDATE_INTERVAL_S),
        )?;
        let with_interval = |spec: TriadSpec| TriadSpec { drift_update_interval_s: interval_s, ..spec };
        Ok(Self {
            gyroscope: with_interval(TriadSpec::from_gyroscope(&profile.gyroscope, sample_rate_hz)?),
            accelerometer: with_interval(TriadSpec::from_accelerometer(
                &profile.accelerometer,
                sample_rate_hz,
            )?),
            magnetometer: with_interval(TriadSpec::from_magnetometer(&profile.magnetometer, sample_rate_hz)?),
        })
    }
}
