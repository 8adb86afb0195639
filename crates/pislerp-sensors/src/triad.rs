//! One sensor triad's error model, sample by sample.
//!
//! For true vector `v` (body axes) a sample is, in this order:
//!
//! 1. magnetometer only, the vehicle's distortion: `v' = S v + h` (soft-iron matrix S, hard-iron
//!    offset h; e.g. Gebre-Egziabher et al., "Calibration of strapdown magnetometers in magnetic field
//!    domain", J. Aerospace Eng. 19(2), 2006, eq. 5);
//! 2. the paper's model (section 6.1, eqs. 30-32): `T K v' + b`, with T the misalignment matrix
//!    ([`crate::misalignment`]), K = I + diag(e) the scale factor and b the constant bias; the
//!    turn-on bias (drawn once per run, N(0, sigma_to^2) per axis) is added to b;
//! 3. the time-varying bias: random walk `r` and first-order Gauss-Markov `g`;
//! 4. white noise `n ~ N(0, sigma^2)` per axis;
//! 5. quantisation to the LSB, `q = lsb * round(y / lsb)` (to nearest, ties to even; computed as
//!    `round(y * (1/lsb)) * lsb`, which can differ from `y / lsb` only on exact half-LSB ties);
//! 6. saturation: clamped to `[-range, range]`, the event flagged. Quantising first keeps the clamped
//!    output exactly at the range.
//!
//! The constant parts are folded into one affine map at build time, `A = T K S`,
//! `c = T K h + b + b_to`, so a sample costs one matrix-vector product plus the random terms.
//!
//! **Bias processes** (discrete exact forms, dt = 1 / rate; the value used for sample k is the state
//! before the update):
//!
//! - random walk: `r_0 = 0`, `r_{k+1} = r_k + K sqrt(dt) w_k` (rate random walk; Allan deviation
//!   `K sqrt(tau / 3)`, IEEE Std 952-1997, annex C);
//! - Gauss-Markov: `g_0 ~ N(0, sigma_gm^2)` (started stationary), `g_{k+1} = phi g_k +
//!   sigma_gm sqrt(1 - phi^2) w_k` with `phi = exp(-dt / tau)` (the exact discretisation of
//!   `dg/dt = -g / tau + w`, so the variance stays `sigma_gm^2` at any rate). Its Allan deviation
//!   peaks at `tau_A ~ 1.89 tau` with value `~ 0.62 sigma_gm` (see [`crate::allan`]).
//!
//! **Update interval of the slow terms** (`drift_update_interval_s`, default 0.1 s; see
//! [`crate::config::SensorProfile::drift_update_interval_s`]). The two bias processes are slow
//! (correlation times of tens of seconds and more, random-walk steps four orders of magnitude
//! below the white noise), but drawing their 6 normals per triad and sample was two thirds of a
//! full sample's draws. They are therefore propagated every `M = max(1, round(interval * rate))`
//! samples (nearest whole sample, halves away from zero; below 1.5 samples, including 0, `M = 1`)
//! with the exact discretisation for `D = M dt`, and held (zero-order hold) in between: sample
//! `k` uses `r_j`, `g_j` with `j = floor(k / M)`, where
//!
//! - `r_{j+1} = r_j + K sqrt(D) w_j` (exact at the update instants: the increment of a Wiener
//!   process over `D`);
//! - `g_{j+1} = phi_D g_j + sigma_gm sqrt(1 - phi_D^2) w_j`, `phi_D = exp(-D / tau)` (exact at the
//!   update instants: stationary variance `sigma_gm^2`, autocorrelation `phi_D^n` at lag `n D`).
//!
//! One update takes 3 draws per term from the term's own stream (the Gauss-Markov's first 3 still
//! start it stationary), so the streams stay independent. With `M = 1` the code path and every
//! value are those of the sample-by-sample model above, bit for bit (pinned by a test). With
//! `M > 1` a sample adds the held sum `r_j + g_j` in one addition, `y = ((A v + c) + (r_j + g_j)) +
//! sigma n_k`. What the hold changes, averaged over the update phase (as the overlapping Allan
//! deviation averages): nothing in the random walk's second moments (a lag `l` spans `l / M`
//! updates on average, `E[(r_{k+l} - r_k)^2] = K^2 l dt` as before, so its Allan deviation is
//! unchanged at every tau); the Gauss-Markov's correlation becomes the straight-line
//! interpolation of `exp(-l dt / tau)` between multiples of `M`, which lowers its Allan deviation
//! at `tau < D` by about `(D - dt) / (4 tau)` (relative; 2e-4 for a 100 s correlation time) and
//! leaves it unchanged at multiples of `D`. Sample by sample the bias moves in steps of
//! `K sqrt(D)` every `M` samples instead of `K sqrt(dt)` every sample, and its spectrum above
//! `1 / (2 D)` differs (the hold's images); there the white noise is larger by orders of magnitude
//! for every built-in profile (numbers in the crate README, from `tools/held_drift_allan.py`).
//!
//! **Drawing ahead.** The random terms are computed [`BLOCK_SAMPLES`] (64) samples at a time (64
//! measured a little faster than 32 or 128): first every term's stream reads its ChaCha8 words
//! ahead, back to back ([`NormalStream::top_up`]), then each fills its term's block with standard
//! normals in one tight loop ([`NormalStream::fill`]), and the recursions above turn the block into
//! the term's values in place (the state in registers; each normal is read before its slot is
//! overwritten), so no scratch array is needed. Each sample then adds one stored value per term.
//! The values are exactly those of a sample-by-sample computation (the
//! recursions are evaluated in the same order; the draws are one fixed sequence per stream), so the
//! block length is invisible in the output; the drifting bias ([`TriadModel::drifting_bias`]) reads
//! the block too. Per sample: `y = ((A v + c) + r_k) + g_k) + sigma n_k`, then quantise, saturate.
//! With `M > 1` the white noise is drawn ahead in the same way, and the block's few updates of
//! the held slow terms are computed with it (their draws in one `fill` per term); a sample counts
//! down to the next update and then takes the next held value.
//!
//! **Switches.** Every term whose parameters are all zero (or, for S and the range, identity and
//! infinite) is skipped entirely, not computed with zeros: with every term off the output is the
//! input bit for bit, including `-0.0`, infinities and NaN (a product `0 * inf` or a sum
//! `-0.0 + 0.0` would otherwise change them).
//!
//! **Non-finite input.** A NaN or infinite true value gives a NaN or infinite output on that sample
//! (saturation, when on, clamps infinities to the range and flags them; NaN is not flagged) and
//! never disturbs the random terms: the bias states evolve independently of the input.

