//! Per-frequency solve of `D(w) X = K_u + j w C_u + F_u`, `D(w) = K - w^2 M + j w C`
//! (`F_u` the excitations' generalized forces, zero in the road columns),
//! with faer's partial-pivot LU (module `lu`), after exact elimination of the
//! mutually uncoupled DOFs (module `condensation`), and sweeps over a list of
//! frequencies (module `sweep`). Loss factors and measured tables add their
//! terms `b^T (k*(f) - k_static) b` to `D(w)` per frequency (module
//! `frequency_dependent`); [`Solver::check_grid`] refuses frequencies
//! outside a table's range before a sweep, a peak search or `response_at`.
//!
//! Two levels, as in faer: [`Solver::solve_frequency`] writes one
//! frequency's outputs into caller buffers using a reusable [`Workspace`]
//! and allocates nothing; [`Solver::sweep`] allocates the result once
//! (fallibly) and runs the in-place call over the frequencies, serially or
//! in parallel. [`Solver::response_at`] solves for one input and forms one
//! response only, for analyses such as peak refinement.
//!
//! A solve is refused, never answered with wrong digits: non-finite entries
//! of `D(w)` or of the right-hand side are [`SolveError::Overflow`]; a pivot
//! at rounding level (`<= n eps max|D|`) is [`SolveError::IllConditioned`]
//! when `D`'s diagonal spans more than `1 / (n eps)` (the model's own
//! numbers are beyond double precision) and [`SolveError::Singular`]
//! otherwise (a free part at 0 Hz, an undamped resonance). The pivot test
//! is the per-frequency conditioning indicator; the classification runs
//! only on failure, so a successful solve costs nothing extra.

mod condensation;
mod frequency_dependent;
pub(crate) mod lu;
pub mod modal;
mod select;
mod sweep;
mod workspace;

pub use crate::frequency::check_frequencies;
pub use condensation::CONDENSATION_GROWTH;
pub use modal::{ModalFailure, ModalForm, Projected};
pub use sweep::{SweepOptions, BLOCK};
pub use workspace::Workspace;

use crate::assembly::{assemble, SystemMatrices};
use crate::error::{ArgumentError, Error, Hz, SolveError};
use crate::model::Model;
use crate::response::{FrequencyOutputsMut, OutputMaps, ResponseId};
use condensation::{Condensation, Condensed};
use faer::dyn_stack::{MemBuffer, StackReq};
use faer::linalg::lu::partial_pivoting::{factor, solve};
use faer::{Mat, Par};
use frequency_dependent::DynamicTerm;
use lu::{lu_solve, PivotFailure};
use num_complex::Complex64;
use std::f64::consts::TAU;
use std::ops::Range;

/// A model ready to solve: its matrices, flattened column-major, and output maps.
#[derive(Debug, Clone)]
pub struct Solver {
    n: usize,
    n_in: usize,
    k: Vec<f64>,
    m: Vec<f64>,
    c: Vec<f64>,
    /// The real, constant part of the right-hand side: `K_u + F_u`.
    ku: Vec<f64>,
    cu: Vec<f64>,
    /// max |K_ij|, max |M_ij|, max |C_ij|.
    max_abs: [f64; 3],
    /// Every entry of K, M, C, K_u and C_u is finite.
    finite: bool,
    condensation: Option<Condensation>,
    condense: bool,
    outputs: OutputMaps,
    /// The frequency-dependent stiffness terms of `D(w)` (module
    /// `frequency_dependent`); empty for most models.
    dynamic: Vec<DynamicTerm>,
    /// `(mount label, lo, hi)`: the frequencies (Hz) each mount's data
    /// cover, where the model gives them (`mounts[i].data_range_hz`).
    data_ranges: Vec<(String, f64, f64)>,
}

fn col_major(a: &nalgebra::DMatrix<f64>) -> Vec<f64> {
    a.as_slice().to_vec() // nalgebra is column-major
}

