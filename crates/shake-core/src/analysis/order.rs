//! Order analysis: the response to one engine order over an engine-speed
//! sweep (the repository's docs/excitation.md, "Order analysis").
//!
//! An engine order `n` at `rpm` revolutions per minute excites at
//!
//! ```text
//! f = n rpm / 60   (Hz)
//! ```
//!
//! with amplitude `a(rpm)` (N m for a torque, N for a force): constant, or a
//! table against rpm interpolated linearly, which must cover the rpm range.
//! The excitation is one of the model's (its only one by default), or, for a
//! model without excitations, a unit torque about the crank axis named
//! [`DEFAULT_EXCITATION`] that the analysis adds for itself (the model's own
//! arrays keep their shape). Each response is the excitation's unit
//! response at `f` scaled by the amplitude, a complex amplitude in the
//! response's SI unit (m/s^2, N, N m, m, rad):
//!
//! ```text
//! y(rpm) = a(rpm) H_y(2 pi f),
//! |F_R| = sqrt(|F_R,x|^2 + |F_R,y|^2 + |F_R,z|^2),
//! ```
//!
//! `F_R` the resultant of the forces every mount and link puts on the body
//! (`force:body.resultant.x|y|z`, [`ResponseId::ResultantForce`]). An
//! isolation, a ratio of two responses, does not scale with the amplitude.
//! The value at one rpm (an idle speed) is solved at exactly that rpm,
//! never interpolated.

use super::ResponseSolver;
pub use crate::amplitude::Amplitude;
use crate::error::{ArgumentError, Error, Hz};
use crate::frequency::MAX_FREQUENCY_HZ;
use crate::model::{Engine, Model, ENGINE_INPUTS};
use crate::model_file::{ExcitationFile, TorqueAxisFile};
use crate::response::{phase_deg, FrequencyResponse, InputKind, Labels, ResponseId};
use crate::solve::SweepOptions;
use ndarray::Array2;
use num_complex::Complex64;
use std::ops::ControlFlow;

/// Name of the unit torque about the crank axis that the order analysis of
/// a model without excitations uses.
pub const DEFAULT_EXCITATION: &str = "crank_torque";

/// One row of an order table (`order.csv`, `to_pandas`): a response's
/// complex amplitude at one rpm.
#[derive(Debug, Clone, PartialEq)]
pub struct OrderRow {
    /// Engine speed, rpm.
    pub rpm: f64,
    /// `order rpm / 60`, Hz.
    pub frequency_hz: f64,
    /// Response name (`accel:seat.driver`, `force:mount.right.w`,
    /// `force:body.resultant.z`).
    pub response: String,
    /// SI unit of the value (`m/s^2`, `N`, ...).
    pub unit: &'static str,
    /// Complex amplitude, in `unit`.
    pub value: Complex64,
}

impl OrderRow {
    /// `|value|`.
    pub fn magnitude(&self) -> f64 {
        self.value.norm()
    }
    /// Phase of the value, degrees ([`phase_deg`]).
    pub fn phase_deg(&self) -> f64 {
        phase_deg(self.value)
    }
}

/// One excitation of an order analysis and how it acts: its amplitude
/// against rpm and its phase at the order. Several act together, summed
/// coherently: `y(rpm) = sum_e a_e(rpm) e^(j phi_e) H_y,e(2 pi f)`.
#[derive(Debug, Clone, PartialEq)]
pub struct Load {
    /// The excitation's name: one of the model's, or [`DEFAULT_EXCITATION`]
    /// for a model without excitations.
    pub excitation: String,
    /// Its amplitude, N m or N.
    pub amplitude: Amplitude,
    /// Its phase at the order, degrees (finite), relative to the others.
    pub phase_deg: f64,
}

/// What a load is, which fixes its amplitude's unit.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LoadKind {
    /// A force excitation: amplitude N.
    Force,
    /// A torque excitation: amplitude N m.
    Torque,
    /// An engine from its crank train (its inputs weighted by its own
    /// harmonics at the order): the amplitude is a factor on them (unit 1).
    Engine,
}

impl LoadKind {
    /// `N`, `N m` or `1`.
    pub fn unit(&self) -> &'static str {
        match self {
            LoadKind::Force => "N",
            LoadKind::Torque => "N m",
            LoadKind::Engine => "1",
        }
    }
}

