//! Optimisation of a study: minimise or maximise one metric over box bounds
//! on the parameters, subject to bounds on other metrics.
//!
//! ```text
//! minimise  s g_0(x)            (s = +1, or -1 to maximise)
//! subject to lo_j <= x_j <= hi_j,   a_i <= g_i(x) <= b_i  (a_i or b_i may be absent)
//! ```
//!
//! **Scaling.** Both methods work on `z in [0, 1]^n`, `x = lo + z (hi - lo)`,
//! so stiffnesses (1e5 N/m) and positions (0.1 m) weigh alike. The gradient
//! method also scales the objective by `|g_0(x_0)|` and constraint `i` by
//! `max(|a_i|, |b_i|)`.
//!
//! **Violation** of a design: the largest relative amount by which a metric
//! leaves its interval, `v = max_i max(0, a_i - g_i, g_i - b_i) / max(|a_i|,
//! |b_i|)` (dimensionless; 0.01 = 1 % of the bound). A design is feasible
//! when `v <= FEASIBILITY_TOLERANCE`. Designs are ranked by Deb's rule:
//! feasible before infeasible, then by objective among feasible ones and by
//! violation among infeasible ones; a design that fails (invalid model,
//! failed solve) ranks last. The best design reported is the best by that
//! rule of all designs evaluated.
//!
//! **Gradient method**: the augmented Lagrangian method with PANOC
//! (proximal averaged Newton-type, L-BFGS directions) as its inner solver
//! (`optimization_engine`): box bounds by projection, metric constraints as
//! `F_1(z) in C` with `C` the box of scaled intervals. It uses the metrics'
//! gradients `dg/dx` (the caller's [`Problem::gradient`]; for a study the
//! analytic [`Study::gradient`]) times `hi - lo`. A local method: it finds the optimum of the basin
//! of its start point `x0`. History: one row per gradient evaluation (about
//! one per PANOC iteration).
//!
//! **Differential evolution** (`metaheuristics-nature`, its default
//! strategy: DE/best/1 with exponential crossover, trial `v_n = x_best,n +
//! F (x_r0,n - x_r1,n)`, `F = 0.6`, crossover rate 0.9, kept in the box; a
//! trial replaces its parent when strictly better): a population of designs,
//! initially uniform in the bounds, improved generation by generation, with
//! fitness `(violation, objective)` compared lexicographically (Deb's rule).
//! Seeded (ChaCha): the same seed gives the same designs, in parallel or not.
//! History: one row per generation.

use super::Study;
use crate::error::{ArgumentError, Error, Hz};
use metaheuristics_nature as mh;
use optimization_engine::alm::{AlmCache, AlmFactory, AlmOptimizer, AlmProblem};
use optimization_engine::constraints::{BallInf, Rectangle};
use optimization_engine::core::ExitStatus;
use optimization_engine::panoc::PANOCCache;
use optimization_engine::{FunctionCallResult, SolverError};
use std::cell::RefCell;
use std::ops::ControlFlow;
use std::sync::atomic::{AtomicBool, AtomicU64, AtomicUsize, Ordering};
use std::sync::Mutex;

/// Largest relative constraint violation of a design counted as feasible.
pub const FEASIBILITY_TOLERANCE: f64 = 1e-5;

/// Most generations and population of differential evolution, most outer
/// iterations of the gradient method: bounded work.
pub const MAX_GENERATIONS: usize = 10_000;
/// See [`MAX_GENERATIONS`].
pub const MAX_POPULATION: usize = 10_000;

/// Outer (augmented Lagrangian) and inner (PANOC) iteration limits of the
/// gradient method.
const MAX_OUTER: usize = 50;
const MAX_INNER: usize = 500;

/// The augmented Lagrangian's first penalty on the scaled constraints (each
/// O(1) at its bound). Large enough that the first inner solve stays near
/// the feasible set: with 10 (the crate's habit) the first iterates of the
/// README's study left it far, into designs where a mode-based metric
/// jumps, and stopped there infeasible after 983 designs; with 1000 it
/// converges on the active bound in 78. Far larger (1e4) makes the inner
/// problem stiff (the tuned-absorber test: 1111 designs against 83).
const INITIAL_PENALTY: f64 = 1000.0;

