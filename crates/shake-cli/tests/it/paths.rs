//! `shake-cli export --body-frf` and `shake-cli paths`: the example's rigid
//! body written as FRFs, coupled back through the model file's `body.frf`,
//! gives the idle command's seat-track response (the assembled model's),
//! the paths sum to it, and the files are the ones documented.

use crate::common::*;

/// Engine speeds and excitation whose every order-2 frequency lies on the
/// FRFs' grid (rpm / 30 Hz in steps of 1 Hz): no interpolation.
const GRID: [&str; 6] = [
    "--rpm",
    "600:1800:30",
    "--torque",
    "60",
    "--idle-rpm",
    "750",
];

/// A directory with the example's body as FRFs (`body.csv`, 10 to 60 Hz)
/// and a model file `car.yaml` whose body is given by them.
fn coupled_model() -> tempfile::TempDir {
    let t = tmp();
    let r = shake(
        t.path(),
        &[
            "export",
            "example:sedan-hem",
            "--body-frf",
            "body.csv",
            "--freq",
            "10:60:0.25",
        ],
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    // the printed model-file lines, pasted under `body:`
    let snippet = r
        .stdout
        .split_once("body:\n")
        .expect("the lines to paste")
        .1;
    assert!(
        snippet.contains("  frf: body.csv\n") && snippet.contains("driver: 3001"),
        "{snippet}"
    );
    let yaml = edited_example("sedan-hem", "body:\n", &format!("body:\n{snippet}"));
    write(t.path(), "car.yaml", &yaml);
    t
}

#[test]
fn paths_of_the_rigid_body_as_frfs_sum_to_the_assembled_idle_response() {
    let t = coupled_model();
    let grid = GRID;
    let r = shake(
        t.path(),
        &[&["paths", "car.yaml", "--out", "out"][..], &grid[..]].concat(),
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert_eq!(
        entries(&t.path().join("out")),
        [
            ".shake-output.json",
            "interface_forces.csv",
            "paths.csv",
            "paths.svg",
            "paths.txt"
        ]
    );
    assert_svg(&t.path().join("out/paths.svg"));
    // idle on the assembled example, and on the model whose body is its
    // FRFs (coupled): every response of the coupled table is the
    // assembled one's
    for (model, out) in [("example:sedan-hem", "idle"), ("car.yaml", "idle_coupled")] {
        let idle = shake(
            t.path(),
            &[&["idle", model, "--out", out][..], &grid[..]].concat(),
        );
        assert_eq!(idle.code, 0, "{}", idle.stderr);
        assert!(!idle.stderr.contains("rigid body"), "{}", idle.stderr);
    }
    let order = Csv::read(&t.path().join("idle/order.csv"));
    let coupled = Csv::read(&t.path().join("idle_coupled/order.csv"));
    assert!(coupled.rows.len() > 40 * 41, "{}", coupled.rows.len());
    for row in &coupled.rows {
        let (rpm, response) = (&row[coupled.col("rpm")], &row[coupled.col("response")]);
        let a = order.num(
            order.row(&[("rpm", rpm), ("response", response)]),
            "magnitude",
        );
        let b = coupled.num(row, "magnitude");
        assert!(
            (a - b).abs() <= 1e-9 * a.max(1e-30),
            "{response} at {rpm} rpm: {a} against {b}"
        );
    }
    let paths = Csv::read(&t.path().join("out/paths.csv"));
    let forces = Csv::read(&t.path().join("out/interface_forces.csv"));
    for rpm in ["600", "990", "1800"] {
        let assembled = order.row(&[("rpm", rpm), ("response", "accel:seat.driver")]);
        let total = paths.row(&[("rpm", rpm), ("path", "total")]);
        let (a, b) = (
            order.num(assembled, "magnitude"),
            paths.num(total, "magnitude"),
        );
        assert!((a - b).abs() < 1e-9 * a, "{rpm} rpm: {a} against {b}");
        // the paths (real and imaginary parts) sum to the total
        let (mut re, mut im) = (0.0, 0.0);
        for row in paths.rows.iter().filter(|r| r[0] == rpm && r[3] != "total") {
            re += paths.num(row, "real");
            im += paths.num(row, "imag");
        }
        let (tr, ti) = (paths.num(total, "real"), paths.num(total, "imag"));
        assert!(
            ((re - tr).powi(2) + (im - ti).powi(2)).sqrt() < 1e-12 * b,
            "{rpm} rpm"
        );
        assert_eq!(paths.rows.iter().filter(|r| r[0] == rpm).count(), 4 * 3 + 1);
        // the coupled mount forces: the right mount's along z against the
        // idle command's in its own axes (its w axis is z in this model)
        let g = forces.row(&[("rpm", rpm), ("connector", "right"), ("direction", "z")]);
        let w = order.row(&[("rpm", rpm), ("response", "force:mount.right.w")]);
        let (fa, fb) = (
            order.num(w, "magnitude"),
            forces.num(g, "coupled_magnitude"),
        );
        assert!((fa - fb).abs() < 1e-9 * fa, "{rpm} rpm: {fa} against {fb}");
    }
    // the table at idle, ranked, with shares summing to 100 %
    assert!(
        r.stdout.contains("receiver `driver` at 750 rpm"),
        "{}",
        r.stdout
    );
    let shares: f64 = r
        .stdout
        .lines()
        .filter_map(|l| l.split_whitespace().find(|w| w.ends_with('%')))
        .map(|w| w.trim_end_matches('%').parse::<f64>().unwrap())
        .sum();
    assert!((shares - 100.0).abs() < 0.5, "{shares}");
    // JSON
    let j = shake(
        t.path(),
        &[&["paths", "car.yaml", "--json"][..], &grid[..]].concat(),
    );
    assert_eq!(j.code, 0, "{}", j.stderr);
    let v: serde_json::Value = serde_json::from_str(&j.stdout).unwrap();
    assert_eq!(v["receiver"], "driver");
    assert_eq!(v["paths"].as_array().unwrap().len(), 12);
}

#[test]
fn paths_refuse_what_they_cannot_couple_and_write_nothing() {
    let t = coupled_model();
    assert_bad_input(
        t.path(),
        &[
            (
                vec!["paths", "example:sedan-hem", "--torque", "60"],
                "not given by FRFs",
            ),
            (
                vec![
                    "paths",
                    "car.yaml",
                    "--rpm",
                    "600:1800:10",
                    "--receiver",
                    "nosuch",
                    "--out",
                    "o1",
                ],
                "unknown receiver `nosuch`",
            ),
            // 3000 rpm at order 2 is 100 Hz, beyond the FRFs' 60 Hz
            (
                vec!["paths", "car.yaml", "--rpm", "600:3000:100", "--out", "o2"],
                "outside the FRFs",
            ),
        ],
    );
    assert!(!t.path().join("o1").exists() && !t.path().join("o2").exists());
    // check lists the FRF body, then refuses it once its file is gone
    let c = shake(t.path(), &["check", "car.yaml"]);
    assert_eq!(c.code, 0, "{}", c.stderr);
    assert!(
        c.stdout.contains("body given by FRFs: ")
            && c.stdout.contains("(10 to 60 Hz, 201 frequencies"),
        "{}",
        c.stdout
    );
    assert!(c
        .stdout
        .contains("interface: right 4001, left 4002, front 4003, rear 4004"));
    // every FRF the coupling needs is taken from the file: a microphone
    // whose point has none is refused, named
    let yaml = std::fs::read_to_string(t.path().join("car.yaml")).unwrap();
    let with_mic = yaml.replacen(
        "  receivers:\n",
        "  microphones:\n    ear: 9001\n  receivers:\n",
        1,
    );
    write(t.path(), "mic.yaml", &with_mic);
    let c = shake(t.path(), &["check", "mic.yaml"]);
    assert_eq!(c.code, 2, "{}", c.stderr);
    assert!(
        c.stderr.contains("body.frf: ") && c.stderr.contains("to microphone `ear`"),
        "{}",
        c.stderr
    );
    // a missing FRF file names it
    std::fs::remove_file(t.path().join("body.csv")).unwrap();
    let c = shake(t.path(), &["check", "car.yaml"]);
    assert_eq!(c.code, 2, "{}", c.stderr);
    assert!(
        c.stderr.contains("body.frf: ") && c.stderr.contains("cannot open"),
        "{}",
        c.stderr
    );
    let r = shake(t.path(), &["paths", "car.yaml"]);
    assert_ne!(r.code, 0);
    assert!(
        r.stderr.contains("body.csv") && r.stderr.contains("cannot open"),
        "{}",
        r.stderr
    );
}

#[test]
fn the_worked_example_of_the_substructuring_docs_is_what_the_commands_print() {
    let docs =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/substructuring.md");
    let text = std::fs::read_to_string(docs).unwrap();
    let block = text
        .split_once("<!-- worked-example -->\n```text\n")
        .and_then(|(_, rest)| rest.split_once("```\n<!-- /worked-example -->"))
        .expect("the worked example's table")
        .0;
    let t = coupled_model();
    let r = shake(
        t.path(),
        &[
            "paths",
            "car.yaml",
            "--rpm",
            "600:1800:10",
            "--torque",
            "60",
        ],
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    for line in block.lines() {
        assert!(
            r.stdout.lines().any(|l| l.trim_end() == line.trim_end()),
            "the docs' line {line:?} is not in the output:\n{}",
            r.stdout
        );
    }
}

#[test]
fn a_what_if_recoupled_to_the_same_frfs_is_the_edited_model_file() {
    let t = coupled_model();
    let grid = GRID;
    let r = shake(
        t.path(),
        &[
            &["paths", "car.yaml", "--out", "what-if"][..],
            &grid[..],
            &["--what-if", "mounts.rear.stiffness.w=60e3"][..],
        ]
        .concat(),
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(
        r.stdout
            .contains("what if mounts.rear.stiffness.w = 60000 N/m"),
        "{}",
        r.stdout
    );
    // the same change written into the model file, run on its own
    let yaml = std::fs::read_to_string(t.path().join("car.yaml")).unwrap();
    let edited = yaml.replacen(
        "    stiffness: [80.0e+3, 30.0e+3, 40.0e+3]",
        "    stiffness: [80.0e+3, 30.0e+3, 60.0e+3]",
        1,
    );
    assert_ne!(
        edited, yaml,
        "the rear mount's rates changed in the example"
    );
    write(t.path(), "stiffer.yaml", &edited);
    let s = shake(
        t.path(),
        &[
            &["paths", "stiffer.yaml", "--out", "stiffer"][..],
            &grid[..],
        ]
        .concat(),
    );
    assert_eq!(s.code, 0, "{}", s.stderr);
    let a = Csv::read(&t.path().join("what-if/paths_what_if.csv"));
    let b = Csv::read(&t.path().join("stiffer/paths.csv"));
    assert_eq!(a.rows.len(), b.rows.len());
    for (x, y) in a.rows.iter().zip(&b.rows) {
        assert_eq!(x[..5], y[..5]);
        let (u, v) = (a.num(x, "magnitude"), b.num(y, "magnitude"));
        assert!(
            (u - v).abs() <= 1e-12 * v.max(1e-300),
            "{x:?} against {y:?}"
        );
    }
    assert_bad_input(
        t.path(),
        &[
            (
                vec!["paths", "car.yaml", "--what-if", "mounts.rear.stiffness.w"],
                "expected PARAM=VALUE",
            ),
            (
                vec![
                    "paths",
                    "car.yaml",
                    "--what-if",
                    "mounts.nosuch.stiffness.w=1",
                ],
                "nosuch",
            ),
            (
                vec![
                    "paths",
                    "car.yaml",
                    "--what-if",
                    "mounts.rear.stiffness.w=-5",
                ],
                "--what-if",
            ),
        ],
    );
}

#[test]
fn run_compare_and_ride_of_a_body_given_by_frfs_are_the_assembled_models() {
    let t = coupled_model();
    // on the FRFs' own grid: no interpolation
    let freq = ["--freq", "10:60:0.25"];
    for (model, out) in [("example:sedan-hem", "a"), ("car.yaml", "c")] {
        let r = shake(
            t.path(),
            &[&["run", model, "--out", out][..], &freq[..]].concat(),
        );
        assert_eq!(r.code, 0, "{}", r.stderr);
    }
    let a = Csv::read(&t.path().join("a/frf.csv"));
    let c = Csv::read(&t.path().join("c/frf.csv"));
    // the powertrain's DOFs, the seat, the mounts and the resultant: 4 road
    // inputs at 201 frequencies
    assert!(c.rows.len() > 201 * 4 * 60, "{}", c.rows.len());
    let key = |csv: &Csv, row: &[String]| {
        ["frequency_hz", "response", "input"].map(|k| row[csv.col(k)].clone())
    };
    let assembled: std::collections::HashMap<[String; 3], &Vec<String>> =
        a.rows.iter().map(|row| (key(&a, row), row)).collect();
    for row in &c.rows {
        let [f, response, input] = key(&c, row);
        let want = assembled[&[f.clone(), response.clone(), input.clone()]];
        for part in ["real", "imag"] {
            let (x, y) = (a.num(want, part), c.num(row, part));
            let scale = a.num(want, "magnitude");
            assert!(
                (x - y).abs() <= 1e-9 * scale,
                "{response} {input} {f} Hz {part}: {x} against {y}"
            );
        }
    }
    // peaks refined between the FRFs' points, where they are interpolated
    let (pa, pc) = (
        Csv::read(&t.path().join("a/peaks.csv")),
        Csv::read(&t.path().join("c/peaks.csv")),
    );
    for input in ["LF", "RF", "LR", "RR"] {
        let key = [("response", "accel:seat.driver"), ("input", input)];
        let (x, y) = (
            pa.num(pa.row(&key), "magnitude"),
            pc.num(pc.row(&key), "magnitude"),
        );
        assert!((x - y).abs() < 2e-3 * x, "{input}: {x} against {y}");
    }
    // the comparison of the two: the same peaks
    let r = shake(
        t.path(),
        &[
            &[
                "compare",
                "car.yaml",
                "example:sedan-hem",
                "--no-idle",
                "--json",
            ][..],
            &freq[..],
        ]
        .concat(),
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    let v: serde_json::Value = serde_json::from_str(&r.stdout).unwrap();
    let rows = v["variants"][0]["peaks"].as_array().unwrap();
    assert!(!rows.is_empty());
    for row in rows {
        let change = row["magnitude_change_percent"].as_f64().unwrap();
        assert!(change.abs() < 1.0, "{row}");
    }
    // ride through the body's road FRFs: the assembled a_w
    let ride = |model: &str| {
        let r = shake(
            t.path(),
            &[
                &["ride", model, "--speed-kmh", "60", "--road", "C", "--json"][..],
                &freq[..],
            ]
            .concat(),
        );
        assert_eq!(r.code, 0, "{}", r.stderr);
        serde_json::from_str::<serde_json::Value>(&r.stdout).unwrap()
    };
    let (x, y) = (ride("example:sedan-hem"), ride("car.yaml"));
    let aw = |v: &serde_json::Value| v["results"][0]["weighted_rms"].as_f64().unwrap();
    assert!((aw(&x) - aw(&y)).abs() < 1e-9 * aw(&x), "{x} against {y}");
    // a grid outside the FRFs is refused, naming the file, and writes nothing
    let bad = shake(
        t.path(),
        &["run", "car.yaml", "--freq", "5:60:0.25", "--out", "bad"],
    );
    assert_eq!(bad.code, 2, "{}", bad.stderr);
    assert!(
        bad.stderr.contains("outside the FRFs of") && bad.stderr.contains("body.csv"),
        "{}",
        bad.stderr
    );
    assert!(!t.path().join("bad").exists());
    // without the road's FRFs: a ride, and a run of a model without
    // excitations, have no inputs; refused, naming body.road
    let yaml = std::fs::read_to_string(t.path().join("car.yaml")).unwrap();
    let start = yaml.find("  road:\n").unwrap();
    let end = start + yaml[start..].find("RR: road\n").unwrap() + "RR: road\n".len();
    write(
        t.path(),
        "noroad.yaml",
        &format!("{}{}", &yaml[..start], &yaml[end..]),
    );
    for args in [
        vec![
            "ride",
            "noroad.yaml",
            "--speed-kmh",
            "60",
            "--road",
            "C",
            "--freq",
            "10:60:0.25",
        ],
        vec![
            "run",
            "noroad.yaml",
            "--freq",
            "10:60:0.25",
            "--out",
            "noroad",
        ],
    ] {
        let r = shake(t.path(), &args);
        assert_eq!(r.code, 2, "{args:?}: {}", r.stderr);
        assert!(r.stderr.contains("body.road"), "{args:?}: {}", r.stderr);
    }
    assert!(!t.path().join("noroad").exists());
}

#[test]
fn a_study_of_a_body_given_by_frfs_couples_each_design() {
    let t = coupled_model();
    let study = |grid: &str| {
        format!(
            "parameters:\n  - path: mounts.left.stiffness.w\n    lo: 1.2e5\n    hi: 2.4e5\n\
             metrics:\n  - peak:accel:seat.driver:LF+RF\n  - idle:accel:seat.driver:750\n\
             grid: \"{grid}\"\nband: \"10:25\"\ndoe:\n  latin_hypercube: {{n: 6, seed: 3}}\n"
        )
    };
    write(t.path(), "study.yaml", &study("10:30:0.25"));
    let r = shake(t.path(), &["study", "car.yaml", "study.yaml", "--out", "o"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    // the designs against the assembled model: the idle metric (25 Hz, a
    // point of the FRFs) to 1e-9, the peak (refined between them) to 0.2 %
    let designs = Csv::read(&t.path().join("o/designs.csv"));
    assert_eq!(designs.rows.len(), 6);
    let f: Vec<f64> = (0..=80).map(|i| 10.0 + 0.25 * i as f64).collect();
    let base = shake_core::Model::example("sedan-hem").unwrap();
    let metrics = ["peak:accel:seat.driver:LF+RF", "idle:accel:seat.driver:750"];
    let assembled = shake_core::Study::new(
        &base,
        &["mounts.left.stiffness.w"],
        &metrics,
        &f,
        (10.0, 25.0),
    )
    .unwrap();
    for row in &designs.rows {
        let k = designs.num(row, "mounts.left.stiffness.w [N/m]");
        let want = assembled.evaluate_one(&[k]).unwrap();
        let (peak, idle) = (
            designs.num(row, "peak:accel:seat.driver:LF+RF [(m/s^2)/m]"),
            designs.num(row, "idle:accel:seat.driver:750:2 [m/s^2/(N m)]"),
        );
        assert!(
            (peak - want[0]).abs() < 2e-3 * want[0],
            "{peak} against {}",
            want[0]
        );
        assert!(
            (idle - want[1]).abs() < 1e-9 * want[1],
            "{idle} against {}",
            want[1]
        );
    }
    // a grid outside the FRFs: refused before any design, naming the file
    write(t.path(), "study.yaml", &study("5:30:0.25"));
    let r = shake(
        t.path(),
        &["study", "car.yaml", "study.yaml", "--out", "bad"],
    );
    assert_eq!(r.code, 2, "{}", r.stderr);
    assert!(
        r.stderr.contains("outside the FRFs of") && r.stderr.contains("body.csv"),
        "{}",
        r.stderr
    );
    assert!(!t.path().join("bad").exists());
}

#[test]
fn a_microphone_in_pa_per_n_is_a_receiver_of_idle_and_paths() {
    let t = coupled_model();
    // A microphone whose FRFs are the seat's times 2e4 Pa/m.
    let table = std::fs::read_to_string(t.path().join("body.csv")).unwrap();
    let mut extra = String::new();
    for line in table.lines().skip(1) {
        let c: Vec<&str> = line.split(',').collect();
        if c[1] != "3001" {
            continue;
        }
        let unit = match c[7] {
            "m/N" => "Pa/N",
            "m/m" => "Pa/m",
            u => panic!("unit {u}"),
        };
        let v = |k: usize| c[k].parse::<f64>().unwrap() * 2.0e4;
        extra += &format!(
            "{},9001,s,{},{},{:?},{:?},{unit}\n",
            c[0],
            c[3],
            c[4],
            v(5),
            v(6)
        );
    }
    std::fs::write(t.path().join("body.csv"), table + &extra).unwrap();
    let yaml = std::fs::read_to_string(t.path().join("car.yaml")).unwrap();
    let yaml = yaml.replacen(
        "  receivers:\n",
        "  microphones:\n    ear: 9001\n  receivers:\n",
        1,
    );
    write(t.path(), "car.yaml", &yaml);
    let grid = GRID;
    let r = shake(
        t.path(),
        &[
            &["paths", "car.yaml", "--receiver", "ear", "--out", "ear"][..],
            &grid[..],
        ]
        .concat(),
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(r.stdout.contains("|p| Pa"), "{}", r.stdout);
    let idle = shake(
        t.path(),
        &[&["idle", "car.yaml", "--out", "idle"][..], &grid[..]].concat(),
    );
    assert_eq!(idle.code, 0, "{}", idle.stderr);
    assert!(idle.stdout.contains("pressure:mic.ear"), "{}", idle.stdout);
    let order = Csv::read(&t.path().join("idle/order.csv"));
    let paths = Csv::read(&t.path().join("ear/paths.csv"));
    for rpm in ["600", "750", "1800"] {
        let seat = order.row(&[("rpm", rpm), ("response", "accel:seat.driver")]);
        let mic = order.row(&[("rpm", rpm), ("response", "pressure:mic.ear")]);
        assert_eq!(mic[order.col("unit")], "Pa");
        let w = std::f64::consts::TAU * order.num(seat, "frequency_hz");
        let want = 2.0e4 * order.num(seat, "magnitude") / (w * w);
        let got = order.num(mic, "magnitude");
        assert!(
            (got - want).abs() < 1e-9 * want,
            "{rpm} rpm: {got} against {want}"
        );
        let total = paths.row(&[("rpm", rpm), ("path", "total")]);
        assert_eq!(total[paths.col("unit")], "Pa");
        assert!(
            (paths.num(total, "magnitude") - got).abs() < 1e-9 * got,
            "{rpm} rpm"
        );
    }
}
