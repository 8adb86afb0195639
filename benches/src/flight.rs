//! A seeded, periodic 9-axis input sequence for the estimator benches: a fixed-wing body at
//! constant airspeed turning slowly (one full heading turn per sequence, rolling and pitching
//! gently), sampled at a fixed rate, with the sensors consistent with the true attitude so that
//! every filter takes its normal path (no accelerometer or magnetometer rejection, no rest).
//!
//! Frames and units as in CONVENTIONS.md: NED earth, FRD body, quaternions body -> earth scalar
//! first `[w, x, y, z]`, rad/s, m/s^2, nT. The peers' benches convert from these.
//!
//! The true attitude is `q(t) = qz(yaw) qy(pitch) qx(roll)` with
//! `yaw = yaw0 + 2 pi t/T`, `roll = 0.35 sin(6 pi t/T)`, `pitch = 0.05 + 0.12 sin(10 pi t/T + 0.7)`,
//! `T` the sequence's duration, so the sequence is exactly periodic: sample `n` would be sample 0
//! again, and a filter can run over it pass after pass without a jump (`q_before_first` is the
//! attitude of the last sample, the one before the first step). The body rate of step `k` is the
//! constant rate that turns `q_{k-1}` into `q_k` in `dt` (so the exact gyro step reproduces the
//! truth), plus a constant bias and white noise. The accelerometer is the specific force of a body
//! flying at airspeed `V` along its x axis: `f = omega x (V, 0, 0) + q* (0, 0, -g) q` (the
//! centripetal term the paper's eqs. 8 and 15 remove), plus noise. The magnetometer is the
//! reference field rotated into the body, plus noise.

use crate::SplitMix64;

/// Standard gravity, m/s^2.
const GRAVITY_M_S2: f64 = 9.80665;

/// One step of sensor data (FRD body, SI units, nT).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImuStep {
    /// Time since the previous sample, s.
    pub dt_s: f64,
    /// Gyroscope, rad/s (true rate + bias + noise).
    pub gyr_rad_s: [f64; 3],
    /// Accelerometer specific force, m/s^2 (gravity + centripetal + noise).
    pub acc_m_s2: [f64; 3],
    /// Magnetometer, nT.
    pub mag_nt: [f64; 3],
    /// True airspeed along body x, m/s.
    pub airspeed_m_s: f64,
    /// The true attitude at this sample, body -> NED, `[w, x, y, z]`.
    pub q_true_wxyz: [f64; 4],
}

/// A periodic input sequence and what a filter needs to start on it.
#[derive(Debug, Clone, PartialEq)]
pub struct Flight {
    /// The steps, in order; the sequence repeats seamlessly.
    pub steps: Vec<ImuStep>,
    /// The sample interval, s.
    pub dt_s: f64,
    /// The reference magnetic field, NED, nT.
    pub mag_ref_ned_nt: [f64; 3],
    /// The true attitude before the first step (that of the last sample), `[w, x, y, z]`.
    pub q_before_first_wxyz: [f64; 4],
}

/// Sensor-noise and flight settings of [`periodic_flight`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlightSettings {
    /// Number of samples in one period.
    pub samples: usize,
    /// Sample rate, Hz.
    pub rate_hz: f64,
    /// Airspeed along body x, m/s.
    pub airspeed_m_s: f64,
    /// Reference field, NED, nT.
    pub mag_ref_ned_nt: [f64; 3],
    /// Constant gyro bias, rad/s.
    pub gyr_bias_rad_s: [f64; 3],
    /// Gyro white-noise standard deviation per sample, rad/s.
    pub gyr_noise_rad_s: f64,
    /// Accelerometer noise standard deviation, m/s^2.
    pub acc_noise_m_s2: f64,
    /// Magnetometer noise standard deviation, nT.
    pub mag_noise_nt: f64,
}

impl Default for FlightSettings {
    /// 4096 samples at 60 Hz (68 s), 18 m/s, a field like Sao Paulo's (inclination about -38 deg),
    /// MEMS-grade noise and a 0.3 deg/s gyro bias.
    fn default() -> Self {
        Self {
            samples: 4096,
            rate_hz: 60.0,
            airspeed_m_s: 18.0,
            mag_ref_ned_nt: [17_000.0, -7_000.0, -14_500.0],
            gyr_bias_rad_s: [0.005, -0.003, 0.004],
            gyr_noise_rad_s: 0.003,
            acc_noise_m_s2: 0.05,
            mag_noise_nt: 100.0,
        }
    }
}

