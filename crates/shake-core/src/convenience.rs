//! Entry points on [`Model`] for the analyses: one call from a model to a
//! result, each a thin wrapper over the layer that does the work. This is
//! the top of the pipeline (model file -> model -> elements -> assembly ->
//! solve -> results -> analyses); nothing in the library imports it.

use crate::analysis::order::{Amplitude, OrderResponse};
use crate::element::hydraulic_mount::axial_dynamic_stiffness;
use crate::error::{ArgumentError, Error, SolveError};
use crate::examples::{example_yaml, unknown_example};
use crate::model::Model;
use crate::modes::{powertrain, vehicle, ModeStiffness, Modes, PowertrainModes, Undamped};
use crate::response::FrequencyResponse;
use crate::solve::{Solver, SweepOptions};
use nalgebra::{DMatrix, Vector3};
use num_complex::Complex64;
use std::f64::consts::TAU;

// ---- Built-in models, solving and sweeping ----

impl Model {
    /// A built-in model by name (see [`crate::EXAMPLES`]);
    /// [`unknown_example`]'s error, listing the names, for any other name.
    pub fn example(name: &str) -> Result<Model, ArgumentError> {
        let text = example_yaml(name).ok_or_else(|| unknown_example(name))?;
        Ok(Model::from_yaml_str(text).expect("built-in models are valid"))
    }

    /// Assembles and returns this model's [`Solver`].
    pub fn solver(&self) -> Solver {
        Solver::new(self)
    }

    /// The frequency response at `frequency_hz` (assembles, or couples a
    /// body given by FRFs, [`crate::ResponseSolver::of`]; then sweeps in
    /// parallel; the result is allocated fallibly).
    pub fn frequency_response(&self, frequency_hz: &[f64]) -> Result<FrequencyResponse, Error> {
        crate::ResponseSolver::of(self)?.sweep(frequency_hz, SweepOptions::default())
    }

    /// The response to engine order `order` over the engine speeds `rpm`
    /// (`f = order rpm / 60`), the excitation's amplitude constant or from a
    /// table against rpm (N m or N). `excitation`: one of the model's;
    /// `None` for its only one, or, when it has none, a unit torque about
    /// the crank axis named [`crate::DEFAULT_EXCITATION`] (see
    /// [`crate::analysis::order`]).
    pub fn order_response(
        &self,
        rpm: &[f64],
        order: f64,
        amplitude: &Amplitude,
        excitation: Option<&str>,
    ) -> Result<OrderResponse, Error> {
        crate::analysis::order::order_response(self, rpm, order, amplitude, excitation)
    }
}

// ---- Modes, the powertrain mounting system, hydraulic-mount stiffness ----

impl Model {
    /// Undamped natural frequencies of the whole model, Hz, ascending (0 for
    /// a rigid-body mode).
    pub fn natural_frequencies_hz(&self) -> Result<Vec<f64>, SolveError> {
        vehicle::natural_frequencies_hz(self)
    }

    /// Undamped modes of the whole model: frequencies, mass-normalised
    /// shapes and which are rigid-body modes (no stiffness along the shape,
    /// judged on the stiffness matrix, not on a small frequency).
    pub fn undamped_modes(&self) -> Result<Undamped, SolveError> {
        vehicle::undamped_modes(self)
    }

    /// Undamped and damped modes of the whole model with energy
    /// distributions and plain names.
    pub fn modes(&self) -> Result<Modes, SolveError> {
        vehicle::vehicle_modes(self)
    }

    /// As [`Model::modes`], with the stiffness of frequency-dependent mounts
    /// static, at a reference frequency or consistent (each mode at its own
    /// frequency; [`crate::modes::stiffness`]).
    pub fn modes_with(&self, stiffness: ModeStiffness) -> Result<Modes, Error> {
        vehicle::vehicle_modes_with(self, stiffness)
    }

    /// As [`Model::powertrain_modes`], with the mount stiffness static, at a
    /// reference frequency or consistent ([`crate::modes::stiffness`]).
    pub fn powertrain_modes_with(
        &self,
        stiffness: ModeStiffness,
    ) -> Result<PowertrainModes, Error> {
        powertrain::powertrain_modes_with(self, stiffness)
    }

    /// The torque roll axis: unit vector along `I^-1 e`, pointing along the crank axis `e`.
    pub fn torque_roll_axis(&self) -> Vector3<f64> {
        powertrain::torque_roll_axis(self.powertrain())
    }

    /// The 6 x 6 mount stiffness seen by the powertrain with the body held
    /// fixed, fluid DOFs condensed at `at_hz` (`None`: static, `w -> 0`);
    /// at a frequency, the real (storage) part of the condensed dynamic stiffness.
    pub fn powertrain_mount_stiffness(
        &self,
        at_hz: Option<f64>,
    ) -> Result<DMatrix<f64>, ArgumentError> {
        powertrain::mount_stiffness(self, at_hz)
    }

    /// Modes of the powertrain on its mounts, body held fixed, mount
    /// stiffness static (`at_hz = None`) or at a reference frequency. An
    /// `at_hz` at which the condensed stiffness is negative along some
    /// direction is an argument error.
    pub fn powertrain_modes(&self, at_hz: Option<f64>) -> Result<PowertrainModes, Error> {
        powertrain::powertrain_modes(self, at_hz)
    }

    /// Axial dynamic stiffness (N/m, complex) of the hydraulic mount `name`,
    /// body held fixed, at each of `frequency_hz` (finite, >= 0 Hz).
    pub fn hydraulic_mount_stiffness(
        &self,
        name: &str,
        frequency_hz: &[f64],
    ) -> Result<Vec<Complex64>, ArgumentError> {
        crate::frequency::check_frequencies(frequency_hz)?;
        let names = || {
            let names: Vec<_> = self
                .mounts()
                .iter()
                .filter(|m| m.is_hydraulic())
                .map(|m| m.name.as_str())
                .collect();
            ArgumentError::new(
                "mount",
                format!("no hydraulic mount named `{name}`; hydraulic mounts: {names:?}"),
            )
        };
        let mount = self
            .mounts()
            .iter()
            .find(|m| m.name == name && m.is_hydraulic())
            .ok_or_else(names)?;
        let Some(h) = &mount.hydraulic else {
            // A measured hydraulic mount: its table along w.
            let k = mount.complex_stiffness[2]
                .as_ref()
                .expect("a measured hydraulic mount has its table");
            if let Some(t) = k.table() {
                for &f in frequency_hz {
                    if !t.covers(f) {
                        let (lo, hi) = t.range_hz();
                        return Err(ArgumentError::new(
                            "frequency_hz",
                            format!(
                                "{f} Hz is outside the range {lo} to {hi} Hz of the measured \
                                 table of {} (add `extrapolate: hold` to hold its end values)",
                                t.label
                            ),
                        ));
                    }
                }
            }
            return Ok(frequency_hz.iter().map(|&f| k.at(f)).collect());
        };
        frequency_hz
            .iter()
            .map(|&f| {
                let k = axial_dynamic_stiffness(mount, h, TAU * f);
                if k.re.is_finite() && k.im.is_finite() {
                    Ok(k)
                } else {
                    Err(ArgumentError::new(
                        "frequency_hz",
                        format!(
                            "{f} Hz is the undamped resonance of mount `{name}`'s fluid column: \
                             its dynamic stiffness is unbounded there"
                        ),
                    ))
                }
            })
            .collect()
    }
}
