//! Frequency-response results and the outputs formed from the DOF solution.
//!
//! Axes are fixed and never squeezed: `(frequency, output, input)`, with
//! labels for both. The inputs are the wheels, then the engine excitations
//! ([`InputKind`]); units below are per unit road displacement under a
//! wheel, and per N or N m for an excitation (`m/N`, `(m/s^2)/(N m)`, `N/N`:
//! [`Labels::response_unit`]):
//! - `displacement`: m/m (rad/m for rotations, m/m for fluid displacement),
//! - `acceleration = -w^2 displacement`: (m/s^2)/m ((rad/s^2)/m), formed on
//!   demand ([`FrequencyResponse::acceleration`]): it is derived, not stored,
//! - `seat_track_acceleration`: vertical acceleration of body points, formed
//!   as the complex combination `A_z + A_rx (y - y_b) - A_ry (x - x_b)`,
//!   (m/s^2)/m,
//! - `sound_pressure`: each microphone of a body given by FRFs, Pa/m,
//! - `mount_force`: force each mount puts on the body, VCS x, y, z, N/m,
//! - `connection`: per mount its force on the body in its own axes, its
//!   moment on the body, its deflection and the body-side motion of its
//!   point; per link its force and deflection; the resultant force and
//!   moment of all of them on the body (rows in [`layout`]; read them by
//!   name, [`ResponseId`], with [`FrequencyResponse::value`]),
//! - `hydraulic_stiffness`: each hydraulic mount's axial dynamic stiffness
//!   with the body held fixed, N/m (input-independent).

//!
//! This module holds result data only and solves nothing: the solver
//! ([`crate::solve`]) writes into it, and analyses that solve again
//! (peaks, comparisons: [`crate::analysis`]) read it.

mod id;
mod input;
pub mod layout;
mod outputs;

pub use id::ResponseId;
pub use input::{InputKind, Quantity};
pub use outputs::{labels_of, FrequencyOutputsMut, OutputMaps};

use crate::error::Error;
use crate::model::DofKind;
use ndarray::{
    Array, Array2, Array3, Array4, ArrayViewMut2, ArrayViewMut3, ArrayViewMut4, Axis, Dimension,
    Ix2, Ix3, Ix4,
};
use num_complex::Complex64;
use std::f64::consts::TAU;

/// Phase (or loss angle) of a complex value, degrees: `atan2(Im, Re)`, in
/// `(-180, 180]`. The one phase function: `frf.csv`'s `phase_deg` and a
/// mount's `loss_angle_deg` are both this.
pub fn phase_deg(z: Complex64) -> f64 {
    z.im.atan2(z.re).to_degrees()
}

/// Bytes of a complex array of `shape`, `None` on overflow.
fn bytes_of(shape: &[usize]) -> Option<u128> {
    shape
        .iter()
        .try_fold(std::mem::size_of::<Complex64>() as u128, |acc, &d| {
            acc.checked_mul(d as u128)
        })
}

/// An all-zero array of `shape`, allocated fallibly (`None` when the element
/// count overflows `usize` or the allocation fails).
fn try_zeros_array<D: Dimension>(shape: D) -> Option<Array<Complex64, D>> {
    let len = shape
        .slice()
        .iter()
        .try_fold(1usize, |acc, &d| acc.checked_mul(d))?;
    Array::from_shape_vec(shape, try_zeroed_vec(len)?).ok()
}

/// `len` zeros in memory from the allocator's `alloc_zeroed` (`None` when it
/// cannot be had). Large blocks come from the OS already zero, so a result
/// of gigabytes costs no time until the sweep writes it; writing the zeros
/// first (`Vec::resize`) took seconds that no Ctrl-C could interrupt.
fn try_zeroed_vec(len: usize) -> Option<Vec<Complex64>> {
    let layout = std::alloc::Layout::array::<Complex64>(len).ok()?;
    if layout.size() == 0 {
        return Some(Vec::new());
    }
    // SAFETY: the layout has a non-zero size. All-zero bytes are a valid
    // Complex64 (two f64 zeros), so all `len` elements are initialised. The
    // memory comes from the global allocator with the layout of a
    // `Vec<Complex64>` of capacity `len`, so the Vec may own and free it.
    unsafe {
        let ptr = std::alloc::alloc_zeroed(layout).cast::<Complex64>();
        if ptr.is_null() {
            return None;
        }
        Some(Vec::from_raw_parts(ptr, len, len))
    }
}

