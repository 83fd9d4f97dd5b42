//! `shake-cli export --nastran` and `--adams`: one CBUSH per mount and link, a PBUSHT
//! only where the stiffness depends on frequency, the single-file rule
//! (standard output, atomic replacement, refusals that leave the file as
//! it was); pyNastran reads the deck back in the Python tests
//! (tests/test_exchange_nastran.py).

use crate::common::*;

fn cards(deck: &str, name: &str) -> usize {
    deck.lines()
        .filter(|l| l.starts_with(&format!("{name}*")))
        .count()
}

#[test]
fn a_deck_has_one_cbush_per_mount_and_tables_where_stiffness_depends_on_frequency() {
    let t = tmp();
    let r = shake(
        t.path(),
        &[
            "export",
            "example:sedan-hem",
            "--nastran",
            "m.bdf",
            "--freq",
            "1:50:1",
        ],
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(
        r.stdout.contains("wrote m.bdf: 4 CBUSH elements"),
        "{}",
        r.stdout
    );
    let deck = std::fs::read_to_string(t.path().join("m.bdf")).unwrap();
    assert!(deck.is_ascii());
    assert!(
        deck.lines().all(|l| l.len() <= 80),
        "a line beyond column 80"
    );
    assert_eq!(cards(&deck, "CBUSH"), 4);
    assert_eq!(cards(&deck, "GRID"), 8);
    assert_eq!(cards(&deck, "CORD2R"), 4);
    assert_eq!(cards(&deck, "PBUSH"), 4);
    // only the hydraulic mount's axial direction depends on frequency
    assert_eq!(cards(&deck, "PBUSHT"), 1);
    assert_eq!(cards(&deck, "TABLED1"), 2);
    assert_eq!(deck.matches("ENDT").count(), 2);

    // every direction of the hysteretic variant has a loss factor
    let out = shake(
        t.path(),
        &["export", "example:sedan-hem-hysteretic", "--nastran", "-"],
    );
    assert_eq!(out.code, 0, "{}", out.stderr);
    assert_eq!(cards(&out.stdout, "PBUSHT"), 4);
    assert_eq!(cards(&out.stdout, "TABLED1"), 2 * 3 * 4);
}

#[test]
fn standard_output_is_the_file_and_a_refusal_leaves_the_file_as_it_was() {
    let t = tmp();
    let args = ["export", "example:sedan-rubber", "--nastran"];
    let stdout = shake(t.path(), &[&args[..], &["-"]].concat());
    assert_eq!(stdout.code, 0, "{}", stdout.stderr);
    let file = shake(t.path(), &[&args[..], &["m.bdf"]].concat());
    assert_eq!(file.code, 0, "{}", file.stderr);
    assert_eq!(
        std::fs::read_to_string(t.path().join("m.bdf")).unwrap(),
        stdout.stdout
    );
    std::fs::create_dir(t.path().join("dir")).unwrap();
    assert_bad_input(
        t.path(),
        &[
            (
                vec![
                    "export",
                    "example:sedan-hem",
                    "--nastran",
                    "m.bdf",
                    "--freq",
                    "0:5:1",
                ],
                "table frequencies are finite and > 0 Hz",
            ),
            (
                vec![
                    "export",
                    "example:sedan-hem",
                    "--nastran",
                    "m.bdf",
                    "--id-offset",
                    "99999999",
                ],
                "the largest a Nastran field holds",
            ),
            (
                vec!["export", "example:sedan-hem", "--nastran", "dir"],
                "--nastran dir",
            ),
            (vec!["export", "example:nope", "--nastran", "m.bdf"], "nope"),
        ],
    );
    assert_eq!(
        std::fs::read_to_string(t.path().join("m.bdf")).unwrap(),
        stdout.stdout
    );
    assert_eq!(entries(t.path()), ["dir", "m.bdf"]);
}

/// `--adams DIR`: one property file per element, named after it, and
/// bushings.csv, in an output directory that a second export replaces whole
/// and that a foreign directory is never; tests/test_exchange_adams.py
/// reads the files back.
#[test]
fn adams_writes_one_bushing_file_per_element_into_an_output_directory() {
    let t = tmp();
    let r = shake(
        t.path(),
        &[
            "export",
            "example:sedan-hem",
            "--adams",
            "b",
            "--at-hz",
            "25",
        ],
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(r.stdout.contains("wrote 6 files to b"), "{}", r.stdout);
    let files = [
        ".shake-output.json",
        "bushings.csv",
        "export.txt",
        "mount_front.bus",
        "mount_left.bus",
        "mount_rear.bus",
        "mount_right.bus",
    ];
    assert_eq!(entries(&t.path().join("b")), files);
    let right = std::fs::read_to_string(t.path().join("b/mount_right.bus")).unwrap();
    assert!(right.contains("[X_FORCE]") && right.contains("LENGTH  =  'meter'"));
    assert!(right.contains("linear at f = 25 Hz"), "{right}");
    // Static rates without --at-hz, replacing the previous result whole.
    let r = shake(t.path(), &["export", "example:sedan-hem", "--adams", "b"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let again = std::fs::read_to_string(t.path().join("b/mount_right.bus")).unwrap();
    assert!(
        again.contains("static rates and viscous damping"),
        "{again}"
    );
    assert_eq!(entries(&t.path().join("b")), files);
    // Both exports at once.
    let r = shake(
        t.path(),
        &[
            "export",
            "example:sedan-hem",
            "--adams",
            "b",
            "--nastran",
            "m.bdf",
        ],
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(t.path().join("m.bdf").is_file());
    // With the deck on standard output, standard output is the deck alone.
    let r = shake(
        t.path(),
        &[
            "export",
            "example:sedan-hem",
            "--adams",
            "b",
            "--nastran",
            "-",
        ],
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert_eq!(
        r.stdout,
        std::fs::read_to_string(t.path().join("m.bdf")).unwrap()
    );
    // A foreign directory is left alone (exit 1), and bad arguments are
    // refused before anything is written (exit 2).
    std::fs::create_dir(t.path().join("mine")).unwrap();
    std::fs::write(t.path().join("mine/notes.txt"), "mine").unwrap();
    let r = shake(
        t.path(),
        &["export", "example:sedan-hem", "--adams", "mine"],
    );
    assert_eq!(r.code, 1, "{}", r.stderr);
    assert_eq!(entries(&t.path().join("mine")), ["notes.txt"]);
    for (args, needle) in [
        (vec!["export", "example:sedan-hem"], "--nastran"),
        (
            vec![
                "export",
                "example:sedan-hem",
                "--nastran",
                "x.bdf",
                "--at-hz",
                "5",
            ],
            "--adams",
        ),
        (
            vec![
                "export",
                "example:sedan-hem",
                "--adams",
                "c",
                "--at-hz",
                "0",
            ],
            "at_hz",
        ),
    ] {
        let r = shake(t.path(), &args);
        assert_eq!(r.code, 2, "{args:?}: {}", r.stderr);
        assert!(r.stderr.contains(needle), "{args:?}: {}", r.stderr);
    }
    assert_eq!(entries(t.path()), ["b", "m.bdf", "mine"]);
}
