//! `shake-cli static MODEL`: the static equilibrium of the mounting system
//! (the core's [`shake_core::statics`]): the powertrain's displacement and
//! each mount's deflection and load in its own axes under the powertrain's
//! weight, and under a torque about the crank axis on top (a drive or coast
//! torque), with the body held or for the whole vehicle.

use super::{load_model, Loaded};
use crate::args::StaticArgs;
use crate::error::{CliError, Result};
use crate::output::format::{json_f64, sig};
use crate::output::names::plot_file;
use crate::output::OutputDir;
use crate::plot_static::{curves_svg, CurvePanel};
use crate::report::{Report, Table, REPORT_FILE};
use serde_json::json;
use shake_core::statics::{static_response, Field, StaticResponse, Support};

const AXES: [&str; 3] = ["u", "v", "w"];

/// The report: the model, then per load case the powertrain's displacement
/// and each mount's deflection, load, rate and clearance in its axes.
fn report(loaded: &Loaded, r: &StaticResponse, support: Support) -> Report {
    let m = &loaded.model;
    let mut report = Report::new("static", &[loaded]);
    report.models(&[loaded]);
    report.heading(&format!("Static equilibrium, {}", support_text(m, support)));
    for w in &r.warnings {
        report.text(&format!("warning: {w}"));
    }
    for (k, case) in r.cases.iter().enumerate() {
        let p = |i: usize| sig(r.powertrain_displacement[[k, i]] * 1e3, 4);
        report.text(&format!(
            "{case}: powertrain at its CoG x {} mm, y {} mm, z {} mm; rx {} mrad, ry {} mrad, rz {} mrad",
            p(0), p(1), p(2), p(3), p(4), p(5)
        ));
        let rows = r
            .mount_names
            .iter()
            .enumerate()
            .flat_map(|(j, name)| {
                ["u", "v", "w"]
                    .into_iter()
                    .enumerate()
                    .map(move |(a, axis)| {
                        let clearance = r.mount_clearance[[k, j, a]];
                        vec![
                            name.clone(),
                            axis.to_string(),
                            sig(r.mount_deflection[[k, j, a]] * 1e3, 4),
                            sig(r.mount_load[[k, j, a]], 4),
                            sig(r.mount_rate[[k, j, a]], 4),
                            if clearance.is_finite() {
                                sig(clearance * 1e3, 4)
                            } else {
                                String::new()
                            },
                        ]
                    })
            })
            .collect();
        report.table(&Table {
            caption: format!("{case}: each mount in its own axes (static.csv)"),
            header: [
                "mount",
                "axis",
                "deflection (mm)",
                "load on the body (N)",
                "rate (N/m)",
                "clearance to a stop (mm)",
            ]
            .map(String::from)
            .to_vec(),
            rows,
        });
    }
    report
}

