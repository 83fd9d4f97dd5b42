//! The body known by its frequency response functions: at each frequency,
//! the receptance between the interface points (three translations each,
//! VCS) and from them to the receivers, and, optionally, the response of
//! both to road displacement under each wheel.

use crate::assembly::SystemMatrices;
use crate::element::{self, kinematics, Contribution};
use crate::error::{ArgumentError, Error, SolveError};
use crate::frequency::check_frequencies;
use crate::model::{DofKind, Model, RigidBody};
use nalgebra::{DMatrix, Vector3};
use ndarray::{Array3, Axis};
use num_complex::Complex64;
use std::f64::consts::TAU;

/// A body known by its FRFs.
///
/// Shapes: `n_f` frequencies, `p` interface points of `dims[k]` DOFs each
/// (`n_i` in all: point `k`'s x, y, z, and rx, ry, rz where it has six, at
/// [`BodyFrf::offset`]`(k)` on), `r` receivers, `w` road inputs.
#[derive(Debug, Clone, PartialEq)]
pub struct BodyFrf {
    /// Hz, increasing.
    pub frequency_hz: Vec<f64>,
    /// The connector (mount, then link, by name) whose body-side point each
    /// interface point is.
    pub interface: Vec<String>,
    /// Per interface point: 3 (translations) or 6 (and rotations: the
    /// point of a mount with rotational rates, which puts a moment on the
    /// body).
    pub dims: Vec<usize>,
    /// The receivers, by name (a seat track's name, or a microphone's).
    pub receivers: Vec<String>,
    /// Per receiver: a microphone (its rows in Pa, not m).
    pub pressure: Vec<bool>,
    /// `(n_f, n_i, n_i)`: interface displacement (rotation) per interface
    /// force (moment): m/N, m/(N m), rad/N, rad/(N m).
    pub interface_receptance: Array3<Complex64>,
    /// `(n_f, r, n_i)`: receiver displacement per interface force, m/N (a
    /// microphone's sound pressure, Pa/N).
    pub receiver_receptance: Array3<Complex64>,
    /// `(n_f, n_i, w)`: interface displacement per road displacement, m/m;
    /// `w = 0` when the body's road response is not given.
    pub interface_road: Array3<Complex64>,
    /// `(n_f, r, w)`: receiver displacement per road displacement, m/m.
    pub receiver_road: Array3<Complex64>,
}

impl BodyFrf {
    /// Road inputs given (0: engine excitations only).
    pub fn n_road(&self) -> usize {
        self.interface_road.dim().2
    }

    /// The first row of interface point `k` in the interface arrays.
    pub fn offset(&self, k: usize) -> usize {
        self.dims[..k].iter().sum()
    }

    /// Bytes of a body of `n_f` frequencies, `n_i` interface rows, `r`
    /// receivers and `w` road inputs (checked arithmetic, saturating).
    pub fn bytes(n_f: usize, n_i: usize, r: usize, w: usize) -> u128 {
        let (f, i, r, w) = (n_f as u128, n_i as u128, r as u128, w as u128);
        let per = i * i + r * i + i * w + r * w;
        f.saturating_mul(per).saturating_mul(16)
    }

    /// Checks that the arrays agree with each other and with the labels:
    /// at least one frequency, ascending; each interface point 3 or 6 DOFs;
    /// shapes `(n_f, n_i, n_i)`, `(n_f, r, n_i)`, `(n_f, n_i, w)`,
    /// `(n_f, r, w)`.
    pub fn check(&self) -> Result<(), ArgumentError> {
        let bad = |m: String| ArgumentError::new("body", m);
        let nf = self.frequency_hz.len();
        if nf == 0 || self.frequency_hz.windows(2).any(|w| w[1] <= w[0]) {
            return Err(bad("its frequencies must be one or more, ascending".into()));
        }
        if self.dims.len() != self.interface.len() || self.dims.iter().any(|&d| d != 3 && d != 6) {
            return Err(bad(format!(
                "{} interface points with {} DOF counts (each 3 or 6)",
                self.interface.len(),
                self.dims.len()
            )));
        }
        if self.pressure.len() != self.receivers.len() {
            return Err(bad("one pressure flag per receiver".into()));
        }
        let (ni, nr, nw) = (
            self.dims.iter().sum::<usize>(),
            self.receivers.len(),
            self.n_road(),
        );
        for (name, got, want) in [
            (
                "interface_receptance",
                self.interface_receptance.dim(),
                (nf, ni, ni),
            ),
            (
                "receiver_receptance",
                self.receiver_receptance.dim(),
                (nf, nr, ni),
            ),
            ("interface_road", self.interface_road.dim(), (nf, ni, nw)),
            ("receiver_road", self.receiver_road.dim(), (nf, nr, nw)),
        ] {
            if got != want {
                return Err(bad(format!("{name} has shape {got:?}, expected {want:?}")));
            }
        }
        Ok(())
    }

