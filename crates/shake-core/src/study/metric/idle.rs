//! `idle:<response>:<rpm>[:<order>[:<excitation>]]`: `|response|` at an
//! engine speed, per unit amplitude of an excitation (the model's only
//! one, or the unit crank torque when it has none), at the order's
//! frequency `order rpm / 60` Hz (default order [`DEFAULT_IDLE_ORDER`]).
//!
//! Gradient: direct differentiation of the FRF at that one frequency,
//! `d|H|/dp = Re(conj(H) dH/dp) / |H|`.

use super::{MetricKind, NameContext, Solves};
use crate::analysis::order::{crank_torque_model, order_response_with};
use crate::analysis::{default_excitation, Amplitude, Load, ResponseSolver};
use crate::error::{ArgumentError, Error, Hz};
use crate::model::Model;
use crate::response::{InputKind, ResponseId};
use crate::solve::Solver;
use crate::study::evaluate::DesignContext;
use crate::study::sensitivity::{
    magnitude_derivative, response_derivative_targets, GradientContext,
};
use crate::substructure::response_labels;
use std::ops::ControlFlow;

pub(crate) const GRAMMAR: &str = "idle:<response>:<rpm>[:<order>[:<excitation>]]";

/// Default engine order of `idle` (the second order of a four-cylinder
/// four-stroke engine).
pub const DEFAULT_IDLE_ORDER: f64 = 2.0;

/// `|response|` at an engine speed per unit excitation amplitude.
#[derive(Debug, Clone, PartialEq)]
pub struct IdleMetric {
    /// The response.
    pub response: ResponseId,
    /// The excitation (index among the model's excitations); `None`:
    /// the model's only one, or the unit crank torque when it has none.
    pub excitation: Option<usize>,
    /// Engine speed, rpm.
    pub rpm: f64,
    /// Engine order.
    pub order: f64,
}

impl IdleMetric {
    pub(crate) fn parse(rest: &str, cx: &NameContext<'_>) -> Result<Self, ArgumentError> {
        let model = cx.model;
        let (response, rest) = cx.split_response(rest)?;
        let parts: Vec<&str> = rest.split(':').collect();
        if parts.len() > 3 {
            return Err(cx.bad("expected idle:<response>:<rpm>[:<order>[:<excitation>]]"));
        }
        let rpm = cx.number(parts[0], "the engine speed (rpm)")?;
        let order = match parts.get(1) {
            Some(o) => cx.number(o, "the order")?,
            None => DEFAULT_IDLE_ORDER,
        };
        let excitation = match parts.get(2) {
            None => None,
            Some(e) => {
                let names = model.excitation_names();
                Some(names.iter().position(|n| n == e).ok_or_else(|| {
                    cx.bad(format!(
                        "unknown excitation `{e}`; the model's: {}",
                        names.join(", ")
                    ))
                })?)
            }
        };
        if excitation.is_none() && model.excitations().len() > 1 {
            return Err(cx.bad(format!(
                "the model has several excitations, name one: \
                 idle:<response>:<rpm>:<order>:<excitation> ({})",
                model.excitation_names().join(", ")
            )));
        }
        Ok(Self {
            response,
            excitation,
            rpm,
            order,
        })
    }

    /// The frequency of the order at the speed, Hz.
    fn frequency_hz(&self) -> f64 {
        self.order * self.rpm / 60.0
    }
}

impl MetricKind for IdleMetric {
    fn name(&self, model: &Model) -> String {
        let labels = response_labels(model);
        let mut s = format!(
            "idle:{}:{}:{}",
            self.response.name(&labels),
            super::round_trip(self.rpm),
            super::round_trip(self.order)
        );
        if let Some(e) = self.excitation {
            s.push(':');
            s.push_str(model.excitations().get(e).map_or("#", |x| x.name.as_str()));
        }
        s
    }

    fn unit(&self, model: &Model) -> String {
        let labels = response_labels(model);
        let kinds = InputKind::of(model);
        let wheels = model.wheels().len();
        let per = match self.excitation {
            Some(e) => kinds[wheels + e].unit().to_string(),
            None if model.excitations().len() == 1 => kinds[wheels].unit().to_string(),
            None => "N m".into(),
        };
        format!("{}/({per})", self.response.si_unit(&labels))
    }

    /// The order's frequency is one the solver takes.
    fn check(&self, _model: &Model, name: &str) -> Result<(), ArgumentError> {
        let f = self.frequency_hz();
        crate::frequency::check_frequencies(&[f])
            .map_err(|e| super::bad(format!("`{name}`: {} Hz: {}", Hz(f), e.message)))
    }

    fn solves(&self) -> Solves {
        Solves::At(self.frequency_hz())
    }

    fn reads_mount_forces(&self) -> bool {
        matches!(self.response, ResponseId::MountForce { .. })
    }

    fn value(&self, cx: &mut DesignContext<'_>) -> Result<f64, Error> {
        let study = cx.study;
        let model = cx.design.model(study)?;
        let name = self.excitation.map(|e| model.excitations()[e].name.clone());
        let load = Load {
            excitation: default_excitation(model, name.as_deref())?,
            amplitude: Amplitude::Constant(1.0),
            phase_deg: 0.0,
        };
        let go_on = |_: usize| ControlFlow::Continue(());
        let solver_of = |m: &Model| -> Result<ResponseSolver, Error> {
            Ok(match study.coupled() {
                Some(c) => ResponseSolver::Coupled(Box::new(c.with_model(m)?)),
                None => ResponseSolver::from(Solver::new(m)),
            })
        };
        let r = order_response_with(model, &[self.rpm], self.order, &[load], &go_on, &solver_of)?;
        Ok(r.response(self.response)[0].norm())
    }

    fn gradient(&self, cx: &mut GradientContext<'_>) -> Result<Vec<f64>, Error> {
        let model = cx.model;
        let with_default;
        let (m, k) = match (self.excitation, model.excitations().len()) {
            (Some(k), _) => (model, k),
            (None, 0) => {
                with_default = crank_torque_model(model)?;
                (&with_default, 0)
            }
            (None, _) => (model, 0),
        };
        let input = m.wheels().len() + k;
        let (h, dh) = response_derivative_targets(
            m,
            &[self.frequency_hz()],
            self.response,
            input,
            &cx.targets,
        )?;
        Ok(dh.iter().map(|&d| magnitude_derivative(h[0], d)).collect())
    }
}
