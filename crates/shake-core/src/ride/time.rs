//! Ride in the time domain: a road realisation (random, from any spectral
//! road, or a measured profile) run at a speed, and the response of any
//! output by the FRFs on the FFT grid, unweighted and frequency-weighted.
//!
//! **Grid.** `n = round(duration / dt)` samples `t_m = m dt`, at most
//! [`MAX_TIME_SAMPLES`]. The FFT grid of an `N`-point record is
//! `f_k = k / (N dt)`, `k = 0..=N/2`. A signal is held as one-sided complex
//! amplitudes `R_k`, `x(t) = sum_k Re(R_k e^(j 2 pi f_k t))`; a response is
//! `R_k = sum_i H_i(f_k) U_ik` over the wheels' input amplitudes `U_ik` (the
//! exact periodic steady state of the record), weighted by `W(f_k) R_k`.
//!
//! **Random road** (`N = n`, a periodic record). Per frequency `0 < f_k <
//! N / 2` and line `l`, `xi_lk = a + j b` with `a`, `b` independent standard
//! normal; the lines are correlated by the lower Cholesky factor `L` of the
//! coherence matrix `Gamma_lm = g(f_k / v, |y_l - y_m|)` (semi-definite
//! factor: a zero pivot drops its column), `C_lk = sqrt(G(f_k) df) (L
//! xi_k)_l`, `df = 1 / (N dt)`, so `E[C_l C_m^*] = 2 G df Gamma_lm`; and wheel
//! `i` on line `l(i)` gets `U_ik = C_l(i)k exp(-j 2 pi f_k x_i / v)` (its
//! delay `x_i / v`, circular within the record). The DC and Nyquist terms
//! are zero. It is a sample of the Gaussian process of the spectral ride's
//! `S_ij` on the FFT grid: the expected mean square of a response is
//! `sum_k S_r(f_k) df` and, as `|R_k|^2` is exponentially distributed, the
//! relative standard error of the record's mean square is
//! `sqrt(sum_k S_r,k^2) / sum_k S_r,k` (about `1 / sqrt(B T)` for a response
//! of bandwidth `B`); the RMS's is half that. Random numbers: ChaCha8
//! (`rand_chacha`) seeded by `seed_from_u64(seed)`, uniform `u = (bits >>
//! 11) 2^-53`, normals by Box-Muller (`a, b = sqrt(-2 ln u1) (cos, sin)(2 pi
//! u2)`, `u1 = 1 - u`), drawn in the order frequency, then line. The random
//! stream is the same on every platform; the road's values agree across
//! platforms to rounding (the math library's `ln`, `sin`, `cos`).
//!
//! **Measured profile.** Wheel `i` is at distance `d_0 + (x_max - x_i) + v t`
//! (the rearmost wheel starts at the profile's first point); its line's
//! height (left, right; a centre wheel the mean of both) is interpolated
//! linearly at each sample, so the profile may be sampled non-uniformly. The
//! record must fit: `duration <= (L - span) / v` with `L` the profile's
//! length and `span` the wheelbase. The inputs are extended by their mirror
//! image about the first and the last sample (`N = 2 (n - 1)`: continuous
//! at both joints, no jump), and the first `n` samples of the periodic
//! response are reported. The response near either end is that of the
//! vehicle arriving from the mirrored road (a cosine road symmetric about
//! both ends, as a whole number of half-waves, gives the exact steady state).
//!
//! **Metrics** (ISO 2631-1), with `a_w` the weighted signal: RMS of the
//! unweighted signal; weighted RMS; MTVV, the largest running RMS of `a_w`
//! over [`MTVV_WINDOW_S`] (linear integration; the whole record when
//! shorter); VDV `(sum a_w^4 dt)^(1/4)`, m/s^1.75 for an acceleration; crest
//! factor `max |a_w| / a_w,rms`.

