//! The solver of a model's frequency response, whichever its body: the
//! assembled system ([`Solver`]: the rigid body, or mounts on the ground),
//! or the powertrain on its mounts coupled to a body given by its FRFs
//! ([`CoupledSolver`], when the model file gives `body.frf`). Both answer
//! with a [`FrequencyResponse`] of the same response names and with peaks
//! refined off the grid, so the analyses above (run, compare, the order
//! response) are written once for both.

use super::peak::{find_peaks, Peak, PeakGrid};
use crate::error::{ArgumentError, Error};
use crate::model::Model;
use crate::response::{FrequencyResponse, Labels, ResponseId};
use crate::solve::{Solver, SweepOptions};
use crate::substructure::CoupledSolver;
use rayon::prelude::*;
use std::ops::ControlFlow;

/// A model's frequency-response solver (module docs).
#[derive(Debug, Clone)]
pub enum ResponseSolver {
    /// The assembled model.
    Assembled(Box<Solver>),
    /// The powertrain coupled to a body given by FRFs.
    Coupled(Box<CoupledSolver>),
}

impl From<Solver> for ResponseSolver {
    fn from(solver: Solver) -> Self {
        Self::Assembled(Box::new(solver))
    }
}

impl ResponseSolver {
    /// The solver of `model`: coupled when its body is given by FRFs (the
    /// file read here, once), else assembled.
    pub fn of(model: &Model) -> Result<Self, Error> {
        Ok(match model.frf_body() {
            Some(_) => Self::Coupled(Box::new(CoupledSolver::new(model)?)),
            None => Self::Assembled(Box::new(Solver::new(model))),
        })
    }

    /// Whether the body is given by FRFs.
    pub fn is_coupled(&self) -> bool {
        matches!(self, Self::Coupled(_))
    }

    /// The labels of this solver's results.
    pub fn labels(&self) -> &Labels {
        match self {
            Self::Assembled(s) => s.outputs().labels(),
            Self::Coupled(c) => c.labels(),
        }
    }

    /// Checks that the road inputs are this solver's (a ride needs them):
    /// an error for a body given by FRFs without its road response
    /// (`body.road`).
    pub fn check_road(&self) -> Result<(), ArgumentError> {
        match self {
            Self::Assembled(_) => Ok(()),
            Self::Coupled(c) => c.check_road(),
        }
    }

    /// This solver with the model's inputs `model_inputs` alone (indices
    /// among the model's wheels, then excitations), in that order.
    pub fn for_model_inputs(&self, model_inputs: &[usize]) -> Result<Self, ArgumentError> {
        Ok(match self {
            Self::Assembled(s) => Self::Assembled(Box::new(s.for_inputs(model_inputs))),
            Self::Coupled(c) => Self::Coupled(Box::new(c.for_model_inputs(model_inputs)?)),
        })
    }

    /// Checks a grid ([`Solver::check_grid`], and within a body's FRFs).
    pub fn check_grid(&self, frequency_hz: &[f64]) -> Result<(), ArgumentError> {
        match self {
            Self::Assembled(s) => s.check_grid(frequency_hz),
            Self::Coupled(c) => c.check_grid(frequency_hz),
        }
    }

    /// The warnings of a grid outside the mounts' data.
    pub fn outside_data(&self, frequency_hz: &[f64]) -> Vec<String> {
        match self {
            Self::Assembled(s) => s.outside_data(frequency_hz),
            Self::Coupled(c) => c.outside_data(frequency_hz),
        }
    }

    /// The response at every frequency of `frequency_hz`.
    pub fn sweep(
        &self,
        frequency_hz: &[f64],
        options: SweepOptions,
    ) -> Result<FrequencyResponse, Error> {
        self.sweep_controlled(frequency_hz, options, &|_| ControlFlow::Continue(()))
    }

    /// As [`ResponseSolver::sweep`], calling `control(n_done)` after each
    /// block of frequencies; `Break` stops with [`Error::Interrupted`].
    pub fn sweep_controlled(
        &self,
        frequency_hz: &[f64],
        options: SweepOptions,
        control: &(dyn Fn(usize) -> ControlFlow<()> + Sync),
    ) -> Result<FrequencyResponse, Error> {
        match self {
            Self::Assembled(s) => {
                s.check_grid(frequency_hz)?;
                let labels = s.outputs().labels().clone();
                let mut r = FrequencyResponse::try_zeros(frequency_hz.to_vec(), labels)?;
                s.sweep_into_controlled(&mut r, options, control)?;
                Ok(r)
            }
            Self::Coupled(c) => c.sweep_controlled(frequency_hz, options, control),
        }
    }

    /// The refined peak of each `(response, input)` of `requests` in
    /// `band`, from this solver's sweep `r` ([`find_peaks`]; a coupled
    /// trial frequency couples the body there).
    pub fn find_peaks(
        &self,
        r: &FrequencyResponse,
        requests: &[(ResponseId, usize)],
        band: (f64, f64),
        options: SweepOptions,
    ) -> Result<Vec<Peak>, Error> {
        let c = match self {
            Self::Assembled(s) => return find_peaks(s, r, requests, band, options),
            Self::Coupled(c) => c,
        };
        if &r.labels != c.labels() {
            return Err(ArgumentError::new(
                "solver",
                "the response is not this solver's: refine with the solver that made the sweep",
            )
            .into());
        }
        let grid = PeakGrid::new(&r.frequency_hz, band)?;
        for &(response, input) in requests {
            c.check_request(response, input)?;
        }
        let one = |&(response, input): &(ResponseId, usize)| -> Result<Peak, Error> {
            let single = c.for_input(input);
            grid.refine(
                |i| r.value(response, i, input).norm(),
                |f| Ok(single.value_at(f, response)?.norm()),
            )
        };
        if options.parallel {
            requests.par_iter().map(one).collect()
        } else {
            requests.iter().map(one).collect()
        }
    }
}
