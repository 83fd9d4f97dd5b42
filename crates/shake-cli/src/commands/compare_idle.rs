//! The idle block of `shake-cli compare`: the other side of the mount
//! trade-off. Both models under the same engine excitation (as `idle`
//! runs it, [`super::idle::order_run`]): seat-track acceleration (m/s^2),
//! each mount's force on the body in its own axes and each link's along
//! itself, and the resultant force on the body (N), at the idle speed and
//! their largest over the rpm range, with the ratio `|B| / |A|` (mounts and
//! links matched by name); with `--out`, the overlay plot `compare_idle.svg`
//! against rpm.
//!
//! The excitation must be the same in both: the one `--excitation` names,
//! or else each model's default (its only excitation, or `crank_torque`).
//! When the defaults differ, or a model has several excitations and none is
//! named, the block says so instead of comparing different sources.

use super::idle::{
    connection_forces, largest, magnitudes, order_run, resultant_magnitude, OrderRun,
};
use super::Loaded;
use crate::args::OrderArgs;
use crate::error::{CliError, Result};
use crate::output::format::{sig, Num};
use crate::plot::{self, Figure, Line, Panel};
use shake_core::ResponseId;

/// The idle block: its text and, when it compared, the runs of A and B.
pub struct IdleBlock {
    /// Lines for the terminal.
    pub text: String,
    /// The runs of A and B (None when not compared).
    pub runs: Option<(OrderRun, OrderRun)>,
}

/// Runs both models' order analysis and forms the block.
pub fn block(a: &Loaded, b: &Loaded, args: &OrderArgs, b_letter: &str) -> Result<IdleBlock> {
    let named = !args.excitation.is_empty();
    let run = |m: &Loaded| order_run(m, args);
    let (ra, rb) = match (run(a), run(b)) {
        (Ok(ra), Ok(rb)) => (ra, rb),
        // A model with several excitations and none named: say so, unless
        // the user named one (then it is bad input).
        (Err(CliError::Input(why)), _) | (_, Err(CliError::Input(why))) if !named => {
            // Advice only where it helps: naming an excitation cures a
            // model with several, not a table's range or a bad rpm grid.
            let advice = if why.contains("excitation") {
                "; name an excitation of both models with --excitation"
            } else {
                "; leave the idle block out with --no-idle"
            };
            let mut text = String::new();
            outln!(
                text,
                "idle: not compared ({}){advice}",
                crate::error::printable(&why)
            );
            return Ok(IdleBlock { text, runs: None });
        }
        (Err(e), _) | (_, Err(e)) => return Err(e),
    };
    let names = |r: &OrderRun| -> Vec<String> {
        r.sweep.loads.iter().map(|l| l.excitation.clone()).collect()
    };
    if names(&ra) != names(&rb) {
        let mut text = String::new();
        outln!(
            text,
            "idle: not compared: the excitation of {} is `{}`, of {} `{}`; name one both have \
             with --excitation",
            a.model.name(),
            crate::error::printable(&ra.sweep.excitation),
            b.model.name(),
            crate::error::printable(&rb.sweep.excitation)
        );
        return Ok(IdleBlock { text, runs: None });
    }
    let text = table(args, &ra, &rb, b_letter);
    Ok(IdleBlock {
        text,
        runs: Some((ra, rb)),
    })
}

/// `|B| / |A|`, NaN-free for display (`inf` when A is zero and B is not).
fn ratio(a: f64, b: f64) -> f64 {
    if a == 0.0 {
        if b == 0.0 {
            1.0
        } else {
            f64::INFINITY
        }
    } else {
        b / a
    }
}

/// `(name, |value| over rpm, |value| at idle)` of the compared quantities
/// of one run: each seat track of `seats` and each mount or link force of
/// `forces` (response names common to both models), then the resultant
/// force's magnitude.
fn quantities(run: &OrderRun, seats: &[String], forces: &[String]) -> Vec<(String, Vec<f64>, f64)> {
    let labels = &run.sweep.labels();
    let mut v = Vec::new();
    for seat in seats {
        let Some(s) = labels.seat_tracks.iter().position(|n| n == seat) else {
            continue;
        };
        let id = ResponseId::SeatTrack(s);
        v.push((
            format!("accel:seat.{seat}"),
            magnitudes(&run.sweep, id),
            run.idle.value(id, 0).norm(),
        ));
    }
    for name in forces {
        let Ok(id) = ResponseId::parse(name, labels) else {
            continue;
        };
        v.push((
            name.clone(),
            magnitudes(&run.sweep, id),
            run.idle.value(id, 0).norm(),
        ));
    }
    v.push((
        "|force:body.resultant|".to_string(),
        resultant_magnitude(&run.sweep),
        resultant_magnitude(&run.idle)[0],
    ));
    v
}