use super::coherence::Coherence;
use super::layout::{Side, WheelLayout};
use super::road::{check_speed, Profile, Road};
use super::weighting::Weighting;
use crate::error::{ArgumentError, Error, Hz};
use crate::frequency::MAX_FREQUENCY_HZ;
use crate::response::{Labels, OutputMaps, ResponseId};
use crate::solve::Solver;
use ndarray::Array2;
use num_complex::Complex64;
use rand_chacha::ChaCha8Rng;
use rand_core::{Rng, SeedableRng};
use rayon::prelude::*;
use std::f64::consts::TAU;
use std::ops::ControlFlow;
use std::sync::atomic::{AtomicBool, Ordering};

/// Most samples of one time history (2^22: 70 min at 1 ms).
pub const MAX_TIME_SAMPLES: usize = 1 << 22;
/// Integration time of the MTVV's running RMS, s.
pub const MTVV_WINDOW_S: f64 = 1.0;

/// Ride metrics of one signal (its unit: m/s^2 for an acceleration).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RideMetrics {
    /// RMS of the unweighted signal.
    pub rms: f64,
    /// RMS of the weighted signal.
    pub weighted_rms: f64,
    /// Maximum transient vibration value: largest 1 s running RMS of the weighted signal.
    pub mtvv: f64,
    /// Vibration dose value `(int a_w^4 dt)^(1/4)` (m/s^1.75 for an acceleration).
    pub vdv: f64,
    /// `max |a_w| / a_w,rms` (0 for a zero signal).
    pub crest_factor: f64,
}

impl RideMetrics {
    /// The metrics of samples `a` and their weighted form `a_w`, spaced `dt_s` (s).
    pub fn from_signals(a: &[f64], a_w: &[f64], dt_s: f64) -> Self {
        let ms = |x: &[f64]| x.iter().map(|v| v * v).sum::<f64>() / x.len().max(1) as f64;
        let weighted_rms = ms(a_w).sqrt();
        let window = ((MTVV_WINDOW_S / dt_s).round() as usize).clamp(1, a_w.len().max(1));
        let mut run = 0.0;
        let mut best = 0.0f64;
        for (m, v) in a_w.iter().enumerate() {
            run += v * v;
            if m >= window {
                run -= a_w[m - window] * a_w[m - window];
            }
            if m + 1 >= window {
                best = best.max(run.max(0.0) / window as f64);
            }
        }
        let peak = a_w.iter().fold(0.0f64, |p, v| p.max(v.abs()));
        Self {
            rms: ms(a).sqrt(),
            weighted_rms,
            mtvv: best.sqrt(),
            vdv: (a_w.iter().map(|v| v.powi(4)).sum::<f64>() * dt_s).powf(0.25),
            crest_factor: if weighted_rms > 0.0 {
                peak / weighted_rms
            } else {
                0.0
            },
        }
    }
}

/// A ride time history: the wheels' inputs and the DOF response on the
/// FFT grid, from which any output is formed.
#[derive(Debug, Clone)]
pub struct TimeHistory {
    /// Sample times, s, from 0, spaced `dt_s`.
    pub time_s: Vec<f64>,
    /// Sample spacing, s.
    pub dt_s: f64,
    /// Speed, m/s.
    pub speed_m_s: f64,
    /// The seed of a random road (`None` for a measured profile).
    pub seed: Option<u64>,
    /// The road.
    pub road: Road,
    /// The lateral coherence of a random road's lines.
    pub coherence: Coherence,
    /// Wheel (road input) names, axis 1 of `input_m`.
    pub wheels: Vec<String>,
    /// The road displacement under each wheel, (n_time, n_wheels), m.
    pub input_m: Array2<f64>,
    /// The FFT grid, Hz (`k / (N dt)`, `k = 0..=N/2`).
    pub fft_frequency_hz: Vec<f64>,
    n_fft: usize,
    /// DOF amplitudes per FFT frequency, (n_fft_freq, n_dof).
    q: Array2<Complex64>,
    maps: OutputMaps,
}

