//! `shake-cli compare A B`: the peaks of two models on one grid and their
//! change in percent, `100 (B - A) / A` (shake-core's [`shake_core::compare`]),
//! with an optional CSV of every row and seat-track overlay plots.

use super::{load_model_at, sweep, uff_error, Loaded};
use crate::args::{CompareArgs, TableFormat};
use crate::error::{printable, CliError, Result};
use crate::output::csv;
use crate::output::format::{percent, sig, Num};
use crate::output::names::plot_file;
use crate::output::OutputDir;
use crate::plot::{self, Figure, Panel};
use crate::report::{report_file, write_report_file, Report, Table, REPORT_FILE};
use shake_core::exchange::uff58::Uff58;
use shake_core::{
    Comparison, ComparisonRow, FrequencyResponse, InputKind, ResponseId, ResponseSolver, Swept,
};

/// Responses shown by default: seat tracks and body accelerations.
fn shown_by_default(response: &str) -> bool {
    response.starts_with("accel:seat.")
        || matches!(response, "accel:body.z" | "accel:body.rx" | "accel:body.ry")
}

/// Most variants one comparison takes (B to Z).
pub const MAX_VARIANTS: usize = 25;

/// The letter of variant `k` (0: B, 1: C, ...).
pub fn letter(k: usize) -> String {
    char::from(b'B' + k as u8).to_string()
}

/// Every model's FRFs as UFF 58 (`--format uff58`), model A load case 1,
/// variant B 2, and so on.
pub const COMPARE_UFF: &str = "compare.uff";

/// A file name of variant `k`'s result: `stem.ext` with one variant, else
/// `stem_<letter>.ext`.
fn variant_file(stem: &str, ext: &str, k: usize, variants: usize) -> String {
    if variants == 1 {
        format!("{stem}.{ext}")
    } else {
        format!("{stem}_{}.{ext}", letter(k))
    }
}

