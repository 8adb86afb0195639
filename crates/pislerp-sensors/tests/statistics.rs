//! Each noise term's sample statistics match its configuration within statistical bounds.
//!
//! Bounds: a sample mean of n independent N(mu, s^2) draws is within 5 s / sqrt(n) of mu, and a
//! sample standard deviation within 5 / sqrt(2 n) (relative) of s, except with probability ~1e-6.

mod common;

use common::{comp, mean_std, profile, run, static_truth};
use glam::DVec3;
use pislerp_sensors::{SensorKind, SensorModel, TriadModel, TriadSpec, TrueSensors};

const DEG: f64 = core::f64::consts::PI / 180.0;

fn assert_mean(x: &[f64], mu: f64, s: f64, what: &str) {
    let (m, _) = mean_std(x);
    let bound = 5.0 * s / (x.len() as f64).sqrt();
    assert!((m - mu).abs() <= bound, "{what}: mean {m} vs {mu} (bound {bound})");
}

fn assert_std(x: &[f64], s: f64, what: &str) {
    let (_, sd) = mean_std(x);
    let rel = 5.0 / (2.0 * x.len() as f64).sqrt();
    assert!((sd / s - 1.0).abs() <= rel, "{what}: std {sd} vs {s} (rel bound {rel})");
}

#[test]
fn paper_table1_mean_and_deviation_per_axis() {
    // Zero rate, so the gyroscope mean is the bias exactly (T K 0 = 0); the accelerometer and
    // magnetometer means are T K v + b, computed from the model's own affine part.
    let n = 200_000;
    let mut model = SensorModel::from_builtin("paper-table1", 77, 60.0).unwrap();
    let truth = static_truth();
    let out = run(&mut model, &truth, n);
    let (a_acc, c_acc) = model.triad(SensorKind::Accelerometer).affine();
    let (a_mag, c_mag) = model.triad(SensorKind::Magnetometer).affine();
    let want_acc = a_acc * truth.acc_m_s2 + c_acc;
    let want_mag = a_mag * truth.mag_nt + c_mag;
    for axis in 0..3 {
        let g: Vec<f64> = out.iter().map(|m| comp(m.gyr_rad_s, axis)).collect();
        assert_mean(&g, 1.221e-4 * DEG, 1.657e-2 * DEG, "gyr mean");
        assert_std(&g, 1.657e-2 * DEG, "gyr std");
        let a: Vec<f64> = out.iter().map(|m| comp(m.acc_m_s2, axis)).collect();
        assert_mean(&a, comp(want_acc, axis), 9.54e-2, "acc mean");
        assert_std(&a, 9.54e-2, "acc std");
        let b: Vec<f64> = out.iter().map(|m| comp(m.mag_nt, axis)).collect();
        assert_mean(&b, comp(want_mag, axis), 125.0, "mag mean");
        assert_std(&b, 125.0, "mag std");
    }
    // The constant part is the documented T K v + b with Table 1 values on every axis.
    let t = pislerp_sensors::misalignment::misalignment_matrix(DVec3::splat(0.2 * DEG));
    let k = glam::DMat3::from_diagonal(DVec3::splat(1.001));
    assert!((a_acc - t * k).abs().to_cols_array().iter().all(|d| *d < 1e-15));
    assert_eq!(c_acc, DVec3::splat(1.962e-3));
    assert_eq!(c_mag, DVec3::splat(400.0));
}

