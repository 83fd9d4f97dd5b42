//! Design-study throughput on the built-in `sedan-hem`: the u, v, w rates
//! of mounts `right` and `left` as SI values, metric
//! `peak:accel:seat.driver:LF+RF` (refined peaks), grid 0.5:30:0.05 Hz,
//! band 4-25 Hz; batches of 1000 and 10 000 designs scattered +-30 %
//! around the base, the fast path (increments + modal form) against the
//! direct solve (model rebuilt from its file, LU per frequency). Then the
//! parts of one fast design (what bounds the figure): the modal form, the
//! grid of modal sums, the refinement, and the rebuild the increments
//! avoid. Figures: docs/performance.md, "Design studies".

mod common;

use common::{grid, sedan_hem};
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use shake_core::analysis::peak::PeakGrid;
use shake_core::response::OutputMaps;
use shake_core::solve::modal::ModalForm;
use shake_core::{assemble, Model, ResponseId, Study};
use std::f64::consts::TAU;
use std::hint::black_box;
use std::time::Duration;

const PARAMS: [&str; 6] = [
    "mounts.right.stiffness.u",
    "mounts.right.stiffness.v",
    "mounts.right.stiffness.w",
    "mounts.left.stiffness.u",
    "mounts.left.stiffness.v",
    "mounts.left.stiffness.w",
];

fn study() -> Study {
    let f = grid(591); // 0.5:30:0.05 Hz
    Study::new(
        &sedan_hem(),
        &PARAMS,
        &["peak:accel:seat.driver:LF+RF"],
        &f,
        (4.0, 25.0),
    )
    .unwrap()
}

/// `n` designs scattered +-30 % around the base values (a fixed LCG).
fn designs(s: &Study, n: usize) -> Vec<f64> {
    let base = s.base_values();
    let mut x = 12345u64;
    let mut out = Vec::with_capacity(n * base.len());
    for _ in 0..n {
        for b in &base {
            x = x
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            out.push(b * (0.7 + 0.6 * ((x >> 11) as f64 / (1u64 << 53) as f64)));
        }
    }
    out
}

fn throughput(c: &mut Criterion) {
    let s = study();
    let mut g = c.benchmark_group("study/sedan-hem");
    g.sample_size(10).measurement_time(Duration::from_secs(8));
    for n in [1000usize, 10_000] {
        let d = designs(&s, n);
        g.throughput(Throughput::Elements(n as u64));
        g.bench_with_input(BenchmarkId::new("fast", n), &d, |b, d| {
            b.iter(|| black_box(s.evaluate(d).unwrap()))
        });
    }
    let d = designs(&s, 1000);
    g.throughput(Throughput::Elements(1000));
    g.bench_with_input(BenchmarkId::new("direct", 1000), &d, |b, d| {
        b.iter(|| black_box(s.evaluate_direct(d).unwrap()))
    });
    g.finish();
}

fn parts(c: &mut Criterion) {
    let s = study();
    let d = designs(&s, 1);
    let model = s.model_at(&d).unwrap();
    let m = assemble(&model);
    let outputs = OutputMaps::new(&model).without_mount_forces();
    let seat = ResponseId::parse("accel:seat.driver", outputs.labels()).unwrap();
    let form = ModalForm::with_check(&m, &[4.0, 25.0]).unwrap();
    let proj = form.projected(&outputs, seat, &[0, 1]).unwrap();
    let f = s.frequency_hz().to_vec();
    let grid = PeakGrid::new(&f, (4.0, 25.0)).unwrap();
    let (first, end) = grid.band_indices();
    let mags: Vec<f64> = f.iter().map(|&fi| proj.value(TAU * fi, 0).norm()).collect();

    let mut g = c.benchmark_group("study-design/sedan-hem");
    g.throughput(Throughput::Elements(1));
    g.bench_function("evaluate_one (fast)", |b| {
        b.iter(|| black_box(s.evaluate_one(&d).unwrap()))
    });
    g.bench_function("rebuild: model_at (apply + validate)", |b| {
        b.iter(|| black_box(s.model_at(&d).unwrap()))
    });
    g.bench_function("rebuild: assemble", |b| {
        b.iter(|| black_box(assemble(&model)))
    });
    g.bench_function("modal form (with residual checks)", |b| {
        b.iter(|| black_box(ModalForm::with_check(&m, &[4.0, 25.0]).unwrap()))
    });
    g.bench_function("modal form (default checks only)", |b| {
        b.iter(|| black_box(ModalForm::new(&m).unwrap()))
    });
    g.bench_function("one residual check", |b| {
        b.iter(|| black_box(form.residual(&m, 10.0)))
    });
    g.bench_function("projected (seat, LF+RF)", |b| {
        b.iter(|| black_box(form.projected(&outputs, seat, &[0, 1]).unwrap()))
    });
    let mut band_mags = vec![0.0; 2 * (end - first)];
    g.bench_function("grid: modal magnitudes in the band, 2 inputs", |b| {
        b.iter(|| {
            proj.magnitudes_into(&f[first..end], &mut band_mags);
            black_box(&band_mags);
        })
    });
    g.bench_function("refine one input", |b| {
        b.iter(|| {
            black_box(
                grid.refine(
                    |i| mags[i],
                    |fr| Ok::<f64, shake_core::Error>(proj.value(TAU * fr, 0).norm()),
                )
                .unwrap(),
            )
        })
    });
    g.finish();
    lossy_parts(c, &f, first, end);
}

