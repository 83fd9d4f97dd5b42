//! `shake-cli compare` end to end: the paper's result, that replacing the
//! right rubber mount by a hydraulic mount lowers the driver seat-track LF
//! peak and moves it up in frequency (the reference peaks of
//! tests/data/reference.json), shows in the table and in comparison.csv;
//! the default table holds seat tracks and body accelerations, `--all`
//! every common response; --out also writes the overlay plot. The idle
//! block is the other side of the trade-off: the crank torque at idle
//! passes more force to the body through the hydraulic mount (stiffer above
//! its notch) than through the rubber; its values are the core's order
//! response of both models and its ratio is |B| / |A|.

use crate::common;
use crate::reference;
use common::*;
use reference::Reference;

const A: &str = "example:sedan-rubber";
const B: &str = "example:sedan-hem";

/// The changes (frequency, magnitude) printed for a response and input.
fn changes(out: &str, response: &str, input: &str) -> (f64, f64) {
    let line = out
        .lines()
        .find(|l| {
            let w: Vec<&str> = l.split_whitespace().collect();
            w.len() > 2 && w[0] == response && w[1] == input
        })
        .unwrap_or_else(|| panic!("no {response} {input} row in\n{out}"));
    let pct: Vec<f64> = line
        .split_whitespace()
        .filter_map(|w| w.strip_suffix('%'))
        .map(|w| w.parse().unwrap())
        .collect();
    assert_eq!(pct.len(), 2, "{line}");
    (pct[0], pct[1])
}