use glam::{BVec3, DMat3, DVec3};
use rand_chacha::rand_core::Rng;

use crate::config::SignMode;
use crate::error::ConfigError;
use crate::misalignment::misalignment_matrix;
use crate::spec::{SensorKind, TriadSpec};
use crate::streams::{NormalStream, Stream, stream_rng};

/// Samples drawn ahead per random term: each term fills a block of this many values in one tight
/// loop (ziggurat and ChaCha words), and the samples then read them. A block boundary changes no
/// value: each stream's draws are one sequence however they are grouped.
pub const BLOCK_SAMPLES: usize = 64;

/// A drawn-ahead block of one term: sample k's `(x, y, z)` at `3k..3k + 3`. The stream's normals
/// are drawn straight into it and turned into the term's values in place.
type Block = [f64; 3 * BLOCK_SAMPLES];

/// Sample `k` (< [`BLOCK_SAMPLES`]) of a block.
#[inline(always)]
fn at(block: &Block, k: usize) -> DVec3 {
    DVec3::new(block[3 * k], block[3 * k + 1], block[3 * k + 2])
}

/// White noise: the standard normals `w_k` drawn ahead; a sample adds `std * w_k`.
#[derive(Clone, Debug)]
struct WhiteNoise {
    draws: NormalStream,
    std: [f64; 3],
    block: Block,
}

