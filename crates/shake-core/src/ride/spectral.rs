//! Ride in the frequency domain: the road's input cross-spectral matrix,
//! the output PSD of any response, RMS, weighted RMS, band coverage,
//! comfort and speed sweeps.
//!
//! At speed `v` (m/s) wheel `i` (VCS x_i) on line `l(i)` sees the temporal
//! PSD `G(f) = Gd(f / v) / v` (m^2/Hz). The input cross-spectral matrix over
//! the wheels (road inputs `0..n_wheels`) is
//!
//! ```text
//! S_ij(f) = G(f) g(f / v, b_ij) exp(-j 2 pi f (x_i - x_j) / v),   m^2/Hz,
//! ```
//!
//! with `b_ij` the distance of the two wheels' lines ([`super::layout`]) and
//! `g` the lateral coherence ([`super::coherence`]). `S` is Hermitian and
//! positive semi-definite. A response `r` with FRF row `h` (`h_i`: its
//! response per metre under wheel `i`) has the PSD `S_r = h S h^H`, in its
//! unit squared per Hz (`(m/s^2)^2/Hz` for an acceleration). Over the grid
//! `f_0 < ... < f_N` the RMS is the trapezoidal rule
//! `sigma^2 = sum_k (S_k + S_k+1) (f_k+1 - f_k) / 2` and the weighted RMS
//! `a_w^2` the same rule over `|W(f)|^2 S_r(f)`.

use super::coherence::Coherence;
use super::comfort::comfort_reaction;
use super::layout::WheelLayout;
use super::road::{check_speed, Road};
use super::weighting::Weighting;
use crate::error::{ArgumentError, Error, Hz};
use crate::frequency::check_frequencies;
use crate::response::{FrequencyResponse, Labels, ResponseId};
use ndarray::{Array2, Array3};
use num_complex::Complex64;
use std::f64::consts::TAU;
use std::ops::ControlFlow;

/// Most speeds in one speed sweep.
pub const MAX_SPEEDS: usize = 10_000;

/// Checks a ride grid: valid frequencies, at least two, strictly increasing
/// (the trapezoidal rule integrates over it).
pub fn check_ride_grid(frequency_hz: &[f64]) -> Result<(), ArgumentError> {
    check_frequencies(frequency_hz)?;
    if frequency_hz.len() < 2 {
        return Err(ArgumentError::new(
            "frequency_hz",
            "a ride needs at least two frequencies to integrate over",
        ));
    }
    if let Some(i) = (1..frequency_hz.len()).find(|&i| frequency_hz[i] <= frequency_hz[i - 1]) {
        return Err(ArgumentError::new(
            "frequency_hz",
            format!(
                "must be strictly increasing for the trapezoidal rule: entry {i} ({} Hz) follows {} Hz",
                Hz(frequency_hz[i]),
                Hz(frequency_hz[i - 1])
            ),
        ));
    }
    Ok(())
}

/// The input cross-spectral matrix `S_ij(f)`, (n_freq, n_wheels, n_wheels),
/// m^2/Hz (see the module docs). Errors: a profile road, a bad speed or
/// grid, or a grid that lies entirely outside the road's band (every
/// `G(f) = 0`).
pub fn input_psd(
    layout: &WheelLayout,
    road: &Road,
    speed_m_s: f64,
    frequency_hz: &[f64],
    coherence: Coherence,
) -> Result<Array3<Complex64>, ArgumentError> {
    let go_on = |_: usize| ControlFlow::Continue(());
    input_psd_controlled(layout, road, speed_m_s, frequency_hz, coherence, &go_on)
        .map_err(argument_only)
}

/// The error of a controlled call that was never stopped, as the argument
/// error it is; running out of memory is worded as one on `frequency_hz`.
fn argument_only(e: Error) -> ArgumentError {
    match e {
        Error::Argument(e) => e,
        e => ArgumentError::new("frequency_hz", e.to_string()),
    }
}

