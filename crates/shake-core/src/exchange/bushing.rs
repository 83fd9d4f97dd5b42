//! The one form every exporter writes an element in: a bush between a
//! powertrain-side and a body-side point, with its own axes and six
//! directions (u, v, w, then rotations about them; a link has only x,
//! along its axis), each with a nominal rate and viscous damping and,
//! where the element's stiffness depends on frequency, its `K*(f)`:
//! `k + j 2 pi f c` plus what a loss factor or a measured table adds, or a
//! hydraulic mount's axial dynamic stiffness with its fluid DOF condensed
//! (body held fixed: exact for a two-terminal element).
//!
//! Invariant: at every frequency a direction's `K*(f)` is the stiffness
//! the assembly gives the element there, so a deck or property file formed
//! from it states the element shake solves.

use crate::assembly::check_coverage;
use crate::element::hydraulic_mount::axial_dynamic_stiffness;
use crate::error::ArgumentError;
use crate::model::{ComplexStiffness, Model, Mount};
use nalgebra::{Matrix3, Vector3};
use num_complex::Complex64;
use std::f64::consts::TAU;

/// The function of frequency (Hz) an element's `K*` is.
pub(crate) type DynamicStiffness<'a> = Box<dyn Fn(f64) -> Complex64 + 'a>;

/// One direction of a bush: its nominal rate (N/m or N m/rad) and viscous
/// damping (N s/m or N m s/rad) and, where it depends on frequency, its
/// `K*(f)`.
pub(crate) struct Direction<'a> {
    pub(crate) k: f64,
    pub(crate) b: f64,
    pub(crate) dynamic: Option<DynamicStiffness<'a>>,
}

impl Direction<'_> {
    /// `K*` at `frequency_hz`: the dynamic stiffness where it depends on
    /// frequency, else `k + j 2 pi f b`.
    pub(crate) fn at(&self, frequency_hz: f64) -> Complex64 {
        match &self.dynamic {
            Some(k_of) => k_of(frequency_hz),
            None => Complex64::new(self.k, TAU * frequency_hz * self.b),
        }
    }
}

impl Direction<'static> {
    /// `k + j w c`, plus what a loss factor or table adds.
    fn of(k: f64, c: f64, complex: &Option<ComplexStiffness>) -> Self {
        Direction {
            k,
            b: c,
            dynamic: complex.clone().map(|s| -> DynamicStiffness<'static> {
                Box::new(move |f| Complex64::new(k, TAU * f * c) + s.beyond_static(f))
            }),
        }
    }
}

/// Whether a bush is a mount or a link.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum BushKind {
    Mount,
    Link,
}

/// One element as a bush: name, kind, what it is (for comments), its two
/// points (VCS, m), its axes (columns x, y, z: u, v, w of a mount, x along
/// a link), and six directions (`None`: no rate).
pub(crate) struct Bush<'a> {
    pub(crate) name: &'a str,
    pub(crate) kind: BushKind,
    pub(crate) what: String,
    pub(crate) powertrain_point: Vector3<f64>,
    pub(crate) body_point: Vector3<f64>,
    pub(crate) axes: Matrix3<f64>,
    pub(crate) directions: [Option<Direction<'a>>; 6],
}

/// Checks that every measured table of `model`'s mounts and links covers
/// `frequency_hz` (or holds its ends), the error naming `argument`.
pub(crate) fn check_tables_cover(
    model: &Model,
    argument: &str,
    frequency_hz: &[f64],
) -> Result<(), ArgumentError> {
    let stiffnesses = model
        .mounts()
        .iter()
        .flat_map(|m| {
            let rotational = m.rotational.iter().flat_map(|r| r.complex_stiffness.iter());
            m.complex_stiffness.iter().chain(rotational)
        })
        .chain(model.links().iter().map(|l| &l.complex_stiffness))
        .flatten();
    check_coverage(argument, stiffnesses, frequency_hz)
}

/// Every mount (file order), then every link, as a bush.
pub(crate) fn bushes_of(model: &Model) -> Vec<Bush<'_>> {
    let mut bushes: Vec<Bush> = model.mounts().iter().map(mount_bush).collect();
    for l in model.links() {
        let mut directions: [Option<Direction>; 6] = Default::default();
        directions[0] = Some(Direction::of(l.stiffness, l.damping, &l.complex_stiffness));
        bushes.push(Bush {
            name: &l.name,
            kind: BushKind::Link,
            what: "link (along its axis, x)".into(),
            powertrain_point: l.powertrain_point,
            body_point: l.body_point,
            axes: frame_along(l.direction),
            directions,
        });
    }
    bushes
}

/// The six directions of a mount: u, v, w, then the rotations.
fn mount_bush(m: &Mount) -> Bush<'_> {
    let mut directions: [Option<Direction>; 6] = Default::default();
    for (a, d) in directions.iter_mut().take(3).enumerate() {
        *d = Some(Direction::of(
            m.stiffness[a],
            m.damping[a],
            &m.complex_stiffness[a],
        ));
    }
    if let Some(h) = &m.hydraulic {
        // The axial direction with its fluid DOF condensed; its static
        // rate is K*(0) = k_w + k1 k2 / (k1 + k2), the fluid at rest.
        directions[2] = Some(Direction {
            k: axial_dynamic_stiffness(m, h, 0.0).re,
            b: m.damping[2],
            dynamic: Some(Box::new(move |f| axial_dynamic_stiffness(m, h, TAU * f))),
        });
    }
    if let Some(r) = &m.rotational {
        for a in 0..3 {
            directions[3 + a] = Some(Direction::of(
                r.stiffness[a],
                r.damping[a],
                &r.complex_stiffness[a],
            ));
        }
    }
    let what = format!("{} mount", m.kind_label());
    Bush {
        name: &m.name,
        kind: BushKind::Mount,
        what,
        powertrain_point: m.position,
        body_point: m.position,
        axes: m.axes,
        directions,
    }
}

/// An orthonormal frame whose first column is `x`.
fn frame_along(x: Vector3<f64>) -> Matrix3<f64> {
    let helper = if x.z.abs() < 0.9 {
        Vector3::z()
    } else {
        Vector3::x()
    };
    let y = helper.cross(&x).normalize();
    let z = x.cross(&y);
    Matrix3::from_columns(&[x, y, z])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_link_frame_is_orthonormal_along_the_link() {
        for x in [
            Vector3::x(),
            Vector3::z(),
            Vector3::new(0.3, -0.4, 0.866).normalize(),
        ] {
            let r = frame_along(x);
            assert!((r.transpose() * r - Matrix3::identity()).norm() < 1e-14);
            assert!((r.column(0) - x).norm() < 1e-15 && r.determinant() > 0.0);
        }
    }
}
