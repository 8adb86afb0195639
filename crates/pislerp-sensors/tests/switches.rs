//! Switches and determinism: all off = truth bit for bit; same seed = same output; one term toggled
//! leaves the other terms' draws unchanged.

mod common;

use glam::DVec3;
use pislerp_sensors::config::DEFAULT_DRIFT_UPDATE_INTERVAL_S;
use pislerp_sensors::{
    ErrorTerm, NormalStream, ProfileSpec, SensorKind, SensorModel, Stream, TriadModel, TriadSpec,
    TrueSensors, stream_rng,
};
use rand::RngExt;

/// The slow-term update intervals the determinism and switch tests run at: the default (held
/// between updates) and 0 (every sample).
const INTERVALS_S: [f64; 2] = [DEFAULT_DRIFT_UPDATE_INTERVAL_S, 0.0];

/// [`everything_on`] with the slow terms updated every `interval_s`.
fn everything_on_at(kind: SensorKind, interval_s: f64) -> TriadSpec {
    TriadSpec { drift_update_interval_s: interval_s, ..everything_on(kind) }
}

/// A spec with every term on (values large enough to matter, small enough to stay in range), the
/// slow terms at the default update interval.
fn everything_on(kind: SensorKind) -> TriadSpec {
    let u = match kind {
        SensorKind::Gyroscope => 0.01,
        SensorKind::Accelerometer => 0.1,
        SensorKind::Magnetometer => 100.0,
    };
    TriadSpec {
        scale_factor: DVec3::new(0.001, -0.002, 0.003),
        misalignment_rad: DVec3::new(0.003, -0.002, 0.001),
        bias: DVec3::new(1.0, -2.0, 0.5) * u,
        noise_std: DVec3::splat(0.3 * u),
        turn_on_bias_std: DVec3::splat(u),
        bias_rw_per_sqrt_s: DVec3::splat(0.05 * u),
        bias_gm_std: DVec3::splat(0.2 * u),
        bias_gm_tau_s: DVec3::splat(5.0),
        drift_update_interval_s: DEFAULT_DRIFT_UPDATE_INTERVAL_S,
        lsb: DVec3::splat(0.01 * u),
        range: DVec3::splat(1e4 * u),
        signs: pislerp_sensors::SignMode::Seeded,
        hard_iron: if kind == SensorKind::Magnetometer {
            DVec3::new(300.0, -200.0, 100.0)
        } else {
            DVec3::ZERO
        },
        soft_iron: if kind == SensorKind::Magnetometer {
            glam::DMat3::from_cols_array(&[1.02, 0.01, -0.02, 0.01, 0.97, 0.015, -0.02, 0.015, 1.01])
        } else {
            glam::DMat3::IDENTITY
        },
    }
}

fn full_spec() -> ProfileSpec {
    full_spec_at(DEFAULT_DRIFT_UPDATE_INTERVAL_S)
}

fn full_spec_at(interval_s: f64) -> ProfileSpec {
    ProfileSpec {
        gyroscope: everything_on_at(SensorKind::Gyroscope, interval_s),
        accelerometer: everything_on_at(SensorKind::Accelerometer, interval_s),
        magnetometer: everything_on_at(SensorKind::Magnetometer, interval_s),
    }
}

/// Truth values that exercise signs of zero, subnormals, huge values, infinities and NaN.
fn awkward_truths() -> Vec<TrueSensors> {
    let specials = [
        0.0,
        -0.0,
        f64::MIN_POSITIVE / 4.0,
        -1e300,
        1e-300,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NAN,
        -f64::NAN,
        1.0 / 3.0,
    ];
    let mut rng = stream_rng(99, SensorKind::Gyroscope, Stream::Signs);
    let mut out = Vec::new();
    for i in 0..2000 {
        let pick = |r: &mut rand_chacha::ChaCha8Rng| {
            if i % 3 == 0 { specials[r.random_range(0..specials.len())] } else { r.random_range(-1e5..1e5) }
        };
        out.push(TrueSensors {
            gyr_rad_s: DVec3::new(pick(&mut rng), pick(&mut rng), pick(&mut rng)),
            acc_m_s2: DVec3::new(pick(&mut rng), pick(&mut rng), pick(&mut rng)),
            mag_nt: DVec3::new(pick(&mut rng), pick(&mut rng), pick(&mut rng)),
        });
    }
    out
}