/// Seat tracks of both models, in A's order.
fn common_seats(ra: &OrderRun, rb: &OrderRun) -> Vec<String> {
    ra.sweep
        .labels()
        .seat_tracks
        .iter()
        .filter(|s| rb.sweep.labels().seat_tracks.contains(s))
        .cloned()
        .collect()
}

/// Names of the mount and link forces (in their own axes) of both models,
/// in A's order.
fn common_forces(ra: &OrderRun, rb: &OrderRun) -> Vec<String> {
    let lb = rb.sweep.labels();
    connection_forces(&ra.sweep)
        .into_iter()
        .map(|(.., id)| id.name(ra.sweep.labels()))
        .filter(|name| ResponseId::parse(name, lb).is_ok())
        .collect()
}

fn table(args: &OrderArgs, ra: &OrderRun, rb: &OrderRun, b: &str) -> String {
    let mut out = String::new();
    outln!(
        out,
        "idle: order {} of {}, {} rpm, idle {} rpm; ratio = |{b}| / |A|",
        Num(args.order),
        super::idle::loads_text(args, &ra.sweep),
        args.rpm,
        Num(args.idle_rpm),
    );
    let (seats, forces) = (common_seats(ra, rb), common_forces(ra, rb));
    let (qa, qb) = (
        quantities(ra, &seats, &forces),
        quantities(rb, &seats, &forces),
    );
    let wr = qa.iter().map(|q| q.0.len()).max().unwrap_or(0).max(8);
    outln!(
        out,
        "  {:<wr$}  {:>14}  {:>11}  {:>11}  {:>7}  unit",
        "response",
        "at",
        "|A|",
        format!("|{b}|"),
        "ratio"
    );
    for ((name, over_a, idle_a), (_, over_b, idle_b)) in qa.iter().zip(&qb) {
        let unit = if name.starts_with("accel:") {
            "m/s^2"
        } else {
            "N"
        };
        outln!(
            out,
            "  {:<wr$}  {:>14}  {:>11}  {:>11}  {:>7}  {unit}",
            crate::error::printable(name),
            format!("{} rpm", Num(args.idle_rpm)),
            sig(*idle_a, 4),
            sig(*idle_b, 4),
            format!("{:.2}", ratio(*idle_a, *idle_b)),
        );
        let ((ia, ma), (ib, mb)) = (largest(over_a), largest(over_b));
        outln!(
            out,
            "  {:<wr$}  {:>14}  {:>11}  {:>11}  {:>7}  {unit} (A at {} rpm, {b} at {} rpm)",
            crate::error::printable(name),
            "max over rpm",
            sig(ma, 4),
            sig(mb, 4),
            format!("{:.2}", ratio(ma, mb)),
            Num(ra.sweep.rpm[ia]),
            Num(rb.sweep.rpm[ib]),
        );
    }
    out
}

