//! Per-frequency solve of `D(w) X = K_u + j w C_u`, `D(w) = K - w^2 M + j w C`,
//! with faer's partial-pivot LU, and sweeps over a list of frequencies.
//!
//! Two levels, as in faer: [`Solver::solve_frequency`] writes one frequency's
//! outputs into caller buffers using a reusable [`Workspace`] and allocates
//! nothing; [`Solver::sweep`] allocates the result once and runs the in-place
//! call over the frequencies, serially or in parallel (rayon, one workspace
//! per block). Each frequency is computed by the same code on the same data
//! either way, so serial and parallel results are identical.

use crate::assembly::{assemble, SystemMatrices};
use crate::error::{ArgumentError, Error, SolveError};
use crate::model::Model;
use crate::response::{FrequencyOutputsMut, FrequencyResponse, OutputMaps};
use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::linalg::lu::partial_pivoting::{factor, solve};
use faer::{Mat, Par};
use ndarray::{ArrayViewMut2, ArrayViewMut3, ArrayViewMut4, Axis};
use num_complex::Complex64;
use rayon::prelude::*;
use std::f64::consts::TAU;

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
    outputs: OutputMaps,
}

/// Scratch memory of one frequency solve, reused across calls.
pub struct Workspace {
    d: Mat<Complex64>,
    x: Mat<Complex64>,
    perm: Vec<usize>,
    perm_inv: Vec<usize>,
    mem: MemBuffer,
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
            outputs,
        }
    }

    /// Output maps and labels.
    pub fn outputs(&self) -> &OutputMaps {
        &self.outputs
    }

    /// A workspace sized for this solver.
    pub fn workspace(&self) -> Workspace {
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
        }
    }

    /// Solves `D(w) X = K_u + j w C_u` at `frequency_hz` into `ws` (see
    /// [`Workspace::solution`]). Allocates nothing.
    ///
    /// A pivot below `n eps max|D|` means `D` is singular at this frequency
    /// (for example a model part with no stiffness path to ground at 0 Hz).
    pub fn solve_in_place(&self, frequency_hz: f64, ws: &mut Workspace) -> Result<(), SolveError> {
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
        let stack = MemStack::new(&mut ws.mem);
        let (_, perm) = factor::lu_in_place(
            ws.d.as_mut(),
            &mut ws.perm,
            &mut ws.perm_inv,
            Par::Seq,
            stack,
            Default::default(),
        );
        // An upper bound of max |D_ij|: the pivot tolerance scales with D.
        let scale = self.max_abs[0] + w2 * self.max_abs[1] + w * self.max_abs[2];
        let tol = n as f64 * f64::EPSILON * scale;
        for i in 0..n {
            let p = ws.d[(i, i)];
            let size = p.re.abs().max(p.im.abs());
            if size <= tol || size.is_nan() {
                return Err(SolveError::Singular { frequency_hz });
            }
        }
        let stack = MemStack::new(&mut ws.mem);
        solve::solve_in_place(
            ws.d.as_ref(),
            ws.d.as_ref(),
            perm,
            ws.x.as_mut(),
            Par::Seq,
            stack,
        );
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
        let mut r = FrequencyResponse::zeros(frequency_hz.to_vec(), self.outputs.labels().clone());
        let blocks: Vec<_> = frequency_hz
            .chunks(BLOCK)
            .zip(r.displacement.axis_chunks_iter_mut(Axis(0), BLOCK))
            .zip(
                r.seat_track_acceleration
                    .axis_chunks_iter_mut(Axis(0), BLOCK),
            )
            .zip(r.mount_force.axis_chunks_iter_mut(Axis(0), BLOCK))
            .zip(r.hydraulic_stiffness.axis_chunks_iter_mut(Axis(0), BLOCK))
            .map(|((((f, d), s), m), h)| (f, d, s, m, h))
            .collect();
        type Block<'a> = (
            &'a [f64],
            ArrayViewMut3<'a, Complex64>,
            ArrayViewMut3<'a, Complex64>,
            ArrayViewMut4<'a, Complex64>,
            ArrayViewMut2<'a, Complex64>,
        );
        let run = |ws: &mut Workspace, (f, mut d, mut s, mut m, mut h): Block<'_>| {
            for (i, &fi) in f.iter().enumerate() {
                let out = FrequencyOutputsMut {
                    displacement: d.index_axis_mut(Axis(0), i),
                    seat_track_acceleration: s.index_axis_mut(Axis(0), i),
                    mount_force: m.index_axis_mut(Axis(0), i),
                    hydraulic_stiffness: h.index_axis_mut(Axis(0), i),
                };
                self.solve_frequency(fi, ws, out)?;
            }
            progress(f.len());
            Ok(())
        };
        let results: Vec<Result<(), SolveError>> = if options.parallel {
            blocks
                .into_par_iter()
                .map_init(|| self.workspace(), run)
                .collect()
        } else {
            let mut ws = self.workspace();
            blocks.into_iter().map(|b| run(&mut ws, b)).collect()
        };
        // The first failing block in frequency order, whatever the schedule.
        results.into_iter().collect::<Result<(), _>>()?;
        Ok(r)
    }
}

/// Checks a frequency list: non-empty, every entry finite and >= 0 Hz.
pub fn check_frequencies(frequency_hz: &[f64]) -> Result<(), ArgumentError> {
    if frequency_hz.is_empty() {
        return Err(ArgumentError::new(
            "frequency_hz",
            "needs at least one frequency",
        ));
    }
    if let Some((i, f)) = frequency_hz
        .iter()
        .enumerate()
        .find(|(_, f)| !(f.is_finite() && **f >= 0.0))
    {
        return Err(ArgumentError::new(
            "frequency_hz",
            format!("entry {i} is {f}: frequencies must be finite and >= 0 Hz"),
        ));
    }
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
