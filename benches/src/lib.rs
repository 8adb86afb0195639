//! pislerp-benches: criterion benches of the workspace crates, one file per crate under
//! `benches/benches/`. Run them all with `cargo bench` at the workspace root.
//!
//! This library holds what the bench files share: seeded input generation made up front, so
//! every run measures the same inputs and no random number generation is timed: the
//! [`SplitMix64`] generator, and the periodic 9-axis flight of [`flight`] that the estimator
//! benches feed to ours and to the peer crates. And the long robustness runs, off the test
//! suite: the [`soak`] (a day at 100 Hz of a known rotation with noise) and the long [`fuzz`],
//! through [`ours`] (our estimators by name); the one-hour soak runs in `cargo test`
//! (`tests/soak.rs`).

pub mod flight;
pub mod fuzz;
pub mod ours;
pub mod soak;

/// SplitMix64: a tiny, fast, seeded generator for bench inputs (not for simulation).
#[derive(Debug, Clone)]
pub struct SplitMix64(u64);

impl SplitMix64 {
    /// A generator with the given seed.
    pub fn new(seed: u64) -> Self {
        Self(seed)
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [lo, hi).
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        let unit = (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
        lo + (hi - lo) * unit
    }

    /// Three uniforms in [lo, hi).
    pub fn vec3(&mut self, lo: f64, hi: f64) -> [f64; 3] {
        [self.uniform(lo, hi), self.uniform(lo, hi), self.uniform(lo, hi)]
    }

    /// A random unit quaternion, scalar first `[w, x, y, z]` (normalised Gaussian-free draw by
    /// rejection from the unit 4-ball).
    pub fn unit_quat_wxyz(&mut self) -> [f64; 4] {
        loop {
            let q = [
                self.uniform(-1.0, 1.0),
                self.uniform(-1.0, 1.0),
                self.uniform(-1.0, 1.0),
                self.uniform(-1.0, 1.0),
            ];
            let n2: f64 = q.iter().map(|c| c * c).sum();
            if (0.01..=1.0).contains(&n2) {
                let n = n2.sqrt();
                return q.map(|c| c / n);
            }
        }
    }
}

/// `n` seeded geodetic points for the geomagnetic benches, `[lat_deg, lon_deg, height_m]`:
/// latitude uniform in `sin(lat)` (uniform over the sphere), longitude uniform, height 0-850 km
/// (the `world_magnetic_model` peer's limit).
pub fn geodetic_points(n: usize, seed: u64) -> Vec<[f64; 3]> {
    let mut rng = SplitMix64::new(seed);
    (0..n)
        .map(|_| {
            let lat = rng.uniform(-1.0, 1.0).asin().to_degrees();
            [lat, rng.uniform(-180.0, 180.0), rng.uniform(0.0, 850e3)]
        })
        .collect()
}