/// A load of an order response, resolved: the excitation's kind and its
/// amplitude at each rpm.
#[derive(Debug, Clone, PartialEq)]
pub struct LoadValues {
    /// The excitation's (or engine's) name.
    pub excitation: String,
    /// Torque (amplitude N m), force (N) or engine (a factor, 1).
    pub kind: LoadKind,
    /// The amplitude at each rpm, N m, N or (an engine) a factor.
    pub amplitude: Vec<f64>,
    /// Phase at the order, degrees.
    pub phase_deg: f64,
}

impl LoadValues {
    /// `a(rpm_i) e^(j phi)`: the complex weight of the load's unit response.
    fn weight(&self, i: usize) -> Complex64 {
        Complex64::from_polar(self.amplitude[i], self.phase_deg.to_radians())
    }
}

/// A load and the model's inputs it drives: one excitation, or an engine's six.
#[derive(Debug, Clone)]
struct Source {
    load: Load,
    engine: Option<Engine>,
}

/// The response to one engine order over engine speed, under one
/// excitation or several summed with their phases.
#[derive(Debug, Clone)]
pub struct OrderResponse {
    /// Engine speeds, rpm, as given.
    pub rpm: Vec<f64>,
    /// `order rpm / 60`, Hz.
    pub frequency_hz: Vec<f64>,
    /// The engine order (e.g. 2 for a four-cylinder engine's second order).
    pub order: f64,
    /// The excitation's name (the first load's; with several, see `loads`).
    pub excitation: String,
    /// Torque (amplitude N m), force (N) or engine (1), of the first load.
    pub excitation_kind: LoadKind,
    /// The first load's amplitude at each rpm, N m, N or a factor.
    pub amplitude: Vec<f64>,
    /// Every load, in the order given.
    pub loads: Vec<LoadValues>,
    sources: Vec<Source>,
    /// `weights[k][i]`: the complex weight of input `k` of `unit` at rpm `i`.
    weights: Vec<Vec<Complex64>>,
    /// The response per unit amplitude, one input per excitation (six per engine).
    unit: FrequencyResponse,
    /// The model restricted to the loads' inputs.
    solver: ResponseSolver,
}

impl OrderResponse {
    /// The columns of an order table, in the order [`OrderResponse::rows`]
    /// fills them (`magnitude` and `phase_deg` from [`OrderRow`]; `unit`
    /// the response's SI unit, of the magnitude).
    pub const COLUMNS: [&'static str; 6] = [
        "rpm",
        "frequency_hz",
        "response",
        "magnitude",
        "phase_deg",
        "unit",
    ];

    /// Labels of the responses (one input per excitation of a load, six
    /// for an engine); parse response names against them
    /// ([`ResponseId::parse`]).
    pub fn labels(&self) -> &Labels {
        &self.unit.labels
    }

    /// The response per unit amplitude (per N m or N) of each load's
    /// excitations (an engine's six) at each frequency.
    pub fn unit_response(&self) -> &FrequencyResponse {
        &self.unit
    }

    /// The complex weight of the unit response's input `k` (an input of
    /// [`OrderResponse::labels`]) at rpm index `i`: the response at that
    /// rpm is the unit response's, input by input, times these.
    ///
    /// # Panics
    /// If `k` or `i` is out of range.
    pub fn input_weight(&self, k: usize, i: usize) -> Complex64 {
        self.weights[k][i]
    }

    /// Complex amplitude of `response` at rpm index `i`, in its SI unit
    /// ([`ResponseId::si_unit`]: m/s^2, N, N m, m, rad), the loads summed
    /// with their phases; an isolation is the ratio of the two sides'
    /// summed motions (one load's amplitude cancels in it).
    ///
    /// # Panics
    /// If `response` lies outside [`OrderResponse::labels`] (check ids from
    /// elsewhere with [`ResponseId::check`]) or `i` outside the rpm.
    pub fn value(&self, response: ResponseId, i: usize) -> Complex64 {
        self.unit
            .combined_value(response, i, |e| self.weights[e][i])
    }

    /// [`OrderResponse::value`] of `response` at each rpm.
    ///
    /// # Panics
    /// As [`OrderResponse::value`].
    pub fn response(&self, response: ResponseId) -> Vec<Complex64> {
        (0..self.rpm.len())
            .map(|i| self.value(response, i))
            .collect()
    }

