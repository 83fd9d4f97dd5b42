//! Sweeps: one frequency solve after another over a list of frequencies,
//! in blocks of [`BLOCK`], serially or spread over rayon's thread pool (one
//! workspace per block). Each frequency is computed by the same code on the
//! same data either way, so serial and parallel results are identical. A
//! control callback after each block can stop a sweep promptly.

use super::{Solver, Workspace};
use crate::error::{ArgumentError, Error};
use crate::response::{FrequencyOutputsMut, FrequencyResponse, RowBlock};
use ndarray::Axis;
use rayon::prelude::*;
use std::ops::ControlFlow;
use std::sync::atomic::{AtomicBool, Ordering};

/// How a sweep runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SweepOptions {
    /// Spread frequencies over rayon's thread pool.
    pub parallel: bool,
}

impl Default for SweepOptions {
    fn default() -> Self {
        Self { parallel: true }
    }
}

/// Frequencies per work block of a sweep (one workspace, one control call).
pub const BLOCK: usize = 64;

impl Solver {
    /// The response at every frequency of `frequency_hz` (finite, >= 0 Hz).
    pub fn sweep(
        &self,
        frequency_hz: &[f64],
        options: SweepOptions,
    ) -> Result<FrequencyResponse, Error> {
        self.sweep_with_progress(frequency_hz, options, &|_| {})
    }

    /// As [`Solver::sweep`], calling `progress(n_done)` after each block of
    /// [`BLOCK`] frequencies (from worker threads when parallel).
    pub fn sweep_with_progress(
        &self,
        frequency_hz: &[f64],
        options: SweepOptions,
        progress: &(dyn Fn(usize) + Sync),
    ) -> Result<FrequencyResponse, Error> {
        self.check_grid(frequency_hz)?;
        let mut r =
            FrequencyResponse::try_zeros(frequency_hz.to_vec(), self.outputs.labels().clone())?;
        self.sweep_into(&mut r, options, progress)?;
        Ok(r)
    }

    /// The in-place sweep: solves at `r.frequency_hz` into `r`'s arrays,
    /// reusing them (for repeated sweeps of one grid, as in parameter studies
    /// or benchmarks, nothing is allocated but per-block bookkeeping). `r`
    /// must have this solver's labels and matching shapes, e.g. from an
    /// earlier sweep or [`FrequencyResponse::try_zeros`].
    pub fn sweep_into(
        &self,
        r: &mut FrequencyResponse,
        options: SweepOptions,
        progress: &(dyn Fn(usize) + Sync),
    ) -> Result<(), Error> {
        self.sweep_into_controlled(r, options, &|n| {
            progress(n);
            ControlFlow::Continue(())
        })
    }

    /// As [`Solver::sweep_into`], calling `control(n_done_in_block)` after
    /// each block of [`BLOCK`] frequencies (from worker threads when
    /// parallel). When it returns `Break`, blocks not yet started are
    /// skipped (every worker checks a shared flag before each block, so the
    /// sweep stops within one block per thread) and the call returns
    /// [`Error::Interrupted`]; `r` then holds a partial result.
    pub fn sweep_into_controlled(
        &self,
        r: &mut FrequencyResponse,
        options: SweepOptions,
        control: &(dyn Fn(usize) -> ControlFlow<()> + Sync),
    ) -> Result<(), Error> {
        self.check_grid(&r.frequency_hz)?;
        self.check_shapes(r)?;
        let blocks = r.row_blocks_mut(BLOCK);
        let stop = AtomicBool::new(false);
        let run = |ws: &mut Workspace, mut b: RowBlock<'_>| {
            if stop.load(Ordering::Relaxed) {
                return Err(Error::Interrupted);
            }
            for (i, &fi) in b.frequency_hz.iter().enumerate() {
                let out = FrequencyOutputsMut {
                    displacement: b.displacement.index_axis_mut(Axis(0), i),
                    seat_track_acceleration: b.seat_track_acceleration.index_axis_mut(Axis(0), i),
                    sound_pressure: b.sound_pressure.index_axis_mut(Axis(0), i),
                    mount_force: b.mount_force.index_axis_mut(Axis(0), i),
                    connection: b.connection.index_axis_mut(Axis(0), i),
                    hydraulic_stiffness: b.hydraulic_stiffness.index_axis_mut(Axis(0), i),
                };
                self.solve_frequency(fi, ws, out)?;
            }
            if control(b.frequency_hz.len()).is_break() {
                stop.store(true, Ordering::Relaxed);
            }
            Ok(())
        };
        let results: Vec<Result<(), Error>> = if options.parallel {
            blocks
                .into_par_iter()
                .map_init(|| self.workspace(), run)
                .collect()
        } else {
            let mut ws = self.workspace();
            blocks.into_iter().map(|b| run(&mut ws, b)).collect()
        };
        if stop.load(Ordering::Relaxed) {
            return Err(Error::Interrupted);
        }
        // The first failing block in frequency order, whatever the schedule.
        results.into_iter().collect::<Result<(), _>>()
    }

    /// Checks that `r` has this solver's labels and every axis of every
    /// array matches them and `r.frequency_hz`.
    fn check_shapes(&self, r: &FrequencyResponse) -> Result<(), ArgumentError> {
        let nf = r.frequency_hz.len();
        let l = self.outputs.labels();
        let (ni, nd) = (l.inputs.len(), l.dofs.len());
        let expected: [(&str, &[usize], Vec<usize>); 5] = [
            ("displacement", r.displacement.shape(), vec![nf, nd, ni]),
            (
                "seat_track_acceleration",
                r.seat_track_acceleration.shape(),
                vec![nf, l.seat_tracks.len(), ni],
            ),
            (
                "mount_force",
                r.mount_force.shape(),
                vec![nf, l.mounts.len(), 3, ni],
            ),
            (
                "connection",
                r.connection.shape(),
                vec![nf, l.connection_rows(), ni],
            ),
            (
                "hydraulic_stiffness",
                r.hydraulic_stiffness.shape(),
                vec![nf, l.hydraulic_mounts.len()],
            ),
        ];
        if r.labels != *l {
            return Err(ArgumentError::new(
                "response",
                "the result to sweep into must have this solver's labels",
            ));
        }
        for (name, got, want) in expected {
            if got != want.as_slice() {
                return Err(ArgumentError::new(
                    "response",
                    format!("{name} has shape {got:?}, expected {want:?} for this solver and grid"),
                ));
            }
        }
        Ok(())
    }
}
