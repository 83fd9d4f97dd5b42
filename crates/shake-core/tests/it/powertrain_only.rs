//! Powertrain-only models: a powertrain on its mounts to rigid ground (a
//! file without `body`, `wheels` and `seat_tracks`).
//!
//! Invariants: it has the 6 powertrain DOFs plus one fluid DOF per
//! hydraulic mount and no road inputs; its M, C, K are symmetric with M and
//! K positive definite and equal the full vehicle's powertrain-and-fluid
//! block (the body held fixed); its powertrain mounting-system modes are the
//! full vehicle's (body held fixed) exactly, and its modes are the limit of
//! the full vehicle's powertrain modes as the body becomes very heavy; the
//! mount forces on the ground are the mount forces; wheels or seat tracks
//! without a body are refused at the field; the docs' example is such a model.

use nalgebra::DMatrix;
use shake_core::assemble;
use shake_core::Model;

use crate::common::powertrain_only_yaml;

fn grounded() -> Model {
    Model::from_yaml_str(&powertrain_only_yaml("sedan-hem")).unwrap()
}

fn assert_symmetric_positive_definite(a: &DMatrix<f64>, what: &str) {
    let scale = a.amax();
    assert!(
        (a - a.transpose()).amax() <= 1e-12 * scale,
        "{what} not symmetric"
    );
    assert!(
        a.clone().cholesky().is_some(),
        "{what} not positive definite"
    );
}

#[test]
fn dofs_and_inputs() {
    let m = grounded();
    assert!(m.body().is_none());
    assert_eq!(
        m.dofs().names(),
        [
            "powertrain.x",
            "powertrain.y",
            "powertrain.z",
            "powertrain.rx",
            "powertrain.ry",
            "powertrain.rz",
            "mount.right.fluid"
        ]
    );
    assert!(m.input_names().is_empty());
    assert!(m.wheels().is_empty() && m.seat_tracks().is_empty());
    // It round-trips through YAML without a body or wheels.
    let yaml = m.to_yaml_string();
    assert!(!yaml.contains("body") && !yaml.contains("wheels"), "{yaml}");
    assert_eq!(Model::from_yaml_str(&yaml).unwrap(), m);
}

#[test]
fn matrices_are_the_full_vehicles_with_the_body_held() {
    let g = assemble(&grounded());
    assert_symmetric_positive_definite(&g.m, "M");
    assert_symmetric_positive_definite(&g.k, "K");
    assert!((&g.c - g.c.transpose()).amax() <= 1e-12 * g.c.amax());
    assert_eq!(g.ku.ncols(), 0);
    // The full vehicle's rows and columns of the powertrain and the fluid.
    let full_model = Model::example("sedan-hem").unwrap();
    let full = assemble(&full_model);
    let fluid = full_model.dofs().index("mount.right.fluid").unwrap();
    let keep = [0, 1, 2, 3, 4, 5, fluid];
    for (name, a, b) in [
        ("M", &g.m, &full.m),
        ("C", &g.c, &full.c),
        ("K", &g.k, &full.k),
    ] {
        for (i, &fi) in keep.iter().enumerate() {
            for (j, &fj) in keep.iter().enumerate() {
                assert!(
                    (a[(i, j)] - b[(fi, fj)]).abs() <= 1e-12 * b.amax(),
                    "{name}[{i},{j}]"
                );
            }
        }
    }
}

#[test]
fn powertrain_modes_are_the_full_vehicles() {
    let g = grounded().powertrain_modes(None).unwrap();
    let f = Model::example("sedan-hem")
        .unwrap()
        .powertrain_modes(None)
        .unwrap();
    for (a, b) in g.frequency_hz.iter().zip(&f.frequency_hz) {
        assert!((a - b).abs() <= 1e-9 * b, "{a} vs {b}");
    }
    assert_eq!(g.names, f.names);
    assert_eq!(g.roll_mode, f.roll_mode);
    let g = grounded().powertrain_modes(Some(10.0)).unwrap();
    let f = Model::example("sedan-hem")
        .unwrap()
        .powertrain_modes(Some(10.0))
        .unwrap();
    for (a, b) in g.frequency_hz.iter().zip(&f.frequency_hz) {
        assert!((a - b).abs() <= 1e-9 * b, "{a} vs {b}");
    }
}

