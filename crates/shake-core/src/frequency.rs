//! Validated frequencies: the one check every analysis applies to a
//! frequency list before it solves or evaluates anything.
//!
//! A frequency is finite, `>= 0` Hz and at most [`MAX_FREQUENCY_HZ`]. The
//! limit keeps `w^2 = (2 pi f)^2 <= 4e25 (rad/s)^2`, so `w^2 M`, `j w C` and
//! a hydraulic mount's `w^2 m_i` stay finite for any mass below about
//! 1e280 kg, while it lies nine decades above any vehicle dynamics (below
//! 1 kHz): no meaningful grid is refused, and no grid overflows the
//! dynamic stiffness. This module depends on nothing but the error type, so
//! elements, the solver and the analyses can all use it.

use crate::error::{ArgumentError, Hz};

/// Largest accepted frequency, Hz (see the module docs for why 1e12).
pub const MAX_FREQUENCY_HZ: f64 = 1e12;

/// Checks a frequency list: non-empty, every entry finite, `>= 0` Hz and
/// `<= MAX_FREQUENCY_HZ`. The error names the first bad entry.
pub fn check_frequencies(frequency_hz: &[f64]) -> Result<(), ArgumentError> {
    if frequency_hz.is_empty() {
        return Err(ArgumentError::new(
            "frequency_hz",
            "needs at least one frequency",
        ));
    }
    if let Some((i, &f)) = frequency_hz
        .iter()
        .enumerate()
        .find(|(_, f)| !(f.is_finite() && **f >= 0.0 && **f <= MAX_FREQUENCY_HZ))
    {
        let why = if f.is_finite() && f > MAX_FREQUENCY_HZ {
            format!("frequencies must be at most {} Hz", Hz(MAX_FREQUENCY_HZ))
        } else {
            "frequencies must be finite and >= 0 Hz".to_string()
        };
        return Err(ArgumentError::new(
            "frequency_hz",
            format!("entry {i} is {} Hz: {why}", Hz(f)),
        ));
    }
    Ok(())
}

/// A frequency list that passed [`check_frequencies`], Hz.
#[derive(Debug, Clone, PartialEq)]
pub struct Frequencies(Vec<f64>);

impl Frequencies {
    /// Checks `frequency_hz` and wraps it.
    pub fn new(frequency_hz: Vec<f64>) -> Result<Self, ArgumentError> {
        check_frequencies(&frequency_hz)?;
        Ok(Self(frequency_hz))
    }

    /// The frequencies, Hz.
    pub fn as_slice(&self) -> &[f64] {
        &self.0
    }

    /// The frequencies, Hz, by value.
    pub fn into_vec(self) -> Vec<f64> {
        self.0
    }
}
