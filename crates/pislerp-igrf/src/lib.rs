#![doc = include_str!("../README.md")]
//!
//! # Crate overview
//!
//! pislerp-igrf: the Earth's main magnetic field from IGRF-14 or WMM2025, exact and fast.
//!
//! The estimator of the paper (COBEM 2013, eqs. 6-7) references its magnetometer against the
//! IGRF field `B = -grad V` at the aircraft's position and date. This crate loads models from
//! their standard coefficient files (SHC for IGRF, COF for WMM; IGRF-14 and WMM2025 embedded),
//! interpolates them in time as the official programs do, and evaluates the field vector, the
//! derived elements (H, F, D, I) and their secular variation at a WGS84 geodetic (or geocentric)
//! point, in `f64` or `f32`, without allocation per call. [`CachedField`] skips re-evaluation
//! while the position and date have not moved enough to change the field by a set tolerance.
//!
//! Examples: the quick start above.
//!
//! Depends on: `thiserror` (error types) and `wide` (safe SSE2 `f64x2`/`f32x4` pairs for the
//! synthesis, the trigonometry and the time interpolation); no internal crates.

pub mod cache;
pub mod date;
pub mod elements;
pub mod error;
pub mod evaluator;
pub mod model;
pub mod point;
pub mod real;
pub(crate) mod synthesis;
pub(crate) mod trig;

pub use cache::{CachedField, CachedFieldF32};
pub use date::{decimal_year_from_ymd, parse_date};
pub use elements::{FieldElements, FieldVector};
pub use error::{ConfigError, DateError, GeomagError, ParseError};
pub use evaluator::{Evaluator, FieldEvaluator, FieldEvaluatorF32};
pub use model::GeomagneticModel;
pub use point::{GeocentricPoint, GeodeticPoint, MAX_HEIGHT_M, MIN_HEIGHT_M, REFERENCE_RADIUS_M};
pub use real::Real;

impl GeomagneticModel {
    /// Field elements at a geodetic point and decimal year (f64, full degree, no extrapolation).
    ///
    /// Convenience form that builds an evaluator per call; for repeated calls keep a
    /// [`FieldEvaluator`] (see [`GeomagneticModel::evaluator`]).
    pub fn field(&self, point: &GeodeticPoint, year: f64) -> Result<FieldElements, GeomagError> {
        FieldEvaluator::new(self).field(point, year)
    }

    /// A reusable f64 evaluator of this model.
    pub fn evaluator(&self) -> FieldEvaluator {
        FieldEvaluator::new(self)
    }
}
