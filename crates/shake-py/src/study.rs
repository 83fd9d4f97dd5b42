//! Bindings of shake-core's design studies ([`shake_core::study`]): a
//! study (a base model, parameters, metrics, a grid and a band) evaluated
//! on many designs in one call, its analytic gradient, and the core's
//! designs of experiments (`study::doe`, the CLI's generators).
//!
//! Thin and mechanical, as the rest of the module: the Python layer
//! (`shake/_study.py`) normalises arguments (designs to a C-ordered
//! `(n_designs, n_params)` float64 array); the core checks them (empty,
//! wrong width, NaN: an `ArgumentError` naming `designs`). An evaluation
//! runs with the GIL released through [`crate::sweep::interruptible`], so
//! Ctrl-C stops it between blocks of designs; a design that fails (an
//! invalid model, a failed solve) is a NaN row and an entry
//! `(design, reason)` of the error list, never an exception: the other
//! designs keep their values. Errors of whole calls go through the one
//! mapping in [`crate::error`] (the core allocates the result fallibly:
//! too large is MemoryError).

use crate::error::{ShakeError, ShakeResult};
use crate::{sweep_options, values, PyModel};
use ndarray::Array2;
use numpy::{PyArray1, PyArray2, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::prelude::*;
use shake_core::study::optimize::{self, Constraint, Method, Objective, Optimum};
use shake_core::study::{doe, Evaluation, Study};
use shake_core::ArgumentError;
use std::borrow::Cow;

/// A design study (see `shake.Study`). Immutable.
#[pyclass(module = "shake._shake", name = "Study", frozen)]
pub struct PyStudy {
    study: Study,
}

/// The designs of a `(n_designs, n_params)` array, row-major: the array's
/// own buffer when it is C-contiguous (as the Python layer passes it: no
/// copy, so a large batch never needs twice its memory), else a copy.
fn rows<'a>(designs: &'a PyReadonlyArray2<'_, f64>) -> Cow<'a, [f64]> {
    match designs.as_slice() {
        Ok(s) => Cow::Borrowed(s),
        // `iter` runs in logical (C) order whatever the memory layout.
        Err(_) => Cow::Owned(designs.as_array().iter().copied().collect()),
    }
}

/// `(values (n_designs, n_metrics), [(design, reason), ...])`.
type Evaluated<'py> = (Bound<'py, PyArray2<f64>>, Vec<(usize, String)>);

