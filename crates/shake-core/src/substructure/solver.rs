//! A model whose body is given by FRFs, answered as the assembled model is:
//! a [`FrequencyResponse`] with the same response names and units
//! (`accel:seat.<receiver>`, `force:mount.<name>.<axis>`, deflections,
//! the resultant on the body), and refined peaks of it, so every analysis
//! that reads a frequency response (run, compare, the order response of
//! idle, studies) reads the coupled one unchanged.
//!
//! The body's FRFs are read once, on the file's own frequencies; each
//! sweep interpolates them onto its grid ([`BodyFrf::resampled`]) in blocks
//! and couples ([`couple`]). What the coupled system has: the powertrain's
//! six DOFs (no body, wheel or fluid DOFs: the fluid is condensed into
//! each hydraulic mount's stiffness), the receivers as seat tracks
//! (vertical acceleration, `-w^2` times the receiver displacement), the
//! microphones' sound pressure (`pressure:mic.<name>`, Pa), per mount its
//! force on the body (VCS and mount axes), its deflection (powertrain side
//! minus body side, mount axes) and its point's body-side
//! motion, per link its force and deflection, and the resultant force and
//! moment on the body about the model's body CoG. Invariant: with the
//! body's FRFs made from shake's own rigid body, every one of them equals
//! the assembled model's.

use super::frf_table::BodyPoints;
use super::{couple, BodyFrf, Coupled, FrfTable};
use crate::element::kinematics;
use crate::error::{ArgumentError, Error};
use crate::model::{Model, POWERTRAIN};
use crate::response::{
    labels_of, layout, FrequencyResponse, InputKind, Labels, ResponseId, RowBlock,
};
use crate::solve::{Solver, SweepOptions, BLOCK};
use nalgebra::{Matrix3, Matrix3x6, Vector3};
use num_complex::Complex64;
use rayon::prelude::*;
use std::f64::consts::TAU;
use std::ops::ControlFlow;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

/// The body of `model`'s FRF file (`body.frf`, [`Model::frf_body`]) at
/// `frequency_hz` (`None`: the file's own frequencies), with its road
/// inputs when `road` and the model file gives them, the rotations of each
/// mount with rotational rates, and its microphones after its receivers.
pub fn read_body(
    model: &Model,
    frequency_hz: Option<&[f64]>,
    road: bool,
) -> Result<BodyFrf, Error> {
    let spec = model.frf_body().ok_or_else(|| {
        ArgumentError::new(
            "model",
            "its body is not given by FRFs: add body.frf, body.interface and body.receivers \
             (the repository's docs/substructuring.md)",
        )
    })?;
    let table = FrfTable::read(&spec.file)?;
    let rotations: Vec<bool> = (model.mounts().iter().map(|m| m.rotational.is_some()))
        .chain(model.links().iter().map(|_| false))
        .collect();
    let points = BodyPoints {
        interface: &spec.interface,
        rotations: &rotations,
        receivers: &spec.receivers,
        microphones: &spec.microphones,
        road: if road { &spec.road } else { &[] },
    };
    let f = frequency_hz.unwrap_or(table.frequency_hz());
    let n_i = 3 * spec.interface.len() + 3 * rotations.iter().filter(|&&r| r).count();
    let n_r = spec.receivers.len() + spec.microphones.len();
    crate::memory::probe(
        BodyFrf::bytes(f.len(), n_i, n_r, points.road.len()),
        crate::error::OOM_FREQUENCIES,
    )?;
    Ok(table.body_at(&points, spec.reciprocal, f)?)
}