/// Random walk: `block[k]` is the state used by sample k of the block; `state` is the one after.
#[derive(Clone, Debug)]
struct RandomWalk {
    draws: NormalStream,
    step_std: [f64; 3],
    state: [f64; 3],
    block: Block,
}

/// Gauss-Markov bias: `block[k]` is the state used by sample k of the block; `state` the one after.
#[derive(Clone, Debug)]
struct GaussMarkov {
    draws: NormalStream,
    phi: [f64; 3],
    drive_std: [f64; 3],
    state: [f64; 3],
    block: Block,
}

#[derive(Clone, Debug)]
struct Quantiser {
    lsb: [f64; 3],
    inv_lsb: [f64; 3],
}

/// The simulator of one triad (gyroscope, accelerometer or magnetometer). Built from a checked
/// [`TriadSpec`]; [`TriadModel::measure`] never fails.
#[derive(Clone, Debug)]
pub struct TriadModel {
    kind: SensorKind,
    linear: Option<DMat3>,
    offset: Option<DVec3>,
    white: Option<WhiteNoise>,
    random_walk: Option<RandomWalk>,
    gauss_markov: Option<GaussMarkov>,
    quantiser: Option<Quantiser>,
    range: Option<DVec3>,
    saturated_samples: [u64; 3],
    /// Index of the next sample in the drawn-ahead blocks; `BLOCK_SAMPLES` = draw the next block.
    next_in_block: usize,
    /// Samples per update of the random walk and Gauss-Markov (`M >= 1`; 1 = every sample).
    drift_every: u64,
    /// Samples, from the next one on, that still use the current random-walk and Gauss-Markov
    /// states before the next update (`1..=M`; only counted when `M > 1`).
    drift_left: u64,
    /// When `M > 1` and a slow term is on: the held `r + g` that samples add (`None` otherwise).
    held_drift: Option<DVec3>,
    /// When `M > 1`: the held sums after each update that falls in the current block, in order
    /// (at most [`MAX_UPDATES_PER_BLOCK`]), computed when the block is drawn.
    held_next: [DVec3; MAX_UPDATES_PER_BLOCK],
    /// Index in `held_next` of the next update.
    held_at: usize,
}

/// Updates of the held slow terms in one block when `M >= 2`: at most `BLOCK_SAMPLES / 2`.
const MAX_UPDATES_PER_BLOCK: usize = BLOCK_SAMPLES / 2;

/// The held sum of the slow terms that are on (`None` when neither is).
fn held_sum(r: Option<DVec3>, g: Option<DVec3>) -> Option<DVec3> {
    match (r, g) {
        (Some(r), Some(g)) => Some(r + g),
        (r, g) => r.or(g),
    }
}

/// Samples per update of the slow bias terms for an interval of `interval_s` at `sample_rate_hz`:
/// `max(1, round(interval_s * sample_rate_hz))` (nearest, halves away from zero; below 1.5 samples,
/// including 0, = every sample; saturates at `u64::MAX` = one update in practice never).
pub fn drift_update_samples(interval_s: f64, sample_rate_hz: f64) -> u64 {
    // `as` saturates (and maps NaN to 0, which the checks upstream exclude).
    ((interval_s * sample_rate_hz).round() as u64).max(1)
}

/// `f64::round_ties_even`, bit for bit, branch-free and without a call into the C library.
///
/// On the baseline x86-64 target (no SSE4.1) the `round*` methods are library calls; a
/// data-dependent branch would mispredict half the time on noisy samples. Adding and subtracting
/// 2^52 makes the FPU round `|v|` to an integer in the default round-to-nearest-even mode (exact for
/// `|v| < 2^52`; larger values are integers already and are returned as they are, as are infinities
/// and NaN); the sign is put back afterwards, so `-0.3` gives `-0.0` like `round_ties_even`.
///
/// The quantiser uses its pieces through [`quantise`] ([`round_abs_below_2_52`] and the same test);
/// this whole form is what the unit test compares with `f64::round_ties_even`.
#[cfg(test)]
pub(crate) fn round_ties_even(v: f64) -> f64 {
    let a = v.abs();
    // NaN fails the comparison and comes back as |v| with its sign restored: the same bits.
    let r = if a < TWO_52 { round_abs_below_2_52(a) } else { a };
    r.copysign(v)
}

