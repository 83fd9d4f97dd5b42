//! The engine from its crank train against closed forms (inline four,
//! inline three, 90 deg cross-plane V8, 60 deg V6, balance shafts) and
//! against a discrete Fourier transform of the exact slider-crank
//! kinematics sampled in time: positions of every moving mass as vectors,
//! accelerations from the exact derivatives of `x(psi) = r cos psi +
//! sqrt(l^2 - r^2 sin^2 psi)`, the crank torque from the power balance
//! `T w = -sum m xddot . xdot`. The engine's own series never enter.

use super::common::powertrain_only_yaml;
use nalgebra::Vector3;
use num_complex::Complex64;
use shake_core::model::{Engine, EngineLoad};
use shake_core::Model;
use std::f64::consts::PI;

const M: f64 = 0.5; // kg, reciprocating mass per cylinder
const R: f64 = 0.043; // m, crank radius
const L: f64 = 0.143; // m, con-rod
const D: f64 = 0.09; // m, cylinder spacing

/// A powertrain-only model with an engine `engine:` body text (indented
/// under `engine:`) named `e`, crank along +Y, cylinders along +Z.
fn with_engine(engine: &str) -> Model {
    let text = format!(
        "{}excitations:\n  - name: e\n    engine:\n{}",
        powertrain_only_yaml("sedan-hem"),
        engine
            .lines()
            .map(|l| format!("      {l}\n"))
            .collect::<String>()
    );
    Model::from_yaml_str(&text).unwrap_or_else(|e| panic!("{e}\n{text}"))
}

fn engine(model: &Model) -> &Engine {
    &model.engines()[0]
}

fn geometry(cylinders: usize, extra: &str) -> String {
    format!(
        "cylinders: {cylinders}\ncrank_radius: {R}\ncon_rod_length: {L}\n\
         reciprocating_mass: {M}\ncylinder_spacing: {D}\n{extra}"
    )
}

/// The exact load of `e` at crank angle `theta` per w^2 (w = 1 rad/s):
/// force and moment about the crank's centre on the powertrain.
fn exact(e: &Engine, theta: f64) -> (Vector3<f64>, Vector3<f64>) {
    let x = e.crank_axis;
    let c = e.cylinder_axis;
    let s = x.cross(&c);
    let dir = |b: f64| c * b.cos() + s * b.sin();
    let (r, l) = (e.crank_radius, e.con_rod_length);
    let mut f = Vector3::zeros();
    let mut m = Vector3::zeros();
    let mut torque = 0.0;
    for cyl in &e.cylinders {
        let psi = theta + cyl.pin_angle - cyl.axis_angle;
        let d = l * l - r * r * psi.sin().powi(2);
        let g = r * r * psi.sin() * psi.cos();
        let dx = -r * psi.sin() - g / d.sqrt();
        let ddx = -r * psi.cos() - r * r * (2.0 * psi).cos() / d.sqrt() - g * g / d.powf(1.5);
        let axis = dir(cyl.axis_angle);
        let position = x * cyl.position;
        let recip = -e.reciprocating_mass * ddx * axis;
        let rot = e.rotating_mass * r * dir(theta + cyl.pin_angle);
        f += recip + rot;
        m += position.cross(&(recip + rot));
        torque += -e.reciprocating_mass * ddx * dx;
    }
    for b in &e.balance_masses {
        let k = b.mass * b.radius * b.speed * b.speed;
        let force = k * dir(b.speed * theta + b.angle);
        f += force;
        m += (x * b.position).cross(&force);
    }
    m -= x * torque;
    (f, m)
}

/// The phasors at whole order `n` of [`exact`], by a DFT of 512 samples a revolution.
fn dft(e: &Engine, n: usize) -> EngineLoad {
    let samples = 512;
    let mut out = EngineLoad {
        force: Vector3::from_element(Complex64::new(0.0, 0.0)),
        moment: Vector3::from_element(Complex64::new(0.0, 0.0)),
    };
    for k in 0..samples {
        let theta = 2.0 * PI * k as f64 / samples as f64;
        let (f, m) = exact(e, theta);
        let w = Complex64::from_polar(2.0 / samples as f64, -(n as f64) * theta);
        out.force += f.map(|v| w * v);
        out.moment += m.map(|v| w * v);
    }
    out
}