/// As [`input_psd`], allocated fallibly ([`Error::OutOfMemory`]) and polling
/// `control` every [`POLL_EVERY`] frequencies (`Break`: [`Error::Interrupted`]).
pub fn input_psd_controlled(
    layout: &WheelLayout,
    road: &Road,
    speed_m_s: f64,
    frequency_hz: &[f64],
    coherence: Coherence,
    control: &(dyn Fn(usize) -> ControlFlow<()> + Sync),
) -> Result<Array3<Complex64>, Error> {
    check_speed(speed_m_s)?;
    check_ride_grid(frequency_hz)?;
    let nw = layout.n_wheels();
    let nl = layout.lines.len();
    let len = frequency_hz.len().saturating_mul(nw * nw);
    let buffer =
        crate::memory::try_vec(len, Complex64::new(0.0, 0.0), crate::error::OOM_FREQUENCIES)?;
    let mut s = Array3::from_shape_vec((frequency_hz.len(), nw, nw), buffer)
        .expect("the buffer has the shape's length");
    let w = road.waviness();
    let mut any = false;
    // Per frequency: one coherence per pair of lines, one delay per wheel.
    let mut coh = vec![0.0; nl * nl];
    let mut delay = vec![Complex64::new(0.0, 0.0); nw];
    for (k, &f) in frequency_hz.iter().enumerate() {
        if k % POLL_EVERY == 0 && control(0).is_break() {
            return Err(Error::Interrupted);
        }
        let g = road.temporal_psd(f, speed_m_s)?;
        if g == 0.0 {
            continue;
        }
        any = true;
        let n = f / speed_m_s;
        for l in 0..nl {
            for m in l..nl {
                let b = (layout.lines[l].y_m - layout.lines[m].y_m).abs();
                coh[l * nl + m] = coherence.coherence_for(n, b, w);
                coh[m * nl + l] = coh[l * nl + m];
            }
        }
        for (d, &x) in delay.iter_mut().zip(&layout.x_m) {
            *d = Complex64::from_polar(1.0, -TAU * f * x / speed_m_s);
        }
        for i in 0..nw {
            for j in 0..nw {
                let c = coh[layout.line_of[i] * nl + layout.line_of[j]];
                s[[k, i, j]] = delay[i] * delay[j].conj() * (g * c);
            }
        }
    }
    if !any {
        return Err(outside_band(road, speed_m_s, frequency_hz).into());
    }
    Ok(s)
}

/// Frequencies between two polls of a control callback in the ride's own
/// loops (the input matrix), so that a stop is prompt there too.
pub const POLL_EVERY: usize = 4096;

/// Checks that the road excites some frequency of the grid at `speed_m_s`
/// (some `G(f) > 0`): the check [`input_psd`] makes, without its matrix.
pub fn check_road_band(
    road: &Road,
    speed_m_s: f64,
    frequency_hz: &[f64],
) -> Result<(), ArgumentError> {
    for &f in frequency_hz {
        if road.temporal_psd(f, speed_m_s)? > 0.0 {
            return Ok(());
        }
    }
    Err(outside_band(road, speed_m_s, frequency_hz))
}

fn outside_band(road: &Road, v: f64, f: &[f64]) -> ArgumentError {
    let band = road
        .band_cycles_per_m()
        .map(|(lo, hi)| {
            format!(
                "; at {} m/s the road's band {}..{} cycles/m is {}..{} Hz",
                Hz(v),
                Hz(lo),
                Hz(hi),
                Hz(lo * v),
                Hz(hi * v)
            )
        })
        .unwrap_or_default();
    ArgumentError::new(
        "frequency_hz",
        format!(
            "the grid {}..{} Hz lies entirely outside the road's band{band}",
            Hz(f[0]),
            Hz(f[f.len() - 1])
        ),
    )
}

/// `integral y df` over `f` by the trapezoidal rule.
pub fn trapezoid(f: &[f64], y: &[f64]) -> f64 {
    f.windows(2)
        .zip(y.windows(2))
        .map(|(f, y)| 0.5 * (y[0] + y[1]) * (f[1] - f[0]))
        .sum()
}

