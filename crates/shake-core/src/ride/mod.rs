//! Ride comfort on a rough road: road roughness ([`road`]), the lateral
//! coherence of the wheel lines ([`coherence`]), the wheels' layout on the
//! lines ([`layout`]), ISO 2631 frequency weightings ([`weighting`]) and
//! comfort reactions ([`comfort`]), the ride in the frequency domain
//! ([`spectral`]: input cross-spectral matrix, output PSDs, RMS, weighted
//! RMS, speed sweeps) and in the time domain ([`time`]: random or measured
//! road, response histories, ISO 2631-1 metrics). Formulas, units and the standards' tables:
//! the repository's docs/ride.md.
//!
//! Road inputs are always the wheels, inputs `0..model.wheels().len()` of a
//! frequency response, whatever other inputs a model has.
//!
//! ```
//! use shake_core::ride::{Coherence, Road, Weighting, speed_m_s_from_kmh};
//! use shake_core::{Model, ResponseId};
//!
//! let model = Model::example("sedan-hem").unwrap();
//! let f: Vec<f64> = (0..=591).map(|i| 0.5 + 0.05 * i as f64).collect(); // Hz
//! let road = Road::iso8608("C").unwrap();
//! let ride = model.ride(&road, speed_m_s_from_kmh(60.0), &f, Coherence::Isotropic).unwrap();
//! let seat = ResponseId::parse("accel:seat.driver", ride.labels()).unwrap();
//! let a_w = ride.weighted_rms(seat, Weighting::Wk).unwrap(); // m/s^2
//! assert!(a_w > 0.0 && a_w < ride.rms(seat).unwrap());
//! ```

pub mod coherence;
pub mod comfort;
pub mod layout;
pub mod road;
pub mod spectral;
pub mod time;
pub mod weighting;

pub use coherence::Coherence;
pub use comfort::{comfort_reaction, COMFORT_RANGES};
pub use layout::WheelLayout;
pub use road::{check_speed, speed_m_s_from_kmh, Profile, Road};
pub use spectral::{BandCoverage, RideResponse, RideSpeedSweep};
pub use time::{RideMetrics, TimeHistory, MAX_TIME_SAMPLES};
pub use weighting::{Weighting, WeightingParameters};

use crate::analysis::ResponseSolver;
use crate::error::{ArgumentError, Error};
use crate::model::Model;
use crate::solve::{Solver, SweepOptions};

impl Model {
    /// The wheels' layout on the road lines.
    pub fn wheel_layout(&self) -> WheelLayout {
        WheelLayout::of(self.wheels())
    }

    /// The ride on `road` at `speed_m_s` (m/s) over `frequency_hz` (at
    /// least two, strictly increasing, Hz), lines correlated by `coherence`.
    /// The road must be spectral (not a measured profile) and the grid must
    /// reach into its band at this speed.
    pub fn ride(
        &self,
        road: &Road,
        speed_m_s: f64,
        frequency_hz: &[f64],
        coherence: Coherence,
    ) -> Result<RideResponse, Error> {
        check_spectral(road)?;
        check_speed(speed_m_s)?;
        spectral::check_ride_grid(frequency_hz)?;
        let layout = self.wheel_layout();
        // The input PSD first: a grid outside the road's band fails before any solve.
        spectral::input_psd(&layout, road, speed_m_s, frequency_hz, coherence)?;
        let solver = ResponseSolver::of(self)?;
        solver.check_road()?;
        let frf = solver.sweep(frequency_hz, SweepOptions::default())?;
        Ok(RideResponse::new(frf, &layout, road, speed_m_s, coherence)?)
    }

    /// RMS and Wk-weighted RMS of every seat track at each of `speeds_m_s`
    /// (m/s), over `frequency_hz`: one sweep of the FRFs for all speeds.
    pub fn ride_speed_sweep(
        &self,
        road: &Road,
        speeds_m_s: &[f64],
        frequency_hz: &[f64],
        coherence: Coherence,
    ) -> Result<RideSpeedSweep, Error> {
        check_spectral(road)?;
        spectral::check_speeds(speeds_m_s)?;
        spectral::check_ride_grid(frequency_hz)?;
        // Every speed's band first: a bad speed fails before any solve.
        for &v in speeds_m_s {
            spectral::check_road_band(road, v, frequency_hz)?;
        }
        let solver = ResponseSolver::of(self)?;
        solver.check_road()?;
        let frf = solver.sweep(frequency_hz, SweepOptions::default())?;
        Ok(RideSpeedSweep::new(
            &frf,
            &self.wheel_layout(),
            road,
            speeds_m_s,
            coherence,
            Weighting::Wk,
        )?)
    }
}

impl Model {
    /// A time history of the ride on `road` at `speed_m_s` (m/s) for
    /// `duration_s` at steps `dt_s` (s): a random realisation from `seed`,
    /// lines correlated by `coherence`, or a measured profile (see
    /// [`time`] for the method and the statistical error).
    pub fn ride_time_history(
        &self,
        road: &Road,
        speed_m_s: f64,
        duration_s: f64,
        dt_s: f64,
        seed: u64,
        coherence: Coherence,
    ) -> Result<TimeHistory, Error> {
        TimeHistory::simulate(
            &self.time_domain_solver()?,
            &self.wheel_layout(),
            road,
            speed_m_s,
            duration_s,
            dt_s,
            seed,
            coherence,
        )
    }

    /// As [`Model::ride_time_history`], stopped by `control` between blocks
    /// of frequencies ([`TimeHistory::simulate_controlled`]).
    pub fn ride_time_history_controlled(
        &self,
        run: &time::Run<'_>,
        control: &(dyn Fn(usize) -> std::ops::ControlFlow<()> + Sync),
    ) -> Result<TimeHistory, Error> {
        TimeHistory::simulate_controlled(
            &self.time_domain_solver()?,
            &self.wheel_layout(),
            run,
            control,
        )
    }

    /// The assembled solver a time history runs on; refused for a body
    /// given by FRFs (its response is known in the frequency domain only
    /// through the coupling, which the time history's per-frequency solve
    /// does not take).
    fn time_domain_solver(&self) -> Result<Solver, Error> {
        if self.frf_body().is_some() {
            return Err(ArgumentError::new(
                "model",
                "its body is given by FRFs (body.frf): the ride's time history is of the \
                 assembled model only; the spectral ride (PSD, a_w) goes through the coupling",
            )
            .into());
        }
        Ok(Solver::new(self))
    }

    /// The longest time history a measured profile `road` gives at
    /// `speed_m_s`: `(L - wheelbase) / v`, s. Errors: not a profile, a bad
    /// speed, a profile no longer than the wheelbase.
    pub fn profile_duration_s(&self, road: &Road, speed_m_s: f64) -> Result<f64, ArgumentError> {
        let p = road.measured_profile().ok_or_else(|| {
            ArgumentError::new("road", "a profile duration needs a measured profile")
        })?;
        time::profile_duration_s(p, self.wheel_layout().span_m(), speed_m_s)
    }
}

fn check_spectral(road: &Road) -> Result<(), ArgumentError> {
    if road.is_profile() {
        Err(road.not_spectral())
    } else {
        Ok(())
    }
}