fn assert_close(got: &EngineLoad, want: &EngineLoad, scale: f64, what: &str) {
    let g = got.inputs();
    let w = want.inputs();
    for i in 0..6 {
        assert!(
            (g[i] - w[i]).norm() <= 1e-10 * scale,
            "{what}, input {i}: {} vs {}",
            g[i],
            w[i]
        );
    }
}

fn norm(v: &Vector3<Complex64>) -> f64 {
    v.iter().map(|x| x.norm_sqr()).sum::<f64>().sqrt()
}

/// Every engine of the closed forms against the DFT of its exact kinematics,
/// orders 1 to 8.
#[test]
fn every_layout_matches_the_dft_of_its_exact_kinematics() {
    let layouts = [
        geometry(4, "crank_angles_deg: [0, 180, 180, 0]\nrotating_mass: 0.7"),
        geometry(3, "firing_order: [1, 3, 2]\nrotating_mass: 0.3"),
        geometry(
            8,
            "layout: v\nbank_angle_deg: 90\nfiring_order: [1, 8, 4, 3, 6, 5, 7, 2]",
        ),
        geometry(
            6,
            "layout: v\nbank_angle_deg: 60\nfiring_order: [1, 2, 3, 4, 5, 6]",
        ),
        geometry(
            2,
            "layout: flat\ncrank_angles_deg: [0, 180]\nrotating_mass: 0.2",
        ),
        geometry(
            4,
            "crank_angles_deg: [0, 180, 180, 0]\nbalance_masses:\n  \
             - {mass: 1.2, radius: 0.02, speed: 2, angle_deg: 30, position: 0.1}\n  \
             - {mass: 1.2, radius: 0.02, speed: -2, angle_deg: -30, position: -0.1}",
        ),
    ];
    for text in &layouts {
        let model = with_engine(text);
        let e = engine(&model);
        let scale = M * R * (1.0 + D);
        for n in 1..=8 {
            assert_close(
                &e.inertia(n as f64),
                &dft(e, n),
                scale,
                &format!("{text}\norder {n}"),
            );
        }
    }
}

/// An inline four: primary forces and moments balanced, the second-order
/// force `4 m r w^2 (lambda + lambda^3/4 + 15 lambda^5/128 + 35 lambda^7/512
/// ...)` along the cylinders, in phase with cylinder 1's top dead centre.
#[test]
fn inline_four_has_only_its_second_order_force() {
    let model = with_engine(&geometry(
        4,
        "firing_order: [1, 3, 4, 2]\nrotating_mass: 0.7",
    ));
    let e = engine(&model);
    let first = e.inertia(1.0);
    assert!(norm(&first.force) < 1e-15 && norm(&first.moment) < 1e-15);
    let lambda = R / L;
    let series = lambda
        + lambda.powi(3) / 4.0
        + 15.0 * lambda.powi(5) / 128.0
        + 35.0 * lambda.powi(7) / 512.0;
    let want = 4.0 * M * R * series;
    let second = e.inertia(2.0);
    // +Z, real: at crank angle 0 the force is largest and upward.
    // The next term is O(lambda^9).
    assert!(
        (second.force.z - want).norm() < 4.0 * M * R * 0.1 * lambda.powi(9),
        "{} vs {want}",
        second.force.z
    );
    assert!(second.force.x.norm() < 1e-15 && second.force.y.norm() < 1e-15);
    // No pitching moment: the crank is mirror-symmetric.
    let m = second.moment;
    assert!(m.x.norm() < 1e-15 && m.z.norm() < 1e-15);
    // The second-order roll torque reacts 4 m r^2 w^2 (1/2) sin(2 theta) to leading order.
    let roll = -m.y.im / (4.0 * M * R * R / 2.0);
    assert!((roll - 1.0).abs() < lambda * lambda, "{roll}");
    // The third order: none (only even orders of the reciprocating masses reach a four).
    assert!(norm(&e.inertia(3.0).force) < 1e-15);
    // An order far beyond the series: exactly nothing, at bounded cost.
    let far = e.inertia(1e8);
    assert!(norm(&far.force) == 0.0 && norm(&far.moment) == 0.0);
}

