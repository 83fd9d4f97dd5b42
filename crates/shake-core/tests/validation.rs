//! Every validation rule of docs/model-file.md gives an error that names the
//! field by its path and, for text, its line: unknown and missing fields,
//! non-finite numbers, non-positive masses, inertias, areas, compliances and
//! tire stiffness, negative stiffness and damping, an inertia tensor that is
//! not positive definite, zero-length or non-orthogonal mount axes,
//! duplicate names, fewer than three wheels; also wrong array lengths and
//! text that is not YAML.

mod common;

use common::hem_text_with;
use shake_core::{Model, ModelError};

fn err(text: &str) -> ModelError {
    Model::from_yaml_str(text).expect_err("model must be rejected")
}

/// The 1-based line of the first occurrence of `needle` in sedan-hem.
fn line_of(needle: &str) -> usize {
    let text = shake_core::example_yaml("sedan-hem").unwrap();
    text.lines()
        .position(|l| l.contains(needle))
        .expect("needle in sedan-hem")
        + 1
}

#[track_caller]
fn check(from: &str, to: &str, path: &str, message: &str) {
    let e = err(&hem_text_with(from, to));
    assert_eq!(e.path, path, "{e}");
    assert!(
        e.message.contains(message),
        "message of {e} lacks `{message}`"
    );
    assert_eq!(e.line, Some(line_of(from)), "line of {e}");
    let shown = e.to_string();
    assert!(
        shown.contains(path) && shown.contains(&format!("line {}", line_of(from))),
        "{shown}"
    );
}

#[test]
fn unknown_field() {
    check(
        "track_damping: 1.47",
        "track_dampin: 1.47",
        "mounts[0].hydraulic.track_dampin",
        "unknown field",
    );
}

#[test]
fn missing_field() {
    let e = err(&hem_text_with("  roll_inertia: 420.0\n", ""));
    assert_eq!(e.path, "body.roll_inertia");
    assert!(e.message.contains("missing"), "{e}");
    assert!(e.line.is_some(), "{e}");
}

#[test]
fn non_finite_numbers() {
    check("mass: 1150.0", "mass: .nan", "body.mass", "finite");
    check(
        "pitch_inertia: 1650.0",
        "pitch_inertia: .inf",
        "body.pitch_inertia",
        "finite",
    );
    check(
        "cog: [-0.05, 0.05, 0.60]",
        "cog: [-0.05, .nan, 0.60]",
        "powertrain.cog[1]",
        "finite",
    );
}

#[test]
fn non_positive_masses_inertias_areas_compliances_and_tire_stiffness() {
    check("mass: 1150.0", "mass: 0.0", "body.mass", "must be > 0");
    check(
        "mass: 180.0",
        "mass: -180.0",
        "powertrain.mass",
        "must be > 0",
    );
    check(
        "roll_inertia: 420.0",
        "roll_inertia: 0",
        "body.roll_inertia",
        "must be > 0",
    );
    check(
        "ixx: 12.5",
        "ixx: -1",
        "powertrain.inertia.ixx",
        "must be > 0",
    );
    check(
        "piston_area: 5.0e-3",
        "piston_area: 0",
        "mounts[0].hydraulic.piston_area",
        "must be > 0",
    );
    check(
        "track_area: 1.5e-4",
        "track_area: -1.5e-4",
        "mounts[0].hydraulic.track_area",
        "must be > 0",
    );
    check(
        "track_mass: 0.0325",
        "track_mass: 0",
        "mounts[0].hydraulic.track_mass",
        "must be > 0",
    );
    check(
        "upper_compliance: 1.25e-10",
        "upper_compliance: 0",
        "mounts[0].hydraulic.upper_compliance",
        "must be > 0",
    );
    check(
        "lower_compliance: 5.0e-9",
        "lower_compliance: -5.0e-9",
        "mounts[0].hydraulic.lower_compliance",
        "must be > 0",
    );
    check(
        "{name: LR, position: [2.70, -0.76], unsprung_mass: 35.0",
        "{name: LR, position: [2.70, -0.76], unsprung_mass: 0.0",
        "wheels[2].unsprung_mass",
        "must be > 0",
    );
    check(
        "{name: RR, position: [2.70, 0.76], unsprung_mass: 35.0, suspension: {stiffness: 22.0e3, damping: 1600.0}, tire: {stiffness: 200.0e3}}",
        "{name: RR, position: [2.70, 0.76], unsprung_mass: 35.0, suspension: {stiffness: 22.0e3, damping: 1600.0}, tire: {stiffness: 0.0}}",
        "wheels[3].tire.stiffness",
        "must be > 0",
    );
}

