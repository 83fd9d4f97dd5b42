//! All-or-nothing output: files are written into a hidden staging directory
//! inside the output directory, flushed to disk, then renamed into place
//! (a rename within one directory tree on one file system is atomic, so a
//! reader never sees a half-written file). If anything fails before
//! [`OutputDir::commit`], the staging directory is removed, and so is the
//! output directory itself when this run created it.
//!
//! Each command keeps a manifest (e.g. `run.txt`) that lists the files it
//! wrote; on commit, files listed by the previous manifest of the same
//! command but not written this time (e.g. `mount_stiffness.csv` after
//! switching to a rubber-only model) are removed, so a directory never mixes
//! results of two runs.

use crate::error::{CliError, Result};
use std::fs::{self, File};
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};

/// The heading in a manifest after which the written files are listed.
pub const FILES_HEADING: &str = "files:";

/// An output directory being written.
pub struct OutputDir {
    dir: PathBuf,
    /// Directories this run created, deepest first (removed again on failure).
    created: Vec<PathBuf>,
    staging: Option<tempfile::TempDir>,
    files: Vec<String>,
    committed: bool,
}

impl OutputDir {
    /// Creates `dir` if needed and a staging directory inside it.
    pub fn create(dir: &Path) -> Result<Self> {
        let mut created = Vec::new();
        let mut p = Some(dir);
        while let Some(d) = p {
            if d.as_os_str().is_empty() || d.exists() {
                break;
            }
            created.push(d.to_path_buf());
            p = d.parent();
        }
        let mut out = Self {
            dir: dir.to_path_buf(),
            created,
            staging: None,
            files: Vec::new(),
            committed: false,
        };
        fs::create_dir_all(dir)
            .map_err(|e| CliError::io("cannot create output directory", dir, e))?;
        let staging = tempfile::Builder::new()
            .prefix(".shake-staging-")
            .tempdir_in(dir)
            .map_err(|e| CliError::io("cannot create a staging directory in", dir, e))?;
        out.staging = Some(staging);
        Ok(out)
    }

    /// The final directory.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    fn staging_path(&self, name: &str) -> PathBuf {
        match &self.staging {
            Some(s) => s.path().join(name),
            None => self.dir.join(name),
        }
    }

    /// Writes file `name` (a plain file name) through `write`, buffered, and
    /// flushes it to disk.
    pub fn write(
        &mut self,
        name: &str,
        write: impl FnOnce(&mut dyn Write) -> io::Result<()>,
    ) -> Result<()> {
        debug_assert!(!name.contains(['/', '\\']) && !name.starts_with('.'));
        let path = self.staging_path(name);
        let final_path = self.dir.join(name);
        let fail = |e| CliError::io("cannot write", &final_path, e);
        let file = File::create(&path).map_err(fail)?;
        let mut w = BufWriter::with_capacity(1 << 16, file);
        write(&mut w).map_err(fail)?;
        let file = w.into_inner().map_err(|e| fail(e.into_error()))?;
        file.sync_all().map_err(fail)?;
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

    /// Renames every staged file into place, removes the stale files listed
    /// by the previous `manifest` and returns the final paths.
    ///
    /// The manifest itself must have been written (it is renamed last).
    pub fn commit(mut self, manifest: &str) -> Result<Vec<PathBuf>> {
        let stale: Vec<String> = previous_files(&self.dir.join(manifest))
            .into_iter()
            .filter(|f| !self.files.contains(f))
            .collect();
        // The manifest last, so it never lists a file that is not in place.
        let mut order: Vec<&String> = self.files.iter().filter(|f| *f != manifest).collect();
        order.extend(self.files.iter().filter(|f| *f == manifest));
        let mut done = Vec::new();
        for name in order {
            let (from, to) = (self.staging_path(name), self.dir.join(name));
            fs::rename(&from, &to).map_err(|e| CliError::io("cannot move into place", &to, e))?;
            done.push(to);
        }
        self.committed = true;
        for name in stale {
            let p = self.dir.join(&name);
            if p.is_file() {
                // Best effort: a stale file that cannot be removed is not an error.
                let _ = fs::remove_file(p);
            }
        }
        if let Some(s) = self.staging.take() {
            s.close()
                .map_err(|e| CliError::io("cannot remove staging directory in", &self.dir, e))?;
        }
        Ok(done)
    }
}

