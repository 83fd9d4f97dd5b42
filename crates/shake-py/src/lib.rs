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
//!   kept alive by the result object they belong to. nalgebra matrices of
//!   the core (column-major) are stored C-ordered, `(rows, columns)` as in
//!   the core.

mod error;
mod fit;
mod order;
mod ride;
mod statics;
mod study;
mod sweep;

use error::{ShakeError, ShakeResult};
use ndarray::{s, Array1, Array2, ArrayBase, Data, Dimension, ShapeBuilder};
use numpy::{Complex64, Element, PyArray, PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use shake_core::model_file::read_model_text;
use shake_core::modes::{energy_percent_name, Modes, PowertrainModes};
use shake_core::{
    ArgumentError, Comparison, ComparisonRow, FrequencyResponse, Labels, ModeStiffness, Model,
    ResponseId, ResponseSolver, Solver, SweepOptions, Swept, EXAMPLES,
};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, OnceLock};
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

/// The values of a 1-D numpy array (frequencies, rpm, a table column), copied.
fn values<T: Element + Clone>(a: &PyReadonlyArray1<'_, T>) -> Vec<T> {
    a.as_array().to_vec()
}

/// The names of `ids` (`accel:seat.driver`, ...), in their order.
fn response_names(ids: &[ResponseId], labels: &Labels) -> Vec<String> {
    ids.iter().map(|id| id.name(labels)).collect()
}

/// A C-ordered `nrows x ncols` array from a column-major buffer (nalgebra's storage).
fn c_order<T: Clone>(nrows: usize, ncols: usize, col_major: &[T]) -> Array2<T> {
    Array2::from_shape_vec((nrows, ncols).f(), col_major.to_vec())
        .expect("nalgebra storage has nrows * ncols entries")
        .as_standard_layout()
        .into_owned()
}

/// A C-ordered float64 array from a column-major `nrows x ncols` buffer.
fn dense<'py>(
    py: Python<'py>,
    nrows: usize,
    ncols: usize,
    col_major: &[f64],
) -> Bound<'py, PyArray2<f64>> {
    PyArray::from_owned_array(py, c_order(nrows, ncols, col_major))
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
    read_only(array)
}

/// Marks `array` read-only, as every result array of the package is.
fn read_only<T: Element, D: Dimension>(
    array: Bound<'_, PyArray<T, D>>,
) -> Bound<'_, PyArray<T, D>> {
    if let Ok(rw) = array.try_readwrite() {
        drop(rw.make_nonwriteable());
    }
    array
}

/// `band`, or by default the whole grid `f` (the Python API's default). On a
/// grid of fewer than two points there is no such band: any valid band is
/// passed, so that the core reports the grid (not a band never given).
fn band_or_grid(band: Option<(f64, f64)>, f: &[f64]) -> (f64, f64) {
    match (band, f) {
        (Some(band), _) => band,
        (None, [first, .., last]) => (first.min(*last), first.max(*last)),
        (None, _) => (0.0, f64::MAX),
    }
}

/// The energy table's column names of these DOFs (the core's naming).
/// The stiffness of a modal analysis from the Python arguments.
fn mode_stiffness(at_hz: Option<f64>, consistent: bool) -> Result<ModeStiffness, ArgumentError> {
    if consistent && at_hz.is_some() {
        return Err(ArgumentError::new(
            "consistent",
            "give a reference frequency at_hz or consistent=True, not both",
        ));
    }
    Ok(ModeStiffness::from_options(at_hz, consistent))
}

fn energy_columns(dof_names: &[String]) -> Vec<String> {
    dof_names.iter().map(|d| energy_percent_name(d)).collect()
}

// --- Model -------------------------------------------------------------------

