//! Analytic sensitivities: derivatives of FRFs and of study metrics with
//! respect to model parameters (the repository's docs/sensitivity.md has every formula).
//!
//! FRFs by direct differentiation of `D(w) X = R(w)`:
//!
//! ```text
//! dX/dp = D^-1 (dR - dD X),   dD = dK - w^2 dM + j w dC + sum b^T d(k* - k_s) b,
//! dR = dK_u + dF_u + j w dC_u,
//! ```
//!
//! the matrix derivatives exact ([`super::derivative`]), one LU of `D(w)` per
//! frequency reused for `X`, every parameter's `dX` and the frequency
//! derivatives `X' = dX/dw = D^-1 (R' - D' X)`, `X'' = D^-1 (-2 D' X' - D'' X)`
//! (`D' = -2 w M + j C`, `D'' = -2 M`, `R' = j C_u`) and the mixed
//! `dX'/dp = D^-1 (dR' - dD' X - D' dX - dD X')`. A response is
//! `H = c(w) . X` with `c(w) = c0 + j w c1 - w^2 c2` (displacements,
//! accelerations, seat tracks, mount forces), so `dH = dc . X + c . dX`.
//! Buffers are allocated once per `Engine` (per sweep); the per-frequency
//! work allocates nothing.
//!
//! Metric gradients ([`Study::gradient`]) build on these: peaks by the
//! envelope theorem at the refined peak, peak frequencies by the implicit
//! function theorem on `d|H|^2/dw = 0`, mode frequencies and energy shares
//! by eigenvalue and eigenvector derivatives, the loss-angle peak on the
//! closed-form `K*(w)`, the ride a_w through the road FRFs, the idle
//! response directly; [`tornado`] gives the one-at-a-time swings.
//!
//! Invariant: every derivative here equals the central finite difference of
//! the quantity it differentiates to the accuracy of the difference
//! (tests/it/study_sensitivity.rs); where a metric is not differentiable (a
//! maximum switching branches) the gradient is the active branch's.

use super::derivative::{
    element_tangents, matrix_derivative, mount_force_derivative, seat_map_derivative,
    ElementTangent,
};
use super::evaluate::{pick_mode, DesignError, Study};
use super::metric::{Metric, ModePick};
use super::param::{Parameter, Target};
use crate::analysis::order::crank_torque_model;
use crate::analysis::{find_peak, Peak};
use crate::assembly::{assemble, FrequencyDependentTerm, SystemMatrices};
use crate::element::{self, rubber_mount};
use crate::error::{ArgumentError, Error, SolveError};
use crate::model::{Model, BODY_RX, BODY_RY, BODY_Z};
use crate::response::OutputMaps;
use crate::response::ResponseId;
use crate::solve::{Solver, SweepOptions};
use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::linalg::lu::partial_pivoting::{factor, solve};
use faer::{Mat, MatMut, MatRef, Par};
use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;
use std::f64::consts::TAU;

/// The relative step of the central differences that give the gradient of
/// a study whose body is given by FRFs (its metrics' refined peaks are
/// exact to about 1e-10 relative, so the differences' rounding stays near
/// 1e-6 relative while their truncation, of order the step squared, is
/// 1e-8).
pub const COUPLED_GRADIENT_STEP: f64 = 1e-4;

const ZERO: Complex64 = Complex64::new(0.0, 0.0);
const J: Complex64 = Complex64::new(0.0, 1.0);

/// One response as a row over the DOFs: `H = (c0 + j w c1 - w^2 c2) . X`.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct ResponseRow {
    pub c0: DVector<f64>,
    pub c1: DVector<f64>,
    pub c2: DVector<f64>,
}

impl ResponseRow {
    fn zeros(n: usize) -> Self {
        Self {
            c0: DVector::zeros(n),
            c1: DVector::zeros(n),
            c2: DVector::zeros(n),
        }
    }

    /// `c(w) . x` and, with `dc(w)/dw = j c1 - 2 w c2`, `dc/dw . x`.
    fn dot(&self, w: f64, x: &[Complex64]) -> (Complex64, Complex64) {
        let (mut v, mut dv) = (ZERO, ZERO);
        for (i, &xi) in x.iter().enumerate() {
            let (a, b, c) = (self.c0[i], self.c1[i], self.c2[i]);
            v += Complex64::new(a - w * w * c, w * b) * xi;
            dv += Complex64::new(-2.0 * w * c, b) * xi;
        }
        (v, dv)
    }
}

/// The row of `response` in `model` and its derivative for each parameter.
/// Mount forces of a mount with a complex stiffness (loss factor, table)
/// are not of this polynomial form: an argument error.
pub(crate) fn response_rows(
    model: &Model,
    response: ResponseId,
    tangents: &[Vec<ElementTangent>],
    targets: &[Target],
) -> Result<(ResponseRow, Vec<ResponseRow>), ArgumentError> {
    let n = model.dofs().len();
    let mut row = ResponseRow::zeros(n);
    let mut drows = vec![ResponseRow::zeros(n); targets.len()];
    match response {
        ResponseId::Displacement(d) => row.c0[d] = 1.0,
        ResponseId::Acceleration(d) => row.c2[d] = 1.0,
        ResponseId::SoundPressure(_) => {
            return Err(ArgumentError::new(
                "response",
                "a microphone belongs to a body given by FRFs, which has no assembled rows",
            ))
        }
        ResponseId::SeatTrack(s) => {
            let (p, b) = (
                model.seat_tracks()[s].position,
                model.body().expect("a seat track is on the body"),
            );
            row.c2[BODY_Z] = 1.0;
            row.c2[BODY_RX] = p[1] - b.cog.y;
            row.c2[BODY_RY] = -(p[0] - b.cog.x);
            for (dr, &t) in drows.iter_mut().zip(targets) {
                let d = seat_map_derivative(t);
                dr.c2[BODY_Z] = d[0];
                dr.c2[BODY_RX] = d[1];
                dr.c2[BODY_RY] = d[2];
            }
        }
        ResponseId::MountForce { mount, axis } => {
            let m = &model.mounts()[mount];
            if m.complex_stiffness.iter().any(Option::is_some) {
                return Err(ArgumentError::new(
                    "response",
                    format!(
                        "the force of mount `{}` depends on frequency through its loss factor \
                         or table: its analytic derivative is not available",
                        m.name
                    ),
                ));
            }
            let (fk, fc) = rubber_mount::body_force(&m.axes, &element::lower_mount(model, mount));
            row.c0 = fk.row(axis).transpose();
            row.c1 = fc.row(axis).transpose();
            for (dr, t) in drows.iter_mut().zip(tangents) {
                let (dk, dc) = mount_force_derivative(model, t, mount);
                dr.c0 = dk.row(axis).transpose();
                dr.c1 = dc.row(axis).transpose();
            }
        }
        ResponseId::MountForceLocal { .. }
        | ResponseId::MountMoment { .. }
        | ResponseId::MountDeflection { .. }
        | ResponseId::MountIsolation { .. }
        | ResponseId::LinkForce { .. }
        | ResponseId::LinkDeflection(_)
        | ResponseId::ResultantForce(_)
        | ResponseId::ResultantMoment(_) => {
            return Err(ArgumentError::new(
                "response",
                format!(
                    "`{}`: its analytic derivative is not available (studies differentiate \
                     DOF, seat-track and VCS mount-force responses)",
                    response.name(&crate::substructure::response_labels(model))
                ),
            ))
        }
    }
    Ok((row, drows))
}

