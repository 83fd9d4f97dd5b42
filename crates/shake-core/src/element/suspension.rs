//! Suspension: vertical spring `k_s` and damper `c_s` between the body point
//! above the wheel (VCS x, y of the wheel) and the unsprung mass:
//! `s = z_body(x, y) - z_u`.

use super::{kinematics, Contribution};
use crate::model::Model;
use nalgebra::DMatrix;

/// Lowers the suspension of wheel `i`.
pub fn lower(model: &Model, i: usize) -> Contribution {
    let w = &model.wheels()[i];
    let mut b = kinematics::body_vertical(model, w.position[0], w.position[1]);
    b[(0, model.dofs().wheel(i))] -= 1.0;
    let g = DMatrix::zeros(1, model.wheels().len());
    Contribution::spring_damper(b, g, w.suspension.stiffness, w.suspension.damping)
}
