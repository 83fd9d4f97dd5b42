//! `shake-cli modes MODEL`: the full vehicle's modes (undamped frequency,
//! matching damped frequency and damping ratio, plain name from the
//! kinetic-energy distribution) and the powertrain mounting-system modes
//! (body held fixed) with their energy-decoupling table and the torque roll
//! axis, the table a mount-system designer works from.

use super::{load_model_at, Loaded};
use crate::args::ModesArgs;
use crate::error::{CliError, Result};
use crate::output::csv;
use crate::output::format::{json_f64, Num};
use crate::output::OutputDir;
use crate::report::{Report, Table, REPORT_FILE};
use serde_json::json;
use shake_core::modes::{Modes, Participation, PowertrainModes, CRANK_FRAME_ROWS};
use shake_core::ModeStiffness;

/// A kinetic-energy table: one row per entry of `rows`, one column per mode.
fn energy_table(out: &mut String, title: &str, rows: &[&str], energy: &nalgebra::DMatrix<f64>) {
    outln!(out, "{title}");
    let w = rows.iter().map(|r| r.len()).max().unwrap_or(0);
    let mut head = format!("  {:<w$}", "");
    for j in 0..energy.ncols() {
        head.push_str(&format!("  {:>6}", j + 1));
    }
    outln!(out, "{head}");
    for (i, dof) in rows.iter().enumerate() {
        let mut row = format!("  {dof:<w$}");
        for j in 0..energy.ncols() {
            // Round-off shares (1e-17, -0.0) print as 0.0.
            let e = energy[(i, j)];
            let e = if e.abs() < 0.05 { 0.0 } else { e };
            row.push_str(&format!("  {e:>6.1}"));
        }
        outln!(out, "{row}");
    }
}

/// Runs `shake-cli modes`.
pub fn modes(args: &ModesArgs) -> Result<String> {
    let loaded = load_model_at(&args.model, &args.operating_point)?;
    let m = &loaded.model;
    super::note_rigid_body(&loaded, "the whole vehicle's modes");
    // Locked and checked before the work, so a run that cannot write fails at once.
    let dir = match &args.out {
        Some(dir) => Some(OutputDir::create(dir, "modes", &loaded.inputs)?),
        None => None,
    };
    let stiffness = ModeStiffness::from_options(args.at, args.consistent);
    let full = m
        .modes_with(stiffness)
        .map_err(|e| CliError::core(&loaded.source, e))?;
    let pt = m
        .powertrain_modes_with(stiffness)
        .map_err(|e| CliError::core(&loaded.source, e))?;

    let drives = shake_core::modes::participation(m, &full)
        .map_err(|e| CliError::core(&loaded.source, e))?;
    let mut out = String::new();
    if args.json {
        outln!(out, "{}", json(&loaded, &full, &pt, &drives));
    } else {
        loaded.write_operating_point(&mut out);
        let what = if m.body().is_some() {
            "the full vehicle"
        } else {
            "the powertrain on its mounts (rigid ground)"
        };
        full_table(&mut out, m.name(), what, &full);
        participation_table(&mut out, &full, &drives);
        outln!(out);
        powertrain_table(&mut out, &pt);
    }

    if let Some(mut o) = dir {
        o.write_bytes(REPORT_FILE, report(&loaded, &full, &pt).render().as_bytes())?;
        o.write("modes.csv", |w| csv::write_modes(w, &full))?;
        o.write("mode_shapes.csv", |w| {
            csv::write_mode_shapes(w, &full, m.dofs().kinds())
        })?;
        o.write("powertrain_modes.csv", |w| {
            csv::write_powertrain_modes(w, &pt)
        })?;
        let header = [
            loaded.model_line(),
            match (args.at, args.consistent) {
                (_, true) => "mount stiffness: consistent (each mode at its own frequency)".into(),
                (Some(f), _) => format!("powertrain mount stiffness: at {} Hz", Num(f)),
                (None, _) => "powertrain mount stiffness: static".into(),
            },
        ];
        let wrote = o.finish(&header)?;
        outln!(out, "{wrote}");
    }
    Ok(out)
}

