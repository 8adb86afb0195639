//! Online hard-iron estimation: a sphere fit of the magnetometer readings (improvement).
//!
//! A magnetometer with a hard-iron offset `c` (a body-fixed field of the vehicle's own magnets and
//! currents, or an uncalibrated zero offset) reads `m = m_true + c` with `|m_true| = r` whatever the
//! attitude: the readings lie on a sphere of radius `r` about `c`. As the vehicle turns, `c` is the
//! least-squares centre of that sphere, without any attitude: with `u = (m - m_0) / s` (the first
//! reading `m_0` as origin and its norm as scale `s`, so the averages below are of the field's size
//! even for an offset several times larger: in f32 the covariances then keep their digits) and
//! `y = |u|^2`, minimising
//! `E[(y - 2 u.c - d)^2]` over `c` and `d = r^2 - |c|^2` gives
//!
//! `Cov(u) c = Cov(u, y) / 2`
//!
//! (the centred normal equations). The expectations are exponentially weighted averages with the
//! time constant `window_s` (a first-order low-pass of `u`, `u u^T`, `u y` and `y`, so the fit does
//! not depend on the sample rate and forgets an old environment), and the 3x3 system is solved by
//! Cholesky once every `solve_interval_s`. The solution is accepted only while the readings spread
//! enough in every direction: the smallest Cholesky pivot of `Cov(u)` (a lower bound of the smallest
//! standard deviation of the readings along any axis, relative to `s`) must be at least
//! `min_spread`. In straight flight the spread decays and the last accepted offset is kept.
//!
//! Soft iron (a matrix, not an offset) is not modelled: it leaves an attitude-dependent error of
//! its own size (a few percent of the field). White noise of variance `sigma^2` per axis adds
//! `sigma^2 I` to `Cov(u)` and `2 sigma^2 E[u]` to `Cov(u, y)`: the centre is then pulled towards
//! the mean reading by about `sigma^2 / spread^2` of their distance (0.3 % for 400 nT of noise and a
//! spread of a third of a 23,000 nT field).

use pislerp_quat::{Real, Vector3};

use crate::error::{ConfigError, positive};

/// Hard-iron estimation parameters: the readings `m = m_true + c` lie on a sphere about the
/// offset `c`; its centre is fitted by exponentially weighted least squares (`Cov(u) c = Cov(u, y)/2`
/// with `u` the scaled reading and `y = |u|^2`) and used once the readings spread in every
/// direction and lie on a sphere (the derivation: `pi_slerp/hard_iron.rs`).
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize), serde(deny_unknown_fields))]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HardIron {
    /// Time constant of the fit's averages, s (default 600). Longer: more readings, slower to
    /// follow a changed offset.
    pub window_s: f64,
    /// Smallest accepted spread of the readings along any axis, as a fraction of the field's norm
    /// (default 0.2). Larger: waits for more rotation before trusting the fit (and the noise's
    /// pull, `sigma^2 / spread^2`, is smaller).
    pub min_spread: f64,
    /// Largest accepted rms distance of the readings from the fitted sphere, as a fraction of its
    /// radius (default 0.05). A magnetic disturbance that is not body-fixed (a magnet passed by,
    /// a steel structure) does not lie on a sphere and is refused.
    pub max_residual: f64,
    /// How often a reading enters the fit's averages, s (default 0.1): a 600 s average gains
    /// nothing from every sample of a 100 Hz stream, and the step is cheaper for it.
    pub sample_interval_s: f64,
    /// How often the fit is solved, s (default 1).
    pub solve_interval_s: f64,
}

impl Default for HardIron {
    fn default() -> Self {
        Self {
            window_s: 600.0,
            min_spread: 0.2,
            max_residual: 0.05,
            sample_interval_s: 0.1,
            solve_interval_s: 1.0,
        }
    }
}

impl HardIron {
    /// Checks the parameters; `Err` names the first invalid one.
    pub(crate) fn validate(&self) -> Result<(), ConfigError> {
        positive("hard_iron.window_s", self.window_s)?;
        positive("hard_iron.min_spread", self.min_spread)?;
        positive("hard_iron.max_residual", self.max_residual)?;
        positive("hard_iron.sample_interval_s", self.sample_interval_s)?;
        positive("hard_iron.solve_interval_s", self.solve_interval_s)
    }
}

