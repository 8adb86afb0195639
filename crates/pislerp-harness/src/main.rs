//! The `pislerp` binary: parses the command line and hands the job to `pislerp_harness`.

use std::process::ExitCode;

use clap::Parser;
use clap::error::ErrorKind;
use pislerp_harness::cli::Cli;

fn main() -> ExitCode {
    exit_quietly_on_closed_stdout();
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
            let first = first_paragraph(&rendered);
            let first = if first.is_empty() { "invalid command line" } else { &first };
            eprintln!("pislerp: error: {first} (try `pislerp --help`)");
            ExitCode::from(2)
        }
    }
}

/// clap's message up to its first blank line or usage block, on one line, without its `error: `
/// prefix: a missing argument's message lists the arguments on the lines after its first
/// (`the following required arguments were not provided: --estimator <ESTIMATOR>`).
fn first_paragraph(rendered: &str) -> String {
    let lines: Vec<&str> =
        rendered.lines().map(str::trim).take_while(|l| !l.is_empty() && !l.starts_with("Usage:")).collect();
    let joined = lines.join(" ");
    joined.strip_prefix("error: ").unwrap_or(&joined).to_string()
}

/// `pislerp ... | head` closes standard output early, and the next `println!` fails with a
/// broken pipe, which the standard library reports as a panic. The process then ends quietly with
/// status 141 (128 + SIGPIPE, what a shell reports for a tool the closed pipe stopped), as
/// command-line tools do; every other panic keeps the default report.
fn exit_quietly_on_closed_stdout() {
    let default = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        let payload = info.payload();
        let message = payload
            .downcast_ref::<String>()
            .map(String::as_str)
            .or_else(|| payload.downcast_ref::<&str>().copied())
            .unwrap_or("");
        if message.starts_with("failed printing to stdout") && message.contains("Broken pipe") {
            std::process::exit(141);
        }
        default(info);
    }));
}
