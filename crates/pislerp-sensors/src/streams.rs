//! Random streams: one ChaCha8 stream per (sensor, error term), all from one `u64` seed.
//!
//! Derivation (stable; changing it changes every simulated output):
//!
//! - key (32 bytes) = `seed.to_le_bytes()` followed by the 24 ASCII bytes `pislerp-sensors/chacha8\0`;
//! - generator = `rand_chacha::ChaCha8Rng::from_seed(key)`, then `set_stream(id)` with
//!   `id = 256 * sensor + term`, where sensor is 0 gyroscope, 1 accelerometer, 2 magnetometer and term
//!   is the [`Stream`] number.
//!
//! ChaCha gives 2^64 independent streams per key, so each stream is an independent sequence: a term
//! switched on or off changes no other term's draws, and a sensor's draws do not depend on the
//! others. ChaCha output is specified bit for bit (the SIMD and scalar back ends of `rand_chacha` give
//! the same words), so a seed gives the same output on every machine. ChaCha8 rather than ChaCha20:
//! statistical quality is the same for simulation and it is about twice as fast.
//!
//! Normal draws: [`NormalStream`], the 32-bit ziggurat of [`crate::ziggurat`] reading the stream's
//! `u32` words in order (one word per draw in 99.2 % of cases). Its floating-point work is IEEE
//! products and sums plus `libm` in the rare slow paths, so it is machine-independent too. Each
//! stream's draws form one fixed sequence; a caller may take them in blocks (the triads draw 64
//! samples ahead, see [`crate::triad`]) without changing which value is used where. Until this
//! sampler, normals came from `rand_distr::StandardNormal` (one `u64` per draw); the change halved
//! the generator output needed and changed every simulated value (not the streams).
//!
//! **ChaCha8 stays the generator.** It is the largest single cost of a sample: `rand_chacha` 0.10
//! computes its words with `ppv-lite86` (not the `chacha20` crate), whose run-time detection picks
//! the AVX2 back end on the development machine (`refill_wide::impl_avx2`, 4 blocks = 64 words per
//! call, about 350 instructions). One 64-word read costs about 58 ns
//! (`sensors_floor/chacha8_read_64_words`, loaded machine), the same whether reads of one stream or
//! of three streams follow each other (so it is throughput-bound, not a dependency chain that
//! interleaving would hide): about 0.9 ns per word, about 24 ns for the 27 words of a full 9-axis
//! sample. Reading the words in bulk (`fill_bytes` of whole reads, all of a block's reads of every
//! stream before any draw) took about 2 ns per sample off reading between the draws; reading one
//! piece ahead of the ziggurat instead (to overlap the vector and scalar work) was 3 ns slower.
//! A faster portable generator was tried and not taken: the same crate with each stream's words from xoshiro256++ (two words per `u64`, state keyed from the
//! stream's first ChaCha8 words) gave 77 ns per full sample against 87 ns with ChaCha8 (best-of
//! timing, `benches/examples/sensors_loop.rs`): 11 % faster, not enough to change the specified,
//! independent-streams generator the simulator specifies ("its own ChaCha stream") and the determinism rule
//! rests on.

use glam::DVec3;
use rand_chacha::ChaCha8Rng;
use rand_chacha::rand_core::{Rng, SeedableRng};

use crate::spec::SensorKind;
use crate::ziggurat::{fast_path, slow_path, standard_normal};

/// The random terms, each with its own stream per sensor.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Stream {
    /// Signs of bias, scale factor and misalignment when `signs = "seeded"` (one `u32` per sensor).
    Signs = 0,
    /// The per-run turn-on bias (3 normal draws per sensor).
    TurnOnBias = 1,
    /// White measurement noise (3 normal draws per sample).
    WhiteNoise = 2,
    /// Bias random walk increments (3 normal draws per update: every sample, or every
    /// `drift_update_interval_s`).
    BiasRandomWalk = 3,
    /// Gauss-Markov bias: 3 draws for the initial (stationary) state, then 3 per update (as the
    /// random walk).
    GaussMarkov = 4,
}

/// Domain-separation tag: the last 24 bytes of every key.
const KEY_TAG: &[u8; 24] = b"pislerp-sensors/chacha8\0";

/// Stream number of `(sensor, term)`.
pub const fn stream_id(sensor: SensorKind, term: Stream) -> u64 {
    let sensor = match sensor {
        SensorKind::Gyroscope => 0,
        SensorKind::Accelerometer => 1,
        SensorKind::Magnetometer => 2,
    };
    256 * sensor + term as u64
}