fn evaluated(py: Python<'_>, e: Evaluation) -> PyResult<Evaluated<'_>> {
    let errors = e
        .errors
        .iter()
        .map(|d| (d.design, d.error.to_string()))
        .collect();
    let values = Array2::from_shape_vec((e.n_designs, e.n_metrics), e.values).map_err(|_| {
        pyo3::exceptions::PyRuntimeError::new_err("the core's evaluation has the wrong size")
    })?;
    Ok((PyArray2::from_owned_array(py, values), errors))
}

#[pymethods]
impl PyStudy {
    /// The study of `model` over `params` (paths) and `metrics` (names) on
    /// the grid `frequency_hz` (Hz) with peaks searched in `band` (Hz).
    #[new]
    fn new(
        model: &PyModel,
        params: Vec<String>,
        metrics: Vec<String>,
        frequency_hz: PyReadonlyArray1<'_, f64>,
        band: (f64, f64),
    ) -> ShakeResult<Self> {
        let params: Vec<&str> = params.iter().map(String::as_str).collect();
        let metrics: Vec<&str> = metrics.iter().map(String::as_str).collect();
        let f = values(&frequency_hz);
        Ok(Self {
            study: Study::new(&model.model, &params, &metrics, &f, band)?,
        })
    }

    /// The parameters' paths, in column order.
    #[getter]
    fn param_names(&self) -> Vec<String> {
        self.study
            .params()
            .iter()
            .map(|p| p.path().to_owned())
            .collect()
    }

    /// The parameters' SI units.
    #[getter]
    fn param_units(&self) -> Vec<&'static str> {
        self.study.params().iter().map(|p| p.unit()).collect()
    }

    /// The metrics' canonical names, in column order.
    #[getter]
    fn metric_names(&self) -> Vec<String> {
        self.study.metric_names()
    }

    /// The metrics' units.
    #[getter]
    fn metric_units(&self) -> Vec<String> {
        let base = self.study.base();
        self.study.metrics().iter().map(|m| m.unit(base)).collect()
    }

    /// The base model's values of the parameters, SI.
    #[getter]
    fn base_values<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_vec(py, self.study.base_values())
    }

    /// The grid, Hz.
    #[getter]
    fn frequency_hz<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.study.frequency_hz())
    }

    /// The band of the peaks, Hz.
    #[getter]
    fn band(&self) -> (f64, f64) {
        self.study.band()
    }

    /// The base model (a new `Model`).
    fn base(&self) -> PyModel {
        PyModel::new(self.study.base().clone())
    }

    /// Every design of `designs` (`(n_designs, n_params)`, SI, absolute),
    /// with the GIL released; a signal handler that raises stops it.
    #[pyo3(signature = (designs, parallel = true))]
    fn evaluate<'py>(
        &self,
        py: Python<'py>,
        designs: PyReadonlyArray2<'py, f64>,
        parallel: bool,
    ) -> PyResult<Evaluated<'py>> {
        let d = rows(&designs);
        let options = sweep_options(parallel);
        let study = &self.study;
        let e = crate::sweep::interruptible(py, |control| {
            study.evaluate_controlled(&d, options, control)
        })?;
        evaluated(py, e)
    }

    /// The model of one design (validated like a file).
    fn model_at(&self, py: Python<'_>, design: PyReadonlyArray1<'_, f64>) -> ShakeResult<PyModel> {
        let d = values(&design);
        let m = py
            .detach(|| self.study.model_at(&d))
            .map_err(|e| ShakeError::from(e.error))?;
        Ok(PyModel::new(m))
    }

    /// `(metrics (n_metrics,), d metric_i / d param_j (n_metrics, n_params))`
    /// at one design, analytic, with the GIL released.
    #[allow(clippy::type_complexity)]
    fn gradient<'py>(
        &self,
        py: Python<'py>,
        design: PyReadonlyArray1<'py, f64>,
    ) -> ShakeResult<(Bound<'py, PyArray1<f64>>, Bound<'py, PyArray2<f64>>)> {
        let d = values(&design);
        let g = py
            .detach(|| self.study.gradient(&d))
            .map_err(|e| ShakeError::from(e.error))?;
        let n_p = self.study.params().len();
        let n_m = g.metrics.len();
        let jac = Array2::from_shape_vec((n_m, n_p), g.values)
            .map_err(|_| ArgumentError::new("design", "the core's gradient has the wrong size"))?;
        Ok((
            PyArray1::from_vec(py, g.metrics),
            PyArray2::from_owned_array(py, jac),
        ))
    }

    /// The core's optimisation (`shake_core::study::optimize`, the CLI's
    /// methods): metric 0 is the objective, metric `i + 1` is bounded by
    /// `constraints[i]`; `method` is `"gradient"` (from `x0`) or
    /// `"differential_evolution"` (`seed`, `population`, `generations`,
    /// defaults as the CLI's). With the GIL released; a signal handler that
    /// raises stops it.
    #[pyo3(signature = (bounds, constraints, maximize, method, x0, seed = 0, population = None, generations = None))]
    #[allow(clippy::too_many_arguments)]
    fn optimize<'py>(
        &self,
        py: Python<'py>,
        bounds: Vec<(f64, f64)>,
        constraints: Vec<(Option<f64>, Option<f64>)>,
        maximize: bool,
        method: &str,
        x0: PyReadonlyArray1<'py, f64>,
        seed: u64,
        population: Option<usize>,
        generations: Option<usize>,
    ) -> PyResult<Optimized<'py>> {
        let method = match method {
            "gradient" => Method::Gradient,
            "differential_evolution" => {
                Method::differential_evolution_with(seed, bounds.len(), population, generations)
            }
            other => {
                return Err(ShakeError::from(ArgumentError::new(
                    "method",
                    format!("expected \"gradient\" or \"differential_evolution\", got {other:?}"),
                ))
                .into())
            }
        };
        let objective = Objective {
            metric: 0,
            maximize,
        };
        let constraints: Vec<Constraint> = constraints
            .into_iter()
            .enumerate()
            .map(|(i, (lo, hi))| Constraint {
                metric: i + 1,
                lo,
                hi,
            })
            .collect();
        let x0 = values(&x0);
        let study = &self.study;
        let o = crate::sweep::interruptible(py, |control| {
            optimize::optimize_controlled(
                study,
                objective,
                &bounds,
                &constraints,
                method,
                &x0,
                control,
            )
        })?;
        Ok(optimized(py, o))
    }

    /// Absolute values (SI) of the factors `factors` of the base values.
    fn values_from_factors<'py>(
        &self,
        py: Python<'py>,
        factors: PyReadonlyArray1<'py, f64>,
    ) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_vec(py, self.study.values_from_factors(&values(&factors)))
    }
}

