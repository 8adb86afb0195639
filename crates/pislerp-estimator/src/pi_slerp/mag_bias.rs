//! The magnetometer-bias loop of PI-SLERP (`PiSlerpParams::mag_bias_tau_s`): a body-frame offset
//! estimated against the reference field the samples carry, the magnetometer's counterpart of the
//! accelerometer-bias loop.
//!
//! With the predicted attitude `R` (body -> earth) and the given reference field `m_ref` (NED),
//! the reading should be `R^T m_ref`; the offset estimate `b` moves towards the residual,
//! `b <- b + k (m - b - R^T m_ref)`, `k = 1 - exp(-dt/tau)` (a first-order low-pass of
//! `m - R^T m_ref`). A body-fixed offset (residual hard iron, a bias the sphere fit of
//! `hard_iron.rs` has not found or cannot find: level flight spreads the readings over a circle,
//! not a sphere) stays put in the body, while the part of the residual that a heading error
//! makes is fixed in the earth frame and turns in the body as the vehicle turns, so the low-pass
//! averages it out over the turns: the two are told apart by the vehicle's rotations, as the
//! accelerometer bias is told from tilt. The loop runs before the magnetometer gate (the gate
//! rejects exactly the readings an offset spoils) and only with a reference in the samples (the
//! filter's own reference, built from a first reading, already contains the offset). Frozen at
//! rest, where an offset cannot be told from a heading error. The estimate is limited to twice
//! the reference's norm.
//!
//! **Learnt per degree turned** (`PiSlerpParams::mag_bias_turn_deg`). A heading error `psi`
//! turns the expected reading about the vertical: the residual it makes is
//! `psi R^T (down x m_ref)`, along the body direction `d = R^T (-m_ref_e, m_ref_n, 0)` (NED
//! components; `|d| = H`, the reference's horizontal norm). In straight flight `d` is fixed in
//! the body and a body-fixed offset along it is indistinguishable from a heading error, while
//! the two other components are not: a residual along the field cannot come from any rotation,
//! and the third direction is that of a tilt error, which the accelerometer keeps small. The residual is split into its part along `d`,
//! `p = d (residual . d) / H^2`, and the rest: the rest enters with the loop's time fraction
//! `k`, `p` with the fraction of the heading turned, `k_turn = x / (1 + x)`, `x = |omega_z|
//! dt / turn` (`omega_z` the bias-corrected rate about the earth's vertical, `dt` the time the
//! correction covers; `x / (1 + x)` is `1 - exp(-x)` to first order, never above 1, and costs a
//! division, not an exponential). So that component is learnt over `turn` radians of heading
//! change, in which the part a heading error makes, fixed in the earth frame, has turned
//! through the body and averages out, and it is held in straight flight, where the heading
//! correction then keeps the heading the offset learnt in the turns gives. Where the field has
//! no horizontal part (`H^2` not above `1e-6 |m_ref|^2`: the field within 0.06 deg of the
//! vertical, where heading is undetermined anyway) the whole residual takes `k`.
//!
//! **Started from the attitude** (`PiSlerpParams::mag_bias_from_start`,
//! `CoarseGyro::mag_bias_from_start`). The first reading with a reference gives the offset that
//! makes it agree with the filter's attitude then, `m - R^T m_ref` (limited like the estimate),
//! kept in the state; with `mag_bias_from_start` it is the estimate from that reading on, and the
//! coarse-gyro switch sets the estimate to it when it first turns on. With a given start
//! attitude that is the whole offset, the heading part included, which straight flight cannot
//! reveal; it also holds the soft iron's and misalignment's error at that attitude.

use pislerp_quat::{Real, Vector3};

use super::PiSlerpState;
use crate::body_to_earth::BodyToEarth;
use crate::length_limit::limit_length;

/// How a correction moves the offset estimate.
#[derive(Clone, Copy)]
pub(super) struct MagBiasStep<R> {
    /// The loop's step fraction for the time the correction covers.
    pub k: R,
    /// The fraction of the heading-ambiguous part ([`heading_turn_fraction`]; `None`: it takes
    /// `k` like the rest).
    pub k_turn: Option<R>,
    /// Whether the first reading sets the estimate (`PiSlerpParams::mag_bias_from_start`).
    pub from_start: bool,
}

