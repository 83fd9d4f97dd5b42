//! Modes against closed forms and invariants: a mass on a spring; a damped
//! single-DOF system's `w_d = w_n sqrt(1 - zeta^2)` and an overdamped one
//! reported as such; a symmetric rigid body on four identical mounts at its
//! CoG height (bounce, roll, pitch, fore-aft, lateral, yaw in closed form);
//! orthogonality of shapes in M and K; energy columns summing to 100; the
//! torque roll axis of a diagonal inertia tensor being the crank axis; and
//! the condensed hydraulic mount equal to a rubber mount of its (static or
//! reference-frequency) axial stiffness, also at 1e9 and 1e300 Hz (the
//! blocked fluid); rigid-body modes judged on K (a free mass is one, a huge
//! mass is not: its frequency is the Guyan-reduced closed form), never
//! "overdamped"; negative stiffness and a non-positive-definite mass are
//! errors, not 0 Hz modes or panics (also just below a lightly damped fluid
//! resonance); no negative zeros; powertrain rotations named relative to the
//! crank axis; DOF kinds carried by the DOF map.

use crate::common;

use nalgebra::DMatrix;
use shake_core::modes::{damped, undamped};
use shake_core::{Model, SolveError};
use std::f64::consts::TAU;

#[test]
fn mass_on_a_spring() {
    let (m, k) = (
        DMatrix::from_element(1, 1, 3.0),
        DMatrix::from_element(1, 1, 1.2e4),
    );
    let u = undamped(&m, &k).unwrap();
    let (f, phi) = (&u.frequency_hz, &u.shapes);
    assert!(!u.rigid_body[0]);
    assert!((f[0] - (1.2e4f64 / 3.0).sqrt() / TAU).abs() < 1e-12);
    assert!(
        (phi[(0, 0)] * phi[(0, 0)] * 3.0 - 1.0).abs() < 1e-12,
        "mass-normalised"
    );
}

#[test]
fn damped_single_dof_and_overdamped() {
    let (m, k): (f64, f64) = (3.0, 1.2e4);
    let wn = (k / m).sqrt();
    for zeta in [0.02, 0.3, 0.9] {
        let c = 2.0 * zeta * (k * m).sqrt();
        let d = damped(
            &DMatrix::from_element(1, 1, m),
            &DMatrix::from_element(1, 1, c),
            &DMatrix::from_element(1, 1, k),
        )
        .unwrap();
        assert_eq!(d.len(), 1);
        assert!(!d[0].overdamped);
        assert!((d[0].damping_ratio - zeta).abs() < 1e-9);
        assert!((d[0].natural_frequency_hz - wn / TAU).abs() < 1e-9);
        assert!((d[0].damped_frequency_hz - wn / TAU * (1.0 - zeta * zeta).sqrt()).abs() < 1e-9);
    }
    let c = 2.0 * 2.5 * (k * m).sqrt();
    let d = damped(
        &DMatrix::from_element(1, 1, m),
        &DMatrix::from_element(1, 1, c),
        &DMatrix::from_element(1, 1, k),
    )
    .unwrap();
    assert_eq!(
        d.len(),
        1,
        "an overdamped pair is one mode, not dropped: {d:?}"
    );
    assert!(d[0].overdamped && d[0].damped_frequency_hz == 0.0);
    assert!(
        (d[0].damping_ratio - 2.5).abs() < 1e-9
            && (d[0].natural_frequency_hz - wn / TAU).abs() < 1e-9
    );
}

const SYMMETRIC: &str = r#"
name: symmetric
body: {mass: 1000.0, cog: [1.0, 0.0, 0.5], roll_inertia: 400.0, pitch_inertia: 1500.0}
powertrain:
  mass: 200.0
  cog: [0.0, 0.0, 0.6]
  inertia: {ixx: 10.0, iyy: 8.0, izz: 12.0}
mounts:
  - {name: fl, position: [-0.3, -0.4, 0.6], stiffness: [20.0e+3, 30.0e+3, 150.0e+3]}
  - {name: fr, position: [-0.3, 0.4, 0.6], stiffness: [20.0e+3, 30.0e+3, 150.0e+3]}
  - {name: rl, position: [0.3, -0.4, 0.6], stiffness: [20.0e+3, 30.0e+3, 150.0e+3]}
  - {name: rr, position: [0.3, 0.4, 0.6], stiffness: [20.0e+3, 30.0e+3, 150.0e+3]}
