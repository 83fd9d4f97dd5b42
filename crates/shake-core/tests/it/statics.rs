//! Static equilibrium against closed forms and invariants: one mount under
//! the powertrain's CoG; a symmetric box on four mounts (each carries a
//! quarter of the weight, a torque about a principal axis turns it about
//! that axis alone by `T / k_rot`); with the body held the mounts' forces on
//! the body sum to the load on the powertrain (gravity, torque and point
//! forces); a hydraulic mount carries its static axial rate `K*(0)` times
//! its deflection; the full vehicle's tyres carry the whole weight; a model
//! the supports do not hold is singular at 0 Hz; bad numbers name the case.

use nalgebra::Vector3;
use shake_core::element::hydraulic_mount::axial_dynamic_stiffness;
use shake_core::statics::{static_response, LoadCase, PointForce, Support, STANDARD_GRAVITY};
use shake_core::{Error, Model, SolveError};

const G: f64 = STANDARD_GRAVITY;

/// A box of 200 kg on four mounts at its CoG height, (+-0.3, +-0.4) m from
/// it, axes along VCS, on a held body (powertrain-only).
const BOX: &str = r#"
name: box
powertrain:
  mass: 200.0
  cog: [0.0, 0.0, 0.6]
  inertia: {ixx: 10.0, iyy: 8.0, izz: 12.0}
  crank_axis: [1, 0, 0]
mounts:
  - {name: fl, position: [-0.3, -0.4, 0.6], stiffness: [20.0e+3, 30.0e+3, 150.0e+3]}
  - {name: fr, position: [-0.3, 0.4, 0.6], stiffness: [20.0e+3, 30.0e+3, 150.0e+3]}
  - {name: rl, position: [0.3, -0.4, 0.6], stiffness: [20.0e+3, 30.0e+3, 150.0e+3]}
  - {name: rr, position: [0.3, 0.4, 0.6], stiffness: [20.0e+3, 30.0e+3, 150.0e+3]}
"#;

fn case(name: &str, a: [f64; 3], torque: f64) -> LoadCase {
    LoadCase {
        name: name.into(),
        acceleration: a,
        crank_torque: torque,
        forces: Vec::new(),
    }
}

#[test]
fn one_mount_under_the_cog_carries_the_weight() {
    let text = "name: one\npowertrain:\n  mass: 150.0\n  cog: [0, 0, 0.5]\n  inertia: {ixx: 5, iyy: 5, izz: 5}\n\
                mounts:\n  - {name: m, position: [0, 0, 0.5], stiffness: [1.0e+5, 2.0e+5, 3.0e+5], \
                rotational_stiffness: [1.0e+4, 1.0e+4, 1.0e+4]}\n";
    let model = Model::from_yaml_str(text).unwrap();
    let r = static_response(&model, &[LoadCase::gravity()], Support::BodyHeld).unwrap();
    let z = r.powertrain_displacement[[0, 2]];
    assert!((z + 150.0 * G / 3.0e5).abs() < 1e-15, "{z}");
    assert!((r.mount_deflection[[0, 0, 2]] - z).abs() < 1e-15);
    // The mount pushes the body down with the whole weight.
    assert!((r.mount_load[[0, 0, 2]] + 150.0 * G).abs() < 1e-9);
    for i in [0, 1, 3, 4, 5] {
        assert!(r.powertrain_displacement[[0, i]].abs() < 1e-15);
    }
    // Without rotational rates a single point mount cannot hold it.
    let loose =
        Model::from_yaml_str(&text.replace(", rotational_stiffness: [1.0e+4, 1.0e+4, 1.0e+4]", ""))
            .unwrap();
    assert!(loose.mounts()[0].rotational.is_none());
    let err = static_response(&loose, &[LoadCase::gravity()], Support::BodyHeld).unwrap_err();
    assert!(
        matches!(err, Error::Solve(SolveError::Singular { .. })),
        "{err}"
    );
}

