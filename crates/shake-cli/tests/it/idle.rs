//! `shake-cli idle` end to end. Invariants: order.csv is the core's
//! order table bit for bit (CLI = Rust), with f = order x rpm / 60 on every
//! row; the printed idle values are the core's at the idle speed; the
//! response is linear in the amplitude (twice the torque, exactly twice the
//! response; a table interpolates linearly in rpm); the resultant force is
//! the sum of the mount forces on the body, row by row; a force excitation
//! takes a force amplitude; bad input (speeds, orders or amplitudes that are
//! not finite and > 0, an unknown excitation, a table that does not cover
//! the speeds or has a bad line, a zero axis in the model file) exits with
//! code 2 and writes nothing.

use crate::common;
use common::*;
use num_complex::Complex64;
use shake_core::{Amplitude, Model, OrderResponse};
use std::path::Path;

const HEM: &str = "example:sedan-hem";

/// sedan-hem with a torque about the crank axis and a vertical force at a
/// point of the powertrain.
fn with_excitations() -> String {
    let mut yaml = shake_core::example_yaml("sedan-hem").unwrap().to_string();
    yaml.push_str(
        "excitations:\n  - name: engine\n    torque: crank\n  - name: unbalance\n    force: [0.0, 0.0, 1.0]\n    at: [0.1, 0.2, 0.6]\n",
    );
    yaml
}

fn ok(dir: &Path, args: &[&str]) -> String {
    let r = shake(dir, args);
    assert_eq!(r.code, 0, "{args:?}: {}", r.stderr);
    assert!(r.stderr.is_empty(), "{}", r.stderr);
    r.stdout
}

fn json(dir: &Path, args: &[&str]) -> serde_json::Value {
    let mut a = args.to_vec();
    a.push("--json");
    serde_json::from_str(&ok(dir, &a)).expect("--json prints JSON")
}

fn rpm_grid() -> Vec<f64> {
    (0..=240).map(|i| 600.0 + 10.0 * i as f64).collect()
}

fn core(model: &Model, rpm: &[f64], torque: f64) -> OrderResponse {
    model
        .order_response(rpm, 2.0, &Amplitude::Constant(torque), None)
        .unwrap()
}

#[test]
fn order_csv_is_the_core_table() {
    let t = tmp();
    let out = ok(
        t.path(),
        &[
            "idle",
            HEM,
            "--rpm",
            "600:3000:10",
            "--order",
            "2",
            "--torque",
            "60",
            "--out",
            "o",
        ],
    );
    assert!(out.contains("wrote 6 files to o"), "{out}");
    let o = t.path().join("o");
    assert_eq!(
        entries(&o),
        [
            ".shake-output.json",
            "idle.txt",
            "idle_mount_force.svg",
            "idle_resultant_force.svg",
            "idle_seat_acceleration.svg",
            "order.csv",
            "report.html"
        ]
    );
    let csv = Csv::read(&o.join("order.csv"));
    assert_eq!(csv.header, OrderResponse::COLUMNS.join(","));
    assert_eq!(
        csv.header,
        "rpm,frequency_hz,response,magnitude,phase_deg,unit"
    );
    let r = core(&Model::example("sedan-hem").unwrap(), &rpm_grid(), 60.0);
    let rows: Vec<_> = r.rows().collect();
    assert_eq!(csv.rows.len(), rows.len());
    assert!(rows.len() >= 241 * 40, "{}", rows.len());
    for (line, row) in csv.rows.iter().zip(&rows) {
        assert_eq!(line[csv.col("response")], row.response);
        // The unit follows from the response's kind, independently of the core.
        let name = row.response.as_str();
        let rotation = [".rx", ".ry", ".rz"].iter().any(|r| name.ends_with(r));
        let expected = match name.split(':').next().unwrap() {
            "accel" if rotation => "rad/s^2",
            "accel" => "m/s^2",
            "disp" if rotation => "rad",
            "disp" | "deflection" => "m",
            "force" => "N",
            "moment" => "N m",
            _ => "1",
        };
        assert_eq!(line[csv.col("unit")], expected, "{line:?}");
        for (name, v) in [
            ("rpm", row.rpm),
            ("frequency_hz", row.frequency_hz),
            ("magnitude", row.magnitude()),
            ("phase_deg", row.phase_deg()),
        ] {
            assert_eq!(
                csv.num(line, name).to_bits(),
                v.to_bits(),
                "{name} {line:?}"
            );
        }
        // The engine-order frequency.
        let (rpm, f) = (csv.num(line, "rpm"), csv.num(line, "frequency_hz"));
        assert!((f - 2.0 * rpm / 60.0).abs() <= 1e-12 * f, "{line:?}");
    }
    for svg in [
        "idle_seat_acceleration.svg",
        "idle_mount_force.svg",
        "idle_resultant_force.svg",
    ] {
        assert_svg(&o.join(svg));
        let s = std::fs::read_to_string(o.join(svg)).unwrap();
        assert!(s.contains("Engine speed (rpm)"), "{svg}");
    }
    let s = std::fs::read_to_string(o.join("idle_seat_acceleration.svg")).unwrap();
    assert!(s.contains("(m/s^2)") && s.contains("accel:seat.driver"));
    let s = std::fs::read_to_string(o.join("idle_resultant_force.svg")).unwrap();
    assert!(s.contains("|force| (N)"));
    let s = std::fs::read_to_string(o.join("idle_mount_force.svg")).unwrap();
    assert!(s.contains("|force| (N)") && s.contains("force:mount.right.w"));
    // the forces span more than a decade over 600-3000 rpm: log axes
    assert!(s.contains("|force| (N) (log scale)"));
}

