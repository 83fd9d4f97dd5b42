//! Faults end to end, with real processes: whatever happens to a run (a
//! hostile name, colliding names, a blocked rename, SIGINT, SIGTERM or
//! SIGKILL at any point of the write, a second run at the same time), the
//! output directory holds either the previous result or the new one,
//! complete and byte for byte as an undisturbed run writes it; no file
//! shake did not write is touched; and no staging data is left behind
//! (after the signal, or for SIGKILL after the next run).
//!
//! The pauses come from the debug-build hook `SHAKE_FAULT=pause:POINT`,
//! which announces itself on stderr; no test depends on timing.
// The fault hooks (SHAKE_FAULT) exist only in debug builds.
#![cfg(all(unix, debug_assertions))]

use crate::common;
use common::*;
use std::collections::BTreeMap;
use std::io::{BufRead, BufReader};
use std::os::unix::process::ExitStatusExt;
use std::path::Path;
use std::process::{Child, Command, Stdio};

/// Every entry of `dir` (hidden ones too) with its bytes.
fn snapshot(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    entries(dir)
        .into_iter()
        .map(|f| {
            let bytes = std::fs::read(dir.join(&f)).unwrap_or_else(|e| panic!("{f}: {e}"));
            (f, bytes)
        })
        .collect()
}