/// The number of samples for `duration_s` at `dt_s`, checked.
pub fn time_samples(duration_s: f64, dt_s: f64) -> Result<usize, ArgumentError> {
    if !(dt_s.is_finite() && dt_s > 0.0) || 0.5 / dt_s > MAX_FREQUENCY_HZ {
        return Err(ArgumentError::new(
            "dt_s",
            format!(
                "{} s: the time step must be finite and > 0, with a Nyquist frequency of at most {} Hz",
                Hz(dt_s),
                Hz(MAX_FREQUENCY_HZ)
            ),
        ));
    }
    if !(duration_s.is_finite() && duration_s > 0.0) {
        return Err(ArgumentError::new(
            "duration_s",
            format!("{} s: the duration must be finite and > 0", Hz(duration_s)),
        ));
    }
    let n = (duration_s / dt_s).round();
    if n > MAX_TIME_SAMPLES as f64 {
        return Err(ArgumentError::new(
            "duration_s",
            format!(
                "{} s at {} s steps is {n:e} samples, more than the {MAX_TIME_SAMPLES} allowed: \
                 shorten the record or take a longer time step",
                Hz(duration_s),
                Hz(dt_s)
            ),
        ));
    }
    if n < 2.0 {
        return Err(ArgumentError::new(
            "duration_s",
            format!(
                "{} s at {} s steps is fewer than two samples",
                Hz(duration_s),
                Hz(dt_s)
            ),
        ));
    }
    Ok(n as usize)
}

/// The longest record a measured `profile` gives at `speed_m_s` for wheels
/// spanning `span_m` (m): `(L - span) / v`, s. Errors: a bad speed, a
/// profile no longer than the span.
pub fn profile_duration_s(
    profile: &Profile,
    span_m: f64,
    speed_m_s: f64,
) -> Result<f64, ArgumentError> {
    check_speed(speed_m_s)?;
    let length = profile.length_m();
    if length <= span_m {
        return Err(ArgumentError::new(
            "road",
            format!(
                "the profile is {} m long, not longer than the wheelbase {} m",
                Hz(length),
                Hz(span_m)
            ),
        ));
    }
    Ok((length - span_m) / speed_m_s)
}

fn out_of_memory(bytes: usize) -> Error {
    Error::OutOfMemory {
        bytes: bytes as u128,
        advice: crate::error::OOM_TIME_HISTORY,
    }
}

/// A vector of `len` copies of `value`, allocated fallibly.
fn try_vec<T: Clone>(len: usize, value: T) -> Result<Vec<T>, Error> {
    crate::memory::try_vec(len, value, crate::error::OOM_TIME_HISTORY)
}

/// Bytes a time history of `n` samples on an `n_fft`-point FFT takes at
/// its peak, for `nd` DOFs and `nw` wheels: the DOF and input amplitudes,
/// the input histories, and the FFT's buffers (planner and signal).
fn peak_bytes(n: usize, n_fft: usize, nd: usize, nw: usize) -> usize {
    let nk = n_fft / 2 + 1;
    let c = std::mem::size_of::<Complex64>();
    let terms = [
        nk.saturating_mul(nd).saturating_mul(c),
        nk.saturating_mul(nw).saturating_mul(c),
        n.saturating_mul(nw + 2).saturating_mul(8),
        n_fft.saturating_mul(4).saturating_mul(c),
    ];
    terms.iter().fold(0usize, |a, &b| a.saturating_add(b))
}

/// Refuses, as [`Error::OutOfMemory`], a time history that could not be
/// held: `bytes` are reserved once (and released) before any work, so that
/// running out of memory is an error at the start, not an abort half-way
/// (the FFT library allocates its own buffers infallibly).
fn probe_memory(bytes: usize) -> Result<(), Error> {
    crate::memory::probe(bytes as u128, crate::error::OOM_TIME_HISTORY)
}

/// An all-zero array allocated fallibly.
fn try_zeros<T: Clone + Default>(rows: usize, cols: usize) -> Result<Array2<T>, Error> {
    let len = rows
        .checked_mul(cols)
        .ok_or_else(|| out_of_memory(usize::MAX))?;
    let mut v = Vec::new();
    v.try_reserve_exact(len)
        .map_err(|_| out_of_memory(len.saturating_mul(std::mem::size_of::<T>())))?;
    v.resize(len, T::default());
    Ok(Array2::from_shape_vec((rows, cols), v).expect("shape matches length"))
}

