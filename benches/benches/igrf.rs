//! pislerp-igrf benches: one field evaluation (IGRF-14 degree 13, WMM2025 degree 12; f64 and
//! f32), the cached lookup (f64 and f32), and the `world_magnetic_model` crate 1.2025 (WMM2025, f32,
//! main field) at the same points as a peer. Seeded points: geodetic latitude uniform in sin(lat), longitude
//! uniform, height 0-850 km (the peer's limit); one date (2026.3), so every evaluator's time
//! interpolation is done once, as in an estimator's steady state (each call still does the
//! whole per-point work: geodetic conversion, trigonometry, Legendre recursion, sums, rotation).
//! `igrf14_deg13_f64_vector_new_date_each_call` changes the date at every call, so it also
//! pays the time interpolation of the coefficients.

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use pislerp_igrf::{CachedField, FieldEvaluator, FieldEvaluatorF32, GeodeticPoint, GeomagneticModel};
use world_magnetic_model::GeomagneticField;
use world_magnetic_model::time::Date;
use world_magnetic_model::uom::si::angle::degree;
use world_magnetic_model::uom::si::f32::{Angle, Length};
use world_magnetic_model::uom::si::length::meter;

const YEAR: f64 = 2026.3;
const POINTS: usize = 1024;

/// The seeded points (`pislerp_benches::geodetic_points`, as `examples/igrf_best_of.rs`).
fn points() -> Vec<GeodeticPoint> {
    pislerp_benches::geodetic_points(POINTS, 0x9E37_79B9_7F4A_7C15)
        .into_iter()
        .map(|[lat, lon, h]| GeodeticPoint::new(lat, lon, h))
        .collect()
}

fn bench(c: &mut Criterion) {
    let pts = points();
    let igrf = GeomagneticModel::igrf14();
    let wmm = GeomagneticModel::wmm2025();
    let mut g = c.benchmark_group("igrf");
    g.measurement_time(Duration::from_secs(3)).warm_up_time(Duration::from_secs(1));

    let mut run = |name: &str, f: &mut dyn FnMut(&GeodeticPoint) -> f64| {
        let mut i = 0;
        g.bench_function(name, |b| {
            b.iter(|| {
                i = (i + 1) % POINTS;
                black_box(f(black_box(&pts[i])))
            })
        });
    };

    let mut e = FieldEvaluator::new(&igrf);
    run("igrf14_deg13_f64_vector", &mut |p| e.field_vector(p, YEAR).unwrap().north_nt);
    // The same evaluation at a new date every call (2026.3 plus a different multiple of 1e-9 yr
    // each time): the time interpolation of the coefficients is redone per call.
    let mut e = FieldEvaluator::new(&igrf);
    let mut calls = 0u64;
    run("igrf14_deg13_f64_vector_new_date_each_call", &mut |p| {
        calls += 1;
        e.field_vector(p, YEAR + (calls % 1_000_000) as f64 * 1e-9).unwrap().north_nt
    });
    let mut e = FieldEvaluator::new(&igrf);
    run("igrf14_deg13_f64_elements_no_sv", &mut |p| e.field_main(p, YEAR).unwrap().declination_deg);
    let mut e = FieldEvaluator::new(&igrf);
    run("igrf14_deg13_f64_elements_with_sv", &mut |p| e.field(p, YEAR).unwrap().declination_deg);
    let mut e = FieldEvaluatorF32::new(&igrf);
    run("igrf14_deg13_f32_vector", &mut |p| f64::from(e.field_vector(p, YEAR).unwrap().north_nt));
    let mut e = FieldEvaluatorF32::new(&igrf);
    run("igrf14_deg13_f32_elements_with_sv", &mut |p| f64::from(e.field(p, YEAR).unwrap().declination_deg));
    let mut e = FieldEvaluator::new(&wmm);
    run("wmm2025_deg12_f64_vector", &mut |p| e.field_vector(p, YEAR).unwrap().north_nt);
    let mut e = FieldEvaluatorF32::new(&wmm);
    run("wmm2025_deg12_f32_vector", &mut |p| f64::from(e.field_vector(p, YEAR).unwrap().north_nt));
    let mut e = FieldEvaluator::new(&wmm);
    run("wmm2025_deg12_f64_elements_with_sv", &mut |p| e.field(p, YEAR).unwrap().declination_deg);

    let peer_date = Date::from_ordinal_date(2026, 110).unwrap(); // 2026.3
    run("peer_world_magnetic_model_wmm2025_f32", &mut |p| {
        let f = GeomagneticField::new(
            Length::new::<meter>(p.height_m as f32),
            Angle::new::<degree>(p.lat_deg as f32),
            Angle::new::<degree>(p.lon_deg as f32),
            peer_date,
        )
        .unwrap();
        f64::from(f.x().value)
    });

    // Cached lookup on a UAV track: 0.01 s steps at 30 m/s, 10 nT tolerance (mostly hits).
    let mut cache = CachedField::new(&igrf, 10.0).unwrap();
    let track: Vec<GeodeticPoint> =
        (0..10_000).map(|k| GeodeticPoint::new(-23.5 + 0.3 * k as f64 / 111_000.0, -46.6, 800.0)).collect();
    let mut k = 0;
    g.bench_function("igrf14_cached_lookup_f64_tol10nt", |b| {
        b.iter(|| {
            k = (k + 1) % track.len();
            black_box(cache.field(black_box(&track[k]), YEAR).unwrap().north_nt)
        })
    });
    let mut cache32 = pislerp_igrf::CachedFieldF32::with_precision(&igrf, 10.0).unwrap();
    g.bench_function("igrf14_cached_lookup_f32_tol10nt", |b| {
        b.iter(|| {
            k = (k + 1) % track.len();
            black_box(cache32.field(black_box(&track[k]), YEAR).unwrap().north_nt)
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