/// 2^52: from here on every f64 is an integer.
const TWO_52: f64 = 4_503_599_627_370_496.0;

/// `a >= 0` rounded to an integer, ties to even, for `a < 2^52`: `(a + 2^52) - 2^52` (the sum is
/// rounded by the FPU in the default round-to-nearest-even mode; both steps are exact otherwise).
#[inline(always)]
fn round_abs_below_2_52(a: f64) -> f64 {
    (a + TWO_52) - TWO_52
}

/// One axis of the quantiser: `lsb * round(v / lsb)`, with `inv = 1 / lsb`, or `inv = +inf` for an
/// axis that is not quantised (`lsb = 0`), which returns `v`: `v * inf` is infinite or NaN and fails
/// the range test. When `|v / lsb| >= 2^52` the step is below the resolution of `v` itself and `v` is
/// returned unchanged (this also keeps a tiny LSB from overflowing `v / lsb` to infinity); NaN and
/// infinities are returned unchanged. One comparison selects between two values computed without
/// branches: `round_ties_even` written out, its own test being the same comparison (so the
/// rounding is done unconditionally and only the final select remains; same bits as
/// `round_ties_even(v * inv) * lsb` wherever that is selected).
#[inline(always)]
fn quantise(v: f64, lsb: f64, inv: f64) -> f64 {
    let scaled = v * inv;
    let a = scaled.abs();
    let q = round_abs_below_2_52(a).copysign(scaled) * lsb;
    if a < TWO_52 { q } else { v }
}

/// One axis of saturation: `v` clamped to `[-r, r]` (r > 0, possibly infinite) and whether it was
/// clamped. Written as two selects that compile to `min`/`max` (x86 `minsd r, v` returns `v` when
/// either is NaN), so NaN passes through unclamped and unflagged, as with the comparisons
/// `v > r`, `v < -r` they stand for.
#[inline(always)]
fn saturate(v: f64, r: f64) -> (f64, bool) {
    let over = r < v;
    let under = v < -r;
    let c = if over { r } else { v };
    let c = if c < -r { -r } else { c };
    (c, over | under)
}

/// Applies a sign bit: bit set = negative.
fn signed(v: DVec3, bits: u32, shift: u32) -> DVec3 {
    let s = |i: u32| if (bits >> (shift + i)) & 1 == 1 { -1.0 } else { 1.0 };
    DVec3::new(v.x * s(0), v.y * s(1), v.z * s(2))
}

