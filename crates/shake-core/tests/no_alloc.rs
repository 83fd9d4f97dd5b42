//! The per-frequency loop allocates nothing: a counting global allocator
//! sees zero allocations across repeated in-place solves with one
//! workspace, and a sweep's allocation count does not grow with the number
//! of frequencies beyond its per-block bookkeeping.

mod common;

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

struct Counting;
static ALLOCS: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        ALLOCS.fetch_add(1, Ordering::SeqCst);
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
    let model = common::general();
    let solver = model.solver();
    let mut ws = solver.workspace();
    let mut out =
        shake_core::FrequencyResponse::zeros(vec![0.0], solver.outputs().labels().clone());
    solver.solve_frequency(1.0, &mut ws, out.at_mut(0)).unwrap();
    let before = ALLOCS.load(Ordering::SeqCst);
    for i in 0..1000 {
        solver
            .solve_frequency(0.03 * i as f64 + 0.1, &mut ws, out.at_mut(0))
            .unwrap();
    }
    assert_eq!(
        ALLOCS.load(Ordering::SeqCst) - before,
        0,
        "allocations in the per-frequency loop"
    );

    let count = |n: usize| {
        let f = common::grid(0.5, 0.01, n);
        let before = ALLOCS.load(Ordering::SeqCst);
        solver
            .sweep(&f, shake_core::SweepOptions { parallel: false })
            .unwrap();
        ALLOCS.load(Ordering::SeqCst) - before
    };
    let (small, large) = (count(64 * 10), count(64 * 100));
    assert!(
        large <= small + 4,
        "sweep allocations grow with frequencies: {small} -> {large}"
    );
}
