//! Bindings of shake-core's ride analysis ([`shake_core::ride`]): roads,
//! weightings, the spectral ride and the time history. Thin and
//! mechanical, as the rest of the module: speeds arrive in km/h and are
//! converted by the core's one conversion; the work runs with the GIL
//! released (the FRF sweep through [`crate::sweep`], so Ctrl-C stops it);
//! errors go through the one mapping in [`crate::error`].

use crate::error::{ShakeError, ShakeResult};
use crate::{response_names, sweep_options, values, view, PyModel};
use ndarray::{Array1, Array2};
use numpy::{Complex64, PyArray1, PyArray2, PyArray3, PyReadonlyArray1};
use pyo3::prelude::*;
use pyo3::types::{IntoPyDict, PyDict};
use shake_core::ride::{
    comfort_reaction, speed_m_s_from_kmh, Coherence, RideMetrics, RideResponse, Road, TimeHistory,
    Weighting,
};
use shake_core::{ArgumentError, ResponseId};

/// Frequencies for a weighting or PSD: finite and >= 0, Hz.
fn check_hz(argument: &str, f: &[f64]) -> Result<(), ArgumentError> {
    match f.iter().position(|v| !(v.is_finite() && *v >= 0.0)) {
        Some(i) => Err(ArgumentError::new(
            argument,
            format!("entry {i} is {}: must be finite and >= 0", f[i]),
        )),
        None => Ok(()),
    }
}

/// `speed_kmh` in m/s by the core's conversion, checked: errors name
/// `speed_kmh`, the argument the caller gave.
fn speed_m_s(speed_kmh: f64) -> Result<f64, ArgumentError> {
    if !(speed_kmh.is_finite() && speed_kmh > 0.0) {
        return Err(ArgumentError::new(
            "speed_kmh",
            format!("must be finite and > 0 km/h, got {speed_kmh}"),
        ));
    }
    let v = speed_m_s_from_kmh(speed_kmh);
    shake_core::ride::check_speed(v)
        .map_err(|e| ArgumentError::new("speed_kmh", format!("{speed_kmh} km/h: {}", e.message)))?;
    Ok(v)
}

// --- Road ----------------------------------------------------------------------

/// A road (see `shake.Road`).
#[pyclass(module = "shake._shake", name = "Road", frozen)]
#[derive(Clone)]
pub struct PyRoad {
    road: Road,
}

#[pymethods]
impl PyRoad {
    /// ISO 8608 class `class_` ("A".."H").
    #[staticmethod]
    fn iso8608(class_: &str) -> ShakeResult<Self> {
        Ok(Self {
            road: Road::iso8608(class_)?,
        })
    }

    /// Power law `Gd(n) = gd_n0 (n / 0.1)^-w`, m^3.
    #[staticmethod]
    fn power_law(gd_n0: f64, w: f64) -> ShakeResult<Self> {
        Ok(Self {
            road: Road::power_law(gd_n0, w)?,
        })
    }

    /// Table of `Gd` (m^3) at wavenumbers `n` (cycles/m).
    #[staticmethod]
    fn table(n: PyReadonlyArray1<'_, f64>, gd: PyReadonlyArray1<'_, f64>) -> ShakeResult<Self> {
        Ok(Self {
            road: Road::table(&values(&n), &values(&gd))?,
        })
    }

    /// Measured profile, m.
    #[staticmethod]
    fn profile(
        distance: PyReadonlyArray1<'_, f64>,
        left: PyReadonlyArray1<'_, f64>,
        right: PyReadonlyArray1<'_, f64>,
    ) -> ShakeResult<Self> {
        Ok(Self {
            road: Road::profile(&values(&distance), &values(&left), &values(&right))?,
        })
    }

    /// This road with (or without) its PSD extended beyond its band.
    fn extrapolate(&self, on: bool) -> Self {
        Self {
            road: self.road.clone().extrapolate(on),
        }
    }

    /// Whether the PSD is extended beyond its band.
    #[getter]
    fn extrapolates(&self) -> bool {
        self.road.extrapolates()
    }