#[test]
fn modes_are_the_limit_of_a_very_heavy_body() {
    let g = grounded().modes().unwrap();
    assert_eq!(g.frequency_hz.len(), 7);
    assert!(g.rigid_body.iter().all(|r| !r));
    // The full vehicle with a body 1e6 times as heavy (and its suspension and
    // tires as stiff, so the body modes stay where they were): its
    // powertrain modes tend to those on rigid ground.
    let heavy = shake_core::example_yaml("sedan-hem")
        .unwrap()
        .replace("mass: 1150.0", "mass: 1150.0e6")
        .replace("roll_inertia: 420.0", "roll_inertia: 420.0e6")
        .replace("pitch_inertia: 1650.0", "pitch_inertia: 1650.0e6")
        .replace("stiffness: 26.0e+3", "stiffness: 26.0e9")
        .replace("stiffness: 22.0e+3", "stiffness: 22.0e9")
        .replace("stiffness: 200.0e+3}", "stiffness: 200.0e9}");
    let full = Model::from_yaml_str(&heavy).unwrap().modes().unwrap();
    for (j, &f) in g.frequency_hz.iter().enumerate() {
        let nearest = full
            .frequency_hz
            .iter()
            .map(|x| (x - f).abs())
            .fold(f64::INFINITY, f64::min);
        assert!(
            nearest <= 1e-4 * f,
            "mode {j} at {f} Hz: nearest {nearest} Hz away"
        );
        assert!(g.names[j].starts_with("powertrain"), "{}", g.names[j]);
    }
}

#[test]
fn responses_have_no_inputs_but_the_mount_stiffness() {
    let m = grounded();
    let r = m.frequency_response(&[5.0, 10.0]).unwrap();
    assert_eq!(r.labels.inputs.len(), 0);
    assert_eq!(r.labels.seat_tracks.len(), 0);
    let (_, mount, h) = m.hydraulic_mounts().next().unwrap();
    let k = shake_core::element::hydraulic_mount::axial_dynamic_stiffness(
        mount,
        h,
        std::f64::consts::TAU * 10.0,
    );
    assert_eq!(r.hydraulic_stiffness[[1, 0]], k);
}

#[test]
fn wheels_or_seat_tracks_need_a_body() {
    let base = powertrain_only_yaml("sedan-hem");
    let wheels = format!(
        "{base}wheels:\n  - {{name: LF, position: [0.0, -0.77], unsprung_mass: 40.0, \
         suspension: {{stiffness: 26.0e+3}}, tire: {{stiffness: 200.0e+3}}}}\n"
    );
    let e = Model::from_yaml_str(&wheels).unwrap_err();
    assert_eq!(e.path, "wheels");
    assert!(e.message.contains("needs a `body`"), "{e}");
    assert!(e.line.is_some());
    let seats = format!("{base}seat_tracks:\n  - {{name: driver, position: [1.4, -0.37]}}\n");
    let e = Model::from_yaml_str(&seats).unwrap_err();
    assert_eq!(e.path, "seat_tracks");
    // With a body, fewer than three wheels is still an error.
    let s = shake_core::example_yaml("sedan-hem").unwrap();
    let no_wheels = &s[..s.find("\nwheels:").unwrap()];
    let e = Model::from_yaml_str(no_wheels).unwrap_err();
    assert_eq!(e.path, "wheels");
    assert!(e.message.contains("at least three wheels"), "{e}");
}

#[test]
fn the_model_file_docs_example_is_a_valid_powertrain_only_model() {
    let doc = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/model-file.md"),
    )
    .unwrap();
    let section = &doc[doc.find("## Powertrain-only models").unwrap()..];
    let start = section.find("```yaml\n").unwrap() + 8;
    let yaml = &section[start..start + section[start..].find("```").unwrap()];
    let m = Model::from_yaml_str(yaml).unwrap();
    assert!(m.body().is_none());
    assert_eq!(m.dofs().len(), 6);
    assert_eq!(m.modes().unwrap().frequency_hz.len(), 6);
}