/// The generator of `(sensor, term)` for `seed`, positioned at the start of its stream.
pub fn stream_rng(seed: u64, sensor: SensorKind, term: Stream) -> ChaCha8Rng {
    let mut key = [0u8; 32];
    key[..8].copy_from_slice(&seed.to_le_bytes());
    key[8..].copy_from_slice(KEY_TAG);
    let mut rng = ChaCha8Rng::from_seed(key);
    rng.set_stream(stream_id(sensor, term));
    rng
}

/// Words of one ChaCha8 read (4 blocks of 16 words, what one `rand_chacha` refill makes).
const READ_WORDS: usize = 64;
/// Words a [`NormalStream`] holds: a ring of 8 reads.
const RING_WORDS: usize = 8 * READ_WORDS;
/// [`NormalStream::top_up`] reads until at least this many words are unread (a block of
/// 3 x 64 draws takes about 194 words).
const KEEP_AHEAD: usize = 4 * READ_WORDS;

/// Where word `n` of a stream sits in the ring.
#[inline(always)]
const fn ring_index(n: u64) -> usize {
    (n % RING_WORDS as u64) as usize
}

/// The standard-normal draws of one `(sensor, term)` stream: the [`crate::ziggurat`] sampler over the
/// stream's `u32` words, in order. Words are kept in a ring of 512, read from ChaCha8 64 at a time,
/// so that [`NormalStream::fill`] runs the ziggurat's fast path over a plain array, and so that
/// [`NormalStream::top_up`] can make a block's reads back to back, before any draw (measured
/// about 2 ns per full sample faster than reading between the draws). The values do not depend on
/// that grouping: a draw is the ziggurat of the next unread words, in stream order.
#[derive(Clone, Debug)]
pub struct NormalStream {
    rng: ChaCha8Rng,
    /// The words as ChaCha8 gives them, little-endian bytes (read with `u32::from_le_bytes`, a plain
    /// load on little-endian machines); word `n` of the stream is at `n % RING_WORDS`.
    ring: [u8; 4 * RING_WORDS],
    /// Words of the stream used so far (64 bits on every target: never wraps).
    used: u64,
    /// Words of the stream read from ChaCha8 so far (`used <= read <= used + RING_WORDS`).
    read: u64,
}

impl NormalStream {
    /// The draws of `(sensor, term)` for `seed`, from the start of the stream.
    pub fn new(seed: u64, sensor: SensorKind, term: Stream) -> Self {
        Self { rng: stream_rng(seed, sensor, term), ring: [0; 4 * RING_WORDS], used: 0, read: 0 }
    }

    /// The draws of stream number `id` for `seed` (same key derivation as [`stream_rng`]): for
    /// sensors outside the triads, such as the airspeed sensor ([`crate::airspeed`]).
    pub fn with_stream_id(seed: u64, id: u64) -> Self {
        let mut key = [0u8; 32];
        key[..8].copy_from_slice(&seed.to_le_bytes());
        key[8..].copy_from_slice(KEY_TAG);
        let mut rng = ChaCha8Rng::from_seed(key);
        rng.set_stream(id);
        Self { rng, ring: [0; 4 * RING_WORDS], used: 0, read: 0 }
    }

    /// The next 64 words of the stream, into the ring (the caller makes sure there is room).
    #[inline(always)]
    fn read_words(&mut self) {
        let at = 4 * ring_index(self.read);
        let slot = &mut self.ring[at..at + 4 * READ_WORDS];
        self.rng.fill_bytes(slot);
        self.read += READ_WORDS as u64;
    }

    /// One read when every word has been used (the slow path's extra words, a draw past a block).
    #[inline(never)]
    #[cold]
    fn read_words_now(&mut self) {
        self.read_words();
    }

    /// Reads ahead (several reads back to back) until at least 256 words are unread. Optional: the
    /// draws read on demand; this only lets the reads of several streams run together. Changes no
    /// value.
    #[inline(never)]
    pub fn top_up(&mut self) {
        while self.read - self.used < KEEP_AHEAD as u64 {
            self.read_words();
        }
    }

    /// Word `n` of the stream (must be in the ring).
    #[inline(always)]
    fn word(&self, n: u64) -> u32 {
        let at = 4 * ring_index(n);
        let b = &self.ring[at..at + 4];
        u32::from_le_bytes(b.try_into().unwrap_or([0; 4]))
    }

    /// The next word of the stream.
    #[inline(always)]
    fn next_word(&mut self) -> u32 {
        if self.used == self.read {
            self.read_words_now();
        }
        let w = self.word(self.used);
        self.used += 1;
        w
    }

    /// The next standard normal draw.
    #[inline]
    pub fn next_normal(&mut self) -> f64 {
        standard_normal(&mut || self.next_word())
    }

    /// The next three draws as (x, y, z), in that order.
    #[inline]
    pub fn next3(&mut self) -> DVec3 {
        let x = self.next_normal();
        let y = self.next_normal();
        let z = self.next_normal();
        DVec3::new(x, y, z)
    }

