//! `shake-cli run` end to end: the files it writes and their contract.
//! frf.csv has the exact header and one row per frequency, response and
//! input, with magnitude = hypot(real, imag) and exact (round-trip) numbers;
//! peaks.csv reproduces the seat-track peaks of an independent
//! implementation; hydraulic mounts get mount_stiffness.csv and a plot;
//! SVGs are valid-looking; serial and parallel sweeps write identical files;
//! a second run into the same directory leaves no stale files of the first;
//! the `unit` columns of frf.csv and peaks.csv are per (response, input)
//! pair: per metre of road input, per N of a force, per N m of a torque.

use crate::common;
use crate::reference;
use common::*;
use reference::Reference;
use std::path::Path;

const FRF_HEADER: &str = "frequency_hz,response,input,real,imag,magnitude,phase_deg,unit";

fn run_ok(dir: &Path, args: &[&str]) -> String {
    let r = shake(dir, args);
    assert_eq!(r.code, 0, "stderr: {}", r.stderr);
    assert!(r.stderr.is_empty(), "stderr: {}", r.stderr);
    r.stdout
}

#[test]
fn the_help_quotes_the_size_of_frf_csv_per_frequency() {
    let t = tmp();
    run_ok(t.path(), &["run", "example:sedan-hem", "--out", "o"]);
    let bytes = std::fs::metadata(t.path().join("o/frf.csv")).unwrap().len() as f64;
    let per_frequency_kb = bytes / 591.0 / 1e3;
    let help = shake(t.path(), &["run", "--help"]).stdout;
    let help = help.split_whitespace().collect::<Vec<_>>().join(" ");
    let quoted = format!(
        "about {:.0} kB per frequency for the 14-DOF sedan-hem",
        per_frequency_kb
    );
    assert!(
        help.contains(&quoted),
        "{per_frequency_kb} kB measured; help: {help}"
    );
}

#[test]
fn frf_csv_has_the_contract_shape() {
    let t = tmp();
    run_ok(
        t.path(),
        &[
            "run",
            "example:sedan-hem",
            "--freq",
            "1:5:0.5",
            "--out",
            "o",
        ],
    );
    let csv = Csv::read(&t.path().join("o/frf.csv"));
    assert_eq!(csv.header, FRF_HEADER);

    let model = shake_core::Model::example("sedan-hem").unwrap();
    let n_dof = model.dofs().names().len(); // 14
                                            // Per mount: force x, y, z and u, v, w, deflection and isolation u, v,
                                            // w (no rotational rates, so no moment); then the resultant force and
                                            // moment on the body.
    let n_resp = 2 * n_dof + model.seat_tracks().len() + 12 * model.mounts().len() + 6;
    let n_in = model.wheels().len();
    let n_freq = 9; // 1, 1.5, ..., 5
    assert_eq!(csv.rows.len(), n_freq * n_resp * n_in);

    // Order: frequency outermost, then response (core order), then input.
    assert_eq!(csv.rows[0][..3], ["1", "disp:powertrain.x", "LF"]);
    assert_eq!(csv.rows[1][..3], ["1", "disp:powertrain.x", "RF"]);
    assert_eq!(csv.rows[n_in][1], "disp:powertrain.y");
    assert_eq!(csv.rows[n_resp * n_in][0], "1.5");
    let last = csv.rows.last().unwrap();
    assert_eq!(last[..3], ["5", "moment:body.resultant.z", "RR"]);

    let (re, im, mag, ph) = (
        csv.col("real"),
        csv.col("imag"),
        csv.col("magnitude"),
        csv.col("phase_deg"),
    );
    for row in &csv.rows {
        let v: Vec<f64> = [re, im, mag, ph]
            .iter()
            .map(|&i| row[i].parse().unwrap())
            .collect();
        let h = v[0].hypot(v[1]);
        assert!((v[2] - h).abs() <= 1e-14 * h.max(1e-300), "{row:?}");
        assert!(
            (v[3] - v[1].atan2(v[0]).to_degrees()).abs() < 1e-9,
            "{row:?}"
        );
    }
}

