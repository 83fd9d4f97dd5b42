//! Binding of the hydraulic-mount identification (`shake_core::fit`):
//! `fit_hydraulic_mount` and its result `MountFit`. Thin: arguments in,
//! the core's fit out; the public API and its docs are `shake/_fit.py`.

use crate::error::ShakeResult;
use crate::values;
use ndarray::Array2;
use numpy::{Complex64, PyArray1, PyArray2, PyReadonlyArray1};
use pyo3::prelude::*;
use pyo3::types::{IntoPyDict, PyDict};
use shake_core::fit::{self, FitOptions, MeasuredStiffness, MountFit, RubberDamping};
use shake_core::ArgumentError;

/// A fitted lumped hydraulic mount (see `shake.MountFit`). Immutable.
#[pyclass(module = "shake._shake", name = "MountFit", frozen)]
pub struct PyMountFit {
    fit: MountFit,
}

#[pymethods]
impl PyMountFit {
    #[getter]
    fn identified_names(&self) -> Vec<&'static str> {
        self.fit.identified_names().to_vec()
    }
    #[getter]
    fn identified_units(&self) -> Vec<&'static str> {
        self.fit.identified_units().to_vec()
    }
    #[getter]
    fn identified(&self) -> Vec<f64> {
        self.fit.characteristic.to_array().to_vec()
    }
    #[getter]
    fn identified_uncertainty(&self) -> Vec<f64> {
        self.fit.characteristic_uncertainty.to_vec()
    }
    #[getter]
    fn group_names(&self) -> Vec<&'static str> {
        self.fit.group_names().to_vec()
    }
    #[getter]
    fn group_units(&self) -> Vec<&'static str> {
        self.fit.group_units().to_vec()
    }
    #[getter]
    fn groups(&self) -> Vec<f64> {
        self.fit.groups.to_array().to_vec()
    }
    #[getter]
    fn group_uncertainty(&self) -> Vec<f64> {
        self.fit.uncertainty.to_vec()
    }
    #[getter]
    fn chamber_ratio(&self) -> f64 {
        self.fit.chamber_ratio
    }
    #[getter]
    fn hydraulic<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        self.fit.hydraulic.fields().into_py_dict(py)
    }
    #[getter]
    fn rms_storage_percent(&self) -> f64 {
        self.fit.rms_storage_percent
    }
    #[getter]
    fn rms_loss_angle_deg(&self) -> f64 {
        self.fit.rms_loss_angle_deg
    }
    #[getter]
    fn rubber(&self) -> &'static str {
        match self.fit.characteristic.rubber {
            RubberDamping::Viscous => "viscous",
            RubberDamping::LossFactor => "loss_factor",
        }
    }
    #[getter]
    fn residual_correlation(&self) -> f64 {
        self.fit.residual_correlation
    }
    #[getter]
    fn residual_runs_z(&self) -> (f64, f64) {
        (self.fit.residual_runs_z[0], self.fit.residual_runs_z[1])
    }
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.fit.warnings.clone()
    }
    #[getter]
    fn frequency_hz<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.fit.data.frequency_hz)
    }
    #[getter]
    fn stiffness<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<Complex64>> {
        PyArray1::from_slice(py, &self.fit.data.stiffness)
    }
    #[getter]
    fn columns(&self) -> Vec<&'static str> {
        MountFit::COLUMNS.to_vec()
    }
    /// `(n_points, 5)` float64 in `columns` order.
    fn rows<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let rows: Vec<[f64; 5]> = self.fit.rows().collect();
        let a = Array2::from_shape_fn((rows.len(), 5), |(i, j)| rows[i][j]);
        PyArray2::from_owned_array(py, a)
    }
    fn dynamic_stiffness<'py>(
        &self,
        py: Python<'py>,
        frequency_hz: PyReadonlyArray1<'py, f64>,
    ) -> ShakeResult<Bound<'py, PyArray1<Complex64>>> {
        let f = values(&frequency_hz);
        let k = self.fit.dynamic_stiffness(&f)?;
        Ok(PyArray1::from_vec(py, k))
    }
    fn to_yaml(&self, source: &str) -> String {
        self.fit.to_yaml(source)
    }
}

/// Fits the lumped hydraulic mount to `K*(f)` (see `shake.fit_hydraulic_mount`).
#[pyfunction]
#[pyo3(signature = (frequency_hz, stiffness, chamber_ratio, piston_area, track_area, rubber = "viscous"))]
pub fn fit_hydraulic_mount(
    py: Python<'_>,
    frequency_hz: PyReadonlyArray1<'_, f64>,
    stiffness: PyReadonlyArray1<'_, Complex64>,
    chamber_ratio: f64,
    piston_area: f64,
    track_area: f64,
    rubber: &str,
) -> ShakeResult<PyMountFit> {
    let f = values(&frequency_hz);
    let k = values(&stiffness);
    let rubber = match rubber {
        "viscous" => RubberDamping::Viscous,
        "loss_factor" => RubberDamping::LossFactor,
        other => {
            return Err(ArgumentError::new(
                "rubber",
                format!("expected \"viscous\" or \"loss_factor\", got {other:?}"),
            )
            .into())
        }
    };
    let options = FitOptions {
        chamber_ratio,
        piston_area,
        track_area,
        rubber,
    };
    let fit = py.detach(|| {
        let data = MeasuredStiffness::new(f, k)?;
        fit::fit_hydraulic_mount(&data, options)
    })?;
    Ok(PyMountFit { fit })
}

/// The defaults of the fit's options: `(chamber_ratio, piston_area, track_area)`.
#[pyfunction]
pub fn fit_defaults() -> (f64, f64, f64) {
    (
        fit::DEFAULT_CHAMBER_RATIO,
        fit::DEFAULT_PISTON_AREA_M2,
        fit::DEFAULT_TRACK_AREA_M2,
    )
}