    /// These FRFs at `frequency_hz`, within this body's frequencies
    /// (`source` names them in the error): linear interpolation of real
    /// and imaginary parts between the neighbouring frequencies, as
    /// [`super::FrfTable::body`] reads a table.
    pub fn resampled(&self, frequency_hz: &[f64], source: &str) -> Result<Self, ArgumentError> {
        super::frf_table::check_within(&self.frequency_hz, frequency_hz, source)?;
        let at = |a: &Array3<Complex64>| {
            let (_, rows, cols) = a.dim();
            let mut out = Array3::zeros((frequency_hz.len(), rows, cols));
            for (i, &f) in frequency_hz.iter().enumerate() {
                let (lo, hi, t) = super::frf_table::bracket(&self.frequency_hz, f);
                let (x, y) = (a.index_axis(Axis(0), lo), a.index_axis(Axis(0), hi));
                out.index_axis_mut(Axis(0), i)
                    .zip_mut_with(&x, |o, &v| *o = v * (1.0 - t));
                out.index_axis_mut(Axis(0), i)
                    .zip_mut_with(&y, |o, &v| *o += v * t);
            }
            out
        };
        Ok(Self {
            frequency_hz: frequency_hz.to_vec(),
            interface: self.interface.clone(),
            dims: self.dims.clone(),
            receivers: self.receivers.clone(),
            pressure: self.pressure.clone(),
            interface_receptance: at(&self.interface_receptance),
            receiver_receptance: at(&self.receiver_receptance),
            interface_road: at(&self.interface_road),
            receiver_road: at(&self.receiver_road),
        })
    }

