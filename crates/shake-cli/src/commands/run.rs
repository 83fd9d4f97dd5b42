//! `shake-cli run`: sweep, peaks, CSV (and UFF 58) files, plots and a short peak table.
//!
//! Everything is computed (sweep, peaks, SVG text) before the first file is
//! written, so a failing model or solve leaves no output behind.

use super::{load_model_at, sweep, uff_error, Loaded};
use crate::args::{RunArgs, TableFormat};
use crate::error::{CliError, Result};
use crate::grid::Band;
use crate::output::csv::{self, PeakRow};
use crate::output::format::sig;
use crate::output::names::plot_file;
use crate::output::OutputDir;
use crate::plot::{self, Figure, Line, Panel};
use crate::report::{Report, Table, REPORT_FILE};
use shake_core::exchange::{npz, uff58::Uff58};
use shake_core::model::{BODY_RX, BODY_RY, BODY_Z};
use shake_core::{FrequencyResponse, InputKind, ResponseId};

/// Runs `shake-cli run`.
pub fn run(args: &RunArgs) -> Result<String> {
    let loaded = load_model_at(&args.model, &args.operating_point)?;
    let solver = super::response_solver(&loaded)?;
    if solver.labels().inputs.is_empty() && solver.is_coupled() {
        return Err(CliError::Input(format!(
            "{}: model `{}` has no inputs to respond to: its body is given by FRFs without the \
             road's (body.road), and it has no excitations",
            loaded.source,
            crate::error::printable(loaded.model.name())
        )));
    }
    if loaded.model.input_names().is_empty() {
        // A powertrain-only model (mounts on rigid ground) has no road inputs.
        return Err(CliError::Input(format!(
            "{}: model `{}` has no inputs to respond to (a powertrain-only model has no \
             road inputs): nothing to sweep; `shake-cli modes` analyses its mounting system",
            loaded.source,
            crate::error::printable(loaded.model.name())
        )));
    }
    let grid = args.sweep.freq;
    let band = grid.peak_band(args.sweep.band).map_err(CliError::Input)?;
    let freqs = grid.points();
    // Locked and checked before the work, so a run that cannot write fails at once.
    let mut dir = OutputDir::create(&args.out, "run", &loaded.inputs)?;
    let r = sweep(&loaded, &solver, &freqs, args.sweep.serial)?;

    let requests: Vec<(ResponseId, usize)> = r
        .response_ids()
        .into_iter()
        .filter(ResponseId::is_linear)
        .flat_map(|id| (0..r.labels.inputs.len()).map(move |input| (id, input)))
        .collect();
    let options = shake_core::SweepOptions {
        parallel: !args.sweep.serial,
    };
    let peaks: Vec<PeakRow> = solver
        .find_peaks(&r, &requests, band.tuple(), options)
        .map_err(|e| CliError::core(&loaded.source, e))?
        .into_iter()
        .zip(&requests)
        .map(|(peak, &(response, input))| PeakRow {
            response,
            input,
            peak,
        })
        .collect();
    let scale = if args.log {
        plot::YScale::Log
    } else {
        plot::YScale::Linear
    };
    let mut report = Report::new("run", &[&loaded]);
    report.models(&[&loaded]);
    report.heading("Frequency responses");
    report.text(&format!(
        "grid {grid} Hz ({} points); peaks searched in {band} Hz; per metre of road \
         displacement under the input wheel (per N or N m of an excitation)",
        grid.len()
    ));
    let plots = plots(&loaded, &r, scale, &mut report)?;
    report.table(&peaks_table(&r, &peaks, band));
    let uff = if args.format.has(TableFormat::Uff58) && !args.no_frf {
        let records = Uff58::frequency_response(&r, loaded.model.name())
            .map_err(|e| uff_error(&loaded.source, e))?;
        Some(records)
    } else {
        None
    };

    if args.format.has(TableFormat::Csv) && !args.no_frf {
        dir.write("frf.csv", |w| csv::write_frf(w, &r))?;
    }
    if let Some(records) = &uff {
        dir.write("frf.uff", |w| records.write(w))?;
    }
    if args.format.has(TableFormat::Npz) && !args.no_frf {
        dir.write("frf.npz", |w| {
            npz::write_frequency_response(w, &r).map(drop)
        })?;
    }
    dir.write("peaks.csv", |w| csv::write_peaks(w, &r, &peaks, band))?;
    if !r.labels.hydraulic_mounts.is_empty() {
        dir.write("mount_stiffness.csv", |w| csv::write_mount_stiffness(w, &r))?;
    }
    for (name, svg) in &plots {
        dir.write_bytes(name, svg.as_bytes())?;
    }
    dir.write_bytes(REPORT_FILE, report.render().as_bytes())?;
    let header = [
        loaded.model_line(),
        format!("grid: {grid} Hz, {} points", grid.len()),
        format!("band: {band} Hz (peaks)"),
        format!(
            "sweep: {}",
            if args.sweep.serial {
                "serial"
            } else {
                "parallel"
            }
        ),
    ];
    let wrote = dir.finish(&header)?;

    let mut out = peak_table(&loaded, &r, &peaks, band, grid.len());
    outln!(out, "{wrote}");
    Ok(out)
}