/// An inline three: forces balanced at orders 1 and 2, a primary rocking
/// moment `sqrt(3) m r w^2 d` and a secondary one `sqrt(3) m r w^2 d
/// (lambda + lambda^3/4 + ...)`, both about the lateral axis.
#[test]
fn inline_three_rocks_at_orders_one_and_two() {
    let model = with_engine(&geometry(3, "firing_order: [1, 3, 2]"));
    let e = engine(&model);
    let lambda = R / L;
    for (n, want) in [
        (1.0, 3f64.sqrt() * M * R * D),
        (
            2.0,
            3f64.sqrt()
                * M
                * R
                * D
                * (lambda
                    + lambda.powi(3) / 4.0
                    + 15.0 * lambda.powi(5) / 128.0
                    + 35.0 * lambda.powi(7) / 512.0),
        ),
    ] {
        let load = e.inertia(n);
        assert!(norm(&load.force) < 1e-15, "order {n}: {:?}", load.force);
        // Lateral axis s = x cross c = Y cross Z = +X.
        let rocking = load.moment.x.norm();
        assert!(
            (rocking - want).abs() < 0.1 * want * lambda.powi(8),
            "order {n}: {rocking} vs {want}"
        );
        assert!(load.moment.z.norm() < 1e-15);
    }
}

/// A 90 deg cross-plane V8: each throw's two pistons act at the first order
/// like a mass `m` turning with the pin, so the primary couple turns too,
/// `sqrt(10) m r w^2 d`, of constant size (equal X and Z phasors 90 deg
/// apart); the second order is balanced in force and moment.
#[test]
fn cross_plane_v8_has_a_turning_primary_couple_only() {
    let model = with_engine(&geometry(
        8,
        "layout: v\nbank_angle_deg: 90\nfiring_order: [1, 8, 4, 3, 6, 5, 7, 2]",
    ));
    let e = engine(&model);
    let pins: Vec<f64> = e
        .cylinders
        .iter()
        .map(|c| c.pin_angle.to_degrees().rem_euclid(360.0))
        .collect();
    for pair in pins.chunks(2) {
        assert!((pair[0] - pair[1]).abs() < 1e-9, "shared pins: {pins:?}");
    }
    let first = e.inertia(1.0);
    assert!(norm(&first.force) < 1e-14);
    let want = 10f64.sqrt() * M * R * D;
    let (mx, mz) = (first.moment.x, first.moment.z);
    assert!(
        (mx.norm() - want).abs() < 1e-12 && (mz.norm() - want).abs() < 1e-12,
        "{mx} {mz}"
    );
    assert!(
        (mx * Complex64::new(0.0, 1.0) - mz).norm() < 1e-12
            || (mx * Complex64::new(0.0, -1.0) - mz).norm() < 1e-12
    );
    let second = e.inertia(2.0);
    assert!(norm(&second.force) < 1e-14 && second.moment.x.norm() + second.moment.z.norm() < 1e-14);
}

/// A 60 deg V6 firing evenly: forces balanced at orders 1 and 2; rocking
/// moments remain (their values come from the DFT test).
#[test]
fn sixty_degree_v6_balances_its_forces() {
    let model = with_engine(&geometry(
        6,
        "layout: v\nbank_angle_deg: 60\nfiring_order: [1, 2, 3, 4, 5, 6]",
    ));
    let e = engine(&model);
    for n in [1.0, 2.0] {
        let load = e.inertia(n);
        assert!(norm(&load.force) < 1e-14, "order {n}");
        assert!(norm(&load.moment) > 1e-4 * M * R * D, "order {n}");
    }
}

/// Two counter-rotating masses at twice crank speed, each of unbalance
/// `F_2 / (2 (2 w)^2)`, cancel an inline four's second-order force.
#[test]
fn lanchester_shafts_cancel_the_second_order_force() {
    let bare = with_engine(&geometry(4, "crank_angles_deg: [0, 180, 180, 0]"));
    let f2 = engine(&bare).inertia(2.0).force.z.re;
    let radius = 0.02;
    let mass = f2 / (2.0 * 4.0 * radius);
    let model = with_engine(&geometry(
        4,
        &format!(
            "crank_angles_deg: [0, 180, 180, 0]\nbalance_masses:\n  \
             - {{mass: {mass}, radius: {radius}, speed: 2, angle_deg: 180}}\n  \
             - {{mass: {mass}, radius: {radius}, speed: -2, angle_deg: 180}}"
        ),
    ));
    let second = engine(&model).inertia(2.0);
    assert!(norm(&second.force) < 1e-12 * f2, "{:?}", second.force);
}

