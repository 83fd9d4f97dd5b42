//! `ride_aw:<seat>:<iso8608 class>:<speed km/h>`: the ISO 2631-1
//! Wk-weighted RMS acceleration (m/s^2) of a seat track on an ISO 8608 road
//! at a speed, isotropic coherence between the wheels' tracks, over
//! [`RIDE_GRID_HZ`] (the ride analysis' grid, not the study's).
//!
//! Gradient: `a_w^2 = int |W|^2 h S h^H df`, differentiated through the
//! road FRFs' derivatives (`ride_aw_gradient`).

use super::{MetricKind, NameContext, Solves};
use crate::error::{ArgumentError, Error};
use crate::model::Model;
use crate::response::ResponseId;
use crate::study::evaluate::DesignContext;
use crate::study::sensitivity::{response_rows, Engine, GradientContext, ResponseJet};
use crate::substructure::{response_labels, CoupledSolver};

pub(crate) const GRAMMAR: &str = "ride_aw:<seat>:<class>:<speed_kmh>";

/// The frequency grid of `ride_aw`, Hz: `(start, stop, step)` = 0.4:100:0.05,
/// the ride analysis' default grid (the band of the ISO 2631-1 weightings),
/// not the study's grid.
pub const RIDE_GRID_HZ: (f64, f64, f64) = (0.4, 100.0, 0.05);

/// The points of [`RIDE_GRID_HZ`], Hz: `a + i step`, never above `b` (so a
/// table measured to exactly 100 Hz covers it).
pub(crate) fn ride_grid_hz() -> Vec<f64> {
    let (a, b, step) = RIDE_GRID_HZ;
    let n = ((b - a) / step).round() as usize;
    (0..=n).map(|i| (a + step * i as f64).min(b)).collect()
}

/// The Wk-weighted RMS seat acceleration on an ISO 8608 road at a speed.
#[derive(Debug, Clone, PartialEq)]
pub struct RideMetric {
    /// Seat-track index.
    pub seat: usize,
    /// ISO 8608 class, `A`..`H`.
    pub road: String,
    /// Speed as named, km/h.
    pub speed_kmh: f64,
    /// The same speed, m/s.
    pub speed_m_s: f64,
}

impl RideMetric {
    pub(crate) fn parse(rest: &str, cx: &NameContext<'_>) -> Result<Self, ArgumentError> {
        let parts: Vec<&str> = rest.split(':').collect();
        let [seat, class, speed] = parts[..] else {
            return Err(cx.bad("expected ride_aw:<seat>:<class>:<speed_kmh>"));
        };
        let seats = &cx.labels.seat_tracks;
        let seat = seats.iter().position(|s| s == seat).ok_or_else(|| {
            cx.bad(format!(
                "unknown seat track `{seat}`; the model's: {}",
                seats.join(", ")
            ))
        })?;
        let road = crate::ride::Road::iso8608(class).map_err(|e| cx.bad(e.message))?;
        let kmh = cx.number(speed, "the speed (km/h)")?;
        let speed_m_s = crate::ride::speed_m_s_from_kmh(kmh);
        crate::ride::check_speed(speed_m_s).map_err(|e| cx.bad(e.message))?;
        Ok(Self {
            seat,
            road: road.class().unwrap_or(class).to_string(),
            speed_kmh: kmh,
            speed_m_s,
        })
    }
}

impl MetricKind for RideMetric {
    fn name(&self, model: &Model) -> String {
        let labels = response_labels(model);
        format!(
            "ride_aw:{}:{}:{}",
            labels
                .seat_tracks
                .get(self.seat)
                .cloned()
                .unwrap_or_else(|| format!("#{}", self.seat)),
            self.road,
            super::round_trip(self.speed_kmh)
        )
    }

    fn unit(&self, _model: &Model) -> String {
        "m/s^2".into()
    }

    fn solves(&self) -> Solves {
        Solves::RideGrid
    }

    /// The body's FRFs must hold the road inputs.
    fn check_coupled(&self, coupled: &CoupledSolver, _name: &str) -> Result<(), Error> {
        Ok(coupled.check_road()?)
    }

    fn value(&self, cx: &mut DesignContext<'_>) -> Result<f64, Error> {
        let study = cx.study;
        let road = crate::ride::Road::iso8608(&self.road)?;
        let model = cx.design.model(study)?;
        let frf = study.frequency_response(model, study.ride_grid())?;
        let ride = crate::ride::RideResponse::new(
            frf,
            &model.wheel_layout(),
            &road,
            self.speed_m_s,
            crate::ride::Coherence::Isotropic,
        )?;
        Ok(ride.weighted_rms(ResponseId::SeatTrack(self.seat), crate::ride::Weighting::Wk)?)
    }

    fn gradient(&self, cx: &mut GradientContext<'_>) -> Result<Vec<f64>, Error> {
        ride_aw_gradient(cx, self.seat, &self.road, self.speed_m_s)
    }
}

/// `d a_w / dp` of the Wk-weighted RMS seat acceleration on an ISO 8608
/// road (isotropic coherence) over the ride grid: `a_w^2 = int |W|^2 S_r df`
/// (trapezoidal rule), `S_r = h S h^H` over the road inputs, so
/// `d a_w = (1 / (2 a_w)) int |W|^2 2 Re(dh S h^H) df` with `dh` the road
/// FRFs' derivatives (one LU per frequency for all inputs and parameters).
fn ride_aw_gradient(
    cx: &GradientContext<'_>,
    seat: usize,
    road: &str,
    speed_m_s: f64,
) -> Result<Vec<f64>, Error> {
    use crate::ride::{spectral, Coherence, Road, Weighting};
    let (model, targets) = (cx.model, &cx.targets);
    let f = ride_grid_hz();
    let road = Road::iso8608(road)?;
    let s = spectral::input_psd(
        &model.wheel_layout(),
        &road,
        speed_m_s,
        &f,
        Coherence::Isotropic,
    )?;
    let response = ResponseId::SeatTrack(seat);
    let (row, drows) = response_rows(model, response, &cx.tangents, targets)?;
    let mut engine = Engine::new(model, targets, false)?;
    let nw = model.wheels().len();
    let np = targets.len();
    let mut psd = vec![0.0; f.len()];
    let mut dpsd = vec![0.0; f.len() * np];
    for (k, &fk) in f.iter().enumerate() {
        engine.solve(fk)?;
        let jets: Vec<ResponseJet> = (0..nw).map(|i| engine.jet(fk, &row, &drows, i)).collect();
        let w2 = Weighting::Wk.response(fk).norm_sqr();
        for i in 0..nw {
            for j in 0..nw {
                let sij = s[[k, i, j]];
                let hj = jets[j].h.conj();
                psd[k] += w2 * (jets[i].h * sij * hj).re;
                for p in 0..np {
                    dpsd[p * f.len() + k] += w2 * 2.0 * (jets[i].dh[p] * sij * hj).re;
                }
            }
        }
    }
    let a_w = spectral::trapezoid(&f, &psd).sqrt();
    Ok((0..np)
        .map(|p| spectral::trapezoid(&f, &dpsd[p * f.len()..(p + 1) * f.len()]) / (2.0 * a_w))
        .collect())
}