/// The overlay against rpm: one panel per seat track, per mount or link
/// (its forces on the body in its own axes, one colour per axis) and one
/// for the resultant force, A solid and B dashed.
pub fn plot(
    a: &Loaded,
    b: &Loaded,
    b_letter: &str,
    args: &OrderArgs,
    (ra, rb): (&OrderRun, &OrderRun),
    file: &str,
    report: &mut crate::report::Report,
) -> Result<String> {
    let (seats, forces) = (common_seats(ra, rb), common_forces(ra, rb));
    let (qa, qb) = (
        quantities(ra, &seats, &forces),
        quantities(rb, &seats, &forces),
    );
    let (name_a, name_b) = (a.model.name(), b.model.name());
    let mut panels: Vec<Panel> = Vec::new();
    // The mount or link a force belongs to: its name up to the axis.
    let mut owner_of_last: Option<String> = None;
    for ((name, over_a, _), (_, over_b, _)) in qa.into_iter().zip(qb) {
        if name.starts_with("accel:") || name.starts_with('|') {
            let (title, y_label) = if name.starts_with("accel:") {
                (
                    format!("Seat-track vertical acceleration ({name})"),
                    "|acceleration| (m/s^2)",
                )
            } else {
                (
                    "Resultant force on the body, |F_R| (sum of the mount and link forces)"
                        .to_string(),
                    "|force| (N)",
                )
            };
            owner_of_last = None;
            panels.push(Panel {
                title,
                y_label: y_label.into(),
                y_from_zero: true,
                lines: plot::two_lines(
                    (format!("A: {name_a}"), over_a),
                    (format!("{b_letter}: {name_b}"), over_b),
                ),
            });
            continue;
        }
        let (owner, axis) = name.rsplit_once('.').unwrap_or((name.as_str(), ""));
        let owner = owner.trim_start_matches("force:").to_string();
        if owner_of_last.as_deref() != Some(owner.as_str()) {
            panels.push(Panel {
                title: format!("Force of {owner} on the body, in its own axes"),
                y_label: "|force| (N)".into(),
                y_from_zero: true,
                lines: Vec::new(),
            });
            owner_of_last = Some(owner.clone());
        }
        let panel = panels.last_mut().expect("pushed above");
        let color = panel.lines.len() / 2;
        panel.lines.push(Line {
            label: format!("A: {axis}"),
            y: over_a,
            color,
            dashed: false,
        });
        panel.lines.push(Line {
            label: format!("{b_letter}: {axis}"),
            y: over_b,
            color,
            dashed: true,
        });
    }
    let fig = Figure {
        title: format!(
            "{} (A) vs {} ({b_letter}): order {} of {} against engine speed",
            a.model.name(),
            b.model.name(),
            Num(args.order),
            ra.sweep.excitation
        ),
        x: &ra.sweep.rpm,
        columns: if panels.len() > 4 { 2 } else { 1 },
        panels,
    };
    let (legend, scale) = (plot::Legend::UpperRight, plot::YScale::LogWhereWide);
    report.figure(&fig, "Engine speed (rpm)", scale);
    plot::render_scaled(&fig, "Engine speed (rpm)", legend, scale).map_err(|message| {
        CliError::Plot {
            file: file.to_string(),
            message,
        }
    })
}

/// The idle block as JSON: per quantity (seat tracks, mount and link
/// forces, the resultant's magnitude) A's and the variant's value at the
/// idle speed and their largest over the rpm range, with the ratios; or why
/// it was not compared.
pub fn json(block: &IdleBlock, args: &OrderArgs) -> serde_json::Value {
    use crate::output::format::json_f64;
    use serde_json::json;
    let Some((ra, rb)) = &block.runs else {
        return json!({"compared": false, "why": block.text.trim()});
    };
    let (seats, forces) = (common_seats(ra, rb), common_forces(ra, rb));
    let (qa, qb) = (
        quantities(ra, &seats, &forces),
        quantities(rb, &seats, &forces),
    );
    json!({
        "compared": true,
        "order": args.order,
        "idle_rpm": args.idle_rpm,
        "excitation": ra.sweep.excitation,
        "quantities": qa.iter().zip(&qb).map(|((name, over_a, idle_a), (_, over_b, idle_b))| {
            let ((ia, ma), (ib, mb)) = (largest(over_a), largest(over_b));
            json!({
                "response": name,
                "unit": if name.starts_with("accel:") { "m/s^2" } else { "N" },
                "a_at_idle": json_f64(*idle_a),
                "b_at_idle": json_f64(*idle_b),
                "ratio_at_idle": json_f64(ratio(*idle_a, *idle_b)),
                "a_max": json_f64(ma),
                "a_max_rpm": ra.sweep.rpm[ia],
                "b_max": json_f64(mb),
                "b_max_rpm": rb.sweep.rpm[ib],
                "ratio_of_max": json_f64(ratio(ma, mb)),
            })
        }).collect::<Vec<_>>(),
    })
}