#[test]
fn hydraulic_mount_lowers_and_raises_the_seat_peak() {
    let t = tmp();
    let r = shake(t.path(), &["compare", A, B]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let out = &r.stdout;
    assert!(out.contains("A = sedan-rubber, B = sedan-hem"), "{out}");
    let (df, dm) = changes(out, "accel:seat.driver", "LF");
    // The changes of the reference peaks (rubber -> hem), printed to 0.1 %:
    // half a unit of rounding plus the reference's own tolerance.
    let reference = Reference::load();
    let (a, b) = (
        reference.seat_peak("sedan-rubber", "LF"),
        reference.seat_peak("sedan-hem", "LF"),
    );
    let want_df = 100.0 * (b.frequency_hz - a.frequency_hz) / a.frequency_hz;
    let want_dm = 100.0 * (b.magnitude - a.magnitude) / a.magnitude;
    assert!((df - want_df).abs() < 0.07, "{df} vs {want_df}");
    assert!((dm - want_dm).abs() < 0.07, "{dm} vs {want_dm}");
    let (df, dm) = changes(out, "accel:seat.driver", "RF");
    assert!(df > 0.0 && dm < 0.0, "{df} {dm}");
    // Default rows: seat tracks and body accelerations only, seat tracks
    // first (the peak block ends at the first empty line; the idle block follows).
    let peaks = out.split("\n\n").next().unwrap();
    let rows: Vec<&str> = peaks
        .lines()
        .filter(|l| l.trim_start().starts_with("accel:") || l.trim_start().starts_with("force:"))
        .collect();
    assert_eq!(rows.len(), 4 * 4, "{out}");
    assert!(rows[0].trim_start().starts_with("accel:seat.driver"));
    assert!(!peaks.contains("force:") && !peaks.contains("disp:"));
    assert!(
        entries(t.path()).is_empty(),
        "nothing written without --out"
    );
}

#[test]
fn all_rows_and_the_csv() {
    let t = tmp();
    let r = shake(t.path(), &["compare", A, B, "--all", "--out", "cmp"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(r.stdout.contains("force:mount.right.z"), "{}", r.stdout);
    assert!(r.stdout.contains("disp:powertrain.x"));
    let d = t.path().join("cmp");
    assert_eq!(
        entries(&d),
        [
            ".shake-output.json",
            "compare.txt",
            "compare_idle.svg",
            "compare_seat_driver.svg",
            "comparison.csv",
            "report.html"
        ]
    );
    let csv = Csv::read(&d.join("comparison.csv"));
    assert!(csv
        .header
        .starts_with("response,input,unit,band,a_model,a_frequency_hz,a_magnitude"));
    // Linear responses common to both models: 13 DOFs (the fluid DOF is
    // only in B), twice, one seat track, 4 mounts x (force x, y, z, force
    // u, v, w, deflection u, v, w), the resultant force and moment (an
    // isolation, a ratio, has no peak); 4 inputs each.
    assert_eq!(csv.rows.len(), (2 * 13 + 1 + 4 * 9 + 6) * 4);
    let row = csv.row(&[("response", "accel:seat.driver"), ("input", "LF")]);
    let reference = Reference::load();
    for (side, model) in [("a", "sedan-rubber"), ("b", "sedan-hem")] {
        let want = reference.seat_peak(model, "LF");
        let f = csv.num(row, &format!("{side}_frequency_hz"));
        let m = csv.num(row, &format!("{side}_magnitude"));
        reference.assert_frequency(f, want.frequency_hz, model);
        reference.assert_magnitude(m, want.magnitude, model);
    }
    assert!(csv.num(row, "magnitude_change_percent") < 0.0);
    assert!(csv.num(row, "frequency_change_percent") > 0.0);
    assert_eq!(row[csv.col("a_model")], "sedan-rubber");
    assert_eq!(row[csv.col("band")], "4:25");

    let svg = d.join("compare_seat_driver.svg");
    assert_svg(&svg);
    let s = std::fs::read_to_string(svg).unwrap();
    for text in [
        "A: sedan-rubber",
        "B: sedan-hem",
        "Road input LF",
        "Road input RR",
        "(m/s^2)/m",
    ] {
        assert!(s.contains(text), "overlay lacks {text:?}");
    }
}

#[test]
fn compare_with_a_band() {
    let t = tmp();
    let r = shake(
        t.path(),
        &["compare", A, B, "--freq", "5:20:0.1", "--band", "8:14"],
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(r.stdout.contains("peaks in 8:14 Hz"), "{}", r.stdout);
    let (df, dm) = changes(&r.stdout, "accel:seat.driver", "LF");
    assert!(
        (df - 18.2).abs() < 0.051 && (dm + 26.6).abs() < 0.051,
        "{df} {dm}"
    );
}

/// The idle row of `response`: (|A|, |B|, ratio).
fn idle_row(out: &str, response: &str) -> (f64, f64, f64) {
    let idle = out
        .split("\nidle: ")
        .nth(1)
        .unwrap_or_else(|| panic!("no idle block in\n{out}"));
    let line = idle
        .lines()
        .find(|l| l.trim_start().starts_with(response) && l.contains(" rpm  "))
        .unwrap_or_else(|| panic!("no idle {response} row in\n{idle}"));
    let rest = line.trim_start().strip_prefix(response).unwrap();
    let w: Vec<&str> = rest.split_whitespace().collect();
    // `750 rpm |A| |B| ratio unit`
    assert_eq!(w[1], "rpm", "{line}");
    (
        w[2].parse().unwrap(),
        w[3].parse().unwrap(),
        w[4].parse().unwrap(),
    )
}

#[test]
fn the_idle_block_shows_the_other_side_of_the_trade_off() {
    use shake_core::{Amplitude, Model, ResponseId};
    let t = tmp();
    let r = shake(t.path(), &["compare", A, B]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let out = &r.stdout;
    assert!(
        out.contains("idle: order 2 of `crank_torque` (60 N m), 600:3000:10 rpm, idle 750 rpm"),
        "{out}"
    );
    let at_idle = |name: &str| {
        let o = Model::example(name)
            .unwrap()
            .order_response(&[750.0], 2.0, &Amplitude::Constant(60.0), None)
            .unwrap();
        let seat = ResponseId::parse("accel:seat.driver", o.labels()).unwrap();
        let f = o.resultant_force();
        let norm = (0..3).map(|k| f[[0, k]].norm_sqr()).sum::<f64>().sqrt();
        (o.response(seat)[0].norm(), norm)
    };
    let ((seat_a, force_a), (seat_b, force_b)) = (at_idle("sedan-rubber"), at_idle("sedan-hem"));
    for (response, a, b) in [
        ("accel:seat.driver", seat_a, seat_b),
        ("|force:body.resultant|", force_a, force_b),
    ] {
        let (pa, pb, ratio) = idle_row(out, response);
        assert!((pa - a).abs() <= 5e-4 * a, "{response}: {pa} vs {a}");
        assert!((pb - b).abs() <= 5e-4 * b, "{response}: {pb} vs {b}");
        assert!(
            (ratio - b / a).abs() <= 0.005 + 1e-3 * b / a,
            "{response}: {ratio}"
        );
    }
    // The idle penalty of the hydraulic mount.
    assert!(force_b > force_a, "{force_a} -> {force_b}");

    let r = shake(t.path(), &["compare", A, B, "--no-idle"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(!r.stdout.contains("idle"), "{}", r.stdout);
    // The options reach the block.
    let r = shake(
        t.path(),
        &[
            "compare",
            A,
            B,
            "--order",
            "1",
            "--torque",
            "30",
            "--idle-rpm",
            "1500",
            "--rpm",
            "1000:2000:50",
        ],
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(
        r.stdout
            .contains("idle: order 1 of `crank_torque` (30 N m), 1000:2000:50 rpm, idle 1500 rpm"),
        "{}",
        r.stdout
    );
    // Bad options are bad input, before any work.
    let r = shake(t.path(), &["compare", A, B, "--order", "0"]);
    assert_eq!(r.code, 2, "{}", r.stderr);
}

#[test]
fn the_idle_overlay_plot() {
    let t = tmp();
    let r = shake(t.path(), &["compare", A, B, "--out", "cmp"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let svg = t.path().join("cmp/compare_idle.svg");
    assert_svg(&svg);
    let s = std::fs::read_to_string(svg).unwrap();
    for text in [
        "Engine speed (rpm)",
        "A: sedan-rubber",
        "B: sedan-hem",
        "(m/s^2)",
        "(N)",
    ] {
        assert!(s.contains(text), "compare_idle.svg lacks {text:?}");
    }
}

/// A built-in model with `excitations` appended.
fn excited(dir: &std::path::Path, model: &str, excitations: &str) -> String {
    let mut yaml = shake_core::example_yaml(model).unwrap().to_string();
    yaml.push_str(excitations);
    let file = format!("{model}-excited.yaml");
    write(dir, &file, &yaml);
    file
}

#[test]
fn models_with_excitations_compare_their_peaks_and_idle() {
    let t = tmp();
    let torque = "excitations:\n  - name: engine\n    torque: crank\n";
    let (a, b) = (
        excited(t.path(), "sedan-rubber", torque),
        excited(t.path(), "sedan-hem", torque),
    );
    let r = shake(t.path(), &["compare", &a, &b, "--out", "cmp"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    // The excitation's peaks, per N m; the road rows are unchanged.
    let line = r
        .stdout
        .lines()
        .find(|l| l.trim_start().starts_with("accel:seat.driver  engine"))
        .unwrap_or_else(|| panic!("{}", r.stdout));
    assert!(line.trim_end().ends_with("(m/s^2)/(N m)"), "{line}");
    let (df, dm) = changes(&r.stdout, "accel:seat.driver", "LF");
    assert!(
        (df - 18.2).abs() < 0.051 && (dm + 26.6).abs() < 0.051,
        "{df} {dm}"
    );
    let csv = Csv::read(&t.path().join("cmp/comparison.csv"));
    let row = csv.row(&[("response", "force:mount.right.z"), ("input", "engine")]);
    assert_eq!(row[csv.col("unit")], "N/(N m)");
    // The file's crank torque is the idle block's excitation, and gives
    // the default's numbers.
    assert!(
        r.stdout.contains("idle: order 2 of `engine` (60 N m)"),
        "{}",
        r.stdout
    );
    let default = shake(t.path(), &["compare", A, B]);
    assert_eq!(
        idle_row(&r.stdout, "|force:body.resultant|"),
        idle_row(&default.stdout, "|force:body.resultant|")
    );

    // Several excitations and none named: the block says so; named, it compares.
    let two = "excitations:\n  - name: engine\n    torque: crank\n  - name: unbalance\n    force: [0.0, 0.0, 1.0]\n";
    let (a, b) = (
        excited(t.path(), "sedan-rubber", two),
        excited(t.path(), "sedan-hem", two),
    );
    let r = shake(t.path(), &["compare", &a, &b]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(
        r.stdout.contains("idle: not compared (")
            && r.stdout.contains("engine, unbalance")
            && r.stdout.contains("with --excitation"),
        "{}",
        r.stdout
    );
    let r = shake(
        t.path(),
        &[
            "compare",
            &a,
            &b,
            "--excitation",
            "unbalance",
            "--force",
            "100",
        ],
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(
        r.stdout.contains("idle: order 2 of `unbalance` (100 N)"),
        "{}",
        r.stdout
    );
    // Named but unknown: bad input.
    let r = shake(t.path(), &["compare", &a, &b, "--excitation", "nope"]);
    assert_eq!(r.code, 2, "{}", r.stderr);
}

/// `compare A B C`: each variant against A, in the text (headed by its
/// letter), in comparison.csv (every variant's rows, each the core's
/// comparison), in --json (peaks the core's, idle ratios |X| / |A| of the
/// idle values the core's order response gives) and in the files (the
/// overlay with every model, one idle plot per variant).
#[test]
fn several_variants_each_against_a() {
    let t = tmp();
    let c = "example:sedan-hem-hysteretic";
    let args = [
        "compare",
        A,
        B,
        c,
        "--freq",
        "1:25:0.1",
        "--rpm",
        "600:1000:100",
    ];
    let r = shake(t.path(), &args);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(
        r.stdout.contains("A = sedan-rubber, B = sedan-hem:"),
        "{}",
        r.stdout
    );
    assert!(
        r.stdout
            .contains("A = sedan-rubber, C = sedan-hem-hysteretic:"),
        "{}",
        r.stdout
    );
    assert!(r.stdout.contains("ratio = |C| / |A|"), "{}", r.stdout);

    let mut json_args = args.to_vec();
    json_args.push("--json");
    let j = shake(t.path(), &json_args);
    assert_eq!(j.code, 0, "{}", j.stderr);
    let v: serde_json::Value = serde_json::from_str(&j.stdout).unwrap();
    let models = [A, B, c].map(|m| shake_core::Model::example(&m["example:".len()..]).unwrap());
    let f: Vec<f64> = (0..=240).map(|i| 1.0 + 0.1 * i as f64).collect();
    let sweeps: Vec<_> = models
        .iter()
        .map(|m| m.frequency_response(&f).unwrap())
        .collect();
    let solvers: Vec<_> = models
        .iter()
        .map(|m| shake_core::ResponseSolver::from(m.solver()))
        .collect();
    let swept = |k: usize| shake_core::Swept {
        name: models[k].name(),
        solver: &solvers[k],
        response: &sweeps[k],
    };
    for k in 1..3 {
        let want =
            shake_core::compare_sweeps(swept(0), swept(k), Some(shake_core::DEFAULT_PEAK_BAND_HZ))
                .unwrap();
        let variant = &v["variants"][k - 1];
        assert_eq!(variant["letter"], ["B", "C"][k - 1]);
        assert_eq!(variant["model"], models[k].name());
        let peaks = variant["peaks"].as_array().unwrap();
        assert_eq!(peaks.len(), want.rows.len());
        for (p, w) in peaks.iter().zip(&want.rows) {
            assert_eq!(p["response"], w.response.as_str());
            assert_eq!(p["b"]["magnitude"].as_f64().unwrap(), w.b.magnitude);
            assert_eq!(
                p["magnitude_change_percent"].as_f64().unwrap(),
                w.magnitude_change_percent
            );
        }
        // Idle: the seat track at 750 rpm, |X| / |A| of the core's values.
        let idle = &variant["idle"];
        assert_eq!(idle["compared"], true);
        let seat = idle["quantities"]
            .as_array()
            .unwrap()
            .iter()
            .find(|q| q["response"] == "accel:seat.driver")
            .unwrap();
        let at = |m: &shake_core::Model| {
            let o = m
                .order_response(&[750.0], 2.0, &shake_core::Amplitude::Constant(60.0), None)
                .unwrap();
            o.value(shake_core::ResponseId::SeatTrack(0), 0).norm()
        };
        let (va, vk) = (at(&models[0]), at(&models[k]));
        assert!((seat["a_at_idle"].as_f64().unwrap() - va).abs() <= 1e-12 * va);
        assert!((seat["ratio_at_idle"].as_f64().unwrap() - vk / va).abs() <= 1e-9);
    }

    let out = t.path().join("three");
    let mut file_args = args.to_vec();
    file_args.extend(["--out", out.to_str().unwrap()]);
    let w = shake(t.path(), &file_args);
    assert_eq!(w.code, 0, "{}", w.stderr);
    let mut files = entries(&out);
    files.sort();
    for f in [
        "compare_idle_B.svg",
        "compare_idle_C.svg",
        "compare_seat_driver.svg",
        "comparison.csv",
    ] {
        assert!(files.iter().any(|x| x == f), "{f} not in {files:?}");
    }
    assert!(!files.iter().any(|x| x == "compare_idle.svg"));
    let csv = std::fs::read_to_string(out.join("comparison.csv")).unwrap();
    assert_eq!(
        csv.lines().filter(|l| l.starts_with("response,")).count(),
        1
    );
    for name in ["sedan-hem", "sedan-hem-hysteretic"] {
        assert!(
            csv.lines().any(|l| l.split(',').nth(8) == Some(name)),
            "{name}"
        );
    }
    let seat = std::fs::read_to_string(out.join("compare_seat_driver.svg")).unwrap();
    for label in ["A: sedan-rubber", "B: sedan-hem", "C: sedan-hem-hysteretic"] {
        assert!(seat.contains(label), "{label}");
    }
}
