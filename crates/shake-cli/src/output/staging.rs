//! The output directory, all or nothing (docs/output-directory.md).
//!
//! `--out DIR` belongs to shake: it holds one command's complete result and
//! its manifest ([`super::manifest`]), and nothing else. A run
//! 1. creates DIR if missing and takes an exclusive lock on it (a second
//!    run into DIR fails at once, exit 1), and refuses a DIR holding
//!    anything but a previous shake result (user files are never touched);
//! 2. removes stale staging directories of DIR that no live run owns
//!    (runs killed by SIGKILL): a staging directory is only ever made by
//!    the holder of DIR's lock, so while we hold it every other one is stale;
//! 3. writes every file into a fresh sibling directory `.DIR.shake-staging-*`
//!    (locked too, as it becomes DIR), flushed to disk;
//! 4. commits with one atomic exchange of the two directories (Linux
//!    `renameat2(RENAME_EXCHANGE)`, macOS `renamex_np(RENAME_SWAP)`), so a reader sees the old result or the
//!    new one, whole, never a mix; then removes the old one.
//!
//! Elsewhere (or on file systems without the exchange) the commit is two
//! renames, DIR aside and staging in, with DIR briefly missing between them
//! and put back if the second fails. A failure or SIGINT/SIGTERM before the
//! commit leaves DIR as it was (and removes it if this run created it).
//! Only names shake can produce ([`super::names`]) are ever deleted.

use super::fault;
use super::manifest::{self, MANIFEST_FILE};
use super::names::is_shake_file;
use crate::error::{CliError, Result};
use crate::signals::{self, Cleanup};
use std::ffi::OsString;
use std::fs::{self, File, TryLockError};
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};

/// An output directory being written.
pub struct OutputDir {
    /// DIR as the user gave it (for messages).
    shown: PathBuf,
    /// DIR, absolute and without symbolic links.
    dir: PathBuf,
    command: &'static str,
    /// Directories this run created, deepest first (removed on failure).
    created: Vec<PathBuf>,
    staging: PathBuf,
    _dir_lock: File,
    _staging_lock: File,
    files: Vec<String>,
    written_bytes: u64,
    committed: bool,
}

/// DIR's own name with `tag`: `.NAME.shake-TAG-`, the prefix of its
/// staging and swapped-out directories.
fn sibling_prefix(name: &std::ffi::OsStr, tag: &str) -> OsString {
    let mut s = OsString::from(".");
    s.push(name);
    s.push(format!(".shake-{tag}-"));
    s
}

fn output_error(shown: &Path, what: &str) -> CliError {
    CliError::Output(format!("{}: {what}", shown.display()))
}

/// Creates `dir` and its missing parents; returns those created, deepest first.
fn create_dirs(dir: &Path, shown: &Path) -> Result<Vec<PathBuf>> {
    let mut missing = Vec::new();
    let mut p = Some(dir);
    while let Some(d) = p {
        if d.as_os_str().is_empty() || fs::symlink_metadata(d).is_ok() {
            break;
        }
        missing.push(d.to_path_buf());
        p = d.parent();
    }
    let mut created = Vec::new();
    let mut registry = signals::guard();
    for d in missing.iter().rev() {
        match fs::create_dir(d) {
            Ok(()) => {
                registry.push(Cleanup::EmptyDir(d.clone()));
                created.insert(0, d.clone());
            }
            Err(e) if e.kind() == io::ErrorKind::AlreadyExists => {}
            Err(e) => {
                for d in &created {
                    let _ = fs::remove_dir(d);
                    signals::forget(&mut registry, d);
                }
                return Err(CliError::io("cannot create output directory", shown, e));
            }
        }
    }
    Ok(created)
}

/// Whether `file` (open) is the directory now at `path`.
fn same_file(file: &File, path: &Path) -> bool {
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        match (file.metadata(), fs::metadata(path)) {
            (Ok(a), Ok(b)) => a.dev() == b.dev() && a.ino() == b.ino(),
            _ => false,
        }
    }
    #[cfg(not(unix))]
    {
        let _ = (file, path);
        true
    }
}

