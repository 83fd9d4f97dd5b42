//! The coupling of the powertrain on its mounts with a body given by FRFs
//! (the module docs of [`super`] state the equations), and the transfer
//! paths of the coupled receiver response.

use super::BodyFrf;
use crate::assembly::SystemMatrices;
use crate::element::{self, kinematics};
use crate::error::{ArgumentError, Error, SolveError};
use crate::exchange::bushing::{bushes_of, Direction};
use crate::model::{Model, POWERTRAIN};
use crate::response::Quantity;
use crate::solve::lu::{lu_solve, PivotFailure};
use faer::dyn_stack::{MemBuffer, StackReq};
use faer::linalg::lu::partial_pivoting::{factor, solve};
use faer::{Mat, Par};
use nalgebra::{DMatrix, Matrix6, Vector6};
use ndarray::{Array2, Array3, Axis};
use num_complex::Complex64;
use std::f64::consts::TAU;

/// The coupled response, over the body's frequencies.
///
/// Inputs: the road under each wheel (when the body's road response is
/// given; per metre) then the model's excitations (per N or N m).
/// Connectors: the model's mounts, then its links; interface force
/// `offsets[c] + axis` is connector `c`'s force on the body along VCS x,
/// y, z (axis 0-2) and, for a mount with rotational rates, its moment on
/// the body about them (axis 3-5).
#[derive(Debug, Clone, PartialEq)]
pub struct Coupled {
    /// Hz.
    pub frequency_hz: Vec<f64>,
    /// Input names: wheels (if road FRFs are given), then excitations.
    pub inputs: Vec<String>,
    /// Receiver names (the body's).
    pub receivers: Vec<String>,
    /// Per receiver: a microphone (its values in Pa), else a motion (m).
    pub pressure: Vec<bool>,
    /// Connector names: mounts, then links.
    pub connectors: Vec<String>,
    /// Per connector: its interface DOFs, 3 (a force) or 6 (and a moment).
    pub dims: Vec<usize>,
    /// Per connector: its first row in the interface arrays.
    pub offsets: Vec<usize>,
    /// `(n_f, 6, n_in)`: the powertrain's x, y, z (m) and rx, ry, rz (rad)
    /// per unit input.
    pub powertrain: Array3<Complex64>,
    /// `(n_f, n_i, n_in)`: each connector's force (and moment) on the body,
    /// VCS, N (N m) per unit input.
    pub interface_force: Array3<Complex64>,
    /// `(n_f, n_i, n_in)`: the body-side displacement (and rotation) of
    /// each connector's point, VCS, m (rad) per unit input: `Y_ii g + H_i z`.
    pub interface_displacement: Array3<Complex64>,
    /// `(n_f, r, n_in)`: each receiver's displacement (its unit) per unit input.
    pub receiver: Array3<Complex64>,
    /// `(n_f, n_i, n_in)`: the blocked forces (moments), per unit input: each
    /// connector's force on a body held still (the powertrain on its mounts
    /// on rigid ground), the source's own property, independent of the
    /// body; zero for a road input.
    pub blocked_force: Array3<Complex64>,
    /// `(n_f, r, n_i)`: the body's receptance from each interface force
    /// (moment) to each receiver (the path transfer functions).
    transfer: Array3<Complex64>,
    /// `(n_f, r, n_in)`: the road's direct path (zero for an excitation).
    direct: Array3<Complex64>,
}

impl Coupled {
    /// Number of connectors (mounts and links).
    pub fn n_connectors(&self) -> usize {
        self.connectors.len()
    }

    /// What receiver `r` is reported as: an acceleration (m/s^2, a motion's
    /// `-w^2` times its displacement) or a microphone's sound pressure (Pa).
    pub fn receiver_quantity(&self, r: usize) -> Quantity {
        if self.pressure[r] {
            Quantity::Pressure
        } else {
            Quantity::Acceleration
        }
    }

    /// The factor from receiver `r`'s coupled value (m, or Pa) to what it
    /// is reported as at frequency index `i` ([`Coupled::receiver_quantity`]):
    /// `-w^2`, or 1 for a microphone.
    pub fn reported(&self, r: usize, i: usize) -> f64 {
        if self.pressure[r] {
            1.0
        } else {
            -(TAU * self.frequency_hz[i]).powi(2)
        }
    }

    /// `(n_f, n_in)`: receiver `r`'s acceleration, `-w^2` times its
    /// displacement (m/s^2 per unit input for a seat track).
    pub fn receiver_acceleration(&self, r: usize) -> Array2<Complex64> {
        let mut a = self.receiver.slice(ndarray::s![.., r, ..]).to_owned();
        for (i, &f) in self.frequency_hz.iter().enumerate() {
            let w = TAU * f;
            a.row_mut(i).mapv_inplace(|v| -w * w * v);
        }
        a
    }

