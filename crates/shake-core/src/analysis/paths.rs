//! Transfer paths of an engine-order response through a body given by its
//! FRFs: per connector (mount or link) and VCS direction, the part of a
//! receiver's acceleration that goes through it, the interface forces of
//! the coupled system and the blocked forces of the source.
//!
//! Invariant: at each engine speed the paths sum to the coupled response
//! exactly (the road's direct path is zero for engine excitations), since
//! the coupled response is formed as that sum ([`Coupled::path`]).

use super::{OrderResponse, DEFAULT_EXCITATION};
use crate::error::{ArgumentError, Error};
use crate::model::Model;
use crate::response::InputKind;
use crate::substructure::{couple, read_body, BodyFrf, Coupled};
use ndarray::Array2;
use num_complex::Complex64;

/// The VCS directions of a path: a force's x, y, z, then a moment's rx,
/// ry, rz (a mount with rotational rates).
pub const DIRECTIONS: [&str; 6] = ["x", "y", "z", "rx", "ry", "rz"];

/// The index of `receiver` among `receivers`, or an error listing them.
fn receiver_index(receivers: &[String], receiver: &str) -> Result<usize, ArgumentError> {
    receivers.iter().position(|n| n == receiver).ok_or_else(|| {
        ArgumentError::new(
            "receiver",
            format!(
                "unknown receiver `{receiver}`; the body's receivers: {}",
                receivers.join(", ")
            ),
        )
    })
}

/// The transfer paths of one receiver's response to an engine order.
#[derive(Debug, Clone, PartialEq)]
pub struct OrderPaths {
    /// Engine speeds, rpm.
    pub rpm: Vec<f64>,
    /// `order rpm / 60`, Hz.
    pub frequency_hz: Vec<f64>,
    /// The receiver's name.
    pub receiver: String,
    /// The unit of `contribution` and `total`: `m/s^2` (a receiver's
    /// acceleration) or `Pa` (a microphone's sound pressure).
    pub unit: &'static str,
    /// The paths: connector (mount, then link) and VCS direction.
    pub paths: Vec<(String, &'static str)>,
    /// `(n_rpm, n_paths)`: each path's part of the receiver's acceleration
    /// (or sound pressure), complex amplitude.
    pub contribution: Array2<Complex64>,
    /// The coupled receiver acceleration, m/s^2 (the paths' sum).
    pub total: Vec<Complex64>,
    /// `(n_rpm, n_paths)`: the coupled interface force, N (connector on
    /// body; N m on a moment path, rx, ry, rz).
    pub interface_force: Array2<Complex64>,
    /// `(n_rpm, n_paths)`: the blocked force, N (connector on a held body;
    /// N m on a moment path).
    pub blocked_force: Array2<Complex64>,
}

impl OrderPaths {
    /// The paths' indices, largest first: by the peak of each path's
    /// contribution's magnitude over the speeds.
    pub fn ranked(&self) -> Vec<usize> {
        rank(&self.contribution, None)
    }

