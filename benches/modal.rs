//! The modal form against the LU on the built-in `sedan-hem` (14 DOF, 4
//! inputs): building the form (the state-space eigenvalues, the vectors,
//! the checks) against its parts, the per-frequency cost of the full modal
//! sum `X(w)` against the LU solve, with and without forming every output,
//! and the projected response of the study's hot loop (one response, one
//! or two inputs) against `Solver::response_at`. Figures and the decision
//! they support: docs/performance.md, section "Modal form".

mod common;

use common::{grid, sedan_hem};
use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use faer::Mat;
use nalgebra::DMatrix;
use num_complex::Complex64;
use shake_core::solve::ModalForm;
use shake_core::{assemble, FrequencyResponse, ResponseId};
use std::f64::consts::TAU;
use std::hint::black_box;

fn build(c: &mut Criterion) {
    let model = sedan_hem();
    let s = assemble(&model);
    let n = s.m.nrows();
    let mut g = c.benchmark_group("modal/build/sedan-hem");
    g.bench_function("ModalForm::new", |b| {
        b.iter(|| black_box(ModalForm::new(black_box(&s)).unwrap()))
    });
    // Its largest part: the eigenvalues of the 2n x 2n state-space matrix.
    let m_inv = s.m.clone().cholesky().unwrap().inverse();
    let (mk, mc) = (&m_inv * &s.k, &m_inv * &s.c);
    let a = DMatrix::<f64>::from_fn(2 * n, 2 * n, |i, j| match (i < n, j < n) {
        (true, true) => 0.0,
        (true, false) => f64::from(u8::from(i == j - n)),
        (false, true) => -mk[(i - n, j)],
        (false, false) => -mc[(i - n, j - n)],
    });
    g.bench_function("nalgebra Schur::try_new + eigenvalues", |b| {
        b.iter(|| {
            let schur =
                nalgebra::linalg::Schur::try_new(black_box(a.clone()), f64::EPSILON, 2800).unwrap();
            black_box(schur.complex_eigenvalues())
        })
    });
    g.bench_function("nalgebra complex_eigenvalues", |b| {
        b.iter(|| black_box(black_box(&a).complex_eigenvalues()))
    });
    let af = faer::Mat::<f64>::from_fn(2 * n, 2 * n, |i, j| a[(i, j)]);
    g.bench_function("faer eigenvalues", |b| {
        b.iter(|| black_box(black_box(&af).eigenvalues().unwrap()))
    });
    g.finish();
}

fn per_frequency(c: &mut Criterion) {
    let model = sedan_hem();
    let solver = model.solver();
    let form = ModalForm::new(&assemble(&model)).unwrap();
    let mut g = c.benchmark_group("modal/frequency/sedan-hem");
    g.throughput(Throughput::Elements(1));
    let mut ws = solver.workspace();
    let mut x = Mat::<Complex64>::zeros(form.n_dof(), form.n_inputs());
    let mut out = FrequencyResponse::zeros(vec![0.0], solver.outputs().labels().clone());
    let mut f = 0.5;
    let mut next = || {
        f = if f > 30.0 { 0.5 } else { f + 0.01 };
        black_box(f)
    };
    g.bench_function("LU solve_in_place (X, 4 inputs)", |b| {
        b.iter(|| solver.solve_in_place(next(), &mut ws).unwrap())
    });
    g.bench_function("modal solve_into (X, 4 inputs)", |b| {
        b.iter(|| form.solve_into(TAU * next(), &mut x))
    });
    g.bench_function("LU solve_frequency (all outputs)", |b| {
        b.iter(|| {
            solver
                .solve_frequency(next(), &mut ws, out.at_mut(0))
                .unwrap()
        })
    });
    g.bench_function("modal solve_into + outputs", |b| {
        b.iter(|| {
            let f = next();
            form.solve_into(TAU * f, &mut x);
            solver.outputs().write(TAU * f, &x, out.at_mut(0));
        })
    });
    let seat = ResponseId::SeatTrack(0);
    g.bench_function("LU response_at (seat, 1 input)", |b| {
        b.iter(|| solver.response_at(next(), seat, 0, &mut ws).unwrap())
    });
    let p = form.projected(solver.outputs(), seat, &[0, 1]).unwrap();
    g.bench_function("projected value (seat, 1 input)", |b| {
        b.iter(|| p.value(TAU * next(), 0))
    });
    let mut v = [Complex64::new(0.0, 0.0); 2];
    g.bench_function("projected values (seat, 2 inputs)", |b| {
        b.iter(|| p.values(TAU * next(), &mut v))
    });
    g.finish();

    // The study's grid: 591 frequencies, seat track, LF and RF.
    let fg = grid(591);
    let mut mags = vec![0.0; 2 * fg.len()];
    let mut g = c.benchmark_group("modal/grid/sedan-hem");
    g.throughput(Throughput::Elements(fg.len() as u64));
    g.bench_function("projected magnitudes_into (591 x 2)", |b| {
        b.iter(|| p.magnitudes_into(black_box(&fg), &mut mags))
    });
    g.finish();
}

criterion_group! {
    name = benches;
    config = common::config();
    targets = build, per_frequency
}
criterion_main!(benches);
