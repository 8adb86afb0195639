//! Sizes refused up front, before any memory is spent on them. Every command holds its stream in
//! memory (the estimators' outputs are written after the run), so the limits are memory limits:
//! a stream of [`MAX_STREAM_SAMPLES`] takes about 7 GB in `pislerp run` with the default five
//! estimators (truth, sensor rows, reference field and every estimate, about 700 bytes a sample).

use std::path::Path;

use crate::error::CliError;

/// The most samples a flight (`duration_s x rate_hz`) or a stream file may have: 10 million,
/// 27.8 hours at 100 Hz.
pub const MAX_STREAM_SAMPLES: u64 = 10_000_000;

/// The largest data input read whole (stream CSV, point CSV, BROAD trial): 4 GiB.
pub const MAX_DATA_INPUT_BYTES: u64 = 4 << 30;

/// The largest text input (TOML config, flight plan, grid, sensor profile): 16 MiB.
pub const MAX_TEXT_INPUT_BYTES: u64 = 16 << 20;

/// The most Monte Carlo runs of one `pislerp run` (`[run] runs`).
pub const MAX_MONTE_CARLO_RUNS: u32 = 10_000;

/// The most estimator runs a sweep may be allowed (`--max-runs`).
pub const MAX_SWEEP_RUNS: u64 = 10_000_000;

/// Checks that `path` is a regular file of at most `max_bytes` (so that `/dev/zero`, a FIFO or a
/// directory is refused with one line instead of being read until memory runs out).
pub fn check_input_file(path: &Path, max_bytes: u64) -> Result<(), CliError> {
    let meta = std::fs::metadata(path)
        .map_err(|e| CliError::new(format!("{}: cannot read: {e}", path.display())))?;
    if !meta.is_file() {
        return Err(CliError::new(format!("{}: not a regular file", path.display())));
    }
    if meta.len() > max_bytes {
        return Err(CliError::new(format!(
            "{}: {} bytes, more than the limit of {max_bytes} bytes",
            path.display(),
            meta.len()
        )));
    }
    Ok(())
}

/// Checks the number of samples `duration_s x rate_hz` of a flight; `what` names the keys and
/// their origin in the error (`configs/x.toml: [flight]`).
pub fn check_flight_samples(what: &str, duration_s: f64, rate_hz: f64) -> Result<(), CliError> {
    let samples = duration_s * rate_hz;
    if samples.is_finite() && samples <= MAX_STREAM_SAMPLES as f64 {
        return Ok(());
    }
    Err(CliError::new(format!(
        "{what} duration_s = {} at rate_hz = {} is {samples:.3e} samples, more than the limit of {MAX_STREAM_SAMPLES} ({:.1} h at 100 Hz)",
        short(duration_s),
        short(rate_hz),
        MAX_STREAM_SAMPLES as f64 / 100.0 / 3600.0
    )))
}

/// A number as a user would write it: `1e308` rather than its 309 digits.
fn short(x: f64) -> String {
    if x != 0.0 && !(1e-3..1e6).contains(&x.abs()) { format!("{x:e}") } else { format!("{x}") }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn absurd_flights_are_refused_with_key_size_and_limit() {
        check_flight_samples("c.toml: [flight]", 3000.0, 60.0).unwrap();
        for (d, r) in [(1e308, 60.0), (1e12, 60.0), (3000.0, 1e6), (1.0, 1e9), (604_800.0, 100.0)] {
            let e = check_flight_samples("c.toml: [flight]", d, r).unwrap_err().message;
            assert!(e.contains("duration_s") && e.contains("rate_hz") && e.contains("10000000"), "{e}");
        }
    }

    #[test]
    fn devices_and_directories_are_not_inputs() {
        #[cfg(unix)]
        {
            let e = check_input_file(Path::new("/dev/zero"), MAX_DATA_INPUT_BYTES).unwrap_err();
            assert!(e.message.contains("not a regular file"), "{}", e.message);
        }
        let e = check_input_file(Path::new("."), MAX_DATA_INPUT_BYTES).unwrap_err();
        assert!(e.message.contains("not a regular file"), "{}", e.message);
    }
}
