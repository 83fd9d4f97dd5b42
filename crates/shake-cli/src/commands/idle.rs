//! `shake-cli idle MODEL`: an engine-order sweep. The excitation (a torque
//! or force on the powertrain, amplitude constant or from a table against
//! rpm) acts at `f = order rpm / 60`; the core's [`shake_core::OrderResponse`]
//! gives every response's complex amplitude against rpm. Prints the values
//! at the idle speed (seat tracks in m/s^2, the force transmitted to the
//! body in N) and the largest over the rpm range; `--out` writes
//! `order.csv` (the core's one table) and plots against rpm.
//!
//! Everything is computed before the first file is written, so bad input
//! (exit 2) or a failing solve leaves no output behind.

use super::{load_model, Loaded};
use crate::args::{AmplitudeKind, AmplitudeSpec, IdleArgs, OrderArgs, DEFAULT_TORQUE_N_M};
use crate::error::{CliError, Result};
use crate::output::csv;
use crate::output::format::{json_f64, sig, Num};
use crate::output::OutputDir;
use crate::plot::{self, Figure, Line, Panel};
use num_complex::Complex64;
use serde_json::json;
use shake_core::{Amplitude, InputKind, OrderResponse, ResponseId};

/// File names of the result.
pub const ORDER_CSV: &str = "order.csv";
/// Seat-track acceleration against rpm.
pub const SEAT_PLOT: &str = "idle_seat_acceleration.svg";
/// Transmitted force against rpm.
pub const FORCE_PLOT: &str = "idle_transmitted_force.svg";

const AXES: [&str; 3] = ["x", "y", "z"];

/// An order analysis of one model: over the rpm grid and at the idle speed.
pub struct OrderRun {
    /// Over the rpm grid.
    pub sweep: OrderResponse,
    /// At the idle speed alone.
    pub idle: OrderResponse,
    /// Unit of the excitation's amplitude: `N m` or `N`.
    pub amplitude_unit: &'static str,
}