    /// shake's own body of `model` as FRFs at `frequency_hz`: the rigid
    /// body on its suspensions and tires, the powertrain, its mounts and
    /// links taken out, at the body-side point of every mount and link
    /// (interface, in that order) and at every seat track (receivers,
    /// vertical), with the road response. Coupled back
    /// ([`super::couple`]) it gives the assembled model's response.
    pub fn of_model(model: &Model, frequency_hz: &[f64]) -> Result<Self, Error> {
        check_frequencies(frequency_hz)?;
        if model.body().is_none() {
            return Err(ArgumentError::new(
                "model",
                "has no body (its mounts stand on the ground): nothing to write as FRFs",
            )
            .into());
        }
        // The body side: every element on the body and wheels, none that
        // touches the powertrain.
        let n = model.dofs().len();
        let mut s = SystemMatrices::zeros(n, model.n_inputs());
        let mut parts: Vec<Contribution> = element::body::lower(model).into_iter().collect();
        for i in 0..model.wheels().len() {
            parts.push(element::unsprung_mass::lower(model, i));
            parts.push(element::suspension::lower(model, i));
            parts.push(element::tire::lower(model, i));
        }
        for c in &parts {
            debug_assert!(
                c.complex_stiffness.is_empty(),
                "body-side elements are real"
            );
            s.add(c);
        }
        let kinds = model.dofs().kinds();
        let body: Vec<usize> = (0..n)
            .filter(|&i| {
                matches!(
                    kinds[i],
                    DofKind::Translation(RigidBody::Body, _)
                        | DofKind::Rotation(RigidBody::Body, _)
                        | DofKind::WheelHop(_)
                )
            })
            .collect();
        let pick = |m: &DMatrix<f64>, rows: &[usize], cols: &[usize]| {
            DMatrix::from_fn(rows.len(), cols.len(), |i, j| m[(rows[i], cols[j])])
        };
        let n_road = model.wheels().len();
        let roads: Vec<usize> = (0..n_road).collect();
        let (m, c, k) = (
            pick(&s.m, &body, &body),
            pick(&s.c, &body, &body),
            pick(&s.k, &body, &body),
        );
        let (ku, cu) = (pick(&s.ku, &body, &roads), pick(&s.cu, &body, &roads));

        // Each mount's and link's body-side point: its translations, and
        // the body's rotation where the mount has rotational rates.
        let mut points: Vec<(String, Vector3<f64>, usize)> = model
            .mounts()
            .iter()
            .map(|m| {
                (
                    m.name.clone(),
                    m.position,
                    if m.rotational.is_some() { 6 } else { 3 },
                )
            })
            .collect();
        points.extend(
            model
                .links()
                .iter()
                .map(|l| (l.name.clone(), l.body_point, 3)),
        );
        let n_i: usize = points.iter().map(|p| p.2).sum();
        let mut interface_rows = DMatrix::zeros(n_i, body.len());
        let mut at = 0;
        for (_, p, dims) in &points {
            let rows = pick(&kinematics::body_point(model, p), &[0, 1, 2], &body);
            interface_rows.rows_mut(at, 3).copy_from(&rows);
            if *dims == 6 {
                let rotation = kinematics::body_rotation(model);
                interface_rows
                    .rows_mut(at + 3, 3)
                    .copy_from(&pick(&rotation, &[0, 1, 2], &body));
            }
            at += dims;
        }
        let seats = model.seat_tracks();
        let mut receiver_rows = DMatrix::zeros(seats.len(), body.len());
        for (r, seat) in seats.iter().enumerate() {
            let row = kinematics::body_vertical(model, seat.position[0], seat.position[1]);
            receiver_rows.row_mut(r).copy_from(&pick(&row, &[0], &body));
        }
        let to_complex = |m: &DMatrix<f64>| m.map(|v| Complex64::new(v, 0.0));
        let (pi, pr) = (to_complex(&interface_rows), to_complex(&receiver_rows));

        let nf = frequency_hz.len();
        let (np, nr) = (n_i, seats.len());
        let mut out = BodyFrf {
            frequency_hz: frequency_hz.to_vec(),
            dims: points.iter().map(|p| p.2).collect(),
            interface: points.into_iter().map(|(name, _, _)| name).collect(),
            receivers: seats.iter().map(|s| s.name.clone()).collect(),
            pressure: vec![false; seats.len()],
            interface_receptance: Array3::zeros((nf, np, np)),
            receiver_receptance: Array3::zeros((nf, nr, np)),
            interface_road: Array3::zeros((nf, np, n_road)),
            receiver_road: Array3::zeros((nf, nr, n_road)),
        };
        for (i, &f) in frequency_hz.iter().enumerate() {
            let w = TAU * f;
            let z = DMatrix::from_fn(body.len(), body.len(), |a, b| {
                Complex64::new(k[(a, b)] - w * w * m[(a, b)], w * c[(a, b)])
            });
            let lu = z.lu();
            let singular = || SolveError::Singular { frequency_hz: f };
            // Y_B P_i^T and Y_B (K_u + j w C_u).
            let y_pt = lu.solve(&pi.transpose()).ok_or_else(singular)?;
            let road = DMatrix::from_fn(body.len(), n_road, |a, b| {
                Complex64::new(ku[(a, b)], w * cu[(a, b)])
            });
            let y_road = lu.solve(&road).ok_or_else(singular)?;
            let fill = |target: &mut Array3<Complex64>, value: DMatrix<Complex64>| {
                for a in 0..value.nrows() {
                    for b in 0..value.ncols() {
                        target[[i, a, b]] = value[(a, b)];
                    }
                }
            };
            fill(&mut out.interface_receptance, &pi * &y_pt);
            fill(&mut out.receiver_receptance, &pr * &y_pt);
            fill(&mut out.interface_road, &pi * &y_road);
            fill(&mut out.receiver_road, &pr * &y_road);
        }
        Ok(out)
    }
}