wheels:
  - {name: LF, position: [0.0, -0.77], unsprung_mass: 40.0, suspension: {stiffness: 26.0e+3}, tire: {stiffness: 200.0e+3}}
  - {name: RF, position: [0.0, 0.77], unsprung_mass: 40.0, suspension: {stiffness: 26.0e+3}, tire: {stiffness: 200.0e+3}}
  - {name: LR, position: [2.0, -0.77], unsprung_mass: 40.0, suspension: {stiffness: 26.0e+3}, tire: {stiffness: 200.0e+3}}
  - {name: RR, position: [2.0, 0.77], unsprung_mass: 40.0, suspension: {stiffness: 26.0e+3}, tire: {stiffness: 200.0e+3}}
"#;

#[test]
fn symmetric_rigid_body_on_four_mounts() {
    let model = Model::from_yaml_str(SYMMETRIC).unwrap();
    let p = model.powertrain_modes(None).unwrap();
    let (ku, kv, kw, a, b) = (20.0e+3, 30.0e+3, 150.0e+3, 0.3f64, 0.4f64);
    let hz = |k: f64, m: f64| (k / m).sqrt() / TAU;
    let mut expected = [
        hz(4.0 * ku, 200.0),                       // fore-aft
        hz(4.0 * kv, 200.0),                       // lateral
        hz(4.0 * kw, 200.0),                       // bounce
        hz(4.0 * kw * b * b, 10.0),                // roll about X
        hz(4.0 * kw * a * a, 8.0),                 // pitch about Y
        hz(4.0 * (ku * b * b + kv * a * a), 12.0), // yaw about Z
    ];
    expected.sort_by(f64::total_cmp);
    for (got, want) in p.frequency_hz.iter().zip(expected) {
        assert!((got - want).abs() < 1e-9 * want, "{got} vs {want}");
    }
    // Fully decoupled: every mode is 100 % one DOF.
    for j in 0..6 {
        let max = (0..6).map(|i| p.energy_percent[(i, j)]).fold(0.0, f64::max);
        assert!((max - 100.0).abs() < 1e-6, "mode {j}: {}", p.names[j]);
        assert!(p.names[j].ends_with("100%"), "{}", p.names[j]);
    }
    // Diagonal inertia: the torque roll axis is the crank axis (+Y), and the
    // roll mode is the pure rotation about it.
    assert!((p.torque_roll_axis[1] - 1.0).abs() < 1e-12 && p.torque_roll_axis[0].abs() < 1e-12);
    // Its name is relative to the crank axis: a transverse engine's roll
    // about Y is "powertrain roll", not "pitch".
    assert!(p.roll_axis_angle_deg < 1e-6 && p.names[p.roll_mode] == "powertrain roll 100%");
}

#[test]
fn torque_roll_axis_of_a_diagonal_tensor_is_the_crank_axis() {
    for axis in ["[1.0, 0.0, 0.0]", "[0.0, -2.0, 0.0]", "[0.0, 0.0, 3.0]"] {
        let text = SYMMETRIC.replace(
            "inertia: {ixx: 10.0, iyy: 8.0, izz: 12.0}",
            &format!("inertia: {{ixx: 10.0, iyy: 8.0, izz: 12.0}}\n  crank_axis: {axis}"),
        );
        let t = Model::from_yaml_str(&text).unwrap().torque_roll_axis();
        let e = Model::from_yaml_str(&text).unwrap().powertrain().crank_axis;
        assert!((t - e).amax() < 1e-12, "{t} vs {e}");
    }
    // With products of inertia the axis tilts away from the crank axis but
    // still points along it.
    let t = common::hem().torque_roll_axis();
    assert!(t.y > 0.9 && t.y < 1.0 && (t.norm() - 1.0).abs() < 1e-12);
    let i = common::hem().powertrain().inertia;
    let e = i * t; // I t is parallel to e = +Y
    assert!(e.x.abs() < 1e-12 * e.norm() && e.z.abs() < 1e-12 * e.norm());
}

