//! `pislerp estimate`: one estimator over a recorded sensor stream.

use pislerp_estimator::Initialisation;
use serde::Deserialize;

use crate::cli::EstimateArgs;
use crate::error::CliError;
use crate::estimation::drive::{run_estimator, unusable_airspeed_rows};
use crate::estimation::estimators::EstimatorSpec;
use crate::estimation::scoring::{TimeWindow, score};
use crate::io::stream::read_stream_file;
use crate::io::{
    OutputFile, check_distinct, create_output_dir, create_parent_dir, one_line, read_toml, write_atomically,
};
use crate::report::error_table::error_table;
use crate::report::output::{Summary, write_estimates_at};
use crate::scenario::reference::{FieldConfig, reference_field};

/// The `--config` file of `pislerp estimate`: the estimator's parameters as one `[estimator]`
/// table (the keys of an `[[estimators]]` entry of a run config, `name` optional) and, for a
/// stream without positions, a `[field]` table giving one position and date.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct EstimateConfig {
    #[serde(default)]
    estimator: toml::Table,
    field: Option<FieldConfig>,
}

fn spec_from(args: &EstimateArgs) -> Result<(EstimatorSpec, Option<FieldConfig>), CliError> {
    let Some(path) = &args.config else {
        return Ok((EstimatorSpec::by_name(&args.estimator)?, None));
    };
    let cfg: EstimateConfig = read_toml(path)?;
    let mut table = cfg.estimator;
    let base = EstimatorSpec::by_name(&args.estimator)?;
    let kind = base.kind();
    if let Some(name) = table.get("name").and_then(|v| v.as_str())
        && name != kind
    {
        return Err(CliError::new(format!(
            "{}: [estimator] name `{name}` differs from --estimator {}",
            path.display(),
            args.estimator
        )));
    }
    table.insert("name".into(), toml::Value::String(kind.into()));
    for (name, preset) in
        [("pi-slerp-paper", "paper"), ("pi-slerp-hand-held", "hand-held"), ("pi-slerp-consumer", "consumer")]
    {
        if args.estimator == name && !table.contains_key("preset") {
            table.insert("preset".into(), toml::Value::String(preset.into()));
            table.entry("label").or_insert(toml::Value::String(name.into()));
        }
    }
    let spec: EstimatorSpec = toml::Value::Table(table).try_into().map_err(|e: toml::de::Error| {
        CliError::new(format!("{}: [estimator]: {}", path.display(), one_line(&e.to_string())))
    })?;
    // The parameters' values, checked now so that a bad one is named with its file.
    spec.build(0.01, Initialisation::FirstSample)
        .map_err(|e| CliError::new(format!("{}: [estimator] {}", path.display(), e.message)))?;
    Ok((spec, cfg.field))
}

