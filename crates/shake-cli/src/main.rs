//! `shake-cli`: the command line of shake. See `shake-cli --help`.
//!
//! Exit codes: 0 on success, 2 for bad input (model file, arguments, clap
//! usage errors), 1 for anything else (a singular solve, an I/O failure).
//! Commands return their standard output as text; it is printed only when
//! the command succeeded, and a closed pipe (`| head`) is not an error.

/// `outln!(s, ...)`: append a formatted line to the `String` `s`.
macro_rules! outln {
    ($out:expr) => {
        $out.push('\n')
    };
    ($out:expr, $($fmt:tt)*) => {{
        $out.push_str(&format!($($fmt)*));
        $out.push('\n');
    }};
}

mod amplitude_table;
mod args;
mod commands;
mod error;
mod grid;
mod output;
mod plot;
mod plot_static;
mod plot_study;
mod quiet;
mod report;
mod ride_args;
mod signals;
mod speed;
mod study_file;
mod table_file;

use args::{Cli, Command};
use clap::Parser;
use std::io::{ErrorKind, Write};
use std::process::ExitCode;

fn dispatch(command: &Command) -> error::Result<String> {
    match command {
        Command::Run(a) => commands::run(a),
        Command::Compare(a) => commands::compare(a),
        Command::Check(a) => commands::check(a),
        Command::Convert(a) => commands::convert(a),
        Command::Export(a) => commands::export(a),
        Command::Modes(a) => commands::modes(a),
        Command::Idle(a) => commands::idle(a),
        Command::Paths(a) => commands::paths(a),
        Command::Engine(a) => commands::engine(a),
        Command::Static(a) => commands::statics(a),
        Command::Example(a) => commands::example(a),
        Command::FitMount(a) => commands::fit_mount(a),
        Command::Ride(a) => commands::ride(a),
        Command::Study(a) => commands::study(a),
        Command::Completions(a) => commands::completions(a),
        Command::Man(a) => commands::man(a),
    }
}

/// Prints a clap error: help and version as clap writes them, a usage
/// error as one `error: ...` line (exit 2).
fn usage_error(e: clap::Error) -> ExitCode {
    use clap::error::ErrorKind as Kind;
    if matches!(
        e.kind(),
        Kind::DisplayHelp | Kind::DisplayVersion | Kind::DisplayHelpOnMissingArgumentOrSubcommand
    ) {
        let _ = e.print();
        return ExitCode::from(e.exit_code().clamp(0, 255) as u8);
    }
    let text = e.render().to_string();
    let message: Vec<&str> = text
        .lines()
        .map(str::trim)
        .take_while(|l| !l.starts_with("Usage:") && !l.starts_with("For more information"))
        .filter(|l| !l.is_empty())
        .collect();
    let message = message.join(" ");
    let message = message.strip_prefix("error: ").unwrap_or(&message);
    let _ = writeln!(
        std::io::stderr(),
        "error: {} (see shake-cli --help)",
        error::printable(message)
    );
    ExitCode::from(error::EXIT_INPUT)
}

fn main() -> ExitCode {
    // First, before any other thread starts (they inherit the signal mask).
    signals::install();
    // Usage errors exit with code 2, on one line like every other error.
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => return usage_error(e),
    };
    // A panic is a bug; report it as one line and exit 1 rather than with
    // Rust's multi-line message and code 101. Output directories are cleaned
    // up as the stack unwinds.
    std::panic::set_hook(Box::new(|info| {
        let _ = writeln!(
            std::io::stderr(),
            "error: internal error, please report it: {}",
            error::printable(&info.to_string())
        );
    }));
    quiet::set(cli.quiet);
    let result = match std::panic::catch_unwind(|| dispatch(&cli.command)) {
        Ok(r) => r,
        Err(_) => return ExitCode::from(error::EXIT_FAILURE),
    };
    match result {
        Ok(text) => {
            let text = if cli.quiet && !cli.command.prints_data() {
                String::new()
            } else {
                text
            };
            let mut stdout = std::io::stdout().lock();
            match stdout
                .write_all(text.as_bytes())
                .and_then(|()| stdout.flush())
            {
                Ok(()) => ExitCode::SUCCESS,
                Err(e) if e.kind() == ErrorKind::BrokenPipe => ExitCode::SUCCESS,
                Err(e) => {
                    let _ = writeln!(
                        std::io::stderr(),
                        "error: cannot write to standard output: {e}"
                    );
                    ExitCode::from(error::EXIT_FAILURE)
                }
            }
        }
        Err(e) => {
            // Never panic, even when stderr is closed.
            let _ = writeln!(
                std::io::stderr(),
                "error: {}",
                error::printable(&e.to_string())
            );
            ExitCode::from(e.exit_code())
        }
    }
}