/// What a design is evaluated by: a [`crate::study::Study`], or a closed-form
/// problem in tests.
pub trait Problem: Sync {
    /// Number of metrics `g_i`.
    fn n_metrics(&self) -> usize;
    /// The metrics at `x`.
    fn evaluate(&self, x: &[f64]) -> Result<Vec<f64>, Error>;
    /// The metrics at `x` and their gradients, row-major `n_metrics x n_params`.
    fn gradient(&self, x: &[f64]) -> Result<(Vec<f64>, Vec<f64>), Error>;
}

impl Problem for Study {
    fn n_metrics(&self) -> usize {
        self.metrics().len()
    }
    fn evaluate(&self, x: &[f64]) -> Result<Vec<f64>, Error> {
        self.evaluate_one(x).map_err(|e| e.error)
    }
    /// The analytic gradient ([`Study::gradient`]).
    fn gradient(&self, x: &[f64]) -> Result<(Vec<f64>, Vec<f64>), Error> {
        let g = Study::gradient(self, x).map_err(|e| e.error)?;
        Ok((g.metrics, g.values))
    }
}

/// The metric to minimise (or maximise).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Objective {
    /// Index into the study's metrics.
    pub metric: usize,
    /// Maximise instead of minimise.
    pub maximize: bool,
}

/// `lo <= metric <= hi`; one side may be absent.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Constraint {
    /// Index into the study's metrics.
    pub metric: usize,
    /// Lower bound, in the metric's unit.
    pub lo: Option<f64>,
    /// Upper bound, in the metric's unit.
    pub hi: Option<f64>,
}

/// Which optimiser.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Method {
    /// Augmented Lagrangian + PANOC on the analytic gradients, from `x0`.
    Gradient,
    /// Differential evolution, seeded.
    DifferentialEvolution {
        /// Random seed.
        seed: u64,
        /// Designs per generation (>= 5).
        population: usize,
        /// Generations after the initial population (>= 1).
        generations: usize,
    },
}

impl Method {
    /// Differential evolution with the default population, `max(20, 10 n)`
    /// for `n` parameters, and 100 generations.
    pub fn differential_evolution(seed: u64, n_params: usize) -> Method {
        Self::differential_evolution_with(seed, n_params, None, None)
    }

    /// Differential evolution with `population` and `generations` where
    /// given, else the defaults of [`Method::differential_evolution`] (what
    /// the CLI's study file and Python's `Study.optimize` both take).
    pub fn differential_evolution_with(
        seed: u64,
        n_params: usize,
        population: Option<usize>,
        generations: Option<usize>,
    ) -> Method {
        Method::DifferentialEvolution {
            seed,
            population: population.unwrap_or((10 * n_params).clamp(20, MAX_POPULATION)),
            generations: generations.unwrap_or(100),
        }
    }
}

/// One row of the history.
#[derive(Debug, Clone, PartialEq)]
pub struct HistoryRow {
    /// Iteration (gradient method) or generation (DE), from 0.
    pub iteration: usize,
    /// Designs evaluated so far.
    pub evaluations: usize,
    /// The objective metric of the best design so far (its unit; as the
    /// metric, not negated when maximising); NaN while no design succeeded.
    pub best_objective: f64,
    /// That design's violation (module docs).
    pub best_violation: f64,
    /// That design, SI (empty while no design succeeded).
    pub best_values: Vec<f64>,
    /// Largest violation of the designs of this iteration / generation.
    pub max_violation: f64,
}

/// The result of [`optimize`].
#[derive(Debug, Clone, PartialEq)]
pub struct Optimum {
    /// The best design (module docs), SI.
    pub values: Vec<f64>,
    /// Its metrics, in the study's order.
    pub metrics: Vec<f64>,
    /// Its violation (module docs).
    pub violation: f64,
    /// `violation <= FEASIBILITY_TOLERANCE`.
    pub feasible: bool,
    /// Whether the method met its own stopping test (gradient method:
    /// converged; DE: ran all generations).
    pub converged: bool,
    /// Designs evaluated.
    pub evaluations: usize,
    /// Per iteration or generation.
    pub history: Vec<HistoryRow>,
    /// The method that found it.
    pub method: Method,
}

impl Optimum {
    /// Why the optimiser stopped, in words that say what happened: the
    /// gradient method converges (or stops at its iteration limit);
    /// differential evolution runs its generations, which proves no optimum.
    pub fn stop_reason(&self) -> &'static str {
        match (self.method, self.converged) {
            (Method::DifferentialEvolution { .. }, true) => "ran all generations",
            (Method::DifferentialEvolution { .. }, false) => "stopped before the last generation",
            (Method::Gradient, true) => "converged",
            (Method::Gradient, false) => "not converged (iteration limit)",
        }
    }
}

