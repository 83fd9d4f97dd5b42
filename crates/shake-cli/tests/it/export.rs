//! `shake-cli export --nastran`: one CBUSH per mount and link, a PBUSHT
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