/// `(mount, axis, deflection_m, load_n, static_rate, dynamic_rate, rate_before)`.
type OperatingRateTuple = (String, &'static str, f64, f64, f64, f64, f64);
/// `(case, description, warnings, rates)`.
type OperatingPointTuple = (String, String, Vec<String>, Vec<OperatingRateTuple>);

/// A validated model and its assembled solver (see `shake.Model`).
#[pyclass(module = "shake._shake", name = "Model", frozen)]
struct PyModel {
    model: Model,
    solver: Arc<Solver>,
    /// The frequency-response solver: the assembled one, or, for a body
    /// given by FRFs, the coupled one (its file read on first use).
    responses: OnceLock<Result<Arc<ResponseSolver>, shake_core::Error>>,
    /// The assembled one without mount forces, for `mount_forces=False`
    /// sweeps.
    lean_solver: Arc<ResponseSolver>,
    /// Where the mounts were linearised, for a model made by
    /// `at_operating_point`.
    operating_point: Option<shake_core::statics::OperatingPoint>,
}

impl PyModel {
    fn new(model: Model) -> Self {
        let solver = model.solver();
        let lean_solver = Arc::new(ResponseSolver::from(solver.without_mount_forces()));
        Self {
            model,
            solver: Arc::new(solver),
            responses: OnceLock::new(),
            lean_solver,
            operating_point: None,
        }
    }

    /// The frequency-response solver (coupled for a body given by FRFs;
    /// `mount_forces = false` leaves an assembled model's mount forces out).
    pub(crate) fn responses(
        &self,
        mount_forces: bool,
    ) -> Result<Arc<ResponseSolver>, shake_core::Error> {
        if !mount_forces && self.model.frf_body().is_none() {
            return Ok(Arc::clone(&self.lean_solver));
        }
        self.responses
            .get_or_init(|| match self.model.frf_body() {
                Some(_) => ResponseSolver::of(&self.model).map(Arc::new),
                None => Ok(Arc::new(ResponseSolver::from((*self.solver).clone()))),
            })
            .clone()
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

    /// Reads, parses and validates the model file at `path` (through the
    /// core's reader: size-capped, UTF-8-checked). A file that cannot be
    /// opened raises `OSError` (e.g. `FileNotFoundError`); errors in its
    /// text name the file.
    #[staticmethod]
    fn from_path(path: std::path::PathBuf) -> PyResult<Self> {
        let opened = std::fs::File::open(&path).and_then(|f| f.metadata());
        let io_error = match opened {
            Ok(m) if m.is_dir() => Some(std::io::Error::from(std::io::ErrorKind::IsADirectory)),
            Ok(_) => None,
            Err(e) => Some(e),
        };
        if let Some(e) = io_error {
            // OSError(errno, strerror, filename) becomes the subclass of the
            // errno (FileNotFoundError, IsADirectoryError, ...), as open() raises.
            let errno = e.raw_os_error().unwrap_or(match e.kind() {
                std::io::ErrorKind::IsADirectory => 21, // EISDIR
                _ => 0,
            });
            let message = e.to_string();
            let strerror = message.split(" (os error").next().unwrap_or(&message);
            return Err(pyo3::exceptions::PyOSError::new_err((
                errno,
                strerror.to_owned(),
                path.display().to_string(),
            )));
        }
        let file = path.display().to_string();
        let text = read_model_text(&path).map_err(|e| ShakeError::reading(e, &file))?;
        // Relative table files are read next to the model file.
        let dir = shake_core::model::base_dir_of(&path);
        Ok(Model::from_yaml_str_in(&text, Some(dir))
            .map(Self::new)
            .map_err(|e| ShakeError::in_file(e, Some(&file)))?)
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
        Ok(Model::example(name).map(Self::new)?)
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
    fn excitation_names(&self) -> Vec<String> {
        self.model.excitation_names()
    }

    #[getter]
    fn engine_names(&self) -> Vec<String> {
        self.model
            .engines()
            .iter()
            .map(|e| e.name.clone())
            .collect()
    }

    #[getter]
    fn load_names(&self) -> Vec<String> {
        shake_core::load_names(&self.model)
    }

    /// Engine-order response (see [`order`]).
    #[pyo3(signature = (rpm, order, amplitude = None, table_rpm = None, table_amplitude = None, excitation = None))]
    #[allow(clippy::too_many_arguments)]
    fn order_response(
        &self,
        py: Python<'_>,
        rpm: PyReadonlyArray1<'_, f64>,
        order: f64,
        amplitude: Option<f64>,
        table_rpm: Option<PyReadonlyArray1<'_, f64>>,
        table_amplitude: Option<PyReadonlyArray1<'_, f64>>,
        excitation: Option<&str>,
    ) -> PyResult<order::PyOrderResponse> {
        let table = table_rpm.zip(table_amplitude);
        order::order_response(py, &self.model, rpm, order, amplitude, table, excitation)
    }

    /// Engine-order response under several excitations at once (see [`order`]).
    fn order_response_of_loads(
        &self,
        py: Python<'_>,
        rpm: PyReadonlyArray1<'_, f64>,
        order: f64,
        loads: Vec<order::PyLoad<'_>>,
    ) -> PyResult<order::PyOrderResponse> {
        order::order_response_of_loads(py, &self.model, rpm, order, loads)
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
    fn notes(&self) -> Vec<String> {
        self.model.notes().iter().map(|n| n.to_string()).collect()
    }

    #[getter]
    fn plausibility_warnings(&self) -> Vec<String> {
        shake_core::plausibility::warnings(&self.model)
            .iter()
            .map(|n| n.to_string())
            .collect()
    }

    #[getter]
    fn hydraulic_mount_names(&self) -> Vec<String> {
        // Lumped and measured (`hydraulic_table`) ones: the result's labels.
        self.solver.outputs().labels().hydraulic_mounts.clone()
    }

    /// `{"M", "C", "K", "Ku", "Cu", "Fu"}` as C-ordered float64 arrays.
    fn matrices<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let s = shake_core::assemble(&self.model);
        let d = PyDict::new(py);
        for (key, m) in [
            ("M", &s.m),
            ("C", &s.c),
            ("K", &s.k),
            ("Ku", &s.ku),
            ("Cu", &s.cu),
            ("Fu", &s.fu),
        ] {
            d.set_item(key, dense(py, m.nrows(), m.ncols(), m.as_slice()))?;
        }
        Ok(d)
    }

    /// Undamped natural frequencies, Hz, ascending.
    fn natural_frequencies<'py>(&self, py: Python<'py>) -> ShakeResult<Bound<'py, PyArray1<f64>>> {
        let f = py.detach(|| self.model.natural_frequencies_hz())?;
        Ok(PyArray1::from_vec(py, f))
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
            .hydraulic_mount_stiffness(name, &values(&frequency_hz))?;
        Ok(PyArray1::from_vec(py, k))
    }

    /// One warning per element whose data `frequency_hz` leaves (a held
    /// table, a mount's `data_range_hz`).
    fn outside_data(&self, frequency_hz: PyReadonlyArray1<'_, f64>) -> Vec<String> {
        self.solver.outside_data(&values(&frequency_hz))
    }

    /// Sweeps `frequency_hz` with the GIL released; a signal handler that
    /// raises (Ctrl-C) stops it (see [`sweep`]).
    #[pyo3(signature = (frequency_hz, parallel = true, mount_forces = true))]
    fn frequency_response(
        &self,
        py: Python<'_>,
        frequency_hz: PyReadonlyArray1<'_, f64>,
        parallel: bool,
        mount_forces: bool,
    ) -> PyResult<PyFrequencyResponse> {
        let f = values(&frequency_hz);
        let options = sweep_options(parallel);
        let solver = py
            .detach(|| self.responses(mount_forces))
            .map_err(ShakeError::from)?;
        let r = sweep::sweep(py, &solver, f, options)?;
        Ok(PyFrequencyResponse {
            r,
            solver,
            model: self.model.clone(),
        })
    }

    /// Undamped and damped modes of the whole model, frequency-dependent
    /// mounts static, at `at_hz` or consistent, with the GIL released.
    #[pyo3(signature = (at_hz = None, consistent = false))]
    fn modes(&self, py: Python<'_>, at_hz: Option<f64>, consistent: bool) -> ShakeResult<PyModes> {
        let stiffness = mode_stiffness(at_hz, consistent)?;
        let modes = py.detach(|| self.model.modes_with(stiffness))?;
        Ok(PyModes::from(modes))
    }

    /// Powertrain mounting-system modes (body held fixed), mount stiffness
    /// static (`at_hz = None`), at `at_hz` or consistent, with the GIL released.
    #[pyo3(signature = (at_hz = None, consistent = false))]
    fn powertrain_modes(
        &self,
        py: Python<'_>,
        at_hz: Option<f64>,
        consistent: bool,
    ) -> ShakeResult<PyPowertrainModes> {
        let stiffness = mode_stiffness(at_hz, consistent)?;
        let modes = py.detach(|| self.model.powertrain_modes_with(stiffness))?;
        Ok(PyPowertrainModes::from(modes))
    }

    /// Static equilibrium (see [`statics`]), the body held unless `full_vehicle`.
    #[pyo3(signature = (gravity, acceleration, torques, load_cases, full_vehicle))]
    fn static_response(
        &self,
        py: Python<'_>,
        gravity: bool,
        acceleration: Option<[f64; 3]>,
        torques: Vec<f64>,
        load_cases: Vec<String>,
        full_vehicle: bool,
    ) -> ShakeResult<statics::PyStaticResponse> {
        statics::solve(
            py,
            &self.model,
            gravity,
            acceleration,
            torques,
            load_cases,
            full_vehicle,
        )
    }

    /// This model linearised at the static equilibrium of `case`
    /// (`gravity`, `drive:<name>` or a load case's name), body held.
    fn at_operating_point(&self, py: Python<'_>, case: &str) -> ShakeResult<Self> {
        let case = shake_core::statics::operating_case(&self.model, case)
            .map_err(shake_core::Error::from)?;
        let (model, point) =
            py.detach(|| shake_core::statics::at_operating_point(&self.model, &case))?;
        let mut out = Self::new(model);
        out.operating_point = Some(point);
        Ok(out)
    }

    /// `None`, or `(case, description, warnings, rates)` with one rate per
    /// mount axis with a static curve: `(mount, axis, deflection_m, load_n,
    /// static_rate, dynamic_rate, rate_before)` (N/m).
    #[getter]
    fn operating_point(&self) -> Option<OperatingPointTuple> {
        let p = self.operating_point.as_ref()?;
        let rates = p
            .rates
            .iter()
            .map(|r| {
                (
                    self.model.mounts()[r.mount].name.clone(),
                    shake_core::model::MOUNT_AXES[r.axis],
                    r.deflection,
                    r.load,
                    r.static_rate,
                    r.dynamic_rate,
                    r.rate_before,
                )
            })
            .collect();
        // Described against the names, which the linearised model keeps.
        Some((
            p.case.clone(),
            p.describe(&self.model),
            p.warnings.clone(),
            rates,
        ))
    }

    #[getter]
    fn load_case_names(&self) -> Vec<String> {
        self.model
            .load_cases()
            .iter()
            .map(|c| c.name.clone())
            .collect()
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
    solver: Arc<ResponseSolver>,
    /// The model it was computed for (its body's FRFs are coupled by
    /// `paths`).
    model: Model,
}

impl PyFrequencyResponse {
    fn id(&self, response: &str) -> Result<ResponseId, ArgumentError> {
        ResponseId::parse(response, &self.r.labels)
    }
}

#[pymethods]
impl PyFrequencyResponse {
    /// The transfer paths of `receiver` for `input_name` through the model's
    /// body given by its FRFs, at these frequencies (read and coupled with
    /// the GIL released; the road's FRFs where `body.road` gives them).
    fn paths(
        &self,
        py: Python<'_>,
        receiver: &str,
        input_name: &str,
    ) -> ShakeResult<order::PyPaths> {
        use shake_core::analysis::paths::frequency_paths;
        use shake_core::substructure::couple;
        use shake_core::substructure::read_body;
        let p = py.detach(|| {
            let body = read_body(&self.model, Some(&self.r.frequency_hz), true)?;
            let c = couple(&self.model, &body)?;
            frequency_paths(&self.model, &c, receiver, input_name)
        })?;
        Ok(order::PyPaths::from(p))
    }

    #[getter]
    fn frequency_hz<'py>(slf: &Bound<'py, Self>) -> Bound<'py, PyArray1<f64>> {
        let f = ndarray::ArrayView1::from(&slf.get().r.frequency_hz[..]);
        view(slf.as_any(), &f)
    }

    #[getter]
    fn displacement<'py>(slf: &Bound<'py, Self>) -> Bound<'py, PyArray<Complex64, ndarray::Ix3>> {
        view(slf.as_any(), &slf.get().r.displacement)
    }

    /// Formed from the displacement on each access (the core stores only `X`).
    #[getter]
    fn acceleration<'py>(slf: &Bound<'py, Self>) -> Bound<'py, PyArray<Complex64, ndarray::Ix3>> {
        let a = slf.get().r.acceleration();
        read_only(PyArray::from_owned_array(slf.py(), a))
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
        response_names(&self.r.response_ids(), &self.r.labels)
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
        let id = this.id(name)?;
        if let Some(row) = r.labels.connection_row(id) {
            return Ok(view(owner, &r.connection.slice(s![.., row, ..])));
        }
        Ok(match id {
            ResponseId::Displacement(d) => view(owner, &r.displacement.slice(s![.., d, ..])),
            ResponseId::SeatTrack(i) => {
                view(owner, &r.seat_track_acceleration.slice(s![.., i, ..]))
            }
            ResponseId::SoundPressure(i) => view(owner, &r.sound_pressure.slice(s![.., i, ..])),
            ResponseId::MountForce { mount, axis } => {
                view(owner, &r.mount_force.slice(s![.., mount, axis, ..]))
            }
            // formed on demand: an acceleration, an isolation
            _ => {
                let a = Array2::from_shape_fn(
                    (r.frequency_hz.len(), r.labels.inputs.len()),
                    |(i, j)| r.value(id, i, j),
                );
                read_only(PyArray::from_owned_array(slf.py(), a))
            }
        })
    }

    /// Every response as `frf.csv` has it: `(values, magnitude, phase_deg)`,
    /// each `(n_freq, n_responses, n_inputs)`, responses in the core's order
    /// ([`FrequencyResponse::response_ids`], as `response_names`); the
    /// magnitude is `|z|` and the phase the core's [`shake_core::phase_deg`].
    /// New read-only arrays.
    #[allow(clippy::type_complexity)]
    fn frf_table<'py>(
        slf: &Bound<'py, Self>,
    ) -> (
        Bound<'py, PyArray<Complex64, ndarray::Ix3>>,
        Bound<'py, PyArray<f64, ndarray::Ix3>>,
        Bound<'py, PyArray<f64, ndarray::Ix3>>,
    ) {
        let r = &slf.get().r;
        let ids = r.response_ids();
        let values = ndarray::Array3::from_shape_fn(
            (r.frequency_hz.len(), ids.len(), r.labels.inputs.len()),
            |(i, k, j)| r.value(ids[k], i, j),
        );
        let magnitude = values.mapv(|z| z.norm());
        let phase = values.mapv(shake_core::phase_deg);
        let py = slf.py();
        (
            read_only(PyArray::from_owned_array(py, values)),
            read_only(PyArray::from_owned_array(py, magnitude)),
            read_only(PyArray::from_owned_array(py, phase)),
        )
    }

    /// Unit of one response per unit of input `input_name` (an index), or per
    /// metre of road input when `input_name` is None.
    #[pyo3(signature = (name, input_name = None))]
    fn response_unit(&self, name: &str, input_name: Option<usize>) -> ShakeResult<String> {
        let id = self.id(name)?;
        let labels = &self.r.labels;
        Ok(match input_name {
            None => id.unit(labels).to_string(),
            Some(j) if j < labels.inputs.len() => labels.response_unit(id, j),
            Some(j) => {
                return Err(ArgumentError::new(
                    "input",
                    format!("index {j} out of range: there are {}", labels.inputs.len()),
                )
                .into())
            }
        })
    }

    /// The units of `frf.csv`'s rows: `(units, codes)`, `codes[k, j]` the
    /// index in `units` of the unit of response `k` (core order) per unit of
    /// input `j`.
    fn unit_table<'py>(&self, py: Python<'py>) -> (Vec<String>, Bound<'py, PyArray2<i64>>) {
        let labels = &self.r.labels;
        let ids = self.r.response_ids();
        let mut units: Vec<String> = Vec::new();
        let codes = Array2::from_shape_fn((ids.len(), labels.inputs.len()), |(k, j)| {
            let u = labels.response_unit(ids[k], j);
            let code = units.iter().position(|x| *x == u).unwrap_or_else(|| {
                units.push(u);
                units.len() - 1
            });
            code as i64
        });
        (units, read_only(PyArray::from_owned_array(py, codes)))
    }

    /// Refined peak `(frequency_hz, magnitude, at_band_edge)` of `response`
    /// for the input named `input_name`, in `band` (default: the whole grid).
    #[pyo3(signature = (response, input_name, band = None))]
    fn peak(
        &self,
        py: Python<'_>,
        response: &str,
        input_name: &str,
        band: Option<(f64, f64)>,
    ) -> ShakeResult<(f64, f64, bool)> {
        let id = self.id(response)?;
        let index = self.r.input_index(input_name).ok_or_else(|| {
            ArgumentError::new(
                "input",
                format!(
                    "unknown input `{input_name}`; inputs: {:?}",
                    self.r.labels.inputs
                ),
            )
        })?;
        let band = band_or_grid(band, &self.r.frequency_hz);
        let p = py.detach(|| {
            self.solver
                .find_peaks(&self.r, &[(id, index)], band, SweepOptions::default())
        })?;
        let p = p[0];
        Ok((p.frequency_hz, p.magnitude, p.at_band_edge))
    }
}

