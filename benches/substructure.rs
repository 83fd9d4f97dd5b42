//! The coupled sweep of a body given by FRFs (shake's own rigid body as
//! FRFs at the five interface points and the seat, 4 road inputs) against
//! the assembled model's sweep on the same 591 frequencies, serial:
//! frequencies per second of each and their ratio, and the coupled
//! response every analysis reads (docs/substructuring.md).

mod common;

use common::{grid, sedan_hem};
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use shake_core::substructure::{couple, BodyFrf, CoupledSolver};
use shake_core::SweepOptions;
use std::hint::black_box;
use std::sync::Arc;

fn coupled_against_assembled(c: &mut Criterion) {
    let model = sedan_hem();
    let solver = model.solver();
    let f = grid(591);
    let body = BodyFrf::of_model(&model, &f).unwrap();
    let mut g = c.benchmark_group("substructure/sedan-hem");
    g.throughput(Throughput::Elements(f.len() as u64));
    g.bench_with_input(BenchmarkId::new("assembled sweep", 591), &f, |b, f| {
        b.iter(|| black_box(solver.sweep(f, SweepOptions { parallel: false }).unwrap()))
    });
    g.bench_with_input(
        BenchmarkId::new("coupled with body FRFs", 591),
        &body,
        |b, body| b.iter(|| black_box(couple(&model, body).unwrap())),
    );
    // What run, compare and studies pay: the body interpolated onto the
    // grid in blocks, coupled, and every response formed.
    let coupled = CoupledSolver::with_body(&model, Arc::new(body.clone()), "bench").unwrap();
    g.bench_with_input(BenchmarkId::new("coupled response", 591), &f, |b, f| {
        b.iter(|| black_box(coupled.sweep(f).unwrap()))
    });
    g.finish();
}

criterion_group! {
    name = benches;
    config = common::config();
    targets = coupled_against_assembled
}
criterion_main!(benches);
