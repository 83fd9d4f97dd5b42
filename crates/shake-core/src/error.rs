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

/// Whether `c` would break a one-line message: a control character (line
/// feeds, tabs, escape sequences) or a Unicode line or paragraph separator.
pub fn breaks_line(c: char) -> bool {
    c.is_control() || c == '\u{2028}' || c == '\u{2029}'
}

/// `s` on one line: line breaks and other control characters (which keys
/// and names in a model file may carry into a message) escaped as `\n`,
/// `\u{7}`. Messages of the library pass through it, so each is one line.
pub fn one_line(s: &str) -> std::borrow::Cow<'_, str> {
    if !s.chars().any(breaks_line) {
        return s.into();
    }
    s.chars()
        .map(|c| {
            if breaks_line(c) {
                c.escape_default().to_string()
            } else {
                c.to_string()
            }
        })
        .collect::<String>()
        .into()
}

/// Most characters of a file's text an error quotes.
pub const MAX_QUOTED_CHARS: usize = 32;

/// What an error may show of text found in a data file: the text in
/// backticks when it is short and made only of the characters of a CSV
/// header or number (letters, digits, `_ . , + -` and spaces), a prefix of
/// at most [`MAX_QUOTED_CHARS`] of them marked `...` when longer, and no
/// content at all otherwise (its length only). So an error about a file
/// that is not what was expected (`/etc/shadow`, `/proc/self/environ`)
/// never echoes its contents.
pub fn quote_found(text: &str) -> String {
    let text = text.trim();
    let allowed = |c: char| c.is_ascii_alphanumeric() || "_.,+- ".contains(c);
    if !text.chars().all(allowed) {
        return format!("a text of {} characters (not shown)", text.chars().count());
    }
    if text.chars().count() <= MAX_QUOTED_CHARS {
        format!("`{text}`")
    } else {
        let prefix: String = text.chars().take(MAX_QUOTED_CHARS).collect();
        format!("`{prefix}...`")
    }
}

/// `message` with every text in backticks or double quotes that
/// [`quote_found`] would not show replaced by its description: for messages
/// of a parser that quote what they found (`unknown field `...``,
/// `invalid type: string "..."`), so that a file that is not a model file
/// does not have its contents printed. Field names (letters, digits, `_`,
/// up to 64 characters) are kept.
pub fn redact_quoted(message: &str) -> String {
    let mut out = String::with_capacity(message.len());
    let mut rest = message;
    while let Some(open) = rest.find(['`', '"']) {
        let quote = rest[open..].chars().next().unwrap_or('`');
        let after = &rest[open + 1..];
        let Some(close) = after.find(quote) else {
            break;
        };
        out.push_str(&rest[..open]);
        let inner = &after[..close];
        if is_field_name(inner) {
            out.push(quote);
            out.push_str(inner);
            out.push(quote);
        } else {
            let shown = quote_found(inner);
            if shown.starts_with('`') && quote == '"' {
                out.push('"');
                out.push_str(&shown[1..shown.len() - 1]);
                out.push('"');
            } else {
                out.push_str(&shown);
            }
        }
        rest = &after[close + 1..];
    }
    out.push_str(rest);
    out
}

/// A name a model or study file's field can have: letters, digits and `_`,
/// at most 64 characters.
pub fn is_field_name(s: &str) -> bool {
    !s.is_empty() && s.len() <= 64 && s.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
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
    /// `D(w)` is singular: at 0 Hz, a part of the model with no stiffness
    /// path to ground; above, an undamped resonance exactly at this frequency.
    Singular {
        /// Frequency at which the pivot vanished, Hz.
        frequency_hz: f64,
    },
    /// An entry of `D(w)`, of the right-hand side or of the factorization is
    /// not finite: some mass, stiffness, damping or position of the model is
    /// too large for double precision at this frequency.
    Overflow {
        /// Frequency of the solve, Hz.
        frequency_hz: f64,
    },
    /// `D(w)` is nonsingular in exact arithmetic but beyond what double
    /// precision can answer: its diagonal spans more than `1 / (n eps)`, so
    /// a pivot fell to rounding level.
    IllConditioned {
        /// Frequency of the solve, Hz.
        frequency_hz: f64,
        /// Largest over smallest diagonal magnitude of `D(w)`.
        spread: f64,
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
    MatrixOverflow {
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
    /// Newton's method found no static equilibrium of a load case on the
    /// mounts' static curves (a load beyond what they carry, or a curve
    /// flat where the mount must hold).
    NoStaticEquilibrium {
        /// The load case's name.
        case: String,
        /// Newton steps taken.
        iterations: usize,
        /// The last relative residual `|f - F(q)| / |f|`.
        residual: f64,
    },
}

impl SolveError {
    /// The frequency at fault, Hz, when there is one.
    pub fn frequency_hz(&self) -> Option<f64> {
        match *self {
            SolveError::Singular { frequency_hz }
            | SolveError::Overflow { frequency_hz }
            | SolveError::IllConditioned { frequency_hz, .. } => Some(frequency_hz),
            SolveError::NoConvergence { .. }
            | SolveError::MassNotPositiveDefinite
            | SolveError::MatrixOverflow { .. }
            | SolveError::MatrixIllConditioned { .. }
            | SolveError::NegativeStiffness { .. }
            | SolveError::NoStaticEquilibrium { .. } => None,
        }
    }
}

impl fmt::Display for SolveError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SolveError::Singular { frequency_hz } if *frequency_hz == 0.0 => write!(
                f,
                "dynamic stiffness K - w^2 M + j w C is singular at 0 Hz \
                 (is some part of the model free, with no stiffness path to ground?)"
            ),
            SolveError::Singular { frequency_hz } => write!(
                f,
                "dynamic stiffness K - w^2 M + j w C is singular at {} Hz \
                 (an undamped resonance exactly at this frequency?)",
                Hz(*frequency_hz)
            ),
            SolveError::Overflow { frequency_hz } => write!(
                f,
                "dynamic stiffness K - w^2 M + j w C overflows double precision at {} Hz: \
                 a mass, stiffness, damping or position of the model is too large",
                Hz(*frequency_hz)
            ),
            SolveError::IllConditioned {
                frequency_hz,
                spread,
            } => write!(
                f,
                "dynamic stiffness K - w^2 M + j w C at {} Hz is too ill-conditioned for \
                 double precision (its diagonal spans a factor {spread:.1e}): some mass, \
                 stiffness or position of the model is out of scale with the others",
                Hz(*frequency_hz)
            ),
            SolveError::NoConvergence { what } => {
                write!(
                    f,
                    "the eigenvalue iteration for the {what} did not converge"
                )
            }
            SolveError::MatrixOverflow { what } => write!(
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
            SolveError::NoStaticEquilibrium {
                case,
                iterations,
                residual,
            } => write!(
                f,
                "no static equilibrium for load case `{case}`: Newton's method stopped after \
                 {iterations} steps with the relative residual {residual:.3e} (is the load more \
                 than the mounts' static curves carry, or a curve flat where a mount must hold?)"
            ),
        }
    }
}

