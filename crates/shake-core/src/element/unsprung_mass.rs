//! An unsprung mass: vertical motion `z_u` of one wheel, kinetic energy `1/2 m_u zdot_u^2`.

use super::Contribution;
use crate::model::Model;

/// Lowers the unsprung mass of wheel `i`.
pub fn lower(model: &Model, i: usize) -> Contribution {
    Contribution::point_mass(
        model.dofs().wheel(i),
        model.wheels()[i].unsprung_mass,
        model,
    )
}
