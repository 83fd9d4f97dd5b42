//! Invariants of the study's evaluation: a design's metrics do not depend
//! on the batch it is in, on the order or on the thread count (to the
//! bit); a bad design gives a NaN row and an error naming the design, the
//! field and the parameter, never losing the good rows; bad arguments are
//! errors for the whole call; the fast path (increments, modal) agrees with
//! the direct solve (model rebuilt from its file, LU per frequency).

use crate::common;

use shake_core::model_file::TableFile;
use shake_core::study::Evaluation;
use shake_core::{Error, Model, Study, SweepOptions};
use std::ops::ControlFlow;

fn grid() -> Vec<f64> {
    (0..=590).map(|i| 0.5 + 0.05 * i as f64).collect()
}

const RATES: [&str; 6] = [
    "mounts.right.stiffness.u",
    "mounts.right.stiffness.v",
    "mounts.right.stiffness.w",
    "mounts.left.stiffness.u",
    "mounts.left.stiffness.v",
    "mounts.left.stiffness.w",
];

fn seat_study(m: &Model, metrics: &[&str]) -> Study {
    Study::new(m, &RATES, metrics, &grid(), (4.0, 25.0)).unwrap()
}

/// `n` designs scattered +-30 % around the base (a fixed LCG).
fn scattered(s: &Study, n: usize, seed: u64) -> Vec<f64> {
    let base = s.base_values();
    let mut x = seed;
    let mut out = Vec::with_capacity(n * base.len());
    for _ in 0..n {
        for b in &base {
            x = x
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let u = (x >> 11) as f64 / (1u64 << 53) as f64;
            out.push(b * (0.7 + 0.6 * u));
        }
    }
    out
}

fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

#[test]
fn batched_equals_one_by_one_and_parallel_equals_serial_to_the_bit() {
    let m = common::hem();
    let s = seat_study(
        &m,
        &[
            "peak:accel:seat.driver:LF+RF",
            "peak_hz:accel:seat.driver:LF+RF",
            "natural_hz:3",
        ],
    );
    let d = scattered(&s, 70, 1);
    let par = s.evaluate(&d).unwrap();
    let ser = s
        .evaluate_controlled(&d, SweepOptions { parallel: false }, &|_| {
            ControlFlow::Continue(())
        })
        .unwrap();
    assert_eq!(bits(&par.values), bits(&ser.values));
    assert!(par.errors.is_empty());
    for (i, row) in d.chunks(6).enumerate() {
        let one = s.evaluate_one(row).unwrap();
        assert_eq!(
            bits(&one),
            bits(&par.values[i * 3..i * 3 + 3]),
            "design {i}"
        );
    }
    // Reordering the batch reorders the rows only.
    let mut rev: Vec<f64> = Vec::new();
    for row in d.chunks(6).rev() {
        rev.extend_from_slice(row);
    }
    let r = s.evaluate(&rev).unwrap();
    for i in 0..70 {
        assert_eq!(
            bits(&r.values[i * 3..i * 3 + 3]),
            bits(&par.values[(69 - i) * 3..(69 - i) * 3 + 3])
        );
    }
}

#[test]
fn bad_designs_keep_the_good_results() {
    let m = common::hem();
    let s = seat_study(&m, &["peak:accel:seat.driver:LF+RF"]);
    let mut d = scattered(&s, 5, 2);
    d[6 + 2] = -1.0; // design 1: mounts.right.stiffness.w < 0
    d[3 * 6 + 4] = -3.0; // design 3: mounts.left.stiffness.v < 0
    let e: Evaluation = s.evaluate(&d).unwrap();
    assert_eq!(e.n_designs, 5);
    assert_eq!(e.errors.len(), 2);
    assert_eq!(e.errors[0].design, 1);
    assert_eq!(e.errors[1].design, 3);
    let msg = e.errors[0].to_string();
    assert!(msg.starts_with("design 1: mounts[0].stiffness[2]"), "{msg}");
    assert!(msg.contains("mounts.right.stiffness.w"), "{msg}");
    assert!(msg.contains("must be >= 0, got -1"), "{msg}");
    assert!(e.values[1].is_nan() && e.values[3].is_nan());
    for i in [0, 2, 4] {
        let one = s.evaluate_one(&d[i * 6..i * 6 + 6]).unwrap();
        assert_eq!(one[0].to_bits(), e.values[i].to_bits());
    }
    // A failed design's error is the same alone.
    let alone = s.evaluate_one(&d[6..12]).unwrap_err();
    assert_eq!(alone.error, e.errors[0].error);
}

