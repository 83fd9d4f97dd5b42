//! `shake-cli fit-mount` end to end: on a lumped mount's own K*(f) it prints
//! and writes exactly the core's fit (JSON numbers bit for bit, fit.csv and
//! the snippet), in both CSV forms; data that cannot support the model and
//! bad CSVs are refused with exit 2, naming the line, and write nothing.

use crate::common;
use common::*;
use shake_core::fit::{self, FitOptions, HemGroups, MeasuredStiffness};
use std::f64::consts::TAU;

fn sedan_groups() -> HemGroups {
    let m = shake_core::Model::example("sedan-hem").unwrap();
    let (_, mount, h) = m.hydraulic_mounts().next().unwrap();
    HemGroups::of(mount, h)
}

/// `frequency_hz,real,imag` of the sedan mount, 0.5 .. 40 Hz, with a
/// deterministic 1 % ripple so the fit is not exact.
fn csv_real_imag() -> String {
    let g = sedan_groups();
    let mut s = String::from("frequency_hz,real,imag\n");
    for i in 0..80 {
        let f = 0.5 + 0.5 * i as f64;
        let k = g.dynamic_stiffness(TAU * f) * (1.0 + 0.01 * (1.7 * i as f64).sin());
        s.push_str(&format!("{f},{},{}\n", k.re, k.im));
    }
    s
}

