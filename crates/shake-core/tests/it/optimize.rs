//! The optimiser finds a known optimum of a closed-form vibration problem:
//! a tuned absorber (mass ratio `mu`) on an undamped primary under white
//! noise force. The mean square primary displacement, exact from the
//! Lyapunov equation `A P + P A^T + B B^T = 0` (`J = P_11`), is minimised at
//! the H2 optimum (Warburton)
//! `f_opt = sqrt(1 + mu/2) / (1 + mu)`,
//! `zeta_opt = sqrt(mu (1 + 3 mu/4) / (4 (1 + mu) (1 + mu/2)))`;
//! both methods find it. With a metric constraint the optimum moves onto it
//! and the constraint holds; maximising `-J` is minimising `J`; seeded
//! differential evolution is reproducible to the bit; bad arguments are
//! errors naming the entry.

use nalgebra::{DMatrix, DVector};
use shake_core::study::optimize::{
    optimize, Constraint, Method, Objective, Problem, FEASIBILITY_TOLERANCE,
};
use shake_core::Error;

const MU: f64 = 0.05;

fn f_opt() -> f64 {
    (1.0 + MU / 2.0).sqrt() / (1.0 + MU)
}

fn zeta_opt() -> f64 {
    (MU * (1.0 + 0.75 * MU) / (4.0 * (1.0 + MU) * (1.0 + MU / 2.0))).sqrt()
}

/// Mean square displacement of the primary (m1 = 1 kg, k1 = 1 N/m, so
/// w1 = 1 rad/s) per unit white-noise force spectral density, with the
/// absorber (m2 = mu, tuning f = w2 / w1, damping ratio zeta).
fn mean_square(f: f64, zeta: f64) -> f64 {
    let k2 = MU * f * f;
    let c2 = 2.0 * zeta * MU * f;
    // States [x1, x2, v1, v2].
    #[rustfmt::skip]
    let a = DMatrix::from_row_slice(4, 4, &[
        0.0, 0.0, 1.0, 0.0,
        0.0, 0.0, 0.0, 1.0,
        -(1.0 + k2), k2, -c2, c2,
        k2 / MU, -k2 / MU, c2 / MU, -c2 / MU,
    ]);
    // vec(A P + P A^T) = (I (x) A + A (x) I) vec(P).
    let i4 = DMatrix::<f64>::identity(4, 4);
    let l = i4.kronecker(&a) + a.kronecker(&i4);
    let mut q = DVector::zeros(16);
    q[2 * 4 + 2] = -1.0; // -B B^T, B = e_3
    let p = l.lu().solve(&q).expect("stable system");
    p[0]
}

/// Metrics: 0 = J, 1 = zeta, 2 = f, 3 = -J. Parameters (f, zeta).
struct Absorber;

impl Problem for Absorber {
    fn n_metrics(&self) -> usize {
        4
    }
    fn evaluate(&self, x: &[f64]) -> Result<Vec<f64>, Error> {
        let j = mean_square(x[0], x[1]);
        Ok(vec![j, x[1], x[0], -j])
    }
    fn gradient(&self, x: &[f64]) -> Result<(Vec<f64>, Vec<f64>), Error> {
        // Central differences of the exact J (the optimiser is under test here).
        let m = self.evaluate(x)?;
        let h = 1e-6;
        let dj_df = (mean_square(x[0] + h, x[1]) - mean_square(x[0] - h, x[1])) / (2.0 * h);
        let dj_dz = (mean_square(x[0], x[1] + h) - mean_square(x[0], x[1] - h)) / (2.0 * h);
        Ok((m, vec![dj_df, dj_dz, 0.0, 1.0, 1.0, 0.0, -dj_df, -dj_dz]))
    }
}

const BOUNDS: [(f64, f64); 2] = [(0.8, 1.1), (0.01, 0.4)];
const X0: [f64; 2] = [1.05, 0.3];

fn de(seed: u64) -> Method {
    Method::DifferentialEvolution {
        seed,
        population: 30,
        generations: 150,
    }
}

