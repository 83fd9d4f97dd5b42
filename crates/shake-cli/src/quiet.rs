//! `--quiet`: nothing but errors on standard error, and no summary on
//! standard output (data asked for on standard output, such as `convert IN
//! -`, `example NAME` or `--json`, is still printed). Warnings, notes and
//! progress bars all go through here.

use std::io::Write;
use std::sync::atomic::{AtomicBool, Ordering};

static QUIET: AtomicBool = AtomicBool::new(false);

/// Silences warnings and progress from now on.
pub fn set(quiet: bool) {
    QUIET.store(quiet, Ordering::Relaxed);
}

/// Whether `--quiet` was given.
pub fn is_quiet() -> bool {
    QUIET.load(Ordering::Relaxed)
}

/// Prints `line` (escaped to one line) on standard error unless quiet.
pub fn warn(line: &str) {
    if !is_quiet() {
        let _ = writeln!(std::io::stderr(), "{}", crate::error::printable(line));
    }
}