// --- Modes -------------------------------------------------------------------

/// The modes of a whole model (see `shake.Modes`). Immutable; every matrix
/// is `(n_dof, n_modes)`, C-ordered.
#[pyclass(module = "shake._shake", name = "Modes", frozen)]
struct PyModes {
    dof_names: Vec<String>,
    names: Vec<String>,
    frequency_hz: Array1<f64>,
    shapes: Array2<f64>,
    damped_frequency_hz: Array1<f64>,
    damping_ratio: Array1<f64>,
    overdamped: Array1<bool>,
    rigid_body: Array1<bool>,
    damped_shapes: Array2<Complex64>,
    energy_percent: Array2<f64>,
    at_hz: Option<f64>,
    consistent: bool,
    iterations: Array1<i64>,
}

/// Per-mode iteration counts as int64.
fn counts(n: &[usize]) -> Array1<i64> {
    n.iter().map(|&v| v as i64).collect()
}

impl From<Modes> for PyModes {
    fn from(m: Modes) -> Self {
        let (n, k) = m.shapes.shape();
        Self {
            shapes: c_order(n, k, m.shapes.as_slice()),
            damped_shapes: c_order(n, k, m.damped_shapes.as_slice()),
            energy_percent: c_order(n, k, m.energy_percent.as_slice()),
            frequency_hz: Array1::from(m.frequency_hz),
            damped_frequency_hz: Array1::from(m.damped_frequency_hz),
            damping_ratio: Array1::from(m.damping_ratio),
            overdamped: Array1::from(m.overdamped),
            rigid_body: Array1::from(m.rigid_body),
            at_hz: m.at_hz,
            consistent: m.consistent,
            iterations: counts(&m.iterations),
            dof_names: m.dof_names,
            names: m.names,
        }
    }
}