impl std::error::Error for SolveError {}

/// A number for messages (a frequency, a band edge, a grid step): plain
/// decimals in the usual range `1e-3 <= |v| < 1e7`, exponent form outside it,
/// so 1e200 or 1e-300 is never printed with hundreds of digits (Rust's `{}`
/// for `f64` never switches to exponent form). Every message that prints a
/// user's number should use it.
#[derive(Debug, Clone, Copy)]
pub struct Hz(pub f64);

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
    /// A result too large to allocate: its size in bytes (computed with
    /// checked arithmetic, saturating at `u128::MAX`) and what to make
    /// smaller (one of the `OOM_*` texts).
    #[error("the result needs {} of memory, more than can be allocated; {advice}", Bytes(*bytes))]
    OutOfMemory {
        /// Bytes the result would take.
        bytes: u128,
        /// What the caller can make smaller, e.g. [`OOM_FREQUENCIES`].
        advice: &'static str,
    },
    /// A sweep stopped by its control callback before it finished.
    #[error("interrupted")]
    Interrupted,
}

/// [`Error::OutOfMemory`]'s advice for a frequency sweep.
pub const OOM_FREQUENCIES: &str = "use fewer frequencies";
/// [`Error::OutOfMemory`]'s advice for a time history.
pub const OOM_TIME_HISTORY: &str =
    "shorten the duration or take a longer time step (fewer samples)";
/// [`Error::OutOfMemory`]'s advice for a batch of designs.
pub const OOM_DESIGNS: &str = "evaluate fewer designs per call";

/// A byte count for messages: GB/MB/kB with three significant digits.
struct Bytes(u128);

impl fmt::Display for Bytes {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let b = self.0 as f64;
        match b {
            b if b >= 1e9 => write!(f, "{} GB", Sig3(b / 1e9)),
            b if b >= 1e6 => write!(f, "{} MB", Sig3(b / 1e6)),
            b if b >= 1e3 => write!(f, "{} kB", Sig3(b / 1e3)),
            _ => write!(f, "{} bytes", self.0),
        }
    }
}

/// Three significant digits, exponent form past 1e6 (so no 30-digit numbers).
struct Sig3(f64);

impl fmt::Display for Sig3 {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let v = self.0;
        if v < 1e6 {
            let digits = if v >= 100.0 {
                0
            } else if v >= 10.0 {
                1
            } else {
                2
            };
            write!(f, "{v:.digits$}")
        } else {
            write!(f, "{v:.2e}")
        }
    }
}

/// Result with the library's [`Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;

#[cfg(test)]
mod tests {
    //! Invariant: what an error quotes of a file is short and of the
    //! characters of a CSV header or number; anything else is described.
    use super::*;

    #[test]
    fn only_short_csv_like_text_is_quoted() {
        assert_eq!(quote_found("abc"), "`abc`");
        assert_eq!(quote_found(" 1.5e-3 "), "`1.5e-3`");
        assert_eq!(
            quote_found("frequency_hz,storage_n_per_mm,loss_angle_deg"),
            "`frequency_hz,storage_n_per_mm,lo...`"
        );
        for secret in [
            "root:$6$hash:1:0",
            "PATH=/usr/bin\u{0}TOKEN=1",
            "a\nb",
            "x;y",
        ] {
            let q = quote_found(secret);
            assert!(q.ends_with("(not shown)") && !q.contains("root"), "{q}");
        }
    }

    #[test]
    fn parser_messages_keep_field_names_only() {
        assert_eq!(
            redact_quoted("unknown field `stifness`, expected `stiffness`"),
            "unknown field `stifness`, expected `stiffness`"
        );
        assert_eq!(
            redact_quoted("invalid type: string \"root:x:0:0:root:/root\", expected struct"),
            "invalid type: string a text of 21 characters (not shown), expected struct"
        );
        assert_eq!(redact_quoted("an unclosed `quote"), "an unclosed `quote");
    }
}
