//! `shake-cli idle MODEL`: an engine-order sweep. The excitation (a torque
//! or force on the powertrain, amplitude constant or from a table against
//! rpm) acts at `f = order rpm / 60`; the core's [`shake_core::OrderResponse`]
//! gives every response's complex amplitude against rpm. Prints the values
//! at the idle speed (seat tracks in m/s^2; each mount's force on the body
//! in its own axes u, v, w and each link's along itself, N; the resultant
//! force and moment on the body, N and N m) and the largest over the rpm
//! range; `--out` writes `order.csv` (the core's one table) and plots
//! against rpm.
//!
//! Everything is computed before the first file is written, so bad input
//! (exit 2) or a failing solve leaves no output behind.

use super::{load_model_at, uff_error, Loaded};
use crate::args::{
    AmplitudeKind, AmplitudeSpec, IdleArgs, OrderArgs, TableFormat, DEFAULT_TORQUE_N_M,
};
use crate::error::{CliError, Result};
use crate::output::csv;
use crate::output::format::{json_f64, sig, Num};
use crate::output::OutputDir;
use crate::plot::{self, Figure, Line, Panel};
use crate::report::{report_file, write_report_file, Report, Table, REPORT_FILE};
use num_complex::Complex64;
use serde_json::json;
use shake_core::exchange::{npz, uff58::Uff58};
use shake_core::{Amplitude, Load, LoadKind, OrderResponse, ResponseId};

/// File names of the result.
pub const ORDER_CSV: &str = "order.csv";
/// `order.csv`'s records as UFF 58 order functions (`--format uff58`).
pub const ORDER_UFF: &str = "order.uff";
/// `order.csv`'s table as NumPy arrays (`--format npz`).
pub const ORDER_NPZ: &str = "order.npz";
/// Seat-track acceleration against rpm.
pub const SEAT_PLOT: &str = "idle_seat_acceleration.svg";
/// Each mount's and link's force on the body against rpm.
pub const MOUNT_FORCE_PLOT: &str = "idle_mount_force.svg";
/// The resultant force on the body against rpm.
pub const RESULTANT_PLOT: &str = "idle_resultant_force.svg";

const AXES: [&str; 3] = ["x", "y", "z"];

/// An order analysis of one model: over the rpm grid and at the idle speed.
pub struct OrderRun {
    /// Over the rpm grid.
    pub sweep: OrderResponse,
    /// At the idle speed alone.
    pub idle: OrderResponse,
    /// Unit of the first excitation's amplitude: `N m` or `N`.
    pub amplitude_unit: &'static str,
}

/// The amplitude of `spec` (a table read from its file).
fn read_amplitude(spec: AmplitudeSpec, flag: &'static str) -> Result<Amplitude> {
    Ok(match spec {
        AmplitudeSpec::Constant(v) => Amplitude::Constant(v),
        AmplitudeSpec::Table(path) => {
            let t = crate::amplitude_table::read(&path, flag)?;
            Amplitude::Table {
                rpm: t.rpm,
                amplitude: t.amplitude,
            }
        }
    })
}

