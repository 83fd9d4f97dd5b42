//! A mount axis's static load-deflection curve (the repository's docs/statics.md):
//! the force the mount puts on the body along the axis, `F(d)` (N), against
//! the axis's deflection `d` (m; powertrain side minus body side), the sign
//! rule of the mount responses, so a linear axis is `F = k d`.
//!
//! Between the data points `F` is the monotone cubic (PCHIP) through them,
//! so it is `C1` and never overshoots the data; beyond them it goes on along
//! the end slope. The dynamic rate at an operating point `d0` is
//! `dynamic_ratio F'(d0)`, or the supplier's table of dynamic rate against
//! preload `F(d0)` where one is given (held at its ends).
//!
//! Validation: at least two points; deflections finite and strictly
//! increasing, their range holding 0; forces finite, never decreasing,
//! rising overall and 0 at zero deflection (`|F(0)|` at rounding level of
//! the largest force); stops one negative and one positive; the dynamic
//! ratio `> 0`; a dynamic-rate table's preloads strictly increasing and its
//! rates `> 0`. Every error names the field path (and a CSV's file and line).

use crate::error::ModelError;
use crate::model_file::{curve_columns, CurveColumns, StaticCurveFile};
use crate::pchip::Pchip;
use std::path::Path;

/// One axis's validated static curve.
#[derive(Debug, Clone, PartialEq)]
pub struct StaticCurve {
    curve: Pchip,
    /// m: `[negative, positive]` deflections at the stops, where given.
    pub stops: Option<[f64; 2]>,
    /// The dynamic rate over the slope (1 where not given).
    pub dynamic_ratio: f64,
    /// N/m against N: the dynamic rate against preload, where given.
    dynamic_rate: Option<Pchip>,
}

impl StaticCurve {
    /// The data points: deflections (m) and forces (N).
    pub fn points(&self) -> (&[f64], &[f64]) {
        (self.curve.knots(), self.curve.values())
    }

    /// m: the deflections the data cover.
    pub fn range(&self) -> (f64, f64) {
        self.curve.range()
    }

    /// `F(d)`, N, and its slope `F'(d)`, N/m (beyond the data: along the
    /// end slope).
    pub fn force_and_slope(&self, d: f64) -> (f64, f64) {
        let (lo, hi) = self.curve.range();
        let end = d.clamp(lo, hi);
        let slope = self.curve.slope(d);
        (self.curve.eval(end) + slope * (d - end), slope)
    }

    /// `F(d)`, N.
    pub fn force(&self, d: f64) -> f64 {
        self.force_and_slope(d).0
    }

    /// The dynamic rate (N/m) at the operating point `d` (m), and whether a
    /// dynamic-rate table was read beyond its preloads (then held at its end).
    pub fn dynamic_rate(&self, d: f64) -> (f64, bool) {
        let (f, slope) = self.force_and_slope(d);
        match &self.dynamic_rate {
            Some(t) => {
                let (lo, hi) = t.range();
                (t.eval(f), f < lo || f > hi)
            }
            None => (self.dynamic_ratio * slope, false),
        }
    }

