//! The estimators of one simulated run, run while the flight is still being flown.
//!
//! One thread flies the plan and simulates the sensors ([`LoadedConfig::scenario_streamed`]);
//! the estimators take each piece of the stream as it comes (in parallel with each other), so the
//! flight, which is sequential, no longer leaves the other core idle. The result is bit for bit
//! that of flying first and running each estimator over the whole stream ([`run_estimator`]):
//! each estimator sees the same rows in the same order, built with the stream's nominal time step
//! taken in advance from the flight's sample times ([`Simulation::sample_time_s`]) and checked
//! against the finished stream's own ([`nominal_dt_s`]). When that step is not known in advance
//! (a plan without a fixed duration), differs, or an estimator cannot be built, the estimators
//! run again over the finished stream, which reports any error as before.

use std::sync::mpsc;
use std::time::{Duration, Instant};

use glam::{DQuat, DVec3};
use pislerp_estimator::Initialisation;
use pislerp_flight::Simulation;
use rayon::prelude::*;

use crate::error::CliError;
use crate::estimation::drive::{EstimatorDriver, EstimatorRun, median_step_s, nominal_dt_s, run_estimator};
use crate::estimation::estimators::EstimatorSpec;
use crate::estimation::metrics::TrueAttitude;
use crate::io::stream::StreamRow;
use crate::scenario::{LoadedConfig, Scenario};

/// Pieces of the stream in flight between the two threads (each [`crate::scenario::STREAM_CHUNK_ROWS`]
/// rows): enough to keep the estimators busy, little memory.
const PIECES_IN_FLIGHT: usize = 4;

/// What the flying thread hands to the estimators.
enum Piece {
    /// Before the first sample: the stream's nominal time step and its number of rows, when known
    /// in advance.
    Start(Option<(f64, usize)>),
    /// The next rows, their reference fields and their truth (`None`: a row without truth).
    Rows(Vec<StreamRow>, Vec<Option<DVec3>>, Option<Vec<TrueAttitude>>),
}

/// One run's scenario, every estimator's result and the estimators' time.
pub struct PipelineRun {
    /// The flight, field and sensor stream.
    pub scenario: Scenario,
    /// The estimators' results, in configuration order.
    pub runs: Vec<EstimatorRun>,
    /// Time the estimators took, s: while flying, the time spent stepping them (both cores).
    pub estimators_s: f64,
}

/// The stream's nominal step from the flight's sample times, and their number, before flying.
fn nominal_in_advance(sim: &Simulation) -> Option<(f64, usize)> {
    let n = sim.expected_samples()?;
    Some((median_step_s((0..n).map(|k| sim.sample_time_s(k)))?, n))
}

/// Run `index` of `cfg`: flies it and runs every estimator of `specs` over it, started from the
/// truth's first attitude when `init_from_truth` (else from the first sample).
pub fn run_while_flying(
    cfg: &LoadedConfig,
    index: u32,
    specs: &[EstimatorSpec],
    init_from_truth: bool,
) -> Result<PipelineRun, CliError> {
    let init_of = |q: DQuat| {
        if init_from_truth { Initialisation::Given(q) } else { Initialisation::FirstSample }
    };
    let (tx, rx) = mpsc::sync_channel::<Piece>(PIECES_IN_FLIGHT);
    let (scenario, streamed) = std::thread::scope(|scope| {
        let flying = scope.spawn(move || {
            cfg.scenario_streamed(
                index,
                |sim| {
                    // A closed channel (the estimators gave up) only means nobody listens.
                    let _ = tx.send(Piece::Start(nominal_in_advance(sim)));
                },
                |rows, refs| {
                    let truth = rows.iter().map(|r| r.truth.map(TrueAttitude::of)).collect();
                    let _ = tx.send(Piece::Rows(rows.to_vec(), refs.to_vec(), truth));
                },
            )
        });
        let streamed = consume(rx, specs, init_of);
        let scenario = flying.join().unwrap_or_else(|panic| std::panic::resume_unwind(panic));
        (scenario, streamed)
    });
    let scenario = scenario?;
    let rows = scenario.rows.len();
    if let Some((nominal, drivers, stepping)) = streamed
        && nominal_dt_s(&scenario.rows).map(f64::to_bits) == Some(nominal.to_bits())
        && drivers.iter().all(|d| d.rows_fed() == rows)
    {
        let runs = drivers.into_iter().map(EstimatorDriver::finish).collect();
        return Ok(PipelineRun { scenario, runs, estimators_s: stepping.as_secs_f64() });
    }
    let started = Instant::now();
    let init = init_of(scenario.truth.first().map_or(DQuat::IDENTITY, |s| s.q_body_to_ned));
    let runs = specs
        .par_iter()
        .map(|spec| run_estimator(spec, &scenario.rows, &scenario.mag_ref_ned_nt, init))
        .collect::<Result<Vec<_>, CliError>>()?;
    Ok(PipelineRun { scenario, runs, estimators_s: started.elapsed().as_secs_f64() })
}

