//! The estimate CSV and summary.json (CONVENTIONS.md), written through the atomic writes of
//! [`crate::io`].

use std::io::Write;
use std::path::Path;

use glam::DQuat;
use pislerp_quat::{canonical, to_euler_zyx};
use serde::Serialize;

use crate::error::CliError;
use crate::estimation::drive::EstimatorRun;
use crate::estimation::metrics::{AttitudeError, AxisValues};
use crate::io::csv_numbers::{ColumnClass, NumberWriter, Precision};
use crate::io::stream::StreamRow;
use crate::io::{OutputFile, write_json};

/// The estimate CSV: `t_s,qw,qx,qy,qz,roll_deg,pitch_deg,yaw_deg` and, when there is an error
/// for every row (`errors[i]` of row `i`, already computed),
/// `err_roll_deg,err_pitch_deg,err_yaw_deg,err_total_deg`. Quaternions with `w >= 0`; numbers at `precision`
/// ([`crate::io::csv_numbers`]).
pub fn write_estimates_at(
    out: &mut dyn Write,
    rows: &[StreamRow],
    estimates: &[DQuat],
    errors: &[AttitudeError],
    precision: Precision,
) -> std::io::Result<()> {
    let with_errors = !rows.is_empty() && errors.len() == rows.len();
    out.write_all(b"t_s,qw,qx,qy,qz,roll_deg,pitch_deg,yaw_deg")?;
    if with_errors {
        out.write_all(b",err_roll_deg,err_pitch_deg,err_yaw_deg,err_total_deg")?;
    }
    out.write_all(b"\n")?;
    let mut numbers = NumberWriter::new(precision);
    let mut line = String::with_capacity(256);
    for (i, (r, q)) in rows.iter().zip(estimates).enumerate() {
        line.clear();
        let q = canonical(*q);
        let e = to_euler_zyx(q);
        let mut push = |class: ColumnClass, x: f64| {
            numbers.push(&mut line, class, x);
            line.push(',');
        };
        push(ColumnClass::Time, r.t_s);
        for x in [q.w, q.x, q.y, q.z] {
            push(ColumnClass::Quaternion, x);
        }
        for x in [e.roll_rad, e.pitch_rad, e.yaw_rad] {
            push(ColumnClass::Degrees, x.to_degrees());
        }
        if with_errors {
            let err = &errors[i];
            for x in [err.roll_deg, err.pitch_deg, err.yaw_deg, err.total_deg] {
                push(ColumnClass::Degrees, x);
            }
        }
        line.pop();
        line.push('\n');
        out.write_all(line.as_bytes())?;
    }
    Ok(())
}

/// One estimator's entry of summary.json.
#[derive(Debug, Clone, Serialize)]
pub struct EstimatorSummary {
    /// RMSE per axis, deg (absent without truth).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rmse_deg: Option<AxisValues>,
    /// Largest absolute error per axis, deg (absent without truth).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_abs_deg: Option<AxisValues>,
    /// Samples rejected by the estimator plus rows skipped as unreadable.
    pub rejected_samples: u64,
    /// Samples whose accelerometer the estimator could not use (not finite, zero): correction
    /// skipped.
    pub acc_rejected_samples: u64,
    /// Samples whose magnetometer the estimator could not use (not finite, zero, or gated out).
    pub mag_rejected_samples: u64,
    /// Mean wall time per step in this run, ns.
    pub ns_per_step: f64,
}

/// summary.json of `pislerp run` and `pislerp estimate --summary`.
#[derive(Debug, Clone, Serialize)]
pub struct Summary {
    /// Number of samples in the stream.
    pub samples: u64,
    /// What the errors are against, when there are errors: `"truth"` or `"log"` (the log's own
    /// estimator; `pislerp estimate` only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reference: Option<&'static str>,
    /// Rows whose airspeed is given but not a finite number (the centripetal correction goes
    /// without it on those rows).
    pub unusable_airspeed_rows: u64,
    /// Entries in configuration order.
    pub estimators: serde_json::Map<String, serde_json::Value>,
    /// The other files of this output set, as written before this summary (the summary is
    /// written last: files that differ from this list are from an interrupted later run).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub files: Vec<OutputFile>,
}

impl Summary {
    /// The summary of estimator runs over `samples` rows, with `skipped_rows` unreadable rows
    /// added to every estimator's rejected count.
    pub fn from_runs(
        samples: u64,
        runs: &[EstimatorRun],
        skipped_rows: u64,
        unusable_airspeed_rows: u64,
    ) -> Self {
        let mut estimators = serde_json::Map::new();
        for r in runs {
            let s = EstimatorSummary {
                rmse_deg: r.stats.map(|s| s.rmse()),
                max_abs_deg: r.stats.map(|s| s.max_abs()),
                rejected_samples: r.rejected_samples + skipped_rows,
                acc_rejected_samples: r.acc_rejected_samples,
                mag_rejected_samples: r.mag_rejected_samples,
                ns_per_step: r.ns_per_step,
            };
            estimators.insert(r.label.clone(), serde_json::to_value(s).unwrap_or(serde_json::Value::Null));
        }
        Self { samples, reference: None, unusable_airspeed_rows, estimators, files: Vec::new() }
    }

    /// Writes it atomically as pretty JSON (refused if it would hold a NaN or a null).
    pub fn write(&self, path: &Path) -> Result<(), CliError> {
        write_json(path, self)
    }
}