/// Lower semi-definite Cholesky factor of a small symmetric matrix (a zero
/// or negative pivot, from rounding of a singular matrix, drops its column).
fn cholesky_psd(a: &[Vec<f64>]) -> Vec<Vec<f64>> {
    let n = a.len();
    let mut l = vec![vec![0.0; n]; n];
    for j in 0..n {
        let d = a[j][j] - (0..j).map(|k| l[j][k] * l[j][k]).sum::<f64>();
        if d <= 1e-12 * a[j][j].abs().max(1e-300) {
            continue;
        }
        let ljj = d.sqrt();
        l[j][j] = ljj;
        for i in j + 1..n {
            let s = a[i][j] - (0..j).map(|k| l[i][k] * l[j][k]).sum::<f64>();
            l[i][j] = s / ljj;
        }
    }
    l
}

/// One standard complex normal `a + j b` (see the module docs).
fn complex_normal(rng: &mut ChaCha8Rng) -> Complex64 {
    let u = |rng: &mut ChaCha8Rng| (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64);
    let u1 = 1.0 - u(rng); // (0, 1]
    let u2 = u(rng);
    Complex64::from_polar((-2.0 * u1.ln()).sqrt(), TAU * u2)
}

/// Frequencies between two polls of the control callback outside the
/// solves (drawing the road, transforms), so that a stop is prompt there too.
const POLL_EVERY: usize = 4096;

/// `Err(Interrupted)` when `control` says stop (polled with no progress).
fn poll(control: Control<'_>) -> Result<(), Error> {
    match control(0) {
        ControlFlow::Break(()) => Err(Error::Interrupted),
        ControlFlow::Continue(()) => Ok(()),
    }
}

/// The control callback of a controlled time history.
type Control<'a> = &'a (dyn Fn(usize) -> ControlFlow<()> + Sync);

/// One-sided amplitudes `U` (n_fft_freq, n_wheels) of a random realisation.
#[allow(clippy::too_many_arguments)] // the run's fields and its control
fn random_inputs(
    layout: &WheelLayout,
    road: &Road,
    speed_m_s: f64,
    n_fft: usize,
    dt_s: f64,
    seed: u64,
    coherence: Coherence,
    control: Control<'_>,
) -> Result<Array2<Complex64>, Error> {
    let nk = n_fft / 2 + 1;
    let (nw, nl) = (layout.n_wheels(), layout.lines.len());
    let mut u = try_zeros(nk, nw)?;
    let df = 1.0 / (n_fft as f64 * dt_s);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let w = road.waviness();
    let mut gamma = vec![vec![0.0; nl]; nl];
    let mut xi = vec![Complex64::new(0.0, 0.0); nl];
    let mut c = vec![Complex64::new(0.0, 0.0); nl];
    for k in 1..nk {
        if 2 * k == n_fft {
            break; // Nyquist term zero
        }
        if k % POLL_EVERY == 0 {
            poll(control)?;
        }
        let f = k as f64 * df;
        for x in xi.iter_mut() {
            *x = complex_normal(&mut rng);
        }
        let g = road.temporal_psd(f, speed_m_s)?;
        if g == 0.0 {
            continue;
        }
        let n = f / speed_m_s;
        for l in 0..nl {
            for m in 0..nl {
                let b = (layout.lines[l].y_m - layout.lines[m].y_m).abs();
                gamma[l][m] = coherence.coherence_for(n, b, w);
            }
        }
        let chol = cholesky_psd(&gamma);
        let scale = (g * df).sqrt();
        for l in 0..nl {
            c[l] = (0..=l).map(|m| xi[m] * chol[l][m]).sum::<Complex64>() * scale;
        }
        for i in 0..nw {
            let delay = Complex64::from_polar(1.0, -TAU * f * layout.x_m[i] / speed_m_s);
            u[[k, i]] = c[layout.line_of[i]] * delay;
        }
    }
    Ok(u)
}

