//! The airspeed (pitot-static) sensor: the `[airspeed]` section of a profile.
//!
//! For a true airspeed `V` (m/s) a reading is
//!
//! `y = (1 + k) V + b + b_to + n`, `n ~ N(0, sigma^2)` per sample,
//!
//! with `k = scale_factor_percent / 100`, `b = bias_m_s` the zero offset (what the sensor reads at
//! rest: a differential-pressure sensor whose zero drifted reads a few m/s, of either sign, with the
//! aircraft standing still), `b_to ~ N(0, turn_on_bias_std_m_s^2)` drawn once per run, and white
//! noise `sigma = noise_std_m_s`. Readings may be negative (as a raw airspeed channel of a low-cost
//! autopilot log is, before any clamp). A profile without the section has no airspeed sensor: the
//! harness then passes the true airspeed on, as before the section existed.
//!
//! Randomness: the turn-on bias and the noise come from their own ChaCha8 streams, number
//! `256 * 3 + term` (sensor 3, after the magnetometer's 2; term 1 turn-on bias, 2 white noise, as
//! for the triads, [`crate::streams`]), so the section changes no draw of the other sensors.

use serde::{Deserialize, Serialize};

use crate::error::ConfigError;
use crate::streams::{NormalStream, Stream};

/// Keys accepted in `[airspeed]`.
pub const AIRSPEED_KEYS: &[&str] =
    &["bias_m_s", "turn_on_bias_std_m_s", "noise_std_m_s", "scale_factor_percent"];

/// Stream number of the airspeed sensor's term (sensor index 3).
pub const fn airspeed_stream_id(term: Stream) -> u64 {
    256 * 3 + term as u64
}

/// `[airspeed]`: errors of the airspeed sensor. Every key is optional and 0 by default.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct AirspeedConfig {
    /// Zero offset (m/s): the reading at rest without noise; any sign.
    pub bias_m_s: f64,
    /// Standard deviation of the per-run turn-on offset (m/s).
    pub turn_on_bias_std_m_s: f64,
    /// White noise of one sample (m/s).
    pub noise_std_m_s: f64,
    /// Scale-factor error (percent).
    pub scale_factor_percent: f64,
}

impl AirspeedConfig {
    /// Checks every value; errors name the key as `airspeed.KEY`.
    pub fn validate(&self) -> Result<(), ConfigError> {
        let key = |k: &str| format!("airspeed.{k}");
        for (k, v) in [("bias_m_s", self.bias_m_s), ("scale_factor_percent", self.scale_factor_percent)] {
            if !v.is_finite() {
                return Err(ConfigError::NotFinite { key: key(k), value: v });
            }
        }
        for (k, v) in
            [("turn_on_bias_std_m_s", self.turn_on_bias_std_m_s), ("noise_std_m_s", self.noise_std_m_s)]
        {
            if !v.is_finite() {
                return Err(ConfigError::NotFinite { key: key(k), value: v });
            }
            if v < 0.0 {
                return Err(ConfigError::Negative { key: key(k), value: v });
            }
        }
        if self.scale_factor_percent <= -100.0 {
            return Err(ConfigError::OutOfRange {
                key: key("scale_factor_percent"),
                value: self.scale_factor_percent,
                limit: "above -100 %",
            });
        }
        Ok(())
    }
}

/// The airspeed sensor of one run.
#[derive(Clone, Debug)]
pub struct AirspeedModel {
    gain: f64,
    offset_m_s: f64,
    noise_std_m_s: f64,
    noise: NormalStream,
}

impl AirspeedModel {
    /// Builds the sensor for `seed` (the turn-on offset is drawn here).
    pub fn new(config: &AirspeedConfig, seed: u64) -> Result<Self, ConfigError> {
        config.validate()?;
        let mut turn_on = NormalStream::with_stream_id(seed, airspeed_stream_id(Stream::TurnOnBias));
        let turn_on_m_s = if config.turn_on_bias_std_m_s > 0.0 {
            config.turn_on_bias_std_m_s * turn_on.next_normal()
        } else {
            0.0
        };
        Ok(Self {
            gain: 1.0 + config.scale_factor_percent / 100.0,
            offset_m_s: config.bias_m_s + turn_on_m_s,
            noise_std_m_s: config.noise_std_m_s,
            noise: NormalStream::with_stream_id(seed, airspeed_stream_id(Stream::WhiteNoise)),
        })
    }

    /// The run's total zero offset (m/s): bias plus turn-on offset.
    pub fn offset_m_s(&self) -> f64 {
        self.offset_m_s
    }

    /// One reading (m/s) for the true airspeed `true_m_s`.
    pub fn measure(&mut self, true_m_s: f64) -> f64 {
        let n = if self.noise_std_m_s > 0.0 { self.noise_std_m_s * self.noise.next_normal() } else { 0.0 };
        self.gain * true_m_s + self.offset_m_s + n
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn readings_have_the_configured_mean_spread_and_scale() {
        let c = AirspeedConfig {
            bias_m_s: -1.5,
            noise_std_m_s: 0.8,
            scale_factor_percent: 2.0,
            ..Default::default()
        };
        let mut m = AirspeedModel::new(&c, 11).unwrap();
        let n = 200_000;
        let (mut s0, mut s2, mut s25) = (0.0, 0.0, 0.0);
        for _ in 0..n {
            let y = m.measure(0.0);
            s0 += y;
            s2 += y * y;
            s25 += m.measure(25.0);
        }
        let mean = s0 / n as f64;
        let std = (s2 / n as f64 - mean * mean).sqrt();
        assert!((mean + 1.5).abs() < 0.01, "{mean}");
        assert!((std / 0.8 - 1.0).abs() < 0.01, "{std}");
        assert!((s25 / n as f64 - (25.5 - 1.5)).abs() < 0.01, "{}", s25 / n as f64);
    }

    #[test]
    fn bad_values_name_the_key() {
        let c = AirspeedConfig { noise_std_m_s: -1.0, ..Default::default() };
        let e = AirspeedModel::new(&c, 1).unwrap_err().to_string();
        assert!(e.contains("airspeed.noise_std_m_s"), "{e}");
        let c = AirspeedConfig { bias_m_s: f64::NAN, ..Default::default() };
        assert!(AirspeedModel::new(&c, 1).unwrap_err().to_string().contains("airspeed.bias_m_s"));
    }
}
