//! `shake-cli ride` and `compare --road` end to end. The CLI's numbers are
//! shake-core's: every RMS, weighted RMS and PSD it writes equals the
//! core's own ride analysis of the same model, road, speed and grid (to the
//! last bit in the CSV files, to the printed digits on the terminal); a
//! custom power law or PSD table equal to a class is that class; the
//! hydraulic mount's effect shows in compare's a_w; a random time history
//! is reproducible from its seed; bad input (unknown class, speed <= 0 or
//! NaN, a grid outside the road's band, a bad profile or table) exits 2
//! with one line naming the option or file, and writes nothing.

use crate::common;
use common::*;
use shake_core::ride::{speed_m_s_from_kmh, Coherence, Road, Weighting};
use shake_core::{Model, ResponseId};
use std::path::Path;

const HEM: &str = "example:sedan-hem";
const RUBBER: &str = "example:sedan-rubber";

/// The CLI's default ride grid, 0.4:100:0.05 Hz.
fn ride_grid() -> Vec<f64> {
    // START + i STEP, never above STOP: the last point is 100 Hz exactly.
    (0..1993)
        .map(|i| (0.4 + i as f64 * 0.05).min(100.0))
        .collect()
}

fn model(name: &str) -> Model {
    Model::from_yaml_str(shake_core::example_yaml(name).unwrap()).unwrap()
}

/// Core: (rms, Wk-weighted rms) of the driver seat track.
fn core_driver(name: &str, road: &Road, kmh: f64, coherence: Coherence) -> (f64, f64) {
    let m = model(name);
    let r = m
        .ride(road, speed_m_s_from_kmh(kmh), &ride_grid(), coherence)
        .unwrap();
    let seat = ResponseId::parse("accel:seat.driver", r.labels()).unwrap();
    (
        r.rms(seat).unwrap(),
        r.weighted_rms(seat, Weighting::Wk).unwrap(),
    )
}

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * b.abs().max(1e-300)
}

/// The printed row of `response`: its numbers and the rest of the line.
fn printed<'a>(out: &'a str, response: &str) -> (Vec<f64>, &'a str) {
    let line = out
        .lines()
        .find(|l| l.split_whitespace().any(|w| w == response))
        .unwrap_or_else(|| panic!("no {response} row in\n{out}"));
    let nums = line
        .split_whitespace()
        .filter_map(|w| w.parse::<f64>().ok())
        .collect();
    (nums, line)
}

fn fails(dir: &Path, args: &[&str], needle: &str) {
    let r = shake(dir, args);
    assert_eq!(r.code, 2, "args {args:?}\nstderr: {}", r.stderr);
    assert!(r.stdout.is_empty(), "stdout: {}", r.stdout);
    assert!(r.stderr.starts_with("error: "), "{}", r.stderr);
    assert_eq!(r.stderr.trim_end().lines().count(), 1, "{}", r.stderr);
    assert!(!r.stderr.contains("panicked"), "{}", r.stderr);
    assert!(
        r.stderr.contains(needle),
        "expected {needle:?} in {}",
        r.stderr
    );
}

