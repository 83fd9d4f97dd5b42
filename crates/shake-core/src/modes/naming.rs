//! Plain names of DOFs and modes, and the energy-table names.
//!
//! A mode is named after the coordinates that hold most of its kinetic
//! energy: the dominant one and its share, plus the second when it holds at
//! least 25 % (`body bounce 91%`, `powertrain roll 52% + body bounce 31%`).
//! Every coordinate is a DOF, named from its [`DofKind`] (`body.z` -> body
//! bounce, `wheel.LF.z` -> LF wheel hop), except the powertrain rotations:
//! they are named as mount engineers do, relative to the crank axis `e`
//! ([`CrankFrame`]): roll about `e`, yaw about the vertical made
//! orthogonal to `e`, pitch about the third axis. Their energy shares are
//! those of the rotation's components in that frame (the rotational energy
//! `theta^T I theta` split as the VCS shares are, in rotated coordinates);
//! the three add up to the VCS shares of `powertrain.rx`, `.ry`, `.rz`, so
//! a transverse engine's torque-roll mode (about Y, mostly `powertrain.ry`)
//! is `powertrain roll`. The DOF names (`powertrain.rx` ...) and the energy
//! tables stay in VCS. A rigid-body mode's name ends in ` (rigid body)`.

use crate::model::{Axis, DofKind, DofMap, RigidBody};
use nalgebra::{DMatrix, Matrix3, Vector3};

/// Name of the energy-table entry of DOF `dof` (a CSV column, a table key):
/// `energy_percent:<dof>`.
pub fn energy_percent_name(dof: &str) -> String {
    format!("energy_percent:{dof}")
}

/// The powertrain's crank-relative rotation axes, VCS unit vectors forming a
/// right-handed frame (`roll x pitch = yaw`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CrankFrame {
    /// Along the crank axis.
    pub roll: Vector3<f64>,
    /// `yaw x roll`.
    pub pitch: Vector3<f64>,
    /// The vertical (VCS Z) made orthogonal to the crank axis; for a crank
    /// axis within 1e-6 rad of vertical, `roll x pitch` with pitch the VCS Y
    /// axis made orthogonal to the crank axis.
    pub yaw: Vector3<f64>,
}

impl CrankFrame {
    /// The frame of crank axis `e` (any non-zero length).
    pub fn new(e: &Vector3<f64>) -> Self {
        let roll = e.normalize();
        let up = Vector3::z();
        let yaw = up - roll * roll.dot(&up);
        if yaw.norm() > 1e-6 {
            let yaw = yaw.normalize();
            Self {
                roll,
                pitch: yaw.cross(&roll),
                yaw,
            }
        } else {
            let y = Vector3::y();
            let pitch = (y - roll * roll.dot(&y)).normalize();
            Self {
                roll,
                pitch,
                yaw: roll.cross(&pitch),
            }
        }
    }

    /// Columns roll, pitch, yaw.
    pub fn matrix(&self) -> Matrix3<f64> {
        Matrix3::from_columns(&[self.roll, self.pitch, self.yaw])
    }
}

/// Plain name of DOF `i` of `dofs` (`body.z` -> `body bounce`,
/// `powertrain.rx` -> `powertrain rotation about X`, `wheel.LF.z` ->
/// `LF wheel hop`, `mount.right.fluid` -> `right mount fluid`).
pub fn dof_plain_name(dofs: &DofMap, i: usize) -> String {
    let axis = |a: Axis| ["X", "Y", "Z"][a.index()];
    let body = |b: RigidBody| match b {
        RigidBody::Powertrain => "powertrain",
        RigidBody::Body => "body",
    };
    match dofs.kind(i) {
        DofKind::Translation(b, a) => {
            let motion = ["fore-aft", "lateral", "bounce"][a.index()];
            format!("{} {motion}", body(b))
        }
        DofKind::Rotation(RigidBody::Body, a) => {
            format!("body {}", ["roll", "pitch", "yaw"][a.index()])
        }
        DofKind::Rotation(RigidBody::Powertrain, a) => {
            format!("powertrain rotation about {}", axis(a))
        }
        DofKind::WheelHop(w) => format!("{} wheel hop", dofs.wheel_name(w)),
        DofKind::Fluid(m) => format!("{} mount fluid", dofs.mount_name(m)),
        DofKind::Generic => dofs.names()[i].clone(),
    }
}

/// A mode's name from `(plain name, energy share %)` parts: the dominant
/// part and its share, plus the second when it holds at least 25 %.
pub fn mode_name(parts: &[(String, f64)]) -> String {
    let mut order: Vec<usize> = (0..parts.len()).collect();
    order.sort_by(|&a, &b| parts[b].1.total_cmp(&parts[a].1));
    let part = |i: usize| format!("{} {:.0}%", parts[i].0, parts[i].1);
    match order.as_slice() {
        [a, b, ..] if parts[*b].1 >= 25.0 => format!("{} + {}", part(*a), part(*b)),
        [a, ..] => part(*a),
        [] => String::new(),
    }
}

/// Names of the modes `shapes` (columns) whose rows are the DOFs `rows` of
/// `dofs`, with mass matrix `m` over those rows: powertrain rotations named
/// in `frame`, the others by [`dof_plain_name`]; `rigid[j]` marks rigid-body modes.
pub fn mode_names(
    dofs: &DofMap,
    rows: &[usize],
    m: &DMatrix<f64>,
    shapes: &DMatrix<f64>,
    frame: &CrankFrame,
    rigid: &[bool],
) -> Vec<String> {
    let mp = m * shapes;
    let r = frame.matrix();
    // Rows of the powertrain rotations about X, Y, Z, if all present.
    let mut rot = [None; 3];
    for (row, &i) in rows.iter().enumerate() {
        if let DofKind::Rotation(RigidBody::Powertrain, a) = dofs.kind(i) {
            rot[a.index()] = Some(row);
        }
    }
    let rot = match rot {
        [Some(x), Some(y), Some(z)] => Some([x, y, z]),
        _ => None,
    };
    (0..shapes.ncols())
        .map(|j| {
            let total = shapes.column(j).dot(&mp.column(j));
            let share = |row: usize| 100.0 * shapes[(row, j)] * mp[(row, j)] / total;
            let mut parts = Vec::with_capacity(rows.len());
            for (row, &i) in rows.iter().enumerate() {
                if rot.is_some_and(|rot| rot.contains(&row)) {
                    continue;
                }
                parts.push((dof_plain_name(dofs, i), share(row)));
            }
            if let Some(rot) = rot {
                let theta = r.transpose() * Vector3::from_fn(|a, _| shapes[(rot[a], j)]);
                let moment = r.transpose() * Vector3::from_fn(|a, _| mp[(rot[a], j)]);
                for (a, word) in ["roll", "pitch", "yaw"].iter().enumerate() {
                    let e = 100.0 * theta[a] * moment[a] / total;
                    parts.push((format!("powertrain {word}"), e));
                }
            }
            let name = mode_name(&parts);
            if rigid.get(j).copied().unwrap_or(false) {
                format!("{name} (rigid body)")
            } else {
                name
            }
        })
        .collect()
}
