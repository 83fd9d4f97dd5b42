//! The maps from the DOF solution `X` (n_dof x n_inputs) of one frequency to
//! every reported output, precomputed once per model so the per-frequency
//! work is a few short dot products and no allocation.

use super::ResponseId;
use super::{InputKind, Labels};
use crate::assembly::FrequencyDependentTerm;
use crate::element::{self, hydraulic_mount, rubber_mount};
use crate::model::{ComplexStiffness, DofKind, Hydraulic, Model, Mount, BODY_RX, BODY_RY, BODY_Z};
use faer::Mat;
use ndarray::{ArrayViewMut1, ArrayViewMut2, ArrayViewMut3};
use num_complex::Complex64;
use std::f64::consts::TAU;

/// One frequency's outputs, views into a [`super::FrequencyResponse`] or a caller's buffers.
pub struct FrequencyOutputsMut<'a> {
    /// (n_dof, n_inputs).
    pub displacement: ArrayViewMut2<'a, Complex64>,
    /// (n_seat_tracks, n_inputs).
    pub seat_track_acceleration: ArrayViewMut2<'a, Complex64>,
    /// (n_mounts, 3, n_inputs).
    pub mount_force: ArrayViewMut3<'a, Complex64>,
    /// (n_hydraulic_mounts,).
    pub hydraulic_stiffness: ArrayViewMut1<'a, Complex64>,
}

/// Sparse real rows, compressed: row `r` holds `entries[offsets[r]..offsets[r + 1]]`,
/// each `(dof, k, c)`, and its output is `sum (k + j w c) X[dof]`.
#[derive(Debug, Clone, Default)]
struct SparseRows {
    offsets: Vec<usize>,
    entries: Vec<(usize, f64, f64)>,
}

impl SparseRows {
    fn push_row(&mut self, entries: impl IntoIterator<Item = (usize, f64, f64)>) {
        if self.offsets.is_empty() {
            self.offsets.push(0);
        }
        self.entries.extend(entries);
        self.offsets.push(self.entries.len());
    }
    fn rows(&self) -> impl Iterator<Item = &[(usize, f64, f64)]> {
        (0..self.offsets.len().saturating_sub(1)).map(|r| self.row(r))
    }
    fn row(&self, r: usize) -> &[(usize, f64, f64)] {
        &self.entries[self.offsets[r]..self.offsets[r + 1]]
    }
}

/// The axial dynamic stiffness reported for a hydraulic mount.
#[derive(Debug, Clone)]
enum HydraulicStiffness {
    /// The lumped fluid model.
    Lumped(Box<(Mount, Hydraulic)>),
    /// A measured table (or its loss-factor form).
    Measured(ComplexStiffness),
}

/// A mount coordinate with a complex stiffness: its force on the body adds
/// `(k*(f) - k_static) (b . X)` along the VCS direction `axis` of its local axis.
#[derive(Debug, Clone)]
struct ForceTerm {
    mount: usize,
    axis: [f64; 3],
    b: Vec<(usize, f64)>,
    stiffness: ComplexStiffness,
}

impl ForceTerm {
    /// `(k*(f) - k_static) (b . x)` for one input's solution `x(d)`.
    fn local_force(&self, f: f64, x: impl Fn(usize) -> Complex64) -> Complex64 {
        let s: Complex64 = self.b.iter().map(|&(d, v)| x(d) * v).sum();
        self.stiffness.beyond_static(f) * s
    }
}

/// Precomputed output maps of a model.
#[derive(Debug, Clone)]
pub struct OutputMaps {
    labels: Labels,
    /// Per seat track, coefficients on body z, rx, ry: `(1, y - y_b, -(x - x_b))`.
    seat: Vec<[f64; 3]>,
    /// Per mount and VCS axis (3 * n_mounts rows), the force on the body
    /// from the real (static) matrices.
    force: SparseRows,
    /// The frequency-dependent rest of the mount forces.
    force_terms: Vec<ForceTerm>,
    hydraulic: Vec<HydraulicStiffness>,
}

