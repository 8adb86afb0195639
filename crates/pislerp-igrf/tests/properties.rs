//! Properties of the evaluator: finiteness and identities (proptest), the analytic dipole,
//! the poles, heights, bad input, f32 accuracy, secular variation against finite differences.

use pislerp_igrf::{
    FieldEvaluator, FieldEvaluatorF32, GeocentricPoint, GeodeticPoint, GeomagError, GeomagneticModel,
};
use proptest::prelude::*;

fn igrf() -> GeomagneticModel {
    GeomagneticModel::igrf14()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    #[test]
    fn elements_are_finite_consistent_and_in_range(
        lat in -90.0f64..=90.0, lon in -540.0f64..540.0, h in -1000.0f64..5.0e6, year in 1900.0f64..=2030.0,
    ) {
        let mut e = FieldEvaluator::new(&igrf());
        let b = e.field(&GeodeticPoint::new(lat, lon, h), year).unwrap();
        let all = [b.north_nt, b.east_nt, b.down_nt, b.horizontal_nt, b.total_nt, b.declination_deg,
            b.inclination_deg, b.north_sv_nt_yr, b.east_sv_nt_yr, b.down_sv_nt_yr, b.horizontal_sv_nt_yr,
            b.total_sv_nt_yr, b.declination_sv_deg_yr, b.inclination_sv_deg_yr];
        prop_assert!(all.iter().all(|v| v.is_finite()));
        let h2 = b.north_nt * b.north_nt + b.east_nt * b.east_nt;
        prop_assert!((b.horizontal_nt * b.horizontal_nt - h2).abs() <= 1e-9 * h2.max(1.0));
        prop_assert!(b.total_nt >= b.horizontal_nt);
        prop_assert!(b.declination_deg > -180.0 && b.declination_deg <= 180.0);
        prop_assert!((-90.0..=90.0).contains(&b.inclination_deg));
        prop_assert!(!b.extrapolated);
    }

    #[test]
    fn degree_one_equals_the_analytic_dipole(
        colat in 0.0f64..=180.0, lon in -180.0f64..180.0, r_km in 5000.0f64..40000.0, year in 1900.0f64..=2030.0,
    ) {
        let model = igrf();
        let mut e = FieldEvaluator::with_max_degree(&model, 1).unwrap();
        let b = e.field_geocentric(&GeocentricPoint { radius_m: r_km * 1e3, colatitude_deg: colat, lon_deg: lon }, year).unwrap();
        let c = model.coefficients_at(year, false).unwrap();
        let m = [c.gh[1][0], c.gh[1][1], c.gh[0][0]]; // (g11, h11, g10)
        let (st, ct) = colat.to_radians().sin_cos();
        let (sl, cl) = lon.to_radians().sin_cos();
        let rhat = [st * cl, st * sl, ct];
        let k = (6371.2 / r_km).powi(3);
        let mdotr = m[0] * rhat[0] + m[1] * rhat[1] + m[2] * rhat[2];
        let bvec: Vec<f64> = rhat.iter().zip(&m).map(|(r, mi)| k * (3.0 * mdotr * r - mi)).collect();
        let north = [-ct * cl, -ct * sl, st];
        let east = [-sl, cl, 0.0];
        let dot = |u: [f64; 3]| u[0] * bvec[0] + u[1] * bvec[1] + u[2] * bvec[2];
        let expect = [dot(north), dot(east), -dot(rhat)];
        let got = [b.north_nt, b.east_nt, b.down_nt];
        for (g, x) in got.iter().zip(&expect) {
            prop_assert!((g - x).abs() <= 1e-9 * 30000.0 * k.max(1e-3), "{} vs {}", g, x);
        }
    }

    #[test]
    fn f32_path_within_one_nanotesla(
        lat in -90.0f64..=90.0, lon in -180.0f64..180.0, h in -1000.0f64..2.0e6, year in 1900.0f64..=2030.0,
    ) {
        let model = igrf();
        let p = GeodeticPoint::new(lat, lon, h);
        let b64 = FieldEvaluator::new(&model).field(&p, year).unwrap();
        let b32 = FieldEvaluatorF32::new(&model).field(&p, year).unwrap();
        for (a, b) in [(b64.north_nt, b32.north_nt), (b64.east_nt, b32.east_nt), (b64.down_nt, b32.down_nt)] {
            prop_assert!((a - f64::from(b)).abs() < 1.0, "{a} vs {b}");
        }
    }
}

#[test]
fn f32_worst_case_over_a_grid() {
    let model = igrf();
    let mut e64 = FieldEvaluator::new(&model);
    let mut e32 = FieldEvaluatorF32::new(&model);
    let mut worst = 0.0f64;
    for year in [1900.0, 1962.3, 2025.0, 2030.0] {
        for h in [-1000.0, 0.0, 400e3, 3000e3] {
            for i in 0..=36 {
                for j in 0..36 {
                    let p = GeodeticPoint::new(-90.0 + 5.0 * f64::from(i), -180.0 + 10.0 * f64::from(j), h);
                    let a = e64.field_vector(&p, year).unwrap().to_array();
                    let b = e32.field_vector(&p, year).unwrap().to_array();
                    for (x, y) in a.iter().zip(&b) {
                        worst = worst.max((x - f64::from(*y)).abs());
                    }
                }
            }
        }
    }
    eprintln!("f32 worst |difference| on the grid: {worst:.4} nT");
    assert!(worst < 1.0, "{worst}");
}

