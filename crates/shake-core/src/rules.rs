//! The rules a number or vector of a model file must meet, shared by the
//! conversion to SI units and the VCS (`model_file::conversion`) and by
//! validation (`model`): each error names the field path. One home, so
//! that the file layer does not reach into the model layer (the layering
//! is one-way: `model` reads `model_file`, never the reverse).

use crate::error::ModelError;
use nalgebra::Vector3;

/// Orthogonality limit of mount (and principal) axes: `|u . w| <= 1e-3`
/// after normalising, enough for direction cosines rounded to four decimals.
/// Within it, u is re-orthogonalised to w; beyond it, an error.
pub const AXES_ORTHOGONALITY_TOL: f64 = 1e-3;

/// Axes closer than this to orthogonal (`|u . w|`) are re-orthogonalised
/// without a note: the rounding of exact data.
pub const AXES_NOTE_TOL: f64 = 1e-9;

pub(crate) fn finite(path: &str, v: f64) -> Result<f64, ModelError> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(ModelError::new(
            path,
            format!("must be a finite number, got {v}"),
        ))
    }
}

pub(crate) fn positive(path: &str, v: f64) -> Result<f64, ModelError> {
    if finite(path, v)? > 0.0 {
        Ok(v)
    } else {
        Err(ModelError::new(path, format!("must be > 0, got {v}")))
    }
}

pub(crate) fn non_negative(path: &str, v: f64) -> Result<f64, ModelError> {
    if finite(path, v)? >= 0.0 {
        Ok(v)
    } else {
        Err(ModelError::new(path, format!("must be >= 0, got {v}")))
    }
}

pub(crate) fn finite_all<const N: usize>(path: &str, v: [f64; N]) -> Result<[f64; N], ModelError> {
    for (i, x) in v.iter().enumerate() {
        finite(&format!("{path}[{i}]"), *x)?;
    }
    Ok(v)
}

pub(crate) fn non_negative_all(path: &str, v: [f64; 3]) -> Result<[f64; 3], ModelError> {
    for (i, x) in v.iter().enumerate() {
        non_negative(&format!("{path}[{i}]"), *x)?;
    }
    Ok(v)
}

/// The direction of `v`. It is scaled by its largest component before the
/// norm is taken, so `[1e200, 0, 0]` and `[1e-200, 0, 0]` are +X, not overflow
/// or underflow to a zero length.
pub(crate) fn unit(path: &str, v: [f64; 3]) -> Result<Vector3<f64>, ModelError> {
    let v = Vector3::from(finite_all(path, v)?);
    let scale = v.amax();
    if scale == 0.0 {
        return Err(ModelError::new(path, "must not be a zero-length vector"));
    }
    Ok((v / scale).normalize())
}