/// An exclusive lock on the directory at `dir`, failing at once if another
/// run holds it.
fn lock_dir(dir: &Path, shown: &Path) -> Result<File> {
    // A run that held the lock may have swapped another directory in:
    // then lock that one.
    for _ in 0..100 {
        let f = File::open(dir).map_err(|e| CliError::io("cannot open", shown, e))?;
        match f.try_lock() {
            Ok(()) => {}
            Err(TryLockError::WouldBlock) => {
                return Err(output_error(
                    shown,
                    "another shake-cli run is writing to this directory; \
                     wait for it to finish or choose another --out",
                ))
            }
            Err(TryLockError::Error(e)) => return Err(CliError::io("cannot lock", shown, e)),
        }
        if same_file(&f, dir) {
            return Ok(f);
        }
    }
    Err(output_error(shown, "keeps changing while being locked"))
}

/// Refuses (bad input) an output directory `dir` that holds one of the
/// run's input files, directly or below, by its own path or through a link:
/// replacing `dir` would delete what the run has just read.
fn refuse_inputs_inside(dir: &Path, shown: &Path, inputs: &[PathBuf]) -> Result<()> {
    let Ok(dir) = fs::canonicalize(dir) else {
        return Ok(());
    };
    for input in inputs {
        // The file itself and, for a link, where the link sits.
        let resolved = fs::canonicalize(input).ok();
        let placed = match (input.parent(), input.file_name()) {
            (Some(p), Some(n)) => {
                let p = if p.as_os_str().is_empty() {
                    Path::new(".")
                } else {
                    p
                };
                fs::canonicalize(p).ok().map(|p| p.join(n))
            }
            _ => None,
        };
        if [resolved, placed]
            .iter()
            .flatten()
            .any(|p| p.starts_with(&dir))
        {
            return Err(CliError::Input(format!(
                "{} is an input of this run and lies in the output directory {}, which the \
                 run replaces as a whole: move it out of {} or choose another --out",
                crate::error::printable(&input.display().to_string()),
                crate::error::printable(&shown.display().to_string()),
                crate::error::printable(&shown.display().to_string()),
            )));
        }
    }
    Ok(())
}

/// Checks that `dir` is empty or holds a previous shake result only.
fn check_ours(dir: &Path, shown: &Path) -> Result<()> {
    let listed = manifest::read(dir).map_err(|why| {
        output_error(
            shown,
            &format!(
                "{MANIFEST_FILE} is not a shake manifest ({why}); \
                 shake will not replace this directory: choose another --out"
            ),
        )
    })?;
    let listed = listed.unwrap_or_default();
    let entries = fs::read_dir(dir).map_err(|e| CliError::io("cannot read", shown, e))?;
    for entry in entries {
        let entry = entry.map_err(|e| CliError::io("cannot read", shown, e))?;
        let name = entry.file_name();
        let ours = name.to_str().is_some_and(|n| {
            let is_file = entry.file_type().is_ok_and(|t| t.is_file());
            is_file && (n == MANIFEST_FILE || listed.iter().any(|f| f == n))
        });
        if !ours {
            return Err(output_error(
                shown,
                &format!(
                    "holds `{}`, which is not part of a shake result; shake replaces its \
                     output directory as a whole, so --out must be new, empty or a previous \
                     shake output: move it or choose another --out",
                    name.to_string_lossy()
                ),
            ));
        }
    }
    Ok(())
}

/// Removes a directory of shake's files: the files shake can have written
/// (regular files only), then the directory if that left it empty. Best
/// effort: anything else stays.
pub fn remove_shake_dir(dir: &Path) {
    if let Ok(entries) = fs::read_dir(dir) {
        for entry in entries.flatten() {
            let name = entry.file_name();
            let ours = name
                .to_str()
                .is_some_and(|n| n == MANIFEST_FILE || is_shake_file(n));
            if ours && entry.file_type().is_ok_and(|t| t.is_file()) {
                let _ = fs::remove_file(entry.path());
            }
        }
    }
    let _ = fs::remove_dir(dir);
}