/// The complex value of `response` at `rpm` from order.csv's magnitude and phase.
fn value(csv: &Csv, rpm: &str, response: &str) -> Complex64 {
    let row = csv.row(&[("rpm", rpm), ("response", response)]);
    Complex64::from_polar(
        csv.num(row, "magnitude"),
        csv.num(row, "phase_deg").to_radians(),
    )
}

#[test]
fn resultant_force_is_the_sum_of_the_mount_forces() {
    let t = tmp();
    ok(
        t.path(),
        &["idle", HEM, "--rpm", "600:1200:100", "--out", "o"],
    );
    let csv = Csv::read(&t.path().join("o/order.csv"));
    let model = Model::example("sedan-hem").unwrap();
    let mut checked = 0;
    for rpm in ["600", "700", "1200"] {
        for axis in ["x", "y", "z"] {
            let sum: Complex64 = model
                .mounts()
                .iter()
                .map(|m| value(&csv, rpm, &format!("force:mount.{}.{axis}", m.name)))
                .sum();
            let total = value(&csv, rpm, &format!("force:body.resultant.{axis}"));
            assert!(
                (sum - total).norm() <= 1e-9 * total.norm().max(1e-6),
                "{rpm} rpm {axis}: {sum} vs {total}"
            );
            checked += 1;
        }
    }
    assert_eq!(checked, 9);
}

