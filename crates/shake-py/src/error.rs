//! The one mapping from `shake_core::Error` to Python exceptions.
//!
//! The exception classes are defined in Python (`shake/__init__.py`), where
//! classes with two bases are easy: `ModelError(ShakeError, ValueError)` and
//! `SolveError(ShakeError, ArithmeticError)`. They are looked up lazily, the
//! first time an error is raised, so importing `shake._shake` never imports
//! `shake` in a cycle. Argument errors become the built-in `ValueError`.

use pyo3::exceptions::{PyArithmeticError, PyKeyboardInterrupt, PyMemoryError, PyValueError};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::PyType;
use shake_core::{Error, ModelError};

/// A core error on its way to Python, with the file it came from, if any.
pub struct ShakeError {
    error: Error,
    file: Option<String>,
    /// Whether the message starts with `file` (the core's reading errors
    /// name the file themselves).
    prefix_file: bool,
}

impl ShakeError {
    /// A model error found in the text of `file`, named in the message.
    pub fn in_file(error: ModelError, file: Option<&str>) -> Self {
        Self {
            error: error.into(),
            file: file.map(str::to_owned),
            prefix_file: true,
        }
    }

    /// A model error reading `file` whose message already names it.
    pub fn reading(error: ModelError, file: &str) -> Self {
        Self {
            error: error.into(),
            file: Some(file.to_owned()),
            prefix_file: false,
        }
    }
}

impl<E: Into<Error>> From<E> for ShakeError {
    fn from(error: E) -> Self {
        Self {
            error: error.into(),
            file: None,
            prefix_file: false,
        }
    }
}

static MODEL_ERROR: PyOnceLock<Py<PyType>> = PyOnceLock::new();
static SOLVE_ERROR: PyOnceLock<Py<PyType>> = PyOnceLock::new();

/// The Python class `shake.<name>`, or `None` if `shake` cannot be imported
/// (then the built-in base class is raised instead; never a panic).
fn class<'py>(
    py: Python<'py>,
    cell: &PyOnceLock<Py<PyType>>,
    name: &str,
) -> Option<Bound<'py, PyType>> {
    cell.import(py, "shake", name).ok().cloned()
}

/// `shake.SolveError(message, frequency_hz)`; `None` when no frequency is at fault.
fn solve_error(py: Python<'_>, message: String, frequency_hz: Option<f64>) -> PyErr {
    match class(py, &SOLVE_ERROR, "SolveError") {
        Some(ty) => PyErr::from_type(ty, (message, frequency_hz)),
        None => PyArithmeticError::new_err(message),
    }
}

impl From<ShakeError> for PyErr {
    fn from(e: ShakeError) -> PyErr {
        let message = match &e.file {
            Some(file) if e.prefix_file => format!("{file}: {}", e.error),
            _ => e.error.to_string(),
        };
        Python::attach(|py| match e.error {
            Error::Model(ModelError {
                path, line, column, ..
            }) => match class(py, &MODEL_ERROR, "ModelError") {
                Some(ty) => PyErr::from_type(ty, (message, path, line, column, e.file)),
                None => PyValueError::new_err(message),
            },
            Error::Solve(e) => solve_error(py, message, e.frequency_hz()),
            Error::Argument(_) => PyValueError::new_err(message),
            Error::OutOfMemory { .. } => PyMemoryError::new_err(message),
            Error::Interrupted => PyKeyboardInterrupt::new_err(message),
        })
    }
}

/// `Result` whose error converts into the right Python exception with `?`.
pub type ShakeResult<T> = Result<T, ShakeError>;
