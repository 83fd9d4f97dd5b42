//! Validation of the frequency-dependent parts of a model file: loss
//! factors, measured tables (inline or CSV), rotational stiffness and
//! two-point links. Each rule gives an error naming the field path (and, for
//! a CSV table, the file and its line); `validate.rs` calls in here.

use super::complex_stiffness::{ComplexStiffness, Extrapolate, StiffnessTable};
use super::{Link, Rotational};
use crate::error::ModelError;
use crate::model_file::{
    table_columns, CsvContext, ExtrapolateFile, LinkFile, MountFile, TableColumns, TableFile,
    TableForm,
};
use nalgebra::Vector3;
use std::path::Path;
use std::sync::Arc;

/// Local axis names, for labels and messages.
pub const AXES: [&str; 3] = ["u", "v", "w"];

fn bad(path: impl Into<String>, message: impl Into<String>) -> ModelError {
    ModelError::new(path, message)
}

/// The error for row `i` of column `c` (0, 1, 2) of a table at `path`:
/// inline `path.name[i]`, or for a CSV `path.file` with its line.
fn row_error(cols: &TableColumns, path: &str, c: usize, i: usize, what: String) -> ModelError {
    let name = cols.names()[c];
    match &cols.csv {
        None => bad(format!("{path}.{name}[{i}]"), what),
        Some(file) => bad(
            format!("{path}.file"),
            format!(
                "{} line {}: {name} {what}",
                file.display(),
                cols.csv_lines[i]
            ),
        ),
    }
}

/// A validated measured table at field path `path`, labelled `label` in
/// messages. Rules: at least two points; frequencies finite, `>= 0` Hz and
/// strictly increasing; storage (real part) `> 0`; loss angle in
/// `[0, 90)` degrees (imaginary part `>= 0`); every value finite.
pub fn table(
    t: &TableFile,
    path: &str,
    label: String,
    csv: CsvContext<'_>,
) -> Result<StiffnessTable, ModelError> {
    let cols = table_columns(t, path, csv)?;
    let n = cols.frequency_hz.len();
    if n < 2 {
        let at = match &cols.csv {
            Some(_) => format!("{path}.file"),
            None => format!("{path}.frequency_hz"),
        };
        return Err(bad(
            at,
            format!("a table needs at least two points, got {n}"),
        ));
    }
    let mut storage = Vec::with_capacity(n);
    let mut loss = Vec::with_capacity(n);
    for i in 0..n {
        let (f, a, b) = (cols.frequency_hz[i], cols.a[i], cols.b[i]);
        for (c, v) in [(0, f), (1, a), (2, b)] {
            if !v.is_finite() {
                return Err(row_error(
                    &cols,
                    path,
                    c,
                    i,
                    format!("must be a finite number, got {v}"),
                ));
            }
        }
        if f < 0.0 {
            return Err(row_error(
                &cols,
                path,
                0,
                i,
                format!("must be >= 0 Hz, got {f}"),
            ));
        }
        if i > 0 && f <= cols.frequency_hz[i - 1] {
            return Err(row_error(
                &cols,
                path,
                0,
                i,
                format!(
                    "must be strictly increasing: {f} Hz after {} Hz",
                    cols.frequency_hz[i - 1]
                ),
            ));
        }
        // Values the solve cannot hold are refused here, at the row, not
        // later at the field they are copied into.
        for (c, v) in [(1, a), (2, b)] {
            if v.abs() > super::MAX_COEFFICIENT {
                return Err(row_error(
                    &cols,
                    path,
                    c,
                    i,
                    format!(
                        "{v:e} is too large, out of the range this model can solve in double \
                         precision (at most {:e})",
                        super::MAX_COEFFICIENT
                    ),
                ));
            }
        }
        if a <= 0.0 {
            let what = match cols.form {
                TableForm::StorageLoss => "the storage stiffness",
                TableForm::RealImag => "the real part (storage stiffness)",
            };
            return Err(row_error(
                &cols,
                path,
                1,
                i,
                format!("must be > 0 ({what}), got {a}"),
            ));
        }
        let delta = match cols.form {
            TableForm::StorageLoss => {
                if !(0.0..90.0).contains(&b) {
                    return Err(row_error(
                        &cols,
                        path,
                        2,
                        i,
                        format!("must be a loss angle in 0 <= deg < 90, got {b}"),
                    ));
                }
                b
            }
            TableForm::RealImag => {
                if b < 0.0 {
                    return Err(row_error(
                        &cols,
                        path,
                        2,
                        i,
                        format!("must be >= 0 (a loss angle in 0..90 deg), got {b}"),
                    ));
                }
                b.atan2(a).to_degrees()
            }
        };
        storage.push(a);
        loss.push(delta);
    }
    let extrapolate = match t.extrapolate {
        None | Some(ExtrapolateFile::Error) => Extrapolate::Error,
        Some(ExtrapolateFile::Hold) => Extrapolate::Hold,
    };
    StiffnessTable::new(label, cols.frequency_hz, storage, loss, extrapolate)
        .map_err(|e| bad(path, e))
}