#[test]
fn noise_densities_convert_for_the_rate() {
    // ARW 0.3 deg/sqrt(h) at 400 Hz -> 0.3/60 deg/s/sqrt(Hz) * 20; VRW 0.06 m/s/sqrt(h) -> 0.001 * 20;
    // 10 nT/sqrt(Hz) -> 200 nT.
    let p = profile(
        "[gyroscope]\narw_deg_sqrt_h = 0.3\n[accelerometer]\nvrw_m_s_sqrt_h = 0.06\n\
         [magnetometer]\nnoise_density_nt_sqrt_hz = 10.0\n",
    );
    let mut model = SensorModel::new(&p, 5, 400.0).unwrap();
    let out = run(&mut model, &TrueSensors::default(), 100_000);
    let sg = 0.3 / 60.0 * DEG * 20.0;
    let sa = 0.06 / 60.0 * 20.0;
    let sm = 10.0 * 20.0;
    for axis in 0..3 {
        let g: Vec<f64> = out.iter().map(|m| comp(m.gyr_rad_s, axis)).collect();
        assert_mean(&g, 0.0, sg, "gyr");
        assert_std(&g, sg, "gyr");
        let a: Vec<f64> = out.iter().map(|m| comp(m.acc_m_s2, axis)).collect();
        assert_std(&a, sa, "acc");
        let b: Vec<f64> = out.iter().map(|m| comp(m.mag_nt, axis)).collect();
        assert_std(&b, sm, "mag");
    }
    // The gyroscope density form and the ARW form agree.
    let q = profile(&format!("[gyroscope]\nnoise_density_deg_s_sqrt_hz = {}\n", 0.3 / 60.0));
    let spec_a = pislerp_sensors::ProfileSpec::from_profile(&p, 400.0).unwrap();
    let spec_b = pislerp_sensors::ProfileSpec::from_profile(&q, 400.0).unwrap();
    assert!((spec_a.gyroscope.noise_std - spec_b.gyroscope.noise_std).abs().max_element() < 1e-18);
}

#[test]
fn turn_on_bias_is_drawn_once_per_run_with_the_configured_spread() {
    let p = profile("[accelerometer]\nturn_on_bias_std_m_s2 = [0.05, 0.1, 0.2]\n");
    let runs = 4000;
    let mut first = Vec::new();
    for seed in 0..runs {
        let mut model = SensorModel::new(&p, seed, 50.0).unwrap();
        let a = model.measure(&TrueSensors::default()).acc_m_s2;
        // Constant within the run.
        for _ in 0..5 {
            assert_eq!(model.measure(&TrueSensors::default()).acc_m_s2, a);
        }
        first.push(a);
    }
    for (axis, s) in [0.05, 0.1, 0.2].into_iter().enumerate() {
        let x: Vec<f64> = first.iter().map(|v| comp(*v, axis)).collect();
        assert_mean(&x, 0.0, s, "turn-on mean");
        assert_std(&x, s, "turn-on std");
    }
}

#[test]
fn random_walk_increments_have_std_k_sqrt_dt() {
    let k = 2e-3;
    let rate = 100.0;
    // Every sample (interval 0).
    let spec = TriadSpec {
        bias_rw_per_sqrt_s: DVec3::splat(k),
        drift_update_interval_s: 0.0,
        ..TriadSpec::default()
    };
    let mut t = TriadModel::new(&spec, SensorKind::Gyroscope, 9, rate).unwrap();
    let y: Vec<DVec3> = (0..100_001).map(|_| t.measure(DVec3::ZERO).0).collect();
    assert_eq!(y[0], DVec3::ZERO, "the walk starts at zero");
    let s = k / rate.sqrt();
    for axis in 0..3 {
        let d: Vec<f64> = y.windows(2).map(|w| comp(w[1] - w[0], axis)).collect();
        assert_mean(&d, 0.0, s, "rw increment mean");
        assert_std(&d, s, "rw increment std");
    }
}

