//! The DOF map of CONVENTIONS.md; the order is part of the contract:
//! powertrain x, y, z, rx, ry, rz (0-5), body z, rx, ry (6-8), one vertical
//! DOF per wheel in file order, one fluid DOF per hydraulic mount in file order.

use std::ops::Range;

/// Powertrain DOFs: x, y, z, rx, ry, rz.
pub const POWERTRAIN: Range<usize> = 0..6;
/// Body bounce.
pub const BODY_Z: usize = 6;
/// Body roll (about X).
pub const BODY_RX: usize = 7;
/// Body pitch (about Y).
pub const BODY_RY: usize = 8;

/// Names and indices of a model's DOFs.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct DofMap {
    names: Vec<String>,
    n_wheels: usize,
    /// For each mount, its fluid DOF if it is hydraulic.
    fluid: Vec<Option<usize>>,
}

impl DofMap {
    /// The map for these wheel names and mounts (`Some(name)` = hydraulic).
    pub(crate) fn new<'a>(
        wheels: impl IntoIterator<Item = &'a str>,
        mounts: impl IntoIterator<Item = (&'a str, bool)>,
    ) -> Self {
        let mut names: Vec<String> = [
            "powertrain.x",
            "powertrain.y",
            "powertrain.z",
            "powertrain.rx",
            "powertrain.ry",
            "powertrain.rz",
            "body.z",
            "body.rx",
            "body.ry",
        ]
        .map(String::from)
        .to_vec();
        names.extend(wheels.into_iter().map(|w| format!("wheel.{w}.z")));
        let n_wheels = names.len() - 9;
        let mut fluid = Vec::new();
        for (name, hydraulic) in mounts {
            if hydraulic {
                fluid.push(Some(names.len()));
                names.push(format!("mount.{name}.fluid"));
            } else {
                fluid.push(None);
            }
        }
        Self {
            names,
            n_wheels,
            fluid,
        }
    }

    /// Number of DOFs.
    pub fn len(&self) -> usize {
        self.names.len()
    }
    /// Always false: a model has at least the powertrain and the body.
    pub fn is_empty(&self) -> bool {
        self.names.is_empty()
    }
    /// DOF names in order (`powertrain.x`, ..., `wheel.LF.z`, `mount.right.fluid`).
    pub fn names(&self) -> &[String] {
        &self.names
    }
    /// Index of a DOF by name.
    pub fn index(&self, name: &str) -> Option<usize> {
        self.names.iter().position(|n| n == name)
    }
    /// Vertical DOF of wheel `i`.
    pub fn wheel(&self, i: usize) -> usize {
        assert!(i < self.n_wheels);
        9 + i
    }
    /// Fluid DOF of mount `i` (among all mounts), if it is hydraulic.
    pub fn fluid(&self, mount: usize) -> Option<usize> {
        self.fluid[mount]
    }
}