/// Loss factors at `path`: each finite and `>= 0`.
fn loss_factors(path: &str, v: Option<[f64; 3]>) -> Result<[f64; 3], ModelError> {
    let v = v.unwrap_or([0.0; 3]);
    for (i, x) in v.iter().enumerate() {
        if !x.is_finite() {
            return Err(bad(
                format!("{path}[{i}]"),
                format!("must be a finite number, got {x}"),
            ));
        }
        if *x < 0.0 {
            return Err(bad(
                format!("{path}[{i}]"),
                format!("must be >= 0 (a loss factor), got {x}"),
            ));
        }
    }
    Ok(v)
}

/// A loss factor's complex stiffness, or none for `eta = 0` (then the axis
/// is exactly the viscous `k + j w c`).
fn hysteretic(stiffness: f64, eta: f64) -> Option<ComplexStiffness> {
    (eta > 0.0).then_some(ComplexStiffness::LossFactor {
        stiffness,
        loss_factor: eta,
    })
}

/// Per-axis complex stiffness, whether the mount is a measured hydraulic
/// mount, and its rotational stiffness.
pub type MountExtras = ([Option<ComplexStiffness>; 3], bool, Option<Rotational>);

/// What a mount adds beyond its rubber: per-axis complex stiffness (loss
/// factors and tables), whether it is a measured hydraulic mount, and its
/// rotational stiffness. `stiffness` and `damping` are the mount's validated
/// values; a table axis must have them (and its loss factor) at 0, and
/// `stiffness` is then set to the table's static stiffness.
pub fn mount(
    m: &MountFile,
    k: usize,
    csv: CsvContext<'_>,
    stiffness: &mut [f64; 3],
    damping: &[f64; 3],
) -> Result<MountExtras, ModelError> {
    let at = |f: &str| format!("mounts[{k}].{f}");
    let eta = loss_factors(&at("loss_factor"), m.loss_factor)?;
    let mut complex: [Option<ComplexStiffness>; 3] = Default::default();
    for a in 0..3 {
        complex[a] = hysteretic(stiffness[a], eta[a]);
    }
    let mut tables: [Option<(&TableFile, String)>; 3] = Default::default();
    if let Some(measured) = &m.measured {
        for (a, t) in measured.axes().into_iter().enumerate() {
            tables[a] = t.map(|t| (t, at(&format!("measured.{}", AXES[a]))));
        }
    }
    let measured_hydraulic = m.hydraulic_table.is_some();
    if let Some(t) = &m.hydraulic_table {
        if m.hydraulic.is_some() {
            return Err(bad(
                at("hydraulic_table"),
                "give the hydraulic mount as the lumped model (`hydraulic`) or as its \
                 measured axial stiffness (`hydraulic_table`), not both",
            ));
        }
        if tables[2].is_some() {
            return Err(bad(
                at("measured.w"),
                "the w axis is already given by hydraulic_table",
            ));
        }
        tables[2] = Some((t, at("hydraulic_table")));
    }
    for (a, entry) in tables.iter().enumerate() {
        let Some((t, path)) = entry else { continue };
        for (field, v) in [
            ("stiffness", stiffness[a]),
            ("damping", damping[a]),
            ("loss_factor", eta[a]),
        ] {
            if v != 0.0 {
                return Err(bad(
                    at(&format!("{field}[{a}]")),
                    format!(
                        "axis {} is given by the table at {path}, which replaces its \
                         stiffness, damping and loss factor: write 0 here, got {v}",
                        AXES[a]
                    ),
                ));
            }
        }
        let label = format!("mounts[{k}] `{}` axis {}", m.name, AXES[a]);
        let t = table(t, path, label, csv)?;
        stiffness[a] = t.storage()[0];
        complex[a] = Some(ComplexStiffness::Table(Arc::new(t)));
    }
    let rotational = match m.rotational_stiffness {
        None => {
            for (field, given) in [
                ("rotational_damping", m.rotational_damping.is_some()),
                ("rotational_loss_factor", m.rotational_loss_factor.is_some()),
            ] {
                if given {
                    return Err(bad(at(field), "needs rotational_stiffness"));
                }
            }
            None
        }
        Some(ks) => {
            let ks = non_negative_all(&at("rotational_stiffness"), ks)?;
            let cs = non_negative_all(
                &at("rotational_damping"),
                m.rotational_damping.unwrap_or([0.0; 3]),
            )?;
            let eta = loss_factors(&at("rotational_loss_factor"), m.rotational_loss_factor)?;
            Some(Rotational {
                stiffness: ks,
                damping: cs,
                complex_stiffness: [0, 1, 2].map(|a| hysteretic(ks[a], eta[a])),
            })
        }
    };
    Ok((complex, measured_hydraulic, rotational))
}

fn non_negative(path: &str, v: f64) -> Result<f64, ModelError> {
    if !v.is_finite() {
        Err(bad(path, format!("must be a finite number, got {v}")))
    } else if v < 0.0 {
        Err(bad(path, format!("must be >= 0, got {v}")))
    } else {
        Ok(v)
    }
}

