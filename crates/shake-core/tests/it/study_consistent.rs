//! Consistent-mode metrics (`powertrain_hz:<mode>:consistent`,
//! `decoupling:<mode>:consistent`): their values are the consistent modes
//! of the modal analysis, and their gradients (the implicit function
//! theorem on `(K6(w) - w^2 M6) phi = 0` at each mode's own frequency)
//! equal central differences, for a hydraulic mount's fields (which the
//! static metrics cannot see), rates, positions and inertia, on a viscous
//! and a hysteretic model.

use crate::study_common::assert_gradient_is_central_differences;
use shake_core::modes::ModeStiffness;
use shake_core::{Model, Study};

const METRICS: [&str; 6] = [
    "powertrain_hz:z:consistent",
    "powertrain_hz:roll:consistent",
    "decoupling:z:consistent",
    "decoupling:roll:consistent",
    "powertrain_hz:z",
    "decoupling:z",
];

const PARAMS: [&str; 7] = [
    "mounts.right.hydraulic.track_mass",
    "mounts.right.hydraulic.lower_compliance",
    "mounts.right.stiffness.w",
    "mounts.left.stiffness.w",
    "mounts.front.position.x",
    "powertrain.mass",
    "powertrain.inertia.ixx",
];

fn study(model: &Model) -> Study {
    let f: Vec<f64> = (0..=10).map(|i| 1.0 + i as f64).collect();
    Study::new(model, &PARAMS, &METRICS, &f, (2.0, 10.0)).unwrap()
}

#[test]
fn consistent_metrics_are_the_consistent_modes() {
    let model = Model::example("sedan-hem").unwrap();
    let s = study(&model);
    let v = s.evaluate_one(&s.base_values()).unwrap();
    let pm = model
        .powertrain_modes_with(ModeStiffness::Consistent)
        .unwrap();
    let z = (0..6)
        .max_by(|&a, &b| pm.energy_percent[(2, a)].total_cmp(&pm.energy_percent[(2, b)]))
        .unwrap();
    assert_eq!(v[0], pm.frequency_hz[z]);
    assert_eq!(v[1], pm.frequency_hz[pm.roll_mode]);
    assert_eq!(v[2], pm.energy_percent[(2, z)]);
    // At its own frequency the hydraulic mount's storage rate is not K*(0):
    // the bounce mode moves, and decouples (98 % against 64 % static).
    assert!((v[0] - v[4]).abs() > 0.1 && v[2] > v[5] + 20.0, "{v:?}");
    assert_eq!(s.metric_names(), METRICS);
}

#[test]
fn consistent_gradients_are_the_central_differences() {
    for name in ["sedan-hem", "sedan-hem-hysteretic"] {
        let model = Model::example(name).unwrap();
        let g = assert_gradient_is_central_differences(&study(&model), 2e-5);
        let np = PARAMS.len();
        // The hydraulic fields move the consistent modes (not the static ones).
        assert!(g[0].abs() > 0.0, "{name}");
        assert_eq!(g[4 * np], 0.0, "{name}: static bounce by track_mass");
    }
}