/// One-sided amplitudes of a real signal of length `n_fft` (forward FFT).
fn amplitudes(signal: &mut [Complex64], fft: &dyn rustfft::Fft<f64>, out: &mut [Complex64]) {
    fft.process(signal);
    let n = signal.len();
    for (k, o) in out.iter_mut().enumerate() {
        let scale = if k == 0 || 2 * k == n { 1.0 } else { 2.0 };
        *o = signal[k] * (scale / n as f64);
    }
}

/// Amplitudes of a measured profile's wheel inputs, mirrored about the
/// first and last samples (`N = 2 (n - 1)`).
fn profile_inputs(
    layout: &WheelLayout,
    profile: &Profile,
    speed_m_s: f64,
    n: usize,
    dt_s: f64,
    control: Control<'_>,
) -> Result<Array2<Complex64>, Error> {
    let n_fft = 2 * (n - 1);
    let nk = n_fft / 2 + 1;
    let nw = layout.n_wheels();
    let mut u = try_zeros(nk, nw)?;
    let x_max = layout.x_m.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
    let d0 = profile.distance_m()[0];
    let fft = rustfft::FftPlanner::new().plan_fft_forward(n_fft);
    let mut buf = Vec::new();
    buf.try_reserve_exact(n_fft)
        .map_err(|_| out_of_memory(n_fft * 16))?;
    let mut col = try_vec(nk, Complex64::new(0.0, 0.0))?;
    for i in 0..nw {
        poll(control)?;
        let side = layout.lines[layout.line_of[i]].side;
        let start = d0 + (x_max - layout.x_m[i]);
        buf.clear();
        buf.extend((0..n).map(|m| {
            let d = start + speed_m_s * m as f64 * dt_s;
            let z = match side {
                Side::Left => profile.height_m(0, d),
                Side::Right => profile.height_m(1, d),
                Side::Centre => 0.5 * (profile.height_m(0, d) + profile.height_m(1, d)),
            };
            Complex64::new(z, 0.0)
        }));
        buf.extend_from_within(1..n - 1);
        buf[n..].reverse();
        amplitudes(&mut buf, fft.as_ref(), &mut col);
        u.column_mut(i).assign(&ndarray::ArrayView1::from(&col[..]));
    }
    Ok(u)
}

/// Real samples `0..n` of `x(t) = sum_k Re(R_k e^(j 2 pi k t / (N dt)))`
/// (the sizes were reserved by the simulation's memory probe).
fn synthesise(r: &[Complex64], n_fft: usize, n: usize) -> Vec<f64> {
    let mut buf = vec![Complex64::new(0.0, 0.0); n_fft];
    for (k, &v) in r.iter().enumerate() {
        if k == 0 || 2 * k == n_fft {
            buf[k] = Complex64::new(v.re, 0.0);
        } else {
            buf[k] = v * 0.5;
            buf[n_fft - k] = v.conj() * 0.5;
        }
    }
    rustfft::FftPlanner::new()
        .plan_fft_inverse(n_fft)
        .process(&mut buf);
    buf[..n].iter().map(|c| c.re).collect()
}

/// What a time history is of: the road, speed (m/s), record (s) and step
/// (s), and for a random road its seed and lateral coherence.
#[derive(Debug, Clone, Copy)]
pub struct Run<'a> {
    /// The road: spectral (a random realisation) or a measured profile.
    pub road: &'a Road,
    /// m/s.
    pub speed_m_s: f64,
    /// s.
    pub duration_s: f64,
    /// s.
    pub dt_s: f64,
    /// Seed of a random road.
    pub seed: u64,
    /// Lateral coherence of a random road.
    pub coherence: Coherence,
}

