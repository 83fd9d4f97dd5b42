//! Eigen numerics of `M qddot + C qdot + K q = 0`.
//!
//! - Undamped: `K phi = w^2 M phi`, reduced with the Cholesky factor of `M`
//!   (`M = L L^T`, `A = L^-1 K L^-T`, `phi = L^-T y`). Shapes are
//!   mass-normalised (`phi^T M phi = 1`), their largest component positive.
//!   Each `w^2` is the Rayleigh quotient `u^T K u / u^T M u` of its shape
//!   (`u` the shape scaled to largest component 1), so a badly scaled model
//!   (a huge mass next to a small one) keeps its small frequencies. A mode is
//!   a rigid-body mode when `|u^T K u| / u^T u <= 1e-12 max|K_ij|` (no
//!   stiffness along it, judged on `K` alone, so a heavy mass is not taken
//!   for a free one); its frequency is 0. A direction with
//!   `u^T K u / u^T u < -1e-12 max|K_ij|` has negative stiffness: an error,
//!   never a 0 Hz mode.
//! - Damped: eigenvalues `lambda` of `[[0, I], [-M^-1 K, -M^-1 C]]`. An
//!   underdamped mode is a conjugate pair, `w_n = |lambda|`,
//!   `zeta = -Re(lambda) / |lambda|`, `w_d = |Im(lambda)|`; an overdamped
//!   mode is a pair of real roots `l1, l2 < 0`, `w_n = sqrt(l1 l2)`,
//!   `zeta = -(l1 + l2) / (2 w_n) >= 1`, `w_d = 0`. A pair with a zero root
//!   (`|lambda| <= 1e-6 max|lambda|`) is a rigid-body mode: `w_n = w_d = 0`,
//!   damping ratio not defined (NaN), not overdamped. Without damping
//!   (`C = 0`) every real part is 0, so an undamped model has `zeta = 0`
//!   exactly; otherwise real parts at rounding level (`<= 64 eps
//!   max|lambda|`) are 0.
//! - Resolution: a mass or stiffness matrix whose non-zero diagonal entries
//!   span more than [`MAX_DIAGONAL_RATIO`] (1e12) is an error
//!   ([`SolveError::MatrixIllConditioned`]): a 1e20 kg body next to a 0.03 kg
//!   fluid column, or a 1e20 N/m mount next to 1e5 N/m tires, has modes
//!   below what double precision resolves, and a rigid-body verdict relative
//!   to `max|K_ij|` would mean nothing.
//! - Kinetic-energy distribution of mode `j` over DOF `i`:
//!   `100 phi_ij (M phi_j)_i / (phi_j^T M phi_j)`; each column sums to 100.
//!
//! No result holds a negative zero.

use crate::error::SolveError;
use faer::Mat;
use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;
use std::f64::consts::TAU;

/// Relative stiffness below which a shape is a rigid-body mode.
const RIGID_STIFFNESS: f64 = 1e-12;
// Relative size below which a damped root is zero: the modal form's
// threshold for a zero pole, one constant for both.
use crate::solve::modal::ZERO_POLE as ZERO_ROOT;

/// Largest ratio of non-zero diagonal entries a modal analysis resolves.
pub const MAX_DIAGONAL_RATIO: f64 = 1e12;

/// Checks that the non-zero diagonal entries of `m` (`what`) span at most
/// [`MAX_DIAGONAL_RATIO`].
fn resolvable(what: &'static str, m: &DMatrix<f64>) -> Result<(), SolveError> {
    let d = m.diagonal();
    let nonzero = d.iter().map(|v| v.abs()).filter(|v| *v > 0.0);
    let (lo, hi) = nonzero.fold((f64::INFINITY, 0.0f64), |(lo, hi), v| {
        (lo.min(v), hi.max(v))
    });
    let decades = hi.log10() - lo.log10();
    if hi > 0.0 && decades > MAX_DIAGONAL_RATIO.log10() {
        Err(SolveError::MatrixIllConditioned { what, decades })
    } else {
        Ok(())
    }
}

/// `v + 0.0`: the same number, with `-0.0` turned into `0.0`.
pub(crate) fn no_negative_zero(v: f64) -> f64 {
    v + 0.0
}

/// Undamped modes: natural frequencies, mass-normalised shapes and which
/// modes are rigid-body modes.
#[derive(Debug, Clone, PartialEq)]
pub struct Undamped {
    /// Natural frequencies, Hz, ascending (0 for a rigid-body mode).
    pub frequency_hz: Vec<f64>,
    /// Mass-normalised shapes (columns), largest component positive.
    pub shapes: DMatrix<f64>,
    /// True for a mode with no stiffness along its shape.
    pub rigid_body: Vec<bool>,
}