#[test]
fn idle_values_are_the_core_values() {
    let t = tmp();
    let j = json(
        t.path(),
        &["idle", HEM, "--torque", "60", "--idle-rpm", "750"],
    );
    assert_eq!(j["excitation"], "crank_torque");
    assert_eq!(j["excitation_unit"], "N m");
    assert_eq!(j["idle"]["frequency_hz"], 25.0);
    let model = Model::example("sedan-hem").unwrap();
    let idle = core(&model, &[750.0], 60.0);
    let seat = shake_core::ResponseId::parse("accel:seat.driver", idle.labels()).unwrap();
    let want = idle.response(seat)[0];
    let got = &j["idle"]["seat_track_acceleration_m_s2"]["driver"];
    assert_eq!(got["magnitude"].as_f64().unwrap(), want.norm());
    assert_eq!(
        got["phase_deg"].as_f64().unwrap(),
        shake_core::phase_deg(want)
    );
    let f = idle.resultant_force();
    let norm = (0..3).map(|k| f[[0, k]].norm_sqr()).sum::<f64>().sqrt();
    assert_eq!(
        j["idle"]["resultant_force_n"]["magnitude"]
            .as_f64()
            .unwrap(),
        norm
    );
    assert_eq!(
        j["idle"]["resultant_force_n"]["z"]["magnitude"]
            .as_f64()
            .unwrap(),
        f[[0, 2]].norm()
    );
    // The largest over the default grid, and where.
    let sweep = core(&model, &rpm_grid(), 60.0);
    let mags: Vec<f64> = sweep.response(seat).iter().map(|c| c.norm()).collect();
    let (i, max) = mags
        .iter()
        .copied()
        .enumerate()
        .fold((0, 0.0), |b, (i, x)| if x > b.1 { (i, x) } else { b });
    let got = &j["max"]["seat_track_acceleration_m_s2"]["driver"];
    assert_eq!(got["magnitude"].as_f64().unwrap(), max);
    assert_eq!(got["rpm"].as_f64().unwrap(), rpm_grid()[i]);
    // The table prints the same idle value, to 4 significant digits.
    let out = ok(t.path(), &["idle", HEM]);
    let line = out
        .lines()
        .find(|l| l.trim_start().starts_with("accel:seat.driver"))
        .unwrap();
    let printed: f64 = line.split_whitespace().nth(1).unwrap().parse().unwrap();
    assert!(
        (printed - want.norm()).abs() <= 5e-4 * want.norm(),
        "{line}"
    );
    assert!(line.contains(" m/s^2"), "{line}");
}

#[test]
fn the_response_is_linear_in_the_amplitude() {
    let t = tmp();
    let at = |j: &serde_json::Value| {
        j["idle"]["seat_track_acceleration_m_s2"]["driver"]["magnitude"]
            .as_f64()
            .unwrap()
    };
    let a60 = at(&json(t.path(), &["idle", HEM, "--torque", "60"]));
    let a30 = at(&json(t.path(), &["idle", HEM, "--torque", "30"]));
    assert_eq!(a60, 2.0 * a30, "doubling is exact in binary");
    // A constant table is the constant.
    write(t.path(), "flat.csv", "rpm,amplitude\n500,60\n4000,60\n");
    let flat = at(&json(
        t.path(),
        &["idle", HEM, "--torque-table", "flat.csv"],
    ));
    assert!((flat - a60).abs() <= 1e-13 * a60, "{flat} {a60}");
    // A linear table, amplitude = rpm / 10 N m: 75 N m at 750 rpm.
    write(t.path(), "ramp.csv", "rpm,amplitude\n500,50\n4000,400\n");
    let j = json(t.path(), &["idle", HEM, "--torque-table", "ramp.csv"]);
    assert!((j["idle"]["amplitude"].as_f64().unwrap() - 75.0).abs() < 1e-12);
    assert!((at(&j) - a60 * 75.0 / 60.0).abs() <= 1e-12 * a60, "{j}");
}

#[test]
fn a_model_with_excitations() {
    let t = tmp();
    write(t.path(), "car.yaml", &with_excitations());
    let j = json(
        t.path(),
        &[
            "idle",
            "car.yaml",
            "--excitation",
            "unbalance",
            "--force",
            "100",
        ],
    );
    assert_eq!(j["excitation"], "unbalance");
    assert_eq!(j["excitation_unit"], "N");
    let model = Model::from_yaml_str(&with_excitations()).unwrap();
    let r = model
        .order_response(
            &[750.0],
            2.0,
            &Amplitude::Constant(100.0),
            Some("unbalance"),
        )
        .unwrap();
    let seat = shake_core::ResponseId::parse("accel:seat.driver", r.labels()).unwrap();
    assert_eq!(
        j["idle"]["seat_track_acceleration_m_s2"]["driver"]["magnitude"]
            .as_f64()
            .unwrap(),
        r.response(seat)[0].norm()
    );
    // The torque of the file about the crank axis is the default crank torque.
    let engine = json(t.path(), &["idle", "car.yaml", "--excitation", "engine"]);
    let crank = json(t.path(), &["idle", HEM]);
    assert_eq!(
        engine["idle"]["resultant_force_n"],
        crank["idle"]["resultant_force_n"]
    );
}

