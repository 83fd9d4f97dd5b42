//! The CSV files. Headers are part of the contract with the Python package
//! and with users' scripts; numbers are exact (see [`super::format`]).

use super::format::{field, Num};
use crate::grid::Band;
use shake_core::model::DofKind;
use shake_core::modes::{energy_percent_name, Modes, PowertrainModes};
use shake_core::{phase_deg, Comparison, FrequencyResponse, OrderResponse, Peak, ResponseId};
use std::io::{self, Write};

/// Header of `frf.csv`.
pub const FRF_HEADER: &str = "frequency_hz,response,input,real,imag,magnitude,phase_deg,unit";
/// Header of `peaks.csv`.
pub const PEAKS_HEADER: &str = "response,input,unit,frequency_hz,magnitude,at_band_edge,band";
/// Header of `mount_stiffness.csv`.
pub const MOUNT_STIFFNESS_HEADER: &str =
    "frequency_hz,mount,real,imag,magnitude,loss_angle_deg,unit";
/// Header of `mode_shapes.csv`.
pub const MODE_SHAPES_HEADER: &str = "mode,frequency_hz,dof,shape,unit";

/// Header of `static.csv`.
pub const STATIC_HEADER: &str =
    "case,mount,axis,deflection_m,load_n,rate_n_per_m,clearance_m,moment_n_m";

/// `static.csv`: one row per load case (outer), mount and local axis u, v,
/// w: the deflection, the load on the body, the static tangent rate, the
/// clearance to the nearer stop (empty where no stops are given) and the
/// moment on the body about the VCS axis of the same index.
pub fn write_static(w: &mut dyn Write, r: &shake_core::statics::StaticResponse) -> io::Result<()> {
    writeln!(w, "{STATIC_HEADER}")?;
    for (k, case) in r.cases.iter().enumerate() {
        for (j, mount) in r.mount_names.iter().enumerate() {
            for (a, axis) in ["u", "v", "w"].iter().enumerate() {
                let clearance = r.mount_clearance[[k, j, a]];
                writeln!(
                    w,
                    "{},{},{axis},{},{},{},{},{}",
                    field(case),
                    field(mount),
                    Num(r.mount_deflection[[k, j, a]]),
                    Num(r.mount_load[[k, j, a]]),
                    Num(r.mount_rate[[k, j, a]]),
                    if clearance.is_finite() {
                        Num(clearance).to_string()
                    } else {
                        String::new()
                    },
                    Num(r.mount_moment[[k, j, a]]),
                )?;
            }
        }
    }
    Ok(())
}

/// `frf.csv`: one row per frequency (outermost), response (in
/// [`FrequencyResponse::response_ids`] order) and input (wheels, then
/// excitations); `unit` is the response's unit per unit of the row's input.
pub fn write_frf(w: &mut dyn Write, r: &FrequencyResponse) -> io::Result<()> {
    writeln!(w, "{FRF_HEADER}")?;
    let ids = r.response_ids();
    let names: Vec<String> = ids
        .iter()
        .map(|id| field(&id.name(&r.labels)).into_owned())
        .collect();
    // (response, input) units, formed once.
    let units: Vec<Vec<String>> = ids
        .iter()
        .map(|&id| {
            (0..r.labels.inputs.len())
                .map(|j| field(&r.labels.response_unit(id, j)).into_owned())
                .collect()
        })
        .collect();
    let inputs: Vec<String> = r
        .labels
        .inputs
        .iter()
        .map(|s| field(s).into_owned())
        .collect();
    for (i, &f) in r.frequency_hz.iter().enumerate() {
        for ((id, name), units) in ids.iter().zip(&names).zip(&units) {
            for ((j, input), unit) in inputs.iter().enumerate().zip(units) {
                let v = r.value(*id, i, j);
                writeln!(
                    w,
                    "{},{name},{input},{},{},{},{},{unit}",
                    Num(f),
                    Num(v.re),
                    Num(v.im),
                    Num(v.norm()),
                    Num(phase_deg(v)),
                )?;
            }
        }
    }
    Ok(())
}

/// One peak of one response and input.
#[derive(Debug, Clone)]
pub struct PeakRow {
    /// The response.
    pub response: ResponseId,
    /// Input index.
    pub input: usize,
    /// The refined peak.
    pub peak: Peak,
}

/// `peaks.csv`.
pub fn write_peaks(
    w: &mut dyn Write,
    r: &FrequencyResponse,
    rows: &[PeakRow],
    band: Band,
) -> io::Result<()> {
    writeln!(w, "{PEAKS_HEADER}")?;
    for row in rows {
        writeln!(
            w,
            "{},{},{},{},{},{},{}",
            field(&row.response.name(&r.labels)),
            field(&r.labels.inputs[row.input]),
            field(&r.labels.response_unit(row.response, row.input)),
            Num(row.peak.frequency_hz),
            Num(row.peak.magnitude),
            row.peak.at_band_edge,
            band,
        )?;
    }
    Ok(())
}

