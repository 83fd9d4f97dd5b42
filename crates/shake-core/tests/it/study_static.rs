//! Static study metrics: `deflection:<mount>:<axis>:<case>` and
//! `load:...` equal the static analysis, and their analytic gradients
//! (the implicit function theorem on the equilibrium, curves included)
//! equal central differences of the metric for every kind of parameter
//! that moves them: mount rates (linear and on a curve axis, where it
//! changes nothing), positions, the powertrain's mass and CoG, a hydraulic
//! field.

use crate::study_common::assert_gradient_is_central_differences;
use shake_core::statics::{cases, static_response, Field, Support};
use shake_core::{Model, Study};

const METRICS: [&str; 7] = [
    "deflection:left:w:gravity",
    "load:left:w:drive_1st",
    "deflection:rear:u:drive_1st",
    "load:front:w:gravity",
    "load:right:w:gravity",
    "deflection:right:u:coast",
    "load:rear:u:coast",
];

const PARAMS: [&str; 9] = [
    "mounts.left.stiffness.w",
    "mounts.front.stiffness.w",
    "mounts.rear.position.x",
    "mounts.left.position.z",
    "powertrain.mass",
    "powertrain.cog.x",
    "powertrain.cog.z",
    "mounts.right.hydraulic.lower_compliance",
    "mounts.right.stiffness.w",
];

fn study(model: &Model) -> Study {
    let f: Vec<f64> = (0..=10).map(|i| 1.0 + i as f64).collect();
    Study::new(model, &PARAMS, &METRICS, &f, (2.0, 10.0)).unwrap()
}

#[test]
fn static_metrics_are_the_static_analysis() {
    let model = Model::example("sedan-hem-i4").unwrap();
    let s = study(&model);
    let v = s.evaluate_one(&s.base_values()).unwrap();
    let c = cases(&model, Field::Gravity, &[], &["drive_1st", "coast"]).unwrap();
    let r = static_response(&model, &c, Support::BodyHeld).unwrap();
    let expected = [
        r.mount_deflection[[0, 1, 2]],
        r.mount_load[[1, 1, 2]],
        r.mount_deflection[[1, 3, 0]],
        r.mount_load[[0, 2, 2]],
        r.mount_load[[0, 0, 2]],
        r.mount_deflection[[2, 0, 0]],
        r.mount_load[[2, 3, 0]],
    ];
    assert_eq!(v, expected);
    let units: Vec<String> = s.metrics().iter().map(|m| m.unit(&model)).collect();
    assert_eq!(units, ["m", "N", "m", "N", "N", "m", "N"]);
    assert_eq!(s.metric_names(), METRICS);
}

#[test]
fn static_gradients_are_the_central_differences() {
    let model = Model::example("sedan-hem-i4").unwrap();
    let s = study(&model);
    let v = s.base_values();
    // Within 1e-6 of the row's largest elasticity (the central differences'
    // own rounding on the static solve).
    let g = assert_gradient_is_central_differences(&s, 1e-6);
    let np = PARAMS.len();
    // The left mount's w follows its curve: its `stiffness` moves no static
    // result (to rounding).
    let m0 = s.evaluate_one(&v).unwrap();
    for i in [0, 1] {
        assert!(
            (g[i * np].abs() * v[0]) <= 1e-12 * m0[i].abs(),
            "{}",
            METRICS[i]
        );
    }
    // The front mount's linear rate moves its own load in gravity.
    assert!(g[3 * np + 1].abs() > 0.0);
}

#[test]
fn bad_static_metrics_name_what_is_wrong() {
    let model = Model::example("sedan-hem-i4").unwrap();
    let f = [1.0, 2.0];
    for (metric, needle) in [
        ("deflection:nope:w:gravity", "unknown mount `nope`"),
        ("deflection:left:x:gravity", "unknown axis `x`"),
        (
            "load:left:w:uphill",
            "no load case `uphill`; `gravity` or one of the model's: drive_1st, coast",
        ),
        (
            "load:left:w",
            "expected deflection:<mount>:<u|v|w>:<load case>",
        ),
    ] {
        let e = Study::new(&model, &["powertrain.mass"], &[metric], &f, (1.0, 2.0)).unwrap_err();
        assert!(e.to_string().contains(needle), "{metric}: {e}");
    }
}
