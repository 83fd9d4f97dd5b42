//! `mounts[i].static_curve`: the serde mirror of a mount's static
//! load-deflection curves, one per local axis u, v, w (the repository's docs/statics.md).
//!
//! A curve gives the force the mount puts on the body along the axis (N)
//! against the axis's deflection (powertrain side minus body side, m), the
//! sign rule of the mount responses: inline `deflection` and `force` in the
//! model file's units, or a CSV `file` whose header states its units
//! ([`CURVE_CSV_HEADERS`]: `deflection_m,force_n`, or with `mm` and `kn`);
//! a CSV's numbers never take the file's `units:`. Optional: the stops
//! (the deflections at which the mount meets its stop, one negative and one
//! positive), and how the dynamic rate at an operating point follows from
//! the curve (`dynamic_ratio` times its slope, or a `dynamic_rate` table
//! against preload). Checked on validation (`crate::model`).

use super::number;
use super::table::{read_rows, CsvRows};
use crate::error::ModelError;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// Accepted headers of a static curve CSV, with the factors that take the
/// deflection column to m and the force column to N.
pub const CURVE_CSV_HEADERS: [(&str, f64, f64); 4] = [
    ("deflection_m,force_n", 1.0, 1.0),
    ("deflection_mm,force_n", 1e-3, 1.0),
    ("deflection_mm,force_kn", 1e-3, 1e3),
    ("deflection_m,force_kn", 1.0, 1e3),
];

/// `mounts[i].static_curve`: a curve per local axis (each optional).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StaticCurvesFile {
    /// Along u.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub u: Option<StaticCurveFile>,
    /// Along v.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub v: Option<StaticCurveFile>,
    /// Along w.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub w: Option<StaticCurveFile>,
}

impl StaticCurvesFile {
    /// The three axes' curves, u, v, w.
    pub fn axes(&self) -> [Option<&StaticCurveFile>; 3] {
        [self.u.as_ref(), self.v.as_ref(), self.w.as_ref()]
    }

    /// The three axes' curves, mutable.
    pub fn axes_mut(&mut self) -> [Option<&mut StaticCurveFile>; 3] {
        [self.u.as_mut(), self.v.as_mut(), self.w.as_mut()]
    }
}

/// One axis's static curve.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StaticCurveFile {
    /// CSV file, relative to the model file's directory or absolute.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub file: Option<String>,
    /// m, strictly increasing, through 0.
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "number::optional_list"
    )]
    pub deflection: Option<Vec<f64>>,
    /// N, never decreasing, 0 at zero deflection.
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "number::optional_list"
    )]
    pub force: Option<Vec<f64>>,
    /// m: `[negative, positive]`, the deflections at which the mount meets
    /// its stops.
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "number::optional_array"
    )]
    pub stops: Option<[f64; 2]>,
    /// The dynamic rate at an operating point over the curve's slope there;
    /// default 1.
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "number::optional_number"
    )]
    pub dynamic_ratio: Option<f64>,
    /// The dynamic rate against preload, where the supplier gives one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dynamic_rate: Option<DynamicRateFile>,
}

/// `...static_curve.<axis>.dynamic_rate`: the dynamic rate (N/m) against
/// the static force on the mount (the curve's force at the operating
/// point, N, its sign rule).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DynamicRateFile {
    /// N, strictly increasing.
    #[serde(deserialize_with = "number::list")]
    pub preload: Vec<f64>,
    /// N/m, `> 0`.
    #[serde(deserialize_with = "number::list")]
    pub rate: Vec<f64>,
}

/// A curve's columns as read (SI), with the CSV lines for messages.
#[derive(Debug, Clone, PartialEq)]
pub struct CurveColumns {
    /// m.
    pub deflection: Vec<f64>,
    /// N.
    pub force: Vec<f64>,
    /// Per row, the CSV line (1-based); empty for an inline curve.
    pub csv_lines: Vec<usize>,
    /// The CSV file read, if any.
    pub csv: Option<PathBuf>,
}

/// The columns of curve `c` at field path `path`, inline or read from its
/// CSV relative to `base_dir`.
pub fn curve_columns(
    c: &StaticCurveFile,
    path: &str,
    base_dir: Option<&Path>,
) -> Result<CurveColumns, ModelError> {
    if let Some(file) = &c.file {
        for (name, given) in [
            ("deflection", c.deflection.is_some()),
            ("force", c.force.is_some()),
        ] {
            if given {
                return Err(ModelError::new(
                    format!("{path}.{name}"),
                    "give the curve either as `file` or inline, not both",
                ));
            }
        }
        let headers = CURVE_CSV_HEADERS.map(|h| h.0);
        let described = format!("one of {}", headers.map(|h| format!("`{h}`")).join(", "));
        let CsvRows { full, header, rows } = read_rows(
            file,
            &format!("{path}.file"),
            base_dir,
            &headers,
            &described,
        )?;
        let (_, to_m, to_n) = CURVE_CSV_HEADERS[header];
        return Ok(CurveColumns {
            deflection: rows.iter().map(|r| r.values[0] * to_m).collect(),
            force: rows.iter().map(|r| r.values[1] * to_n).collect(),
            csv_lines: rows.iter().map(|r| r.line).collect(),
            csv: Some(full),
        });
    }
    let need = |name: &str, v: &Option<Vec<f64>>| {
        v.clone().ok_or_else(|| {
            ModelError::new(
                format!("{path}.{name}"),
                "required field is missing: a curve needs `file`, or `deflection` and `force`",
            )
        })
    };
    let deflection = need("deflection", &c.deflection)?;
    let force = need("force", &c.force)?;
    if force.len() != deflection.len() {
        return Err(ModelError::new(
            format!("{path}.force"),
            format!(
                "has {} values, deflection has {}: the columns must be as long",
                force.len(),
                deflection.len()
            ),
        ));
    }
    if deflection.len() > super::MAX_TABLE_POINTS {
        return Err(ModelError::new(
            format!("{path}.deflection"),
            format!(
                "at most {} points, got {}",
                super::MAX_TABLE_POINTS,
                deflection.len()
            ),
        ));
    }
    Ok(CurveColumns {
        deflection,
        force,
        csv_lines: Vec::new(),
        csv: None,
    })
}
