//! `shake._shake.OrderResponse` and `Model.order_response`: the core's
//! engine-order analysis ([`shake_core::OrderResponse`]), converted. The
//! solve runs with the GIL released; arrays are read-only numpy views or
//! new read-only arrays; `table` is the core's one table (`order.csv`'s
//! columns, [`OrderResponse::COLUMNS`]).

use crate::error::{ShakeError, ShakeResult};
use crate::{read_only, response_names, values, view};
use ndarray::{Array1, Array2};
use numpy::{Complex64, PyArray, PyArray1, PyArray2, PyReadonlyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use shake_core::analysis::paths::{FrequencyPaths, OrderPaths};
use shake_core::{Amplitude, Load, Model, OrderResponse, ResponseId};

/// The response to one engine excitation against engine speed (see
/// `shake.OrderResponse`).
#[pyclass(module = "shake._shake", name = "OrderResponse", frozen)]
pub struct PyOrderResponse {
    r: OrderResponse,
    /// The model it was computed for (its body's FRFs are coupled by
    /// `paths`).
    model: Model,
    rpm: Array1<f64>,
    frequency_hz: Array1<f64>,
    amplitude: Array1<f64>,
}

/// `model.order_response(...)`: the amplitude is `constant`, or the table
/// `(table_rpm, table_amplitude)` (exactly one of them is given).
pub fn order_response(
    py: Python<'_>,
    model: &Model,
    rpm: PyReadonlyArray1<'_, f64>,
    order: f64,
    constant: Option<f64>,
    table: Option<(PyReadonlyArray1<'_, f64>, PyReadonlyArray1<'_, f64>)>,
    excitation: Option<&str>,
) -> PyResult<PyOrderResponse> {
    let amplitude = amplitude_of(constant, table)?;
    let rpm = values(&rpm);
    // Ctrl-C stops the sweep between blocks (KeyboardInterrupt).
    let r = crate::sweep::interruptible(py, |control| {
        shake_core::analysis::order::order_response_controlled(
            model, &rpm, order, &amplitude, excitation, control,
        )
    })?;
    Ok(PyOrderResponse::new(r, model))
}

/// One load as Python hands it over: `(excitation, constant, table_rpm,
/// table_amplitude, phase_deg)`, the amplitude a constant or a table.
pub type PyLoad<'py> = (
    String,
    Option<f64>,
    Option<PyReadonlyArray1<'py, f64>>,
    Option<PyReadonlyArray1<'py, f64>>,
    f64,
);

/// `model.order_response(..., excitations=...)`: several excitations at
/// once, each with its amplitude and phase (degrees).
pub fn order_response_of_loads(
    py: Python<'_>,
    model: &Model,
    rpm: PyReadonlyArray1<'_, f64>,
    order: f64,
    loads: Vec<PyLoad<'_>>,
) -> PyResult<PyOrderResponse> {
    let mut core = Vec::with_capacity(loads.len());
    for (excitation, constant, table_rpm, table_amplitude, phase_deg) in loads {
        core.push(Load {
            amplitude: amplitude_of(constant, table_rpm.zip(table_amplitude))?,
            excitation,
            phase_deg,
        });
    }
    let rpm = values(&rpm);
    let r = crate::sweep::interruptible(py, |control| {
        shake_core::order_response_of_loads(model, &rpm, order, &core, control)
    })?;
    Ok(PyOrderResponse::new(r, model))
}

/// The amplitude of `constant` or `table` (exactly one given).
fn amplitude_of(
    constant: Option<f64>,
    table: Option<(PyReadonlyArray1<'_, f64>, PyReadonlyArray1<'_, f64>)>,
) -> PyResult<Amplitude> {
    Ok(match (constant, table) {
        (Some(v), None) => Amplitude::Constant(v),
        (None, Some((r, a))) => Amplitude::Table {
            rpm: values(&r),
            amplitude: values(&a),
        },
        _ => {
            return Err(ShakeError::from(shake_core::ArgumentError::new(
                "amplitude",
                "give a constant amplitude or a table (rpm, amplitude), not both",
            ))
            .into())
        }
    })
}

impl PyOrderResponse {
    fn new(r: OrderResponse, model: &Model) -> Self {
        Self {
            rpm: Array1::from(r.rpm.clone()),
            frequency_hz: Array1::from(r.frequency_hz.clone()),
            amplitude: Array1::from(r.amplitude.clone()),
            model: model.clone(),
            r,
        }
    }

    fn id(&self, name: &str) -> ShakeResult<ResponseId> {
        Ok(ResponseId::parse(name, self.r.labels())?)
    }
}