/// `h S h^H` at every frequency for `response`, over the wheel inputs.
fn output_psd(frf: &FrequencyResponse, s: &Array3<Complex64>, response: ResponseId) -> Vec<f64> {
    let nw = s.shape()[1];
    let mut h = vec![Complex64::new(0.0, 0.0); nw];
    (0..frf.frequency_hz.len())
        .map(|k| {
            for (i, hi) in h.iter_mut().enumerate() {
                *hi = frf.value(response, k, i);
            }
            let mut acc = 0.0;
            for i in 0..nw {
                for j in 0..nw {
                    acc += (h[i] * s[[k, i, j]] * h[j].conj()).re;
                }
            }
            acc.max(0.0)
        })
        .collect()
}

/// The unit of a response itself (not per metre of road): `m/s^2`, `m`,
/// `rad`, `rad/s^2`, `N`. Derived from [`ResponseId::unit`].
pub fn response_unit(response: ResponseId, labels: &Labels) -> String {
    let per_m = response.unit(labels);
    let u = per_m.strip_suffix("/m").unwrap_or(per_m);
    u.trim_start_matches('(').trim_end_matches(')').to_string()
}

/// Which part of a weighting's band `f1..f2` a grid covers. A grid that
/// stops short of either edge is reported here, never hidden.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BandCoverage {
    /// The weighting.
    pub weighting: Weighting,
    /// Its band `(f1, f2)`, Hz.
    pub band_hz: (f64, f64),
    /// The grid's first and last frequency, Hz.
    pub grid_hz: (f64, f64),
    /// The part of the band inside the grid, Hz (`None`: none of it).
    pub covered_hz: Option<(f64, f64)>,
}

impl BandCoverage {
    /// The coverage of `weighting`'s band by a grid from `f_lo` to `f_hi`, Hz.
    pub fn new(weighting: Weighting, f_lo: f64, f_hi: f64) -> Self {
        let band_hz = weighting.band_hz();
        let (lo, hi) = (band_hz.0.max(f_lo), band_hz.1.min(f_hi));
        Self {
            weighting,
            band_hz,
            grid_hz: (f_lo, f_hi),
            covered_hz: (lo < hi).then_some((lo, hi)),
        }
    }

    /// Whether the grid covers the whole band.
    pub fn is_complete(&self) -> bool {
        self.covered_hz == Some(self.band_hz)
    }

    /// The part of the band below the grid, Hz.
    pub fn missing_below_hz(&self) -> Option<(f64, f64)> {
        let top = self.grid_hz.0.min(self.band_hz.1);
        (self.band_hz.0 < top).then_some((self.band_hz.0, top))
    }

    /// The part of the band above the grid, Hz.
    pub fn missing_above_hz(&self) -> Option<(f64, f64)> {
        let bottom = self.grid_hz.1.max(self.band_hz.0);
        (bottom < self.band_hz.1).then_some((bottom, self.band_hz.1))
    }

    /// One line, e.g. `the grid covers 0.5..30 Hz of the Wk band 0.4..100 Hz
    /// (not covered: 0.4..0.5 Hz, 30..100 Hz)`.
    pub fn describe(&self) -> String {
        let (b0, b1) = self.band_hz;
        let w = self.weighting.name();
        let Some((c0, c1)) = self.covered_hz else {
            return format!(
                "the grid {}..{} Hz covers none of the {w} band {}..{} Hz",
                Hz(self.grid_hz.0),
                Hz(self.grid_hz.1),
                Hz(b0),
                Hz(b1)
            );
        };
        let missing: Vec<String> = [self.missing_below_hz(), self.missing_above_hz()]
            .into_iter()
            .flatten()
            .map(|(a, b)| format!("{}..{} Hz", Hz(a), Hz(b)))
            .collect();
        let tail = if missing.is_empty() {
            String::new()
        } else {
            format!(" (not covered: {})", missing.join(", "))
        };
        format!(
            "the grid covers {}..{} Hz of the {w} band {}..{} Hz{tail}",
            Hz(c0),
            Hz(c1),
            Hz(b0),
            Hz(b1)
        )
    }
}