#[test]
fn argument_errors_are_for_the_whole_call() {
    let m = common::hem();
    let s = seat_study(&m, &["peak:accel:seat.driver:LF"]);
    let arg = |r: Result<Evaluation, Error>| match r {
        Err(Error::Argument(a)) => {
            assert_eq!(a.argument, "designs");
            a.message
        }
        other => panic!("{other:?}"),
    };
    assert!(arg(s.evaluate(&[])).contains("at least one design"));
    assert!(arg(s.evaluate(&[1.0; 7])).contains("rows of 6"));
    let mut d = s.base_values();
    d[2] = f64::NAN;
    let msg = arg(s.evaluate(&d));
    assert!(
        msg.contains("design 0") && msg.contains("mounts.right.stiffness.w"),
        "{msg}"
    );
    d[2] = f64::INFINITY;
    assert!(arg(s.evaluate(&d)).contains("finite"));
    // Bounded work: designs x frequencies (with the ride grid) capped.
    let ride = Study::new(&m, &RATES, &["ride_aw:driver:C:60"], &grid(), (4.0, 25.0)).unwrap();
    let per_design = 591 + 1993;
    let n = (shake_core::study::evaluate::MAX_WORK as usize) / per_design + 1;
    let many: Vec<f64> = s.base_values().into_iter().cycle().take(6 * n).collect();
    let msg = arg(ride.evaluate(&many));
    assert!(msg.contains("smaller batches"), "{msg}");
    // Study arguments.
    let new = |metrics: &[&str], f: &[f64], band| Study::new(&m, &RATES, metrics, f, band);
    let e = new(&["peak:accel:seat.driver:LF"], &grid(), (4.0, 40.0)).unwrap_err();
    assert!(e.to_string().contains("band"), "{e}");
    let e = new(&["peak:accel:seat.driver:XX"], &grid(), (4.0, 25.0)).unwrap_err();
    assert!(e.to_string().contains("unknown input `XX`"), "{e}");
    let e = new(&[], &grid(), (4.0, 25.0)).unwrap_err();
    assert!(e.to_string().contains("metric"), "{e}");
    let e = Study::new(&m, &[], &["natural_hz:1"], &grid(), (4.0, 25.0)).unwrap_err();
    assert!(e.to_string().contains("at least one parameter"), "{e}");
    let e = Study::new(
        &m,
        &["mounts.right.stiffness.u", "mounts.right.stiffness.u"],
        &["natural_hz:1"],
        &grid(),
        (4.0, 25.0),
    )
    .unwrap_err();
    assert!(e.to_string().contains("twice"), "{e}");
    let e = new(&["peak:accel:seat.driver:LF"], &[3.0, 2.0], (2.0, 3.0)).unwrap_err();
    assert!(e.to_string().contains("ascending"), "{e}");
}

#[test]
fn control_stops_the_evaluation() {
    let m = common::hem();
    let s = seat_study(&m, &["natural_hz:1"]);
    let d = scattered(&s, 200, 3);
    let calls = std::sync::atomic::AtomicUsize::new(0);
    let r = s.evaluate_controlled(&d, SweepOptions { parallel: false }, &|n| {
        assert!(n > 0);
        calls.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        ControlFlow::Break(())
    });
    assert_eq!(r.unwrap_err(), Error::Interrupted);
    assert_eq!(calls.into_inner(), 1);
}

#[test]
fn model_at_is_the_applied_model() {
    let m = common::hem();
    let s = seat_study(&m, &["natural_hz:1"]);
    let d = scattered(&s, 1, 4);
    let at = s.model_at(&d).unwrap();
    for (p, v) in s.params().iter().zip(&d) {
        assert_eq!(p.value(&at), *v);
    }
    assert_eq!(
        s.values_from_factors(&[1.0, 2.0, 1.0, 1.0, 1.0, 0.5])[1],
        2.0 * s.base_values()[1]
    );
    assert!(s.model_at(&d[..5]).is_err());
}

