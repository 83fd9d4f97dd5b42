//! Per-frequency solve of `D(w) X = K_u + j w C_u`, `D(w) = K - w^2 M + j w C`,
//! with faer's partial-pivot LU, and sweeps over a list of frequencies.
//!
//! DOFs that are mutually uncoupled (no K, M or C entry between any two of
//! them: in a vehicle, the unsprung masses and the fluid columns) are
//! eliminated first, each by its own scalar pivot `d_r`: the retained system
//! `S = D_AA - sum_r D_Ar D_rA / d_r` (9 x 9 for a vehicle) is then
//! factored with faer's partial-pivot LU and the eliminated DOFs follow by
//! back-substitution. This is exact block elimination; it is used only while
//! every pivot keeps the growth `max|D_Ar|^2 / |d_r|` below
//! [`CONDENSATION_GROWTH`] times `max|D|`, and the whole system is factored
//! otherwise (for example at the undamped resonance of an unsprung mass).
//!
//! Two levels, as in faer: [`Solver::solve_frequency`] writes one frequency's
//! outputs into caller buffers using a reusable [`Workspace`] and allocates
//! nothing; [`Solver::sweep`] allocates the result once and runs the in-place
//! call over the frequencies, serially or in parallel (rayon, one workspace
//! per block). Each frequency is computed by the same code on the same data
//! either way, so serial and parallel results are identical.

use crate::assembly::{assemble, SystemMatrices};
use crate::error::{ArgumentError, Error, SolveError};
pub use crate::frequency::check_frequencies;
use crate::model::Model;
use crate::response::{FrequencyOutputsMut, FrequencyResponse, OutputMaps};
use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::linalg::lu::partial_pivoting::{factor, solve};
use faer::reborrow::ReborrowMut;
use faer::{Mat, MatMut, Par};
use ndarray::{ArrayViewMut2, ArrayViewMut3, ArrayViewMut4, Axis};
use num_complex::Complex64;
use rayon::prelude::*;
use std::f64::consts::TAU;
use std::ops::ControlFlow;
use std::sync::atomic::{AtomicBool, Ordering};

/// How a sweep runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SweepOptions {
    /// Spread frequencies over rayon's thread pool.
    pub parallel: bool,
}

impl Default for SweepOptions {
    fn default() -> Self {
        Self { parallel: true }
    }
}

/// Frequencies per work block of a sweep (one workspace, one progress tick).
pub const BLOCK: usize = 64;

/// Largest growth `max|D_Ar|^2 / (|d_r| max|D|)` accepted for a condensed
/// pivot; beyond it the frequency is solved on the whole system.
pub const CONDENSATION_GROWTH: f64 = 1e2;

/// A DOF eliminated before the LU: its own entries and its couplings to
/// retained DOFs, as `(index among retained, k, m, c)`.
#[derive(Debug, Clone)]
struct Eliminated {
    dof: usize,
    own: [f64; 3],
    coupling: Vec<(usize, f64, f64, f64)>,
}

/// The split of the DOFs into retained (factored by LU) and eliminated ones.
#[derive(Debug, Clone)]
struct Condensation {
    kept: Vec<usize>,
    eliminated: Vec<Eliminated>,
}

impl Condensation {
    /// Greedy from the last DOF: a DOF is eliminated when it has no entry
    /// with any DOF already eliminated. `None` when nothing can be.
    fn of(s: &SystemMatrices) -> Option<Self> {
        let n = s.k.nrows();
        let coupled =
            |i: usize, j: usize| s.k[(i, j)] != 0.0 || s.m[(i, j)] != 0.0 || s.c[(i, j)] != 0.0;
        let mut out: Vec<usize> = Vec::new();
        for i in (0..n).rev() {
            if out.iter().all(|&j| !coupled(i, j)) {
                out.push(i);
            }
        }
        out.reverse();
        let kept: Vec<usize> = (0..n).filter(|i| !out.contains(i)).collect();
        if out.is_empty() || kept.is_empty() {
            return None;
        }
        let eliminated = out
            .into_iter()
            .map(|r| Eliminated {
                dof: r,
                own: [s.k[(r, r)], s.m[(r, r)], s.c[(r, r)]],
                coupling: kept
                    .iter()
                    .enumerate()
                    .filter(|&(_, &a)| coupled(r, a))
                    .map(|(ia, &a)| (ia, s.k[(r, a)], s.m[(r, a)], s.c[(r, a)]))
                    .collect(),
            })
            .collect();
        Some(Self { kept, eliminated })
    }
}