    /// `(n_f, n_in)`: the part of receiver `r`'s displacement that goes
    /// through connector `c` along VCS `axis` (0-2 its force, 3-5 its
    /// moment, below its `dims`): the body's transfer function times the
    /// interface force. Summed over every connector and axis, plus
    /// [`Coupled::direct_path`], it is [`Coupled::receiver`].
    pub fn path(&self, r: usize, c: usize, axis: usize) -> Array2<Complex64> {
        let k = self.offsets[c] + axis;
        let t = self.transfer.slice(ndarray::s![.., r, k]);
        let g = self.interface_force.slice(ndarray::s![.., k, ..]);
        Array2::from_shape_fn(g.dim(), |(i, j)| t[i] * g[[i, j]])
    }

    /// `(n_f, n_in)`: the part of receiver `r`'s displacement that comes
    /// from the road through the suspensions directly (zero for an
    /// excitation input).
    pub fn direct_path(&self, r: usize) -> Array2<Complex64> {
        self.direct.slice(ndarray::s![.., r, ..]).to_owned()
    }
}

/// One connector: its powertrain point's kinematics (translation, then
/// rotation: 6 x 6), its stiffness directions (unit vector, `K*(f)`,
/// whether a rotation's), its interface DOFs (3, or 6 with a moment) and
/// where they are: its first multiplier in the system and its point's
/// first row in the body's FRFs.
struct Connector<'a> {
    t: Matrix6<f64>,
    directions: Vec<(nalgebra::Vector3<f64>, &'a Direction<'a>, bool)>,
    dims: usize,
    base: usize,
    row: usize,
}