/// A metric of every kind the sedans have (a peak, its frequency, a
/// natural and a powertrain-mode frequency, a decoupling, the loss-angle
/// peak, idle, ride).
const SEDAN_EVERY_KIND: [&str; 9] = [
    "peak:accel:seat.driver:LF+RF",
    "peak_hz:accel:seat.driver:LF+RF",
    "peak:disp:powertrain.z:RR",
    "natural_hz:2",
    "powertrain_hz:z",
    "decoupling:roll",
    "loss_angle_peak_hz:right",
    "idle:accel:seat.driver:850",
    "ride_aw:driver:C:50",
];

/// Every metric kind, every built-in and test model: the fast path agrees
/// with the direct solve to 1e-9 (relative; the peak frequency to the
/// refinement's bracket).
#[test]
fn fast_path_equals_direct() {
    let reference = Model::from_path(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/sedan-hem-reference.yaml"
    ))
    .unwrap();
    let cases: Vec<(Model, Vec<&str>, Vec<&str>)> = vec![
        (common::hem(), RATES.to_vec(), SEDAN_EVERY_KIND.to_vec()),
        (
            common::rubber(),
            vec![
                "mounts.left.damping.w",
                "powertrain.mass",
                "powertrain.inertia.ixx",
                "body.roll_inertia",
                "wheels.LF.tire.stiffness",
                "wheels.RR.suspension.damping",
            ],
            vec![
                "peak:accel:seat.driver:LF+RF+LR+RR",
                "peak_hz:accel:body.z:LR",
                "natural_hz:1",
                "decoupling:rx",
            ],
        ),
        (
            // Loss factors on every mount: increments with the loss terms,
            // the complex modal form.
            Model::example("sedan-hem-hysteretic").unwrap(),
            RATES.to_vec(),
            SEDAN_EVERY_KIND.to_vec(),
        ),
        (
            Model::example("sedan-rubber-hysteretic").unwrap(),
            vec![
                "mounts.front.stiffness.w",
                "mounts.rear.damping.w",
                "powertrain.mass",
                "wheels.LF.tire.stiffness",
            ],
            vec![
                "peak:accel:seat.driver:LF+RF+LR+RR",
                "peak_hz:accel:body.z:LR",
                "natural_hz:1",
            ],
        ),
        (
            // A loss factor on a mount and on a link, a force excitation.
            crate::study_common::rich(),
            vec![
                "mounts.a.stiffness.w",
                "mounts.a.stiffness.u",
                "links.strut.stiffness",
                "body.mass",
            ],
            vec![
                "peak:accel:seat.rear:LF+RR",
                "peak_hz:accel:seat.rear:LF+RR",
                "peak:accel:seat.driver:push",
            ],
        ),
        (
            common::general(),
            vec![
                "mounts.a.stiffness.w",
                "mounts.b.damping.u",
                "wheels.RF.unsprung_mass",
                "body.mass",
            ],
            vec![
                "peak:accel:seat.rear:LF+RR",
                "peak_hz:accel:seat.rear:LF+RR",
                "loss_angle_peak_hz:b",
                "powertrain_hz:roll",
            ],
        ),
        (
            common::general(),
            vec![
                "mounts.a.stiffness.w",
                "mounts.b.damping.u",
                "mounts.c.stiffness.v",
            ],
            vec![
                "peak:accel:seat.driver:LF+RF+LR",
                "peak_hz:accel:seat.driver:LF+RF+LR",
                "peak:disp:powertrain.ry:RR",
                "peak_hz:disp:powertrain.ry:RR",
            ],
        ),
        (
            common::general(),
            vec![
                "mounts.c.position.z",
                "mounts.a.hydraulic.track_damping",
                "body.cog.x",
            ],
            vec![
                "peak:accel:seat.driver:LF+RF",
                "peak_hz:accel:seat.driver:LF+RF",
                "natural_hz:5",
                "loss_angle_peak_hz:a",
            ],
        ),
        (
            reference,
            vec!["mounts.right.stiffness.w", "powertrain.inertia.ixy"],
            vec!["peak:accel:seat.driver:LF", "peak_hz:accel:seat.driver:LF"],
        ),
    ];
    for (m, params, metrics) in cases {
        let s = Study::new(&m, &params, &metrics, &grid(), (4.0, 25.0)).unwrap();
        // Positions, a CoG and hydraulic fields rebuild each design's model.
        let linear = !params
            .iter()
            .any(|p| p.contains("position") || p.contains("cog") || p.contains("hydraulic"));
        assert_eq!(s.uses_increments(), linear, "{}", m.name());
        assert!(s.uses_modal(&s.base_values()).unwrap());
        let d = scattered(&s, 6, 5);
        let fast = s.evaluate(&d).unwrap();
        let direct = s.evaluate_direct(&d).unwrap();
        assert!(
            fast.errors.is_empty() && direct.errors.is_empty(),
            "{:?}",
            fast.errors
        );
        let names = s.metric_names();
        for (i, (a, b)) in fast.values.iter().zip(&direct.values).enumerate() {
            let name = &names[i % names.len()];
            let tol = if name.starts_with("peak_hz") || name.starts_with("loss_angle") {
                1e-6 // Hz: the refinement's bracket is 1e-7 Hz
            } else {
                1e-9 * b.abs()
            };
            assert!(
                (a - b).abs() <= tol,
                "{}: {name}: fast {a} direct {b}",
                m.name()
            );
        }
    }
}