#[test]
fn the_h2_formula_is_a_stationary_point_of_the_exact_mean_square() {
    // Guards the reference: the exact J is larger a little away in any direction.
    let j0 = mean_square(f_opt(), zeta_opt());
    for (df, dz) in [(1e-3, 0.0), (-1e-3, 0.0), (0.0, 1e-3), (0.0, -1e-3)] {
        assert!(mean_square(f_opt() + df, zeta_opt() + dz) > j0);
    }
}

#[test]
fn both_methods_find_the_h2_optimum_of_a_tuned_absorber() {
    let objective = Objective {
        metric: 0,
        maximize: false,
    };
    for (method, tol) in [(Method::Gradient, 1e-4), (de(3), 2e-3)] {
        let o = optimize(&Absorber, objective, &BOUNDS, &[], method, &X0).unwrap();
        assert!(o.feasible && o.violation == 0.0);
        assert!(
            (o.values[0] / f_opt() - 1.0).abs() < tol,
            "{method:?}: f {} vs {}",
            o.values[0],
            f_opt()
        );
        assert!(
            (o.values[1] / zeta_opt() - 1.0).abs() < 20.0 * tol,
            "{method:?}: zeta {} vs {}",
            o.values[1],
            zeta_opt()
        );
        assert_eq!(o.metrics, Absorber.evaluate(&o.values).unwrap());
        // The history's best objective never gets worse and ends at the optimum.
        assert!(!o.history.is_empty());
        for w in o.history.windows(2) {
            assert!(w[1].best_objective <= w[0].best_objective);
            assert!(w[1].evaluations >= w[0].evaluations);
        }
        assert!(o.history.last().unwrap().best_objective >= o.metrics[0]);
        assert!(o.evaluations >= o.history.len());
    }
}

#[test]
fn maximising_the_negative_is_minimising() {
    let o = optimize(
        &Absorber,
        Objective {
            metric: 3,
            maximize: true,
        },
        &BOUNDS,
        &[],
        Method::Gradient,
        &X0,
    )
    .unwrap();
    assert!((o.values[0] / f_opt() - 1.0).abs() < 1e-4);
}

/// The best tuning at fixed damping by golden-section search on the exact J.
fn best_f_at(zeta: f64) -> f64 {
    let (mut a, mut b) = BOUNDS[0];
    let g = (5f64.sqrt() - 1.0) / 2.0;
    for _ in 0..200 {
        let c = b - g * (b - a);
        let d = a + g * (b - a);
        if mean_square(c, zeta) < mean_square(d, zeta) {
            b = d;
        } else {
            a = c;
        }
    }
    0.5 * (a + b)
}

#[test]
fn an_active_constraint_moves_the_optimum_onto_it() {
    let objective = Objective {
        metric: 0,
        maximize: false,
    };
    // Damping capped at half the optimum: the optimum is on the cap, at the
    // best tuning for that damping.
    let cap = 0.5 * zeta_opt();
    let c = [Constraint {
        metric: 1,
        lo: None,
        hi: Some(cap),
    }];
    let f_want = best_f_at(cap);
    for (method, tol) in [(Method::Gradient, 1e-4), (de(5), 2e-3)] {
        let o = optimize(&Absorber, objective, &BOUNDS, &c, method, &X0).unwrap();
        assert!(o.feasible, "{method:?}: {o:?}");
        assert!(o.metrics[1] <= cap * (1.0 + FEASIBILITY_TOLERANCE));
        assert!(
            (o.values[1] / cap - 1.0).abs() < tol,
            "{method:?}: {}",
            o.values[1]
        );
        assert!(
            (o.values[0] / f_want - 1.0).abs() < tol,
            "{method:?}: {}",
            o.values[0]
        );
    }
    // Tuning held at or above 1 (above f_opt): the optimum sits at f = 1.
    let c = [Constraint {
        metric: 2,
        lo: Some(1.0),
        hi: Some(1.5),
    }];
    for method in [Method::Gradient, de(6)] {
        let o = optimize(&Absorber, objective, &BOUNDS, &c, method, &[0.9, 0.1]).unwrap();
        assert!(o.feasible, "{method:?}: {o:?}");
        assert!(
            (o.values[0] - 1.0).abs() < 2e-3,
            "{method:?}: {}",
            o.values[0]
        );
    }
}