    /// Fills `out` with the next `out.len()` draws: the same values as calling
    /// [`NormalStream::next_normal`] that many times. The fast path runs over the unread words in a
    /// loop with no other test; a word that misses it is finished by the slow path, in place.
    #[inline]
    pub fn fill(&mut self, out: &mut [f64]) {
        let mut done = 0;
        while done < out.len() {
            if self.used == self.read {
                self.read_words_now();
            }
            // The unread words up to the end of the ring.
            let start = ring_index(self.used);
            // At most RING_WORDS, so the conversion is exact.
            let unread = (self.read - self.used).min((RING_WORDS - start) as u64) as usize;
            let words = self.ring[4 * start..4 * (start + unread)].chunks_exact(4);
            let dest = &mut out[done..];
            let n = words.len().min(dest.len());
            let mut fast = n;
            for (j, (d, b)) in dest[..n].iter_mut().zip(words).enumerate() {
                match fast_path(u32::from_le_bytes(b.try_into().unwrap_or([0; 4]))) {
                    Some(x) => *d = x,
                    None => {
                        fast = j;
                        break;
                    }
                }
            }
            self.used += fast as u64;
            done += fast;
            if fast < n {
                let w = self.next_word();
                out[done] = slow_path(w, &mut || self.next_word());
                done += 1;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn streams_differ_and_repeat() {
        let a = stream_rng(7, SensorKind::Gyroscope, Stream::WhiteNoise).next_u64();
        let b = stream_rng(7, SensorKind::Gyroscope, Stream::WhiteNoise).next_u64();
        let c = stream_rng(7, SensorKind::Accelerometer, Stream::WhiteNoise).next_u64();
        let d = stream_rng(7, SensorKind::Gyroscope, Stream::GaussMarkov).next_u64();
        let e = stream_rng(8, SensorKind::Gyroscope, Stream::WhiteNoise).next_u64();
        assert_eq!(a, b);
        assert!(a != c && a != d && a != e && c != d);
    }

    #[test]
    fn every_sensor_term_pair_has_its_own_stream() {
        let sensors = [SensorKind::Gyroscope, SensorKind::Accelerometer, SensorKind::Magnetometer];
        let terms = [
            Stream::Signs,
            Stream::TurnOnBias,
            Stream::WhiteNoise,
            Stream::BiasRandomWalk,
            Stream::GaussMarkov,
        ];
        let mut firsts = Vec::new();
        let mut ids = Vec::new();
        for s in sensors {
            for t in terms {
                ids.push(stream_id(s, t));
                firsts.push(stream_rng(1, s, t).next_u64());
            }
        }
        ids.sort_unstable();
        ids.dedup();
        firsts.sort_unstable();
        firsts.dedup();
        assert_eq!(ids.len(), 15);
        assert_eq!(firsts.len(), 15);
    }
}

#[cfg(test)]
mod normal_stream_tests {
    use super::*;

    #[test]
    fn fill_equals_next_normal_and_next3_at_any_grouping() {
        let mut a = NormalStream::new(5, SensorKind::Magnetometer, Stream::GaussMarkov);
        let mut b = a.clone();
        let mut c = a.clone();
        let mut block = vec![0.0; 30_000];
        // Odd pieces, crossing the 64-word reads at every offset.
        let mut start = 0;
        for len in (1..).map(|i| i % 97 + 1) {
            let end = (start + len).min(block.len());
            a.fill(&mut block[start..end]);
            start = end;
            if start == block.len() {
                break;
            }
        }
        for v in block.chunks_exact(3) {
            assert_eq!(DVec3::from_slice(v), b.next3());
            for x in v {
                assert_eq!(*x, c.next_normal());
            }
        }
    }

    #[test]
    fn reading_ahead_changes_no_draw() {
        // top_up at irregular points (and fills that wrap the 512-word ring) against plain draws.
        let mut ahead = NormalStream::new(3, SensorKind::Accelerometer, Stream::BiasRandomWalk);
        let mut plain = ahead.clone();
        let mut out = [0.0; 200];
        for round in 0..400 {
            if round % 3 != 1 {
                ahead.top_up();
            }
            let n = 1 + (round * 37) % 200;
            ahead.fill(&mut out[..n]);
            for x in &out[..n] {
                assert_eq!(x.to_bits(), plain.next_normal().to_bits());
            }
        }
    }

    #[test]
    fn draws_are_the_ziggurat_of_the_stream_words() {
        let mut words = stream_rng(9, SensorKind::Gyroscope, Stream::WhiteNoise);
        let mut normals = NormalStream::new(9, SensorKind::Gyroscope, Stream::WhiteNoise);
        for _ in 0..1000 {
            assert_eq!(normals.next_normal(), standard_normal(&mut || words.next_u32()));
        }
    }
}