impl OutputMaps {
    /// The maps of `model`.
    pub fn new(model: &Model) -> Self {
        // Seat tracks are body points: a model without a body has none.
        let seat = match model.body() {
            Some(b) => model
                .seat_tracks()
                .iter()
                .map(|s| [1.0, s.position[1] - b.cog.y, -(s.position[0] - b.cog.x)])
                .collect(),
            None => Vec::new(),
        };
        let mut force = SparseRows::default();
        let mut force_terms = Vec::new();
        for (i, m) in model.mounts().iter().enumerate() {
            let lowered = element::lower_mount(model, i);
            for (a, k) in &lowered.complex_stiffness {
                force_terms.push(ForceTerm {
                    mount: i,
                    axis: [0, 1, 2].map(|r| m.axes[(r, *a)]),
                    b: FrequencyDependentTerm::of_row(&lowered.b, *a, k.clone()).b,
                    stiffness: k.clone(),
                });
            }
            let (fk, fc) = rubber_mount::body_force(&m.axes, &lowered);
            for axis in 0..3 {
                force.push_row(
                    (0..fk.ncols())
                        .filter(|&d| fk[(axis, d)] != 0.0 || fc[(axis, d)] != 0.0)
                        .map(|d| (d, fk[(axis, d)], fc[(axis, d)])),
                );
            }
        }
        let hydraulic = model
            .mounts()
            .iter()
            .filter(|m| m.is_hydraulic())
            .map(|m| match (&m.hydraulic, &m.complex_stiffness[2]) {
                (Some(h), _) => HydraulicStiffness::Lumped(Box::new((m.clone(), h.clone()))),
                (None, Some(k)) => HydraulicStiffness::Measured(k.clone()),
                (None, None) => unreachable!("a measured hydraulic mount has its table"),
            })
            .collect();
        Self {
            labels: labels_of(model),
            seat,
            force,
            force_terms,
            hydraulic,
        }
    }

    /// Maps for a bare system with these DOF and input names: displacement and
    /// acceleration only (no seat tracks, mounts or hydraulic mounts). For
    /// solving systems that are not vehicles, such as closed-form test cases.
    pub fn bare(dofs: Vec<String>, inputs: Vec<String>) -> Self {
        Self {
            labels: Labels {
                dof_kinds: vec![DofKind::Generic; dofs.len()],
                dofs,
                input_kinds: vec![InputKind::Road; inputs.len()],
                inputs,
                seat_tracks: Vec::new(),
                mounts: Vec::new(),
                hydraulic_mounts: Vec::new(),
            },
            seat: Vec::new(),
            force: SparseRows::default(),
            force_terms: Vec::new(),
            hydraulic: Vec::new(),
        }
    }

    /// The same maps without the mount forces: responses made with them have
    /// no mount outputs (`labels.mounts` empty, `mount_force` of shape
    /// `(n_freq, 0, 3, n_inputs)`), for sweeps that need only the DOFs and
    /// seat tracks.
    pub fn without_mount_forces(&self) -> Self {
        let mut maps = self.clone();
        maps.force = SparseRows::default();
        maps.force_terms.clear();
        maps.labels.mounts.clear();
        maps
    }

    /// The same maps for input `input` alone (labels with that one input).
    ///
    /// # Panics
    /// If `input` is not below the number of inputs.
    pub fn for_input(&self, input: usize) -> Self {
        let mut maps = self.clone();
        maps.labels.inputs = vec![self.labels.inputs[input].clone()];
        maps.labels.input_kinds = vec![self.labels.input_kinds[input]];
        maps
    }

    /// Axis labels of the outputs.
    pub fn labels(&self) -> &Labels {
        &self.labels
    }

    /// Writes every output at angular frequency `omega` (rad/s) from the DOF
    /// solution `x` (n_dof x n_inputs). Allocates nothing.
    ///
    /// # Panics
    /// If a view in `out` is not in standard (row-major, contiguous) layout or
    /// has the wrong shape; the views of [`super::FrequencyResponse::at_mut`] are.
    pub fn write(&self, omega: f64, x: &Mat<Complex64>, out: FrequencyOutputsMut<'_>) {
        let FrequencyOutputsMut {
            mut displacement,
            mut seat_track_acceleration,
            mut mount_force,
            mut hydraulic_stiffness,
        } = out;
        let contiguous = "output views are in standard layout";
        let disp = displacement.as_slice_mut().expect(contiguous);
        let seat = seat_track_acceleration.as_slice_mut().expect(contiguous);
        let force = mount_force.as_slice_mut().expect(contiguous);
        let w2 = -omega * omega;
        let n_in = x.ncols();
        assert_eq!(
            disp.len(),
            x.nrows() * n_in,
            "displacement has shape (n_dof, n_inputs)"
        );
        assert_eq!(
            seat.len(),
            self.seat.len() * n_in,
            "seat tracks have shape (n_seat, n_inputs)"
        );
        assert_eq!(
            force.len(),
            (self.force.offsets.len().max(1) - 1) * n_in,
            "mount forces have shape (n_mounts, 3, n_inputs)"
        );
        for j in 0..n_in {
            for (i, &v) in x.col_as_slice(j).iter().enumerate() {
                disp[i * n_in + j] = v;
            }
        }
        // Seat tracks and forces read X row-wise from `disp`: each DOF's
        // inputs are contiguous there, so the inner loops run over inputs.
        let x_row = |d: usize| &disp[d * n_in..(d + 1) * n_in];
        for (s, c) in self.seat.iter().enumerate() {
            let (z, rx, ry) = (x_row(BODY_Z), x_row(BODY_RX), x_row(BODY_RY));
            for (j, out) in seat[s * n_in..(s + 1) * n_in].iter_mut().enumerate() {
                *out = (z[j] * c[0] + rx[j] * c[1] + ry[j] * c[2]) * w2;
            }
        }
        for (r, row) in self.force.rows().enumerate() {
            let out = &mut force[r * n_in..(r + 1) * n_in];
            out.fill(Complex64::new(0.0, 0.0));
            for &(d, k, c) in row {
                let coef = Complex64::new(k, omega * c);
                for (o, &x) in out.iter_mut().zip(x_row(d)) {
                    *o += coef * x;
                }
            }
        }
        let f = omega / TAU;
        for t in &self.force_terms {
            for j in 0..n_in {
                let s = t.local_force(f, |d| x_row(d)[j]);
                for (r, &e) in t.axis.iter().enumerate() {
                    force[(3 * t.mount + r) * n_in + j] += s * e;
                }
            }
        }
        for (h, k) in self.hydraulic.iter().enumerate() {
            hydraulic_stiffness[h] = match k {
                HydraulicStiffness::Lumped(mh) => {
                    hydraulic_mount::axial_dynamic_stiffness(&mh.0, &mh.1, omega)
                }
                HydraulicStiffness::Measured(k) => k.at(f),
            };
        }
    }
}

