//! The `pislerp` binary: parses the command line and hands the job to `pislerp_harness`.

use std::process::ExitCode;

use clap::Parser;
use clap::error::ErrorKind;
use pislerp_harness::cli::Cli;

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(err) => return report_parse_error(&err),
    };
    match pislerp_harness::dispatch(cli.command) {
        Ok(()) => ExitCode::SUCCESS,
        Err(err) => {
            // One line, whatever a library's message holds (some carry line breaks).
            let message = err.to_string();
            let line: Vec<&str> = message.lines().map(str::trim).filter(|l| !l.is_empty()).collect();
            eprintln!("pislerp: error: {}", line.join(" "));
            ExitCode::FAILURE
        }
    }
}

/// `--help` and `--version` print in full and succeed; every other parse error is one line on
/// standard error (clap's first line, without its usage block) and exit status 2.
fn report_parse_error(err: &clap::Error) -> ExitCode {
    match err.kind() {
        ErrorKind::DisplayHelp
        | ErrorKind::DisplayVersion
        | ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand => {
            // Printing help can only fail on a closed pipe; nothing more useful to do then.
            let _ = err.print();
            if err.kind() == ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand {
                ExitCode::from(2)
            } else {
                ExitCode::SUCCESS
            }
        }
        _ => {
            let rendered = err.render().to_string();
            let first = rendered.lines().next().unwrap_or("error: invalid command line");
            let first = first.strip_prefix("error: ").unwrap_or(first);
            eprintln!("pislerp: error: {first} (try `pislerp --help`)");
            ExitCode::from(2)
        }
    }
}