#[test]
fn shapes_are_orthogonal_in_m_and_k_and_energies_sum_to_100() {
    for model in [common::hem(), common::rubber(), common::general()] {
        let s = shake_core::assemble(&model);
        let modes = model.modes().unwrap();
        let phi = &modes.shapes;
        let n = phi.ncols();
        let mm = phi.transpose() * &s.m * phi;
        let kk = phi.transpose() * &s.k * phi;
        for i in 0..n {
            for j in 0..n {
                let want_m = if i == j { 1.0 } else { 0.0 };
                assert!(
                    (mm[(i, j)] - want_m).abs() < 1e-9,
                    "{}: phi^T M phi [{i},{j}] = {}",
                    model.name(),
                    mm[(i, j)]
                );
                let w2 = (TAU * modes.frequency_hz[i]).powi(2);
                let want_k = if i == j { w2 } else { 0.0 };
                assert!(
                    (kk[(i, j)] - want_k).abs() < 1e-8 * kk.amax(),
                    "{}: K [{i},{j}]",
                    model.name()
                );
            }
            let sum: f64 = modes.energy_percent.column(i).sum();
            assert!(
                (sum - 100.0).abs() < 1e-9,
                "{}: energy sum {sum}",
                model.name()
            );
            assert!(
                modes.damping_ratio[i] > 0.0
                    && modes.damping_ratio[i] < 1.0
                    && !modes.overdamped[i]
            );
            assert!(!modes.names[i].is_empty());
        }
        let p = model.powertrain_modes(None).unwrap();
        for j in 0..6 {
            assert!((p.energy_percent.column(j).sum() - 100.0).abs() < 1e-9);
        }
    }
}

/// Stiffness-proportional damping, `C = beta K` (every mount axis, suspension
/// and tire damped as `beta` times its stiffness), leaves the undamped shapes
/// as the damped ones, and each mode is then a single-DOF system with
/// `zeta = beta w / 2` and `w_d = w sqrt(1 - zeta^2)` exactly.
#[test]
fn proportionally_damped_modes_are_single_dof_systems() {
    let beta = 1.0e-3; // s
    let mut file = common::rubber().file().clone();
    for m in &mut file.mounts {
        m.damping = Some(m.stiffness.map(|k| beta * k));
    }
    for w in &mut file.wheels {
        w.suspension.damping = beta * w.suspension.stiffness;
        w.tire.damping = beta * w.tire.stiffness;
    }
    let model = Model::from_file(file).unwrap();
    let undamped_hz = common::rubber().modes().unwrap().frequency_hz;
    let modes = model.modes().unwrap();
    for j in 0..modes.frequency_hz.len() {
        let f = modes.frequency_hz[j];
        assert!(
            (f - undamped_hz[j]).abs() < 1e-9 * f,
            "mode {j}: {f} vs {}",
            undamped_hz[j]
        );
        let zeta = beta * TAU * f / 2.0;
        let (z, fd) = (modes.damping_ratio[j], modes.damped_frequency_hz[j]);
        assert!(
            (z - zeta).abs() < 1e-8,
            "mode {j} {}: zeta {z} vs {zeta}",
            modes.names[j]
        );
        let expected = f * (1.0 - zeta * zeta).sqrt();
        assert!(
            (fd - expected).abs() < 1e-8 * f,
            "mode {j} {}: {fd} vs {expected}",
            modes.names[j]
        );
    }
}

#[test]
fn the_13_and_14_dof_models_share_their_body_modes() {
    // The 13- and 14-DOF models share their body modes.
    let (a, b) = (
        common::hem().modes().unwrap(),
        common::rubber().modes().unwrap(),
    );
    for j in 0..3 {
        assert!((a.frequency_hz[j] - b.frequency_hz[j]).abs() < 1e-3);
        assert!(a.names[j].starts_with("body"), "{}", a.names[j]);
    }
}

/// sedan-hem with the hydraulic mount replaced by a rubber mount of axial stiffness `k_w`.
fn rubber_equivalent(k_w: f64) -> Model {
    let mut file = common::hem().file().clone();
    file.mounts[0].hydraulic = None;
    file.mounts[0].stiffness[2] = k_w;
    Model::from_file(file).unwrap()
}

#[test]
fn condensed_hydraulic_mount_is_a_rubber_mount_of_its_axial_stiffness() {
    let hem = common::hem();
    for at in [None, Some(9.63), Some(15.0)] {
        let f = at.unwrap_or(0.0);
        let k_axial = hem.hydraulic_mount_stiffness("right", &[f]).unwrap()[0].re;
        let a = hem.powertrain_mount_stiffness(at).unwrap();
        let b = rubber_equivalent(k_axial)
            .powertrain_mount_stiffness(None)
            .unwrap();
        assert!(
            (&a - &b).amax() < 1e-9 * b.amax(),
            "at {at:?}: {}",
            (&a - &b).amax()
        );
    }
    assert!(hem.powertrain_modes(Some(f64::NAN)).is_err());
    assert!(hem.powertrain_modes(Some(-1.0)).is_err());
}