/// Labels of a response's axes.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Labels {
    /// DOF names, axis 1 of `displacement` and `acceleration`.
    pub dofs: Vec<String>,
    /// Kind of each DOF (rotation or translation, of which body), as `dofs`.
    pub dof_kinds: Vec<DofKind>,
    /// Input names, the last axis of every input-dependent array: the
    /// wheels (road inputs `0..n_wheels`), then the excitations.
    pub inputs: Vec<String>,
    /// Kind of each input, as `inputs` (its unit: m, N or N m).
    pub input_kinds: Vec<InputKind>,
    /// Seat-track names, axis 1 of `seat_track_acceleration`.
    pub seat_tracks: Vec<String>,
    /// Microphone names (receivers of sound pressure of a body given by
    /// FRFs), axis 1 of `sound_pressure`; none for an assembled model.
    pub microphones: Vec<String>,
    /// Mount names, axis 1 of `mount_force`.
    pub mounts: Vec<String>,
    /// Per mount, whether it has rotational rates (and so a moment on the
    /// body), as `mounts`.
    pub mount_moments: Vec<bool>,
    /// Link names.
    pub links: Vec<String>,
    /// Whether the model has a body (else its mounts and links sit on
    /// rigid ground: no isolation, and the resultant is on the ground).
    pub body: bool,
    /// Hydraulic-mount names, axis 1 of `hydraulic_stiffness`.
    pub hydraulic_mounts: Vec<String>,
}

/// The response of a model over a list of frequencies.
#[derive(Debug, Clone, PartialEq)]
pub struct FrequencyResponse {
    /// Frequencies, Hz, as given.
    pub frequency_hz: Vec<f64>,
    /// Axis labels.
    pub labels: Labels,
    /// (n_freq, n_dof, n_inputs), m/m or rad/m.
    pub displacement: Array3<Complex64>,
    /// (n_freq, n_seat_tracks, n_inputs), (m/s^2)/m.
    pub seat_track_acceleration: Array3<Complex64>,
    /// (n_freq, n_microphones, n_inputs), Pa/m.
    pub sound_pressure: Array3<Complex64>,
    /// (n_freq, n_mounts, 3, n_inputs), N/m, VCS x, y, z, on the body.
    pub mount_force: Array4<Complex64>,
    /// (n_freq, [`Labels::connection_rows`], n_inputs): the mounts', links'
    /// and resultant's outputs ([`layout`]), N/m, (N m)/m, m/m.
    pub connection: Array3<Complex64>,
    /// (n_freq, n_hydraulic_mounts), N/m, body held fixed.
    pub hydraulic_stiffness: Array2<Complex64>,
}

/// The rows of a [`FrequencyResponse`] for a run of consecutive
/// frequencies, every array's axis 0 cut to that run: what one worker of a
/// parallel sweep writes ([`FrequencyResponse::row_blocks_mut`]).
#[derive(Debug)]
pub(crate) struct RowBlock<'a> {
    /// The run's frequencies, Hz.
    pub frequency_hz: &'a [f64],
    pub displacement: ArrayViewMut3<'a, Complex64>,
    pub seat_track_acceleration: ArrayViewMut3<'a, Complex64>,
    pub sound_pressure: ArrayViewMut3<'a, Complex64>,
    pub mount_force: ArrayViewMut4<'a, Complex64>,
    pub connection: ArrayViewMut3<'a, Complex64>,
    pub hydraulic_stiffness: ArrayViewMut2<'a, Complex64>,
}