impl TriadModel {
    /// Builds the model of `kind` from `spec` for `seed` at `sample_rate_hz`. Fails (naming the field)
    /// if the spec is not valid ([`TriadSpec::check`], which includes misalignment angles below
    /// 45 deg) or the rate is not finite and positive.
    pub fn new(
        spec: &TriadSpec,
        kind: SensorKind,
        seed: u64,
        sample_rate_hz: f64,
    ) -> Result<Self, ConfigError> {
        if !(sample_rate_hz.is_finite() && sample_rate_hz > 0.0) {
            return Err(ConfigError::SampleRate(sample_rate_hz));
        }
        spec.check(kind)?;
        let dt = 1.0 / sample_rate_hz;
        // The slow terms' step: M samples (M = 1: `1.0 * dt` is `dt` exactly, today's model bit for bit).
        let drift_every = drift_update_samples(spec.drift_update_interval_s, sample_rate_hz);
        let drift_dt = drift_every as f64 * dt;

        // Signs of the constant errors: bits 0-2 bias, 3-5 scale factor, 6-8 misalignment.
        let bits = match spec.signs {
            SignMode::AsGiven => 0,
            SignMode::Seeded => stream_rng(seed, kind, Stream::Signs).next_u32(),
        };
        let bias = signed(spec.bias, bits, 0);
        let scale = signed(spec.scale_factor, bits, 3);
        let angles = signed(spec.misalignment_rad, bits, 6);

        // Affine part A = T K S, c = T K h + b + b_to, each factor only when on.
        let mut linear: Option<DMat3> = None;
        if spec.soft_iron != DMat3::IDENTITY {
            linear = Some(spec.soft_iron);
        }
        let mut offset: Option<DVec3> = (spec.hard_iron != DVec3::ZERO).then_some(spec.hard_iron);
        let apply = |m: DMat3, linear: &mut Option<DMat3>, offset: &mut Option<DVec3>| {
            *linear = Some(linear.map_or(m, |l| m * l));
            *offset = offset.map(|o| m * o);
        };
        if scale != DVec3::ZERO {
            apply(DMat3::from_diagonal(DVec3::ONE + scale), &mut linear, &mut offset);
        }
        if angles != DVec3::ZERO {
            apply(misalignment_matrix(angles), &mut linear, &mut offset);
        }
        if bias != DVec3::ZERO {
            offset = Some(offset.map_or(bias, |o| o + bias));
        }
        if spec.turn_on_bias_std != DVec3::ZERO {
            let b = spec.turn_on_bias_std * NormalStream::new(seed, kind, Stream::TurnOnBias).next3();
            offset = Some(offset.map_or(b, |o| o + b));
        }

        let white = (spec.noise_std != DVec3::ZERO).then(|| WhiteNoise {
            draws: NormalStream::new(seed, kind, Stream::WhiteNoise),
            std: spec.noise_std.to_array(),
            block: [0.0; 3 * BLOCK_SAMPLES],
        });
        let random_walk = (spec.bias_rw_per_sqrt_s != DVec3::ZERO).then(|| RandomWalk {
            draws: NormalStream::new(seed, kind, Stream::BiasRandomWalk),
            step_std: (spec.bias_rw_per_sqrt_s * drift_dt.sqrt()).to_array(),
            state: [0.0; 3],
            block: [0.0; 3 * BLOCK_SAMPLES],
        });
        let gauss_markov = (spec.bias_gm_std != DVec3::ZERO).then(|| {
            let mut draws = NormalStream::new(seed, kind, Stream::GaussMarkov);
            let phi = DVec3::from_array(spec.bias_gm_tau_s.to_array().map(|tau| libm::exp(-drift_dt / tau)));
            // Axes with std 0 get phi from the placeholder tau; their drive and state are 0.
            let drive_std = spec.bias_gm_std * (DVec3::ONE - phi * phi).map(f64::sqrt);
            let state = spec.bias_gm_std * draws.next3();
            GaussMarkov {
                draws,
                phi: phi.to_array(),
                drive_std: drive_std.to_array(),
                state: state.to_array(),
                block: [0.0; 3 * BLOCK_SAMPLES],
            }
        });
        let held_drift = if drift_every > 1 {
            held_sum(
                random_walk.as_ref().map(|rw| DVec3::from_array(rw.state)),
                gauss_markov.as_ref().map(|gm| DVec3::from_array(gm.state)),
            )
        } else {
            None
        };
        let quantiser = (spec.lsb != DVec3::ZERO).then(|| Quantiser {
            lsb: spec.lsb.to_array(),
            inv_lsb: spec.lsb.to_array().map(|l| if l > 0.0 { 1.0 / l } else { f64::INFINITY }),
        });
        let range = spec.range.is_finite_mask().any().then_some(spec.range);
        Ok(Self {
            kind,
            linear,
            offset,
            white,
            random_walk,
            gauss_markov,
            quantiser,
            range,
            saturated_samples: [0; 3],
            next_in_block: BLOCK_SAMPLES,
            drift_every,
            drift_left: drift_every,
            held_drift,
            held_next: [DVec3::ZERO; MAX_UPDATES_PER_BLOCK],
            held_at: 0,
        })
    }

