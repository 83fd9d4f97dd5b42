//! Which modes an excitation drives: its modal participation.
//!
//! With mass-normalised undamped shapes `phi_j` (`Phi^T M Phi = I`,
//! `Phi^T K Phi = diag(w_j^2)`), a unit excitation's generalized force `f`
//! (its column of `F_u`) has the modal force `g_j = phi_j . f` on mode `j`,
//! and its static work splits exactly over the modes:
//!
//! ```text
//! f . K^-1 f = sum_j g_j^2 / w_j^2,     share_j = 100 (g_j^2 / w_j^2) / (f . K^-1 f)  (%),
//! ```
//!
//! so the shares sum to 100: how much of what the excitation does at low
//! frequency each mode carries (near a mode's frequency, that mode
//! dominates in proportion to `g_j^2`). A model without excitations is read
//! under the order analysis's unit crank torque
//! ([`crate::analysis::DEFAULT_EXCITATION`]). A rigid-body mode (`w_j = 0`)
//! that the excitation drives makes the static work infinite: its share is
//! infinite and the others' NaN.

use super::Modes;
use crate::analysis::order::crank_torque_model;
use crate::error::Error;
use crate::model::Model;
use std::f64::consts::TAU;

/// One excitation's participation in each mode.
#[derive(Debug, Clone, PartialEq)]
pub struct Participation {
    /// The excitation's name.
    pub excitation: String,
    /// `g_j = phi_j . f`, per mode, N or N m per unit excitation over
    /// `sqrt(kg)` (mass-normalised shapes).
    pub modal_force: Vec<f64>,
    /// Each mode's share of the static work, percent (sums to 100).
    pub share_percent: Vec<f64>,
}

/// The participation of each of `model`'s excitations (or the unit crank
/// torque, without any) in `modes` (the model's own modes).
pub fn participation(model: &Model, modes: &Modes) -> Result<Vec<Participation>, Error> {
    let with_default;
    let m = if model.excitations().is_empty() {
        with_default = crank_torque_model(model)?;
        &with_default
    } else {
        model
    };
    let fu = crate::assembly::assemble(m).fu;
    let n_road = m.wheels().len();
    Ok(m.excitations()
        .iter()
        .enumerate()
        .map(|(e, excitation)| {
            let f = fu.column(n_road + e);
            let modal_force: Vec<f64> = (0..modes.frequency_hz.len())
                .map(|j| modes.shapes.column(j).dot(&f))
                .collect();
            let work: Vec<f64> = modal_force
                .iter()
                .zip(&modes.frequency_hz)
                .map(|(g, fj)| {
                    if *g == 0.0 {
                        0.0
                    } else {
                        g * g / (TAU * fj).powi(2)
                    }
                })
                .collect();
            let total: f64 = work.iter().sum();
            Participation {
                excitation: excitation.name.clone(),
                share_percent: work.iter().map(|w| 100.0 * w / total).collect(),
                modal_force,
            }
        })
        .collect())
}