impl Solver {
    /// Assembles `model` and precomputes its output maps.
    pub fn new(model: &Model) -> Self {
        let mut solver = Self::from_matrices(&assemble(model), OutputMaps::new(model));
        solver.data_ranges = model
            .mounts()
            .iter()
            .enumerate()
            .filter_map(|(i, m)| {
                let (lo, hi) = m.data_range_hz?;
                Some((format!("mounts[{i}] ({})", m.name), lo, hi))
            })
            .collect();
        solver
    }

    /// A solver over given matrices (for tests and custom systems).
    pub fn from_matrices(s: &SystemMatrices, outputs: OutputMaps) -> Self {
        let all = [&s.k, &s.m, &s.c, &s.ku, &s.cu, &s.fu];
        let condensation = Condensation::of(s);
        let dynamic = DynamicTerm::all(s, condensation.as_ref());
        Self {
            n: s.k.nrows(),
            n_in: s.ku.ncols(),
            k: col_major(&s.k),
            m: col_major(&s.m),
            c: col_major(&s.c),
            ku: col_major(&(&s.ku + &s.fu)),
            cu: col_major(&s.cu),
            max_abs: [&s.k, &s.m, &s.c].map(|a| a.amax()),
            finite: all.iter().all(|a| a.iter().all(|v| v.is_finite())),
            condensation,
            condense: true,
            outputs,
            dynamic,
            data_ranges: Vec::new(),
        }
    }

    /// Whether `D(w)` has complex or frequency-dependent stiffness terms
    /// beyond `K - w^2 M + j w C` (loss factors, measured tables).
    pub fn is_frequency_dependent(&self) -> bool {
        !self.dynamic.is_empty()
    }

    /// Checks a frequency grid for this solver: [`check_frequencies`], and
    /// every frequency inside each measured table's range (unless the
    /// table holds its end values). The error names the element and both
    /// ranges.
    pub fn check_grid(&self, frequency_hz: &[f64]) -> Result<(), ArgumentError> {
        check_frequencies(frequency_hz)?;
        frequency_dependent::check_coverage(&self.dynamic, frequency_hz)
    }

