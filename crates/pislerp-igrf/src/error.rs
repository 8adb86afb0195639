//! Errors of the crate: coefficient-file parsing, date parsing, and evaluation input checks.

use thiserror::Error;

/// A malformed coefficient file (SHC or COF). `line` is 1-based and names the offending line.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("{source_name}: line {line}: {message}")]
pub struct ParseError {
    /// Name of the file or embedded model being read (for the message only).
    pub source_name: String,
    /// 1-based line number of the fault (the last line + 1 when the file ends too early).
    pub line: usize,
    /// What was wrong and what was expected.
    pub message: String,
}

/// A date string that is neither a decimal year (`2013.5`) nor an ISO date (`2013-07-01`).
#[derive(Debug, Clone, PartialEq, Eq, Error)]
#[error("bad date `{input}`: {reason} (expected a decimal year such as 2013.5 or an ISO date YYYY-MM-DD)")]
pub struct DateError {
    /// The text that was given.
    pub input: String,
    /// Why it was rejected.
    pub reason: String,
}

/// Input rejected by a field evaluation. Evaluation never panics; every bad input is one of these.
#[derive(Debug, Clone, Copy, PartialEq, Error)]
pub enum GeomagError {
    /// The date lies outside the model's validity and extrapolation was not allowed.
    #[error(
        "date {year} is outside the model's range [{valid_from}, {valid_to}] (extrapolation not enabled)"
    )]
    DateOutOfRange {
        /// Requested decimal year.
        year: f64,
        /// First valid decimal year.
        valid_from: f64,
        /// Last valid decimal year.
        valid_to: f64,
    },
    /// Geodetic latitude outside [-90, 90] degrees (or geocentric colatitude outside [0, 180]).
    #[error("latitude {lat_deg} deg is outside [-90, 90]")]
    LatitudeOutOfRange {
        /// The latitude given (for geocentric input: 90 - colatitude).
        lat_deg: f64,
    },
    /// Longitude outside [-720, 720] degrees (a value that far out is not an angle anyone meant).
    #[error("longitude {lon_deg} deg is outside [-720, 720]")]
    LongitudeOutOfRange {
        /// The longitude given.
        lon_deg: f64,
    },
    /// Height above the ellipsoid outside [[`crate::MIN_HEIGHT_M`], [`crate::MAX_HEIGHT_M`]].
    #[error("height {height_m} m is outside the supported heights [{min_m}, {max_m}] m")]
    HeightOutOfRange {
        /// The height given, metres.
        height_m: f64,
        /// The lowest accepted height, metres.
        min_m: f64,
        /// The highest accepted height, metres.
        max_m: f64,
    },
    /// Geocentric radius not strictly positive (at or below the Earth's centre).
    #[error("geocentric radius {radius_m} m is not above the Earth's centre")]
    RadiusOutOfRange {
        /// The radius given, metres.
        radius_m: f64,
    },
    /// A NaN or infinite coordinate or date.
    #[error("non-finite input: {what}")]
    NonFinite {
        /// Which input was not finite.
        what: &'static str,
    },
}

/// A bad configuration of a [`crate::CachedField`] or an evaluator.
#[derive(Debug, Clone, Copy, PartialEq, Error)]
pub enum ConfigError {
    /// The cache tolerance must be finite and strictly positive (nT).
    #[error("cache tolerance {tolerance_nt} nT must be finite and > 0")]
    BadTolerance {
        /// The tolerance given.
        tolerance_nt: f64,
    },
    /// A truncation degree of zero, or above the model's maximum degree.
    #[error("max degree {requested} must be in 1..={model_max}")]
    BadDegree {
        /// The degree asked for.
        requested: usize,
        /// The model's own maximum degree.
        model_max: usize,
    },
}