/// Rank of a design (Deb's rule, compared lexicographically): violation,
/// then the signed objective (smaller is better). A failed design is
/// `(inf, inf)`.
#[derive(Debug, Clone, Copy, PartialEq, PartialOrd)]
struct Rank {
    violation: f64,
    objective: f64,
}

impl Rank {
    const FAILED: Rank = Rank {
        violation: f64::INFINITY,
        objective: f64::INFINITY,
    };
}

/// A design's rank, values and metrics.
type Best = (Rank, Vec<f64>, Vec<f64>);

/// The problem's parts that every method shares: bounds, scaling,
/// violation, the best design seen.
struct Setup<'a> {
    problem: &'a dyn Problem,
    objective: Objective,
    constraints: &'a [Constraint],
    bounds: &'a [(f64, f64)],
    control: &'a (dyn Fn(usize) -> ControlFlow<()> + Sync),
    evaluations: AtomicUsize,
    interrupted: AtomicBool,
    /// The best design so far: its rank, values and metrics.
    best: Mutex<Option<Best>>,
    /// Why the first failed design failed (said when every design fails).
    first_failure: Mutex<Option<String>>,
}

impl Setup<'_> {
    fn x_of(&self, z: &[f64]) -> Vec<f64> {
        z.iter()
            .zip(self.bounds)
            .map(|(&z, &(lo, hi))| {
                if lo == hi {
                    lo
                } else {
                    (lo + z * (hi - lo)).clamp(lo, hi)
                }
            })
            .collect()
    }

    fn sign(&self) -> f64 {
        if self.objective.maximize {
            -1.0
        } else {
            1.0
        }
    }

    fn violation(&self, metrics: &[f64]) -> f64 {
        violation(metrics, self.constraints)
    }

    fn rank(&self, metrics: &[f64]) -> Rank {
        rank(metrics, self.objective, self.constraints)
    }

    /// Counts an evaluation (asking `control`), keeps the best design, and
    /// returns the design's rank.
    fn record(&self, x: &[f64], metrics: &[f64]) -> Rank {
        let n = self.evaluations.fetch_add(1, Ordering::Relaxed) + 1;
        if (self.control)(n).is_break() {
            self.interrupted.store(true, Ordering::Relaxed);
        }
        let rank = self.rank(metrics);
        if rank != Rank::FAILED {
            let mut best = self.best.lock().unwrap_or_else(|e| e.into_inner());
            let better = match &*best {
                None => true,
                Some((r, bx, _)) => {
                    rank < *r
                        || (rank == *r
                            && x.iter()
                                .map(|v| v.to_bits())
                                .lt(bx.iter().map(|v| v.to_bits())))
                }
            };
            if better {
                *best = Some((rank, x.to_vec(), metrics.to_vec()));
            }
        }
        rank
    }

    /// Keeps the reason of the first design that failed.
    fn failed(&self, e: &Error) {
        let mut first = self.first_failure.lock().unwrap_or_else(|e| e.into_inner());
        first.get_or_insert_with(|| e.to_string());
    }

    fn best_row(&self, iteration: usize, max_violation: f64) -> HistoryRow {
        let best = self.best.lock().unwrap_or_else(|e| e.into_inner());
        let (best_objective, best_violation, best_values) = match &*best {
            Some((_, x, m)) => (m[self.objective.metric], self.violation(m), x.clone()),
            None => (f64::NAN, f64::NAN, Vec::new()),
        };
        HistoryRow {
            iteration,
            evaluations: self.evaluations.load(Ordering::Relaxed),
            best_objective,
            best_violation,
            best_values,
            max_violation,
        }
    }

    fn finish(
        &self,
        method: Method,
        converged: bool,
        history: Vec<HistoryRow>,
    ) -> Result<Optimum, Error> {
        if self.interrupted.load(Ordering::Relaxed) {
            return Err(Error::Interrupted);
        }
        let best = self.best.lock().unwrap_or_else(|e| e.into_inner()).take();
        let Some((_, values, metrics)) = best else {
            let first = self.first_failure.lock().unwrap_or_else(|e| e.into_inner());
            let why = first.as_deref().unwrap_or("no metric is finite");
            return Err(ArgumentError::new(
                "optimize",
                format!("every design evaluated failed; the first: {why}"),
            )
            .into());
        };
        let violation = self.violation(&metrics);
        Ok(Optimum {
            values,
            feasible: violation <= FEASIBILITY_TOLERANCE,
            violation,
            metrics,
            converged,
            evaluations: self.evaluations.load(Ordering::Relaxed),
            history,
            method,
        })
    }
}

