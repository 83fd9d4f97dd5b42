//! The modal form of `D(w)^-1`: exact modal superposition over the 2n poles
//! of the quadratic eigenproblem, for models whose `D(w) = K - w^2 M + j w C`
//! does not depend on frequency otherwise, or whose only other term is a
//! constant loss (loss factors): `D(w) = K + j H - w^2 M + j w C`, `H` the
//! sum of `b^T (eta k) b` over the loss-factor coordinates (measured tables
//! are refused).
//!
//! With `Q(s) = s^2 M + s C + K` (so `D(w) = Q(j w)`), symmetric `M`, `C`,
//! `K` and `M` positive definite, the 2n eigenvalues `l_k` of the
//! state-space matrix `[[0, I], [-M^-1 K, -M^-1 C]]` are the poles of
//! `Q(s)^-1`; when they are simple, the right and left eigenvectors of
//! `Q(l_k)` coincide (`Q(l_k) x_k = 0`, `x_k^T Q(l_k) = 0`) and
//!
//! ```text
//! X(w) = sum_k x_k x_k^T R(w) / ((j w - l_k) x_k^T Q'(l_k) x_k),
//! Q'(l) = 2 l M + C,   R(w) = K_u + F_u + j w C_u
//! ```
//!
//! exactly: no mode is truncated (the partial fractions of `Q(s)^-1`, whose
//! polynomial part is zero since `Q(s)^-1 -> 0` as `s -> inf`).
//!
//! Numerics: the eigenvalues are those of the state-space matrix scaled to
//! `s = alpha t` (`alpha^2` the largest diagonal entry of `M^-1 K`, so its
//! blocks are of order one), by balancing, Hessenberg reduction and
//! Francis' double-shift QR without Schur vectors (module `eigenvalues`:
//! bounded work, and a backward error ten times below the unbalanced Schur
//! form's on the vehicle models). Each eigenvector is one step of inverse
//! iteration on the n x n complex `Q(l_k)` (partial-pivot LU, Wilkinson's
//! start `U x = 1`), then the pole is corrected by one Newton step on the
//! two-sided Rayleigh functional, `l <- l - x^T Q(l) x / x^T Q'(l) x`
//! (error of second order in the vector's). The poles of a real system are
//! real or come in conjugate pairs with conjugate vectors: each pair (and
//! each pair of real poles) is summed as one term with real coefficients,
//! `N(s) / (s^2 + d1 s + d0)`, so a frequency costs one complex reciprocal
//! per pair and a real polynomial per output.
//!
//! With a loss, `Q(s) = s^2 M + s C + K + j H` is complex symmetric, not
//! real: its 2n poles have no conjugate partners (`Q(l) x = 0` and
//! `x^T Q(l) = 0` still share `x`, so the same expansion holds, exactly, for
//! the `D(w) = Q(j w)` the sweep solves at every `w`). They are the
//! eigenvalues of the complex state-space matrix (faer's complex Schur
//! form), each vector and pole refined as above, and each pole is summed
//! alone, `P(j w) / (j w - l)` with complex coefficients: a frequency
//! costs one complex reciprocal per pole.
//!
//! Checks (a [`ModalFailure`] names the reason; the caller then solves
//! directly):
//! - the model must have no measured table, its matrices be finite, `M`
//!   positive definite, every pole and vector finite;
//! - no pole near defective: `|x|^2 |Q'(l)|_F / |x^T Q'(l) x|` at most
//!   [`MAX_MODAL_CONDITION`];
//! - no zero pole ([`ZERO_POLE`]: a part without stiffness to ground);
//! - no two poles closer than [`MIN_POLE_SEPARATION`] relative to the larger
//!   (inverse iteration cannot separate the vectors of a near-double pole);
//! - the backward error `|D X - R|_F / (|D|_F |X|_F + |R|_F)` of the modal
//!   `X` at the check frequencies (half the smallest pole magnitude, the
//!   poles' geometric mean, twice the largest, and any the caller adds)
//!   at most [`RESIDUAL_BOUND`].

use crate::assembly::SystemMatrices;
use crate::error::{ArgumentError, Error};
use crate::response::{OutputMaps, ResponseId};
use faer::diag::Diag;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::{Mat, Par};
use nalgebra::DMatrix;
use num_complex::Complex64;
use std::f64::consts::TAU;
use std::sync::OnceLock;

mod eigenvalues;

/// Largest accepted `|x|^2 |Q'(l)|_F / |x^T Q'(l) x|` of a pole: a pole
/// `delta` away from a defective double pole has about `2 |l| / delta`, and
/// its residue `x x^T / x^T Q' x` loses that factor in accuracy; at 1e6 six
/// of sixteen digits are gone, which still leaves the 1e-9 the modal form
/// is held to.
pub const MAX_MODAL_CONDITION: f64 = 1e6;

/// Smallest accepted `|l_i - l_j| / max(|l_i|, |l_j|)` of two poles: inverse
/// iteration started `eps |l|` from one pole mixes in the vector of a pole
/// `delta` away by about `eps |l| / delta`, 2e-10 at this bound.
pub const MIN_POLE_SEPARATION: f64 = 1e-6;

/// Largest `|l_k| / max |l|` of a zero pole, refused: a part of the model
/// with no stiffness path to ground (as for a rigid-body mode in
/// [`crate::modes`]), whose computed pole is rounding noise, so the modal
/// sum near 0 Hz would be too.
pub const ZERO_POLE: f64 = 1e-6;

