//! `peak:<response>:<input>[+<input>...]` and `peak_hz:...`: the largest
//! refined peak of `|H|` over the inputs in the study's band, its magnitude
//! (the response per unit input) or its frequency (Hz).
//!
//! Value: the grid maximum in the band refined by the one peak refinement
//! ([`PeakGrid::refine`]), per input, the largest over the inputs (the
//! first on a tie). Fast path: modal sums of the design's modal form where
//! it applies (no measured table, the form's residual checks
//! passed, no mount forces), else one direct sweep of all inputs.
//!
//! Gradient: the envelope theorem at the refined peak and active input,
//! `d|H|/dp = Re(conj(H) dH/dp) / |H|`; the peak frequency by the implicit
//! function theorem on `g = Re(conj(H) H') = 0`, `dw/dp = -g_p / g_w`
//! (zero at the band's edge, which no parameter moves).

use super::{input_names, MetricKind, NameContext, Solves};
use crate::analysis::peak::{Peak, PeakGrid};
use crate::analysis::{find_peak, ResponseSolver};
use crate::assembly::SystemMatrices;
use crate::error::{ArgumentError, Error};
use crate::model::Model;
use crate::response::{OutputMaps, ResponseId};
use crate::solve::modal::ModalForm;
use crate::solve::{Solver, SweepOptions};
use crate::study::evaluate::{Design, DesignContext, Study};
use crate::study::sensitivity::{magnitude_derivative, response_rows, GradientContext};
use crate::substructure::response_labels;
use std::f64::consts::TAU;

pub(crate) const GRAMMAR: &str = "peak:<response>:<input>[+<input>...], peak_hz:...";

/// What a peak metric reports.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PeakQuantity {
    /// `peak:`, the magnitude, in the response's unit per unit input.
    Magnitude,
    /// `peak_hz:`, its frequency, Hz.
    Frequency,
}

/// The largest refined peak of `response` over `inputs` in the study's band.
#[derive(Debug, Clone, PartialEq)]
pub struct PeakMetric {
    /// The response.
    pub response: ResponseId,
    /// Input indices (wheels, then excitations).
    pub inputs: Vec<usize>,
    /// Magnitude or frequency.
    pub quantity: PeakQuantity,
}

impl PeakMetric {
    pub(crate) fn parse(
        quantity: PeakQuantity,
        rest: &str,
        cx: &NameContext<'_>,
    ) -> Result<Self, ArgumentError> {
        let (response, inputs) = cx.split_response(rest)?;
        let inputs = inputs
            .split('+')
            .map(|s| cx.input_index(s))
            .collect::<Result<Vec<_>, _>>()?;
        let mut seen = inputs.clone();
        seen.sort_unstable();
        seen.dedup();
        if seen.len() != inputs.len() {
            return Err(cx.bad("an input is named twice"));
        }
        Ok(Self {
            response,
            inputs,
            quantity,
        })
    }

    fn of(&self, p: Peak) -> f64 {
        match self.quantity {
            PeakQuantity::Magnitude => p.magnitude,
            PeakQuantity::Frequency => p.frequency_hz,
        }
    }
}

impl MetricKind for PeakMetric {
    fn name(&self, model: &Model) -> String {
        let prefix = match self.quantity {
            PeakQuantity::Magnitude => "peak",
            PeakQuantity::Frequency => "peak_hz",
        };
        let labels = response_labels(model);
        format!(
            "{prefix}:{}:{}",
            self.response.name(&labels),
            input_names(model, &self.inputs)
        )
    }

    fn unit(&self, model: &Model) -> String {
        match self.quantity {
            PeakQuantity::Magnitude => {
                response_labels(model).response_unit(self.response, self.inputs[0])
            }
            PeakQuantity::Frequency => "Hz".into(),
        }
    }

    /// The inputs share one unit (a maximum of m/s^2/m and m/s^2/N is
    /// meaningless).
    fn check(&self, model: &Model, name: &str) -> Result<(), ArgumentError> {
        let labels = response_labels(model);
        let u0 = labels.response_unit(self.response, self.inputs[0]);
        for &i in &self.inputs[1..] {
            let u = labels.response_unit(self.response, i);
            if u != u0 {
                return Err(super::bad(format!(
                    "`{name}`: the inputs have different units ({u0} and {u}); a maximum over \
                     them is meaningless"
                )));
            }
        }
        Ok(())
    }

