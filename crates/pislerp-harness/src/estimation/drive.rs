//! Running one estimator over a stream of rows: samples built from rows, time steps from the
//! timestamps, errors against the truth, rejected samples counted, time per step measured.

use std::time::{Duration, Instant};

use glam::{DQuat, DVec3};
use pislerp_estimator::{AttitudeEstimator, Initialisation, Sample};

use crate::error::CliError;
use crate::estimation::estimators::EstimatorSpec;
use crate::estimation::metrics::{AttitudeError, ErrorStats, TrueAttitude, attitude_error_against};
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
    median_step_s(rows.iter().map(|r| r.t_s))
}

/// [`nominal_dt_s`] of the timestamps `times_s`, in stream order.
pub fn median_step_s(times_s: impl Iterator<Item = f64> + Clone) -> Option<f64> {
    let mut steps: Vec<f64> = times_s
        .clone()
        .zip(times_s.skip(1))
        .map(|(a, b)| b - a)
        .filter(|d| d.is_finite() && *d > 0.0)
        .collect();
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
    let mut driver = EstimatorDriver::new(spec, nominal, init, rows.len())?;
    let truth: Option<Vec<TrueAttitude>> = rows.iter().map(|r| r.truth.map(TrueAttitude::of)).collect();
    driver.feed(rows, mag_ref_ned_nt, truth.as_deref());
    Ok(driver.finish())
}

/// [`run_estimator`] fed piece by piece: the stream's rows in order, in any number of slices (the
/// result is the same bit for bit), so an estimator can run while the stream is still being made.
pub struct EstimatorDriver {
    label: String,
    estimator: Box<dyn AttitudeEstimator<f64> + Send>,
    nominal_dt_s: f64,
    last_t: Option<f64>,
    estimates: Vec<DQuat>,
    /// The errors so far; `None` once a row without truth has been fed.
    errors: Option<Vec<AttitudeError>>,
    rejected: u64,
    acc_rejected: u64,
    mag_rejected: u64,
    stepping: Duration,
}

impl EstimatorDriver {
    /// `spec` built for a stream of nominal step `nominal_dt_s` (see [`nominal_dt_s`]) from
    /// `init`, room for `capacity` rows.
    pub fn new(
        spec: &EstimatorSpec,
        nominal_dt_s: f64,
        init: Initialisation<DQuat>,
        capacity: usize,
    ) -> Result<Self, CliError> {
        Ok(Self {
            label: spec.label(),
            estimator: spec.build(nominal_dt_s, init)?,
            nominal_dt_s,
            last_t: None,
            estimates: Vec::with_capacity(capacity),
            errors: Some(Vec::with_capacity(capacity)),
            rejected: 0,
            acc_rejected: 0,
            mag_rejected: 0,
            stepping: Duration::ZERO,
        })
    }

    /// Steps over the stream's next `rows`, `mag_ref_ned_nt[i]` the reference field of `rows[i]`
    /// (empty: none known), `truth[i]` its true attitude (`None`: a row without truth).
    pub fn feed(
        &mut self,
        rows: &[StreamRow],
        mag_ref_ned_nt: &[Option<DVec3>],
        truth: Option<&[TrueAttitude]>,
    ) {
        let first = self.estimates.len();
        let start = Instant::now();
        for (i, r) in rows.iter().enumerate() {
            let dt = match self.last_t {
                Some(t) => r.t_s - t,
                None => self.nominal_dt_s,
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
            self.estimator.update(&sample);
            let status = self.estimator.status();
            self.acc_rejected += u64::from(status.acc_rejected);
            self.mag_rejected += u64::from(status.mag_rejected);
            if status.sample_rejected {
                self.rejected += 1;
            } else {
                self.last_t = Some(r.t_s);
            }
            self.estimates.push(self.estimator.attitude());
        }
        self.stepping += start.elapsed();
        match (truth, &mut self.errors) {
            (Some(truth), Some(errors)) => errors.extend(
                self.estimates[first..].iter().zip(truth).map(|(q, t)| attitude_error_against(*q, t)),
            ),
            _ => self.errors = None,
        }
    }

    /// Rows fed so far.
    pub fn rows_fed(&self) -> usize {
        self.estimates.len()
    }

    /// The run: estimates, and errors with their statistics when every row had truth.
    pub fn finish(self) -> EstimatorRun {
        let n = self.estimates.len();
        let ns_per_step = self.stepping.as_nanos() as f64 / n.max(1) as f64;
        let (stats, errors) = match self.errors {
            Some(errors) => {
                let mut s = ErrorStats::default();
                errors.iter().for_each(|e| s.add(e));
                (Some(s), errors)
            }
            None => (None, Vec::new()),
        };
        EstimatorRun {
            label: self.label,
            estimates: self.estimates,
            stats,
            errors,
            rejected_samples: self.rejected,
            acc_rejected_samples: self.acc_rejected,
            mag_rejected_samples: self.mag_rejected,
            ns_per_step,
        }
    }
}