    /// Which sensor this is.
    pub fn kind(&self) -> SensorKind {
        self.kind
    }

    /// Samples per update of the random walk and the Gauss-Markov bias (1 = every sample); see
    /// [`drift_update_samples`].
    pub fn drift_update_samples(&self) -> u64 {
        self.drift_every
    }

    /// The constant affine part `(A, c)` of the model after the seeded signs and turn-on bias:
    /// output = `A v + c` + time-varying bias + noise. `A` is `T K S` (identity when all are off),
    /// `c` is `T K h + b + b_to` (zero when off). For checks and calibration studies.
    pub fn affine(&self) -> (DMat3, DVec3) {
        (self.linear.unwrap_or(DMat3::IDENTITY), self.offset.unwrap_or(DVec3::ZERO))
    }

    /// The current time-varying bias (random walk + Gauss-Markov), U; the value the next sample uses.
    pub fn drifting_bias(&self) -> DVec3 {
        if self.drift_every > 1 {
            return self.held_drift.unwrap_or(DVec3::ZERO);
        }
        let k = self.next_in_block;
        let current = |block: &Block, after: [f64; 3]| {
            if k < BLOCK_SAMPLES { at(block, k) } else { DVec3::from_array(after) }
        };
        let rw = self.random_walk.as_ref().map_or(DVec3::ZERO, |r| current(&r.block, r.state));
        let gm = self.gauss_markov.as_ref().map_or(DVec3::ZERO, |g| current(&g.block, g.state));
        rw + gm
    }

    /// Draws the next block of every random term: first each term's normals (one tight loop per
    /// stream), then the exact recursions of the module docs in one loop over the block, so that the
    /// random walk's and the Gauss-Markov's dependency chains (an add, a multiply-add per sample)
    /// overlap instead of running one after the other. The states are carried in locals so they
    /// stay in registers.
    #[inline(never)]
    fn draw_block(&mut self) {
        if self.drift_every > 1 {
            self.draw_block_held();
            return;
        }
        self.next_in_block = 0;
        // Every stream's ChaCha8 reads first, back to back, then the normals straight into the blocks.
        if let Some(rw) = &mut self.random_walk {
            rw.draws.top_up();
        }
        if let Some(gm) = &mut self.gauss_markov {
            gm.draws.top_up();
        }
        if let Some(white) = &mut self.white {
            white.draws.top_up();
        }
        if let Some(rw) = &mut self.random_walk {
            rw.draws.fill(&mut rw.block);
        }
        if let Some(gm) = &mut self.gauss_markov {
            gm.draws.fill(&mut gm.block);
        }
        if let Some(white) = &mut self.white {
            white.draws.fill(&mut white.block);
        }
        // In place: each normal is read before its slot receives the term's value. Per axis,
        // r_{k+1} = r_k + s w_k and g_{k+1} = phi g_k + d w_k, as in the module docs.
        match (&mut self.random_walk, &mut self.gauss_markov) {
            (Some(rw), Some(gm)) => {
                let (mut r, mut g) = (rw.state, gm.state);
                for (rk, gk) in rw.block.chunks_exact_mut(3).zip(gm.block.chunks_exact_mut(3)) {
                    for a in 0..3 {
                        let (wr, wg) = (rk[a], gk[a]);
                        (rk[a], gk[a]) = (r[a], g[a]);
                        r[a] += rw.step_std[a] * wr;
                        g[a] = gm.phi[a] * g[a] + gm.drive_std[a] * wg;
                    }
                }
                (rw.state, gm.state) = (r, g);
            }
            (Some(rw), None) => {
                let mut r = rw.state;
                for rk in rw.block.chunks_exact_mut(3) {
                    for ((v, r), s) in rk.iter_mut().zip(&mut r).zip(rw.step_std) {
                        let wr = *v;
                        *v = *r;
                        *r += s * wr;
                    }
                }
                rw.state = r;
            }
            (None, Some(gm)) => {
                let mut g = gm.state;
                for gk in gm.block.chunks_exact_mut(3) {
                    for (((v, g), phi), d) in gk.iter_mut().zip(&mut g).zip(gm.phi).zip(gm.drive_std) {
                        let wg = *v;
                        *v = *g;
                        *g = phi * *g + d * wg;
                    }
                }
                gm.state = g;
            }
            (None, None) => {}
        }
    }