/// The amplitude the options ask for (a table read from its file).
fn amplitude(args: &OrderArgs) -> Result<(Amplitude, Option<(AmplitudeKind, &'static str)>)> {
    Ok(match args.amplitude.given() {
        None => (Amplitude::Constant(DEFAULT_TORQUE_N_M), None),
        Some((kind, spec, flag)) => {
            let a = match spec {
                AmplitudeSpec::Constant(v) => Amplitude::Constant(v),
                AmplitudeSpec::Table(path) => {
                    let t = crate::amplitude_table::read(&path, flag)?;
                    Amplitude::Table {
                        rpm: t.rpm,
                        amplitude: t.amplitude,
                    }
                }
            };
            (a, Some((kind, flag)))
        }
    })
}

/// Runs the order analysis of `loaded` as `args` ask: the sweep and the idle
/// point, with the amplitude checked against the excitation's kind.
pub fn order_run(loaded: &Loaded, args: &OrderArgs) -> Result<OrderRun> {
    let (amp, given) = amplitude(args)?;
    let excitation = args.excitation.as_deref();
    let core = |e| CliError::core(&loaded.source, e);
    let sweep = loaded
        .model
        .order_response(&args.rpm.points(), args.order, &amp, excitation)
        .map_err(core)?;
    let torque = sweep.excitation_kind == InputKind::Torque;
    match (torque, given) {
        (true, Some((AmplitudeKind::Force, flag))) => {
            return Err(CliError::Input(format!(
                "{flag}: excitation `{}` is a torque: give its amplitude with --torque N_M or \
                 --torque-table FILE",
                sweep.excitation
            )))
        }
        (false, Some((AmplitudeKind::Torque, flag))) => {
            return Err(CliError::Input(format!(
                "{flag}: excitation `{}` is a force: give its amplitude with --force N or \
                 --force-table FILE",
                sweep.excitation
            )))
        }
        (false, None) => {
            return Err(CliError::Input(format!(
            "excitation `{}` is a force: give its amplitude with --force N or --force-table FILE",
            sweep.excitation
        )))
        }
        _ => {}
    }
    let idle = sweep.value_at_rpm(args.idle_rpm).map_err(|e| match e {
        shake_core::Error::Argument(a) => CliError::Input(format!("--idle-rpm: {a}")),
        e => core(e),
    })?;
    Ok(OrderRun {
        amplitude_unit: sweep.excitation_kind.unit(),
        sweep,
        idle,
    })
}

/// `|F_t|` of the transmitted force at each rpm, N (the core's).
pub fn transmitted_magnitude(r: &OrderResponse) -> Vec<f64> {
    r.transmitted_force_magnitude()
}

/// `(index, value)` of the largest of `v` (the first of equals).
pub fn largest(v: &[f64]) -> (usize, f64) {
    v.iter()
        .copied()
        .enumerate()
        .fold((0, f64::NEG_INFINITY), |best, (i, x)| {
            if x > best.1 {
                (i, x)
            } else {
                best
            }
        })
}

/// Runs `shake-cli idle`.
pub fn idle(args: &IdleArgs) -> Result<String> {
    let loaded = load_model(&args.model)?;
    // Locked and checked before the work, so a run that cannot write fails at once.
    let dir = match &args.out {
        Some(dir) => Some(OutputDir::create(
            dir,
            "idle",
            &[&loaded.inputs[..], &args.order.input_files()].concat(),
        )?),
        None => None,
    };
    let run = order_run(&loaded, &args.order)?;
    let mut out = if args.json {
        format!("{}\n", json_summary(&loaded, &args.order, &run))
    } else {
        table(&loaded, &args.order, &run)
    };
    if let Some(mut dir) = dir {
        let plots = plots(&loaded, &args.order, &run)?;
        dir.write(ORDER_CSV, |w| csv::write_order(w, &run.sweep))?;
        for (name, svg) in &plots {
            dir.write_bytes(name, svg.as_bytes())?;
        }
        let header = [
            format!("model: {} ({})", loaded.model.name(), loaded.source),
            format!(
                "excitation: {} ({}), order {}",
                run.sweep.excitation,
                amplitude_text(&args.order, run.amplitude_unit),
                Num(args.order.order)
            ),
            format!(
                "rpm: {} rpm, {} speeds; idle {} rpm",
                args.order.rpm,
                args.order.rpm.len(),
                Num(args.order.idle_rpm)
            ),
        ];
        let wrote = dir.finish(&header)?;
        if !args.json {
            outln!(out, "{wrote}");
        }
    }
    Ok(out)
}

/// The amplitude as given, for people: `60 N m`, `table torque.csv (N m)`.
pub fn amplitude_text(args: &OrderArgs, unit: &str) -> String {
    match args.amplitude.given() {
        None => format!("{} {unit}", Num(DEFAULT_TORQUE_N_M)),
        Some((_, AmplitudeSpec::Constant(v), _)) => format!("{} {unit}", Num(v)),
        Some((_, AmplitudeSpec::Table(p), _)) => {
            format!(
                "{unit} from {}",
                crate::error::printable(&p.display().to_string())
            )
        }
    }
}

/// The seat tracks' responses, with their names.
fn seat_tracks(r: &OrderResponse) -> Vec<(String, ResponseId)> {
    r.labels()
        .seat_tracks
        .iter()
        .enumerate()
        .map(|(s, name)| (name.clone(), ResponseId::SeatTrack(s)))
        .collect()
}

fn table(loaded: &Loaded, args: &OrderArgs, run: &OrderRun) -> String {
    let (r, idle) = (&run.sweep, &run.idle);
    let mut out = String::new();
    outln!(
        out,
        "{}: order {} of `{}` ({}), {} rpm ({} speeds, {}..{} Hz)",
        loaded.model.name(),
        Num(args.order),
        crate::error::printable(&r.excitation),
        amplitude_text(args, run.amplitude_unit),
        args.rpm,
        args.rpm.len(),
        sig(r.frequency_hz[0], 4),
        sig(r.frequency_hz[r.frequency_hz.len() - 1], 4),
    );
    outln!(
        out,
        "  {:<28}  {:>11}  {:>9}  {:>16}  unit",
        "response",
        "idle |amp|",
        "phase_deg",
        "max |amp| at rpm"
    );
    let row = |out: &mut String, name: &str, at_idle: Complex64, over: &[f64], unit: &str| {
        let (i, max) = largest(over);
        outln!(
            out,
            "  {:<28}  {:>11}  {:>9}  {:>16}  {unit}",
            crate::error::printable(name),
            sig(at_idle.norm(), 4),
            format!("{:.1}", shake_core::phase_deg(at_idle)),
            format!("{} @ {}", sig(max, 4), Num(r.rpm[i])),
        );
    };
    for (name, id) in seat_tracks(r) {
        let over: Vec<f64> = r.response(id).iter().map(|c| c.norm()).collect();
        let at_idle = idle.response(id)[0];
        row(
            &mut out,
            &format!("accel:seat.{name}"),
            at_idle,
            &over,
            "m/s^2",
        );
    }
    let (f, fi) = (r.transmitted_force(), idle.transmitted_force());
    for (k, axis) in AXES.iter().enumerate() {
        let over: Vec<f64> = f.column(k).iter().map(|c| c.norm()).collect();
        row(
            &mut out,
            &format!("transmitted force {axis}"),
            fi[[0, k]],
            &over,
            "N",
        );
    }
    let (i, max) = largest(&transmitted_magnitude(r));
    outln!(
        out,
        "  {:<28}  {:>11}  {:>9}  {:>16}  N",
        "transmitted force |F|",
        sig(transmitted_magnitude(idle)[0], 4),
        "",
        format!("{} @ {}", sig(max, 4), Num(r.rpm[i])),
    );
    outln!(
        out,
        "  idle: {} rpm ({} Hz); |F| = sqrt(|Fx|^2 + |Fy|^2 + |Fz|^2), the sum of the mount and link forces on the body",
        Num(args.idle_rpm),
        sig(idle.frequency_hz[0], 4)
    );
    out
}

fn magnitude_phase(z: Complex64) -> serde_json::Value {
    json!({"magnitude": json_f64(z.norm()), "phase_deg": json_f64(shake_core::phase_deg(z))})
}

fn json_summary(loaded: &Loaded, args: &OrderArgs, run: &OrderRun) -> serde_json::Value {
    let (r, idle) = (&run.sweep, &run.idle);
    let mut seat_idle = serde_json::Map::new();
    let mut seat_max = serde_json::Map::new();
    for (name, id) in seat_tracks(r) {
        seat_idle.insert(name.clone(), magnitude_phase(idle.response(id)[0]));
        let over: Vec<f64> = r.response(id).iter().map(|c| c.norm()).collect();
        let (i, max) = largest(&over);
        seat_max.insert(name, json!({"magnitude": json_f64(max), "rpm": r.rpm[i]}));
    }
    let fi = idle.transmitted_force();
    let mut force_idle = serde_json::Map::new();
    for (k, axis) in AXES.iter().enumerate() {
        force_idle.insert((*axis).into(), magnitude_phase(fi[[0, k]]));
    }
    force_idle.insert("magnitude".into(), json_f64(transmitted_magnitude(idle)[0]));
    let (i, max) = largest(&transmitted_magnitude(r));
    json!({
        "model": loaded.model.name(),
        "excitation": r.excitation,
        "excitation_unit": run.amplitude_unit,
        "order": args.order,
        "rpm": {"start": args.rpm.start, "stop": args.rpm.stop, "step": args.rpm.step, "points": args.rpm.len()},
        "idle": {
            "rpm": args.idle_rpm,
            "frequency_hz": idle.frequency_hz[0],
            "amplitude": idle.amplitude[0],
            "seat_track_acceleration_m_s2": seat_idle,
            "transmitted_force_n": force_idle,
        },
        "max": {
            "seat_track_acceleration_m_s2": seat_max,
            "transmitted_force_n": {"magnitude": max, "rpm": r.rpm[i]},
        },
    })
}

fn render(file: &str, fig: &Figure<'_>) -> Result<String> {
    plot::render_over(fig, "Engine speed (rpm)", plot::Legend::UpperRight).map_err(|message| {
        CliError::Plot {
            file: file.to_string(),
            message,
        }
    })
}

/// The plots against rpm: (file name, SVG text).
fn plots(loaded: &Loaded, args: &OrderArgs, run: &OrderRun) -> Result<Vec<(String, String)>> {
    let r = &run.sweep;
    let name = loaded.model.name();
    let what = format!(
        "order {} of {} ({})",
        Num(args.order),
        r.excitation,
        amplitude_text(args, run.amplitude_unit)
    );
    let seats = seat_tracks(r);
    let seat_fig = Figure {
        title: format!("{name}: seat-track vertical acceleration, {what}"),
        x: &r.rpm,
        panels: vec![Panel {
            title: format!(
                "Seat-track vertical acceleration amplitude: {}",
                seats
                    .iter()
                    .map(|(seat, _)| format!("accel:seat.{seat}"))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
            y_label: "|acceleration| (m/s^2)".into(),
            y_from_zero: true,
            lines: seats
                .iter()
                .enumerate()
                .map(|(j, (seat, id))| Line {
                    label: format!("accel:seat.{seat}"),
                    y: r.response(*id).iter().map(|c| c.norm()).collect(),
                    color: j,
                    dashed: false,
                })
                .collect(),
        }],
        columns: 1,
    };
    let f = r.transmitted_force();
    let mut lines: Vec<Line> = AXES
        .iter()
        .enumerate()
        .map(|(k, axis)| Line {
            label: format!("|F{axis}|"),
            y: f.column(k).iter().map(|c| c.norm()).collect(),
            color: k,
            dashed: true,
        })
        .collect();
    lines.push(Line {
        label: "|F|".into(),
        y: transmitted_magnitude(r),
        color: 7,
        dashed: false,
    });
    let force_fig = Figure {
        title: format!("{name}: force transmitted to the body, {what}"),
        x: &r.rpm,
        panels: vec![Panel {
            title: "Sum of the mount forces on the body (VCS x, y, z)".into(),
            y_label: "|force| (N)".into(),
            y_from_zero: true,
            lines,
        }],
        columns: 1,
    };
    Ok(vec![
        (SEAT_PLOT.to_string(), render(SEAT_PLOT, &seat_fig)?),
        (FORCE_PLOT.to_string(), render(FORCE_PLOT, &force_fig)?),
    ])
}
