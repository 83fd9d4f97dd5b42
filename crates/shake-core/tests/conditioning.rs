//! Numbers beyond double precision are named as such: a model whose
//! dynamic stiffness overflows (a body mass of 1e308 kg) is an overflow
//! error, one whose entries span more than f64 can resolve (a mount
//! stiffness of 1e200 N/m, mounts 1e8 m away) is an ill-conditioning error,
//! each with the frequency and no 300-digit number; neither is blamed on a
//! free body, and the singular message stays for a truly free part.

mod common;

use shake_core::{Error, Model, SolveError, SweepOptions};

fn solve_error(model: &Model, f: &[f64]) -> SolveError {
    match model.solver().sweep(f, SweepOptions::default()) {
        Err(Error::Solve(e)) => e,
        other => panic!("expected a solve error, got {other:?}"),
    }
}

fn assert_readable(e: &SolveError) {
    let m = e.to_string();
    assert!(!m.contains("no stiffness path"), "{m}");
    assert!(
        !m.chars()
            .collect::<Vec<_>>()
            .windows(20)
            .any(|w| w.iter().all(|c| c.is_ascii_digit())),
        "a long number in: {m}"
    );
}

#[test]
fn a_body_mass_of_1e308_overflows() {
    let model =
        Model::from_yaml_str(&common::hem_text_with("mass: 1150.0", "mass: 1.0e308")).unwrap();
    let e = solve_error(&model, &[1.0, 10.0]);
    assert_eq!(e, SolveError::Overflow { frequency_hz: 1.0 });
    assert!(
        e.to_string().contains("overflows double precision at 1 Hz"),
        "{e}"
    );
    assert_readable(&e);
}

#[test]
fn a_stiffness_of_1e200_is_ill_conditioned() {
    let model = Model::from_yaml_str(&common::hem_text_with(
        "stiffness: [60.0e3, 30.0e3, 40.0e3]",
        "stiffness: [60.0e3, 30.0e3, 1.0e200]",
    ))
    .unwrap();
    let e = solve_error(&model, &[2.0, 10.0]);
    let SolveError::IllConditioned {
        frequency_hz,
        spread,
    } = e
    else {
        panic!("{e:?}")
    };
    assert_eq!(frequency_hz, 2.0);
    assert!(spread > 1e150, "{spread:e}");
    assert!(e.to_string().contains("ill-conditioned"), "{e}");
    assert_readable(&e);
}

#[test]
fn mounts_1e8_m_away_are_ill_conditioned() {
    let mut text = shake_core::example_yaml("sedan-hem").unwrap().to_string();
    for (from, to) in [
        ("[-0.05, 0.45, 0.75]", "[1.0e8, 0.45, 0.75]"),
        ("[-0.05, -0.40, 0.70]", "[1.0e8, -0.40, 0.70]"),
        ("[-0.35, 0.0, 0.40]", "[1.0e8, 0.0, 0.40]"),
        ("[0.30, 0.0, 0.35]", "[1.0e8, 0.0, 0.35]"),
    ] {
        assert_eq!(text.matches(from).count(), 1, "{from}");
        text = text.replacen(from, to, 1);
    }
    let model = Model::from_yaml_str(&text).unwrap();
    let e = solve_error(&model, &[5.0]);
    assert!(matches!(e, SolveError::IllConditioned { .. }), "{e:?}");
    assert_readable(&e);
}
