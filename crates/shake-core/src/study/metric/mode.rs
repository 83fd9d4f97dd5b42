//! `powertrain_hz:<x|y|z|rx|ry|rz|roll>[:consistent]` and
//! `decoupling:<...>[:consistent]`: a powertrain mode on its mounts with the
//! body fixed (fluid DOFs condensed), its frequency (Hz) or its
//! kinetic-energy share (%) in its main DOF. The mode is picked by its
//! largest share in a DOF, or is the torque-roll mode; at the static mount
//! stiffness, or `consistent`, each mode at the mount stiffness of its own
//! frequency ([`crate::modes::ModeStiffness::Consistent`]).
//!
//! Gradient: eigenvalue and eigenvector derivatives of the 6 x 6 problem
//! `(K6 - w^2 M6) phi = 0` (`share_derivative` for the share); the
//! consistent mode adds the stiffness's own frequency dependence
//! (`consistent_mode_gradient`).

use super::{MetricKind, NameContext, Solves};
use crate::assembly::SystemMatrices;
use crate::error::{ArgumentError, Error};
use crate::model::Model;
use crate::modes::{ModeStiffness, PowertrainModes};
use crate::study::evaluate::DesignContext;
use crate::study::sensitivity::{frequency_derivative, mass_normalised, GradientContext};
use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;
use std::f64::consts::TAU;

pub(crate) const GRAMMAR: &str = "powertrain_hz:<x|y|z|rx|ry|rz|roll>[:consistent], \
decoupling:<...>[:consistent]";

/// The main DOFs a powertrain mode is picked by, in the order of the
/// powertrain's DOFs (x, y, z, rx, ry, rz).
pub const MODE_DOFS: [&str; 6] = ["x", "y", "z", "rx", "ry", "rz"];

/// Which powertrain mode a metric means.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ModePick {
    /// The mode with the largest kinetic-energy share in DOF `0..6`
    /// (x, y, z, rx, ry, rz).
    Dof(usize),
    /// The torque-roll mode ([`crate::modes::PowertrainModes::roll_mode`]).
    Roll,
}

impl ModePick {
    fn parse(s: &str) -> Option<ModePick> {
        if s == "roll" {
            return Some(ModePick::Roll);
        }
        MODE_DOFS.iter().position(|&d| d == s).map(ModePick::Dof)
    }
    fn name(self) -> &'static str {
        match self {
            ModePick::Dof(d) => MODE_DOFS[d],
            ModePick::Roll => "roll",
        }
    }
}

/// What a powertrain-mode metric reports.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ModeQuantity {
    /// `powertrain_hz:`, the mode's frequency, Hz.
    Frequency,
    /// `decoupling:`, its energy share in its main DOF, %.
    Share,
}

/// A powertrain mode (body fixed) picked by `mode`.
#[derive(Debug, Clone, PartialEq)]
pub struct ModeMetric {
    /// Which mode.
    pub mode: ModePick,
    /// Each mode at its own frequency instead of the static stiffness.
    pub consistent: bool,
    /// Frequency or share.
    pub quantity: ModeQuantity,
}

/// A design's powertrain modes, static and consistent, each solved once
/// for every mode metric of the design.
#[derive(Default)]
pub(crate) struct ModeCache([Option<PowertrainModes>; 2]);

impl ModeMetric {
    pub(crate) fn parse(
        quantity: ModeQuantity,
        rest: &str,
        cx: &NameContext<'_>,
    ) -> Result<Self, ArgumentError> {
        let (pick, consistent) = match rest.strip_suffix(":consistent") {
            Some(pick) => (pick, true),
            None => (rest, false),
        };
        let mode = ModePick::parse(pick).ok_or_else(|| {
            cx.bad(format!(
                "unknown mode `{pick}`; expected x, y, z, rx, ry, rz or roll, \
                 then optionally `:consistent`"
            ))
        })?;
        Ok(Self {
            mode,
            consistent,
            quantity,
        })
    }
}

impl MetricKind for ModeMetric {
    fn name(&self, _model: &Model) -> String {
        format!(
            "{}:{}{}",
            match self.quantity {
                ModeQuantity::Frequency => "powertrain_hz",
                ModeQuantity::Share => "decoupling",
            },
            self.mode.name(),
            if self.consistent { ":consistent" } else { "" }
        )
    }

    fn unit(&self, _model: &Model) -> String {
        match self.quantity {
            ModeQuantity::Frequency => "Hz".into(),
            ModeQuantity::Share => "%".into(),
        }
    }

    fn solves(&self) -> Solves {
        Solves::Nothing
    }

    fn value(&self, cx: &mut DesignContext<'_>) -> Result<f64, Error> {
        let slot = &mut cx.modes.0[usize::from(self.consistent)];
        if slot.is_none() {
            let stiffness = if self.consistent {
                ModeStiffness::Consistent
            } else {
                ModeStiffness::Static
            };
            *slot = Some(
                cx.design
                    .model(cx.study)?
                    .powertrain_modes_with(stiffness)?,
            );
        }
        let pm = slot.as_ref().expect("just computed");
        let (j, share) = pick_mode(pm, self.mode);
        Ok(match self.quantity {
            ModeQuantity::Frequency => pm.frequency_hz[j],
            ModeQuantity::Share => share,
        })
    }