/// Runs `shake-cli static`.
pub fn statics(args: &StaticArgs) -> Result<String> {
    let loaded = load_model(&args.model)?;
    let m = &loaded.model;
    super::note_rigid_body(&loaded, "the statics");
    let field = match (&args.acceleration, args.no_gravity) {
        (Some(a), _) => Field::Acceleration(*a),
        (None, true) => Field::None,
        (None, false) => Field::Gravity,
    };
    let named: Vec<&str> = args.load_case.iter().map(String::as_str).collect();
    let cases = shake_core::statics::cases(m, field, &args.torque, &named)
        .map_err(|e| CliError::Input(format!("--load-case: {}", e.message)))?;
    if cases.is_empty() {
        return Err(CliError::Input(
            "--no-gravity: nothing left to solve; give --torque N_M, --load-case NAME or \
             --acceleration AX,AY,AZ"
                .into(),
        ));
    }
    let support = if args.full_vehicle {
        Support::FullVehicle
    } else {
        Support::BodyHeld
    };
    if args.full_vehicle && m.body().is_none() {
        return Err(CliError::Input(format!(
            "--full-vehicle: {} is a powertrain-only model (its mounts stand on the ground)",
            loaded.source
        )));
    }
    // Locked and checked before the work, so a run that cannot write fails at once.
    let dir = match &args.out {
        Some(dir) => Some(OutputDir::create(dir, "static", &loaded.inputs)?),
        None => None,
    };
    let r = static_response(m, &cases, support).map_err(|e| CliError::core(&loaded.source, e))?;
    for w in &r.warnings {
        crate::quiet::warn(&format!("warning: {}: {w}", loaded.source));
    }
    let json = to_json(m.name(), &r);
    let wrote = match dir {
        Some(mut dir) => {
            dir.write("static.csv", |w| crate::output::csv::write_static(w, &r))?;
            let text = serde_json::to_string_pretty(&json).expect("JSON values always serialise");
            dir.write_bytes("static.json", format!("{text}\n").as_bytes())?;
            let mut report = report(&loaded, &r, support);
            for (j, name) in r.mount_names.iter().enumerate() {
                let panels = curve_panels(m, &r, j);
                if panels.is_empty() {
                    continue;
                }
                let title = curve_title(m, name);
                let svg = curves_svg(&title, &panels)
                    .map_err(|e| CliError::Output(format!("cannot draw the static curves: {e}")))?;
                dir.write_bytes(&plot_file("static_curve_", name), svg.as_bytes())?;
                report.static_curves(&title, &panels);
            }
            dir.write_bytes(REPORT_FILE, report.render().as_bytes())?;
            let header = [
                loaded.model_line(),
                format!("support: {}", support_text(m, r.support)),
                format!("cases: {}", r.cases.join("; ")),
            ];
            Some(dir.finish(&header)?)
        }
        None => None,
    };
    let mut out = String::new();
    if args.json {
        outln!(out, "{json}");
        return Ok(out);
    }
    outln!(
        out,
        "{}: static equilibrium, {}; hydraulic mounts at their static rate K*(0)",
        loaded.source,
        support_text(m, r.support)
    );
    outln!(
        out,
        "deflection: powertrain side minus body side of the mount point, in the mount's axes; \
         load: the mount's force on the body (negative w: pushing the body down)"
    );
    let w = r
        .mount_names
        .iter()
        .map(String::len)
        .max()
        .unwrap_or(0)
        .max(5);
    for (k, case) in r.cases.iter().enumerate() {
        outln!(out, "\n{case}:");
        let p = |i: usize| r.powertrain_displacement[[k, i]];
        outln!(
            out,
            "  powertrain at its CoG: x {} mm, y {} mm, z {} mm; rx {} mrad, ry {} mrad, rz {} mrad",
            sig(p(0) * 1e3, 4),
            sig(p(1) * 1e3, 4),
            sig(p(2) * 1e3, 4),
            sig(p(3) * 1e3, 4),
            sig(p(4) * 1e3, 4),
            sig(p(5) * 1e3, 4)
        );
        outln!(
            out,
            "  {:<w$}  {:>10}  {:>10}  {:>10}  {:>10}  {:>10}  {:>10}",
            "mount",
            "d_u (mm)",
            "d_v (mm)",
            "d_w (mm)",
            "F_u (N)",
            "F_v (N)",
            "F_w (N)"
        );
        for (j, name) in r.mount_names.iter().enumerate() {
            let d = |a: usize| sig(r.mount_deflection[[k, j, a]] * 1e3, 4);
            let f = |a: usize| sig(r.mount_load[[k, j, a]], 4);
            outln!(
                out,
                "  {:<w$}  {:>10}  {:>10}  {:>10}  {:>10}  {:>10}  {:>10}",
                crate::error::printable(name),
                d(0),
                d(1),
                d(2),
                f(0),
                f(1),
                f(2)
            );
        }
        // Rounding noise of a balanced component (1e-15 of the weight) prints as 0.
        let big = (0..3)
            .map(|a| r.resultant_force[[k, a]].abs())
            .fold(0.0, f64::max);
        let rf = |a: usize| {
            let v = r.resultant_force[[k, a]];
            sig(if v.abs() <= 1e-12 * big { 0.0 } else { v }, 5)
        };
        outln!(
            out,
            "  resultant on the body: x {} N, y {} N, z {} N",
            rf(0),
            rf(1),
            rf(2)
        );
        curve_table(&mut out, m, &r, k);
    }
    if r.iterations > 0 {
        outln!(
            out,
            "\nstatic curves: Newton's method, at most {} steps per case, relative residual {:.1e}",
            r.iterations,
            r.residual
        );
    }
    if let Some(wrote) = wrote {
        outln!(out, "\n{wrote}");
    }
    Ok(out)
}

fn support_text(m: &shake_core::Model, support: Support) -> &'static str {
    match support {
        Support::BodyHeld if m.body().is_some() => "the body held",
        Support::BodyHeld => "mounts on the ground",
        Support::FullVehicle => "the whole vehicle on its tyres",
    }
}

/// Mount `j`'s static curves (a panel per axis with one) with every
/// case's operating point.
fn curve_panels(m: &shake_core::Model, r: &StaticResponse, j: usize) -> Vec<CurvePanel> {
    let mount = &m.mounts()[j];
    (0..3)
        .filter_map(|a| mount.static_curves[a].as_ref().map(|c| (a, c)))
        .map(|(a, c)| {
            let (d, f) = c.points();
            let points: Vec<(String, f64, f64)> = r
                .cases
                .iter()
                .enumerate()
                .map(|(k, name)| {
                    (
                        name.clone(),
                        r.mount_deflection[[k, j, a]],
                        r.mount_load[[k, j, a]],
                    )
                })
                .collect();
            // The curve over its data and every operating point, finely.
            let lo = points.iter().map(|p| p.1).fold(d[0], f64::min);
            let hi = points.iter().map(|p| p.1).fold(d[d.len() - 1], f64::max);
            let n = 400;
            let curve = (0..=n)
                .map(|i| {
                    let x = lo + (hi - lo) * i as f64 / n as f64;
                    (x, c.force(x))
                })
                .collect();
            CurvePanel {
                title: format!("{}.{}", mount.name, AXES[a]),
                curve,
                data: d.iter().copied().zip(f.iter().copied()).collect(),
                stops: c.stops,
                points,
            }
        })
        .collect()
}