/// The labels of `model`'s frequency response: the assembled model's
/// ([`labels_of`]), or, for a body given by FRFs ([`Model::frf_body`]),
/// the coupled system's (the powertrain's DOFs, the receivers as seat
/// tracks, the wheels' road inputs only where `body.road` gives them),
/// known from the model file alone. Response and input names parse
/// against these.
pub fn response_labels(model: &Model) -> Labels {
    match model.frf_body() {
        Some(spec) => {
            let names = |v: &[(String, String)]| v.iter().map(|(r, _)| r.clone()).collect();
            coupled_labels(
                model,
                (names(&spec.receivers), names(&spec.microphones)),
                !spec.road.is_empty(),
            )
        }
        None => labels_of(model),
    }
}

/// The coupled system's labels: `model`'s with the powertrain's DOFs only,
/// the receivers as seat tracks and the microphones, and the wheels'
/// inputs when `road`.
fn coupled_labels(
    model: &Model,
    (receivers, microphones): (Vec<String>, Vec<String>),
    road: bool,
) -> Labels {
    let kinds = InputKind::of(model);
    let names = model.input_names();
    let first = if road { 0 } else { model.wheels().len() };
    let all = labels_of(model);
    Labels {
        dofs: all.dofs[POWERTRAIN].to_vec(),
        dof_kinds: all.dof_kinds[POWERTRAIN].to_vec(),
        inputs: names[first..].to_vec(),
        input_kinds: kinds[first..].to_vec(),
        seat_tracks: receivers,
        microphones,
        ..all
    }
}

/// A connector's fixed geometry: its powertrain point's kinematics, its
/// axes (columns u, v, w; a link's x along it) and its lever about the
/// body's CoG (body-side point minus CoG, m).
#[derive(Debug, Clone)]
struct Frame {
    kinematics: Matrix3x6<f64>,
    axes: Matrix3<f64>,
    lever: Vector3<f64>,
}

/// The powertrain on its mounts coupled to a body given by FRFs, ready to
/// sweep (the module docs).
#[derive(Debug, Clone)]
pub struct CoupledSolver {
    model: Arc<Model>,
    /// The FRF file, as errors name it.
    source: String,
    /// The body on the file's own frequencies.
    body: Arc<BodyFrf>,
    labels: Labels,
    /// The coupled system's inputs kept, in order (indices among the
    /// road inputs, if given, then the excitations).
    inputs: Vec<usize>,
    frames: Vec<Frame>,
    /// Per receiver of the body: a microphone, and its index among the
    /// seat tracks or the microphones.
    receivers: Vec<(bool, usize)>,
    /// The assembled model's solver: its checks of the mounts' measured
    /// tables and data ranges against a grid.
    checks: Arc<Solver>,
}

impl CoupledSolver {
    /// Reads `model`'s FRF body (`body.frf`, [`Model::frf_body`]) once and
    /// readies the coupling. Refused: a model whose body is not given by
    /// FRFs; an FRF file that does not give what the model names.
    pub fn new(model: &Model) -> Result<Self, Error> {
        let body = read_body(model, None, true)?;
        let source = model.frf_body().map(|s| s.file.display().to_string());
        Self::with_body(model, Arc::new(body), &source.unwrap_or_default())
    }

