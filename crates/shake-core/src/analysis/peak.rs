//! Peaks: the frequency and magnitude of the largest response in a band,
//! refined off the grid by evaluating the model itself.
//!
//! The grid maximum brackets the peak between its neighbours (or the band
//! edges); Brent's search on `|H(f)|` (golden section with parabolic
//! steps), solving the model at each trial frequency for the one asked
//! input and forming the one asked response, narrows the bracket to [`PEAK_TOLERANCE_HZ`] (or a few ulps of
//! the frequency, whichever is wider) in at most [`MAX_PEAK_ITERATIONS`]
//! steps. The result therefore does not depend on the grid step, as long as
//! the grid resolves which resonance is the largest.

use crate::error::{ArgumentError, Error, Hz};
use crate::frequency::check_frequencies;
use crate::response::{FrequencyResponse, ResponseId};
use crate::solve::{Solver, SweepOptions, Workspace};
use rayon::prelude::*;

/// The default band for peaks, Hz: the engine-shake range (body and
/// powertrain resonances of a passenger car). CLI and Python use it.
pub const DEFAULT_PEAK_BAND_HZ: (f64, f64) = (4.0, 25.0);

/// Width of the final bracket of a refined peak, Hz (or a few ulps of the
/// frequency, when that is wider: see [`MAX_PEAK_ITERATIONS`]).
pub const PEAK_TOLERANCE_HZ: f64 = 1e-7;

/// Most search steps of one refinement (one model evaluation each). A
/// golden-section step narrows the bracket by 0.618, so 200 steps take any
/// bracket of accepted frequencies (<= 1e12 Hz wide) far below
/// `PEAK_TOLERANCE_HZ`; the cap only guarantees an end when rounding stops
/// the bracket from narrowing.
pub const MAX_PEAK_ITERATIONS: usize = 200;

/// The bracket width at which refinement stops: [`PEAK_TOLERANCE_HZ`], or
/// 16 ulps of the larger end when that is wider (above about 3e7 Hz, where
/// f64 cannot resolve 1e-7 Hz within a few ulps).
fn tolerance(a: f64, b: f64) -> f64 {
    PEAK_TOLERANCE_HZ.max(16.0 * f64::EPSILON * a.abs().max(b.abs()))
}

/// A refined peak.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Peak {
    /// Hz.
    pub frequency_hz: f64,
    /// |response|, in the response's unit.
    pub magnitude: f64,
    /// True when the largest value is at an edge of the band (no resonance inside).
    pub at_band_edge: bool,
    /// Model evaluations the refinement made (the work done: bounded by
    /// [`MAX_PEAK_ITERATIONS`] + 4).
    pub evaluations: usize,
}

/// Checks a band `(lo, hi)`: finite, `0 <= lo < hi`.
pub fn check_band(band: (f64, f64)) -> Result<(), ArgumentError> {
    let (lo, hi) = band;
    if !(lo.is_finite() && hi.is_finite() && lo >= 0.0 && lo < hi) {
        return Err(ArgumentError::new(
            "band",
            format!(
                "must be finite with 0 <= low < high Hz, got ({}, {})",
                Hz(lo),
                Hz(hi)
            ),
        ));
    }
    Ok(())
}

/// A frequency grid and a band checked for peak searches, ready for any
/// number of refinements: the one refinement of the direct and the modal
/// paths (same bracket, same tolerance), on any `|H(f)|`.
#[derive(Debug, Clone, Copy)]
pub struct PeakGrid<'a> {
    f: &'a [f64],
    lo: f64,
    hi: f64,
    /// First and last grid index inside the band.
    first: usize,
    last: usize,
}

