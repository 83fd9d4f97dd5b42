//! Modes of the whole vehicle and of the powertrain mounting system.
//!
//! - Undamped: the generalised symmetric eigenproblem `K phi = w^2 M phi`,
//!   reduced with the Cholesky factor of `M` (`M = L L^T`,
//!   `A = L^-1 K L^-T`, `phi = L^-T y`). Shapes are mass-normalised
//!   (`phi^T M phi = 1`) and sorted by frequency.
//! - Damped: eigenvalues `lambda` of the first-order form
//!   `[[0, I], [-M^-1 K, -M^-1 C]]`. An underdamped mode is a conjugate pair,
//!   `w_n = |lambda|`, `zeta = -Re(lambda) / |lambda|`, `w_d = |Im(lambda)|`;
//!   an overdamped mode is a pair of real roots `l1, l2 < 0`,
//!   `w_n = sqrt(l1 l2)`, `zeta = -(l1 + l2) / (2 w_n) >= 1`, `w_d = 0`. Each
//!   damped mode is matched to the undamped mode its shape resembles most
//!   (mass-weighted MAC), so every mode carries both.
//! - Kinetic-energy distribution of mode `j` over DOF `i`:
//!   `100 phi_ij (M phi_j)_i / (phi_j^T M phi_j)`; each column sums to 100.
//! - Powertrain mounting system: the powertrain on its mounts with the body
//!   held fixed. The fluid DOFs are condensed out of the mount stiffness,
//!   statically (`w -> 0`) or at a reference frequency (real part of the
//!   condensed dynamic stiffness). The torque roll axis is the unit vector
//!   along `I^-1 e` (`e` the crank axis), signed to point along `e`.

use crate::assembly::assemble;
use crate::error::{ArgumentError, SolveError};
use crate::model::{Model, POWERTRAIN};
use faer::Mat;
use nalgebra::{DMatrix, DVector, Vector3};
use num_complex::Complex64;
use std::f64::consts::TAU;

/// Undamped natural frequencies (Hz, ascending) and mass-normalised shapes
/// (columns) of `k phi = w^2 m phi`.
///
/// # Panics
/// If `m` is not positive definite (a validated model's mass matrix always is).
pub fn undamped(m: &DMatrix<f64>, k: &DMatrix<f64>) -> (DVector<f64>, DMatrix<f64>) {
    let l = m
        .clone()
        .cholesky()
        .expect("mass matrix is positive definite")
        .l();
    let l_inv = l.try_inverse().expect("Cholesky factor is invertible");
    let a = &l_inv * k * l_inv.transpose();
    let a = (&a + a.transpose()) * 0.5;
    let eig = a.symmetric_eigen();
    let mut order: Vec<usize> = (0..eig.eigenvalues.len()).collect();
    order.sort_by(|&i, &j| eig.eigenvalues[i].total_cmp(&eig.eigenvalues[j]));
    let n = order.len();
    let freq = DVector::from_iterator(
        n,
        order
            .iter()
            .map(|&i| eig.eigenvalues[i].max(0.0).sqrt() / TAU),
    );
    let y = DMatrix::from_fn(n, n, |r, c| eig.eigenvectors[(r, order[c])]);
    let mut phi = l_inv.transpose() * y;
    // Sign convention: the largest component of each shape is positive.
    for mut col in phi.column_iter_mut() {
        let imax = col.iamax();
        if col[imax] < 0.0 {
            col.neg_mut();
        }
    }
    (freq, phi)
}

/// Kinetic-energy distribution (percent) of each column of `shapes` over
/// DOFs: `100 phi_ij (M phi_j)_i / (phi_j^T M phi_j)`. Same shape as `shapes`.
pub fn energy_percent(m: &DMatrix<f64>, shapes: &DMatrix<f64>) -> DMatrix<f64> {
    let mp = m * shapes;
    DMatrix::from_fn(shapes.nrows(), shapes.ncols(), |i, j| {
        let total = shapes.column(j).dot(&mp.column(j));
        100.0 * shapes[(i, j)] * mp[(i, j)] / total
    })
}