/// Largest accepted backward error `|D X - R|_F / (|D|_F |X|_F + |R|_F)` of
/// the modal solution at a check frequency. The LU's is about `n eps`
/// (3e-15 for 14 DOFs); the modal form reaches 3e-15 to 6e-14 on the
/// models here (0.1 to 100 Hz), so 1e-11 refuses only a form that has lost
/// accuracy (the forward error is at most the condition of `D(w)` times
/// the backward error).
pub const RESIDUAL_BOUND: f64 = 1e-11;

/// Why the modal form does not apply; the caller solves directly.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ModalFailure {
    /// `D(w)` has frequency-dependent terms (measured tables).
    #[error(
        "the model has frequency-dependent stiffness terms (a measured table): D(w) is not \
         K + j H - w^2 M + j w C"
    )]
    FrequencyDependent,
    /// An entry of `M`, `C`, `K` or the input matrices is not finite.
    #[error("a system matrix has a non-finite entry")]
    NonFinite,
    /// `M` is not positive definite (no state-space form).
    #[error("the mass matrix is not positive definite")]
    MassNotPositiveDefinite,
    /// The QR iteration for the eigenvalues did not converge.
    #[error("the eigenvalue iteration did not converge")]
    NoConvergence,
    /// A pole or its vector is not finite, or the poles are not real or
    /// conjugate pairs.
    #[error("pole {pole} is not finite or has no conjugate partner")]
    BadPole {
        /// Index of the pole.
        pole: usize,
    },
    /// A pole is near defective: `|x|^2 |Q'| / |x^T Q' x|` is `condition`.
    #[error("pole {pole} ({value}) is near defective: modal condition {condition:e} > {MAX_MODAL_CONDITION:e}")]
    NearDefective {
        /// Index of the pole.
        pole: usize,
        /// The pole, rad/s.
        value: Complex64,
        /// Its modal condition.
        condition: f64,
    },
    /// A pole is zero to [`ZERO_POLE`]: a part without stiffness to ground.
    #[error("pole {pole} ({value}) is zero to rounding: a part of the model has no stiffness path to ground")]
    ZeroPole {
        /// Index of the pole.
        pole: usize,
        /// The pole, rad/s.
        value: Complex64,
    },
    /// Two poles are closer than [`MIN_POLE_SEPARATION`].
    #[error(
        "poles {a} and {b} ({value_a}, {value_b}) are closer than {MIN_POLE_SEPARATION:e} relative"
    )]
    ClosePoles {
        /// Index of the first pole.
        a: usize,
        /// Index of the second pole.
        b: usize,
        /// The first pole, rad/s.
        value_a: Complex64,
        /// The second pole, rad/s.
        value_b: Complex64,
    },
    /// The backward error at a check frequency exceeds [`RESIDUAL_BOUND`].
    #[error("modal residual {residual:e} at {frequency_hz} Hz exceeds {RESIDUAL_BOUND:e}")]
    Residual {
        /// The check frequency, Hz.
        frequency_hz: f64,
        /// The backward error found there.
        residual: f64,
    },
}

/// One pole with its vector, `x^T Q'(l) x` and, per input,
/// `(x^T (K_u + F_u), x^T C_u)`.
#[derive(Debug, Clone)]
struct Pole {
    l: Complex64,
    x: Vec<Complex64>,
    a: Complex64,
    right: Vec<(Complex64, Complex64)>,
}

impl Pole {
    fn conj(&self) -> Pole {
        Pole {
            l: self.l.conj(),
            x: self.x.iter().map(|v| v.conj()).collect(),
            a: self.a.conj(),
            right: self
                .right
                .iter()
                .map(|(r, i)| (r.conj(), i.conj()))
                .collect(),
        }
    }
}

/// Two poles summed as one real term `N(s) / (s^2 + d1 s + d0)`: a
/// conjugate pair or two real poles.
#[derive(Debug, Clone)]
struct Term {
    pa: Pole,
    pb: Pole,
    d0: f64,
    d1: f64,
}

impl Term {
    fn new(pa: Pole, pb: Pole) -> Self {
        Self {
            d0: (pa.l * pb.l).re,
            d1: -(pa.l + pb.l).re,
            pa,
            pb,
        }
    }

    /// The real coefficients of `N(s) = Pa(s) (s - lb) + Pb(s) (s - la)`
    /// from the complex coefficients of `Pa`, `Pb` (lowest power first).
    fn numerator<const P: usize, const N: usize>(
        &self,
        pa: [Complex64; P],
        pb: [Complex64; P],
    ) -> [f64; N] {
        debug_assert_eq!(N, P + 1);
        let z = Complex64::new(0.0, 0.0);
        let at = |p: &[Complex64; P], m: usize| if m < P { p[m] } else { z };
        std::array::from_fn(|m| {
            let below = |p: &[Complex64; P]| if m == 0 { z } else { at(p, m - 1) };
            (below(&pa) - self.pb.l * at(&pa, m) + below(&pb) - self.pa.l * at(&pb, m)).re
        })
    }
}

/// `D(w)^-1` of a frequency-independent model as a modal sum (module docs).
#[derive(Debug, Clone)]
pub struct ModalForm {
    n: usize,
    n_in: usize,
    /// The pairs of poles of a real system, each summed as one real term.
    terms: Vec<Term>,
    /// The poles of a system with a loss (`j H`), each summed alone.
    singles: Vec<Pole>,
    /// The full-X coefficients, made by the first [`ModalForm::solve_into`].
    full: OnceLock<Full>,
}