/// First sample of `paper-table1`, seed 2013, 60 Hz, static truth: gyr x, acc z, mag y.
const PINNED: [f64; 3] = [-0.0005941569053050074, -9.52102805763758, -5322.167112982354];

fn bits(v: DVec3) -> [u64; 3] {
    v.to_array().map(f64::to_bits)
}

#[test]
fn all_off_gives_the_truth_bit_for_bit() {
    let mut ideal = SensorModel::from_builtin("ideal", 1234, 60.0).unwrap();
    let mut all_terms_removed = {
        let mut spec = full_spec();
        for term in ErrorTerm::ALL {
            spec.gyroscope = spec.gyroscope.without(term);
            spec.accelerometer = spec.accelerometer.without(term);
            spec.magnetometer = spec.magnetometer.without(term);
        }
        SensorModel::from_spec(&spec, 1234, 60.0).unwrap()
    };
    for truth in awkward_truths() {
        for model in [&mut ideal, &mut all_terms_removed] {
            let m = model.measure(&truth);
            assert_eq!(bits(m.gyr_rad_s), bits(truth.gyr_rad_s));
            assert_eq!(bits(m.acc_m_s2), bits(truth.acc_m_s2));
            assert_eq!(bits(m.mag_nt), bits(truth.mag_nt));
            assert!(!m.saturated.any());
        }
    }
}

fn outputs(model: &mut SensorModel, n: usize, awkward: bool) -> Vec<[u64; 9]> {
    let truths = if awkward { awkward_truths() } else { vec![common::static_truth()] };
    (0..n)
        .map(|i| {
            let m = model.measure(&truths[i % truths.len()]);
            let mut out = [0u64; 9];
            out[..3].copy_from_slice(&bits(m.gyr_rad_s));
            out[3..6].copy_from_slice(&bits(m.acc_m_s2));
            out[6..].copy_from_slice(&bits(m.mag_nt));
            out
        })
        .collect()
}

#[test]
fn same_seed_same_output_different_seed_different_output() {
    for interval_s in INTERVALS_S {
        same_seed_same_output_at(interval_s);
    }
}

fn same_seed_same_output_at(interval_s: f64) {
    let spec = full_spec_at(interval_s);
    let a = outputs(&mut SensorModel::from_spec(&spec, 7, 100.0).unwrap(), 5000, true);
    let b = outputs(&mut SensorModel::from_spec(&spec, 7, 100.0).unwrap(), 5000, true);
    assert_eq!(a, b);
    let a = outputs(&mut SensorModel::from_spec(&spec, 7, 100.0).unwrap(), 5000, false);
    let c = outputs(&mut SensorModel::from_spec(&spec, 8, 100.0).unwrap(), 5000, false);
    // Different seed: essentially every finite sample differs.
    let differing = a.iter().zip(&c).filter(|(x, y)| x != y).count();
    assert_eq!(differing, 5000);
    // Same through the TOML route.
    let mut p = pislerp_sensors::builtin_profile("consumer-mems").unwrap();
    p.drift_update_interval_s = Some(interval_s);
    let d = outputs(&mut SensorModel::new(&p, 3, 60.0).unwrap(), 2000, true);
    let e = outputs(&mut SensorModel::new(&p, 3, 60.0).unwrap(), 2000, true);
    assert_eq!(d, e);
}

#[test]
fn known_output_is_stable() {
    // Pins the stream derivation and the model: a change here changes every simulated data set.
    let mut model = SensorModel::from_builtin("paper-table1", 2013, 60.0).unwrap();
    let m = model.measure(&common::static_truth());
    let got = [m.gyr_rad_s.x, m.acc_m_s2.z, m.mag_nt.y];
    let want: [f64; 3] = PINNED;
    // Values are checked against the model's own formula with the first white-noise draws.
    let w = NormalStream::new(2013, SensorKind::Gyroscope, Stream::WhiteNoise).next_normal();
    let k = 1.0 + 0.001;
    let expected_gx = k * 0.0 + 1.221e-4_f64.to_radians() + 1.657e-2_f64.to_radians() * w;
    assert!((got[0] - expected_gx).abs() < 1e-15, "{} vs {}", got[0], expected_gx);
    assert_eq!(want.map(f64::to_bits), got.map(f64::to_bits), "got {got:?}");
}

