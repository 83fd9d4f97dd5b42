//! The CLI's one error type and its exit codes: 2 for bad input (model file,
//! unreadable file, bad arguments), 1 for anything else (a singular solve,
//! an I/O failure while writing output, a plot that cannot be drawn).

use shake_core::ModelError;
use std::borrow::Cow;
use std::io;
use std::path::Path;

/// Exit code for bad input.
pub const EXIT_INPUT: u8 = 2;
/// Exit code for any other failure.
pub const EXIT_FAILURE: u8 = 1;

/// Everything that can make a command fail. Each prints as one line.
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    /// Bad input: a model file, an argument, a name.
    #[error("{0}")]
    Input(String),
    /// The model could not be solved (e.g. singular at some frequency).
    #[error("{0}")]
    Solve(String),
    /// Reading or writing a file failed.
    #[error("{context}: {source}")]
    Io {
        /// What was being done, e.g. `cannot write out/frf.csv`.
        context: String,
        /// The OS error.
        source: io::Error,
    },
    /// The output directory cannot be used or replaced (locked by another
    /// run, holding files shake did not write, ...).
    #[error("{0}")]
    Output(String),
    /// A plot could not be drawn.
    #[error("cannot draw {file}: {message}")]
    Plot {
        /// The plot's file name.
        file: String,
        /// What went wrong.
        message: String,
    },
}

impl CliError {
    /// The process exit code for this error.
    pub fn exit_code(&self) -> u8 {
        match self {
            CliError::Input(_) => EXIT_INPUT,
            CliError::Solve(_)
            | CliError::Io { .. }
            | CliError::Output(_)
            | CliError::Plot { .. } => EXIT_FAILURE,
        }
    }

    /// An I/O error while working on `path`.
    pub fn io(what: &str, path: &Path, source: io::Error) -> Self {
        CliError::Io {
            context: format!("{what} {}", path.display()),
            source,
        }
    }

    /// A model error in `source` (a file path or `example:NAME`), formatted
    /// like a compiler diagnostic: `car.yaml:25:7: mounts[2].hydraulic.track_area: must be > 0, got -1`.
    pub fn model(source: &str, e: &ModelError) -> Self {
        let mut s = source.to_string();
        if let Some(line) = e.line {
            s.push_str(&format!(":{line}"));
            if let Some(column) = e.column {
                s.push_str(&format!(":{column}"));
            }
        }
        s.push_str(": ");
        if !e.path.is_empty() {
            s.push_str(&e.path);
            s.push_str(": ");
        }
        s.push_str(&e.message);
        CliError::Input(s)
    }

    /// A shake-core error raised while analysing the model from `source`.
    pub fn core(source: &str, e: shake_core::Error) -> Self {
        match e {
            shake_core::Error::Model(e) => Self::model(source, &e),
            shake_core::Error::Argument(e) => CliError::Input(e.to_string()),
            shake_core::Error::Solve(e) => CliError::Solve(format!("{source}: {e}")),
            e @ (shake_core::Error::OutOfMemory { .. } | shake_core::Error::Interrupted) => {
                CliError::Solve(format!("{source}: {e}"))
            }
        }
    }
}

/// `s` on one line: control characters (line breaks, tabs, escape
/// sequences) written as Rust escapes (`\n`, `\u{1b}`), so a name from a
/// model cannot break the one-line error rule or drive the terminal (the
/// core's escaping, applied to text the CLI prints).
pub fn printable(s: &str) -> Cow<'_, str> {
    shake_core::error::one_line(s)
}

/// Result with [`CliError`].
pub type Result<T, E = CliError> = std::result::Result<T, E>;

#[cfg(test)]
mod tests {
    use super::*;
    use shake_core::{ArgumentError, SolveError};

    #[test]
    fn model_error_reads_like_a_diagnostic() {
        let e = ModelError {
            path: "mounts[2].hydraulic.track_area".into(),
            line: Some(25),
            column: Some(7),
            message: "must be > 0, got -1".into(),
        };
        let c = CliError::model("car.yaml", &e);
        assert_eq!(
            c.to_string(),
            "car.yaml:25:7: mounts[2].hydraulic.track_area: must be > 0, got -1"
        );
        assert_eq!(c.exit_code(), 2);
        let e = ModelError::new("", "empty file");
        assert_eq!(
            CliError::model("a.yaml", &e).to_string(),
            "a.yaml: empty file"
        );
    }

    #[test]
    fn control_characters_are_escaped() {
        assert_eq!(printable("plain `a` b"), "plain `a` b");
        assert_eq!(
            printable("evil\nfiles:\t\u{1b}[31m"),
            "evil\\nfiles:\\t\\u{1b}[31m"
        );
        assert_eq!(printable("é ü"), "é ü");
    }

    #[test]
    fn exit_codes() {
        let arg = shake_core::Error::Argument(ArgumentError::new("band", "bad"));
        assert_eq!(CliError::core("m", arg).exit_code(), 2);
        let solve = shake_core::Error::Solve(SolveError::Singular { frequency_hz: 0.0 });
        let c = CliError::core("m.yaml", solve);
        assert_eq!(c.exit_code(), 1);
        assert!(c.to_string().contains("singular at 0 Hz"));
        let io = CliError::io("cannot write", Path::new("x"), io::Error::other("full"));
        assert_eq!(io.exit_code(), 1);
    }
}