/// The running averages of the sphere fit and its accepted offset.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct HardIronState<R: Real> {
    /// The origin `m_0` of the readings (the first one), the magnetometer's unit.
    pub origin: R::Vec3,
    /// The scale `s` of the readings (the first reading's norm), the magnetometer's unit.
    pub scale: R,
    /// `E[u]`.
    pub mean_u: R::Vec3,
    /// `E[u u^T]`: xx, yy, zz, xy, xz, yz.
    pub mean_uu: [R; 6],
    /// `E[u y]`.
    pub mean_uy: R::Vec3,
    /// `E[y]`.
    pub mean_y: R,
    /// `E[y^2]`.
    pub mean_yy: R,
    /// Time since the last reading entered the averages, s.
    pub since_sample_s: R,
    /// Time since the last solve, s.
    pub since_solve_s: R,
    /// The accepted hard-iron offset, body frame, the magnetometer's unit (`None` until the
    /// readings have spread enough once).
    pub offset: Option<R::Vec3>,
}

impl<R: Real> HardIronState<R> {
    /// `true` when every number of the state is finite (a restorable state).
    pub fn is_finite(&self) -> bool {
        self.origin.is_finite()
            && self.scale.is_finite()
            && self.mean_u.is_finite()
            && self.mean_uu.iter().all(|v| v.is_finite())
            && self.mean_uy.is_finite()
            && self.mean_y.is_finite()
            && self.mean_yy.is_finite()
            && self.since_sample_s.is_finite()
            && self.since_solve_s.is_finite()
            && self.offset.is_none_or(|c| c.is_finite())
    }

    /// The state after the first reading `m` (finite, non-zero).
    pub(crate) fn start(m: R::Vec3) -> Self {
        let scale = m.length();
        let u = R::Vec3::ZERO;
        let y = R::ZERO;
        Self {
            origin: m,
            scale,
            mean_u: u,
            mean_uu: outer(u),
            mean_uy: u * y,
            mean_y: y,
            mean_yy: y * y,
            since_sample_s: R::ZERO,
            since_solve_s: R::ZERO,
            offset: None,
        }
    }

    /// Adds the reading `m` when `sample_interval_s` has passed since the last one, with the
    /// averages' step fraction `k` (`1 - exp(-sample_interval/window)`: the interval actually
    /// elapsed is at most one sample longer), and solves the fit when `solve_interval_s` has
    /// passed. Returns `true` when a new offset was accepted at this reading.
    pub(crate) fn update(&mut self, m: R::Vec3, dt_s: R, k: R, params: &HardIron) -> bool {
        self.since_sample_s += dt_s;
        if self.since_sample_s < R::from_f64(params.sample_interval_s) {
            return false;
        }
        self.since_sample_s = R::ZERO;
        let u = (m - self.origin) * (R::ONE / self.scale);
        let y = u.length_squared();
        // A reading 100 times the first one's norm away (or overflowing) is no sample of the
        // sphere: it is skipped, so the averages stay finite.
        if !(y <= R::from_f64(1e4)) {
            return false;
        }
        self.mean_u = self.mean_u + (u - self.mean_u) * k;
        let uu = outer(u);
        for (avg, v) in self.mean_uu.iter_mut().zip(uu) {
            *avg += (v - *avg) * k;
        }
        self.mean_uy = self.mean_uy + (u * y - self.mean_uy) * k;
        self.mean_y += (y - self.mean_y) * k;
        self.mean_yy += (y * y - self.mean_yy) * k;
        self.since_solve_s += R::from_f64(params.sample_interval_s);
        if self.since_solve_s < R::from_f64(params.solve_interval_s) {
            return false;
        }
        self.since_solve_s = R::ZERO;
        match self.solve(R::from_f64(params.min_spread), R::from_f64(params.max_residual)) {
            Some(c) => {
                self.offset = Some(self.origin + c * self.scale);
                true
            }
            None => false,
        }
    }

