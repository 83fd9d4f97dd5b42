//! `shake-cli engine MODEL`: the forces and moments an engine given by its
//! crank train (`engine:` in `excitations:`) puts on the powertrain, order
//! by order at each engine speed asked, in the engine's own frame (along
//! the cylinders `c`, across them `s = x cross c`, about the crank axis
//! `x`) and in the VCS, so they can be checked against a textbook before
//! an `idle` sweep uses them.

use super::load_model;
use crate::args::EngineArgs;
use crate::error::{CliError, Result};
use crate::output::format::{json_f64, sig};
use nalgebra::Vector3;
use num_complex::Complex64;
use serde_json::json;
use shake_core::model::{Engine, EngineLoad};

/// Orders shown when none is asked: these, the gas-torque orders and the
/// balance masses' speeds.
const DEFAULT_ORDERS: [f64; 4] = [1.0, 2.0, 3.0, 4.0];

/// Runs `shake-cli engine`.
pub fn engine(args: &EngineArgs) -> Result<String> {
    let loaded = load_model(&args.model)?;
    let m = &loaded.model;
    let names: Vec<&str> = m.engines().iter().map(|e| e.name.as_str()).collect();
    let e = match (&args.engine, names.len()) {
        (Some(n), _) => m.engine(n).ok_or_else(|| {
            CliError::Input(format!(
                "--engine: no engine named `{}` in {}; its engines: {}",
                crate::error::printable(n),
                loaded.source,
                if names.is_empty() {
                    "none".to_string()
                } else {
                    names.join(", ")
                }
            ))
        })?,
        (None, 1) => &m.engines()[0],
        (None, 0) => {
            return Err(CliError::Input(format!(
                "{}: the model has no engine given by its crank train (an `engine:` entry in \
                 `excitations:`, docs/excitation.md)",
                loaded.source
            )))
        }
        (None, _) => {
            return Err(CliError::Input(format!(
                "{}: the model has several engines, name one with --engine: {}",
                loaded.source,
                names.join(", ")
            )))
        }
    };
    let orders = if args.order.is_empty() {
        default_orders(e)
    } else {
        args.order.clone()
    };
    let mut rows = Vec::with_capacity(orders.len() * args.rpm.len());
    for &rpm in &args.rpm {
        for &order in &orders {
            let load = e
                .load(order, rpm)
                .map_err(|err| CliError::Input(format!("--rpm: {}", err.message)))?;
            rows.push((rpm, order, load));
        }
    }
    let mut out = String::new();
    if args.json {
        outln!(out, "{}", to_json(m.name(), e, &rows));
        return Ok(out);
    }
    let layout = describe(e);
    outln!(
        out,
        "{}: engine `{}`, {layout}",
        loaded.source,
        crate::error::printable(&e.name)
    );
    let v = |x: &Vector3<f64>| format!("[{}, {}, {}]", sig(x.x, 4), sig(x.y, 4), sig(x.z, 4));
    outln!(
        out,
        "frame (VCS): crank axis x {}, cylinders c {}, across s = x cross c {}; forces at the \
         crank's centre {} m, moments about it",
        v(&e.crank_axis),
        v(&e.cylinder_axis),
        v(&side(e)),
        v(&e.at)
    );
    outln!(
        out,
        "on the powertrain, amplitude and phase (deg, against cylinder 1's top dead centre); \
         M_x is the reaction to the inertia and gas torque on the crank"
    );
    for &rpm in &args.rpm {
        outln!(out, "\nat {} rpm:", crate::output::format::Num(rpm));
        outln!(
            out,
            "  {:>6}  {:>9}  {:>20}  {:>20}  {:>20}  {:>20}  {:>20}",
            "order",
            "f (Hz)",
            "F_c (N)",
            "F_s (N)",
            "M_x (N m)",
            "M_s (N m)",
            "M_c (N m)"
        );
        for (r, order, load) in rows.iter().filter(|(r, _, _)| *r == rpm) {
            let [fc, fs, mx, ms, mc] = engine_frame(e, load);
            let cell = |z: Complex64| {
                if z.norm() == 0.0 {
                    "0".to_string()
                } else {
                    format!(
                        "{} @ {}",
                        sig(z.norm(), 4),
                        sig(shake_core::phase_deg(z), 4)
                    )
                }
            };
            outln!(
                out,
                "  {:>6}  {:>9}  {:>20}  {:>20}  {:>20}  {:>20}  {:>20}",
                sig(*order, 4),
                sig(order * r / 60.0, 4),
                cell(fc),
                cell(fs),
                cell(mx),
                cell(ms),
                cell(mc)
            );
        }
    }
    outln!(
        out,
        "\nsweep an order with `shake-cli idle MODEL --excitation {} --order N`",
        crate::error::printable(&e.name)
    );
    Ok(out)
}