fn finite(what: &'static str, ms: &[&DMatrix<f64>]) -> Result<(), SolveError> {
    if ms.iter().all(|m| m.iter().all(|v| v.is_finite())) {
        Ok(())
    } else {
        Err(SolveError::MatrixOverflow { what })
    }
}

/// Undamped modes of `k phi = w^2 m phi` (`m` symmetric positive definite,
/// `k` symmetric positive semi-definite).
///
/// Errors: [`SolveError::MassNotPositiveDefinite`],
/// [`SolveError::NegativeStiffness`], [`SolveError::MatrixIllConditioned`], [`SolveError::MatrixOverflow`] for
/// non-finite entries, [`SolveError::NoConvergence`].
///
/// # Panics
/// If `m` and `k` are not square matrices of one size.
pub fn undamped(m: &DMatrix<f64>, k: &DMatrix<f64>) -> Result<Undamped, SolveError> {
    assert!(
        m.is_square() && m.shape() == k.shape(),
        "m and k: square, one size"
    );
    finite("mass and stiffness matrices", &[m, k])?;
    resolvable("mass", m)?;
    resolvable("stiffness", k)?;
    let n = m.nrows();
    let l = m
        .clone()
        .cholesky()
        .ok_or(SolveError::MassNotPositiveDefinite)?
        .l();
    let l_inv = l.try_inverse().ok_or(SolveError::MassNotPositiveDefinite)?;
    let a = &l_inv * k * l_inv.transpose();
    let a = (&a + a.transpose()) * 0.5;
    finite("mass and stiffness matrices", &[&a])?;
    let eig =
        a.try_symmetric_eigen(f64::EPSILON, 1000 * n.max(1))
            .ok_or(SolveError::NoConvergence {
                what: "undamped modes",
            })?;
    let mut phi = l_inv.transpose() * eig.eigenvectors;
    let k_scale = k.amax();
    let mut w2 = Vec::with_capacity(n);
    let mut rigid = Vec::with_capacity(n);
    for mut col in phi.column_iter_mut() {
        // Sign convention: the largest component of each shape is positive.
        let imax = col.iamax();
        if col[imax] < 0.0 {
            col.neg_mut();
        }
        let u = &col / col[imax];
        let uku = u.dot(&(k * &u));
        let umu = u.dot(&(m * &u));
        let stiffness = uku / u.dot(&u);
        if stiffness < -RIGID_STIFFNESS * k_scale {
            return Err(SolveError::NegativeStiffness { stiffness });
        }
        let is_rigid = stiffness.abs() <= RIGID_STIFFNESS * k_scale;
        rigid.push(is_rigid);
        w2.push(if is_rigid { 0.0 } else { uku / umu });
    }
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&i, &j| w2[i].total_cmp(&w2[j]));
    Ok(Undamped {
        frequency_hz: order
            .iter()
            .map(|&i| no_negative_zero(w2[i].sqrt() / TAU))
            .collect(),
        shapes: DMatrix::from_fn(n, n, |r, c| no_negative_zero(phi[(r, order[c])])),
        rigid_body: order.iter().map(|&i| rigid[i]).collect(),
    })
}

/// Kinetic-energy distribution (percent) of each column of `shapes` over
/// DOFs: `100 phi_ij (M phi_j)_i / (phi_j^T M phi_j)`. Same shape as `shapes`.
pub fn energy_percent(m: &DMatrix<f64>, shapes: &DMatrix<f64>) -> DMatrix<f64> {
    let mp = m * shapes;
    DMatrix::from_fn(shapes.nrows(), shapes.ncols(), |i, j| {
        let total = shapes.column(j).dot(&mp.column(j));
        no_negative_zero(100.0 * shapes[(i, j)] * mp[(i, j)] / total)
    })
}

/// A damped mode: one eigenvalue of the first-order form (or a pair of real roots).
#[derive(Debug, Clone, PartialEq)]
pub struct DampedMode {
    /// `w_n / 2 pi`, Hz (0 for a rigid-body mode).
    pub natural_frequency_hz: f64,
    /// `w_d / 2 pi`, Hz (0 when overdamped or rigid-body).
    pub damped_frequency_hz: f64,
    /// `zeta` (>= 1 when overdamped; NaN, not defined, for a rigid-body mode).
    pub damping_ratio: f64,
    /// True for a pair of negative real roots.
    pub overdamped: bool,
    /// True for a pair with a zero root: no stiffness along the shape.
    pub rigid_body: bool,
    /// Displacement part of the eigenvector, scaled so its largest component is 1.
    pub shape: DVector<Complex64>,
}