    /// The ISO 8608 class, or None.
    #[getter]
    fn class_(&self) -> Option<&'static str> {
        self.road.class()
    }

    /// Whether the road is a measured profile.
    #[getter]
    fn is_profile(&self) -> bool {
        self.road.is_profile()
    }

    /// The wavenumber band of the PSD, cycles/m, or None for a profile.
    #[getter]
    fn band_cycles_per_m(&self) -> Option<(f64, f64)> {
        self.road.band_cycles_per_m()
    }

    /// One line describing the road.
    #[getter]
    fn description(&self) -> String {
        self.road.describe()
    }

    /// `Gd(n)`, m^3, at each wavenumber (cycles/m).
    fn spatial_psd<'py>(
        &self,
        py: Python<'py>,
        n: PyReadonlyArray1<'py, f64>,
    ) -> ShakeResult<Bound<'py, PyArray1<f64>>> {
        let n = values(&n);
        let g = n
            .iter()
            .map(|&n| self.road.spatial_psd(n))
            .collect::<Result<Vec<f64>, _>>()?;
        Ok(PyArray1::from_vec(py, g))
    }

    /// `G(f) = Gd(f / v) / v`, m^2/Hz, at each frequency (Hz), at `speed_kmh`.
    fn temporal_psd<'py>(
        &self,
        py: Python<'py>,
        frequency_hz: PyReadonlyArray1<'py, f64>,
        speed_kmh: f64,
    ) -> ShakeResult<Bound<'py, PyArray1<f64>>> {
        let f = values(&frequency_hz);
        let v = speed_m_s(speed_kmh)?;
        let g = f
            .iter()
            .map(|&f| self.road.temporal_psd(f, v))
            .collect::<Result<Vec<f64>, _>>()?;
        Ok(PyArray1::from_vec(py, g))
    }

    fn __eq__(&self, other: &Self) -> bool {
        self.road == other.road
    }
}

// --- functions -----------------------------------------------------------------

/// The complex weighting `W(j 2 pi f)` at each frequency (Hz).
#[pyfunction]
pub(crate) fn weighting<'py>(
    py: Python<'py>,
    name: &str,
    frequency_hz: PyReadonlyArray1<'py, f64>,
) -> ShakeResult<Bound<'py, PyArray1<Complex64>>> {
    let w = Weighting::parse(name)?;
    let f = values(&frequency_hz);
    check_hz("frequency_hz", &f)?;
    Ok(PyArray1::from_iter(py, f.iter().map(|&f| w.response(f))))
}

/// Names of the weightings.
#[pyfunction]
pub(crate) fn weighting_names() -> Vec<&'static str> {
    Weighting::ALL.iter().map(|w| w.name()).collect()
}

/// Names of the coherences.
#[pyfunction]
pub(crate) fn coherence_names() -> Vec<&'static str> {
    Coherence::ALL.iter().map(|c| c.name()).collect()
}

/// ISO 2631-1 Annex C's reaction to a weighted RMS acceleration (m/s^2).
#[pyfunction(name = "comfort_reaction")]
pub(crate) fn comfort(a_w: f64) -> &'static str {
    comfort_reaction(a_w)
}

/// The core's conversion km/h -> m/s.
#[pyfunction(name = "speed_m_s_from_kmh")]
pub(crate) fn speed(kmh: f64) -> f64 {
    speed_m_s_from_kmh(kmh)
}

// --- RideResponse --------------------------------------------------------------

/// The ride of a model on a road at one speed (see `shake.RideResponse`).
#[pyclass(module = "shake._shake", name = "RideResponse", frozen)]
pub struct PyRideResponse {
    r: RideResponse,
    frequency_hz: Array1<f64>,
    seat_track_psd: Array2<f64>,
}

impl PyRideResponse {
    fn id(&self, response: &str) -> Result<ResponseId, ArgumentError> {
        ResponseId::parse(response, self.r.labels())
    }
}