/// One parameter's matrix derivatives, dense, and its element tangents.
#[derive(Debug, Clone)]
struct ParamMatrices {
    ds: SystemMatrices,
    /// `dK_u + dF_u`.
    dr0: DMatrix<f64>,
}

/// The direct-differentiation solver of one model for a set of parameters:
/// one LU of `D(w)` per frequency, reused for `X`, its frequency
/// derivatives and every parameter's `dX`. Buffers are allocated here once.
pub(crate) struct Engine {
    n: usize,
    n_in: usize,
    s: SystemMatrices,
    /// `K_u + F_u`.
    r0: DMatrix<f64>,
    params: Vec<ParamMatrices>,
    d: Mat<Complex64>,
    perm: Vec<usize>,
    perm_inv: Vec<usize>,
    mem: MemBuffer,
    /// `X`, `X'`, `X''` (n x n_in).
    pub x: Mat<Complex64>,
    pub x1: Mat<Complex64>,
    pub x2: Mat<Complex64>,
    /// Per parameter `dX` and `dX'`.
    pub dx: Vec<Mat<Complex64>>,
    pub dx1: Vec<Mat<Complex64>>,
    /// Whether the frequency derivatives are wanted (`x1`, `x2`, `dx1`).
    with_omega: bool,
}

/// `out[:, j] -= scale * a * x[:, j]` for a real `a`.
fn sub_real(
    out: &mut Mat<Complex64>,
    a: &DMatrix<f64>,
    scale: Complex64,
    x: MatRef<'_, Complex64>,
) {
    if scale == ZERO {
        return;
    }
    let n = a.nrows();
    for j in 0..x.ncols() {
        for k in 0..a.ncols() {
            let xv = x[(k, j)] * scale;
            if xv == ZERO {
                continue;
            }
            let col = &a.as_slice()[k * n..(k + 1) * n];
            for (i, &aik) in col.iter().enumerate() {
                if aik != 0.0 {
                    out[(i, j)] -= xv * aik;
                }
            }
        }
    }
}

/// `out[:, j] -= sum_t b_t (k*_t(f) - k_s,t) (b_t . x[:, j])` (scaled).
fn sub_terms(
    out: &mut Mat<Complex64>,
    terms: &[FrequencyDependentTerm],
    f: f64,
    scale: f64,
    x: MatRef<'_, Complex64>,
) {
    for t in terms {
        let beta = t.stiffness.beyond_static(f) * scale;
        for j in 0..x.ncols() {
            let s: Complex64 = t.b.iter().map(|&(d, v)| x[(d, j)] * v).sum();
            for &(i, v) in &t.b {
                out[(i, j)] -= beta * s * v;
            }
        }
    }
}

/// `out -= dD(w) x`, `dD = dK - w^2 dM + j w dC` plus the derivative's
/// frequency-dependent terms, for the derivative matrices `ds`.
fn sub_dd(
    out: &mut Mat<Complex64>,
    ds: &SystemMatrices,
    frequency_hz: f64,
    x: MatRef<'_, Complex64>,
) {
    let w = TAU * frequency_hz;
    sub_real(out, &ds.k, 1.0.into(), x);
    sub_real(out, &ds.m, (-w * w).into(), x);
    sub_real(out, &ds.c, J * w, x);
    sub_terms(out, &ds.frequency_dependent, frequency_hz, 1.0, x);
}

impl Engine {
    /// The engine of `model` for `targets`; `with_omega` also computes the
    /// frequency derivatives (peak frequencies need them). Models with a
    /// measured table have no analytic frequency derivative here (the
    /// table's slope): `with_omega` is refused for them.
    pub(crate) fn new(model: &Model, targets: &[Target], with_omega: bool) -> Result<Self, Error> {
        let s = assemble(model);
        if with_omega
            && s.frequency_dependent
                .iter()
                .any(|t| t.stiffness.table().is_some())
        {
            return Err(ArgumentError::new(
                "metrics",
                "a peak frequency's derivative needs dD/dw, which a measured table's \
                 interpolated slope does not give analytically: use gradient_fd",
            )
            .into());
        }
        let (n, n_in) = (s.k.nrows(), s.ku.ncols());
        let params = targets
            .iter()
            .map(|&t| {
                let ds = matrix_derivative(model, t);
                let dr0 = &ds.ku + &ds.fu;
                ParamMatrices { ds, dr0 }
            })
            .collect::<Vec<_>>();
        let req = StackReq::any_of(&[
            factor::lu_in_place_scratch::<usize, Complex64>(n, n, Par::Seq, Default::default()),
            solve::solve_in_place_scratch::<usize, Complex64>(n, n_in, Par::Seq),
        ]);
        let np = targets.len();
        Ok(Self {
            n,
            n_in,
            r0: &s.ku + &s.fu,
            s,
            d: Mat::zeros(n, n),
            perm: vec![0; n],
            perm_inv: vec![0; n],
            mem: MemBuffer::new(req),
            x: Mat::zeros(n, n_in),
            x1: Mat::zeros(n, n_in),
            x2: Mat::zeros(n, n_in),
            dx: (0..np).map(|_| Mat::zeros(n, n_in)).collect(),
            dx1: (0..np)
                .map(|_| Mat::zeros(n, if with_omega { n_in } else { 0 }))
                .collect(),
            params,
            with_omega,
        })
    }

    /// Number of inputs.
    pub(crate) fn n_inputs(&self) -> usize {
        self.n_in
    }