/// The ride of a model on a road at one speed: the input cross-spectral
/// matrix and the FRFs it acts through.
#[derive(Debug, Clone, PartialEq)]
pub struct RideResponse {
    /// Frequencies, Hz, strictly increasing.
    pub frequency_hz: Vec<f64>,
    /// Speed, m/s.
    pub speed_m_s: f64,
    /// The road.
    pub road: Road,
    /// The lateral coherence.
    pub coherence: Coherence,
    /// Wheel (road input) names, axes 1 and 2 of `input_psd`.
    pub wheels: Vec<String>,
    /// `S_ij(f)`, (n_freq, n_wheels, n_wheels), m^2/Hz.
    pub input_psd: Array3<Complex64>,
    /// The model's frequency response on the same grid.
    pub frequency_response: FrequencyResponse,
}

/// Bytes a ride over `n_frequencies` takes at its peak for a system with
/// `labels` and `n_wheels` road inputs: the frequency response, two input
/// cross-spectral matrices (the check and the ride's own) and the seat-track
/// PSDs; for [`crate::memory::probe`] before the sweep.
pub fn ride_peak_bytes(labels: &Labels, n_wheels: usize, n_frequencies: usize) -> u128 {
    let nf = n_frequencies as u128;
    let c = 16u128;
    let (nd, ni) = (labels.dofs.len() as u128, labels.inputs.len() as u128);
    let (ns, nm) = (
        labels.seat_tracks.len() as u128,
        labels.mounts.len() as u128,
    );
    let nh = labels.hydraulic_mounts.len() as u128;
    let nw = n_wheels as u128;
    let frf = c * nf * (nd * ni + ns * ni + nm * 3 * ni + nh);
    frf + 2 * c * nf * nw * nw + 8 * nf * (ns + 1)
}

impl RideResponse {
    /// The ride from a frequency response (on a ride grid) and the wheels' layout.
    pub fn new(
        frequency_response: FrequencyResponse,
        layout: &WheelLayout,
        road: &Road,
        speed_m_s: f64,
        coherence: Coherence,
    ) -> Result<Self, ArgumentError> {
        let go_on = |_: usize| ControlFlow::Continue(());
        Self::new_controlled(
            frequency_response,
            layout,
            road,
            speed_m_s,
            coherence,
            &go_on,
        )
        .map_err(argument_only)
    }

    /// As [`RideResponse::new`], its input matrix by [`input_psd_controlled`]
    /// (fallible, stopped by `control`).
    pub fn new_controlled(
        frequency_response: FrequencyResponse,
        layout: &WheelLayout,
        road: &Road,
        speed_m_s: f64,
        coherence: Coherence,
        control: &(dyn Fn(usize) -> ControlFlow<()> + Sync),
    ) -> Result<Self, Error> {
        let nw = layout.n_wheels();
        if frequency_response.labels.inputs.len() < nw {
            return Err(ArgumentError::new(
                "frequency_response",
                format!(
                    "has {} inputs, fewer than the {nw} wheels",
                    frequency_response.labels.inputs.len()
                ),
            )
            .into());
        }
        let input_psd = input_psd_controlled(
            layout,
            road,
            speed_m_s,
            &frequency_response.frequency_hz,
            coherence,
            control,
        )?;
        Ok(Self::with_input_psd(
            frequency_response,
            input_psd,
            road,
            speed_m_s,
            coherence,
        ))
    }

    /// The ride from a frequency response and its input matrix from
    /// [`input_psd`] on the same grid (axes 1 and 2 the wheels).
    pub(crate) fn with_input_psd(
        frequency_response: FrequencyResponse,
        input_psd: Array3<Complex64>,
        road: &Road,
        speed_m_s: f64,
        coherence: Coherence,
    ) -> Self {
        let nw = input_psd.shape()[1];
        Self {
            frequency_hz: frequency_response.frequency_hz.clone(),
            speed_m_s,
            road: road.clone(),
            coherence,
            wheels: frequency_response.labels.inputs[..nw].to_vec(),
            input_psd,
            frequency_response,
        }
    }

