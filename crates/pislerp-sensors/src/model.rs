//! The 9-axis simulator: gyroscope, accelerometer and magnetometer together.

use glam::{BVec3, DVec3};

use crate::airspeed::AirspeedModel;
use crate::config::SensorProfile;
use crate::error::ConfigError;
use crate::profiles::builtin_profile;
use crate::spec::{ProfileSpec, SensorKind, TriadSpec};
use crate::triad::TriadModel;

/// True sensor values for one sample, body frame (FRD).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TrueSensors {
    /// Angular rate of the body relative to inertial space, rad/s.
    pub gyr_rad_s: DVec3,
    /// Specific force, m/s^2 (about (0, 0, -9.8) level at rest).
    pub acc_m_s2: DVec3,
    /// Magnetic field, nT.
    pub mag_nt: DVec3,
}

/// Which axes of which sensor hit their range on one sample.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Saturation {
    /// Gyroscope axes clamped.
    pub gyr: BVec3,
    /// Accelerometer axes clamped.
    pub acc: BVec3,
    /// Magnetometer axes clamped.
    pub mag: BVec3,
}

impl Saturation {
    /// True if any axis of any sensor was clamped.
    pub fn any(&self) -> bool {
        self.gyr.any() || self.acc.any() || self.mag.any()
    }
}

/// Simulated sensor outputs for one sample, body frame, same units as [`TrueSensors`].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MeasuredSensors {
    /// Gyroscope, rad/s.
    pub gyr_rad_s: DVec3,
    /// Accelerometer, m/s^2.
    pub acc_m_s2: DVec3,
    /// Magnetometer, nT.
    pub mag_nt: DVec3,
    /// Axes clamped at their range on this sample.
    pub saturated: Saturation,
}

/// Per-axis counts of clamped samples since the model was built.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct SaturationCounts {
    /// Gyroscope x, y, z.
    pub gyr: [u64; 3],
    /// Accelerometer x, y, z.
    pub acc: [u64; 3],
    /// Magnetometer x, y, z.
    pub mag: [u64; 3],
}

/// The simulator of a 9-axis unit. Build it once per run (seed + profile + rate), then call
/// [`SensorModel::measure`] once per sample, in time order.
#[derive(Clone, Debug)]
pub struct SensorModel {
    gyroscope: TriadModel,
    accelerometer: TriadModel,
    magnetometer: TriadModel,
    airspeed: Option<AirspeedModel>,
    sample_rate_hz: f64,
}

impl SensorModel {
    /// Builds the model from a profile for `seed` at `sample_rate_hz`; every value is checked and an
    /// error names the offending key.
    pub fn new(profile: &SensorProfile, seed: u64, sample_rate_hz: f64) -> Result<Self, ConfigError> {
        let spec = ProfileSpec::from_profile(profile, sample_rate_hz)?;
        let mut model = Self::from_spec(&spec, seed, sample_rate_hz)?;
        model.airspeed = profile.airspeed.as_ref().map(|a| AirspeedModel::new(a, seed)).transpose()?;
        Ok(model)
    }

    /// Builds the model from a built-in profile (`paper-table1`, `consumer-mems`, `ideal`).
    pub fn from_builtin(name: &str, seed: u64, sample_rate_hz: f64) -> Result<Self, ConfigError> {
        Self::new(&builtin_profile(name)?, seed, sample_rate_hz)
    }

    /// Builds the model from SI specs (e.g. a profile resolved with [`ProfileSpec::from_profile`]
    /// and then edited with [`TriadSpec::without`]). The noise standard deviations in `spec` are per
    /// sample, so `sample_rate_hz` must be the rate they were resolved for. No airspeed sensor.
    pub fn from_spec(spec: &ProfileSpec, seed: u64, sample_rate_hz: f64) -> Result<Self, ConfigError> {
        Ok(Self {
            gyroscope: TriadModel::new(&spec.gyroscope, SensorKind::Gyroscope, seed, sample_rate_hz)?,
            accelerometer: TriadModel::new(
                &spec.accelerometer,
                SensorKind::Accelerometer,
                seed,
                sample_rate_hz,
            )?,
            magnetometer: TriadModel::new(
                &spec.magnetometer,
                SensorKind::Magnetometer,
                seed,
                sample_rate_hz,
            )?,
            airspeed: None,
            sample_rate_hz,
        })
    }