/// Removes the staging and swapped-out directories of `name` in `parent`
/// (the caller holds the lock on `parent/name`, so none has a live owner).
fn remove_stale(parent: &Path, name: &std::ffi::OsStr) {
    let prefixes = [sibling_prefix(name, "staging"), sibling_prefix(name, "old")];
    let Ok(entries) = fs::read_dir(parent) else {
        return;
    };
    for entry in entries.flatten() {
        let n = entry.file_name();
        let stale = prefixes
            .iter()
            .any(|p| n.as_encoded_bytes().starts_with(p.as_encoded_bytes()));
        if stale && entry.file_type().is_ok_and(|t| t.is_dir()) {
            remove_shake_dir(&entry.path());
        }
    }
}

/// A fresh directory `parent/prefix<unique>`, registered for cleanup.
fn fresh_sibling(parent: &Path, prefix: &OsString, shown: &Path) -> Result<PathBuf> {
    let pid = std::process::id();
    for attempt in 0u32.. {
        let nanos = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0, |d| d.subsec_nanos());
        let mut name = prefix.clone();
        name.push(format!("{pid}-{nanos:09}-{attempt}"));
        let path = parent.join(name);
        let mut registry = signals::guard();
        match fs::create_dir(&path) {
            Ok(()) => {
                registry.push(Cleanup::ShakeDir(path.clone()));
                return Ok(path);
            }
            Err(e) if e.kind() == io::ErrorKind::AlreadyExists && attempt < 100 => continue,
            Err(e) => {
                return Err(CliError::io(
                    "cannot create a staging directory next to",
                    shown,
                    e,
                ))
            }
        }
    }
    unreachable!("the loop returns")
}

/// Swaps the directories `staging` and `dir`; returns where the previous
/// contents of `dir` are now.
fn exchange(
    staging: &Path,
    dir: &Path,
    parent: &Path,
    name: &std::ffi::OsStr,
    registry: &mut Vec<Cleanup>,
) -> io::Result<PathBuf> {
    #[cfg(target_os = "linux")]
    if !fault::fails("renameat2") {
        use std::os::unix::ffi::OsStrExt;
        let c =
            |p: &Path| std::ffi::CString::new(p.as_os_str().as_bytes()).map_err(io::Error::other);
        let (a, b) = (c(staging)?, c(dir)?);
        // SAFETY: two valid NUL-terminated paths, relative to no directory fd.
        let rc = unsafe {
            libc::renameat2(
                libc::AT_FDCWD,
                a.as_ptr(),
                libc::AT_FDCWD,
                b.as_ptr(),
                libc::RENAME_EXCHANGE,
            )
        };
        if rc == 0 {
            return Ok(staging.to_path_buf());
        }
        let e = io::Error::last_os_error();
        if !matches!(
            e.raw_os_error(),
            Some(libc::EINVAL | libc::ENOSYS | libc::ENOTSUP)
        ) {
            return Err(e);
        }
    }
    #[cfg(target_os = "macos")]
    {
        use std::os::unix::ffi::OsStrExt;
        let c =
            |p: &Path| std::ffi::CString::new(p.as_os_str().as_bytes()).map_err(io::Error::other);
        let (a, b) = (c(staging)?, c(dir)?);
        // SAFETY: two valid NUL-terminated paths.
        let rc = unsafe { libc::renamex_np(a.as_ptr(), b.as_ptr(), libc::RENAME_SWAP) };
        if rc == 0 {
            return Ok(staging.to_path_buf());
        }
        let e = io::Error::last_os_error();
        if !matches!(e.raw_os_error(), Some(libc::EINVAL | libc::ENOTSUP)) {
            return Err(e);
        }
    }
    // Two renames: DIR aside, staging in, DIR back if that fails.
    let old = {
        let mut n = sibling_prefix(name, "old");
        n.push(format!("{}", std::process::id()));
        parent.join(n)
    };
    registry.push(Cleanup::ShakeDir(old.clone()));
    fs::rename(dir, &old)?;
    if let Err(e) = fs::rename(staging, dir) {
        let _ = fs::rename(&old, dir);
        return Err(e);
    }
    Ok(old)
}