/// Runs a triad with `spec` at zero input and returns the outputs.
fn triad_outputs(spec: &TriadSpec, kind: SensorKind, n: usize) -> Vec<DVec3> {
    let mut t = TriadModel::new(spec, kind, 42, 100.0).unwrap();
    (0..n).map(|_| t.measure(DVec3::ZERO).0).collect()
}

#[test]
fn toggling_one_term_leaves_the_other_draws_unchanged() {
    // Zero input and no quantisation or saturation: the output is the sum of the terms' contributions,
    // so full - full_without(X) must equal X's contribution alone, sample by sample. If X shared a
    // stream with another term, the other term's draws would shift and the difference would not match.
    let random_terms =
        [ErrorTerm::WhiteNoise, ErrorTerm::BiasRandomWalk, ErrorTerm::GaussMarkov, ErrorTerm::TurnOnBias];
    let kinds = [SensorKind::Gyroscope, SensorKind::Accelerometer, SensorKind::Magnetometer];
    for (kind, interval_s) in kinds.into_iter().flat_map(|k| INTERVALS_S.map(|i| (k, i))) {
        let base = everything_on_at(kind, interval_s)
            .without(ErrorTerm::Quantisation)
            .without(ErrorTerm::Saturation)
            .without(ErrorTerm::HardIron);
        let full = triad_outputs(&base, kind, 3000);
        for x in random_terms {
            let without = triad_outputs(&base.clone().without(x), kind, 3000);
            let mut alone =
                TriadSpec { signs: base.signs, drift_update_interval_s: interval_s, ..TriadSpec::default() };
            alone = match x {
                ErrorTerm::WhiteNoise => TriadSpec { noise_std: base.noise_std, ..alone },
                ErrorTerm::BiasRandomWalk => {
                    TriadSpec { bias_rw_per_sqrt_s: base.bias_rw_per_sqrt_s, ..alone }
                }
                ErrorTerm::GaussMarkov => {
                    TriadSpec { bias_gm_std: base.bias_gm_std, bias_gm_tau_s: base.bias_gm_tau_s, ..alone }
                }
                _ => TriadSpec { turn_on_bias_std: base.turn_on_bias_std, ..alone },
            };
            let contribution = triad_outputs(&alone, kind, 3000);
            let scale = full.iter().map(|v| v.abs().max_element()).fold(0.0, f64::max);
            for i in 0..full.len() {
                let diff = full[i] - without[i] - contribution[i];
                assert!(
                    diff.abs().max_element() <= 1e-13 * scale,
                    "{kind:?} {x:?} interval {interval_s} s, sample {i}: {diff}"
                );
            }
        }
    }
}

#[test]
fn toggling_deterministic_terms_keeps_the_drifting_bias_bit_for_bit() {
    // The random-walk + Gauss-Markov state sequence must not depend on any other term.
    for interval_s in INTERVALS_S {
        drifting_bias_ignores_deterministic_terms_at(interval_s);
    }
}

fn drifting_bias_ignores_deterministic_terms_at(interval_s: f64) {
    let base = everything_on_at(SensorKind::Magnetometer, interval_s);
    let reference: Vec<[u64; 3]> = {
        let mut t = TriadModel::new(&base, SensorKind::Magnetometer, 5, 50.0).unwrap();
        (0..2000)
            .map(|i| {
                t.measure(DVec3::splat(i as f64));
                bits(t.drifting_bias())
            })
            .collect()
    };
    for term in ErrorTerm::ALL {
        if matches!(term, ErrorTerm::BiasRandomWalk | ErrorTerm::GaussMarkov) {
            continue;
        }
        let mut t = TriadModel::new(&base.clone().without(term), SensorKind::Magnetometer, 5, 50.0).unwrap();
        let seq: Vec<[u64; 3]> = (0..2000)
            .map(|i| {
                t.measure(DVec3::splat(i as f64));
                bits(t.drifting_bias())
            })
            .collect();
        assert_eq!(seq, reference, "{term:?} changed the bias draws");
    }
}