/// The violation of a design with `metrics` (module docs; infinite when a
/// constrained metric is NaN).
pub fn violation(metrics: &[f64], constraints: &[Constraint]) -> f64 {
    let mut v: f64 = 0.0;
    for c in constraints {
        let g = metrics[c.metric];
        let s = scale(c);
        if let Some(lo) = c.lo {
            v = v.max((lo - g) / s);
        }
        if let Some(hi) = c.hi {
            v = v.max((g - hi) / s);
        }
    }
    if v.is_nan() {
        f64::INFINITY
    } else {
        v
    }
}

fn rank(metrics: &[f64], objective: Objective, constraints: &[Constraint]) -> Rank {
    let sign = if objective.maximize { -1.0 } else { 1.0 };
    let o = sign * metrics[objective.metric];
    if !o.is_finite() {
        return Rank::FAILED;
    }
    let v = violation(metrics, constraints);
    // Deb's rule: all feasible designs share violation 0.
    Rank {
        violation: if v <= FEASIBILITY_TOLERANCE { 0.0 } else { v },
        objective: o,
    }
}

/// The best of designs whose metrics are `rows` (row-major, `n_metrics`
/// each; NaN rows for failed designs) by Deb's rule (module docs), the
/// first of equals; `None` when every design failed.
pub fn best_design(
    rows: &[f64],
    n_metrics: usize,
    objective: Objective,
    constraints: &[Constraint],
) -> Option<usize> {
    let mut best: Option<(usize, Rank)> = None;
    for (i, m) in rows.chunks_exact(n_metrics.max(1)).enumerate() {
        let r = rank(m, objective, constraints);
        if r != Rank::FAILED && best.is_none_or(|(_, b)| r < b) {
            best = Some((i, r));
        }
    }
    best.map(|b| b.0)
}

/// The scale of a constraint: its largest bound's magnitude (1 when both are 0).
fn scale(c: &Constraint) -> f64 {
    let s = c.lo.unwrap_or(0.0).abs().max(c.hi.unwrap_or(0.0).abs());
    if s > 0.0 {
        s
    } else {
        1.0
    }
}

/// Optimises `objective` over `bounds` subject to `constraints` by `method`
/// (module docs); the gradient method starts at `x0`. Argument errors name
/// the entry (`bounds[j]`, `constraints[i]`, `x0`, ...).
pub fn optimize(
    problem: &dyn Problem,
    objective: Objective,
    bounds: &[(f64, f64)],
    constraints: &[Constraint],
    method: Method,
    x0: &[f64],
) -> Result<Optimum, Error> {
    optimize_controlled(problem, objective, bounds, constraints, method, x0, &|_| {
        ControlFlow::Continue(())
    })
}

/// As [`optimize`], calling `control(n_evaluated)` after each design:
/// `Break` stops it with [`Error::Interrupted`].
pub fn optimize_controlled(
    problem: &dyn Problem,
    objective: Objective,
    bounds: &[(f64, f64)],
    constraints: &[Constraint],
    method: Method,
    x0: &[f64],
    control: &(dyn Fn(usize) -> ControlFlow<()> + Sync),
) -> Result<Optimum, Error> {
    check(problem, objective, bounds, constraints, method, x0)?;
    let setup = Setup {
        problem,
        objective,
        constraints,
        bounds,
        control,
        evaluations: AtomicUsize::new(0),
        interrupted: AtomicBool::new(false),
        best: Mutex::new(None),
        first_failure: Mutex::new(None),
    };
    match method {
        Method::Gradient => gradient_method(&setup, x0),
        Method::DifferentialEvolution {
            seed,
            population,
            generations,
        } => differential_evolution(&setup, seed, population, generations),
    }
}