impl Drop for OutputDir {
    fn drop(&mut self) {
        // Remove the staging directory first, then the directories we created
        // (remove_dir only removes empty ones, so nothing else is touched).
        drop(self.staging.take());
        if !self.committed {
            for d in &self.created {
                let _ = fs::remove_dir(d);
            }
        }
    }
}

/// The files listed by a manifest: the indented lines after [`FILES_HEADING`].
fn previous_files(manifest: &Path) -> Vec<String> {
    let Ok(text) = fs::read_to_string(manifest) else {
        return Vec::new();
    };
    text.lines()
        .skip_while(|l| l.trim() != FILES_HEADING)
        .skip(1)
        .take_while(|l| l.starts_with("  "))
        .map(|l| l.trim().to_string())
        // Only plain file names that this tool could have written.
        .filter(|f| !f.is_empty() && !f.starts_with('.') && !f.contains(['/', '\\']))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn entries(d: &Path) -> Vec<String> {
        let mut v: Vec<String> = fs::read_dir(d)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    #[test]
    fn commit_moves_files_into_place() {
        let t = tempfile::tempdir().unwrap();
        let dir = t.path().join("a/b");
        let mut out = OutputDir::create(&dir).unwrap();
        out.write_bytes("x.csv", b"1\n").unwrap();
        // Nothing visible before commit but the staging directory.
        assert_eq!(entries(&dir).len(), 1);
        assert!(entries(&dir)[0].starts_with(".shake-staging-"));
        out.write_bytes("m.txt", b"files:\n  x.csv\n  m.txt\n")
            .unwrap();
        out.commit("m.txt").unwrap();
        assert_eq!(entries(&dir), ["m.txt", "x.csv"]);
        assert_eq!(fs::read_to_string(dir.join("x.csv")).unwrap(), "1\n");
    }

    #[test]
    fn failure_leaves_nothing() {
        let t = tempfile::tempdir().unwrap();
        let dir = t.path().join("a/b");
        {
            let mut out = OutputDir::create(&dir).unwrap();
            out.write_bytes("x.csv", b"1\n").unwrap();
            let e = out.write("y.csv", |_| Err(io::Error::other("disk full")));
            assert!(e.unwrap_err().to_string().contains("disk full"));
        }
        assert!(!t.path().join("a").exists());
        assert!(entries(t.path()).is_empty());
    }

    #[test]
    fn failure_keeps_an_existing_directory_and_its_files() {
        let t = tempfile::tempdir().unwrap();
        fs::write(t.path().join("keep.txt"), "k").unwrap();
        {
            let mut out = OutputDir::create(t.path()).unwrap();
            out.write_bytes("x.csv", b"1\n").unwrap();
        }
        assert_eq!(entries(t.path()), ["keep.txt"]);
    }

    #[test]
    fn stale_files_of_the_previous_run_are_removed() {
        let t = tempfile::tempdir().unwrap();
        let d = t.path();
        fs::write(d.join("old.csv"), "o").unwrap();
        fs::write(d.join("mine.txt"), "m").unwrap();
        fs::write(d.join("run.txt"), "x\nfiles:\n  old.csv\n  run.txt\n").unwrap();
        let mut out = OutputDir::create(d).unwrap();
        out.write_bytes("new.csv", b"n").unwrap();
        out.write_bytes("run.txt", b"files:\n  new.csv\n  run.txt\n")
            .unwrap();
        out.commit("run.txt").unwrap();
        assert_eq!(entries(d), ["mine.txt", "new.csv", "run.txt"]);
    }
}