#[pymethods]
impl PyModes {
    #[getter]
    fn dof_names(&self) -> Vec<String> {
        self.dof_names.clone()
    }

    #[getter]
    fn names(&self) -> Vec<String> {
        self.names.clone()
    }

    /// The energy table's column names, one per DOF (`energy_percent:<dof>`,
    /// the core's naming, as in the CLI's CSVs).
    #[getter]
    fn energy_columns(&self) -> Vec<String> {
        energy_columns(&self.dof_names)
    }

    #[getter]
    fn frequency_hz<'py>(slf: &Bound<'py, Self>) -> Bound<'py, PyArray1<f64>> {
        view(slf.as_any(), &slf.get().frequency_hz)
    }

    #[getter]
    fn shapes<'py>(slf: &Bound<'py, Self>) -> Bound<'py, PyArray2<f64>> {
        view(slf.as_any(), &slf.get().shapes)
    }

    #[getter]
    fn damped_frequency_hz<'py>(slf: &Bound<'py, Self>) -> Bound<'py, PyArray1<f64>> {
        view(slf.as_any(), &slf.get().damped_frequency_hz)
    }

    #[getter]
    fn damping_ratio<'py>(slf: &Bound<'py, Self>) -> Bound<'py, PyArray1<f64>> {
        view(slf.as_any(), &slf.get().damping_ratio)
    }

    #[getter]
    fn overdamped<'py>(slf: &Bound<'py, Self>) -> Bound<'py, PyArray1<bool>> {
        view(slf.as_any(), &slf.get().overdamped)
    }

    #[getter]
    fn rigid_body<'py>(slf: &Bound<'py, Self>) -> Bound<'py, PyArray1<bool>> {
        view(slf.as_any(), &slf.get().rigid_body)
    }

    #[getter]
    fn damped_shapes<'py>(slf: &Bound<'py, Self>) -> Bound<'py, PyArray2<Complex64>> {
        view(slf.as_any(), &slf.get().damped_shapes)
    }

    #[getter]
    fn energy_percent<'py>(slf: &Bound<'py, Self>) -> Bound<'py, PyArray2<f64>> {
        view(slf.as_any(), &slf.get().energy_percent)
    }

    #[getter]
    fn at_hz(&self) -> Option<f64> {
        self.at_hz
    }

    #[getter]
    fn consistent(&self) -> bool {
        self.consistent
    }

    #[getter]
    fn iterations<'py>(slf: &Bound<'py, Self>) -> Bound<'py, PyArray1<i64>> {
        view(slf.as_any(), &slf.get().iterations)
    }
}

