//! Node numbers and directions of a model's points in UFF 58 records.
//!
//! Test-lab software matches functions by (node, direction); each kind of
//! point has its own block of 1000 node numbers, and the index within the
//! block is the element's index in the model (file order) plus one:
//!
//! | node        | point                                   | directions |
//! |-------------|-----------------------------------------|------------|
//! | 1           | powertrain centre of gravity            | 1-6        |
//! | 2           | body centre of gravity                  | 3, 4, 5    |
//! | 3           | the resultant's point (the body's CoG, the powertrain's without a body) | 1-6 |
//! | 1001 + i    | unsprung mass of wheel i                | 3          |
//! | 2001 + i    | road under wheel i (a road input)       | 3          |
//! | 3001 + s    | seat track s                            | 3          |
//! | 4001 + m    | mount m in VCS axes (force, moment)     | 1-6        |
//! | 5001 + m    | mount m in its own axes u, v, w (force, deflection, isolation); its fluid DOF | 1-3; 0 |
//! | 6001 + l    | link l in VCS axes (force)              | 1-3        |
//! | 7001 + l    | link l along its axis u (force, deflection) | 1      |
//! | 8001 + e    | excitation e (a force or torque input)  | 0          |
//! | 9001 + d    | DOF d of a bare (non-vehicle) system    | 0          |
//! | 10001 + p   | microphone p (sound pressure)           | 0          |
//!
//! Directions are UFF's: 1, 2, 3 = +X, +Y, +Z translation, 4, 5, 6 = +X,
//! +Y, +Z rotation, 0 = scalar; for a mount's or link's own axes, 1, 2, 3 =
//! u, v, w. The invariant: distinct responses of one kind (quantity) never
//! share a (node, direction), and neither do distinct inputs.

use crate::error::ArgumentError;
use crate::model::DofKind;
use crate::response::{InputKind, Labels, ResponseId};

/// Node numbers per block: an index must stay below it.
const BLOCK: u32 = 1000;

/// A point of a UFF record: entity name (10 characters), node, direction.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Point {
    /// The entity's name, as the model names it (cut to the field's 10 characters when written).
    pub entity: String,
    /// Node number.
    pub node: u32,
    /// Direction: 1..6, or 0 for a scalar.
    pub direction: i8,
}

/// Node `block * 1000 + index + 1`, or an error when the block is full.
fn node(block: u32, index: usize, what: &str) -> Result<u32, ArgumentError> {
    u32::try_from(index)
        .ok()
        .filter(|&i| i + 1 < BLOCK)
        .map(|i| block * BLOCK + i + 1)
        .ok_or_else(|| {
            ArgumentError::new(
                "uff58",
                format!(
                    "UFF 58 node numbers hold at most {} {what}s, the model has more",
                    BLOCK - 1
                ),
            )
        })
}

fn name(list: &[String], i: usize) -> String {
    list.get(i).cloned().unwrap_or_else(|| format!("#{i}"))
}

/// The point of response `id` (checked against `labels` first).
pub fn response_point(id: ResponseId, labels: &Labels) -> Result<Point, ArgumentError> {
    use ResponseId::*;
    let id = id.check(labels)?;
    let point = |entity: String, node: u32, direction: usize| Point {
        entity,
        node,
        direction: direction as i8,
    };
    Ok(match id {
        Displacement(d) | Acceleration(d) => dof_point(d, labels)?,
        SeatTrack(s) => point(name(&labels.seat_tracks, s), node(3, s, "seat track")?, 3),
        SoundPressure(p) => point(name(&labels.microphones, p), node(10, p, "microphone")?, 0),
        MountForce { mount, axis } => point(
            name(&labels.mounts, mount),
            node(4, mount, "mount")?,
            axis + 1,
        ),
        MountMoment { mount, axis } => point(
            name(&labels.mounts, mount),
            node(4, mount, "mount")?,
            axis + 4,
        ),
        MountForceLocal { mount, axis }
        | MountDeflection { mount, axis }
        | MountIsolation { mount, axis } => point(
            name(&labels.mounts, mount),
            node(5, mount, "mount")?,
            axis + 1,
        ),
        LinkForce { link, axis } if axis < 3 => {
            point(name(&labels.links, link), node(6, link, "link")?, axis + 1)
        }
        LinkForce { link, .. } | LinkDeflection(link) => {
            point(name(&labels.links, link), node(7, link, "link")?, 1)
        }
        ResultantForce(axis) => point("resultant".into(), 3, axis + 1),
        ResultantMoment(axis) => point("resultant".into(), 3, axis + 4),
    })
}

/// The point of DOF `d`.
fn dof_point(d: usize, labels: &Labels) -> Result<Point, ArgumentError> {
    use crate::model::RigidBody;
    let body_node = |b: RigidBody| match b {
        RigidBody::Powertrain => (1, "powertrain"),
        RigidBody::Body => (2, "body"),
    };
    let kind = labels.dof_kinds.get(d).copied().unwrap_or(DofKind::Generic);
    let (entity, node, direction) = match kind {
        DofKind::Translation(b, axis) => {
            let (n, e) = body_node(b);
            (e.to_string(), n, axis.index() + 1)
        }
        DofKind::Rotation(b, axis) => {
            let (n, e) = body_node(b);
            (e.to_string(), n, axis.index() + 4)
        }
        DofKind::WheelHop(i) => (name(&labels.inputs, i), node(1, i, "wheel")?, 3),
        DofKind::Fluid(m) => (name(&labels.mounts, m), node(5, m, "mount")?, 0),
        DofKind::Generic => (name(&labels.dofs, d), node(9, d, "DOF")?, 0),
    };
    Ok(Point {
        entity,
        node,
        direction: direction as i8,
    })
}

/// The point of input `j`: the road under a wheel (direction +Z), or an
/// excitation (a scalar: its direction is the model's, any).
pub fn input_point(j: usize, labels: &Labels) -> Result<Point, ArgumentError> {
    let kind = labels.input_kinds.get(j).copied().ok_or_else(|| {
        ArgumentError::new(
            "input",
            format!(
                "input index {j} out of range: there are {}",
                labels.input_kinds.len()
            ),
        )
    })?;
    let wheels = labels
        .input_kinds
        .iter()
        .filter(|k| **k == InputKind::Road)
        .count();
    Ok(match kind {
        InputKind::Road => Point {
            entity: name(&labels.inputs, j),
            node: node(2, j, "wheel")?,
            direction: 3,
        },
        InputKind::Force | InputKind::Torque => Point {
            entity: name(&labels.inputs, j),
            node: node(8, j - wheels, "excitation")?,
            direction: 0,
        },
    })
}