impl<'a> PeakGrid<'a> {
    /// Checks the grid `frequency_hz` (at least two frequencies, valid,
    /// strictly ascending) and `band` (inside the grid's range to 1e-9 of
    /// a mean step, holding at least one grid frequency).
    pub fn new(frequency_hz: &'a [f64], band: (f64, f64)) -> Result<Self, ArgumentError> {
        let (lo, hi) = band;
        let f = frequency_hz;
        if f.len() < 2 {
            return Err(ArgumentError::new(
                "frequency_hz",
                format!(
                    "a peak needs a grid of at least two frequencies, got {}",
                    f.len()
                ),
            ));
        }
        check_frequencies(f)?;
        if f.windows(2).any(|w| w[1] <= w[0]) {
            return Err(ArgumentError::new(
                "frequency_hz",
                "peaks need strictly ascending frequencies",
            ));
        }
        // The grid first: a caller's default band made from a bad grid is
        // not blamed.
        check_band(band)?;
        let (g0, g1) = (f[0], f[f.len() - 1]);
        // Slack of 1e-9 mean steps: a band given as the grid's written ends
        // passes although the grid's last point carries rounding.
        let slack = 1e-9 * (g1 - g0) / (f.len() - 1) as f64;
        if lo < g0 - slack || hi > g1 + slack {
            return Err(ArgumentError::new(
                "band",
                format!(
                    "{}..{} Hz is not inside the grid's range {}..{} Hz",
                    Hz(lo),
                    Hz(hi),
                    Hz(g0),
                    Hz(g1)
                ),
            ));
        }
        let (lo, hi) = (lo.max(g0), hi.min(g1));
        let first = f.partition_point(|&x| x < lo);
        let end = f.partition_point(|&x| x <= hi);
        if first >= end {
            return Err(ArgumentError::new(
                "band",
                format!("no frequency of the grid lies in {}..{} Hz", Hz(lo), Hz(hi)),
            ));
        }
        Ok(Self {
            f,
            lo,
            hi,
            first,
            last: end - 1,
        })
    }

    /// The grid.
    pub fn frequency_hz(&self) -> &'a [f64] {
        self.f
    }

    /// The grid indices in the band, `first..end` (the ones
    /// [`PeakGrid::refine`] reads).
    pub fn band_indices(&self) -> (usize, usize) {
        (self.first, self.last + 1)
    }

    /// The refined peak of `|H|`: `grid(i)` is `|H|` at grid frequency `i`
    /// (only the indices in the band are read), `eval(f)` is `|H(f)|` at
    /// any frequency of the band (the model solved there). The grid maximum
    /// brackets the peak between its neighbours (or the band edges); Brent's
    /// search narrows the bracket (module docs). Allocates nothing.
    pub fn refine<E>(
        &self,
        grid: impl Fn(usize) -> f64,
        mut eval: impl FnMut(f64) -> Result<f64, E>,
    ) -> Result<Peak, E> {
        let PeakGrid {
            f,
            lo,
            hi,
            first,
            last,
        } = *self;
        let best = (first..=last)
            .max_by(|&a, &b| grid(a).total_cmp(&grid(b)))
            .expect("band is not empty");
        let left = if best == first { lo } else { f[best - 1] };
        let right = if best == last { hi } else { f[best + 1] };

        let mut evaluations = 0;
        let mut eval = |freq: f64| -> Result<f64, E> {
            evaluations += 1;
            eval(freq)
        };

        let (x, fx) = brent_max(left, right, &mut eval)?;
        let low = if best == first {
            Some((lo, eval(lo)?))
        } else {
            None
        };
        let high = if best == last {
            Some((hi, eval(hi)?))
        } else {
            None
        };
        let candidates = [Some((x, fx)), Some((f[best], grid(best))), low, high];
        let (frequency_hz, magnitude) = candidates
            .into_iter()
            .flatten()
            .max_by(|x, y| x.1.total_cmp(&y.1))
            .expect("candidates are not empty");
        let edge = 10.0 * tolerance(lo, hi);
        Ok(Peak {
            frequency_hz,
            magnitude,
            at_band_edge: (frequency_hz - lo).abs() < edge || (hi - frequency_hz).abs() < edge,
            evaluations,
        })
    }
}

