//! SIGINT, SIGTERM and SIGHUP: remove this run's staging data, then exit.
//!
//! The signals are blocked in every thread (set before any thread starts,
//! so the sweep's worker threads inherit it) and taken by one thread with
//! `sigwait`, so the cleanup runs as ordinary code, not in a signal handler.
//! What a signal must remove is kept in a registry; code that changes the
//! disk in a way the cleanup must see whole (creating a file in a staging
//! directory, the commit's rename) holds the registry's lock, so the
//! cleanup runs before or after such a step, never in the middle of it.
//! The process then exits with 128 + the signal number, still holding the
//! lock, so nothing more is written. SIGKILL cannot be caught: every run
//! removes the staging data that no live run owns (see `output::staging`).

use std::path::{Path, PathBuf};
use std::sync::{Mutex, MutexGuard};

/// What a signal must remove.
#[derive(Debug, Clone, PartialEq)]
pub enum Cleanup {
    /// A staging (or swapped-out) directory holding only files shake wrote.
    ShakeDir(PathBuf),
    /// A directory this run created; removed only if empty.
    EmptyDir(PathBuf),
    /// A temporary file this run created (a single file's atomic write).
    File(PathBuf),
}

static REGISTRY: Mutex<Vec<Cleanup>> = Mutex::new(Vec::new());

/// The registry, locked: hold it across a step a signal must not split.
pub fn guard() -> MutexGuard<'static, Vec<Cleanup>> {
    REGISTRY.lock().unwrap_or_else(|e| e.into_inner())
}

/// Removes `c` from the disk (best effort).
pub fn clean(c: &Cleanup) {
    match c {
        Cleanup::ShakeDir(p) => crate::output::remove_shake_dir(p),
        Cleanup::EmptyDir(p) => {
            let _ = std::fs::remove_dir(p);
        }
        Cleanup::File(p) => {
            let _ = std::fs::remove_file(p);
        }
    }
}

/// Removes every registered item, the latest first (a staging directory
/// before the new directory it sits in), and empties the registry.
pub fn clean_all(registry: &mut Vec<Cleanup>) {
    while let Some(c) = registry.pop() {
        clean(&c);
    }
}

/// Removes the entries for `path` from the registry.
pub fn forget(registry: &mut Vec<Cleanup>, path: &Path) {
    registry.retain(|c| match c {
        Cleanup::ShakeDir(p) | Cleanup::EmptyDir(p) | Cleanup::File(p) => p != path,
    });
}

/// Starts the signal thread. Call first in `main`, before any other thread.
#[cfg(unix)]
pub fn install() {
    use std::io::Write;
    // SAFETY: plain libc calls on a local, initialised signal set.
    let set = unsafe {
        let mut set: libc::sigset_t = std::mem::zeroed();
        libc::sigemptyset(&mut set);
        for s in [libc::SIGINT, libc::SIGTERM, libc::SIGHUP] {
            libc::sigaddset(&mut set, s);
        }
        if libc::pthread_sigmask(libc::SIG_BLOCK, &set, std::ptr::null_mut()) != 0 {
            return; // keep the default behaviour
        }
        set
    };
    let spawned = std::thread::Builder::new()
        .name("signals".into())
        .spawn(move || loop {
            let mut sig: libc::c_int = 0;
            // SAFETY: `set` is a valid signal set; `sig` a valid out-pointer.
            if unsafe { libc::sigwait(&set, &mut sig) } != 0 {
                continue;
            }
            let mut registry = guard();
            clean_all(&mut registry);
            let name = match sig {
                libc::SIGINT => "SIGINT",
                libc::SIGTERM => "SIGTERM",
                _ => "SIGHUP",
            };
            let _ = writeln!(std::io::stderr(), "error: interrupted by {name}");
            // Exit with the lock held: no other thread writes after this.
            std::process::exit(128 + sig);
        });
    if spawned.is_err() {
        // No thread to take them: let the signals act as before.
        // SAFETY: as above.
        unsafe {
            libc::pthread_sigmask(libc::SIG_UNBLOCK, &set, std::ptr::null_mut());
        }
    }
}

/// Starts the signal thread (no-op where there are no POSIX signals).
#[cfg(not(unix))]
pub fn install() {}