/// `mount_stiffness.csv`: every hydraulic mount at every frequency
/// (frequency outermost), N/m (the `unit` column), body held fixed.
pub fn write_mount_stiffness(w: &mut dyn Write, r: &FrequencyResponse) -> io::Result<()> {
    writeln!(w, "{MOUNT_STIFFNESS_HEADER}")?;
    let names: Vec<String> = r
        .labels
        .hydraulic_mounts
        .iter()
        .map(|s| field(s).into_owned())
        .collect();
    for (i, &f) in r.frequency_hz.iter().enumerate() {
        for (m, name) in names.iter().enumerate() {
            let k = r.hydraulic_stiffness[[i, m]];
            writeln!(
                w,
                "{},{name},{},{},{},{},N/m",
                Num(f),
                Num(k.re),
                Num(k.im),
                Num(k.norm()),
                Num(phase_deg(k)),
            )?;
        }
    }
    Ok(())
}

/// `comparison.csv`: every row of the comparison.
pub fn write_comparison(w: &mut dyn Write, c: &Comparison, band: Band) -> io::Result<()> {
    // The header is the core's column list, so the CLI and Python agree.
    writeln!(w, "{}", Comparison::COLUMNS.join(","))?;
    write_comparison_rows(w, c, band)
}

/// The rows of [`write_comparison`] without its header: a further variant's
/// comparison against the same A in one file.
pub fn write_comparison_rows(w: &mut dyn Write, c: &Comparison, band: Band) -> io::Result<()> {
    for row in &c.rows {
        writeln!(
            w,
            "{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
            field(&row.response),
            field(&row.input),
            row.unit,
            band,
            field(&c.a_name),
            Num(row.a.frequency_hz),
            Num(row.a.magnitude),
            row.a.at_band_edge,
            field(&c.b_name),
            Num(row.b.frequency_hz),
            Num(row.b.magnitude),
            row.b.at_band_edge,
            Num(row.frequency_change_percent),
            Num(row.magnitude_change_percent),
        )?;
    }
    Ok(())
}

/// `order.csv`: the core's one table of an order response
/// ([`OrderResponse::COLUMNS`]), one row per engine speed (outermost) and
/// response, magnitudes in the response's SI unit (the `unit` column).
pub fn write_order(w: &mut dyn Write, r: &OrderResponse) -> io::Result<()> {
    writeln!(w, "{}", OrderResponse::COLUMNS.join(","))?;
    for row in r.rows() {
        writeln!(
            w,
            "{},{},{},{},{},{}",
            Num(row.rpm),
            Num(row.frequency_hz),
            field(&row.response),
            Num(row.magnitude()),
            Num(row.phase_deg()),
            field(row.unit),
        )?;
    }
    Ok(())
}

/// `modes.csv`: one row per mode, energy shares per DOF in columns.
pub fn write_modes(w: &mut dyn Write, m: &Modes) -> io::Result<()> {
    write!(
        w,
        "mode,frequency_hz,damped_frequency_hz,damping_ratio,overdamped,rigid_body,name"
    )?;
    for dof in &m.dof_names {
        write!(w, ",{}", field(&energy_percent_name(dof)))?;
    }
    writeln!(w)?;
    for j in 0..m.frequency_hz.len() {
        write!(
            w,
            "{},{},{},{},{},{},{}",
            j + 1,
            Num(m.frequency_hz[j]),
            Num(m.damped_frequency_hz[j]),
            Num(m.damping_ratio[j]),
            m.overdamped[j],
            m.rigid_body[j],
            field(&m.names[j])
        )?;
        for i in 0..m.dof_names.len() {
            write!(w, ",{}", Num(m.energy_percent[(i, j)]))?;
        }
        writeln!(w)?;
    }
    Ok(())
}

/// `mode_shapes.csv`: the undamped mode shapes, mass-normalised
/// (`Phi^T M Phi = I`): one row per mode (outer) and DOF, the shape's
/// component in m or rad per unit modal coordinate, whose unit is
/// `kg^(1/2) m`: `kg^(-1/2)` for a displacement DOF and `rad/(kg^(1/2) m)`
/// for a rotation (`kinds`, one per DOF).
pub fn write_mode_shapes(w: &mut dyn Write, m: &Modes, kinds: &[DofKind]) -> io::Result<()> {
    writeln!(w, "{MODE_SHAPES_HEADER}")?;
    for j in 0..m.frequency_hz.len() {
        for ((i, dof), kind) in m.dof_names.iter().enumerate().zip(kinds) {
            let unit = if kind.is_rotation() {
                "rad/(kg^(1/2) m)"
            } else {
                "kg^(-1/2)"
            };
            writeln!(
                w,
                "{},{},{},{},{unit}",
                j + 1,
                Num(m.frequency_hz[j]),
                field(dof),
                Num(m.shapes[(i, j)])
            )?;
        }
    }
    Ok(())
}

/// `powertrain_modes.csv`: one row per mode, energy shares per DOF in columns.
pub fn write_powertrain_modes(w: &mut dyn Write, p: &PowertrainModes) -> io::Result<()> {
    write!(w, "mode,frequency_hz,name,roll_mode,rigid_body")?;
    for dof in &p.dof_names {
        write!(w, ",{}", field(&energy_percent_name(dof)))?;
    }
    writeln!(w)?;
    for j in 0..p.frequency_hz.len() {
        write!(
            w,
            "{},{},{},{},{}",
            j + 1,
            Num(p.frequency_hz[j]),
            field(&p.names[j]),
            j == p.roll_mode,
            p.rigid_body[j]
        )?;
        for i in 0..p.dof_names.len() {
            write!(w, ",{}", Num(p.energy_percent[(i, j)]))?;
        }
        writeln!(w)?;
    }
    Ok(())
}
