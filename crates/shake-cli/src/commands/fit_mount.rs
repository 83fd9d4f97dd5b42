//! `shake-cli fit-mount DATA.csv`: identifies the lumped hydraulic mount
//! from measured axial dynamic stiffness (shake_core::fit; formulas in
//! docs/fit-mount.md) and prints what the data determine, with standard
//! uncertainties, the groups for the chosen chamber ratio, the RMS errors and
//! a model-file snippet; `--out DIR` also writes the snippet, the data
//! against the fit and a plot of both.

use crate::error::{CliError, Result};
use crate::output::format::{field, json_f64, sig, Num};
use crate::output::OutputDir;
use crate::plot::{self, Figure, Line, Panel};
use crate::report::{Report, REPORT_FILE};
use clap::Args;
use serde_json::json;
use shake_core::fit::{self, FitOptions, MeasuredStiffness, MountFit, RubberDamping};
use std::io::{self, Write};
use std::path::PathBuf;

/// Most bytes of a data file read (as for model files).
const MAX_DATA_BYTES: u64 = shake_core::model_file::MAX_MODEL_FILE_BYTES;

/// Help after the options of `fit-mount`.
pub const FIT_MOUNT_AFTER_HELP: &str = "\
DATA.csv has the header `frequency_hz,storage_n_per_m,loss_angle_deg` (storage stiffness N/m,
loss angle deg) or `frequency_hz,real,imag` (K* in N/m), then one row of three numbers per
frequency, frequencies strictly increasing; nothing else. At least 10 points, across the
loss-angle peak.

K* determines five quantities: static stiffness K_0, fluid stiffness step Delta, rubber
damping c_w (or, with --rubber loss-factor, the rubber's loss stiffness h_w = eta_w k_w),
fluid resonance f_n and its damping ratio zeta. The six groups (k_w, c_w or eta_w, k1, k2,
m_i/a^2, b_i/a^2) need one more fact, the chamber ratio C_1/C_2 = k2/k1; the model-file
fields need the piston and track areas. None of the three changes the fitted K*. A warning
says when the residuals run in stretches along frequency: the form does not fit (try the
other --rubber).

Files in --out: mount.yaml (the snippet), fit.csv (frequency_hz,storage_n_per_m,
loss_angle_deg,fit_storage_n_per_m,fit_loss_angle_deg), fit_parameters.csv
(name,value,uncertainty,unit), fit.svg (storage stiffness and loss angle, data and fit),
report.html (the fit and its plot, interactive, one file that opens offline),
fit-mount.txt; replaced as a whole (docs/output-directory.md).

Examples:
  shake-cli fit-mount hem.csv
  shake-cli fit-mount hem.csv --piston-area 4.2e-3 --track-area 1.2e-4 --out hem-fit";

/// `shake-cli fit-mount`.
#[derive(Debug, Args)]
pub struct FitMountArgs {
    /// Measured dynamic stiffness, CSV (see below); `-` reads standard input.
    #[arg(value_name = "DATA.csv")]
    pub data: PathBuf,
    /// Equivalent piston area A_p, m^2.
    #[arg(long, value_name = "M2", default_value_t = fit::DEFAULT_PISTON_AREA_M2, allow_hyphen_values = true)]
    pub piston_area: f64,
    /// Inertia-track area A_i, m^2.
    #[arg(long, value_name = "M2", default_value_t = fit::DEFAULT_TRACK_AREA_M2, allow_hyphen_values = true)]
    pub track_area: f64,
    /// Chamber ratio C_1/C_2 = k2/k1 (upper over lower chamber compliance).
    #[arg(long, value_name = "RATIO", default_value_t = fit::DEFAULT_CHAMBER_RATIO, allow_hyphen_values = true)]
    pub chamber_ratio: f64,
    /// The main rubber's damping: viscous (k_w + j w c_w, the paper's) or
    /// loss-factor (k_w (1 + j eta_w), constant with frequency, as filled rubbers).
    #[arg(long, value_enum, default_value_t = RubberArg::Viscous)]
    pub rubber: RubberArg,
    /// Print the result as JSON instead of text.
    #[arg(long)]
    pub json: bool,
    /// Also write mount.yaml, fit.csv, fit_parameters.csv and fit.svg into DIR.
    #[arg(long, short, value_name = "DIR")]
    pub out: Option<PathBuf>,
}

/// `--rubber`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum RubberArg {
    /// `k_w + j w c_w`.
    Viscous,
    /// `k_w (1 + j eta_w)`.
    LossFactor,
}