    fn gradient(&self, cx: &mut GradientContext<'_>) -> Result<Vec<f64>, Error> {
        let share = self.quantity == ModeQuantity::Share;
        let (model, s) = (cx.model, &cx.s);
        if self.consistent {
            return consistent_mode_gradient(model, s, &cx.ds, self.mode, share);
        }
        let pm = model.powertrain_modes(None)?;
        let (j, _) = pick_mode(&pm, self.mode);
        let m6 = s.m.view((0, 0), (6, 6)).into_owned();
        let phi = DMatrix::from_columns(
            &(0..6)
                .map(|k| mass_normalised(&m6, pm.shapes.column(k).into_owned()))
                .collect::<Vec<_>>(),
        );
        let lambda: Vec<f64> = pm.frequency_hz.iter().map(|f| (TAU * f).powi(2)).collect();
        let i = main_dof(&pm, self.mode, j);
        Ok(cx
            .ds
            .iter()
            .map(|d| {
                let dk6 = powertrain_stiffness_derivative(model, s, d);
                let dm6 = d.m.view((0, 0), (6, 6)).into_owned();
                if share {
                    share_derivative(&m6, &phi, &lambda, j, i, &dk6, &dm6)
                } else {
                    frequency_derivative(
                        pm.frequency_hz[j],
                        &phi.column(j).into_owned(),
                        &dk6,
                        &dm6,
                    )
                }
            })
            .collect())
    }
}

/// The mode `pick` names and its energy share (percent) in its main DOF:
/// for a DOF, the mode with the largest share in it; for the torque-roll
/// mode, its largest share in any DOF.
pub(crate) fn pick_mode(pm: &PowertrainModes, pick: ModePick) -> (usize, f64) {
    let e = &pm.energy_percent;
    match pick {
        ModePick::Dof(d) => {
            let j = (0..6)
                .max_by(|&a, &b| e[(d, a)].total_cmp(&e[(d, b)]))
                .unwrap_or(0);
            (j, e[(d, j)])
        }
        ModePick::Roll => {
            let j = pm.roll_mode;
            let share = (0..6).map(|i| e[(i, j)]).fold(0.0, f64::max);
            (j, share)
        }
    }
}

/// The DOF whose share a metric on mode `j` reports: the picked DOF, or
/// the torque-roll mode's largest.
fn main_dof(pm: &PowertrainModes, pick: ModePick, j: usize) -> usize {
    let e = &pm.energy_percent;
    match pick {
        ModePick::Dof(d) => d,
        ModePick::Roll => (0..6)
            .max_by(|&a, &b| e[(a, j)].total_cmp(&e[(b, j)]))
            .unwrap_or(0),
    }
}

/// The powertrain's 6 x 6 problem (body fixed, fluid condensed statically)
/// and its derivative: `K6 = K_pp - K_pf K_ff^-1 K_fp` over the fluid DOFs
/// `f`, `dK6 = dK_pp - dK_pf G - G^T dK_fp + G^T dK_ff G`, `G = K_ff^-1 K_fp`.
fn powertrain_stiffness_derivative(
    model: &Model,
    s: &SystemMatrices,
    ds: &SystemMatrices,
) -> DMatrix<f64> {
    let p: Vec<usize> = crate::model::POWERTRAIN.collect();
    let mut dk = DMatrix::from_fn(6, 6, |i, j| ds.k[(p[i], p[j])]);
    for (i, _, _) in model.hydraulic_mounts() {
        let f = model
            .dofs()
            .fluid(i)
            .expect("a hydraulic mount has a fluid DOF");
        let kff = s.k[(f, f)];
        let g = DVector::from_fn(6, |r, _| s.k[(p[r], f)] / kff);
        let dg = DVector::from_fn(6, |r, _| ds.k[(p[r], f)]);
        dk -= &dg * g.transpose() + &g * dg.transpose();
        dk += &g * g.transpose() * ds.k[(f, f)];
    }
    dk
}