/// The title of mount `name`'s static-curve plot.
fn curve_title(m: &shake_core::Model, name: &str) -> String {
    format!("{}: static curves of mount {name}", m.name())
}

/// The mount axes with a static curve in case `k`: deflection, load, the
/// curve's slope (the static tangent rate), the dynamic rate an operating
/// point there gives, and the clearance to the nearer stop.
fn curve_table(out: &mut String, m: &shake_core::Model, r: &StaticResponse, k: usize) {
    let axes: Vec<(usize, usize)> = (0..r.mount_names.len())
        .flat_map(|j| (0..3).map(move |a| (j, a)))
        .filter(|&(j, a)| m.mounts()[j].static_curves[a].is_some())
        .collect();
    if axes.is_empty() {
        return;
    }
    outln!(
        out,
        "  static curves: {:<12}  {:>10}  {:>10}  {:>14}  {:>15}  {:>14}",
        "mount.axis",
        "d (mm)",
        "F (N)",
        "rate (kN/m)",
        "dynamic (kN/m)",
        "to stop (mm)"
    );
    for (j, a) in axes {
        let curve = m.mounts()[j].static_curves[a].as_ref().expect("filtered");
        let d = r.mount_deflection[[k, j, a]];
        let clearance = r.mount_clearance[[k, j, a]];
        outln!(
            out,
            "                 {:<12}  {:>10}  {:>10}  {:>14}  {:>15}  {:>14}",
            format!("{}.{}", crate::error::printable(&r.mount_names[j]), AXES[a]),
            sig(d * 1e3, 4),
            sig(r.mount_load[[k, j, a]], 4),
            sig(r.mount_rate[[k, j, a]] * 1e-3, 4),
            sig(curve.dynamic_rate(d).0 * 1e-3, 4),
            if clearance.is_finite() {
                sig(clearance * 1e3, 4)
            } else {
                "no stops".to_string()
            }
        );
    }
}

fn to_json(model: &str, r: &StaticResponse) -> serde_json::Value {
    json!({
        "model": model,
        "support": match r.support { Support::BodyHeld => "body_held", Support::FullVehicle => "full_vehicle" },
        "residual": json_f64(r.residual),
        "newton_steps": r.iterations,
        "warnings": r.warnings,
        "cases": r.cases.iter().enumerate().map(|(k, name)| json!({
            "name": name,
            "powertrain_displacement": {
                "x_m": json_f64(r.powertrain_displacement[[k, 0]]),
                "y_m": json_f64(r.powertrain_displacement[[k, 1]]),
                "z_m": json_f64(r.powertrain_displacement[[k, 2]]),
                "rx_rad": json_f64(r.powertrain_displacement[[k, 3]]),
                "ry_rad": json_f64(r.powertrain_displacement[[k, 4]]),
                "rz_rad": json_f64(r.powertrain_displacement[[k, 5]]),
            },
            "mounts": r.mount_names.iter().enumerate().map(|(j, name)| {
                let axes = |v: &dyn Fn(usize) -> f64| -> serde_json::Map<String, serde_json::Value> {
                    AXES.iter().enumerate().map(|(i, ax)| (ax.to_string(), json_f64(v(i)))).collect()
                };
                json!({
                    "name": name,
                    "deflection_m": axes(&|i| r.mount_deflection[[k, j, i]]),
                    "load_n": axes(&|i| r.mount_load[[k, j, i]]),
                    "rate_n_per_m": axes(&|i| r.mount_rate[[k, j, i]]),
                    // null: no stops on that axis.
                    "clearance_m": AXES.iter().enumerate().map(|(i, ax)| {
                        let c = r.mount_clearance[[k, j, i]];
                        (ax.to_string(), if c.is_finite() { json_f64(c) } else { serde_json::Value::Null })
                    }).collect::<serde_json::Map<String, serde_json::Value>>(),
                    "moment_n_m": {
                        "x": json_f64(r.mount_moment[[k, j, 0]]),
                        "y": json_f64(r.mount_moment[[k, j, 1]]),
                        "z": json_f64(r.mount_moment[[k, j, 2]]),
                    },
                })
            }).collect::<Vec<_>>(),
            "resultant_force_n": [
                json_f64(r.resultant_force[[k, 0]]),
                json_f64(r.resultant_force[[k, 1]]),
                json_f64(r.resultant_force[[k, 2]]),
            ],
        })).collect::<Vec<_>>(),
    })
}