/// The parts that differ with loss factors (`sedan-hem-hysteretic`, the
/// same design): the complex modal form (2n single poles) and its grid.
fn lossy_parts(c: &mut Criterion, f: &[f64], first: usize, end: usize) {
    let model = Model::example("sedan-hem-hysteretic").unwrap();
    let m = assemble(&model);
    let outputs = OutputMaps::new(&model).without_mount_forces();
    let seat = ResponseId::parse("accel:seat.driver", outputs.labels()).unwrap();
    let form = ModalForm::with_check(&m, &[4.0, 25.0]).unwrap();
    assert!(form.has_loss());
    let proj = form.projected(&outputs, seat, &[0, 1]).unwrap();
    let mut g = c.benchmark_group("study-design/sedan-hem-hysteretic");
    g.throughput(Throughput::Elements(1));
    g.bench_function("modal form (with residual checks)", |b| {
        b.iter(|| black_box(ModalForm::with_check(&m, &[4.0, 25.0]).unwrap()))
    });
    let mut band_mags = vec![0.0; 2 * (end - first)];
    g.bench_function("grid: modal magnitudes in the band, 2 inputs", |b| {
        b.iter(|| {
            proj.magnitudes_into(&f[first..end], &mut band_mags);
            black_box(&band_mags);
        })
    });
    g.finish();
}

/// A three-mount variant of `sedan-hem`: the `front` mount removed and the
/// `rear` (torque-rod) mount's axes turned 30 degrees about the vertical,
/// so that its u, v, w rates couple the powertrain's DOFs.
fn three_mount_rotated() -> Model {
    let yaml = shake_core::examples::example_yaml("sedan-hem").unwrap();
    let front = yaml.find("  - name: front").unwrap();
    let rear = yaml.find("  - name: rear").unwrap();
    let (c, s) = (30f64.to_radians().cos(), 30f64.to_radians().sin());
    let text = format!("{}{}", &yaml[..front], &yaml[rear..]).replace(
        "axes: {u: [1.0, 0.0, 0.0], w: [0.0, 0.0, 1.0]}",
        &format!("axes: {{u: [{c}, {s}, 0.0], w: [0.0, 0.0, 1.0]}}"),
    );
    Model::from_yaml_str(&text).unwrap()
}

/// Every built-in model and the three-mount variant: 1000 designs of the
/// u, v, w rates of `right` and `left` through `Study::evaluate`, the same
/// metric, grid and band as above (every one takes the fast path: the
/// loss-factor models through the complex modal form).
fn every_model(c: &mut Criterion) {
    let mut models: Vec<(String, Model)> = shake_core::examples::EXAMPLES
        .iter()
        .map(|n| (n.to_string(), Model::example(n).unwrap()))
        .collect();
    models.push(("three-mount-rotated".into(), three_mount_rotated()));
    let f = grid(591);
    let mut g = c.benchmark_group("study/every-model");
    g.sample_size(10).measurement_time(Duration::from_secs(6));
    g.throughput(Throughput::Elements(1000));
    for (name, model) in &models {
        let s = Study::new(
            model,
            &PARAMS,
            &["peak:accel:seat.driver:LF+RF"],
            &f,
            (4.0, 25.0),
        )
        .unwrap();
        let d = designs(&s, 1000);
        g.bench_with_input(BenchmarkId::new(name.as_str(), 1000), &d, |b, d| {
            b.iter(|| black_box(s.evaluate(d).unwrap()))
        });
    }
    g.finish();
}

criterion_group! {
    name = benches;
    config = common::config();
    targets = throughput, parts, every_model
}
criterion_main!(benches);
