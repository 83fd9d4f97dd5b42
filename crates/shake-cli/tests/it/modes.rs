//! `shake-cli modes` end to end: the full-vehicle modes are the core's
//! (same count, frequencies and names), the powertrain mounting-system table
//! has six modes whose kinetic-energy columns sum to 100 %, the CSV files
//! carry the same numbers exactly, and a bad --at is a usage error.

use crate::common;
use common::*;

#[test]
fn full_vehicle_and_powertrain_modes() {
    let t = tmp();
    let r = shake(t.path(), &["modes", "example:sedan-hem", "--out", "m"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let out = &r.stdout;
    let model = shake_core::Model::example("sedan-hem").unwrap();
    let modes = model.modes().unwrap();
    assert_eq!(modes.frequency_hz.len(), 14);
    assert!(out.contains("modes of the full vehicle (14 DOFs)"), "{out}");
    assert!(
        out.contains("modes each excitation drives")
            && out.contains("    crank_torque: 7 (powertrain roll"),
        "{out}"
    );
    for (j, name) in modes.names.iter().enumerate() {
        let line = out
            .lines()
            .find(|l| {
                l.split_whitespace().next() == Some(&(j + 1).to_string())
                    && l.ends_with(name.as_str())
            })
            .unwrap_or_else(|| panic!("no mode {} {name} in\n{out}", j + 1));
        let f: f64 = line.split_whitespace().nth(1).unwrap().parse().unwrap();
        assert!((f - modes.frequency_hz[j]).abs() < 1e-4, "{line}");
    }
    assert!(
        out.contains("powertrain mounting-system modes (body held fixed, static mount stiffness)")
    );
    assert!(out.contains("torque roll axis (VCS unit vector)"));
    assert_eq!(out.matches("<- torque-roll mode").count(), 1, "{out}");

    let d = t.path().join("m");
    assert_eq!(
        entries(&d),
        [
            ".shake-output.json",
            "mode_shapes.csv",
            "modes.csv",
            "modes.txt",
            "powertrain_modes.csv",
            "report.html"
        ]
    );
    // The shapes are the core's exactly, and mass-normalised: from the
    // file alone, Phi^T M Phi = I with the model's mass matrix.
    let shapes = Csv::read(&d.join("mode_shapes.csv"));
    assert_eq!(shapes.header, "mode,frequency_hz,dof,shape,unit");
    let n = modes.frequency_hz.len();
    assert_eq!(shapes.rows.len(), n * n);
    let mut phi = vec![vec![0.0; n]; n]; // phi[dof][mode]
    for (k, row) in shapes.rows.iter().enumerate() {
        let (j, i) = (k / n, k % n);
        assert_eq!(row[2], modes.dof_names[i]);
        phi[i][j] = shapes.num(row, "shape");
        // Phi^T M Phi = I: a translation's component is m per (kg^(1/2) m),
        // a rotation's rad per (kg^(1/2) m).
        let rotation = [".rx", ".ry", ".rz"].iter().any(|r| row[2].ends_with(r));
        let unit = if rotation {
            "rad/(kg^(1/2) m)"
        } else {
            "kg^(-1/2)"
        };
        assert_eq!(row[shapes.col("unit")], unit, "{row:?}");
        assert_eq!(phi[i][j], modes.shapes[(i, j)]);
    }
    let m = shake_core::assemble(&model).m;
    for a in 0..n {
        for b in 0..n {
            let mut v = 0.0;
            for i in 0..n {
                for k in 0..n {
                    v += phi[i][a] * m[(i, k)] * phi[k][b];
                }
            }
            let want = if a == b { 1.0 } else { 0.0 };
            assert!((v - want).abs() < 1e-9, "mass-normalised: ({a}, {b}) = {v}");
        }
    }
    let csv = Csv::read(&d.join("modes.csv"));
    assert_eq!(csv.rows.len(), 14);
    assert!(csv.header.starts_with("mode,frequency_hz,damped_frequency_hz,damping_ratio,overdamped,rigid_body,name,energy_percent:powertrain.x"));
    for (j, row) in csv.rows.iter().enumerate() {
        assert_eq!(
            csv.num(row, "frequency_hz").to_bits(),
            modes.frequency_hz[j].to_bits()
        );
        let total: f64 = model
            .dofs()
            .names()
            .iter()
            .map(|d| csv.num(row, &format!("energy_percent:{d}")))
            .sum();
        assert!((total - 100.0).abs() < 1e-9, "mode {}: {total}", j + 1);
    }
    let pt = Csv::read(&d.join("powertrain_modes.csv"));
    assert_eq!(pt.rows.len(), 6);
    assert_eq!(
        pt.rows
            .iter()
            .filter(|r| r[pt.col("roll_mode")] == "true")
            .count(),
        1
    );
    let f: Vec<f64> = pt.rows.iter().map(|r| pt.num(r, "frequency_hz")).collect();
    assert!(f.windows(2).all(|w| w[0] <= w[1]), "{f:?}");
}

#[test]
fn mount_stiffness_at_a_frequency_changes_the_powertrain_modes() {
    let t = tmp();
    let fixed = shake(t.path(), &["modes", "example:sedan-hem"]);
    let at = shake(t.path(), &["modes", "example:sedan-hem", "--at", "12"]);
    assert_eq!(at.code, 0, "{}", at.stderr);
    assert!(at.stdout.contains("mount stiffness at 12 Hz"));
    let pt = |s: &str| {
        s.split("powertrain mounting-system")
            .nth(1)
            .unwrap()
            .to_string()
    };
    assert_ne!(
        pt(&fixed.stdout),
        pt(&at.stdout),
        "the HEM stiffens at 12 Hz"
    );
    for bad in ["-1", "nan", "x"] {
        let r = shake(t.path(), &["modes", "example:sedan-hem", "--at", bad]);
        assert_eq!(r.code, 2, "{bad}: {}", r.stderr);
    }
}

/// `--json` carries the core's numbers exactly, in the documented layout:
/// `{"modes": [{frequency_hz, damped_frequency_hz, damping_ratio, name,
/// energy_percent: {dof: pct}}], "powertrain": {frequency_hz: [6],
/// energy_percent: [[6 modes] per dof], torque_roll_axis: [3]}}`.
#[test]
fn json_output_matches_the_core() {
    let t = tmp();
    for (args, at) in [(vec![], None), (vec!["--at-hz", "12.5"], Some(12.5))] {
        let mut argv = vec!["modes", "example:sedan-hem", "--json"];
        argv.extend(args);
        let r = shake(t.path(), &argv);
        assert_eq!(r.code, 0, "{}", r.stderr);
        let doc: serde_json::Value = serde_json::from_str(&r.stdout).expect("stdout is JSON");
        let model = shake_core::Model::example("sedan-hem").unwrap();
        let modes = model.modes().unwrap();
        let list = doc["modes"].as_array().unwrap();
        assert_eq!(list.len(), modes.frequency_hz.len());
        for (j, m) in list.iter().enumerate() {
            assert_eq!(m["frequency_hz"].as_f64().unwrap(), modes.frequency_hz[j]);
            assert_eq!(
                m["damped_frequency_hz"].as_f64().unwrap(),
                modes.damped_frequency_hz[j]
            );
            assert_eq!(m["damping_ratio"].as_f64().unwrap(), modes.damping_ratio[j]);
            assert_eq!(m["name"].as_str().unwrap(), modes.names[j]);
            let energy = m["energy_percent"].as_object().unwrap();
            let keys: Vec<_> = energy.keys().cloned().collect();
            assert_eq!(keys, modes.dof_names, "energy keys in DOF order");
            for (i, d) in modes.dof_names.iter().enumerate() {
                assert_eq!(energy[d].as_f64().unwrap(), modes.energy_percent[(i, j)]);
                assert_eq!(m["shape"][d].as_f64().unwrap(), modes.shapes[(i, j)]);
            }
        }
        // which modes the (default crank-torque) excitation drives: the core's
        let drives = shake_core::modes::participation(&model, &modes).unwrap();
        let p = &doc["participation"][0];
        assert_eq!(p["excitation"], "crank_torque");
        for (j, share) in drives[0].share_percent.iter().enumerate() {
            assert_eq!(p["share_percent"][j].as_f64().unwrap(), *share);
        }
        let pt = model.powertrain_modes(at).unwrap();
        let p = &doc["powertrain"];
        let f: Vec<f64> = p["frequency_hz"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_f64().unwrap())
            .collect();
        assert_eq!(f, pt.frequency_hz);
        let e = p["energy_percent"].as_array().unwrap();
        assert_eq!(e.len(), 6);
        for (i, row) in e.iter().enumerate() {
            let row: Vec<f64> = row
                .as_array()
                .unwrap()
                .iter()
                .map(|v| v.as_f64().unwrap())
                .collect();
            assert_eq!(row.len(), 6);
            for j in 0..6 {
                assert_eq!(row[j], pt.energy_percent[(i, j)], "dof {i} mode {j}");
            }
        }
        let tra: Vec<f64> = p["torque_roll_axis"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_f64().unwrap())
            .collect();
        assert_eq!(tra, pt.torque_roll_axis.to_vec());
        assert_eq!(p["at_hz"].as_f64(), at);
    }
}

/// A powertrain on its mounts to rigid ground is headed as what it is,
/// not as a full vehicle.
#[test]
fn a_powertrain_on_ground_is_not_called_a_full_vehicle() {
    let t = tmp();
    let s = shake_core::example_yaml("sedan-hem").unwrap();
    let (a, b) = (s.find("\nbody:").unwrap(), s.find("\npowertrain:").unwrap());
    let s = format!("{}{}", &s[..a], &s[b..]);
    write(
        t.path(),
        "pt.yaml",
        &(s[..s.find("\nwheels:").unwrap()].to_string() + "\n"),
    );
    let r = shake(t.path(), &["modes", "pt.yaml"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(
        r.stdout
            .contains("modes of the powertrain on its mounts (rigid ground) (7 DOFs)"),
        "{}",
        r.stdout
    );
    assert!(!r.stdout.contains("full vehicle"), "{}", r.stdout);
}