/// Runs `shake-cli fit-mount`.
pub fn fit_mount(args: &FitMountArgs) -> Result<String> {
    let source = crate::table_file::shown(&args.data);
    let data = read_data(&args.data, &source)?;
    let options = FitOptions {
        chamber_ratio: args.chamber_ratio,
        piston_area: args.piston_area,
        track_area: args.track_area,
        rubber: match args.rubber {
            RubberArg::Viscous => RubberDamping::Viscous,
            RubberArg::LossFactor => RubberDamping::LossFactor,
        },
    };
    // Locked and checked before the work, so a run that cannot write fails at once.
    let dir = match &args.out {
        Some(dir) => Some(OutputDir::create(
            dir,
            "fit-mount",
            std::slice::from_ref(&args.data),
        )?),
        None => None,
    };
    let fit = fit::fit_hydraulic_mount(&data, options).map_err(|e| {
        // Option errors name the option as it is spelled on the command line.
        let argument = match e.argument.as_str() {
            "piston_area" => "--piston-area".to_string(),
            "track_area" => "--track-area".to_string(),
            "chamber_ratio" => "--chamber-ratio".to_string(),
            "areas" => "--piston-area, --track-area, --chamber-ratio".to_string(),
            _ => format!("{source}: {}", e.argument),
        };
        CliError::Input(format!("{argument}: {}", e.message))
    })?;
    let snippet = fit.to_yaml(&source);
    for w in &fit.warnings {
        crate::quiet::warn(&format!("warning: {w}"));
    }
    let mut out = String::new();
    if args.json {
        outln!(out, "{}", json_doc(&fit, &snippet));
    } else {
        text(&mut out, &source, &fit, &snippet);
    }
    if let Some(mut o) = dir {
        o.write_bytes("mount.yaml", snippet.as_bytes())?;
        o.write("fit.csv", |w| write_fit(w, &fit))?;
        o.write("fit_parameters.csv", |w| write_parameters(w, &fit))?;
        let fig = figure(&source, &fit);
        let svg = plot::render(&fig).map_err(|message| CliError::Plot {
            file: "fit.svg".into(),
            message,
        })?;
        o.write_bytes("fit.svg", svg.as_bytes())?;
        let mut report = Report::new("fit-mount", &[]);
        report.meta("data", &source);
        report.heading("Identified hydraulic mount");
        let mut summary = String::new();
        text(&mut summary, &source, &fit, &snippet);
        report.preformatted(&summary);
        for w in &fit.warnings {
            report.text(&format!("warning: {w}"));
        }
        report.figure(&fig, "Frequency (Hz)", plot::YScale::Linear);
        o.write_bytes(REPORT_FILE, report.render().as_bytes())?;
        let header = [
            format!("data: {source}"),
            format!(
                "chamber ratio {}, piston area {} m^2, track area {} m^2",
                Num(fit.chamber_ratio),
                Num(fit.hydraulic.piston_area),
                Num(fit.hydraulic.track_area)
            ),
        ];
        let wrote = o.finish(&header)?;
        outln!(out, "{wrote}");
    }
    Ok(out)
}

/// Reads and parses the data file, bounded; every failure is bad input.
fn read_data(path: &std::path::Path, source: &str) -> Result<MeasuredStiffness> {
    let text = crate::table_file::read_text(path, source, MAX_DATA_BYTES)?;
    MeasuredStiffness::from_csv_str(&text, source).map_err(|e| CliError::Input(e.to_string()))
}

/// `value ± sigma unit (rel %)`.
fn with_sigma(v: f64, sigma: f64, unit: &str) -> String {
    let rel = if sigma.is_finite() {
        format!("{:.2} %", 100.0 * sigma / v)
    } else {
        "undetermined".into()
    };
    let unit = if unit == "1" { "" } else { unit };
    format!("{} ± {} {unit} ({rel})", sig(v, 6), sig(sigma, 2))
}

fn text(out: &mut String, source: &str, fit: &MountFit, snippet: &str) {
    let f = &fit.data.frequency_hz;
    outln!(
        out,
        "fit-mount: {} ({} points, {}..{} Hz)",
        crate::error::printable(source),
        f.len(),
        Num(f[0]),
        Num(f[f.len() - 1])
    );
    outln!(
        out,
        "identified (what K* determines), standard uncertainty:"
    );
    let q = fit.characteristic.to_array();
    for i in 0..q.len() {
        outln!(
            out,
            "  {:<20} {}",
            fit.identified_names()[i],
            with_sigma(
                q[i],
                fit.characteristic_uncertainty[i],
                fit.identified_units()[i]
            )
        );
    }
    outln!(
        out,
        "groups at chamber ratio C_1/C_2 = k2/k1 = {}:",
        Num(fit.chamber_ratio)
    );
    let g = fit.groups.to_array();
    for i in 0..g.len() {
        outln!(
            out,
            "  {:<20} {}",
            fit.group_names()[i],
            with_sigma(g[i], fit.uncertainty[i], fit.group_units()[i])
        );
    }
    outln!(
        out,
        "RMS error: {:.3} % in storage stiffness, {:.3} deg in loss angle",
        fit.rms_storage_percent,
        fit.rms_loss_angle_deg
    );
    outln!(out);
    out.push_str(snippet);
}

