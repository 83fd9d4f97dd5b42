//! Modes against closed forms and invariants: a mass on a spring; a damped
//! single-DOF system's `w_d = w_n sqrt(1 - zeta^2)` and an overdamped one
//! reported as such; a symmetric rigid body on four identical mounts at its
//! CoG height (bounce, roll, pitch, fore-aft, lateral, yaw in closed form);
//! orthogonality of shapes in M and K; energy columns summing to 100; the
//! torque roll axis of a diagonal inertia tensor being the crank axis; and
//! the condensed hydraulic mount equal to a rubber mount of its (static or
//! reference-frequency) axial stiffness.

mod common;

use nalgebra::DMatrix;
use shake_core::modes::{damped, undamped};
use shake_core::Model;
use std::f64::consts::TAU;

#[test]
fn mass_on_a_spring() {
    let (m, k) = (
        DMatrix::from_element(1, 1, 3.0),
        DMatrix::from_element(1, 1, 1.2e4),
    );
    let (f, phi) = undamped(&m, &k);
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
  - {name: fl, position: [-0.3, -0.4, 0.6], stiffness: [20.0e3, 30.0e3, 150.0e3]}
  - {name: fr, position: [-0.3, 0.4, 0.6], stiffness: [20.0e3, 30.0e3, 150.0e3]}
  - {name: rl, position: [0.3, -0.4, 0.6], stiffness: [20.0e3, 30.0e3, 150.0e3]}
  - {name: rr, position: [0.3, 0.4, 0.6], stiffness: [20.0e3, 30.0e3, 150.0e3]}
wheels:
  - {name: LF, position: [0.0, -0.77], unsprung_mass: 40.0, suspension: {stiffness: 26.0e3}, tire: {stiffness: 200.0e3}}
  - {name: RF, position: [0.0, 0.77], unsprung_mass: 40.0, suspension: {stiffness: 26.0e3}, tire: {stiffness: 200.0e3}}
  - {name: LR, position: [2.0, -0.77], unsprung_mass: 40.0, suspension: {stiffness: 26.0e3}, tire: {stiffness: 200.0e3}}
  - {name: RR, position: [2.0, 0.77], unsprung_mass: 40.0, suspension: {stiffness: 26.0e3}, tire: {stiffness: 200.0e3}}
"#;

#[test]
fn symmetric_rigid_body_on_four_mounts() {
    let model = Model::from_yaml_str(SYMMETRIC).unwrap();
    let p = model.powertrain_modes(None).unwrap();
    let (ku, kv, kw, a, b) = (20.0e3, 30.0e3, 150.0e3, 0.3f64, 0.4f64);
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
    assert!(p.roll_axis_angle_deg < 1e-6 && p.names[p.roll_mode].starts_with("powertrain pitch"));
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

#[test]
fn lightly_damped_modes_sit_near_their_undamped_frequency() {
    let modes = common::hem().modes().unwrap();
    for j in 0..modes.frequency_hz.len() {
        let (f, fd, z) = (
            modes.frequency_hz[j],
            modes.damped_frequency_hz[j],
            modes.damping_ratio[j],
        );
        if z < 0.05 {
            assert!(
                (fd - f).abs() < 0.02 * f,
                "mode {j} {}: {f} vs damped {fd}",
                modes.names[j]
            );
        }
    }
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
    assert_eq!(e.argument, "at_hz");
    assert!(model.powertrain_modes(Some(f_fluid * 1.01)).is_ok());
}