/// A history row: `(iteration, evaluations, best_objective,
/// best_violation, max_violation, best_values)`.
type HistoryTuple<'py> = (usize, usize, f64, f64, f64, Bound<'py, PyArray1<f64>>);

/// `(values, metrics, violation, feasible, converged, stop_reason,
/// evaluations, history)` of an [`Optimum`].
type Optimized<'py> = (
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray1<f64>>,
    f64,
    bool,
    bool,
    &'static str,
    usize,
    Vec<HistoryTuple<'py>>,
);

fn optimized(py: Python<'_>, o: Optimum) -> Optimized<'_> {
    let stop = o.stop_reason();
    let history = o
        .history
        .into_iter()
        .map(|h| {
            (
                h.iteration,
                h.evaluations,
                h.best_objective,
                h.best_violation,
                h.max_violation,
                PyArray1::from_vec(py, h.best_values),
            )
        })
        .collect();
    (
        PyArray1::from_vec(py, o.values),
        PyArray1::from_vec(py, o.metrics),
        o.violation,
        o.feasible,
        o.converged,
        stop,
        o.evaluations,
        history,
    )
}

/// `designs` (row-major, `n_params` columns) as a `(n_designs, n_params)` array.
fn design_array(
    py: Python<'_>,
    n_params: usize,
    designs: Vec<f64>,
) -> PyResult<Bound<'_, PyArray2<f64>>> {
    let n = designs.len().checked_div(n_params).unwrap_or(0);
    let a = Array2::from_shape_vec((n, n_params), designs).map_err(|_| {
        pyo3::exceptions::PyRuntimeError::new_err("the core's designs have the wrong size")
    })?;
    Ok(PyArray2::from_owned_array(py, a))
}

/// Full factorial over `bounds` with `levels` per parameter (the core's `doe`).
#[pyfunction]
pub(crate) fn full_factorial<'py>(
    py: Python<'py>,
    bounds: Vec<(f64, f64)>,
    levels: Vec<usize>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let d = py
        .detach(|| doe::full_factorial(&bounds, &levels))
        .map_err(ShakeError::from)?;
    design_array(py, bounds.len(), d)
}

/// Latin hypercube of `n` designs over `bounds`, seeded (the core's `doe`).
#[pyfunction]
pub(crate) fn latin_hypercube<'py>(
    py: Python<'py>,
    bounds: Vec<(f64, f64)>,
    n: usize,
    seed: u64,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let d = py
        .detach(|| doe::latin_hypercube(&bounds, n, seed))
        .map_err(ShakeError::from)?;
    design_array(py, bounds.len(), d)
}

/// The designs of a CSV table `text` whose header names `params` (the core's `doe`).
#[pyfunction]
pub(crate) fn read_design_table<'py>(
    py: Python<'py>,
    text: &str,
    params: Vec<String>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let paths: Vec<&str> = params.iter().map(String::as_str).collect();
    let d = py
        .detach(|| doe::read_table(text, &paths))
        .map_err(ShakeError::from)?;
    design_array(py, paths.len(), d)
}