/// The coefficients of every entry of `X`: per real term `[n0, n1, n2]`,
/// index `(t * n_in + j) * n + i`; per single pole `[c0, c1]` (the entry is
/// `(c0 + j w c1) / (j w - l)`), the same index over the singles.
#[derive(Debug, Clone, Default)]
struct Full {
    terms: Vec<[f64; 3]>,
    singles: Vec<[Complex64; 2]>,
}

impl ModalForm {
    /// The modal form of `s`, checked at its default frequencies (module docs).
    pub fn new(s: &SystemMatrices) -> Result<ModalForm, ModalFailure> {
        Self::with_check(s, &[])
    }

    /// As [`ModalForm::new`], checking the residual at `frequency_hz` too
    /// (e.g. the ends and the middle of a band).
    ///
    /// # Panics
    /// If `M`, `C`, `K` are not n x n or the input matrices not n x n_in
    /// (as [`crate::assemble`] makes them).
    pub fn with_check(s: &SystemMatrices, frequency_hz: &[f64]) -> Result<ModalForm, ModalFailure> {
        let (n, n_in) = (s.k.nrows(), s.ku.ncols());
        assert!(
            [&s.k, &s.m, &s.c].iter().all(|a| a.shape() == (n, n))
                && [&s.ku, &s.cu, &s.fu].iter().all(|a| a.shape() == (n, n_in)),
            "M, C, K n x n and K_u, C_u, F_u n x n_in"
        );
        let h = loss_matrix(s)?;
        let all = [&s.k, &s.m, &s.c, &s.ku, &s.cu, &s.fu];
        if !all
            .into_iter()
            .chain(h.as_ref())
            .all(|a| a.iter().all(|v| v.is_finite()))
        {
            return Err(ModalFailure::NonFinite);
        }
        let mut poles = poles(s, h.as_ref())?;
        let rr = &s.ku + &s.fu;
        for p in &mut poles {
            p.right = (0..n_in)
                .map(|j| {
                    let dot = |a: &DMatrix<f64>| -> Complex64 {
                        p.x.iter()
                            .zip(a.column(j).iter())
                            .map(|(x, &v)| x * v)
                            .sum()
                    };
                    (dot(&rr), dot(&s.cu))
                })
                .collect();
        }
        let (terms, singles) = match h {
            None => (pair_up(poles)?, Vec::new()),
            Some(_) => {
                let all: Vec<Complex64> = poles.iter().map(|p| p.l).collect();
                check_separation(&all)?;
                (Vec::new(), poles)
            }
        };
        let form = ModalForm {
            n,
            n_in,
            terms,
            singles,
            full: OnceLock::new(),
        };
        let magnitudes: Vec<f64> = form.poles().iter().map(|l| l.norm()).collect();
        let (lo, hi) = magnitudes
            .iter()
            .fold((f64::INFINITY, 0.0f64), |(lo, hi), &v| {
                (lo.min(v), hi.max(v))
            });
        let mut check: Vec<f64> = if n == 0 {
            Vec::new()
        } else {
            vec![0.5 * lo, (lo * hi).sqrt(), 2.0 * hi]
                .into_iter()
                .map(|w| w / TAU)
                .collect()
        };
        check.extend_from_slice(frequency_hz);
        for &f in &check {
            let residual = form.residual(s, f);
            if residual.is_nan() || residual > RESIDUAL_BOUND {
                return Err(ModalFailure::Residual {
                    frequency_hz: f,
                    residual,
                });
            }
        }
        Ok(form)
    }

    /// Number of DOFs.
    pub fn n_dof(&self) -> usize {
        self.n
    }

    /// Number of inputs.
    pub fn n_inputs(&self) -> usize {
        self.n_in
    }

    /// The 2n poles `l_k`, rad/s (`Re < 0` for a damped mode; for a real
    /// system a conjugate pair or a pair of real roots per term).
    pub fn poles(&self) -> Vec<Complex64> {
        self.terms
            .iter()
            .flat_map(|t| [t.pa.l, t.pb.l])
            .chain(self.singles.iter().map(|p| p.l))
            .collect()
    }

    /// Whether the system has a loss (`j H`): its poles are summed one by
    /// one with complex coefficients.
    pub fn has_loss(&self) -> bool {
        !self.singles.is_empty()
    }

    /// The full solution `X(w)` (n_dof x n_inputs) at angular frequency
    /// `omega` (rad/s) into `x`, one real term per pair of poles. Allocates
    /// nothing after the first call (which folds the coefficients: n_dof x
    /// n_inputs per pair).
    ///
    /// # Panics
    /// If `x` is not n_dof x n_inputs.
    pub fn solve_into(&self, omega: f64, x: &mut Mat<Complex64>) {
        assert!(
            x.nrows() == self.n && x.ncols() == self.n_in,
            "x has shape (n_dof, n_inputs)"
        );
        let full = self.full.get_or_init(|| self.full_numerators());
        let w2 = omega * omega;
        for j in 0..self.n_in {
            x.col_as_slice_mut(j).fill(Complex64::new(0.0, 0.0));
        }
        for (t, term) in self.terms.iter().enumerate() {
            let inv = inverse(term.d0, term.d1, omega, w2);
            for j in 0..self.n_in {
                let coef = &full.terms[(t * self.n_in + j) * self.n..][..self.n];
                for (o, c) in x.col_as_slice_mut(j).iter_mut().zip(coef) {
                    *o += Complex64::new(c[0] - c[2] * w2, c[1] * omega) * inv;
                }
            }
        }
        let jw = Complex64::new(0.0, omega);
        for (t, pole) in self.singles.iter().enumerate() {
            let inv = single_inverse(pole.l, omega);
            for j in 0..self.n_in {
                let coef = &full.singles[(t * self.n_in + j) * self.n..][..self.n];
                for (o, c) in x.col_as_slice_mut(j).iter_mut().zip(coef) {
                    *o += (c[0] + jw * c[1]) * inv;
                }
            }
        }
    }