#[test]
fn gauss_markov_has_its_variance_and_correlation() {
    let (sigma, tau, rate) = (0.3, 0.5, 100.0);
    // Every sample (interval 0).
    let spec = TriadSpec {
        bias_gm_std: DVec3::splat(sigma),
        bias_gm_tau_s: DVec3::splat(tau),
        drift_update_interval_s: 0.0,
        ..TriadSpec::default()
    };
    let phi = (-1.0 / (rate * tau)).exp();
    // Independent starts across seeds: the process starts stationary.
    let starts: Vec<f64> = (0..4000)
        .map(|seed| {
            TriadModel::new(&spec, SensorKind::Accelerometer, seed, rate).unwrap().measure(DVec3::ZERO).0.x
        })
        .collect();
    assert_mean(&starts, 0.0, sigma, "gm start mean");
    assert_std(&starts, sigma, "gm start std");
    // Along one long run: the innovations g_{k+1} - phi g_k are white with std sigma sqrt(1 - phi^2),
    // and the lag-1 autocorrelation is phi.
    let mut t = TriadModel::new(&spec, SensorKind::Accelerometer, 1, rate).unwrap();
    let g: Vec<f64> = (0..400_000).map(|_| t.measure(DVec3::ZERO).0.y).collect();
    let innov: Vec<f64> = g.windows(2).map(|w| w[1] - phi * w[0]).collect();
    assert_mean(&innov, 0.0, sigma * (1.0 - phi * phi).sqrt(), "gm innovation mean");
    assert_std(&innov, sigma * (1.0 - phi * phi).sqrt(), "gm innovation std");
    let (m, sd) = mean_std(&g);
    let r1 = g.windows(2).map(|w| (w[0] - m) * (w[1] - m)).sum::<f64>() / ((g.len() - 1) as f64 * sd * sd);
    // n_eff ~ n (1 - phi) / (1 + phi) = 800 independent blocks: sample std within ~15 %.
    assert!((sd / sigma - 1.0).abs() < 0.15, "gm std {sd}");
    assert!((r1 - phi).abs() < 2e-3, "lag-1 correlation {r1} vs {phi}");
}

/// Lag-`lag` autocorrelation of `x` (sample mean and variance).
fn autocorrelation(x: &[f64], lag: usize) -> f64 {
    let (m, sd) = mean_std(x);
    let n = x.len() - lag;
    x[..n].iter().zip(&x[lag..]).map(|(a, b)| (a - m) * (b - m)).sum::<f64>() / (n as f64 * sd * sd)
}

#[test]
fn held_random_walk_grows_by_k_squared_d_per_update() {
    // Default interval 0.1 s at 100 Hz: M = 10 samples, D = 0.1 s. Exact at the update instants:
    // r_{j+1} = r_j + K sqrt(D) w_j, held in between.
    let (k, rate) = (2e-3, 100.0);
    let spec = TriadSpec { bias_rw_per_sqrt_s: DVec3::splat(k), ..TriadSpec::default() };
    let d: f64 = 0.1;
    // Across 3000 seeds: sample 2M - 1 has had one update (variance K^2 D), sample 2M two (2 K^2 D);
    // with every-sample updates both would be about 2 K^2 D.
    let (mut one, mut two) = (Vec::new(), Vec::new());
    for seed in 0..3000 {
        let mut t = TriadModel::new(&spec, SensorKind::Gyroscope, seed, rate).unwrap();
        assert_eq!(t.drift_update_samples(), 10);
        let y: Vec<f64> = (0..21).map(|_| t.measure(DVec3::ZERO).0.z).collect();
        assert_eq!(y[9], 0.0, "the walk starts at zero and is held for M samples");
        one.push(y[19]);
        two.push(y[20]);
    }
    assert_mean(&one, 0.0, k * d.sqrt(), "one update mean");
    assert_std(&one, k * d.sqrt(), "one update std");
    assert_std(&two, k * (2.0 * d).sqrt(), "two updates std");
    // Along one run: non-overlapping increments over L updates have std K sqrt(L D).
    let mut t = TriadModel::new(&spec, SensorKind::Gyroscope, 9, rate).unwrap();
    let y: Vec<DVec3> = (0..400_001).map(|_| t.measure(DVec3::ZERO).0).collect();
    for l in [1, 4, 16] {
        for axis in 0..3 {
            let at_updates: Vec<f64> = y.iter().step_by(10 * l).map(|v| comp(*v, axis)).collect();
            let inc: Vec<f64> = at_updates.windows(2).map(|w| w[1] - w[0]).collect();
            let want = k * (l as f64 * d).sqrt();
            assert_mean(&inc, 0.0, want, "held rw increment mean");
            assert_std(&inc, want, "held rw increment std");
        }
    }
}