#[test]
fn frf_numbers_are_exact() {
    // The CSV carries the core's f64 values bit for bit.
    let t = tmp();
    run_ok(
        t.path(),
        &[
            "run",
            "example:sedan-hem",
            "--freq",
            "2:3:0.5",
            "--out",
            "o",
        ],
    );
    let csv = Csv::read(&t.path().join("o/frf.csv"));
    let model = shake_core::Model::example("sedan-hem").unwrap();
    let r = model.frequency_response(&[2.0, 2.5, 3.0]).unwrap();
    let id = shake_core::ResponseId::parse("accel:seat.driver", &r.labels).unwrap();
    let v = r.value(id, 1, r.input_index("LR").unwrap());
    let row = csv.row(&[
        ("frequency_hz", "2.5"),
        ("response", "accel:seat.driver"),
        ("input", "LR"),
    ]);
    assert_eq!(csv.num(row, "real").to_bits(), v.re.to_bits());
    assert_eq!(csv.num(row, "imag").to_bits(), v.im.to_bits());
}

/// Peak frequency and magnitude of the driver seat track for `input`.
fn seat_peak(dir: &Path, input: &str) -> (f64, f64, String) {
    let csv = Csv::read(&dir.join("peaks.csv"));
    let row = csv.row(&[("response", "accel:seat.driver"), ("input", input)]);
    (
        csv.num(row, "frequency_hz"),
        csv.num(row, "magnitude"),
        row[csv.col("at_band_edge")].clone(),
    )
}

/// Checks the seat-track peak in `dir`'s peaks.csv against the reference
/// peak of the built-in `model` for `input` (tests/data/reference.json).
fn assert_peak(dir: &Path, model: &str, input: &str) {
    let reference = Reference::load();
    let want = reference.seat_peak(model, input);
    let (pf, pm, edge) = seat_peak(dir, input);
    let what = format!("{model} {input}");
    reference.assert_frequency(pf, want.frequency_hz, &what);
    reference.assert_magnitude(pm, want.magnitude, &what);
    assert_eq!(edge, "false");
}

#[test]
fn peaks_match_the_independent_reference() {
    let t = tmp();
    let out = run_ok(t.path(), &["run", "example:sedan-hem", "--out", "hem"]);
    run_ok(
        t.path(),
        &["run", "example:sedan-rubber", "--out", "rubber"],
    );
    let (hem, rubber) = (t.path().join("hem"), t.path().join("rubber"));
    assert_peak(&hem, "sedan-hem", "LF");
    assert_peak(&hem, "sedan-hem", "RF");
    assert_peak(&rubber, "sedan-rubber", "LF");
    assert_peak(&rubber, "sedan-rubber", "RF");

    let csv = Csv::read(&hem.join("peaks.csv"));
    assert_eq!(
        csv.header,
        "response,input,unit,frequency_hz,magnitude,at_band_edge,band"
    );
    // Every linear response: 14 DOFs twice, one seat track, 4 mounts x 9
    // (no isolation), the resultant's 6.
    assert_eq!(
        csv.rows.len(),
        (2 * 14 + 1 + 4 * 9 + 6) * 4,
        "every response and input"
    );
    let row = csv.row(&[("response", "accel:seat.driver"), ("input", "LF")]);
    assert_eq!(row[csv.col("unit")], "(m/s^2)/m");
    assert_eq!(row[csv.col("band")], "4:25");

    // The stdout table: seat track and body bounce per input.
    assert!(out.contains("sedan-hem: peaks in 4:25 Hz"), "{out}");
    let lf = out
        .lines()
        .find(|l| l.contains("accel:seat.driver") && l.contains(" LF "))
        .unwrap_or_else(|| panic!("no seat LF line in\n{out}"));
    let want = Reference::load().seat_peak("sedan-hem", "LF");
    let (f, m) = (
        format!("{:.3}", want.frequency_hz),
        format!("{:.2}", want.magnitude),
    );
    assert!(
        lf.contains(&f) && lf.contains(&m) && lf.contains("(m/s^2)/m"),
        "{lf}"
    );
    assert_eq!(
        out.lines().filter(|l| l.contains("accel:body.z")).count(),
        4,
        "{out}"
    );
}