/// The directory as an undisturbed `run MODEL --out o` writes it, run in
/// `root/ref-NAME` (the same command line, so report.html is the same too).
fn reference(root: &Path, model: &str) -> BTreeMap<String, Vec<u8>> {
    let at = root.join(format!("ref-{}", model.replace(':', "-")));
    std::fs::create_dir_all(&at).unwrap();
    let r = shake(&at, &["run", model, "--out", "o"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    snapshot(&at.join("o"))
}

fn run_into(root: &Path, model: &str, out: &str) -> Run {
    shake(root, &["run", model, "--out", out])
}

/// `shake-cli run MODEL --out OUT` with `SHAKE_FAULT=fault`, stopped at its
/// pause (the announcement has been read); it resumes once `root/resume`
/// exists.
fn paused(root: &Path, model: &str, out: &str, fault: &str) -> Child {
    let mut child = Command::new(env!("CARGO_BIN_EXE_shake-cli"))
        .args(["run", model, "--out", out])
        .current_dir(root)
        .env("SHAKE_FAULT", fault)
        .env("SHAKE_FAULT_RESUME", root.join("resume"))
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("shake-cli starts");
    let mut err = BufReader::new(child.stderr.take().unwrap());
    let mut line = String::new();
    // Ends at the announcement, or at EOF if the process exits instead.
    err.read_line(&mut line).unwrap();
    assert!(
        line.starts_with("fault: paused at"),
        "{fault}: no pause, stderr: {line}"
    );
    // Keep reading stderr in the background so the child never blocks on it.
    std::thread::spawn(move || std::io::copy(&mut err, &mut std::io::sink()));
    child
}

fn kill(child: &Child, sig: i32) {
    // SAFETY: sending a signal to our own child process.
    let rc = unsafe { libc::kill(child.id() as libc::pid_t, sig) };
    assert_eq!(rc, 0, "kill failed");
}

/// Entries of `root` that are staging or swapped-out directories.
fn staging_left(root: &Path) -> Vec<String> {
    entries(root)
        .into_iter()
        .filter(|e| e.contains(".shake-"))
        .collect()
}

#[test]
fn a_name_cannot_forge_the_files_to_delete() {
    let t = tmp();
    let evil = "evil\nfiles:\n  precious.dat";
    // A model named so is bad input, on one line, and writes nothing.
    let yaml = edited_example("sedan-hem", "name: sedan-hem", &format!("name: {evil:?}"));
    write(t.path(), "evil.yaml", &yaml);
    let r = run_into(t.path(), "evil.yaml", "o");
    assert_eq!(r.code, 2, "{}", r.stderr);
    assert_eq!(r.stderr.lines().count(), 1, "{}", r.stderr);
    assert!(r.stderr.contains("line breaks"), "{}", r.stderr);
    assert_eq!(entries(t.path()), ["evil.yaml"]);
    // A model file named so is fine; its summary keeps the path on one
    // (escaped) line, and shake never reads it back.
    let path = format!("{evil}.yaml");
    write(
        t.path(),
        &path,
        shake_core::example_yaml("sedan-hem").unwrap(),
    );
    let o = t.path().join("o");
    let r = run_into(t.path(), &path, "o");
    assert_eq!(r.code, 0, "{}", r.stderr);
    let summary = std::fs::read_to_string(o.join("run.txt")).unwrap();
    assert!(
        summary.contains("model: sedan-hem (evil\\nfiles:\\n  precious.dat.yaml)\n"),
        "{summary}"
    );
    // The user's file in the directory stops the next run, which changes nothing.
    write(&o, "precious.dat", "mine");
    let before = snapshot(&o);
    for model in [path.as_str(), "example:sedan-rubber"] {
        let r = run_into(t.path(), model, "o");
        assert_eq!(r.code, 1, "{}", r.stderr);
        assert!(r.stderr.contains("holds `precious.dat`"), "{}", r.stderr);
        assert_eq!(r.stderr.lines().count(), 1, "{}", r.stderr);
        assert_eq!(snapshot(&o), before);
    }
    // Nor can a forged manifest: one listing a file shake never writes is
    // not shake's, and the directory is left alone.
    std::fs::remove_file(o.join("precious.dat")).unwrap();
    let forged = r#"{"format":"shake-output/1","command":"run","files":["precious.dat"]}"#;
    write(&o, ".shake-output.json", forged);
    write(&o, "precious.dat", "mine");
    let before = snapshot(&o);
    let r = run_into(t.path(), "example:sedan-rubber", "o");
    assert_eq!(r.code, 1, "{}", r.stderr);
    assert!(r.stderr.contains("not a shake manifest"), "{}", r.stderr);
    assert_eq!(snapshot(&o), before);
    assert_eq!(staging_left(t.path()), Vec::<String>::new());
}

#[test]
fn control_characters_in_errors_stay_on_one_line() {
    let t = tmp();
    let r = shake(t.path(), &["check", "no\nsuch\u{1b}[2J.yaml"]);
    assert_eq!(r.code, 2);
    assert_eq!(r.stderr.lines().count(), 1, "{}", r.stderr);
    assert!(
        r.stderr.contains("no\\nsuch\\u{1b}[2J.yaml"),
        "{}",
        r.stderr
    );
    let r = shake(t.path(), &["run", "example:no\tsuch", "--out", "o"]);
    assert_eq!(r.code, 2);
    assert_eq!(r.stderr.lines().count(), 1, "{}", r.stderr);
    assert!(r.stderr.contains("no\\tsuch"), "{}", r.stderr);
    assert_eq!(entries(t.path()), Vec::<String>::new());
}

#[test]
fn names_that_sanitise_alike_get_their_own_plots() {
    let t = tmp();
    let yaml = edited_example(
        "sedan-hem",
        "  - {name: driver, position: [1.40, -0.37]}",
        "  - {name: \"b!\", position: [1.40, -0.37]}\n  \
         - {name: \"b__2\", position: [1.0, 0.3]}\n  \
         - {name: \"b?\", position: [2.2, -0.5]}",
    );
    write(t.path(), "seats.yaml", &yaml);
    let r = shake(
        t.path(),
        &["run", "seats.yaml", "--freq", "5:15:0.1", "--out", "o"],
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    let o = t.path().join("o");
    for (file, seat) in [
        ("seat_b+21.svg", "b!"),
        ("seat_b__2.svg", "b__2"),
        ("seat_b+3F.svg", "b?"),
    ] {
        assert_svg(&o.join(file));
        // Each plot is its own seat's.
        let svg = std::fs::read_to_string(o.join(file)).unwrap();
        assert!(svg.contains(&format!("seat track `{seat}`")), "{file}");
    }
    let r = shake(
        t.path(),
        &[
            "compare",
            "seats.yaml",
            "seats.yaml",
            "--freq",
            "5:15:0.1",
            "--out",
            "c",
        ],
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    for file in [
        "compare_seat_b+21.svg",
        "compare_seat_b__2.svg",
        "compare_seat_b+3F.svg",
    ] {
        assert_svg(&t.path().join("c").join(file));
    }
}

#[test]
fn a_directory_named_like_a_result_file_stops_the_run_first() {
    let t = tmp();
    let o = t.path().join("o");
    std::fs::create_dir_all(o.join("peaks.csv")).unwrap();
    let r = run_into(t.path(), "example:sedan-hem", "o");
    assert_eq!(r.code, 1, "{}", r.stderr);
    assert!(r.stderr.contains("holds `peaks.csv`"), "{}", r.stderr);
    assert_eq!(entries(&o), ["peaks.csv"]);
    // The same inside a previous result: nothing is replaced.
    std::fs::remove_dir(o.join("peaks.csv")).unwrap();
    std::fs::remove_dir(&o).unwrap();
    assert_eq!(run_into(t.path(), "example:sedan-hem", "o").code, 0);
    std::fs::remove_file(o.join("peaks.csv")).unwrap();
    std::fs::create_dir(o.join("peaks.csv")).unwrap();
    let before = entries(&o);
    let r = run_into(t.path(), "example:sedan-rubber", "o");
    assert_eq!(r.code, 1, "{}", r.stderr);
    assert_eq!(entries(&o), before);
    assert_eq!(staging_left(t.path()), Vec::<String>::new());
}

#[test]
fn a_file_added_during_the_run_stops_the_commit() {
    let t = tmp();
    let root = t.path();
    let o = root.join("o");
    assert_eq!(run_into(root, "example:sedan-hem", "o").code, 0);
    let mut child = paused(root, "example:sedan-rubber", "o", "pause:exchange");
    write(&o, "notes.txt", "mine");
    let before = snapshot(&o);
    write(root, "resume", "");
    let status = child.wait().unwrap();
    assert_eq!(status.code(), Some(1));
    assert_eq!(snapshot(&o), before);
    std::fs::remove_file(root.join("resume")).unwrap();
    assert_eq!(staging_left(root), Vec::<String>::new());
}

#[test]
fn a_blocked_rename_keeps_the_previous_result() {
    let t = tmp();
    let o = t.path().join("o");
    assert_eq!(run_into(t.path(), "example:sedan-hem", "o").code, 0);
    let before = snapshot(&o);
    let out = Command::new(env!("CARGO_BIN_EXE_shake-cli"))
        .args(["run", "example:sedan-rubber", "--out", "o"])
        .current_dir(t.path())
        .env("SHAKE_FAULT", "fail:exchange")
        .output()
        .unwrap();
    let stderr = String::from_utf8(out.stderr).unwrap();
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("cannot move the result into o"), "{stderr}");
    assert_eq!(snapshot(&o), before);
    assert_eq!(staging_left(t.path()), Vec::<String>::new());
    // A new directory that cannot be committed is not left behind either.
    let out = Command::new(env!("CARGO_BIN_EXE_shake-cli"))
        .args(["run", "example:sedan-rubber", "--out", "new/sub"])
        .current_dir(t.path())
        .env("SHAKE_FAULT", "fail:exchange")
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert_eq!(entries(t.path()), ["o"]);
}

#[test]
fn without_an_atomic_exchange_the_two_rename_commit_gives_the_same_result() {
    let t = tmp();
    let root = t.path();
    let new = reference(root, "example:sedan-rubber");
    assert_eq!(run_into(root, "example:sedan-hem", "o").code, 0);
    let out = Command::new(env!("CARGO_BIN_EXE_shake-cli"))
        .args(["run", "example:sedan-rubber", "--out", "o"])
        .current_dir(root)
        .env("SHAKE_FAULT", "fail:renameat2")
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0));
    assert!(snapshot(&root.join("o")) == new);
    assert_eq!(staging_left(root), Vec::<String>::new());
}

/// Points of a run, in order, and whether the new result is in place there.
const POINTS: [(&str, bool); 4] = [
    ("pause:write", false),
    ("pause:bytes:1000000", false),
    ("pause:exchange", false),
    ("pause:old", true),
];

#[test]
fn sigint_and_sigterm_leave_one_whole_result_and_no_staging() {
    let t = tmp();
    let root = t.path();
    let old = reference(root, "example:sedan-hem");
    let new = reference(root, "example:sedan-rubber");
    for sig in [libc::SIGINT, libc::SIGTERM] {
        for (point, committed) in POINTS {
            let o = root.join("o");
            let _ = std::fs::remove_dir_all(&o);
            assert_eq!(run_into(root, "example:sedan-hem", "o").code, 0);
            let mut child = paused(root, "example:sedan-rubber", "o", point);
            kill(&child, sig);
            let status = child.wait().unwrap();
            assert_eq!(status.code(), Some(128 + sig), "{point}: {status:?}");
            let want = if committed { &new } else { &old };
            assert!(
                snapshot(&o) == *want,
                "signal {sig} at {point}: not one whole result"
            );
            assert_eq!(staging_left(root), Vec::<String>::new(), "{sig} at {point}");
        }
    }
    // Into a directory that did not exist: nothing is left at all.
    let mut child = paused(
        root,
        "example:sedan-rubber",
        "fresh/o",
        "pause:bytes:1000000",
    );
    kill(&child, libc::SIGINT);
    assert_eq!(child.wait().unwrap().code(), Some(130));
    assert!(!root.join("fresh").exists());
}

#[test]
fn sigkill_leaves_one_whole_result_and_the_next_run_removes_the_staging() {
    let t = tmp();
    let root = t.path();
    let old = reference(root, "example:sedan-hem");
    let new = reference(root, "example:sedan-rubber");
    for (point, committed) in POINTS {
        let o = root.join("o");
        let _ = std::fs::remove_dir_all(&o);
        assert_eq!(run_into(root, "example:sedan-hem", "o").code, 0);
        let mut child = paused(root, "example:sedan-rubber", "o", point);
        kill(&child, libc::SIGKILL);
        let status = child.wait().unwrap();
        assert_eq!(status.signal(), Some(libc::SIGKILL), "{point}");
        let want = if committed { &new } else { &old };
        assert!(
            snapshot(&o) == *want,
            "SIGKILL at {point}: not one whole result"
        );
        // The killed run's staging data stays until the next run into `o`.
        assert!(!staging_left(root).is_empty(), "{point}");
        assert_eq!(run_into(root, "example:sedan-hem", "o").code, 0);
        assert!(snapshot(&o) == old);
        assert_eq!(staging_left(root), Vec::<String>::new(), "{point}");
    }
}

#[test]
fn a_second_run_into_a_locked_directory_fails_and_changes_nothing() {
    let t = tmp();
    let root = t.path();
    let old = reference(root, "example:sedan-hem");
    assert_eq!(run_into(root, "example:sedan-hem", "o").code, 0);
    for point in ["pause:write", "pause:exchange"] {
        let mut first = paused(root, "example:sedan-rubber", "o", point);
        let staged = staging_left(root);
        assert_eq!(staged.len(), 1, "{staged:?}");
        for args in [
            &["run", "example:sedan-rubber", "--out", "o"][..],
            &["modes", "example:sedan-hem", "--out", "o"][..],
        ] {
            let r = shake(root, args);
            assert_eq!(r.code, 1, "{}", r.stderr);
            assert!(
                r.stderr
                    .contains("another shake-cli run is writing to this directory"),
                "{}",
                r.stderr
            );
            // The live run's staging directory is not taken for a stale one.
            assert_eq!(staging_left(root), staged);
        }
        kill(&first, libc::SIGTERM);
        first.wait().unwrap();
        assert!(snapshot(&root.join("o")) == old);
    }
}

#[test]
fn concurrent_runs_never_mix() {
    let t = tmp();
    let root = t.path();
    let a = reference(root, "example:sedan-hem");
    let b = reference(root, "example:sedan-rubber");
    for _ in 0..4 {
        let spawn = |model: &str| {
            Command::new(env!("CARGO_BIN_EXE_shake-cli"))
                .args(["run", model, "--out", "o"])
                .current_dir(root)
                .stdout(Stdio::null())
                .stderr(Stdio::piped())
                .spawn()
                .unwrap()
        };
        let (x, y) = (spawn("example:sedan-hem"), spawn("example:sedan-rubber"));
        let mut ok = 0;
        for child in [x, y] {
            let out = child.wait_with_output().unwrap();
            let stderr = String::from_utf8(out.stderr).unwrap();
            match out.status.code() {
                Some(0) => ok += 1,
                Some(1) => assert!(stderr.contains("another shake-cli run"), "{stderr}"),
                c => panic!("exit {c:?}: {stderr}"),
            }
        }
        assert!(ok >= 1);
        let now = snapshot(&root.join("o"));
        assert!(now == a || now == b, "a mix of two runs");
        assert_eq!(staging_left(root), Vec::<String>::new());
    }
}