/// A model with loss factors takes the increments (each loss term's
/// stiffness with them) and the complex modal form for its peaks, which
/// agree with the direct solve (the model rebuilt from its file, LU per
/// frequency) to 1e-9 (frequencies to 1e-6 Hz); a measured table takes the
/// rebuilt model and the direct solve (no modal form), the same as the
/// direct evaluation to the bit.
#[test]
fn loss_factors_take_the_modal_form_and_tables_the_direct_solve() {
    let lossy = Model::from_yaml_str(&common::hem_text_with(
        "damping: [60.0, 60.0, 100.0]",
        "damping: [60.0, 60.0, 100.0]\n    loss_factor: [0.1, 0.1, 0.2]",
    ))
    .unwrap();
    let metrics = [
        "peak:accel:seat.driver:LF+RF",
        "peak_hz:accel:seat.driver:LF+RF",
    ];
    let s = seat_study(&lossy, &metrics);
    assert!(s.uses_increments());
    let d = scattered(&s, 4, 6);
    for row in d.chunks(RATES.len()) {
        assert!(s.uses_modal(row).unwrap());
    }
    let (a, b) = (s.evaluate(&d).unwrap(), s.evaluate_direct(&d).unwrap());
    assert!(a.errors.is_empty() && b.errors.is_empty());
    for (i, (x, y)) in a.values.iter().zip(&b.values).enumerate() {
        let tol = if i % 2 == 1 { 1e-6 } else { 1e-9 * y.abs() };
        assert!(
            (x - y).abs() <= tol,
            "{}: modal {x} direct {y}",
            metrics[i % 2]
        );
    }
    // A measured stiffness on the front mount's w axis: the direct solve.
    let mut file = common::hem().file().clone();
    let front = file.mounts.iter_mut().find(|m| m.name == "front").unwrap();
    front.stiffness[2] = 0.0;
    if let Some(c) = front.damping.as_mut() {
        c[2] = 0.0;
    }
    front.hydraulic_table = Some(TableFile {
        file: None,
        frequency_hz: Some(vec![0.0, 15.0, 40.0]),
        storage: Some(vec![1.5e5, 1.7e5, 1.8e5]),
        loss_angle_deg: Some(vec![4.0, 9.0, 7.0]),
        real: None,
        imag: None,
        extrapolate: None,
    });
    let table = Model::from_file(file).unwrap();
    let s = seat_study(&table, &metrics);
    assert!(!s.uses_increments());
    let d = scattered(&s, 3, 6);
    assert!(!s.uses_modal(&d[..RATES.len()]).unwrap());
    let (a, b) = (s.evaluate(&d).unwrap(), s.evaluate_direct(&d).unwrap());
    assert_eq!(bits(&a.values), bits(&b.values));
    // The frequency-independent sedan takes both.
    let s = seat_study(&common::hem(), &metrics);
    assert!(s.uses_increments());
    assert!(s.uses_modal(&s.base_values()).unwrap());
}
