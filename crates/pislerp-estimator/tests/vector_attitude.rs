//! The earth-frame constructions equal the body-frame ones they replace in the filter's step:
//! `gravity_first_ned(q a, q m, r) q == gravity_first(a, m, up, r)` and
//! `level_correction_ned(u) == rotation_between(u, up)`, for every attitude, including the
//! cancellation-prone region near upside down where the earth-frame form defers.

use glam::{DQuat, DVec3, Quat, Vec3};
use pislerp_estimator::{gravity_first, gravity_first_ned, level_correction_ned};
use pislerp_quat::{angle_between, rotation_between};
use proptest::prelude::*;

const UP: DVec3 = DVec3::new(0.0, 0.0, -1.0);

fn unit_quat() -> impl Strategy<Value = DQuat> {
    (-1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64)
        .prop_filter("non-zero", |(w, x, y, z)| w * w + x * x + y * y + z * z > 1e-3)
        .prop_map(|(w, x, y, z)| DQuat::from_xyzw(x, y, z, w).normalize())
}

fn vector(scale: f64) -> impl Strategy<Value = DVec3> {
    (-1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64)
        .prop_filter("non-zero", |(x, y, z)| x * x + y * y + z * z > 1e-2)
        .prop_map(move |(x, y, z)| DVec3::new(x, y, z) * scale)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(3000))]

    #[test]
    fn gravity_first_in_the_earth_frame_is_the_body_frame_construction(
        q in unit_quat(), acc in vector(9.8), mag in vector(40_000.0), mag_ref in vector(40_000.0)
    ) {
        let body = gravity_first(acc, mag, UP, mag_ref);
        let earth = gravity_first_ned(q * acc, q * mag, mag_ref).map(|c| c * q);
        match (body, earth) {
            (Some(b), Some(e)) => prop_assert!(angle_between(b, e) < 1e-9, "{b:?} vs {e:?}"),
            (None, None) => {}
            // Within rounding of the "field vertical" threshold the two may decide differently.
            (b, e) => prop_assert!(false, "one construction failed: {b:?} vs {e:?}"),
        }
    }

    #[test]
    fn level_correction_is_the_rotation_onto_up(u in vector(9.8)) {
        let a = level_correction_ned(u).unwrap();
        let b = rotation_between(u, UP).unwrap();
        prop_assert!(angle_between(a, b) < 1e-12);
        prop_assert!((a * u).normalize().distance(UP) < 1e-12);
    }
}

#[test]
fn level_correction_near_upside_down_defers_to_rotation_between() {
    for u in [DVec3::new(0.0, 0.0, 9.8), DVec3::new(1e-9, 0.0, 9.8), DVec3::new(4.0, -1.0, 9.0)] {
        let a = level_correction_ned(u).unwrap();
        let b = rotation_between(u, UP).unwrap();
        assert!(angle_between(a, b) < 1e-12, "{u}: {a:?} vs {b:?}");
        assert!((a * u).normalize().distance(UP) < 1e-9, "{u}");
    }
}

#[test]
fn level_correction_of_level_is_identity() {
    let q = level_correction_ned(DVec3::new(0.0, 0.0, -9.8)).unwrap();
    assert_eq!(q, DQuat::IDENTITY);
}

#[test]
fn level_correction_rejects_zero_and_nan() {
    assert!(level_correction_ned(DVec3::ZERO).is_none());
    assert!(level_correction_ned(DVec3::new(f64::NAN, 0.0, -9.8)).is_none());
    assert!(level_correction_ned(Vec3::new(0.0, f32::INFINITY, -9.8)).is_none());
}

#[test]
fn gravity_first_ned_with_a_vertical_field_has_no_heading() {
    // At a magnetic pole the field is vertical: no heading (None), as in the body frame.
    let c = gravity_first_ned(DVec3::new(0.0, 0.0, -9.8), DVec3::new(0.0, 0.0, 50_000.0), DVec3::Z * 5e4);
    assert!(c.is_none());
}

#[test]
fn gravity_first_ned_f32_agrees_with_f64() {
    let q = DQuat::from_euler(glam::EulerRot::ZYX, 1.1, 0.3, -0.7);
    let (acc, mag, r) =
        (DVec3::new(1.0, -2.0, -9.5), DVec3::new(2e4, 5e3, -1.4e4), DVec3::new(1.67e4, -6.4e3, -1.45e4));
    let c64 = gravity_first_ned(q * acc, q * mag, r).unwrap();
    let c32 = gravity_first_ned((q * acc).as_vec3(), (q * mag).as_vec3(), r.as_vec3()).unwrap();
    let c32_as_64 = DQuat::from_xyzw(c32.x as f64, c32.y as f64, c32.z as f64, c32.w as f64);
    assert!(angle_between(c64, c32_as_64) < 1e-6);
    let _: Quat = c32;
}