    /// [`TriadModel::draw_block`] when the slow terms update every `M > 1` samples: the white
    /// noise drawn ahead as there, and the updates of the held slow terms that fall in the block
    /// (after every `M`-th sample; at most [`MAX_UPDATES_PER_BLOCK`]) computed in one go: each
    /// term's draws for them in one [`NormalStream::fill`] (3 per update, into the term's block,
    /// which is unused when `M > 1`), then `r += K sqrt(M dt) w`, `g = phi_M g + sigma sqrt(1 -
    /// phi_M^2) w` (the recursions of the module docs with `dt` replaced by `M dt`) update by
    /// update, and the held sum `r + g` after each into `held_next`, which
    /// [`TriadModel::measure`] takes at the update instants.
    #[inline(never)]
    fn draw_block_held(&mut self) {
        self.next_in_block = 0;
        if let Some(white) = &mut self.white {
            white.draws.top_up();
            white.draws.fill(&mut white.block);
        }
        self.held_at = 0;
        // Updates after samples left - 1, left - 1 + M, ... of this block (`1 <= left <= M`).
        let left = self.drift_left;
        let updates = if left > BLOCK_SAMPLES as u64 {
            0
        } else {
            // At most 1 + 62 / 2 = 32 for M >= 2.
            (1 + (BLOCK_SAMPLES as u64 - left) / self.drift_every).min(MAX_UPDATES_PER_BLOCK as u64) as usize
        };
        if updates == 0 || self.held_drift.is_none() {
            return;
        }
        if let Some(rw) = &mut self.random_walk {
            rw.draws.fill(&mut rw.block[..3 * updates]);
        }
        if let Some(gm) = &mut self.gauss_markov {
            gm.draws.fill(&mut gm.block[..3 * updates]);
        }
        for (u, next) in self.held_next[..updates].iter_mut().enumerate() {
            let r = self.random_walk.as_mut().map(|rw| {
                let w = DVec3::from_slice(&rw.block[3 * u..3 * u + 3]);
                let r = DVec3::from_array(rw.state) + DVec3::from_array(rw.step_std) * w;
                rw.state = r.to_array();
                r
            });
            let g = self.gauss_markov.as_mut().map(|gm| {
                let w = DVec3::from_slice(&gm.block[3 * u..3 * u + 3]);
                let g = DVec3::from_array(gm.phi) * DVec3::from_array(gm.state)
                    + DVec3::from_array(gm.drive_std) * w;
                gm.state = g.to_array();
                g
            });
            *next = held_sum(r, g).unwrap_or(DVec3::ZERO);
        }
    }

    /// How many samples each axis has been clamped at its range so far.
    pub fn saturated_samples(&self) -> [u64; 3] {
        self.saturated_samples
    }

