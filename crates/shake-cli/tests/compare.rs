//! `shake-cli compare` end to end: the paper's result, that replacing the
//! right rubber mount by a hydraulic mount lowers the driver seat-track LF
//! peak and moves it up in frequency (sedan-rubber 9.404 Hz 628.18 ->
//! sedan-hem 11.113 Hz 461.14), shows in the table and in comparison.csv;
//! the default table holds seat tracks and body accelerations, `--all`
//! every common response; --out also writes the overlay plot.

mod common;
use common::*;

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
    // 100 (11.113 - 9.404) / 9.404 = +18.2 %, 100 (461.14 - 628.18) / 628.18 = -26.6 %.
    assert!((df - 18.2).abs() < 0.051, "{df}");
    assert!((dm + 26.6).abs() < 0.051, "{dm}");
    let (df, dm) = changes(out, "accel:seat.driver", "RF");
    assert!(df > 0.0 && dm < 0.0, "{df} {dm}");
    // Default rows: seat tracks and body accelerations only, seat tracks first.
    let rows: Vec<&str> = out
        .lines()
        .filter(|l| l.trim_start().starts_with("accel:") || l.trim_start().starts_with("force:"))
        .collect();
    assert_eq!(rows.len(), 4 * 4, "{out}");
    assert!(rows[0].trim_start().starts_with("accel:seat.driver"));
    assert!(!out.contains("force:") && !out.contains("disp:"));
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
            "compare_seat_driver.svg",
            "comparison.csv"
        ]
    );
    let csv = Csv::read(&d.join("comparison.csv"));
    assert!(csv
        .header
        .starts_with("response,input,unit,band,a_model,a_frequency_hz,a_magnitude"));
    // Responses common to both models: 13 DOFs (the fluid DOF is only in B),
    // twice, one seat track, 4 mounts x 3 axes; 4 inputs each.
    assert_eq!(csv.rows.len(), (2 * 13 + 1 + 12) * 4);
    let row = csv.row(&[("response", "accel:seat.driver"), ("input", "LF")]);
    assert!((csv.num(row, "a_frequency_hz") - 9.404).abs() < 1e-3);
    assert!((csv.num(row, "a_magnitude") - 628.18).abs() < 0.01);
    assert!((csv.num(row, "b_frequency_hz") - 11.113).abs() < 1e-3);
    assert!((csv.num(row, "b_magnitude") - 461.14).abs() < 0.01);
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