#[pymethods]
impl PyRideResponse {
    /// `(n_freq,)` float64, Hz.
    #[getter]
    fn frequency_hz<'py>(slf: &Bound<'py, Self>) -> Bound<'py, PyArray1<f64>> {
        view(slf.as_any(), &slf.get().frequency_hz)
    }

    /// Speed, m/s.
    #[getter]
    fn speed_m_s(&self) -> f64 {
        self.r.speed_m_s
    }

    /// `(n_freq, n_wheels, n_wheels)` complex128, m^2/Hz.
    #[getter]
    fn input_psd<'py>(slf: &Bound<'py, Self>) -> Bound<'py, PyArray3<Complex64>> {
        view(slf.as_any(), &slf.get().r.input_psd)
    }

    /// `(n_freq, n_seat_tracks)` float64, (m/s^2)^2/Hz.
    #[getter]
    fn seat_track_psd<'py>(slf: &Bound<'py, Self>) -> Bound<'py, PyArray2<f64>> {
        view(slf.as_any(), &slf.get().seat_track_psd)
    }

    /// Names of the road inputs (wheels), axes 1 and 2 of `input_psd`.
    #[getter]
    fn input_names(&self) -> Vec<String> {
        self.r.wheels.clone()
    }

    /// Seat-track names.
    #[getter]
    fn seat_track_names(&self) -> Vec<String> {
        self.r.labels().seat_tracks.clone()
    }

    /// Every response name, seat tracks first (the order of `ride_psd.csv`).
    #[getter]
    fn response_names(&self) -> Vec<String> {
        response_names(&self.r.psd_order(), self.r.labels())
    }

    /// The road's description.
    #[getter]
    fn road(&self) -> String {
        self.r.road.describe()
    }

    /// The coherence's name.
    #[getter]
    fn coherence(&self) -> &'static str {
        self.r.coherence.name()
    }

    /// PSD of a response, `(n_freq,)` float64, (unit)^2/Hz.
    fn psd<'py>(&self, py: Python<'py>, response: &str) -> ShakeResult<Bound<'py, PyArray1<f64>>> {
        let id = self.id(response)?;
        Ok(PyArray1::from_vec(py, self.r.psd(id)?))
    }

    /// Unit of `psd(response)`.
    fn psd_unit(&self, response: &str) -> ShakeResult<String> {
        Ok(self.r.psd_unit(self.id(response)?))
    }

    /// Unit of `rms(response)`.
    fn rms_unit(&self, response: &str) -> ShakeResult<String> {
        Ok(self.r.rms_unit(self.id(response)?))
    }

    /// RMS over the grid (trapezoidal rule).
    fn rms(&self, response: &str) -> ShakeResult<f64> {
        Ok(self.r.rms(self.id(response)?)?)
    }

    /// Weighted RMS over the grid.
    #[pyo3(signature = (response, weighting = "Wk"))]
    fn weighted_rms(&self, response: &str, weighting: &str) -> ShakeResult<f64> {
        let w = Weighting::parse(weighting)?;
        Ok(self.r.weighted_rms(self.id(response)?, w)?)
    }

    /// Annex C reaction to the Wk-weighted RMS.
    fn comfort(&self, response: &str) -> ShakeResult<&'static str> {
        Ok(self.r.comfort(self.id(response)?)?)
    }

    /// Which part of the weighting's band the grid covers, as a dict.
    #[pyo3(signature = (weighting = "Wk"))]
    fn band_coverage<'py>(&self, py: Python<'py>, weighting: &str) -> PyResult<Bound<'py, PyDict>> {
        let w = Weighting::parse(weighting).map_err(ShakeError::from)?;
        let c = self.r.band_coverage(w);
        let d = PyDict::new(py);
        d.set_item("weighting", c.weighting.name())?;
        d.set_item("band_hz", c.band_hz)?;
        d.set_item("grid_hz", c.grid_hz)?;
        d.set_item("covered_hz", c.covered_hz)?;
        d.set_item("complete", c.is_complete())?;
        d.set_item("note", c.describe())?;
        Ok(d)
    }

    /// `(names, psd)`: every response's PSD, `(n_freq, n_responses)`, in
    /// `response_names` order, for `to_pandas`.
    fn psd_table<'py>(
        &self,
        py: Python<'py>,
    ) -> ShakeResult<(Vec<String>, Bound<'py, PyArray2<f64>>)> {
        let ids = self.r.psd_order();
        let nf = self.frequency_hz.len();
        let mut table = Array2::zeros((nf, ids.len()));
        for (j, &id) in ids.iter().enumerate() {
            let p = self.r.psd(id)?;
            table.column_mut(j).assign(&Array1::from(p));
        }
        let names = response_names(&ids, self.r.labels());
        Ok((names, PyArray2::from_owned_array(py, table)))
    }
}

/// The ride of `model` on `road` at `speed_kmh` over `frequency_hz`.
#[pyfunction]
#[pyo3(signature = (model, road, speed_kmh, frequency_hz, coherence = "isotropic", parallel = true))]
pub(crate) fn ride(
    py: Python<'_>,
    model: &PyModel,
    road: &PyRoad,
    speed_kmh: f64,
    frequency_hz: PyReadonlyArray1<'_, f64>,
    coherence: &str,
    parallel: bool,
) -> PyResult<PyRideResponse> {
    let f = values(&frequency_hz);
    let coherence = Coherence::parse(coherence).map_err(ShakeError::from)?;
    let v = speed_m_s(speed_kmh).map_err(ShakeError::from)?;
    let layout = model.model.wheel_layout();
    let solver = py
        .detach(|| model.responses(true))
        .map_err(ShakeError::from)?;
    // One interruptible call (Ctrl-C stops it in the sweep and in the
    // ride's own loops): memory reserved first (too many frequencies is a
    // MemoryError before any work), the grid and road checked before the
    // sweep, then the sweep and the ride.
    let (r, seat_track_psd) = crate::sweep::interruptible(py, |control| {
        use shake_core::ride::spectral;
        solver.check_road()?;
        let labels = solver.labels();
        shake_core::memory::probe(
            spectral::ride_peak_bytes(labels, layout.n_wheels(), f.len()),
            shake_core::error::OOM_FREQUENCIES,
        )?;
        spectral::check_ride_grid(&f)?;
        spectral::check_road_band(&road.road, v, &f)?;
        solver.check_grid(&f)?;
        let frf = solver.sweep_controlled(&f, sweep_options(parallel), control)?;
        let r = RideResponse::new_controlled(frf, &layout, &road.road, v, coherence, control)?;
        let p = r.seat_track_psd();
        Ok((r, p))
    })?;
    Ok(PyRideResponse {
        frequency_hz: Array1::from(r.frequency_hz.clone()),
        r,
        seat_track_psd,
    })
}

