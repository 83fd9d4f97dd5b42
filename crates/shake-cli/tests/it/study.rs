//! `shake-cli study` end to end. Invariants: a DOE writes one row per
//! design with the parameter values inside their ranges; the best design's
//! model file (best.yaml) loads and reproduces the metrics reported for it
//! (a model file round trip, independent of the study's evaluation path);
//! an optimisation honours its constraints and its history is monotone;
//! bad input (unknown parameter with its close match, lo > hi, unknown
//! metric, empty table, NaN in a table, unknown field) exits 2, names the
//! study file's line, and writes nothing; one invalid design among valid
//! ones is reported in designs.csv and the others are kept.

use crate::common;
use common::*;
use shake_core::{Model, Study};
use std::path::Path;

const DATA: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/study");

fn data(name: &str) -> String {
    format!("{DATA}/{name}")
}

fn num(s: &str) -> f64 {
    s.parse().unwrap_or_else(|_| panic!("not a number: {s}"))
}

/// The metrics of the model in `best.yaml` at its own values, by a study
/// of `params` and `metrics` on the default grid and band `4:25`.
fn metrics_of_best(out: &Path, params: &[&str], metrics: &[&str]) -> Vec<f64> {
    let text = std::fs::read_to_string(out.join("best.yaml")).unwrap();
    let model = Model::from_yaml_str(&text).expect("best.yaml loads");
    let f: Vec<f64> = (0..=590).map(|i| 0.5 + 0.05 * i as f64).collect();
    let study = Study::new(&model, params, metrics, &f, (4.0, 25.0)).unwrap();
    study.evaluate_one(&study.base_values()).unwrap()
}

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * a.abs().max(b.abs())
}