impl OutputDir {
    /// Opens `dir` for `command` (one of [`super::manifest::COMMANDS`], so
    /// that the next run can read the manifest back): refuses it if it holds
    /// one of the run's `inputs` (bad input), creates it if needed, locks it,
    /// checks that it holds nothing but a previous shake result, removes
    /// stale staging data and creates the staging directory. Call it before
    /// any work.
    pub fn create(dir: &Path, command: &'static str, inputs: &[PathBuf]) -> Result<Self> {
        assert!(
            manifest::COMMANDS.contains(&command),
            "`{command}` is missing from manifest::COMMANDS"
        );
        let shown = dir.to_path_buf();
        if let Ok(m) = fs::metadata(dir) {
            if !m.is_dir() {
                return Err(output_error(&shown, "exists and is not a directory"));
            }
            refuse_inputs_inside(dir, &shown, inputs)?;
        }
        let created = create_dirs(dir, &shown)?;
        let mut guard = Partial {
            created,
            staging: None,
        };
        let abs = fs::canonicalize(dir).map_err(|e| CliError::io("cannot resolve", &shown, e))?;
        let (Some(parent), Some(name)) = (abs.parent(), abs.file_name()) else {
            return Err(output_error(&shown, "cannot be the root directory"));
        };
        if std::env::current_dir().is_ok_and(|cwd| cwd.starts_with(&abs)) {
            return Err(output_error(
                &shown,
                "is (or contains) the current directory, which shake cannot replace; \
                 choose a subdirectory",
            ));
        }
        let dir_lock = match lock_dir(&abs, &shown) {
            Ok(lock) => lock,
            Err(e) => {
                // Another run holds DIR (perhaps the one we just created):
                // it is that run's now, so leave it, empty or not.
                let mut registry = signals::guard();
                for d in guard.created.drain(..) {
                    signals::forget(&mut registry, &d);
                }
                return Err(e);
            }
        };
        check_ours(&abs, &shown)?;
        remove_stale(parent, name);
        let staging = fresh_sibling(parent, &sibling_prefix(name, "staging"), &shown)?;
        guard.staging = Some(staging.clone());
        if let Ok(m) = fs::metadata(&abs) {
            let _ = fs::set_permissions(&staging, m.permissions());
        }
        let staging_lock = File::open(&staging)
            .and_then(|f| f.try_lock().map_err(io::Error::from).map(|()| f))
            .map_err(|e| CliError::io("cannot lock a staging directory next to", &shown, e))?;
        let created = std::mem::take(&mut guard.created);
        guard.staging = None;
        Ok(Self {
            shown,
            dir: abs,
            command,
            created,
            staging,
            _dir_lock: dir_lock,
            _staging_lock: staging_lock,
            files: Vec::new(),
            written_bytes: 0,
            committed: false,
        })
    }

    /// The final directory, as given.
    pub fn shown(&self) -> &Path {
        &self.shown
    }

    /// Writes file `name` (one shake can produce) through `write`,
    /// buffered, and flushes it to disk.
    pub fn write(
        &mut self,
        name: &str,
        write: impl FnOnce(&mut dyn Write) -> io::Result<()>,
    ) -> Result<()> {
        if !is_shake_file(name) {
            return Err(CliError::Output(format!(
                "internal error: `{name}` is not a shake file name"
            )));
        }
        self.write_any(name, write)
    }

    fn write_any(
        &mut self,
        name: &str,
        write: impl FnOnce(&mut dyn Write) -> io::Result<()>,
    ) -> Result<()> {
        if self.files.is_empty() {
            fault::pause("write");
        }
        let final_path = self.shown.join(name);
        let fail = |e| CliError::io("cannot write", &final_path, e);
        let file = {
            let _g = signals::guard();
            File::create_new(self.staging.join(name)).map_err(fail)?
        };
        let counted = Counted {
            inner: file,
            n: self.written_bytes,
            pause_at: fault::pause_after_bytes(),
        };
        let mut w = BufWriter::with_capacity(1 << 16, counted);
        write(&mut w).map_err(fail)?;
        let counted = w.into_inner().map_err(|e| fail(e.into_error()))?;
        counted.inner.sync_all().map_err(fail)?;
        self.written_bytes = counted.n;
        self.files.push(name.to_string());
        Ok(())
    }

    /// Writes file `name` with contents `bytes`.
    pub fn write_bytes(&mut self, name: &str, bytes: &[u8]) -> Result<()> {
        self.write(name, |w| w.write_all(bytes))
    }