/// The estimators' side: every piece through every estimator (in parallel), until the stream
/// ends. `None` when the estimators cannot run while flying (see the module doc).
fn consume(
    rx: mpsc::Receiver<Piece>,
    specs: &[EstimatorSpec],
    init_of: impl Fn(DQuat) -> Initialisation<DQuat>,
) -> Option<(f64, Vec<EstimatorDriver>, Duration)> {
    let Ok(Piece::Start(Some((nominal, expected_rows)))) = rx.recv() else {
        return None;
    };
    let mut drivers: Option<Vec<EstimatorDriver>> = None;
    let mut stepping = Duration::ZERO;
    for piece in rx {
        let Piece::Rows(rows, refs, truth) = piece else {
            return None;
        };
        let drivers = match &mut drivers {
            Some(d) => d,
            None => {
                let q0 = rows.first()?.truth?;
                let built: Result<Vec<_>, _> = specs
                    .iter()
                    .map(|spec| EstimatorDriver::new(spec, nominal, init_of(q0), expected_rows))
                    .collect();
                drivers.insert(built.ok()?)
            }
        };
        let started = Instant::now();
        drivers.par_iter_mut().for_each(|d| d.feed(&rows, &refs, truth.as_deref()));
        stepping += started.elapsed();
    }
    drivers.map(|d| (nominal, d, stepping))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::load_config;

    #[test]
    fn running_while_flying_gives_the_runs_of_flying_first() {
        let mut cfg = load_config(None).unwrap();
        // 100 s: 6000 rows, so the stream comes in two pieces.
        cfg.config.flight.duration_s = Some(100.0);
        let specs = cfg.config.estimators.clone();
        let piped = run_while_flying(&cfg, 0, &specs, true).unwrap();
        let s = cfg.scenario(0).unwrap();
        assert_eq!(piped.scenario.rows, s.rows);
        assert_eq!(piped.scenario.mag_ref_ned_nt, s.mag_ref_ned_nt);
        let init = Initialisation::Given(s.truth[0].q_body_to_ned);
        for (p, spec) in piped.runs.iter().zip(&specs) {
            let serial = run_estimator(spec, &s.rows, &s.mag_ref_ned_nt, init).unwrap();
            assert_eq!(p.label, serial.label);
            assert_eq!(p.estimates, serial.estimates, "{}", p.label);
            assert_eq!(p.errors, serial.errors, "{}", p.label);
            assert_eq!(p.stats, serial.stats, "{}", p.label);
            assert_eq!(
                (p.rejected_samples, p.acc_rejected_samples, p.mag_rejected_samples),
                (serial.rejected_samples, serial.acc_rejected_samples, serial.mag_rejected_samples)
            );
        }
        assert_eq!(piped.runs.len(), specs.len());
    }

    #[test]
    fn the_nominal_step_known_in_advance_is_the_streams() {
        let mut cfg = load_config(None).unwrap();
        cfg.config.flight.duration_s = Some(30.0);
        let plan = cfg.flight_plan(0).unwrap();
        let sim = Simulation::new(&plan).unwrap();
        let (nominal, n) = nominal_in_advance(&sim).unwrap();
        let rows = cfg.scenario(0).unwrap().rows;
        assert_eq!(n, rows.len());
        assert_eq!(nominal_dt_s(&rows).map(f64::to_bits), Some(nominal.to_bits()));
    }
}