/// The gas torque on the crank reacts on the powertrain about the crank
/// axis, scaled by its table and phased; the inertia part grows with w^2.
#[test]
fn load_adds_the_gas_torque_reaction_and_scales_inertia_with_speed() {
    let model = with_engine(&geometry(
        4,
        "firing_order: [1, 3, 4, 2]\ngas_torque:\n  \
         - {order: 2, amplitude: [40, 80], rpm: [600, 1200], phase_deg: 90}\n  \
         - {order: 0.5, amplitude: 5}",
    ));
    let e = engine(&model);
    let rpm = 900.0;
    let w = 2.0 * PI * rpm / 60.0;
    let load = e.load(2.0, rpm).unwrap();
    let inertia = e.inertia(2.0);
    let gas = Complex64::from_polar(60.0, PI / 2.0);
    assert!((load.force.z - inertia.force.z * w * w).norm() < 1e-9);
    assert!((load.moment.y - (inertia.moment.y * w * w - gas)).norm() < 1e-9);
    let half = e.load(0.5, rpm).unwrap();
    assert!((half.moment.y + 5.0).norm() < 1e-12 && norm(&half.force) == 0.0);
    let err = e.load(2.0, 1500.0).unwrap_err();
    assert!(err.message.contains("600-1200 rpm"), "{err}");
}

/// Bad engine fields name their path.
#[test]
fn bad_engine_fields_name_their_path() {
    let base = powertrain_only_yaml("sedan-hem");
    for (engine, path, needle) in [
        ("cylinders: 4.5\nstroke: 0.08\ncon_rod_length: 0.14\nreciprocating_mass: 1\nfiring_order: [1,3,4,2]", "engine.cylinders", "whole number"),
        ("cylinders: 4\nstroke: 0.08\ncon_rod_length: 0.03\nreciprocating_mass: 1\nfiring_order: [1,3,4,2]", "engine.con_rod_length", "too short"),
        ("cylinders: 4\nstroke: 0.08\ncon_rod_length: 0.14\nreciprocating_mass: 1\nfiring_order: [1,3,3,2]", "engine.firing_order[2]", "once"),
        ("cylinders: 3\nlayout: v\nbank_angle_deg: 60\nstroke: 0.08\ncon_rod_length: 0.14\nreciprocating_mass: 1\nfiring_order: [1,3,2]", "engine.cylinders", "even"),
        ("cylinders: 4\nlayout: v\nstroke: 0.08\ncon_rod_length: 0.14\nreciprocating_mass: 1\nfiring_order: [1,3,4,2]", "engine.bank_angle_deg", "bank angle"),
        ("cylinders: 2\nstroke: 0.08\ncon_rod_length: 0.14\nreciprocating_mass: 1\ncrank_angles_deg: [0]", "engine.crank_angles_deg", "one angle per cylinder"),
        ("cylinders: 2\nstroke: 0.08\ncon_rod_length: 0.14\nreciprocating_mass: 1\ncrank_angles_deg: [0, 180]\ncylinder_axis: [0, 1, 0]", "engine.cylinder_axis", "crank axis"),
        ("cylinders: 1\nstroke: 0.08\ncon_rod_length: 0.14\nreciprocating_mass: 1\ngas_torque: [{order: 2, amplitude: [1, 2]}]", "engine.gas_torque[0].rpm", "rpm"),
        ("cylinders: 1\nstroke: 0.08\ncon_rod_length: 0.14\nreciprocating_mass: 1\nbalance_masses: [{mass: 1, radius: 0.1, speed: 0}]", "engine.balance_masses[0].speed", "not zero"),
        ("cylinders: 1\nstroke: 0.08\ncon_rod_length: 0.14\nreciprocating_mass: -1", "engine.reciprocating_mass", ">= 0"),
    ] {
        let text = format!(
            "{base}excitations:\n  - name: e\n    engine:\n{}",
            engine.lines().map(|l| format!("      {l}\n")).collect::<String>()
        );
        let err = Model::from_yaml_str(&text).unwrap_err();
        assert_eq!(err.path, format!("excitations[0].{path}"), "{err}");
        assert!(err.message.contains(needle), "{err}");
        assert!(err.line.is_some(), "{err}");
    }
}