/// Runs `args` in a fresh directory with the model file of excitations;
/// asserts exit 2, one error line containing `needle`, and nothing written.
fn bad(args: &[&str], needle: &str) {
    let t = tmp();
    write(t.path(), "car.yaml", &with_excitations());
    write(t.path(), "short.csv", "rpm,amplitude\n700,60\n2000,60\n");
    write(t.path(), "broken.csv", "rpm,amplitude\n600,60\n900,sixty\n");
    let mut a = args.to_vec();
    a.extend(["--out", "o"]);
    let r = shake(t.path(), &a);
    assert_eq!(r.code, 2, "{args:?}: {}", r.stderr);
    assert!(r.stdout.is_empty(), "{}", r.stdout);
    assert_eq!(r.stderr.lines().count(), 1, "{}", r.stderr);
    assert!(r.stderr.starts_with("error: "), "{}", r.stderr);
    assert!(r.stderr.contains(needle), "{args:?}: {}", r.stderr);
    let mut left = entries(t.path());
    left.retain(|e| !["car.yaml", "short.csv", "broken.csv"].contains(&e.as_str()));
    assert!(left.is_empty(), "{args:?} left {left:?}");
}

#[test]
fn bad_input_exits_2_and_writes_nothing() {
    bad(
        &["idle", HEM, "--rpm", "0:3000:10"],
        "START must be > 0 rpm",
    );
    bad(&["idle", HEM, "--rpm", "600:3000:nan"], "finite");
    bad(
        &["idle", HEM, "--order", "0"],
        "ORDER must be finite and > 0",
    );
    bad(
        &["idle", HEM, "--order", "-2"],
        "ORDER must be finite and > 0",
    );
    bad(
        &["idle", HEM, "--order", "NaN"],
        "ORDER must be finite and > 0",
    );
    bad(
        &["idle", HEM, "--torque", "nan"],
        "N_M must be finite and > 0 N m",
    );
    bad(
        &["idle", HEM, "--idle-rpm", "0"],
        "RPM must be finite and > 0 rpm",
    );
    bad(
        &["idle", HEM, "--torque", "60", "--force", "1"],
        "--force: excitation `crank_torque` is a torque",
    );
    bad(&["idle", HEM, "--torque-table", "short.csv"], "rpm");
    bad(
        &["idle", HEM, "--torque-table", "broken.csv"],
        "broken.csv:3: amplitude `sixty` is not a number",
    );
    bad(
        &["idle", HEM, "--torque-table", "missing.csv"],
        "missing.csv",
    );
    bad(&["idle", HEM, "--excitation", "nope"], "nope");
    bad(&["idle", "car.yaml", "--excitation", "nope"], "nope");
    bad(&["idle", "car.yaml"], "unbalance");
    bad(
        &[
            "idle",
            "car.yaml",
            "--excitation",
            "unbalance",
            "--torque",
            "60",
        ],
        "--torque: excitation `unbalance` is a force",
    );
    bad(
        &["idle", "car.yaml", "--excitation", "unbalance"],
        "excitation `unbalance` is a force",
    );
    bad(
        &["idle", "car.yaml", "--excitation", "engine", "--force", "5"],
        "--force: excitation `engine` is a torque",
    );
    // several at once
    bad(
        &[
            "idle",
            "car.yaml",
            "--excitation",
            "engine",
            "--excitation",
            "unbalance@90",
        ],
        "excitation `unbalance` is a force",
    );
    bad(
        &[
            "idle",
            "car.yaml",
            "--excitation",
            "engine",
            "--excitation",
            "engine@90",
        ],
        "--excitation: excitation `engine` is given twice",
    );
    bad(
        &["idle", "car.yaml", "--excitation", "engine@ninety"],
        "finite number of degrees",
    );
    bad(
        &[
            "idle",
            "car.yaml",
            "--excitation",
            "engine",
            "--excitation",
            "unbalance",
            "--force-table",
            "short.csv",
        ],
        "--force-table: `unbalance`: the table covers 700-2000 rpm",
    );
    bad(
        &[
            "idle",
            "car.yaml",
            "--torque",
            "60",
            "--torque-table",
            "short.csv",
        ],
        "cannot be used with",
    );
}

