//! Assembly of the real system matrices from element contributions:
//!
//! ```text
//! M qddot + C qdot + K q = K_u z_h + C_u zdot_h,
//! K = sum B^T k B,  C = sum B^T c B,  M = sum B^T m B,
//! K_u = -sum B^T k G,  C_u = -sum B^T c G.
//! ```
//!
//! The assembler sees only [`Contribution`]s, never element types.
//! Invariants: `M`, `C`, `K` are symmetric; `M` is positive definite and `K`
//! positive semi-definite (definite when every part has a path to ground).

use crate::element::{self, Contribution};
use crate::model::Model;
use nalgebra::DMatrix;

/// The real matrices of the model, n_dof x n_dof and n_dof x n_inputs.
#[derive(Debug, Clone, PartialEq)]
pub struct SystemMatrices {
    /// Mass, kg (kg m^2 for rotations).
    pub m: DMatrix<f64>,
    /// Damping, N s/m.
    pub c: DMatrix<f64>,
    /// Stiffness, N/m.
    pub k: DMatrix<f64>,
    /// Road-displacement input, N/m.
    pub ku: DMatrix<f64>,
    /// Road-velocity input, N s/m.
    pub cu: DMatrix<f64>,
}

impl SystemMatrices {
    /// All zero, for `n` DOFs and `n_in` inputs.
    pub fn zeros(n: usize, n_in: usize) -> Self {
        Self {
            m: DMatrix::zeros(n, n),
            c: DMatrix::zeros(n, n),
            k: DMatrix::zeros(n, n),
            ku: DMatrix::zeros(n, n_in),
            cu: DMatrix::zeros(n, n_in),
        }
    }

    /// Adds one contribution.
    pub fn add(&mut self, c: &Contribution) {
        let bt = c.b.transpose();
        self.k += &bt * &c.stiffness * &c.b;
        self.c += &bt * &c.damping * &c.b;
        self.m += &bt * &c.mass * &c.b;
        self.ku -= &bt * &c.stiffness * &c.g;
        self.cu -= &bt * &c.damping * &c.g;
    }
}

/// Assembles `model`'s matrices.
pub fn assemble(model: &Model) -> SystemMatrices {
    let mut s = SystemMatrices::zeros(model.dofs().len(), model.wheels().len());
    for c in element::contributions(model) {
        s.add(&c);
    }
    s
}