#[test]
fn peaks_do_not_depend_on_the_grid_step() {
    let t = tmp();
    run_ok(
        t.path(),
        &[
            "run",
            "example:sedan-hem",
            "--freq",
            "4:25:0.1",
            "--out",
            "o",
        ],
    );
    assert_peak(&t.path().join("o"), "sedan-hem", "LF");
}

#[test]
fn band_option_and_band_edge() {
    let t = tmp();
    // Between 3 and 6 Hz the LF seat response only rises: the peak is the edge.
    run_ok(
        t.path(),
        &["run", "example:sedan-hem", "--band", "3:6", "--out", "o"],
    );
    let (f, _, edge) = seat_peak(&t.path().join("o"), "LF");
    assert!((f - 6.0).abs() < 1e-6, "{f}");
    assert_eq!(edge, "true");
    let csv = Csv::read(&t.path().join("o/peaks.csv"));
    assert!(csv.rows.iter().all(|r| r[csv.col("band")] == "3:6"));
}

#[test]
fn hydraulic_mount_stiffness_and_plots() {
    let t = tmp();
    run_ok(t.path(), &["run", "example:sedan-hem", "--out", "o"]);
    let o = t.path().join("o");
    assert_eq!(
        entries(&o),
        [
            ".shake-output.json",
            "body_acceleration.svg",
            "frf.csv",
            "mount_right.svg",
            "mount_stiffness.csv",
            "peaks.csv",
            "report.html",
            "run.txt",
            "seat_driver.svg"
        ]
    );
    let csv = Csv::read(&o.join("mount_stiffness.csv"));
    assert_eq!(
        csv.header,
        "frequency_hz,mount,real,imag,magnitude,loss_angle_deg,unit"
    );
    assert_eq!(csv.rows.len(), 591);
    assert!(csv.rows.iter().all(|r| r[csv.col("unit")] == "N/m"));
    // The example's documented mount: loss-angle peak 52.7 deg near 9.63 Hz.
    let best = csv
        .rows
        .iter()
        .max_by(|a, b| {
            csv.num(a, "loss_angle_deg")
                .total_cmp(&csv.num(b, "loss_angle_deg"))
        })
        .unwrap();
    assert!((csv.num(best, "loss_angle_deg") - 52.7).abs() < 0.1);
    assert!((csv.num(best, "frequency_hz") - 9.63).abs() < 0.06);

    for f in [
        "body_acceleration.svg",
        "mount_right.svg",
        "seat_driver.svg",
    ] {
        assert_svg(&o.join(f));
    }
    let seat = std::fs::read_to_string(o.join("seat_driver.svg")).unwrap();
    for text in [
        "sedan-hem",
        "Frequency (Hz)",
        "(m/s^2)/m",
        ">\nLF\n<",
        ">\nRR\n<",
    ] {
        assert!(seat.contains(text), "seat plot lacks {text:?}");
    }
    let body = std::fs::read_to_string(o.join("body_acceleration.svg")).unwrap();
    for text in ["bounce", "roll", "pitch", "(rad/s^2)/m"] {
        assert!(body.contains(text), "body plot lacks {text:?}");
    }
    let mount = std::fs::read_to_string(o.join("mount_right.svg")).unwrap();
    for text in ["kN/m", "loss angle (deg)"] {
        assert!(mount.contains(text), "mount plot lacks {text:?}");
    }
}