/// Couples `model`'s powertrain on its mounts with `body` at the body's
/// frequencies (the module docs of [`super`]).
///
/// Refused: a model without a body; a connector without an interface
/// point in `body` (named); a mount with rotational rates whose point has
/// no rotations in `body` (its moment has nowhere to go); an excitation
/// that loads the body; road FRFs for another number of wheels.
pub fn couple(model: &Model, body: &BodyFrf) -> Result<Coupled, Error> {
    let err = |m: String| -> Error { ArgumentError::new("body", m).into() };
    body.check()?;
    if model.body().is_none() {
        return Err(err("the model has no body to replace by FRFs".into()));
    }
    let n_road = body.n_road();
    let n_wheels = model.wheels().len();
    if n_road != 0 && n_road != n_wheels {
        return Err(err(format!(
            "the body's road response has {n_road} wheels, the model {n_wheels}"
        )));
    }
    let bushes = bushes_of(model);
    let mut connectors: Vec<Connector> = Vec::with_capacity(bushes.len());
    let mut base = 6;
    for (k, bush) in bushes.iter().enumerate() {
        let point = body
            .interface
            .iter()
            .position(|p| p == bush.name)
            .ok_or_else(|| {
                err(format!(
                    "no interface point for `{}` in the body's FRFs (interface: {})",
                    bush.name,
                    body.interface.join(", ")
                ))
            })?;
        let rotational = k < model.mounts().len() && model.mounts()[k].rotational.is_some();
        let dims = body.dims[point];
        if rotational && dims < 6 {
            return Err(err(format!(
                "mount `{}` has rotational rates, and the body's FRFs give no rotations (rx, ry, \
                 rz) at its point: its moment has nowhere to go",
                bush.name
            )));
        }
        let p = kinematics::powertrain_point(model, &bush.powertrain_point);
        // Rows 0-2: the point's translation; rows 3-5: the powertrain's rotation.
        let t = Matrix6::from_fn(|r, q| {
            if r < 3 {
                p[(r, POWERTRAIN.start + q)]
            } else {
                f64::from(u8::from(q == r))
            }
        });
        let directions = bush.directions[..if rotational { 6 } else { 3 }]
            .iter()
            .enumerate()
            .filter_map(|(a, d)| Some((bush.axes.column(a % 3).into_owned(), d.as_ref()?, a >= 3)))
            .collect();
        connectors.push(Connector {
            t,
            directions,
            dims,
            base,
            row: body.offset(point),
        });
        base += dims;
    }

    // The free powertrain's mass and the excitations' forces on it.
    let n = model.dofs().len();
    let mut s = SystemMatrices::zeros(n, model.n_inputs());
    s.add(&element::powertrain::lower(model));
    for l in element::loads(model) {
        s.add_load(&l);
    }
    let pt = POWERTRAIN;
    let outside = (0..n).filter(|i| !pt.contains(i));
    let n_exc = model.excitations().len();
    for i in outside {
        if (n_wheels..n_wheels + n_exc).any(|j| s.fu[(i, j)] != 0.0) {
            return Err(err(
                "an excitation loads the body: only excitations on the powertrain can be \
                 coupled with a body given by FRFs"
                    .into(),
            ));
        }
    }
    let mp = s.m.view((pt.start, pt.start), (6, 6)).into_owned();

    let nf = body.frequency_hz.len();
    let nc = connectors.len();
    let ni = base - 6;
    let n_in = n_road + n_exc;
    let size = base;
    let zero = Complex64::new(0.0, 0.0);
    let mut out = Coupled {
        frequency_hz: body.frequency_hz.clone(),
        inputs: (0..n_road)
            .map(|j| model.wheels()[j].name.clone())
            .chain(model.excitations().iter().map(|e| e.name.clone()))
            .collect(),
        receivers: body.receivers.clone(),
        pressure: body.pressure.clone(),
        connectors: bushes.iter().map(|b| b.name.to_string()).collect(),
        dims: connectors.iter().map(|c| c.dims).collect(),
        offsets: connectors.iter().map(|c| c.base - 6).collect(),
        powertrain: Array3::zeros((nf, 6, n_in)),
        interface_force: Array3::zeros((nf, ni, n_in)),
        interface_displacement: Array3::zeros((nf, ni, n_in)),
        receiver: Array3::zeros((nf, body.receivers.len(), n_in)),
        blocked_force: Array3::zeros((nf, ni, n_in)),
        transfer: Array3::zeros((nf, body.receivers.len(), ni)),
        direct: Array3::zeros((nf, body.receivers.len(), n_in)),
    };

    // Scratch, sized once: the system, its right-hand sides, the LU's.
    let mut a = Mat::<Complex64>::zeros(size, size);
    let mut b = Mat::<Complex64>::zeros(size, n_in);
    let mut stiffness = vec![Matrix6::<Complex64>::zeros(); nc];
    let (mut perm, mut perm_inv) = (vec![0usize; size], vec![0usize; size]);
    let mut mem = MemBuffer::new(StackReq::any_of(&[
        factor::lu_in_place_scratch::<usize, Complex64>(size, size, Par::Seq, Default::default()),
        solve::solve_in_place_scratch::<usize, Complex64>(size, n_in, Par::Seq),
    ]));
    // Interface rows of the body's FRFs for connector c, axis x.
    let row = |c: &Connector, axis: usize| c.row + axis;

    for (i, &f) in body.frequency_hz.iter().enumerate() {
        let w = TAU * f;
        // This frequency's slabs (2-D views: cheaper to index).
        let y_ii = body.interface_receptance.index_axis(Axis(0), i);
        let h_i = body.interface_road.index_axis(Axis(0), i);
        for (k, c) in stiffness.iter_mut().zip(&connectors) {
            *k = Matrix6::zeros();
            for (e, d, rotation) in &c.directions {
                let e = e.map(|v| Complex64::new(v, 0.0));
                let at = if *rotation { 3 } else { 0 };
                let mut block = k.fixed_view_mut::<3, 3>(at, at);
                block += e * e.transpose() * d.at(f);
            }
        }
        a.fill(zero);
        b.fill(zero);
        for r in 0..6 {
            for q in 0..6 {
                a[(r, q)] = Complex64::new(-w * w * mp[(r, q)], 0.0);
            }
        }
        for (ca, (c, k)) in connectors.iter().zip(&stiffness).enumerate() {
            let (base, n) = (c.base, c.dims);
            // Powertrain rows: + T_c^T g_c.  Interface rows: -K_c T_c q.
            for x in 0..n {
                for q in 0..6 {
                    a[(q, base + x)] = Complex64::new(c.t[(x, q)], 0.0);
                    let mut v = zero;
                    for y in 0..n {
                        v -= k[(x, y)] * c.t[(y, q)];
                    }
                    a[(base + x, q)] = v;
                }
            }
            // I + K_c Y_ii[c, d].
            for (cb, d) in connectors.iter().enumerate() {
                for x in 0..n {
                    for z in 0..d.dims {
                        let mut v = if ca == cb && x == z {
                            Complex64::new(1.0, 0.0)
                        } else {
                            zero
                        };
                        for y in 0..n {
                            v += k[(x, y)] * y_ii[[row(c, y), row(d, z)]];
                        }
                        a[(base + x, d.base + z)] = v;
                    }
                }
            }
            // Road: -K_c H_i[c] z.
            for j in 0..n_road {
                for x in 0..n {
                    let mut v = zero;
                    for y in 0..n {
                        v -= k[(x, y)] * h_i[[row(c, y), j]];
                    }
                    b[(base + x, j)] = v;
                }
            }
        }
        for e in 0..n_exc {
            for q in 0..6 {
                b[(q, n_road + e)] = Complex64::new(s.fu[(pt.start + q, n_wheels + e)], 0.0);
            }
        }
        let tol = f64::EPSILON * size as f64 * a.norm_max();
        lu_solve(
            a.as_mut(),
            b.as_mut(),
            &mut perm,
            &mut perm_inv,
            &mut mem,
            tol,
        )
        .map_err(|failure| match failure {
            PivotFailure::Tiny => SolveError::Singular { frequency_hz: f },
            PivotFailure::NonFinite => SolveError::Overflow { frequency_hz: f },
        })?;
        blocked_forces(
            (w, &mp),
            &connectors,
            &stiffness,
            |q, e| s.fu[(pt.start + q, n_wheels + e)],
            out.blocked_force.index_axis_mut(ndarray::Axis(0), i),
            (n_road, n_exc),
        )
        .ok_or(SolveError::Singular { frequency_hz: f })?;
        for j in 0..n_in {
            for q in 0..6 {
                out.powertrain[[i, q, j]] = b[(q, j)];
            }
            for k in 0..ni {
                out.interface_force[[i, k, j]] = b[(6 + k, j)];
            }
        }
        let g = out.interface_force.index_axis(Axis(0), i);
        let mut u_i = out.interface_displacement.index_axis_mut(Axis(0), i);
        for c in &connectors {
            for x in 0..c.dims {
                let y_row = y_ii.row(row(c, x));
                for j in 0..n_in {
                    let mut u = if j < n_road {
                        h_i[[row(c, x), j]]
                    } else {
                        zero
                    };
                    for d in &connectors {
                        for z in 0..d.dims {
                            u += y_row[row(d, z)] * g[[d.base - 6 + z, j]];
                        }
                    }
                    u_i[[c.base - 6 + x, j]] = u;
                }
            }
        }
        for r in 0..body.receivers.len() {
            for c in &connectors {
                for x in 0..c.dims {
                    out.transfer[[i, r, c.base - 6 + x]] =
                        body.receiver_receptance[[i, r, row(c, x)]];
                }
            }
            for j in 0..n_in {
                let mut y = if j < n_road {
                    body.receiver_road[[i, r, j]]
                } else {
                    zero
                };
                out.direct[[i, r, j]] = y;
                for k in 0..ni {
                    y += out.transfer[[i, r, k]] * out.interface_force[[i, k, j]];
                }
                out.receiver[[i, r, j]] = y;
            }
        }
    }
    Ok(out)
}

