//! Helpers of the study tests: a rich test model, every parameter of a
//! model, and the model with one parameter moved through `apply`
//! (validated like a file).
#![allow(dead_code)]

use shake_core::study::param::{apply, Parameter, Target};
use shake_core::{Model, ModelError};

/// The general test model with a loss-factor mount, a link with a loss
/// factor and a force excitation at a powertrain point.
pub fn rich() -> Model {
    let text = super::common::GENERAL.replace(
        "    stiffness: [60.0e+3, 30.0e+3, 40.0e+3]\n    damping: [40.0, 30.0, 30.0]\n",
        "    stiffness: [60.0e+3, 30.0e+3, 40.0e+3]\n    loss_factor: [0.12, 0.08, 0.2]\n",
    );
    let text = format!(
        "{text}links:\n  - {{name: strut, powertrain_point: [0.25, 0.02, 0.45], body_point: [0.55, -0.03, 0.40], stiffness: 3.0e5, damping: 40.0, loss_factor: 0.15}}\n\
         excitations:\n  - name: push\n    force: [0.3, -0.2, 0.93]\n    at: [-0.05, 0.1, 0.70]\n"
    );
    let m = Model::from_yaml_str(&text).unwrap();
    assert!(m.is_frequency_dependent() && !m.links().is_empty());
    m
}

/// The study's analytic gradient at its base design equals its central
/// differences (relative step 1e-6): in elasticity units (a metric's change
/// per relative change of a parameter), within `tol` of the row's largest.
/// Returns the analytic gradient (row-major, metrics by parameters).
pub fn assert_gradient_is_central_differences(study: &shake_core::Study, tol: f64) -> Vec<f64> {
    let v = study.base_values();
    let g = study.gradient(&v).unwrap();
    let fd = study.gradient_fd(&v, 1e-6).unwrap();
    let np = v.len();
    for (i, m) in study.metric_names().iter().enumerate() {
        let el = |x: &[f64], j: usize| x[i * np + j] * v[j];
        let scale = (0..np).map(|j| el(&fd.values, j).abs()).fold(0.0, f64::max);
        for (j, p) in study.params().iter().enumerate() {
            let (a, b) = (el(&g.values, j), el(&fd.values, j));
            assert!(
                (a - b).abs() <= tol * scale,
                "{m} by {}: analytic {a:e}, central {b:e} (elasticities; row {scale:e})",
                p.path()
            );
        }
    }
    g.values
}

/// Every parameter of `model` (every path of `Parameter::all`).
pub fn params(model: &Model) -> Vec<Parameter> {
    Parameter::all(model)
        .iter()
        .map(|p| Parameter::parse(p, model).unwrap())
        .collect()
}

/// Every target of `model`.
pub fn targets(model: &Model) -> Vec<Target> {
    params(model).iter().map(Parameter::target).collect()
}

fn param_of(model: &Model, target: Target) -> Parameter {
    params(model)
        .into_iter()
        .find(|p| p.target() == target)
        .unwrap()
}

/// `model` with `target` moved by `delta` (SI).
pub fn try_moved(model: &Model, target: Target, delta: f64) -> Result<Model, ModelError> {
    let p = param_of(model, target);
    let v = p.value(model) + delta;
    apply(model, &[p], &[v])
}

pub fn moved(model: &Model, target: Target, delta: f64) -> Model {
    try_moved(model, target, delta).unwrap()
}

/// `(model at +h, model at -h, 2 h)`; a parameter at zero that may not go
/// negative (a damping) is differenced forward, `(model at +2h, model, 2 h)`.
pub fn pair(model: &Model, target: Target, h: f64) -> (Model, Model, f64) {
    match try_moved(model, target, -h) {
        Ok(minus) => (moved(model, target, h), minus, 2.0 * h),
        Err(_) => (moved(model, target, 2.0 * h), model.clone(), 2.0 * h),
    }
}

/// The scale of `target` in `model` (SI): its value; 1 m for lengths, 10
/// kg m^2 for products of inertia and 100 for a zero damping.
pub fn value(model: &Model, target: Target) -> f64 {
    match target {
        Target::MountPosition { .. } | Target::PowertrainCog { .. } | Target::BodyCog { .. } => 1.0,
        _ => {
            let v = param_of(model, target).value(model).abs();
            if v == 0.0 {
                if matches!(target, Target::PowertrainInertia { .. }) {
                    10.0
                } else {
                    100.0
                }
            } else {
                v
            }
        }
    }
}
