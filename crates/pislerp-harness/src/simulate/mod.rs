//! `pislerp simulate`: truth and simulated sensors as a sensor-stream CSV with truth columns.

use crate::cli::SimulateArgs;
use crate::error::CliError;
use crate::io::stream::write_stream_at;
use crate::io::{check_distinct, create_parent_dir, write_atomically};
use crate::scenario::load_config;

/// Runs the command.
pub fn run(args: &SimulateArgs) -> Result<(), CliError> {
    let cfg = load_config(args.config.as_deref())?;
    let mut inputs: Vec<(&str, &std::path::Path)> =
        args.config.as_deref().map(|c| ("CONFIG", c)).into_iter().collect();
    let plan = cfg.plan_path();
    inputs.extend(plan.as_deref().map(|p| ("[flight] plan", p)));
    check_distinct(&inputs, &[("--out", &args.out)])?;
    create_parent_dir(&args.out, "--out")?;
    let scenario = cfg.scenario(0)?;
    write_atomically(&args.out, |w| write_stream_at(&scenario.rows, w, args.precision))?;
    println!(
        "{}: {} samples at {} Hz ({:.0} s), flight `{}`, sensors from {}",
        args.out.display(),
        scenario.rows.len(),
        scenario.plan.output_rate_hz,
        scenario.rows.last().map_or(0.0, |r| r.t_s),
        scenario.plan.name,
        cfg.origin
    );
    Ok(())
}
