//! Comparison of two models with the same inputs on the same grid: per
//! linear response present in both (matched by name) and per input, the peak in
//! each and the change in percent, `100 (b - a) / a`. The 13-DOF rubber
//! model (a) against the 14-DOF hydraulic one (b) is such a table (see
//! the repository's docs/theory.md).

use super::peak::Peak;
use super::ResponseSolver;
use crate::error::ArgumentError;
use crate::error::Error;
use crate::frequency::check_frequencies;
use crate::model::Model;
use crate::response::{FrequencyResponse, ResponseId};
use crate::solve::SweepOptions;

/// One response and input of a comparison.
#[derive(Debug, Clone, PartialEq)]
pub struct ComparisonRow {
    /// Response name, e.g. `accel:seat.driver`.
    pub response: String,
    /// Input (wheel) name.
    pub input: String,
    /// Unit of the magnitudes, per unit of the input (`(m/s^2)/m`, `N/(N m)`).
    pub unit: &'static str,
    /// Peak in model a.
    pub a: Peak,
    /// Peak in model b.
    pub b: Peak,
    /// `100 (f_b - f_a) / f_a`.
    pub frequency_change_percent: f64,
    /// `100 (|H_b| - |H_a|) / |H_a|`.
    pub magnitude_change_percent: f64,
}

/// A comparison table.
#[derive(Debug, Clone, PartialEq)]
pub struct Comparison {
    /// Name of model a.
    pub a_name: String,
    /// Name of model b.
    pub b_name: String,
    /// Band of the peaks, Hz.
    pub band: (f64, f64),
    /// Rows in model a's response order, inputs innermost.
    pub rows: Vec<ComparisonRow>,
}

impl Comparison {
    /// Column names of the comparison table, in order (the CLI's
    /// `comparison.csv` header and Python's `Comparison.to_pandas()`):
    /// the response, input and unit of a row, the band (Hz), then per model
    /// its name, refined peak frequency (Hz), peak magnitude and whether the
    /// peak lies at a band edge, then the two changes in percent.
    pub const COLUMNS: &'static [&'static str] = &[
        "response",
        "input",
        "unit",
        "band",
        "a_model",
        "a_frequency_hz",
        "a_magnitude",
        "a_at_band_edge",
        "b_model",
        "b_frequency_hz",
        "b_magnitude",
        "b_at_band_edge",
        "frequency_change_percent",
        "magnitude_change_percent",
    ];
}

fn percent(a: f64, b: f64) -> f64 {
    if a == 0.0 {
        if b == 0.0 {
            0.0
        } else {
            f64::INFINITY
        }
    } else {
        100.0 * (b - a) / a
    }
}

/// One model's sweep, for [`compare_sweeps`].
#[derive(Debug, Clone, Copy)]
pub struct Swept<'a> {
    /// Model name.
    pub name: &'a str,
    /// The model's solver (peaks are refined with it).
    pub solver: &'a ResponseSolver,
    /// The sweep, frequencies ascending.
    pub response: &'a FrequencyResponse,
}

/// Compares two sweeps already run on the same grid, peaks in `band`
/// (default: the whole grid of `a`). Both models must have the same inputs
/// (wheels, by name and order); responses are matched by name and those of
/// one model only are left out.
pub fn compare_sweeps(
    a: Swept<'_>,
    b: Swept<'_>,
    band: Option<(f64, f64)>,
) -> Result<Comparison, Error> {
    compare_sweeps_with(a, b, band, SweepOptions::default())
}