impl OutputMaps {
    /// The one value of `response` at angular frequency `omega` (rad/s) from
    /// one input's DOF solution `x` (n_dof): only that response is formed.
    /// `response` must lie inside [`OutputMaps::labels`] (see
    /// [`ResponseId::check`]). Allocates nothing.
    pub fn value(&self, omega: f64, response: ResponseId, x: &[Complex64]) -> Complex64 {
        let w2 = -omega * omega;
        match response {
            ResponseId::Displacement(d) => x[d],
            ResponseId::Acceleration(d) => x[d] * w2,
            ResponseId::SeatTrack(s) => {
                let c = self.seat[s];
                (x[BODY_Z] * c[0] + x[BODY_RX] * c[1] + x[BODY_RY] * c[2]) * w2
            }
            ResponseId::MountForce { mount, axis } => {
                let f = omega / TAU;
                let real: Complex64 = self
                    .force
                    .row(3 * mount + axis)
                    .iter()
                    .map(|&(d, k, c)| Complex64::new(k, omega * c) * x[d])
                    .sum();
                let mut terms = self
                    .force_terms
                    .iter()
                    .filter(|t| t.mount == mount)
                    .peekable();
                if terms.peek().is_none() {
                    return real;
                }
                real + terms
                    .map(|t| t.local_force(f, |d| x[d]) * t.axis[axis])
                    .sum::<Complex64>()
            }
        }
    }
}

impl OutputMaps {
    /// `response` as linear rows of one input's DOF solution `x` times
    /// powers of `s = j w`: its value is `sum_p s^p (rows[p] . x)`, each row
    /// sparse `(dof, coefficient)` (displacement: `p = 0`; accelerations and
    /// seat tracks: `p = 2`; a mount force: its `k` row at `p = 0` and its
    /// `c` row at `p = 1`). `None` for a mount force with
    /// frequency-dependent terms. `response` must lie inside the labels.
    pub fn polynomial_rows(&self, response: ResponseId) -> Option<[Vec<(usize, f64)>; 3]> {
        let mut rows: [Vec<(usize, f64)>; 3] = Default::default();
        match response {
            ResponseId::Displacement(d) => rows[0].push((d, 1.0)),
            ResponseId::Acceleration(d) => rows[2].push((d, 1.0)),
            ResponseId::SeatTrack(s) => {
                rows[2].extend([BODY_Z, BODY_RX, BODY_RY].into_iter().zip(self.seat[s]))
            }
            ResponseId::MountForce { mount, axis } => {
                if self.force_terms.iter().any(|t| t.mount == mount) {
                    return None;
                }
                for &(d, k, c) in self.force.row(3 * mount + axis) {
                    rows[0].push((d, k));
                    rows[1].push((d, c));
                }
            }
        }
        Some(rows)
    }
}

/// The labels of `model`'s outputs.
pub fn labels_of(model: &Model) -> Labels {
    Labels {
        dofs: model.dofs().names().to_vec(),
        dof_kinds: model.dofs().kinds().to_vec(),
        inputs: model.input_names(),
        input_kinds: InputKind::of(model),
        seat_tracks: model.seat_tracks().iter().map(|s| s.name.clone()).collect(),
        mounts: model.mounts().iter().map(|m| m.name.clone()).collect(),
        hydraulic_mounts: model
            .mounts()
            .iter()
            .filter(|m| m.is_hydraulic())
            .map(|m| m.name.clone())
            .collect(),
    }
}
