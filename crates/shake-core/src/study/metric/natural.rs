//! `natural_hz:<k>`: the k-th (1-based) undamped natural frequency of the
//! whole model, Hz, from `K phi = w^2 M phi`.
//!
//! Gradient: `d(w^2) = phi^T (dK - w^2 dM) phi` with `phi` mass-normalised
//! (the eigenvalue derivative of a symmetric pencil).

use super::{MetricKind, NameContext, Solves};
use crate::error::{ArgumentError, Error};
use crate::model::Model;
use crate::study::evaluate::DesignContext;
use crate::study::sensitivity::{frequency_derivative, mass_normalised, GradientContext};
use crate::substructure::CoupledSolver;

pub(crate) const GRAMMAR: &str = "natural_hz:<k>";

/// An undamped natural frequency of the whole model.
#[derive(Debug, Clone, PartialEq)]
pub struct NaturalMetric {
    /// 0-based index among the ascending frequencies (1-based in the name).
    pub index: usize,
}

impl NaturalMetric {
    pub(crate) fn parse(rest: &str, cx: &NameContext<'_>) -> Result<Self, ArgumentError> {
        let n = cx.model.dofs().len();
        match rest.parse::<usize>() {
            Ok(k) if (1..=n).contains(&k) => Ok(Self { index: k - 1 }),
            _ => Err(cx.bad(format!(
                "the mode number must be 1..{n} (the model has {n} DOFs), got `{rest}`"
            ))),
        }
    }
}

impl MetricKind for NaturalMetric {
    fn name(&self, _model: &Model) -> String {
        format!("natural_hz:{}", self.index + 1)
    }

    fn unit(&self, _model: &Model) -> String {
        "Hz".into()
    }

    fn solves(&self) -> Solves {
        Solves::Nothing
    }

    fn check_coupled(&self, _coupled: &CoupledSolver, name: &str) -> Result<(), Error> {
        Err(ArgumentError::new(
            "metrics",
            format!(
                "`{name}`: the whole vehicle's natural frequencies need its rigid body; the body \
                 is given by its FRFs (body.frf): use `powertrain_hz:<mode>` (the powertrain on \
                 its mounts) or a peak"
            ),
        )
        .into())
    }

    fn value(&self, cx: &mut DesignContext<'_>) -> Result<f64, Error> {
        let s = &cx.design.both(cx.study)?.0;
        Ok(crate::modes::undamped(&s.m, &s.k)?.frequency_hz[self.index])
    }

    fn gradient(&self, cx: &mut GradientContext<'_>) -> Result<Vec<f64>, Error> {
        let s = &cx.s;
        let und = crate::modes::undamped(&s.m, &s.k)?;
        let f = und.frequency_hz[self.index];
        let phi = mass_normalised(&s.m, und.shapes.column(self.index).into_owned());
        Ok(cx
            .ds
            .iter()
            .map(|d| frequency_derivative(f, &phi, &d.k, &d.m))
            .collect())
    }
}