/// Runs the order analysis of `loaded` as `args` ask: the sweep and the idle
/// point, every excitation asked with its phase, a torque with the torque
/// amplitude and a force with the force amplitude (an amplitude given for
/// a kind no excitation asked has is bad input).
pub fn order_run(loaded: &Loaded, args: &OrderArgs) -> Result<OrderRun> {
    use shake_core::model::ExcitationKind;
    let model = &loaded.model;
    let core = |e| CliError::core(&loaded.source, e);
    let rpm = args.rpm.points();
    let go_on = |_: usize| std::ops::ControlFlow::Continue(());
    let asked: Vec<(Option<&str>, f64)> = if args.excitation.is_empty() {
        vec![(None, 0.0)]
    } else {
        args.excitation
            .iter()
            .map(|(name, phase)| (Some(name.as_str()), *phase))
            .collect()
    };
    let mut picked = Vec::with_capacity(asked.len());
    for (name, phase) in asked {
        let name = shake_core::default_excitation(model, name).map_err(|e| core(e.into()))?;
        // None: an engine, weighted by its own harmonics.
        let kind = match model.excitations().iter().find(|e| e.name == name) {
            Some(e) => match e.kind {
                ExcitationKind::Torque { .. } => Some(AmplitudeKind::Torque),
                ExcitationKind::Force { .. } => Some(AmplitudeKind::Force),
            },
            None if model.engine(&name).is_some() => None,
            // the unit crank torque of a model without excitations (any
            // other name is one of the model's: `default_excitation` checked it)
            None => Some(AmplitudeKind::Torque),
        };
        picked.push((name, kind, phase));
    }
    let first = picked[0].0.clone();
    for (kind, wanted) in [
        (
            AmplitudeKind::Torque,
            "a force: give its amplitude with --force N or --force-table FILE",
        ),
        (
            AmplitudeKind::Force,
            "a torque: give its amplitude with --torque N_M or --torque-table FILE",
        ),
    ] {
        if let Some((_, flag)) = args.amplitude.of(kind) {
            if !picked.iter().any(|p| p.1 == Some(kind)) {
                return Err(CliError::Input(if picked.len() == 1 {
                    format!("{flag}: excitation `{first}` is {wanted}")
                } else {
                    format!("{flag}: none of the excitations asked is a {}", kind.name())
                }));
            }
        }
    }
    let amplitude_of = |kind| -> Result<Option<Amplitude>> {
        args.amplitude
            .of(kind)
            .map(|(spec, flag)| read_amplitude(spec, flag))
            .transpose()
    };
    let (torque, force) = (
        amplitude_of(AmplitudeKind::Torque)?,
        amplitude_of(AmplitudeKind::Force)?,
    );
    let kinds: Vec<Option<AmplitudeKind>> = picked.iter().map(|p| p.1).collect();
    let mut loads = Vec::with_capacity(picked.len());
    for (name, kind, phase) in picked {
        let amplitude = match kind {
            None => Amplitude::Constant(1.0),
            Some(AmplitudeKind::Torque) => torque
                .clone()
                .unwrap_or(Amplitude::Constant(DEFAULT_TORQUE_N_M)),
            Some(AmplitudeKind::Force) => force.clone().ok_or_else(|| {
                CliError::Input(format!(
                    "excitation `{name}` is a force: give its amplitude with --force N or \
                     --force-table FILE"
                ))
            })?,
        };
        loads.push(Load {
            excitation: name,
            amplitude,
            phase_deg: phase,
        });
    }
    // The excitation frequencies against the elements' data (held tables,
    // mounts' data_range_hz), as a frequency sweep warns.
    let excitation_hz: Vec<f64> = rpm.iter().map(|r| args.order * r / 60.0).collect();
    for w in model.solver().outside_data(&excitation_hz) {
        crate::quiet::warn(&format!("warning: {}: {w}", loaded.source));
    }
    // The core names a load `loads[k]`: here it is an --excitation, and
    // its amplitude the option of its kind.
    let sweep = shake_core::order_response_of_loads(model, &rpm, args.order, &loads, &go_on)
        .map_err(|e| match e {
            shake_core::Error::Argument(a) if a.argument.starts_with("loads[") => {
                let k: Option<usize> = a.argument["loads[".len()..]
                    .split(']')
                    .next()
                    .and_then(|k| k.parse().ok());
                let flag = match k.and_then(|k| kinds.get(k)).copied().flatten() {
                    Some(kind) if a.argument.ends_with(".amplitude") => args
                        .amplitude
                        .of(kind)
                        .map_or("--excitation", |(_, flag)| flag),
                    _ => "--excitation",
                };
                CliError::Input(format!("{flag}: {}", a.message))
            }
            e => core(e),
        })?;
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

/// `|F_R|` of the resultant force on the body at each rpm, N (the core's).
pub fn resultant_magnitude(r: &OrderResponse) -> Vec<f64> {
    r.resultant_force_magnitude()
}

/// The forces of the mounts and links on the body in their own axes, as
/// `(connection, axis, id)`: per mount u, v, w, per link u (along itself).
pub fn connection_forces(r: &OrderResponse) -> Vec<(String, &'static str, ResponseId)> {
    let labels = r.labels();
    let mut v = Vec::new();
    for (mount, name) in labels.mounts.iter().enumerate() {
        for (axis, a) in ["u", "v", "w"].into_iter().enumerate() {
            v.push((name.clone(), a, ResponseId::MountForceLocal { mount, axis }));
        }
    }
    for (link, name) in labels.links.iter().enumerate() {
        v.push((name.clone(), "u", ResponseId::LinkForce { link, axis: 3 }));
    }
    v
}

/// `|value|` of `id` at each rpm.
pub fn magnitudes(r: &OrderResponse, id: ResponseId) -> Vec<f64> {
    r.response(id).iter().map(|c| c.norm()).collect()
}

/// ` (rpm range edge)` when the largest of the grid lies on its first or
/// last engine speed (the maximum may lie beyond the range), else nothing.
pub fn edge_note(i: usize, n: usize) -> &'static str {
    if i == 0 || i + 1 == n {
        " (rpm range edge)"
    } else {
        ""
    }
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
    args.format.check_out(args.out.is_some())?;
    let report_target = report_file(args.report.as_deref())?;
    let loaded = load_model_at(&args.model, &args.operating_point)?;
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
    let mut report = (dir.is_some() || report_target.is_some()).then(|| {
        let mut report = Report::new("idle", &[&loaded]);
        report.models(&[&loaded]);
        report.heading(&format!(
            "Order {} of {} against engine speed",
            Num(args.order.order),
            loads_text(&args.order, &run.sweep)
        ));
        report.table(&idle_report_table(&args.order, &run));
        report
    });
    let plots = match &mut report {
        Some(report) => plots(&loaded, &args.order, &run, report)?,
        None => Vec::new(),
    };
    if let (Some(target), Some(report)) = (&report_target, &report) {
        write_report_file(target, report)?;
        if !args.json {
            outln!(
                out,
                "wrote {}",
                crate::error::printable(&target.display().to_string())
            );
        }
    }
    if let Some(mut dir) = dir {
        let uff = if args.format.has(TableFormat::Uff58) {
            Some(
                Uff58::order_response(&run.sweep, loaded.model.name())
                    .map_err(|e| uff_error(&loaded.source, e))?,
            )
        } else {
            None
        };
        if args.format.has(TableFormat::Csv) {
            dir.write(ORDER_CSV, |w| csv::write_order(w, &run.sweep))?;
        }
        if let Some(records) = &uff {
            dir.write(ORDER_UFF, |w| records.write(w))?;
        }
        if args.format.has(TableFormat::Npz) {
            dir.write(ORDER_NPZ, |w| {
                npz::write_order_response(w, &run.sweep).map(drop)
            })?;
        }
        for (name, svg) in &plots {
            dir.write_bytes(name, svg.as_bytes())?;
        }
        if let Some(report) = &report {
            dir.write_bytes(REPORT_FILE, report.render().as_bytes())?;
        }
        let header = [
            loaded.model_line(),
            format!(
                "excitation: {}, order {}",
                loads_text(&args.order, &run.sweep),
                Num(args.order.order)
            ),
            rpm_line(&args.order),
        ];
        let wrote = dir.finish(&header)?;
        if !args.json {
            outln!(out, "{wrote}");
        }
    }
    Ok(out)
}