/// Runs the command.
pub fn run(args: &EstimateArgs) -> Result<(), CliError> {
    let mut inputs = vec![("--input", args.input.as_path())];
    inputs.extend(args.config.as_deref().map(|c| ("--config", c)));
    let mut outputs = vec![("--out", args.out.as_path())];
    outputs.extend(args.summary.as_deref().map(|s| ("--summary", s)));
    check_distinct(&inputs, &outputs)?;
    for (option, path) in &outputs {
        create_parent_dir(path, option)?;
    }
    let (spec, field) = spec_from(args)?;
    let stream = read_stream_file(&args.input, args.skip_bad_rows)?;
    for p in &stream.skipped {
        eprintln!("pislerp: warning: {}: line {}: skipped: {}", args.input.display(), p.line, p.reason);
    }
    let init = match (args.init_from_truth, stream.rows[0].truth) {
        // Stream rows hold finite unit truth quaternions (checked when read, naming the line).
        (true, Some(q)) => Initialisation::Given(q),
        (true, None) => {
            return Err(CliError::new(format!(
                "{}: --init-from-truth needs the true_q* columns",
                args.input.display()
            )));
        }
        (false, _) => Initialisation::FirstSample,
    };
    let mag_ref = reference_field(&stream.rows, args.date.as_deref(), field.as_ref()).map_err(|e| {
        // A `[field]` error is about the config file; the others about the stream.
        let file = match &args.config {
            Some(c) if e.message.starts_with("[field]") => c.display(),
            _ => args.input.display(),
        };
        CliError::new(format!("{file}: {}", e.message))
    })?;
    let window = match &args.window {
        Some(w) => TimeWindow::parse(w).map_err(CliError::new)?,
        None => TimeWindow::default(),
    };
    let mut run = run_estimator(&spec, &stream.rows, &mag_ref, init)?;
    write_atomically(&args.out, |w| {
        write_estimates_at(w, &stream.rows, &run.estimates, &run.errors, args.precision)
    })?;
    let scored = score(&stream.rows, &run.estimates, window);
    if let Some(s) = &scored {
        if s.stats.count() == 0 {
            return Err(CliError::new(format!(
                "{}: no row to score {} inside --window {}",
                args.input.display(),
                s.kind.against(),
                args.window.as_deref().unwrap_or(":")
            )));
        }
        run.stats = Some(s.stats);
    }
    let skipped = stream.skipped.len() as u64;
    if let Some(summary_path) = &args.summary {
        let airspeed = unusable_airspeed_rows(&stream.rows);
        let mut summary =
            Summary::from_runs(stream.rows.len() as u64, std::slice::from_ref(&run), skipped, airspeed);
        summary.reference = scored.as_ref().map(|s| s.kind.json_name());
        // The estimate CSV, named as a summary reader finds it: relative to the summary when in
        // the same directory, else as given.
        let dir_of = |p: &std::path::Path| {
            let d = p.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(std::path::Path::new("."));
            std::path::absolute(d).ok()
        };
        let same_dir = dir_of(&args.out) == dir_of(summary_path);
        let out_name = match (same_dir, args.out.file_name()) {
            (true, Some(n)) => n.to_string_lossy().into_owned(),
            _ => args.out.display().to_string(),
        };
        let bytes = std::fs::metadata(&args.out).map(|m| m.len()).unwrap_or(0);
        summary.files.push(OutputFile { name: out_name, bytes });
        summary.write(summary_path)?;
    }
    if let (Some(dir), Some(s)) = (&args.plots, &scored) {
        create_output_dir(dir, "--plots")?;
        crate::report::plots::write_error_plots(dir, &stream.rows, &[(run.label.as_str(), s)])?;
    } else if let Some(dir) = &args.plots {
        return Err(CliError::new(format!(
            "{}: --plots {}: the stream has no true_q* or ref_q* columns to plot errors against",
            args.input.display(),
            dir.display()
        )));
    }
    let rejected = run.rejected_samples + skipped;
    match &scored {
        Some(s) => {
            let (r, m) = (s.stats.rmse(), s.stats.max_abs());
            let scope = if args.window.is_some() || s.stats.count() < stream.rows.len() as u64 {
                format!(" ({} rows scored)", s.stats.count())
            } else {
                String::new()
            };
            let against = match s.kind {
                crate::estimation::scoring::ReferenceKind::Truth => String::new(),
                kind => format!(" {}", kind.against()),
            };
            println!(
                "{}: {} samples, {} rejected; RMSE{against}{scope} roll {:.3} pitch {:.3} yaw {:.3} total {:.3} deg; max total {:.3} deg",
                run.label,
                stream.rows.len(),
                rejected,
                r.roll,
                r.pitch,
                r.yaw,
                r.total,
                m.total
            );
            print!("{}", error_table(std::slice::from_ref(&run)));
        }
        None => println!(
            "{}: {} samples, {} rejected (no truth or reference columns: no errors)",
            run.label,
            stream.rows.len(),
            rejected
        ),
    }
    Ok(())
}