/// The refined peak of `|H|` in `band` from its values `magnitude` on the
/// grid `frequency_hz` and `eval(f) = |H(f)|` (see [`PeakGrid::refine`]):
/// the refinement of [`find_peak`] on any response, e.g. a modal one.
pub fn refine_with<E: From<ArgumentError>>(
    frequency_hz: &[f64],
    magnitude: &[f64],
    band: (f64, f64),
    eval: impl FnMut(f64) -> Result<f64, E>,
) -> Result<Peak, E> {
    let grid = PeakGrid::new(frequency_hz, band)?;
    if magnitude.len() != frequency_hz.len() {
        return Err(ArgumentError::new(
            "magnitude",
            format!(
                "{} values for a grid of {} frequencies",
                magnitude.len(),
                frequency_hz.len()
            ),
        )
        .into());
    }
    grid.refine(|i| magnitude[i], eval)
}

/// Checks that `solver` made `r` and the grid and band (see [`PeakGrid::new`]).
fn search<'a>(
    solver: &Solver,
    r: &'a FrequencyResponse,
    band: (f64, f64),
) -> Result<PeakGrid<'a>, Error> {
    if solver.outputs().labels() != &r.labels {
        return Err(ArgumentError::new(
            "solver",
            "the solver's outputs differ from the response's (a solver of another model, or with other output maps); refine with the solver that made the sweep",
        )
        .into());
    }
    Ok(PeakGrid::new(&r.frequency_hz, band)?)
}

/// The peak of `response` for input `input` in `band` (Hz, inclusive), from
/// the sweep `r` of `solver`'s model (its frequencies ascending, at least
/// two). The band must lie inside the grid's range (to 1e-9 of a mean
/// step); the solver must be the one whose outputs `r` holds.
pub fn find_peak(
    solver: &Solver,
    r: &FrequencyResponse,
    response: ResponseId,
    input: usize,
    band: (f64, f64),
) -> Result<Peak, Error> {
    let search = search(solver, r, band)?;
    solver.check_request(response, input)?;
    refine(solver, r, &search, response, input, &mut solver.workspace())
}

/// [`find_peak`] for each `(response, input)` of `requests`, in order: the
/// arguments are checked once and each thread reuses one workspace, so the
/// cost is the refinements' solves alone (spread over rayon's pool when
/// `options.parallel`). The first failing request's error, in order.
pub fn find_peaks(
    solver: &Solver,
    r: &FrequencyResponse,
    requests: &[(ResponseId, usize)],
    band: (f64, f64),
    options: SweepOptions,
) -> Result<Vec<Peak>, Error> {
    let search = search(solver, r, band)?;
    for &(response, input) in requests {
        solver.check_request(response, input)?;
    }
    let one = |ws: &mut Workspace, &(response, input): &(ResponseId, usize)| {
        refine(solver, r, &search, response, input, ws)
    };
    if options.parallel {
        requests
            .par_iter()
            .with_min_len(16)
            .map_init(|| solver.workspace(), one)
            .collect()
    } else {
        let mut ws = solver.workspace();
        requests.iter().map(|q| one(&mut ws, q)).collect()
    }
}

/// One refinement by the direct solve (arguments checked by the caller):
/// each trial solves the one asked input and forms the one asked response,
/// so the cost does not grow with the model's other inputs and outputs.
fn refine(
    solver: &Solver,
    r: &FrequencyResponse,
    search: &PeakGrid<'_>,
    response: ResponseId,
    input: usize,
    ws: &mut Workspace,
) -> Result<Peak, Error> {
    search.refine(
        |i| r.value(response, i, input).norm(),
        |freq| -> Result<f64, Error> { Ok(solver.value_at(freq, response, input, ws)?.norm()) },
    )
}

/// The fraction of a bracket a golden-section step moves into its larger
/// part, `(3 - sqrt 5) / 2`.
const GOLDEN_FRACTION: f64 = 0.381_966_011_250_105;

/// A trial point and the value of the function minimised there.
#[derive(Debug, Clone, Copy)]
struct Sample {
    at: f64,
    value: f64,
}

