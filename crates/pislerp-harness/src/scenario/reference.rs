//! The reference magnetic field for each row of a recorded stream (`pislerp estimate`).
//!
//! In order of preference:
//! 1. the stream's positions (`lat_deg`, `lon_deg`, `alt_m`) and `--date`: the geomagnetic model
//!    at every row (cached along the track, 1 nT tolerance);
//!    or, without `--date`, the stream's `decimal_year` column (written by the importers from
//!    the log's own date);
//! 2. the `[field]` table of the `--config` file: one position and date for the whole stream;
//! 3. neither: no reference; the estimators build their own from the first magnetometer samples
//!    (heading relative to magnetic north).

use glam::DVec3;
use pislerp_igrf::{CachedField, GeodeticPoint, parse_date};
use serde::Deserialize;

use crate::error::CliError;
use crate::io::stream::StreamRow;
use crate::scenario::geomagnetic_model;

/// The `[field]` table of an estimate config: where and when, for a stream without positions.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FieldConfig {
    /// `igrf14` (default) or `wmm2025`.
    pub model: Option<String>,
    /// Latitude, deg (WGS84); with `lon_deg`, `alt_m` and `date`, the stream's fixed position.
    pub lat_deg: Option<f64>,
    /// Longitude, deg.
    pub lon_deg: Option<f64>,
    /// Height above the ellipsoid, m.
    pub alt_m: Option<f64>,
    /// Decimal year or ISO date.
    pub date: Option<toml::Value>,
}

fn date_value(v: &toml::Value) -> Result<f64, String> {
    match v {
        toml::Value::Float(y) => Ok(*y),
        toml::Value::Integer(y) => Ok(*y as f64),
        toml::Value::String(s) => parse_date(s).map_err(|e| e.to_string()),
        other => Err(format!("expected a decimal year or an ISO date, got {other}")),
    }
}

/// The reference field (NED, nT) per row, or an empty vector when none is known.
pub fn reference_field(
    rows: &[StreamRow],
    date: Option<&str>,
    field: Option<&FieldConfig>,
) -> Result<Vec<Option<DVec3>>, CliError> {
    let model_name = field.and_then(|f| f.model.clone()).unwrap_or_else(|| "igrf14".into());
    let model = geomagnetic_model(&model_name).map_err(|e| CliError::new(format!("[field] {e}")))?;
    let mut cache = CachedField::new(&model, 1.0).map_err(|e| CliError::new(e.to_string()))?;
    let has_positions = rows.iter().all(|r| r.position.is_some());
    let dated_rows = has_positions && rows.iter().all(|r| r.decimal_year.is_some());
    match (date, has_positions, dated_rows) {
        (Some(_), true, _) | (None, _, true) => {
            let given = match date {
                Some(d) => Some(parse_date(d).map_err(|e| CliError::new(format!("--date {d}: {e}")))?),
                None => None,
            };
            rows.iter()
                .enumerate()
                .map(|(i, r)| {
                    let [lat, lon, alt] = r.position.unwrap_or([0.0; 3]);
                    let year = given.or(r.decimal_year).unwrap_or(0.0);
                    cache
                        .field(&GeodeticPoint::new(lat, lon, alt), year)
                        .map(|b| Some(DVec3::new(b.north_nt, b.east_nt, b.down_nt)))
                        .map_err(|e| CliError::new(format!("row {}: geomagnetic field: {e}", i + 1)))
                })
                .collect()
        }
        (Some(d), false, _) => Err(CliError::new(format!(
            "--date {d}: the stream has no lat_deg, lon_deg, alt_m columns on every row; give the position in the [field] table of --config instead"
        ))),
        (None, _, false) => match field {
            Some(FieldConfig {
                lat_deg: Some(lat),
                lon_deg: Some(lon),
                alt_m: Some(alt),
                date: Some(d),
                ..
            }) => {
                let year = date_value(d).map_err(|e| CliError::new(format!("[field] date: {e}")))?;
                let b = cache
                    .field(&GeodeticPoint::new(*lat, *lon, *alt), year)
                    .map_err(|e| CliError::new(format!("[field]: {e}")))?;
                Ok(vec![Some(DVec3::new(b.north_nt, b.east_nt, b.down_nt)); rows.len()])
            }
            Some(_) => Err(CliError::new("[field]: give all of lat_deg, lon_deg, alt_m and date")),
            None => Ok(Vec::new()),
        },
    }
}
