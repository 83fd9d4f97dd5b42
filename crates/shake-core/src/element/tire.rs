//! Tire: vertical spring `k_t` and damper `c_t` between the unsprung mass and
//! the road, whose displacement `z_h` is the input: `s = z_u - z_h`.

use super::Contribution;
use crate::model::Model;
use nalgebra::DMatrix;

/// Lowers the tire of wheel `i`.
pub fn lower(model: &Model, i: usize) -> Contribution {
    let w = &model.wheels()[i];
    let mut b = DMatrix::zeros(1, model.dofs().len());
    b[(0, model.dofs().wheel(i))] = 1.0;
    let mut g = DMatrix::zeros(1, model.wheels().len());
    g[(0, i)] = -1.0;
    Contribution::spring_damper(b, g, w.tire.stiffness, w.tire.damping)
}