#[test]
fn serial_and_parallel_write_identical_files() {
    let t = tmp();
    run_ok(t.path(), &["run", "example:sedan-hem", "--out", "p"]);
    run_ok(
        t.path(),
        &["run", "example:sedan-hem", "--serial", "--out", "s"],
    );
    for f in ["frf.csv", "peaks.csv", "mount_stiffness.csv"] {
        let a = std::fs::read(t.path().join("p").join(f)).unwrap();
        let b = std::fs::read(t.path().join("s").join(f)).unwrap();
        assert!(a == b, "{f} differs");
    }
}

#[test]
fn rerun_replaces_the_whole_result() {
    let t = tmp();
    run_ok(t.path(), &["run", "example:sedan-hem", "--out", "o"]);
    run_ok(t.path(), &["run", "example:sedan-rubber", "--out", "o"]);
    let o = t.path().join("o");
    // No hydraulic mount any more: its files are gone.
    assert_eq!(
        entries(&o),
        [
            ".shake-output.json",
            "body_acceleration.svg",
            "frf.csv",
            "peaks.csv",
            "report.html",
            "run.txt",
            "seat_driver.svg"
        ]
    );
    let run = std::fs::read_to_string(o.join("run.txt")).unwrap();
    assert!(run.contains("model: sedan-rubber"), "{run}");
    assert_peak(&o, "sedan-rubber", "LF");
    // Nothing left next to it either.
    assert_eq!(entries(t.path()), ["o"]);
}

#[test]
fn model_from_a_file_and_default_out_dir() {
    let t = tmp();
    let yaml = shake_core::example_yaml("sedan-hem").unwrap();
    write(t.path(), "car.yaml", yaml);
    let out = run_ok(t.path(), &["run", "car.yaml", "--freq", "5:15:0.05"]);
    assert!(out.contains("shake-out"), "{out}");
    assert_peak(&t.path().join("shake-out"), "sedan-hem", "LF");
    let run = std::fs::read_to_string(t.path().join("shake-out/run.txt")).unwrap();
    assert!(run.contains("model: sedan-hem (car.yaml)"), "{run}");
    assert!(run.contains("grid: 5:15:0.05 Hz, 201 points"), "{run}");
    assert!(run.contains("band: 5:15 Hz"), "{run}");
}

#[test]
fn no_frf_skips_only_the_big_file() {
    let t = tmp();
    run_ok(
        t.path(),
        &["run", "example:sedan-hem", "--no-frf", "--out", "o"],
    );
    let files = entries(&t.path().join("o"));
    assert!(!files.contains(&"frf.csv".to_string()), "{files:?}");
    assert!(files.contains(&"peaks.csv".to_string()), "{files:?}");
    assert_peak(&t.path().join("o"), "sedan-hem", "LF");
}

#[test]
fn odd_names_make_safe_file_names_and_quoted_fields() {
    let t = tmp();
    let yaml = edited_example(
        "sedan-hem",
        "  - {name: driver, position: [1.40, -0.37]}",
        "  - {name: driver, position: [1.40, -0.37]}\n  - {name: \"rear/left, outer\", position: [2.2, -0.5]}",
    );
    write(t.path(), "seats.yaml", &yaml);
    run_ok(
        t.path(),
        &["run", "seats.yaml", "--freq", "5:15:0.1", "--out", "o"],
    );
    let o = t.path().join("o");
    assert_svg(&o.join("seat_rear+2Fleft+2C+20outer.svg"));
    assert_svg(&o.join("seat_driver.svg"));
    let peaks = std::fs::read_to_string(o.join("peaks.csv")).unwrap();
    assert!(
        peaks.contains("\n\"accel:seat.rear/left, outer\",LF,(m/s^2)/m,"),
        "{peaks}"
    );
}

