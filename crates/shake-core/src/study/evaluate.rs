//! The study: a base model, parameters, metrics, a grid and a band; the
//! evaluation of many designs in parallel. A design is a row of absolute SI
//! values, one per parameter. A design that makes an invalid model, or
//! whose solve fails, gets a row of NaN and a [`DesignError`] naming it and
//! why; it never stops the others. Each design is computed by the same code
//! on the same data whether alone, in a batch, serially or in parallel, so
//! the results agree to the bit.

use super::fast::Fast;
use super::metric::mode::ModeCache;
use super::metric::peak::PeakCache;
use super::metric::{Metric, Solves};
use super::param::{apply, Parameter};
use crate::analysis::peak::PeakGrid;
use crate::assembly::SystemMatrices;
use crate::error::{ArgumentError, Error};
use crate::frequency::check_frequencies;
use crate::model::Model;
use crate::response::{FrequencyResponse, OutputMaps};
use crate::solve::{Solver, SweepOptions};
use crate::substructure::CoupledSolver;
use rayon::prelude::*;
use std::ops::ControlFlow;
use std::sync::atomic::{AtomicBool, Ordering};

/// Most designs x frequencies one call evaluates (the study's grid, plus
/// the ride grid when a metric is `ride_aw`): 5e8, e.g. 846 000 designs
/// on a 591-point grid, several minutes of work on two cores. Beyond it,
/// an argument error asking for smaller batches.
pub const MAX_WORK: u128 = 500_000_000;

/// Designs per block of an evaluation (one control call each).
pub const DESIGN_BLOCK: usize = 64;

/// A failed design: its index in the batch and why.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("design {design}: {error}")]
pub struct DesignError {
    /// 0-based row of the design array.
    pub design: usize,
    /// Why it failed (an invalid model names the field and the parameter).
    pub error: Error,
}

/// The metrics of many designs.
#[derive(Debug, Clone, PartialEq)]
pub struct Evaluation {
    /// Rows.
    pub n_designs: usize,
    /// Columns.
    pub n_metrics: usize,
    /// Row-major n_designs x n_metrics; NaN in the rows of failed designs.
    pub values: Vec<f64>,
    /// (design index, why) for each failed design, ascending.
    pub errors: Vec<DesignError>,
}

/// A design study (see the module docs).
#[derive(Debug, Clone)]
pub struct Study {
    base: Model,
    params: Vec<Parameter>,
    metrics: Vec<Metric>,
    frequency_hz: Vec<f64>,
    band: (f64, f64),
    ride_grid: Vec<f64>,
    fast: Fast,
    /// The base model coupled to its body's FRFs (read once), for a body
    /// given by FRFs: every design is coupled to the same body.
    coupled: Option<CoupledSolver>,
}

fn arg(argument: &str, m: impl Into<String>) -> Error {
    ArgumentError::new(argument, m).into()
}

impl Study {
    /// A study of `base` over `params` (paths, the repository's docs/study.md) and `metrics`
    /// (names), peaks searched in `band` (Hz, inside `frequency_hz`, whose
    /// frequencies ascend strictly).
    pub fn new(
        base: &Model,
        params: &[&str],
        metrics: &[&str],
        frequency_hz: &[f64],
        band: (f64, f64),
    ) -> Result<Study, Error> {
        if metrics.is_empty() {
            return Err(arg("metrics", "at least one metric is required"));
        }
        if params.is_empty() {
            return Err(arg(
                "params",
                "at least one parameter is required (e.g. `mounts.<name>.stiffness.w`)",
            ));
        }
        let parsed_params = params
            .iter()
            .map(|p| Parameter::parse(p, base))
            .collect::<Result<Vec<_>, _>>()?;
        for (i, p) in parsed_params.iter().enumerate() {
            if parsed_params[..i].iter().any(|q| q.target() == p.target()) {
                return Err(arg("params", format!("`{}` is given twice", p.path())));
            }
        }
        let parsed_metrics = metrics
            .iter()
            .map(|m| {
                let metric = Metric::parse(m, base)?;
                metric.kind().check(base, m)?;
                Ok(metric)
            })
            .collect::<Result<Vec<_>, ArgumentError>>()?;
        if parsed_metrics.iter().any(Metric::uses_band) {
            PeakGrid::new(frequency_hz, band)?;
        } else {
            check_frequencies(frequency_hz)?;
        }
        let ride_grid = super::metric::ride_grid_hz();
        let coupled = match base.frf_body() {
            Some(_) => Some(coupled_study(
                base,
                (&parsed_params, &parsed_metrics, metrics),
                frequency_hz,
                &ride_grid,
            )?),
            None => None,
        };
        let fast = match coupled {
            Some(_) => Fast::off(),
            None => Fast::new(base, &parsed_params, &parsed_metrics),
        };
        Ok(Study {
            coupled,
            base: base.clone(),
            params: parsed_params,
            metrics: parsed_metrics,
            frequency_hz: frequency_hz.to_vec(),
            band,
            ride_grid,
            fast,
        })
    }