/// The vertex of the parabola through `a`, `b` and `c`, as the step from
/// `a` (numerator, denominator), or None when the three are collinear.
fn parabola_step(a: Sample, b: Sample, c: Sample) -> Option<(f64, f64)> {
    let ab = (a.at - b.at) * (a.value - c.value);
    let ac = (a.at - c.at) * (a.value - b.value);
    let numerator = (a.at - c.at) * ac - (a.at - b.at) * ab;
    let denominator = 2.0 * (ac - ab);
    (denominator != 0.0).then_some((-numerator, denominator))
}

/// The maximum of `g` on `[lo, hi]` by Brent's method (R. P. Brent,
/// *Algorithms for Minimization without Derivatives*, 1973, ch. 5): each
/// step is the vertex of the parabola through the three best points when
/// that lies inside the bracket and moves less than half the step before
/// last, and a golden-section step into the larger part of the bracket
/// otherwise; no trial comes closer than a quarter of [`tolerance`] to the
/// best point. The bracket narrows to [`tolerance`] in at most
/// [`MAX_PEAK_ITERATIONS`] steps, one evaluation each; near a smooth peak
/// the parabolic steps converge superlinearly (a dozen evaluations where
/// golden section alone takes forty). Returns the best point and its value.
fn brent_max<E>(
    mut lo: f64,
    mut hi: f64,
    g: &mut impl FnMut(f64) -> Result<f64, E>,
) -> Result<(f64, f64), E> {
    // Minimise -g over samples: the best, the second best and the one
    // before it (the parabola's three points).
    let mut eval = |at: f64| -> Result<Sample, E> { Ok(Sample { at, value: -g(at)? }) };
    let mut best = eval(lo + GOLDEN_FRACTION * (hi - lo))?;
    let (mut second, mut third) = (best, best);
    // The last step and the one before it.
    let (mut step, mut step_before) = (0.0f64, 0.0f64);
    for _ in 0..MAX_PEAK_ITERATIONS {
        let middle = 0.5 * (lo + hi);
        let near = 0.25 * tolerance(lo, hi);
        if (best.at - middle).abs() + 0.5 * (hi - lo) <= 2.0 * near {
            break;
        }
        let golden_step = |at: f64| {
            let gap = if at >= middle { lo - at } else { hi - at };
            (gap, GOLDEN_FRACTION * gap)
        };
        let parabolic = (step_before.abs() > near)
            .then(|| parabola_step(best, second, third))
            .flatten()
            .map(|(p, q)| if q < 0.0 { (-p, -q) } else { (p, q) })
            .filter(|&(p, q)| {
                // Inside the bracket, and less than half the step before last.
                p.abs() < (0.5 * q * step_before).abs()
                    && p > q * (lo - best.at)
                    && p < q * (hi - best.at)
            });
        let this_step = match parabolic {
            Some((p, q)) => {
                step_before = step;
                let d = p / q;
                let at = best.at + d;
                // Not closer than `near` to a bracket end.
                if at - lo < 2.0 * near || hi - at < 2.0 * near {
                    near.copysign(middle - best.at)
                } else {
                    d
                }
            }
            None => {
                let (gap, d) = golden_step(best.at);
                step_before = gap;
                d
            }
        };
        step = this_step;
        let at = best.at
            + if step.abs() >= near {
                step
            } else {
                near.copysign(step)
            };
        let trial = eval(at)?;
        if trial.value <= best.value {
            // The trial is the new best: the bracket closes on the old best's far side.
            if trial.at >= best.at {
                lo = best.at;
            } else {
                hi = best.at;
            }
            third = second;
            second = best;
            best = trial;
        } else {
            if trial.at < best.at {
                lo = trial.at;
            } else {
                hi = trial.at;
            }
            if trial.value <= second.value || second.at == best.at {
                third = second;
                second = trial;
            } else if trial.value <= third.value || third.at == best.at || third.at == second.at {
                third = trial;
            }
        }
    }
    Ok((best.at, -best.value))
}