#[test]
fn poles_are_finite_and_continuous() {
    let model = igrf();
    let mut e = FieldEvaluator::new(&model);
    for pole in [90.0, -90.0] {
        for lon in [0.0, 37.0, -120.0] {
            for h in [0.0, 100e3] {
                let at = e.field(&GeodeticPoint::new(pole, lon, h), 2024.3).unwrap();
                let near_lat = if pole > 0.0 { pole - 1e-9 } else { pole + 1e-9 };
                let near = e.field(&GeodeticPoint::new(near_lat, lon, h), 2024.3).unwrap();
                let near11 = if pole > 0.0 { pole - 1e-4 } else { pole + 1e-4 }; // ~11 m away
                let further = e.field(&GeodeticPoint::new(near11, lon, h), 2024.3).unwrap();
                for (a, b, c) in [
                    (at.north_nt, near.north_nt, further.north_nt),
                    (at.east_nt, near.east_nt, further.east_nt),
                    (at.down_nt, near.down_nt, further.down_nt),
                    (at.north_sv_nt_yr, near.north_sv_nt_yr, further.north_sv_nt_yr),
                    (at.east_sv_nt_yr, near.east_sv_nt_yr, further.east_sv_nt_yr),
                ] {
                    assert!(a.is_finite() && b.is_finite());
                    assert!((a - b).abs() < 1e-5, "pole {pole} lon {lon}: {a} vs {b}");
                    assert!((a - c).abs() < 1.0, "pole {pole} lon {lon}: {a} vs {c} at 11 m");
                }
            }
        }
        // At the pole the horizontal vector is the same for every longitude; only the frame
        // (which way "north" points) turns with the meridian.
        let h0 = e.field(&GeodeticPoint::new(pole, 0.0, 0.0), 2024.3).unwrap();
        for lon in [10.0, 90.0, 200.0] {
            let h1 = e.field(&GeodeticPoint::new(pole, lon, 0.0), 2024.3).unwrap();
            assert!((h0.horizontal_nt - h1.horizontal_nt).abs() < 1e-6);
            assert!((h0.down_nt - h1.down_nt).abs() < 1e-6);
        }
    }
}

#[test]
fn heights_from_minus_one_km_to_thousands_of_km() {
    let model = igrf();
    let mut e = FieldEvaluator::new(&model);
    let mut last = f64::INFINITY;
    for h in [-1000.0, 0.0, 10e3, 1000e3, 5000e3, 20000e3, 100000e3] {
        let b = e.field(&GeodeticPoint::new(-23.5, -46.6, h), 2013.5).unwrap();
        assert!(b.total_nt.is_finite() && b.total_nt > 0.0);
        assert!(b.total_nt < last, "field must fall with height");
        last = b.total_nt;
    }
    // Far away the field is the dipole's, falling as r^-3.
    let f1 = e.field(&GeodeticPoint::new(0.0, 0.0, 60000e3), 2013.5).unwrap().total_nt;
    let f2 = e.field(&GeodeticPoint::new(0.0, 0.0, 2.0 * 60000e3 + 6378.137e3), 2013.5).unwrap().total_nt;
    assert!((f1 / f2 - 8.0).abs() < 0.1, "{}", f1 / f2);
}