    /// One warning per element whose data `frequency_hz` leaves: a measured
    /// table with `extrapolate: hold` (the response there rests on held end
    /// values) or a mount with `data_range_hz` (a fitted or supplier's
    /// mount, its model used beyond its data).
    pub fn outside_data(&self, frequency_hz: &[f64]) -> Vec<String> {
        let mut out = frequency_dependent::held_outside(&self.dynamic, frequency_hz);
        let (lo, hi) = frequency_hz
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &f| {
                (lo.min(f), hi.max(f))
            });
        for (label, a, b) in &self.data_ranges {
            if lo <= hi && (lo < *a || hi > *b) {
                out.push(format!(
                    "{} to {} Hz leaves {} to {} Hz, the data of {label} (data_range_hz): its \
                     stiffness there is its model's extrapolation, not data",
                    Hz(lo),
                    Hz(hi),
                    Hz(*a),
                    Hz(*b)
                ));
            }
        }
        out
    }

    /// Output maps and labels.
    pub fn outputs(&self) -> &OutputMaps {
        &self.outputs
    }

    /// This solver without the mount-force output (see
    /// [`OutputMaps::without_mount_forces`]): the same displacements, seat
    /// tracks and hydraulic-mount stiffness for less work per frequency
    /// (figures in the repository's docs/performance.md).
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
            solved: 0,
            perm: vec![0; self.n],
            perm_inv: vec![0; self.n],
            mem: MemBuffer::new(req),
            s: Mat::zeros(na, na),
            xa: Mat::zeros(na, self.n_in),
            inv_pivot: vec![Complex64::new(0.0, 0.0); ne],
            couplings: vec![Complex64::new(0.0, 0.0); nc],
            beyond_static: vec![Complex64::new(0.0, 0.0); self.dynamic.len()],
        }
    }

    /// Turns the condensation of uncoupled DOFs off (every frequency then
    /// factors the whole system) or back on. The results agree to rounding.
    pub fn set_condensation(&mut self, on: bool) {
        self.condense = on;
    }

    /// Solves `D(w) X = K_u + j w C_u + F_u` at `frequency_hz` for every input
    /// into `ws` (see [`Workspace::solution`]). Allocates nothing. The
    /// frequency is not checked here: a measured table holds its end values
    /// outside its range; check grids with [`Solver::check_grid`] first.
    pub fn solve_in_place(&self, frequency_hz: f64, ws: &mut Workspace) -> Result<(), SolveError> {
        self.solve_columns(frequency_hz, 0..self.n_in, ws)
    }

    /// As [`Solver::solve_in_place`] for the one input `input` (one
    /// right-hand side: the cost of the others is not paid). `ws`'s
    /// solution then has one column.
    ///
    /// # Panics
    /// If `input` is not below the number of inputs.
    pub fn solve_input_in_place(
        &self,
        frequency_hz: f64,
        input: usize,
        ws: &mut Workspace,
    ) -> Result<(), SolveError> {
        assert!(input < self.n_in, "input {input} of {}", self.n_in);
        self.solve_columns(frequency_hz, input..input + 1, ws)
    }

    /// The solve for the right-hand sides `inputs`, into columns
    /// `0..inputs.len()` of `ws.x`.
    fn solve_columns(
        &self,
        frequency_hz: f64,
        inputs: Range<usize>,
        ws: &mut Workspace,
    ) -> Result<(), SolveError> {
        ws.solved = 0;
        let w = TAU * frequency_hz;
        let extra =
            frequency_dependent::evaluate(&self.dynamic, frequency_hz, &mut ws.beyond_static);
        let (_, scale) = self.pivot_tolerance(w, extra);
        if !(self.finite && scale.is_finite()) {
            return Err(SolveError::Overflow { frequency_hz });
        }
        let nb = inputs.len();
        let outcome = match self.condensation.as_ref().filter(|_| self.condense) {
            Some(c) => match self.solve_condensed(c, w, extra, inputs.clone(), ws) {
                Ok(Condensed::Solved) => Ok(()),
                Ok(Condensed::Fallback) => self.solve_whole(w, extra, inputs, ws),
                Err(e) => Err(e),
            },
            None => self.solve_whole(w, extra, inputs, ws),
        };
        match outcome {
            Ok(()) => {
                ws.solved = nb;
                Ok(())
            }
            Err(failure) => Err(self.classify(failure, frequency_hz, &ws.beyond_static)),
        }
    }

    /// The pivot tolerance at `w`: `n eps` times an upper bound of max |D_ij|
    /// (that bound is the second value); `extra` bounds the
    /// frequency-dependent terms' entries (0 without them).
    fn pivot_tolerance(&self, w: f64, extra: f64) -> (f64, f64) {
        let scale = self.max_abs[0] + w * w * self.max_abs[1] + w * self.max_abs[2] + extra;
        (self.n as f64 * f64::EPSILON * scale, scale)
    }

    /// What a refused factorization at `frequency_hz` means (see the module
    /// docs). Runs only on failure.
    fn classify(
        &self,
        failure: PivotFailure,
        frequency_hz: f64,
        beyond_static: &[Complex64],
    ) -> SolveError {
        if failure == PivotFailure::NonFinite {
            return SolveError::Overflow { frequency_hz };
        }
        let w = TAU * frequency_hz;
        let (lo, hi) = (0..self.n)
            .map(|i| {
                let at = i + i * self.n;
                let d = dynamic_stiffness(w, self.k[at], self.m[at], self.c[at])
                    + frequency_dependent::diagonal(&self.dynamic, beyond_static, i);
                d.norm()
            })
            .fold((f64::INFINITY, 0.0f64), |(lo, hi), d| {
                (lo.min(d), hi.max(d))
            });
        let spread = hi / lo;
        if lo > 0.0 && spread * self.n as f64 * f64::EPSILON > 1.0 {
            SolveError::IllConditioned {
                frequency_hz,
                spread,
            }
        } else {
            SolveError::Singular { frequency_hz }
        }
    }

    /// LU of the whole system for the right-hand sides `inputs`.
    fn solve_whole(
        &self,
        w: f64,
        extra: f64,
        inputs: Range<usize>,
        ws: &mut Workspace,
    ) -> Result<(), PivotFailure> {
        let (n, nb) = (self.n, inputs.len());
        for j in 0..n {
            let range = j * n..(j + 1) * n;
            let (k, m, c) = (
                &self.k[range.clone()],
                &self.m[range.clone()],
                &self.c[range],
            );
            for (((d, &k), &m), &c) in ws.d.col_as_slice_mut(j).iter_mut().zip(k).zip(m).zip(c) {
                *d = dynamic_stiffness(w, k, m, c);
            }
        }
        for (t, &delta) in self.dynamic.iter().zip(&ws.beyond_static) {
            for &(i, bi) in &t.b {
                for &(j, bj) in &t.b {
                    ws.d[(i, j)] += delta * (bi * bj);
                }
            }
        }
        for (jb, j) in inputs.enumerate() {
            let range = j * n..(j + 1) * n;
            let (ku, cu) = (&self.ku[range.clone()], &self.cu[range]);
            for ((x, &ku), &cu) in ws.x.col_as_slice_mut(jb).iter_mut().zip(ku).zip(cu) {
                *x = Complex64::new(ku, w * cu);
            }
        }
        let (tol, _) = self.pivot_tolerance(w, extra);
        lu_solve(
            ws.d.as_mut(),
            ws.x.as_mut().subcols_mut(0, nb),
            &mut ws.perm,
            &mut ws.perm_inv,
            &mut ws.mem,
            tol,
        )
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

    /// The one value of `response` for input `input` at `frequency_hz`:
    /// one right-hand side solved, one response formed (the work of peak
    /// refinement, independent of how many inputs and outputs the model
    /// has beyond the solve itself). Allocates nothing.
    pub fn response_at(
        &self,
        frequency_hz: f64,
        response: ResponseId,
        input: usize,
        ws: &mut Workspace,
    ) -> Result<Complex64, Error> {
        self.check_grid(std::slice::from_ref(&frequency_hz))?;
        self.check_request(response, input)?;
        Ok(self.value_at(frequency_hz, response, input, ws)?)
    }

    /// Checks a response and an input index against this solver's outputs.
    pub(crate) fn check_request(&self, response: ResponseId, input: usize) -> Result<(), Error> {
        response.check(self.outputs.labels())?;
        if input >= self.n_in {
            return Err(ArgumentError::new(
                "input",
                format!(
                    "input index {input} out of range: the model has {} inputs",
                    self.n_in
                ),
            )
            .into());
        }
        Ok(())
    }

    /// [`Solver::response_at`] with its arguments already checked (by
    /// [`Solver::check_request`] and the frequency check), for the many
    /// evaluations of one refinement.
    pub(crate) fn value_at(
        &self,
        frequency_hz: f64,
        response: ResponseId,
        input: usize,
        ws: &mut Workspace,
    ) -> Result<Complex64, SolveError> {
        self.solve_input_in_place(frequency_hz, input, ws)?;
        Ok(self
            .outputs
            .value(TAU * frequency_hz, response, ws.x.col_as_slice(0)))
    }
}

/// One entry of `D(w) = K - w^2 M + j w C` from the entries `k`, `m`, `c`.
#[inline]
fn dynamic_stiffness(w: f64, k: f64, m: f64, c: f64) -> Complex64 {
    Complex64::new(k - w * w * m, w * c)
}
