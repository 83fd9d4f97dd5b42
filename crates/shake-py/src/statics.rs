//! `shake._shake.StaticResponse` and `Model.static`: the core's static
//! equilibrium ([`shake_core::statics`]), converted. Arrays are read-only
//! numpy views with fixed axes (cases, mounts in model order, u v w).

use crate::error::ShakeResult;
use crate::view;
use ndarray::{Array2, Array3};
use numpy::{PyArray2, PyArray3};
use pyo3::prelude::*;
use shake_core::statics::{cases, static_response, Field, StaticResponse, Support};
use shake_core::Model;

/// The static equilibrium of load cases (see `shake.StaticResponse`).
#[pyclass(module = "shake._shake", name = "StaticResponse", frozen)]
pub struct PyStaticResponse {
    cases: Vec<String>,
    mount_names: Vec<String>,
    dof_names: Vec<String>,
    full_vehicle: bool,
    residual: f64,
    displacement: Array2<f64>,
    powertrain_displacement: Array2<f64>,
    mount_deflection: Array3<f64>,
    mount_load: Array3<f64>,
    mount_moment: Array3<f64>,
    mount_rate: Array3<f64>,
    mount_clearance: Array3<f64>,
    resultant_force: Array2<f64>,
    newton_steps: usize,
    warnings: Vec<String>,
}

impl From<StaticResponse> for PyStaticResponse {
    fn from(r: StaticResponse) -> Self {
        Self {
            full_vehicle: r.support == Support::FullVehicle,
            cases: r.cases,
            mount_names: r.mount_names,
            dof_names: r.dof_names,
            residual: r.residual,
            displacement: r.displacement,
            powertrain_displacement: r.powertrain_displacement,
            mount_deflection: r.mount_deflection,
            mount_load: r.mount_load,
            mount_moment: r.mount_moment,
            mount_rate: r.mount_rate,
            mount_clearance: r.mount_clearance,
            resultant_force: r.resultant_force,
            newton_steps: r.iterations,
            warnings: r.warnings,
        }
    }
}

/// `model.static_response(...)`: the core's cases (the field: gravity,
/// `acceleration` in m/s^2, or none; `torques` about the crank axis, N m;
/// the model's load cases `named`), solved with the GIL released.
pub fn solve(
    py: Python<'_>,
    model: &Model,
    gravity: bool,
    acceleration: Option<[f64; 3]>,
    torques: Vec<f64>,
    named: Vec<String>,
    full_vehicle: bool,
) -> ShakeResult<PyStaticResponse> {
    let field = match (acceleration, gravity) {
        (Some(a), _) => Field::Acceleration(a),
        (None, true) => Field::Gravity,
        (None, false) => Field::None,
    };
    let named: Vec<&str> = named.iter().map(String::as_str).collect();
    let cases = cases(model, field, &torques, &named).map_err(shake_core::Error::from)?;
    let support = if full_vehicle {
        Support::FullVehicle
    } else {
        Support::BodyHeld
    };
    let r = py.detach(|| static_response(model, &cases, support))?;
    Ok(PyStaticResponse::from(r))
}

#[pymethods]
impl PyStaticResponse {
    #[getter]
    fn cases(&self) -> Vec<String> {
        self.cases.clone()
    }
    #[getter]
    fn mount_names(&self) -> Vec<String> {
        self.mount_names.clone()
    }
    #[getter]
    fn dof_names(&self) -> Vec<String> {
        self.dof_names.clone()
    }
    #[getter]
    fn full_vehicle(&self) -> bool {
        self.full_vehicle
    }
    #[getter]
    fn residual(&self) -> f64 {
        self.residual
    }
    #[getter]
    fn displacement<'py>(slf: &Bound<'py, Self>) -> Bound<'py, PyArray2<f64>> {
        view(slf.as_any(), &slf.get().displacement)
    }
    #[getter]
    fn powertrain_displacement<'py>(slf: &Bound<'py, Self>) -> Bound<'py, PyArray2<f64>> {
        view(slf.as_any(), &slf.get().powertrain_displacement)
    }
    #[getter]
    fn mount_deflection<'py>(slf: &Bound<'py, Self>) -> Bound<'py, PyArray3<f64>> {
        view(slf.as_any(), &slf.get().mount_deflection)
    }
    #[getter]
    fn mount_load<'py>(slf: &Bound<'py, Self>) -> Bound<'py, PyArray3<f64>> {
        view(slf.as_any(), &slf.get().mount_load)
    }
    #[getter]
    fn mount_moment<'py>(slf: &Bound<'py, Self>) -> Bound<'py, PyArray3<f64>> {
        view(slf.as_any(), &slf.get().mount_moment)
    }
    #[getter]
    fn mount_rate<'py>(slf: &Bound<'py, Self>) -> Bound<'py, PyArray3<f64>> {
        view(slf.as_any(), &slf.get().mount_rate)
    }
    #[getter]
    fn mount_clearance<'py>(slf: &Bound<'py, Self>) -> Bound<'py, PyArray3<f64>> {
        view(slf.as_any(), &slf.get().mount_clearance)
    }
    #[getter]
    fn newton_steps(&self) -> usize {
        self.newton_steps
    }
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.warnings.clone()
    }
    #[getter]
    fn resultant_force<'py>(slf: &Bound<'py, Self>) -> Bound<'py, PyArray2<f64>> {
        view(slf.as_any(), &slf.get().resultant_force)
    }
}