/// The report: the model, the modes and their kinetic-energy tables.
fn report(loaded: &Loaded, full: &Modes, pt: &PowertrainModes) -> Report {
    let mut report = Report::new("modes", &[loaded]);
    report.models(&[loaded]);
    report.heading("Modes of the whole model");
    report.table(&Table {
        caption: format!(
            "{} modes ({} DOFs; modes.csv)",
            full.frequency_hz.len(),
            full.dof_names.len()
        ),
        header: [
            "mode",
            "name",
            "frequency (Hz)",
            "damped frequency (Hz)",
            "damping ratio",
        ]
        .map(String::from)
        .to_vec(),
        rows: (0..full.frequency_hz.len())
            .map(|j| {
                vec![
                    (j + 1).to_string(),
                    full.names[j].clone(),
                    opt(full.frequency_hz[j], 3),
                    opt(full.damped_frequency_hz[j], 3),
                    opt(full.damping_ratio[j], 4),
                ]
            })
            .collect(),
    });
    energy_report(
        &mut report,
        "Kinetic energy per DOF (%), whole model",
        &full.dof_names,
        &full.energy_percent,
    );
    report.heading("Modes of the powertrain on its mounts (body held)");
    report.table(&Table {
        caption: "Powertrain mounting-system modes (powertrain_modes.csv)".into(),
        header: ["mode", "name", "frequency (Hz)"]
            .map(String::from)
            .to_vec(),
        rows: (0..pt.frequency_hz.len())
            .map(|j| {
                vec![
                    (j + 1).to_string(),
                    pt.names[j].clone(),
                    opt(pt.frequency_hz[j], 3),
                ]
            })
            .collect(),
    });
    energy_report(
        &mut report,
        "Kinetic energy per DOF (%), powertrain, VCS",
        &pt.dof_names,
        &pt.energy_percent,
    );
    report
}

/// A kinetic-energy table: one row per DOF, one column per mode.
fn energy_report(
    report: &mut Report,
    caption: &str,
    dofs: &[String],
    energy: &nalgebra::DMatrix<f64>,
) {
    let mut header = vec!["DOF".to_string()];
    header.extend((1..=energy.ncols()).map(|j| format!("mode {j}")));
    report.table(&Table {
        caption: caption.into(),
        header,
        rows: dofs
            .iter()
            .enumerate()
            .map(|(i, dof)| {
                std::iter::once(dof.clone())
                    .chain((0..energy.ncols()).map(|j| format!("{:.1}", energy[(i, j)])))
                    .collect()
            })
            .collect(),
    });
}

fn opt(v: f64, decimals: usize) -> String {
    if v.is_finite() {
        format!("{v:.decimals$}")
    } else {
        "-".into()
    }
}

/// The modes of the whole model (`what` it is: the full vehicle, or a
/// powertrain on ground).
fn full_table(out: &mut String, name: &str, what: &str, modes: &Modes) {
    outln!(
        out,
        "{name}: modes of {what} ({} DOFs)",
        modes.dof_names.len()
    );
    outln!(
        out,
        "  {:>3}  {:>10}  {:>10}  {:>7}  mode (kinetic-energy share)",
        "#",
        "f_n (Hz)",
        "f_d (Hz)",
        "zeta"
    );
    for j in 0..modes.frequency_hz.len() {
        let fd = if modes.overdamped[j] {
            "overdamped".to_string()
        } else {
            opt(modes.damped_frequency_hz[j], 4)
        };
        outln!(
            out,
            "  {:>3}  {:>10.4}  {:>10}  {:>7}  {}",
            j + 1,
            modes.frequency_hz[j],
            fd,
            opt(modes.damping_ratio[j], 4),
            modes.names[j]
        );
    }
    outln!(
        out,
        "  f_n: undamped natural frequency; f_d, zeta: the damped mode of the most similar shape"
    );
    if modes.consistent {
        outln!(
            out,
            "  consistent stiffness: {}",
            iterations(&modes.iterations)
        );
    }
}

/// Which modes each excitation drives: the modes with at least 5 % of a
/// unit excitation's static work, largest first.
fn participation_table(out: &mut String, modes: &Modes, drives: &[Participation]) {
    outln!(
        out,
        "  modes each excitation drives (share of a unit excitation's static work, modes >= 5 %):"
    );
    for p in drives {
        let mut order: Vec<usize> = (0..p.share_percent.len()).collect();
        order.sort_by(|&a, &b| p.share_percent[b].total_cmp(&p.share_percent[a]));
        let list: Vec<String> = order
            .into_iter()
            .filter(|&j| p.share_percent[j] >= 5.0)
            .map(|j| format!("{} ({}) {:.0}%", j + 1, modes.names[j], p.share_percent[j]))
            .collect();
        let list = if list.is_empty() {
            "none above 5 %".to_string()
        } else {
            list.join(", ")
        };
        outln!(
            out,
            "    {}: {list}",
            crate::error::printable(&p.excitation)
        );
    }
}

/// `iterations per mode: 1, 3, ...`, the fixed-point count of each mode.
fn iterations(n: &[usize]) -> String {
    let list: Vec<String> = n.iter().map(usize::to_string).collect();
    format!("fixed-point iterations per mode: {}", list.join(", "))
}