/// A model ready to solve: its matrices, flattened column-major, and output maps.
#[derive(Debug, Clone)]
pub struct Solver {
    n: usize,
    n_in: usize,
    k: Vec<f64>,
    m: Vec<f64>,
    c: Vec<f64>,
    ku: Vec<f64>,
    cu: Vec<f64>,
    /// max |K_ij|, max |M_ij|, max |C_ij|.
    max_abs: [f64; 3],
    condensation: Option<Condensation>,
    condense: bool,
    outputs: OutputMaps,
}

/// Scratch memory of one frequency solve, reused across calls.
pub struct Workspace {
    d: Mat<Complex64>,
    x: Mat<Complex64>,
    perm: Vec<usize>,
    perm_inv: Vec<usize>,
    mem: MemBuffer,
    /// Retained system and its right-hand sides (condensed solve).
    s: Mat<Complex64>,
    xa: Mat<Complex64>,
    /// Per eliminated DOF: `1 / d_r`.
    inv_pivot: Vec<Complex64>,
    /// Per eliminated DOF and coupling: `D_rA` at this frequency.
    couplings: Vec<Complex64>,
}

impl Workspace {
    /// The solution `X` (n_dof x n_inputs) of the last successful solve.
    pub fn solution(&self) -> faer::MatRef<'_, Complex64> {
        self.x.as_ref()
    }
}

fn col_major(a: &nalgebra::DMatrix<f64>) -> Vec<f64> {
    a.as_slice().to_vec() // nalgebra is column-major
}

impl Solver {
    /// Assembles `model` and precomputes its output maps.
    pub fn new(model: &Model) -> Self {
        Self::from_matrices(&assemble(model), OutputMaps::new(model))
    }

    /// A solver over given matrices (for tests and custom systems).
    pub fn from_matrices(s: &SystemMatrices, outputs: OutputMaps) -> Self {
        Self {
            n: s.k.nrows(),
            n_in: s.ku.ncols(),
            k: col_major(&s.k),
            m: col_major(&s.m),
            c: col_major(&s.c),
            ku: col_major(&s.ku),
            cu: col_major(&s.cu),
            max_abs: [&s.k, &s.m, &s.c].map(|a| a.amax()),
            condensation: Condensation::of(s),
            condense: true,
            outputs,
        }
    }

    /// Output maps and labels.
    pub fn outputs(&self) -> &OutputMaps {
        &self.outputs
    }

    /// This solver without the mount-force output (see
    /// [`OutputMaps::without_mount_forces`]): the same displacements, seat
    /// tracks and hydraulic-mount stiffness for 19 % fewer instructions
    /// (callgrind, `examples/perf_probe.rs`) and 44 % fewer bytes per frequency.
    pub fn without_mount_forces(&self) -> Self {
        Self {
            outputs: self.outputs.without_mount_forces(),
            ..self.clone()
        }
    }

    /// A workspace sized for this solver.
    pub fn workspace(&self) -> Workspace {
        let (na, ne, nc) = self.condensation.as_ref().map_or((0, 0, 0), |c| {
            (
                c.kept.len(),
                c.eliminated.len(),
                c.eliminated.iter().map(|e| e.coupling.len()).sum(),
            )
        });
        let req = StackReq::any_of(&[
            factor::lu_in_place_scratch::<usize, Complex64>(
                self.n,
                self.n,
                Par::Seq,
                Default::default(),
            ),
            solve::solve_in_place_scratch::<usize, Complex64>(self.n, self.n_in, Par::Seq),
        ]);
        Workspace {
            d: Mat::zeros(self.n, self.n),
            x: Mat::zeros(self.n, self.n_in),
            perm: vec![0; self.n],
            perm_inv: vec![0; self.n],
            mem: MemBuffer::new(req),
            s: Mat::zeros(na, na),
            xa: Mat::zeros(na, self.n_in),
            inv_pivot: vec![Complex64::new(0.0, 0.0); ne],
            couplings: vec![Complex64::new(0.0, 0.0); nc],
        }
    }

    /// Turns the condensation of uncoupled DOFs off (every frequency then
    /// factors the whole system) or back on. The results agree to rounding.
    pub fn set_condensation(&mut self, on: bool) {
        self.condense = on;
    }

    /// Solves `D(w) X = K_u + j w C_u` at `frequency_hz` into `ws` (see
    /// [`Workspace::solution`]). Allocates nothing.
    ///
    /// A pivot below `n eps max|D|` means `D` is singular at this frequency
    /// (for example a model part with no stiffness path to ground at 0 Hz).
    pub fn solve_in_place(&self, frequency_hz: f64, ws: &mut Workspace) -> Result<(), SolveError> {
        if let Some(c) = self.condensation.as_ref().filter(|_| self.condense) {
            if self.solve_condensed(c, frequency_hz, ws)? {
                return Ok(());
            }
        }
        self.solve_whole(frequency_hz, ws)
    }

