//! Output files: exact CSV formatting, the CSV tables, and the staged,
//! all-or-nothing output directory.

pub mod csv;
pub mod format;
mod staging;

pub use staging::{OutputDir, FILES_HEADING};

/// Text of a manifest (`run.txt`, `compare.txt`): `header` lines, then the
/// written files, one per indented line under [`FILES_HEADING`]. The
/// manifest's own name is listed too.
pub fn manifest(header: &[String], files: &[String], own_name: &str) -> String {
    let mut s = String::new();
    for line in header {
        s.push_str(line);
        s.push('\n');
    }
    s.push_str(FILES_HEADING);
    s.push('\n');
    for f in files.iter().map(String::as_str).chain([own_name]) {
        s.push_str("  ");
        s.push_str(f);
        s.push('\n');
    }
    s
}
