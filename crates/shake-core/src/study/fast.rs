//! The per-design fast evaluator. For parameters on which `M`, `C`, `K`,
//! `K_u`, `C_u` and `F_u` depend linearly (stiffness, damping, masses,
//! inertias of a model without frequency-dependent terms), a design's
//! matrices are the base matrices plus exact increments, `S(p) = S(p0) +
//! sum_j (p_j - p0_j) dS_j`, instead of a file rebuilt, re-validated and
//! re-assembled.

use super::evaluate::Study;
use super::param::Parameter;
use crate::error::{ArgumentError, Error};
use crate::model::Model;

/// What a study precomputes for its fast path.
#[derive(Debug, Clone, Default)]
pub(crate) struct Fast {}

impl Fast {
    pub(crate) fn new(_base: &Model, _params: &[Parameter]) -> Fast {
        Fast {}
    }

    /// The metrics of a design by the fast path, or `None` when it does not
    /// apply (the caller then rebuilds the model).
    pub(crate) fn evaluate(
        &self,
        _study: &Study,
        _values: &[f64],
    ) -> Option<Result<Vec<f64>, Error>> {
        None
    }
}

/// The frequency of the loss-angle peak of lumped hydraulic mount `mount`, Hz.
pub(crate) fn loss_angle_peak_hz(
    _model: &Model,
    _mount: usize,
    _frequency_hz: &[f64],
    _band: (f64, f64),
) -> Result<f64, Error> {
    Err(ArgumentError::new("metrics", "loss_angle_peak_hz is not available yet").into())
}