/// The blocked forces at one frequency into `out` (`3 n_c` rows, the
/// inputs' columns; road columns stay zero): the powertrain on its
/// connectors with their body ends held, `(Z_P + sum T_c^T K_c T_c) q = f`,
/// and `g_c = K_c T_c q`. Fixed-size (stack) algebra: no allocation. `None`
/// when the powertrain on rigid ground is singular at this frequency.
fn blocked_forces(
    (w, mp): (f64, &DMatrix<f64>),
    connectors: &[Connector<'_>],
    stiffness: &[Matrix6<Complex64>],
    force: impl Fn(usize, usize) -> f64,
    mut out: ndarray::ArrayViewMut2<'_, Complex64>,
    (n_road, n_exc): (usize, usize),
) -> Option<()> {
    // A connector without a moment: its force's 3 rows alone.
    let mut z = Matrix6::<Complex64>::from_fn(|r, q| Complex64::new(-w * w * mp[(r, q)], 0.0));
    for (c, k) in connectors.iter().zip(stiffness) {
        let t = c.t.map(|v| Complex64::new(v, 0.0));
        if c.dims == 6 {
            z += t.transpose() * (k * t);
        } else {
            let t3 = t.fixed_rows::<3>(0);
            z += t3.transpose() * (k.fixed_view::<3, 3>(0, 0) * t3);
        }
    }
    let lu = z.lu();
    for e in 0..n_exc {
        let f = Vector6::<Complex64>::from_fn(|q, _| Complex64::new(force(q, e), 0.0));
        let q = lu.solve(&f)?;
        for (c, k) in connectors.iter().zip(stiffness) {
            let t = c.t.map(|v| Complex64::new(v, 0.0));
            let g = k * (t * q);
            for x in 0..c.dims {
                out[[c.base - 6 + x, n_road + e]] = g[x];
            }
        }
    }
    Some(())
}