    /// One sample: the measured vector for the true vector `truth`, and which axes saturated.
    /// Never fails (see the module docs for non-finite input).
    #[inline(always)]
    pub fn measure(&mut self, truth: DVec3) -> (DVec3, BVec3) {
        let mut y = match self.linear {
            Some(a) => a * truth,
            None => truth,
        };
        if let Some(c) = self.offset {
            y += c;
        }
        // `k < BLOCK_SAMPLES` on both branches, so the block reads need no bounds check.
        let k = if self.next_in_block >= BLOCK_SAMPLES {
            self.draw_block();
            0
        } else {
            self.next_in_block
        };
        self.next_in_block = k + 1;
        if let Some(d) = self.held_drift {
            // Slow terms held between updates every M > 1 samples.
            y += d;
            self.drift_left -= 1;
            if self.drift_left == 0 {
                // The update after this sample, computed with the block.
                self.drift_left = self.drift_every;
                if let Some(next) = self.held_next.get(self.held_at) {
                    self.held_drift = Some(*next);
                }
                self.held_at += 1;
            }
        } else {
            // Every sample (M = 1), or no slow term on (then both are `None`).
            if let Some(rw) = &self.random_walk {
                y += at(&rw.block, k);
            }
            if let Some(gm) = &self.gauss_markov {
                y += at(&gm.block, k);
            }
        }
        if let Some(w) = &self.white {
            // sigma n_k: the same product as scaling the block ahead, bit for bit.
            y += DVec3::from_array(w.std) * at(&w.block, k);
        }
        if let Some(q) = &self.quantiser {
            let mut a = y.to_array();
            for ((v, lsb), inv) in a.iter_mut().zip(q.lsb).zip(q.inv_lsb) {
                *v = quantise(*v, lsb, inv);
            }
            y = DVec3::from_array(a);
        }
        let mut flags = BVec3::FALSE;
        if let Some(range) = self.range {
            let mut a = y.to_array();
            let mut f = [false; 3];
            let axes =
                a.iter_mut().zip(range.to_array()).zip(f.iter_mut()).zip(self.saturated_samples.iter_mut());
            for (((v, r), flag), count) in axes {
                (*v, *flag) = saturate(*v, r);
                *count += u64::from(*flag);
            }
            y = DVec3::from_array(a);
            flags = BVec3::from_array(f);
        }
        (y, flags)
    }
}

#[cfg(test)]
mod tests {
    use super::{quantise, round_ties_even};

    #[test]
    fn quantise_edge_cases() {
        assert_eq!(quantise(0.26, 0.5, 2.0), 0.5);
        // An axis without quantisation (inv = inf) returns its input bit for bit.
        for v in [0.26, 0.0, -0.0, -1e300, f64::MIN_POSITIVE / 4.0, f64::INFINITY, f64::NEG_INFINITY] {
            assert_eq!(quantise(v, 0.0, f64::INFINITY).to_bits(), v.to_bits());
        }
        assert!(quantise(f64::NAN, 0.0, f64::INFINITY).is_nan());
        // A step far below the value's own resolution leaves it alone instead of overflowing.
        assert_eq!(quantise(1e9, 1e-300, 1e300), 1e9);
        assert_eq!(quantise(3.0, 1e-300, 1e300), 3.0);
        assert!(quantise(f64::NAN, 0.5, 2.0).is_nan());
        assert_eq!(quantise(f64::NEG_INFINITY, 0.5, 2.0), f64::NEG_INFINITY);
        assert_eq!(quantise(-0.1, 0.5, 2.0).to_bits(), (-0.0f64).to_bits());
    }

    #[test]
    fn round_ties_even_matches_std_bit_for_bit() {
        let mut cases = vec![
            0.0,
            -0.0,
            0.5,
            -0.5,
            1.5,
            -1.5,
            2.5,
            -2.5,
            0.49999999999999994,
            -0.49999999999999994,
            4_503_599_627_370_495.5,
            -4_503_599_627_370_495.5,
            4_503_599_627_370_496.0,
            1e300,
            -1e300,
            f64::MIN_POSITIVE,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
            -0.3,
            0.7,
            -0.7,
        ];
        let mut state = 12345u64;
        for _ in 0..100_000 {
            state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            let mantissa = (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5;
            let exponent = ((state >> 3) % 120) as i32 - 60;
            cases.push(mantissa * 2f64.powi(exponent));
        }
        for v in cases {
            assert_eq!(round_ties_even(v).to_bits(), v.round_ties_even().to_bits(), "{v:e}");
        }
    }
}