#[test]
fn bad_input_is_an_error_not_a_panic() {
    let model = igrf();
    let mut e = FieldEvaluator::new(&model);
    let p = GeodeticPoint::new(10.0, 20.0, 0.0);
    let err = |lat: f64, lon: f64, h: f64, y: f64| {
        FieldEvaluator::new(&model).field(&GeodeticPoint::new(lat, lon, h), y)
    };
    assert!(matches!(err(95.0, 0.0, 0.0, 2020.0), Err(GeomagError::LatitudeOutOfRange { .. })));
    assert!(matches!(err(-90.001, 0.0, 0.0, 2020.0), Err(GeomagError::LatitudeOutOfRange { .. })));
    assert!(matches!(err(f64::NAN, 0.0, 0.0, 2020.0), Err(GeomagError::NonFinite { .. })));
    assert!(matches!(err(0.0, f64::INFINITY, 0.0, 2020.0), Err(GeomagError::NonFinite { .. })));
    assert!(matches!(err(0.0, 0.0, f64::NAN, 2020.0), Err(GeomagError::NonFinite { .. })));
    assert!(matches!(err(0.0, 0.0, 0.0, f64::NAN), Err(GeomagError::NonFinite { .. })));
    assert!(matches!(err(0.0, 0.0, -200e3, 2020.0), Err(GeomagError::HeightOutOfRange { .. })));
    assert!(matches!(err(0.0, 0.0, 2e9, 2020.0), Err(GeomagError::HeightOutOfRange { .. })));
    let too_high = err(0.0, 0.0, 1e10, 2020.0).unwrap_err().to_string();
    assert!(too_high.contains("outside") && !too_high.contains("below"), "{too_high}");
    assert!(matches!(err(0.0, 1e300, 0.0, 2020.0), Err(GeomagError::LongitudeOutOfRange { .. })));
    assert!(matches!(err(0.0, -721.0, 0.0, 2020.0), Err(GeomagError::LongitudeOutOfRange { .. })));
    assert!(matches!(err(0.0, 0.0, 0.0, 2031.0), Err(GeomagError::DateOutOfRange { .. })));
    assert!(matches!(err(0.0, 0.0, 0.0, 1899.0), Err(GeomagError::DateOutOfRange { .. })));
    let geo = |r: f64, c: f64| {
        FieldEvaluator::new(&model)
            .field_geocentric(&GeocentricPoint { radius_m: r, colatitude_deg: c, lon_deg: 0.0 }, 2020.0)
    };
    assert!(matches!(geo(0.0, 10.0), Err(GeomagError::RadiusOutOfRange { .. })));
    assert!(matches!(geo(-1.0, 10.0), Err(GeomagError::RadiusOutOfRange { .. })));
    assert!(matches!(geo(6.4e6, 181.0), Err(GeomagError::LatitudeOutOfRange { .. })));
    // The evaluator still works after errors.
    assert!(e.field(&p, 2031.0).is_err());
    assert!(e.field(&p, 2020.0).is_ok());
    // Extrapolation is opt-in and flagged.
    let mut x = FieldEvaluator::new(&model).allow_extrapolation(true);
    let b = x.field(&p, 2032.0).unwrap();
    assert!(b.extrapolated && b.total_nt.is_finite());
    assert!(!x.field(&p, 2029.0).unwrap().extrapolated);
}

#[test]
fn secular_variation_equals_the_time_derivative() {
    let model = igrf();
    let mut e = FieldEvaluator::new(&model);
    for (lat, lon, h, year) in
        [(45.0, 10.0, 0.0, 1987.3), (-70.0, 140.0, 300e3, 2012.6), (5.0, -60.0, 0.0, 2027.0)]
    {
        let p = GeodeticPoint::new(lat, lon, h);
        let b = e.field(&p, year).unwrap();
        let (lo, hi) = (e.field(&p, year - 0.01).unwrap(), e.field(&p, year + 0.01).unwrap());
        let fd = |f: fn(&pislerp_igrf::FieldElements) -> f64| (f(&hi) - f(&lo)) / 0.02;
        assert!((fd(|e| e.north_nt) - b.north_sv_nt_yr).abs() < 1e-6);
        assert!((fd(|e| e.east_nt) - b.east_sv_nt_yr).abs() < 1e-6);
        assert!((fd(|e| e.down_nt) - b.down_sv_nt_yr).abs() < 1e-6);
        assert!((fd(|e| e.horizontal_nt) - b.horizontal_sv_nt_yr).abs() < 1e-3);
        assert!((fd(|e| e.total_nt) - b.total_sv_nt_yr).abs() < 1e-3);
        assert!((fd(|e| e.declination_deg) - b.declination_sv_deg_yr).abs() < 1e-5);
        assert!((fd(|e| e.inclination_deg) - b.inclination_sv_deg_yr).abs() < 1e-5);
    }
}

#[test]
fn geocentric_and_geodetic_agree_on_the_equator_at_sea_level() {
    // On the equator at h = 0 the geodetic and geocentric verticals coincide and r = a.
    let model = igrf();
    let mut e = FieldEvaluator::new(&model);
    let a = e.field(&GeodeticPoint::new(0.0, 33.0, 0.0), 2015.0).unwrap();
    let b = e
        .field_geocentric(
            &GeocentricPoint { radius_m: 6_378_137.0, colatitude_deg: 90.0, lon_deg: 33.0 },
            2015.0,
        )
        .unwrap();
    assert!((a.north_nt - b.north_nt).abs() < 1e-8);
    assert!((a.east_nt - b.east_nt).abs() < 1e-8);
    assert!((a.down_nt - b.down_nt).abs() < 1e-8);
}

#[test]
fn wmm_and_igrf_agree_roughly_in_2025() {
    // Two independent models of the same field: agreement to ~100 nT is the expected scatter.
    let p = GeodeticPoint::new(-23.5, -46.6, 800.0);
    let a = GeomagneticModel::igrf14().field(&p, 2026.0).unwrap();
    let b = GeomagneticModel::wmm2025().field(&p, 2026.0).unwrap();
    assert!((a.total_nt - b.total_nt).abs() < 150.0, "{} vs {}", a.total_nt, b.total_nt);
}