/// Runs `shake-cli compare`.
pub fn compare(args: &CompareArgs) -> Result<String> {
    if args.b.len() > MAX_VARIANTS {
        return Err(CliError::Input(format!(
            "compare takes a baseline and at most {MAX_VARIANTS} variants, got {}",
            args.b.len()
        )));
    }
    args.format.check_out(args.out.is_some())?;
    if args.format.has(TableFormat::Npz) {
        return Err(CliError::Input(
            "--format npz: compare writes csv and uff58; write each model's arrays with \
             `run MODEL --format npz`"
                .into(),
        ));
    }
    let report_target = report_file(args.report.as_deref())?;
    let a = load_model_at(&args.a, &args.operating_point)?;
    let variants: Vec<Loaded> = args
        .b
        .iter()
        .map(|m| load_model_at(m, &args.operating_point))
        .collect::<Result<_>>()?;
    let n = variants.len();
    let grid = args.sweep.freq;
    let band = grid.peak_band(args.sweep.band).map_err(CliError::Input)?;
    let freqs = grid.points();
    // Locked and checked before the work, so a run that cannot write fails at once.
    let mut out = match &args.out {
        Some(dir) => {
            let mut inputs = a.inputs.clone();
            for v in &variants {
                inputs.extend(v.inputs.iter().cloned());
            }
            inputs.extend(args.ride.road.input_files());
            inputs.extend(args.order.input_files());
            Some(OutputDir::create(dir, "compare", &inputs)?)
        }
        None => None,
    };
    // Sweep each model here first, so a failure names the model it is in
    // and the overlay plots have their data.
    let sa = super::response_solver(&a)?;
    let ra = sweep(&a, &sa, &freqs, args.sweep.serial)?;
    let mut swept_variants = Vec::with_capacity(n);
    for v in &variants {
        let solver = super::response_solver(v)?;
        let r = sweep(v, &solver, &freqs, args.sweep.serial)?;
        swept_variants.push((solver, r));
    }
    let mut comparisons = Vec::with_capacity(n);
    for (v, (sv, rv)) in variants.iter().zip(&swept_variants) {
        comparisons.push(
            shake_core::compare_sweeps(swept(&a, &sa, &ra), swept(v, sv, rv), Some(band.tuple()))
                .map_err(|e| CliError::core(&format!("{} vs {}", a.source, v.source), e))?,
        );
    }
    let mut rides = Vec::new();
    if args.ride.requested() {
        for v in &variants {
            rides.push(super::compare_ride::compare_ride(
                &a,
                v,
                &args.ride,
                args.sweep.serial,
            )?);
        }
    }
    let mut idles = Vec::new();
    if !args.no_idle {
        for v in &variants {
            idles.push(super::compare_idle::block(
                &a,
                v,
                &args.order,
                &letter(idles.len()),
            )?);
        }
    }

    let mut models: Vec<&Loaded> = vec![&a];
    models.extend(&variants);
    let mut report = (out.is_some() || report_target.is_some()).then(|| {
        let mut report = Report::new("compare", &models);
        report.models(&models);
        report.heading("Peaks against A");
        report.text(&format!(
            "grid {grid} Hz ({} points), peaks in {band} Hz; change = 100 (B - A) / A",
            grid.len()
        ));
        report.table(&comparison_table(&comparisons));
        report
    });
    let mut plots = Vec::new();
    if let Some(report) = &mut report {
        let responses: Vec<&FrequencyResponse> = swept_variants.iter().map(|s| &s.1).collect();
        plots = overlays(&a, &ra, &variants, &responses, report)?;
        for (k, (v, idle)) in variants.iter().zip(&idles).enumerate() {
            if let Some((ia, ib)) = idle.runs.as_ref() {
                let file = variant_file("compare_idle", "svg", k, n);
                let svg = super::compare_idle::plot(
                    &a,
                    v,
                    &letter(k),
                    &args.order,
                    (ia, ib),
                    &file,
                    report,
                )?;
                plots.push((file, svg));
            }
        }
    }
    if let (Some(target), Some(report)) = (&report_target, &report) {
        write_report_file(target, report)?;
    }
    let written = match out.take() {
        Some(mut out) => {
            if args.format.has(TableFormat::Uff58) {
                let mut files = Vec::with_capacity(n + 1);
                let responses = swept_variants.iter().map(|s| &s.1);
                let models = std::iter::once((&a, &ra)).chain(variants.iter().zip(responses));
                for (k, (m, r)) in models.enumerate() {
                    let name = format!(
                        "{} ({})",
                        m.model.name(),
                        if k == 0 {
                            "A".to_string()
                        } else {
                            letter(k - 1)
                        }
                    );
                    let records =
                        Uff58::frequency_response(r, &name).map_err(|e| uff_error(&m.source, e))?;
                    files.push(records.with_load_case(k as u32 + 1));
                }
                out.write(COMPARE_UFF, |w| files.iter().try_for_each(|f| f.write(w)))?;
            }
            out.write("comparison.csv", |w| {
                csv::write_comparison(w, &comparisons[0], band)?;
                for c in &comparisons[1..] {
                    csv::write_comparison_rows(w, c, band)?;
                }
                Ok(())
            })?;
            for (name, svg) in &plots {
                out.write_bytes(name, svg.as_bytes())?;
            }
            if let Some(report) = &report {
                out.write_bytes(REPORT_FILE, report.render().as_bytes())?;
            }
            let mut header = vec![format!("a: {} ({})", a.model.name(), a.source)];
            header.extend(a.operating_point.clone());
            for (k, v) in variants.iter().enumerate() {
                header.push(format!(
                    "{}: {} ({})",
                    letter(k).to_lowercase(),
                    v.model.name(),
                    v.source
                ));
                header.extend(v.operating_point.clone());
            }
            header.push(format!("grid: {grid} Hz, {} points", grid.len()));
            header.push(format!("band: {band} Hz (peaks)"));
            for (k, r) in rides.iter().enumerate() {
                out.write_bytes(&variant_file("compare_ride", "csv", k, n), r.csv.as_bytes())?;
                if let Some(svg) = &r.plot {
                    out.write_bytes(
                        &variant_file("compare_ride_speed", "svg", k, n),
                        svg.as_bytes(),
                    )?;
                }
                header.extend(r.header.iter().cloned());
            }
            for idle in &idles {
                header.push(idle.text.lines().next().unwrap_or_default().to_string());
            }
            Some(out.finish(&header)?)
        }
        None => None,
    };

    if args.json {
        let doc = json(&a, &variants, &comparisons, &idles, &args.order);
        let mut text = serde_json::to_string_pretty(&doc).expect("JSON values always serialise");
        text.push('\n');
        return Ok(text);
    }
    let mut out = String::new();
    a.write_operating_point(&mut out);
    for (k, c) in comparisons.iter().enumerate() {
        if k > 0 {
            outln!(out);
        }
        out.push_str(&table(c, args.all, &letter(k)));
        if let Some(r) = rides.get(k) {
            outln!(out);
            out.push_str(&r.table);
        }
        if let Some(idle) = idles.get(k) {
            outln!(out);
            out.push_str(&idle.text);
        }
    }
    if let Some(wrote) = written {
        outln!(out, "{wrote}");
    }
    if let Some(target) = &report_target {
        outln!(out, "wrote {}", printable(&target.display().to_string()));
    }
    Ok(out)
}