#[test]
fn fluid_resonance_without_damping_is_an_error_not_a_panic() {
    let mut file = common::hem().file().clone();
    let h = file.mounts[0].hydraulic.as_mut().unwrap();
    h.track_damping = 0.0;
    let (a, k1, k2) = (
        h.track_area / h.piston_area,
        h.piston_area.powi(2) / h.upper_compliance,
        h.piston_area.powi(2) / h.lower_compliance,
    );
    let f_fluid = ((k1 + k2) * a * a / h.track_mass).sqrt() / TAU;
    let model = Model::from_file(file).unwrap();
    let e = model.powertrain_modes(Some(f_fluid)).unwrap_err();
    assert!(
        matches!(&e, shake_core::Error::Argument(a) if a.argument == "at_hz"),
        "{e}"
    );
    assert!(model.powertrain_modes(Some(f_fluid * 1.01)).is_ok());
}

fn diag(v: &[f64]) -> DMatrix<f64> {
    DMatrix::from_diagonal(&nalgebra::DVector::from_column_slice(v))
}

#[test]
fn non_positive_definite_mass_and_negative_stiffness_are_errors() {
    let indefinite = DMatrix::from_row_slice(2, 2, &[1.0, 2.0, 2.0, 1.0]);
    let k = diag(&[1.0e+3, 2.0e+3]);
    assert_eq!(
        undamped(&indefinite, &k).unwrap_err(),
        SolveError::MassNotPositiveDefinite
    );
    assert_eq!(
        damped(&indefinite, &DMatrix::zeros(2, 2), &k).unwrap_err(),
        SolveError::MassNotPositiveDefinite
    );
    // k = -1e3 along the first DOF: unstable, not a 0 Hz mode.
    match undamped(&diag(&[2.0, 3.0]), &diag(&[-1.0e+3, 2.0e+3])) {
        Err(SolveError::NegativeStiffness { stiffness }) => {
            assert!((stiffness + 1.0e+3).abs() < 1e-9, "{stiffness}")
        }
        other => panic!("{other:?}"),
    }
    // Non-finite entries: an error, not an endless eigen iteration.
    for bad in [f64::INFINITY, f64::NAN] {
        let k = diag(&[bad, 1.0]);
        assert!(matches!(
            undamped(&diag(&[1.0, 1.0]), &k),
            Err(SolveError::MatrixOverflow { .. })
        ));
        assert!(matches!(
            damped(&diag(&[1.0, 1.0]), &DMatrix::zeros(2, 2), &k),
            Err(SolveError::MatrixOverflow { .. })
        ));
    }
}

#[test]
fn a_free_pair_of_masses_has_a_rigid_body_mode_not_an_overdamped_one() {
    // m1 - k - m2, nothing to ground: a 0 Hz rigid-body mode and
    // w^2 = k (1/m1 + 1/m2); with a damper c in parallel, zeta = c / (2 mu w).
    let (m1, m2, k) = (2.0, 3.0, 6.0e+3);
    let m = diag(&[m1, m2]);
    let kk = DMatrix::from_row_slice(2, 2, &[k, -k, -k, k]);
    let u = undamped(&m, &kk).unwrap();
    let w = (k * (1.0 / m1 + 1.0 / m2)).sqrt();
    assert_eq!(u.rigid_body, [true, false]);
    assert_eq!(u.frequency_hz[0].to_bits(), 0.0f64.to_bits());
    assert!((u.frequency_hz[1] - w / TAU).abs() < 1e-12 * w);
    for c in [0.0, 40.0] {
        let cc = DMatrix::from_row_slice(2, 2, &[c, -c, -c, c]);
        let d = damped(&m, &cc, &kk).unwrap();
        assert_eq!(d.len(), 2, "{d:?}");
        let rigid: Vec<_> = d.iter().filter(|d| d.rigid_body).collect();
        assert_eq!(rigid.len(), 1, "{d:?}");
        assert!(!rigid[0].overdamped && rigid[0].natural_frequency_hz == 0.0);
        assert!(
            rigid[0].damping_ratio.is_nan(),
            "not defined for a rigid body"
        );
        let elastic = d.iter().find(|d| !d.rigid_body).unwrap();
        let mu = m1 * m2 / (m1 + m2);
        let zeta = c / (2.0 * mu * w);
        assert!((elastic.damping_ratio - zeta).abs() < 1e-9, "{elastic:?}");
        assert!(elastic.damping_ratio.is_sign_positive(), "no -0");
    }
}

/// SYMMETRIC with no mount stiffness along u (fore-aft): the powertrain is
/// free fore-aft. No damping anywhere: an undamped model.
fn free_fore_aft() -> Model {
    Model::from_yaml_str(
        &SYMMETRIC.replace("[20.0e+3, 30.0e+3, 150.0e+3]", "[0.0, 30.0e+3, 150.0e+3]"),
    )
    .unwrap()
}