    fn solves(&self) -> Solves {
        Solves::StudyGrid
    }

    fn uses_band(&self) -> bool {
        true
    }

    fn reads_mount_forces(&self) -> bool {
        matches!(self.response, ResponseId::MountForce { .. })
    }

    fn needs_frequency_derivatives(&self) -> bool {
        self.quantity == PeakQuantity::Frequency
    }

    fn value(&self, cx: &mut DesignContext<'_>) -> Result<f64, Error> {
        let p = cx
            .peaks
            .max(cx.study, cx.design, self.response, &self.inputs)?;
        Ok(self.of(p))
    }

    fn gradient(&self, cx: &mut GradientContext<'_>) -> Result<Vec<f64>, Error> {
        let (peak, input) = active_peak(cx.study, &cx.s, &cx.outputs, self.response, &self.inputs)?;
        let (r, dr) = response_rows(cx.model, self.response, &cx.tangents, &cx.targets)?;
        let np = cx.targets.len();
        let eng = cx.engine()?;
        eng.solve(peak.frequency_hz)?;
        let jet = eng.jet(peak.frequency_hz, &r, &dr, input);
        Ok(match self.quantity {
            PeakQuantity::Magnitude => jet
                .dh
                .iter()
                .map(|&d| magnitude_derivative(jet.h, d))
                .collect(),
            // The largest value sits at the band's edge, which no parameter moves.
            PeakQuantity::Frequency if peak.at_band_edge => vec![0.0; np],
            PeakQuantity::Frequency => {
                // g = Re(conj(H) H') = 0 at the peak: dw/dp = -g_p / g_w.
                let g_w = jet.h1.norm_sqr() + (jet.h.conj() * jet.h2).re;
                jet.dh
                    .iter()
                    .zip(&jet.dh1)
                    .map(|(&dh, &dh1)| {
                        let g_p = (dh.conj() * jet.h1).re + (jet.h.conj() * dh1).re;
                        -g_p / g_w / TAU
                    })
                    .collect()
            }
        })
    }
}

/// The refined peak of `response` over `inputs` in the study's band, as
/// the study evaluates it (each input swept alone, the largest refined
/// magnitude, the first input on a tie): `(peak, input)`.
fn active_peak(
    study: &Study,
    s: &SystemMatrices,
    outputs: &OutputMaps,
    response: ResponseId,
    inputs: &[usize],
) -> Result<(Peak, usize), Error> {
    let mut best: Option<(Peak, usize)> = None;
    for &input in inputs {
        let mut solver = Solver::from_matrices(s, outputs.clone()).for_input(input);
        if !matches!(response, ResponseId::MountForce { .. }) {
            solver = solver.without_mount_forces();
        }
        let r = solver.sweep(study.frequency_hz(), SweepOptions { parallel: false })?;
        let p = find_peak(&solver, &r, response, 0, study.band())?;
        if best.is_none_or(|(b, _)| p.magnitude > b.magnitude) {
            best = Some((p, input));
        }
    }
    Ok(best.expect("a peak metric has at least one input"))
}

/// Peaks of one design: by the modal form of its matrices where it
/// applies (not `direct`, no measured table, the form's checks
/// passed), else by the direct solve (one sweep of all inputs); one
/// refinement per (response, input), each made once.
pub(crate) struct PeakCache {
    direct: bool,
    /// The modal form: not yet tried, refused, or made.
    modal: Option<Option<ModalForm>>,
    solvers: Vec<(bool, ResponseSolver, crate::response::FrequencyResponse)>,
    peaks: Vec<((ResponseId, usize), Peak)>,
}

impl PeakCache {
    pub(crate) fn new(direct: bool) -> Self {
        Self {
            direct,
            modal: None,
            solvers: Vec::new(),
            peaks: Vec::new(),
        }
    }

    pub(crate) fn modal(&mut self, study: &Study, d: &Design) -> Result<Option<&ModalForm>, Error> {
        if self.modal.is_none() {
            let form = if self.direct {
                None
            } else {
                let (s, _) = d.both(study)?;
                crate::study::fast::modal_form(s, study.band())
            };
            self.modal = Some(form);
        }
        Ok(self.modal.as_ref().and_then(Option::as_ref))
    }