    /// `c` in units of `scale` from `Cov(u) c = Cov(u, y) / 2`, or `None` when the smallest
    /// Cholesky pivot (a lower bound of the readings' standard deviation along any axis) is below
    /// `min_spread` times the fitted radius `r` (`r^2 = E[|u - c|^2]`), when the readings lie
    /// farther than `max_residual r` (rms) from the sphere, or when the result is not finite.
    /// The fit's residual `E[(y - 2 u.c - d)^2] = Var(y) - 2 c.Cov(u, y)` is about
    /// `4 r^2 E[(|u - c| - r)^2]` for readings near the sphere.
    fn solve(&self, min_spread: R, max_residual: R) -> Option<R::Vec3> {
        let mu = self.mean_u;
        let [xx, yy, zz, xy, xz, yz] = self.mean_uu;
        let (mx, my, mz) = (mu.x(), mu.y(), mu.z());
        // Cov(u), symmetric.
        let (a11, a22, a33) = (xx - mx * mx, yy - my * my, zz - mz * mz);
        let (a21, a31, a32) = (xy - mx * my, xz - mx * mz, yz - my * mz);
        let b = (self.mean_uy - mu * self.mean_y) * R::HALF;
        // Cholesky A = L L^T; every pivot must be positive (a spread in every direction).
        let zero = R::ZERO;
        if !(a11 > zero) {
            return None;
        }
        let l11 = a11.sqrt();
        let (l21, l31) = (a21 / l11, a31 / l11);
        let p22 = a22 - l21 * l21;
        if !(p22 > zero) {
            return None;
        }
        let l22 = p22.sqrt();
        let l32 = (a32 - l31 * l21) / l22;
        let p33 = a33 - l31 * l31 - l32 * l32;
        if !(p33 > zero) {
            return None;
        }
        let l33 = p33.sqrt();
        // L z = b, then L^T c = z.
        let z1 = b.x() / l11;
        let z2 = (b.y() - l21 * z1) / l22;
        let z3 = (b.z() - l31 * z1 - l32 * z2) / l33;
        let c3 = z3 / l33;
        let c2 = (z2 - l32 * c3) / l22;
        let c1 = (z1 - l21 * c2 - l31 * c3) / l11;
        let c = R::Vec3::new(c1, c2, c3);
        // r^2 = E[|u - c|^2] = E[y] - 2 E[u].c + |c|^2.
        let r2 = self.mean_y - R::TWO * mu.dot(c) + c.length_squared();
        let spread2 = min_spread * min_spread * r2;
        let excited = a11.min(p22).min(p33) >= spread2 && r2 > zero;
        let var_y = self.mean_yy - self.mean_y * self.mean_y;
        let residual = var_y - R::TWO * c.dot(b * R::TWO);
        let on_sphere = residual <= R::from_f64(4.0) * r2 * max_residual * max_residual * r2;
        (excited && on_sphere && c.is_finite()).then_some(c)
    }
}

/// The six distinct entries of `u u^T`: xx, yy, zz, xy, xz, yz.
#[inline]
fn outer<V: Vector3>(u: V) -> [V::Real; 6] {
    let (x, y, z) = (u.x(), u.y(), u.z());
    [x * x, y * y, z * z, x * y, x * z, y * z]
}

#[cfg(test)]
mod tests {
    use super::{HardIron, HardIronState};
    use glam::{DQuat, DVec3, Vec3};

    /// Readings of a field `f` (earth frame) seen at attitudes turning about every axis, plus
    /// an offset `c`.
    fn readings(c: DVec3, n: usize) -> Vec<DVec3> {
        let f = DVec3::new(16_700.0, -6_400.0, -14_500.0);
        (0..n)
            .map(|i| {
                let t = i as f64 * 0.01;
                let q = DQuat::from_euler(
                    glam::EulerRot::ZYX,
                    0.9 * t,
                    0.5 * (0.37 * t).sin(),
                    0.8 * (0.23 * t).sin(),
                );
                q.conjugate() * f + c
            })
            .collect()
    }

    fn fit(ms: &[DVec3], params: &HardIron) -> HardIronState<f64> {
        let mut s = HardIronState::<f64>::start(ms[0]);
        let dt = 0.01;
        let k = 1.0 - (-params.sample_interval_s / params.window_s).exp();
        for m in &ms[1..] {
            s.update(*m, dt, k, params);
        }
        s
    }

