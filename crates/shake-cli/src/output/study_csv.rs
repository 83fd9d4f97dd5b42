//! The CSV files of `shake-cli study`: the designs with their metrics, the
//! sensitivities, the optimiser's history. Numbers exact (round-trip).

use super::format::{field, Num};
use shake_core::study::optimize::HistoryRow;
use std::io::{self, Write};

/// Last column of `designs.csv`: empty, or why the design failed.
pub const ERROR_COLUMN: &str = "error";
/// Header of `sensitivity.csv`.
pub const SENSITIVITY_HEADER: &str =
    "metric,parameter,parameter_value,metric_value,derivative,elasticity,derivative_unit";
/// Header of `history.csv`.
pub const HISTORY_HEADER: &str =
    "iteration,evaluations,best_objective,best_violation,max_violation";

/// `designs.csv`: `design`, one column per parameter path (SI), one per
/// metric name, then `error`; `values` row-major n x n_params, `metrics`
/// n x n_metrics (NaN in failed rows), `errors[i]` the failure of row i.
pub fn write_designs(
    w: &mut dyn Write,
    params: &[String],
    metrics: &[String],
    values: &[f64],
    metric_values: &[f64],
    errors: &[Option<String>],
) -> io::Result<()> {
    let mut header = vec!["design".to_string()];
    header.extend(params.iter().map(|p| field(p).into_owned()));
    header.extend(metrics.iter().map(|m| field(m).into_owned()));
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
    /// Its unit: metric unit per parameter unit.
    pub derivative_unit: String,
}

/// `sensitivity.csv`: elasticity = derivative x parameter / metric.
pub fn write_sensitivity(w: &mut dyn Write, rows: &[SensitivityRow]) -> io::Result<()> {
    writeln!(w, "{SENSITIVITY_HEADER}")?;
    for r in rows {
        let elasticity = r.derivative * r.parameter_value / r.metric_value;
        writeln!(
            w,
            "{},{},{},{},{},{},{}",
            field(&r.metric),
            field(&r.parameter),
            Num(r.parameter_value),
            Num(r.metric_value),
            Num(r.derivative),
            Num(elasticity),
            field(&r.derivative_unit)
        )?;
    }
    Ok(())
}

/// `history.csv`: one row per iteration (gradient) or generation (DE).
pub fn write_history(w: &mut dyn Write, rows: &[HistoryRow]) -> io::Result<()> {
    writeln!(w, "{HISTORY_HEADER}")?;
    for r in rows {
        writeln!(
            w,
            "{},{},{},{},{}",
            r.iteration,
            r.evaluations,
            Num(r.best_objective),
            Num(r.best_violation),
            Num(r.max_violation)
        )?;
    }
    Ok(())
}
