//! Number and field formatting for CSV files and terminal tables.
//!
//! CSV numbers are written with Rust's shortest round-trip formatting, so
//! `float(text)` in Python gives back exactly the `f64` the solver computed:
//! plain decimal for magnitudes in `[1e-5, 1e16)`, scientific (`1.25e-7`)
//! otherwise, `NaN`, `inf` and `-inf` for non-finite values.

use std::borrow::Cow;
use std::fmt;

/// An `f64` formatted for CSV, exactly (round-trip).
#[derive(Debug, Clone, Copy)]
pub struct Num(pub f64);

impl fmt::Display for Num {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let v = self.0;
        let a = v.abs();
        if v == 0.0 || !v.is_finite() || (1e-5..1e16).contains(&a) {
            write!(f, "{v}")
        } else {
            write!(f, "{v:e}")
        }
    }
}

/// A CSV field, quoted when it contains a comma, quote or line break.
pub fn field(s: &str) -> Cow<'_, str> {
    if s.contains([',', '"', '\n', '\r']) {
        Cow::Owned(format!("\"{}\"", s.replace('"', "\"\"")))
    } else {
        Cow::Borrowed(s)
    }
}

/// `v` with `digits` significant digits, for humans: fixed point for
/// moderate magnitudes, scientific otherwise.
pub fn sig(v: f64, digits: usize) -> String {
    if !v.is_finite() {
        return format!("{v}");
    }
    if v == 0.0 {
        return "0".into();
    }
    let e = v.abs().log10().floor() as i32;
    if (-3..6).contains(&e) {
        let decimals = (digits as i32 - 1 - e).max(0) as usize;
        format!("{v:.decimals$}")
    } else {
        format!("{v:.prec$e}", prec = digits.saturating_sub(1))
    }
}

/// A percentage change with sign, one decimal.
pub fn percent(v: f64) -> String {
    if v.is_finite() {
        format!("{v:+.1}%")
    } else {
        format!("{v}")
    }
}

/// `v` as a JSON value that never hides a non-finite number: a number when
/// finite, else the string `"inf"`, `"-inf"` or `"NaN"` (the CSV spelling;
/// JSON has no such numbers, and `null` would read as "missing").
pub fn json_f64(v: f64) -> serde_json::Value {
    match serde_json::Number::from_f64(v) {
        Some(n) => serde_json::Value::Number(n),
        None => serde_json::Value::String(Num(v).to_string()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_round_trip() {
        for v in [
            0.0,
            -0.0,
            0.5,
            30.000000000000004,
            461.1412345678901,
            1.25e-10,
            -3.3e-7,
            6.02e23,
            f64::MIN_POSITIVE,
            f64::MAX,
            0.1 + 0.2,
        ] {
            let s = Num(v).to_string();
            assert_eq!(s.parse::<f64>().unwrap().to_bits(), v.to_bits(), "{s}");
        }
        assert_eq!(Num(0.5).to_string(), "0.5");
        assert_eq!(Num(1.25e-10).to_string(), "1.25e-10");
        assert_eq!(Num(f64::NAN).to_string(), "NaN");
    }

    #[test]
    fn fields_are_quoted_when_needed() {
        assert_eq!(field("accel:body.z"), "accel:body.z");
        assert_eq!(field("a,b"), "\"a,b\"");
        assert_eq!(field("say \"hi\""), "\"say \"\"hi\"\"\"");
    }

    #[test]
    fn significant_digits() {
        assert_eq!(sig(461.1412, 5), "461.14");
        assert_eq!(sig(11.11312, 5), "11.113");
        assert_eq!(sig(0.0012345, 3), "0.00123");
        assert_eq!(sig(1.5e7, 3), "1.50e7");
        assert_eq!(percent(-12.345), "-12.3%");
        assert_eq!(percent(3.0), "+3.0%");
    }
}