fn non_negative_all(path: &str, v: [f64; 3]) -> Result<[f64; 3], ModelError> {
    for (i, x) in v.iter().enumerate() {
        non_negative(&format!("{path}[{i}]"), *x)?;
    }
    Ok(v)
}

fn point(path: &str, v: [f64; 3]) -> Result<Vector3<f64>, ModelError> {
    for (i, x) in v.iter().enumerate() {
        if !x.is_finite() {
            return Err(bad(
                format!("{path}[{i}]"),
                format!("must be a finite number, got {x}"),
            ));
        }
    }
    Ok(Vector3::from(v))
}

/// The static curves of mount `k` (file `m`), per axis. An axis given by
/// a measured table (`complex_stiffness`), or the axial direction of a
/// hydraulic mount (`hydraulic`), takes no curve: its rate is the table's or
/// the fluid model's, which an operating point could not set.
pub fn static_curves(
    m: &MountFile,
    k: usize,
    base_dir: Option<&Path>,
    complex_stiffness: &[Option<ComplexStiffness>; 3],
    hydraulic: bool,
) -> Result<[Option<super::StaticCurve>; 3], ModelError> {
    let mut out = [None, None, None];
    let Some(curves) = &m.static_curve else {
        return Ok(out);
    };
    for (axis, c) in curves.axes().into_iter().enumerate() {
        let Some(c) = c else { continue };
        let path = format!("mounts[{k}].static_curve.{}", AXES[axis]);
        if hydraulic && axis == 2 {
            return Err(bad(
                path,
                "a hydraulic mount's axial (w) rate is its fluid model's or its measured table's: \
                 a static curve is for its u and v",
            ));
        }
        if complex_stiffness[axis]
            .as_ref()
            .is_some_and(|c| c.table().is_some())
        {
            return Err(bad(
                path,
                format!(
                    "axis {} is given by a measured table, which sets its rate: a static curve \
                     cannot change it",
                    AXES[axis]
                ),
            ));
        }
        out[axis] = Some(super::StaticCurve::new(c, &path, base_dir)?);
    }
    Ok(out)
}

/// Rewrites every relative table `file` of `file` as an absolute path in
/// `base_dir`, so that the model's file reads back from anywhere (its YAML
/// text, a copy, a pickle). Without a directory nothing changes (a relative
/// path is then an error of validation).
pub fn resolve_table_paths(file: &mut crate::ModelFile, base_dir: Option<&Path>) {
    let Some(dir) = base_dir else { return };
    let absolute = |f: &mut String| {
        if Path::new(f.as_str()).is_relative() {
            let joined = dir.join(f.as_str());
            let full = std::path::absolute(&joined).unwrap_or(joined);
            *f = full.to_string_lossy().into_owned();
        }
    };
    for t in file.tables_mut() {
        if let Some(f) = t.file.as_mut() {
            absolute(f);
        }
    }
    file.curve_files_mut().for_each(absolute);
    if let Some(frf) = file.body.as_mut().and_then(|b| b.frf.as_mut()) {
        absolute(frf);
    }
}

/// Validated link `k`.
pub fn link(l: &LinkFile, k: usize, csv: CsvContext<'_>) -> Result<Link, ModelError> {
    let at = |f: &str| format!("links[{k}].{f}");
    let p = point(&at("powertrain_point"), l.powertrain_point)?;
    let b = point(&at("body_point"), l.body_point)?;
    let d = b - p;
    let scale = d.amax();
    if scale == 0.0 {
        return Err(bad(
            at("body_point"),
            "must differ from powertrain_point: a link acts along the line between its points",
        ));
    }
    let direction = (d / scale).normalize();
    let (stiffness, damping, complex) = match &l.table {
        Some(t) => {
            for (field, given) in [
                ("stiffness", l.stiffness.is_some()),
                ("damping", l.damping.is_some()),
                ("loss_factor", l.loss_factor.is_some()),
            ] {
                if given {
                    return Err(bad(
                        at(field),
                        "the link is given by its table, which replaces stiffness, damping \
                         and loss factor: leave this out",
                    ));
                }
            }
            let label = format!("links[{k}] `{}`", l.name);
            let t = table(t, &at("table"), label, csv)?;
            (
                t.storage()[0],
                0.0,
                Some(ComplexStiffness::Table(Arc::new(t))),
            )
        }
        None => {
            let ks = non_negative(
                &at("stiffness"),
                l.stiffness.ok_or_else(|| {
                    bad(
                        at("stiffness"),
                        "required field is missing (or give the link's `table`)",
                    )
                })?,
            )?;
            let cs = non_negative(&at("damping"), l.damping.unwrap_or(0.0))?;
            let eta = l.loss_factor.unwrap_or(0.0);
            if !eta.is_finite() || eta < 0.0 {
                return Err(bad(
                    at("loss_factor"),
                    format!("must be >= 0 (a loss factor), got {eta}"),
                ));
            }
            (ks, cs, hysteretic(ks, eta))
        }
    };
    Ok(Link {
        name: l.name.clone(),
        powertrain_point: p,
        body_point: b,
        direction,
        stiffness,
        damping,
        complex_stiffness: complex,
    })
}