// --- TimeHistory ---------------------------------------------------------------

/// A ride time history (see `shake.TimeHistory`).
#[pyclass(module = "shake._shake", name = "TimeHistory", frozen)]
pub struct PyTimeHistory {
    h: TimeHistory,
    time_s: Array1<f64>,
}

impl PyTimeHistory {
    fn id(&self, response: &str) -> Result<ResponseId, ArgumentError> {
        ResponseId::parse(response, self.h.labels())
    }
}

fn metrics_dict<'py>(py: Python<'py>, m: &RideMetrics) -> PyResult<Bound<'py, PyDict>> {
    [
        ("rms", m.rms),
        ("weighted_rms", m.weighted_rms),
        ("mtvv", m.mtvv),
        ("vdv", m.vdv),
        ("crest_factor", m.crest_factor),
    ]
    .into_py_dict(py)
}

#[pymethods]
impl PyTimeHistory {
    /// `(n_samples,)` float64, s.
    #[getter]
    fn time_s<'py>(slf: &Bound<'py, Self>) -> Bound<'py, PyArray1<f64>> {
        view(slf.as_any(), &slf.get().time_s)
    }

    /// Sample spacing, s.
    #[getter]
    fn dt_s(&self) -> f64 {
        self.h.dt_s
    }

    /// Speed, m/s.
    #[getter]
    fn speed_m_s(&self) -> f64 {
        self.h.speed_m_s
    }

    /// Seed of a random road; None for a measured profile.
    #[getter]
    fn seed(&self) -> Option<u64> {
        self.h.seed
    }

    /// Every response name.
    #[getter]
    fn response_names(&self) -> Vec<String> {
        response_names(&self.h.response_ids(), self.h.labels())
    }

    /// One response's history, `(n_samples,)` float64.
    fn response<'py>(&self, py: Python<'py>, name: &str) -> ShakeResult<Bound<'py, PyArray1<f64>>> {
        let id = self.id(name)?;
        Ok(PyArray1::from_vec(py, self.h.response(id)?))
    }

    /// One response's weighted history, `(n_samples,)` float64.
    #[pyo3(signature = (name, weighting = "Wk"))]
    fn weighted<'py>(
        &self,
        py: Python<'py>,
        name: &str,
        weighting: &str,
    ) -> ShakeResult<Bound<'py, PyArray1<f64>>> {
        let w = Weighting::parse(weighting)?;
        let id = self.id(name)?;
        Ok(PyArray1::from_vec(py, self.h.weighted(id, w)?))
    }

    /// Metrics of one response as a dict.
    #[pyo3(signature = (name, weighting = "Wk"))]
    fn metrics<'py>(
        &self,
        py: Python<'py>,
        name: &str,
        weighting: &str,
    ) -> PyResult<Bound<'py, PyDict>> {
        let w = Weighting::parse(weighting).map_err(ShakeError::from)?;
        let id = self.id(name).map_err(ShakeError::from)?;
        let m = self.h.metrics_weighted(id, w).map_err(ShakeError::from)?;
        metrics_dict(py, &m)
    }
}

/// The time history of `model` on `road` at `speed_kmh`, with the GIL released.
#[pyfunction]
#[pyo3(signature = (model, road, speed_kmh, duration_s, dt_s, seed = 0, coherence = "isotropic"))]
#[allow(clippy::too_many_arguments)] // the Python signature, one argument each
pub(crate) fn ride_time_history(
    py: Python<'_>,
    model: &PyModel,
    road: &PyRoad,
    speed_kmh: f64,
    duration_s: f64,
    dt_s: f64,
    seed: u64,
    coherence: &str,
) -> PyResult<PyTimeHistory> {
    let coherence = Coherence::parse(coherence).map_err(ShakeError::from)?;
    let v = speed_m_s(speed_kmh).map_err(ShakeError::from)?;
    let run = shake_core::ride::time::Run {
        road: &road.road,
        speed_m_s: v,
        duration_s,
        dt_s,
        seed,
        coherence,
    };
    // Ctrl-C stops the solves between blocks (KeyboardInterrupt).
    let h = crate::sweep::interruptible(py, |control| {
        model.model.ride_time_history_controlled(&run, control)
    })?;
    Ok(PyTimeHistory {
        time_s: Array1::from(h.time_s.clone()),
        h,
    })
}
