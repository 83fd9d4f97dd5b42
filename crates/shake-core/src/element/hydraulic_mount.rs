//! Hydraulic engine mount (HEM): its main rubber (a [`super::rubber_mount`])
//! plus a fluid column along the mount's w axis with one extra DOF `x_f`, the
//! fluid displacement in the inertia track. With `d_w = w . d`,
//! `a = A_i / A_p`, `k1 = A_p^2 / C_1`, `k2 = A_p^2 / C_2`:
//!
//! - potential energy `1/2 k1 (d_w - a x_f)^2 + 1/2 k2 (a x_f)^2`,
//! - kinetic energy `1/2 m_i xdot_f^2`, dissipation `1/2 b_i xdot_f^2`,
//! - force on the body along w from the fluid `k1 (d_w - a x_f)`.
//!
//! Local coordinates: `(s_u, s_v, s_w, x_f)`, the first three as for a rubber
//! mount. With the body held fixed the axial dynamic stiffness is
//! `K*(w) = k_w + j w c_w + k1 - (k1 a)^2 / ((k1 + k2) a^2 - w^2 m_i + j w b_i)`.

use super::{rubber_mount, Contribution};
use crate::error::ArgumentError;
use crate::model::{Hydraulic, Model, Mount};
use nalgebra::DMatrix;
use num_complex::Complex64;
use std::f64::consts::TAU;

/// Lowers hydraulic mount `i`: main rubber plus the fluid column.
///
/// # Panics
/// If mount `i` is not hydraulic (a programming error: callers check).
pub fn lower(model: &Model, i: usize) -> Contribution {
    let mount = &model.mounts()[i];
    let h = mount.hydraulic.as_ref().expect("mount is hydraulic");
    let fluid = model
        .dofs()
        .fluid(i)
        .expect("hydraulic mount has a fluid DOF");
    let rubber = rubber_mount::lower(model, i);

    let mut c = Contribution::zeros(4, model);
    c.b.rows_mut(0, 3).copy_from(&rubber.b);
    c.b[(3, fluid)] = 1.0;
    c.stiffness
        .view_mut((0, 0), (3, 3))
        .copy_from(&rubber.stiffness);
    c.damping
        .view_mut((0, 0), (3, 3))
        .copy_from(&rubber.damping);
    // 1/2 k1 (s_w - a x_f)^2 + 1/2 k2 (a x_f)^2
    let (a, k1, k2) = (h.area_ratio(), h.k1(), h.k2());
    let chamber = DMatrix::from_row_slice(1, 4, &[0.0, 0.0, 1.0, -a]);
    c.stiffness += chamber.transpose() * &chamber * k1;
    c.stiffness[(3, 3)] += k2 * a * a;
    c.damping[(3, 3)] = h.track_damping;
    c.mass[(3, 3)] = h.track_mass;
    c
}

/// Axial dynamic stiffness `K*(w)` of the mount with the body held fixed,
/// N/m (complex: storage + j loss), at angular frequency `omega` (rad/s).
pub fn axial_dynamic_stiffness(mount: &Mount, h: &Hydraulic, omega: f64) -> Complex64 {
    let (a, k1, k2) = (h.area_ratio(), h.k1(), h.k2());
    let fluid = Complex64::new(
        (k1 + k2) * a * a - omega * omega * h.track_mass,
        omega * h.track_damping,
    );
    let k_w = Complex64::new(mount.stiffness[2], omega * mount.damping[2]);
    k_w + k1 - (k1 * a) * (k1 * a) / fluid
}

/// Loss angle of a complex stiffness, degrees: `atan2(Im, Re)`.
pub fn loss_angle_deg(k: Complex64) -> f64 {
    k.im.atan2(k.re).to_degrees()
}

impl Model {
    /// Axial dynamic stiffness (N/m, complex) of the hydraulic mount `name`,
    /// body held fixed, at each of `frequency_hz` (finite, >= 0 Hz).
    pub fn hydraulic_mount_stiffness(
        &self,
        name: &str,
        frequency_hz: &[f64],
    ) -> Result<Vec<Complex64>, ArgumentError> {
        crate::frequency::check_frequencies(frequency_hz)?;
        let (_, mount, h) = self
            .hydraulic_mounts()
            .find(|(_, m, _)| m.name == name)
            .ok_or_else(|| {
                let names: Vec<_> = self
                    .hydraulic_mounts()
                    .map(|(_, m, _)| m.name.as_str())
                    .collect();
                ArgumentError::new(
                    "mount",
                    format!("no hydraulic mount named `{name}`; hydraulic mounts: {names:?}"),
                )
            })?;
        Ok(frequency_hz
            .iter()
            .map(|f| axial_dynamic_stiffness(mount, h, TAU * f))
            .collect())
    }
}
