//! The FRF derivative's per-frequency loop allocates nothing: one LU per
//! frequency serves every parameter, and the buffers are made once per
//! call, so a counting allocator sees the same number of allocations for
//! 10 frequencies as for 400 (only the result arrays grow, not their count).

mod common;
mod study_common;

use shake_core::study::sensitivity::frf_derivative_targets;
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

/// Counts the allocations of the current thread only.
struct Counting;
thread_local! {
    static ALLOCS: Cell<usize> = const { Cell::new(0) };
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

fn allocations(model: &shake_core::Model, n: usize) -> usize {
    let f = common::grid(0.5, 0.07, n);
    let targets = study_common::targets(model);
    let before = ALLOCS.with(|a| a.get());
    let d = frf_derivative_targets(model, &f, &targets).unwrap();
    let after = ALLOCS.with(|a| a.get());
    assert_eq!(d.len(), targets.len());
    after - before
}

#[test]
fn frf_derivative_allocates_per_call_not_per_frequency() {
    for model in [common::hem(), study_common::rich()] {
        assert_eq!(allocations(&model, 10), allocations(&model, 400));
    }
}
