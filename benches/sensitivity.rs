//! Sensitivity cost on the built-in `sedan-hem`: the analytic gradient of
//! the driver seat peak (`peak:accel:seat.driver:LF+RF`, band 4-25 Hz,
//! grid 0.5:30:0.05 Hz) against all 42 mount parameters (rates, dampings,
//! positions, hydraulic fields), beside the central differences of the
//! same metric (`gradient_fd`, 84 designs evaluated); and the FRF
//! derivative `dX/dp` of all 42 parameters on the 591-frequency grid (one
//! LU per frequency for all of them). Figures: docs/sensitivity.md, "Cost".

mod common;

use common::{grid, sedan_hem};
use criterion::{criterion_group, criterion_main, Criterion};
use shake_core::study::frf_derivative;
use shake_core::{Parameter, Study};
use std::hint::black_box;
use std::time::Duration;

fn mount_params() -> Vec<String> {
    Parameter::all(&sedan_hem())
        .into_iter()
        .filter(|p| p.starts_with("mounts."))
        .collect()
}

fn bench(c: &mut Criterion) {
    let model = sedan_hem();
    let paths = mount_params();
    let paths: Vec<&str> = paths.iter().map(String::as_str).collect();
    let f = grid(591); // 0.5:30:0.05 Hz
    let study = Study::new(
        &model,
        &paths,
        &["peak:accel:seat.driver:LF+RF"],
        &f,
        (4.0, 25.0),
    )
    .unwrap();
    let v = study.base_values();
    let params: Vec<Parameter> = paths
        .iter()
        .map(|p| Parameter::parse(p, &model).unwrap())
        .collect();
    let mut g = c.benchmark_group("sensitivity");
    g.sample_size(10).measurement_time(Duration::from_secs(8));
    g.bench_function("gradient_analytic_42_params", |b| {
        b.iter(|| black_box(study.gradient(black_box(&v)).unwrap()))
    });
    g.bench_function("gradient_fd_42_params", |b| {
        b.iter(|| black_box(study.gradient_fd(black_box(&v), 1e-6).unwrap()))
    });
    g.bench_function("frf_derivative_42_params_591_freq", |b| {
        b.iter(|| black_box(frf_derivative(&model, black_box(&f), &params).unwrap()))
    });
    g.finish();
}

criterion_group! {
    name = benches;
    config = common::config();
    targets = bench
}
criterion_main!(benches);