#[test]
fn sensors_do_not_share_draws() {
    // Switching the gyroscope off leaves the accelerometer's and magnetometer's outputs unchanged.
    let spec = full_spec();
    let mut no_gyro = spec.clone();
    no_gyro.gyroscope = TriadSpec::default();
    let mut a = SensorModel::from_spec(&spec, 11, 100.0).unwrap();
    let mut b = SensorModel::from_spec(&no_gyro, 11, 100.0).unwrap();
    for truth in awkward_truths() {
        let (x, y) = (a.measure(&truth), b.measure(&truth));
        assert_eq!(bits(x.acc_m_s2), bits(y.acc_m_s2));
        assert_eq!(bits(x.mag_nt), bits(y.mag_nt));
    }
}

#[test]
fn non_finite_input_does_not_poison_later_samples() {
    let mut a = SensorModel::from_spec(&full_spec(), 3, 100.0).unwrap();
    let mut b = SensorModel::from_spec(&full_spec(), 3, 100.0).unwrap();
    let good = common::static_truth();
    // One infinite axis: the affine map spreads it as +-inf over the axes it couples (several
    // infinite axes could meet as inf - inf = NaN, which is passed through unflagged).
    let bad = TrueSensors {
        gyr_rad_s: DVec3::NAN,
        acc_m_s2: DVec3::new(f64::INFINITY, 0.0, 0.0),
        mag_nt: DVec3::new(f64::NEG_INFINITY, 0.0, 0.0),
    };
    for i in 0..1000 {
        let (x, y) = if i % 7 == 3 {
            let y = b.measure(&bad);
            assert!(y.gyr_rad_s.is_nan_mask().all());
            // Saturation clamps infinities to the range and flags them.
            assert!(y.saturated.acc.x && y.acc_m_s2.x == 1e3);
            assert!(y.saturated.mag.all() && y.mag_nt.is_finite());
            (a.measure(&good), None)
        } else {
            (a.measure(&good), Some(b.measure(&good)))
        };
        if let Some(y) = y {
            assert_eq!(bits(x.gyr_rad_s), bits(y.gyr_rad_s));
            assert!(x.acc_m_s2.is_finite() && y.acc_m_s2.is_finite());
        }
    }
}

/// The standard-normal draws behind one random term of one sensor, recovered from the outputs of a
/// model with only that term on (zero input); the slow terms at update interval `interval_s`, read
/// at their update instants (every `M`-th sample).
fn term_draws(kind: SensorKind, term: ErrorTerm, n: usize, interval_s: f64) -> Vec<f64> {
    let (rate, sigma, tau) = (100.0, 0.5, 2.0);
    let spec = match term {
        ErrorTerm::WhiteNoise => TriadSpec { noise_std: DVec3::splat(sigma), ..TriadSpec::default() },
        ErrorTerm::BiasRandomWalk => {
            TriadSpec { bias_rw_per_sqrt_s: DVec3::splat(sigma), ..TriadSpec::default() }
        }
        _ => TriadSpec {
            bias_gm_std: DVec3::splat(sigma),
            bias_gm_tau_s: DVec3::splat(tau),
            ..TriadSpec::default()
        },
    };
    let spec = TriadSpec { drift_update_interval_s: interval_s, ..spec };
    let mut t = TriadModel::new(&spec, kind, 2718, rate).unwrap();
    let every = if term == ErrorTerm::WhiteNoise { 1 } else { t.drift_update_samples() as usize };
    let dt = every as f64 / rate;
    let y: Vec<f64> = (0..=n * every).map(|_| t.measure(DVec3::ZERO).0.x).step_by(every).collect();
    match term {
        ErrorTerm::WhiteNoise => y[..n].iter().map(|v| v / sigma).collect(),
        ErrorTerm::BiasRandomWalk => y.windows(2).map(|w| (w[1] - w[0]) / (sigma * dt.sqrt())).collect(),
        _ => {
            let phi = (-dt / tau).exp();
            y.windows(2).map(|w| (w[1] - phi * w[0]) / (sigma * (1.0 - phi * phi).sqrt())).collect()
        }
    }
}

