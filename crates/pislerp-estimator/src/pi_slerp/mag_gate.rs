//! The magnetometer gate of PI-SLERP ([`MagGate`](super::MagGate)): a reading whose norm or dip
//! angle disagrees with the reference is not used for heading, and a disagreement that outlasts
//! `max_rejection_s` is taken as the new normal.

use pislerp_quat::{Real, Vector3};

use super::PiSlerpState;
use super::params::Coefficients;
use crate::init::acc_ref_ned;

/// The magnetometer gate with its give-up rule (see [`MagGate`](super::MagGate)): `true` when the
/// reading is used. Counts the continuous rejection time; past `max_rejection_s` the current field
/// becomes the gate's reference and the reading is used. Vectors in the earth frame (the measured ones rotated
/// there by the predicted attitude; norms and dip do not depend on it).
#[inline]
pub(super) fn mag_gate_accepts<R: Real>(
    state: &mut PiSlerpState<R>,
    acc_ned: R::Vec3,
    mag_ned: R::Vec3,
    mag_ref: R::Vec3,
    dt_s: R,
    coeffs: &Coefficients<R>,
) -> bool {
    if !coeffs.mag_gate_on {
        return true;
    }
    let gate_ref = state.mag_gate_ref_ned.unwrap_or(mag_ref);
    if mag_passes_gate(acc_ned, mag_ned, gate_ref, coeffs) {
        state.mag_rejected_s = R::ZERO;
        return true;
    }
    state.mag_rejected_s += dt_s;
    if state.mag_rejected_s > coeffs.mag_max_rejection_s {
        state.mag_gate_ref_ned = Some(mag_ned);
        state.mag_rejected_s = R::ZERO;
        return true;
    }
    false
}

/// `true` when the magnetometer agrees with `mag_ref` in norm and dip.
#[inline]
fn mag_passes_gate<R: Real>(acc: R::Vec3, mag: R::Vec3, mag_ref: R::Vec3, coeffs: &Coefficients<R>) -> bool {
    let (lm2, lr2) = (mag.length_squared(), mag_ref.length_squared());
    // |lm/lr - 1| <= max, squared: (1 - max)^2 lr^2 <= lm^2 <= (1 + max)^2 lr^2.
    let norm_ok = lm2 >= coeffs.mag_norm_ratio2.0 * lr2 && lm2 <= coeffs.mag_norm_ratio2.1 * lr2;
    let up = acc_ref_ned::<R::Vec3>();
    let cos_dip_meas = (acc.dot(mag) / (acc.length_squared() * lm2).sqrt()).max(-R::ONE).min(R::ONE);
    let cos_dip_ref = (up.dot(mag_ref) / lr2.sqrt()).max(-R::ONE).min(R::ONE);
    norm_ok && dip_within(cos_dip_meas, cos_dip_ref, coeffs.cos_max_dip_error)
}

/// `|acos(cos_a) - acos(cos_b)| <= max` for cosines in [-1, 1], given `cos_max = cos(max)` with
/// `max` in [0, pi], without `acos`: both angles are in [0, pi], so their difference is in
/// [-pi, pi], where `cos` is even and decreasing in `|x|`; the test is then
/// `cos(a - b) = cos_a cos_b + sin_a sin_b >= cos_max` with `sin = sqrt(1 - cos^2) >= 0`. It agrees
/// with the `acos` form except within rounding of the threshold (about `EPSILON / sin(max)` rad:
/// 1.4e-6 rad in f32 for the default 5 deg). Two `acos` calls were a fifth of the step's cost.
#[inline]
fn dip_within<R: Real>(cos_a: R, cos_b: R, cos_max: R) -> bool {
    let sin_product = ((R::ONE - cos_a * cos_a) * (R::ONE - cos_b * cos_b)).sqrt();
    cos_a * cos_b + sin_product >= cos_max
}

#[cfg(test)]
mod tests {
    use super::dip_within;

    /// The cosine form of the dip gate decides like the `acos` form wherever the angle difference
    /// is not within rounding of the threshold.
    #[test]
    fn dip_gate_without_acos_agrees_with_the_angle_difference() {
        let mut state = 0x1234_5678_9abc_def0_u64;
        let mut uniform = || {
            state = state.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut decided = 0;
        for _ in 0..100_000 {
            let (a, b) = (uniform() * core::f64::consts::PI, uniform() * core::f64::consts::PI);
            let max = uniform() * core::f64::consts::PI;
            let diff = (a - b).abs();
            if (diff - max).abs() < 1e-9 {
                continue;
            }
            assert_eq!(dip_within(a.cos(), b.cos(), max.cos()), diff <= max, "a {a} b {b} max {max}");
            decided += 1;
        }
        assert!(decided > 99_000);
        // The f32 form near the default 5 deg threshold.
        let (a, b) = (1.2_f32, 1.2_f32 + 4.99_f32.to_radians());
        assert!(dip_within(a.cos(), b.cos(), 5_f32.to_radians().cos()));
        let b = 1.2_f32 + 5.01_f32.to_radians();
        assert!(!dip_within(a.cos(), b.cos(), 5_f32.to_radians().cos()));
        // Exactly at the clamp: opposite directions differ by pi, accepted only by a max of pi.
        assert!(dip_within(1.0_f64, -1.0, -1.0));
        assert!(!dip_within(1.0_f64, -1.0, 3.0_f64.cos()));
    }
}