    /// The resultant force of every mount and link on the body,
    /// `force:body.resultant.x|y|z`, (n_rpm, 3), VCS, N, complex amplitudes
    /// (zero for a model without mounts or links).
    pub fn resultant_force(&self) -> Array2<Complex64> {
        let labels = self.labels();
        Array2::from_shape_fn((self.rpm.len(), 3), |(i, axis)| {
            let id = ResponseId::ResultantForce(axis);
            if id.check(labels).is_ok() {
                self.value(id, i)
            } else {
                Complex64::new(0.0, 0.0)
            }
        })
    }

    /// `|F_R| = sqrt(|F_x|^2 + |F_y|^2 + |F_z|^2)` of the resultant force on
    /// the body at each rpm, N.
    pub fn resultant_force_magnitude(&self) -> Vec<f64> {
        self.resultant_force()
            .rows()
            .into_iter()
            .map(|f| f.iter().map(|v| v.norm_sqr()).sum::<f64>().sqrt())
            .collect()
    }

    /// The same analysis solved at exactly `rpm` (an idle speed), a
    /// response with that one rpm. The amplitude table must cover it.
    pub fn value_at_rpm(&self, rpm: f64) -> Result<OrderResponse, Error> {
        let go_on = |_: usize| ControlFlow::Continue(());
        sweep(
            self.solver.clone(),
            &[rpm],
            self.order,
            self.sources.clone(),
            &go_on,
        )
    }

    /// The table rows, rpm-major: at each rpm every response, in the
    /// order of [`ResponseId::all`].
    pub fn rows(&self) -> impl Iterator<Item = OrderRow> + '_ {
        let ids = self.unit.response_ids();
        let labels = &self.unit.labels;
        (0..self.rpm.len()).flat_map(move |i| {
            let rows: Vec<OrderRow> = ids
                .iter()
                .map(|id| OrderRow {
                    rpm: self.rpm[i],
                    frequency_hz: self.frequency_hz[i],
                    response: id.name(labels),
                    unit: id.si_unit(labels),
                    value: self.value(*id, i),
                })
                .collect();
            rows
        })
    }
}

/// The order response of `model` (see the module docs): every `rpm` and
/// `order` finite and positive, `excitation` one of the model's (`None`:
/// its only one, or [`DEFAULT_EXCITATION`] when it has none).
pub fn order_response(
    model: &Model,
    rpm: &[f64],
    order: f64,
    amplitude: &Amplitude,
    excitation: Option<&str>,
) -> Result<OrderResponse, Error> {
    let go_on = |_: usize| ControlFlow::Continue(());
    order_response_controlled(model, rpm, order, amplitude, excitation, &go_on)
}

/// As [`order_response`], calling `control(n_done)` after each block of
/// engine speeds solved; `Break` stops the sweep with [`Error::Interrupted`]
/// (see [`ResponseSolver::sweep_controlled`]).
pub fn order_response_controlled(
    model: &Model,
    rpm: &[f64],
    order: f64,
    amplitude: &Amplitude,
    excitation: Option<&str>,
    control: &(dyn Fn(usize) -> ControlFlow<()> + Sync),
) -> Result<OrderResponse, Error> {
    check_speeds(rpm, order)?;
    amplitude.at(rpm)?;
    let load = Load {
        excitation: default_excitation(model, excitation)?,
        amplitude: amplitude.clone(),
        phase_deg: 0.0,
    };
    order_response_of_loads(model, rpm, order, &[load], control)
}

/// The names a load can take in `model`: its engines, and its excitations
/// that are no engine's, in file order (an engine's six inputs may be
/// named too, but are not listed).
pub fn load_names(model: &Model) -> Vec<String> {
    let mut out = Vec::new();
    let mut k = 0;
    let excitations = model.excitations();
    while k < excitations.len() {
        match model.engines().iter().find(|e| e.first_excitation == k) {
            Some(e) => {
                out.push(e.name.clone());
                k += ENGINE_INPUTS.len();
            }
            None => {
                out.push(excitations[k].name.clone());
                k += 1;
            }
        }
    }
    out
}

