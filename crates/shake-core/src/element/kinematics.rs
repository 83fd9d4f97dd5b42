//! Small-motion kinematics of points on the two rigid bodies, as 3 x n_dof
//! matrices `P` with `u(p) = P q` (VCS displacement of point `p`).
//!
//! Powertrain: `u = t + theta x r`, `r = p - cog_p`.
//! Body (z, rx, ry only): `u = (theta_y r_z, -theta_x r_z, z + theta_x r_y - theta_y r_x)`,
//! `r = p - cog_b`: the same rule with the body's x, y and rz held at zero.
//! A model without a body (a powertrain on rigid ground) has ground there:
//! `P = 0`.

use crate::model::{Model, BODY_RX, BODY_RY, BODY_Z, POWERTRAIN};
use nalgebra::{DMatrix, Vector3};

/// `P` of the powertrain point at VCS position `p`.
pub fn powertrain_point(model: &Model, p: &Vector3<f64>) -> DMatrix<f64> {
    let r = p - model.powertrain().cog;
    let mut m = DMatrix::zeros(3, model.dofs().len());
    let t0 = POWERTRAIN.start;
    for i in 0..3 {
        m[(i, t0 + i)] = 1.0;
    }
    // theta x r = -[r]x theta
    let skew = -r.cross_matrix();
    m.view_mut((0, t0 + 3), (3, 3)).copy_from(&skew);
    m
}

/// `P` of the body point at VCS position `p` (zero: ground, without a body).
pub fn body_point(model: &Model, p: &Vector3<f64>) -> DMatrix<f64> {
    let mut m = DMatrix::zeros(3, model.dofs().len());
    let Some(body) = model.body() else {
        return m;
    };
    let r = p - body.cog;
    m[(2, BODY_Z)] = 1.0;
    m[(1, BODY_RX)] = -r.z;
    m[(2, BODY_RX)] = r.y;
    m[(0, BODY_RY)] = r.z;
    m[(2, BODY_RY)] = -r.x;
    m
}

/// The body's rotation about VCS x, y, z (3 x n_dof: roll and pitch; the
/// body has no yaw DOF), the same at every point of the rigid body (zero
/// without a body).
pub fn body_rotation(model: &Model) -> DMatrix<f64> {
    let mut m = DMatrix::zeros(3, model.dofs().len());
    if model.body().is_some() {
        m[(0, BODY_RX)] = 1.0;
        m[(1, BODY_RY)] = 1.0;
    }
    m
}

/// The vertical row of [`body_point`] at VCS `(x, y)` (independent of z).
pub fn body_vertical(model: &Model, x: f64, y: f64) -> DMatrix<f64> {
    let z = model.body().map_or(0.0, |b| b.cog.z);
    let p = Vector3::new(x, y, z);
    body_point(model, &p).rows(2, 1).into_owned()
}
