//! Non-linear least squares on the complex stiffness (Levenberg-Marquardt,
//! the `levenberg-marquardt` crate), in log-parameters so every group stays
//! positive: the optimiser's variables are `x_i = ln(p_i / p0_i)`, relative
//! to the starting value `p0`, so that its first trust region (a step of at
//! most [`STEP_BOUND`] in `x`) is a bounded factor on every group. They are
//! held within `|x_i| <= X_LIMIT`, where every group and `K*` stay finite.
//!
//! Residuals are relative: for each point `i`, the real and imaginary parts
//! of `(K*(w_i; p) - K_i) / |K_i|`, so each point weighs the same whatever
//! its stiffness. At the optimum `x = ln p` the parameter covariance is
//! `s^2 (J^T J)^-1` with `s^2 = |r|^2 / (2 n - 5)`; the standard uncertainty
//! of a quantity is `q_i sqrt(cov_ii)` (to first order), its relative
//! uncertainty `sqrt(cov_ii)`.
//!
//! That covariance assumes independent residuals, which holds when the
//! model form is right and the misfit is noise. Residuals ordered by
//! frequency that run in long stretches of one sign say the form is wrong
//! (a rubber with a loss factor fitted with a viscous one, a second fluid
//! resonance): each series (real parts, imaginary parts) gets a runs test
//! (Wald-Wolfowitz: `z = (R - E[R]) / sd(R)` for `R` runs of signs), and the
//! covariance is scaled by `(1 + rho) / (1 - rho)` with `rho >= 0` the
//! larger lag-1 autocorrelation of the two series (the AR(1) correction:
//! `n` correlated residuals carry as much as `n (1 - rho) / (1 + rho)`
//! independent ones), so that the uncertainty reflects the misfit. The
//! optimiser works on the five quantities a
//! measurement determines ([`HemCharacteristic`]), never on the six groups,
//! whose `J^T J` is singular.

use super::data::MeasuredStiffness;
use super::groups::{HemCharacteristic, RubberDamping, N_IDENTIFIED};
use levenberg_marquardt::{LeastSquaresProblem, LevenbergMarquardt};
use nalgebra_lm::{DMatrix as LmMatrix, DVector as LmVector, Dyn, Owned};
use std::f64::consts::TAU;

/// Largest first step of the optimiser, in `ln p`.
const STEP_BOUND: f64 = 1.0;
/// Bound on `|ln(p / p0)|` (a factor of about 1e17 either way).
const X_LIMIT: f64 = 40.0;

/// The problem the optimiser sees.
struct Problem<'a> {
    omega: Vec<f64>,
    /// The starting values `p0`.
    start: [f64; N_IDENTIFIED],
    /// The rubber's form.
    rubber: RubberDamping,
    data: &'a MeasuredStiffness,
    /// `1 / |K_i|`.
    weight: Vec<f64>,
    x: LmVector<f64>,
}

impl Problem<'_> {
    fn quantities(&self) -> Option<HemCharacteristic> {
        let p: [f64; N_IDENTIFIED] =
            std::array::from_fn(|i| self.start[i] * self.x[i].clamp(-X_LIMIT, X_LIMIT).exp());
        p.iter()
            .all(|v| v.is_finite() && *v > 0.0)
            .then(|| HemCharacteristic::from_array_as(p, self.rubber))
    }
}

impl LeastSquaresProblem<f64, Dyn, Dyn> for Problem<'_> {
    type ResidualStorage = Owned<f64, Dyn>;
    type JacobianStorage = Owned<f64, Dyn, Dyn>;
    type ParameterStorage = Owned<f64, Dyn>;

    fn set_params(&mut self, x: &LmVector<f64>) {
        self.x.copy_from(x);
    }

    fn params(&self) -> LmVector<f64> {
        self.x.clone()
    }

    fn residuals(&self) -> Option<LmVector<f64>> {
        let g = self.quantities()?;
        let n = self.omega.len();
        let mut r = LmVector::zeros(2 * n);
        for i in 0..n {
            let e = (g.dynamic_stiffness(self.omega[i]) - self.data.stiffness[i]) * self.weight[i];
            r[2 * i] = e.re;
            r[2 * i + 1] = e.im;
        }
        r.iter().all(|v| v.is_finite()).then_some(r)
    }

    fn jacobian(&self) -> Option<LmMatrix<f64>> {
        let g = self.quantities()?;
        let n = self.omega.len();
        let mut j = LmMatrix::zeros(2 * n, N_IDENTIFIED);
        for i in 0..n {
            let d = g.log_gradient(self.omega[i]);
            for (c, dk) in d.iter().enumerate() {
                j[(2 * i, c)] = dk.re * self.weight[i];
                j[(2 * i + 1, c)] = dk.im * self.weight[i];
            }
        }
        j.iter().all(|v| v.is_finite()).then_some(j)
    }
}