#[test]
fn units_are_per_response_and_input() {
    let t = tmp();
    let mut yaml = shake_core::example_yaml("sedan-hem").unwrap().to_string();
    yaml.push_str(
        "excitations:\n  - name: engine\n    torque: crank\n  - name: unbalance\n    force: [0.0, 0.0, 1.0]\n",
    );
    write(t.path(), "car.yaml", &yaml);
    run_ok(
        t.path(),
        &["run", "car.yaml", "--freq", "5:6:0.5", "--out", "o"],
    );
    let frf = Csv::read(&t.path().join("o/frf.csv"));
    assert_eq!(frf.header, FRF_HEADER);
    // 6 inputs: the wheels, then the excitations in file order.
    let n_resp = 2 * 14 + 1 + 12 * 4 + 6;
    assert_eq!(frf.rows.len(), 3 * n_resp * 6);
    assert_eq!(frf.rows[4][2], "engine");
    assert_eq!(frf.rows[5][2], "unbalance");
    for (response, input, unit) in [
        ("accel:seat.driver", "LF", "(m/s^2)/m"),
        ("accel:seat.driver", "engine", "(m/s^2)/(N m)"),
        ("accel:seat.driver", "unbalance", "(m/s^2)/N"),
        ("force:mount.right.z", "RR", "N/m"),
        ("force:mount.right.z", "engine", "N/(N m)"),
        ("force:mount.right.z", "unbalance", "N/N"),
        ("disp:powertrain.rx", "engine", "rad/(N m)"),
        ("disp:body.z", "unbalance", "m/N"),
    ] {
        let row = frf.row(&[
            ("frequency_hz", "5"),
            ("response", response),
            ("input", input),
        ]);
        assert_eq!(row[frf.col("unit")], unit, "{response} {input}");
        let peaks = Csv::read(&t.path().join("o/peaks.csv"));
        let row = peaks.row(&[("response", response), ("input", input)]);
        assert_eq!(row[peaks.col("unit")], unit, "peaks.csv {response} {input}");
    }
    let svg = std::fs::read_to_string(t.path().join("o/seat_driver.svg")).unwrap();
    for text in [
        "(m/s^2)/m",
        "(m/s^2)/(N m)",
        "(m/s^2)/N",
        "per excitation torque",
    ] {
        assert!(svg.contains(text), "seat_driver.svg lacks {text}");
    }
}

/// `--log` draws the acceleration magnitudes on log axes; without it they
/// are linear (the mount stiffness plot stays linear either way).
#[test]
fn log_axes_on_request() {
    let t = tmp();
    for (out, extra) in [("lin", None), ("log", Some("--log"))] {
        let mut args = vec![
            "run",
            "example:sedan-hem",
            "--freq",
            "1:20:0.5",
            "--out",
            out,
        ];
        args.extend(extra);
        run_ok(t.path(), &args);
        let seat = std::fs::read_to_string(t.path().join(out).join("seat_driver.svg")).unwrap();
        assert_eq!(seat.contains("(log scale)"), extra.is_some(), "{out}");
        let mount = std::fs::read_to_string(t.path().join(out).join("mount_right.svg")).unwrap();
        assert!(!mount.contains("(log scale)"));
    }
}