    /// The base model coupled to its body's FRFs, for a body given by FRFs.
    pub(crate) fn coupled(&self) -> Option<&CoupledSolver> {
        self.coupled.as_ref()
    }

    /// The grid of the ride metrics, Hz ([`super::metric::RIDE_GRID_HZ`]).
    pub(crate) fn ride_grid(&self) -> &[f64] {
        &self.ride_grid
    }

    /// The frequency response of `model` (a design of this study) at
    /// `frequency_hz`: through the study's body FRFs when it has them.
    pub(crate) fn frequency_response(
        &self,
        model: &Model,
        frequency_hz: &[f64],
    ) -> Result<FrequencyResponse, Error> {
        match &self.coupled {
            Some(c) => c.with_model(model)?.sweep(frequency_hz),
            None => Solver::new(model).sweep(frequency_hz, SweepOptions { parallel: false }),
        }
    }

    /// The base model.
    pub fn base(&self) -> &Model {
        &self.base
    }
    /// The parameters, in order (the columns of a design).
    pub fn params(&self) -> &[Parameter] {
        &self.params
    }
    /// The metrics, in order (the columns of a result).
    pub fn metrics(&self) -> &[Metric] {
        &self.metrics
    }
    /// Canonical metric names.
    pub fn metric_names(&self) -> Vec<String> {
        self.metrics.iter().map(|m| m.name(&self.base)).collect()
    }
    /// The grid, Hz.
    pub fn frequency_hz(&self) -> &[f64] {
        &self.frequency_hz
    }
    /// The band of the peaks, Hz.
    pub fn band(&self) -> (f64, f64) {
        self.band
    }
    /// The base model's value of each parameter, SI.
    pub fn base_values(&self) -> Vec<f64> {
        self.params.iter().map(|p| p.value(&self.base)).collect()
    }
    /// Whether designs take the matrix increments instead of a rebuilt
    /// model (the repository's docs/study.md, "Fast path"): every parameter
    /// enters the matrices linearly, the model has no measured tables and
    /// no metric needs mount forces.
    pub fn uses_increments(&self) -> bool {
        self.fast.applies()
    }
    /// Whether the peaks of the design `values` go through the modal form
    /// (else the direct solve: a model with a measured table, or the modal
    /// form's checks refused it).
    pub fn uses_modal(&self, values: &[f64]) -> Result<bool, DesignError> {
        let e = |error: Error| DesignError { design: 0, error };
        self.check_design(values).map_err(|a| e(a.into()))?;
        let d = match self.fast.design(self, values) {
            Some(d) => d,
            None => {
                Design::rebuilt(apply(&self.base, &self.params, values).map_err(|m| e(m.into()))?)
            }
        };
        let mut cache = PeakCache::new(false);
        Ok(cache.modal(self, &d).map_err(e)?.is_some())
    }
    /// Absolute values from factors on the base values (`value = factor x base`).
    pub fn values_from_factors(&self, factors: &[f64]) -> Vec<f64> {
        self.base_values()
            .iter()
            .zip(factors)
            .map(|(b, f)| b * f)
            .collect()
    }