#[test]
fn negative_stiffness_and_damping() {
    check(
        "stiffness: [60.0e3, 30.0e3, 40.0e3]",
        "stiffness: [60.0e3, -30.0e3, 40.0e3]",
        "mounts[2].stiffness[1]",
        "must be >= 0",
    );
    check(
        "damping: [50.0, 30.0, 30.0]",
        "damping: [50.0, 30.0, -30.0]",
        "mounts[3].damping[2]",
        "must be >= 0",
    );
    check(
        "track_damping: 1.47",
        "track_damping: -1.47",
        "mounts[0].hydraulic.track_damping",
        "must be >= 0",
    );
    check(
        "{name: LF, position: [0.0, -0.77], unsprung_mass: 40.0, suspension: {stiffness: 26.0e3, damping: 1800.0}",
        "{name: LF, position: [0.0, -0.77], unsprung_mass: 40.0, suspension: {stiffness: 26.0e3, damping: -1800.0}",
        "wheels[0].suspension.damping",
        "must be >= 0",
    );
}

#[test]
fn inertia_tensor_not_positive_definite() {
    check(
        "ixy: 0.8,",
        "ixy: 20.0,",
        "powertrain.inertia",
        "positive definite",
    );
}

#[test]
fn mount_axes_zero_or_not_orthogonal() {
    check(
        "axes: {u: [1.0, 0.0, 0.0], w: [0.0, 0.0, 1.0]}",
        "axes: {u: [0.0, 0.0, 0.0], w: [0.0, 0.0, 1.0]}",
        "mounts[3].axes.u",
        "zero-length",
    );
    check(
        "axes: {u: [1.0, 0.0, 0.0], w: [0.0, 0.0, 1.0]}",
        "axes: {u: [1.0, 0.0, 0.01], w: [0.0, 0.0, 1.0]}",
        "mounts[3].axes",
        "orthogonal",
    );
    // Within 1e-6 after normalising is accepted, and the frame made exactly orthonormal.
    let ok = hem_text_with(
        "axes: {u: [1.0, 0.0, 0.0], w: [0.0, 0.0, 1.0]}",
        "axes: {u: [2.0, 0.0, 1.0e-6], w: [0.0, 0.0, 3.0]}",
    );
    let m = Model::from_yaml_str(&ok).unwrap();
    let r = m.mounts()[3].axes;
    assert!((r.transpose() * r - nalgebra::Matrix3::identity()).amax() < 1e-15);
}

#[test]
fn duplicate_names() {
    check(
        "- name: left",
        "- name: right",
        "mounts[1].name",
        "duplicate",
    );
    check("{name: RR,", "{name: LF,", "wheels[3].name", "duplicate");
    let e = err(&hem_text_with(
        "  - {name: driver, position: [1.40, -0.37]}",
        "  - {name: driver, position: [1.40, -0.37]}\n  - {name: driver, position: [1.0, 0.3]}",
    ));
    assert_eq!(e.path, "seat_tracks[1].name");
}

#[test]
fn fewer_than_three_wheels_and_no_mounts() {
    let text = shake_core::example_yaml("sedan-hem").unwrap();
    let two: String = text
        .lines()
        .filter(|l| !l.contains("name: LR") && !l.contains("name: RR"))
        .map(|l| format!("{l}\n"))
        .collect();
    let e = err(&two);
    assert_eq!(e.path, "wheels");
    assert!(e.message.contains("three"), "{e}");
    assert_eq!(e.line, Some(line_of("wheels:")));
    // Three wheels are accepted.
    let three: String = text
        .lines()
        .filter(|l| !l.contains("name: RR"))
        .map(|l| format!("{l}\n"))
        .collect();
    assert_eq!(Model::from_yaml_str(&three).unwrap().dofs().len(), 13);

    let start = text.find("\nmounts:").unwrap() + 1;
    let end = text.find("\nwheels:").unwrap() + 1;
    let none = format!("{}mounts: []\n{}", &text[..start], &text[end..]);
    assert_eq!(err(&none).path, "mounts");
}

#[test]
fn wrong_array_length_and_bad_yaml() {
    let e = err(&hem_text_with("cog: [1.20, 0.0, 0.55]", "cog: [1.20, 0.0]"));
    assert_eq!(e.path, "body.cog");
    assert!(e.message.contains("length"), "{e}");
    assert_eq!(e.line, Some(line_of("cog: [1.20, 0.0, 0.55]")));
    let e = err("name: [unclosed\n");
    assert!(e.line.is_some(), "{e}");
    let e = err(&hem_text_with("mass: 1150.0", "mass: heavy"));
    assert_eq!(e.path, "body.mass");
}

#[test]
fn validation_without_text_names_the_path_without_a_line() {
    let mut file = common::hem().file().clone();
    file.mounts[1].stiffness[0] = -1.0;
    let e = Model::from_file(file).unwrap_err();
    assert_eq!((e.path.as_str(), e.line), ("mounts[1].stiffness[0]", None));
}
