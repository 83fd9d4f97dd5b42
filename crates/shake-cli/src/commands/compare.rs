//! `shake-cli compare A B`: the peaks of two models on one grid and their
//! change in percent, `100 (B - A) / A` (shake-core's [`shake_core::compare`]),
//! with an optional CSV of every row and seat-track overlay plots.

use super::{load_model, sweep, Loaded};
use crate::args::CompareArgs;
use crate::error::{CliError, Result};
use crate::output::csv;
use crate::output::format::{percent, sig, Num};
use crate::output::names::plot_file;
use crate::output::OutputDir;
use crate::plot::{self, Figure, Panel};
use shake_core::{
    Comparison, ComparisonRow, FrequencyResponse, InputKind, ResponseId, Solver, Swept,
};

/// Responses shown by default: seat tracks and body accelerations.
fn shown_by_default(response: &str) -> bool {
    response.starts_with("accel:seat.")
        || matches!(response, "accel:body.z" | "accel:body.rx" | "accel:body.ry")
}

/// Runs `shake-cli compare`.
pub fn compare(args: &CompareArgs) -> Result<String> {
    let a = load_model(&args.a)?;
    let b = load_model(&args.b)?;
    let grid = args.sweep.freq;
    let band = grid.peak_band(args.sweep.band).map_err(CliError::Input)?;
    let freqs = grid.points();
    // Locked and checked before the work, so a run that cannot write fails at once.
    let mut out = match &args.out {
        Some(dir) => {
            let inputs = [
                &a.inputs[..],
                &b.inputs,
                &args.ride.road.input_files(),
                &args.order.input_files(),
            ]
            .concat();
            Some(OutputDir::create(dir, "compare", &inputs)?)
        }
        None => None,
    };
    // Sweep each model here first, so a failure names the model it is in
    // and the overlay plots have their data.
    let (sa, sb) = (a.model.solver(), b.model.solver());
    let ra = sweep(&a, &sa, &freqs, args.sweep.serial)?;
    let rb = sweep(&b, &sb, &freqs, args.sweep.serial)?;
    let c =
        shake_core::compare_sweeps(swept(&a, &sa, &ra), swept(&b, &sb, &rb), Some(band.tuple()))
            .map_err(|e| CliError::core(&format!("{} vs {}", a.source, b.source), e))?;
    let ride = match args.ride.requested() {
        true => Some(super::compare_ride::compare_ride(
            &a,
            &b,
            &args.ride,
            args.sweep.serial,
        )?),
        false => None,
    };

    let idle = if args.no_idle {
        None
    } else {
        Some(super::compare_idle::block(&a, &b, &args.order)?)
    };

    let written = match out.take() {
        Some(mut out) => {
            let mut plots = overlays(&a, &b, &ra, &rb)?;
            if let Some((ia, ib)) = idle.as_ref().and_then(|i| i.runs.as_ref()) {
                let svg = super::compare_idle::plot(&a, &b, &args.order, ia, ib)?;
                plots.push((super::compare_idle::IDLE_PLOT.to_string(), svg));
            }
            out.write("comparison.csv", |w| csv::write_comparison(w, &c, band))?;
            for (name, svg) in &plots {
                out.write_bytes(name, svg.as_bytes())?;
            }
            let mut header = vec![
                format!("a: {} ({})", a.model.name(), a.source),
                format!("b: {} ({})", b.model.name(), b.source),
                format!("grid: {grid} Hz, {} points", grid.len()),
                format!("band: {band} Hz (peaks)"),
            ];
            if let Some(r) = &ride {
                out.write_bytes("compare_ride.csv", r.csv.as_bytes())?;
                if let Some(svg) = &r.plot {
                    out.write_bytes("compare_ride_speed.svg", svg.as_bytes())?;
                }
                header.extend(r.header.iter().cloned());
            }
            if let Some(idle) = &idle {
                header.push(idle.text.lines().next().unwrap_or_default().to_string());
            }
            Some(out.finish(&header)?)
        }
        None => None,
    };

    let mut out = table(&c, args.all);
    if let Some(r) = &ride {
        outln!(out);
        out.push_str(&r.table);
    }
    if let Some(idle) = idle {
        outln!(out);
        out.push_str(&idle.text);
    }
    if let Some(wrote) = written {
        outln!(out, "{wrote}");
    }
    Ok(out)
}

