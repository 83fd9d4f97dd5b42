//! The amplitude of an engine order against engine speed, constant or a
//! table interpolated linearly in rpm (never extrapolated): a leaf that the
//! model (an engine's gas torque) and the order analysis both use, so the
//! layering stays one-way.

use crate::error::{ArgumentError, Hz};

/// The amplitude of an engine order against engine speed: N m for a
/// torque, N for a force.
#[derive(Debug, Clone, PartialEq)]
pub enum Amplitude {
    /// The same amplitude at every rpm (finite, >= 0).
    Constant(f64),
    /// Amplitudes at rpm points (strictly increasing, > 0), interpolated
    /// linearly in rpm; the table must cover the rpm range asked.
    Table {
        /// Engine speeds, rpm.
        rpm: Vec<f64>,
        /// Amplitude at each, N m or N (finite, >= 0).
        amplitude: Vec<f64>,
    },
}

impl Amplitude {
    /// The amplitude at each of `rpm` (already checked finite and > 0): an
    /// argument error `amplitude` for a bad table, or one that does not
    /// cover `rpm`'s range (both ranges named).
    pub fn at(&self, rpm: &[f64]) -> Result<Vec<f64>, ArgumentError> {
        let bad = |m: String| ArgumentError::new("amplitude", m);
        match self {
            Amplitude::Constant(a) => {
                if !(a.is_finite() && *a >= 0.0) {
                    return Err(bad(format!("must be finite and >= 0, got {a}")));
                }
                Ok(vec![*a; rpm.len()])
            }
            Amplitude::Table {
                rpm: at,
                amplitude: a,
            } => {
                if at.is_empty() || at.len() != a.len() {
                    return Err(bad(format!(
                        "a table needs one amplitude per rpm and at least one row, got {} rpm \
                         and {} amplitudes",
                        at.len(),
                        a.len()
                    )));
                }
                for (i, (&r, &v)) in at.iter().zip(a).enumerate() {
                    if !(r.is_finite() && r > 0.0) {
                        return Err(bad(format!(
                            "table row {i}: rpm must be finite and > 0, got {}",
                            Hz(r)
                        )));
                    }
                    if i > 0 && r <= at[i - 1] {
                        return Err(bad(format!(
                            "table row {i}: rpm must increase strictly, got {} after {}",
                            Hz(r),
                            Hz(at[i - 1])
                        )));
                    }
                    if !(v.is_finite() && v >= 0.0) {
                        return Err(bad(format!(
                            "table row {i}: the amplitude must be finite and >= 0, got {v}"
                        )));
                    }
                }
                let (lo, hi) = (at[0], at[at.len() - 1]);
                let (min, max) = min_max(rpm);
                if min < lo || max > hi {
                    return Err(bad(format!(
                        "the table covers {}-{} rpm, not the rpm range asked, {}-{} rpm",
                        Hz(lo),
                        Hz(hi),
                        Hz(min),
                        Hz(max)
                    )));
                }
                Ok(rpm.iter().map(|&r| interpolate(at, a, r)).collect())
            }
        }
    }
}

fn min_max(v: &[f64]) -> (f64, f64) {
    v.iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &x| {
            (lo.min(x), hi.max(x))
        })
}

/// Linear interpolation of `(x, y)` at `x0` inside `[x[0], x[last]]`.
fn interpolate(x: &[f64], y: &[f64], x0: f64) -> f64 {
    let k = x.partition_point(|&v| v < x0);
    if k == 0 {
        return y[0];
    }
    if k == x.len() {
        return y[x.len() - 1];
    }
    let t = (x0 - x[k - 1]) / (x[k] - x[k - 1]);
    y[k - 1] + t * (y[k] - y[k - 1])
}
