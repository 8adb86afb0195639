//! Allan-deviation checks on long simulated static runs: angle random walk at tau = 1 s, the +1/2
//! slope of rate random walk, and the Gauss-Markov bump near its correlation time.

mod common;

use common::profile;
use glam::DVec3;
use pislerp_sensors::allan::{allan_deviation_curve, log_spaced_cluster_sizes};
use pislerp_sensors::config::DEFAULT_DRIFT_UPDATE_INTERVAL_S;
use pislerp_sensors::{
    SensorKind, SensorModel, TriadModel, TriadSpec, TrueSensors, gauss_markov_allan_deviation,
    overlapping_allan_deviation,
};

const DEG: f64 = core::f64::consts::PI / 180.0;

/// Per-axis series of `n` static samples of one triad.
fn static_axes(t: &mut TriadModel, n: usize) -> [Vec<f64>; 3] {
    let mut out = [Vec::with_capacity(n), Vec::with_capacity(n), Vec::with_capacity(n)];
    for _ in 0..n {
        let y = t.measure(DVec3::ZERO).0;
        out[0].push(y.x);
        out[1].push(y.y);
        out[2].push(y.z);
    }
    out
}

/// Least-squares slope of log(deviation) against log(tau).
fn log_slope(points: &[(f64, f64)]) -> f64 {
    let n = points.len() as f64;
    let (mx, my) = points.iter().fold((0.0, 0.0), |(a, b), (x, y)| (a + x.ln() / n, b + y.ln() / n));
    let sxy: f64 = points.iter().map(|(x, y)| (x.ln() - mx) * (y.ln() - my)).sum();
    let sxx: f64 = points.iter().map(|(x, _)| (x.ln() - mx).powi(2)).sum();
    sxy / sxx
}

#[test]
fn angle_random_walk_is_recovered_at_one_second() {
    // 2^19 samples at 100 Hz (87 min) of every sensor with density-specified white noise and a small
    // rate random walk (crossover tau = 3 N^2 / K^2 = 300 s, so it adds 0.2 % at tau = 1 s).
    let arw_deg_sqrt_h = 0.3;
    let n_arw = arw_deg_sqrt_h / 60.0 * DEG; // rad/s/sqrt(Hz) = rad/sqrt(s)
    let k = n_arw * (3.0f64 / 300.0).sqrt();
    let p = profile(&format!(
        "[gyroscope]\narw_deg_sqrt_h = {arw_deg_sqrt_h}\nbias_rw_deg_s_sqrt_s = {}\n\
         [accelerometer]\nvrw_m_s_sqrt_h = 0.12\n[magnetometer]\nnoise_density_nt_sqrt_hz = 50.0\n",
        k / DEG
    ));
    let rate = 100.0;
    let n = 1 << 19;
    let mut model = SensorModel::new(&p, 2024, rate).unwrap();
    let mut series: Vec<Vec<f64>> = (0..9).map(|_| Vec::with_capacity(n)).collect();
    for _ in 0..n {
        let m = model.measure(&TrueSensors::default());
        for (i, v) in [m.gyr_rad_s, m.acc_m_s2, m.mag_nt].iter().flat_map(|v| v.to_array()).enumerate() {
            series[i].push(v);
        }
    }
    let expected = [n_arw, 0.12 / 60.0, 50.0];
    for (i, s) in series.iter().enumerate() {
        let adev = overlapping_allan_deviation(s, 1.0 / rate, 100).unwrap();
        let want = expected[i / 3];
        assert!((adev / want - 1.0).abs() < 0.05, "series {i}: ADEV(1 s) = {adev}, configured {want}");
    }
    // White noise: slope -1/2 between 0.1 s and 10 s.
    let curve = allan_deviation_curve(&series[0], 1.0 / rate, &[10, 30, 100, 300, 1000]);
    let slope = log_slope(&curve.iter().map(|p| (p.tau_s, p.deviation)).collect::<Vec<_>>());
    assert!((slope + 0.5).abs() < 0.05, "white-noise slope {slope}");
}

/// The slow-term update intervals the Allan checks run at: the default (held between updates) and
/// 0 (every sample).
const INTERVALS_S: [f64; 2] = [DEFAULT_DRIFT_UPDATE_INTERVAL_S, 0.0];

