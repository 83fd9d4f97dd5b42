//! The per-frequency loop allocates nothing: a counting global allocator
//! sees zero allocations across repeated in-place solves with one
//! workspace (all inputs, excitation columns included, or one input and one
//! response), and a sweep's allocation count does not grow with the number
//! of frequencies beyond its per-block bookkeeping. The same holds with
//! frequency-dependent mounts (a measured table, loss factors, a link).
//! The modal form's full and projected evaluations and a peak refinement
//! on the projected response allocate nothing either. The FRF derivative
//! makes its buffers once per call (one LU per frequency serves every
//! parameter): its allocation count is the same for 10 frequencies as for
//! 400 (only the result arrays grow, not their count).

use crate::common;
use crate::study_common;

use shake_core::study::sensitivity::frf_derivative_targets;

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

/// Counts the allocations of the current thread only (the test harness
/// allocates on its own threads meanwhile).
struct Counting;
thread_local! {
    static ALLOCS: Cell<usize> = const { Cell::new(0) };
}

fn allocs() -> usize {
    ALLOCS.with(|a| a.get())
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        let _ = ALLOCS.try_with(|a| a.set(a.get() + 1));
        unsafe { System.alloc(l) }
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        unsafe { System.dealloc(p, l) }
    }
}

#[global_allocator]
static A: Counting = Counting;

#[test]
fn in_place_solve_and_sweep_do_not_allocate_per_frequency() {
    no_allocation_per_frequency(&common::general());
}

#[test]
fn frequency_dependent_mounts_do_not_allocate_per_frequency() {
    let text = common::GENERAL.replacen(
        "    stiffness: [60.0e+3, 30.0e+3, 40.0e+3]\n    damping: [40.0, 30.0, 30.0]\n",
        "    stiffness: [60.0e+3, 30.0e+3, 0]\n    loss_factor: [0.1, 0.1, 0]\n    \
             measured: {w: {frequency_hz: [0, 5, 12, 100], storage: [4e4, 4.2e4, 4.8e4, 6e4], \
             loss_angle_deg: [2, 4, 7, 9]}}\n",
        1,
    )
        + "links:\n  - {name: s, powertrain_point: [0.2, 0, 0.5], body_point: [0.6, 0.1, 0.45], \
           stiffness: 2e5, loss_factor: 0.05}\n";
    let model = shake_core::Model::from_yaml_str(&text).unwrap();
    assert!(model.solver().is_frequency_dependent());
    no_allocation_per_frequency(&model);
}

fn no_allocation_per_frequency(model: &shake_core::Model) {
    let solver = model.solver();
    let mut ws = solver.workspace();
    let mut out =
        shake_core::FrequencyResponse::zeros(vec![0.0], solver.outputs().labels().clone());
    solver.solve_frequency(1.0, &mut ws, out.at_mut(0)).unwrap();
    let before = allocs();
    for i in 0..1000 {
        solver
            .solve_frequency(0.03 * i as f64 + 0.1, &mut ws, out.at_mut(0))
            .unwrap();
    }
    assert_eq!(
        allocs() - before,
        0,
        "allocations in the per-frequency loop"
    );

    // One input, one response (peak refinement's evaluation): nothing either.
    let seat = shake_core::ResponseId::SeatTrack(0);
    solver.response_at(1.0, seat, 2, &mut ws).unwrap();
    let before = allocs();
    for i in 0..1000 {
        solver
            .response_at(0.03 * i as f64 + 0.1, seat, i % 4, &mut ws)
            .unwrap();
    }
    assert_eq!(allocs() - before, 0, "allocations in response_at");

    let count = |n: usize| {
        let f = common::grid(0.5, 0.01, n);
        let before = allocs();
        solver
            .sweep(&f, shake_core::SweepOptions { parallel: false })
            .unwrap();
        allocs() - before
    };
    let (small, large) = (count(64 * 10), count(64 * 100));
    assert!(
        large <= small + 4,
        "sweep allocations grow with frequencies: {small} -> {large}"
    );
}

