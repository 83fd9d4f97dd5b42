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

impl fmt::Display for ModelError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if !self.path.is_empty() {
            write!(f, "{}: ", self.path)?;
        }
        write!(f, "{}", self.message)?;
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
    /// The mass matrix of a modal analysis is not positive definite.
    MassNotPositiveDefinite,
    /// The diagonal of a modal analysis' mass or stiffness matrix spans more
    /// than double precision resolves: its modes would be rounding noise.
    MatrixIllConditioned {
        /// `mass` or `stiffness`.
        what: &'static str,
        /// `log10` of the largest over the smallest non-zero diagonal entry.
        decades: f64,
    },
    /// A matrix of a modal analysis has entries that are not finite: the
    /// model's values are too large for double precision.
    Overflow {
        /// Which matrices, e.g. `mass and stiffness matrices`.
        what: &'static str,
    },
    /// The stiffness matrix of a modal analysis has a direction of negative
    /// stiffness: the system is statically unstable and that mode has no
    /// real natural frequency.
    NegativeStiffness {
        /// The stiffness along that direction, `phi^T K phi / phi^T phi`
        /// (N/m for translations, N m/rad for rotations, mixed if coupled).
        stiffness: f64,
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
            SolveError::Overflow { what } => write!(
                f,
                "the {what} overflow double precision: the model's masses, stiffnesses or \
                 positions are too large"
            ),
            SolveError::MatrixIllConditioned { what, decades } => write!(
                f,
                "the {what} matrix's diagonal spans {decades:.1} orders of magnitude between its \
                 largest and smallest entries, beyond the 12 a modal analysis resolves in double \
                 precision: its modes would be rounding noise (is a mass, an inertia or a \
                 stiffness far too large or too small?)"
            ),
            SolveError::MassNotPositiveDefinite => {
                write!(f, "the mass matrix is not positive definite")
            }
            SolveError::NegativeStiffness { stiffness } => write!(
                f,
                "the stiffness matrix has a direction of negative stiffness ({stiffness:.6e}): \
                 the system is statically unstable there and that mode has no real frequency"
            ),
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
