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
use super::evaluate::{DesignError, Study};
use super::param::{Parameter, Target};
use crate::assembly::{assemble, FrequencyDependentTerm, SystemMatrices};
use crate::element::{self, rubber_mount};
use crate::error::{ArgumentError, Error, SolveError};
use crate::model::{Model, BODY_RX, BODY_RY, BODY_Z};
use crate::response::OutputMaps;
use crate::response::ResponseId;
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
pub(crate) fn magnitude_derivative(h: Complex64, dh: Complex64) -> f64 {
    let m = h.norm();
    if m > 0.0 {
        (h.conj() * dh).re / m
    } else {
        0.0
    }
}

/// Mass-normalised `phi` (`phi^T M phi = 1`).
pub(crate) fn mass_normalised(m: &DMatrix<f64>, phi: DVector<f64>) -> DVector<f64> {
    let s = phi.dot(&(m * &phi)).sqrt();
    phi / s
}

/// `d f / dp` of an undamped mode `k phi = w^2 m phi` at `f` Hz with
/// mass-normalised `phi`: `d(w^2) = phi^T (dK - w^2 dM) phi`, `df = d(w^2) /
/// (8 pi^2 f)`; 0 for a rigid-body mode (f = 0).
pub(crate) fn frequency_derivative(
    f: f64,
    phi: &DVector<f64>,
    dk: &DMatrix<f64>,
    dm: &DMatrix<f64>,
) -> f64 {
    if f <= 0.0 {
        return 0.0;
    }
    let lambda = (TAU * f).powi(2);
    let dl = phi.dot(&((dk - dm * lambda) * phi));
    dl / (2.0 * TAU * TAU * f)
}

/// What a metric's gradient is computed from, made once per design for
/// every metric: the design's model, the study's parameters as targets,
/// the assembled matrices and output maps, each target's exact matrix
/// derivatives and element tangents, and one direct-differentiation
/// [`Engine`] made when a metric first needs it.
pub(crate) struct GradientContext<'a> {
    pub study: &'a Study,
    pub model: &'a Model,
    pub targets: Vec<Target>,
    pub s: SystemMatrices,
    pub ds: Vec<SystemMatrices>,
    pub tangents: Vec<Vec<ElementTangent>>,
    pub outputs: OutputMaps,
    engine: Option<Engine>,
    /// Whether the engine computes the frequency derivatives (a metric
    /// needs them).
    with_omega: bool,
}

impl GradientContext<'_> {
    /// The engine of the design for the targets, made on first use.
    pub(crate) fn engine(&mut self) -> Result<&mut Engine, Error> {
        if self.engine.is_none() {
            self.engine = Some(Engine::new(self.model, &self.targets, self.with_omega)?);
        }
        Ok(self.engine.as_mut().expect("just made"))
    }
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
        let mut cx = GradientContext {
            study: self,
            model,
            s: assemble(model),
            ds: targets
                .iter()
                .map(|&t| matrix_derivative(model, t))
                .collect(),
            tangents: targets
                .iter()
                .map(|&t| element_tangents(model, t))
                .collect(),
            outputs: OutputMaps::new(model),
            targets,
            engine: None,
            with_omega: self
                .metrics()
                .iter()
                .any(|m| m.kind().needs_frequency_derivatives()),
        };
        let mut out = Vec::with_capacity(self.metrics().len() * cx.targets.len());
        for metric in self.metrics() {
            out.extend(metric.kind().gradient(&mut cx)?);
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