fn magnitudes(r: &FrequencyResponse, id: ResponseId, input: usize) -> Vec<f64> {
    (0..r.frequency_hz.len())
        .map(|i| r.value(id, i, input).norm())
        .collect()
}

fn render(file: &str, fig: &Figure<'_>, scale: plot::YScale) -> Result<String> {
    let legend = plot::Legend::UpperRight;
    plot::render_scaled(fig, "Frequency (Hz)", legend, scale).map_err(|message| CliError::Plot {
        file: file.to_string(),
        message,
    })
}

/// The inputs in groups of one unit: the road inputs (wheels), then the
/// excitations by kind (forces, torques); `(what, input indices)`. A model
/// without excitations has the road group only.
fn input_groups(r: &FrequencyResponse) -> Vec<(&'static str, Vec<usize>)> {
    let kinds = &r.labels.input_kinds;
    [
        (InputKind::Road, ""),
        (InputKind::Force, " per excitation force"),
        (InputKind::Torque, " per excitation torque"),
    ]
    .into_iter()
    .map(|(kind, what)| {
        let members: Vec<usize> = (0..kinds.len()).filter(|&j| kinds[j] == kind).collect();
        (what, members)
    })
    .filter(|(what, members)| what.is_empty() || !members.is_empty())
    .collect()
}

/// Lines of `id` for the inputs `members`, one colour each.
fn lines_of(r: &FrequencyResponse, id: ResponseId, members: &[usize]) -> Vec<Line> {
    let names: Vec<String> = members
        .iter()
        .map(|&j| r.labels.inputs[j].clone())
        .collect();
    plot::lines_per_input(&names, |k| magnitudes(r, id, members[k]))
}

/// The unit of `id` for the inputs of a group (the first one's: a group has one unit).
fn group_unit(r: &FrequencyResponse, id: ResponseId, members: &[usize]) -> String {
    members.first().map_or_else(
        || id.unit(&r.labels).to_string(),
        |&j| r.labels.response_unit(id, j),
    )
}

/// The run's plots: (file name, SVG text).
fn plots(
    loaded: &Loaded,
    r: &FrequencyResponse,
    scale: plot::YScale,
    report: &mut Report,
) -> Result<Vec<(String, String)>> {
    let name = loaded.model.name();
    let x = &r.frequency_hz;
    let groups = input_groups(r);
    let per = if groups.len() > 1 {
        "input"
    } else {
        "road input"
    };
    let mut plots = Vec::new();

    for (s, seat) in r.labels.seat_tracks.iter().enumerate() {
        let id = ResponseId::SeatTrack(s);
        let file = plot_file("seat_", seat);
        let fig = Figure {
            title: format!("{name}: seat track `{seat}`, vertical acceleration per {per}"),
            x,
            panels: groups
                .iter()
                .map(|(what, members)| Panel {
                    title: format!("accel:seat.{seat}{what}"),
                    y_label: format!("|acceleration| ({})", group_unit(r, id, members)),
                    y_from_zero: true,
                    lines: lines_of(r, id, members),
                })
                .collect(),
            columns: 1,
        };
        plots.push((file.clone(), render(&file, &fig, scale)?));
        report.figure(&fig, "Frequency (Hz)", scale);
    }

    // A model without a body (powertrain-only), or with one given by its
    // FRFs, has no body DOFs.
    if has_body_dofs(r) {
        let body = [(BODY_Z, "bounce"), (BODY_RX, "roll"), (BODY_RY, "pitch")];
        // One row per body DOF, one column per input group.
        let panels = body
            .iter()
            .flat_map(|&(dof, body_what)| {
                groups.iter().map(move |(what, members)| {
                    let id = ResponseId::Acceleration(dof);
                    Panel {
                        title: format!("Body {body_what} (accel:{}){what}", r.labels.dofs[dof]),
                        y_label: format!("|acceleration| ({})", group_unit(r, id, members)),
                        y_from_zero: true,
                        lines: lines_of(r, id, members),
                    }
                })
            })
            .collect();
        let file = "body_acceleration.svg".to_string();
        let fig = Figure {
            title: format!("{name}: body acceleration per {per}"),
            x,
            panels,
            columns: if groups.len() > 1 { groups.len() } else { 1 },
        };
        plots.push((file.clone(), render(&file, &fig, scale)?));
        report.figure(&fig, "Frequency (Hz)", scale);
    }

    for (m, mount) in r.labels.hydraulic_mounts.iter().enumerate() {
        let k: Vec<_> = (0..x.len())
            .map(|i| r.hydraulic_stiffness[[i, m]])
            .collect();
        let line = |label: &str, y: Vec<f64>| Line {
            label: label.to_string(),
            y,
            color: 0,
            dashed: false,
        };
        let file = plot_file("mount_", mount);
        let fig = Figure {
            title: format!(
                "{name}: hydraulic mount `{mount}`, axial dynamic stiffness (body held fixed)"
            ),
            x,
            panels: vec![
                Panel {
                    title: "Dynamic stiffness magnitude".into(),
                    y_label: "|K*| (kN/m)".into(),
                    y_from_zero: true,
                    lines: vec![line(mount, k.iter().map(|k| k.norm() / 1e3).collect())],
                },
                Panel {
                    title: "Loss angle".into(),
                    y_label: "loss angle (deg)".into(),
                    y_from_zero: true,
                    lines: vec![line(
                        mount,
                        k.iter().map(|&k| shake_core::phase_deg(k)).collect(),
                    )],
                },
            ],
            columns: 1,
        };
        plots.push((file.clone(), render(&file, &fig, plot::YScale::Linear)?));
        report.figure(&fig, "Frequency (Hz)", plot::YScale::Linear);
    }
    Ok(plots)
}