    /// The backward error `|D X - R|_F / (|D|_F |X|_F + |R|_F)` of the modal
    /// solution at `frequency_hz` (`s` the matrices the form was made of),
    /// `X` summed pole by pole, `x_k (x_k^T R) / ((j w - l_k) x_k^T Q' x_k)`.
    pub fn residual(&self, s: &SystemMatrices, frequency_hz: f64) -> f64 {
        let (n, n_in) = (self.n, self.n_in);
        let w = TAU * frequency_hz;
        let jw = Complex64::new(0.0, w);
        let mut x = Mat::<Complex64>::zeros(n, n_in);
        let every = self.terms.iter().flat_map(|t| [&t.pa, &t.pb]);
        for pole in every.chain(&self.singles) {
            let f = 1.0 / ((jw - pole.l) * pole.a);
            for j in 0..n_in {
                let r = (pole.right[j].0 + jw * pole.right[j].1) * f;
                for (o, &xi) in x.col_as_slice_mut(j).iter_mut().zip(&pole.x) {
                    *o += xi * r;
                }
            }
        }
        // D(w), column-major, with the frequency-dependent terms.
        let mut d: Vec<Complex64> =
            s.k.iter()
                .zip(s.m.iter())
                .zip(s.c.iter())
                .map(|((&k, &m), &c)| Complex64::new(k - w * w * m, w * c))
                .collect();
        for t in &s.frequency_dependent {
            let k = t.stiffness.beyond_static(frequency_hz);
            for &(i, bi) in &t.b {
                for &(j, bj) in &t.b {
                    d[j * n + i] += k * (bi * bj);
                }
            }
        }
        let d_norm: f64 = d.iter().map(|v| v.norm_sqr()).sum();
        let (mut r_norm, mut x_norm, mut res) = (0.0, 0.0, 0.0);
        let mut dx = vec![Complex64::new(0.0, 0.0); n];
        for j in 0..n_in {
            dx.fill(Complex64::new(0.0, 0.0));
            for (col, &xk) in d.chunks_exact(n).zip(x.col_as_slice(j)) {
                for (o, &dik) in dx.iter_mut().zip(col) {
                    *o += dik * xk;
                }
            }
            for i in 0..n {
                let r = Complex64::new(s.ku[(i, j)] + s.fu[(i, j)], w * s.cu[(i, j)]);
                res += (dx[i] - r).norm_sqr();
                r_norm += r.norm_sqr();
                x_norm += x[(i, j)].norm_sqr();
            }
        }
        let den = d_norm.sqrt() * x_norm.sqrt() + r_norm.sqrt();
        if den == 0.0 {
            0.0
        } else {
            res.sqrt() / den
        }
    }

    /// The numerators of every entry of `X` per term and per single pole.
    fn full_numerators(&self) -> Full {
        let (n, n_in) = (self.n, self.n_in);
        let p = |pole: &Pole, i: usize, j: usize| {
            let xa = pole.x[i] / pole.a;
            [xa * pole.right[j].0, xa * pole.right[j].1]
        };
        let mut full = Full {
            terms: Vec::with_capacity(self.terms.len() * n_in * n),
            singles: Vec::with_capacity(self.singles.len() * n_in * n),
        };
        for term in &self.terms {
            for j in 0..n_in {
                for i in 0..n {
                    let (pa, pb) = (p(&term.pa, i, j), p(&term.pb, i, j));
                    full.terms.push(term.numerator::<2, 3>(pa, pb));
                }
            }
        }
        for pole in &self.singles {
            for j in 0..n_in {
                for i in 0..n {
                    full.singles.push(p(pole, i, j));
                }
            }
        }
        full
    }

    /// The one response `response` for the model inputs `inputs` as modal
    /// sums (the study's hot loop): `c^T x_k` and `x_k^T R` are folded into
    /// real coefficients once, so a frequency costs O(n_poles x n_inputs).
    /// `outputs` must be the output maps of the model the form was made of.
    /// Errors: a response outside `outputs`' labels, an input out of range
    /// or repeated, maps of another size, or a mount force with
    /// frequency-dependent terms.
    pub fn projected(
        &self,
        outputs: &OutputMaps,
        response: ResponseId,
        inputs: &[usize],
    ) -> Result<Projected, Error> {
        response.check(outputs.labels())?;
        if outputs.labels().dofs.len() != self.n {
            return Err(ArgumentError::new(
                "outputs",
                format!(
                    "the output maps have {} DOFs, the modal form {}",
                    outputs.labels().dofs.len(),
                    self.n
                ),
            )
            .into());
        }
        for (k, &j) in inputs.iter().enumerate() {
            if j >= self.n_in || inputs[..k].contains(&j) {
                return Err(ArgumentError::new(
                    "inputs",
                    format!(
                        "input index {j} is out of range or repeated: the model has {} inputs",
                        self.n_in
                    ),
                )
                .into());
            }
        }
        let rows = outputs.polynomial_rows(response).ok_or_else(|| {
            ArgumentError::new(
                "response",
                "a response with frequency-dependent terms (a loss factor, a table), or an \
                 isolation (a ratio), has no modal form",
            )
        })?;
        let nt = self.terms.len();
        let mut coef = Vec::with_capacity(nt * inputs.len());
        let mut single_coef = Vec::with_capacity(self.singles.len() * inputs.len());
        let gamma = |pole: &Pole| -> [Complex64; 3] {
            std::array::from_fn(|p| rows[p].iter().map(|&(d, v)| pole.x[d] * v).sum())
        };
        // `(c . x) (x^T R) / a` as a polynomial in `s = j w`, lowest power first.
        let p = |pole: &Pole, g: &[Complex64; 3], j: usize| {
            let (rho, iota) = (pole.right[j].0 / pole.a, pole.right[j].1 / pole.a);
            [
                g[0] * rho,
                g[0] * iota + g[1] * rho,
                g[1] * iota + g[2] * rho,
                g[2] * iota,
            ]
        };
        let gammas: Vec<_> = self
            .terms
            .iter()
            .map(|t| (gamma(&t.pa), gamma(&t.pb)))
            .collect();
        let single_gammas: Vec<_> = self.singles.iter().map(gamma).collect();
        for &j in inputs {
            for (t, term) in self.terms.iter().enumerate() {
                let pa = p(&term.pa, &gammas[t].0, j);
                let pb = p(&term.pb, &gammas[t].1, j);
                coef.push(term.numerator::<4, 5>(pa, pb));
            }
            for (pole, g) in self.singles.iter().zip(&single_gammas) {
                single_coef.push(p(pole, g, j));
            }
        }
        Ok(Projected {
            inputs: inputs.to_vec(),
            den: self.terms.iter().map(|t| (t.d0, t.d1)).collect(),
            coef,
            singles: self.singles.iter().map(|p| p.l).collect(),
            single_coef,
        })
    }
}