impl TimeHistory {
    /// Runs `solver`'s system, its road inputs `0..layout.n_wheels()`, over
    /// `road` at `speed_m_s` for `duration_s` at steps `dt_s` (see the module
    /// docs). `seed` and `coherence` apply to a random road only.
    #[allow(clippy::too_many_arguments)]
    pub fn simulate(
        solver: &Solver,
        layout: &WheelLayout,
        road: &Road,
        speed_m_s: f64,
        duration_s: f64,
        dt_s: f64,
        seed: u64,
        coherence: Coherence,
    ) -> Result<Self, Error> {
        let go_on = |_: usize| ControlFlow::Continue(());
        let run = Run {
            road,
            speed_m_s,
            duration_s,
            dt_s,
            seed,
            coherence,
        };
        Self::simulate_controlled(solver, layout, &run, &go_on)
    }

    /// As [`TimeHistory::simulate`], calling `control(n_done)` after each
    /// block of FFT frequencies solved; `Break` stops the solves (every
    /// worker checks between blocks) with [`Error::Interrupted`]. Memory
    /// for the whole record is reserved first ([`Error::OutOfMemory`] with
    /// the advice to shorten it), and every frequency solved must lie in
    /// the range of the model's measured tables (as in the frequency domain).
    pub fn simulate_controlled(
        solver: &Solver,
        layout: &WheelLayout,
        run: &Run<'_>,
        control: Control<'_>,
    ) -> Result<Self, Error> {
        let Run {
            road,
            speed_m_s,
            duration_s,
            dt_s,
            seed,
            coherence,
        } = *run;
        check_speed(speed_m_s)?;
        let n = time_samples(duration_s, dt_s)?;
        let maps = solver.outputs().clone();
        let nw = layout.n_wheels();
        if maps.labels().inputs.len() < nw {
            return Err(ArgumentError::new(
                "layout",
                format!(
                    "has {nw} wheels, more than the {} inputs of the system",
                    maps.labels().inputs.len()
                ),
            )
            .into());
        }
        let n_fft = match road.measured_profile() {
            Some(_) => 2 * (n - 1),
            None => n,
        };
        probe_memory(peak_bytes(n, n_fft, maps.labels().dofs.len(), nw))?;
        let (n_fft, u) = match road.measured_profile() {
            Some(p) => {
                let max = profile_duration_s(p, layout.span_m(), speed_m_s)?;
                if (n - 1) as f64 * dt_s > max {
                    return Err(ArgumentError::new(
                        "duration_s",
                        format!(
                            "{} s is longer than the profile gives at {} m/s: at most {} s",
                            Hz(duration_s),
                            Hz(speed_m_s),
                            Hz(max)
                        ),
                    )
                    .into());
                }
                (
                    2 * (n - 1),
                    profile_inputs(layout, p, speed_m_s, n, dt_s, control)?,
                )
            }
            None => (
                n,
                random_inputs(layout, road, speed_m_s, n, dt_s, seed, coherence, control)?,
            ),
        };
        let df = 1.0 / (n_fft as f64 * dt_s);
        let nk = n_fft / 2 + 1;
        let mut fft_frequency_hz = try_vec(nk, 0.0)?;
        for (k, f) in fft_frequency_hz.iter_mut().enumerate() {
            *f = k as f64 * df;
        }
        // The frequencies solved (those with road input) obey the tables'
        // ranges, as a frequency-domain grid does.
        let zero = Complex64::new(0.0, 0.0);
        let mut solved = Vec::new();
        solved
            .try_reserve_exact(nk)
            .map_err(|_| out_of_memory(nk * 8))?;
        solved.extend(
            (0..nk)
                .filter(|&k| u.row(k).iter().any(|v| *v != zero))
                .map(|k| fft_frequency_hz[k]),
        );
        solver.check_grid(&solved)?;
        drop(solved);
        let nd = maps.labels().dofs.len();
        let mut q = try_zeros(nk, nd)?;
        let stop = AtomicBool::new(false);
        let block = 256;
        let blocks: Vec<_> = q
            .axis_chunks_iter_mut(ndarray::Axis(0), block)
            .enumerate()
            .collect();
        let results: Vec<Result<(), Error>> = blocks
            .into_par_iter()
            .map_init(
                || solver.workspace(),
                |ws, (b, mut rows)| {
                    if stop.load(Ordering::Relaxed) {
                        return Err(Error::Interrupted);
                    }
                    for (r, mut row) in rows.outer_iter_mut().enumerate() {
                        let k = b * block + r;
                        let uk = u.row(k);
                        if uk.iter().all(|v| *v == Complex64::new(0.0, 0.0)) {
                            continue;
                        }
                        solver.solve_in_place(fft_frequency_hz[k], ws)?;
                        let x = ws.solution();
                        for d in 0..nd {
                            row[d] = (0..nw).map(|i| x[(d, i)] * uk[i]).sum();
                        }
                    }
                    if control(rows.nrows()).is_break() {
                        stop.store(true, Ordering::Relaxed);
                    }
                    Ok(())
                },
            )
            .collect();
        if stop.load(Ordering::Relaxed) {
            return Err(Error::Interrupted);
        }
        results.into_iter().collect::<Result<(), _>>()?;
        let mut input_m = try_zeros(n, nw)?;
        for i in 0..nw {
            poll(control)?;
            let col = u.column(i).to_vec();
            let x = synthesise(&col, n_fft, n);
            input_m.column_mut(i).assign(&ndarray::Array1::from(x));
        }
        let mut time_s = try_vec(n, 0.0)?;
        for (m, t) in time_s.iter_mut().enumerate() {
            *t = m as f64 * dt_s;
        }
        Ok(Self {
            time_s,
            dt_s,
            speed_m_s,
            seed: (!road.is_profile()).then_some(seed),
            road: road.clone(),
            coherence,
            wheels: maps.labels().inputs[..nw].to_vec(),
            input_m,
            fft_frequency_hz,
            n_fft,
            q,
            maps,
        })
    }

