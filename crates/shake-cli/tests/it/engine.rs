//! `shake-cli engine` and `idle` of an engine given by its crank train:
//! the printed and JSON orders are the core's `Engine::load` (CLI = Rust),
//! the second-order force against the closed form `4 m r w^2 (lambda +
//! lambda^3/4 + ...)`; `idle --excitation i4` is the core's order response
//! of the engine; bad input (no engine, an unknown one, a gas-torque table
//! that does not reach the rpm) exits with code 2.

use crate::common::*;
use shake_core::Model;
use std::f64::consts::PI;

const I4: &str = "example:sedan-hem-i4";

#[test]
fn engine_prints_the_cores_orders_in_its_frame() {
    let t = tmp();
    let r = shake(
        t.path(),
        &[
            "engine", I4, "--rpm", "750,3000", "--order", "1,2,4", "--json",
        ],
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    let v: serde_json::Value = serde_json::from_str(&r.stdout).unwrap();
    let model = Model::example("sedan-hem-i4").unwrap();
    let e = model.engine("i4").unwrap();
    let rows = v["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 6);
    for row in rows {
        let (rpm, order) = (row["rpm"].as_f64().unwrap(), row["order"].as_f64().unwrap());
        let load = e.load(order, rpm).unwrap();
        let fz = &row["vcs"]["force_n"]["z"];
        assert_eq!(fz["magnitude"].as_f64().unwrap(), load.force.z.norm());
        let my = &row["vcs"]["moment_n_m"]["y"];
        assert_eq!(my["magnitude"].as_f64().unwrap(), load.moment.y.norm());
        // Crank along +Y, cylinders along +Z: M_x of the engine frame is VCS y.
        assert_eq!(
            row["engine_frame"]["moment_n_m"]["x"]["magnitude"],
            my["magnitude"]
        );
    }
    // 750 rpm, second order: 4 m r w^2 (lambda + lambda^3/4 + 15 lambda^5/128 + ...).
    let (m, r, l) = (0.45, 0.0815 / 2.0, 0.1365);
    let lambda = r / l;
    let w = 2.0 * PI * 750.0 / 60.0;
    let want =
        4.0 * m * r * w * w * (lambda + lambda.powi(3) / 4.0 + 15.0 * lambda.powi(5) / 128.0);
    let second = rows
        .iter()
        .find(|x| x["rpm"] == 750.0 && x["order"] == 2.0)
        .unwrap();
    let got = second["engine_frame"]["force_n"]["c"]["magnitude"]
        .as_f64()
        .unwrap();
    assert!((got - want).abs() < 1e-4 * want, "{got} vs {want}");
    // The first order of an inline four is balanced: exactly 0.
    let first = rows
        .iter()
        .find(|x| x["rpm"] == 750.0 && x["order"] == 1.0)
        .unwrap();
    assert_eq!(first["engine_frame"]["force_n"]["c"]["magnitude"], 0.0);

    let text = shake(t.path(), &["engine", I4, "--rpm", "750"]);
    assert_eq!(text.code, 0, "{}", text.stderr);
    assert!(text.stdout.contains("138.2 @ 0"), "{}", text.stdout);
    assert!(text.stdout.contains("43.09 @ 126.1"), "{}", text.stdout);
}

#[test]
fn idle_sweeps_the_engine_as_the_core_does() {
    let t = tmp();
    let r = shake(
        t.path(),
        &[
            "idle",
            I4,
            "--excitation",
            "i4@30",
            "--rpm",
            "700:900:100",
            "--idle-rpm",
            "800",
            "--json",
        ],
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    let v: serde_json::Value = serde_json::from_str(&r.stdout).unwrap();
    let model = Model::example("sedan-hem-i4").unwrap();
    let load = shake_core::Load {
        excitation: "i4".into(),
        amplitude: shake_core::Amplitude::Constant(1.0),
        phase_deg: 30.0,
    };
    let go_on = |_: usize| std::ops::ControlFlow::Continue(());
    let core = shake_core::order_response_of_loads(&model, &[800.0], 2.0, &[load], &go_on).unwrap();
    let id = shake_core::ResponseId::parse("accel:seat.driver", core.labels()).unwrap();
    let want = core.value(id, 0).norm();
    assert_eq!(v["loads"][0]["unit"], "1");
    assert_eq!(v["loads"][0]["phase_deg"], 30.0);
    let got = v["idle"]["seat_track_acceleration_m_s2"]["driver"]["magnitude"]
        .as_f64()
        .unwrap();
    assert_eq!(got, want);
    let human = shake(t.path(), &["idle", I4, "--rpm", "700:900:100"]);
    assert_eq!(human.code, 0, "{}", human.stderr);
    assert!(
        human
            .stdout
            .contains("`i4` (its crank train and gas torque)"),
        "{}",
        human.stdout
    );
}

#[test]
fn engine_bad_input_exits_2() {
    let t = tmp();
    for (args, needle) in [
        (vec!["engine", "example:sedan-hem"], "no engine"),
        (vec!["engine", I4, "--engine", "v8"], "no engine named `v8`"),
        (vec!["engine", I4, "--rpm", "500"], "600-6000 rpm"),
        (
            vec!["engine", I4, "--rpm", "-5"],
            "RPM must be finite and > 0",
        ),
        (vec!["idle", I4, "--rpm", "400:900:100"], "600-6000 rpm"),
    ] {
        let r = shake(t.path(), &args);
        assert_eq!(r.code, 2, "{args:?}: {}", r.stderr);
        assert!(r.stderr.contains(needle), "{args:?}: {}", r.stderr);
    }
}