#[test]
fn excitation_columns_do_not_allocate_per_frequency() {
    let text = format!(
        "{}excitations:\n  - {{name: crank, torque: crank}}\n  - {{name: f, force: [0, 0, 1], at: [0.2, 0.1, 0.7]}}\n",
        common::GENERAL
    );
    let model = shake_core::Model::from_yaml_str(&text).unwrap();
    for solver in [model.solver(), model.solver().for_input(5)] {
        let mut ws = solver.workspace();
        let mut out =
            shake_core::FrequencyResponse::zeros(vec![0.0], solver.outputs().labels().clone());
        solver.solve_frequency(1.0, &mut ws, out.at_mut(0)).unwrap();
        let before = allocs();
        for i in 0..1000 {
            solver
                .solve_frequency(0.03 * i as f64 + 0.1, &mut ws, out.at_mut(0))
                .unwrap();
        }
        assert_eq!(allocs() - before, 0, "allocations with excitation columns");
    }
}

#[test]
fn modal_form_does_not_allocate_per_frequency() {
    // Real pairs (sedan-hem) and complex single poles (loss factors).
    for name in ["sedan-hem", "sedan-hem-hysteretic"] {
        modal_form_allocates_nothing(name);
    }
}

fn modal_form_allocates_nothing(name: &str) {
    use shake_core::solve::ModalForm;
    use std::f64::consts::TAU;
    let model = shake_core::Model::example(name).unwrap();
    let solver = model.solver();
    let form = ModalForm::new(&shake_core::assemble(&model)).unwrap();
    assert_eq!(form.has_loss(), model.is_frequency_dependent(), "{name}");
    let seat = shake_core::ResponseId::SeatTrack(0);
    let p = form.projected(solver.outputs(), seat, &[0, 1]).unwrap();
    let mut x = faer::Mat::zeros(form.n_dof(), form.n_inputs());
    let mut values = [num_complex::Complex64::new(0.0, 0.0); 2];
    let f = common::grid(0.5, 0.05, 591);
    let mut magnitudes = vec![0.0; 2 * f.len()];
    form.solve_into(1.0, &mut x); // folds the full-X coefficients once
    let before = allocs();
    for i in 0..1000 {
        let w = TAU * (0.03 * i as f64 + 0.1);
        form.solve_into(w, &mut x);
        p.values(w, &mut values);
        std::hint::black_box(p.value(w, 1));
    }
    p.magnitudes_into(&f, &mut magnitudes);
    // The refinement on the modal response: nothing either.
    let grid = shake_core::analysis::PeakGrid::new(&f, (4.0, 25.0)).unwrap();
    let peak = grid
        .refine(
            |i| magnitudes[2 * i],
            |x| -> Result<f64, ()> { Ok(p.value(TAU * x, 0).norm()) },
        )
        .unwrap();
    assert_eq!(
        allocs() - before,
        0,
        "{name}: allocations in the modal evaluation"
    );
    assert!(peak.magnitude > 0.0 && peak.evaluations > 0);
}

fn frf_derivative_allocations(model: &shake_core::Model, n: usize) -> usize {
    let f = common::grid(0.5, 0.07, n);
    let targets = study_common::targets(model);
    let before = allocs();
    let d = frf_derivative_targets(model, &f, &targets).unwrap();
    let after = allocs();
    assert_eq!(d.len(), targets.len());
    after - before
}

#[test]
fn frf_derivative_allocates_per_call_not_per_frequency() {
    for model in [common::hem(), study_common::rich()] {
        assert_eq!(
            frf_derivative_allocations(&model, 10),
            frf_derivative_allocations(&model, 400)
        );
    }
}

/// The coupling with a body given by FRFs allocates its scratch and its
/// result once: the same number of allocations for 10 frequencies as for
/// 400 (only the arrays' sizes grow).
#[test]
fn substructure_coupling_does_not_allocate_per_frequency() {
    use shake_core::substructure::{couple, BodyFrf};
    let m = shake_core::Model::example("sedan-hem").unwrap();
    let count = |n: usize| {
        let f: Vec<f64> = (0..n).map(|i| 1.0 + 0.1 * i as f64).collect();
        let body = BodyFrf::of_model(&m, &f).unwrap();
        let before = allocs();
        let c = couple(&m, &body).unwrap();
        let n = allocs() - before;
        drop(c);
        n
    };
    assert_eq!(count(10), count(400));
}