fn check(
    problem: &dyn Problem,
    objective: Objective,
    bounds: &[(f64, f64)],
    constraints: &[Constraint],
    method: Method,
    x0: &[f64],
) -> Result<(), ArgumentError> {
    super::doe::check_bounds(bounds)?;
    let m = problem.n_metrics();
    if objective.metric >= m {
        return Err(ArgumentError::new(
            "objective",
            format!("metric {} of {m}", objective.metric),
        ));
    }
    for (i, c) in constraints.iter().enumerate() {
        let arg = || format!("constraints[{i}]");
        if c.metric >= m {
            return Err(ArgumentError::new(
                arg(),
                format!("metric {} of {m}", c.metric),
            ));
        }
        if let Some(v) = [c.lo, c.hi].into_iter().flatten().find(|v| !v.is_finite()) {
            return Err(ArgumentError::new(
                arg(),
                format!("bound {} is not finite", Hz(v)),
            ));
        }
        match (c.lo, c.hi) {
            (None, None) => return Err(ArgumentError::new(arg(), "no bound")),
            (Some(lo), Some(hi)) if lo > hi => {
                return Err(ArgumentError::new(
                    arg(),
                    format!("lower bound {} is above upper bound {}", Hz(lo), Hz(hi)),
                ))
            }
            _ => {}
        }
    }
    if x0.len() != bounds.len() {
        return Err(ArgumentError::new(
            "x0",
            format!("{} values for {} parameters", x0.len(), bounds.len()),
        ));
    }
    for (j, (&x, &(lo, hi))) in x0.iter().zip(bounds).enumerate() {
        if !(lo..=hi).contains(&x) {
            return Err(ArgumentError::new(
                format!("x0[{j}]"),
                format!("{} is outside the bounds [{}, {}]", Hz(x), Hz(lo), Hz(hi)),
            ));
        }
    }
    if let Method::DifferentialEvolution {
        population,
        generations,
        ..
    } = method
    {
        if !(5..=MAX_POPULATION).contains(&population) {
            return Err(ArgumentError::new(
                "population",
                format!("must be 5 to {MAX_POPULATION}, got {population}"),
            ));
        }
        if !(1..=MAX_GENERATIONS).contains(&generations) {
            return Err(ArgumentError::new(
                "generations",
                format!("must be 1 to {MAX_GENERATIONS}, got {generations}"),
            ));
        }
    }
    Ok(())
}

/// A point, its metrics and their jacobian in z.
type Grad = (Vec<f64>, Vec<f64>, Vec<f64>);

/// The metrics (and, when asked, their z-gradients) at `z`, cached for the
/// last point: PANOC asks for the cost, the constraint map and their
/// derivatives at one point in separate calls.
struct Cache<'s, 'a> {
    setup: &'s Setup<'a>,
    value: RefCell<Option<(Vec<f64>, Vec<f64>)>>,
    /// `(z, metrics, jacobian in z)`.
    gradient: RefCell<Option<Grad>>,
    error: RefCell<Option<Error>>,
    history: RefCell<Vec<HistoryRow>>,
}

impl Cache<'_, '_> {
    fn fail(&self, e: Error) -> SolverError {
        let mut slot = self.error.borrow_mut();
        if slot.is_none() {
            *slot = Some(e);
        }
        SolverError::Cost("design failed")
    }

    fn interrupted(&self) -> Result<(), SolverError> {
        if self.setup.interrupted.load(Ordering::Relaxed) {
            return Err(self.fail(Error::Interrupted));
        }
        Ok(())
    }

    /// Metrics at `z`.
    fn metrics(&self, z: &[f64]) -> Result<Vec<f64>, SolverError> {
        if let Some((cz, m, _)) = &*self.gradient.borrow() {
            if cz == z {
                return Ok(m.clone());
            }
        }
        if let Some((cz, m)) = &*self.value.borrow() {
            if cz == z {
                return Ok(m.clone());
            }
        }
        self.interrupted()?;
        let x = self.setup.x_of(z);
        let m = self.setup.problem.evaluate(&x).map_err(|e| self.fail(e))?;
        self.setup.record(&x, &m);
        *self.value.borrow_mut() = Some((z.to_vec(), m.clone()));
        Ok(m)
    }

