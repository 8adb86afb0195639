//! Instructions per IGRF-14 degree-13 f64 evaluation, for callgrind (load-independent):
//!
//! `valgrind --tool=callgrind --toggle-collect='*run_evaluations*' target/release/examples/igrf_instructions [new-date | wmm | peer]`
//!
//! Runs `field_vector` at the 1,024 seeded points of `benches/benches/igrf.rs`: by default at one
//! date (the coefficients interpolated once, before the counted loop), with `new-date` at a
//! different date every call (as the bench `igrf14_deg13_f64_vector_new_date_each_call`), with
//! `wmm` the WMM2025 degree-12 f64 vector (as `wmm2025_deg12_f64_vector`), with `peer` the
//! `world_magnetic_model` crate's WMM2025 evaluation at the same points and date (as
//! `peer_world_magnetic_model_wmm2025_f32`). Divide callgrind's count by 1,024.

use std::hint::black_box;

use pislerp_igrf::{FieldEvaluator, GeodeticPoint, GeomagneticModel};
use world_magnetic_model::GeomagneticField;
use world_magnetic_model::time::Date;
use world_magnetic_model::uom::si::angle::degree;
use world_magnetic_model::uom::si::f32::{Angle, Length};
use world_magnetic_model::uom::si::length::meter;

const YEAR: f64 = 2026.3;

#[inline(never)]
fn run_evaluations(e: &mut FieldEvaluator, pts: &[GeodeticPoint], new_date: bool) -> f64 {
    let mut acc = 0.0;
    for (k, p) in pts.iter().enumerate() {
        let year = if new_date { YEAR + (k + 1) as f64 * 1e-9 } else { YEAR };
        acc += e.field_vector(black_box(p), black_box(year)).unwrap().north_nt;
    }
    acc
}

#[inline(never)]
fn run_evaluations_of_the_peer(pts: &[GeodeticPoint], date: Date) -> f64 {
    let mut acc = 0.0;
    for p in pts {
        let f = GeomagneticField::new(
            Length::new::<meter>(black_box(p.height_m) as f32),
            Angle::new::<degree>(black_box(p.lat_deg) as f32),
            Angle::new::<degree>(black_box(p.lon_deg) as f32),
            date,
        )
        .unwrap();
        acc += f64::from(f.x().value);
    }
    acc
}

fn main() {
    let mode = std::env::args().nth(1).unwrap_or_default();
    let new_date = mode == "new-date";
    let pts: Vec<GeodeticPoint> = pislerp_benches::geodetic_points(1024, 0x9E37_79B9_7F4A_7C15)
        .into_iter()
        .map(|[lat, lon, h]| GeodeticPoint::new(lat, lon, h))
        .collect();
    if mode == "peer" {
        let date = Date::from_ordinal_date(2026, 110).unwrap(); // 2026.3
        println!("{}", black_box(run_evaluations_of_the_peer(&pts, date)));
        return;
    }
    let model = if mode == "wmm" { GeomagneticModel::wmm2025() } else { GeomagneticModel::igrf14() };
    let mut e = FieldEvaluator::new(&model);
    e.field_vector(&pts[0], YEAR).unwrap();
    println!("{}", black_box(run_evaluations(&mut e, &pts, new_date)));
}