    /// Solves at `frequency_hz`: `X`, (with omega) `X'`, `X''`, and per
    /// parameter `dX` (and `dX'`). Allocates nothing.
    pub(crate) fn solve(&mut self, frequency_hz: f64) -> Result<(), SolveError> {
        let w = TAU * frequency_hz;
        let (n, s) = (self.n, &self.s);
        for j in 0..n {
            for i in 0..n {
                self.d[(i, j)] = Complex64::new(s.k[(i, j)] - w * w * s.m[(i, j)], w * s.c[(i, j)]);
            }
        }
        for t in &s.frequency_dependent {
            let beta = t.stiffness.beyond_static(frequency_hz);
            for &(i, bi) in &t.b {
                for &(j, bj) in &t.b {
                    self.d[(i, j)] += beta * (bi * bj);
                }
            }
        }
        let scale = s.k.amax() + w * w * s.m.amax() + w * s.c.amax();
        let tol = n as f64 * f64::EPSILON * scale;
        let (_, perm) = factor::lu_in_place(
            self.d.as_mut(),
            &mut self.perm,
            &mut self.perm_inv,
            Par::Seq,
            MemStack::new(&mut self.mem),
            Default::default(),
        );
        for i in 0..n {
            let p = self.d[(i, i)];
            let size = p.re.abs().max(p.im.abs());
            if !size.is_finite() {
                return Err(SolveError::Overflow { frequency_hz });
            }
            if size <= tol {
                return Err(SolveError::Singular { frequency_hz });
            }
        }
        let lu = self.d.as_ref();
        let mem = &mut self.mem;
        let mut solve_in = |b: MatMut<'_, Complex64>| {
            solve::solve_in_place(lu, lu, perm, b, Par::Seq, MemStack::new(mem));
        };
        // X = D^-1 (K_u + F_u + j w C_u).
        for j in 0..self.n_in {
            for i in 0..n {
                self.x[(i, j)] = Complex64::new(self.r0[(i, j)], w * s.cu[(i, j)]);
            }
        }
        solve_in(self.x.as_mut());
        if self.with_omega {
            // X' = D^-1 (j C_u - D' X), D' = -2 w M + j C.
            for j in 0..self.n_in {
                for i in 0..n {
                    self.x1[(i, j)] = J * s.cu[(i, j)];
                }
            }
            sub_real(&mut self.x1, &s.m, (-2.0 * w).into(), self.x.as_ref());
            sub_real(&mut self.x1, &s.c, J, self.x.as_ref());
            solve_in(self.x1.as_mut());
            // X'' = D^-1 (-2 D' X' - D'' X), D'' = -2 M.
            self.x2.fill(ZERO);
            sub_real(&mut self.x2, &s.m, (-4.0 * w).into(), self.x1.as_ref());
            sub_real(&mut self.x2, &s.c, 2.0 * J, self.x1.as_ref());
            sub_real(&mut self.x2, &s.m, (-2.0).into(), self.x.as_ref());
            solve_in(self.x2.as_mut());
        }
        for (p, (dx, dx1)) in self
            .params
            .iter()
            .zip(self.dx.iter_mut().zip(self.dx1.iter_mut()))
        {
            let ds = &p.ds;
            // dX = D^-1 (dR - dD X).
            for j in 0..self.n_in {
                for i in 0..n {
                    dx[(i, j)] = Complex64::new(p.dr0[(i, j)], w * ds.cu[(i, j)]);
                }
            }
            sub_dd(dx, ds, frequency_hz, self.x.as_ref());
            solve_in(dx.as_mut());
            if self.with_omega {
                // dX' = D^-1 (j dC_u - dD' X - D' dX - dD X').
                for j in 0..self.n_in {
                    for i in 0..n {
                        dx1[(i, j)] = J * ds.cu[(i, j)];
                    }
                }
                sub_real(dx1, &ds.m, (-2.0 * w).into(), self.x.as_ref());
                sub_real(dx1, &ds.c, J, self.x.as_ref());
                sub_real(dx1, &s.m, (-2.0 * w).into(), dx.as_ref());
                sub_real(dx1, &s.c, J, dx.as_ref());
                sub_dd(dx1, ds, frequency_hz, self.x1.as_ref());
                solve_in(dx1.as_mut());
            }
        }
        Ok(())
    }
}

/// `H`, its frequency derivatives and its parameter derivatives at one
/// frequency for one input, from a solved [`Engine`].
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct ResponseJet {
    pub h: Complex64,
    /// `dH/dw`, `d^2H/dw^2` (zero without omega).
    pub h1: Complex64,
    pub h2: Complex64,
    /// Per parameter `dH/dp`, `d^2H/(dw dp)`.
    pub dh: Vec<Complex64>,
    pub dh1: Vec<Complex64>,
}

impl Engine {
    /// The jet of the response `row` (with derivative rows `drows`) for `input`.
    pub(crate) fn jet(
        &self,
        frequency_hz: f64,
        row: &ResponseRow,
        drows: &[ResponseRow],
        input: usize,
    ) -> ResponseJet {
        let w = TAU * frequency_hz;
        let col =
            |m: &Mat<Complex64>| -> Vec<Complex64> { (0..self.n).map(|i| m[(i, input)]).collect() };
        let x = col(&self.x);
        let (h, hw) = row.dot(w, &x);
        let (mut h1, mut h2) = (ZERO, ZERO);
        let mut x1 = Vec::new();
        if self.with_omega {
            x1 = col(&self.x1);
            let x2 = col(&self.x2);
            let (cx1, cwx1) = row.dot(w, &x1);
            let (cx2, _) = row.dot(w, &x2);
            // c'' = -2 c2.
            let c2x: Complex64 = (0..self.n).map(|i| x[i] * row.c2[i]).sum();
            h1 = hw + cx1;
            h2 = -2.0 * c2x + 2.0 * cwx1 + cx2;
        }
        let mut dh = Vec::with_capacity(drows.len());
        let mut dh1 = Vec::with_capacity(drows.len());
        for (p, dr) in drows.iter().enumerate() {
            let dxp = col(&self.dx[p]);
            let (dcx, dcwx) = dr.dot(w, &x);
            let (cdx, cwdx) = row.dot(w, &dxp);
            dh.push(dcx + cdx);
            if self.with_omega {
                let dx1p = col(&self.dx1[p]);
                let (dcx1, _) = dr.dot(w, &x1);
                let (cdx1, _) = row.dot(w, &dx1p);
                dh1.push(dcwx + dcx1 + cwdx + cdx1);
            } else {
                dh1.push(ZERO);
            }
        }
        ResponseJet { h, h1, h2, dh, dh1 }
    }
}

