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

/// Brent's method (golden-section steps with parabolic interpolation) for
/// the maximum of `g` on `[a, b]`: the bracket narrows to [`tolerance`] in
/// at most [`MAX_PEAK_ITERATIONS`] steps, one evaluation each; near a
/// smooth peak the parabolic steps converge superlinearly, so a resonance
/// takes a dozen evaluations where golden section alone takes forty.
/// Returns the best point and its value.
fn brent_max<E>(
    mut a: f64,
    mut b: f64,
    g: &mut impl FnMut(f64) -> Result<f64, E>,
) -> Result<(f64, f64), E> {
    const CGOLD: f64 = 0.381_966_011_250_105; // (3 - sqrt 5) / 2
                                              // Minimise -g.
    let mut x = a + CGOLD * (b - a);
    let (mut w, mut v) = (x, x);
    let mut fx = -g(x)?;
    let (mut fw, mut fv) = (fx, fx);
    let (mut d, mut e) = (0.0f64, 0.0f64);
    for _ in 0..MAX_PEAK_ITERATIONS {
        let xm = 0.5 * (a + b);
        let tol1 = 0.25 * tolerance(a, b);
        let tol2 = 2.0 * tol1;
        if (x - xm).abs() <= tol2 - 0.5 * (b - a) {
            break;
        }
        let golden = |x: f64| if x >= xm { a - x } else { b - x };
        if e.abs() > tol1 {
            let r = (x - w) * (fx - fv);
            let q = (x - v) * (fx - fw);
            let mut p = (x - v) * q - (x - w) * r;
            let mut q = 2.0 * (q - r);
            if q > 0.0 {
                p = -p;
            }
            q = q.abs();
            let e_old = e;
            e = d;
            if p.abs() >= (0.5 * q * e_old).abs() || p <= q * (a - x) || p >= q * (b - x) {
                e = golden(x);
                d = CGOLD * e;
            } else {
                d = p / q;
                let u = x + d;
                if u - a < tol2 || b - u < tol2 {
                    d = tol1.copysign(xm - x);
                }
            }
        } else {
            e = golden(x);
            d = CGOLD * e;
        }
        let u = if d.abs() >= tol1 {
            x + d
        } else {
            x + tol1.copysign(d)
        };
        let fu = -g(u)?;
        if fu <= fx {
            if u >= x {
                a = x;
            } else {
                b = x;
            }
            (v, fv) = (w, fw);
            (w, fw) = (x, fx);
            (x, fx) = (u, fu);
        } else {
            if u < x {
                a = u;
            } else {
                b = u;
            }
            if fu <= fw || w == x {
                (v, fv) = (w, fw);
                (w, fw) = (u, fu);
            } else if fu <= fv || v == x || v == w {
                (v, fv) = (u, fu);
            }
        }
    }
    Ok((x, -fx))
}
