//! `shake-cli check MODEL`: validates a model and lists what it contains.

use super::load_model_keeping_warnings;
use crate::args::CheckArgs;
use crate::error::{CliError, Result};
use crate::output::format::{sig, Num};
use shake_core::{ExcitationKind, SolveError};

/// Natural frequencies below this get a note, Hz.
const VERY_LOW_HZ: f64 = 1e-3;

/// Runs `shake-cli check`.
pub fn check(args: &CheckArgs) -> Result<String> {
    let mut out = String::new();
    let loaded = load_model_keeping_warnings(&args.model)?;
    let m = &loaded.model;
    outln!(out, "{}: model `{}` is valid", loaded.source, m.name());
    if let Some(d) = &m.file().description {
        outln!(out, "  {d}");
    }
    for n in m.notes() {
        outln!(out, "note: {n}");
    }
    for w in &loaded.warnings {
        outln!(out, "warning: {w}");
    }

    let dofs = m.dofs().names();
    outln!(out, "\ndegrees of freedom ({}):", dofs.len());
    for (i, name) in dofs.iter().enumerate() {
        outln!(out, "  {i:>3}  {name}");
    }

    if m.body().is_some() {
        outln!(
            out,
            "\nroad inputs ({}, vertical ground displacement under each wheel): {}",
            m.wheels().len(),
            m.input_names()[..m.wheels().len()].join(", ")
        );
    } else {
        outln!(
            out,
            "\npowertrain-only model: the mounts attach to rigid ground; no body, wheels or \
             road inputs"
        );
    }

    if !m.excitations().is_empty() {
        outln!(
            out,
            "\nexcitations ({}, unit generalized forces on the powertrain; inputs after the wheels):",
            m.excitations().len()
        );
        let v = |x: &[f64]| format!("[{}, {}, {}]", sig(x[0], 4), sig(x[1], 4), sig(x[2], 4));
        for e in m.excitations() {
            let what = match &e.kind {
                ExcitationKind::Torque { axis } => {
                    format!("1 N m about {} (VCS) through the CoG", v(axis.as_slice()))
                }
                ExcitationKind::Force { direction, at } => {
                    format!(
                        "1 N along {} at {} m (VCS)",
                        v(direction.as_slice()),
                        v(at.as_slice())
                    )
                }
            };
            outln!(out, "  {}  {what}", e.name);
        }
        for e in m.engines() {
            outln!(
                out,
                "  engine `{}` ({}): {}; its orders: shake-cli engine",
                e.name,
                e.input_names().join(", "),
                super::engine::describe(e)
            );
        }
    }

    outln!(out, "\nmounts ({}):", m.mounts().len());
    let w = m.mounts().iter().map(|x| x.name.len()).max().unwrap_or(0);
    for mount in m.mounts() {
        let k = mount.stiffness;
        let kind = mount.kind_label();
        let mut line = format!(
            "  {:<w$}  {kind:<18}  k_u, k_v, k_w = {}, {}, {} kN/m",
            mount.name,
            sig(k[0] / 1e3, 4),
            sig(k[1] / 1e3, 4),
            sig(k[2] / 1e3, 4)
        );
        if mount.hydraulic.is_some() {
            if let Ok(k0) = m.hydraulic_mount_stiffness(&mount.name, &[0.0]) {
                line.push_str(&format!(
                    "; axial static K*(0) = {} kN/m",
                    sig(k0[0].re / 1e3, 4)
                ));
            }
        }
        let curves: Vec<String> = mount
            .static_curves
            .iter()
            .zip(shake_core::model::MOUNT_AXES)
            .filter_map(|(c, axis)| {
                let c = c.as_ref()?;
                let (d, _) = c.points();
                let stops = c.stops.map_or_else(String::new, |[lo, hi]| {
                    format!(", stops {} / {} mm", sig(lo * 1e3, 4), sig(hi * 1e3, 4))
                });
                Some(format!("{axis} ({} points{stops})", d.len()))
            })
            .collect();
        if !curves.is_empty() {
            line.push_str(&format!("; static curve along {}", curves.join(", ")));
        }
        outln!(out, "{line}");
    }

    if !m.links().is_empty() {
        outln!(out, "\nlinks ({}):", m.links().len());
        for l in m.links() {
            let table = if l.complex_stiffness.is_some() {
                " (with a loss factor or table)"
            } else {
                ""
            };
            outln!(
                out,
                "  {}  k = {} kN/m along the line from the powertrain to the body{table}",
                l.name,
                sig(l.stiffness / 1e3, 4)
            );
        }
    }

    let seats = m.seat_tracks();
    if seats.is_empty() {
        outln!(out, "\nseat tracks: none");
    } else {
        outln!(out, "\nseat tracks ({}):", seats.len());
        for s in seats {
            outln!(
                out,
                "  {}  at x = {} m, y = {} m",
                s.name,
                Num(s.position[0]),
                Num(s.position[1])
            );
        }
    }
    if let Some(spec) = m.frf_body() {
        // The FRF file is read here, and every FRF the coupling needs taken
        // from it, so that its errors show before a run.
        let body = shake_core::substructure::read_body(m, None, true).map_err(|e| {
            let message = match e {
                shake_core::Error::Argument(a) => a.message,
                e => e.to_string(),
            };
            CliError::Input(format!("{}: body.frf: {message}", loaded.source))
        })?;
        let f = &body.frequency_hz;
        outln!(
            out,
            "\nbody given by FRFs: {} ({} to {} Hz, {} frequencies; coupled in every frequency response)",
            crate::error::printable(&spec.file.display().to_string()),
            Num(f[0]),
            Num(f[f.len() - 1]),
            f.len()
        );
        let list = |pairs: &[(String, String)]| {
            pairs
                .iter()
                .map(|(n, p)| format!("{n} {p}"))
                .collect::<Vec<_>>()
                .join(", ")
        };
        outln!(
            out,
            "  interface: {}",
            crate::error::printable(&list(&spec.interface))
        );
        outln!(
            out,
            "  receivers: {}",
            crate::error::printable(&list(&spec.receivers))
        );
        if !spec.microphones.is_empty() {
            outln!(
                out,
                "  microphones: {}",
                crate::error::printable(&list(&spec.microphones))
            );
        }
        if !spec.road.is_empty() {
            outln!(
                out,
                "  road: {}",
                crate::error::printable(&list(&spec.road))
            );
        }
    }

    outln!(
        out,
        "\nthe model as understood (SI units, VCS: X rearward, Y right, Z up; \
         `shake-cli convert` writes it):"
    );
    for line in m.to_yaml_string().lines() {
        outln!(out, "  {line}");
    }

    let modes = match m.undamped_modes() {
        Ok(modes) => modes,
        // The model is valid, but its modes are beyond double precision.
        Err(e @ SolveError::MatrixIllConditioned { .. }) => {
            outln!(out, "\nundamped natural frequencies: not resolvable");
            outln!(out, "warning: {e}");
            return Ok(out);
        }
        Err(e) => return Err(CliError::core(&loaded.source, e.into())),
    };
    outln!(out, "\nundamped natural frequencies (Hz):");
    let mut rigid = 0;
    for (i, f) in modes.frequency_hz.iter().enumerate() {
        let note = if modes.rigid_body[i] {
            rigid += 1;
            "  rigid-body mode: no stiffness path to ground"
        } else if *f < VERY_LOW_HZ {
            "  not a rigid-body mode (it has stiffness): a very large mass or inertia for its stiffness"
        } else {
            ""
        };
        outln!(out, "  {:>3}  {:>10.4}{note}", i + 1, f);
    }
    if rigid > 0 {
        outln!(
            out,
            "warning: {rigid} rigid-body mode(s); the response is singular at 0 Hz, \
             start the --freq grid above 0"
        );
    }
    Ok(out)
}
