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

/// Why `f` is not a valid frequency, or `None` when it is.
fn fault(f: f64) -> Option<String> {
    if f.is_finite() && (0.0..=MAX_FREQUENCY_HZ).contains(&f) {
        None
    } else if f.is_finite() && f > MAX_FREQUENCY_HZ {
        Some(format!(
            "frequencies must be at most {} Hz",
            Hz(MAX_FREQUENCY_HZ)
        ))
    } else {
        Some("frequencies must be finite and >= 0 Hz".to_string())
    }
}

/// Checks a frequency list: non-empty, every entry finite, `>= 0` Hz and
/// `<= MAX_FREQUENCY_HZ`. The error names the first bad entry.
pub fn check_frequencies(frequency_hz: &[f64]) -> Result<(), ArgumentError> {
    if frequency_hz.is_empty() {
        return Err(ArgumentError::new(
            "frequency_hz",
            "needs at least one frequency",
        ));
    }
    for (i, &f) in frequency_hz.iter().enumerate() {
        if let Some(why) = fault(f) {
            return Err(ArgumentError::new(
                "frequency_hz",
                format!("entry {i} is {} Hz: {why}", Hz(f)),
            ));
        }
    }
    Ok(())
}

/// Checks one frequency given as the argument `argument` (e.g. a modal
/// analysis's reference frequency `at_hz`), by the same rule.
pub fn check_frequency(argument: &str, f: f64) -> Result<(), ArgumentError> {
    match fault(f) {
        None => Ok(()),
        Some(why) => Err(ArgumentError::new(argument, format!("{} Hz: {why}", Hz(f)))),
    }
}
