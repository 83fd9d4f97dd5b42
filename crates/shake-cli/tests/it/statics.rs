//! `shake-cli static` end to end: the JSON is the core's static response
//! (CLI = Rust), the table prints each mount's deflection and load, the
//! resultant on the held body is the weight; bad input exits with code 2.

use crate::common::*;
use shake_core::statics::{static_response, LoadCase, StaticResponse, Support, STANDARD_GRAVITY};
use shake_core::Model;

/// Every mount of the JSON case `case` is case `k` of the core's result:
/// deflection, load, tangent rate and clearance (null without stops).
fn assert_mounts_are_the_cores(case: &serde_json::Value, core: &StaticResponse, k: usize) {
    for (j, mount) in case["mounts"].as_array().unwrap().iter().enumerate() {
        for (i, a) in ["u", "v", "w"].iter().enumerate() {
            let got = |field: &str| mount[field][a].as_f64().unwrap();
            assert_eq!(got("load_n"), core.mount_load[[k, j, i]]);
            assert_eq!(got("deflection_m"), core.mount_deflection[[k, j, i]]);
            assert_eq!(got("rate_n_per_m"), core.mount_rate[[k, j, i]]);
            let c = core.mount_clearance[[k, j, i]];
            if c.is_finite() {
                assert_eq!(got("clearance_m"), c);
            } else {
                assert!(mount["clearance_m"][a].is_null());
            }
        }
    }
}