    /// Checks one design's width and numbers.
    fn check_design(&self, values: &[f64]) -> Result<(), ArgumentError> {
        if values.len() != self.params.len() {
            return Err(ArgumentError::new(
                "designs",
                format!(
                    "a design has one value per parameter ({}), got {}",
                    self.params.len(),
                    values.len()
                ),
            ));
        }
        if let Some((j, v)) = values.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(ArgumentError::new(
                "designs",
                format!(
                    "the value of `{}` must be a finite number, got {v}",
                    self.params[j].path()
                ),
            ));
        }
        Ok(())
    }

    /// The model of a design (validated like a file).
    pub fn model_at(&self, values: &[f64]) -> Result<Model, DesignError> {
        let e = |error: Error| DesignError { design: 0, error };
        self.check_design(values).map_err(|a| e(a.into()))?;
        apply(&self.base, &self.params, values).map_err(|m| e(m.into()))
    }

    /// One design: its metrics, in order (the fast path when it applies).
    pub fn evaluate_one(&self, values: &[f64]) -> Result<Vec<f64>, DesignError> {
        self.check_design(values).map_err(|a| DesignError {
            design: 0,
            error: a.into(),
        })?;
        self.design(values, false)
            .map_err(|error| DesignError { design: 0, error })
    }

    /// One checked design; `direct`: by the direct path only.
    fn design(&self, values: &[f64], direct: bool) -> Result<Vec<f64>, Error> {
        if !direct {
            if let Some(d) = self.fast.design(self, values) {
                return self.metrics_of(&d, direct);
            }
        }
        let model = apply(&self.base, &self.params, values)?;
        self.metrics_of(&Design::rebuilt(model), direct)
    }

    /// Many designs, `designs` row-major (n_designs x n_params), in parallel (rayon).
    pub fn evaluate(&self, designs: &[f64]) -> Result<Evaluation, Error> {
        self.run(
            designs,
            SweepOptions { parallel: true },
            &|_| ControlFlow::Continue(()),
            false,
        )
    }

    /// As [`Study::evaluate`], serial unless `options.parallel`, calling
    /// `control(n_done_in_block)` after each block of [`DESIGN_BLOCK`]
    /// designs (from worker threads when parallel): `Break` stops the
    /// blocks not yet started and returns [`Error::Interrupted`].
    pub fn evaluate_controlled(
        &self,
        designs: &[f64],
        options: SweepOptions,
        control: &(dyn Fn(usize) -> ControlFlow<()> + Sync),
    ) -> Result<Evaluation, Error> {
        self.run(designs, options, control, false)
    }

    /// As [`Study::evaluate`] by the direct solve only: each design's model
    /// rebuilt from its file and swept by LU per frequency (the reference
    /// of the fast path, for tests and the bench).
    pub fn evaluate_direct(&self, designs: &[f64]) -> Result<Evaluation, Error> {
        self.run(
            designs,
            SweepOptions { parallel: true },
            &|_| ControlFlow::Continue(()),
            true,
        )
    }

    fn run(
        &self,
        designs: &[f64],
        options: SweepOptions,
        control: &(dyn Fn(usize) -> ControlFlow<()> + Sync),
        direct: bool,
    ) -> Result<Evaluation, Error> {
        let n_p = self.params.len();
        let n_m = self.metrics.len();
        if designs.is_empty() {
            return Err(arg("designs", "at least one design is required"));
        }
        if !designs.len().is_multiple_of(n_p) {
            return Err(arg(
                "designs",
                format!(
                    "{} values do not make rows of {n_p} (one value per parameter)",
                    designs.len()
                ),
            ));
        }
        let n_d = designs.len() / n_p;
        for (i, row) in designs.chunks(n_p).enumerate() {
            self.check_design(row)
                .map_err(|e| arg("designs", format!("design {i}: {}", e.message)))?;
        }
        let per_design = self.frequency_hz.len().max(1)
            + if self
                .metrics
                .iter()
                .any(|m| m.kind().solves() == Solves::RideGrid)
            {
                self.ride_grid.len()
            } else {
                0
            };
        let work = n_d as u128 * per_design as u128;
        if work > MAX_WORK {
            return Err(arg(
                "designs",
                format!(
                    "{n_d} designs x {per_design} frequencies is more than the {MAX_WORK:e} \
                     one call evaluates; split the designs into smaller batches"
                ),
            ));
        }
        let len = n_d.checked_mul(n_m).ok_or(Error::OutOfMemory {
            bytes: u128::MAX,
            advice: crate::error::OOM_DESIGNS,
        })?;
        let mut values: Vec<f64> = Vec::new();
        values
            .try_reserve_exact(len)
            .map_err(|_| Error::OutOfMemory {
                bytes: len as u128 * 8,
                advice: crate::error::OOM_DESIGNS,
            })?;
        values.resize(len, f64::NAN);
        let stop = AtomicBool::new(false);
        let block =
            |(b, (rows, out)): (usize, (&[f64], &mut [f64]))| -> Result<Vec<DesignError>, Error> {
                if stop.load(Ordering::Relaxed) {
                    return Err(Error::Interrupted);
                }
                let mut errors = Vec::new();
                for (i, (row, out)) in rows.chunks(n_p).zip(out.chunks_mut(n_m)).enumerate() {
                    match self.design(row, direct) {
                        Ok(v) => out.copy_from_slice(&v),
                        Err(error) => errors.push(DesignError {
                            design: b * DESIGN_BLOCK + i,
                            error,
                        }),
                    }
                }
                if control(rows.len() / n_p).is_break() {
                    stop.store(true, Ordering::Relaxed);
                    return Err(Error::Interrupted);
                }
                Ok(errors)
            };
        let blocks = designs
            .chunks(DESIGN_BLOCK * n_p)
            .zip(values.chunks_mut(DESIGN_BLOCK * n_m))
            .enumerate();
        let per_block: Vec<Result<Vec<DesignError>, Error>> = if options.parallel {
            blocks
                .collect::<Vec<_>>()
                .into_par_iter()
                .map(block)
                .collect()
        } else {
            blocks.map(block).collect()
        };
        let mut errors = Vec::new();
        for r in per_block {
            errors.extend(r?);
        }
        Ok(Evaluation {
            n_designs: n_d,
            n_metrics: n_m,
            values,
            errors,
        })
    }

    /// Every metric of one design (`direct`: by the direct solve only),
    /// in order, each by its kind.
    pub(crate) fn metrics_of(&self, d: &Design, direct: bool) -> Result<Vec<f64>, Error> {
        let mut cx = DesignContext {
            study: self,
            design: d,
            peaks: PeakCache::new(direct),
            modes: ModeCache::default(),
        };
        self.metrics
            .iter()
            .map(|m| m.kind().value(&mut cx))
            .collect()
    }
}