impl FlightSettings {
    /// The default flight with the paper's Table 1 gyro (bias 1.221e-4 deg/s per axis, noise
    /// 1.657e-2 deg/s per sample): a bias below the coarse-gyro switch's 0.01 deg/s, so that
    /// `pi-slerp` keeps its fixed-wing gains, its magnetometer calibration (from 60 s after the
    /// first reading) and its heading trust, the path of a Table 1-grade flight.
    pub fn table1_gyro() -> Self {
        let b = 1.221e-4f64.to_radians();
        Self { gyr_bias_rad_s: [b, b, b], gyr_noise_rad_s: 1.657e-2f64.to_radians(), ..Self::default() }
    }
}

/// The flight of the module docs with `settings`, noise drawn from `seed`.
pub fn periodic_flight(settings: &FlightSettings, seed: u64) -> Flight {
    let n = settings.samples.max(2);
    let dt_s = 1.0 / settings.rate_hz;
    let period_s = n as f64 * dt_s;
    let two_pi = core::f64::consts::TAU;
    let attitude = |k: usize| {
        let t = (k % n) as f64 * dt_s;
        let phase = t / period_s;
        let yaw = 0.4 + two_pi * phase;
        let roll = 0.35 * (3.0 * two_pi * phase).sin();
        let pitch = 0.05 + 0.12 * (5.0 * two_pi * phase + 0.7).sin();
        from_euler_zyx(yaw, pitch, roll)
    };
    let mut rng = SplitMix64::new(seed);
    let mut steps = Vec::with_capacity(n);
    let mut q_prev = attitude(n - 1);
    for k in 0..n {
        let q = attitude(k);
        let rate = scale(log(mul(conj(q_prev), q)), 1.0 / dt_s);
        let v_body = [settings.airspeed_m_s, 0.0, 0.0];
        let gravity_body = rotate_inverse(q, [0.0, 0.0, -GRAVITY_M_S2]);
        let acc = add(cross(rate, v_body), gravity_body);
        let mag = rotate_inverse(q, settings.mag_ref_ned_nt);
        let gyr = add(rate, settings.gyr_bias_rad_s);
        steps.push(ImuStep {
            dt_s,
            gyr_rad_s: add(gyr, noise(&mut rng, settings.gyr_noise_rad_s)),
            acc_m_s2: add(acc, noise(&mut rng, settings.acc_noise_m_s2)),
            mag_nt: add(mag, noise(&mut rng, settings.mag_noise_nt)),
            airspeed_m_s: settings.airspeed_m_s,
            q_true_wxyz: q,
        });
        q_prev = q;
    }
    Flight { steps, dt_s, mag_ref_ned_nt: settings.mag_ref_ned_nt, q_before_first_wxyz: attitude(n - 1) }
}

/// The angle between two attitudes, rad (in [0, pi]).
pub fn angle_between_wxyz(a: [f64; 4], b: [f64; 4]) -> f64 {
    // 2 atan2(|v|, |w|) of the difference rotation: accurate at small angles, where acos is not.
    let d = mul(conj(a), b);
    let v = [d[1], d[2], d[3]];
    2.0 * dot(v, v).sqrt().atan2(d[0].abs())
}

/// `q` (body -> NED, `[w, x, y, z]`) with heading measured from magnetic north instead of true
/// north: `qz(-D) q`, `D` the declination of `mag_ref_ned_nt`. Filters that take the reference
/// field's horizontal part to point north (Madgwick's and x-io's) estimate this attitude.
pub fn magnetic_north_wxyz(q: [f64; 4], mag_ref_ned_nt: [f64; 3]) -> [f64; 4] {
    let declination_rad = mag_ref_ned_nt[1].atan2(mag_ref_ned_nt[0]);
    let (s, c) = (-0.5 * declination_rad).sin_cos();
    mul([c, 0.0, 0.0, s], q)
}

/// The tilt (roll and pitch) error between two attitudes, rad: the angle between the earth's
/// down axis seen in each body frame (heading-free, for 6-axis filters).
pub fn tilt_error_wxyz(a: [f64; 4], b: [f64; 4]) -> f64 {
    let da = rotate_inverse(a, [0.0, 0.0, 1.0]);
    let db = rotate_inverse(b, [0.0, 0.0, 1.0]);
    let c = dot(da, db) / (dot(da, da) * dot(db, db)).sqrt();
    c.clamp(-1.0, 1.0).acos()
}