/// An engine lowers into six inputs named after it; the file's units apply.
#[test]
fn an_engine_is_six_inputs_and_honours_units() {
    let model = with_engine(&geometry(1, ""));
    let names = model.input_names();
    let tail: Vec<&str> = names
        .iter()
        .rev()
        .take(6)
        .rev()
        .map(|s| s.as_str())
        .collect();
    assert_eq!(tail, ["e.fx", "e.fy", "e.fz", "e.mx", "e.my", "e.mz"]);
    let e = engine(&model);
    assert!((e.crank_radius - R).abs() < 1e-15 && (e.con_rod_length - L).abs() < 1e-15);
    // In millimetres and grams the engine is the same.
    let text = format!(
        "units: {{length: mm}}\n{}excitations:\n  - name: e\n    engine:\n      cylinders: 1\n      \
         stroke: {}\n      con_rod_length: {}\n      reciprocating_mass: {M}\n      \
         cylinder_spacing: 90\n      at: [0, 10, 0]\n",
        powertrain_only_yaml("sedan-hem"),
        2.0 * R * 1e3,
        L * 1e3
    );
    let mm = Model::from_yaml_str(&text).unwrap_or_else(|e| panic!("{e}"));
    let e = engine(&mm);
    assert!((e.crank_radius - R).abs() < 1e-15 && (e.con_rod_length - L).abs() < 1e-15);
    // `at: [0, 10, 0]` mm is 0.01 m along Y (not 10 m, and not the CoG default).
    assert!(
        (e.at - Vector3::new(0.0, 0.01, 0.0)).norm() < 1e-15,
        "{}",
        e.at
    );
}

/// An order response of an engine is the sum of its six inputs' unit
/// responses (a frequency sweep of the whole model) weighted by the
/// engine's load at each rpm, times the load's factor and phase; the
/// engine is the model's default load.
#[test]
fn an_engine_order_response_weights_its_six_inputs_with_its_load() {
    use shake_core::{Amplitude, Load, ResponseId};
    let model = Model::example("sedan-hem-i4").unwrap();
    assert_eq!(shake_core::load_names(&model), ["i4"]);
    assert_eq!(shake_core::default_excitation(&model, None).unwrap(), "i4");
    let rpm = [700.0, 1400.0, 2900.0];
    let (order, factor, phase) = (2.0, 1.5, 30.0);
    let go_on = |_: usize| std::ops::ControlFlow::Continue(());
    let load = Load {
        excitation: "i4".into(),
        amplitude: Amplitude::Constant(factor),
        phase_deg: phase,
    };
    let r = shake_core::order_response_of_loads(&model, &rpm, order, &[load], &go_on).unwrap();
    assert_eq!(r.loads[0].kind, shake_core::LoadKind::Engine);
    let f: Vec<f64> = rpm.iter().map(|x| order * x / 60.0).collect();
    let full = model.frequency_response(&f).unwrap();
    let e = model.engine("i4").unwrap();
    let first = model.wheels().len() + e.first_excitation;
    let ids = [
        ResponseId::parse("accel:seat.driver", &full.labels).unwrap(),
        ResponseId::parse("force:mount.right.w", &full.labels).unwrap(),
        ResponseId::parse("moment:body.resultant.y", &full.labels).unwrap(),
    ];
    for (i, &x) in rpm.iter().enumerate() {
        let weights = e.load(order, x).unwrap().inputs();
        let scale = Complex64::from_polar(factor, phase.to_radians());
        for id in ids {
            let own = ResponseId::parse(&id.name(&full.labels), r.labels()).unwrap();
            let want: Complex64 = (0..6)
                .map(|k| weights[k] * full.value(id, i, first + k))
                .sum::<Complex64>()
                * scale;
            let got = r.value(own, i);
            assert!(
                (got - want).norm() <= 1e-9 * want.norm(),
                "{} at {x} rpm: {got} vs {want}",
                id.name(&full.labels)
            );
            assert!(want.norm() > 0.0);
        }
    }
    // A gas-torque table that does not reach the rpm asked is an argument error naming it.
    let low = Load {
        excitation: "i4".into(),
        amplitude: Amplitude::Constant(1.0),
        phase_deg: 0.0,
    };
    let err =
        shake_core::order_response_of_loads(&model, &[500.0], 2.0, &[low], &go_on).unwrap_err();
    assert!(err.to_string().contains("600-6000 rpm"), "{err}");
}