/// The powertrain mounting-system modes (see `shake.PowertrainModes`).
/// Immutable; matrices are `(6 dofs, 6 modes)`, C-ordered.
#[pyclass(module = "shake._shake", name = "PowertrainModes", frozen)]
struct PyPowertrainModes {
    dof_names: Vec<String>,
    names: Vec<String>,
    frequency_hz: Array1<f64>,
    shapes: Array2<f64>,
    energy_percent: Array2<f64>,
    energy_percent_crank: Array2<f64>,
    torque_roll_axis: Array1<f64>,
    rigid_body: Array1<bool>,
    roll_mode: usize,
    roll_axis_angle_deg: f64,
    at_hz: Option<f64>,
    consistent: bool,
    iterations: Array1<i64>,
}

impl From<PowertrainModes> for PyPowertrainModes {
    fn from(p: PowertrainModes) -> Self {
        let (n, k) = p.shapes.shape();
        Self {
            shapes: c_order(n, k, p.shapes.as_slice()),
            energy_percent: c_order(n, k, p.energy_percent.as_slice()),
            energy_percent_crank: c_order(n, k, p.energy_percent_crank.as_slice()),
            frequency_hz: Array1::from(p.frequency_hz),
            torque_roll_axis: Array1::from(p.torque_roll_axis.to_vec()),
            rigid_body: Array1::from(p.rigid_body),
            roll_mode: p.roll_mode,
            roll_axis_angle_deg: p.roll_axis_angle_deg,
            at_hz: p.at_hz,
            consistent: p.consistent,
            iterations: counts(&p.iterations),
            dof_names: p.dof_names,
            names: p.names,
        }
    }
}