/// Updates the offset estimate with reading `m` (unless `at_rest`) and returns `m` without it.
/// The first reading's offset (`m - R^T m_ref`) is kept in the state for the coarse-gyro switch,
/// and becomes the estimate with `step.from_start`.
#[inline]
pub(super) fn remove_mag_bias<R: Real>(
    state: &mut PiSlerpState<R>,
    m: R::Vec3,
    given_ref_ned: R::Vec3,
    r: &BodyToEarth<R::Vec3>,
    step: MagBiasStep<R>,
    at_rest: bool,
) -> R::Vec3 {
    if !state.mag_bias_started {
        state.mag_bias_started = true;
        let start = reading_offset::<R>(m, given_ref_ned, r);
        state.mag_bias_start_nt = Some(start);
        if step.from_start {
            state.mag_bias_nt = start;
            return m - start;
        }
    }
    if !at_rest {
        let residual = m - state.mag_bias_nt - r.rotate_to_body(given_ref_ned);
        let step = match step.k_turn {
            Some(kt) => split_step(residual, given_ref_ned, r, step.k, kt),
            None => residual * step.k,
        };
        let max = given_ref_ned.length() * R::TWO;
        state.mag_bias_nt = limit_length(state.mag_bias_nt + step, max);
    }
    m - state.mag_bias_nt
}

/// The offset of reading `m` from the field `field_ned` seen at the attitude `r`
/// (`m - R^T m_ref`), limited to twice the field's norm: where the offset loop and the
/// magnetometer calibration start.
#[inline]
pub(super) fn reading_offset<R: Real>(m: R::Vec3, field_ned: R::Vec3, r: &BodyToEarth<R::Vec3>) -> R::Vec3 {
    limit_length(m - r.rotate_to_body(field_ned), field_ned.length() * R::TWO)
}

/// The fraction `x / (1 + x)`, `x = |omega_z| dt_s inv_turn_rad`, of the heading turned in a
/// correction: `omega_ned_z` the rate about the earth's vertical, rad/s.
#[inline]
pub(super) fn heading_turn_fraction<R: Real>(omega_ned_z: R, dt_s: R, inv_turn_rad: R) -> R {
    let x = omega_ned_z.abs() * dt_s * inv_turn_rad;
    x / (R::ONE + x)
}

/// The bias step: the residual's part along the heading-error direction `d` times `k_turn`, the
/// rest times `k` (the module's docs).
#[inline]
fn split_step<R: Real>(
    residual: R::Vec3,
    field_ned: R::Vec3,
    r: &BodyToEarth<R::Vec3>,
    k: R,
    k_turn: R,
) -> R::Vec3 {
    let h2 = field_ned.x() * field_ned.x() + field_ned.y() * field_ned.y();
    if !(h2 > field_ned.length_squared() * R::from_f64(1e-6)) {
        return residual * k;
    }
    let d = r.rotate_to_body(R::Vec3::new(-field_ned.y(), field_ned.x(), R::ZERO));
    let along = d * (residual.dot(d) / h2);
    (residual - along) * k + along * k_turn
}

#[cfg(test)]
mod tests {
    use super::{heading_turn_fraction, split_step};
    use crate::body_to_earth::BodyToEarth;
    use glam::{DQuat, DVec3};

    /// A residual made by a heading error is held without turning; one across it is learnt.
    #[test]
    fn the_heading_error_direction_waits_for_a_turn() {
        let field = DVec3::new(18_000.0, 2_000.0, 45_000.0);
        let q = DQuat::from_euler(glam::EulerRot::ZYX, 0.7, 0.1, -0.2);
        let r = BodyToEarth::<DVec3>::new(q);
        // The residual of a 0.1 deg heading error: the reading of the field turned by -0.1 deg
        // (along `d` to first order; the chord's second-order part, `psi / 2` of it, is across).
        let psi = 0.1_f64.to_radians();
        let seen = q.conjugate() * (DQuat::from_rotation_z(-psi) * field);
        let residual = seen - q.conjugate() * field;
        let step = split_step::<f64>(residual, field, &r, 0.1, 0.0);
        assert!(step.length() < 1e-4 * residual.length(), "{step}");
        // Fully learnt at k_turn = k.
        assert!((split_step::<f64>(residual, field, &r, 0.1, 0.1) - residual * 0.1).length() < 1e-9);
        // An offset along the field (no rotation makes it) is learnt at k.
        let along_field = q.conjugate() * field.normalize() * 500.0;
        assert!((split_step::<f64>(along_field, field, &r, 0.1, 0.0) - along_field * 0.1).length() < 1e-9);
        // At a magnetic pole: everything at k.
        let pole = DVec3::new(0.0, 0.0, 50_000.0);
        assert_eq!(split_step::<f64>(residual, pole, &r, 0.1, 0.0), residual * 0.1);
    }

    #[test]
    fn the_turn_fraction_grows_with_the_heading_turned() {
        assert_eq!(heading_turn_fraction(0.0_f64, 0.3, 1.0), 0.0);
        // A turn of a tenth of `turn`: about 1 - exp(-0.1).
        let k = heading_turn_fraction(-0.1_f64, 1.0, 1.0);
        assert!((k - 0.1 / 1.1).abs() < 1e-12 && (k - (1.0 - (-0.1_f64).exp())).abs() < 0.005);
        assert!(heading_turn_fraction(1e30_f64, 1.0, 1.0) <= 1.0);
    }
}