fn powertrain_table(out: &mut String, pt: &PowertrainModes) {
    let stiffness = match pt.at_hz {
        _ if pt.consistent => "consistent mount stiffness".into(),
        Some(f) => format!("mount stiffness at {} Hz", Num(f)),
        None => "static mount stiffness".into(),
    };
    outln!(
        out,
        "powertrain mounting-system modes (body held fixed, {stiffness})"
    );
    outln!(out, "  {:>3}  {:>9}  mode", "#", "f (Hz)");
    for (j, f) in pt.frequency_hz.iter().enumerate() {
        let roll = if j == pt.roll_mode {
            "   <- torque-roll mode"
        } else {
            ""
        };
        outln!(out, "  {:>3}  {f:>9.4}  {}{roll}", j + 1, pt.names[j]);
    }
    let rows: Vec<&str> = pt.dof_names.iter().map(String::as_str).collect();
    energy_table(
        out,
        "  kinetic-energy distribution (%), mode columns sum to 100:",
        &rows,
        &pt.energy_percent,
    );
    energy_table(
        out,
        "  the same in the crank frame (x_crank along the crank axis, roll about it; \
         z_crank the vertical made perpendicular to it):",
        &CRANK_FRAME_ROWS,
        &pt.energy_percent_crank,
    );
    if pt.consistent {
        outln!(out, "  {}", iterations(&pt.iterations));
    }
    let t = pt.torque_roll_axis;
    outln!(
        out,
        "  torque roll axis (VCS unit vector): [{:.4}, {:.4}, {:.4}]",
        t[0],
        t[1],
        t[2]
    );
    outln!(
        out,
        "  torque-roll mode {} at {:.4} Hz: its rotation axis is {:.1} deg off the torque roll axis",
        pt.roll_mode + 1,
        pt.frequency_hz[pt.roll_mode],
        pt.roll_axis_angle_deg
    );
}

/// The modes as JSON (non-finite numbers, such as the damped frequency of a
/// mode with no damped match, become `null`).
fn json(
    loaded: &super::Loaded,
    full: &Modes,
    pt: &PowertrainModes,
    drives: &[Participation],
) -> String {
    let modes: Vec<_> = (0..full.frequency_hz.len())
        .map(|j| {
            let energy: serde_json::Map<_, _> = full
                .dof_names
                .iter()
                .enumerate()
                .map(|(i, d)| (d.clone(), json_f64(full.energy_percent[(i, j)])))
                .collect();
            let shape: serde_json::Map<_, _> = full
                .dof_names
                .iter()
                .enumerate()
                .map(|(i, d)| (d.clone(), json_f64(full.shapes[(i, j)])))
                .collect();
            json!({
                "frequency_hz": json_f64(full.frequency_hz[j]),
                "damped_frequency_hz": json_f64(full.damped_frequency_hz[j]),
                "damping_ratio": json_f64(full.damping_ratio[j]),
                "overdamped": full.overdamped[j],
                "rigid_body": full.rigid_body[j],
                "iterations": full.iterations[j],
                "name": full.names[j],
                "energy_percent": energy,
                "shape": shape,
            })
        })
        .collect();
    let rows = |e: &nalgebra::DMatrix<f64>| -> Vec<Vec<f64>> {
        (0..6)
            .map(|i| (0..6).map(|j| e[(i, j)]).collect())
            .collect()
    };
    let doc = json!({
        "model": loaded.model.name(),
        "operating_point": loaded.operating_point,
        "at_hz": full.at_hz,
        "consistent": full.consistent,
        "modes": modes,
        "participation": drives.iter().map(|p| json!({
            "excitation": p.excitation,
            "modal_force": p.modal_force.iter().map(|v| json_f64(*v)).collect::<Vec<_>>(),
            "share_percent": p.share_percent.iter().map(|v| json_f64(*v)).collect::<Vec<_>>(),
        })).collect::<Vec<_>>(),
        "powertrain": {
            "dof_names": pt.dof_names,
            "frequency_hz": pt.frequency_hz,
            "names": pt.names,
            "rigid_body": pt.rigid_body,
            "energy_percent": rows(&pt.energy_percent),
            "crank_frame_rows": CRANK_FRAME_ROWS,
            "energy_percent_crank": rows(&pt.energy_percent_crank),
            "torque_roll_axis": pt.torque_roll_axis,
            "roll_mode": pt.roll_mode,
            "roll_axis_angle_deg": pt.roll_axis_angle_deg,
            "at_hz": pt.at_hz,
            "consistent": pt.consistent,
            "iterations": pt.iterations,
        },
    });
    serde_json::to_string_pretty(&doc).expect("JSON values always serialise")
}