    /// The pivot tolerance at `w`: `n eps` times an upper bound of max |D_ij|.
    fn pivot_tolerance(&self, w: f64) -> (f64, f64) {
        let scale = self.max_abs[0] + w * w * self.max_abs[1] + w * self.max_abs[2];
        (self.n as f64 * f64::EPSILON * scale, scale)
    }

    /// Block elimination of the uncoupled DOFs, then LU of the retained
    /// system. `Ok(false)` when a pivot would grow the system too much.
    fn solve_condensed(
        &self,
        cond: &Condensation,
        frequency_hz: f64,
        ws: &mut Workspace,
    ) -> Result<bool, SolveError> {
        let w = TAU * frequency_hz;
        let w2 = w * w;
        let (n, n_in, na) = (self.n, self.n_in, cond.kept.len());
        let (tol, scale) = self.pivot_tolerance(w);
        let entry = |k: f64, m: f64, c: f64| Complex64::new(k - w2 * m, w * c);
        for (ja, &j) in cond.kept.iter().enumerate() {
            let col = ws.s.col_as_slice_mut(ja);
            for (ia, &i) in cond.kept.iter().enumerate() {
                let at = i + j * n;
                col[ia] = entry(self.k[at], self.m[at], self.c[at]);
            }
        }
        for j in 0..n_in {
            let col = ws.xa.col_as_slice_mut(j);
            for (ia, &i) in cond.kept.iter().enumerate() {
                col[ia] = Complex64::new(self.ku[i + j * n], w * self.cu[i + j * n]);
            }
        }
        let mut at = 0;
        for (e, inv) in cond.eliminated.iter().zip(ws.inv_pivot.iter_mut()) {
            let d = entry(e.own[0], e.own[1], e.own[2]);
            let couplings = &mut ws.couplings[at..at + e.coupling.len()];
            let mut largest_sq = 0.0f64;
            for (dst, &(_, k, m, c)) in couplings.iter_mut().zip(&e.coupling) {
                *dst = entry(k, m, c);
                largest_sq = largest_sq.max(dst.norm_sqr());
            }
            // |d| G max|D| >= max|D_rA|^2, squared (no square roots in the loop).
            let bound = CONDENSATION_GROWTH * scale;
            let pivot_sq = d.norm_sqr();
            if pivot_sq.is_nan() || pivot_sq * bound * bound < largest_sq * largest_sq {
                return Ok(false);
            }
            *inv = d.inv();
            // S -= D_Ar D_rA / d_r (D is symmetric), B_A -= D_Ar B_r / d_r.
            for (&(ib, ..), &eb) in e.coupling.iter().zip(couplings.iter()) {
                let f = eb * *inv;
                let col = ws.s.col_as_slice_mut(ib);
                for (&(ia, ..), &ea) in e.coupling.iter().zip(couplings.iter()) {
                    col[ia] -= ea * f;
                }
            }
            for j in 0..n_in {
                let b = Complex64::new(self.ku[e.dof + j * n], w * self.cu[e.dof + j * n]) * *inv;
                let col = ws.xa.col_as_slice_mut(j);
                for (&(ia, ..), &ea) in e.coupling.iter().zip(couplings.iter()) {
                    col[ia] -= ea * b;
                }
            }
            at += e.coupling.len();
        }
        lu_solve(
            ws.s.as_mut(),
            ws.xa.as_mut(),
            &mut ws.perm[..na],
            &mut ws.perm_inv[..na],
            &mut ws.mem,
            tol,
        )
        .map_err(|()| SolveError::Singular { frequency_hz })?;
        // Scatter X_A, then X_r = (B_r - D_rA X_A) / d_r.
        for j in 0..n_in {
            let xa = ws.xa.col_as_slice(j);
            let x = ws.x.col_as_slice_mut(j);
            for (ia, &i) in cond.kept.iter().enumerate() {
                x[i] = xa[ia];
            }
            let mut at = 0;
            for (e, inv) in cond.eliminated.iter().zip(&ws.inv_pivot) {
                let mut v = Complex64::new(self.ku[e.dof + j * n], w * self.cu[e.dof + j * n]);
                for (&(ia, ..), &ea) in e.coupling.iter().zip(&ws.couplings[at..]) {
                    v -= ea * xa[ia];
                }
                x[e.dof] = v * *inv;
                at += e.coupling.len();
            }
        }
        Ok(true)
    }