/// The engine speeds of a result's header: `rpm: 600:3000:10 rpm, 241
/// speeds; idle 750 rpm`.
pub fn rpm_line(args: &OrderArgs) -> String {
    format!(
        "rpm: {} rpm, {} speeds; idle {} rpm",
        args.rpm,
        args.rpm.len(),
        Num(args.idle_rpm)
    )
}

/// The excitations as given, for people: `` `crank_torque` (60 N m)``,
/// `` `engine` (N m from torque.csv) + `shaking` (250 N, 90 deg)``.
pub fn loads_text(args: &OrderArgs, r: &OrderResponse) -> String {
    r.loads
        .iter()
        .map(|l| {
            let unit = l.kind.unit();
            let amplitude = match l.kind {
                LoadKind::Engine => "its crank train and gas torque".to_string(),
                LoadKind::Force | LoadKind::Torque => {
                    let kind = if l.kind == LoadKind::Force {
                        AmplitudeKind::Force
                    } else {
                        AmplitudeKind::Torque
                    };
                    match args.amplitude.of(kind) {
                        None => format!("{} {unit}", Num(DEFAULT_TORQUE_N_M)),
                        Some((AmplitudeSpec::Constant(v), _)) => format!("{} {unit}", Num(v)),
                        Some((AmplitudeSpec::Table(p), _)) => format!(
                            "{unit} from {}",
                            crate::error::printable(&p.display().to_string())
                        ),
                    }
                }
            };
            let phase = if l.phase_deg == 0.0 {
                String::new()
            } else {
                format!(", {} deg", Num(l.phase_deg))
            };
            format!(
                "`{}` ({amplitude}{phase})",
                crate::error::printable(&l.excitation)
            )
        })
        .collect::<Vec<_>>()
        .join(" + ")
}

