//! `shake-cli paths MODEL --receiver NAME`: the transfer paths of an
//! engine-order response through a body given by its FRFs
//! ([`shake_core::analysis::paths::order_paths`]): per mount or link and VCS
//! direction, its part of the receiver's acceleration, ranked at the idle
//! speed, with the coupled and blocked interface forces. The body's FRFs
//! are read once, at the sweep's and the idle speed's frequencies.

use super::idle::{loads_text, order_run, rpm_line};
use super::load_model_at;
use crate::args::PathsArgs;
use crate::error::{printable, CliError, Result};
use crate::output::format::{field, json_f64, sig, Num};
use crate::output::OutputDir;
use crate::plot::{self, Figure, Line, Panel};
use num_complex::Complex64;
use serde_json::json;
use shake_core::analysis::paths::{order_paths_with, share_percent, OrderPaths};
use shake_core::substructure::read_body;
use std::fmt::Write as _;

/// Header of `paths.csv`.
pub const PATHS_HEADER: &str =
    "rpm,frequency_hz,receiver,path,direction,real,imag,magnitude,phase_deg,unit";
/// Header of `interface_forces.csv`.
pub const FORCES_HEADER: &str = "rpm,frequency_hz,connector,direction,coupled_real,coupled_imag,\
coupled_magnitude,blocked_real,blocked_imag,blocked_magnitude,unit";
/// Paths drawn in paths.svg beside the total.
const PLOTTED: usize = 6;

/// Runs `shake-cli paths`.
pub fn paths(args: &PathsArgs) -> Result<String> {
    let loaded = load_model_at(&args.model, &args.operating_point)?;
    let model = &loaded.model;
    let core = |e| CliError::core(&loaded.source, e);
    let Some(spec) = model.frf_body() else {
        return Err(CliError::Input(format!(
            "{}: the model's body is not given by FRFs: add body.frf, body.interface and \
             body.receivers (docs/substructuring.md)",
            loaded.source
        )));
    };
    // Receivers and microphones alike.
    let names: Vec<&str> = (spec.receivers.iter().chain(&spec.microphones))
        .map(|r| r.0.as_str())
        .collect();
    let receiver = match &args.receiver {
        Some(r) => r.clone(),
        None if names.len() == 1 => names[0].to_string(),
        None => {
            return Err(CliError::Input(format!(
                "--receiver: the body has several receivers, name one of: {}",
                names.join(", ")
            )));
        }
    };
    // Checked before any work.
    if !names.contains(&receiver.as_str()) {
        return Err(CliError::Input(format!(
            "--receiver: unknown receiver `{}`; the body's receivers: {}",
            printable(&receiver),
            names.join(", ")
        )));
    }
    let what_if = what_if_model(&loaded, &args.what_if)?;
    let dir = match &args.out {
        Some(dir) => Some(OutputDir::create(
            dir,
            "paths",
            &[&loaded.inputs[..], &args.order.input_files()].concat(),
        )?),
        None => None,
    };
    let run = order_run(&loaded, &args.order)?;
    let sweep_body = read_body(model, Some(&run.sweep.frequency_hz), false).map_err(core)?;
    let receiver_error = |e: shake_core::Error| match e {
        shake_core::Error::Argument(a) if a.argument == "receiver" => {
            CliError::Input(format!("--receiver: {}", a.message))
        }
        e => core(e),
    };
    let sweep =
        order_paths_with(model, &sweep_body, &run.sweep, &receiver).map_err(receiver_error)?;
    let idle_body = read_body(model, Some(&run.idle.frequency_hz), false).map_err(core)?;
    let idle = order_paths_with(model, &idle_body, &run.idle, &receiver).map_err(receiver_error)?;
    let ranked = idle.ranked_at(0);
    // The variant, recoupled to the FRFs already read.
    let variant = match what_if {
        Some((variant, described)) => {
            let run = order_run(&variant, &args.order)?;
            let recouple = |body, order| {
                order_paths_with(&variant.model, body, order, &receiver).map_err(core)
            };
            Some((
                described,
                recouple(&sweep_body, &run.sweep)?,
                recouple(&idle_body, &run.idle)?,
            ))
        }
        None => None,
    };
    let what = format!(
        "order {} of {}",
        Num(args.order.order),
        loads_text(&args.order, &run.sweep)
    );
    let body_line = format!(
        "body from FRFs: {}",
        printable(&spec.file.display().to_string())
    );
    let mut out = if args.json {
        let mut v = json_summary(&idle, &ranked, &what);
        if let Some((described, _, idle_b)) = &variant {
            v["what_if"] =
                json!({"change": described, "paths": json_summary(idle_b, &ranked, &what)});
        }
        format!("{v}\n")
    } else {
        let mut s = table(&loaded.model_line(), &body_line, &what, &idle, &ranked);
        if let Some((described, _, idle_b)) = &variant {
            let (a, b) = (idle.total[0].norm(), idle_b.total[0].norm());
            outln!(
                s,
                "what if {described} (recoupled to the same FRFs): |{}| = {} {} ({:+.1} %)",
                symbol(&idle),
                sig(b, 4),
                idle.unit,
                100.0 * (b - a) / a
            );
            s.push_str(&path_rows(idle_b, &ranked));
        }
        s
    };
    if let Some(mut dir) = dir {
        dir.write_bytes("paths.csv", paths_csv(&sweep, &ranked).as_bytes())?;
        dir.write_bytes("interface_forces.csv", forces_csv(&sweep).as_bytes())?;
        let variant_total = variant.as_ref().map(|(d, p, _)| (d.as_str(), &p.total[..]));
        let svg = plot_paths(
            model.name(),
            &what,
            &sweep,
            (&ranked, idle.rpm[0]),
            variant_total,
        )?;
        dir.write_bytes("paths.svg", svg.as_bytes())?;
        if let Some((_, sweep_b, _)) = &variant {
            dir.write_bytes("paths_what_if.csv", paths_csv(sweep_b, &ranked).as_bytes())?;
        }
        let header = [
            loaded.model_line(),
            body_line,
            format!("receiver `{}`: {what}", printable(&receiver)),
            match &variant {
                Some((described, _, _)) => format!("what if: {described}"),
                None => "what if: none".into(),
            },
            rpm_line(&args.order),
        ];
        let wrote = dir.finish(&header)?;
        if !args.json {
            outln!(out, "{wrote}");
        }
    }
    Ok(out)
}

