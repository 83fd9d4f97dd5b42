//! The machine-readable manifest of an output directory, `.shake-output.json`:
//! which command wrote the directory and the files it holds.
//!
//! It is written by `serde_json` (every string escaped) and read strictly:
//! exactly the keys `format`, `command` and `files`, the one known format,
//! and only names that shake can produce ([`super::names::is_shake_file`]).
//! Anything else makes the directory "not a shake output", which shake
//! refuses to replace. No text from a model (names, paths) is ever parsed
//! back, so model data cannot forge a list of files to delete.

use super::names::is_shake_file;
use serde_json::{json, Value};
use std::fs::File;
use std::io::Read;
use std::path::Path;

/// File name of the manifest.
pub const MANIFEST_FILE: &str = ".shake-output.json";

/// The format tag.
const FORMAT: &str = "shake-output/1";

/// The commands that write an output directory: the one list a manifest's
/// `command` is checked against (and [`super::OutputDir::create`] asserts).
pub const COMMANDS: [&str; 10] = [
    "run",
    "compare",
    "modes",
    "fit-mount",
    "ride",
    "idle",
    "study",
    "static",
    "export",
    "paths",
];

/// A manifest larger than this is not one of ours.
const MAX_BYTES: u64 = 1 << 20;

/// The manifest's text for `command` (one of [`COMMANDS`]) and `files`.
pub fn text(command: &str, files: &[String]) -> String {
    let doc = json!({ "format": FORMAT, "command": command, "files": files });
    let mut s = serde_json::to_string_pretty(&doc).expect("JSON values always serialise");
    s.push('\n');
    s
}

/// Parses a manifest strictly; the files it lists, or why it is not ours.
pub fn parse(text: &str) -> Result<Vec<String>, String> {
    let v: Value = serde_json::from_str(text).map_err(|e| format!("not valid JSON: {e}"))?;
    let Value::Object(map) = v else {
        return Err("not a JSON object".into());
    };
    let mut keys: Vec<&str> = map.keys().map(String::as_str).collect();
    keys.sort_unstable();
    if keys != ["command", "files", "format"] {
        return Err("unexpected keys".into());
    }
    if map["format"] != FORMAT {
        return Err("unknown format".into());
    }
    if !map["command"]
        .as_str()
        .is_some_and(|c| COMMANDS.contains(&c))
    {
        return Err("unknown command".into());
    }
    let Value::Array(list) = &map["files"] else {
        return Err("`files` is not a list".into());
    };
    let mut files = Vec::with_capacity(list.len());
    for f in list {
        match f.as_str() {
            Some(f) if is_shake_file(f) && !files.iter().any(|g| g == f) => {
                files.push(f.to_string())
            }
            _ => return Err("lists a file shake does not write".into()),
        }
    }
    Ok(files)
}

/// Reads the manifest in `dir`: `Ok(None)` if there is none.
pub fn read(dir: &Path) -> Result<Option<Vec<String>>, String> {
    let path = dir.join(MANIFEST_FILE);
    match std::fs::symlink_metadata(&path) {
        Err(_) => return Ok(None),
        Ok(m) if !m.is_file() => return Err("not a regular file".into()),
        Ok(_) => {}
    }
    let mut text = String::new();
    File::open(&path)
        .and_then(|f| f.take(MAX_BYTES + 1).read_to_string(&mut text))
        .map_err(|e| e.to_string())?;
    if text.len() as u64 > MAX_BYTES {
        return Err("too large".into());
    }
    parse(&text).map(Some)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip() {
        let files = vec!["frf.csv".to_string(), "seat_b+21.svg".to_string()];
        assert_eq!(parse(&text("run", &files)).unwrap(), files);
    }

    #[test]
    fn strict() {
        for bad in [
            "",
            "[]",
            r#"{"format":"shake-output/1","command":"run","files":["precious.dat"]}"#,
            r#"{"format":"shake-output/1","command":"run","files":["../frf.csv"]}"#,
            r#"{"format":"shake-output/2","command":"run","files":[]}"#,
            r#"{"format":"shake-output/1","command":"rm","files":[]}"#,
            r#"{"format":"shake-output/1","command":"run","files":[],"x":1}"#,
            r#"{"format":"shake-output/1","command":"run","files":["frf.csv","frf.csv"]}"#,
            r#"{"format":"shake-output/1","command":"run","files":[1]}"#,
        ] {
            assert!(parse(bad).is_err(), "{bad}");
        }
    }
}
