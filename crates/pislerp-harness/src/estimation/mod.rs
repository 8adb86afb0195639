//! Estimators and their scores, shared by every command that runs one: estimators by name with
//! their TOML parameters ([`estimators`]), read into the estimator crate's parameter types
//! ([`params_table`]), one estimator driven over a stream ([`drive`]), the
//! attitude error and RMSE ([`metrics`]), and what a recorded stream is scored against
//! ([`scoring`]).

pub(crate) mod drive;
pub(crate) mod estimators;
pub(crate) mod metrics;
pub(crate) mod params_table;
pub(crate) mod scoring;