    /// A validated curve from its columns (`path` names it in errors).
    pub(super) fn new(
        c: &StaticCurveFile,
        path: &str,
        base_dir: Option<&Path>,
    ) -> Result<Self, ModelError> {
        let cols = curve_columns(c, path, base_dir)?;
        let curve = checked_curve(&cols, path)?;
        let stops = match c.stops {
            None => None,
            Some([lo, hi]) => {
                if !(lo.is_finite() && hi.is_finite() && lo < 0.0 && hi > 0.0) {
                    return Err(ModelError::new(
                        format!("{path}.stops"),
                        format!(
                            "must be [negative, positive] deflections (m), the stops on either \
                             side of the unloaded mount, got [{lo}, {hi}]"
                        ),
                    ));
                }
                Some([lo, hi])
            }
        };
        if c.dynamic_ratio.is_some() && c.dynamic_rate.is_some() {
            return Err(ModelError::new(
                format!("{path}.dynamic_rate"),
                "give `dynamic_ratio` or `dynamic_rate`, not both",
            ));
        }
        let dynamic_ratio = c.dynamic_ratio.unwrap_or(1.0);
        if !(dynamic_ratio.is_finite() && dynamic_ratio > 0.0) {
            return Err(ModelError::new(
                format!("{path}.dynamic_ratio"),
                format!("must be a finite number > 0, got {dynamic_ratio}"),
            ));
        }
        let dynamic_rate = match &c.dynamic_rate {
            None => None,
            Some(t) => {
                let at = |f: &str| format!("{path}.dynamic_rate.{f}");
                if t.preload.len() > crate::model_file::MAX_TABLE_POINTS {
                    return Err(ModelError::new(
                        at("preload"),
                        format!(
                            "at most {} points, got {}",
                            crate::model_file::MAX_TABLE_POINTS,
                            t.preload.len()
                        ),
                    ));
                }
                if t.rate.len() != t.preload.len() {
                    return Err(ModelError::new(
                        at("rate"),
                        format!(
                            "has {} values, preload has {}: the columns must be as long",
                            t.rate.len(),
                            t.preload.len()
                        ),
                    ));
                }
                if let Some((i, r)) = t
                    .rate
                    .iter()
                    .enumerate()
                    .find(|(_, r)| !(r.is_finite() && **r > 0.0))
                {
                    return Err(ModelError::new(
                        format!("{}[{i}]", at("rate")),
                        format!("must be a finite rate > 0 (N/m), got {r}"),
                    ));
                }
                Some(
                    Pchip::new(t.preload.clone(), t.rate.clone())
                        .map_err(|e| ModelError::new(at("preload"), e))?,
                )
            }
        };
        Ok(Self {
            curve,
            stops,
            dynamic_ratio,
            dynamic_rate,
        })
    }
}

/// The curve's PCHIP after the rules of the module docs.
fn checked_curve(cols: &CurveColumns, path: &str) -> Result<Pchip, ModelError> {
    let (d, f) = (&cols.deflection, &cols.force);
    let row = |column: &str, i: usize, what: String| match &cols.csv {
        None => ModelError::new(format!("{path}.{column}[{i}]"), what),
        Some(file) => ModelError::new(
            format!("{path}.file"),
            format!(
                "{} line {}: {column} {what}",
                file.display(),
                cols.csv_lines[i]
            ),
        ),
    };
    let whole = |column: &str, what: String| match &cols.csv {
        None => ModelError::new(format!("{path}.{column}"), what),
        Some(file) => ModelError::new(
            format!("{path}.file"),
            format!("{}: {what}", file.display()),
        ),
    };
    if d.len() < 2 {
        return Err(whole(
            "deflection",
            format!("a curve needs at least two points, got {}", d.len()),
        ));
    }
    for i in 0..d.len() {
        for (column, v) in [("deflection", d[i]), ("force", f[i])] {
            if !v.is_finite() || v.abs() > super::MAX_COEFFICIENT {
                return Err(row(
                    column,
                    i,
                    format!(
                        "must be a finite number of at most {:e}, got {v}",
                        super::MAX_COEFFICIENT
                    ),
                ));
            }
        }
        if i > 0 && d[i] <= d[i - 1] {
            return Err(row(
                "deflection",
                i,
                format!("must be strictly increasing: {} after {}", d[i], d[i - 1]),
            ));
        }
        if i > 0 && f[i] < f[i - 1] {
            return Err(row(
                "force",
                i,
                format!(
                    "must not decrease (a mount's force grows with its deflection): {} after {} \
                     at deflection {} after {}",
                    f[i],
                    f[i - 1],
                    d[i],
                    d[i - 1]
                ),
            ));
        }
    }
    let n = d.len();
    if !(d[0] <= 0.0 && d[n - 1] >= 0.0) {
        return Err(whole(
            "deflection",
            format!(
                "must hold 0 (the unloaded mount): the curve covers {} to {}",
                d[0],
                d[n - 1]
            ),
        ));
    }
    if f[n - 1] <= f[0] {
        return Err(whole(
            "force",
            format!(
                "must rise over the curve: {} at its start and at its end",
                f[0]
            ),
        ));
    }
    let curve = Pchip::new(d.clone(), f.clone()).map_err(|e| whole("deflection", e))?;
    let scale = f.iter().fold(0.0_f64, |a, v| a.max(v.abs()));
    let f0 = curve.eval(0.0);
    if f0.abs() > 1e-9 * scale {
        return Err(whole(
            "force",
            format!(
                "must be 0 at zero deflection (the unloaded mount carries nothing), the curve \
                 gives {f0} N there"
            ),
        ));
    }
    Ok(curve)
}