/// One response for a few inputs as modal sums (see [`ModalForm::projected`]).
#[derive(Debug, Clone)]
pub struct Projected {
    inputs: Vec<usize>,
    /// `(d0, d1)` per term.
    den: Vec<(f64, f64)>,
    /// `[n0..n4]`, index `k * n_terms + t` for the k-th input.
    coef: Vec<[f64; 5]>,
    /// The single poles (a system with a loss).
    singles: Vec<Complex64>,
    /// Their `[p0..p3]` (`P(s)`, lowest power first), index
    /// `k * n_singles + t` for the k-th input.
    single_coef: Vec<[Complex64; 4]>,
}

impl Projected {
    /// The model inputs, in the order of [`Projected::values`].
    pub fn inputs(&self) -> &[usize] {
        &self.inputs
    }

    /// The response at `omega` (rad/s) for model input `input`. Allocates nothing.
    ///
    /// # Panics
    /// If `input` is not one of [`Projected::inputs`].
    pub fn value(&self, omega: f64, input: usize) -> Complex64 {
        let k = self
            .inputs
            .iter()
            .position(|&j| j == input)
            .expect("the input was projected");
        let nt = self.den.len();
        let (w2, mut sum) = (omega * omega, Complex64::new(0.0, 0.0));
        for (&(d0, d1), c) in self.den.iter().zip(&self.coef[k * nt..(k + 1) * nt]) {
            sum += numerator(c, omega, w2) * inverse(d0, d1, omega, w2);
        }
        let ns = self.singles.len();
        for (&l, c) in self
            .singles
            .iter()
            .zip(&self.single_coef[k * ns..(k + 1) * ns])
        {
            sum += single(c, l, omega, w2);
        }
        sum
    }

    /// The response at `omega` (rad/s) for every input of
    /// [`Projected::inputs`] into `out` (one reciprocal per term for all
    /// inputs). Allocates nothing.
    ///
    /// # Panics
    /// If `out` is not as long as [`Projected::inputs`].
    pub fn values(&self, omega: f64, out: &mut [Complex64]) {
        assert_eq!(out.len(), self.inputs.len(), "one value per input");
        let nt = self.den.len();
        let w2 = omega * omega;
        out.fill(Complex64::new(0.0, 0.0));
        for (t, &(d0, d1)) in self.den.iter().enumerate() {
            let inv = inverse(d0, d1, omega, w2);
            for (k, o) in out.iter_mut().enumerate() {
                *o += numerator(&self.coef[k * nt + t], omega, w2) * inv;
            }
        }
        let ns = self.singles.len();
        for (t, &l) in self.singles.iter().enumerate() {
            let inv = single_inverse(l, omega);
            for (k, o) in out.iter_mut().enumerate() {
                *o += single_numerator(&self.single_coef[k * ns + t], omega, w2) * inv;
            }
        }
    }

    /// `|H|` at each of `frequency_hz` (Hz) for every input, row-major
    /// (frequency, input) into `out`: the same numbers as
    /// `value(2 pi f, input).norm()`, to the bit, computed for [`LANES`]
    /// frequencies at a time (one reciprocal per term for all inputs).
    /// Allocates nothing.
    ///
    /// # Panics
    /// If `out` is not `frequency_hz.len() * inputs().len()` long.
    pub fn magnitudes_into(&self, frequency_hz: &[f64], out: &mut [f64]) {
        let ni = self.inputs.len();
        assert_eq!(
            out.len(),
            frequency_hz.len() * ni,
            "one value per frequency and input"
        );
        if ni == 0 {
            return;
        }
        let blocks = frequency_hz.chunks(LANES).zip(out.chunks_mut(LANES * ni));
        for (f, rows) in blocks {
            for k0 in (0..ni).step_by(GROUP) {
                let k1 = ni.min(k0 + GROUP);
                let mag = self.block(f, k0..k1);
                for (i, row) in rows.chunks_exact_mut(ni).enumerate() {
                    row[k0..k1].copy_from_slice(&mag[i][..k1 - k0]);
                }
            }
        }
    }