/// A damped mode: one eigenvalue of the first-order form (or an overdamped pair).
#[derive(Debug, Clone, PartialEq)]
pub struct DampedMode {
    /// `w_n / 2 pi`, Hz.
    pub natural_frequency_hz: f64,
    /// `w_d / 2 pi`, Hz (0 when overdamped).
    pub damped_frequency_hz: f64,
    /// `zeta` (>= 1 when overdamped).
    pub damping_ratio: f64,
    /// True for a pair of real roots.
    pub overdamped: bool,
    /// Displacement part of the eigenvector, scaled so its largest component is 1.
    pub shape: DVector<Complex64>,
}

/// Damped modes of `m qddot + c qdot + k q = 0`, sorted by damped frequency
/// (overdamped ones, with damped frequency 0, by natural frequency first).
///
/// # Panics
/// If `m` is not positive definite (a validated model's mass matrix always is).
pub fn damped(
    m: &DMatrix<f64>,
    c: &DMatrix<f64>,
    k: &DMatrix<f64>,
) -> Result<Vec<DampedMode>, SolveError> {
    let n = m.nrows();
    let m_inv = m
        .clone()
        .cholesky()
        .expect("mass matrix is positive definite")
        .inverse();
    let (mk, mc) = (&m_inv * k, &m_inv * c);
    let a = Mat::<f64>::from_fn(2 * n, 2 * n, |i, j| match (i < n, j < n) {
        (true, true) => 0.0,
        (true, false) => f64::from(u8::from(i == j - n)),
        (false, true) => -mk[(i - n, j)],
        (false, false) => -mc[(i - n, j - n)],
    });
    let eig = a.eigen().map_err(|_| SolveError::NoConvergence {
        what: "damped modes",
    })?;
    let (s, u) = (eig.S().column_vector(), eig.U());
    let scale = (0..2 * n).map(|i| s[i].norm()).fold(1.0, f64::max);
    let shape_of = |j: usize| {
        let v = DVector::from_fn(n, |i, _| u[(i, j)]);
        let imax = (0..n)
            .max_by(|&a, &b| v[a].norm().total_cmp(&v[b].norm()))
            .unwrap_or(0);
        let pivot = v[imax];
        if pivot.norm() > 0.0 {
            v / pivot
        } else {
            v
        }
    };
    let mut modes = Vec::new();
    let mut real_roots = Vec::new();
    for j in 0..2 * n {
        let l = s[j];
        if l.im.abs() <= 1e-9 * scale {
            real_roots.push((l.re, j));
        } else if l.im > 0.0 {
            let wn = l.norm();
            modes.push(DampedMode {
                natural_frequency_hz: wn / TAU,
                damped_frequency_hz: l.im / TAU,
                damping_ratio: -l.re / wn,
                overdamped: false,
                shape: shape_of(j),
            });
        }
    }
    // Real roots pair up by shape: each root goes with the remaining root
    // whose shape it resembles most.
    let mac = |a: &DVector<Complex64>, b: &DVector<Complex64>| {
        let ab = a.dotc(b).norm_sqr();
        ab / (a.dotc(a).re * b.dotc(b).re)
    };
    let mut pool: Vec<(f64, DVector<Complex64>)> = real_roots
        .into_iter()
        .map(|(l, j)| (l, shape_of(j)))
        .collect();
    pool.sort_by(|a, b| a.0.total_cmp(&b.0));
    while let Some((l1, v1)) = pool.pop() {
        let partner =
            (0..pool.len()).max_by(|&a, &b| mac(&v1, &pool[a].1).total_cmp(&mac(&v1, &pool[b].1)));
        let l2 = partner.map(|p| pool.remove(p).0).unwrap_or(l1);
        let wn = (l1 * l2).abs().sqrt();
        modes.push(DampedMode {
            natural_frequency_hz: wn / TAU,
            damped_frequency_hz: 0.0,
            damping_ratio: if wn > 0.0 {
                -(l1 + l2) / (2.0 * wn)
            } else {
                f64::INFINITY
            },
            overdamped: true,
            shape: v1,
        });
    }
    modes.sort_by(|a, b| {
        (a.damped_frequency_hz, a.natural_frequency_hz)
            .partial_cmp(&(b.damped_frequency_hz, b.natural_frequency_hz))
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    Ok(modes)
}

/// The plain name of a DOF for mode names (`body.z` -> `body bounce`).
pub fn dof_plain_name(dof: &str) -> String {
    let plain = |body: &str, axis: &str| -> Option<String> {
        let motion = match axis {
            "x" => "fore-aft",
            "y" => "lateral",
            "z" => "bounce",
            "rx" => "roll",
            "ry" => "pitch",
            "rz" => "yaw",
            _ => return None,
        };
        Some(format!("{body} {motion}"))
    };
    if let Some((body, axis)) = dof.split_once('.') {
        if body == "powertrain" || body == "body" {
            if let Some(p) = plain(body, axis) {
                return p;
            }
        }
    }
    if let Some(w) = dof
        .strip_prefix("wheel.")
        .and_then(|r| r.strip_suffix(".z"))
    {
        return format!("{w} wheel hop");
    }
    if let Some(m) = dof
        .strip_prefix("mount.")
        .and_then(|r| r.strip_suffix(".fluid"))
    {
        return format!("{m} mount fluid");
    }
    dof.to_string()
}

/// A mode's plain name from its energy column: the dominant DOF and its
/// share, plus the second when it holds at least 25 %, e.g. `body bounce 91%`
/// or `powertrain pitch 52% + body bounce 31%`.
pub fn mode_name(dofs: &[String], energy: &[f64]) -> String {
    let mut order: Vec<usize> = (0..energy.len()).collect();
    order.sort_by(|&a, &b| energy[b].total_cmp(&energy[a]));
    let part = |i: usize| format!("{} {:.0}%", dof_plain_name(&dofs[i]), energy[i]);
    match order.as_slice() {
        [a, b, ..] if energy[*b] >= 25.0 => format!("{} + {}", part(*a), part(*b)),
        [a, ..] => part(*a),
        [] => String::new(),
    }
}

/// The modes of a whole model, columns in order of undamped frequency.
#[derive(Debug, Clone, PartialEq)]
pub struct Modes {
    /// DOF names (rows of `shapes` and `energy_percent`).
    pub dof_names: Vec<String>,
    /// Undamped natural frequencies, Hz, ascending.
    pub frequency_hz: Vec<f64>,
    /// Mass-normalised undamped shapes, (n_dof, n_modes).
    pub shapes: DMatrix<f64>,
    /// Damped natural frequency of the matching damped mode, Hz (0 if overdamped).
    pub damped_frequency_hz: Vec<f64>,
    /// Damping ratio of the matching damped mode.
    pub damping_ratio: Vec<f64>,
    /// Whether the matching damped mode is overdamped.
    pub overdamped: Vec<bool>,
    /// Complex shape of the matching damped mode, (n_dof, n_modes), largest component 1.
    pub damped_shapes: DMatrix<Complex64>,
    /// Kinetic-energy distribution, percent, (n_dof, n_modes); columns sum to 100.
    pub energy_percent: DMatrix<f64>,
    /// Plain names, e.g. `body bounce 91%`.
    pub names: Vec<String>,
}

/// Matches damped modes to undamped shapes one to one by mass-weighted MAC,
/// best pairs first. Returns, per undamped mode, the index of its damped mode.
fn match_modes(m: &DMatrix<f64>, phi: &DMatrix<f64>, damped: &[DampedMode]) -> Vec<usize> {
    let n = phi.ncols();
    let mc = m.map(|v| Complex64::new(v, 0.0));
    let mut pairs = Vec::new();
    for j in 0..n {
        let p = phi.column(j).map(|v| Complex64::new(v, 0.0));
        for (k, d) in damped.iter().enumerate() {
            let num = p.dot(&(&mc * &d.shape)).norm_sqr();
            let den = p.dot(&(&mc * &p)).re * d.shape.dotc(&(&mc * &d.shape)).re;
            pairs.push((num / den, j, k));
        }
    }
    pairs.sort_by(|a, b| b.0.total_cmp(&a.0));
    let mut of_mode = vec![usize::MAX; n];
    let mut taken = vec![false; damped.len()];
    for (_, j, k) in pairs {
        if of_mode[j] == usize::MAX && !taken[k] {
            of_mode[j] = k;
            taken[k] = true;
        }
    }
    of_mode
}

/// The powertrain mounting-system modes: 6 DOFs, body held fixed.
#[derive(Debug, Clone, PartialEq)]
pub struct PowertrainModes {
    /// `powertrain.x` ... `powertrain.rz`.
    pub dof_names: Vec<String>,
    /// Frequencies, Hz, ascending (6).
    pub frequency_hz: Vec<f64>,
    /// Mass-normalised shapes, (6 dofs, 6 modes).
    pub shapes: DMatrix<f64>,
    /// Kinetic-energy distribution, percent, (6 dofs, 6 modes); columns sum to 100.
    pub energy_percent: DMatrix<f64>,
    /// Plain names of the modes.
    pub names: Vec<String>,
    /// Unit vector along `I^-1 e`, VCS, pointing along the crank axis `e`.
    pub torque_roll_axis: [f64; 3],
    /// Index of the roll mode: the mode whose rotation is largest about the
    /// torque roll axis (rotational energy share times |cos| of the angle).
    pub roll_mode: usize,
    /// Angle between the roll mode's rotation axis and the torque roll axis, degrees (0-90).
    pub roll_axis_angle_deg: f64,
    /// Reference frequency of the mount stiffness, Hz (`None`: static).
    pub at_hz: Option<f64>,
}

impl Model {
    /// Undamped natural frequencies of the whole model, Hz, ascending.
    pub fn natural_frequencies_hz(&self) -> Vec<f64> {
        let s = assemble(self);
        undamped(&s.m, &s.k).0.iter().copied().collect()
    }

    /// Undamped and damped modes of the whole model with energy
    /// distributions and plain names.
    pub fn modes(&self) -> Result<Modes, SolveError> {
        let s = assemble(self);
        let (freq, phi) = undamped(&s.m, &s.k);
        let damped = damped(&s.m, &s.c, &s.k)?;
        let of_mode = match_modes(&s.m, &phi, &damped);
        let energy = energy_percent(&s.m, &phi);
        let dofs = self.dofs().names().to_vec();
        let n = phi.ncols();
        let pick = |j: usize| damped.get(of_mode[j]);
        Ok(Modes {
            names: (0..n)
                .map(|j| mode_name(&dofs, energy.column(j).as_slice()))
                .collect(),
            frequency_hz: freq.iter().copied().collect(),
            damped_frequency_hz: (0..n)
                .map(|j| pick(j).map_or(f64::NAN, |d| d.damped_frequency_hz))
                .collect(),
            damping_ratio: (0..n)
                .map(|j| pick(j).map_or(f64::NAN, |d| d.damping_ratio))
                .collect(),
            overdamped: (0..n)
                .map(|j| pick(j).is_some_and(|d| d.overdamped))
                .collect(),
            damped_shapes: DMatrix::from_fn(phi.nrows(), n, |i, j| {
                pick(j).map_or(Complex64::new(f64::NAN, f64::NAN), |d| d.shape[i])
            }),
            dof_names: dofs,
            shapes: phi,
            energy_percent: energy,
        })
    }

    /// The torque roll axis: unit vector along `I^-1 e`, pointing along the crank axis `e`.
    pub fn torque_roll_axis(&self) -> Vector3<f64> {
        let pt = self.powertrain();
        let e = pt.crank_axis;
        let t = pt
            .inertia
            .try_inverse()
            .expect("inertia tensor is positive definite")
            * e;
        let t = t.normalize();
        if t.dot(&e) < 0.0 {
            -t
        } else {
            t
        }
    }

    /// The 6 x 6 mount stiffness seen by the powertrain with the body held
    /// fixed, fluid DOFs condensed at `at_hz` (`None`: static, `w -> 0`);
    /// at a frequency, the real (storage) part of the condensed dynamic stiffness.
    pub fn powertrain_mount_stiffness(
        &self,
        at_hz: Option<f64>,
    ) -> Result<DMatrix<f64>, ArgumentError> {
        let w = match at_hz {
            None => 0.0,
            Some(f) if f.is_finite() && f >= 0.0 => TAU * f,
            Some(f) => {
                return Err(ArgumentError::new(
                    "at_hz",
                    format!("must be finite and >= 0 Hz, got {f}"),
                ))
            }
        };
        let s = assemble(self);
        let p: Vec<usize> = POWERTRAIN.collect();
        let fl: Vec<usize> = (0..self.mounts().len())
            .filter_map(|i| self.dofs().fluid(i))
            .collect();
        let d = |rows: &[usize], cols: &[usize]| {
            DMatrix::from_fn(rows.len(), cols.len(), |i, j| {
                let (a, b) = (rows[i], cols[j]);
                Complex64::new(s.k[(a, b)] - w * w * s.m[(a, b)], w * s.c[(a, b)])
            })
        };
        let mut k = d(&p, &p);
        if !fl.is_empty() {
            let dff = d(&fl, &fl);
            let dpf = d(&p, &fl);
            // Singular only at the undamped resonance of a fluid column (b_i = 0).
            let x = dff.lu().solve(&dpf.transpose()).ok_or_else(|| {
                ArgumentError::new(
                    "at_hz",
                    format!(
                        "{} Hz is the undamped resonance of a hydraulic mount's fluid column: \
                         its condensed stiffness is unbounded there",
                        at_hz.unwrap_or(0.0)
                    ),
                )
            })?;
            k -= &dpf * x;
        }
        // The powertrain's own inertia is not stiffness: add back -w^2 M_pp.
        Ok(DMatrix::from_fn(6, 6, |i, j| {
            k[(i, j)].re + w * w * s.m[(p[i], p[j])]
        }))
    }

    /// Modes of the powertrain on its mounts, body held fixed, mount
    /// stiffness static (`at_hz = None`) or at a reference frequency.
    pub fn powertrain_modes(&self, at_hz: Option<f64>) -> Result<PowertrainModes, ArgumentError> {
        let k = self.powertrain_mount_stiffness(at_hz)?;
        let s = assemble(self);
        let m = s.m.view((0, 0), (6, 6)).into_owned();
        let (freq, phi) = undamped(&m, &k);
        let energy = energy_percent(&m, &phi);
        let dofs: Vec<String> = self.dofs().names()[POWERTRAIN].to_vec();
        let tra = self.torque_roll_axis();
        let score = |j: usize| {
            let theta = Vector3::new(phi[(3, j)], phi[(4, j)], phi[(5, j)]);
            let rot_share: f64 = (3..6).map(|i| energy[(i, j)]).sum::<f64>() / 100.0;
            let cos = if theta.norm() > 0.0 {
                theta.normalize().dot(&tra).abs()
            } else {
                0.0
            };
            (rot_share * cos, cos.min(1.0).acos().to_degrees())
        };
        let roll_mode = (0..6)
            .max_by(|&a, &b| score(a).0.total_cmp(&score(b).0))
            .expect("six modes");
        let roll_axis_angle_deg = score(roll_mode).1;
        Ok(PowertrainModes {
            names: (0..6)
                .map(|j| mode_name(&dofs, energy.column(j).as_slice()))
                .collect(),
            dof_names: dofs,
            frequency_hz: freq.iter().copied().collect(),
            shapes: phi,
            energy_percent: energy,
            torque_roll_axis: [tra.x, tra.y, tra.z],
            roll_mode,
            roll_axis_angle_deg,
            at_hz,
        })
    }
}