    /// Jacobian w.r.t. z at `z`, row-major n_metrics x n_params.
    fn jacobian(&self, z: &[f64]) -> Result<Vec<f64>, SolverError> {
        if let Some((cz, _, _)) = &*self.gradient.borrow() {
            if cz == z {
                return Ok(self.jac_z());
            }
        }
        self.interrupted()?;
        let x = self.setup.x_of(z);
        let (m, mut j) = self.setup.problem.gradient(&x).map_err(|e| self.fail(e))?;
        let n = self.setup.bounds.len();
        if j.len() != m.len() * n || j.iter().any(|v| !v.is_finite()) {
            return Err(self
                .fail(ArgumentError::new("gradient", "not finite or of the wrong shape").into()));
        }
        for row in j.chunks_exact_mut(n) {
            for (d, &(lo, hi)) in row.iter_mut().zip(self.setup.bounds) {
                *d *= hi - lo;
            }
        }
        let rank = self.setup.record(&x, &m);
        let mut history = self.history.borrow_mut();
        let k = history.len();
        let row = self.setup.best_row(
            k,
            if rank == Rank::FAILED {
                f64::INFINITY
            } else {
                self.setup.violation(&m)
            },
        );
        history.push(row);
        *self.gradient.borrow_mut() = Some((z.to_vec(), m, j));
        Ok(self.jac_z())
    }

    fn jac_z(&self) -> Vec<f64> {
        self.gradient
            .borrow()
            .as_ref()
            .map(|g| g.2.clone())
            .unwrap_or_default()
    }
}

fn gradient_method(setup: &Setup<'_>, x0: &[f64]) -> Result<Optimum, Error> {
    let n = setup.bounds.len();
    let z0: Vec<f64> = x0
        .iter()
        .zip(setup.bounds)
        .map(|(&x, &(lo, hi))| if hi > lo { (x - lo) / (hi - lo) } else { 0.0 })
        .collect();
    let x_start = setup.x_of(&z0);
    let m0 = setup.problem.evaluate(&x_start)?;
    setup.record(&x_start, &m0);
    let o = setup.objective.metric;
    let s0 = if m0[o].is_finite() && m0[o] != 0.0 {
        m0[o].abs()
    } else {
        1.0
    };
    let sign = setup.sign();
    // The constraint map: one row per bound-carrying constraint; with none,
    // one trivially satisfied row (the solver wants n1 >= 1 here).
    let rows: Vec<(usize, f64, f64, f64)> = if setup.constraints.is_empty() {
        vec![(usize::MAX, f64::NEG_INFINITY, f64::INFINITY, 1.0)]
    } else {
        setup
            .constraints
            .iter()
            .map(|c| {
                let s = scale(c);
                (
                    c.metric,
                    c.lo.map_or(f64::NEG_INFINITY, |v| v / s),
                    c.hi.map_or(f64::INFINITY, |v| v / s),
                    s,
                )
            })
            .collect()
    };
    let n1 = rows.len();
    let c_lo: Vec<f64> = rows.iter().map(|r| r.1).collect();
    let c_hi: Vec<f64> = rows.iter().map(|r| r.2).collect();
    let (u_lo, u_hi) = (vec![0.0; n], vec![1.0; n]);
    let cache = Cache {
        setup,
        value: RefCell::new(None),
        gradient: RefCell::new(None),
        error: RefCell::new(None),
        history: RefCell::new(Vec::new()),
    };
    let f = |z: &[f64], cost: &mut f64| -> FunctionCallResult {
        let m = cache.metrics(z)?;
        *cost = sign * m[o] / s0;
        Ok(())
    };
    let df = |z: &[f64], grad: &mut [f64]| -> FunctionCallResult {
        let j = cache.jacobian(z)?;
        for (g, d) in grad.iter_mut().zip(&j[o * n..(o + 1) * n]) {
            *g = sign * d / s0;
        }
        Ok(())
    };
    let f1 = |z: &[f64], out: &mut [f64]| -> FunctionCallResult {
        if rows[0].0 == usize::MAX {
            out[0] = 0.0;
            return Ok(());
        }
        let m = cache.metrics(z)?;
        for (v, r) in out.iter_mut().zip(&rows) {
            *v = m[r.0] / r.3;
        }
        Ok(())
    };
    let jf1t = |z: &[f64], d: &[f64], out: &mut [f64]| -> FunctionCallResult {
        out.fill(0.0);
        if rows[0].0 == usize::MAX {
            return Ok(());
        }
        let j = cache.jacobian(z)?;
        for (di, r) in d.iter().zip(&rows) {
            for (o, dj) in out.iter_mut().zip(&j[r.0 * n..(r.0 + 1) * n]) {
                *o += di * dj / r.3;
            }
        }
        Ok(())
    };
    let set_c = Rectangle::new(Some(&c_lo), Some(&c_hi));
    let factory = AlmFactory::new(
        f,
        df,
        Some(f1),
        Some(jf1t),
        optimization_engine::alm::NO_MAPPING,
        optimization_engine::alm::NO_JACOBIAN_MAPPING,
        Some(set_c),
        0,
    );
    let problem = AlmProblem::new(
        Rectangle::new(Some(&u_lo), Some(&u_hi)),
        Some(Rectangle::new(Some(&c_lo), Some(&c_hi))),
        Some(BallInf::new(None, 1e12)),
        |u: &[f64], xi: &[f64], cost: &mut f64| factory.psi(u, xi, cost),
        |u: &[f64], xi: &[f64], grad: &mut [f64]| factory.d_psi(u, xi, grad),
        Some(f1),
        optimization_engine::alm::NO_MAPPING,
        n1,
        0,
    );
    let mut alm_cache = AlmCache::new(PANOCCache::new(n, 1e-6, 5), n1, 0);
    let mut optimizer = AlmOptimizer::new(&mut alm_cache, problem)
        .with_delta_tolerance(FEASIBILITY_TOLERANCE * 0.1)
        .with_epsilon_tolerance(1e-6)
        .with_max_outer_iterations(MAX_OUTER)
        .with_max_inner_iterations(MAX_INNER)
        .with_initial_penalty(INITIAL_PENALTY);
    let mut z = z0;
    let status = optimizer.solve(&mut z);
    if let Some(e) = cache.error.borrow_mut().take() {
        return Err(e);
    }
    let converged = match status {
        Ok(s) => s.exit_status() == ExitStatus::Converged,
        Err(_) => false,
    };
    // The final point itself (usually evaluated already).
    let _ = cache.metrics(&z);
    let history = cache.history.take();
    setup.finish(Method::Gradient, converged, history)
}