#[test]
fn rigid_body_modes_of_a_model_are_flagged_and_undamped_models_have_no_negative_zero() {
    let model = free_fore_aft();
    let s = shake_core::assemble(&model);
    assert_eq!(s.c.amax(), 0.0, "undamped model");
    let modes = model.modes().unwrap();
    let n = modes.frequency_hz.len();
    assert_eq!(modes.rigid_body.iter().filter(|r| **r).count(), 1);
    assert!(modes.rigid_body[0] && modes.frequency_hz[0] == 0.0);
    assert!(!modes.overdamped[0] && modes.damped_frequency_hz[0] == 0.0);
    assert!(
        modes.names[0].starts_with("powertrain fore-aft 100%"),
        "{}",
        modes.names[0]
    );
    assert!(
        modes.names[0].ends_with("(rigid body)"),
        "{}",
        modes.names[0]
    );
    for j in 1..n {
        assert!(!modes.overdamped[j] && !modes.rigid_body[j]);
        // Undamped: zeta is exactly +0 and f_d equals f_n.
        assert_eq!(
            modes.damping_ratio[j].to_bits(),
            0.0f64.to_bits(),
            "mode {j}"
        );
        assert!(
            (modes.damped_frequency_hz[j] - modes.frequency_hz[j]).abs()
                < 1e-9 * modes.frequency_hz[j]
        );
    }
    let negative_zero = |v: f64| v == 0.0 && v.is_sign_negative();
    assert!(!modes.frequency_hz.iter().any(|v| negative_zero(*v)));
    assert!(!modes.shapes.iter().any(|v| negative_zero(*v)));
    assert!(!modes.energy_percent.iter().any(|v| negative_zero(*v)));
    assert!(!modes
        .damped_shapes
        .iter()
        .any(|z| negative_zero(z.re) || negative_zero(z.im)));
    let p = model.powertrain_modes(None).unwrap();
    assert_eq!(p.rigid_body, [true, false, false, false, false, false]);
    assert!(p.frequency_hz[0] == 0.0 && p.names[0].ends_with("(rigid body)"));
    assert!(!p.energy_percent.iter().any(|v| negative_zero(*v)));
    assert!(!p.shapes.iter().any(|v| negative_zero(*v)));
}

#[test]
fn a_huge_mass_is_not_a_rigid_body_mode() {
    // Body mass 1e20 kg next to a 0.0325 kg fluid column, or a 1e20 N/m
    // mount next to 200 N/m of fluid stiffness: modes below double
    // precision's resolution, an error that says so (not rigid-body modes,
    // not a panic).
    for (from, to, what) in [
        ("mass: 1150.0", "mass: 1.0e20", "mass"),
        ("stiffness: [110.0e+3", "stiffness: [1.0e20", "stiffness"),
    ] {
        let model = Model::from_yaml_str(&common::hem_text_with(from, to)).unwrap();
        for e in [
            model.undamped_modes().unwrap_err(),
            model.modes().unwrap_err(),
        ] {
            assert!(
                matches!(e, SolveError::MatrixIllConditioned { what: w, decades } if w == what && decades > 12.0),
                "{e:?}"
            );
        }
    }
    // A heavy body within the resolvable range (1e8 kg): not a rigid-body
    // mode; its bounce is the Guyan (static) reduction onto body.z,
    // w^2 = (K_zz - K_zo K_oo^-1 K_oz) / m_b, exact as m_b -> inf.
    let model =
        Model::from_yaml_str(&common::hem_text_with("mass: 1150.0", "mass: 1.0e8")).unwrap();
    let u = model.undamped_modes().unwrap();
    assert!(u.rigid_body.iter().all(|r| !r), "{:?}", u.rigid_body);
    let s = shake_core::assemble(&model);
    let z = shake_core::model::BODY_Z;
    let others: Vec<usize> = (0..s.k.nrows()).filter(|&i| i != z).collect();
    let koo = DMatrix::from_fn(others.len(), others.len(), |i, j| {
        s.k[(others[i], others[j])]
    });
    let koz = nalgebra::DVector::from_fn(others.len(), |i, _| s.k[(others[i], z)]);
    let k_red = s.k[(z, z)] - koz.dot(&koo.lu().solve(&koz).unwrap());
    let f_bounce = (k_red / s.m[(z, z)]).sqrt() / TAU;
    let got = u.frequency_hz[0];
    assert!(
        (got - f_bounce).abs() < 1e-4 * f_bounce,
        "{got} vs {f_bounce}"
    );
    // The same model with the body free (no suspension): its bounce, roll
    // and pitch are rigid-body modes.
    let mut file = common::hem().file().clone();
    for w in &mut file.wheels {
        w.suspension.stiffness = 0.0;
        w.suspension.damping = 0.0;
    }
    let free = Model::from_file(file).unwrap().undamped_modes().unwrap();
    assert_eq!(
        free.rigid_body.iter().filter(|r| **r).count(),
        3,
        "{:?}",
        free.frequency_hz
    );
}