/// The excitation `excitation` names, checked (one of the model's or an
/// engine, or [`DEFAULT_EXCITATION`] for a model without any), or the
/// default: the model's only one ([`load_names`]), or
/// [`DEFAULT_EXCITATION`] when it has none. An argument error
/// `excitation` for an unknown name, or none given when the model has
/// several.
pub fn default_excitation(
    model: &Model,
    excitation: Option<&str>,
) -> Result<String, ArgumentError> {
    let names = load_names(model);
    let all = model.excitation_names();
    Ok(match excitation {
        Some(name) if names.iter().chain(&all).any(|n| n == name) => name.to_string(),
        Some(name) if names.is_empty() && name == DEFAULT_EXCITATION => name.to_string(),
        Some(name) => {
            return Err(ArgumentError::new(
                "excitation",
                unknown_excitation(&names, name),
            ))
        }
        None => match names.len() {
            0 => DEFAULT_EXCITATION.to_string(),
            1 => names[0].clone(),
            _ => {
                return Err(ArgumentError::new(
                    "excitation",
                    format!(
                        "the model has several excitations, name one of: {}",
                        names.join(", ")
                    ),
                ))
            }
        },
    })
}

/// `unknown excitation `name`; ...` naming the model's excitations `names`.
fn unknown_excitation(names: &[String], name: &str) -> String {
    let known = if names.is_empty() {
        format!(
            "the model has none (leave the excitation out for `{DEFAULT_EXCITATION}`, \
             a unit torque about the crank axis)"
        )
    } else {
        format!("the model's excitations: {}", names.join(", "))
    };
    format!("unknown excitation `{name}`; {known}")
}

/// The order response of `model` under several excitations at once
/// ([`Load`]: each with its amplitude and phase), summed coherently; each
/// excitation one of the model's at most once ([`DEFAULT_EXCITATION`] for
/// a model without excitations), each phase finite. Arguments as for
/// [`order_response`]; with several loads an error names the load
/// (`loads[k]`).
pub fn order_response_of_loads(
    model: &Model,
    rpm: &[f64],
    order: f64,
    loads: &[Load],
    control: &(dyn Fn(usize) -> ControlFlow<()> + Sync),
) -> Result<OrderResponse, Error> {
    order_response_with(model, rpm, order, loads, control, &ResponseSolver::of)
}

/// The solver of a model, as [`ResponseSolver::of`] makes it.
pub(crate) type SolverOf<'a> = &'a (dyn Fn(&Model) -> Result<ResponseSolver, Error> + Sync);

/// As [`order_response_of_loads`], the model's solver made by `solver_of`
/// (a study's designs share one body's FRFs, read once).
pub(crate) fn order_response_with(
    model: &Model,
    rpm: &[f64],
    order: f64,
    loads: &[Load],
    control: &(dyn Fn(usize) -> ControlFlow<()> + Sync),
    solver_of: SolverOf<'_>,
) -> Result<OrderResponse, Error> {
    check_speeds(rpm, order)?;
    if loads.is_empty() {
        return Err(ArgumentError::new("loads", "needs at least one excitation").into());
    }
    let with_default;
    let model = if model.excitation_names().is_empty()
        && loads.iter().any(|l| l.excitation == DEFAULT_EXCITATION)
    {
        with_default = crank_torque_model(model)?;
        &with_default
    } else {
        model
    };
    let names = model.excitation_names();
    let mut inputs = Vec::with_capacity(loads.len());
    let mut sources = Vec::with_capacity(loads.len());
    for (k, load) in loads.iter().enumerate() {
        let at = |m: String| {
            let argument = if loads.len() == 1 {
                "excitation".to_string()
            } else {
                format!("loads[{k}]")
            };
            Error::from(ArgumentError::new(argument, m))
        };
        let engine = model.engine(&load.excitation);
        let first = match engine {
            Some(e) => e.first_excitation,
            None => match names.iter().position(|n| *n == load.excitation) {
                Some(e) => e,
                None => return Err(at(unknown_excitation(&load_names(model), &load.excitation))),
            },
        };
        if loads[..k].iter().any(|l| l.excitation == load.excitation) {
            return Err(at(format!(
                "excitation `{}` is given twice; give it once, with its amplitude and phase",
                load.excitation
            )));
        }
        if !load.phase_deg.is_finite() {
            return Err(at(format!(
                "the phase of `{}` must be finite, got {}",
                load.excitation, load.phase_deg
            )));
        }
        let count = if engine.is_some() {
            ENGINE_INPUTS.len()
        } else {
            1
        };
        inputs.extend((first..first + count).map(|e| model.wheels().len() + e));
        sources.push(Source {
            load: load.clone(),
            engine: engine.cloned(),
        });
    }
    let solver = solver_of(model)?.for_model_inputs(&inputs)?;
    sweep(solver, rpm, order, sources, control)
}