#[test]
fn seeded_differential_evolution_is_reproducible() {
    let objective = Objective {
        metric: 0,
        maximize: false,
    };
    let run = |seed| optimize(&Absorber, objective, &BOUNDS, &[], de(seed), &X0).unwrap();
    let (a, b, c) = (run(11), run(11), run(12));
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&a.values), bits(&b.values));
    assert_eq!(a.history, b.history);
    assert_eq!(a.evaluations, 30 * 151);
    assert_eq!(a.history.len(), 151);
    assert_ne!(bits(&a.values), bits(&c.values));
}

#[test]
fn bad_arguments_are_errors_naming_the_entry() {
    let objective = Objective {
        metric: 0,
        maximize: false,
    };
    let arg = |r: Result<_, Error>| match r {
        Err(Error::Argument(e)) => e.argument,
        other => panic!("{other:?}"),
    };
    let c = |lo, hi| [Constraint { metric: 1, lo, hi }];
    assert_eq!(
        arg(optimize(
            &Absorber,
            objective,
            &[(1.0, 0.8), (0.0, 1.0)],
            &[],
            Method::Gradient,
            &X0
        )),
        "bounds[0]"
    );
    // lo > hi, neither side, a NaN side.
    for (lo, hi) in [(Some(2.0), Some(1.0)), (None, None), (Some(f64::NAN), None)] {
        let r = optimize(
            &Absorber,
            objective,
            &BOUNDS,
            &c(lo, hi),
            Method::Gradient,
            &X0,
        );
        assert_eq!(arg(r), "constraints[0]", "lo {lo:?}, hi {hi:?}");
    }
    assert_eq!(
        arg(optimize(
            &Absorber,
            objective,
            &BOUNDS,
            &[],
            Method::Gradient,
            &[2.0, 0.1]
        )),
        "x0[0]"
    );
    let bad_metric = Objective {
        metric: 9,
        maximize: false,
    };
    assert_eq!(
        arg(optimize(
            &Absorber,
            bad_metric,
            &BOUNDS,
            &[],
            Method::Gradient,
            &X0
        )),
        "objective"
    );
    let tiny = Method::DifferentialEvolution {
        seed: 0,
        population: 2,
        generations: 10,
    };
    assert_eq!(
        arg(optimize(&Absorber, objective, &BOUNDS, &[], tiny, &X0)),
        "population"
    );
}

/// On this smooth problem the gradient method is the fast one: it reaches
/// the optimum, unconstrained and on an active constraint, with at least
/// twenty times fewer designs than differential evolution (150 generations
/// of 30), to the same objective within the feasibility tolerance (which
/// differential evolution's best design may use: a damping ratio 1e-5 above
/// its cap).
#[test]
fn on_a_smooth_problem_the_gradient_method_needs_far_fewer_designs() {
    let objective = Objective {
        metric: 0,
        maximize: false,
    };
    let cap = 0.5 * zeta_opt();
    let capped = [Constraint {
        metric: 1,
        lo: None,
        hi: Some(cap),
    }];
    for (constraints, f_want) in [(&[][..], f_opt()), (&capped[..], best_f_at(cap))] {
        let run =
            |method| optimize(&Absorber, objective, &BOUNDS, constraints, method, &X0).unwrap();
        let (g, d) = (run(Method::Gradient), run(de(3)));
        eprintln!(
            "{} constraint(s): gradient {} designs (f off by {:.1e}), DE {} designs (f off by {:.1e})",
            constraints.len(),
            g.evaluations,
            g.values[0] / f_want - 1.0,
            d.evaluations,
            d.values[0] / f_want - 1.0
        );
        assert!(g.converged && g.feasible && d.feasible);
        assert!(
            20 * g.evaluations <= d.evaluations,
            "{} vs {}",
            g.evaluations,
            d.evaluations
        );
        let (jg, jd) = (g.metrics[0], d.metrics[0]);
        assert!(jg <= jd * (1.0 + FEASIBILITY_TOLERANCE), "{jg} vs {jd}");
    }
}