/// The DE objective: a design's rank from `z`.
struct DeFunc<'s, 'a> {
    setup: &'s Setup<'a>,
    bound: Vec<[f64; 2]>,
    /// Largest violation in the current generation (bits of a non-negative
    /// f64, whose order is the numbers' order).
    generation_violation: AtomicU64,
}

impl mh::Bounded for DeFunc<'_, '_> {
    fn bound(&self) -> &[[f64; 2]] {
        &self.bound
    }
}

impl mh::ObjFunc for DeFunc<'_, '_> {
    type Ys = Rank;
    fn fitness(&self, z: &[f64]) -> Rank {
        if self.setup.interrupted.load(Ordering::Relaxed) {
            return Rank::FAILED;
        }
        let x = self.setup.x_of(z);
        let metrics = self.setup.problem.evaluate(&x).unwrap_or_else(|e| {
            self.setup.failed(&e);
            vec![f64::NAN; self.setup.problem.n_metrics()]
        });
        let rank = self.setup.record(&x, &metrics);
        let v = if rank == Rank::FAILED {
            f64::INFINITY
        } else {
            self.setup.violation(&metrics)
        };
        self.generation_violation
            .fetch_max(v.max(0.0).to_bits(), Ordering::Relaxed);
        rank
    }
}

fn differential_evolution(
    setup: &Setup<'_>,
    seed: u64,
    population: usize,
    generations: usize,
) -> Result<Optimum, Error> {
    let func = DeFunc {
        setup,
        bound: vec![[0.0, 1.0]; setup.bounds.len()],
        generation_violation: AtomicU64::new(0),
    };
    let history = Mutex::new(Vec::with_capacity(generations + 1));
    let _ = mh::Solver::build(mh::De::default(), func)
        .seed(seed)
        .pop_num(population)
        .callback(|ctx| {
            let v = f64::from_bits(ctx.func.generation_violation.swap(0, Ordering::Relaxed));
            let row = setup.best_row(ctx.gen as usize, v);
            history.lock().unwrap_or_else(|e| e.into_inner()).push(row);
        })
        .task(|ctx| ctx.gen as usize >= generations || setup.interrupted.load(Ordering::Relaxed))
        .solve();
    let history = history.into_inner().unwrap_or_else(|e| e.into_inner());
    let method = Method::DifferentialEvolution {
        seed,
        population,
        generations,
    };
    setup.finish(method, true, history)
}