/// The storage part of the powertrain's 6 x 6 mount stiffness at `f` Hz
/// (`w = 2 pi f`; body held, each fluid DOF condensed dynamically, as
/// [`crate::modes::powertrain::mount_stiffness`]) differentiated by one
/// parameter at fixed frequency: `K6 = Re(K_pp(f) - sum g g^T c)`, `g` the
/// fluid DOF's stiffness column, `c = 1 / (K_ff - w^2 M_ff + j w C_ff)`, so
/// `dK6 = Re(dK_pp(f) - sum [(dg g^T + g dg^T) c - g g^T c^2 dD])`.
fn condensed_storage_derivative(
    model: &Model,
    s: &SystemMatrices,
    ds: &SystemMatrices,
    f: f64,
) -> DMatrix<f64> {
    let p: Vec<usize> = crate::model::POWERTRAIN.collect();
    let w = TAU * f;
    let beyond = crate::study::derivative::frequency_dependent_at(ds, f);
    let mut dk = DMatrix::from_fn(6, 6, |i, j| ds.k[(p[i], p[j])] + beyond[(p[i], p[j])].re);
    for (i, _, _) in model.hydraulic_mounts() {
        let fd = model
            .dofs()
            .fluid(i)
            .expect("a hydraulic mount has a fluid DOF");
        let d = Complex64::new(s.k[(fd, fd)] - w * w * s.m[(fd, fd)], w * s.c[(fd, fd)]);
        let dd = Complex64::new(ds.k[(fd, fd)] - w * w * ds.m[(fd, fd)], w * ds.c[(fd, fd)]);
        let c = 1.0 / d;
        let dc = -c * c * dd;
        let g = DVector::from_fn(6, |r, _| s.k[(p[r], fd)]);
        let dg = DVector::from_fn(6, |r, _| ds.k[(p[r], fd)]);
        dk -= (&dg * g.transpose() + &g * dg.transpose()) * c.re + &g * g.transpose() * dc.re;
    }
    dk
}

/// The gradient of a consistent powertrain mode's frequency (Hz), or with
/// `share` its energy share (%) in its main DOF. The mode `j` solves
/// `(K6(w_j) - w_j^2 M6) phi = 0` at its own `w_j`; differentiating,
/// `dw = phi^T (dK6 - w^2 dM6) phi / (2 w - phi^T (dK6/dw) phi)` (`phi`
/// mass-normalised, `dK6` at fixed frequency,
/// [`condensed_storage_derivative`]; `dK6/dw` a central difference of the
/// closed-form storage stiffness, step `1e-6 f`). The share follows the
/// eigenproblem at `w_j` with the total `dK6 + (dK6/dw) dw`
/// ([`share_derivative`], over the six modes of `K6(w_j)`).
fn consistent_mode_gradient(
    model: &Model,
    s: &SystemMatrices,
    ds: &[SystemMatrices],
    pick: ModePick,
    share: bool,
) -> Result<Vec<f64>, Error> {
    use crate::modes::powertrain::{mount_stiffness, powertrain_modes_with};
    let pm = powertrain_modes_with(model, crate::modes::ModeStiffness::Consistent)?;
    let (j, _) = pick_mode(&pm, pick);
    let f = pm.frequency_hz[j];
    let m6 = s.m.view((0, 0), (6, 6)).into_owned();
    let k6 = |at: f64| mount_stiffness(model, Some(at)).map_err(Error::Argument);
    // The consistent mode is mode j of the eigenproblem at its own frequency.
    let und = crate::modes::undamped(&m6, &k6(f)?)?;
    let phi = DMatrix::from_columns(
        &(0..6)
            .map(|k| mass_normalised(&m6, und.shapes.column(k).into_owned()))
            .collect::<Vec<_>>(),
    );
    let lambda: Vec<f64> = und.frequency_hz.iter().map(|f| (TAU * f).powi(2)).collect();
    let w = TAU * f;
    let h = 1e-6 * f;
    let dk6_dw = (k6(f + h)? - k6(f - h)?) / (2.0 * h * TAU);
    let pj = phi.column(j).into_owned();
    let denominator = 2.0 * w - pj.dot(&(&dk6_dw * &pj));
    let i = main_dof(&pm, pick, j);
    Ok(ds
        .iter()
        .map(|d| {
            let dk6 = condensed_storage_derivative(model, s, d, f);
            let dm6 = d.m.view((0, 0), (6, 6)).into_owned();
            let dw = pj.dot(&((&dk6 - &dm6 * lambda[j]) * &pj)) / denominator;
            if share {
                let total = dk6 + &dk6_dw * dw;
                share_derivative(&m6, &phi, &lambda, j, i, &total, &dm6)
            } else {
                dw / TAU
            }
        })
        .collect())
}

/// The derivative of the energy share (percent) of DOF `i` in mode `j` of
/// `(m, k)` with mass-normalised modes `phi` (all of them: the expansion
/// is over the complete basis), `dphi_j = sum_{k != j} phi_k phi_k^T (dK -
/// l_j dM) phi_j / (l_j - l_k) - 1/2 (phi_j^T dM phi_j) phi_j`, and
/// `E_i = 100 phi_i (M phi)_i` (`phi^T M phi = 1` held by the expansion).
fn share_derivative(
    m: &DMatrix<f64>,
    phi: &DMatrix<f64>,
    lambda: &[f64],
    j: usize,
    i: usize,
    dk: &DMatrix<f64>,
    dm: &DMatrix<f64>,
) -> f64 {
    let pj = phi.column(j).into_owned();
    let rhs = (dk - dm * lambda[j]) * &pj;
    let mut dphi = &pj * (-0.5 * pj.dot(&(dm * &pj)));
    for k in 0..phi.ncols() {
        if k != j {
            let pk = phi.column(k);
            dphi += pk * (pk.dot(&rhs) / (lambda[j] - lambda[k]));
        }
    }
    let mp = m * &pj;
    let dmp = dm * &pj + m * &dphi;
    100.0 * (dphi[i] * mp[i] + pj[i] * dmp[i])
}
