//! The maps from the DOF solution `X` (n_dof x n_inputs) of one frequency to
//! every reported output, precomputed once per model so the per-frequency
//! work is a few short dot products and no allocation.

use super::{layout, InputKind, Labels, ResponseId};
use crate::assembly::FrequencyDependentTerm;
use crate::element::{self, hydraulic_mount, kinematics, link, mount_rotation};
use crate::model::{ComplexStiffness, DofKind, Hydraulic, Model, Mount, BODY_RX, BODY_RY, BODY_Z};
use faer::Mat;
use nalgebra::{DMatrix, Vector3};
use ndarray::{ArrayViewMut1, ArrayViewMut2, ArrayViewMut3};
use num_complex::Complex64;
use std::f64::consts::TAU;

/// One frequency's outputs, views into a [`super::FrequencyResponse`] or a caller's buffers.
pub struct FrequencyOutputsMut<'a> {
    /// (n_dof, n_inputs).
    pub displacement: ArrayViewMut2<'a, Complex64>,
    /// (n_seat_tracks, n_inputs).
    pub seat_track_acceleration: ArrayViewMut2<'a, Complex64>,
    /// (n_microphones, n_inputs): none in an assembled model's maps.
    pub sound_pressure: ArrayViewMut2<'a, Complex64>,
    /// (n_mounts, 3, n_inputs).
    pub mount_force: ArrayViewMut3<'a, Complex64>,
    /// ([`Labels::connection_rows`], n_inputs), rows in [`layout`].
    pub connection: ArrayViewMut2<'a, Complex64>,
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
    /// Pushes the rows of `k + j w c`, both n_rows x n_dof (`c = None`: zero).
    fn push_dense(&mut self, k: &DMatrix<f64>, c: Option<&DMatrix<f64>>) {
        for r in 0..k.nrows() {
            let c_of = |d: usize| c.map_or(0.0, |c| c[(r, d)]);
            self.push_row(
                (0..k.ncols())
                    .filter(|&d| k[(r, d)] != 0.0 || c_of(d) != 0.0)
                    .map(|d| (d, k[(r, d)], c_of(d))),
            );
        }
    }
    fn push_empty(&mut self, n: usize) {
        for _ in 0..n {
            self.push_row([]);
        }
    }
    fn len(&self) -> usize {
        self.offsets.len().saturating_sub(1)
    }
    fn rows(&self) -> impl Iterator<Item = &[(usize, f64, f64)]> {
        (0..self.len()).map(|r| self.row(r))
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

/// A coordinate with a complex stiffness: it adds `(k*(f) - k_static) (b . X)`
/// to connection row `row` (a mount's force or moment in its axes, a link's
/// axial force).
#[derive(Debug, Clone)]
struct RowTerm {
    row: usize,
    b: Vec<(usize, f64)>,
    stiffness: ComplexStiffness,
}

impl RowTerm {
    /// `(k*(f) - k_static) (b . x)` for one input's solution `x(d)`.
    fn value(&self, f: f64, x: impl Fn(usize) -> Complex64) -> Complex64 {
        let s: Complex64 = self.b.iter().map(|&(d, v)| x(d) * v).sum();
        self.stiffness.beyond_static(f) * s
    }
}

/// What turns a mount's rows into VCS and into the resultant.
#[derive(Debug, Clone)]
struct MountFrame {
    /// `axes[r][c]`: VCS component `r` of local axis `c` (u, v, w).
    axes: [[f64; 3]; 3],
    /// Mount point minus the resultant's reference point, m.
    lever: [f64; 3],
}

/// What turns a link's axial row into VCS and into the resultant.
#[derive(Debug, Clone)]
struct LinkFrame {
    /// Unit vector from the powertrain point to the body point (u).
    direction: [f64; 3],
    /// Body point minus the resultant's reference point, m.
    lever: [f64; 3],
}

/// `a x b`.
fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// Precomputed output maps of a model.
///
/// The mount and link outputs come from linear rows of the DOF solution
/// (`rows`, [`Labels::connection_rows`] of them, in [`layout`]'s order but
/// with a mount's moment in its own axes and a link's VCS and the
/// resultant's rows empty): every connection response is a fixed linear
/// combination of them (one statement each, in `OutputMaps::combination`), an isolation a ratio
/// of two.
#[derive(Debug, Clone)]
pub struct OutputMaps {
    labels: Labels,
    /// Per seat track, coefficients on body z, rx, ry: `(1, y - y_b, -(x - x_b))`.
    seat: Vec<[f64; 3]>,
    /// The connection rows from the real (static) matrices.
    rows: SparseRows,
    /// The frequency-dependent rest of the connection rows.
    terms: Vec<RowTerm>,
    mount_frames: Vec<MountFrame>,
    link_frames: Vec<LinkFrame>,
    /// [`OutputMaps::combination`] of the responses stored as formed from
    /// the rows, once, for the sweep.
    derived: Derived,
    hydraulic: Vec<HydraulicStiffness>,
}

/// Terms `(row, coefficient)` of a linear combination of connection rows.
type Terms = Vec<(usize, f64)>;

/// The combinations [`OutputMaps::write`] forms from the rows: the
/// resultant (force then moment), each mount's VCS force, each moment of a
/// mount with rotational rates (`None` without: its rows stay zero).
#[derive(Debug, Clone, Default)]
struct Derived {
    resultant: Vec<Terms>,
    mount_force: Vec<[Terms; 3]>,
    mount_moment: Vec<Option<[Terms; 3]>>,
}

impl OutputMaps {
    /// The maps of `model`.
    pub fn new(model: &Model) -> Self {
        let labels = labels_of(model);
        // Seat tracks are body points: a model without a body has none.
        let seat = match model.body() {
            Some(b) => model
                .seat_tracks()
                .iter()
                .map(|s| [1.0, s.position[1] - b.cog.y, -(s.position[0] - b.cog.x)])
                .collect(),
            None => Vec::new(),
        };
        // Moments and the resultant are about the body's centre of gravity
        // (the powertrain's on rigid ground).
        let reference = model.body().map_or(model.powertrain().cog, |b| b.cog);
        let lever = |p: &Vector3<f64>| [0, 1, 2].map(|r| p[r] - reference[r]);
        let mut rows = SparseRows::default();
        let mut terms = Vec::new();
        let mut mount_frames = Vec::new();
        for (i, m) in model.mounts().iter().enumerate() {
            let lowered = element::lower_mount(model, i);
            // The module invariant of `rubber_mount`: rows 0-2 of the
            // lowering are the mount's deformation and local force.
            let b = lowered.b.rows(0, 3).into_owned();
            let force_k = lowered.stiffness.rows(0, 3) * &lowered.b;
            let force_c = lowered.damping.rows(0, 3) * &lowered.b;
            rows.push_dense(&force_k, Some(&force_c));
            for (a, k) in &lowered.complex_stiffness {
                debug_assert!(*a < 3, "a mount's complex stiffness is on a force row");
                let t = FrequencyDependentTerm::of_row(&lowered.b, *a, k.clone());
                terms.push(RowTerm {
                    row: labels.mount_row(i, layout::FORCE + a),
                    b: t.b,
                    stiffness: t.stiffness,
                });
            }
            match mount_rotation::lower(model, i) {
                Some(rot) => {
                    let moment_k = &rot.stiffness * &rot.b;
                    let moment_c = &rot.damping * &rot.b;
                    rows.push_dense(&moment_k, Some(&moment_c));
                    for (a, k) in &rot.complex_stiffness {
                        let t = FrequencyDependentTerm::of_row(&rot.b, *a, k.clone());
                        terms.push(RowTerm {
                            row: labels.mount_row(i, layout::MOMENT + a),
                            b: t.b,
                            stiffness: t.stiffness,
                        });
                    }
                }
                None => rows.push_empty(3),
            }
            rows.push_dense(&b, None);
            let rt = DMatrix::from_column_slice(3, 3, m.axes.transpose().as_slice());
            rows.push_dense(&(rt * kinematics::body_point(model, &m.position)), None);
            mount_frames.push(MountFrame {
                axes: [0, 1, 2].map(|r| [0, 1, 2].map(|c| m.axes[(r, c)])),
                lever: lever(&m.position),
            });
        }
        let mut link_frames = Vec::new();
        for (i, l) in model.links().iter().enumerate() {
            // The lowering's coordinate is the elongation; the deflection
            // (powertrain side minus body side, along u) is its negative,
            // and the force on the body along u is k times the deflection.
            let lowered = link::lower(model, i);
            let deflection = -&lowered.b;
            rows.push_empty(layout::LINK_AXIAL);
            rows.push_dense(
                &(&deflection * lowered.stiffness[(0, 0)]),
                Some(&(&deflection * lowered.damping[(0, 0)])),
            );
            rows.push_dense(&deflection, None);
            for (a, k) in &lowered.complex_stiffness {
                let t = FrequencyDependentTerm::of_row(&deflection, *a, k.clone());
                terms.push(RowTerm {
                    row: labels.link_row(i, layout::LINK_AXIAL),
                    b: t.b,
                    stiffness: t.stiffness,
                });
            }
            link_frames.push(LinkFrame {
                direction: [0, 1, 2].map(|r| l.direction[r]),
                lever: lever(&l.body_point),
            });
        }
        if labels.has_connections() {
            rows.push_empty(layout::RESULTANT_ROWS);
        }
        debug_assert_eq!(rows.len(), labels.connection_rows());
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
        let mut maps = Self {
            labels,
            seat,
            rows,
            terms,
            mount_frames,
            link_frames,
            derived: Derived::default(),
            hydraulic,
        };
        maps.derived = maps.derive();
        maps
    }

    /// The combinations [`OutputMaps::write`] forms (see [`Derived`]).
    fn derive(&self) -> Derived {
        // Rows that are zero (a mount's moment without rotational rates)
        // add nothing: left out.
        let zero = |r: usize| self.rows.row(r).is_empty() && !self.terms.iter().any(|t| t.row == r);
        let terms = |id: ResponseId| {
            let mut t = Terms::new();
            self.combination(id, |r, c| {
                if c != 0.0 && !zero(r) {
                    t.push((r, c))
                }
            });
            t
        };
        let labels = &self.labels;
        let resultant = if labels.has_connections() {
            (0..3)
                .map(|k| terms(ResponseId::ResultantForce(k)))
                .chain((0..3).map(|k| terms(ResponseId::ResultantMoment(k))))
                .collect()
        } else {
            Vec::new()
        };
        let n = self.mount_frames.len();
        Derived {
            resultant,
            mount_force: (0..n)
                .map(|mount| [0, 1, 2].map(|axis| terms(ResponseId::MountForce { mount, axis })))
                .collect(),
            mount_moment: (0..n)
                .map(|mount| {
                    labels.mount_has_moment(mount).then(|| {
                        [0, 1, 2].map(|axis| terms(ResponseId::MountMoment { mount, axis }))
                    })
                })
                .collect(),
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
                microphones: Vec::new(),
                mounts: Vec::new(),
                mount_moments: Vec::new(),
                links: Vec::new(),
                body: false,
                hydraulic_mounts: Vec::new(),
            },
            seat: Vec::new(),
            rows: SparseRows::default(),
            terms: Vec::new(),
            mount_frames: Vec::new(),
            link_frames: Vec::new(),
            derived: Derived::default(),
            hydraulic: Vec::new(),
        }
    }

    /// The same maps without the mount and link outputs: responses made
    /// with them have none (`labels.mounts` and `labels.links` empty,
    /// `mount_force` of shape `(n_freq, 0, 3, n_inputs)`, `connection` of
    /// `(n_freq, 0, n_inputs)`), for sweeps that need only the DOFs and
    /// seat tracks.
    pub fn without_mount_forces(&self) -> Self {
        let mut maps = self.clone();
        maps.rows = SparseRows::default();
        maps.terms.clear();
        maps.mount_frames.clear();
        maps.link_frames.clear();
        maps.derived = Derived::default();
        maps.labels.mounts.clear();
        maps.labels.mount_moments.clear();
        maps.labels.links.clear();
        maps
    }

    /// The same maps for input `input` alone (labels with that one input).
    ///
    /// # Panics
    /// If `input` is not below the number of inputs.
    pub fn for_input(&self, input: usize) -> Self {
        self.for_inputs(&[input])
    }

    /// The same maps for the inputs `inputs` alone, in that order.
    ///
    /// # Panics
    /// If an input is not below the number of inputs.
    pub fn for_inputs(&self, inputs: &[usize]) -> Self {
        let mut maps = self.clone();
        maps.labels.inputs = inputs
            .iter()
            .map(|&i| self.labels.inputs[i].clone())
            .collect();
        maps.labels.input_kinds = inputs.iter().map(|&i| self.labels.input_kinds[i]).collect();
        maps
    }

    /// Axis labels of the outputs.
    pub fn labels(&self) -> &Labels {
        &self.labels
    }

    /// Calls `push(row, coefficient)` for the connection rows of which the
    /// linear connection response `response` is the sum `sum coefficient
    /// row` (the one statement of each mount, link and resultant response
    /// in terms of the rows; nothing for a DOF, seat-track or isolation
    /// response).
    fn combination(&self, response: ResponseId, mut push: impl FnMut(usize, f64)) {
        use layout::{DEFLECTION, FORCE, LINK_AXIAL, LINK_DEFLECTION, MOMENT};
        use ResponseId::*;
        let labels = &self.labels;
        let mount_vcs = |m: usize, offset: usize, axis: usize, push: &mut dyn FnMut(usize, f64)| {
            for c in 0..3 {
                push(
                    labels.mount_row(m, offset + c),
                    self.mount_frames[m].axes[axis][c],
                );
            }
        };
        match response {
            MountForce { mount, axis } => mount_vcs(mount, FORCE, axis, &mut push),
            MountMoment { mount, axis } => mount_vcs(mount, MOMENT, axis, &mut push),
            MountForceLocal { mount, axis } => push(labels.mount_row(mount, FORCE + axis), 1.0),
            MountDeflection { mount, axis } => {
                push(labels.mount_row(mount, DEFLECTION + axis), 1.0)
            }
            LinkForce { link, axis } => {
                let scale = self.link_frames[link].direction.get(axis).copied();
                push(labels.link_row(link, LINK_AXIAL), scale.unwrap_or(1.0))
            }
            LinkDeflection(link) => push(labels.link_row(link, LINK_DEFLECTION), 1.0),
            ResultantForce(k) => {
                for m in 0..self.mount_frames.len() {
                    mount_vcs(m, FORCE, k, &mut push);
                }
                for (l, frame) in self.link_frames.iter().enumerate() {
                    push(labels.link_row(l, LINK_AXIAL), frame.direction[k]);
                }
            }
            ResultantMoment(k) => {
                // sum r x F + M: the lever arm crossed with each local axis
                for (m, frame) in self.mount_frames.iter().enumerate() {
                    for c in 0..3 {
                        let axis = [0, 1, 2].map(|r| frame.axes[r][c]);
                        push(labels.mount_row(m, FORCE + c), cross(frame.lever, axis)[k]);
                    }
                    mount_vcs(m, MOMENT, k, &mut push);
                }
                for (l, frame) in self.link_frames.iter().enumerate() {
                    let arm = cross(frame.lever, frame.direction)[k];
                    push(labels.link_row(l, LINK_AXIAL), arm);
                }
            }
            Displacement(_)
            | Acceleration(_)
            | SeatTrack(_)
            | SoundPressure(_)
            | MountIsolation { .. } => {}
        }
    }

    /// A connection response from the values of the rows, `row(r)`: its
    /// [`OutputMaps::combination`], or an isolation's ratio.
    fn connection_value(
        &self,
        response: ResponseId,
        row: impl Fn(usize) -> Complex64,
    ) -> Complex64 {
        if let ResponseId::MountIsolation { mount, axis } = response {
            let l = &self.labels;
            return layout::isolation_ratio(
                row(l.mount_row(mount, layout::DEFLECTION + axis)),
                row(l.mount_row(mount, layout::BODY_SIDE + axis)),
            );
        }
        let mut total = Complex64::new(0.0, 0.0);
        self.combination(response, |r, coef| total += row(r) * coef);
        total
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
            mut connection,
            mut hydraulic_stiffness,
            // An assembled model has no microphones.
            sound_pressure: _,
        } = out;
        let contiguous = "output views are in standard layout";
        let disp = displacement.as_slice_mut().expect(contiguous);
        let seat = seat_track_acceleration.as_slice_mut().expect(contiguous);
        let force = mount_force.as_slice_mut().expect(contiguous);
        let conn = connection.as_slice_mut().expect(contiguous);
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
            3 * self.mount_frames.len() * n_in,
            "mount forces have shape (n_mounts, 3, n_inputs)"
        );
        assert_eq!(
            conn.len(),
            self.rows.len() * n_in,
            "connection outputs have shape (n_rows, n_inputs)"
        );
        for j in 0..n_in {
            for (i, &v) in x.col_as_slice(j).iter().enumerate() {
                disp[i * n_in + j] = v;
            }
        }
        // Seat tracks and rows read X row-wise from `disp`: each DOF's
        // inputs are contiguous there, so the inner loops run over inputs.
        let x_row = |d: usize| &disp[d * n_in..(d + 1) * n_in];
        for (s, c) in self.seat.iter().enumerate() {
            let (z, rx, ry) = (x_row(BODY_Z), x_row(BODY_RX), x_row(BODY_RY));
            for (j, out) in seat[s * n_in..(s + 1) * n_in].iter_mut().enumerate() {
                *out = (z[j] * c[0] + rx[j] * c[1] + ry[j] * c[2]) * w2;
            }
        }
        for (r, row) in self.rows.rows().enumerate() {
            let out = &mut conn[r * n_in..(r + 1) * n_in];
            out.fill(Complex64::new(0.0, 0.0));
            for &(d, k, c) in row {
                let coef = Complex64::new(k, omega * c);
                for (o, &x) in out.iter_mut().zip(x_row(d)) {
                    *o += coef * x;
                }
            }
        }
        let f = omega / TAU;
        for t in &self.terms {
            for j in 0..n_in {
                conn[t.row * n_in + j] += t.value(f, |d| x_row(d)[j]);
            }
        }
        // The rows stored as they are formed from the rows as computed (the
        // resultant, a mount's VCS force and moment, a link's VCS force),
        // each input's values at once; the resultant first, while the
        // moments are still in mount axes. `sum` adds `terms` of `rows`.
        let sum = |terms: &Terms, rows: &[Complex64], out: &mut [Complex64]| {
            out.fill(Complex64::new(0.0, 0.0));
            for &(r, c) in terms {
                for (o, &v) in out.iter_mut().zip(&rows[r * n_in..(r + 1) * n_in]) {
                    *o += v * c;
                }
            }
        };
        let labels = &self.labels;
        if labels.has_connections() {
            let (rows, resultant) = conn.split_at_mut(labels.resultant_row(0) * n_in);
            for (k, terms) in self.derived.resultant.iter().enumerate() {
                sum(terms, rows, &mut resultant[k * n_in..(k + 1) * n_in]);
            }
        }
        for (mount, axes) in self.derived.mount_force.iter().enumerate() {
            for (axis, terms) in axes.iter().enumerate() {
                let at = (3 * mount + axis) * n_in;
                sum(terms, conn, &mut force[at..at + n_in]);
            }
        }
        for (mount, moment) in self.derived.mount_moment.iter().enumerate() {
            let Some(axes) = moment else { continue };
            for j in 0..n_in {
                let vcs: [Complex64; 3] = std::array::from_fn(|axis| {
                    axes[axis]
                        .iter()
                        .map(|&(r, c)| conn[r * n_in + j] * c)
                        .sum()
                });
                for (axis, v) in vcs.into_iter().enumerate() {
                    conn[labels.mount_row(mount, layout::MOMENT + axis) * n_in + j] = v;
                }
            }
        }
        for (link, frame) in self.link_frames.iter().enumerate() {
            let block = &mut conn
                [labels.link_row(link, 0) * n_in..labels.link_row(link, layout::LINK_ROWS) * n_in];
            let (vcs, rest) = block.split_at_mut(layout::LINK_AXIAL * n_in);
            let axial = &rest[..n_in];
            for (axis, out) in vcs.chunks_exact_mut(n_in).enumerate() {
                for (o, &a) in out.iter_mut().zip(axial) {
                    *o = a * frame.direction[axis];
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
    /// Connection row `r` at angular frequency `omega` from one input's
    /// DOF solution `x`.
    fn row_value(&self, omega: f64, r: usize, x: &[Complex64]) -> Complex64 {
        let real: Complex64 = self
            .rows
            .row(r)
            .iter()
            .map(|&(d, k, c)| Complex64::new(k, omega * c) * x[d])
            .sum();
        let f = omega / TAU;
        real + self
            .terms
            .iter()
            .filter(|t| t.row == r)
            .map(|t| t.value(f, |d| x[d]))
            .sum::<Complex64>()
    }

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
            _ => self.connection_value(response, |r| self.row_value(omega, r, x)),
        }
    }

    /// `response` as linear rows of one input's DOF solution `x` times
    /// powers of `s = j w`: its value is `sum_p s^p (rows[p] . x)`, each row
    /// sparse `(dof, coefficient)` (displacement: `p = 0`; accelerations and
    /// seat tracks: `p = 2`; a mount or link response: its `k` row at
    /// `p = 0` and its `c` row at `p = 1`). `None` for a response with
    /// frequency-dependent terms, and for an isolation (a ratio).
    /// `response` must lie inside the labels.
    pub fn polynomial_rows(&self, response: ResponseId) -> Option<[Vec<(usize, f64)>; 3]> {
        let mut rows: [Vec<(usize, f64)>; 3] = Default::default();
        match response {
            ResponseId::Displacement(d) => rows[0].push((d, 1.0)),
            ResponseId::Acceleration(d) => rows[2].push((d, 1.0)),
            ResponseId::SeatTrack(s) => {
                rows[2].extend([BODY_Z, BODY_RX, BODY_RY].into_iter().zip(self.seat[s]))
            }
            ResponseId::MountIsolation { .. } => return None,
            _ => {
                let mut frequency_dependent = false;
                self.combination(response, |r, coef| {
                    frequency_dependent |= self.terms.iter().any(|t| t.row == r);
                    for &(d, k, c) in self.rows.row(r) {
                        rows[0].push((d, k * coef));
                        rows[1].push((d, c * coef));
                    }
                });
                if frequency_dependent {
                    return None;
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
        microphones: Vec::new(),
        mounts: model.mounts().iter().map(|m| m.name.clone()).collect(),
        mount_moments: model
            .mounts()
            .iter()
            .map(|m| m.rotational.is_some())
            .collect(),
        links: model.links().iter().map(|l| l.name.clone()).collect(),
        body: model.body().is_some(),
        hydraulic_mounts: model
            .mounts()
            .iter()
            .filter(|m| m.is_hydraulic())
            .map(|m| m.name.clone())
            .collect(),
    }
}
