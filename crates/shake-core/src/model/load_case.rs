//! Static load cases: the acceleration field every mass is in, a torque
//! about the crank axis and forces at powertrain points
//! (the repository's docs/statics.md). Named ones come from the model file's `load_cases:`;
//! validation: names unique, every number finite, points within the
//! solvable range of lever arms, at most [`MAX_LOAD_CASES`] cases of at
//! most [`MAX_POINT_FORCES`] forces.

use super::solvable::lever;
use super::validate::name;
use crate::error::ModelError;
use crate::model_file::LoadCaseFile;
use crate::rules::{finite, finite_all};
use nalgebra::Vector3;
use std::collections::HashSet;

/// Standard gravity, m/s^2.
pub const STANDARD_GRAVITY: f64 = 9.80665;
/// Most load cases (named or asked) one static analysis takes.
pub const MAX_LOAD_CASES: usize = 1000;
/// Most point forces of one load case.
pub const MAX_POINT_FORCES: usize = 1000;

/// A force on the powertrain at one of its points.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointForce {
    /// m, VCS.
    pub at: [f64; 3],
    /// N, VCS.
    pub force: [f64; 3],
}

/// One static load case.
#[derive(Debug, Clone, PartialEq)]
pub struct LoadCase {
    /// Its name.
    pub name: String,
    /// m/s^2, VCS: the acceleration field every mass is in (gravity:
    /// `[0, 0, -STANDARD_GRAVITY]`; braking and cornering add to it).
    pub acceleration: [f64; 3],
    /// N m: a torque on the powertrain about `powertrain.crank_axis`
    /// (positive along it): a drive or coast torque.
    pub crank_torque: f64,
    /// Forces on the powertrain at its points.
    pub forces: Vec<PointForce>,
}

impl LoadCase {
    /// Gravity alone.
    pub fn gravity() -> Self {
        Self {
            name: "gravity".into(),
            acceleration: [0.0, 0.0, -STANDARD_GRAVITY],
            crank_torque: 0.0,
            forces: Vec::new(),
        }
    }
}

/// Validates `load_cases`; `cog` is the powertrain's CoG (the lever arms'
/// origin).
pub(super) fn validate(
    cases: &[LoadCaseFile],
    cog: Vector3<f64>,
) -> Result<Vec<LoadCase>, ModelError> {
    if cases.len() > MAX_LOAD_CASES {
        return Err(ModelError::new(
            "load_cases",
            format!("at most {MAX_LOAD_CASES} load cases, got {}", cases.len()),
        ));
    }
    let mut seen = HashSet::new();
    let mut out = Vec::with_capacity(cases.len());
    for (k, c) in cases.iter().enumerate() {
        let at = |f: &str| format!("load_cases[{k}].{f}");
        name(&at("name"), &c.name)?;
        if !seen.insert(c.name.as_str()) {
            return Err(ModelError::new(
                at("name"),
                format!("duplicate name `{}`", c.name),
            ));
        }
        let acceleration = match (c.acceleration, c.gravity) {
            (Some(_), Some(_)) => {
                return Err(ModelError::new(
                    at("gravity"),
                    "give either `gravity` or `acceleration` (the whole field, gravity \
                     included), not both",
                ))
            }
            (Some(a), None) => finite_all(&at("acceleration"), a)?,
            (None, Some(false)) => [0.0; 3],
            (None, _) => [0.0, 0.0, -STANDARD_GRAVITY],
        };
        if c.forces.len() > MAX_POINT_FORCES {
            return Err(ModelError::new(
                at("forces"),
                format!("at most {MAX_POINT_FORCES} forces, got {}", c.forces.len()),
            ));
        }
        let mut forces = Vec::with_capacity(c.forces.len());
        for (j, f) in c.forces.iter().enumerate() {
            let p = at(&format!("forces[{j}].at"));
            let point = finite_all(&p, f.at)?;
            lever(&p, Vector3::from(point) - cog)?;
            forces.push(PointForce {
                at: point,
                force: finite_all(&at(&format!("forces[{j}].force")), f.force)?,
            });
        }
        out.push(LoadCase {
            name: c.name.clone(),
            acceleration,
            crank_torque: finite(&at("torque"), c.torque)?,
            forces,
        });
    }
    Ok(out)
}