#[test]
fn static_prints_the_cores_equilibrium() {
    let t = tmp();
    let r = shake(
        t.path(),
        &["static", "example:sedan-hem", "--torque", "150", "--json"],
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    let v: serde_json::Value = serde_json::from_str(&r.stdout).unwrap();
    let model = Model::example("sedan-hem").unwrap();
    let mut drive = LoadCase::gravity();
    drive.crank_torque = 150.0;
    let core = static_response(&model, &[LoadCase::gravity(), drive], Support::BodyHeld).unwrap();
    let cases = v["cases"].as_array().unwrap();
    assert_eq!(cases.len(), 2);
    assert_eq!(cases[1]["name"], "gravity + 150 N m about the crank axis");
    for (k, case) in cases.iter().enumerate() {
        assert_mounts_are_the_cores(case, &core, k);
        let z = case["resultant_force_n"][2].as_f64().unwrap();
        let weight = model.powertrain().mass * STANDARD_GRAVITY;
        assert!((z + weight).abs() < 1e-9 * weight, "{z}");
    }
    let text = shake(t.path(), &["static", "example:sedan-hem"]);
    assert_eq!(text.code, 0, "{}", text.stderr);
    assert!(text.stdout.contains("right"), "{}", text.stdout);
    assert!(text.stdout.contains("-791.0"), "{}", text.stdout);
    assert!(
        text.stdout
            .contains("resultant on the body: x 0 N, y 0 N, z -1765.2 N"),
        "{}",
        text.stdout
    );
}

#[test]
fn static_bad_input_exits_2() {
    let t = tmp();
    let pt = write(t.path(), "pt.yaml", &powertrain_only_yaml());
    let pt = pt.to_str().unwrap();
    assert_bad_input(
        t.path(),
        &[
            (
                vec!["static", "example:sedan-hem", "--no-gravity"],
                "nothing left to solve",
            ),
            (vec!["static", pt, "--full-vehicle"], "powertrain-only"),
            (
                vec!["static", "example:sedan-hem", "--torque", "nan"],
                "must be finite",
            ),
            (
                vec!["static", "example:sedan-hem", "--acceleration", "1,2"],
                "three numbers separated by commas",
            ),
        ],
    );
}

#[test]
fn static_solves_the_named_load_cases() {
    let t = tmp();
    let text = format!(
        "{}load_cases:\n  - name: drive_1st\n    torque: 1800\n  - name: tow\n    gravity: false\n    \
         forces: [{{at: [0.1, 0.3, 0.7], force: [500, 0, 0]}}]\n",
        shake_core::example_yaml("sedan-hem").unwrap()
    );
    write(t.path(), "car.yaml", &text);
    let r = shake(
        t.path(),
        &[
            "static",
            "car.yaml",
            "--load-case",
            "tow",
            "--load-case",
            "drive_1st",
            "--json",
        ],
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    let v: serde_json::Value = serde_json::from_str(&r.stdout).unwrap();
    let names: Vec<&str> = v["cases"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["name"].as_str().unwrap())
        .collect();
    assert_eq!(names, ["gravity", "tow", "drive_1st"]);
    // The tow force alone passes to the body: 500 N along x.
    let tow = &v["cases"][1]["resultant_force_n"];
    assert!(
        (tow[0].as_f64().unwrap() - 500.0).abs() < 1e-9 && tow[2].as_f64().unwrap().abs() < 1e-9
    );
    let bad = shake(t.path(), &["static", "car.yaml", "--load-case", "nope"]);
    assert_eq!(bad.code, 2);
    assert!(
        bad.stderr.contains("no load case named `nope`") && bad.stderr.contains("drive_1st, tow"),
        "{}",
        bad.stderr
    );
}

#[test]
fn static_curves_print_their_rates_and_warn_past_a_stop() {
    let t = tmp();
    let r = shake(
        t.path(),
        &[
            "static",
            "example:sedan-hem-i4",
            "--acceleration",
            "-6,0,-9.81",
            "--torque",
            "800",
            "--json",
        ],
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    let v: serde_json::Value = serde_json::from_str(&r.stdout).unwrap();
    let model = Model::example("sedan-hem-i4").unwrap();
    let field = shake_core::statics::Field::Acceleration([-6.0, 0.0, -9.81]);
    let cases = shake_core::statics::cases(&model, field, &[800.0], &[]).unwrap();
    let core = static_response(&model, &cases, Support::BodyHeld).unwrap();
    for (k, case) in v["cases"].as_array().unwrap().iter().enumerate() {
        assert_mounts_are_the_cores(case, &core, k);
    }
    // 800 N m drives the rear roll restrictor past its stop: a warning, in
    // the JSON and on stderr.
    assert!(!core.warnings.is_empty());
    assert_eq!(v["warnings"].as_array().unwrap().len(), core.warnings.len());
    assert!(
        r.stderr.contains("mount `rear` u deflects") && r.stderr.contains("past its stop"),
        "{}",
        r.stderr
    );
    let text = shake(t.path(), &["static", "example:sedan-hem-i4"]);
    assert!(
        text.stdout.contains("static curves: mount.axis"),
        "{}",
        text.stdout
    );
    assert!(text.stdout.contains("left.w"), "{}", text.stdout);
}

#[test]
fn the_operating_point_is_stated_and_changes_the_modes() {
    let t = tmp();
    let model = Model::example("sedan-hem-i4").unwrap();
    let case = shake_core::statics::operating_case(&model, "drive:drive_1st").unwrap();
    let (at, _) = shake_core::statics::at_operating_point(&model, &case).unwrap();
    let f = shake_core::modes::vehicle::natural_frequencies_hz(&at).unwrap();
    let r = shake(
        t.path(),
        &[
            "modes",
            "example:sedan-hem-i4",
            "--operating-point",
            "drive:drive_1st",
            "--json",
        ],
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    let v: serde_json::Value = serde_json::from_str(&r.stdout).unwrap();
    let modes = v["modes"].as_array().unwrap();
    for (j, m) in modes.iter().enumerate() {
        let got = m["frequency_hz"].as_f64().unwrap();
        assert!(
            (got - f[j]).abs() < 1e-9 * f[j],
            "mode {j}: {got} vs {}",
            f[j]
        );
    }
    let text = shake(
        t.path(),
        &[
            "modes",
            "example:sedan-hem-i4",
            "--operating-point",
            "gravity",
        ],
    );
    assert!(
        text.stdout
            .starts_with("operating point `gravity` (mount rates at its static deflection"),
        "{}",
        text.stdout
    );
    assert!(text.stdout.contains("left.w 244.1 kN/m"), "{}", text.stdout);
    // A run's written header says it too.
    let out = t.path().join("op");
    let run = shake(
        t.path(),
        &[
            "run",
            "example:sedan-hem-i4",
            "--operating-point",
            "gravity",
            "--freq",
            "1:5:1",
            "--no-frf",
            "--out",
            out.to_str().unwrap(),
        ],
    );
    assert_eq!(run.code, 0, "{}", run.stderr);
    let summary = std::fs::read_to_string(out.join("run.txt")).unwrap();
    assert!(summary.contains("; operating point `gravity`"), "{summary}");
    assert_bad_input(
        t.path(),
        &[
            (
                vec![
                    "modes",
                    "example:sedan-hem-i4",
                    "--operating-point",
                    "drive:nope",
                ],
                "no load case named `nope`",
            ),
            (
                vec!["modes", "example:sedan-hem", "--operating-point", "gravity"],
                "has a `static_curve`",
            ),
            (
                vec![
                    "idle",
                    "example:sedan-hem-i4",
                    "--operating-point",
                    "uphill",
                ],
                "takes `gravity`, or `drive:<name>`",
            ),
        ],
    );
}

#[test]
fn static_out_writes_the_table_and_a_plot_per_curved_mount() {
    let t = tmp();
    let out = t.path().join("s");
    let args = [
        "static",
        "example:sedan-hem-i4",
        "--load-case",
        "drive_1st",
        "--out",
        out.to_str().unwrap(),
    ];
    let r = shake(t.path(), &args);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let files: Vec<String> = entries(&out)
        .into_iter()
        .filter(|f| !f.starts_with('.'))
        .collect();
    assert_eq!(
        files,
        [
            "report.html",
            "static.csv",
            "static.json",
            "static.txt",
            "static_curve_front.svg",
            "static_curve_left.svg",
            "static_curve_rear.svg"
        ]
    );
    let csv = std::fs::read_to_string(out.join("static.csv")).unwrap();
    let rows: Vec<&str> = csv.lines().collect();
    assert_eq!(
        rows[0],
        "case,mount,axis,deflection_m,load_n,rate_n_per_m,clearance_m,moment_n_m"
    );
    assert_eq!(rows.len(), 1 + 2 * 4 * 3);
    // The csv's numbers are the core's; a linear axis has no clearance.
    let model = Model::example("sedan-hem-i4").unwrap();
    let cases = shake_core::statics::cases(
        &model,
        shake_core::statics::Field::Gravity,
        &[],
        &["drive_1st"],
    )
    .unwrap();
    let core = static_response(&model, &cases, Support::BodyHeld).unwrap();
    let left_w: Vec<&str> = rows[1 + 3 + 2].split(',').collect();
    assert_eq!(&left_w[..3], ["gravity", "left", "w"]);
    assert_eq!(
        left_w[3].parse::<f64>().unwrap(),
        core.mount_deflection[[0, 1, 2]]
    );
    assert_eq!(
        left_w[6].parse::<f64>().unwrap(),
        core.mount_clearance[[0, 1, 2]]
    );
    assert_eq!(rows[1].split(',').nth(6), Some(""));
    assert_svg(&out.join("static_curve_rear.svg"));
    let svg = std::fs::read_to_string(out.join("static_curve_rear.svg")).unwrap();
    assert!(svg.contains("drive_1st") && svg.contains("rear.u"), "{svg}");
    // Run again: replaced as a whole.
    let again = shake(t.path(), &args);
    assert_eq!(again.code, 0, "{}", again.stderr);
}