/// One fit from one start.
pub struct Solution {
    /// The identified quantities at the optimum.
    pub quantities: HemCharacteristic,
    /// `|r|^2` at the optimum (relative residuals).
    pub cost: f64,
    /// Covariance of `ln q` (`s^2 (J^T J)^-1`); every entry infinite when
    /// `J^T J` is singular (the data do not determine the quantities).
    pub covariance: [[f64; N_IDENTIFIED]; N_IDENTIFIED],
    /// Residual evaluations the optimiser made.
    pub evaluations: usize,
    /// Whether the optimiser met its convergence test.
    pub converged: bool,
    /// The larger lag-1 autocorrelation of the two residual series,
    /// clamped to `[0, MAX_CORRELATION]` (module docs).
    pub residual_correlation: f64,
    /// The runs test's `z` of the real and of the imaginary residuals.
    pub runs_z: [f64; 2],
}

/// Largest residual autocorrelation used to scale the covariance (a factor
/// of at most 199 on the variance, 14 on the uncertainty).
pub const MAX_CORRELATION: f64 = 0.99;

/// Lag-1 autocorrelation `sum r_i r_(i+1) / sum r_i^2` of a series.
fn lag1_correlation(r: &[f64]) -> f64 {
    let den: f64 = r.iter().map(|v| v * v).sum();
    if den == 0.0 {
        return 0.0;
    }
    r.windows(2).map(|w| w[0] * w[1]).sum::<f64>() / den
}

/// The Wald-Wolfowitz runs test of the signs of `r`: `z` of the number of
/// runs against its mean under independence (0 when undefined).
fn runs_z(r: &[f64]) -> f64 {
    let plus = r.iter().filter(|v| **v > 0.0).count() as f64;
    let n = r.len() as f64;
    let minus = n - plus;
    if plus == 0.0 || minus == 0.0 || n < 3.0 {
        return 0.0;
    }
    let runs = 1.0
        + r.windows(2)
            .filter(|w| (w[0] > 0.0) != (w[1] > 0.0))
            .count() as f64;
    let mean = 2.0 * plus * minus / n + 1.0;
    let var = 2.0 * plus * minus * (2.0 * plus * minus - n) / (n * n * (n - 1.0));
    if var > 0.0 {
        (runs - mean) / var.sqrt()
    } else {
        0.0
    }
}

/// Fits from `start`; `None` when the optimiser could not evaluate the model.
pub fn fit_from(data: &MeasuredStiffness, start: &HemCharacteristic) -> Option<Solution> {
    let problem = Problem {
        omega: data.frequency_hz.iter().map(|f| TAU * f).collect(),
        data,
        weight: data.stiffness.iter().map(|k| 1.0 / k.norm()).collect(),
        start: start.to_array(),
        rubber: start.rubber,
        x: LmVector::zeros(N_IDENTIFIED),
    };
    let (problem, report) = LevenbergMarquardt::new()
        .with_stepbound(STEP_BOUND)
        .with_patience(500)
        .minimize(problem);
    let quantities = problem.quantities()?;
    let r = problem.residuals()?;
    let j = problem.jacobian()?;
    let cost = r.norm_squared();
    let dof = (r.len() - N_IDENTIFIED) as f64;
    let series: [Vec<f64>; 2] = [
        r.iter().step_by(2).copied().collect(),
        r.iter().skip(1).step_by(2).copied().collect(),
    ];
    let rho = lag1_correlation(&series[0])
        .max(lag1_correlation(&series[1]))
        .clamp(0.0, MAX_CORRELATION);
    let s2 = cost / dof * (1.0 + rho) / (1.0 - rho);
    Some(Solution {
        quantities,
        cost,
        covariance: covariance(&j, s2),
        evaluations: report.number_of_evaluations,
        converged: report.termination.was_successful(),
        residual_correlation: rho,
        runs_z: [runs_z(&series[0]), runs_z(&series[1])],
    })
}

/// `s2 (J^T J)^-1`, through the Cholesky factor of `J^T J` scaled to unit
/// diagonal; infinite where `J^T J` is not positive definite.
fn covariance(j: &LmMatrix<f64>, s2: f64) -> [[f64; N_IDENTIFIED]; N_IDENTIFIED] {
    const N: usize = N_IDENTIFIED;
    let singular = [[f64::INFINITY; N]; N];
    let mut jtj = nalgebra::SMatrix::<f64, N, N>::zeros();
    for a in 0..N {
        for b in 0..N {
            jtj[(a, b)] = j.column(a).dot(&j.column(b));
        }
    }
    let scale: [f64; N] = std::array::from_fn(|a| jtj[(a, a)].sqrt());
    if scale.iter().any(|s| !(s.is_finite() && *s > 0.0)) {
        return singular;
    }
    let scaled =
        nalgebra::SMatrix::<f64, N, N>::from_fn(|a, b| jtj[(a, b)] / (scale[a] * scale[b]));
    match scaled.cholesky() {
        // A numerically singular scaled matrix has a pivot at rounding level.
        Some(c) if c.l().diagonal().min() > 1e-7 => {
            let inv = c.inverse();
            std::array::from_fn(|a| {
                std::array::from_fn(|b| s2 * inv[(a, b)] / (scale[a] * scale[b]))
            })
        }
        _ => singular,
    }
}
