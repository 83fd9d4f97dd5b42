//! Error types. Each failure area has its own small type that carries where it
//! failed: a model error names the field path and the line in the file, a solve
//! error the frequency at which the dynamic stiffness was singular.

use std::fmt;

/// A model that cannot be read or is not physically valid.
///
/// `path` names the field the way it is written in the model file
/// (`mounts[2].hydraulic.track_area`); `line` and `column` are 1-based and
/// present when the model came from text.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ModelError {
    /// Field path, e.g. `mounts[2].hydraulic.track_area`; empty for the whole file.
    pub path: String,
    /// 1-based line in the model text, when known.
    pub line: Option<usize>,
    /// 1-based column in the model text, when known.
    pub column: Option<usize>,
    /// What is wrong, e.g. `must be > 0, got -1`.
    pub message: String,
}

impl ModelError {
    /// An error at `path` with no location yet.
    pub fn new(path: impl Into<String>, message: impl Into<String>) -> Self {
        Self {
            path: path.into(),
            line: None,
            column: None,
            message: message.into(),
        }
    }
}

/// `s` on one line: line breaks and other control characters (which keys
/// and names in a model file may carry into a message) escaped as `\n`,
/// `\u{7}`. Messages of the library pass through it, so each is one line.
pub fn one_line(s: &str) -> std::borrow::Cow<'_, str> {
    let escaped = |c: char| c.is_control() || c == '\u{2028}' || c == '\u{2029}';
    if !s.chars().any(escaped) {
        return s.into();
    }
    s.chars()
        .map(|c| {
            if escaped(c) {
                c.escape_default().to_string()
            } else {
                c.to_string()
            }
        })
        .collect::<String>()
        .into()
}

impl fmt::Display for ModelError {
    /// One line: `path: message (line L, column C)`, control characters escaped.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if !self.path.is_empty() {
            write!(f, "{}: ", one_line(&self.path))?;
        }
        write!(f, "{}", one_line(&self.message))?;
        match (self.line, self.column) {
            (Some(l), Some(c)) => write!(f, " (line {l}, column {c})"),
            (Some(l), None) => write!(f, " (line {l})"),
            _ => Ok(()),
        }
    }
}

impl std::error::Error for ModelError {}

/// The dynamic stiffness `D(w)` could not be solved.
#[derive(Debug, Clone, PartialEq)]
pub enum SolveError {
    /// `D(w)` is singular (for example a model with no path to ground at 0 Hz).
    Singular {
        /// Frequency at which the pivot vanished, Hz.
        frequency_hz: f64,
    },
    /// An eigenvalue iteration did not converge.
    NoConvergence {
        /// Which problem, e.g. `damped modes`.
        what: &'static str,
    },
}

impl fmt::Display for SolveError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SolveError::Singular { frequency_hz } => write!(
                f,
                "dynamic stiffness K - w^2 M + j w C is singular at {} Hz \
                 (is some part of the model free, with no stiffness path to ground?)",
                Hz(*frequency_hz)
            ),
            SolveError::NoConvergence { what } => {
                write!(
                    f,
                    "the eigenvalue iteration for the {what} did not converge"
                )
            }
        }
    }
}

impl std::error::Error for SolveError {}

/// A frequency for messages: plain decimals in the usual range, exponent form
/// outside it (so 1e200 Hz is not printed with 201 digits).
struct Hz(f64);

impl fmt::Display for Hz {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let v = self.0;
        if v == 0.0 || (1e-3..1e7).contains(&v.abs()) {
            write!(f, "{v}")
        } else {
            write!(f, "{v:e}")
        }
    }
}

/// A bad argument to an analysis call: a frequency grid, a band, a response name.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ArgumentError {
    /// Which argument, e.g. `frequency_hz` or `band`.
    pub argument: String,
    /// What is wrong with it.
    pub message: String,
}

impl ArgumentError {
    /// An error in `argument`.
    pub fn new(argument: impl Into<String>, message: impl Into<String>) -> Self {
        Self {
            argument: argument.into(),
            message: message.into(),
        }
    }
}

impl fmt::Display for ArgumentError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.argument, self.message)
    }
}

impl std::error::Error for ArgumentError {}

/// Any error of the library.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Error {
    /// The model is invalid.
    #[error(transparent)]
    Model(#[from] ModelError),
    /// The system could not be solved.
    #[error(transparent)]
    Solve(#[from] SolveError),
    /// An argument is invalid.
    #[error(transparent)]
    Argument(#[from] ArgumentError),
}

/// Result with the library's [`Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;
