//! Entry points on [`Model`] for the analyses: one call from a model to a
//! result, each a thin wrapper over the layer that does the work. This is
//! the top of the pipeline (model file -> model -> elements -> assembly ->
//! solve -> results -> analyses); nothing in the library imports it.

use crate::error::{ArgumentError, Error};
use crate::examples::{example_yaml, unknown_example};
use crate::model::Model;
use crate::response::FrequencyResponse;
use crate::solve::{Solver, SweepOptions};

// ---- Built-in models, solving and sweeping (core-solve) ----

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

    /// The frequency response at `frequency_hz` (assembles, then sweeps in
    /// parallel; the result is allocated fallibly).
    pub fn frequency_response(&self, frequency_hz: &[f64]) -> Result<FrequencyResponse, Error> {
        self.solver().sweep(frequency_hz, SweepOptions::default())
    }
}