/// What a metric's value is computed from: the study, the design, and the
/// design's caches shared by its metrics (refined peaks, powertrain modes).
pub(crate) struct DesignContext<'a> {
    pub study: &'a Study,
    pub design: &'a Design,
    pub peaks: PeakCache,
    pub modes: ModeCache,
}

/// One design: its model (rebuilt from the file, made when a metric needs
/// it) and its matrices with output maps (made once).
pub(crate) struct Design {
    values: Vec<f64>,
    model: std::cell::OnceCell<Model>,
    matrices: std::cell::OnceCell<(SystemMatrices, OutputMaps)>,
}

impl Design {
    /// A design whose model is known.
    pub(crate) fn rebuilt(model: Model) -> Self {
        let d = Self {
            values: Vec::new(),
            model: std::cell::OnceCell::new(),
            matrices: std::cell::OnceCell::new(),
        };
        let _ = d.model.set(model);
        d
    }
    /// A design given by its matrices (the increments); its model is
    /// rebuilt from `values` only if a metric needs it.
    pub(crate) fn from_matrices(s: SystemMatrices, outputs: OutputMaps, values: Vec<f64>) -> Self {
        let d = Self {
            values,
            model: std::cell::OnceCell::new(),
            matrices: std::cell::OnceCell::new(),
        };
        let _ = d.matrices.set((s, outputs));
        d
    }
    /// The model (rebuilt from the file when the design came by increments).
    pub(crate) fn model(&self, study: &Study) -> Result<&Model, Error> {
        if let Some(m) = self.model.get() {
            return Ok(m);
        }
        let m = apply(&study.base, &study.params, &self.values)?;
        Ok(self.model.get_or_init(|| m))
    }
    pub(crate) fn both(&self, study: &Study) -> Result<&(SystemMatrices, OutputMaps), Error> {
        if let Some(b) = self.matrices.get() {
            return Ok(b);
        }
        let m = self.model(study)?;
        let b = (crate::assembly::assemble(m), OutputMaps::new(m));
        Ok(self.matrices.get_or_init(|| b))
    }
}

/// The checks of a study of a model whose body is given by FRFs, and the
/// base model's coupling: the parameters must be the powertrain's, the
/// mounts' and the links' (the rigid body's and the wheels' fields are not
/// used: the body is its FRFs), and each metric one the coupled response
/// gives (not the whole vehicle's natural frequencies).
fn coupled_study(
    base: &Model,
    (params, metrics, names): (&[Parameter], &[Metric], &[&str]),
    frequency_hz: &[f64],
    ride_grid: &[f64],
) -> Result<CoupledSolver, Error> {
    use super::param::Target;
    for p in params {
        let body_side = matches!(
            p.target(),
            Target::BodyMass
                | Target::BodyCog { .. }
                | Target::BodyRollInertia
                | Target::BodyPitchInertia
                | Target::UnsprungMass { .. }
                | Target::SuspensionStiffness { .. }
                | Target::SuspensionDamping { .. }
                | Target::TireStiffness { .. }
                | Target::TireDamping { .. }
        );
        if body_side {
            return Err(arg(
                "params",
                format!(
                    "`{}` is a field of the rigid body or the wheels, which a body given by its \
                     FRFs (body.frf) does not use: vary the powertrain, the mounts or the links",
                    p.path()
                ),
            ));
        }
    }
    let coupled = CoupledSolver::new(base)?;
    for (m, name) in metrics.iter().zip(names) {
        m.kind().check_coupled(&coupled, name)?;
    }
    // The grids within the body's FRFs, once, before any design.
    for (m, name) in metrics.iter().zip(names) {
        let grid: Vec<f64> = match m.kind().solves() {
            Solves::StudyGrid => frequency_hz.to_vec(),
            Solves::RideGrid => ride_grid.to_vec(),
            Solves::At(f) => vec![f],
            Solves::Nothing => continue,
        };
        coupled
            .check_grid(&grid)
            .map_err(|e| arg("metrics", format!("`{name}`: {}", e.message)))?;
    }
    Ok(coupled)
}