#[test]
fn a_symmetric_box_shares_its_weight_and_turns_about_the_torque_axis() {
    let model = Model::from_yaml_str(BOX).unwrap();
    let (kw, b) = (150.0e3, 0.4);
    let t = 120.0;
    let r = static_response(
        &model,
        &[LoadCase::gravity(), case("drive", [0.0; 3], t)],
        Support::BodyHeld,
    )
    .unwrap();
    assert_eq!(r.cases, ["gravity", "drive"]);
    for m in 0..4 {
        assert!((r.mount_load[[0, m, 2]] + 200.0 * G / 4.0).abs() < 1e-9);
        assert!((r.mount_deflection[[0, m, 2]] + 200.0 * G / (4.0 * kw)).abs() < 1e-15);
    }
    // A torque about X (a principal axis, decoupled): rotation about X alone.
    let rx = r.powertrain_displacement[[1, 3]];
    assert!((rx - t / (4.0 * kw * b * b)).abs() < 1e-12 * rx, "{rx}");
    for i in [0, 1, 2, 4, 5] {
        assert!(r.powertrain_displacement[[1, i]].abs() < 1e-15, "{i}");
    }
    assert!(r.residual < 1e-12);
}

/// With the body held, the mounts and links pass the whole load on.
#[test]
fn the_mounts_pass_the_whole_load_to_the_held_body() {
    let model = Model::example("sedan-hem").unwrap();
    let p = PointForce {
        at: [0.1, 0.3, 0.7],
        force: [200.0, -50.0, 300.0],
    };
    let braking = LoadCase {
        name: "braking".into(),
        acceleration: [6.0, 0.0, -G],
        crank_torque: -400.0,
        forces: vec![p],
    };
    let r = static_response(&model, &[LoadCase::gravity(), braking], Support::BodyHeld).unwrap();
    let m = model.powertrain().mass;
    let want = [
        Vector3::new(0.0, 0.0, -m * G),
        Vector3::new(6.0 * m + 200.0, -50.0, -m * G + 300.0),
    ];
    for (k, w) in want.iter().enumerate() {
        for axis in 0..3 {
            let got = r.resultant_force[[k, axis]];
            assert!(
                (got - w[axis]).abs() < 1e-8 * m * G,
                "case {k} axis {axis}: {got} vs {}",
                w[axis]
            );
        }
    }
    // The hydraulic mount's axial load is K*(0) times its axial deflection.
    let (i, mount, h) = model.hydraulic_mounts().next().unwrap();
    let k0 = axial_dynamic_stiffness(mount, h, 0.0);
    assert!(k0.im.abs() < 1e-9 * k0.re);
    let (d, f) = (r.mount_deflection[[0, i, 2]], r.mount_load[[0, i, 2]]);
    assert!(
        (f - k0.re * d).abs() < 1e-9 * f.abs(),
        "{f} vs {}",
        k0.re * d
    );
    assert!(r.residual < 1e-12);
}

/// The whole vehicle on its tyres: the tyres carry every mass's weight.
#[test]
fn the_full_vehicle_stands_on_its_tyres() {
    let model = Model::example("sedan-rubber").unwrap();
    let r = static_response(&model, &[LoadCase::gravity()], Support::FullVehicle).unwrap();
    let dofs = model.dofs();
    let mut tyres = 0.0;
    for (w, wheel) in model.wheels().iter().enumerate() {
        let d = dofs
            .names()
            .iter()
            .position(|n| *n == format!("wheel.{}.z", wheel.name));
        let d = d.unwrap_or_else(|| 9 + w);
        tyres += -wheel.tire.stiffness * r.displacement[[0, d]];
    }
    let weight = (model.powertrain().mass
        + model.body().unwrap().mass
        + model.wheels().iter().map(|w| w.unsprung_mass).sum::<f64>())
        * G;
    assert!(
        (tyres - weight).abs() < 1e-9 * weight,
        "{tyres} vs {weight}"
    );
    assert_eq!(r.support, Support::FullVehicle);
}

#[test]
fn bad_cases_name_their_field() {
    let model = Model::from_yaml_str(BOX).unwrap();
    let bad = case("bad", [0.0, f64::NAN, 0.0], 0.0);
    let err = static_response(&model, &[LoadCase::gravity(), bad], Support::BodyHeld).unwrap_err();
    assert!(
        err.to_string().contains("cases[1].acceleration[1]"),
        "{err}"
    );
    assert!(static_response(&model, &[], Support::BodyHeld).is_err());
}