#[test]
fn terms_and_sensors_draw_uncorrelated_sequences() {
    // A stream shared by two terms (or two sensors) would make their draws equal, correlation 1.
    for interval_s in INTERVALS_S {
        uncorrelated_draws_at(interval_s);
    }
}

fn uncorrelated_draws_at(interval_s: f64) {
    let n = 50_000;
    let mut all = Vec::new();
    for kind in [SensorKind::Gyroscope, SensorKind::Accelerometer, SensorKind::Magnetometer] {
        for term in [ErrorTerm::WhiteNoise, ErrorTerm::BiasRandomWalk, ErrorTerm::GaussMarkov] {
            all.push(((kind, term), term_draws(kind, term, n, interval_s)));
        }
    }
    // Checked at lags -1, 0, 1: the Gauss-Markov term spends its first draws on the initial state, so a
    // shared stream would show up one sample apart.
    let bound = 5.0 / ((n - 1) as f64).sqrt();
    for i in 0..all.len() {
        let (_, si) = common::mean_std(&all[i].1);
        assert!((si - 1.0).abs() < 0.03, "{:?}: draws have std {si}", all[i].0);
        for j in i + 1..all.len() {
            for lag in [-1i64, 0, 1] {
                let (a, b) = match lag {
                    -1 => (&all[i].1[1..], &all[j].1[..n - 1]),
                    0 => (&all[i].1[..], &all[j].1[..]),
                    _ => (&all[i].1[..n - 1], &all[j].1[1..]),
                };
                let (ma, sa) = common::mean_std(a);
                let (mb, sb) = common::mean_std(b);
                let cov: f64 =
                    a.iter().zip(b).map(|(x, y)| (x - ma) * (y - mb)).sum::<f64>() / a.len() as f64;
                let r = cov / (sa * sb);
                assert!(r.abs() < bound, "{:?} and {:?} correlate at lag {lag}: {r}", all[i].0, all[j].0);
            }
        }
    }
}

/// The bench's every-term profile (a copy of `EVERY_TERM` in
/// `benches/benches/common/sensors_profile.rs` as of commit f437f3a; the pins below belong to this
/// text, not to the bench file, so editing the bench does not move them).
const EVERY_TERM: &str = r#"
[gyroscope]
scale_factor_percent = [1.0, -0.5, 0.8]
misalignment_deg = [0.5, -0.3, 0.2]
bias_deg_s = 0.1
noise_density_deg_s_sqrt_hz = 0.015
turn_on_bias_std_deg_s = 1.0
bias_rw_deg_s_sqrt_s = 1e-4
bias_gm_std_deg_s = 0.005
bias_gm_tau_s = 100.0
lsb_deg_s = 0.0305
range_deg_s = 1000.0
signs = "seeded"
[accelerometer]
scale_factor_percent = 0.5
misalignment_deg = 1.0
bias_m_s2 = 0.05
noise_density_m_s2_sqrt_hz = 2.2555e-3
turn_on_bias_std_m_s2 = 0.08
bias_rw_m_s2_sqrt_s = 1e-4
bias_gm_std_m_s2 = 4.9e-3
bias_gm_tau_s = 100.0
lsb_m_s2 = 2.394e-3
range_m_s2 = 78.4532
signs = "seeded"
[magnetometer]
scale_factor_percent = 1.0
misalignment_deg = 1.0
bias_nt = 125.0
noise_std_nt = 300.0
turn_on_bias_std_nt = 500.0
bias_rw_nt_sqrt_s = 1.0
bias_gm_std_nt = 50.0
bias_gm_tau_s = 30.0
lsb_nt = 150.0
range_nt = 4.9e6
hard_iron_nt = [800.0, -400.0, 250.0]
soft_iron_matrix = [[1.02, 0.01, -0.02], [0.01, 0.97, 0.015], [-0.02, 0.015, 1.01]]
signs = "seeded"
"#;