#[pymethods]
impl PyOrderResponse {
    #[getter]
    fn rpm<'py>(slf: &Bound<'py, Self>) -> Bound<'py, PyArray1<f64>> {
        view(slf.as_any(), &slf.get().rpm)
    }

    #[getter]
    fn frequency_hz<'py>(slf: &Bound<'py, Self>) -> Bound<'py, PyArray1<f64>> {
        view(slf.as_any(), &slf.get().frequency_hz)
    }

    #[getter]
    fn amplitude<'py>(slf: &Bound<'py, Self>) -> Bound<'py, PyArray1<f64>> {
        view(slf.as_any(), &slf.get().amplitude)
    }

    #[getter]
    fn order(&self) -> f64 {
        self.r.order
    }

    #[getter]
    fn excitation(&self) -> &str {
        &self.r.excitation
    }

    #[getter]
    fn excitation_unit(&self) -> &'static str {
        self.r.excitation_kind.unit()
    }

    /// Every load: `(excitation, amplitude unit, phase_deg)`, in order.
    #[getter]
    fn loads(&self) -> Vec<(String, &'static str, f64)> {
        self.r
            .loads
            .iter()
            .map(|l| (l.excitation.clone(), l.kind.unit(), l.phase_deg))
            .collect()
    }

    #[getter]
    fn response_names(&self) -> Vec<String> {
        let labels = self.r.labels();
        response_names(&ResponseId::all(labels), labels)
    }

    /// One response's complex amplitude, `(n_rpm,)`, a new read-only array.
    fn response<'py>(
        &self,
        py: Python<'py>,
        name: &str,
    ) -> ShakeResult<Bound<'py, PyArray1<Complex64>>> {
        let id = self.id(name)?;
        Ok(read_only(PyArray1::from_vec(py, self.r.response(id))))
    }

    /// SI unit of a response's amplitude.
    fn response_unit(&self, name: &str) -> ShakeResult<String> {
        let id = self.id(name)?;
        Ok(id.si_unit(self.r.labels()).to_string())
    }

    /// `(n_rpm, 3)` complex, N: the resultant of the mount and link forces on the body.
    #[getter]
    fn resultant_force<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<Complex64>> {
        read_only(PyArray::from_owned_array(py, self.r.resultant_force()))
    }

    /// `(n_rpm,)` float64, N: `|F_R|` of the resultant force (the core's).
    #[getter]
    fn resultant_force_magnitude<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        read_only(PyArray1::from_vec(py, self.r.resultant_force_magnitude()))
    }

    /// The same analysis solved at exactly `rpm` (an idle speed).
    fn value_at_rpm(&self, py: Python<'_>, rpm: f64) -> ShakeResult<PyOrderResponse> {
        let r = py.detach(|| self.r.value_at_rpm(rpm))?;
        Ok(PyOrderResponse::new(r, &self.model))
    }

    /// The transfer paths of `receiver` through the model's body given by
    /// its FRFs (read and coupled with the GIL released).
    fn paths(&self, py: Python<'_>, receiver: &str) -> ShakeResult<PyPaths> {
        let p =
            py.detach(|| shake_core::analysis::paths::order_paths(&self.model, &self.r, receiver))?;
        Ok(PyPaths::from(p))
    }

    /// The core's table, one column per name of `OrderResponse::COLUMNS`.
    fn table<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let rows: Vec<_> = self.r.rows().collect();
        let columns = PyDict::new(py);
        for name in OrderResponse::COLUMNS {
            let column = match name {
                "rpm" => PyArray1::from_iter(py, rows.iter().map(|r| r.rpm)).into_any(),
                "frequency_hz" => {
                    PyArray1::from_iter(py, rows.iter().map(|r| r.frequency_hz)).into_any()
                }
                "response" => rows
                    .iter()
                    .map(|r| r.response.clone())
                    .collect::<Vec<_>>()
                    .into_pyobject(py)?
                    .into_any(),
                "magnitude" => {
                    PyArray1::from_iter(py, rows.iter().map(|r| r.magnitude())).into_any()
                }
                "phase_deg" => {
                    PyArray1::from_iter(py, rows.iter().map(|r| r.phase_deg())).into_any()
                }
                "unit" => rows
                    .iter()
                    .map(|r| r.unit)
                    .collect::<Vec<_>>()
                    .into_pyobject(py)?
                    .into_any(),
                other => {
                    return Err(pyo3::exceptions::PyRuntimeError::new_err(format!(
                        "order column `{other}` of the core is not mapped in shake._shake.OrderResponse.table"
                    )))
                }
            };
            columns.set_item(name, column)?;
        }
        Ok(columns)
    }
}