#[test]
fn rate_random_walk_has_slope_one_half() {
    for interval_s in INTERVALS_S {
        rate_random_walk_at(interval_s);
    }
}

fn rate_random_walk_at(interval_s: f64) {
    // 2^21 samples at 100 Hz (5.8 h), rate random walk K with a small ARW (crossover 0.1 s).
    let k = 1e-4; // rad/s/sqrt(s)
    let n_arw = k * (0.1f64 / 3.0).sqrt();
    let spec = TriadSpec {
        noise_std: DVec3::splat(n_arw * 10.0),
        bias_rw_per_sqrt_s: DVec3::splat(k),
        drift_update_interval_s: interval_s,
        ..TriadSpec::default()
    };
    let rate = 100.0;
    let mut t = TriadModel::new(&spec, SensorKind::Gyroscope, 31, rate).unwrap();
    let axes = static_axes(&mut t, 1 << 21);
    let clusters = [1000, 2000, 5000, 10_000, 20_000, 50_000];
    let mut slopes = Vec::new();
    for axis in &axes {
        let curve = allan_deviation_curve(axis, 1.0 / rate, &clusters);
        let pts: Vec<(f64, f64)> = curve.iter().map(|p| (p.tau_s, p.deviation)).collect();
        slopes.push(log_slope(&pts));
        // Level: K sqrt(tau / 3) at tau = 50 s within 25 % (about 400 independent clusters).
        let at50 = curve.iter().find(|p| p.tau_s == 50.0).unwrap();
        let want = k * (50.0f64 / 3.0).sqrt();
        assert!(
            (at50.deviation / want - 1.0).abs() < 0.25,
            "interval {interval_s} s: RRW level {} vs {want}",
            at50.deviation
        );
    }
    let mean_slope = slopes.iter().sum::<f64>() / 3.0;
    assert!(
        (mean_slope - 0.5).abs() < 0.1,
        "interval {interval_s} s: RRW slope {mean_slope} (axes {slopes:?})"
    );
}

#[test]
fn gauss_markov_shows_its_bump_near_the_correlation_time() {
    for interval_s in INTERVALS_S {
        gauss_markov_bump_at(interval_s);
    }
}

fn gauss_markov_bump_at(interval_s: f64) {
    // tau_c = 2 s at 50 Hz; the default interval holds the term 5 samples (D = tau_c / 20).
    let (sigma, tau_c, rate) = (0.02, 2.0, 50.0);
    let spec = TriadSpec {
        bias_gm_std: DVec3::splat(sigma),
        bias_gm_tau_s: DVec3::splat(tau_c),
        drift_update_interval_s: interval_s,
        ..TriadSpec::default()
    };
    let mut t = TriadModel::new(&spec, SensorKind::Accelerometer, 8, rate).unwrap();
    let axes = static_axes(&mut t, 1 << 20);
    let clusters: Vec<usize> =
        log_spaced_cluster_sizes(1 << 20, 20).into_iter().filter(|m| *m <= 2500).collect();
    for axis in &axes {
        let curve = allan_deviation_curve(axis, 1.0 / rate, &clusters);
        let peak = curve.iter().max_by(|a, b| a.deviation.total_cmp(&b.deviation)).unwrap();
        // Theory: peak at 1.89 tau_c (3.8 s), value 0.617 sigma; the bump is flat, so allow a band.
        assert!(
            peak.tau_s > 1.89 * tau_c / 1.6 && peak.tau_s < 1.89 * tau_c * 1.6,
            "interval {interval_s} s: peak at {} s",
            peak.tau_s
        );
        assert!(
            (peak.deviation / (0.617 * sigma) - 1.0).abs() < 0.1,
            "interval {interval_s} s: peak value {}",
            peak.deviation
        );
        // The whole curve follows the theory from 0.2 tau_c to 10 tau_c.
        for p in curve.iter().filter(|p| p.tau_s >= 0.2 * tau_c && p.tau_s <= 10.0 * tau_c) {
            let want = gauss_markov_allan_deviation(sigma, tau_c, p.tau_s);
            assert!(
                (p.deviation / want - 1.0).abs() < 0.12,
                "interval {interval_s} s, tau {}: {} vs {want}",
                p.tau_s,
                p.deviation
            );
        }
    }
}