/// Every peak of peaks.csv, for the report.
fn peaks_table(r: &FrequencyResponse, peaks: &[PeakRow], band: Band) -> Table {
    Table {
        caption: format!("Peaks in {band} Hz (peaks.csv; * at a band edge: no resonance inside)"),
        header: ["response", "input", "frequency (Hz)", "magnitude", "unit"]
            .map(String::from)
            .to_vec(),
        rows: peaks
            .iter()
            .map(|p| {
                let edge = if p.peak.at_band_edge { " *" } else { "" };
                vec![
                    p.response.name(&r.labels),
                    r.labels.inputs[p.input].clone(),
                    format!("{:.3}{edge}", p.peak.frequency_hz),
                    sig(p.peak.magnitude, 5),
                    r.labels.response_unit(p.response, p.input),
                ]
            })
            .collect(),
    }
}

/// Whether `r` has the rigid body's DOFs (bounce, roll, pitch).
fn has_body_dofs(r: &FrequencyResponse) -> bool {
    r.labels.dofs.get(BODY_Z).map(String::as_str) == Some("body.z")
}

/// The peak table: seat tracks and body bounce, per input.
fn peak_table(
    loaded: &Loaded,
    r: &FrequencyResponse,
    peaks: &[PeakRow],
    band: Band,
    n_freq: usize,
) -> String {
    let mut out = String::new();
    loaded.write_operating_point(&mut out);
    outln!(
        out,
        "{}: peaks in {band} Hz ({n_freq} frequencies)",
        loaded.model.name()
    );
    // Seat tracks first: they are what the driver feels.
    let seat = peaks
        .iter()
        .filter(|p| matches!(p.response, ResponseId::SeatTrack(_)));
    let body = peaks
        .iter()
        .filter(|p| has_body_dofs(r) && p.response == ResponseId::Acceleration(BODY_Z));
    let shown: Vec<&PeakRow> = seat.chain(body).collect();
    let names: Vec<String> = shown.iter().map(|p| p.response.name(&r.labels)).collect();
    let wr = names.iter().map(String::len).max().unwrap_or(0).max(8);
    let wi = r
        .labels
        .inputs
        .iter()
        .map(String::len)
        .max()
        .unwrap_or(0)
        .max(5);
    outln!(
        out,
        "  {:<wr$}  {:<wi$}  {:>12}  {:>12}  unit",
        "response",
        "input",
        "frequency_hz",
        "magnitude"
    );
    let mut edge = false;
    for (p, name) in shown.iter().zip(&names) {
        let mark = if p.peak.at_band_edge { "*" } else { " " };
        edge |= p.peak.at_band_edge;
        outln!(
            out,
            "  {:<wr$}  {:<wi$}  {:>12}{mark} {:>12}  {}",
            name,
            r.labels.inputs[p.input],
            format!("{:.3}", p.peak.frequency_hz),
            sig(p.peak.magnitude, 5),
            r.labels.response_unit(p.response, p.input),
        );
    }
    if edge {
        outln!(out, "  * at a band edge: no resonance inside the band");
    }
    out
}