    /// LU of the whole system.
    fn solve_whole(&self, frequency_hz: f64, ws: &mut Workspace) -> Result<(), SolveError> {
        let w = TAU * frequency_hz;
        let w2 = w * w;
        let n = self.n;
        for j in 0..n {
            let range = j * n..(j + 1) * n;
            let (k, m, c) = (
                &self.k[range.clone()],
                &self.m[range.clone()],
                &self.c[range],
            );
            for (((d, &k), &m), &c) in ws.d.col_as_slice_mut(j).iter_mut().zip(k).zip(m).zip(c) {
                *d = Complex64::new(k - w2 * m, w * c);
            }
        }
        for j in 0..self.n_in {
            let range = j * n..(j + 1) * n;
            let (ku, cu) = (&self.ku[range.clone()], &self.cu[range]);
            for ((x, &ku), &cu) in ws.x.col_as_slice_mut(j).iter_mut().zip(ku).zip(cu) {
                *x = Complex64::new(ku, w * cu);
            }
        }
        let (tol, _) = self.pivot_tolerance(w);
        lu_solve(
            ws.d.as_mut(),
            ws.x.as_mut(),
            &mut ws.perm,
            &mut ws.perm_inv,
            &mut ws.mem,
            tol,
        )
        .map_err(|()| SolveError::Singular { frequency_hz })?;
        Ok(())
    }

    /// Solves at `frequency_hz` and writes every output into `out`. Allocates nothing.
    pub fn solve_frequency(
        &self,
        frequency_hz: f64,
        ws: &mut Workspace,
        out: FrequencyOutputsMut<'_>,
    ) -> Result<(), SolveError> {
        self.solve_in_place(frequency_hz, ws)?;
        self.outputs.write(TAU * frequency_hz, &ws.x, out);
        Ok(())
    }

    /// The response at every frequency of `frequency_hz` (finite, >= 0 Hz).
    pub fn sweep(
        &self,
        frequency_hz: &[f64],
        options: SweepOptions,
    ) -> Result<FrequencyResponse, Error> {
        self.sweep_with_progress(frequency_hz, options, &|_| {})
    }

    /// As [`Solver::sweep`], calling `progress(n_done)` after each block of
    /// [`BLOCK`] frequencies (from worker threads when parallel).
    pub fn sweep_with_progress(
        &self,
        frequency_hz: &[f64],
        options: SweepOptions,
        progress: &(dyn Fn(usize) + Sync),
    ) -> Result<FrequencyResponse, Error> {
        check_frequencies(frequency_hz)?;
        let mut r =
            FrequencyResponse::try_zeros(frequency_hz.to_vec(), self.outputs.labels().clone())?;
        self.sweep_into(&mut r, options, progress)?;
        Ok(r)
    }

    /// The in-place sweep: solves at `r.frequency_hz` into `r`'s arrays,
    /// reusing them (for repeated sweeps of one grid, as in parameter studies
    /// or benchmarks, nothing is allocated but per-block bookkeeping). `r`
    /// must have this solver's labels and matching shapes, e.g. from an
    /// earlier sweep or [`FrequencyResponse::try_zeros`].
    pub fn sweep_into(
        &self,
        r: &mut FrequencyResponse,
        options: SweepOptions,
        progress: &(dyn Fn(usize) + Sync),
    ) -> Result<(), Error> {
        self.sweep_into_controlled(r, options, &|n| {
            progress(n);
            ControlFlow::Continue(())
        })
    }

