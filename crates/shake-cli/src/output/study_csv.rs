//! The CSV files of `shake-cli study`: the designs with their metrics, the
//! sensitivities, the optimiser's history. Numbers exact (round-trip).

use super::format::{field, Num};
use shake_core::study::optimize::HistoryRow;
use std::io::{self, Write};

/// Last column of `designs.csv`: empty, or why the design failed.
pub const ERROR_COLUMN: &str = "error";
/// Header of `sensitivity.csv`.
pub const SENSITIVITY_HEADER: &str =
    "metric,parameter,parameter_value,metric_value,derivative,elasticity,derivative_unit,\
     parameter_unit,metric_unit";
/// Header of `history.csv`.
pub const HISTORY_HEADER: &str =
    "iteration,evaluations,best_objective,best_violation,max_violation,objective_unit";

/// A column of a wide table with its unit: `NAME [UNIT]` (the unit `1`
/// for a ratio).
pub fn with_unit(name: &str, unit: &str) -> String {
    format!("{name} [{unit}]")
}

/// A parameter or metric column of `designs.csv`: its name and SI unit.
#[derive(Debug, Clone, Copy)]
pub struct Column<'a> {
    /// The parameter path or metric name.
    pub name: &'a str,
    /// Its SI unit.
    pub unit: &'a str,
}

impl<'a> Column<'a> {
    /// One column per name, with the unit of the same index.
    pub fn zip(names: &'a [String], units: &[&'a str]) -> Vec<Column<'a>> {
        names
            .iter()
            .zip(units)
            .map(|(name, unit)| Column { name, unit })
            .collect()
    }
}

/// `designs.csv`: `design`, one column per parameter path (SI), one per
/// metric name, each header cell `NAME [UNIT]`, then `error`; `values`
/// row-major n x n_params, `metrics` n x n_metrics (NaN in failed rows),
/// `errors[i]` the failure of row i.
pub fn write_designs(
    w: &mut dyn Write,
    params: &[Column],
    metrics: &[Column],
    values: &[f64],
    metric_values: &[f64],
    errors: &[Option<String>],
) -> io::Result<()> {
    let mut header = vec!["design".to_string()];
    header.extend(
        params
            .iter()
            .chain(metrics)
            .map(|c| field(&with_unit(c.name, c.unit)).into_owned()),
    );
    header.push(ERROR_COLUMN.into());
    writeln!(w, "{}", header.join(","))?;
    let (np, nm) = (params.len(), metrics.len());
    for (i, error) in errors.iter().enumerate() {
        write!(w, "{i}")?;
        for v in &values[i * np..(i + 1) * np] {
            write!(w, ",{}", Num(*v))?;
        }
        for v in &metric_values[i * nm..(i + 1) * nm] {
            write!(w, ",{}", Num(*v))?;
        }
        writeln!(w, ",{}", field(error.as_deref().unwrap_or("")))?;
    }
    Ok(())
}

/// One row of `sensitivity.csv`.
#[derive(Debug, Clone)]
pub struct SensitivityRow {
    /// Metric name.
    pub metric: String,
    /// Parameter path.
    pub parameter: String,
    /// The parameter's value, SI.
    pub parameter_value: f64,
    /// The metric's value.
    pub metric_value: f64,
    /// d metric / d parameter.
    pub derivative: f64,
    /// The parameter's SI unit.
    pub parameter_unit: &'static str,
    /// The metric's unit.
    pub metric_unit: String,
}

impl SensitivityRow {
    /// The derivative's unit: the metric's unit per the parameter's.
    pub fn derivative_unit(&self) -> String {
        format!("({})/({})", self.metric_unit, self.parameter_unit)
    }
}

/// `sensitivity.csv`: elasticity = derivative x parameter / metric.
pub fn write_sensitivity(w: &mut dyn Write, rows: &[SensitivityRow]) -> io::Result<()> {
    writeln!(w, "{SENSITIVITY_HEADER}")?;
    for r in rows {
        let elasticity = r.derivative * r.parameter_value / r.metric_value;
        writeln!(
            w,
            "{},{},{},{},{},{},{},{},{}",
            field(&r.metric),
            field(&r.parameter),
            Num(r.parameter_value),
            Num(r.metric_value),
            Num(r.derivative),
            Num(elasticity),
            field(&r.derivative_unit()),
            field(r.parameter_unit),
            field(&r.metric_unit),
        )?;
    }
    Ok(())
}

/// `history.csv`: one row per iteration (gradient) or generation (DE);
/// the objective in `objective_unit`, the violations relative (unit 1).
pub fn write_history(
    w: &mut dyn Write,
    rows: &[HistoryRow],
    objective_unit: &str,
) -> io::Result<()> {
    writeln!(w, "{HISTORY_HEADER}")?;
    let unit = field(objective_unit);
    for r in rows {
        writeln!(
            w,
            "{},{},{},{},{},{unit}",
            r.iteration,
            r.evaluations,
            Num(r.best_objective),
            Num(r.best_violation),
            Num(r.max_violation)
        )?;
    }
    Ok(())
}
