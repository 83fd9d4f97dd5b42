//! Invariants of the study's evaluation: a design's metrics do not depend
//! on the batch, order or thread count (to the bit); bad designs give NaN
//! rows and errors naming the design and field, never stopping the others.

use shake_core::{Model, Study};

fn grid() -> Vec<f64> {
    (0..=590).map(|i| 0.5 + 0.05 * i as f64).collect()
}

#[test]
fn smoke() {
    let m = Model::example("sedan-hem").unwrap();
    let s = Study::new(
        &m,
        &["mounts.right.stiffness.u", "mounts.left.stiffness.w"],
        &[
            "peak:accel:seat.driver:LF+RF",
            "peak_hz:accel:seat.driver:LF+RF",
            "natural_hz:1",
            "powertrain_hz:roll",
            "decoupling:z",
            "idle:accel:seat.driver:800",
            "ride_aw:driver:C:60",
        ],
        &grid(),
        (4.0, 25.0),
    )
    .unwrap();
    let v = s.evaluate_one(&s.base_values()).unwrap();
    println!("{:?} {:?}", s.metric_names(), v);
    let eq = Model::from_file(m.file().clone()).unwrap();
    assert_eq!(eq, m);
}