/// FNV-1a over the output bits of `n` samples of a varying truth.
fn output_hash(model: &mut SensorModel, n: usize) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for i in 0..n {
        let t = i as f64 * 1e-3;
        let truth = TrueSensors {
            gyr_rad_s: DVec3::new(t.sin(), (2.0 * t).cos(), 0.1),
            acc_m_s2: DVec3::new(0.1 * t.cos(), 0.2, -9.8),
            mag_nt: DVec3::new(18_000.0 * t.cos(), -6_000.0, -12_000.0 * t.sin()),
        };
        let m = model.measure(&truth);
        for x in [m.gyr_rad_s, m.acc_m_s2, m.mag_nt].iter().flat_map(|v| v.to_array()) {
            h = (h ^ x.to_bits()).wrapping_mul(0x0000_0100_0000_01b3);
        }
    }
    h
}

#[test]
fn interval_zero_is_the_sample_by_sample_model_bit_for_bit() {
    // Hashes of 20 000 samples taken with the crate before the slow terms could be held (commit
    // f437f3a, where they were updated every sample): interval 0 must reproduce them exactly.
    let pins: [(&str, u64, f64, u64); 12] = [
        ("every", 1, 60.0, 0x4334_c71a_52e6_67a4),
        ("every", 1, 100.0, 0xd815_39e4_fac0_e635),
        ("every", 42, 60.0, 0x5070_4146_0cd2_0120),
        ("every", 42, 100.0, 0x4fd7_a8b1_209d_ea3b),
        ("every", 2013, 60.0, 0xbb4a_2837_adb2_e394),
        ("every", 2013, 100.0, 0x22ce_923b_90ff_3e8a),
        ("consumer-mems", 1, 60.0, 0xc318_0506_49dd_ce49),
        ("consumer-mems", 1, 100.0, 0x0ca8_b638_1fb4_64b7),
        ("consumer-mems", 42, 60.0, 0x4475_14ae_2070_47fe),
        ("consumer-mems", 42, 100.0, 0xbd6b_b66d_b573_918e),
        ("consumer-mems", 2013, 60.0, 0xc3b8_a4a3_b3cd_c610),
        ("consumer-mems", 2013, 100.0, 0xc493_c984_ee8c_6be3),
    ];
    for (name, seed, rate, want) in pins {
        let mut p = if name == "every" {
            common::profile(EVERY_TERM)
        } else {
            pislerp_sensors::builtin_profile(name).unwrap()
        };
        p.drift_update_interval_s = Some(0.0);
        let got = output_hash(&mut SensorModel::new(&p, seed, rate).unwrap(), 20_000);
        assert_eq!(got, want, "{name} seed {seed} at {rate} Hz: {got:#018x}");
        // The default interval holds the slow terms, so the output differs.
        p.drift_update_interval_s = None;
        assert_ne!(output_hash(&mut SensorModel::new(&p, seed, rate).unwrap(), 20_000), want);
    }
}

#[test]
fn the_interval_changes_nothing_without_slow_terms() {
    // paper-table1 (the paper experiment and `configs/stationary-table1.toml`) has neither a random
    // walk nor a Gauss-Markov term: any interval gives the same output bit for bit.
    let base = pislerp_sensors::builtin_profile("paper-table1").unwrap();
    let reference = output_hash(&mut SensorModel::new(&base, 2013, 60.0).unwrap(), 20_000);
    for interval_s in [0.0, DEFAULT_DRIFT_UPDATE_INTERVAL_S, 0.05, 7.0, 1e300] {
        let p = pislerp_sensors::SensorProfile { drift_update_interval_s: Some(interval_s), ..base.clone() };
        assert_eq!(output_hash(&mut SensorModel::new(&p, 2013, 60.0).unwrap(), 20_000), reference);
    }
}