/// The comparison as JSON: per variant, its peak rows against A and its
/// idle quantities (when compared).
fn json(
    a: &Loaded,
    variants: &[Loaded],
    comparisons: &[Comparison],
    idles: &[super::compare_idle::IdleBlock],
    order: &crate::args::OrderArgs,
) -> serde_json::Value {
    use crate::output::format::json_f64;
    use serde_json::json;
    let peak = |p: &shake_core::Peak| {
        json!({
            "frequency_hz": json_f64(p.frequency_hz),
            "magnitude": json_f64(p.magnitude),
            "at_band_edge": p.at_band_edge,
        })
    };
    json!({
        "a": {"model": a.model.name(), "source": a.source},
        "band_hz": comparisons.first().map(|c| [c.band.0, c.band.1]),
        "variants": variants.iter().enumerate().map(|(k, v)| {
            let c = &comparisons[k];
            json!({
                "letter": letter(k),
                "model": v.model.name(),
                "source": v.source,
                "peaks": c.rows.iter().map(|r| json!({
                    "response": r.response,
                    "input": r.input,
                    "unit": r.unit,
                    "a": peak(&r.a),
                    "b": peak(&r.b),
                    "frequency_change_percent": json_f64(r.frequency_change_percent),
                    "magnitude_change_percent": json_f64(r.magnitude_change_percent),
                })).collect::<Vec<_>>(),
                "idle": idles.get(k).map(|i| super::compare_idle::json(i, order)),
            })
        }).collect::<Vec<_>>(),
    })
}