/// The paths at idle, ranked: magnitude, phase and share of the total.
fn table(
    model_line: &str,
    body_line: &str,
    what: &str,
    p: &OrderPaths,
    ranked: &[usize],
) -> String {
    let mut s = String::new();
    let total = p.total[0];
    outln!(s, "{model_line}");
    outln!(s, "{body_line}");
    outln!(
        s,
        "receiver `{}` at {} rpm ({} Hz), {what}: |{}| = {} {}",
        printable(&p.receiver),
        Num(p.rpm[0]),
        sig(p.frequency_hz[0], 4),
        symbol(p),
        sig(total.norm(), 4),
        p.unit
    );
    s.push_str(&path_rows(p, ranked));
    s
}

/// The symbol of the receiver's response in the table: `a` (an
/// acceleration) or `p` (a microphone's sound pressure).
fn symbol(p: &OrderPaths) -> &'static str {
    if p.unit == "Pa" {
        "p"
    } else {
        "a"
    }
}

/// What the receiver's response is, in a plot's words.
fn quantity(p: &OrderPaths) -> &'static str {
    if p.unit == "Pa" {
        "sound pressure"
    } else {
        "acceleration"
    }
}

/// The table's header and rows at idle, in `ranked` order.
fn path_rows(p: &OrderPaths, ranked: &[usize]) -> String {
    let mut s = String::new();
    let total = p.total[0];
    let width = p
        .paths
        .iter()
        .map(|(c, _)| printable(c).chars().count() + 2)
        .max()
        .unwrap_or(0)
        .max(12);
    outln!(
        s,
        "  {:<width$}  {:>12}  {:>9}  {:>8}  {:>12}  {:>12}",
        "path",
        format!("|{}| {}", symbol(p), p.unit),
        "phase_deg",
        "share",
        "|F| N",
        "blocked |F| N"
    );
    for &k in ranked {
        let (c, d) = &p.paths[k];
        let a = p.contribution[[0, k]];
        outln!(
            s,
            "  {:<width$}  {:>12}  {:>9.1}  {:>7.1}%  {:>12}  {:>12}",
            format!("{} {d}", printable(c)),
            sig(a.norm(), 4),
            shake_core::phase_deg(a),
            share_percent(a, total),
            sig(p.interface_force[[0, k]].norm(), 4),
            sig(p.blocked_force[[0, k]].norm(), 4)
        );
    }
    s
}

/// The model with `--what-if PARAM=VALUE` applied, and the change for
/// people (`mounts.right.stiffness.w = 150000 N/m`); `None` without any.
fn what_if_model(
    loaded: &super::Loaded,
    what_if: &[String],
) -> Result<Option<(super::Loaded, String)>> {
    if what_if.is_empty() {
        return Ok(None);
    }
    let mut params = Vec::with_capacity(what_if.len());
    let mut values = Vec::with_capacity(what_if.len());
    let mut described = Vec::with_capacity(what_if.len());
    for w in what_if {
        let bad = |m: String| CliError::Input(format!("--what-if {}: {m}", printable(w)));
        let (name, value) = w.split_once('=').ok_or_else(|| {
            bad("expected PARAM=VALUE, e.g. mounts.right.stiffness.w=150e3".into())
        })?;
        let value: f64 = value
            .trim()
            .parse()
            .ok()
            .filter(|v: &f64| v.is_finite())
            .ok_or_else(|| bad(format!("{} is not a finite number", printable(value))))?;
        let param = shake_core::study::Parameter::parse(name.trim(), &loaded.model)
            .map_err(|e| bad(e.message))?;
        described.push(format!(
            "{} = {} {}",
            param.path(),
            Num(value),
            param.unit()
        ));
        params.push(param);
        values.push(value);
    }
    let model = shake_core::study::apply(&loaded.model, &params, &values)
        .map_err(|e| CliError::Input(format!("--what-if: {e}")))?;
    let variant = super::Loaded {
        model,
        source: format!("{} (what if)", loaded.source),
        inputs: Vec::new(),
        warnings: Vec::new(),
        operating_point: loaded.operating_point.clone(),
    };
    Ok(Some((variant, described.join(", "))))
}