/// Whole orders 1-4, the gas torque's orders and the balance masses' speeds.
fn default_orders(e: &Engine) -> Vec<f64> {
    let mut o: Vec<f64> = DEFAULT_ORDERS
        .into_iter()
        .chain(e.gas_torque.iter().map(|g| g.order))
        .chain(e.balance_masses.iter().map(|b| b.speed.abs()))
        .collect();
    o.sort_by(f64::total_cmp);
    o.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
    o
}

fn side(e: &Engine) -> Vector3<f64> {
    e.crank_axis.cross(&e.cylinder_axis)
}

/// `F_c, F_s, M_x, M_s, M_c`: the load's components in the engine's frame.
fn engine_frame(e: &Engine, load: &EngineLoad) -> [Complex64; 5] {
    let dot = |v: &Vector3<Complex64>, d: &Vector3<f64>| v.x * d.x + v.y * d.y + v.z * d.z;
    let s = side(e);
    [
        dot(&load.force, &e.cylinder_axis),
        dot(&load.force, &s),
        dot(&load.moment, &e.crank_axis),
        dot(&load.moment, &s),
        dot(&load.moment, &e.cylinder_axis),
    ]
}

/// `inline 4 cylinders, crank radius 40.75 mm, ...`.
pub(super) fn describe(e: &Engine) -> String {
    let n = e.cylinders.len();
    let bank = e
        .cylinders
        .iter()
        .map(|c| c.axis_angle)
        .fold(0.0f64, |a, b| a.max(b.abs()))
        .to_degrees()
        * 2.0;
    let layout = if bank == 0.0 {
        "inline".to_string()
    } else if (bank - 180.0).abs() < 1e-9 {
        "flat".to_string()
    } else {
        format!("{}-deg V", sig(bank, 4))
    };
    format!(
        "{layout}, {n} cylinder{}, crank radius {} mm, con-rod {} mm (r/l {}), {} kg \
         reciprocating and {} kg rotating per cylinder, {} balance mass{}, gas torque at {} order{}",
        if n == 1 { "" } else { "s" },
        sig(e.crank_radius * 1e3, 4),
        sig(e.con_rod_length * 1e3, 4),
        sig(e.crank_radius / e.con_rod_length, 3),
        sig(e.reciprocating_mass, 4),
        sig(e.rotating_mass, 4),
        e.balance_masses.len(),
        if e.balance_masses.len() == 1 { "" } else { "es" },
        e.gas_torque.len(),
        if e.gas_torque.len() == 1 { "" } else { "s" },
    )
}

fn to_json(model: &str, e: &Engine, rows: &[(f64, f64, EngineLoad)]) -> serde_json::Value {
    let z = |z: Complex64| json!({"magnitude": json_f64(z.norm()), "phase_deg": json_f64(shake_core::phase_deg(z))});
    let v3 = |v: &Vector3<Complex64>| json!({"x": z(v.x), "y": z(v.y), "z": z(v.z)});
    let vec = |v: &Vector3<f64>| json!([v.x, v.y, v.z]);
    json!({
        "model": model,
        "engine": e.name,
        "frame": {
            "crank_axis": vec(&e.crank_axis),
            "cylinder_axis": vec(&e.cylinder_axis),
            "side_axis": vec(&side(e)),
            "crank_centre_m": vec(&e.at),
        },
        "rows": rows.iter().map(|(rpm, order, load)| {
            let [fc, fs, mx, ms, mc] = engine_frame(e, load);
            json!({
                "rpm": rpm,
                "order": order,
                "frequency_hz": order * rpm / 60.0,
                "engine_frame": {
                    "force_n": {"c": z(fc), "s": z(fs)},
                    "moment_n_m": {"x": z(mx), "s": z(ms), "c": z(mc)},
                },
                "vcs": {"force_n": v3(&load.force), "moment_n_m": v3(&load.moment)},
            })
        }).collect::<Vec<_>>(),
    })
}