fn table(c: &Comparison, all: bool, b: &str) -> String {
    let mut out = String::new();
    outln!(
        out,
        "A = {}, {b} = {}: peaks in {}:{} Hz, change = 100 ({b} - A) / A",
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
        format!("f_{b} (Hz)"),
        "change",
        "|A| peak",
        format!("|{b}| peak"),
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

/// The seat-track and body-acceleration rows of every comparison, for the report.
fn comparison_table(comparisons: &[Comparison]) -> Table {
    let rows = comparisons
        .iter()
        .flat_map(|c| {
            c.rows
                .iter()
                .filter(|r| {
                    r.response.starts_with("accel:seat.") || r.response.starts_with("accel:body.")
                })
                .map(move |r| {
                    let edge = |p: &shake_core::Peak| if p.at_band_edge { " *" } else { "" };
                    vec![
                        r.response.clone(),
                        r.input.clone(),
                        c.b_name.clone(),
                        format!("{:.3}{}", r.a.frequency_hz, edge(&r.a)),
                        format!("{:.3}{}", r.b.frequency_hz, edge(&r.b)),
                        percent(r.frequency_change_percent),
                        sig(r.a.magnitude, 5),
                        sig(r.b.magnitude, 5),
                        percent(r.magnitude_change_percent),
                        r.unit.to_string(),
                    ]
                })
        })
        .collect();
    Table {
        caption: "Seat-track and body-acceleration peaks, each variant B against A \
                  (comparison.csv has every response; * at a band edge)"
            .into(),
        header: [
            "response",
            "input",
            "variant",
            "A peak (Hz)",
            "B peak (Hz)",
            "change",
            "A magnitude",
            "B magnitude",
            "change",
            "unit",
        ]
        .map(String::from)
        .to_vec(),
        rows,
    }
}

/// Seat-track overlays, A solid and each variant dashed in its own colour,
/// one panel per input all the models have.
fn overlays(
    a: &Loaded,
    ra: &FrequencyResponse,
    variants: &[Loaded],
    responses: &[&FrequencyResponse],
    report: &mut Report,
) -> Result<Vec<(String, String)>> {
    let mut plots = Vec::new();
    for (sa, seat) in ra.labels.seat_tracks.iter().enumerate() {
        let seats: Option<Vec<usize>> = responses
            .iter()
            .map(|r| r.labels.seat_tracks.iter().position(|s| s == seat))
            .collect();
        let Some(seats) = seats else {
            continue;
        };
        let ida = ResponseId::SeatTrack(sa);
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
                let js: Option<Vec<usize>> =
                    responses.iter().map(|r| r.input_index(input)).collect();
                let js = js?;
                let title = match ra.labels.input_kinds[ja] {
                    InputKind::Road => format!("Road input {input}"),
                    _ => format!("Excitation {input}"),
                };
                let mut lines = vec![plot::Line {
                    label: format!("A: {}", a.model.name()),
                    y: mag(ra, ida, ja),
                    color: 0,
                    dashed: false,
                }];
                for (k, ((r, v), (&s, &j))) in responses
                    .iter()
                    .zip(variants)
                    .zip(seats.iter().zip(&js))
                    .enumerate()
                {
                    lines.push(plot::Line {
                        label: format!("{}: {}", letter(k), v.model.name()),
                        y: mag(r, ResponseId::SeatTrack(s), j),
                        color: k + 1,
                        dashed: true,
                    });
                }
                Some(Panel {
                    title,
                    y_label: format!("|acceleration| ({})", ra.labels.response_unit(ida, ja)),
                    y_from_zero: true,
                    lines,
                })
            })
            .collect();
        if panels.is_empty() {
            continue;
        }
        let file = plot_file("compare_seat_", seat);
        let names: Vec<String> = variants
            .iter()
            .enumerate()
            .map(|(k, v)| format!("{} ({})", v.model.name(), letter(k)))
            .collect();
        let fig = Figure {
            title: format!(
                "{} (A) vs {}: seat track `{seat}`, vertical acceleration",
                a.model.name(),
                names.join(", ")
            ),
            x: &ra.frequency_hz,
            columns: if panels.len() > 1 { 2 } else { 1 },
            panels,
        };
        let svg = plot::render(&fig).map_err(|message| CliError::Plot {
            file: file.clone(),
            message,
        })?;
        report.figure(&fig, "Frequency (Hz)", plot::YScale::Linear);
        plots.push((file, svg));
    }
    Ok(plots)
}

/// A loaded model's sweep, for [`shake_core::compare_sweeps`].
fn swept<'a>(
    m: &'a Loaded,
    solver: &'a ResponseSolver,
    response: &'a FrequencyResponse,
) -> Swept<'a> {
    Swept {
        name: m.model.name(),
        solver,
        response,
    }
}
