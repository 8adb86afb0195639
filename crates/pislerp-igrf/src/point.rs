//! Input positions: geodetic (WGS84) and geocentric spherical, and their checks.

use crate::error::GeomagError;

/// WGS84 semi-major axis, m.
pub const WGS84_A_M: f64 = 6_378_137.0;
/// WGS84 flattening.
pub const WGS84_F: f64 = 1.0 / 298.257_223_563;
/// WGS84 first eccentricity squared, `f (2 - f)`.
pub const WGS84_E2: f64 = WGS84_F * (2.0 - WGS84_F);
/// Geomagnetic reference radius of IGRF and WMM, m.
pub const REFERENCE_RADIUS_M: f64 = 6_371_200.0;
/// Lowest accepted height above the ellipsoid, m (-100 km: far below any use, well above the
/// centre; the models describe the core field outside its sources and are meaningless deeper).
pub const MIN_HEIGHT_M: f64 = -100_000.0;
/// Highest accepted height, m (10^9 m, beyond the Moon). Above it `f32` arithmetic overflows.
pub const MAX_HEIGHT_M: f64 = 1.0e9;

/// A WGS84 geodetic position.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct GeodeticPoint {
    /// Geodetic latitude, degrees, in [-90, 90].
    pub lat_deg: f64,
    /// Longitude, degrees east, in [-720, 720] (wrapped by the trigonometry).
    pub lon_deg: f64,
    /// Height above the WGS84 ellipsoid, m, in [[`MIN_HEIGHT_M`], [`MAX_HEIGHT_M`]].
    pub height_m: f64,
}

impl GeodeticPoint {
    /// A point from latitude and longitude in degrees and height in metres.
    pub const fn new(lat_deg: f64, lon_deg: f64, height_m: f64) -> Self {
        Self { lat_deg, lon_deg, height_m }
    }

    /// Checks the ranges; see the field docs.
    pub fn validate(&self) -> Result<(), GeomagError> {
        if !self.lat_deg.is_finite() {
            return Err(GeomagError::NonFinite { what: "latitude" });
        }
        if !self.lon_deg.is_finite() {
            return Err(GeomagError::NonFinite { what: "longitude" });
        }
        if !self.height_m.is_finite() {
            return Err(GeomagError::NonFinite { what: "height" });
        }
        if !(-90.0..=90.0).contains(&self.lat_deg) {
            return Err(GeomagError::LatitudeOutOfRange { lat_deg: self.lat_deg });
        }
        if !(-720.0..=720.0).contains(&self.lon_deg) {
            return Err(GeomagError::LongitudeOutOfRange { lon_deg: self.lon_deg });
        }
        if !(MIN_HEIGHT_M..=MAX_HEIGHT_M).contains(&self.height_m) {
            return Err(GeomagError::HeightOutOfRange {
                height_m: self.height_m,
                min_m: MIN_HEIGHT_M,
                max_m: MAX_HEIGHT_M,
            });
        }
        Ok(())
    }
}

/// A geocentric spherical position (as the official IGRF test tables give it).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct GeocentricPoint {
    /// Distance from the Earth's centre, m, > 0 (at most [`MAX_HEIGHT_M`] + the Earth's radius).
    pub radius_m: f64,
    /// Geocentric colatitude, degrees, in [0, 180].
    pub colatitude_deg: f64,
    /// Longitude, degrees east, in [-720, 720].
    pub lon_deg: f64,
}

impl GeocentricPoint {
    /// Checks the ranges; see the field docs.
    pub fn validate(&self) -> Result<(), GeomagError> {
        if !self.radius_m.is_finite() {
            return Err(GeomagError::NonFinite { what: "radius" });
        }
        if !self.colatitude_deg.is_finite() {
            return Err(GeomagError::NonFinite { what: "colatitude" });
        }
        if !self.lon_deg.is_finite() {
            return Err(GeomagError::NonFinite { what: "longitude" });
        }
        if !(0.0..=180.0).contains(&self.colatitude_deg) {
            return Err(GeomagError::LatitudeOutOfRange { lat_deg: 90.0 - self.colatitude_deg });
        }
        if !(-720.0..=720.0).contains(&self.lon_deg) {
            return Err(GeomagError::LongitudeOutOfRange { lon_deg: self.lon_deg });
        }
        if self.radius_m <= 0.0 || self.radius_m > MAX_HEIGHT_M + WGS84_A_M {
            return Err(GeomagError::RadiusOutOfRange { radius_m: self.radius_m });
        }
        Ok(())
    }
}
