//! Sweeps that Ctrl-C stops and that fail cleanly when memory runs out.
//!
//! A sweep runs with the GIL released on a scoped worker thread (its blocks
//! on rayon's pool when parallel), while the calling thread waits for it in
//! slices of [`POLL`], re-acquiring the GIL between slices to run Python's
//! signal handlers (`check_signals`; Python delivers signals to the main
//! thread only, so a sweep called from another thread is not interrupted).
//! When a handler raises (KeyboardInterrupt for SIGINT), a flag makes the
//! core's control callback return `Break`: blocks not yet started are
//! skipped, the worker returns `Error::Interrupted`, and the handler's
//! exception is raised. The result is allocated fallibly by the core
//! (`FrequencyResponse::try_zeros`): too large is `Error::OutOfMemory`,
//! raised as MemoryError, never an abort. [`interruptible`] is the same
//! machinery for any core call that takes the control callback (design
//! studies use it).

use crate::error::ShakeError;
use pyo3::prelude::*;
use shake_core::{FrequencyResponse, ResponseSolver, SweepOptions};
use std::ops::ControlFlow;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc;
use std::time::Duration;

/// How often the waiting thread checks for signals.
const POLL: Duration = Duration::from_millis(50);

/// The core's control callback of an interruptible call: `Break` once a
/// signal handler has raised (the same type as `Solver::sweep_into_controlled`'s).
pub type Control<'a> = &'a (dyn Fn(usize) -> ControlFlow<()> + Sync);

/// `solver`'s response at `frequency_hz`, stopped by a Python signal handler
/// that raises (the exception is returned as is).
pub fn sweep(
    py: Python<'_>,
    solver: &ResponseSolver,
    frequency_hz: Vec<f64>,
    options: SweepOptions,
) -> PyResult<FrequencyResponse> {
    interruptible(py, |control| {
        shake_core::check_frequencies(&frequency_hz)?;
        solver.sweep_controlled(&frequency_hz, options, control)
    })
}

/// Runs `work` with the GIL released on a scoped worker thread, checking
/// Python's signal handlers every [`POLL`] meanwhile; `work` passes the
/// control it is given to the core, which stops between blocks once a
/// handler has raised. The handler's exception is returned as is; core
/// errors go through the one mapping.
pub fn interruptible<T: Send>(
    py: Python<'_>,
    work: impl FnOnce(Control<'_>) -> Result<T, shake_core::Error> + Send,
) -> PyResult<T> {
    let stop = AtomicBool::new(false);
    let control = |_: usize| {
        if stop.load(Ordering::Relaxed) {
            ControlFlow::Break(())
        } else {
            ControlFlow::Continue(())
        }
    };
    let mut raised: Option<PyErr> = None;
    let result = py.detach(|| {
        std::thread::scope(|scope| {
            let (done, finished) = mpsc::channel::<()>();
            let worker = scope.spawn(|| {
                let _done = done; // dropped when the worker ends (even by a panic): wakes the waiter
                work(&control)
            });
            while let Err(mpsc::RecvTimeoutError::Timeout) = finished.recv_timeout(POLL) {
                if raised.is_none() {
                    if let Err(e) = Python::attach(|py| py.check_signals()) {
                        raised = Some(e);
                        stop.store(true, Ordering::Relaxed);
                    }
                }
            }
            worker
                .join()
                .unwrap_or_else(|panic| std::panic::resume_unwind(panic))
        })
    });
    match (raised, result) {
        (Some(e), _) => Err(e),
        (None, result) => Ok(result.map_err(ShakeError::from)?),
    }
}
