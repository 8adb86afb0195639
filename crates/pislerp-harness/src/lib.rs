//! pislerp-harness: the `pislerp` command line and the glue that runs the project's jobs.
//!
//! It composes the other crates of the workspace (flight truth, geomagnetic model, sensor
//! simulator, estimators) into the commands of `CONVENTIONS.md`: `run`, `simulate`, `estimate`,
//! `field`, `broad`, `sweep`, `family` and `import`. The command-line grammar lives in [`cli`]; each
//! command's job in its own module (`run`, `simulate`, `estimate`, `field`, `broad`, `sweep`,
//! `family`, `import`), dispatched by [`dispatch`]. A command module uses the shared modules, never
//! another command's: `io` (atomic writes, distinct outputs, size limits, TOML reading, the sensor
//! stream CSV, numbers and tables), `estimation` (estimators by name, one estimator over a stream,
//! errors and scores), `report` (estimate CSVs, summary.json, plots and the error table of a
//! stream), `scenario` (the run config and the reference field) and `broad_data` (BROAD trials,
//! groups and scoring).
//!
//! Everything is crate-private except what the binary, the integration tests
//! (`crates/pislerp-harness/tests/`) and the benches (`benches/`) use: [`cli`] and [`dispatch`]
//! (the binary), [`CliError`], [`scenario::Scenario`] and [`scenario::load_config`],
//! [`io::stream`] (read and write a sensor stream), [`sweep::grid::Grid`] and
//! [`sweep::DEFAULT_MAX_RUNS`], [`import::sensor_log::Window`] and [`import::ulog::read_ulog`], and,
//! for the run bench, [`run_estimator`] and [`run_while_flying`].
//!
//! Depends on: `pislerp-flight`, `pislerp-sensors`, `pislerp-igrf`, `pislerp-estimator` and
//! `pislerp-quat` (the scenario's parts), `clap` (arguments), `csv` and `ryu` (streams, point files), `matfile`
//! (BROAD trials, MATLAB v5), `px4-ulog` (PX4 flight logs),
//! `serde`, `serde_json` and `toml` (configs, summaries), `rayon` (parallel runs), `indicatif`
//! (progress) and `plotters` (PNG plots).

// The harness is the `pislerp` binary's library: its docs are for the people who work on it, and
// they link its crate-private modules (resolved by `cargo doc --document-private-items`).
#![allow(rustdoc::private_intra_doc_links)]

pub mod cli;
pub mod error;

// The commands, one module each; a command uses the shared modules below, never another command.
pub(crate) mod broad;
pub(crate) mod estimate;
pub(crate) mod family;
pub(crate) mod field;
pub mod import;
pub(crate) mod run;
pub(crate) mod simulate;
pub mod sweep;

// Shared by the commands.
pub(crate) mod broad_data;
pub(crate) mod estimation;
pub mod io;
pub(crate) mod report;

pub use estimation::drive::run_estimator;
pub use run::run_while_flying;
pub mod scenario;

pub use error::CliError;

use cli::Command;

/// Runs one parsed command. `None` is the default job: `run` with the built-in scenario.
pub fn dispatch(command: Option<Command>) -> Result<(), CliError> {
    match command {
        None => run::run(&cli::RunArgs { config: None, out: "out".into(), precision: Default::default() }),
        Some(Command::Run(args)) => run::run(&args),
        Some(Command::Simulate(args)) => simulate::run(&args),
        Some(Command::Estimate(args)) => estimate::run(&args),
        Some(Command::Field(args)) => field::run(&args),
        Some(Command::Broad(args)) => broad::run(&args),
        Some(Command::Sweep(args)) => sweep::run(&args),
        Some(Command::Family(args)) => family::run(&args),
        Some(Command::Import(args)) => import::run(&args),
    }
}