/// Transfer paths of a receiver's response, of an order response (against
/// rpm, amplitudes) or of a frequency response (per unit input, with the
/// road's direct path): see `shake.TransferPaths`.
#[pyclass(module = "shake._shake", name = "Paths", frozen)]
pub struct PyPaths {
    rpm: Option<Array1<f64>>,
    frequency_hz: Array1<f64>,
    receiver: String,
    input: Option<String>,
    unit: &'static str,
    paths: Vec<(String, &'static str)>,
    contribution: Array2<Complex64>,
    direct: Array1<Complex64>,
    total: Array1<Complex64>,
    interface_force: Array2<Complex64>,
    blocked_force: Array2<Complex64>,
}

impl From<OrderPaths> for PyPaths {
    fn from(p: OrderPaths) -> Self {
        Self {
            rpm: Some(Array1::from(p.rpm)),
            direct: Array1::zeros(p.frequency_hz.len()),
            frequency_hz: Array1::from(p.frequency_hz),
            receiver: p.receiver,
            input: None,
            unit: p.unit,
            paths: p.paths,
            contribution: p.contribution,
            total: Array1::from(p.total),
            interface_force: p.interface_force,
            blocked_force: p.blocked_force,
        }
    }
}

impl From<FrequencyPaths> for PyPaths {
    fn from(p: FrequencyPaths) -> Self {
        Self {
            rpm: None,
            frequency_hz: Array1::from(p.frequency_hz),
            receiver: p.receiver,
            input: Some(p.input),
            unit: p.unit,
            paths: p.paths,
            contribution: p.contribution,
            direct: Array1::from(p.direct),
            total: Array1::from(p.total),
            interface_force: p.interface_force,
            blocked_force: p.blocked_force,
        }
    }
}

#[pymethods]
impl PyPaths {
    /// Engine speeds (an order response's paths), else `None`.
    #[getter]
    fn rpm<'py>(slf: &Bound<'py, Self>) -> Option<Bound<'py, PyArray1<f64>>> {
        slf.get().rpm.as_ref().map(|r| view(slf.as_any(), r))
    }

    #[getter]
    fn frequency_hz<'py>(slf: &Bound<'py, Self>) -> Bound<'py, PyArray1<f64>> {
        view(slf.as_any(), &slf.get().frequency_hz)
    }

    #[getter]
    fn receiver(&self) -> &str {
        &self.receiver
    }

    /// The input (a frequency response's paths), else `None`.
    #[getter]
    fn input(&self) -> Option<&str> {
        self.input.as_deref()
    }

    /// The unit of the accelerations.
    #[getter]
    fn unit(&self) -> &'static str {
        self.unit
    }

    /// `(connector, direction)` per path.
    #[getter]
    fn paths(&self) -> Vec<(String, &'static str)> {
        self.paths.clone()
    }

    #[getter]
    fn contribution<'py>(slf: &Bound<'py, Self>) -> Bound<'py, PyArray2<Complex64>> {
        view(slf.as_any(), &slf.get().contribution)
    }

    #[getter]
    fn direct<'py>(slf: &Bound<'py, Self>) -> Bound<'py, PyArray1<Complex64>> {
        view(slf.as_any(), &slf.get().direct)
    }

    #[getter]
    fn total<'py>(slf: &Bound<'py, Self>) -> Bound<'py, PyArray1<Complex64>> {
        view(slf.as_any(), &slf.get().total)
    }

    #[getter]
    fn interface_force<'py>(slf: &Bound<'py, Self>) -> Bound<'py, PyArray2<Complex64>> {
        view(slf.as_any(), &slf.get().interface_force)
    }

    #[getter]
    fn blocked_force<'py>(slf: &Bound<'py, Self>) -> Bound<'py, PyArray2<Complex64>> {
        view(slf.as_any(), &slf.get().blocked_force)
    }

    /// Path indices, largest first: at row `at`, or by each path's peak
    /// (the core's ranking).
    #[pyo3(signature = (at = None))]
    fn ranked(&self, at: Option<usize>) -> ShakeResult<Vec<usize>> {
        let n = self.total.len();
        if let Some(i) = at.filter(|&i| i >= n) {
            return Err(shake_core::ArgumentError::new(
                "at",
                format!("row {i} out of range: there are {n}"),
            )
            .into());
        }
        Ok(shake_core::analysis::paths::rank(&self.contribution, at))
    }

    /// `(n, n_paths + 1)` float64, percent: each path's share of the total,
    /// then the direct path's (the core's `share_percent`).
    fn share_percent<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        use shake_core::analysis::paths::share_percent;
        let (n, k) = self.contribution.dim();
        let shares = Array2::from_shape_fn((n, k + 1), |(i, p)| {
            let part = if p < k {
                self.contribution[[i, p]]
            } else {
                self.direct[i]
            };
            share_percent(part, self.total[i])
        });
        read_only(PyArray::from_owned_array(py, shares))
    }
}