/// `model` with a unit torque about its crank axis, [`DEFAULT_EXCITATION`],
/// as its one excitation.
pub(crate) fn crank_torque_model(model: &Model) -> Result<Model, Error> {
    let mut file = model.file().clone();
    file.excitations.push(ExcitationFile {
        name: DEFAULT_EXCITATION.to_string(),
        torque: Some(TorqueAxisFile::Crank),
        force: None,
        at: None,
        engine: None,
    });
    Model::from_file(file).map_err(|e| {
        ArgumentError::new(
            "excitation",
            format!(
                "the model has no excitations, and the default `{DEFAULT_EXCITATION}` cannot be \
                 added: {e}"
            ),
        )
        .into()
    })
}

/// rpm finite and > 0 (at least one), order finite and > 0, and each
/// `order rpm / 60` at most [`MAX_FREQUENCY_HZ`].
fn check_speeds(rpm: &[f64], order: f64) -> Result<(), ArgumentError> {
    if !(order.is_finite() && order > 0.0) {
        return Err(ArgumentError::new(
            "order",
            format!("must be finite and > 0, got {order}"),
        ));
    }
    if rpm.is_empty() {
        return Err(ArgumentError::new("rpm", "needs at least one engine speed"));
    }
    for (i, &r) in rpm.iter().enumerate() {
        if !(r.is_finite() && r > 0.0) {
            return Err(ArgumentError::new(
                "rpm",
                format!(
                    "entry {i} is {}: engine speeds must be finite and > 0 rpm",
                    Hz(r)
                ),
            ));
        }
        let f = order * r / 60.0;
        if f > MAX_FREQUENCY_HZ {
            return Err(ArgumentError::new(
                "rpm",
                format!(
                    "entry {i}: order {} at {} rpm is {} Hz, above the limit of {} Hz",
                    Hz(order),
                    Hz(r),
                    Hz(f),
                    Hz(MAX_FREQUENCY_HZ)
                ),
            ));
        }
    }
    Ok(())
}

/// Sweeps `solver` (the sources' inputs, in order: one per excitation, six
/// per engine) over `order rpm / 60`.
fn sweep(
    solver: ResponseSolver,
    rpm: &[f64],
    order: f64,
    sources: Vec<Source>,
    control: &(dyn Fn(usize) -> ControlFlow<()> + Sync),
) -> Result<OrderResponse, Error> {
    check_speeds(rpm, order)?;
    let labels = solver.labels();
    let mut loads = Vec::with_capacity(sources.len());
    let mut weights = Vec::with_capacity(labels.input_kinds.len());
    for (k, Source { load, engine }) in sources.iter().enumerate() {
        let amplitude = load.amplitude.at(rpm).map_err(|e| {
            if sources.len() == 1 {
                e
            } else {
                ArgumentError::new(
                    format!("loads[{k}].amplitude"),
                    format!("`{}`: {}", load.excitation, e.message),
                )
            }
        })?;
        let values = LoadValues {
            excitation: load.excitation.clone(),
            kind: match (engine, labels.input_kinds[weights.len()]) {
                (Some(_), _) => LoadKind::Engine,
                (None, InputKind::Torque) => LoadKind::Torque,
                (None, _) => LoadKind::Force,
            },
            amplitude,
            phase_deg: load.phase_deg,
        };
        let scale: Vec<Complex64> = (0..rpm.len()).map(|i| values.weight(i)).collect();
        match engine {
            None => weights.push(scale),
            Some(e) => {
                let mut inputs = vec![Vec::with_capacity(rpm.len()); ENGINE_INPUTS.len()];
                for (i, (&r, s)) in rpm.iter().zip(&scale).enumerate() {
                    let load = e
                        .load(order, r)
                        .map_err(|err| ArgumentError::new(format!("rpm[{i}]"), err.message))?;
                    for (slot, w) in inputs.iter_mut().zip(load.inputs()) {
                        slot.push(s * w);
                    }
                }
                weights.extend(inputs);
            }
        }
        loads.push(values);
    }
    let frequency_hz: Vec<f64> = rpm.iter().map(|r| order * r / 60.0).collect();
    let unit = solver.sweep_controlled(&frequency_hz, SweepOptions::default(), control)?;
    let first = &loads[0];
    Ok(OrderResponse {
        rpm: rpm.to_vec(),
        frequency_hz,
        order,
        excitation: first.excitation.clone(),
        excitation_kind: first.kind,
        amplitude: first.amplitude.clone(),
        sources,
        weights,
        loads,
        unit,
        solver,
    })
}
