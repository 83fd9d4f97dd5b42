//! Helpers shared by the end-to-end tests: run the built `shake-cli` binary
//! in a temporary directory and read the CSV files it writes.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The result of one run of the binary.
pub struct Run {
    pub code: i32,
    pub stdout: String,
    pub stderr: String,
}

impl Run {
    fn from(o: Output) -> Self {
        Self {
            code: o.status.code().expect("not killed by a signal"),
            stdout: String::from_utf8(o.stdout).expect("utf-8 stdout"),
            stderr: String::from_utf8(o.stderr).expect("utf-8 stderr"),
        }
    }
}

/// Runs `shake-cli args...` with working directory `dir`.
pub fn shake(dir: &Path, args: &[&str]) -> Run {
    let o = Command::new(env!("CARGO_BIN_EXE_shake-cli"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("shake-cli runs");
    Run::from(o)
}

/// A fresh temporary directory.
pub fn tmp() -> tempfile::TempDir {
    tempfile::tempdir().expect("temporary directory")
}

/// Names of the entries of `dir`, sorted (hidden ones too).
pub fn entries(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .expect("readable directory")
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// Each of `cases` (arguments, a text its message must hold) exits with
/// code 2, bad input.
pub fn assert_bad_input(dir: &Path, cases: &[(Vec<&str>, &str)]) {
    for (args, needle) in cases {
        let r = shake(dir, args);
        assert_eq!(r.code, 2, "{args:?}: {}", r.stderr);
        assert!(r.stderr.contains(needle), "{args:?}: {}", r.stderr);
    }
}

/// A CSV file: its header and rows (the files these tests read have no
/// quoted fields).
pub struct Csv {
    pub header: String,
    pub rows: Vec<Vec<String>>,
}

impl Csv {
    pub fn read(path: &Path) -> Self {
        let text = std::fs::read_to_string(path)
            .unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
        let mut lines = text.lines();
        let header = lines.next().expect("a header line").to_string();
        let rows = lines
            .map(|l| l.split(',').map(String::from).collect())
            .collect();
        Self { header, rows }
    }

    /// Index of column `name`.
    pub fn col(&self, name: &str) -> usize {
        self.header
            .split(',')
            .position(|c| c == name)
            .unwrap_or_else(|| panic!("no column {name} in {}", self.header))
    }

    /// The row whose columns `keys` have the given values.
    pub fn row(&self, keys: &[(&str, &str)]) -> &Vec<String> {
        let idx: Vec<(usize, &str)> = keys.iter().map(|(k, v)| (self.col(k), *v)).collect();
        let mut found = self
            .rows
            .iter()
            .filter(|r| idx.iter().all(|(i, v)| r[*i] == *v));
        let row = found.next().unwrap_or_else(|| panic!("no row {keys:?}"));
        assert!(found.next().is_none(), "more than one row {keys:?}");
        row
    }

    /// Column `name` of `row` as a number.
    pub fn num(&self, row: &[String], name: &str) -> f64 {
        let s = &row[self.col(name)];
        s.parse()
            .unwrap_or_else(|_| panic!("{name} = {s:?} is not a number"))
    }
}

/// A built-in model's YAML, with `from` replaced by `to` (which must occur).
pub fn edited_example(name: &str, from: &str, to: &str) -> String {
    let yaml = shake_core::example_yaml(name).expect("built-in model");
    assert!(yaml.contains(from), "{from:?} not in {name}");
    yaml.replacen(from, to, 1)
}

/// Writes `text` to `dir/name` and returns the path.
pub fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).expect("writable temporary directory");
    p
}

/// A valid-looking SVG document with at least one `<text>` element.
pub fn assert_svg(path: &Path) {
    let s = std::fs::read_to_string(path)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
    assert!(
        s.starts_with("<svg"),
        "{} does not start with <svg",
        path.display()
    );
    assert!(s.contains("xmlns=\"http://www.w3.org/2000/svg\""));
    assert!(
        s.trim_end().ends_with("</svg>"),
        "{} is not closed",
        path.display()
    );
    assert!(s.contains("<text"), "{} has no text", path.display());
    assert!(
        s.contains("<polyline") || s.contains("<path"),
        "{} has no lines",
        path.display()
    );
}

/// sedan-hem without its body and wheels: the powertrain on its mounts on
/// rigid ground.
pub fn powertrain_only_yaml() -> String {
    let s = shake_core::example_yaml("sedan-hem").unwrap();
    let (a, b) = (s.find("\nbody:").unwrap(), s.find("\npowertrain:").unwrap());
    let s = format!("{}{}", &s[..a], &s[b..]);
    s[..s.find("\nwheels:").unwrap()].to_string() + "\n"
}