#[test]
fn latin_hypercube_writes_every_design_and_a_best_yaml_that_reproduces_it() {
    let t = tmp();
    let r = shake(
        t.path(),
        &[
            "study",
            "example:sedan-hem",
            &data("doe.yaml"),
            "--out",
            "o",
        ],
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    let out = t.path().join("o");
    for f in [
        "designs.csv",
        "best.yaml",
        "sensitivity.csv",
        "tornado.svg",
        "param_mounts.left.stiffness.w.svg",
        "param_mounts.front.stiffness.w.svg",
        "study.txt",
        ".shake-output.json",
    ] {
        assert!(out.join(f).is_file(), "missing {f}: {:?}", entries(&out));
    }
    let csv = Csv::read(&out.join("designs.csv"));
    assert_eq!(
        csv.header,
        "design,mounts.left.stiffness.w [N/m],mounts.front.stiffness.w [N/m],\
         peak:accel:seat.driver:LF+RF [(m/s^2)/m],powertrain_hz:z [Hz],error"
    );
    assert_eq!(csv.rows.len(), 20);
    let (left, front, peak) = (
        csv.col("mounts.left.stiffness.w [N/m]"),
        csv.col("mounts.front.stiffness.w [N/m]"),
        csv.col("peak:accel:seat.driver:LF+RF [(m/s^2)/m]"),
    );
    for (i, row) in csv.rows.iter().enumerate() {
        assert_eq!(row[0], i.to_string());
        let (l, f) = (num(&row[left]), num(&row[front]));
        assert!((1.2e5..=2.4e5).contains(&l), "{l}");
        // scale [0.8, 1.25] of the base 40 kN/m.
        assert!((0.8 * 4e4..=1.25 * 4e4).contains(&f), "{f}");
        assert!(num(&row[peak]) > 0.0);
        assert_eq!(row.last().unwrap(), "");
    }
    // best.yaml is the design with the smallest first metric, and its file
    // reproduces that design's metrics.
    let best = csv
        .rows
        .iter()
        .min_by(|a, b| num(&a[peak]).total_cmp(&num(&b[peak])))
        .unwrap();
    let got = metrics_of_best(
        &out,
        &["mounts.left.stiffness.w", "mounts.front.stiffness.w"],
        &["peak:accel:seat.driver:LF+RF", "powertrain_hz:z"],
    );
    assert!(close(got[0], num(&best[peak]), 1e-9), "{got:?} vs {best:?}");
    assert!(close(
        got[1],
        num(&best[csv.col("powertrain_hz:z [Hz]")]),
        1e-9
    ));
    assert!(r.stdout.contains("20 designs, 0 failed"), "{}", r.stdout);

    let s = Csv::read(&out.join("sensitivity.csv"));
    assert_eq!(
        s.header,
        "metric,parameter,parameter_value,metric_value,derivative,elasticity,derivative_unit,\
         parameter_unit,metric_unit"
    );
    assert_eq!(s.rows.len(), 4);
    // A stiffer mount raises the powertrain bounce frequency.
    let row = s.row(&[
        ("metric", "powertrain_hz:z"),
        ("parameter", "mounts.left.stiffness.w"),
    ]);
    assert!(num(&row[s.col("derivative")]) > 0.0);
    assert_eq!(row[s.col("derivative_unit")], "(Hz)/(N/m)");
    assert_eq!(
        (&*row[s.col("parameter_unit")], &*row[s.col("metric_unit")]),
        ("N/m", "Hz")
    );
    let svg = std::fs::read_to_string(out.join("tornado.svg")).unwrap();
    assert!(svg.contains("mounts.left.stiffness.w"));
}

#[test]
fn differential_evolution_honours_its_constraints_and_best_yaml_reproduces_it() {
    let t = tmp();
    let r = shake(
        t.path(),
        &[
            "study",
            "example:sedan-hem",
            &data("optimize.yaml"),
            "--out",
            "o",
            "--json",
        ],
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    let json: serde_json::Value = serde_json::from_str(&r.stdout).expect("JSON summary");
    assert_eq!(json["best"]["feasible"], true, "{json:#}");
    let out = t.path().join("o");
    let csv = Csv::read(&out.join("designs.csv"));
    assert_eq!(csv.rows.len(), 2);
    let best = &csv.rows[1];
    let bounce = num(&best[csv.col("powertrain_hz:z [Hz]")]);
    let roll = num(&best[csv.col("decoupling:roll [%]")]);
    assert!(
        (8.2 * (1.0 - 1e-5)..=9.0 * (1.0 + 1e-5)).contains(&bounce),
        "{bounce}"
    );
    assert!(roll >= 57.0 * (1.0 - 1e-5), "{roll}");
    let peak = num(&best[csv.col("peak:accel:seat.driver:LF+RF [(m/s^2)/m]")]);
    assert_eq!(
        json["best"]["metrics"]["peak:accel:seat.driver:LF+RF"],
        peak
    );
    let got = metrics_of_best(
        &out,
        &["mounts.front.stiffness.w", "mounts.rear.stiffness.w"],
        &["peak:accel:seat.driver:LF+RF"],
    );
    assert!(close(got[0], peak, 1e-9), "{got:?} vs {peak}");
    // History: one row per generation (and the initial population), the
    // best objective among feasible designs never rising once feasible.
    let h = Csv::read(&out.join("history.csv"));
    assert_eq!(h.rows.len(), 11);
    assert!(h
        .rows
        .iter()
        .all(|r| r[h.col("objective_unit")] == "(m/s^2)/m"));
    let col = h.col("best_objective");
    let viol = h.col("best_violation");
    for w in h.rows.windows(2) {
        if num(&w[0][viol]) <= 1e-5 {
            assert!(num(&w[1][col]) <= num(&w[0][col]));
        }
    }
    assert!(out.join("history.svg").is_file());
    // Same seed, same result (and a study replaces its own previous result).
    let again = shake(
        t.path(),
        &[
            "study",
            "example:sedan-hem",
            &data("optimize.yaml"),
            "--out",
            "o",
            "--json",
        ],
    );
    assert_eq!(again.code, 0, "{}", again.stderr);
    let j2: serde_json::Value = serde_json::from_str(&again.stdout).unwrap();
    assert_eq!(json["best"], j2["best"]);
}

/// Writes `text` as study.yaml in `dir` and returns its path.
fn study_file(dir: &Path, text: &str) -> String {
    let p = dir.join("study.yaml");
    std::fs::write(&p, text).unwrap();
    p.display().to_string()
}

const DOE_HEAD: &str = "\
parameters:
  - path: mounts.left.stiffness.w
    lo: 1.2e5
    hi: 2.4e5
metrics:
  - peak:accel:seat.driver:LF+RF
";

/// Runs a study that must fail with exit 2, naming `needle`, writing nothing.
fn refused(text: &str, table: Option<&str>, needle: &str) {
    let t = tmp();
    if let Some(table) = table {
        std::fs::write(t.path().join("designs.csv"), table).unwrap();
    }
    let study = study_file(t.path(), text);
    let r = shake(
        t.path(),
        &["study", "example:sedan-hem", &study, "--out", "o"],
    );
    assert_eq!(r.code, 2, "{text}\nstderr: {}", r.stderr);
    assert!(r.stdout.is_empty());
    assert!(r.stderr.starts_with("error: "), "{}", r.stderr);
    assert_eq!(r.stderr.trim_end().lines().count(), 1, "{}", r.stderr);
    assert!(
        r.stderr.contains(needle),
        "expected {needle:?} in {}",
        r.stderr
    );
    assert!(!t.path().join("o").exists(), "output written for {text}");
}

#[test]
fn bad_study_files_exit_2_name_the_line_and_write_nothing() {
    let doe = "doe:\n  latin_hypercube: {n: 4, seed: 1}\n";
    refused(
        &format!(
            "parameters:\n  - path: mounts.left.stifness.w\n    lo: 1\n    hi: 2\nmetrics: [natural_hz:1]\n{doe}"
        ),
        None,
        "study.yaml:2:5: parameters[0].path: unknown parameter `mounts.left.stifness.w`; did you mean `mounts.left.stiffness.w`",
    );
    refused(
        &format!("parameters:\n  - path: mounts.left.stiffness.w\n    lo: 3e5\n    hi: 2e5\nmetrics: [natural_hz:1]\n{doe}"),
        None,
        "study.yaml:3:5: parameters[0].lo: lower bound 300000 is above upper bound 200000",
    );
    refused(
        &format!("{DOE_HEAD}  - peak:accel:seat.drivr:LF\n{doe}"),
        None,
        "study.yaml:7:5: metrics[1]",
    );
    refused(
        &format!("{DOE_HEAD}{doe}colour: blue\n"),
        None,
        "unknown field `colour`",
    );
    refused(
        &format!("{DOE_HEAD}doe:\n  latin_hypercube: {{n: 0}}\n"),
        None,
        "doe.latin_hypercube.n: must be 1 to 1000000 designs, got 0",
    );
    refused(
        &format!("{DOE_HEAD}optimize:\n  objective: {{min: natural_hz:1}}\n  constraints:\n    powertrain_hz:z: [12, 9]\n  method: gradient\n"),
        None,
        "optimize.constraints.powertrain_hz:z: lower bound 12 is above upper bound 9",
    );
    refused(
        &format!("{DOE_HEAD}doe:\n  table: designs.csv\n"),
        Some("mounts.left.stiffness.w\n"),
        "no designs",
    );
    refused(
        &format!("{DOE_HEAD}doe:\n  table: designs.csv\n"),
        Some("mounts.left.stiffness.w\n1.5e5\nNaN\n"),
        "line 3, column `mounts.left.stiffness.w`: `NaN` is not finite",
    );
    refused(
        &format!("{DOE_HEAD}doe:\n  table: missing.csv\n"),
        None,
        "missing.csv",
    );
}

#[test]
fn an_invalid_design_among_valid_ones_is_reported_and_the_others_kept() {
    let t = tmp();
    std::fs::write(
        t.path().join("designs.csv"),
        "# left mount vertical rate, N/m\nmounts.left.stiffness.w\n1.5e5\n-1e5\n2.0e5\n",
    )
    .unwrap();
    let study = study_file(
        t.path(),
        &format!("{DOE_HEAD}doe:\n  table: designs.csv\nsensitivity: false\n"),
    );
    let r = shake(
        t.path(),
        &["study", "example:sedan-hem", &study, "--out", "o"],
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(r.stdout.contains("3 designs, 1 failed"), "{}", r.stdout);
    let out = t.path().join("o");
    assert!(!out.join("sensitivity.csv").exists());
    let csv = Csv::read(&out.join("designs.csv"));
    assert_eq!(csv.rows.len(), 3);
    let (peak, err) = (
        csv.col("peak:accel:seat.driver:LF+RF [(m/s^2)/m]"),
        csv.col("error"),
    );
    assert!(num(&csv.rows[0][peak]) > 0.0 && csv.rows[0][err].is_empty());
    assert!(num(&csv.rows[2][peak]) > 0.0 && csv.rows[2][err].is_empty());
    assert!(num(&csv.rows[1][peak]).is_nan());
    assert!(
        csv.rows[1][err..].join(",").contains("stiffness"),
        "{:?}",
        csv.rows[1]
    );
    // The valid designs are the ones a study of the base model gives.
    let model = Model::example("sedan-hem").unwrap();
    let f: Vec<f64> = (0..=590).map(|i| 0.5 + 0.05 * i as f64).collect();
    let s = Study::new(
        &model,
        &["mounts.left.stiffness.w"],
        &["peak:accel:seat.driver:LF+RF"],
        &f,
        (4.0, 25.0),
    )
    .unwrap();
    // The default band of the CLI (4:25 clipped to the grid) is the same.
    let want = s.evaluate_one(&[2.0e5]).unwrap()[0];
    assert!(close(num(&csv.rows[2][peak]), want, 1e-12));
}

#[test]
fn the_gradient_method_lowers_the_objective_within_the_bounds() {
    let t = tmp();
    let study = study_file(
        t.path(),
        "parameters:\n  - path: mounts.left.stiffness.w\n    scale: [0.6, 1.4]\n\
         metrics: [peak:accel:seat.driver:LF+RF]\n\
         optimize:\n  objective: {min: peak:accel:seat.driver:LF+RF}\n  method: gradient\n",
    );
    let r = shake(
        t.path(),
        &["study", "example:sedan-hem", &study, "--out", "o", "--json"],
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    let json: serde_json::Value = serde_json::from_str(&r.stdout).unwrap();
    let csv = Csv::read(&t.path().join("o/designs.csv"));
    let peak = csv.col("peak:accel:seat.driver:LF+RF [(m/s^2)/m]");
    let (start, best) = (num(&csv.rows[0][peak]), num(&csv.rows[1][peak]));
    assert!(best <= start, "{best} > {start}");
    let k = num(&csv.rows[1][csv.col("mounts.left.stiffness.w [N/m]")]);
    assert!((0.6 * 1.8e5 * (1.0 - 1e-12)..=1.4 * 1.8e5 * (1.0 + 1e-12)).contains(&k));
    assert_eq!(json["best"]["feasible"], true);
}

#[test]
fn full_factorial_and_a_table_of_factors_give_the_designs_they_name() {
    let t = tmp();
    // Full factorial: 3 x 2 levels, both bounds exact, last parameter fastest.
    let study = study_file(
        t.path(),
        "parameters:\n  - path: mounts.left.stiffness.w\n    lo: 1.2e5\n    hi: 2.4e5\n\
         \x20 - path: powertrain.mass\n    scale: [0.9, 1.1]\n    levels: 2\n\
         metrics: [natural_hz:1]\ndoe: full_factorial\nsensitivity: false\n",
    );
    let r = shake(
        t.path(),
        &["study", "example:sedan-hem", &study, "--out", "o"],
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    let csv = Csv::read(&t.path().join("o/designs.csv"));
    let got: Vec<(f64, f64)> = csv.rows.iter().map(|r| (num(&r[1]), num(&r[2]))).collect();
    let m = 180.0; // the base powertrain mass, kg
    let want = [
        (1.2e5, 0.9 * m),
        (1.2e5, 1.1 * m),
        (1.8e5, 0.9 * m),
        (1.8e5, 1.1 * m),
        (2.4e5, 0.9 * m),
        (2.4e5, 1.1 * m),
    ];
    assert_eq!(got.len(), want.len());
    for (g, w) in got.iter().zip(want) {
        assert!(close(g.0, w.0, 1e-15) && close(g.1, w.1, 1e-15), "{got:?}");
    }
    // A heavier powertrain on the same mounts has a lower first mode.
    let f = |i: usize| num(&csv.rows[i][3]);
    assert!(f(1) < f(0) && f(3) < f(2) && f(5) < f(4));

    // A table column of a `scale` parameter holds factors.
    let t = tmp();
    std::fs::write(t.path().join("d.csv"), "powertrain.mass\n1.0\n1.5\n").unwrap();
    let study = study_file(
        t.path(),
        "parameters:\n  - path: powertrain.mass\n    scale: [0.5, 2]\n\
         metrics: [natural_hz:1]\ndoe: {table: d.csv}\n",
    );
    let r = shake(
        t.path(),
        &["study", "example:sedan-hem", &study, "--out", "o"],
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    let csv = Csv::read(&t.path().join("o/designs.csv"));
    assert_eq!(num(&csv.rows[0][1]), m);
    assert_eq!(num(&csv.rows[1][1]), 1.5 * m);
}

/// SIGINT at each point of the write leaves the previous result whole (the
/// pauses come from the debug-build hook `SHAKE_FAULT=pause:POINT`).
#[cfg(all(unix, debug_assertions))]
#[test]
fn sigint_while_writing_leaves_the_previous_result() {
    use std::io::{BufRead, BufReader};
    use std::process::{Command, Stdio};
    let t = tmp();
    let root = t.path();
    let args = [
        "study",
        "example:sedan-hem",
        &data("doe.yaml"),
        "--out",
        "o",
    ];
    assert_eq!(shake(root, &args).code, 0);
    let snapshot = |dir: &Path| -> Vec<(String, Vec<u8>)> {
        entries(dir)
            .into_iter()
            .map(|f| {
                let b = std::fs::read(dir.join(&f)).unwrap();
                (f, b)
            })
            .collect()
    };
    let before = snapshot(&root.join("o"));
    for point in ["pause:write", "pause:exchange"] {
        let mut child = Command::new(env!("CARGO_BIN_EXE_shake-cli"))
            .args(args)
            .current_dir(root)
            .env("SHAKE_FAULT", point)
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        let mut err = BufReader::new(child.stderr.take().unwrap());
        let mut line = String::new();
        err.read_line(&mut line).unwrap();
        assert!(line.starts_with("fault: paused at"), "{point}: {line}");
        // SAFETY: a signal to our own child.
        assert_eq!(
            unsafe { libc::kill(child.id() as libc::pid_t, libc::SIGINT) },
            0
        );
        assert_eq!(child.wait().unwrap().code(), Some(130), "{point}");
        assert!(
            snapshot(&root.join("o")) == before,
            "{point}: result changed"
        );
        let staging: Vec<String> = entries(root)
            .into_iter()
            .filter(|e| e.contains(".shake-"))
            .collect();
        assert!(staging.is_empty(), "{point}: {staging:?}");
    }
}

#[test]
fn the_tornado_of_every_mount_parameter_is_the_core_tornado() {
    // docs/sensitivity.md's tornado: 42 mount parameters of sedan-hem. The
    // CLI's sensitivity.csv holds the core's analytic gradient at the base
    // design, and the docs' figure is the SVG this study writes.
    let t = tmp();
    let r = shake(
        t.path(),
        &[
            "study",
            "example:sedan-hem",
            &data("tornado.yaml"),
            "--out",
            "o",
        ],
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    let out = t.path().join("o");
    assert_svg(&out.join("tornado.svg"));
    let csv = std::fs::read_to_string(out.join("sensitivity.csv")).unwrap();
    let rows: Vec<Vec<&str>> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    assert_eq!(rows.len(), 42);
    let model = Model::example("sedan-hem").unwrap();
    let params: Vec<&str> = rows.iter().map(|r| r[1]).collect();
    let f: Vec<f64> = (0..=590).map(|i| 0.5 + 0.05 * i as f64).collect();
    let study = Study::new(
        &model,
        &params,
        &["peak:accel:seat.driver:LF+RF"],
        &f,
        (4.0, 25.0),
    )
    .unwrap();
    let g = study.gradient(&study.base_values()).unwrap();
    for (row, d) in rows.iter().zip(&g.values) {
        assert_eq!(num(row[4]), *d, "{}", row[1]);
    }
}
