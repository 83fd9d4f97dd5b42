//! One file that shake writes outside an output directory (`convert IN
//! OUT`): the whole new text or the old file, never a mix, and never
//! anything but a regular file replaced.
//!
//! The rule, for an OUT as given:
//! - `-`: standard output ([`Destination::Stdout`]), nothing on disk;
//! - missing, or a regular file: a temporary file beside it, flushed to
//!   disk, renamed over it (atomic); an existing file keeps its permission
//!   bits (and, where the process may, its owner);
//! - a symbolic link to a regular file: the same, on the file the link
//!   points to; the link itself stays (a dangling link is refused);
//! - anything else (a directory, a FIFO, a device, a socket): refused as
//!   bad input, left as it was.
//!
//! A temporary file left by a signal is removed by the signal thread.

use crate::error::{printable, CliError, Result};
use crate::signals::{self, Cleanup};
use std::fs::{self, File};
use std::io::Write;
use std::path::{Path, PathBuf};

/// Where a command's single file goes.
#[derive(Debug, PartialEq, Eq)]
pub enum Destination {
    /// `-`: the command prints the text on standard output.
    Stdout,
    /// A regular file, at this path (a link's target, resolved).
    File(PathBuf),
}

fn shown(p: &Path) -> String {
    printable(&p.display().to_string()).into_owned()
}

/// Checks `out` against the rule (before any work): where the text will
/// go, or why it cannot.
pub fn destination(out: &Path, flag: &str) -> Result<Destination> {
    if out.as_os_str() == "-" {
        return Ok(Destination::Stdout);
    }
    let refuse = |what: &str| {
        CliError::Input(format!(
            "{flag} {} {what}: shake writes only a new or a regular file, give another path",
            shown(out)
        ))
    };
    let meta = match fs::symlink_metadata(out) {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            return Ok(Destination::File(out.to_path_buf()))
        }
        Err(e) => return Err(CliError::io("cannot inspect", out, e)),
        Ok(m) => m,
    };
    let (target, meta) = if meta.file_type().is_symlink() {
        let target = fs::canonicalize(out)
            .map_err(|_| refuse("is a symbolic link to a missing file or directory"))?;
        let meta = fs::metadata(&target).map_err(|e| CliError::io("cannot inspect", out, e))?;
        (target, meta)
    } else {
        (out.to_path_buf(), meta)
    };
    let kind = file_kind(&meta);
    if kind != "a regular file" {
        return Err(refuse(&format!("is {kind}")));
    }
    Ok(Destination::File(target))
}

fn file_kind(meta: &fs::Metadata) -> &'static str {
    let t = meta.file_type();
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if t.is_fifo() {
            return "a FIFO";
        }
        if t.is_char_device() || t.is_block_device() {
            return "a device";
        }
        if t.is_socket() {
            return "a socket";
        }
    }
    if t.is_dir() {
        "a directory"
    } else if t.is_file() {
        "a regular file"
    } else {
        "not a regular file"
    }
}

/// Writes `bytes` to the regular file at `path` (from [`destination`]),
/// atomically: a temporary sibling, flushed, renamed over `path`. The
/// file's permission bits and owner are kept when it existed.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "file".into());
    let old = fs::metadata(path).ok().filter(|m| m.is_file());
    let (tmp, file) =
        create_temp(&dir, &name).map_err(|e| CliError::io("cannot write", path, e))?;
    let write = || -> std::io::Result<()> {
        let mut f = file;
        if let Some(m) = &old {
            f.set_permissions(m.permissions())?;
            keep_owner(&f, m);
        }
        f.write_all(bytes)?;
        f.sync_all()?;
        drop(f);
        if super::fault::fails("rename") {
            return Err(std::io::Error::other("injected fault"));
        }
        fs::rename(&tmp, path)
    };
    let result = write();
    let mut registry = signals::guard();
    if result.is_err() {
        let _ = fs::remove_file(&tmp);
    }
    signals::forget(&mut registry, &tmp);
    result.map_err(|e| CliError::io("cannot write", path, e))
}

/// A new file `dir/.NAME.shake-tmp-<pid>-<n>`, registered for cleanup.
fn create_temp(dir: &Path, name: &str) -> std::io::Result<(PathBuf, File)> {
    let pid = std::process::id();
    let mut attempt = 0u32;
    loop {
        let tmp = dir.join(format!(".{name}.shake-tmp-{pid}-{attempt}"));
        let mut registry = signals::guard();
        match File::create_new(&tmp) {
            Ok(f) => {
                registry.push(Cleanup::File(tmp.clone()));
                return Ok((tmp, f));
            }
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists && attempt < 100 => {
                attempt += 1;
            }
            Err(e) => return Err(e),
        }
    }
}

/// Gives `f` the owner and group of `m` where the process may (root, or
/// the same owner); silently keeps its own otherwise.
fn keep_owner(f: &File, m: &fs::Metadata) {
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        let _ = std::os::unix::fs::fchown(f, Some(m.uid()), Some(m.gid()));
    }
    #[cfg(not(unix))]
    let _ = (f, m);
}