#[test]
fn fit_matches_the_core_and_writes_its_files() {
    let t = tmp();
    let text = csv_real_imag();
    write(t.path(), "hem.csv", &text);
    let r = shake(t.path(), &["fit-mount", "hem.csv", "--json", "--out", "o"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let json_text = r.stdout.rsplit_once("\nwrote ").unwrap().0;
    let doc: serde_json::Value = serde_json::from_str(json_text).unwrap();

    let data = MeasuredStiffness::from_csv_str(&text, "hem.csv").unwrap();
    let core = fit::fit_hydraulic_mount(&data, FitOptions::default()).unwrap();
    for (i, name) in fit::GROUP_NAMES.iter().enumerate() {
        assert_eq!(
            doc["groups"][name]["value"],
            core.groups.to_array()[i],
            "{name}"
        );
        assert_eq!(
            doc["groups"][name]["uncertainty"], core.uncertainty[i],
            "{name}"
        );
    }
    for (i, name) in fit::IDENTIFIED_NAMES.iter().enumerate() {
        assert_eq!(
            doc["identified"][name]["value"],
            core.characteristic.to_array()[i]
        );
    }
    assert_eq!(doc["hydraulic"]["track_mass"], core.hydraulic.track_mass);
    assert_eq!(doc["rms_storage_percent"], core.rms_storage_percent);
    assert_eq!(doc["yaml"], core.to_yaml("hem.csv"));

    let o = t.path().join("o");
    assert_eq!(
        entries(&o),
        [
            ".shake-output.json",
            "fit-mount.txt",
            "fit.csv",
            "fit.svg",
            "fit_parameters.csv",
            "mount.yaml",
            "report.html"
        ]
    );
    assert_eq!(
        std::fs::read_to_string(o.join("mount.yaml")).unwrap(),
        core.to_yaml("hem.csv")
    );
    let csv = Csv::read(&o.join("fit.csv"));
    assert_eq!(csv.header, fit::MountFit::COLUMNS.join(","));
    assert_eq!(csv.rows.len(), 80);
    for (row, want) in csv.rows.iter().zip(core.rows()) {
        for (c, v) in want.iter().enumerate() {
            assert_eq!(row[c].parse::<f64>().unwrap(), *v);
        }
    }
    let p = Csv::read(&o.join("fit_parameters.csv"));
    let k_w = p.row(&[("name", "k_w")]);
    assert_eq!(p.num(k_w, "value"), core.groups.k_w);
    assert_svg(&o.join("fit.svg"));
    // Stiffness in kN/m, as run's mount plot has it.
    let svg = std::fs::read_to_string(o.join("fit.svg")).unwrap();
    assert!(
        svg.contains("Re K* (kN/m)"),
        "fit.svg labels the stiffness in kN/m"
    );

    // The text form names the same values and ends with the snippet.
    let r = shake(t.path(), &["fit-mount", "hem.csv"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(r
        .stdout
        .contains("fit-mount: hem.csv (80 points, 0.5..40 Hz)"));
    assert!(r
        .stdout
        .contains("groups at chamber ratio C_1/C_2 = k2/k1 = 0.025:"));
    assert!(r.stdout.ends_with(&core.to_yaml("hem.csv")));
}

#[test]
fn storage_and_loss_angle_form_and_options() {
    let t = tmp();
    let g = sedan_groups();
    let mut s = String::from("frequency_hz,storage_n_per_m,loss_angle_deg\n");
    for i in 0..60 {
        let f = 1.0 + 0.5 * i as f64;
        let k = g.dynamic_stiffness(TAU * f);
        s.push_str(&format!("{f},{},{}\n", k.re, shake_core::phase_deg(k)));
    }
    write(t.path(), "sl.csv", &s);
    let r = shake(
        t.path(),
        &[
            "fit-mount",
            "sl.csv",
            "--json",
            "--piston-area",
            "4e-3",
            "--track-area",
            "1e-4",
        ],
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    let doc: serde_json::Value = serde_json::from_str(&r.stdout).unwrap();
    assert_eq!(doc["hydraulic"]["piston_area"], 4e-3);
    let k_w = doc["groups"]["k_w"]["value"].as_f64().unwrap();
    assert!((k_w - g.k_w).abs() < 1e-6 * g.k_w, "{k_w}");
    let r = shake(t.path(), &["fit-mount", "sl.csv", "--chamber-ratio", "-1"]);
    assert_eq!(r.code, 2);
    assert!(
        r.stderr
            .starts_with("error: --chamber-ratio: must be finite and > 0"),
        "{}",
        r.stderr
    );
}

#[test]
fn unsupported_and_bad_data_are_refused_and_write_nothing() {
    let t = tmp();
    let g = sedan_groups();
    let mut below = String::from("frequency_hz,real,imag\n");
    for i in 0..30 {
        let f = 0.5 + 0.2 * i as f64;
        let k = g.dynamic_stiffness(TAU * f);
        below.push_str(&format!("{f},{},{}\n", k.re, k.im));
    }
    let cases = [
        (
            below.as_str(),
            "error: hem.csv: stiffness: no loss-angle peak inside the data's range",
        ),
        (
            "frequency_hz,real\n1,2\n",
            "error: hem.csv:1: the header must be",
        ),
        (
            "frequency_hz,real,imag\n1,2e5,3\n2,2e5,x\n",
            "error: hem.csv:3: imag: `x` is not a finite number",
        ),
        (
            "frequency_hz,storage_n_per_m,loss_angle_deg\n1,2e5,91\n",
            "error: hem.csv:2: loss_angle_deg: loss angle must be in 0..90 deg",
        ),
    ];
    for (text, want) in cases {
        write(t.path(), "hem.csv", text);
        let r = shake(t.path(), &["fit-mount", "hem.csv", "--out", "o"]);
        assert_eq!(r.code, 2, "{want}: {}", r.stderr);
        assert!(r.stderr.starts_with(want), "{}", r.stderr);
        assert!(r.stdout.is_empty());
        assert!(!t.path().join("o").exists());
    }
    let r = shake(t.path(), &["fit-mount", "missing.csv"]);
    assert_eq!(r.code, 2);
    assert!(
        r.stderr.starts_with("error: cannot read missing.csv:"),
        "{}",
        r.stderr
    );
}

/// `--rubber loss-factor`: data of a mount whose rubber has a constant loss
/// factor are fitted without a warning, the JSON names the form and its
/// quantities (the core's values), and the viscous form of the same data
/// warns that the residuals are structured.
#[test]
fn the_rubber_form_is_an_option() {
    let t = tmp();
    let g = HemGroups {
        c_w: 0.0,
        eta_w: 0.12,
        ..sedan_groups()
    };
    let mut text = String::from("frequency_hz,real,imag\n");
    for i in 0..80 {
        let f = 0.5 + 0.5 * i as f64;
        let k = g.dynamic_stiffness(TAU * f) * (1.0 + 0.01 * (1.7 * i as f64).sin());
        text.push_str(&format!("{f},{},{}\n", k.re, k.im));
    }
    write(t.path(), "lf.csv", &text);
    let r = shake(
        t.path(),
        &["fit-mount", "lf.csv", "--rubber", "loss-factor", "--json"],
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(!r.stderr.contains("warning"), "{}", r.stderr);
    let doc: serde_json::Value = serde_json::from_str(&r.stdout).unwrap();
    let data = MeasuredStiffness::from_csv_str(&text, "lf.csv").unwrap();
    let options = FitOptions {
        rubber: fit::RubberDamping::LossFactor,
        ..FitOptions::default()
    };
    let core = fit::fit_hydraulic_mount(&data, options).unwrap();
    assert_eq!(doc["rubber"], "loss-factor");
    assert_eq!(
        doc["identified"]["rubber_loss_stiffness"]["value"],
        core.characteristic.rubber_loss_stiffness
    );
    assert_eq!(doc["identified"]["rubber_loss_stiffness"]["unit"], "N/m");
    assert_eq!(doc["groups"]["eta_w"]["value"], core.groups.eta_w);
    assert!(
        (core.groups.eta_w / 0.12 - 1.0).abs() < 0.05,
        "{}",
        core.groups.eta_w
    );
    assert!(doc["yaml"]
        .as_str()
        .unwrap()
        .contains("loss_factor: [0.0, 0.0, "));

    let r = shake(t.path(), &["fit-mount", "lf.csv"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(
        r.stderr.contains("warning: the residuals are structured"),
        "{}",
        r.stderr
    );
    let r = shake(t.path(), &["fit-mount", "lf.csv", "--rubber", "hysteresis"]);
    assert_eq!(r.code, 2, "{}", r.stderr);
    assert!(r.stderr.contains("--rubber"), "{}", r.stderr);
}

/// A mount whose data cover 5-20 Hz (`data_range_hz`, as fit-mount's
/// snippet writes it): `run` beyond it and `idle` on orders beyond it warn
/// on stderr, naming the file, the mount and both ranges, and still give
/// their results.
#[test]
fn run_warns_when_a_mount_is_used_beyond_its_data() {
    let t = tmp();
    let base = shake_core::example_yaml("sedan-hem").unwrap();
    let text = base.replacen(
        "    damping: [80.0, 80.0, 150.0]\n    hydraulic:",
        "    damping: [80.0, 80.0, 150.0]\n    data_range_hz: [5.0, 20.0]\n    hydraulic:",
        1,
    );
    assert_ne!(text, base);
    write(t.path(), "m.yaml", &text);
    let r = shake(
        t.path(),
        &["run", "m.yaml", "--freq", "1:30:0.5", "--out", "o"],
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(
        r.stderr.contains(
            "warning: m.yaml: 1 to 30 Hz leaves 5 to 20 Hz, the data of mounts[0] (right)"
        ),
        "{}",
        r.stderr
    );
    let r = shake(
        t.path(),
        &["run", "m.yaml", "--freq", "5:20:0.5", "--out", "o2"],
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(!r.stderr.contains("data_range_hz"), "{}", r.stderr);
}