/// [`compare_sweeps`], refining peaks serially or in parallel.
fn compare_sweeps_with(
    a: Swept<'_>,
    b: Swept<'_>,
    band: Option<(f64, f64)>,
    options: SweepOptions,
) -> Result<Comparison, Error> {
    let (ra, rb) = (a.response, b.response);
    if ra.frequency_hz != rb.frequency_hz {
        return Err(ArgumentError::new(
            "frequency_hz",
            "both sweeps must use the same frequencies",
        )
        .into());
    }
    let (ia, ib) = (&ra.labels.inputs, &rb.labels.inputs);
    if ia != ib {
        let missing = |x: &[String], y: &[String]| {
            let v: Vec<&str> = x
                .iter()
                .filter(|n| !y.contains(n))
                .map(String::as_str)
                .collect();
            if v.is_empty() {
                "none".to_string()
            } else {
                v.join(", ")
            }
        };
        let detail = if ia.len() == ib.len() && ia.iter().all(|n| ib.contains(n)) {
            "the same inputs in another order".to_string()
        } else {
            format!(
                "missing in `{}`: {}; missing in `{}`: {}",
                b.name,
                missing(ia, ib),
                a.name,
                missing(ib, ia)
            )
        };
        return Err(ArgumentError::new(
            "inputs",
            format!("both models must have the same inputs (wheels, then excitations) in the same order: {detail}"),
        )
        .into());
    }
    let f = &ra.frequency_hz;
    let band = band.unwrap_or((
        f.iter().copied().fold(f64::INFINITY, f64::min),
        f.iter().copied().fold(0.0, f64::max),
    ));
    // Every linear response of a that b has too (an isolation, a ratio,
    // has no peak to compare), each input innermost.
    let mut pairs = Vec::new();
    for id_a in ra.response_ids().into_iter().filter(ResponseId::is_linear) {
        if let Ok(id_b) = ResponseId::parse(&id_a.name(&ra.labels), &rb.labels) {
            pairs.push((id_a, id_b));
        }
    }
    let inputs = ra.labels.inputs.len();
    let requests = |side: fn(&(ResponseId, ResponseId)) -> ResponseId| -> Vec<(ResponseId, usize)> {
        pairs
            .iter()
            .flat_map(|p| (0..inputs).map(move |i| (side(p), i)))
            .collect()
    };
    let peaks_a = a.solver.find_peaks(ra, &requests(|p| p.0), band, options)?;
    let peaks_b = b.solver.find_peaks(rb, &requests(|p| p.1), band, options)?;
    let rows = requests(|p| p.0)
        .into_iter()
        .zip(peaks_a.into_iter().zip(peaks_b))
        .map(|((id_a, i), (pa, pb))| ComparisonRow {
            response: id_a.name(&ra.labels),
            input: ra.labels.inputs[i].clone(),
            unit: id_a
                .quantity(&ra.labels)
                .per_input(ra.labels.input_kinds[i]),
            a: pa,
            b: pb,
            frequency_change_percent: percent(pa.frequency_hz, pb.frequency_hz),
            magnitude_change_percent: percent(pa.magnitude, pb.magnitude),
        })
        .collect();
    Ok(Comparison {
        a_name: a.name.to_string(),
        b_name: b.name.to_string(),
        band,
        rows,
    })
}

/// Compares `a` and `b` on `frequency_hz` (ascending), peaks in `band`
/// (default: the whole grid): sweeps both (each through its FRF body when
/// it has one, [`ResponseSolver::of`]), then [`compare_sweeps`].
pub fn compare(
    a: &Model,
    b: &Model,
    frequency_hz: &[f64],
    band: Option<(f64, f64)>,
    options: SweepOptions,
) -> Result<Comparison, Error> {
    check_frequencies(frequency_hz)?;
    let (sa, sb) = (ResponseSolver::of(a)?, ResponseSolver::of(b)?);
    let (ra, rb) = (
        sa.sweep(frequency_hz, options)?,
        sb.sweep(frequency_hz, options)?,
    );
    compare_sweeps_with(
        Swept {
            name: a.name(),
            solver: &sa,
            response: &ra,
        },
        Swept {
            name: b.name(),
            solver: &sb,
            response: &rb,
        },
        band,
        options,
    )
}