#[test]
fn held_gauss_markov_keeps_its_variance_and_correlation_at_lags_d_and_2d() {
    // Default interval 0.1 s at 100 Hz (M = 10), tau = 0.5 s: phi_D = exp(-D / tau) = exp(-0.2).
    let (sigma, tau, rate, d): (f64, f64, f64, f64) = (0.3, 0.5, 100.0, 0.1);
    let spec = TriadSpec {
        bias_gm_std: DVec3::splat(sigma),
        bias_gm_tau_s: DVec3::splat(tau),
        ..TriadSpec::default()
    };
    let phi = (-d / tau).exp();
    // Stationary from the start and after some updates (4000 seeds).
    let (mut start, mut later) = (Vec::new(), Vec::new());
    for seed in 0..4000 {
        let mut t = TriadModel::new(&spec, SensorKind::Magnetometer, seed, rate).unwrap();
        let y: Vec<f64> = (0..36).map(|_| t.measure(DVec3::ZERO).0.x).collect();
        start.push(y[0]);
        later.push(y[35]);
    }
    assert_std(&start, sigma, "held gm start std");
    assert_std(&later, sigma, "held gm std after 3 updates");
    assert_mean(&later, 0.0, sigma, "held gm mean after 3 updates");
    // One long run (60 000 updates).
    let mut t = TriadModel::new(&spec, SensorKind::Magnetometer, 1, rate).unwrap();
    let g: Vec<f64> = (0..600_000).map(|_| t.measure(DVec3::ZERO).0.y).collect();
    let at_updates: Vec<f64> = g.iter().step_by(10).copied().collect();
    let innov: Vec<f64> = at_updates.windows(2).map(|w| w[1] - phi * w[0]).collect();
    assert_mean(&innov, 0.0, sigma * (1.0 - phi * phi).sqrt(), "held gm innovation mean");
    assert_std(&innov, sigma * (1.0 - phi * phi).sqrt(), "held gm innovation std");
    let (_, sd) = mean_std(&g);
    // n_eff ~ 60 000 (1 - phi) / (1 + phi) = 6000: the sample std is within ~5 %.
    assert!((sd / sigma - 1.0).abs() < 0.05, "held gm std {sd}");
    // Autocorrelation at lag D and 2D (M and 2M samples; every pair spans exactly 1 or 2 updates):
    // phi and phi^2. Bartlett: std of the estimates ~ sqrt((1 - phi^2) / N) = 0.0023 and
    // ~ 0.004 for N = 60 000 updates; bounds 5 of those.
    let (r1, r2) = (autocorrelation(&g, 10), autocorrelation(&g, 20));
    assert!((r1 - phi).abs() < 0.012, "lag-D correlation {r1} vs {phi}");
    assert!((r2 - phi * phi).abs() < 0.02, "lag-2D correlation {r2} vs {}", phi * phi);
    // Between updates, the hold: the mean square of one-sample steps is 2 sigma^2 (1 - phi) / M
    // (only one step in M moves), not 2 sigma^2 (1 - exp(-dt / tau)), 9 % more. 60 000 non-zero
    // steps: relative std of the estimate sqrt(2 / 60 000) = 0.6 %; bound 3 %.
    let ms = g.windows(2).map(|w| (w[1] - w[0]).powi(2)).sum::<f64>() / (g.len() - 1) as f64;
    let held = 2.0 * sigma * sigma * (1.0 - phi) / 10.0;
    assert!((ms / held - 1.0).abs() < 0.03, "one-sample mean square step {ms} vs {held}");
}