/// sedan-hem with its hydraulic mount's track damping scaled by `scale`.
fn lightly_damped(scale: f64) -> (Model, f64) {
    let mut file = common::hem().file().clone();
    let h = file.mounts[0].hydraulic.as_mut().unwrap();
    h.track_damping *= scale;
    let (a, k1, k2) = (
        h.track_area / h.piston_area,
        h.piston_area.powi(2) / h.upper_compliance,
        h.piston_area.powi(2) / h.lower_compliance,
    );
    let f_fluid = ((k1 + k2) * a * a / h.track_mass).sqrt() / TAU;
    (Model::from_file(file).unwrap(), f_fluid)
}

#[test]
fn negative_storage_stiffness_below_a_fluid_resonance_is_reported() {
    // Just below a lightly damped fluid resonance the condensed mount
    // stiffness has a negative eigenvalue: powertrain_modes must say so
    // (an at_hz error) exactly when it has, and otherwise give six positive
    // frequencies, never a 0 Hz mode.
    let (model, f_fluid) = lightly_damped(0.01);
    let mut errors = 0;
    for i in 0..200 {
        let f = f_fluid * (0.9 + 0.1 * i as f64 / 200.0);
        let k = model.powertrain_mount_stiffness(Some(f)).unwrap();
        let k = (&k + k.transpose()) * 0.5;
        let min_eig = k.symmetric_eigenvalues().min();
        match model.powertrain_modes(Some(f)) {
            Ok(p) => {
                assert!(
                    min_eig > 0.0,
                    "{f} Hz: min eigenvalue {min_eig} but modes {:?}",
                    p.frequency_hz
                );
                assert!(p.frequency_hz.iter().all(|f| *f > 0.0 && f.is_finite()));
            }
            Err(shake_core::Error::Argument(e)) => {
                assert_eq!(e.argument, "at_hz");
                assert!(e.message.contains("negative"), "{e}");
                assert!(min_eig < 0.0, "{f} Hz: {e} with min eigenvalue {min_eig}");
                errors += 1;
            }
            Err(e) => panic!("{e}"),
        }
    }
    assert!(
        errors > 0,
        "the band below the resonance has negative stiffness"
    );
}

#[test]
fn at_very_high_frequency_the_fluid_is_blocked() {
    // As w -> inf the fluid column stops moving: the condensed mount is a
    // rubber mount of axial stiffness k_w + k1. Exact at 1e9 Hz and at the
    // frequency limit, no 0 Hz modes and no NaN energies; past the limit an
    // argument error, by the rule every frequency follows.
    let hem = common::hem();
    let (_, mount, h) = hem.hydraulic_mounts().next().unwrap();
    let blocked = rubber_equivalent(mount.stiffness[2] + h.k1());
    let want = blocked.powertrain_modes(None).unwrap();
    for f in [1e9, shake_core::MAX_FREQUENCY_HZ] {
        let p = hem.powertrain_modes(Some(f)).unwrap();
        assert_eq!(p.frequency_hz.len(), want.frequency_hz.len());
        for (got, want) in p.frequency_hz.iter().zip(&want.frequency_hz) {
            assert!(
                (got - want).abs() < 1e-9 * want,
                "at {f} Hz: {got} vs {want}"
            );
        }
        assert!(p.energy_percent.iter().all(|e| e.is_finite()));
        assert_eq!(p.names, want.names);
    }
    for f in [1e300, f64::MAX, -1.0, f64::NAN] {
        let e = hem.powertrain_modes(Some(f)).unwrap_err();
        let shake_core::Error::Argument(e) = e else {
            panic!("{e:?}")
        };
        assert_eq!(e.argument, "at_hz", "{e}");
        assert!(e.message.len() < 120, "{e}");
    }
}