    /// `|H|` at up to [`LANES`] frequencies for the inputs `ks` (at most
    /// [`GROUP`]), lane by lane the arithmetic of [`Projected::value`].
    #[inline]
    fn block(&self, f: &[f64], ks: std::ops::Range<usize>) -> [[f64; GROUP]; LANES] {
        let nt = self.den.len();
        let mut w = [0.0; LANES];
        for (w, &f) in w.iter_mut().zip(f) {
            *w = TAU * f;
        }
        let w2: [f64; LANES] = std::array::from_fn(|i| w[i] * w[i]);
        let mut re = [[0.0; LANES]; GROUP];
        let mut im = [[0.0; LANES]; GROUP];
        for (t, &(d0, d1)) in self.den.iter().enumerate() {
            let mut inv_re = [0.0; LANES];
            let mut inv_im = [0.0; LANES];
            for i in 0..LANES {
                let (a, b) = (d0 - w2[i], d1 * w[i]);
                let r = 1.0 / (a * a + b * b);
                inv_re[i] = a * r;
                inv_im[i] = -b * r;
            }
            for (g, k) in ks.clone().enumerate() {
                let c = &self.coef[k * nt + t];
                for i in 0..LANES {
                    let n_re = c[0] - w2[i] * (c[2] - w2[i] * c[4]);
                    let n_im = w[i] * (c[1] - w2[i] * c[3]);
                    re[g][i] += n_re * inv_re[i] - n_im * inv_im[i];
                    im[g][i] += n_re * inv_im[i] + n_im * inv_re[i];
                }
            }
        }
        let ns = self.singles.len();
        for (t, &l) in self.singles.iter().enumerate() {
            let inv: [Complex64; LANES] = std::array::from_fn(|i| single_inverse(l, w[i]));
            for (g, k) in ks.clone().enumerate() {
                let c = &self.single_coef[k * ns + t];
                for i in 0..LANES {
                    let v = single_numerator(c, w[i], w2[i]) * inv[i];
                    re[g][i] += v.re;
                    im[g][i] += v.im;
                }
            }
        }
        std::array::from_fn(|i| std::array::from_fn(|g| re[g][i].hypot(im[g][i])))
    }
}

/// Frequencies evaluated together by [`Projected::magnitudes_into`].
pub const LANES: usize = 4;
/// Inputs evaluated together by [`Projected::magnitudes_into`].
const GROUP: usize = 4;

/// `N(j w)` from the real coefficients `[n0..n4]`.
#[inline]
fn numerator(c: &[f64; 5], w: f64, w2: f64) -> Complex64 {
    Complex64::new(c[0] - w2 * (c[2] - w2 * c[4]), w * (c[1] - w2 * c[3]))
}

/// `1 / (d0 - w^2 + j d1 w)`.
#[inline]
fn inverse(d0: f64, d1: f64, w: f64, w2: f64) -> Complex64 {
    let (re, im) = (d0 - w2, d1 * w);
    let r = 1.0 / (re * re + im * im);
    Complex64::new(re * r, -im * r)
}

/// `P(j w) / (j w - l)` of a single pole, `P` from `[p0..p3]`.
#[inline]
fn single(p: &[Complex64; 4], l: Complex64, w: f64, w2: f64) -> Complex64 {
    single_numerator(p, w, w2) * single_inverse(l, w)
}

/// `P(j w) = (p0 - w^2 p2) + j w (p1 - w^2 p3)`.
#[inline]
fn single_numerator(p: &[Complex64; 4], w: f64, w2: f64) -> Complex64 {
    let (a, b) = (p[0] - p[2] * w2, p[1] - p[3] * w2);
    Complex64::new(a.re - w * b.im, a.im + w * b.re)
}

/// `1 / (j w - l)`.
#[inline]
fn single_inverse(l: Complex64, w: f64) -> Complex64 {
    let (re, im) = (-l.re, w - l.im);
    let r = 1.0 / (re * re + im * im);
    Complex64::new(re * r, -im * r)
}

/// The loss matrix `H` of a system whose only frequency-dependent terms
/// are loss factors (`k*(f) - k = j eta k` at every frequency): the sum of
/// `b^T (eta k) b`; `None` without such terms. A measured table (a
/// stiffness that varies with frequency) has no modal form.
fn loss_matrix(s: &SystemMatrices) -> Result<Option<DMatrix<f64>>, ModalFailure> {
    if s.frequency_dependent.is_empty() {
        return Ok(None);
    }
    let n = s.k.nrows();
    let mut h = DMatrix::zeros(n, n);
    for t in &s.frequency_dependent {
        let crate::model::ComplexStiffness::LossFactor {
            stiffness,
            loss_factor,
        } = &t.stiffness
        else {
            return Err(ModalFailure::FrequencyDependent);
        };
        t.add_to(&mut h, stiffness * loss_factor);
    }
    Ok(Some(h))
}

/// `Q(l) = l^2 M + l C + K (+ j H)`, column-major.
fn q_of(s: &SystemMatrices, h: Option<&DMatrix<f64>>, l: Complex64, out: &mut [Complex64]) {
    let l2 = l * l;
    let (m, c, k) = (s.m.as_slice(), s.c.as_slice(), s.k.as_slice());
    for (((o, &m), &c), &k) in out.iter_mut().zip(m).zip(c).zip(k) {
        *o = l2 * m + l * c + k;
    }
    if let Some(h) = h {
        for (o, &v) in out.iter_mut().zip(h.as_slice()) {
            *o += Complex64::new(0.0, v);
        }
    }
}

