//! Undamped modes of the whole model: the generalised symmetric eigenproblem
//! `K phi = w^2 M phi`, reduced with the Cholesky factor of `M`
//! (`M = L L^T`, `A = L^-1 K L^-T`, `phi = L^-T y`). Shapes are
//! mass-normalised (`phi^T M phi = 1`) and sorted by frequency.

use crate::assembly::assemble;
use crate::model::Model;
use nalgebra::{DMatrix, DVector};
use std::f64::consts::TAU;

/// Undamped natural frequencies (Hz, ascending) and mass-normalised shapes
/// (columns) of `k phi = w^2 m phi`; `m` must be positive definite.
pub fn undamped(m: &DMatrix<f64>, k: &DMatrix<f64>) -> (DVector<f64>, DMatrix<f64>) {
    let l = m
        .clone()
        .cholesky()
        .expect("mass matrix is positive definite")
        .l();
    let l_inv = l
        .clone()
        .try_inverse()
        .expect("Cholesky factor is invertible");
    let a = &l_inv * k * l_inv.transpose();
    let a = (&a + a.transpose()) * 0.5;
    let eig = a.symmetric_eigen();
    let mut order: Vec<usize> = (0..eig.eigenvalues.len()).collect();
    order.sort_by(|&i, &j| eig.eigenvalues[i].total_cmp(&eig.eigenvalues[j]));
    let n = order.len();
    let freq = DVector::from_iterator(
        n,
        order
            .iter()
            .map(|&i| eig.eigenvalues[i].max(0.0).sqrt() / TAU),
    );
    let y = DMatrix::from_columns(
        &order
            .iter()
            .map(|&i| eig.eigenvectors.column(i).into_owned())
            .collect::<Vec<_>>(),
    );
    (freq, l_inv.transpose() * y)
}

impl Model {
    /// Undamped natural frequencies of the whole model, Hz, ascending.
    pub fn natural_frequencies_hz(&self) -> Vec<f64> {
        let s = assemble(self);
        undamped(&s.m, &s.k).0.iter().copied().collect()
    }
}