/// `--excitation NAME[@PHASE]` more than once: the excitations sum with
/// their phases, each torque with the torque amplitude and each force with
/// the force amplitude; the values are the core's combined analysis, and
/// the single analyses summed by hand.
#[test]
fn several_excitations_at_once() {
    use shake_core::{order_response_of_loads, Load, ResponseId};
    let t = tmp();
    write(t.path(), "car.yaml", &with_excitations());
    let j = json(
        t.path(),
        &[
            "idle",
            "car.yaml",
            "--excitation",
            "engine",
            "--excitation",
            "unbalance@90",
            "--torque",
            "60",
            "--force",
            "150",
        ],
    );
    assert_eq!(j["loads"][0]["excitation"], "engine");
    assert_eq!(j["loads"][0]["unit"], "N m");
    assert_eq!(j["loads"][1]["phase_deg"], 90.0);
    assert_eq!(j["loads"][1]["amplitude_at_idle"], 150.0);
    let model = Model::from_yaml_str(&with_excitations()).unwrap();
    let loads = [
        Load {
            excitation: "engine".into(),
            amplitude: Amplitude::Constant(60.0),
            phase_deg: 0.0,
        },
        Load {
            excitation: "unbalance".into(),
            amplitude: Amplitude::Constant(150.0),
            phase_deg: 90.0,
        },
    ];
    let go_on = |_: usize| std::ops::ControlFlow::Continue(());
    let both = order_response_of_loads(&model, &[750.0], 2.0, &loads, &go_on).unwrap();
    let right = ResponseId::parse("force:mount.right.w", both.labels()).unwrap();
    let want = both.value(right, 0);
    let got = &j["idle"]["mount_force_n"]["right"]["w"];
    assert_eq!(got["magnitude"].as_f64().unwrap(), want.norm());
    // by hand: 60 H_engine + 150 j H_unbalance
    let single = |name: &str| {
        model
            .order_response(&[750.0], 2.0, &Amplitude::Constant(1.0), Some(name))
            .unwrap()
            .value(right, 0)
    };
    let by_hand = single("engine") * 60.0 + single("unbalance") * Complex64::new(0.0, 150.0);
    assert!(
        (by_hand - want).norm() <= 1e-9 * want.norm(),
        "{by_hand} vs {want}"
    );
    let out = ok(
        t.path(),
        &[
            "idle",
            "car.yaml",
            "--excitation",
            "engine",
            "--excitation",
            "unbalance@90",
            "--force",
            "150",
        ],
    );
    assert!(
        out.contains("order 2 of `engine` (60 N m) + `unbalance` (150 N, 90 deg)"),
        "{out}"
    );
}

#[test]
fn model_file_errors_name_the_field() {
    for (from, to, path) in [
        (
            "torque: crank",
            "torque: [0.0, 0.0, 0.0]",
            "excitations[0].torque",
        ),
        (
            "force: [0.0, 0.0, 1.0]",
            "force: [0.0, .nan, 1.0]",
            "excitations[1].force",
        ),
        (
            "torque: crank\n",
            "torque: crank\n    at: [0.0, 0.0, 0.0]\n",
            "excitations[0].at",
        ),
    ] {
        let t = tmp();
        let yaml = with_excitations();
        assert!(yaml.contains(from));
        write(t.path(), "car.yaml", &yaml.replacen(from, to, 1));
        let r = shake(t.path(), &["idle", "car.yaml", "--out", "o"]);
        assert_eq!(r.code, 2, "{}", r.stderr);
        assert!(r.stderr.starts_with("error: car.yaml:"), "{}", r.stderr);
        assert!(r.stderr.contains(path), "{path}: {}", r.stderr);
        assert!(!t.path().join("o").exists());
    }
}

#[test]
fn a_second_run_replaces_the_first() {
    // The manifest of the first run names `idle`: the second run must
    // recognise the directory as its own and replace it.
    let t = tmp();
    let args = ["idle", HEM, "--out", "o"];
    ok(t.path(), &args);
    let first = std::fs::read(t.path().join("o/order.csv")).unwrap();
    ok(t.path(), &args);
    assert_eq!(std::fs::read(t.path().join("o/order.csv")).unwrap(), first);
}
