//! Engine vibration on the IMU (`[engine]` of a plan): an IMU-side signal, not a motion.
//!
//! While the engine runs (every plan except a `parked` one: at idle on the ground, taxiing, rolling
//! and in flight) a rotating propeller imbalance shakes the IMU mount at the shaft frequency
//! `f = idle_hz + (full_throttle_hz - idle_hz) * throttle` (throttle the actuator position, 0..1,
//! so 0 is the engine at idle). With the shaft phase `phi = integral of 2 pi f dt` the samples carry
//!
//! - accelerometer: `A (0.3 sin 2phi, cos phi, sin phi)` m/s^2: the imbalance force turning in the
//!   propeller disc (body y-z) plus a smaller axial component at the blade-passing frequency of a
//!   two-blade propeller (`2 f`);
//! - gyroscope: `G (0.3 sin 2phi, -sin phi, cos phi)` rad/s: the mount rocking about the y and z
//!   axes with the imbalance, and torque ripple about x at `2 f`,
//!
//! with `A = vibration_acc_m_s2`, `G = vibration_gyro_deg_s` (converted to rad/s); the amplitudes do
//! not depend on the throttle (documented simplification). The signal is taken at the sample
//! instants (a MEMS part sampling without an anti-alias filter below the output rate), so a
//! 50-150 Hz vibration appears aliased at the output rate: at 60 Hz output a 100 Hz shaft shows at
//! |100 - 2 x 60| = 20 Hz. A shaft frequency at a multiple of the output rate aliases to 0 Hz: a
//! constant offset on the gyro (a 1 deg/s vibration at 60 Hz idle with 60 Hz output drifts an
//! integrated heading by up to 1 deg/s), which is what a real IMU sampled in step with its motor
//! shows, but a rare coincidence; pick `idle_hz` off the multiples of the rate unless that is the
//! point. It is reported in [`crate::TruthSample::vibration_acc_m_s2`] and
//! [`crate::TruthSample::vibration_gyro_rad_s`] and is *not* part of the attitude, body rates or
//! specific force of the truth: a sensor simulation adds it to the ideal readings. Plausible
//! figures for a small electric or glow engine: 0.5-3 m/s^2 and 0.01-0.05 rad/s (0.6-3 deg/s) at
//! 50-150 Hz. Default: no vibration (both amplitudes 0).

use glam::DVec3;
use serde::Deserialize;

/// `[engine]`: vibration amplitudes and the shaft frequency range.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EngineConfig {
    /// Accelerometer vibration amplitude (m/s^2). Default 0 (off).
    #[serde(default)]
    pub vibration_acc_m_s2: f64,
    /// Gyroscope vibration amplitude (deg/s). Default 0 (off).
    #[serde(default)]
    pub vibration_gyro_deg_s: f64,
    /// Shaft frequency at idle, throttle 0 (Hz). Default 50.
    #[serde(default = "default_idle_hz")]
    pub idle_hz: f64,
    /// Shaft frequency at full throttle (Hz). Default 150.
    #[serde(default = "default_full_hz")]
    pub full_throttle_hz: f64,
}

fn default_idle_hz() -> f64 {
    50.0
}
fn default_full_hz() -> f64 {
    150.0
}

impl Default for EngineConfig {
    fn default() -> Self {
        Self {
            vibration_acc_m_s2: 0.0,
            vibration_gyro_deg_s: 0.0,
            idle_hz: default_idle_hz(),
            full_throttle_hz: default_full_hz(),
        }
    }
}

impl EngineConfig {
    /// Checks the values; the error is `(key, what was expected)`.
    pub fn check(&self) -> Result<(), (&'static str, &'static str)> {
        let ok = |v: f64| v.is_finite() && v >= 0.0;
        if !ok(self.vibration_acc_m_s2) {
            return Err(("engine.vibration_acc_m_s2", "must be a finite number >= 0"));
        }
        if !ok(self.vibration_gyro_deg_s) {
            return Err(("engine.vibration_gyro_deg_s", "must be a finite number >= 0"));
        }
        if !(self.idle_hz.is_finite() && self.idle_hz > 0.0) {
            return Err(("engine.idle_hz", "must be a positive number"));
        }
        if !(self.full_throttle_hz.is_finite() && self.full_throttle_hz >= self.idle_hz) {
            return Err(("engine.full_throttle_hz", "must be a finite number >= engine.idle_hz"));
        }
        Ok(())
    }

    /// True when either amplitude is non-zero.
    pub fn vibrates(&self) -> bool {
        self.vibration_acc_m_s2 > 0.0 || self.vibration_gyro_deg_s > 0.0
    }
}

/// The running engine's shaft phase.
#[derive(Debug, Clone, PartialEq)]
pub struct Engine {
    config: EngineConfig,
    phase_rad: f64,
}

impl Engine {
    /// An engine at phase 0.
    pub fn new(config: &EngineConfig) -> Self {
        Self { config: config.clone(), phase_rad: 0.0 }
    }

    /// Advance the shaft by `h` s at `throttle`.
    pub fn advance(&mut self, throttle: f64, h: f64) {
        if !self.config.vibrates() {
            return;
        }
        let c = &self.config;
        let f = c.idle_hz + (c.full_throttle_hz - c.idle_hz) * throttle.clamp(0.0, 1.0);
        self.phase_rad = (self.phase_rad + std::f64::consts::TAU * f * h).rem_euclid(std::f64::consts::TAU);
    }

    /// Accelerometer and gyroscope vibration (m/s^2, rad/s, body axes) at the current phase; zeros
    /// when off.
    pub fn vibration(&self) -> (DVec3, DVec3) {
        if !self.config.vibrates() {
            return (DVec3::ZERO, DVec3::ZERO);
        }
        let (s1, c1) = self.phase_rad.sin_cos();
        let s2 = (2.0 * self.phase_rad).sin();
        let a = self.config.vibration_acc_m_s2;
        let g = self.config.vibration_gyro_deg_s.to_radians();
        (DVec3::new(0.3 * a * s2, a * c1, a * s1), DVec3::new(0.3 * g * s2, -g * s1, g * c1))
    }
}