#[test]
fn an_interval_below_one_and_a_half_samples_is_every_sample() {
    // M = max(1, round(interval * rate)): at 100 Hz, 0.004 s (0.4 samples) and 0.0149 s (1.49
    // samples) are every sample, exactly as 0; 0.0151 s (1.51) is every 2 samples, 0.1 s every 10.
    let rate = 100.0;
    let reference = {
        let p = full_spec_at(0.0);
        outputs(&mut SensorModel::from_spec(&p, 5, rate).unwrap(), 3000, true)
    };
    for (interval_s, every) in [(0.0, 1), (0.004, 1), (0.0149, 1), (0.0151, 2), (0.1, 10), (1e300, u64::MAX)]
    {
        let spec = full_spec_at(interval_s);
        let mut model = SensorModel::from_spec(&spec, 5, rate).unwrap();
        for kind in [SensorKind::Gyroscope, SensorKind::Accelerometer, SensorKind::Magnetometer] {
            assert_eq!(model.triad(kind).drift_update_samples(), every, "{interval_s} s");
        }
        let got = outputs(&mut model, 3000, true);
        assert_eq!(got == reference, every == 1, "{interval_s} s");
    }
}

#[test]
fn held_slow_terms_change_only_at_update_instants() {
    // Default interval at 60 Hz: M = 6. The drifting bias is constant over each run of 6 samples,
    // changes at every multiple of 6 (on every axis, almost surely) and nowhere else.
    let mut t =
        TriadModel::new(&everything_on(SensorKind::Gyroscope), SensorKind::Gyroscope, 9, 60.0).unwrap();
    assert_eq!(t.drift_update_samples(), 6);
    let mut bias = Vec::new();
    for _ in 0..600 {
        bias.push(t.drifting_bias());
        t.measure(DVec3::ZERO);
    }
    for k in 1..bias.len() {
        if k % 6 == 0 {
            assert!(bias[k].cmpne(bias[k - 1]).all(), "no update at sample {k}");
        } else {
            assert_eq!(bits(bias[k]), bits(bias[k - 1]), "changed between updates at sample {k}");
        }
    }
}

#[test]
fn held_output_is_stable() {
    // Pins the held path (intervals 0.1 s = default, 0.02, 0.55 and 3 s at 60, 100 and 333 Hz: M =
    // 6, 10, 33; 1, 2, 7; 33, 55, 183; 180, 300, 999) so that speed work on it keeps every value:
    // hashes of 50 000 samples of the bench profile and the magnetometer's drifting bias.
    let pins: [(&str, [u64; 3]); 4] = [
        ("0.1", [0x0457_ec79_1ec6_b12f, 0x0326_c6a8_2a9e_7bae, 0x615e_4c8e_d2f4_ff27]),
        ("0.02", [0x3911_bbfd_2c79_4873, 0xaeb4_5e90_e388_0052, 0xfcb4_7599_9ae4_0cde]),
        ("0.55", [0xd9fe_6c95_b081_04d1, 0x06af_1226_f5e0_8378, 0x322a_858b_0a43_cb43]),
        ("3", [0x77de_092f_08d2_167b, 0xdc6c_52ff_3500_9245, 0x6587_d478_0db5_9837]),
    ];
    for (interval, want) in pins {
        let prof = common::profile(&format!("drift_update_interval_s = {interval}\n{EVERY_TERM}"));
        for (rate, want) in [60.0, 100.0, 333.0].into_iter().zip(want) {
            let mut m = SensorModel::new(&prof, 7, rate).unwrap();
            let mut h: u64 = 0xcbf2_9ce4_8422_2325;
            for i in 0..50_000 {
                let t = i as f64 * 1e-3;
                let truth = TrueSensors {
                    gyr_rad_s: DVec3::new(t.sin(), 0.1, 0.0),
                    acc_m_s2: DVec3::new(0.0, 0.1, -9.8),
                    mag_nt: DVec3::new(18e3, -6e3 * t.cos(), -1.2e4),
                };
                let o = m.measure(&truth);
                let drift = m.triad(SensorKind::Magnetometer).drifting_bias();
                for x in [o.gyr_rad_s, o.acc_m_s2, o.mag_nt, drift].iter().flat_map(|v| v.to_array()) {
                    h = (h ^ x.to_bits()).wrapping_mul(0x0000_0100_0000_01b3);
                }
            }
            assert_eq!(h, want, "interval {interval} s at {rate} Hz: {h:#018x}");
        }
    }
}
