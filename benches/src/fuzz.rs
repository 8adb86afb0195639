//! A long seeded fuzz of an estimator: arbitrary samples (every component now and then NaN, an
//! infinity, zero, a denormal, huge or beyond the gyro limit; time steps now and then zero,
//! negative, NaN, denormal or huge), checked after every step: the attitude is a finite unit
//! quaternion, and a sample every estimator must reject is flagged and leaves the attitude as it
//! was. The proptest fuzz of `pislerp-estimator` (`tests/robustness.rs`) does the same over short
//! sequences; this one runs millions of steps through one estimator without a reset.

use pislerp_estimator::{AttitudeEstimator, FlowAngles, MAX_GYRO_RAD_S, Sample};
use pislerp_quat::{Quaternion, Real, Vector3};

use crate::SplitMix64;

/// What a fuzz found.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct FuzzReport {
    /// Steps run.
    pub steps: u64,
    /// Samples the estimator rejected.
    pub rejected: u64,
    /// Steps after which the attitude was not a finite quaternion of norm within 1e-4 of 1.
    pub bad_attitudes: u64,
    /// Samples that had to be rejected but were not, or that changed the attitude.
    pub missed_rejections: u64,
}

/// One fuzzed number: a plausible value in `[-scale, scale]` 7 times in 8, else a hostile one
/// (NaN, an infinity, zero, a denormal, huge, or twice the gyro limit).
fn component<R: Real>(rng: &mut SplitMix64, scale: f64) -> R {
    let pick = rng.next_u64() % 64;
    let v = match pick {
        0 => f64::NAN,
        1 => f64::INFINITY,
        2 => f64::NEG_INFINITY,
        3 => 0.0,
        4 => R::MIN_POSITIVE.to_f64() / 8.0,
        5 => -1e30,
        6 => 1e300,
        7 => 2.0 * MAX_GYRO_RAD_S,
        _ => rng.uniform(-scale, scale),
    };
    R::from_f64(v)
}

fn vector<V: Vector3>(rng: &mut SplitMix64, scale: f64) -> V {
    V::new(component(rng, scale), component(rng, scale), component(rng, scale))
}

/// A fuzzed sample: gyro around a few rad/s, accelerometer around gravity's size, magnetometer
/// and reference field around 50,000 nT, optional parts present half the time.
pub fn fuzzed_sample<R: Real>(rng: &mut SplitMix64) -> Sample<R> {
    let dt = match rng.next_u64() % 16 {
        0 => f64::NAN,
        1 => 0.0,
        2 => -0.01,
        3 => 1e6,
        4 => R::MIN_POSITIVE.to_f64() / 8.0,
        5 => f64::INFINITY,
        _ => rng.uniform(1e-4, 0.1),
    };
    let mut s = Sample::new(R::from_f64(dt), vector(rng, 5.0), vector(rng, 20.0));
    if rng.next_u64().is_multiple_of(2) {
        s.mag_nt = Some(vector(rng, 50_000.0));
    }
    if rng.next_u64().is_multiple_of(2) {
        s.airspeed_m_s = Some(component(rng, 40.0));
    }
    if rng.next_u64().is_multiple_of(2) {
        s.mag_ref_ned_nt = Some(vector(rng, 50_000.0));
    }
    if rng.next_u64().is_multiple_of(4) {
        s.flow_angles = Some(FlowAngles { alpha_rad: component(rng, 0.5), beta_rad: component(rng, 0.5) });
    }
    s
}

/// `true` for a sample every estimator must reject: time step not finite or not positive, gyro
/// not finite, or faster than `MAX_GYRO_RAD_S` at a time step of 1 ms or more (at shorter steps
/// `pi-slerp`'s step between corrections may integrate a small rotation of such a rate).
pub fn must_reject<R: Real>(s: &Sample<R>) -> bool {
    let dt = s.dt_s.to_f64();
    let g = s.gyr_rad_s;
    let g2 = g.length_squared().to_f64();
    let usable_time = dt.is_finite() && dt > 0.0;
    let finite_gyro = g.x().to_f64().is_finite() && g.y().to_f64().is_finite() && g.z().to_f64().is_finite();
    !usable_time || !finite_gyro || (g2.sqrt() > MAX_GYRO_RAD_S * 1.001 && dt >= 1e-3)
}

/// Runs `steps` fuzzed samples through `estimator` and checks every step.
pub fn run_fuzz<R: Real>(estimator: &mut dyn AttitudeEstimator<R>, steps: u64, seed: u64) -> FuzzReport {
    let mut rng = SplitMix64::new(seed);
    let mut report = FuzzReport { steps, ..FuzzReport::default() };
    for _ in 0..steps {
        let s = fuzzed_sample::<R>(&mut rng);
        let before = estimator.attitude();
        estimator.update(&s);
        let q = estimator.attitude();
        let n = q.length().to_f64();
        if !(q.is_finite() && (n - 1.0).abs() < 1e-4) {
            report.bad_attitudes += 1;
        }
        let rejected = estimator.status().sample_rejected;
        report.rejected += u64::from(rejected);
        if must_reject(&s) && (!rejected || q.to_wxyz() != before.to_wxyz()) {
            report.missed_rejections += 1;
        }
    }
    report
}
