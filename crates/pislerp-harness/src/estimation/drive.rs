//! Running one estimator over a stream of rows: samples built from rows, time steps from the
//! timestamps, errors against the truth, rejected samples counted, time per step measured.

use std::time::Instant;

use glam::{DQuat, DVec3};
use pislerp_estimator::{Initialisation, Sample};

use crate::error::CliError;
use crate::estimation::estimators::EstimatorSpec;
use crate::estimation::metrics::{AttitudeError, ErrorStats, attitude_error};
use crate::io::stream::StreamRow;

/// The result of one estimator over one stream.
#[derive(Debug, Clone)]
pub struct EstimatorRun {
    /// Name in outputs.
    pub label: String,
    /// The attitude after each row.
    pub estimates: Vec<DQuat>,
    /// Error statistics, when the stream has truth.
    pub stats: Option<ErrorStats>,
    /// The error after each row, when every row has truth (else empty).
    pub errors: Vec<AttitudeError>,
    /// Rows the estimator rejected (non-finite gyro, time not increasing, bad dt).
    pub rejected_samples: u64,
    /// Rows whose accelerometer the estimator could not use (correction skipped).
    pub acc_rejected_samples: u64,
    /// Rows whose magnetometer the estimator could not use.
    pub mag_rejected_samples: u64,
    /// Mean wall time per `update`, ns, measured in this run (includes building the sample).
    pub ns_per_step: f64,
}

/// Rows whose airspeed is given but not a finite number.
pub fn unusable_airspeed_rows(rows: &[StreamRow]) -> u64 {
    rows.iter().filter(|r| r.airspeed_m_s.is_some_and(|v| !v.is_finite())).count() as u64
}

/// The typical sample interval of a stream: the median of its positive time steps (s), or
/// `None` with fewer than two increasing timestamps.
pub fn nominal_dt_s(rows: &[StreamRow]) -> Option<f64> {
    let mut steps: Vec<f64> =
        rows.windows(2).map(|w| w[1].t_s - w[0].t_s).filter(|d| d.is_finite() && *d > 0.0).collect();
    if steps.is_empty() {
        return None;
    }
    let mid = steps.len() / 2;
    steps.select_nth_unstable_by(mid, f64::total_cmp);
    Some(steps[mid])
}

/// Runs `spec` over `rows`. `mag_ref_ned_nt[i]` is the reference field at row `i` (empty slice:
/// none known). `init` is the estimator's start. The time step of a row is its time minus the
/// time of the last row the estimator accepted (so one bad timestamp costs one sample, not two);
/// the first row uses the stream's nominal step.
pub fn run_estimator(
    spec: &EstimatorSpec,
    rows: &[StreamRow],
    mag_ref_ned_nt: &[Option<DVec3>],
    init: Initialisation<DQuat>,
) -> Result<EstimatorRun, CliError> {
    let nominal = nominal_dt_s(rows)
        .ok_or_else(|| CliError::new("the stream needs at least two increasing timestamps"))?;
    let mut est = spec.build(nominal, init)?;
    let mut estimates = Vec::with_capacity(rows.len());
    let (mut rejected, mut acc_rejected, mut mag_rejected) = (0u64, 0u64, 0u64);
    let mut last_t: Option<f64> = None;
    let start = Instant::now();
    for (i, r) in rows.iter().enumerate() {
        let dt = match last_t {
            Some(t) => r.t_s - t,
            None => nominal,
        };
        let sample = Sample {
            dt_s: dt,
            gyr_rad_s: r.gyr_rad_s,
            acc_m_s2: r.acc_m_s2,
            mag_nt: r.mag_nt,
            airspeed_m_s: r.airspeed_m_s,
            flow_angles: None,
            mag_ref_ned_nt: mag_ref_ned_nt.get(i).copied().flatten(),
        };
        est.update(&sample);
        let status = est.status();
        acc_rejected += u64::from(status.acc_rejected);
        mag_rejected += u64::from(status.mag_rejected);
        if status.sample_rejected {
            rejected += 1;
        } else {
            last_t = Some(r.t_s);
        }
        estimates.push(est.attitude());
    }
    let ns_per_step = start.elapsed().as_nanos() as f64 / rows.len().max(1) as f64;
    let (stats, errors) = if rows.iter().all(|r| r.truth.is_some()) {
        let errors: Vec<AttitudeError> = estimates
            .iter()
            .zip(rows)
            .map(|(q, r)| attitude_error(*q, r.truth.unwrap_or(DQuat::IDENTITY)))
            .collect();
        let mut s = ErrorStats::default();
        errors.iter().for_each(|e| s.add(e));
        (Some(s), errors)
    } else {
        (None, Vec::new())
    };
    Ok(EstimatorRun {
        label: spec.label(),
        estimates,
        stats,
        errors,
        rejected_samples: rejected,
        acc_rejected_samples: acc_rejected,
        mag_rejected_samples: mag_rejected,
        ns_per_step,
    })
}
