//! Engine excitations: unit generalized forces on the powertrain, each an
//! input after the wheels (the repository's docs/excitation.md).
//!
//! - A torque of 1 N m about the unit axis `e` through the powertrain CoG:
//!   generalized force `(0, e)` on `powertrain.x .. rz`.
//! - A force of 1 N along the unit direction `d` at the powertrain point `p`
//!   (default the CoG): `(d, (p - cog) x d)`.
//!
//! Validation: a name unique among all inputs (wheel names included), exactly
//! one of `torque` and `force`, a direction that is finite and not zero (only
//! its direction counts), `at` only with a force and within the solvable
//! range of lever arms.

use super::engine::Engine;
use super::solvable::lever;
use super::validate::name;
use crate::error::ModelError;
use crate::model_file::{ExcitationFile, TorqueAxisFile};
use crate::rules::{finite_all, unit};
use nalgebra::Vector3;
use std::collections::HashSet;

/// What an excitation is: its line of action on the powertrain.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ExcitationKind {
    /// A unit torque, N m, about `axis` (unit vector, VCS) through the powertrain CoG.
    Torque {
        /// Unit vector, VCS.
        axis: Vector3<f64>,
    },
    /// A unit force, N, along `direction` (unit vector, VCS) at the powertrain point `at`.
    Force {
        /// Unit vector, VCS.
        direction: Vector3<f64>,
        /// m, VCS (the CoG when the file gives no `at`).
        at: Vector3<f64>,
    },
}

/// An engine excitation on the powertrain: one input of unit amplitude.
#[derive(Debug, Clone, PartialEq)]
pub struct Excitation {
    /// Unique among the inputs; the input's name.
    pub name: String,
    /// Torque or force.
    pub kind: ExcitationKind,
}

impl Excitation {
    /// The generalized force on the powertrain's six DOFs (x, y, z, rx, ry,
    /// rz) per unit input: `(0, e)` for a torque, `(d, (p - cog) x d)` for a
    /// force (N and N m per N or per N m).
    pub fn generalized_force(&self, cog: &Vector3<f64>) -> [f64; 6] {
        let (f, m) = match self.kind {
            ExcitationKind::Torque { axis } => (Vector3::zeros(), axis),
            ExcitationKind::Force { direction, at } => (direction, (at - cog).cross(&direction)),
        };
        [f.x, f.y, f.z, m.x, m.y, m.z]
    }
}

/// Validates `excitations`; `wheels` are the wheel names (taken inputs),
/// `crank_axis` the powertrain's unit crank axis and `cog` its CoG. An
/// engine lowers into six excitations (forces along VCS x, y, z at its
/// crank's centre, torques about them) and is returned beside them.
pub(super) fn validate(
    excitations: &[ExcitationFile],
    wheels: &[&str],
    crank_axis: Vector3<f64>,
    cog: Vector3<f64>,
) -> Result<(Vec<Excitation>, Vec<Engine>), ModelError> {
    let mut seen: HashSet<String> = HashSet::new();
    let mut out = Vec::with_capacity(excitations.len());
    let mut engines = Vec::new();
    for (k, e) in excitations.iter().enumerate() {
        let at = |f: &str| format!("excitations[{k}].{f}");
        name(&at("name"), &e.name)?;
        let mut take = |n: &str| {
            if wheels.contains(&n) {
                return Err(ModelError::new(
                    at("name"),
                    format!(
                        "`{n}` is a wheel's name: inputs (wheels and excitations) need unique names"
                    ),
                ));
            }
            if !seen.insert(n.to_string()) {
                return Err(ModelError::new(at("name"), format!("duplicate name `{n}`")));
            }
            Ok(())
        };
        take(&e.name)?;
        if let Some(file) = &e.engine {
            if e.torque.is_some() || e.force.is_some() || e.at.is_some() {
                return Err(ModelError::new(
                    at("engine"),
                    "an engine gives its own forces and torques: leave out `torque`, `force` \
                     and `at` (the crank's centre is `engine.at`)",
                ));
            }
            let engine =
                super::engine::validate(&at("engine"), file, &e.name, out.len(), crank_axis, cog)?;
            for (i, input) in engine.input_names().into_iter().enumerate() {
                take(&input)?;
                let axis = Vector3::ith(i % 3, 1.0);
                let kind = if i < 3 {
                    ExcitationKind::Force {
                        direction: axis,
                        at: engine.at,
                    }
                } else {
                    ExcitationKind::Torque { axis }
                };
                out.push(Excitation { name: input, kind });
            }
            engines.push(engine);
            continue;
        }
        let kind = match (&e.torque, &e.force) {
            (Some(_), Some(_)) => {
                return Err(ModelError::new(
                    at("force"),
                    "give either `torque` or `force`, not both",
                ))
            }
            (None, None) => {
                return Err(ModelError::new(
                    format!("excitations[{k}]"),
                    "needs `torque: crank`, `torque: [ex, ey, ez]`, `force: [fx, fy, fz]` or \
                     `engine: {...}`",
                ))
            }
            (Some(t), None) => {
                if e.at.is_some() {
                    return Err(ModelError::new(
                        at("at"),
                        "a torque acts on the powertrain as a whole: `at` belongs to a force",
                    ));
                }
                let axis = match *t {
                    TorqueAxisFile::Crank => crank_axis,
                    TorqueAxisFile::Axis(v) => unit(&at("torque"), v)?,
                };
                ExcitationKind::Torque { axis }
            }
            (None, Some(d)) => {
                let direction = unit(&at("force"), *d)?;
                let p = match e.at {
                    Some(p) => Vector3::from(finite_all(&at("at"), p)?),
                    None => cog,
                };
                lever(&at("at"), p - cog)?;
                ExcitationKind::Force { direction, at: p }
            }
        };
        out.push(Excitation {
            name: e.name.clone(),
            kind,
        });
    }
    Ok((out, engines))
}