    #[test]
    fn recovers_an_offset_larger_than_the_field() {
        let c = DVec3::new(60_000.0, -35_000.0, 80_000.0);
        let s = fit(&readings(c, 60_000), &HardIron::default());
        let got = s.offset.expect("accepted");
        assert!((got - c).length() < 1e-6 * c.length(), "{got} vs {c}");
    }

    #[test]
    fn no_offset_is_found_as_zero() {
        let s = fit(&readings(DVec3::ZERO, 60_000), &HardIron::default());
        assert!(s.offset.unwrap().length() < 1e-6 * 23_000.0);
    }

    #[test]
    fn without_rotation_no_offset_is_accepted() {
        let m = DVec3::new(20_000.0, 1_000.0, -14_000.0);
        let s = fit(&vec![m; 10_000], &HardIron::default());
        assert!(s.offset.is_none());
    }

    #[test]
    fn readings_off_any_sphere_are_refused() {
        // An external magnet passed by: the field's norm changes with time, not with attitude.
        let mut ms = readings(DVec3::ZERO, 60_000);
        for (i, m) in ms.iter_mut().enumerate() {
            *m *= 1.0 + 0.5 * (i as f64 * 0.003).sin();
        }
        assert!(fit(&ms, &HardIron::default()).offset.is_none());
        // The same readings on the sphere are accepted.
        assert!(fit(&readings(DVec3::ZERO, 60_000), &HardIron::default()).offset.is_some());
    }

    #[test]
    fn absurd_readings_are_skipped_and_the_averages_stay_finite() {
        let mut ms = readings(DVec3::new(3_000.0, 0.0, 0.0), 60_000);
        ms[100] = DVec3::new(1e30, 0.0, 0.0);
        ms[200] = DVec3::splat(f64::MAX);
        let s = fit(&ms, &HardIron::default());
        assert!(s.mean_u.is_finite() && s.mean_y.is_finite() && s.mean_yy.is_finite());
        assert!(s.mean_uu.iter().all(|v| v.is_finite()));
        assert!((s.offset.unwrap() - DVec3::new(3_000.0, 0.0, 0.0)).length() < 1.0);
    }

    #[test]
    fn rotation_about_one_axis_only_is_not_enough() {
        // Turning about body z only: no spread along z, the centre's z is not determined.
        let f = DVec3::new(16_700.0, 0.0, -14_500.0);
        let ms: Vec<DVec3> =
            (0..20_000).map(|i| DQuat::from_rotation_z(i as f64 * 0.01).conjugate() * f).collect();
        assert!(fit(&ms, &HardIron::default()).offset.is_none());
    }

    #[test]
    fn f32_fit_recovers_the_offset_within_a_tenth_of_a_percent_of_the_field() {
        let c = DVec3::new(60_000.0, -35_000.0, 80_000.0);
        let ms = readings(c, 60_000);
        let params = HardIron::default();
        let mut s = HardIronState::<f32>::start(ms[0].as_vec3());
        let k = 1.0 - (-params.sample_interval_s / params.window_s).exp();
        for m in &ms[1..] {
            s.update(m.as_vec3(), 0.01, k as f32, &params);
        }
        let got: Vec3 = s.offset.expect("accepted");
        assert!((got.as_dvec3() - c).length() < 1e-3 * 23_000.0, "{got}");
    }

    #[test]
    fn noise_pulls_the_centre_by_sigma2_over_spread2() {
        let c = DVec3::new(3_000.0, -2_000.0, 1_000.0);
        let mut state = 0x9e37_79b9_7f4a_7c15_u64;
        let mut noise = || {
            state = state.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
            ((state >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 2_000.0
        };
        let ms: Vec<DVec3> =
            readings(c, 100_000).into_iter().map(|m| m + DVec3::new(noise(), noise(), noise())).collect();
        let got = fit(&ms, &HardIron::default()).offset.unwrap();
        // Noise 577 nT rms per axis (1 / 40 of the field) and a spread of about a fifth of the
        // field along the least-turned axis: the pull towards the mean reading of the module docs,
        // sigma^2 / spread^2 (about 1.6 %) of their distance, is 260 nT here; bound 400 nT.
        assert!((got - c).length() < 400.0, "{got} vs {c}");
        let noiseless = fit(&readings(c, 100_000), &HardIron::default()).offset.unwrap();
        assert!((noiseless - c).length() < 1e-6 * 23_000.0);
    }
}