/// `--format uff58`: frf.uff instead of frf.csv, one record per response and
/// input of the CSV, fixed-width printable ASCII whatever the model's names
/// (a name is cut to its field, `?` for what ASCII cannot hold); pyuff reads
/// the numbers back in the Python tests (tests/test_exchange_uff.py).
#[test]
fn uff58_has_one_fixed_width_record_per_response_and_input() {
    let t = tmp();
    let long = "rechts-Motorlager-hydraulisch-\u{fc}";
    let yaml = edited_example("sedan-hem", "  - name: right", &format!("  - name: {long}"));
    let model = write(t.path(), "car.yaml", &yaml);
    let model = model.to_str().unwrap();
    let grid = ["--freq", "1:5:0.5"];
    run_ok(
        t.path(),
        &[&["run", model, "--out", "c"][..], &grid].concat(),
    );
    run_ok(
        t.path(),
        &[
            &["run", model, "--out", "u", "--format", "uff58"][..],
            &grid,
        ]
        .concat(),
    );
    let files = entries(&t.path().join("u"));
    assert!(files.contains(&"frf.uff".to_string()), "{files:?}");
    assert!(!files.contains(&"frf.csv".to_string()), "{files:?}");
    let manifest = std::fs::read_to_string(t.path().join("u/.shake-output.json")).unwrap();
    assert!(manifest.contains("\"frf.uff\""), "{manifest}");

    let csv = Csv::read(&t.path().join("c/frf.csv"));
    let (r, i) = (csv.col("response"), csv.col("input"));
    let mut pairs: Vec<(String, String)> = Vec::new();
    for row in &csv.rows {
        let pair = (row[r].clone(), row[i].clone());
        if !pairs.contains(&pair) {
            pairs.push(pair);
        }
    }
    let text = std::fs::read_to_string(t.path().join("u/frf.uff")).unwrap();
    assert!(text.is_ascii());
    let records: Vec<Vec<&str>> = text
        .split("    -1\n    58")
        .skip(1)
        .map(|r| r.lines().collect())
        .collect();
    assert_eq!(records.len(), pairs.len());
    for (record, (response, input)) in records.iter().zip(&pairs) {
        // the rest of line 1, five ID lines and record 6: 80 columns each
        assert_eq!(record[0].len(), 74, "{record:?}");
        for line in &record[1..7] {
            assert_eq!(line.len(), 80, "{line:?}");
        }
        let id1 = format!("{response} per {input}").replace('\u{fc}', "?");
        assert_eq!(record[1].trim_end(), id1);
        // 9 values a record (1:5:0.5): four complex numbers on each full line
        let data = &record[12..record.len() - 1];
        assert_eq!(data.len(), 5, "{data:?}");
        assert!(data[..4].iter().all(|l| l.len() == 80) && data[4].len() == 40);
        assert_eq!(*record.last().unwrap(), "    -1");
        if response.contains("rechts") {
            assert_eq!(&record[6][31..41], "rechts-Mot", "{}", record[6]);
        }
    }
}

#[test]
fn uff58_refuses_what_it_cannot_hold_before_writing() {
    let t = tmp();
    assert_bad_input(
        t.path(),
        &[
            (
                vec![
                    "run",
                    "example:sedan-hem",
                    "--freq",
                    "1:5:0.0123456789",
                    "--format",
                    "uff58",
                    "--out",
                    "o",
                ],
                "--format uff58: frequency_hz: UFF 58 stores an abscissa with six significant digits",
            ),
            (
                vec!["idle", "example:sedan-hem", "--format", "uff58"],
                "--format uff58 writes its file into --out",
            ),
            (
                vec![
                    "compare",
                    "example:sedan-rubber",
                    "example:sedan-hem",
                    "--format",
                    "uff58",
                ],
                "--format uff58 writes its file into --out",
            ),
            (
                vec!["run", "example:sedan-hem", "--format", "xml"],
                "invalid value 'xml'",
            ),
        ],
    );
    assert!(entries(t.path()).is_empty(), "{:?}", entries(t.path()));
}

/// An argument that is no UTF-8 (an output directory's name, say) reaches
/// report.html's command line as replacement characters, never a panic.
#[cfg(unix)]
#[test]
fn a_non_utf8_argument_is_shown_not_fatal() {
    use std::os::unix::ffi::OsStrExt;
    let t = tmp();
    let out = std::ffi::OsStr::from_bytes(b"o\xff");
    let r = std::process::Command::new(env!("CARGO_BIN_EXE_shake-cli"))
        .args(["run", "example:sedan-rubber", "--freq", "1:5:1", "--out"])
        .arg(out)
        .current_dir(t.path())
        .output()
        .unwrap();
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let report = std::fs::read_to_string(t.path().join(out).join("report.html")).unwrap();
    assert!(report.contains("--out o\u{fffd}"));
}
