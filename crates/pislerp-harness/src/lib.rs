//! pislerp-harness: the `pislerp` command line and the glue that runs the project's jobs.
//!
//! It composes the other crates of the workspace (flight truth, geomagnetic model, sensor
//! simulator, estimators) into the commands of `CONVENTIONS.md`: `run`, `simulate`, `estimate`,
//! `field`, `broad`, `sweep`, `family` and `import`. The command-line grammar lives in [`cli`]; each command's job in
//! its own module, dispatched by [`dispatch`].
//!
//! Depends on: `pislerp-flight`, `pislerp-sensors`, `pislerp-igrf`, `pislerp-estimator` and
//! `pislerp-quat` (the scenario's parts), `clap` (arguments), `csv` and `ryu` (streams, point files), `matfile`
//! (BROAD trials, MATLAB v5), `px4-ulog` (PX4 flight logs),
//! `serde`, `serde_json` and `toml` (configs, summaries), `rayon` (parallel runs), `indicatif`
//! (progress) and `plotters` (PNG plots).

pub mod broad_cmd;
pub mod broad_reader;
pub mod broad_score;
pub mod cli;
pub mod csv_numbers;
pub mod drive;
pub mod error;
pub mod estimate;
pub mod estimators;
pub mod family;
pub mod field;
pub mod import;
pub mod io;
pub mod metrics;
pub mod output;
pub mod pipeline;
pub mod plots;
pub mod progress;
pub mod reference;
pub mod run_cmd;
pub mod scenario;
pub mod scoring;
pub mod simulate_cmd;
pub mod stream;
pub mod sweep_cmd;
pub mod sweep_grid;
pub mod sweep_plot;
pub mod sweep_result;
pub mod table;

pub use error::CliError;

use cli::Command;

/// Runs one parsed command. `None` is the default job: `run` with the built-in scenario.
pub fn dispatch(command: Option<Command>) -> Result<(), CliError> {
    match command {
        None => {
            run_cmd::run(&cli::RunArgs { config: None, out: "out".into(), precision: Default::default() })
        }
        Some(Command::Run(args)) => run_cmd::run(&args),
        Some(Command::Simulate(args)) => simulate_cmd::run(&args),
        Some(Command::Estimate(args)) => estimate::run(&args),
        Some(Command::Field(args)) => field::run(&args),
        Some(Command::Broad(args)) => broad_cmd::run(&args),
        Some(Command::Sweep(args)) => sweep_cmd::run(&args),
        Some(Command::Family(args)) => family::run(&args),
        Some(Command::Import(args)) => import::run(&args),
    }
}