#[pymethods]
impl PyPowertrainModes {
    #[getter]
    fn dof_names(&self) -> Vec<String> {
        self.dof_names.clone()
    }

    #[getter]
    fn names(&self) -> Vec<String> {
        self.names.clone()
    }

    /// The energy table's column names, one per DOF (`energy_percent:<dof>`,
    /// the core's naming, as in the CLI's CSVs).
    #[getter]
    fn energy_columns(&self) -> Vec<String> {
        energy_columns(&self.dof_names)
    }

    #[getter]
    fn frequency_hz<'py>(slf: &Bound<'py, Self>) -> Bound<'py, PyArray1<f64>> {
        view(slf.as_any(), &slf.get().frequency_hz)
    }

    #[getter]
    fn shapes<'py>(slf: &Bound<'py, Self>) -> Bound<'py, PyArray2<f64>> {
        view(slf.as_any(), &slf.get().shapes)
    }

    #[getter]
    fn energy_percent<'py>(slf: &Bound<'py, Self>) -> Bound<'py, PyArray2<f64>> {
        view(slf.as_any(), &slf.get().energy_percent)
    }

    #[getter]
    fn energy_percent_crank<'py>(slf: &Bound<'py, Self>) -> Bound<'py, PyArray2<f64>> {
        view(slf.as_any(), &slf.get().energy_percent_crank)
    }

    #[getter]
    fn crank_frame_rows(&self) -> Vec<&'static str> {
        shake_core::modes::CRANK_FRAME_ROWS.to_vec()
    }

    #[getter]
    fn torque_roll_axis<'py>(slf: &Bound<'py, Self>) -> Bound<'py, PyArray1<f64>> {
        view(slf.as_any(), &slf.get().torque_roll_axis)
    }

    #[getter]
    fn rigid_body<'py>(slf: &Bound<'py, Self>) -> Bound<'py, PyArray1<bool>> {
        view(slf.as_any(), &slf.get().rigid_body)
    }

    #[getter]
    fn roll_mode(&self) -> usize {
        self.roll_mode
    }

    #[getter]
    fn roll_axis_angle_deg(&self) -> f64 {
        self.roll_axis_angle_deg
    }

    #[getter]
    fn at_hz(&self) -> Option<f64> {
        self.at_hz
    }

    #[getter]
    fn consistent(&self) -> bool {
        self.consistent
    }

    #[getter]
    fn iterations<'py>(slf: &Bound<'py, Self>) -> Bound<'py, PyArray1<i64>> {
        view(slf.as_any(), &slf.get().iterations)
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
    let f = values(&frequency_hz);
    let options = sweep_options(parallel);
    let band = Some(band_or_grid(band, &f));
    let (sa, sb) = py
        .detach(|| Ok::<_, shake_core::Error>((a.responses(true)?, b.responses(true)?)))
        .map_err(ShakeError::from)?;
    let ra = sweep::sweep(py, &sa, f.clone(), options)?;
    let rb = sweep::sweep(py, &sb, f, options)?;
    let c = py
        .detach(|| {
            shake_core::compare_sweeps(
                Swept {
                    name: a.model.name(),
                    solver: &sa,
                    response: &ra,
                },
                Swept {
                    name: b.model.name(),
                    solver: &sb,
                    response: &rb,
                },
                band,
            )
        })
        .map_err(ShakeError::from)?;
    let rows = &c.rows;
    let text = |get: &dyn Fn(&ComparisonRow) -> &str| rows.iter().map(get).collect::<Vec<_>>();
    let number = |get: fn(&ComparisonRow) -> f64| PyArray1::from_iter(py, rows.iter().map(get));
    let flag = |get: fn(&ComparisonRow) -> bool| PyArray1::from_iter(py, rows.iter().map(get));
    let columns = PyDict::new(py);
    // The core's column list, in its order; a column it adds that is not
    // mapped here is an error, not a silent omission.
    for &name in Comparison::COLUMNS {
        let column = match name {
            "response" => text(&|r| &r.response).into_pyobject(py)?.into_any(),
            "input" => text(&|r| &r.input).into_pyobject(py)?.into_any(),
            "unit" => text(&|r| r.unit).into_pyobject(py)?.into_any(),
            "band" => vec![c.band; rows.len()].into_pyobject(py)?.into_any(),
            "a_model" => vec![c.a_name.clone(); rows.len()]
                .into_pyobject(py)?
                .into_any(),
            "b_model" => vec![c.b_name.clone(); rows.len()]
                .into_pyobject(py)?
                .into_any(),
            "a_frequency_hz" => number(|r| r.a.frequency_hz).into_any(),
            "a_magnitude" => number(|r| r.a.magnitude).into_any(),
            "a_at_band_edge" => flag(|r| r.a.at_band_edge).into_any(),
            "b_frequency_hz" => number(|r| r.b.frequency_hz).into_any(),
            "b_magnitude" => number(|r| r.b.magnitude).into_any(),
            "b_at_band_edge" => flag(|r| r.b.at_band_edge).into_any(),
            "frequency_change_percent" => number(|r| r.frequency_change_percent).into_any(),
            "magnitude_change_percent" => number(|r| r.magnitude_change_percent).into_any(),
            other => {
                return Err(pyo3::exceptions::PyRuntimeError::new_err(format!(
                    "comparison column `{other}` of the core is not mapped in shake._shake.compare"
                )))
            }
        };
        columns.set_item(name, column)?;
    }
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
    let f = values(&frequency_hz);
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