    /// Axis labels of the responses.
    pub fn labels(&self) -> &Labels {
        self.maps.labels()
    }

    /// The responses with a time history: every linear one, in the order
    /// of [`ResponseId::all`] (an isolation, a ratio of two responses, has
    /// none).
    pub fn response_ids(&self) -> Vec<ResponseId> {
        ResponseId::all(self.labels())
            .into_iter()
            .filter(ResponseId::is_linear)
            .collect()
    }

    /// One-sided amplitudes of `response` on the FFT grid (its unit); an
    /// argument error for an isolation.
    pub fn amplitudes(&self, response: ResponseId) -> Result<Vec<Complex64>, ArgumentError> {
        response
            .check(self.labels())?
            .linear(self.labels(), "time history")?;
        Ok(self
            .fft_frequency_hz
            .iter()
            .zip(self.q.outer_iter())
            .map(|(&f, q)| {
                self.maps.value(
                    TAU * f,
                    response,
                    q.as_slice().expect("rows are contiguous"),
                )
            })
            .collect())
    }

    /// The time history of `response` (m/s^2 for an acceleration).
    pub fn response(&self, response: ResponseId) -> Result<Vec<f64>, ArgumentError> {
        let r = self.amplitudes(response)?;
        Ok(synthesise(&r, self.n_fft, self.time_s.len()))
    }

    /// The time history of `response` weighted by `weighting` (applied on the FFT grid).
    pub fn weighted(
        &self,
        response: ResponseId,
        weighting: Weighting,
    ) -> Result<Vec<f64>, ArgumentError> {
        let mut r = self.amplitudes(response)?;
        for (v, &f) in r.iter_mut().zip(&self.fft_frequency_hz) {
            *v *= weighting.response(f);
        }
        Ok(synthesise(&r, self.n_fft, self.time_s.len()))
    }

    /// Metrics of `response` with the Wk weighting.
    pub fn metrics(&self, response: ResponseId) -> Result<RideMetrics, ArgumentError> {
        self.metrics_weighted(response, Weighting::Wk)
    }

    /// Metrics of `response` with `weighting`.
    pub fn metrics_weighted(
        &self,
        response: ResponseId,
        weighting: Weighting,
    ) -> Result<RideMetrics, ArgumentError> {
        let a = self.response(response)?;
        let a_w = self.weighted(response, weighting)?;
        Ok(RideMetrics::from_signals(&a, &a_w, self.dt_s))
    }
}
