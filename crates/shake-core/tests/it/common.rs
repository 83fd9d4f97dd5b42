//! Shared helpers of the integration tests: the built-in models and a
//! deliberately unsymmetric, general model (tilted mount axes, products of
//! inertia, two hydraulic mounts, tire damping) so that invariants are
//! checked away from special cases.
#![allow(dead_code)]

use shake_core::Model;

pub fn hem() -> Model {
    Model::example("sedan-hem").unwrap()
}

pub fn rubber() -> Model {
    Model::example("sedan-rubber").unwrap()
}

/// sedan-hem text with `from` replaced by `to` (must occur exactly once).
pub fn hem_text_with(from: &str, to: &str) -> String {
    let text = shake_core::example_yaml("sedan-hem").unwrap();
    assert_eq!(
        text.matches(from).count(),
        1,
        "`{from}` must occur once in sedan-hem"
    );
    text.replacen(from, to, 1)
}

pub const GENERAL: &str = r#"
name: general
body: {mass: 900.0, cog: [1.1, 0.03, 0.5], roll_inertia: 380.0, pitch_inertia: 1400.0}
powertrain:
  mass: 160.0
  cog: [-0.1, 0.08, 0.62]
  inertia: {ixx: 11.0, iyy: 8.0, izz: 10.0, ixy: 1.1, iyz: -0.7, izx: 1.9}
mounts:
  - name: a
    position: [-0.05, 0.45, 0.75]
    axes: {u: [0.8, 0.6, 0.0], w: [-0.36, 0.48, 0.8]}
    stiffness: [110.0e+3, 90.0e+3, 200.0e+3]
    damping: [80.0, 70.0, 150.0]
    hydraulic: {piston_area: 5.0e-3, track_area: 1.5e-4, track_mass: 0.0325, track_damping: 1.47, upper_compliance: 1.25e-10, lower_compliance: 5.0e-9}
  - name: b
    position: [-0.05, -0.40, 0.70]
    axes: {u: [0.8, 0.0, -0.6], w: [0.6, 0.0, 0.8]}
    stiffness: [100.0e+3, 80.0e+3, 180.0e+3]
    damping: [60.0, 60.0, 100.0]
    hydraulic: {piston_area: 4.0e-3, track_area: 1.2e-4, track_mass: 0.05, track_damping: 3.0, upper_compliance: 2.0e-10, lower_compliance: 4.0e-9}
  - name: c
    position: [-0.35, 0.02, 0.40]
    axes: {u: [1, 1, 0], w: [-1, 1, 1]}
    stiffness: [60.0e+3, 30.0e+3, 40.0e+3]
    damping: [40.0, 30.0, 30.0]
  - name: d
    position: [0.30, -0.05, 0.35]
    stiffness: [80.0e+3, 30.0e+3, 40.0e+3]
wheels:
  - {name: LF, position: [0.0, -0.77], unsprung_mass: 40.0, suspension: {stiffness: 26.0e+3, damping: 1800.0}, tire: {stiffness: 200.0e+3, damping: 150.0}}
  - {name: RF, position: [0.05, 0.74], unsprung_mass: 42.0, suspension: {stiffness: 27.0e+3, damping: 1700.0}, tire: {stiffness: 210.0e+3, damping: 100.0}}
  - {name: LR, position: [2.70, -0.76], unsprung_mass: 35.0, suspension: {stiffness: 22.0e+3, damping: 1600.0}, tire: {stiffness: 190.0e+3}}
  - {name: RR, position: [2.65, 0.78], unsprung_mass: 36.0, suspension: {stiffness: 21.0e+3, damping: 1500.0}, tire: {stiffness: 200.0e+3}}
seat_tracks:
  - {name: driver, position: [1.40, -0.37]}
  - {name: rear, position: [2.3, 0.4]}
"#;

/// Built-in example `name` without its body, wheels and seat tracks: its
/// powertrain on its mounts to rigid ground.
pub fn powertrain_only_yaml(name: &str) -> String {
    let s = shake_core::example_yaml(name).unwrap();
    let (a, b) = (s.find("\nbody:").unwrap(), s.find("\npowertrain:").unwrap());
    let s = format!("{}{}", &s[..a], &s[b..]);
    s[..s.find("\nwheels:").unwrap()].to_string() + "\n"
}

pub fn general() -> Model {
    Model::from_yaml_str(GENERAL).unwrap()
}

/// The frequency grid of `n` points from `start` with step `step`, Hz.
pub fn grid(start: f64, step: f64, n: usize) -> Vec<f64> {
    (0..n).map(|i| start + step * i as f64).collect()
}

/// sedan-hem with `n` wheels (`w0`, `w1`, ...) spread over the body's
/// footprint, each with a quarter of the sedan's suspension and tire
/// stiffness per four wheels, so the body still rides near its usual
/// frequencies: a model with many inputs, for costs that must not grow
/// with them.
pub fn many_wheels(n: usize) -> Model {
    let text = shake_core::example_yaml("sedan-hem").unwrap();
    let (head, rest) = text.split_once("wheels:\n").unwrap();
    let tail = &rest[rest.find("seat_tracks:").unwrap()..];
    let scale = 4.0 / n as f64;
    let mut wheels = String::from("wheels:\n");
    for i in 0..n {
        let x = 2.7 * (i / 2) as f64 / ((n / 2).max(2) - 1) as f64;
        let y = if i % 2 == 0 { -0.77 } else { 0.77 };
        wheels.push_str(&format!(
            "  - {{name: w{i}, position: [{x}, {y}], unsprung_mass: {m}, \
             suspension: {{stiffness: {ks}, damping: {cs}}}, tire: {{stiffness: {kt}}}}}\n",
            m = 40.0 * scale,
            ks = 26.0e+3 * scale,
            cs = 1800.0 * scale,
            kt = 200.0e+3 * scale,
        ));
    }
    Model::from_yaml_str(&format!("{head}{wheels}{tail}")).unwrap()
}
