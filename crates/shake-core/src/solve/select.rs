//! A solver restricted to some of its inputs: the same `D(w)`, condensation
//! and output maps, with the right-hand sides of those inputs alone, so a
//! sweep pays for their columns only (the order analysis solves its
//! excitations).

use super::Solver;

impl Solver {
    /// This solver with input `input` alone (its right-hand side and its
    /// label): results have one input.
    ///
    /// # Panics
    /// If `input` is not below the number of inputs.
    pub fn for_input(&self, input: usize) -> Solver {
        self.for_inputs(&[input])
    }

    /// This solver with the inputs `inputs` alone, in that order (their
    /// right-hand sides and labels).
    ///
    /// # Panics
    /// If an input is not below the number of inputs.
    pub fn for_inputs(&self, inputs: &[usize]) -> Solver {
        for &input in inputs {
            assert!(input < self.n_in, "input {input} of {}", self.n_in);
        }
        let cols = |a: &[f64]| -> Vec<f64> {
            inputs
                .iter()
                .flat_map(|&i| a[i * self.n..(i + 1) * self.n].iter().copied())
                .collect()
        };
        Solver {
            n_in: inputs.len(),
            ku: cols(&self.ku),
            cu: cols(&self.cu),
            outputs: self.outputs.for_inputs(inputs),
            ..self.clone()
        }
    }
}