/// A normal variate with standard deviation `sigma` for each axis (Box-Muller).
fn noise(rng: &mut SplitMix64, sigma: f64) -> [f64; 3] {
    let mut normal = || {
        let u1 = rng.uniform(f64::MIN_POSITIVE, 1.0);
        let u2 = rng.uniform(0.0, 1.0);
        (-2.0 * u1.ln()).sqrt() * (core::f64::consts::TAU * u2).cos()
    };
    [normal() * sigma, normal() * sigma, normal() * sigma]
}

fn from_euler_zyx(yaw: f64, pitch: f64, roll: f64) -> [f64; 4] {
    let (sy, cy) = (0.5 * yaw).sin_cos();
    let (sp, cp) = (0.5 * pitch).sin_cos();
    let (sr, cr) = (0.5 * roll).sin_cos();
    mul(mul([cy, 0.0, 0.0, sy], [cp, 0.0, sp, 0.0]), [cr, sr, 0.0, 0.0])
}

fn mul(a: [f64; 4], b: [f64; 4]) -> [f64; 4] {
    let [aw, ax, ay, az] = a;
    let [bw, bx, by, bz] = b;
    [
        aw * bw - ax * bx - ay * by - az * bz,
        aw * bx + ax * bw + ay * bz - az * by,
        aw * by - ax * bz + ay * bw + az * bx,
        aw * bz + ax * by - ay * bx + az * bw,
    ]
}

fn conj(q: [f64; 4]) -> [f64; 4] {
    [q[0], -q[1], -q[2], -q[3]]
}

/// The rotation vector of a unit quaternion (shortest way round), rad.
fn log(q: [f64; 4]) -> [f64; 3] {
    let q = if q[0] < 0.0 { q.map(|c| -c) } else { q };
    let v = [q[1], q[2], q[3]];
    let s = dot(v, v).sqrt();
    if s < 1e-300 {
        return scale(v, 2.0);
    }
    scale(v, 2.0 * s.atan2(q[0]) / s)
}

/// `q* v q`: an earth-frame vector seen in the body frame.
fn rotate_inverse(q: [f64; 4], v: [f64; 3]) -> [f64; 3] {
    let r = mul(mul(conj(q), [0.0, v[0], v[1], v[2]]), q);
    [r[1], r[2], r[3]]
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}

fn add(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

fn scale(a: [f64; 3], s: f64) -> [f64; 3] {
    a.map(|c| c * s)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_gyro_without_noise_reproduces_the_attitude_and_the_sequence_is_periodic() {
        let settings = FlightSettings {
            samples: 600,
            gyr_bias_rad_s: [0.0; 3],
            gyr_noise_rad_s: 0.0,
            ..FlightSettings::default()
        };
        let f = periodic_flight(&settings, 1);
        let mut q = f.q_before_first_wxyz;
        for s in &f.steps {
            let th = scale(s.gyr_rad_s, s.dt_s);
            let a = dot(th, th).sqrt();
            let (sn, c) = (0.5 * a).sin_cos();
            let dq = [c, th[0] / a * sn, th[1] / a * sn, th[2] / a * sn];
            q = mul(q, dq);
            assert!(angle_between_wxyz(q, s.q_true_wxyz) < 1e-9);
        }
        assert!(angle_between_wxyz(q, f.q_before_first_wxyz) < 1e-9);
    }

    #[test]
    fn the_accelerometer_minus_the_centripetal_term_is_gravity_in_the_body() {
        let settings = FlightSettings {
            samples: 300,
            gyr_bias_rad_s: [0.0; 3],
            gyr_noise_rad_s: 0.0,
            acc_noise_m_s2: 0.0,
            ..FlightSettings::default()
        };
        let f = periodic_flight(&settings, 2);
        for s in &f.steps {
            let a = add(s.acc_m_s2, scale(cross(s.gyr_rad_s, [s.airspeed_m_s, 0.0, 0.0]), -1.0));
            let g = rotate_inverse(s.q_true_wxyz, [0.0, 0.0, -GRAVITY_M_S2]);
            assert!((0..3).all(|i| (a[i] - g[i]).abs() < 1e-9));
        }
    }
}