/// The native module `shake._shake`, declared as a module of its exports
/// (the form pyo3's introspection reads: `maturin generate-stubs` with
/// pyo3's `experimental-inspect` feature derives a stub from it; the
/// shipped `_shake.pyi` is written by hand and checked against this module
/// by stubtest, see docs/python-stub.md).
#[pymodule]
mod _shake {
    #[pymodule_export]
    use super::fit::{fit_defaults, fit_hydraulic_mount, PyMountFit};
    #[pymodule_export]
    use super::order::{PyOrderResponse, PyPaths};
    #[pymodule_export]
    use super::ride::{
        coherence_names, comfort, ride, ride_time_history, speed, weighting, weighting_names,
        PyRideResponse, PyRoad, PyTimeHistory,
    };
    #[pymodule_export]
    use super::statics::PyStaticResponse;
    #[pymodule_export]
    use super::study::{full_factorial, latin_hypercube, read_design_table, PyStudy};
    #[pymodule_export]
    use super::{
        _after_fork_in_child, _parallel_disabled, _sweep_seconds, compare, examples,
        PyFrequencyResponse, PyModel, PyModes, PyPowertrainModes,
    };
    use pyo3::prelude::*;

    #[pymodule_init]
    fn init(m: &Bound<'_, PyModule>) -> PyResult<()> {
        m.add("DEFAULT_PEAK_BAND_HZ", shake_core::DEFAULT_PEAK_BAND_HZ)?;
        m.add("__version__", env!("CARGO_PKG_VERSION"))?;
        m.add("DOE_MAX_DESIGNS", shake_core::study::doe::MAX_DESIGNS)?;
        m.add(
            "FEASIBILITY_TOLERANCE",
            shake_core::study::optimize::FEASIBILITY_TOLERANCE,
        )?;
        Ok(())
    }
}