/// `dX/dp` of `model` at each frequency of `frequency_hz` for each target:
/// per target an array (n_freq, n_dof, n_inputs), complex, SI per unit of
/// the parameter. One LU per frequency serves every target.
pub fn frf_derivative_targets(
    model: &Model,
    frequency_hz: &[f64],
    targets: &[Target],
) -> Result<Vec<ndarray::Array3<Complex64>>, Error> {
    model.solver().check_grid(frequency_hz)?;
    let mut engine = Engine::new(model, targets, false)?;
    let (n, n_in) = (model.dofs().len(), engine.n_inputs());
    let mut out: Vec<ndarray::Array3<Complex64>> = targets
        .iter()
        .map(|_| ndarray::Array3::zeros((frequency_hz.len(), n, n_in)))
        .collect();
    for (k, &f) in frequency_hz.iter().enumerate() {
        engine.solve(f)?;
        for (o, dx) in out.iter_mut().zip(&engine.dx) {
            for i in 0..n {
                for j in 0..n_in {
                    o[(k, i, j)] = dx[(i, j)];
                }
            }
        }
    }
    Ok(out)
}

/// `(H, dH/dp per target)` of `response` for `input` at each frequency:
/// `H` (n_freq) and `dH` (n_targets x n_freq, row-major), in the
/// response's SI unit per unit input (and per unit parameter).
pub fn response_derivative_targets(
    model: &Model,
    frequency_hz: &[f64],
    response: ResponseId,
    input: usize,
    targets: &[Target],
) -> Result<(Vec<Complex64>, Vec<Complex64>), Error> {
    let solver = model.solver();
    solver.check_grid(frequency_hz)?;
    solver.check_request(response, input)?;
    let tangents: Vec<_> = targets
        .iter()
        .map(|&t| element_tangents(model, t))
        .collect();
    let (row, drows) = response_rows(model, response, &tangents, targets)?;
    let mut engine = Engine::new(model, targets, false)?;
    let mut h = Vec::with_capacity(frequency_hz.len());
    let mut dh = vec![ZERO; targets.len() * frequency_hz.len()];
    for (k, &f) in frequency_hz.iter().enumerate() {
        engine.solve(f)?;
        let jet = engine.jet(f, &row, &drows, input);
        h.push(jet.h);
        for (p, v) in jet.dh.iter().enumerate() {
            dh[p * frequency_hz.len() + k] = *v;
        }
    }
    Ok((h, dh))
}

// ---- Metric gradients ----

/// A design's metrics and their gradient.
#[derive(Debug, Clone, PartialEq)]
pub struct Gradient {
    /// The metrics at the design, as [`Study::evaluate_one`] gives them.
    pub metrics: Vec<f64>,
    /// `d metric_i / d param_j`, row-major n_metrics x n_params, in the
    /// metric's unit per the parameter's SI unit.
    pub values: Vec<f64>,
}

/// `d|H|/dp = Re(conj(H) dH/dp) / |H|` (0 where `H = 0`).
fn magnitude_derivative(h: Complex64, dh: Complex64) -> f64 {
    let m = h.norm();
    if m > 0.0 {
        (h.conj() * dh).re / m
    } else {
        0.0
    }
}

/// The refined peak of `response` over `inputs` in the study's band, as
/// the study evaluates it (each input swept alone, the largest refined
/// magnitude, the first input on a tie): `(peak, input)`.
fn active_peak(
    study: &Study,
    s: &SystemMatrices,
    outputs: &OutputMaps,
    response: ResponseId,
    inputs: &[usize],
) -> Result<(Peak, usize), Error> {
    let mut best: Option<(Peak, usize)> = None;
    for &input in inputs {
        let mut solver = Solver::from_matrices(s, outputs.clone()).for_input(input);
        if !matches!(response, ResponseId::MountForce { .. }) {
            solver = solver.without_mount_forces();
        }
        let r = solver.sweep(study.frequency_hz(), SweepOptions { parallel: false })?;
        let p = find_peak(&solver, &r, response, 0, study.band())?;
        if best.is_none_or(|(b, _)| p.magnitude > b.magnitude) {
            best = Some((p, input));
        }
    }
    Ok(best.expect("a peak metric has at least one input"))
}

/// Mass-normalised `phi` (`phi^T M phi = 1`).
fn mass_normalised(m: &DMatrix<f64>, phi: DVector<f64>) -> DVector<f64> {
    let s = phi.dot(&(m * &phi)).sqrt();
    phi / s
}

/// `d f / dp` of an undamped mode `k phi = w^2 m phi` at `f` Hz with
/// mass-normalised `phi`: `d(w^2) = phi^T (dK - w^2 dM) phi`, `df = d(w^2) /
/// (8 pi^2 f)`; 0 for a rigid-body mode (f = 0).
fn frequency_derivative(f: f64, phi: &DVector<f64>, dk: &DMatrix<f64>, dm: &DMatrix<f64>) -> f64 {
    if f <= 0.0 {
        return 0.0;
    }
    let lambda = (TAU * f).powi(2);
    let dl = phi.dot(&((dk - dm * lambda) * phi));
    dl / (2.0 * TAU * TAU * f)
}

/// The powertrain's 6 x 6 problem (body fixed, fluid condensed statically)
/// and its derivative: `K6 = K_pp - K_pf K_ff^-1 K_fp` over the fluid DOFs
/// `f`, `dK6 = dK_pp - dK_pf G - G^T dK_fp + G^T dK_ff G`, `G = K_ff^-1 K_fp`.
fn powertrain_stiffness_derivative(
    model: &Model,
    s: &SystemMatrices,
    ds: &SystemMatrices,
) -> DMatrix<f64> {
    let p: Vec<usize> = crate::model::POWERTRAIN.collect();
    let mut dk = DMatrix::from_fn(6, 6, |i, j| ds.k[(p[i], p[j])]);
    for (i, _, _) in model.hydraulic_mounts() {
        let f = model
            .dofs()
            .fluid(i)
            .expect("a hydraulic mount has a fluid DOF");
        let kff = s.k[(f, f)];
        let g = DVector::from_fn(6, |r, _| s.k[(p[r], f)] / kff);
        let dg = DVector::from_fn(6, |r, _| ds.k[(p[r], f)]);
        dk -= &dg * g.transpose() + &g * dg.transpose();
        dk += &g * g.transpose() * ds.k[(f, f)];
    }
    dk
}

