//! The field direction the gradient and complementary baselines compare the magnetometer with.

use pislerp_quat::{Quaternion, Real, Vector3};

/// The earth-frame reference direction of the field for an estimate `q` and a body-frame reading
/// `mag_unit` (unit): as in Madgwick's and Mahony's filters, the measured field rotated to the earth
/// frame, `h = q m q*`, flattened to the magnetic meridian, `b = (sqrt(h_x^2 + h_y^2), 0, h_z)`, so
/// the inclination never tilts the estimate. When the geomagnetic reference is known its
/// declination `D` turns `b` from magnetic to true north: `(b_x cos D, b_x sin D, b_z)`.
///
/// Note: the widely copied C code of Madgwick's filter (MadgwickAHRS.c) computes
/// `_2bx = sqrt(h_x^2 + h_y^2)` where `2 b_x` is meant, halving the reference (BROAD's bug report);
/// here `b` is computed directly and is a unit vector like the reading.
#[inline]
pub(crate) fn reference_direction<Q: Quaternion>(
    q: Q,
    mag_unit: Q::Vec3,
    mag_ref: Option<Q::Vec3>,
) -> Q::Vec3 {
    let h = q * mag_unit;
    let bx = (h.x() * h.x() + h.y() * h.y()).sqrt();
    match mag_ref {
        Some(r) => {
            let hr = (r.x() * r.x() + r.y() * r.y()).sqrt();
            if hr > Q::Real::ZERO && hr.is_finite() {
                let (cos_d, sin_d) = (r.x() / hr, r.y() / hr);
                return Q::Vec3::new(bx * cos_d, bx * sin_d, h.z());
            }
            Q::Vec3::new(bx, Q::Real::ZERO, h.z())
        }
        None => Q::Vec3::new(bx, Q::Real::ZERO, h.z()),
    }
}

/// `v / |v|` for a vector already checked usable.
#[inline]
pub(crate) fn unit<V: Vector3>(v: V) -> V {
    v * (V::Real::ONE / v.length())
}
