//! `shake._shake`: the compiled half of the Python package `shake`.
//!
//! Thin and mechanical: each function converts its arguments, calls
//! `shake-core` and converts the result; there is no physics here. The
//! public API, with its numpydoc documentation, is the Python layer in
//! `python/shake/`, which validates and normalises arguments (for example
//! frequencies to a 1-D float64 array) before they reach this module.
//!
//! - Errors go through the one mapping in [`error`].
//! - Sweeps and peak searches run with the GIL released (`py.detach`); a
//!   parallel sweep runs on rayon's pool, with results identical to serial.
//! - Result arrays are zero-copy, read-only numpy views of the Rust arrays,
//!   kept alive by the result object they belong to.

mod error;

use error::{ShakeError, ShakeResult};
use ndarray::{s, Array2, ArrayBase, Data, Dimension, ShapeBuilder};
use numpy::{Complex64, Element, PyArray, PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use shake_core::{
    ArgumentError, ComparisonRow, FrequencyResponse, Model, ResponseId, Solver, SweepOptions,
    EXAMPLES,
};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Instant;

// --- parallelism that survives os.fork -------------------------------------
//
// rayon's global pool does not survive fork(): the child inherits a pool
// whose threads do not exist, and the first parallel call waits forever.
// `shake/__init__.py` registers `_after_fork_in_child` with
// `os.register_at_fork`; a child of a process that used the pool then runs
// every sweep serially (same results, one core).

static POOL_USED: AtomicBool = AtomicBool::new(false);
static POOL_LOST: AtomicBool = AtomicBool::new(false);

fn sweep_options(parallel: bool) -> SweepOptions {
    let parallel = parallel && !POOL_LOST.load(Ordering::Relaxed);
    if parallel {
        POOL_USED.store(true, Ordering::Relaxed);
    }
    SweepOptions { parallel }
}

/// Called in a forked child (see `os.register_at_fork` in `shake/__init__.py`).
#[pyfunction]
fn _after_fork_in_child() {
    if POOL_USED.load(Ordering::Relaxed) {
        POOL_LOST.store(true, Ordering::Relaxed);
    }
}

/// True when sweeps run serially whatever is asked (a forked child).
#[pyfunction]
fn _parallel_disabled() -> bool {
    POOL_LOST.load(Ordering::Relaxed)
}

// --- conversions -------------------------------------------------------------

fn frequencies(f: &PyReadonlyArray1<'_, f64>) -> Vec<f64> {
    f.as_array().to_vec()
}

/// A C-ordered float64 array from a column-major `nrows x ncols` buffer.
fn dense<'py>(
    py: Python<'py>,
    nrows: usize,
    ncols: usize,
    col_major: &[f64],
) -> Bound<'py, PyArray2<f64>> {
    let a = Array2::from_shape_vec((nrows, ncols).f(), col_major.to_vec())
        .expect("nalgebra storage has nrows * ncols entries")
        .as_standard_layout()
        .into_owned();
    PyArray::from_owned_array(py, a)
}

/// A read-only numpy view of `a`, which lives inside `owner`.
fn view<'py, T, S, D>(owner: &Bound<'py, PyAny>, a: &ArrayBase<S, D>) -> Bound<'py, PyArray<T, D>>
where
    T: Element,
    S: Data<Elem = T>,
    D: Dimension,
{
    // SAFETY: `a`'s buffer belongs to `owner`, a frozen pyclass whose arrays
    // are never modified, moved or reallocated after construction; the numpy
    // array holds a reference to `owner` as its base, so the buffer outlives it.
    let array = unsafe { PyArray::borrow_from_array(a, owner.clone()) };
    // Read-only: numpy refuses to make it writeable again, because its base
    // is not an array that owns its data.
    if let Ok(rw) = array.try_readwrite() {
        drop(rw.make_nonwriteable());
    }
    array
}

// --- Model -------------------------------------------------------------------

/// A validated model and its assembled solver (see `shake.Model`).
#[pyclass(module = "shake._shake", name = "Model", frozen)]
struct PyModel {
    model: Model,
    solver: Arc<Solver>,
}

impl PyModel {
    fn new(model: Model) -> Self {
        let solver = Arc::new(model.solver());
        Self { model, solver }
    }
}