    /// As [`Solver::sweep_into`], calling `control(n_done_in_block)` after
    /// each block of [`BLOCK`] frequencies (from worker threads when
    /// parallel). When it returns `Break`, blocks not yet started are
    /// skipped (every worker checks a shared flag before each block, so the
    /// sweep stops within one block per thread) and the call returns
    /// [`Error::Interrupted`]; `r` then holds a partial result.
    pub fn sweep_into_controlled(
        &self,
        r: &mut FrequencyResponse,
        options: SweepOptions,
        control: &(dyn Fn(usize) -> ControlFlow<()> + Sync),
    ) -> Result<(), Error> {
        check_frequencies(&r.frequency_hz)?;
        self.check_shapes(r)?;
        let FrequencyResponse {
            frequency_hz,
            displacement,
            seat_track_acceleration,
            mount_force,
            hydraulic_stiffness,
            ..
        } = r;
        let blocks: Vec<_> = frequency_hz
            .chunks(BLOCK)
            .zip(displacement.axis_chunks_iter_mut(Axis(0), BLOCK))
            .zip(seat_track_acceleration.axis_chunks_iter_mut(Axis(0), BLOCK))
            .zip(mount_force.axis_chunks_iter_mut(Axis(0), BLOCK))
            .zip(hydraulic_stiffness.axis_chunks_iter_mut(Axis(0), BLOCK))
            .map(|((((f, d), s), m), h)| (f, d, s, m, h))
            .collect();
        type Block<'a> = (
            &'a [f64],
            ArrayViewMut3<'a, Complex64>,
            ArrayViewMut3<'a, Complex64>,
            ArrayViewMut4<'a, Complex64>,
            ArrayViewMut2<'a, Complex64>,
        );
        let stop = AtomicBool::new(false);
        let run = |ws: &mut Workspace, (f, mut d, mut s, mut m, mut h): Block<'_>| {
            if stop.load(Ordering::Relaxed) {
                return Err(Error::Interrupted);
            }
            for (i, &fi) in f.iter().enumerate() {
                let out = FrequencyOutputsMut {
                    displacement: d.index_axis_mut(Axis(0), i),
                    seat_track_acceleration: s.index_axis_mut(Axis(0), i),
                    mount_force: m.index_axis_mut(Axis(0), i),
                    hydraulic_stiffness: h.index_axis_mut(Axis(0), i),
                };
                self.solve_frequency(fi, ws, out)?;
            }
            if control(f.len()).is_break() {
                stop.store(true, Ordering::Relaxed);
            }
            Ok(())
        };
        let results: Vec<Result<(), Error>> = if options.parallel {
            blocks
                .into_par_iter()
                .map_init(|| self.workspace(), run)
                .collect()
        } else {
            let mut ws = self.workspace();
            blocks.into_iter().map(|b| run(&mut ws, b)).collect()
        };
        if stop.load(Ordering::Relaxed) {
            return Err(Error::Interrupted);
        }
        // The first failing block in frequency order, whatever the schedule.
        results.into_iter().collect::<Result<(), _>>()
    }

    /// Checks that `r` has this solver's labels and every axis of every
    /// array matches them and `r.frequency_hz`.
    fn check_shapes(&self, r: &FrequencyResponse) -> Result<(), ArgumentError> {
        let nf = r.frequency_hz.len();
        let l = self.outputs.labels();
        let (ni, nd) = (l.inputs.len(), l.dofs.len());
        let expected: [(&str, &[usize], Vec<usize>); 4] = [
            ("displacement", r.displacement.shape(), vec![nf, nd, ni]),
            (
                "seat_track_acceleration",
                r.seat_track_acceleration.shape(),
                vec![nf, l.seat_tracks.len(), ni],
            ),
            (
                "mount_force",
                r.mount_force.shape(),
                vec![nf, l.mounts.len(), 3, ni],
            ),
            (
                "hydraulic_stiffness",
                r.hydraulic_stiffness.shape(),
                vec![nf, l.hydraulic_mounts.len()],
            ),
        ];
        if r.labels != *l {
            return Err(ArgumentError::new(
                "response",
                "the result to sweep into must have this solver's labels",
            ));
        }
        for (name, got, want) in expected {
            if got != want.as_slice() {
                return Err(ArgumentError::new(
                    "response",
                    format!("{name} has shape {got:?}, expected {want:?} for this solver and grid"),
                ));
            }
        }
        Ok(())
    }
}

/// Factors `a` in place with faer's partial-pivot LU and overwrites `b`
/// with `a^-1 b`; `Err` when a pivot is at most `tol` in size (or NaN).
fn lu_solve(
    mut a: MatMut<'_, Complex64>,
    b: MatMut<'_, Complex64>,
    perm: &mut [usize],
    perm_inv: &mut [usize],
    mem: &mut MemBuffer,
    tol: f64,
) -> Result<(), ()> {
    let (_, perm) = factor::lu_in_place(
        a.rb_mut(),
        perm,
        perm_inv,
        Par::Seq,
        MemStack::new(mem),
        Default::default(),
    );
    for i in 0..a.nrows() {
        let p = a[(i, i)];
        let size = p.re.abs().max(p.im.abs());
        if size <= tol || size.is_nan() {
            return Err(());
        }
    }
    solve::solve_in_place(
        a.as_ref(),
        a.as_ref(),
        perm,
        b,
        Par::Seq,
        MemStack::new(mem),
    );
    Ok(())
}

impl Model {
    /// Assembles and returns this model's [`Solver`].
    pub fn solver(&self) -> Solver {
        Solver::new(self)
    }

    /// The frequency response at `frequency_hz` (convenience: assembles,
    /// then sweeps in parallel).
    pub fn frequency_response(&self, frequency_hz: &[f64]) -> Result<FrequencyResponse, Error> {
        self.solver().sweep(frequency_hz, SweepOptions::default())
    }
}