    /// The coupling of `model` with a body already read (a variant of the
    /// model, as in a study or a "what if", shares the body); `source`
    /// names the body's FRFs in errors.
    pub fn with_body(model: &Model, body: Arc<BodyFrf>, source: &str) -> Result<Self, Error> {
        body.check()?;
        // The refusals of `couple` (rotational rates, excitations on the
        // body, missing interface points) at once, on one frequency.
        // A singular first frequency is no refusal.
        match couple(model, &body.resampled(&body.frequency_hz[..1], source)?) {
            Ok(_) | Err(Error::Solve(_)) => {}
            Err(e) => return Err(e),
        }
        let split = |pressure: bool| -> Vec<String> {
            (body.receivers.iter().zip(&body.pressure))
                .filter(|(_, &p)| p == pressure)
                .map(|(r, _)| r.clone())
                .collect()
        };
        let labels = coupled_labels(model, (split(false), split(true)), body.n_road() > 0);
        let (mut seats, mut mics) = (0, 0);
        let receivers = body
            .pressure
            .iter()
            .map(|&p| {
                let slot = if p { &mut mics } else { &mut seats };
                *slot += 1;
                (p, *slot - 1)
            })
            .collect();
        let cog = model.body().map_or(model.powertrain().cog, |b| b.cog);
        let mut frames: Vec<Frame> = model
            .mounts()
            .iter()
            .map(|m| (m.position, m.axes))
            .chain(model.links().iter().map(|l| {
                let x = l.direction;
                (l.body_point, Matrix3::from_columns(&[x, x, x]))
            }))
            .map(|(point, axes)| Frame {
                kinematics: Matrix3x6::zeros(),
                axes,
                lever: point - cog,
            })
            .collect();
        let bushes = crate::exchange::bushing::bushes_of(model);
        for (frame, bush) in frames.iter_mut().zip(&bushes) {
            let t = kinematics::powertrain_point(model, &bush.powertrain_point);
            frame.kinematics = Matrix3x6::from_fn(|r, q| t[(r, POWERTRAIN.start + q)]);
        }
        Ok(Self {
            model: Arc::new(model.clone()),
            source: source.to_string(),
            inputs: (0..labels.inputs.len()).collect(),
            labels,
            body,
            frames,
            receivers,
            checks: Arc::new(Solver::new(model)),
        })
    }

    /// The coupling of `model` (a variant of this one's model: other
    /// mounts, another excitation), every input of it, the body shared.
    pub fn with_model(&self, model: &Model) -> Result<Self, Error> {
        Self::with_body(model, self.body.clone(), &self.source)
    }

    /// The body's FRFs on the file's own frequencies.
    pub fn body(&self) -> &BodyFrf {
        &self.body
    }

    /// The labels of this solver's results.
    pub fn labels(&self) -> &Labels {
        &self.labels
    }

    /// Checks that the body's FRFs hold its response to the road under
    /// the wheels (a ride needs them): an error naming `body.road`.
    pub fn check_road(&self) -> Result<(), ArgumentError> {
        if !self.labels().input_kinds.contains(&InputKind::Road) {
            return Err(ArgumentError::new(
                "body.road",
                "the body is given by FRFs without its response to the road under the wheels: \
                 a road input (a ride, a wheel's FRF) needs them in the file and body.road \
                 naming their points",
            ));
        }
        Ok(())
    }

    /// This solver with the model's inputs `model_inputs` alone (indices
    /// among the model's wheels, then excitations), in that order. A
    /// wheel's road input needs the body's road FRFs (`body.road`).
    pub fn for_model_inputs(&self, model_inputs: &[usize]) -> Result<Self, ArgumentError> {
        let names = self.model.input_names();
        let mut picked = Vec::with_capacity(model_inputs.len());
        for &k in model_inputs {
            let name = names.get(k).ok_or_else(|| {
                ArgumentError::new("input", format!("input index {k} of {}", names.len()))
            })?;
            let at = self.labels.inputs.iter().position(|n| n == name);
            picked.push(at.ok_or_else(|| {
                ArgumentError::new(
                    "input",
                    format!(
                        "`{name}` is no input of the coupled system: the road under a wheel \
                         needs the body's road FRFs (body.road)"
                    ),
                )
            })?);
        }
        let mut s = self.clone();
        s.select(picked);
        Ok(s)
    }

    /// Keeps the labels' inputs `picked` (indices into the current labels).
    fn select(&mut self, picked: Vec<usize>) {
        let labels = &mut self.labels;
        labels.inputs = picked.iter().map(|&j| labels.inputs[j].clone()).collect();
        labels.input_kinds = picked.iter().map(|&j| labels.input_kinds[j]).collect();
        self.inputs = picked.iter().map(|&j| self.inputs[j]).collect();
    }