#[pymethods]
impl PyModel {
    /// Parses and validates YAML 1.2 (or JSON) text; `file` names the source in errors.
    #[staticmethod]
    #[pyo3(signature = (text, file = None))]
    fn from_yaml_str(text: &str, file: Option<&str>) -> ShakeResult<Self> {
        Model::from_yaml_str(text)
            .map(Self::new)
            .map_err(|e| ShakeError::in_file(e, file))
    }

    /// Parses JSON made from a dict: errors name the field path, not a line.
    #[staticmethod]
    fn from_json(text: &str) -> ShakeResult<Self> {
        Model::from_yaml_str(text).map(Self::new).map_err(|mut e| {
            e.line = None;
            e.column = None;
            e.into()
        })
    }

    /// A built-in model by name.
    #[staticmethod]
    fn example(name: &str) -> ShakeResult<Self> {
        Model::example(name).map(Self::new).ok_or_else(|| {
            ArgumentError::new(
                "name",
                format!("no built-in model named `{name}`; built-in models: {EXAMPLES:?}"),
            )
            .into()
        })
    }

    #[getter]
    fn name(&self) -> &str {
        self.model.name()
    }

    #[getter]
    fn dof_names(&self) -> Vec<String> {
        self.model.dofs().names().to_vec()
    }

    #[getter]
    fn input_names(&self) -> Vec<String> {
        self.model.input_names()
    }

    #[getter]
    fn seat_track_names(&self) -> Vec<String> {
        self.model
            .seat_tracks()
            .iter()
            .map(|s| s.name.clone())
            .collect()
    }

    #[getter]
    fn mount_names(&self) -> Vec<String> {
        self.model.mounts().iter().map(|m| m.name.clone()).collect()
    }

    #[getter]
    fn hydraulic_mount_names(&self) -> Vec<String> {
        self.model
            .hydraulic_mounts()
            .map(|(_, m, _)| m.name.clone())
            .collect()
    }

    /// `{"M", "C", "K", "Ku", "Cu"}` as C-ordered float64 arrays.
    fn matrices<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let s = shake_core::assemble(&self.model);
        let d = PyDict::new(py);
        for (key, m) in [
            ("M", &s.m),
            ("C", &s.c),
            ("K", &s.k),
            ("Ku", &s.ku),
            ("Cu", &s.cu),
        ] {
            d.set_item(key, dense(py, m.nrows(), m.ncols(), m.as_slice()))?;
        }
        Ok(d)
    }

    /// Undamped natural frequencies, Hz, ascending.
    fn natural_frequencies<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let f = py.detach(|| self.model.natural_frequencies_hz());
        PyArray1::from_vec(py, f)
    }

    /// Axial dynamic stiffness of hydraulic mount `name`, body fixed, N/m.
    fn hydraulic_mount_stiffness<'py>(
        &self,
        py: Python<'py>,
        name: &str,
        frequency_hz: PyReadonlyArray1<'py, f64>,
    ) -> ShakeResult<Bound<'py, PyArray1<Complex64>>> {
        let k = self
            .model
            .hydraulic_mount_stiffness(name, &frequencies(&frequency_hz))?;
        Ok(PyArray1::from_vec(py, k))
    }

    /// Sweeps `frequency_hz` with the GIL released.
    #[pyo3(signature = (frequency_hz, parallel = true))]
    fn frequency_response(
        &self,
        py: Python<'_>,
        frequency_hz: PyReadonlyArray1<'_, f64>,
        parallel: bool,
    ) -> ShakeResult<PyFrequencyResponse> {
        let f = frequencies(&frequency_hz);
        let options = sweep_options(parallel);
        let solver = &self.solver;
        let r = py.detach(|| solver.sweep(&f, options))?;
        Ok(PyFrequencyResponse {
            r,
            solver: Arc::clone(&self.solver),
        })
    }

    /// The model file as YAML text.
    fn to_yaml(&self) -> String {
        self.model.to_yaml_string()
    }

    /// The model file as JSON text.
    fn to_json(&self) -> String {
        self.model.file().to_json_string()
    }

    /// Equal when the model files are equal.
    fn __eq__(&self, other: &Self) -> bool {
        self.model == other.model
    }
}

// --- FrequencyResponse -------------------------------------------------------

/// A sweep's result (see `shake.FrequencyResponse`). Immutable.
#[pyclass(module = "shake._shake", name = "FrequencyResponse", frozen)]
struct PyFrequencyResponse {
    r: FrequencyResponse,
    solver: Arc<Solver>,
}