#[test]
fn powertrain_rotations_are_named_relative_to_the_crank_axis() {
    // Diagonal inertia: the modes are pure rotations about X, Y, Z. The one
    // about the crank axis is "roll", the one about the vertical "yaw"
    // (unless the crank is vertical), the third "pitch".
    for (crank, [about_x, about_y, about_z]) in [
        ("[0.0, 1.0, 0.0]", ["pitch", "roll", "yaw"]),
        ("[-1.0, 0.0, 0.0]", ["roll", "pitch", "yaw"]),
        ("[0.0, 0.0, 1.0]", ["yaw", "pitch", "roll"]),
    ] {
        let text = SYMMETRIC.replace(
            "inertia: {ixx: 10.0, iyy: 8.0, izz: 12.0}",
            &format!("inertia: {{ixx: 10.0, iyy: 8.0, izz: 12.0}}\n  crank_axis: {crank}"),
        );
        let p = Model::from_yaml_str(&text)
            .unwrap()
            .powertrain_modes(None)
            .unwrap();
        for (dof, word) in [(3, about_x), (4, about_y), (5, about_z)] {
            let j = (0..6)
                .find(|&j| (p.energy_percent[(dof, j)] - 100.0).abs() < 1e-6)
                .unwrap();
            assert_eq!(
                p.names[j],
                format!("powertrain {word} 100%"),
                "crank {crank}"
            );
        }
        assert!(
            p.names[p.roll_mode].starts_with("powertrain roll"),
            "{crank}"
        );
    }
    // A crank axis at 45 deg in the XY plane: the rotation about X is half
    // roll, half pitch (energy 10 theta^2 split as cos^2, sin^2).
    let text = SYMMETRIC.replace(
        "inertia: {ixx: 10.0, iyy: 8.0, izz: 12.0}",
        "inertia: {ixx: 10.0, iyy: 8.0, izz: 12.0}\n  crank_axis: [1.0, 1.0, 0.0]",
    );
    let p = Model::from_yaml_str(&text)
        .unwrap()
        .powertrain_modes(None)
        .unwrap();
    let j = (0..6)
        .find(|&j| (p.energy_percent[(3, j)] - 100.0).abs() < 1e-6)
        .unwrap();
    assert!(
        p.names[j] == "powertrain roll 50% + powertrain pitch 50%"
            || p.names[j] == "powertrain pitch 50% + powertrain roll 50%",
        "{}",
        p.names[j]
    );
    // sedan-hem: transverse engine (crank +Y); its torque-roll mode is a roll.
    let p = common::hem().powertrain_modes(None).unwrap();
    assert!(
        p.names[p.roll_mode].starts_with("powertrain roll"),
        "{:?}",
        p.names
    );
}

#[test]
fn crank_frame_is_orthonormal_and_right_handed() {
    use nalgebra::Vector3;
    use shake_core::modes::CrankFrame;
    for e in [
        Vector3::new(0.0, 1.0, 0.0),
        Vector3::new(0.3, -0.8, 0.2),
        Vector3::new(0.0, 0.0, -2.0),
        Vector3::new(1e-9, 0.0, 1.0),
    ] {
        let f = CrankFrame::new(&e);
        let r = f.matrix();
        assert!((r.transpose() * r - nalgebra::Matrix3::identity()).amax() < 1e-12);
        assert!((f.roll.cross(&f.pitch) - f.yaw).amax() < 1e-12);
        assert!((f.roll - e.normalize()).amax() < 1e-15);
        // Yaw is the vertical made orthogonal to the crank axis.
        let n = e.normalize();
        if n.z.abs() < 0.99 {
            let up = (Vector3::z() - n * n.z).normalize();
            assert!((f.yaw - up).amax() < 1e-12, "{e}: {}", f.yaw);
        }
    }
}

#[test]
fn the_dof_map_carries_each_dofs_kind() {
    use shake_core::model::{Axis, DofKind, RigidBody};
    let model = common::general();
    let dofs = model.dofs();
    assert_eq!(dofs.kinds().len(), dofs.len());
    assert_eq!(
        dofs.kind(0),
        DofKind::Translation(RigidBody::Powertrain, Axis::X)
    );
    assert_eq!(
        dofs.kind(5),
        DofKind::Rotation(RigidBody::Powertrain, Axis::Z)
    );
    assert_eq!(dofs.kind(6), DofKind::Translation(RigidBody::Body, Axis::Z));
    assert_eq!(dofs.kind(8), DofKind::Rotation(RigidBody::Body, Axis::Y));
    for (w, wheel) in model.wheels().iter().enumerate() {
        assert_eq!(dofs.kind(dofs.wheel(w)), DofKind::WheelHop(w));
        assert_eq!(dofs.wheel_name(w), wheel.name);
    }
    for (m, mount, _) in model.hydraulic_mounts() {
        assert_eq!(dofs.kind(dofs.fluid(m).unwrap()), DofKind::Fluid(m));
        assert_eq!(dofs.mount_name(m), mount.name);
    }
    // Units follow the kind: rad for the five rotations, m for the rest.
    let r = model.frequency_response(&[1.0]).unwrap();
    for i in 0..dofs.len() {
        let unit = shake_core::ResponseId::Displacement(i).unit(&r.labels);
        assert_eq!(
            unit == "rad/m",
            dofs.kind(i).is_rotation(),
            "{}",
            dofs.names()[i]
        );
    }
    assert_eq!(dofs.kinds().iter().filter(|k| k.is_rotation()).count(), 5);
}