    /// The refined peaks of `response` for each of `inputs` (cached).
    fn peaks(
        &mut self,
        study: &Study,
        d: &Design,
        response: ResponseId,
        inputs: &[usize],
    ) -> Result<Vec<Peak>, Error> {
        let todo: Vec<usize> = inputs
            .iter()
            .copied()
            .filter(|&i| !self.peaks.iter().any(|(k, _)| *k == (response, i)))
            .collect();
        if !todo.is_empty() {
            let grid = PeakGrid::new(study.frequency_hz(), study.band())?;
            let forces = matches!(response, ResponseId::MountForce { .. });
            let modal = if forces || study.coupled().is_some() {
                None
            } else {
                self.modal(study, d)?
            };
            if let Some(form) = modal {
                let (_, outputs) = d.both(study)?;
                let found = modal_peaks(form, outputs, &grid, response, &todo)?;
                for (&i, p) in todo.iter().zip(found) {
                    self.peaks.push(((response, i), p));
                }
            } else {
                for &i in &todo {
                    let p = self.direct_peak(study, d, response, i)?;
                    self.peaks.push(((response, i), p));
                }
            }
        }
        Ok(inputs
            .iter()
            .map(|&i| {
                self.peaks
                    .iter()
                    .find(|(k, _)| *k == (response, i))
                    .expect("made above")
                    .1
            })
            .collect())
    }

    /// One peak by the direct solve: one sweep of all inputs (one LU per
    /// frequency), with mount forces only when the response is one.
    fn direct_peak(
        &mut self,
        study: &Study,
        d: &Design,
        response: ResponseId,
        input: usize,
    ) -> Result<Peak, Error> {
        let forces = matches!(response, ResponseId::MountForce { .. });
        let serial = SweepOptions { parallel: false };
        let at = match self.solvers.iter().position(|(f, _, _)| *f == forces) {
            Some(at) => at,
            None => {
                let solver = match study.coupled() {
                    Some(c) => ResponseSolver::Coupled(Box::new(c.with_model(d.model(study)?)?)),
                    None => {
                        let (s, o) = d.both(study)?;
                        let solver = Solver::from_matrices(s, o.clone());
                        ResponseSolver::from(if forces {
                            solver
                        } else {
                            solver.without_mount_forces()
                        })
                    }
                };
                let r = solver.sweep(study.frequency_hz(), serial)?;
                self.solvers.push((forces, solver, r));
                self.solvers.len() - 1
            }
        };
        let (_, solver, r) = &self.solvers[at];
        let peaks = solver.find_peaks(r, &[(response, input)], study.band(), serial)?;
        Ok(peaks[0])
    }

    /// The largest peak over `inputs` (the first input's on a tie).
    fn max(
        &mut self,
        study: &Study,
        d: &Design,
        response: ResponseId,
        inputs: &[usize],
    ) -> Result<Peak, Error> {
        let peaks = self.peaks(study, d, response, inputs)?;
        let mut best = peaks[0];
        for p in &peaks[1..] {
            if p.magnitude > best.magnitude {
                best = *p;
            }
        }
        Ok(best)
    }
}

/// The refined peaks of `response` for each of `inputs` by modal sums: the
/// grid magnitudes in the band, then the one refinement of
/// [`PeakGrid::refine`] on the modal `|H(f)|`.
fn modal_peaks(
    form: &ModalForm,
    outputs: &OutputMaps,
    grid: &PeakGrid<'_>,
    response: ResponseId,
    inputs: &[usize],
) -> Result<Vec<Peak>, Error> {
    let proj = form.projected(outputs, response, inputs)?;
    let f = grid.frequency_hz();
    let (first, end) = grid.band_indices();
    let ni = inputs.len();
    // Row-major (band frequency, input): the same numbers as `value().norm()`.
    let mut mags = vec![0.0; (end - first) * ni];
    proj.magnitudes_into(&f[first..end], &mut mags);
    inputs
        .iter()
        .enumerate()
        .map(|(k, &input)| {
            grid.refine(
                |i| mags[(i - first) * ni + k],
                |fr| Ok::<f64, Error>(proj.value(TAU * fr, input).norm()),
            )
        })
        .collect()
}