/// `x^T A x` for a real symmetric n x n `a` (column-major).
fn quadratic(a: &DMatrix<f64>, x: &[Complex64]) -> Complex64 {
    let n = x.len();
    a.as_slice()
        .chunks_exact(n.max(1))
        .zip(x)
        .map(|(col, &xj)| {
            let ax: Complex64 = col.iter().zip(x).map(|(&v, &xi)| xi * v).sum();
            ax * xj
        })
        .sum()
}

/// `|re| + |im|`: a cheap magnitude for pivoting and scaling.
#[inline]
fn l1(z: Complex64) -> f64 {
    z.re.abs() + z.im.abs()
}

/// The null vector of `Q(l)`: one step of inverse iteration, `U y = 1` after
/// a partial-pivot LU of `Q(l)` (an exactly zero pivot is replaced by
/// `eps max|Q|`), normalised to unit 2-norm.
fn null_vector(
    s: &SystemMatrices,
    h: Option<&DMatrix<f64>>,
    l: Complex64,
    q: &mut [Complex64],
) -> Vec<Complex64> {
    let n = s.k.nrows();
    q_of(s, h, l, q);
    let scale = q.iter().map(|&v| l1(v)).fold(0.0, f64::max);
    let tiny = f64::EPSILON * scale.max(f64::MIN_POSITIVE);
    let zero = Complex64::new(0.0, 0.0);
    for k in 0..n {
        let p = (k..n)
            .max_by(|&a, &b| l1(q[k * n + a]).total_cmp(&l1(q[k * n + b])))
            .expect("k < n");
        if p != k {
            for j in 0..n {
                q.swap(j * n + k, j * n + p);
            }
        }
        if q[k * n + k] == zero {
            q[k * n + k] = Complex64::new(tiny, 0.0);
        }
        let (done, rest) = q.split_at_mut((k + 1) * n);
        let col_k = &mut done[k * n..];
        let inv = 1.0 / col_k[k];
        for v in &mut col_k[k + 1..] {
            *v *= inv;
        }
        for col_j in rest.chunks_exact_mut(n) {
            let u = col_j[k];
            if u != zero {
                for (v, &lik) in col_j[k + 1..].iter_mut().zip(&col_k[k + 1..]) {
                    *v -= lik * u;
                }
            }
        }
    }
    let mut y = vec![Complex64::new(1.0, 0.0); n];
    for i in (0..n).rev() {
        let mut v = y[i];
        for j in i + 1..n {
            v -= q[j * n + i] * y[j];
        }
        y[i] = v / q[i * n + i];
    }
    let norm = y.iter().map(|v| v.norm_sqr()).sum::<f64>().sqrt();
    // Make a real system's real pole's vector real (it is, up to rounding)
    // and every vector's largest component positive real, for
    // reproducibility.
    let real = h.is_none() && l.im == 0.0;
    let imax = (0..n)
        .max_by(|&a, &b| y[a].norm().total_cmp(&y[b].norm()))
        .unwrap_or(0);
    let phase = if n > 0 && y[imax].norm() > 0.0 {
        y[imax].conj() / y[imax].norm()
    } else {
        Complex64::new(1.0, 0.0)
    };
    y.iter()
        .map(|v| {
            let v = v * phase / norm;
            if real {
                Complex64::new(v.re, 0.0)
            } else {
                v
            }
        })
        .collect()
}