    /// The paths' indices, largest first at speed index `i` (the idle
    /// speed of a one-speed result).
    ///
    /// # Panics
    /// If `i` is out of range.
    pub fn ranked_at(&self, i: usize) -> Vec<usize> {
        rank(&self.contribution, Some(i))
    }
}

/// The columns (paths) of `contribution` `(n, n_paths)`, largest first:
/// by their magnitude at row `at`, or by each one's peak over the rows;
/// ties in path order.
///
/// # Panics
/// If `at` is out of range.
pub fn rank(contribution: &Array2<Complex64>, at: Option<usize>) -> Vec<usize> {
    let size = |p: usize| match at {
        Some(i) => contribution[[i, p]].norm(),
        None => contribution
            .column(p)
            .iter()
            .map(|v| v.norm())
            .fold(0.0, f64::max),
    };
    let mut order: Vec<usize> = (0..contribution.ncols()).collect();
    order.sort_by(|&a, &b| size(b).total_cmp(&size(a)).then(a.cmp(&b)));
    order
}

/// The share of `part` in `total`, percent: its component in phase with
/// the total, `100 Re(part conj(total)) / |total|^2`; parts that sum to the
/// total have shares that sum to 100 (a negative share cancels).
pub fn share_percent(part: Complex64, total: Complex64) -> f64 {
    100.0 * (part * total.conj()).re / total.norm_sqr()
}

/// The transfer paths of `receiver` (one of `body.receivers`) for the
/// engine-order response `order` of `model`: the body's FRFs read from
/// the model's `body.frf` at the order's frequencies, coupled
/// ([`couple`]), the inputs weighted as the order weights them.
pub fn order_paths(
    model: &Model,
    order: &OrderResponse,
    receiver: &str,
) -> Result<OrderPaths, Error> {
    let body = read_body(model, Some(&order.frequency_hz), false)?;
    order_paths_with(model, &body, order, receiver)
}

/// As [`order_paths`] with the body's FRFs given (read once, recoupled
/// for each variant of the model: a "what if" changes a mount and calls
/// this again with the same `body`).
pub fn order_paths_with(
    model: &Model,
    body: &BodyFrf,
    order: &OrderResponse,
    receiver: &str,
) -> Result<OrderPaths, Error> {
    if body.frequency_hz != order.frequency_hz {
        return Err(ArgumentError::new(
            "body",
            "its FRFs are at other frequencies than the order's (read them at order rpm / 60)",
        )
        .into());
    }
    let r = receiver_index(&body.receivers, receiver)?;
    let with_default;
    let model = if model.excitation_names().is_empty() && order.excitation == DEFAULT_EXCITATION {
        with_default = crate::analysis::order::crank_torque_model(model)?;
        &with_default
    } else {
        model
    };
    let coupled = couple(model, body)?;
    Ok(combine(&coupled, order, r))
}

/// The coupled unit responses weighted by the order's inputs.
fn combine(c: &Coupled, order: &OrderResponse, r: usize) -> OrderPaths {
    let n = order.rpm.len();
    let ni = c.interface_force.dim().1;
    let inputs = &order.labels().inputs;
    // Each coupled input's weight at each speed (zero where the order
    // does not drive it).
    let weight = |j: usize, i: usize| {
        inputs
            .iter()
            .position(|name| *name == c.inputs[j])
            .map_or(Complex64::new(0.0, 0.0), |k| order.input_weight(k, i))
    };
    let weights = Array2::from_shape_fn((n, c.inputs.len()), |(i, j)| weight(j, i));
    let (paths, contribution) = contributions(c, r, &weights);
    let total = (0..n)
        .map(|i| {
            let y: Complex64 = (0..c.inputs.len())
                .map(|j| c.receiver[[i, r, j]] * weights[[i, j]])
                .sum();
            y * c.reported(r, i)
        })
        .collect();
    let forces = |a: &ndarray::Array3<Complex64>| {
        Array2::from_shape_fn((n, ni), |(i, k)| {
            (0..c.inputs.len())
                .map(|j| a[[i, k, j]] * weights[[i, j]])
                .sum()
        })
    };
    OrderPaths {
        rpm: order.rpm.clone(),
        frequency_hz: c.frequency_hz.clone(),
        receiver: c.receivers[r].clone(),
        unit: c.receiver_quantity(r).unit(),
        paths,
        contribution,
        total,
        interface_force: forces(&c.interface_force),
        blocked_force: forces(&c.blocked_force),
    }
}

/// The transfer paths of one receiver's response to one input, per unit
/// input, against frequency.
#[derive(Debug, Clone, PartialEq)]
pub struct FrequencyPaths {
    /// Hz.
    pub frequency_hz: Vec<f64>,
    /// The receiver's name.
    pub receiver: String,
    /// The input's name: a wheel (road displacement) or an excitation.
    pub input: String,
    /// The unit of the values: `(m/s^2)/m` per road displacement,
    /// `(m/s^2)/N` or `(m/s^2)/(N m)` per excitation (`Pa/m`, `Pa/N`,
    /// `Pa/(N m)` for a microphone).
    pub unit: &'static str,
    /// The paths: connector (mount, then link) and VCS direction.
    pub paths: Vec<(String, &'static str)>,
    /// `(n_f, n_paths)`: each path's part of the receiver's acceleration.
    pub contribution: Array2<Complex64>,
    /// The road's direct path through the suspensions and tires (zero for
    /// an excitation).
    pub direct: Vec<Complex64>,
    /// The coupled receiver acceleration: the paths' and the direct path's
    /// sum.
    pub total: Vec<Complex64>,
    /// `(n_f, n_paths)`: the coupled interface force, N (N m on a moment
    /// path) per unit input.
    pub interface_force: Array2<Complex64>,
    /// `(n_f, n_paths)`: the blocked force, N (N m) per unit input (zero
    /// for a road input).
    pub blocked_force: Array2<Complex64>,
}

/// The transfer paths of `receiver` for `input` (a wheel whose road FRFs
/// the body gives, or an excitation) from the coupled response `c`.
pub fn frequency_paths(
    model: &Model,
    c: &Coupled,
    receiver: &str,
    input: &str,
) -> Result<FrequencyPaths, Error> {
    let r = receiver_index(&c.receivers, receiver)?;
    let j = c.inputs.iter().position(|n| n == input).ok_or_else(|| {
        ArgumentError::new(
            "input",
            format!(
                "unknown input `{input}`; the coupled inputs: {} (a wheel's road input needs \
                 body.road)",
                c.inputs.join(", ")
            ),
        )
    })?;
    let n_exc = model.excitations().len();
    let kind = if j + n_exc < c.inputs.len() {
        InputKind::Road
    } else {
        match model.excitations()[j + n_exc - c.inputs.len()].kind {
            crate::model::ExcitationKind::Torque { .. } => InputKind::Torque,
            _ => InputKind::Force,
        }
    };
    let unit = c.receiver_quantity(r).per_input(kind);
    let n = c.frequency_hz.len();
    let ni = c.interface_force.dim().1;
    let accel = |i: usize| c.reported(r, i);
    let one = Array2::from_shape_fn((n, c.inputs.len()), |(_, k)| {
        Complex64::new(if k == j { 1.0 } else { 0.0 }, 0.0)
    });
    let (paths, contribution) = contributions(c, r, &one);
    let direct = c.direct_path(r);
    Ok(FrequencyPaths {
        frequency_hz: c.frequency_hz.clone(),
        receiver: c.receivers[r].clone(),
        input: c.inputs[j].clone(),
        unit,
        paths,
        contribution,
        direct: (0..n).map(|i| direct[[i, j]] * accel(i)).collect(),
        total: (0..n).map(|i| c.receiver[[i, r, j]] * accel(i)).collect(),
        interface_force: Array2::from_shape_fn((n, ni), |(i, k)| c.interface_force[[i, k, j]]),
        blocked_force: Array2::from_shape_fn((n, ni), |(i, k)| c.blocked_force[[i, k, j]]),
    })
}

/// The paths of receiver `r` of `c` and their parts of its acceleration,
/// `(n_f, n_paths)`: each path's unit responses weighted by `weights`
/// `(n_f, n_in)` and summed over the inputs, times `-w^2` (a microphone's
/// as they are).
fn contributions(
    c: &Coupled,
    r: usize,
    weights: &Array2<Complex64>,
) -> (Vec<(String, &'static str)>, Array2<Complex64>) {
    let n = c.frequency_hz.len();
    let ni = c.interface_force.dim().1;
    let mut contribution = Array2::zeros((n, ni));
    let mut paths = Vec::with_capacity(ni);
    for (ca, name) in c.connectors.iter().enumerate() {
        for (axis, d) in DIRECTIONS[..c.dims[ca]].iter().enumerate() {
            paths.push((name.clone(), *d));
            let p = c.path(r, ca, axis);
            for i in 0..n {
                let v: Complex64 = (0..c.inputs.len())
                    .map(|j| p[[i, j]] * weights[[i, j]])
                    .sum();
                contribution[[i, c.offsets[ca] + axis]] = v * c.reported(r, i);
            }
        }
    }
    (paths, contribution)
}