#[test]
fn one_speed_prints_the_cores_rms_a_w_and_comfort() {
    let t = tmp();
    let r = shake(t.path(), &["ride", HEM, "--road", "C", "--speed-kmh", "60"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let (rms, aw) = core_driver(
        "sedan-hem",
        &Road::iso8608("C").unwrap(),
        60.0,
        Coherence::Isotropic,
    );
    let (nums, line) = printed(&r.stdout, "accel:seat.driver");
    // Printed to 4 significant digits.
    assert!(close(nums[0], rms, 6e-4), "{line}: rms {rms}");
    assert!(close(nums[1], aw, 6e-4), "{line}: a_w {aw}");
    assert!(
        line.ends_with(shake_core::ride::comfort_reaction(aw)),
        "{line}"
    );
    assert!(r.stdout.contains("ISO 8608 class C"), "{}", r.stdout);
    // The default grid covers the whole Wk band, and says so.
    assert!(
        r.stdout
            .contains("the grid covers 0.4..100 Hz of the Wk band 0.4..100 Hz"),
        "{}",
        r.stdout
    );
    assert!(!r.stdout.contains("not covered"), "{}", r.stdout);
}

#[test]
fn a_short_grid_is_reported_not_hidden() {
    let t = tmp();
    let r = shake(
        t.path(),
        &[
            "ride",
            HEM,
            "--road",
            "C",
            "--speed-kmh",
            "60",
            "--freq",
            "0.5:30:0.05",
        ],
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(
        r.stdout.contains("not covered: 0.4..0.5 Hz, 30..100 Hz"),
        "{}",
        r.stdout
    );
}

#[test]
fn files_hold_the_cores_numbers_exactly() {
    let t = tmp();
    let r = shake(
        t.path(),
        &[
            "ride",
            HEM,
            "--road",
            "B",
            "--speed-kmh",
            "80",
            "--out",
            "o",
        ],
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    let dir = t.path().join("o");
    let mut files = entries(&dir);
    files.retain(|f| !f.starts_with('.'));
    assert_eq!(
        files,
        [
            "report.html",
            "ride.csv",
            "ride.txt",
            "ride_psd.csv",
            "ride_psd.svg"
        ]
    );
    assert_svg(&dir.join("ride_psd.svg"));

    let m = model("sedan-hem");
    let road = Road::iso8608("B").unwrap();
    let core = m
        .ride(
            &road,
            speed_m_s_from_kmh(80.0),
            &ride_grid(),
            Coherence::Isotropic,
        )
        .unwrap();
    let seat = ResponseId::parse("accel:seat.driver", core.labels()).unwrap();

    let ride = Csv::read(&dir.join("ride.csv"));
    assert_eq!(
        ride.header,
        "speed_kmh,response,rms,weighting,weighted_rms,comfort,covered_lo_hz,covered_hi_hz,band_complete,unit"
    );
    assert_eq!(ride.rows.len(), 1);
    let row = ride.row(&[("response", "accel:seat.driver")]);
    assert_eq!(ride.num(row, "speed_kmh"), 80.0);
    assert_eq!(ride.num(row, "rms"), core.rms(seat).unwrap());
    assert_eq!(
        ride.num(row, "weighted_rms"),
        core.weighted_rms(seat, Weighting::Wk).unwrap()
    );
    assert_eq!(row[ride.col("band_complete")], "true");
    assert_eq!(row[ride.col("unit")], "m/s^2");

    let psd = Csv::read(&dir.join("ride_psd.csv"));
    assert_eq!(psd.header, "frequency_hz,response,psd,unit");
    assert_eq!(psd.rows[0][3], "(m/s^2)^2/Hz");
    // Every response but the isolations (ratios, with no PSD).
    let n_resp = ResponseId::all(core.labels())
        .iter()
        .filter(|id| !matches!(id, ResponseId::MountIsolation { .. }))
        .count();
    assert_eq!(psd.rows.len(), 1993 * n_resp);
    // Seat tracks first, frequency outermost.
    assert_eq!(psd.rows[0][1], "accel:seat.driver");
    let want = core.psd(seat).unwrap();
    for k in [0, 500, 1992] {
        let row = &psd.rows[k * n_resp];
        assert_eq!(row[1], "accel:seat.driver");
        assert_eq!(row[0].parse::<f64>().unwrap(), core.frequency_hz[k]);
        assert_eq!(row[2].parse::<f64>().unwrap(), want[k]);
    }
    let bounce = ResponseId::parse("accel:body.z", core.labels()).unwrap();
    let row = psd.row(&[
        ("frequency_hz", &psd.rows[300 * n_resp][0]),
        ("response", "accel:body.z"),
    ]);
    assert_eq!(
        row[2].parse::<f64>().unwrap(),
        core.psd(bounce).unwrap()[300]
    );
}

#[test]
fn a_speed_sweep_gives_a_w_against_speed() {
    let t = tmp();
    let r = shake(
        t.path(),
        &[
            "ride",
            HEM,
            "--road",
            "C",
            "--speed-kmh",
            "20:130:5",
            "--out",
            "o",
        ],
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    let dir = t.path().join("o");
    let mut files = entries(&dir);
    files.retain(|f| !f.starts_with('.'));
    assert_eq!(
        files,
        ["report.html", "ride.csv", "ride.txt", "ride_speed.svg"]
    );
    assert_svg(&dir.join("ride_speed.svg"));
    let csv = Csv::read(&dir.join("ride.csv"));
    assert_eq!(csv.rows.len(), 23);
    let speeds: Vec<f64> = (0..23).map(|i| 20.0 + 5.0 * i as f64).collect();
    let m_s: Vec<f64> = speeds.iter().map(|&v| speed_m_s_from_kmh(v)).collect();
    let core = model("sedan-hem")
        .ride_speed_sweep(
            &Road::iso8608("C").unwrap(),
            &m_s,
            &ride_grid(),
            Coherence::Isotropic,
        )
        .unwrap();
    for (i, row) in csv.rows.iter().enumerate() {
        assert_eq!(csv.num(row, "speed_kmh"), speeds[i]);
        assert_eq!(csv.num(row, "rms"), core.rms[[i, 0]]);
        assert_eq!(csv.num(row, "weighted_rms"), core.weighted_rms[[i, 0]]);
        assert_eq!(row[csv.col("comfort")], core.comfort(i, 0));
    }
    // Printed: one row per speed.
    let rows = r
        .stdout
        .lines()
        .filter(|l| l.contains("accel:seat.driver"))
        .count();
    assert_eq!(rows, 23, "{}", r.stdout);
}

#[test]
fn custom_roads_equal_to_a_class_give_the_class() {
    let t = tmp();
    let class = shake(
        t.path(),
        &["ride", HEM, "--road", "C", "--speed-kmh", "50", "--json"],
    );
    assert_eq!(class.code, 0, "{}", class.stderr);
    let law = shake(
        t.path(),
        &[
            "ride",
            HEM,
            "--road-gd-n0",
            "256e-6",
            "--road-waviness",
            "2",
            "--speed-kmh",
            "50",
            "--json",
        ],
    );
    assert_eq!(law.code, 0, "{}", law.stderr);
    // A table of class C's PSD at 0.011..2.83 cycles/m: log-log
    // interpolation of a power law is the power law.
    let mut table = String::from("n_cycles_per_m,gd_m3\n");
    for n in [0.011, 0.05, 0.1, 0.5, 1.0, 2.83] {
        table.push_str(&format!("{n},{}\n", 256e-6 * (n / 0.1f64).powi(-2)));
    }
    write(t.path(), "c.csv", &table);
    let tab = shake(
        t.path(),
        &[
            "ride",
            HEM,
            "--road-table",
            "c.csv",
            "--speed-kmh",
            "50",
            "--json",
        ],
    );
    assert_eq!(tab.code, 0, "{}", tab.stderr);
    let aw = |out: &str| -> f64 {
        let v: serde_json::Value = serde_json::from_str(out.trim()).unwrap();
        v["results"][0]["weighted_rms"].as_f64().unwrap()
    };
    let (a, b, c) = (aw(&class.stdout), aw(&law.stdout), aw(&tab.stdout));
    assert_eq!(a, b);
    assert!(close(c, a, 1e-12), "{c} vs {a}");
    let (_, core) = core_driver(
        "sedan-hem",
        &Road::iso8608("C").unwrap(),
        50.0,
        Coherence::Isotropic,
    );
    assert_eq!(a, core);
}

#[test]
fn the_coherence_is_used() {
    let t = tmp();
    let aw = |coh: &str| -> f64 {
        let r = shake(
            t.path(),
            &[
                "ride",
                HEM,
                "--road",
                "C",
                "--speed-kmh",
                "60",
                "--coherence",
                coh,
                "--json",
            ],
        );
        assert_eq!(r.code, 0, "{}", r.stderr);
        let v: serde_json::Value = serde_json::from_str(r.stdout.trim()).unwrap();
        assert_eq!(v["coherence"], coh);
        v["results"][0]["weighted_rms"].as_f64().unwrap()
    };
    let road = Road::iso8608("C").unwrap();
    for (name, coh) in [
        ("correlated", Coherence::Correlated),
        ("independent", Coherence::Independent),
    ] {
        assert_eq!(
            aw(name),
            core_driver("sedan-hem", &road, 60.0, coh).1,
            "{name}"
        );
    }
    assert_ne!(aw("correlated"), aw("independent"));
}

#[test]
fn compare_shows_a_w_of_both_models() {
    let t = tmp();
    let r = shake(
        t.path(),
        &[
            "compare",
            RUBBER,
            HEM,
            "--road",
            "C",
            "--speed-kmh",
            "60",
            "--out",
            "o",
        ],
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    let road = Road::iso8608("C").unwrap();
    let (_, a) = core_driver("sedan-rubber", &road, 60.0, Coherence::Isotropic);
    let (_, b) = core_driver("sedan-hem", &road, 60.0, Coherence::Isotropic);
    let line = r
        .stdout
        .lines()
        .find(|l| l.contains("accel:seat.driver") && l.contains(" -> "))
        .unwrap_or_else(|| panic!("no ride row in\n{}", r.stdout));
    let nums: Vec<f64> = line
        .split_whitespace()
        .filter_map(|w| w.parse().ok())
        .collect();
    assert_eq!(nums[0], 60.0, "{line}");
    assert!(
        close(nums[1], a, 6e-4) && close(nums[2], b, 6e-4),
        "{line}: {a} {b}"
    );
    // The hydraulic mount lowers the driver's a_w here (the README's -3.9 %).
    assert!(b < a, "{line}");
    assert!(
        line.contains(&format!("{:+.1}%", 100.0 * (b - a) / a)),
        "{line}"
    );
    let csv = Csv::read(&t.path().join("o/compare_ride.csv"));
    let row = csv.row(&[("response", "accel:seat.driver")]);
    assert_eq!(csv.num(row, "a_weighted_rms"), a);
    assert_eq!(csv.num(row, "b_weighted_rms"), b);
    assert_eq!(csv.num(row, "weighted_change_percent"), 100.0 * (b - a) / a);
    assert_eq!(row[csv.col("unit")], "m/s^2");
    // The peak table is still there.
    assert!(
        r.stdout.contains("A = sedan-rubber, B = sedan-hem"),
        "{}",
        r.stdout
    );
}

#[test]
fn compare_needs_road_and_speed_together() {
    let t = tmp();
    fails(t.path(), &["compare", RUBBER, HEM, "--road", "C"], "speed");
    fails(
        t.path(),
        &["compare", RUBBER, HEM, "--speed-kmh", "60"],
        "road",
    );
}

#[test]
fn bad_roads_speeds_and_grids_exit_2_and_write_nothing() {
    let t = tmp();
    let base = ["ride", HEM, "--out", "o"];
    let run = |extra: &[&str], needle: &str| {
        let args: Vec<&str> = base.iter().chain(extra).copied().collect();
        fails(t.path(), &args, needle);
        assert!(!t.path().join("o").exists(), "{extra:?} wrote output");
    };
    run(
        &["--road", "Q", "--speed-kmh", "60"],
        "--road: unknown ISO 8608 road class `Q`",
    );
    run(&["--road", "C", "--speed-kmh", "0"], "must be > 0 km/h");
    run(&["--road", "C", "--speed-kmh", "-10"], "must be > 0 km/h");
    run(&["--road", "C", "--speed-kmh", "nan"], "finite");
    run(
        &[
            "--road",
            "C",
            "--speed-kmh",
            "60",
            "--coherence",
            "sideways",
        ],
        "--coherence: unknown coherence",
    );
    run(
        &["--road", "C", "--speed-kmh", "60", "--weighting", "Wz"],
        "--weighting: unknown weighting",
    );
    run(
        &["--road-gd-n0", "-1", "--speed-kmh", "60"],
        "--road-gd-n0: must be finite and > 0",
    );
    run(
        &[
            "--road-gd-n0",
            "1e-4",
            "--road-waviness",
            "0",
            "--speed-kmh",
            "60",
        ],
        "--road-waviness",
    );
    run(&["--speed-kmh", "60"], "road");
    run(
        &["--road", "C", "--road-gd-n0", "1e-4", "--speed-kmh", "60"],
        "cannot be used with",
    );
    // At 10 km/h class C's band 0.011..2.83 cycles/m is 0.03..7.9 Hz.
    run(
        &["--road", "C", "--speed-kmh", "10", "--freq", "50:60:0.5"],
        "--freq: the grid 50..60 Hz lies entirely outside the road's band",
    );
    run(
        &["--road", "C", "--speed-kmh", "60", "--duration-s", "10"],
        "--time-domain",
    );
}
/// A profile `distance_m,left_m,right_m` of `n` points over `length_m`.
fn profile(n: usize, length_m: f64) -> String {
    let mut s = String::from("# a measured road\ndistance_m,left_m,right_m\n");
    for i in 0..n {
        let d = length_m * i as f64 / (n - 1).max(1) as f64;
        let z = 0.01 * (std::f64::consts::TAU * d / 7.0).sin();
        s.push_str(&format!("{d},{z},{}\n", 0.5 * z));
    }
    s
}

#[test]
fn bad_profiles_and_tables_exit_2_and_write_nothing() {
    let t = tmp();
    let run = |file: &str, text: &str, option: &str, needle: &str| {
        write(t.path(), file, text);
        fails(
            t.path(),
            &["ride", HEM, option, file, "--speed-kmh", "50", "--out", "o"],
            needle,
        );
        assert!(!t.path().join("o").exists(), "{file} wrote output");
    };
    run(
        "one.csv",
        &profile(1, 0.0),
        "--profile",
        "needs at least two points",
    );
    run(
        "back.csv",
        "distance_m,left_m,right_m\n0,0,0\n2,0,0\n1,0,0\n",
        "--profile",
        "strictly increasing",
    );
    run("short.csv", &profile(50, 1.0), "--profile", "wheelbase");
    run(
        "nan.csv",
        "distance_m,left_m,right_m\n0,0,0\n1,nan,0\n",
        "--profile",
        "nan.csv:3: left_m: must be finite",
    );
    run(
        "header.csv",
        "d,l,r\n0,0,0\n1,0,0\n",
        "--profile",
        "header.csv:1: header must be `distance_m,left_m,right_m`",
    );
    run("missing.csv", "", "--profile", "no header line");
    run(
        "neg.csv",
        "n_cycles_per_m,gd_m3\n0.1,1e-4\n1,-1\n",
        "--road-table",
        "neg.csv:3: gd_m3: must be finite and > 0, got -1",
    );
    fails(
        t.path(),
        &["ride", HEM, "--profile", "absent.csv", "--speed-kmh", "50"],
        "cannot read absent.csv",
    );
}

#[test]
fn a_measured_profile_gives_a_time_history() {
    let t = tmp();
    write(t.path(), "road.csv", &profile(4001, 400.0));
    let r = shake(
        t.path(),
        &[
            "ride",
            HEM,
            "--profile",
            "road.csv",
            "--speed-kmh",
            "50",
            "--out",
            "o",
        ],
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    for what in [
        "rms (m/s^2)",
        "mtvv",
        "vdv (m/s^1.75)",
        "crest_factor",
        "measured profile",
    ] {
        assert!(r.stdout.contains(what), "{what} in\n{}", r.stdout);
    }
    let dir = t.path().join("o");
    let mut files = entries(&dir);
    files.retain(|f| !f.starts_with('.'));
    assert_eq!(
        files,
        ["report.html", "ride.txt", "ride_time.csv", "ride_time.svg"]
    );
    assert_svg(&dir.join("ride_time.svg"));
    let report = std::fs::read_to_string(dir.join("report.html")).unwrap();
    assert!(report.contains("Ride time history on") && report.contains("VDV (m/s^1.75)"));
    let csv = Csv::read(&dir.join("ride_time.csv"));
    assert_eq!(csv.header, "time_s,response,value,weighted,unit");
    assert!(csv.rows.iter().all(|r| r[csv.col("unit")] == "m/s^2"));
    // The CLI's numbers are the core's.
    let m = model("sedan-hem");
    let tab = profile(4001, 400.0);
    let cols: Vec<Vec<f64>> = (0..3)
        .map(|c| {
            tab.lines()
                .skip(2)
                .map(|l| l.split(',').nth(c).unwrap().parse().unwrap())
                .collect()
        })
        .collect();
    let road = Road::profile(&cols[0], &cols[1], &cols[2]).unwrap();
    let v = speed_m_s_from_kmh(50.0);
    let duration = (400.0 - m.wheel_layout().span_m()) / v;
    let h = m
        .ride_time_history(&road, v, duration, 0.005, 0, Coherence::Isotropic)
        .unwrap();
    let seat = ResponseId::parse("accel:seat.driver", h.labels()).unwrap();
    assert_eq!(csv.rows.len(), h.time_s.len());
    let a = h.response(seat).unwrap();
    for k in [0, 100, h.time_s.len() - 1] {
        assert_eq!(csv.num(&csv.rows[k], "value"), a[k]);
    }
}

#[test]
fn a_random_time_history_is_reproducible_from_its_seed() {
    let t = tmp();
    let run = |seed: &str| {
        let r = shake(
            t.path(),
            &[
                "ride",
                HEM,
                "--road",
                "C",
                "--speed-kmh",
                "60",
                "--time-domain",
                "--duration-s",
                "20",
                "--seed",
                seed,
                "--json",
            ],
        );
        assert_eq!(r.code, 0, "{}", r.stderr);
        r.stdout
    };
    assert_eq!(run("7"), run("7"));
    assert_ne!(run("7"), run("8"));
    let v: serde_json::Value = serde_json::from_str(run("7").trim()).unwrap();
    let m = &v["results"][0];
    for k in ["rms", "weighted_rms", "mtvv", "vdv", "crest_factor"] {
        assert!(m[k].as_f64().unwrap() > 0.0, "{k}: {m}");
    }
    assert!(m["weighted_rms"].as_f64() < m["rms"].as_f64());
}

#[test]
fn a_second_run_replaces_the_first() {
    // The manifest of the first run names `ride`: the second run must
    // recognise the directory as its own and replace it as a whole.
    let t = tmp();
    let run = |speed: &str| {
        let args = [
            "ride",
            HEM,
            "--road",
            "B",
            "--speed-kmh",
            speed,
            "--out",
            "o",
        ];
        let r = shake(t.path(), &args);
        assert_eq!(r.code, 0, "{}", r.stderr);
        std::fs::read(t.path().join("o/ride.csv")).unwrap()
    };
    let at_80 = run("80");
    let at_60 = run("60");
    assert_ne!(at_60, at_80);
    assert_eq!(run("80"), at_80);
}