/// The poles with vectors and `x^T Q' x`, refined, checked for finiteness
/// and near-defectiveness: of a real system (`h` none) the upper half-plane
/// and real ones (the others are their conjugates), of a system with the
/// loss `j H` all 2n.
fn poles(s: &SystemMatrices, h: Option<&DMatrix<f64>>) -> Result<Vec<Pole>, ModalFailure> {
    let n = s.k.nrows();
    if n == 0 {
        return Ok(Vec::new());
    }
    let chol =
        s.m.clone()
            .cholesky()
            .ok_or(ModalFailure::MassNotPositiveDefinite)?;
    let (mk, mc) = (chol.solve(&s.k), chol.solve(&s.c));
    let alpha2 = (0..n).map(|i| mk[(i, i)].abs()).fold(0.0, f64::max);
    let alpha = if alpha2 > 0.0 { alpha2.sqrt() } else { 1.0 };
    let n2 = 2 * n;
    // The eigenvalues of the state-space matrix scaled to s = alpha t.
    let eig: Vec<Complex64> = match h {
        None => {
            let mut a = vec![0.0; n2 * n2];
            for i in 0..n {
                a[i * n2 + n + i] = 1.0;
                for j in 0..n {
                    a[(n + i) * n2 + j] = -mk[(i, j)] / (alpha * alpha);
                    a[(n + i) * n2 + n + j] = -mc[(i, j)] / alpha;
                }
            }
            let eig = eigenvalues::eigenvalues(&mut a, n2).ok_or(ModalFailure::NoConvergence)?;
            let upper = eig.iter().filter(|l| l.im > 0.0).count();
            let lower = eig.iter().filter(|l| l.im < 0.0).count();
            if upper != lower {
                return Err(ModalFailure::BadPole { pole: 0 });
            }
            // The lower ones are the conjugates of the upper.
            eig.into_iter().filter(|t| t.im >= 0.0).collect()
        }
        Some(h) => {
            let mh = chol.solve(h);
            let a = Mat::<Complex64>::from_fn(n2, n2, |i, j| match (i < n, j < n) {
                (true, true) => Complex64::new(0.0, 0.0),
                (true, false) => Complex64::new(f64::from(u8::from(i == j - n)), 0.0),
                (false, true) => -Complex64::new(mk[(i - n, j)], mh[(i - n, j)]) / (alpha * alpha),
                (false, false) => Complex64::new(-mc[(i - n, j - n)] / alpha, 0.0),
            });
            // Serial: a design's form is built inside a parallel study.
            use faer::linalg::evd::{evd_cplx, evd_scratch, ComputeEigenvectors};
            let no = ComputeEigenvectors::No;
            let scratch = evd_scratch::<Complex64>(n2, no, no, Par::Seq, Default::default());
            let mut mem = MemBuffer::new(scratch);
            let mut eig = Diag::<Complex64>::zeros(n2);
            evd_cplx(
                a.as_ref(),
                eig.as_mut(),
                None,
                None,
                Par::Seq,
                MemStack::new(&mut mem),
                Default::default(),
            )
            .map_err(|_| ModalFailure::NoConvergence)?;
            eig.column_vector().iter().copied().collect()
        }
    };
    let mut q = vec![Complex64::new(0.0, 0.0); n * n];
    let mut out = Vec::with_capacity(eig.len());
    let mm = s.m.norm_squared();
    let cc = s.c.norm_squared();
    let mc_dot = s.m.dot(&s.c);
    let j = Complex64::new(0.0, 1.0);
    for (k, t) in eig.iter().enumerate() {
        let l0 = t * alpha;
        if !(l0.re.is_finite() && l0.im.is_finite()) {
            return Err(ModalFailure::BadPole { pole: k });
        }
        let x = null_vector(s, h, l0, &mut q);
        let (xm, xc, xk) = (
            quadratic(&s.m, &x),
            quadratic(&s.c, &x),
            quadratic(&s.k, &x),
        );
        let xh = h.map_or(Complex64::new(0.0, 0.0), |h| j * quadratic(h, &x));
        // Newton on x^T Q(l) x = 0.
        let f = l0 * l0 * xm + l0 * xc + xk + xh;
        let fp = 2.0 * l0 * xm + xc;
        let l = if fp != Complex64::new(0.0, 0.0) {
            l0 - f / fp
        } else {
            l0
        };
        let l = if h.is_none() && t.im == 0.0 {
            Complex64::new(l.re, 0.0)
        } else {
            l
        };
        let a = 2.0 * l * xm + xc;
        let finite = |z: Complex64| z.re.is_finite() && z.im.is_finite();
        if !(finite(l) && finite(a) && x.iter().all(|&v| finite(v))) {
            return Err(ModalFailure::BadPole { pole: k });
        }
        // |2 l M + C|_F^2 = 4 |l|^2 |M|_F^2 + 4 Re(l) <M, C> + |C|_F^2 (M, C real).
        let qp_norm = (4.0 * l.norm_sqr() * mm + 4.0 * l.re * mc_dot + cc)
            .max(0.0)
            .sqrt();
        let condition = qp_norm / a.norm(); // |x| = 1
        if condition.is_nan() || condition > MAX_MODAL_CONDITION {
            return Err(ModalFailure::NearDefective {
                pole: k,
                value: l,
                condition,
            });
        }
        out.push(Pole {
            l,
            x,
            a,
            right: Vec::new(),
        });
    }
    Ok(out)
}

/// Pairs the poles into real terms (each upper pole with its conjugate,
/// the real poles in ascending order two by two) after checking their
/// separation.
fn pair_up(poles: Vec<Pole>) -> Result<Vec<Term>, ModalFailure> {
    let all: Vec<Complex64> = poles
        .iter()
        .flat_map(|p| {
            if p.l.im == 0.0 {
                vec![p.l]
            } else {
                vec![p.l, p.l.conj()]
            }
        })
        .collect();
    check_separation(&all)?;
    let (mut real, complex): (Vec<Pole>, Vec<Pole>) =
        poles.into_iter().partition(|p| p.l.im == 0.0);
    if real.len() % 2 != 0 {
        return Err(ModalFailure::BadPole {
            pole: all.len() - 1,
        });
    }
    real.sort_by(|a, b| a.l.re.total_cmp(&b.l.re));
    let mut terms: Vec<Term> = complex
        .into_iter()
        .map(|p| {
            let c = p.conj();
            Term::new(p, c)
        })
        .collect();
    let mut it = real.into_iter();
    while let (Some(a), Some(b)) = (it.next(), it.next()) {
        terms.push(Term::new(a, b));
    }
    Ok(terms)
}

/// Checks that no pole of `all` is zero to [`ZERO_POLE`] and no two are
/// closer than [`MIN_POLE_SEPARATION`].
fn check_separation(all: &[Complex64]) -> Result<(), ModalFailure> {
    let largest = all.iter().map(|l| l.norm_sqr()).fold(0.0, f64::max);
    if let Some(k) = all
        .iter()
        .position(|l| l.norm_sqr() <= ZERO_POLE * ZERO_POLE * largest)
    {
        return Err(ModalFailure::ZeroPole {
            pole: k,
            value: all[k],
        });
    }
    for i in 0..all.len() {
        for j in i + 1..all.len() {
            let gap2 = (all[i] - all[j]).norm_sqr();
            let size2 = all[i].norm_sqr().max(all[j].norm_sqr());
            if gap2.is_nan() || gap2 <= MIN_POLE_SEPARATION * MIN_POLE_SEPARATION * size2 {
                return Err(ModalFailure::ClosePoles {
                    a: i,
                    b: j,
                    value_a: all[i],
                    value_b: all[j],
                });
            }
        }
    }
    Ok(())
}
