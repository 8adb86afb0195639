//! The soak: a long span at a fixed rate of a body turning steadily about a tilted axis, with
//! noisy sensors, through one estimator in `f32`, scored against the exact truth.
//!
//! Truth: `q(t) = q0 exp(omega t / 2)` for the constant body rate `omega` (a rotation about a fixed
//! axis, so the truth is in closed form and has no integration error of its own, computed in
//! `f64`). Sensors: gyro = `omega` + white noise; accelerometer = gravity's specific force
//! `q* (0, 0, -g) q` + white noise; magnetometer = the reference field in the body + white noise;
//! the reference field is given to the estimator. Scores: the largest `| |q| - 1 |` of the
//! estimator's attitude over all steps, and the error rotation `q_true* q_est` as a rotation
//! vector in the body frame: RMSE per body axis, RMSE of its angle, and its largest angle.

use glam::{DQuat, DVec3, Quat, Vec3};
use pislerp_estimator::{AttitudeEstimator, Sample};

use crate::SplitMix64;

/// Standard gravity, m/s^2.
const GRAVITY_M_S2: f64 = 9.80665;

/// The soak's motion and sensor noise.
#[derive(Debug, Clone, Copy)]
pub struct SoakSettings {
    /// Sample rate, Hz.
    pub rate_hz: f64,
    /// Number of steps.
    pub steps: u64,
    /// Constant body rate, rad/s.
    pub omega_rad_s: DVec3,
    /// Gyro white noise, rad/s (standard deviation per sample).
    pub gyro_noise_rad_s: f64,
    /// Accelerometer white noise, m/s^2.
    pub acc_noise_m_s2: f64,
    /// Magnetometer white noise, nT.
    pub mag_noise_nt: f64,
    /// The reference field, NED, nT.
    pub field_ned_nt: DVec3,
    /// Noise seed.
    pub seed: u64,
}

impl SoakSettings {
    /// `hours` at 100 Hz of a body turning at (0.01, -0.02, 0.05) rad/s (3.1 deg/s), gyro noise
    /// 0.003 rad/s, accelerometer 0.05 m/s^2, magnetometer 100 nT, in a 23,000 nT field
    /// (declination -22 deg, dip -38 deg).
    pub fn hours_at_100_hz(hours: f64) -> Self {
        Self {
            rate_hz: 100.0,
            steps: (hours * 3600.0 * 100.0).round() as u64,
            omega_rad_s: DVec3::new(0.01, -0.02, 0.05),
            gyro_noise_rad_s: 0.003,
            acc_noise_m_s2: 0.05,
            mag_noise_nt: 100.0,
            field_ned_nt: DVec3::new(16_820.0, -6_800.0, -14_160.0),
            seed: 0x50A4_0001,
        }
    }

    /// The true attitude at step `k` (time `k / rate_hz`).
    pub fn truth(&self, k: u64) -> DQuat {
        let t = k as f64 / self.rate_hz;
        start_attitude() * DQuat::from_scaled_axis(self.omega_rad_s * t)
    }
}

/// The attitude at `t = 0`: yaw 30 deg, pitch 10 deg, roll -5 deg.
pub fn start_attitude() -> DQuat {
    DQuat::from_euler(glam::EulerRot::ZYX, 30f64.to_radians(), 10f64.to_radians(), -5f64.to_radians())
}

/// What a soak measured.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SoakReport {
    /// Steps run.
    pub steps: u64,
    /// Largest `| |q| - 1 |` of the estimator's attitude after any step.
    pub max_norm_error: f64,
    /// RMSE of the error rotation vector per body axis (x, y, z), deg.
    pub rmse_axis_deg: [f64; 3],
    /// RMSE of the error angle, deg.
    pub rmse_total_deg: f64,
    /// Largest error angle, deg.
    pub max_total_deg: f64,
    /// Steps whose attitude was not finite (must be 0).
    pub non_finite_steps: u64,
    /// Samples the estimator rejected (must be 0: every sample is good).
    pub rejected_samples: u64,
}

/// A standard normal draw (Box-Muller, one of the pair).
fn normal(rng: &mut SplitMix64) -> f64 {
    let u1 = rng.uniform(f64::MIN_POSITIVE, 1.0);
    let u2 = rng.uniform(0.0, 1.0);
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

fn noisy(rng: &mut SplitMix64, v: DVec3, sigma: f64) -> Vec3 {
    (v + DVec3::new(normal(rng), normal(rng), normal(rng)) * sigma).as_vec3()
}

/// Runs `estimator` (started at [`start_attitude`]) over the soak of `settings`.
pub fn run_soak(estimator: &mut dyn AttitudeEstimator<f32>, settings: &SoakSettings) -> SoakReport {
    let mut rng = SplitMix64::new(settings.seed);
    let dt_s = (1.0 / settings.rate_hz) as f32;
    let gravity_ned = DVec3::new(0.0, 0.0, -GRAVITY_M_S2);
    let mut report = SoakReport {
        steps: settings.steps,
        max_norm_error: 0.0,
        rmse_axis_deg: [0.0; 3],
        rmse_total_deg: 0.0,
        max_total_deg: 0.0,
        non_finite_steps: 0,
        rejected_samples: 0,
    };
    let mut sum_axis2 = DVec3::ZERO;
    let mut sum_total2 = 0.0;
    for k in 1..=settings.steps {
        let q = settings.truth(k);
        let to_body = q.conjugate();
        let sample = Sample::new(
            dt_s,
            noisy(&mut rng, settings.omega_rad_s, settings.gyro_noise_rad_s),
            noisy(&mut rng, to_body * gravity_ned, settings.acc_noise_m_s2),
        )
        .with_mag(noisy(&mut rng, to_body * settings.field_ned_nt, settings.mag_noise_nt))
        .with_mag_reference(settings.field_ned_nt.as_vec3());
        estimator.update(&sample);
        if estimator.status().sample_rejected {
            report.rejected_samples += 1;
        }
        let est: Quat = estimator.attitude();
        if !est.is_finite() {
            report.non_finite_steps += 1;
            continue;
        }
        let est = est.as_dquat();
        report.max_norm_error = report.max_norm_error.max((est.length() - 1.0).abs());
        let mut err = q.conjugate() * est.normalize();
        if err.w < 0.0 {
            err = -err;
        }
        let rotation = err.to_scaled_axis();
        let angle_deg = rotation.length().to_degrees();
        sum_axis2 += (rotation * (180.0 / std::f64::consts::PI)).powf(2.0);
        sum_total2 += angle_deg * angle_deg;
        report.max_total_deg = report.max_total_deg.max(angle_deg);
    }
    let n = settings.steps.max(1) as f64;
    report.rmse_axis_deg = (sum_axis2 / n).to_array().map(f64::sqrt);
    report.rmse_total_deg = (sum_total2 / n).sqrt();
    report
}