    /// Checks a grid: within the body's FRFs, and the model's own checks
    /// (its mounts' measured tables, [`Solver::check_grid`]).
    pub fn check_grid(&self, frequency_hz: &[f64]) -> Result<(), ArgumentError> {
        self.checks.check_grid(frequency_hz)?;
        super::frf_table::check_within(&self.body.frequency_hz, frequency_hz, &self.source)
    }

    /// The warnings of a grid outside the mounts' data
    /// ([`Solver::outside_data`]).
    pub fn outside_data(&self, frequency_hz: &[f64]) -> Vec<String> {
        self.checks.outside_data(frequency_hz)
    }

    /// The coupled response at every frequency of `frequency_hz` (within
    /// the body's FRFs), calling `control(n_done)` after each block of
    /// [`BLOCK`] frequencies; `Break` stops with [`Error::Interrupted`].
    pub fn sweep_controlled(
        &self,
        frequency_hz: &[f64],
        options: SweepOptions,
        control: &(dyn Fn(usize) -> ControlFlow<()> + Sync),
    ) -> Result<FrequencyResponse, Error> {
        self.check_grid(frequency_hz)?;
        let mut r = FrequencyResponse::try_zeros(frequency_hz.to_vec(), self.labels.clone())?;
        let blocks = r.row_blocks_mut(BLOCK);
        let stop = AtomicBool::new(false);
        let one = |mut rows: RowBlock<'_>| -> Result<(), Error> {
            let block = rows.frequency_hz;
            if stop.load(Ordering::Relaxed) {
                return Err(Error::Interrupted);
            }
            let coupled = couple(&self.model, &self.body.resampled(block, &self.source)?)?;
            self.write(&coupled, &mut rows);
            if control(block.len()).is_break() {
                stop.store(true, Ordering::Relaxed);
                return Err(Error::Interrupted);
            }
            Ok(())
        };
        if options.parallel {
            blocks.into_par_iter().try_for_each(one)?;
        } else {
            blocks.into_iter().try_for_each(one)?;
        }
        Ok(r)
    }

    /// [`CoupledSolver::sweep_controlled`] without control.
    pub fn sweep(&self, frequency_hz: &[f64]) -> Result<FrequencyResponse, Error> {
        let serial = SweepOptions { parallel: false };
        self.sweep_controlled(frequency_hz, serial, &|_| ControlFlow::Continue(()))
    }

    /// The coupled system's outputs of `c` (one block) into that block's
    /// rows of a response.
    fn write(&self, c: &Coupled, out: &mut RowBlock<'_>) {
        let labels = &self.labels;
        let n_mounts = labels.mounts.len();
        let bushes = crate::exchange::bushing::bushes_of(&self.model);
        let hydraulic: Vec<usize> = (0..n_mounts)
            .filter(|&m| self.model.mounts()[m].is_hydraulic())
            .collect();
        for (i, &f) in c.frequency_hz.iter().enumerate() {
            let at = i;
            let w2 = (TAU * f).powi(2);
            for (jo, &j) in self.inputs.iter().enumerate() {
                for q in 0..6 {
                    out.displacement[[at, q, jo]] = c.powertrain[[i, q, j]];
                }
                for (k, &(pressure, slot)) in self.receivers.iter().enumerate() {
                    let y = c.receiver[[i, k, j]];
                    if pressure {
                        out.sound_pressure[[at, slot, jo]] = y;
                    } else {
                        out.seat_track_acceleration[[at, slot, jo]] = -w2 * y;
                    }
                }
                let q = nalgebra::Vector6::from_fn(|k, _| c.powertrain[[i, k, j]]);
                let (mut force, mut moment) = (Vector3::zeros(), Vector3::zeros());
                for (k, frame) in self.frames.iter().enumerate() {
                    let at_row = |a: &ndarray::Array3<Complex64>, from: usize| {
                        Vector3::from_fn(|x, _| a[[i, c.offsets[k] + from + x, j]])
                    };
                    let vcs = |a: &ndarray::Array3<Complex64>| at_row(a, 0);
                    let (g, u) = (vcs(&c.interface_force), vcs(&c.interface_displacement));
                    // A mount with rotational rates: its moment on the body.
                    let m_c = if c.dims[k] == 6 {
                        at_row(&c.interface_force, 3)
                    } else {
                        Vector3::zeros()
                    };
                    let axes = frame.axes.map(|v| Complex64::new(v, 0.0));
                    let deflection = axes.transpose()
                        * (frame.kinematics.map(|v| Complex64::new(v, 0.0)) * q - u);
                    let lever = frame.lever.map(|v| Complex64::new(v, 0.0));
                    force += g;
                    moment += lever.cross(&g) + m_c;
                    let conn = &mut out.connection;
                    if k < n_mounts {
                        let (local, side) = (axes.transpose() * g, axes.transpose() * u);
                        for a in 0..3 {
                            out.mount_force[[at, k, a, jo]] = g[a];
                            let row = |o: usize| labels.mount_row(k, o + a);
                            conn[[at, row(layout::FORCE), jo]] = local[a];
                            if labels.mount_has_moment(k) {
                                conn[[at, row(layout::MOMENT), jo]] = m_c[a];
                            }
                            conn[[at, row(layout::DEFLECTION), jo]] = deflection[a];
                            conn[[at, row(layout::BODY_SIDE), jo]] = side[a];
                        }
                    } else {
                        let l = k - n_mounts;
                        for a in 0..3 {
                            conn[[at, labels.link_row(l, a), jo]] = g[a];
                        }
                        let along = axes.column(0);
                        conn[[at, labels.link_row(l, layout::LINK_AXIAL), jo]] = along.dot(&g);
                        conn[[at, labels.link_row(l, layout::LINK_DEFLECTION), jo]] = deflection[0];
                    }
                }
                if labels.has_connections() {
                    for a in 0..3 {
                        out.connection[[at, labels.resultant_row(a), jo]] = force[a];
                        out.connection[[at, labels.resultant_row(3 + a), jo]] = moment[a];
                    }
                }
            }
            for (h, &m) in hydraulic.iter().enumerate() {
                out.hydraulic_stiffness[[at, h]] = bushes[m].directions[2]
                    .as_ref()
                    .map_or(Complex64::new(0.0, 0.0), |d| d.at(f));
            }
        }
    }

    /// The value of `response` for input `input` (of [`CoupledSolver::labels`])
    /// at `frequency_hz`: the body interpolated there and coupled.
    pub fn response_at(
        &self,
        frequency_hz: f64,
        response: ResponseId,
        input: usize,
    ) -> Result<Complex64, Error> {
        self.check_request(response, input)?;
        self.for_input(input).value_at(frequency_hz, response)
    }

    /// This solver with its input `input` (of [`CoupledSolver::labels`])
    /// alone.
    ///
    /// # Panics
    /// If `input` is out of range.
    pub fn for_input(&self, input: usize) -> Self {
        let mut s = self.clone();
        s.select(vec![input]);
        s
    }

    /// The value of `response` (checked) for this solver's first input at
    /// `frequency_hz`: one refinement step of a peak.
    pub fn value_at(&self, frequency_hz: f64, response: ResponseId) -> Result<Complex64, Error> {
        Ok(self.sweep(&[frequency_hz])?.value(response, 0, 0))
    }

    /// Checks a response and an input index against this solver's labels.
    pub fn check_request(&self, response: ResponseId, input: usize) -> Result<(), Error> {
        response.check(&self.labels)?;
        if input >= self.labels.inputs.len() {
            return Err(ArgumentError::new(
                "input",
                format!(
                    "input index {input} out of range: the coupled system has {} inputs",
                    self.labels.inputs.len()
                ),
            )
            .into());
        }
        Ok(())
    }
}