impl PyFrequencyResponse {
    fn id(&self, response: &str) -> Result<ResponseId, ArgumentError> {
        ResponseId::parse(response, &self.r.labels)
    }
}

#[pymethods]
impl PyFrequencyResponse {
    #[getter]
    fn frequency_hz<'py>(slf: &Bound<'py, Self>) -> Bound<'py, PyArray1<f64>> {
        let f = ndarray::ArrayView1::from(&slf.get().r.frequency_hz[..]);
        view(slf.as_any(), &f)
    }

    #[getter]
    fn displacement<'py>(slf: &Bound<'py, Self>) -> Bound<'py, PyArray<Complex64, ndarray::Ix3>> {
        view(slf.as_any(), &slf.get().r.displacement)
    }

    #[getter]
    fn acceleration<'py>(slf: &Bound<'py, Self>) -> Bound<'py, PyArray<Complex64, ndarray::Ix3>> {
        view(slf.as_any(), &slf.get().r.acceleration)
    }

    #[getter]
    fn seat_track_acceleration<'py>(
        slf: &Bound<'py, Self>,
    ) -> Bound<'py, PyArray<Complex64, ndarray::Ix3>> {
        view(slf.as_any(), &slf.get().r.seat_track_acceleration)
    }

    #[getter]
    fn mount_force<'py>(slf: &Bound<'py, Self>) -> Bound<'py, PyArray<Complex64, ndarray::Ix4>> {
        view(slf.as_any(), &slf.get().r.mount_force)
    }

    #[getter]
    fn hydraulic_stiffness<'py>(slf: &Bound<'py, Self>) -> Bound<'py, PyArray2<Complex64>> {
        view(slf.as_any(), &slf.get().r.hydraulic_stiffness)
    }

    #[getter]
    fn dof_names(&self) -> Vec<String> {
        self.r.labels.dofs.clone()
    }

    #[getter]
    fn input_names(&self) -> Vec<String> {
        self.r.labels.inputs.clone()
    }

    #[getter]
    fn seat_track_names(&self) -> Vec<String> {
        self.r.labels.seat_tracks.clone()
    }

    #[getter]
    fn mount_names(&self) -> Vec<String> {
        self.r.labels.mounts.clone()
    }

    #[getter]
    fn hydraulic_mount_names(&self) -> Vec<String> {
        self.r.labels.hydraulic_mounts.clone()
    }

    #[getter]
    fn response_names(&self) -> Vec<String> {
        let labels = &self.r.labels;
        self.r
            .response_ids()
            .iter()
            .map(|id| id.name(labels))
            .collect()
    }

    #[getter]
    fn response_units(&self) -> Vec<&'static str> {
        let labels = &self.r.labels;
        self.r
            .response_ids()
            .iter()
            .map(|id| id.unit(labels))
            .collect()
    }

    /// One response, `(n_freq, n_inputs)`, a read-only view.
    fn response<'py>(
        slf: &Bound<'py, Self>,
        name: &str,
    ) -> ShakeResult<Bound<'py, PyArray2<Complex64>>> {
        let this = slf.get();
        let r = &this.r;
        let owner = slf.as_any();
        Ok(match this.id(name)? {
            ResponseId::Displacement(d) => view(owner, &r.displacement.slice(s![.., d, ..])),
            ResponseId::Acceleration(d) => view(owner, &r.acceleration.slice(s![.., d, ..])),
            ResponseId::SeatTrack(i) => {
                view(owner, &r.seat_track_acceleration.slice(s![.., i, ..]))
            }
            ResponseId::MountForce { mount, axis } => {
                view(owner, &r.mount_force.slice(s![.., mount, axis, ..]))
            }
        })
    }

    /// Unit of one response per metre of road input.
    fn response_unit(&self, name: &str) -> ShakeResult<&'static str> {
        Ok(self.id(name)?.unit(&self.r.labels))
    }

    /// Refined peak `(frequency_hz, magnitude, at_band_edge)` of `response`
    /// for the input named `input`, in `band` (default: the whole grid).
    #[pyo3(signature = (response, input, band = None))]
    fn peak(
        &self,
        py: Python<'_>,
        response: &str,
        input: &str,
        band: Option<(f64, f64)>,
    ) -> ShakeResult<(f64, f64, bool)> {
        let id = self.id(response)?;
        let index = self.r.input_index(input).ok_or_else(|| {
            ArgumentError::new(
                "input",
                format!(
                    "unknown input `{input}`; inputs: {:?}",
                    self.r.labels.inputs
                ),
            )
        })?;
        let f = &self.r.frequency_hz;
        let band = band.unwrap_or((
            f.iter().copied().fold(f64::INFINITY, f64::min),
            f.iter().copied().fold(0.0, f64::max),
        ));
        let p = py.detach(|| shake_core::find_peak(&self.solver, &self.r, id, index, band))?;
        Ok((p.frequency_hz, p.magnitude, p.at_band_edge))
    }
}