/// The storage part of the powertrain's 6 x 6 mount stiffness at `f` Hz
/// (`w = 2 pi f`; body held, each fluid DOF condensed dynamically, as
/// [`crate::modes::powertrain::mount_stiffness`]) differentiated by one
/// parameter at fixed frequency: `K6 = Re(K_pp(f) - sum g g^T c)`, `g` the
/// fluid DOF's stiffness column, `c = 1 / (K_ff - w^2 M_ff + j w C_ff)`, so
/// `dK6 = Re(dK_pp(f) - sum [(dg g^T + g dg^T) c - g g^T c^2 dD])`.
fn condensed_storage_derivative(
    model: &Model,
    s: &SystemMatrices,
    ds: &SystemMatrices,
    f: f64,
) -> DMatrix<f64> {
    let p: Vec<usize> = crate::model::POWERTRAIN.collect();
    let w = TAU * f;
    let beyond = super::derivative::frequency_dependent_at(ds, f);
    let mut dk = DMatrix::from_fn(6, 6, |i, j| ds.k[(p[i], p[j])] + beyond[(p[i], p[j])].re);
    for (i, _, _) in model.hydraulic_mounts() {
        let fd = model
            .dofs()
            .fluid(i)
            .expect("a hydraulic mount has a fluid DOF");
        let d = Complex64::new(s.k[(fd, fd)] - w * w * s.m[(fd, fd)], w * s.c[(fd, fd)]);
        let dd = Complex64::new(ds.k[(fd, fd)] - w * w * ds.m[(fd, fd)], w * ds.c[(fd, fd)]);
        let c = 1.0 / d;
        let dc = -c * c * dd;
        let g = DVector::from_fn(6, |r, _| s.k[(p[r], fd)]);
        let dg = DVector::from_fn(6, |r, _| ds.k[(p[r], fd)]);
        dk -= (&dg * g.transpose() + &g * dg.transpose()) * c.re + &g * g.transpose() * dc.re;
    }
    dk
}

/// The gradient of a consistent powertrain mode's frequency (Hz), or with
/// `share` its energy share (%) in its main DOF. The mode `j` solves
/// `(K6(w_j) - w_j^2 M6) phi = 0` at its own `w_j`; differentiating,
/// `dw = phi^T (dK6 - w^2 dM6) phi / (2 w - phi^T (dK6/dw) phi)` (`phi`
/// mass-normalised, `dK6` at fixed frequency,
/// [`condensed_storage_derivative`]; `dK6/dw` a central difference of the
/// closed-form storage stiffness, step `1e-6 f`). The share follows the
/// eigenproblem at `w_j` with the total `dK6 + (dK6/dw) dw`
/// ([`share_derivative`], over the six modes of `K6(w_j)`).
fn consistent_mode_gradient(
    model: &Model,
    s: &SystemMatrices,
    ds: &[SystemMatrices],
    pick: ModePick,
    share: bool,
) -> Result<Vec<f64>, Error> {
    use crate::modes::powertrain::{mount_stiffness, powertrain_modes_with};
    let pm = powertrain_modes_with(model, crate::modes::ModeStiffness::Consistent)?;
    let (j, _) = pick_mode(&pm, pick);
    let f = pm.frequency_hz[j];
    let m6 = s.m.view((0, 0), (6, 6)).into_owned();
    let k6 = |at: f64| mount_stiffness(model, Some(at)).map_err(Error::Argument);
    // The consistent mode is mode j of the eigenproblem at its own frequency.
    let und = crate::modes::undamped(&m6, &k6(f)?)?;
    let phi = DMatrix::from_columns(
        &(0..6)
            .map(|k| mass_normalised(&m6, und.shapes.column(k).into_owned()))
            .collect::<Vec<_>>(),
    );
    let lambda: Vec<f64> = und.frequency_hz.iter().map(|f| (TAU * f).powi(2)).collect();
    let w = TAU * f;
    let h = 1e-6 * f;
    let dk6_dw = (k6(f + h)? - k6(f - h)?) / (2.0 * h * TAU);
    let pj = phi.column(j).into_owned();
    let denominator = 2.0 * w - pj.dot(&(&dk6_dw * &pj));
    let e = &pm.energy_percent;
    let i = match pick {
        ModePick::Dof(d) => d,
        ModePick::Roll => (0..6)
            .max_by(|&a, &b| e[(a, j)].total_cmp(&e[(b, j)]))
            .unwrap_or(0),
    };
    Ok(ds
        .iter()
        .map(|d| {
            let dk6 = condensed_storage_derivative(model, s, d, f);
            let dm6 = d.m.view((0, 0), (6, 6)).into_owned();
            let dw = pj.dot(&((&dk6 - &dm6 * lambda[j]) * &pj)) / denominator;
            if share {
                let total = dk6 + &dk6_dw * dw;
                share_derivative(&m6, &phi, &lambda, j, i, &total, &dm6)
            } else {
                dw / TAU
            }
        })
        .collect())
}

/// The derivative of the energy share (percent) of DOF `i` in mode `j` of
/// `(m, k)` with mass-normalised modes `phi` (all of them: the expansion
/// is over the complete basis), `dphi_j = sum_{k != j} phi_k phi_k^T (dK -
/// l_j dM) phi_j / (l_j - l_k) - 1/2 (phi_j^T dM phi_j) phi_j`, and
/// `E_i = 100 phi_i (M phi)_i` (`phi^T M phi = 1` held by the expansion).
fn share_derivative(
    m: &DMatrix<f64>,
    phi: &DMatrix<f64>,
    lambda: &[f64],
    j: usize,
    i: usize,
    dk: &DMatrix<f64>,
    dm: &DMatrix<f64>,
) -> f64 {
    let pj = phi.column(j).into_owned();
    let rhs = (dk - dm * lambda[j]) * &pj;
    let mut dphi = &pj * (-0.5 * pj.dot(&(dm * &pj)));
    for k in 0..phi.ncols() {
        if k != j {
            let pk = phi.column(k);
            dphi += pk * (pk.dot(&rhs) / (lambda[j] - lambda[k]));
        }
    }
    let mp = m * &pj;
    let dmp = dm * &pj + m * &dphi;
    100.0 * (dphi[i] * mp[i] + pj[i] * dmp[i])
}