    /// The sample rate the model was built for, Hz.
    pub fn sample_rate_hz(&self) -> f64 {
        self.sample_rate_hz
    }

    /// One sample of all three sensors. Never fails.
    #[inline]
    pub fn measure(&mut self, truth: &TrueSensors) -> MeasuredSensors {
        let (gyr_rad_s, gyr) = self.gyroscope.measure(truth.gyr_rad_s);
        let (acc_m_s2, acc) = self.accelerometer.measure(truth.acc_m_s2);
        let (mag_nt, mag) = self.magnetometer.measure(truth.mag_nt);
        MeasuredSensors { gyr_rad_s, acc_m_s2, mag_nt, saturated: Saturation { gyr, acc, mag } }
    }

    /// One airspeed reading (m/s) for the true airspeed `true_m_s`, or `None` when the profile has
    /// no `[airspeed]` section. Call once per sample, in time order (its noise is a stream).
    #[inline]
    pub fn measure_airspeed(&mut self, true_m_s: f64) -> Option<f64> {
        self.airspeed.as_mut().map(|a| a.measure(true_m_s))
    }

    /// The airspeed sensor, when the profile has one.
    pub fn airspeed(&self) -> Option<&AirspeedModel> {
        self.airspeed.as_ref()
    }

    /// Clamped-sample counts per axis so far.
    pub fn saturation_counts(&self) -> SaturationCounts {
        SaturationCounts {
            gyr: self.gyroscope.saturated_samples(),
            acc: self.accelerometer.saturated_samples(),
            mag: self.magnetometer.saturated_samples(),
        }
    }

    /// The model of one sensor (for its constant errors and current drifting bias).
    pub fn triad(&self, kind: SensorKind) -> &TriadModel {
        match kind {
            SensorKind::Gyroscope => &self.gyroscope,
            SensorKind::Accelerometer => &self.accelerometer,
            SensorKind::Magnetometer => &self.magnetometer,
        }
    }
}

/// One switchable error term (for [`TriadSpec::without`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ErrorTerm {
    /// Scale factor K.
    ScaleFactor,
    /// Misalignment T.
    Misalignment,
    /// Constant bias b.
    Bias,
    /// Per-run turn-on bias.
    TurnOnBias,
    /// White noise.
    WhiteNoise,
    /// Bias random walk.
    BiasRandomWalk,
    /// Gauss-Markov bias instability.
    GaussMarkov,
    /// Quantisation.
    Quantisation,
    /// Saturation.
    Saturation,
    /// Hard-iron offset (magnetometer).
    HardIron,
    /// Soft-iron matrix (magnetometer).
    SoftIron,
}

impl ErrorTerm {
    /// Every term.
    pub const ALL: [Self; 11] = [
        Self::ScaleFactor,
        Self::Misalignment,
        Self::Bias,
        Self::TurnOnBias,
        Self::WhiteNoise,
        Self::BiasRandomWalk,
        Self::GaussMarkov,
        Self::Quantisation,
        Self::Saturation,
        Self::HardIron,
        Self::SoftIron,
    ];
}

impl TriadSpec {
    /// This spec with `term` switched off.
    pub fn without(mut self, term: ErrorTerm) -> Self {
        let off = Self::default();
        match term {
            ErrorTerm::ScaleFactor => self.scale_factor = off.scale_factor,
            ErrorTerm::Misalignment => self.misalignment_rad = off.misalignment_rad,
            ErrorTerm::Bias => self.bias = off.bias,
            ErrorTerm::TurnOnBias => self.turn_on_bias_std = off.turn_on_bias_std,
            ErrorTerm::WhiteNoise => self.noise_std = off.noise_std,
            ErrorTerm::BiasRandomWalk => self.bias_rw_per_sqrt_s = off.bias_rw_per_sqrt_s,
            ErrorTerm::GaussMarkov => self.bias_gm_std = off.bias_gm_std,
            ErrorTerm::Quantisation => self.lsb = off.lsb,
            ErrorTerm::Saturation => self.range = off.range,
            ErrorTerm::HardIron => self.hard_iron = off.hard_iron,
            ErrorTerm::SoftIron => self.soft_iron = off.soft_iron,
        }
        self
    }
}
