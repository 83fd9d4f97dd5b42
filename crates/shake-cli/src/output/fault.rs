//! Fault injection for the tests, compiled into debug builds only: the
//! environment variable `SHAKE_FAULT` makes the output directory fail or
//! pause at a named point, so tests can kill or signal the process there.
//!
//! - `fail:exchange`: the commit's rename fails (a blocked rename).
//! - `fail:renameat2`: no atomic exchange (as on other systems): the commit
//!   takes the two-rename path.
//! - `pause:write`: before the first file is created (sweep done).
//! - `pause:bytes:N`: once N bytes of output have been written.
//! - `pause:exchange`: everything staged, just before the commit's rename.
//! - `pause:old`: just after it, before the previous result is removed.
//!
//! A pause prints `fault: paused at POINT` on stderr and then sleeps until
//! the process is killed. In release builds every hook is a no-op.

#[cfg(debug_assertions)]
fn spec() -> Option<String> {
    std::env::var("SHAKE_FAULT").ok()
}

/// Whether the step `point` must fail.
pub fn fails(point: &str) -> bool {
    #[cfg(debug_assertions)]
    {
        spec().is_some_and(|s| s.strip_prefix("fail:") == Some(point))
    }
    #[cfg(not(debug_assertions))]
    {
        let _ = point;
        false
    }
}

/// Pauses for good if told to at `point`.
pub fn pause(point: &str) {
    #[cfg(debug_assertions)]
    if spec().is_some_and(|s| s.strip_prefix("pause:") == Some(point)) {
        hold(point);
    }
    #[cfg(not(debug_assertions))]
    let _ = point;
}

/// The byte count after which to pause, if any.
pub fn pause_after_bytes() -> Option<u64> {
    #[cfg(debug_assertions)]
    {
        spec()?.strip_prefix("pause:bytes:")?.parse().ok()
    }
    #[cfg(not(debug_assertions))]
    {
        None
    }
}

/// Announces the pause and sleeps until killed.
pub fn hold(point: &str) -> ! {
    use std::io::Write;
    let _ = writeln!(std::io::stderr(), "fault: paused at {point}");
    loop {
        std::thread::sleep(std::time::Duration::from_secs(1));
    }
}