// --- functions ---------------------------------------------------------------

/// `(a_name, b_name, band, columns)`.
type ComparisonTable<'py> = (String, String, (f64, f64), Bound<'py, PyDict>);

/// The core comparison: `(a_name, b_name, band, columns)`, one column per field.
#[pyfunction]
#[pyo3(signature = (a, b, frequency_hz, band = None, parallel = true))]
fn compare<'py>(
    py: Python<'py>,
    a: &PyModel,
    b: &PyModel,
    frequency_hz: PyReadonlyArray1<'py, f64>,
    band: Option<(f64, f64)>,
    parallel: bool,
) -> PyResult<ComparisonTable<'py>> {
    let f = frequencies(&frequency_hz);
    let options = sweep_options(parallel);
    let c = py
        .detach(|| shake_core::compare(&a.model, &b.model, &f, band, options))
        .map_err(ShakeError::from)?;
    let rows = &c.rows;
    let text = |get: fn(&ComparisonRow) -> &str| rows.iter().map(get).collect::<Vec<_>>();
    let number = |get: fn(&ComparisonRow) -> f64| PyArray1::from_iter(py, rows.iter().map(get));
    let flag = |get: fn(&ComparisonRow) -> bool| PyArray1::from_iter(py, rows.iter().map(get));
    let columns = PyDict::new(py);
    columns.set_item("response", text(|r| &r.response))?;
    columns.set_item("input", text(|r| &r.input))?;
    columns.set_item("unit", text(|r| r.unit))?;
    columns.set_item("a_frequency_hz", number(|r| r.a.frequency_hz))?;
    columns.set_item("a_magnitude", number(|r| r.a.magnitude))?;
    columns.set_item("a_at_band_edge", flag(|r| r.a.at_band_edge))?;
    columns.set_item("b_frequency_hz", number(|r| r.b.frequency_hz))?;
    columns.set_item("b_magnitude", number(|r| r.b.magnitude))?;
    columns.set_item("b_at_band_edge", flag(|r| r.b.at_band_edge))?;
    columns.set_item(
        "frequency_change_percent",
        number(|r| r.frequency_change_percent),
    )?;
    columns.set_item(
        "magnitude_change_percent",
        number(|r| r.magnitude_change_percent),
    )?;
    Ok((c.a_name, c.b_name, c.band, columns))
}

/// Names of the built-in models.
#[pyfunction]
fn examples() -> Vec<&'static str> {
    EXAMPLES.to_vec()
}

/// Times the core sweep inside Rust, `repeats` times, in seconds: the
/// reference for the overhead of `Model.frequency_response`. Each timing
/// covers the sweep and freeing its result, as a Python call does.
#[pyfunction]
#[pyo3(signature = (model, frequency_hz, repeats = 5, parallel = true))]
fn _sweep_seconds(
    py: Python<'_>,
    model: &PyModel,
    frequency_hz: PyReadonlyArray1<'_, f64>,
    repeats: usize,
    parallel: bool,
) -> ShakeResult<Vec<f64>> {
    let f = frequencies(&frequency_hz);
    let options = sweep_options(parallel);
    let solver = &model.solver;
    py.detach(|| {
        (0..repeats)
            .map(|_| {
                let start = Instant::now();
                let r = solver.sweep(&f, options)?;
                drop(std::hint::black_box(r));
                Ok(start.elapsed().as_secs_f64())
            })
            .collect()
    })
}

#[pymodule]
fn _shake(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyModel>()?;
    m.add_class::<PyFrequencyResponse>()?;
    m.add_function(wrap_pyfunction!(compare, m)?)?;
    m.add_function(wrap_pyfunction!(examples, m)?)?;
    m.add_function(wrap_pyfunction!(_sweep_seconds, m)?)?;
    m.add_function(wrap_pyfunction!(_after_fork_in_child, m)?)?;
    m.add_function(wrap_pyfunction!(_parallel_disabled, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