/// Each of `names` with its response `id(index)`.
fn named(names: &[String], id: fn(usize) -> ResponseId) -> Vec<(String, ResponseId)> {
    (names.iter().enumerate())
        .map(|(k, name)| (name.clone(), id(k)))
        .collect()
}

/// The seat tracks' responses, with their names.
fn seat_tracks(r: &OrderResponse) -> Vec<(String, ResponseId)> {
    named(&r.labels().seat_tracks, ResponseId::SeatTrack)
}

/// The microphones' responses (a body given by FRFs), with their names.
fn microphones(r: &OrderResponse) -> Vec<(String, ResponseId)> {
    named(&r.labels().microphones, ResponseId::SoundPressure)
}

/// The rows of the idle table and its JSON: `(name, id, unit)`, seat
/// tracks and microphones, then the mount and link forces in their own axes, then the
/// resultant force and moment (`None`: the resultant's magnitude `|F_R|`).
fn idle_rows(r: &OrderResponse) -> Vec<(String, Option<ResponseId>, &'static str)> {
    let labels = r.labels();
    let mut rows: Vec<(String, Option<ResponseId>, &'static str)> = seat_tracks(r)
        .into_iter()
        .map(|(name, id)| (format!("accel:seat.{name}"), Some(id), "m/s^2"))
        .collect();
    for (name, id) in microphones(r) {
        rows.push((format!("pressure:mic.{name}"), Some(id), "Pa"));
    }
    for (_, _, id) in connection_forces(r) {
        rows.push((id.name(labels), Some(id), "N"));
    }
    if labels.has_connections() {
        for k in 0..3 {
            let id = ResponseId::ResultantForce(k);
            rows.push((id.name(labels), Some(id), "N"));
        }
        rows.push(("|force:body.resultant|".to_string(), None, "N"));
        for k in 0..3 {
            let id = ResponseId::ResultantMoment(k);
            rows.push((id.name(labels), Some(id), "N m"));
        }
    }
    rows
}

fn table(loaded: &Loaded, args: &OrderArgs, run: &OrderRun) -> String {
    let (r, idle) = (&run.sweep, &run.idle);
    let mut out = String::new();
    loaded.write_operating_point(&mut out);
    outln!(
        out,
        "{}: order {} of {}, {} rpm ({} speeds, {}..{} Hz)",
        loaded.model.name(),
        Num(args.order),
        loads_text(args, r),
        args.rpm,
        args.rpm.len(),
        sig(r.frequency_hz[0], 4),
        sig(r.frequency_hz[r.frequency_hz.len() - 1], 4),
    );
    let rows = idle_values(run);
    let wr = rows
        .iter()
        .map(|v| crate::error::printable(&v.name).chars().count())
        .max()
        .unwrap_or(0)
        .max(28);
    outln!(
        out,
        "  {:<wr$}  {:>11}  {:>9}  {:>16}  unit",
        "response",
        "idle |amp|",
        "phase_deg",
        "max |amp| at rpm"
    );
    for v in &rows {
        outln!(
            out,
            "  {:<wr$}  {:>11}  {:>9}  {:>16}  {}{}",
            crate::error::printable(&v.name),
            sig(v.at_idle, 4),
            v.phase,
            format!("{} @ {}", sig(v.max, 4), Num(r.rpm[v.max_at])),
            v.unit,
            edge_note(v.max_at, r.rpm.len()),
        );
    }
    outln!(
        out,
        "  idle: {} rpm ({} Hz)\n  \
         force:mount.<m>.u|v|w: the force of mount m on the body in its own axes, \
         force:link.<l>.u a link's along itself: the per-mount measure, for the mount and its bracket\n  \
         force:body.resultant: their sum, |F_R| = sqrt(|Fx|^2 + |Fy|^2 + |Fz|^2), and \
         moment:body.resultant their moment about the body's centre of gravity: the body's \
         rigid-body load",
        Num(args.idle_rpm),
        sig(idle.frequency_hz[0], 4)
    );
    out
}

/// One response at the idle speed and at its largest over the rpm range.
struct IdleValue {
    name: String,
    unit: &'static str,
    at_idle: f64,
    /// Degrees, one decimal; empty for |F_R|, which has no phase.
    phase: String,
    max: f64,
    /// The rpm index of `max`.
    max_at: usize,
}

/// The idle table's values: every row of [`idle_rows`].
fn idle_values(run: &OrderRun) -> Vec<IdleValue> {
    let (r, idle) = (&run.sweep, &run.idle);
    idle_rows(r)
        .into_iter()
        .map(|(name, id, unit)| {
            let (at_idle, phase, over) = match id {
                Some(id) => {
                    let z = idle.value(id, 0);
                    (
                        z.norm(),
                        format!("{:.1}", shake_core::phase_deg(z)),
                        magnitudes(r, id),
                    )
                }
                None => (
                    resultant_magnitude(idle)[0],
                    String::new(),
                    resultant_magnitude(r),
                ),
            };
            let (max_at, max) = largest(&over);
            IdleValue {
                name,
                unit,
                at_idle,
                phase,
                max,
                max_at,
            }
        })
        .collect()
}

/// The idle table for the report.
fn idle_report_table(args: &OrderArgs, run: &OrderRun) -> Table {
    let r = &run.sweep;
    Table {
        caption: format!(
            "At the idle speed {} rpm ({} Hz) and the largest over {} rpm",
            Num(args.idle_rpm),
            sig(run.idle.frequency_hz[0], 4),
            args.rpm
        ),
        header: [
            "response",
            "idle |amplitude|",
            "phase (deg)",
            "largest |amplitude|",
            "at rpm",
            "unit",
        ]
        .map(String::from)
        .to_vec(),
        rows: idle_values(run)
            .into_iter()
            .map(|v| {
                vec![
                    v.name,
                    sig(v.at_idle, 4),
                    v.phase,
                    sig(v.max, 4),
                    format!(
                        "{}{}",
                        Num(r.rpm[v.max_at]),
                        edge_note(v.max_at, r.rpm.len())
                    ),
                    v.unit.to_string(),
                ]
            })
            .collect(),
    }
}

fn magnitude_phase(z: Complex64) -> serde_json::Value {
    json!({"magnitude": json_f64(z.norm()), "phase_deg": json_f64(shake_core::phase_deg(z))})
}

/// `{"magnitude", "rpm"}` of the largest of `over`, with `at_range_edge`.
fn json_max(r: &OrderResponse, over: &[f64]) -> serde_json::Value {
    let (i, max) = largest(over);
    json!({
        "magnitude": json_f64(max),
        "rpm": r.rpm[i],
        "at_range_edge": !edge_note(i, r.rpm.len()).is_empty(),
    })
}

fn json_summary(loaded: &Loaded, args: &OrderArgs, run: &OrderRun) -> serde_json::Value {
    use serde_json::Map;
    let (r, idle) = (&run.sweep, &run.idle);
    let mut seat_idle = Map::new();
    let mut seat_max = Map::new();
    for (name, id) in seat_tracks(r) {
        seat_idle.insert(name.clone(), magnitude_phase(idle.value(id, 0)));
        seat_max.insert(name, json_max(r, &magnitudes(r, id)));
    }
    let (mut mic_idle, mut mic_max) = (Map::new(), Map::new());
    for (name, id) in microphones(r) {
        mic_idle.insert(name.clone(), magnitude_phase(idle.value(id, 0)));
        mic_max.insert(name, json_max(r, &magnitudes(r, id)));
    }
    // Per mount (and link) then per axis: {name: {"u": ..., "v": ...}}.
    let (mut mounts_idle, mut mounts_max) = (Map::new(), Map::new());
    let (mut links_idle, mut links_max) = (Map::new(), Map::new());
    for (name, axis, id) in connection_forces(r) {
        let (to_idle, to_max) = match id {
            ResponseId::LinkForce { .. } => (&mut links_idle, &mut links_max),
            _ => (&mut mounts_idle, &mut mounts_max),
        };
        let entry = |m: &mut Map<String, serde_json::Value>, v| {
            if let serde_json::Value::Object(axes) =
                m.entry(name.clone()).or_insert_with(|| json!({}))
            {
                axes.insert(axis.to_string(), v);
            }
        };
        entry(to_idle, magnitude_phase(idle.value(id, 0)));
        entry(to_max, json_max(r, &magnitudes(r, id)));
    }
    let labels = r.labels();
    let mut force_idle = Map::new();
    let mut moment_idle = Map::new();
    let mut moment_max = Map::new();
    if labels.has_connections() {
        for (k, axis) in AXES.iter().enumerate() {
            let (f, m) = (
                ResponseId::ResultantForce(k),
                ResponseId::ResultantMoment(k),
            );
            force_idle.insert((*axis).into(), magnitude_phase(idle.value(f, 0)));
            moment_idle.insert((*axis).into(), magnitude_phase(idle.value(m, 0)));
            moment_max.insert((*axis).into(), json_max(r, &magnitudes(r, m)));
        }
    }
    force_idle.insert("magnitude".into(), json_f64(resultant_magnitude(idle)[0]));
    json!({
        "model": loaded.model.name(),
        "operating_point": loaded.operating_point,
        "excitation": r.excitation,
        "excitation_unit": run.amplitude_unit,
        "loads": r.loads.iter().map(|l| json!({
            "excitation": l.excitation,
            "unit": l.kind.unit(),
            "phase_deg": l.phase_deg,
            "amplitude_at_idle": idle.loads.iter().find(|m| m.excitation == l.excitation).map(|m| m.amplitude[0]),
        })).collect::<Vec<_>>(),
        "order": args.order,
        "rpm": {"start": args.rpm.start, "stop": args.rpm.stop, "step": args.rpm.step, "points": args.rpm.len()},
        "idle": {
            "rpm": args.idle_rpm,
            "frequency_hz": idle.frequency_hz[0],
            "amplitude": idle.amplitude[0],
            "seat_track_acceleration_m_s2": seat_idle,
            "sound_pressure_pa": mic_idle,
            "mount_force_n": mounts_idle,
            "link_force_n": links_idle,
            "resultant_force_n": force_idle,
            "resultant_moment_n_m": moment_idle,
        },
        "max": {
            "seat_track_acceleration_m_s2": seat_max,
            "sound_pressure_pa": mic_max,
            "mount_force_n": mounts_max,
            "link_force_n": links_max,
            "resultant_force_n": json_max(r, &resultant_magnitude(r)),
            "resultant_moment_n_m": moment_max,
        },
    })
}

/// Renders a plot against rpm, a log axis where a panel spans more than a
/// decade (forces typically do, over the rpm range).
fn render(file: &str, fig: &Figure<'_>, report: &mut Report) -> Result<String> {
    let (legend, scale) = (plot::Legend::UpperRight, plot::YScale::LogWhereWide);
    report.figure(fig, "Engine speed (rpm)", scale);
    plot::render_scaled(fig, "Engine speed (rpm)", legend, scale).map_err(|message| {
        CliError::Plot {
            file: file.to_string(),
            message,
        }
    })
}

/// The plots against rpm: (file name, SVG text).
fn plots(
    loaded: &Loaded,
    args: &OrderArgs,
    run: &OrderRun,
    report: &mut Report,
) -> Result<Vec<(String, String)>> {
    let r = &run.sweep;
    let name = loaded.model.name();
    let what = format!("order {} of {}", Num(args.order), loads_text(args, r));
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
    let labels = r.labels();
    let forces = connection_forces(r);
    let mut owners: Vec<String> = Vec::new();
    for (name, ..) in &forces {
        if !owners.contains(name) {
            owners.push(name.clone());
        }
    }
    let mount_fig = Figure {
        title: format!("{name}: mount and link forces on the body, {what}"),
        x: &r.rpm,
        panels: owners
            .iter()
            .map(|owner| Panel {
                title: format!("{} (force on the body in its own axes)", owner),
                y_label: "|force| (N)".into(),
                y_from_zero: true,
                lines: forces
                    .iter()
                    .filter(|(n, ..)| n == owner)
                    .enumerate()
                    .map(|(k, (_, _, id))| Line {
                        label: id.name(labels),
                        y: magnitudes(r, *id),
                        color: k,
                        dashed: false,
                    })
                    .collect(),
            })
            .collect(),
        columns: 1,
    };
    let f = r.resultant_force();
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
        label: "|F_R|".into(),
        y: resultant_magnitude(r),
        color: 7,
        dashed: false,
    });
    let force_fig = Figure {
        title: format!("{name}: resultant force on the body, {what}"),
        x: &r.rpm,
        panels: vec![Panel {
            title: "Sum of the mount and link forces on the body (VCS x, y, z)".into(),
            y_label: "|force| (N)".into(),
            y_from_zero: true,
            lines,
        }],
        columns: 1,
    };
    let mut plots = vec![(SEAT_PLOT.to_string(), render(SEAT_PLOT, &seat_fig, report)?)];
    if !mount_fig.panels.is_empty() {
        plots.push((
            MOUNT_FORCE_PLOT.to_string(),
            render(MOUNT_FORCE_PLOT, &mount_fig, report)?,
        ));
        plots.push((
            RESULTANT_PLOT.to_string(),
            render(RESULTANT_PLOT, &force_fig, report)?,
        ));
    }
    Ok(plots)
}