impl FrequencyResponse {
    /// The response cut into blocks of `block` consecutive frequencies (the
    /// last one shorter), each holding its rows of every array: disjoint
    /// mutable views, so that blocks can be written in parallel.
    pub(crate) fn row_blocks_mut(&mut self, block: usize) -> Vec<RowBlock<'_>> {
        let Self {
            frequency_hz,
            displacement,
            seat_track_acceleration,
            sound_pressure,
            mount_force,
            connection,
            hydraulic_stiffness,
            ..
        } = self;
        frequency_hz
            .chunks(block)
            .zip(displacement.axis_chunks_iter_mut(Axis(0), block))
            .zip(seat_track_acceleration.axis_chunks_iter_mut(Axis(0), block))
            .zip(sound_pressure.axis_chunks_iter_mut(Axis(0), block))
            .zip(mount_force.axis_chunks_iter_mut(Axis(0), block))
            .zip(connection.axis_chunks_iter_mut(Axis(0), block))
            .zip(hydraulic_stiffness.axis_chunks_iter_mut(Axis(0), block))
            .map(|((((((f, d), s), p), m), c), h)| RowBlock {
                frequency_hz: f,
                displacement: d,
                seat_track_acceleration: s,
                sound_pressure: p,
                mount_force: m,
                connection: c,
                hydraulic_stiffness: h,
            })
            .collect()
    }

    /// All-zero arrays for `n_freq` frequencies with these labels.
    ///
    /// # Panics
    /// If the result cannot be allocated; [`FrequencyResponse::try_zeros`]
    /// returns an error instead.
    pub fn zeros(frequency_hz: Vec<f64>, labels: Labels) -> Self {
        Self::try_zeros(frequency_hz, labels).expect("the response fits in memory")
    }

    /// All-zero arrays for `n_freq` frequencies with these labels, allocated
    /// fallibly: [`Error::OutOfMemory`] (with the total size, computed with
    /// checked arithmetic) when they do not fit, never an abort.
    pub fn try_zeros(frequency_hz: Vec<f64>, labels: Labels) -> Result<Self, Error> {
        let nf = frequency_hz.len();
        let (nd, ni) = (labels.dofs.len(), labels.inputs.len());
        let nmic = labels.microphones.len();
        let (ns, nm, nh, nc) = (
            labels.seat_tracks.len(),
            labels.mounts.len(),
            labels.hydraulic_mounts.len(),
            labels.connection_rows(),
        );
        let shapes: [&[usize]; 6] = [
            &[nf, nd, ni],
            &[nf, ns, ni],
            &[nf, nmic, ni],
            &[nf, nm, 3, ni],
            &[nf, nc, ni],
            &[nf, nh],
        ];
        let bytes = shapes
            .iter()
            .try_fold(0u128, |acc, s| acc.checked_add(bytes_of(s)?))
            .unwrap_or(u128::MAX);
        let oom = || Error::OutOfMemory {
            bytes,
            advice: crate::error::OOM_FREQUENCIES,
        };
        Ok(Self {
            displacement: try_zeros_array(Ix3(nf, nd, ni)).ok_or_else(oom)?,
            seat_track_acceleration: try_zeros_array(Ix3(nf, ns, ni)).ok_or_else(oom)?,
            sound_pressure: try_zeros_array(Ix3(nf, nmic, ni)).ok_or_else(oom)?,
            mount_force: try_zeros_array(Ix4(nf, nm, 3, ni)).ok_or_else(oom)?,
            connection: try_zeros_array(Ix3(nf, nc, ni)).ok_or_else(oom)?,
            hydraulic_stiffness: try_zeros_array(Ix2(nf, nh)).ok_or_else(oom)?,
            frequency_hz,
            labels,
        })
    }

    /// The writable outputs of frequency `i`.
    pub fn at_mut(&mut self, i: usize) -> FrequencyOutputsMut<'_> {
        FrequencyOutputsMut {
            displacement: self.displacement.index_axis_mut(Axis(0), i),
            seat_track_acceleration: self.seat_track_acceleration.index_axis_mut(Axis(0), i),
            sound_pressure: self.sound_pressure.index_axis_mut(Axis(0), i),
            mount_force: self.mount_force.index_axis_mut(Axis(0), i),
            connection: self.connection.index_axis_mut(Axis(0), i),
            hydraulic_stiffness: self.hydraulic_stiffness.index_axis_mut(Axis(0), i),
        }
    }

    /// Every response id of this result, in the order of [`ResponseId::all`].
    pub fn response_ids(&self) -> Vec<ResponseId> {
        ResponseId::all(&self.labels)
    }

    /// Value of `response` for input `input` at frequency index `i`.
    ///
    /// # Panics
    /// If an index is out of range, as array indexing does; check ids from
    /// elsewhere with [`ResponseId::check`].
    pub fn value(&self, response: ResponseId, i: usize, input: usize) -> Complex64 {
        let labels = &self.labels;
        match response {
            ResponseId::Displacement(d) => self.displacement[[i, d, input]],
            ResponseId::Acceleration(d) => {
                self.displacement[[i, d, input]] * -(TAU * self.frequency_hz[i]).powi(2)
            }
            ResponseId::SeatTrack(s) => self.seat_track_acceleration[[i, s, input]],
            ResponseId::SoundPressure(m) => self.sound_pressure[[i, m, input]],
            ResponseId::MountForce { mount, axis } => self.mount_force[[i, mount, axis, input]],
            ResponseId::MountIsolation { .. } => {
                self.combined_value(response, i, |j| Complex64::new((j == input).into(), 0.0))
            }
            ResponseId::MountForceLocal { .. }
            | ResponseId::MountMoment { .. }
            | ResponseId::MountDeflection { .. }
            | ResponseId::LinkForce { .. }
            | ResponseId::LinkDeflection(_)
            | ResponseId::ResultantForce(_)
            | ResponseId::ResultantMoment(_) => {
                let row = labels.connection_row(response);
                self.connection[[i, row.expect("a row of `connection`"), input]]
            }
        }
    }

    /// Value of `response` at frequency index `i` under every input at
    /// once, input `j` with the complex weight `weight(j)` (an amplitude
    /// and its phase): `sum_j weight(j) H(j)` for a linear response; an
    /// isolation is the ratio of the combined motions of the mount's two
    /// sides (a ratio of sums, not a sum of ratios).
    ///
    /// # Panics
    /// As [`FrequencyResponse::value`].
    pub fn combined_value(
        &self,
        response: ResponseId,
        i: usize,
        weight: impl Fn(usize) -> Complex64,
    ) -> Complex64 {
        let n_in = self.labels.inputs.len();
        let sum = |row: usize| -> Complex64 {
            (0..n_in)
                .map(|j| self.connection[[i, row, j]] * weight(j))
                .sum()
        };
        match response {
            ResponseId::MountIsolation { mount, axis } => layout::isolation_ratio(
                sum(self.labels.mount_row(mount, layout::DEFLECTION + axis)),
                sum(self.labels.mount_row(mount, layout::BODY_SIDE + axis)),
            ),
            _ => (0..n_in)
                .map(|j| self.value(response, i, j) * weight(j))
                .sum(),
        }
    }

    /// Acceleration of every DOF, `-w^2 X`, (n_freq, n_dof, n_inputs),
    /// (m/s^2)/m or (rad/s^2)/m: formed from the displacement on each call.
    pub fn acceleration(&self) -> Array3<Complex64> {
        let mut a = self.displacement.clone();
        for (mut slab, f) in a.outer_iter_mut().zip(&self.frequency_hz) {
            let w2 = (TAU * f).powi(2);
            slab.mapv_inplace(|v| v * -w2);
        }
        a
    }

    /// Index of an input (wheel or excitation) by name.
    pub fn input_index(&self, name: &str) -> Option<usize> {
        self.labels.inputs.iter().position(|n| n == name)
    }
}