fn table(c: &Comparison, all: bool) -> String {
    let mut out = String::new();
    outln!(
        out,
        "A = {}, B = {}: peaks in {}:{} Hz, change = 100 (B - A) / A",
        c.a_name,
        c.b_name,
        Num(c.band.0),
        Num(c.band.1)
    );
    let mut rows: Vec<&ComparisonRow> = c
        .rows
        .iter()
        .filter(|r| all || shown_by_default(&r.response))
        .collect();
    // Seat tracks first (what the driver feels), otherwise the core's order.
    rows.sort_by_key(|r| !r.response.starts_with("accel:seat."));
    if rows.is_empty() {
        outln!(out, "  (no common responses)");
        return out;
    }
    let wr = rows
        .iter()
        .map(|r| r.response.len())
        .max()
        .unwrap_or(0)
        .max(8);
    let wi = rows.iter().map(|r| r.input.len()).max().unwrap_or(0).max(5);
    outln!(
        out,
        "  {:<wr$}  {:<wi$}  {:>9}  {:>9}  {:>7}  {:>11}  {:>11}  {:>7}  unit",
        "response",
        "input",
        "f_A (Hz)",
        "f_B (Hz)",
        "change",
        "|A| peak",
        "|B| peak",
        "change"
    );
    let mut edge = false;
    for r in rows {
        let mark = |at_edge: bool| if at_edge { "*" } else { " " };
        edge |= r.a.at_band_edge || r.b.at_band_edge;
        outln!(
            out,
            "  {:<wr$}  {:<wi$}  {:>9}{}{:>9}{} {:>7}  {:>11}  {:>11}  {:>7}  {}",
            r.response,
            r.input,
            format!("{:.3}", r.a.frequency_hz),
            mark(r.a.at_band_edge),
            format!("{:.3}", r.b.frequency_hz),
            mark(r.b.at_band_edge),
            percent(r.frequency_change_percent),
            sig(r.a.magnitude, 5),
            sig(r.b.magnitude, 5),
            percent(r.magnitude_change_percent),
            r.unit,
        );
    }
    if edge {
        outln!(out, "  * at a band edge: no resonance inside the band");
    }
    out
}

/// Seat-track overlays, A solid and B dashed, one panel per common input.
fn overlays(
    a: &Loaded,
    b: &Loaded,
    ra: &FrequencyResponse,
    rb: &FrequencyResponse,
) -> Result<Vec<(String, String)>> {
    let mut plots = Vec::new();
    for (sa, seat) in ra.labels.seat_tracks.iter().enumerate() {
        let Some(sb) = rb.labels.seat_tracks.iter().position(|s| s == seat) else {
            continue;
        };
        let (ida, idb) = (ResponseId::SeatTrack(sa), ResponseId::SeatTrack(sb));
        let mag = |r: &FrequencyResponse, id, j| -> Vec<f64> {
            (0..r.frequency_hz.len())
                .map(|i| r.value(id, i, j).norm())
                .collect()
        };
        let panels: Vec<Panel> = ra
            .labels
            .inputs
            .iter()
            .enumerate()
            .filter_map(|(ja, input)| {
                let jb = rb.input_index(input)?;
                let title = match ra.labels.input_kinds[ja] {
                    InputKind::Road => format!("Road input {input}"),
                    _ => format!("Excitation {input}"),
                };
                Some(Panel {
                    title,
                    y_label: format!("|acceleration| ({})", ra.labels.response_unit(ida, ja)),
                    y_from_zero: true,
                    lines: plot::two_lines(
                        (format!("A: {}", a.model.name()), mag(ra, ida, ja)),
                        (format!("B: {}", b.model.name()), mag(rb, idb, jb)),
                    ),
                })
            })
            .collect();
        if panels.is_empty() {
            continue;
        }
        let file = plot_file("compare_seat_", seat);
        let fig = Figure {
            title: format!(
                "{} (A) vs {} (B): seat track `{seat}`, vertical acceleration",
                a.model.name(),
                b.model.name()
            ),
            x: &ra.frequency_hz,
            columns: if panels.len() > 1 { 2 } else { 1 },
            panels,
        };
        let svg = plot::render(&fig).map_err(|message| CliError::Plot {
            file: file.clone(),
            message,
        })?;
        plots.push((file, svg));
    }
    Ok(plots)
}

/// A loaded model's sweep, for [`shake_core::compare_sweeps`].
fn swept<'a>(m: &'a Loaded, solver: &'a Solver, response: &'a FrequencyResponse) -> Swept<'a> {
    Swept {
        name: m.model.name(),
        solver,
        response,
    }
}