    /// Names of the files written so far, in order.
    pub fn files(&self) -> &[String] {
        &self.files
    }

    /// Ends a command's output: writes its summary for people,
    /// `<command>.txt` (the shake-cli version and command, the `header`
    /// lines, then the files), commits, and returns the closing line of the
    /// command's standard output, `wrote N files to DIR` (DIR escaped).
    pub fn finish(mut self, header: &[String]) -> Result<String> {
        let name = format!("{}.txt", self.command);
        debug_assert!(super::names::FIXED.contains(&name.as_str()));
        let mut lines = vec![format!(
            "shake-cli {} {}",
            env!("CARGO_PKG_VERSION"),
            self.command
        )];
        lines.extend_from_slice(header);
        let text = super::summary(&lines, self.files(), &name);
        self.write_bytes(&name, text.as_bytes())?;
        let shown = crate::error::printable(&self.shown().display().to_string()).into_owned();
        let n = self.commit()?;
        Ok(format!("wrote {n} files to {shown}"))
    }

    /// Writes the manifest and swaps the staged result in as DIR, whole;
    /// returns the number of files of the result (the manifest not counted).
    pub fn commit(mut self) -> Result<usize> {
        let n = self.files.len();
        let text = manifest::text(self.command, &self.files);
        self.write_any(MANIFEST_FILE, |w| w.write_all(text.as_bytes()))?;
        File::open(&self.staging)
            .and_then(|d| d.sync_all())
            .map_err(|e| {
                CliError::io("cannot flush a staging directory next to", &self.shown, e)
            })?;
        fault::pause("exchange");
        // Again, in case a file was added while the run was working.
        check_ours(&self.dir, &self.shown)?;
        let (parent, name) = match (self.dir.parent(), self.dir.file_name()) {
            (Some(p), Some(n)) => (p.to_path_buf(), n.to_os_string()),
            _ => unreachable!("checked in create"),
        };
        let old = {
            let mut registry = signals::guard();
            let swapped = if fault::fails("exchange") {
                Err(io::Error::other("injected fault"))
            } else {
                exchange(&self.staging, &self.dir, &parent, &name, &mut registry)
            };
            let old =
                swapped.map_err(|e| CliError::io("cannot move the result into", &self.shown, e))?;
            self.committed = true;
            for d in &self.created {
                signals::forget(&mut registry, d);
            }
            if old != self.staging {
                signals::forget(&mut registry, &self.staging);
            }
            old
        };
        if let Ok(p) = File::open(&parent) {
            let _ = p.sync_all();
        }
        fault::pause("old");
        let mut registry = signals::guard();
        remove_shake_dir(&old);
        signals::forget(&mut registry, &old);
        Ok(n)
    }
}

impl Drop for OutputDir {
    fn drop(&mut self) {
        let mut registry = signals::guard();
        if !self.committed {
            remove_shake_dir(&self.staging);
            signals::forget(&mut registry, &self.staging);
            for d in &self.created {
                let _ = fs::remove_dir(d);
                signals::forget(&mut registry, d);
            }
        }
    }
}

/// What [`OutputDir::create`] must undo when it fails half-way.
struct Partial {
    created: Vec<PathBuf>,
    staging: Option<PathBuf>,
}

impl Drop for Partial {
    fn drop(&mut self) {
        let mut registry = signals::guard();
        if let Some(s) = &self.staging {
            remove_shake_dir(s);
            signals::forget(&mut registry, s);
        }
        for d in &self.created {
            let _ = fs::remove_dir(d);
            signals::forget(&mut registry, d);
        }
    }
}

/// A file writer that counts bytes (and pauses there when a test asks).
struct Counted {
    inner: File,
    n: u64,
    pause_at: Option<u64>,
}

impl Write for Counted {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        let k = self.inner.write(buf)?;
        self.n += k as u64;
        if self.pause_at.is_some_and(|at| self.n >= at) {
            self.pause_at = None;
            let _ = self.inner.sync_all();
            fault::hold("bytes");
        }
        Ok(k)
    }

    fn flush(&mut self) -> io::Result<()> {
        self.inner.flush()
    }
}