/// Load cases named in the model file: converted from the file's units,
/// solved as the same case built by hand, listed after the gravity and
/// torque cases; bad ones name their field and line; an unknown name lists
/// the model's.
#[test]
fn named_load_cases_from_the_model_file() {
    use shake_core::statics::{cases, Field};
    let text = format!(
        "{BOX}load_cases:\n  - name: braking\n    acceleration: [6.0, 0.0, -9.81]\n    torque: -300\n    \
         forces:\n      - {{at: [0.1, 0.2, 0.7], force: [0, 0, 500]}}\n  - name: pull\n    gravity: false\n    \
         forces: [{{at: [0.3, 0, 0.6], force: [100, 0, 0]}}]\n"
    );
    let model = Model::from_yaml_str(&text).unwrap();
    assert_eq!(model.load_cases().len(), 2);
    let all = cases(&model, Field::Gravity, &[100.0], &["pull", "braking"]).unwrap();
    let names: Vec<&str> = all.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(
        names,
        [
            "gravity",
            "gravity + 100 N m about the crank axis",
            "pull",
            "braking"
        ]
    );
    let by_hand = LoadCase {
        name: "braking".into(),
        acceleration: [6.0, 0.0, -9.81],
        crank_torque: -300.0,
        forces: vec![PointForce {
            at: [0.1, 0.2, 0.7],
            force: [0.0, 0.0, 500.0],
        }],
    };
    assert_eq!(all[3], by_hand);
    assert_eq!(all[2].acceleration, [0.0; 3]);
    let r = static_response(&model, &all, Support::BodyHeld).unwrap();
    let direct = static_response(&model, &[by_hand], Support::BodyHeld).unwrap();
    assert_eq!(
        r.mount_load.slice(ndarray::s![3, .., ..]),
        direct.mount_load.slice(ndarray::s![0, .., ..])
    );
    // The file's units apply: the same case in mm and N mm.
    let mm = format!(
        "units: {{length: mm}}\n{}",
        text.replace("[-0.3, -0.4, 0.6]", "[-300, -400, 600]")
            .replace("[-0.3, 0.4, 0.6]", "[-300, 400, 600]")
            .replace("[0.3, -0.4, 0.6]", "[300, -400, 600]")
            .replace("[0.3, 0.4, 0.6]", "[300, 400, 600]")
            .replace("cog: [0.0, 0.0, 0.6]", "cog: [0.0, 0.0, 600]")
            .replace(
                "stiffness: [20.0e+3, 30.0e+3, 150.0e+3]",
                "stiffness: [20, 30, 150]"
            )
            .replace(
                "inertia: {ixx: 10.0, iyy: 8.0, izz: 12.0}",
                "inertia: {ixx: 10.0e+6, iyy: 8.0e+6, izz: 12.0e+6}"
            )
            .replace("[6.0, 0.0, -9.81]", "[6000, 0, -9810]")
            .replace("torque: -300", "torque: -300000")
            .replace("[0.1, 0.2, 0.7]", "[100, 200, 700]")
            .replace("[0.3, 0, 0.6]", "[300, 0, 600]")
    );
    let in_mm = Model::from_yaml_str(&mm).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(in_mm.load_cases()[0].crank_torque, -300.0);
    let a = in_mm.load_cases()[0].acceleration;
    assert!(
        (a[0] - 6.0).abs() < 1e-12 && (a[2] + 9.81).abs() < 1e-12,
        "{a:?}"
    );
    // Bad entries name their field and line; an unknown name lists the model's.
    for (bad, path) in [
        (
            "  - {name: x, gravity: true, acceleration: [0, 0, -9.8]}\n",
            "load_cases[0].gravity",
        ),
        ("  - {name: x, torque: .nan}\n", "load_cases[0].torque"),
        (
            "  - {name: x, forces: [{at: [0, 0, 1.0e+60], force: [1, 0, 0]}]}\n",
            "load_cases[0].forces[0].at",
        ),
        ("  - {name: x}\n  - {name: x}\n", "load_cases[1].name"),
    ] {
        let err = Model::from_yaml_str(&format!("{BOX}load_cases:\n{bad}")).unwrap_err();
        assert_eq!(err.path, path, "{err}");
        assert!(err.line.is_some(), "{err}");
    }
    let err = cases(&model, Field::Gravity, &[], &["nope"]).unwrap_err();
    assert!(
        err.message.contains("`nope`") && err.message.contains("braking, pull"),
        "{err}"
    );
}