    /// Axis labels of the responses.
    pub fn labels(&self) -> &Labels {
        &self.frequency_response.labels
    }

    /// The responses with a PSD, in file order (the CLI's `ride_psd.csv`,
    /// Python's table): seat tracks first, then every other linear
    /// response in the order of [`ResponseId::all`] (an isolation, a ratio
    /// of two responses, has none).
    pub fn psd_order(&self) -> Vec<ResponseId> {
        let (mut seats, rest): (Vec<_>, Vec<_>) = ResponseId::all(self.labels())
            .into_iter()
            .filter(ResponseId::is_linear)
            .partition(|id| matches!(id, ResponseId::SeatTrack(_)));
        seats.extend(rest);
        seats
    }

    /// The PSD `S_r(f)` of `response`, its unit squared per Hz (see
    /// [`RideResponse::psd_unit`]); an argument error for an isolation.
    pub fn psd(&self, response: ResponseId) -> Result<Vec<f64>, ArgumentError> {
        response
            .check(self.labels())?
            .linear(self.labels(), "PSD")?;
        Ok(output_psd(
            &self.frequency_response,
            &self.input_psd,
            response,
        ))
    }

    /// Unit of [`RideResponse::psd`], e.g. `(m/s^2)^2/Hz`.
    pub fn psd_unit(&self, response: ResponseId) -> String {
        format!("({})^2/Hz", response_unit(response, self.labels()))
    }

    /// Unit of the RMS values, e.g. `m/s^2`.
    pub fn rms_unit(&self, response: ResponseId) -> String {
        response_unit(response, self.labels())
    }

    /// The seat-track acceleration PSDs, (n_freq, n_seat_tracks), (m/s^2)^2/Hz.
    pub fn seat_track_psd(&self) -> Array2<f64> {
        let ns = self.labels().seat_tracks.len();
        let mut out = Array2::zeros((self.frequency_hz.len(), ns));
        for s in 0..ns {
            let p = output_psd(
                &self.frequency_response,
                &self.input_psd,
                ResponseId::SeatTrack(s),
            );
            out.column_mut(s).assign(&ndarray::Array1::from(p));
        }
        out
    }

    /// RMS of `response` over the grid (trapezoidal rule), its unit.
    pub fn rms(&self, response: ResponseId) -> Result<f64, ArgumentError> {
        Ok(trapezoid(&self.frequency_hz, &self.psd(response)?).sqrt())
    }

    /// Frequency-weighted RMS `sqrt(integral |W|^2 S_r df)` over the grid.
    pub fn weighted_rms(
        &self,
        response: ResponseId,
        weighting: Weighting,
    ) -> Result<f64, ArgumentError> {
        let p = self.psd(response)?;
        Ok(weighted_rms(&self.frequency_hz, &p, weighting))
    }

    /// Which part of `weighting`'s band the grid covers.
    pub fn band_coverage(&self, weighting: Weighting) -> BandCoverage {
        BandCoverage::new(
            weighting,
            self.frequency_hz[0],
            self.frequency_hz[self.frequency_hz.len() - 1],
        )
    }

    /// ISO 2631-1 Annex C reaction to the Wk-weighted RMS of `response`,
    /// which must be a translational acceleration (m/s^2).
    pub fn comfort(&self, response: ResponseId) -> Result<&'static str, ArgumentError> {
        check_acceleration(response, self.labels())?;
        Ok(comfort_reaction(
            self.weighted_rms(response, Weighting::Wk)?,
        ))
    }
}

/// `sqrt(integral |W(f)|^2 psd df)` by the trapezoidal rule.
pub fn weighted_rms(frequency_hz: &[f64], psd: &[f64], weighting: Weighting) -> f64 {
    let y: Vec<f64> = frequency_hz
        .iter()
        .zip(psd)
        .map(|(&f, &p)| weighting.response(f).norm_sqr() * p)
        .collect();
    trapezoid(frequency_hz, &y).sqrt()
}