fn json_doc(fit: &MountFit, snippet: &str) -> String {
    let table = |names: &[&str], units: &[&str], v: &[f64], s: &[f64]| {
        let m: serde_json::Map<_, _> = names
            .iter()
            .enumerate()
            .map(|(i, n)| {
                (
                    n.to_string(),
                    json!({"value": json_f64(v[i]), "uncertainty": json_f64(s[i]), "unit": units[i]}),
                )
            })
            .collect();
        serde_json::Value::Object(m)
    };
    let h = &fit.hydraulic;
    let doc = json!({
        "points": fit.data.frequency_hz.len(),
        "identified": table(&fit.identified_names(), &fit.identified_units(), &fit.characteristic.to_array(), &fit.characteristic_uncertainty),
        "chamber_ratio": fit.chamber_ratio,
        "groups": table(&fit.group_names(), &fit.group_units(), &fit.groups.to_array(), &fit.uncertainty),
        "hydraulic": {
            "piston_area": h.piston_area,
            "track_area": h.track_area,
            "track_mass": h.track_mass,
            "track_damping": h.track_damping,
            "upper_compliance": h.upper_compliance,
            "lower_compliance": h.lower_compliance,
        },
        "rms_storage_percent": json_f64(fit.rms_storage_percent),
        "rms_loss_angle_deg": json_f64(fit.rms_loss_angle_deg),
        "rubber": match fit.characteristic.rubber {
            RubberDamping::Viscous => "viscous",
            RubberDamping::LossFactor => "loss-factor",
        },
        "residual_correlation": json_f64(fit.residual_correlation),
        "residual_runs_z": [json_f64(fit.residual_runs_z[0]), json_f64(fit.residual_runs_z[1])],
        "warnings": fit.warnings,
        "yaml": snippet,
    });
    // An undetermined (infinite) uncertainty is the string "inf".
    serde_json::to_string_pretty(&doc).expect("JSON values always serialise")
}

/// `fit.csv`: [`MountFit::COLUMNS`], one row per data point.
fn write_fit(w: &mut dyn Write, fit: &MountFit) -> io::Result<()> {
    writeln!(w, "{}", MountFit::COLUMNS.join(","))?;
    for row in fit.rows() {
        let cells: Vec<String> = row.iter().map(|v| Num(*v).to_string()).collect();
        writeln!(w, "{}", cells.join(","))?;
    }
    Ok(())
}

/// `fit_parameters.csv`: `name,value,uncertainty,unit`, the identified
/// quantities then the groups.
fn write_parameters(w: &mut dyn Write, fit: &MountFit) -> io::Result<()> {
    writeln!(w, "name,value,uncertainty,unit")?;
    let q = fit.characteristic.to_array();
    let g = fit.groups.to_array();
    let (identified, groups) = (fit.identified_names(), fit.group_names());
    let rows = identified
        .iter()
        .zip(fit.identified_units())
        .zip(q.iter().zip(&fit.characteristic_uncertainty))
        .chain(
            groups
                .iter()
                .zip(fit.group_units())
                .zip(g.iter().zip(&fit.uncertainty)),
        );
    // A quantity that is both identified and a group (c_w) is one row.
    let mut written: Vec<&str> = Vec::new();
    for ((name, unit), (v, s)) in rows {
        if written.contains(name) {
            continue;
        }
        written.push(name);
        writeln!(w, "{},{},{},{}", field(name), Num(*v), Num(*s), field(unit))?;
    }
    Ok(())
}

/// N/m to kN/m.
fn kilo(v: Vec<f64>) -> Vec<f64> {
    v.into_iter().map(|x| x / 1e3).collect()
}

fn figure<'a>(source: &str, fit: &'a MountFit) -> Figure<'a> {
    let rows: Vec<[f64; 5]> = fit.rows().collect();
    let col = |c: usize| rows.iter().map(|r| r[c]).collect::<Vec<f64>>();
    let line = |label: &str, y: Vec<f64>, color: usize, dashed: bool| Line {
        label: label.into(),
        y,
        color,
        dashed,
    };
    Figure {
        title: format!("{source}: lumped hydraulic mount fit"),
        x: &fit.data.frequency_hz,
        panels: vec![
            Panel {
                title: "storage stiffness".into(),
                // kN/m, as the mount plot of `run` has it
                y_label: "Re K* (kN/m)".into(),
                y_from_zero: true,
                lines: vec![
                    line("measured", kilo(col(1)), 0, false),
                    line("fit", kilo(col(3)), 1, true),
                ],
            },
            Panel {
                title: "loss angle".into(),
                y_label: "loss angle (deg)".into(),
                y_from_zero: true,
                lines: vec![
                    line("measured", col(2), 0, false),
                    line("fit", col(4), 1, true),
                ],
            },
        ],
        columns: 1,
    }
}