fn json_summary(p: &OrderPaths, ranked: &[usize], what: &str) -> serde_json::Value {
    let total = p.total[0];
    let paths: Vec<serde_json::Value> = ranked
        .iter()
        .map(|&k| {
            let a = p.contribution[[0, k]];
            json!({
                "connector": p.paths[k].0,
                "direction": p.paths[k].1,
                "magnitude": json_f64(a.norm()),
                "phase_deg": json_f64(shake_core::phase_deg(a)),
                "share_percent": json_f64(share_percent(a, total)),
                "interface_force_n": json_f64(p.interface_force[[0, k]].norm()),
                "blocked_force_n": json_f64(p.blocked_force[[0, k]].norm()),
            })
        })
        .collect();
    json!({
        "receiver": p.receiver,
        "excitation": what,
        "idle_rpm": json_f64(p.rpm[0]),
        "frequency_hz": json_f64(p.frequency_hz[0]),
        "unit": p.unit,
        "total": {"magnitude": json_f64(total.norm()), "phase_deg": json_f64(shake_core::phase_deg(total))},
        "paths": paths,
    })
}

/// `paths.csv`: rpm-major, the paths in `ranked` order, then `total`.
fn paths_csv(p: &OrderPaths, ranked: &[usize]) -> String {
    let mut s = format!("{PATHS_HEADER}\n");
    let receiver = field(&p.receiver);
    for i in 0..p.rpm.len() {
        let mut row = |path: &str, direction: &str, v: Complex64| {
            let _ = writeln!(
                s,
                "{},{},{receiver},{},{direction},{},{},{},{},{}",
                Num(p.rpm[i]),
                Num(p.frequency_hz[i]),
                field(path),
                Num(v.re),
                Num(v.im),
                Num(v.norm()),
                Num(shake_core::phase_deg(v)),
                p.unit
            );
        };
        for &k in ranked {
            row(&p.paths[k].0, p.paths[k].1, p.contribution[[i, k]]);
        }
        row("total", "", p.total[i]);
    }
    s
}

/// `interface_forces.csv`: per speed, connector and direction.
fn forces_csv(p: &OrderPaths) -> String {
    let mut s = format!("{FORCES_HEADER}\n");
    for i in 0..p.rpm.len() {
        for (k, (c, d)) in p.paths.iter().enumerate() {
            let (g, b) = (p.interface_force[[i, k]], p.blocked_force[[i, k]]);
            let _ = writeln!(
                s,
                "{},{},{},{d},{},{},{},{},{},{},{}",
                Num(p.rpm[i]),
                Num(p.frequency_hz[i]),
                field(c),
                Num(g.re),
                Num(g.im),
                Num(g.norm()),
                Num(b.re),
                Num(b.im),
                Num(b.norm()),
                if d.starts_with('r') { "N m" } else { "N" }
            );
        }
    }
    s
}

/// paths.svg: the total and the largest paths (`ranked` at `idle_rpm`).
fn plot_paths(
    model: &str,
    what: &str,
    p: &OrderPaths,
    (ranked, idle_rpm): (&[usize], f64),
    variant: Option<(&str, &[Complex64])>,
) -> Result<String> {
    let mut lines = vec![Line {
        label: "total".into(),
        y: p.total.iter().map(|v| v.norm()).collect(),
        color: 7,
        dashed: false,
    }];
    if let Some((described, total)) = variant {
        lines.push(Line {
            label: format!("total, what if {described}"),
            y: total.iter().map(|v| v.norm()).collect(),
            color: 6,
            dashed: false,
        });
    }
    lines.extend(ranked.iter().take(PLOTTED).enumerate().map(|(j, &k)| Line {
        label: format!("{} {}", p.paths[k].0, p.paths[k].1),
        y: p.contribution.column(k).iter().map(|v| v.norm()).collect(),
        color: j,
        dashed: true,
    }));
    let fig = Figure {
        title: format!("{model}: transfer paths to `{}`, {what}", p.receiver),
        x: &p.rpm,
        panels: vec![Panel {
            title: format!(
                "Receiver {} and its largest paths (ranked at {} rpm)",
                quantity(p),
                Num(idle_rpm)
            ),
            y_label: format!("|{}| ({})", quantity(p), p.unit),
            y_from_zero: true,
            lines,
        }],
        columns: 1,
    };
    plot::render_scaled(
        &fig,
        "Engine speed (rpm)",
        plot::Legend::UpperRight,
        plot::YScale::LogWhereWide,
    )
    .map_err(|message| CliError::Plot {
        file: "paths.svg".into(),
        message,
    })
}