/// `K*`, `dK*/dw`, `d^2K*/dw^2`, `dK*/dp` and `d^2K*/(dw dp)` of the lumped
/// hydraulic mount `i`'s axial dynamic stiffness at `omega` (rad/s):
/// `K* = k_w (1 + j eta) + j w c_w + k1 - (k1 a)^2 g`, `g = 1 / den`,
/// `den = kappa - w^2 m_i + j w b_i`, so `g' = -g^2 den'`, `g'' = 2 g^3 den'^2 - g^2 den''`
/// (`den' = -2 w m_i + j b_i`, `den'' = -2 m_i`), and by the parameter
/// `dg = -g^2 dden`, `dg' = -2 g dg den' - g^2 dden'`.
fn hydraulic_jet(model: &Model, i: usize, target: Target, omega: f64) -> [Complex64; 5] {
    let m = &model.mounts()[i];
    let h = m.hydraulic.as_ref().expect("a lumped hydraulic mount");
    let w = omega;
    let (a, k1, k2) = (h.area_ratio(), h.k1(), h.k2());
    let (mi, bi) = (h.track_mass, h.track_damping);
    let kappa = (k1 + k2) * a * a;
    let den = Complex64::new(kappa - w * w * mi, w * bi);
    let den1 = Complex64::new(-2.0 * w * mi, bi);
    let den2 = Complex64::new(-2.0 * mi, 0.0);
    let g = den.inv();
    let g1 = -g * g * den1;
    let g2 = 2.0 * g * g * g * den1 * den1 - g * g * den2;
    let k1a = k1 * a;
    let loss = m.complex_stiffness[2]
        .as_ref()
        .map_or(ZERO, |k| k.beyond_static(w / TAU));
    let k = Complex64::new(m.stiffness[2] + k1, w * m.damping[2]) + loss - g * (k1a * k1a);
    let kw = J * m.damping[2] - g1 * (k1a * k1a);
    let kww = -g2 * (k1a * k1a);
    let (dk, dkw) = match target {
        Target::MountStiffness { mount, axis: 2 } if mount == i => {
            let unit = m.complex_stiffness[2]
                .as_ref()
                .and_then(|k| match k {
                    crate::model::ComplexStiffness::LossFactor { loss_factor, .. } => {
                        Some(Complex64::new(1.0, *loss_factor))
                    }
                    crate::model::ComplexStiffness::Table(_) => None,
                })
                .unwrap_or(Complex64::new(1.0, 0.0));
            (unit, ZERO)
        }
        Target::MountDamping { mount, axis: 2 } if mount == i => (J * w, J),
        Target::Hydraulic { mount, field } if mount == i => {
            let [da, dk1, dk2, dm, db] = super::derivative::hydraulic_partials(h, field);
            let dk1a = dk1 * a + k1 * da;
            let dkappa = (dk1 + dk2) * a * a + 2.0 * (k1 + k2) * a * da;
            let dden = Complex64::new(dkappa - w * w * dm, w * db);
            let dden1 = Complex64::new(-2.0 * w * dm, db);
            let dg = -g * g * dden;
            let dg1 = -2.0 * g * dg * den1 - g * g * dden1;
            (
                Complex64::new(dk1, 0.0) - g * (2.0 * k1a * dk1a) - dg * (k1a * k1a),
                -g1 * (2.0 * k1a * dk1a) - dg1 * (k1a * k1a),
            )
        }
        _ => (ZERO, ZERO),
    };
    [k, kw, kww, dk, dkw]
}

/// `d a_w / dp` of the Wk-weighted RMS seat acceleration on an ISO 8608
/// road (isotropic coherence) over the ride grid: `a_w^2 = int |W|^2 S_r df`
/// (trapezoidal rule), `S_r = h S h^H` over the road inputs, so
/// `d a_w = (1 / (2 a_w)) int |W|^2 2 Re(dh S h^H) df` with `dh` the road
/// FRFs' derivatives (one LU per frequency for all inputs and parameters).
fn ride_aw_gradient(
    model: &Model,
    seat: usize,
    road: &str,
    speed_m_s: f64,
    targets: &[Target],
) -> Result<Vec<f64>, Error> {
    use crate::ride::{spectral, Coherence, Road, Weighting};
    let f = super::metric::ride_grid_hz();
    let road = Road::iso8608(road)?;
    let s = spectral::input_psd(
        &model.wheel_layout(),
        &road,
        speed_m_s,
        &f,
        Coherence::Isotropic,
    )?;
    let response = ResponseId::SeatTrack(seat);
    let tangents: Vec<_> = targets
        .iter()
        .map(|&t| element_tangents(model, t))
        .collect();
    let (row, drows) = response_rows(model, response, &tangents, targets)?;
    let mut engine = Engine::new(model, targets, false)?;
    let nw = model.wheels().len();
    let np = targets.len();
    let mut psd = vec![0.0; f.len()];
    let mut dpsd = vec![0.0; f.len() * np];
    for (k, &fk) in f.iter().enumerate() {
        engine.solve(fk)?;
        let jets: Vec<ResponseJet> = (0..nw).map(|i| engine.jet(fk, &row, &drows, i)).collect();
        let w2 = Weighting::Wk.response(fk).norm_sqr();
        for i in 0..nw {
            for j in 0..nw {
                let sij = s[[k, i, j]];
                let hj = jets[j].h.conj();
                psd[k] += w2 * (jets[i].h * sij * hj).re;
                for p in 0..np {
                    dpsd[p * f.len() + k] += w2 * 2.0 * (jets[i].dh[p] * sij * hj).re;
                }
            }
        }
    }
    let a_w = spectral::trapezoid(&f, &psd).sqrt();
    Ok((0..np)
        .map(|p| spectral::trapezoid(&f, &dpsd[p * f.len()..(p + 1) * f.len()]) / (2.0 * a_w))
        .collect())
}

/// `d f* / dp` of the loss-angle peak `f*` (Hz) of hydraulic mount `i`:
/// `delta = arg K*`, `delta' = Im(K'/K)`, `delta'' = Im(K''/K - (K'/K)^2)`,
/// `d delta'/dp = Im(dK'/K - K' dK / K^2)`, and at the peak (`delta' = 0`)
/// `dw*/dp = -(d delta'/dp) / delta''`.
fn loss_angle_peak_derivative(model: &Model, i: usize, target: Target, f: f64) -> f64 {
    let [k, kw, kww, dk, dkw] = hydraulic_jet(model, i, target, TAU * f);
    let r = kw / k;
    let d2 = (kww / k - r * r).im;
    let dp = (dkw / k - kw * dk / (k * k)).im;
    -dp / d2 / TAU
}

impl Study {
    /// `d metric_i / d param_j` at `values` (absolute, SI): row-major
    /// n_metrics x n_params, analytic (the repository's docs/sensitivity.md): peaks by the
    /// envelope theorem at the refined peak and active input, peak
    /// frequencies by the implicit function theorem on `d|H|^2/dw = 0`,
    /// mode frequencies and energy shares by eigenvalue and eigenvector
    /// derivatives, the idle response directly, the loss-angle peak by the
    /// implicit function theorem on the closed-form `K*(w)`, the ride a_w
    /// through the road FRFs' derivatives. A study whose body is given by
    /// FRFs has no assembled matrices to differentiate: its gradient is by
    /// central differences ([`Study::gradient_fd`]).
    ///
    /// Where a metric is not differentiable (a peak switching inputs or
    /// resonances, a mode pick switching modes, repeated frequencies) the
    /// value is the one-sided derivative of the branch active at `values`.
    pub fn gradient(&self, values: &[f64]) -> Result<Gradient, DesignError> {
        let e = |error: Error| DesignError { design: 0, error };
        if self.coupled().is_some() {
            // The analytic derivatives are of the assembled matrices; a
            // body given by its FRFs has none: central differences.
            return self.gradient_fd(values, COUPLED_GRADIENT_STEP);
        }
        let metrics = self.evaluate_one(values)?;
        let model = self.model_at(values)?;
        let values_out = self.analytic_gradient(&model).map_err(e)?;
        Ok(Gradient {
            metrics,
            values: values_out,
        })
    }