/// Damped modes of `m qddot + c qdot + k q = 0`, sorted by damped frequency
/// (overdamped and rigid-body ones, with damped frequency 0, by natural
/// frequency first).
///
/// Errors: [`SolveError::MassNotPositiveDefinite`], [`SolveError::MatrixOverflow`]
/// for non-finite entries, [`SolveError::MatrixIllConditioned`], [`SolveError::NoConvergence`].
///
/// # Panics
/// If `m`, `c` and `k` are not square matrices of one size.
pub fn damped(
    m: &DMatrix<f64>,
    c: &DMatrix<f64>,
    k: &DMatrix<f64>,
) -> Result<Vec<DampedMode>, SolveError> {
    assert!(
        m.is_square() && m.shape() == k.shape() && m.shape() == c.shape(),
        "m, c and k: square, one size"
    );
    let what = "mass, damping and stiffness matrices";
    finite(what, &[m, c, k])?;
    resolvable("mass", m)?;
    resolvable("stiffness", k)?;
    let n = m.nrows();
    let m_inv = m
        .clone()
        .cholesky()
        .ok_or(SolveError::MassNotPositiveDefinite)?
        .inverse();
    let (mk, mc) = (&m_inv * k, &m_inv * c);
    let undamped = c.iter().all(|v| *v == 0.0);
    finite(what, &[&mk, &mc])?;
    let a = Mat::<f64>::from_fn(2 * n, 2 * n, |i, j| match (i < n, j < n) {
        (true, true) => 0.0,
        (true, false) => f64::from(u8::from(i == j - n)),
        (false, true) => -mk[(i - n, j)],
        (false, false) => -mc[(i - n, j - n)],
    });
    let eig = a.eigen().map_err(|_| SolveError::NoConvergence {
        what: "damped modes",
    })?;
    let (s, u) = (eig.S().column_vector(), eig.U());
    let scale = (0..2 * n).map(|i| s[i].norm()).fold(1.0, f64::max);
    let shape_of = |j: usize| {
        let v = DVector::from_fn(n, |i, _| u[(i, j)]);
        let imax = (0..n)
            .max_by(|&a, &b| v[a].norm().total_cmp(&v[b].norm()))
            .unwrap_or(0);
        let pivot = v[imax];
        let v = if pivot.norm() > 0.0 { v / pivot } else { v };
        v.map(|z| Complex64::new(no_negative_zero(z.re), no_negative_zero(z.im)))
    };
    let mut modes = Vec::new();
    let mut real_roots = Vec::new();
    for j in 0..2 * n {
        let l = s[j];
        if l.norm() <= ZERO_ROOT * scale {
            real_roots.push((0.0, j));
        } else if l.im.abs() <= 1e-9 * scale {
            real_roots.push((l.re, j));
        } else if l.im > 0.0 {
            let re = if undamped || l.re.abs() <= 64.0 * f64::EPSILON * scale {
                0.0
            } else {
                l.re
            };
            let wn = if undamped { l.im.abs() } else { l.norm() };
            modes.push(DampedMode {
                natural_frequency_hz: wn / TAU,
                damped_frequency_hz: l.im / TAU,
                damping_ratio: no_negative_zero(-re / wn),
                overdamped: false,
                rigid_body: false,
                shape: shape_of(j),
            });
        }
    }
    // Real roots pair up by shape: each root goes with the remaining root
    // whose shape it resembles most.
    let mac = |a: &DVector<Complex64>, b: &DVector<Complex64>| {
        let ab = a.dotc(b).norm_sqr();
        ab / (a.dotc(a).re * b.dotc(b).re)
    };
    let mut pool: Vec<(f64, DVector<Complex64>)> = real_roots
        .into_iter()
        .map(|(l, j)| (l, shape_of(j)))
        .collect();
    pool.sort_by(|a, b| a.0.total_cmp(&b.0));
    while let Some((l1, v1)) = pool.pop() {
        let partner =
            (0..pool.len()).max_by(|&a, &b| mac(&v1, &pool[a].1).total_cmp(&mac(&v1, &pool[b].1)));
        let l2 = partner.map(|p| pool.remove(p).0).unwrap_or(l1);
        let wn = (l1 * l2).abs().sqrt();
        let rigid_body = l1 == 0.0 || l2 == 0.0;
        modes.push(DampedMode {
            natural_frequency_hz: if rigid_body { 0.0 } else { wn / TAU },
            damped_frequency_hz: 0.0,
            damping_ratio: if rigid_body {
                f64::NAN
            } else {
                -(l1 + l2) / (2.0 * wn)
            },
            overdamped: !rigid_body,
            rigid_body,
            shape: v1,
        });
    }
    modes.sort_by(|a, b| {
        (a.damped_frequency_hz, a.natural_frequency_hz)
            .partial_cmp(&(b.damped_frequency_hz, b.natural_frequency_hz))
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    Ok(modes)
}