#[test]
fn quantisation_rounds_to_the_lsb() {
    let lsb = 0.0625;
    let p = profile(&format!("[accelerometer]\nlsb_m_s2 = {lsb}\n[magnetometer]\nlsb_nt = [150, 150, 0]\n"));
    let mut model = SensorModel::new(&p, 1, 100.0).unwrap();
    let mut rng_state = 1u64;
    for _ in 0..10_000 {
        rng_state = rng_state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        let v = ((rng_state >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 40.0;
        let truth = TrueSensors {
            acc_m_s2: DVec3::new(v, -v, 0.3 * v),
            mag_nt: DVec3::splat(v * 1000.0),
            ..Default::default()
        };
        let m = model.measure(&truth);
        for axis in 0..3 {
            let y = comp(m.acc_m_s2, axis);
            assert_eq!((y / lsb).fract(), 0.0, "{y} not a multiple of the LSB");
            assert!((y - comp(truth.acc_m_s2, axis)).abs() <= lsb / 2.0);
        }
        assert_eq!((m.mag_nt.x / 150.0).round() * 150.0, m.mag_nt.x);
        // lsb 0 on an axis: that axis is not quantised.
        assert_eq!(m.mag_nt.z, truth.mag_nt.z);
    }
    // Quantisation noise of a slowly moving input has std lsb / sqrt(12).
    let errs: Vec<f64> = (0..100_000)
        .map(|i| {
            let v = i as f64 * 1.2345e-4;
            model.measure(&TrueSensors { acc_m_s2: DVec3::splat(v), ..Default::default() }).acc_m_s2.x - v
        })
        .collect();
    let (_, sd) = mean_std(&errs);
    assert!((sd / (lsb / 12f64.sqrt()) - 1.0).abs() < 0.02, "quantisation std {sd}");
}

#[test]
fn saturation_clamps_flags_and_counts() {
    let p = profile("[gyroscope]\nrange_deg_s = [100, 200, 300]\n");
    let mut model = SensorModel::new(&p, 1, 100.0).unwrap();
    let inside = TrueSensors { gyr_rad_s: DVec3::new(99.0, -199.0, 299.0) * DEG, ..Default::default() };
    let m = model.measure(&inside);
    assert!(!m.saturated.any());
    assert_eq!(m.gyr_rad_s, inside.gyr_rad_s);
    let outside = TrueSensors { gyr_rad_s: DVec3::new(150.0, -250.0, 0.0) * DEG, ..Default::default() };
    for _ in 0..3 {
        let m = model.measure(&outside);
        assert_eq!(m.saturated.gyr, glam::BVec3::new(true, true, false));
        assert_eq!(m.gyr_rad_s, DVec3::new(100.0 * DEG, -200.0 * DEG, 0.0));
    }
    assert_eq!(model.saturation_counts().gyr, [3, 3, 0]);
    assert_eq!(model.saturation_counts().acc, [0, 0, 0]);
}

#[test]
fn hard_and_soft_iron_distort_the_field() {
    let p = profile(
        "[magnetometer]\nhard_iron_nt = [500, -300, 200]\n\
         soft_iron_matrix = [[1.1, 0.05, 0.0], [0.05, 0.9, 0.02], [0.0, 0.02, 1.0]]\n",
    );
    let mut model = SensorModel::new(&p, 1, 100.0).unwrap();
    let b = DVec3::new(20_000.0, -5_000.0, -15_000.0);
    let m = model.measure(&TrueSensors { mag_nt: b, ..Default::default() }).mag_nt;
    let want = DVec3::new(
        1.1 * b.x + 0.05 * b.y + 500.0,
        0.05 * b.x + 0.9 * b.y + 0.02 * b.z - 300.0,
        0.02 * b.y + 1.0 * b.z + 200.0,
    );
    assert!((m - want).abs().max_element() < 1e-9, "{m} vs {want}");
}

#[test]
fn seeded_signs_keep_magnitudes() {
    let p = profile("[gyroscope]\nbias_deg_s = 0.5\nsigns = \"seeded\"\n");
    let mut signs_seen = [[false; 2]; 3];
    for seed in 0..64 {
        let mut model = SensorModel::new(&p, seed, 100.0).unwrap();
        let g = model.measure(&TrueSensors::default()).gyr_rad_s;
        for (seen, v) in signs_seen.iter_mut().zip(g.to_array()) {
            assert_eq!(v.abs(), 0.5 * DEG);
            seen[usize::from(v > 0.0)] = true;
        }
    }
    assert!(signs_seen.iter().flatten().all(|s| *s), "both signs appear on every axis");
}