    fn analytic_gradient(&self, model: &Model) -> Result<Vec<f64>, Error> {
        let targets: Vec<Target> = self.params().iter().map(|p| p.target()).collect();
        let np = targets.len();
        let s = assemble(model);
        let ds: Vec<SystemMatrices> = targets
            .iter()
            .map(|&t| matrix_derivative(model, t))
            .collect();
        let tangents: Vec<_> = targets
            .iter()
            .map(|&t| element_tangents(model, t))
            .collect();
        let with_omega = self
            .metrics()
            .iter()
            .any(|m| matches!(m, Metric::PeakHz { .. }));
        let outputs = OutputMaps::new(model);
        let mut engine: Option<Engine> = None;
        let mut out = Vec::with_capacity(self.metrics().len() * np);
        for metric in self.metrics() {
            let row: Vec<f64> = match metric {
                Metric::Peak { response, inputs } | Metric::PeakHz { response, inputs } => {
                    let (peak, input) = active_peak(self, &s, &outputs, *response, inputs)?;
                    if engine.is_none() {
                        engine = Some(Engine::new(model, &targets, with_omega)?);
                    }
                    let eng = engine.as_mut().expect("just made");
                    eng.solve(peak.frequency_hz)?;
                    let (r, dr) = response_rows(model, *response, &tangents, &targets)?;
                    let jet = eng.jet(peak.frequency_hz, &r, &dr, input);
                    if matches!(metric, Metric::Peak { .. }) {
                        jet.dh
                            .iter()
                            .map(|&d| magnitude_derivative(jet.h, d))
                            .collect()
                    } else if peak.at_band_edge {
                        // The largest value sits at the band's edge, which no parameter moves.
                        vec![0.0; np]
                    } else {
                        // g = Re(conj(H) H') = 0 at the peak: dw/dp = -g_p / g_w.
                        let g_w = jet.h1.norm_sqr() + (jet.h.conj() * jet.h2).re;
                        jet.dh
                            .iter()
                            .zip(&jet.dh1)
                            .map(|(&dh, &dh1)| {
                                let g_p = (dh.conj() * jet.h1).re + (jet.h.conj() * dh1).re;
                                -g_p / g_w / TAU
                            })
                            .collect()
                    }
                }
                Metric::NaturalHz { index } => {
                    let und = crate::modes::undamped(&s.m, &s.k)?;
                    let f = und.frequency_hz[*index];
                    let phi = mass_normalised(&s.m, und.shapes.column(*index).into_owned());
                    ds.iter()
                        .map(|d| frequency_derivative(f, &phi, &d.k, &d.m))
                        .collect()
                }
                Metric::PowertrainHz {
                    mode,
                    consistent: true,
                }
                | Metric::Decoupling {
                    mode,
                    consistent: true,
                } => consistent_mode_gradient(
                    model,
                    &s,
                    &ds,
                    *mode,
                    matches!(metric, Metric::Decoupling { .. }),
                )?,
                Metric::PowertrainHz { mode, .. } | Metric::Decoupling { mode, .. } => {
                    let pm = model.powertrain_modes(None)?;
                    let (j, _) = pick_mode(&pm, *mode);
                    let m6 = s.m.view((0, 0), (6, 6)).into_owned();
                    let phi = DMatrix::from_columns(
                        &(0..6)
                            .map(|k| mass_normalised(&m6, pm.shapes.column(k).into_owned()))
                            .collect::<Vec<_>>(),
                    );
                    let lambda: Vec<f64> =
                        pm.frequency_hz.iter().map(|f| (TAU * f).powi(2)).collect();
                    // The DOF whose share the metric reports.
                    let e = &pm.energy_percent;
                    let i = match mode {
                        ModePick::Dof(d) => *d,
                        ModePick::Roll => (0..6)
                            .max_by(|&a, &b| e[(a, j)].total_cmp(&e[(b, j)]))
                            .unwrap_or(0),
                    };
                    ds.iter()
                        .map(|d| {
                            let dk6 = powertrain_stiffness_derivative(model, &s, d);
                            let dm6 = d.m.view((0, 0), (6, 6)).into_owned();
                            if matches!(metric, Metric::PowertrainHz { .. }) {
                                frequency_derivative(
                                    pm.frequency_hz[j],
                                    &phi.column(j).into_owned(),
                                    &dk6,
                                    &dm6,
                                )
                            } else {
                                share_derivative(&m6, &phi, &lambda, j, i, &dk6, &dm6)
                            }
                        })
                        .collect()
                }
                Metric::Idle {
                    response,
                    excitation,
                    rpm,
                    order,
                } => {
                    let with_default;
                    let (m, k) = match (excitation, model.excitations().len()) {
                        (Some(k), _) => (model, *k),
                        (None, 0) => {
                            with_default = crank_torque_model(model)?;
                            (&with_default, 0)
                        }
                        (None, _) => (model, 0),
                    };
                    let f = order * rpm / 60.0;
                    let input = m.wheels().len() + k;
                    let (h, dh) = response_derivative_targets(m, &[f], *response, input, &targets)?;
                    dh.iter().map(|&d| magnitude_derivative(h[0], d)).collect()
                }
                Metric::LossAnglePeakHz { mount } => {
                    let f = super::fast::loss_angle_peak_hz(
                        model,
                        *mount,
                        self.frequency_hz(),
                        self.band(),
                    )?;
                    let (lo, hi) = self.band();
                    let edge = 1e-6 * (hi - lo);
                    if f - lo <= edge || hi - f <= edge {
                        // The largest angle sits at the band's edge, which no parameter moves.
                        vec![0.0; np]
                    } else {
                        targets
                            .iter()
                            .map(|&t| loss_angle_peak_derivative(model, *mount, t, f))
                            .collect()
                    }
                }
                Metric::RideAw {
                    seat,
                    road,
                    speed_m_s,
                    ..
                } => ride_aw_gradient(model, *seat, road, *speed_m_s, &targets)?,
                Metric::Static(m) => m.gradient(model, &targets, &ds, &tangents)?,
            };
            out.extend(row);
        }
        Ok(out)
    }