fn check_acceleration(response: ResponseId, labels: &Labels) -> Result<(), ArgumentError> {
    response.check(labels)?;
    if response_unit(response, labels) == "m/s^2" {
        Ok(())
    } else {
        Err(ArgumentError::new(
            "response",
            format!(
                "comfort needs a translational acceleration (m/s^2); `{}` is in {}",
                response.name(labels),
                response_unit(response, labels)
            ),
        ))
    }
}

/// RMS and weighted RMS of every seat track against speed.
#[derive(Debug, Clone, PartialEq)]
pub struct RideSpeedSweep {
    /// Speeds, m/s, as given.
    pub speed_m_s: Vec<f64>,
    /// Frequencies, Hz.
    pub frequency_hz: Vec<f64>,
    /// Seat-track names, axis 1 of the arrays.
    pub seat_tracks: Vec<String>,
    /// The weighting of `weighted_rms`.
    pub weighting: Weighting,
    /// (n_speed, n_seat_tracks), m/s^2.
    pub rms: Array2<f64>,
    /// (n_speed, n_seat_tracks), m/s^2, weighted by `weighting`.
    pub weighted_rms: Array2<f64>,
    /// Which part of the weighting's band the grid covers.
    pub coverage: BandCoverage,
}

impl RideSpeedSweep {
    /// A sweep over `speeds_m_s` from one frequency response (the FRFs do
    /// not depend on speed); one speed's input matrix at a time.
    pub fn new(
        frequency_response: &FrequencyResponse,
        layout: &WheelLayout,
        road: &Road,
        speeds_m_s: &[f64],
        coherence: Coherence,
        weighting: Weighting,
    ) -> Result<Self, ArgumentError> {
        check_speeds(speeds_m_s)?;
        let f = &frequency_response.frequency_hz;
        let ns = frequency_response.labels.seat_tracks.len();
        let mut rms = Array2::zeros((speeds_m_s.len(), ns));
        let mut weighted = Array2::zeros((speeds_m_s.len(), ns));
        let w2: Vec<f64> = f
            .iter()
            .map(|&f| weighting.response(f).norm_sqr())
            .collect();
        for (i, &v) in speeds_m_s.iter().enumerate() {
            let s = input_psd(layout, road, v, f, coherence)?;
            for seat in 0..ns {
                let p = output_psd(frequency_response, &s, ResponseId::SeatTrack(seat));
                rms[[i, seat]] = trapezoid(f, &p).sqrt();
                let pw: Vec<f64> = p.iter().zip(&w2).map(|(p, w)| p * w).collect();
                weighted[[i, seat]] = trapezoid(f, &pw).sqrt();
            }
        }
        Ok(Self {
            speed_m_s: speeds_m_s.to_vec(),
            frequency_hz: f.clone(),
            seat_tracks: frequency_response.labels.seat_tracks.clone(),
            weighting,
            rms,
            weighted_rms: weighted,
            coverage: BandCoverage::new(weighting, f[0], f[f.len() - 1]),
        })
    }

    /// Annex C reaction at speed index `speed` for seat track `seat`.
    ///
    /// # Panics
    /// If an index is out of range.
    pub fn comfort(&self, speed: usize, seat: usize) -> &'static str {
        comfort_reaction(self.weighted_rms[[speed, seat]])
    }
}

/// Checks a list of speeds: 1..=[`MAX_SPEEDS`] entries, each by [`check_speed`].
pub fn check_speeds(speeds_m_s: &[f64]) -> Result<(), ArgumentError> {
    if speeds_m_s.is_empty() || speeds_m_s.len() > MAX_SPEEDS {
        return Err(ArgumentError::new(
            "speed_m_s",
            format!("needs 1 to {MAX_SPEEDS} speeds, got {}", speeds_m_s.len()),
        ));
    }
    for (i, &v) in speeds_m_s.iter().enumerate() {
        check_speed(v)
            .map_err(|e| ArgumentError::new("speed_m_s", format!("entry {i}: {}", e.message)))?;
    }
    Ok(())
}