/// An excitation's modal participation: the modal forces `phi_j . f` of the
/// mass-normalised shapes, whose static works `g_j^2 / w_j^2` add up to the
/// excitation's static work `f . K^-1 f` from a direct solve; the shares sum
/// to 100; a model without excitations is read under the unit crank torque.
#[test]
fn excitation_participation_splits_the_static_work_over_the_modes() {
    use shake_core::modes::participation;
    let with_two = format!(
        "{}excitations:\n  - {{name: crank, torque: crank}}\n  - {{name: vertical, force: [0, 0, 1], at: [0.25, -0.15, 0.80]}}\n",
        common::GENERAL
    );
    let general = Model::from_yaml_str(&with_two).unwrap();
    let hem = common::hem();
    for (model, names) in [
        (&general, vec!["crank", "vertical"]),
        (&hem, vec!["crank_torque"]),
    ] {
        let modes = model.modes().unwrap();
        let p = participation(model, &modes).unwrap();
        assert_eq!(
            p.iter().map(|x| x.excitation.as_str()).collect::<Vec<_>>(),
            names
        );
        // f from the model with the excitation (the crank torque added for hem)
        let with = if model.excitations().is_empty() {
            Model::from_yaml_str(&format!(
                "{}excitations:\n  - {{name: crank_torque, torque: crank}}\n",
                shake_core::example_yaml("sedan-hem").unwrap()
            ))
            .unwrap()
        } else {
            model.clone()
        };
        let s = shake_core::assemble(&with);
        let k = s.k.clone().lu();
        for (e, part) in p.iter().enumerate() {
            let f = s.fu.column(with.wheels().len() + e).into_owned();
            let work = f.dot(&k.solve(&f).unwrap());
            let by_modes: f64 = part
                .modal_force
                .iter()
                .zip(&modes.frequency_hz)
                .map(|(g, fj)| g * g / (std::f64::consts::TAU * fj).powi(2))
                .sum();
            assert!(
                (by_modes - work).abs() <= 1e-9 * work,
                "{}: {by_modes} vs {work}",
                part.excitation
            );
            let total: f64 = part.share_percent.iter().sum();
            assert!((total - 100.0).abs() < 1e-9, "{total}");
            assert!(part.share_percent.iter().all(|s| *s >= 0.0));
        }
    }
}

/// The kinetic-energy table in the crank frame: for the transverse crank
/// (+Y) the VCS rows permuted (x_crank = y, the pitch axis -X, z_crank = z);
/// for any crank axis each column sums to 100 and the translational share
/// is the VCS one (the mass matrix at the CoG does not couple translation
/// and rotation, and a rotation keeps lengths).
#[test]
fn the_crank_frame_energy_table_is_the_vcs_one_turned() {
    let pt = Model::example("sedan-hem")
        .unwrap()
        .powertrain_modes(None)
        .unwrap();
    let (v, c) = (&pt.energy_percent, &pt.energy_percent_crank);
    for j in 0..6 {
        for (crank_row, vcs_row) in [(0, 1), (1, 0), (2, 2), (3, 4), (4, 3), (5, 5)] {
            assert!(
                (c[(crank_row, j)] - v[(vcs_row, j)]).abs() < 1e-9,
                "mode {j}"
            );
        }
    }
    let text = shake_core::example_yaml("sedan-hem").unwrap().replace(
        "  mass: 180.0\n",
        "  mass: 180.0\n  crank_axis: [0.3, 1.0, 0.2]\n",
    );
    let tilted = Model::from_yaml_str(&text)
        .unwrap()
        .powertrain_modes(None)
        .unwrap();
    let (v, c) = (&tilted.energy_percent, &tilted.energy_percent_crank);
    for j in 0..6 {
        let total: f64 = (0..6).map(|i| c[(i, j)]).sum();
        assert!((total - 100.0).abs() < 1e-9);
        let translation = |e: &DMatrix<f64>| (0..3).map(|i| e[(i, j)]).sum::<f64>();
        assert!((translation(c) - translation(v)).abs() < 1e-9, "mode {j}");
    }
    // The crank frame moves the shares between rows: not the VCS table.
    assert!((0..6).any(|j| (c[(0, j)] - v[(1, j)]).abs() > 1e-3));
}
