//! Output files: exact CSV formatting, the CSV tables, file names, and the
//! staged, all-or-nothing output directory with its manifest.

pub mod csv;
mod fault;
pub mod format;
mod manifest;
pub mod names;
pub mod ride_csv;
pub mod single_file;
mod staging;
pub mod study_csv;

pub use staging::{remove_shake_dir, OutputDir};

/// Text of a human-readable summary (`run.txt`, `compare.txt`,
/// `modes.txt`): `header` lines (control characters escaped, so each stays
/// one line), then the result's files. Never read back by shake: what a
/// run may replace is decided by the JSON manifest only.
pub fn summary(header: &[String], files: &[String], own_name: &str) -> String {
    let mut s = String::new();
    for line in header {
        s.push_str(&crate::error::printable(line));
        s.push('\n');
    }
    s.push_str("files:\n");
    for f in files.iter().map(String::as_str).chain([own_name]) {
        s.push_str("  ");
        s.push_str(f);
        s.push('\n');
    }
    s
}