    /// Central differences of [`Study::evaluate_one`] (the gradient of a
    /// study whose body is given by FRFs, at [`COUPLED_GRADIENT_STEP`]) at steps `h_j =
    /// rel_step |v_j|` (`rel_step` for a parameter at zero, in its SI unit):
    /// `(m(v + h e_j) - m(v - h e_j)) / (2 h)`; where `v - h` is not a valid
    /// design (a damping at zero) the one-sided second-order difference
    /// `(-3 m(v) + 4 m(v + h) - m(v + 2h)) / (2 h)`. For tests and checks.
    pub fn gradient_fd(&self, values: &[f64], rel_step: f64) -> Result<Gradient, DesignError> {
        if !(rel_step.is_finite() && rel_step > 0.0) {
            return Err(DesignError {
                design: 0,
                error: ArgumentError::new(
                    "rel_step",
                    format!("must be a finite number > 0, got {rel_step}"),
                )
                .into(),
            });
        }
        let metrics = self.evaluate_one(values)?;
        let (nm, np) = (metrics.len(), values.len());
        let mut g = vec![0.0; nm * np];
        for j in 0..np {
            let h = if values[j] == 0.0 {
                rel_step
            } else {
                rel_step * values[j].abs()
            };
            let at = |d: f64| {
                let mut v = values.to_vec();
                v[j] += d;
                self.evaluate_one(&v)
            };
            let plus = at(h)?;
            let col: Vec<f64> = match at(-h) {
                Ok(minus) => plus
                    .iter()
                    .zip(&minus)
                    .map(|(p, m)| (p - m) / (2.0 * h))
                    .collect(),
                Err(_) => {
                    let plus2 = at(2.0 * h)?;
                    (0..nm)
                        .map(|i| (-3.0 * metrics[i] + 4.0 * plus[i] - plus2[i]) / (2.0 * h))
                        .collect()
                }
            };
            for (i, v) in col.into_iter().enumerate() {
                g[i * np + j] = v;
            }
        }
        Ok(Gradient { metrics, values: g })
    }
}

/// `dX/dp` of `model` over a grid for each parameter: per parameter an
/// array (n_freq, n_dof, n_inputs), complex, SI per unit of the parameter
/// (see [`frf_derivative_targets`]).
pub fn frf_derivative(
    model: &Model,
    frequency_hz: &[f64],
    params: &[Parameter],
) -> Result<Vec<ndarray::Array3<Complex64>>, Error> {
    let targets: Vec<Target> = params.iter().map(Parameter::target).collect();
    frf_derivative_targets(model, frequency_hz, &targets)
}

// ---- Tornado ----

/// One bar of a tornado chart: a parameter moved alone to its low and high
/// values, the others held at the design's.
#[derive(Debug, Clone, PartialEq)]
pub struct TornadoBar {
    /// Parameter path.
    pub param: String,
    /// The parameter's SI unit.
    pub unit: &'static str,
    /// The parameter's value at the design, and its low and high values.
    pub value: f64,
    /// Low value.
    pub lo: f64,
    /// High value.
    pub hi: f64,
    /// The metric at the design.
    pub metric: f64,
    /// The metric with this parameter at `lo`.
    pub metric_lo: f64,
    /// The metric with this parameter at `hi`.
    pub metric_hi: f64,
    /// `dm/dp` at the design (analytic), metric unit per parameter unit.
    pub derivative: f64,
    /// `(p / m) dm/dp`: the relative change of the metric per relative
    /// change of the parameter (dimensionless); NaN, not defined, where the
    /// metric at the design is 0.
    pub elasticity: f64,
}

impl TornadoBar {
    /// `|metric_hi - metric_lo|`, the bar's length.
    pub fn swing(&self) -> f64 {
        (self.metric_hi - self.metric_lo).abs()
    }
}

/// Tornado data of metric `metric` of `study` about the design `values`:
/// per parameter the metric at `lo[j]` and at `hi[j]` (the others at
/// `values`), the analytic derivative and the elasticity, sorted by swing,
/// largest first (ties in parameter order). `lo`, `hi` and `values` have
/// one entry per parameter, finite, `lo <= hi`.
pub fn tornado(
    study: &Study,
    values: &[f64],
    lo: &[f64],
    hi: &[f64],
    metric: usize,
) -> Result<Vec<TornadoBar>, Error> {
    let np = study.params().len();
    let nm = study.metrics().len();
    if metric >= nm {
        return Err(ArgumentError::new(
            "metric",
            format!("metric index {metric} out of range: the study has {nm} metrics"),
        )
        .into());
    }
    for (name, v) in [("values", values), ("lo", lo), ("hi", hi)] {
        if v.len() != np {
            return Err(ArgumentError::new(
                name,
                format!("one value per parameter ({np}), got {}", v.len()),
            )
            .into());
        }
        if let Some(j) = v.iter().position(|x| !x.is_finite()) {
            return Err(ArgumentError::new(
                name,
                format!(
                    "the value of `{}` must be a finite number, got {}",
                    study.params()[j].path(),
                    v[j]
                ),
            )
            .into());
        }
    }
    if let Some(j) = (0..np).find(|&j| lo[j] > hi[j]) {
        return Err(ArgumentError::new(
            "lo",
            format!(
                "`{}`: low value {} above high value {}",
                study.params()[j].path(),
                lo[j],
                hi[j]
            ),
        )
        .into());
    }
    let g = study.gradient(values).map_err(|e| e.error)?;
    let m0 = g.metrics[metric];
    let mut bars = Vec::with_capacity(np);
    for (j, p) in study.params().iter().enumerate() {
        let at = |x: f64, name: &str| -> Result<f64, Error> {
            let mut v = values.to_vec();
            v[j] = x;
            study.evaluate_one(&v).map(|m| m[metric]).map_err(|e| {
                ArgumentError::new(name, format!("`{}` = {x}: {}", p.path(), e.error)).into()
            })
        };
        let derivative = g.values[metric * np + j];
        bars.push(TornadoBar {
            param: p.path().to_string(),
            unit: p.unit(),
            value: values[j],
            lo: lo[j],
            hi: hi[j],
            metric: m0,
            metric_lo: at(lo[j], "lo")?,
            metric_hi: at(hi[j], "hi")?,
            derivative,
            elasticity: if m0 != 0.0 {
                values[j] / m0 * derivative
            } else {
                f64::NAN
            },
        });
    }
    bars.sort_by(|a, b| b.swing().total_cmp(&a.swing()));
    Ok(bars)
}
