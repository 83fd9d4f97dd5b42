//! A powertrain-only model (mounts on rigid ground) through the CLI:
//! `check` lists its 7 DOFs and says it has no road inputs, `modes` gives the
//! core's modes and the full vehicle's powertrain mounting-system table, and
//! `run` refuses it with exit 2 (no inputs to respond to), writing nothing.

use crate::common;
use common::*;

#[test]
fn check_modes_and_run() {
    let t = tmp();
    write(t.path(), "pt.yaml", &powertrain_only_yaml());
    let r = shake(t.path(), &["check", "pt.yaml"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(r.stdout.contains("degrees of freedom (7):"), "{}", r.stdout);
    assert!(r
        .stdout
        .contains("powertrain-only model: the mounts attach to rigid ground"));

    let r = shake(t.path(), &["modes", "pt.yaml", "--json"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let doc: serde_json::Value = serde_json::from_str(&r.stdout).unwrap();
    assert_eq!(doc["modes"].as_array().unwrap().len(), 7);
    let full = shake(t.path(), &["modes", "example:sedan-hem", "--json"]);
    let full: serde_json::Value = serde_json::from_str(&full.stdout).unwrap();
    assert_eq!(doc["powertrain"]["names"], full["powertrain"]["names"]);
    let (a, b) = (
        doc["powertrain"]["frequency_hz"].as_array().unwrap(),
        full["powertrain"]["frequency_hz"].as_array().unwrap(),
    );
    for (a, b) in a.iter().zip(b) {
        let (a, b) = (a.as_f64().unwrap(), b.as_f64().unwrap());
        assert!((a - b).abs() <= 1e-9 * b);
    }

    let r = shake(t.path(), &["run", "pt.yaml", "--out", "o"]);
    assert_eq!(r.code, 2);
    assert!(
        r.stderr
            .starts_with("error: pt.yaml: model `sedan-hem` has no inputs"),
        "{}",
        r.stderr
    );
    assert!(!t.path().join("o").exists());
}
