//! The maps from the DOF solution `X` (n_dof x n_inputs) of one frequency to
//! every reported output, precomputed once per model so the per-frequency
//! work is a few short dot products and no allocation.

use super::Labels;
use crate::element::{self, hydraulic_mount, rubber_mount};
use crate::model::{Hydraulic, Model, Mount, BODY_RX, BODY_RY, BODY_Z};
use faer::MatRef;
use ndarray::{ArrayViewMut1, ArrayViewMut2, ArrayViewMut3};
use num_complex::Complex64;

/// One frequency's outputs, views into a [`super::FrequencyResponse`] or a caller's buffers.
pub struct FrequencyOutputsMut<'a> {
    /// (n_dof, n_inputs).
    pub displacement: ArrayViewMut2<'a, Complex64>,
    /// (n_dof, n_inputs).
    pub acceleration: ArrayViewMut2<'a, Complex64>,
    /// (n_seat_tracks, n_inputs).
    pub seat_track_acceleration: ArrayViewMut2<'a, Complex64>,
    /// (n_mounts, 3, n_inputs).
    pub mount_force: ArrayViewMut3<'a, Complex64>,
    /// (n_hydraulic_mounts,).
    pub hydraulic_stiffness: ArrayViewMut1<'a, Complex64>,
}

/// A sparse real row `(dof, k, c)`: the output is `sum (k + j w c) X[dof]`.
type ForceRow = Vec<(usize, f64, f64)>;

/// Precomputed output maps of a model.
#[derive(Debug, Clone)]
pub struct OutputMaps {
    labels: Labels,
    /// Per seat track, coefficients on body z, rx, ry: `(1, y - y_b, -(x - x_b))`.
    seat: Vec<[f64; 3]>,
    /// Per mount and VCS axis (3 * n_mounts rows), the force on the body.
    force: Vec<ForceRow>,
    hydraulic: Vec<(Mount, Hydraulic)>,
}

impl OutputMaps {
    /// The maps of `model`.
    pub fn new(model: &Model) -> Self {
        let cog = model.body().cog;
        let seat = model
            .seat_tracks()
            .iter()
            .map(|s| [1.0, s.position[1] - cog.y, -(s.position[0] - cog.x)])
            .collect();
        let mut force = Vec::with_capacity(3 * model.mounts().len());
        for (i, m) in model.mounts().iter().enumerate() {
            let lowered = element::lower_mount(model, i);
            let (fk, fc) = rubber_mount::body_force(&m.axes, &lowered);
            for axis in 0..3 {
                force.push(
                    (0..fk.ncols())
                        .filter(|&d| fk[(axis, d)] != 0.0 || fc[(axis, d)] != 0.0)
                        .map(|d| (d, fk[(axis, d)], fc[(axis, d)]))
                        .collect(),
                );
            }
        }
        let hydraulic = model
            .hydraulic_mounts()
            .map(|(_, m, h)| (m.clone(), h.clone()))
            .collect();
        Self {
            labels: labels_of(model),
            seat,
            force,
            hydraulic,
        }
    }

    /// Maps for a bare system with these DOF and input names: displacement and
    /// acceleration only (no seat tracks, mounts or hydraulic mounts). For
    /// solving systems that are not vehicles, such as closed-form test cases.
    pub fn bare(dofs: Vec<String>, inputs: Vec<String>) -> Self {
        Self {
            labels: Labels {
                dofs,
                inputs,
                seat_tracks: Vec::new(),
                mounts: Vec::new(),
                hydraulic_mounts: Vec::new(),
            },
            seat: Vec::new(),
            force: Vec::new(),
            hydraulic: Vec::new(),
        }
    }

    /// Axis labels of the outputs.
    pub fn labels(&self) -> &Labels {
        &self.labels
    }

    /// Writes every output at angular frequency `omega` (rad/s) from the DOF
    /// solution `x` (n_dof x n_inputs).
    pub fn write(&self, omega: f64, x: MatRef<'_, Complex64>, out: FrequencyOutputsMut<'_>) {
        let FrequencyOutputsMut {
            mut displacement,
            mut acceleration,
            mut seat_track_acceleration,
            mut mount_force,
            mut hydraulic_stiffness,
        } = out;
        let w2 = -omega * omega;
        let (n, n_in) = (x.nrows(), x.ncols());
        for j in 0..n_in {
            let col = x.col(j);
            for i in 0..n {
                let v = col[i];
                displacement[[i, j]] = v;
                acceleration[[i, j]] = v * w2;
            }
            for (s, c) in self.seat.iter().enumerate() {
                seat_track_acceleration[[s, j]] =
                    (col[BODY_Z] * c[0] + col[BODY_RX] * c[1] + col[BODY_RY] * c[2]) * w2;
            }
            for (r, row) in self.force.iter().enumerate() {
                let mut f = Complex64::new(0.0, 0.0);
                for &(d, k, c) in row {
                    f += col[d] * Complex64::new(k, omega * c);
                }
                mount_force[[r / 3, r % 3, j]] = f;
            }
        }
        for (h, (m, hy)) in self.hydraulic.iter().enumerate() {
            hydraulic_stiffness[h] = hydraulic_mount::axial_dynamic_stiffness(m, hy, omega);
        }
    }
}

/// The labels of `model`'s outputs.
pub fn labels_of(model: &Model) -> Labels {
    Labels {
        dofs: model.dofs().names().to_vec(),
        inputs: model.input_names(),
        seat_tracks: model.seat_tracks().iter().map(|s| s.name.clone()).collect(),
        mounts: model.mounts().iter().map(|m| m.name.clone()).collect(),
        hydraulic_mounts: model
            .hydraulic_mounts()
            .map(|(_, m, _)| m.name.clone())
            .collect(),
    }
}
