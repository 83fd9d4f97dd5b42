//! The per-design fast evaluator. For parameters on which `M`, `C`, `K`,
//! `K_u`, `C_u` and `F_u` depend linearly (stiffness and damping of mounts,
//! links, suspensions and tires; masses and inertias) of a model without
//! measured tables, a design's matrices are the base matrices plus
//! increments, `S(p) = S(p0) + sum_j (p_j - p0_j) dS_j`, instead of a file
//! rebuilt, re-validated and re-assembled. `dS_j` is the exact, constant
//! derivative of the lowered elements
//! ([`super::derivative::matrix_derivative`]), so the sum is exact to
//! rounding. A loss-factor coordinate's loss `j eta k` follows its static
//! stiffness `k`, which is linear in the same parameters: each of the base
//! model's loss terms keeps its row and its `eta`, and its `k` takes the
//! same increments (the derivative's unit loss terms, matched to the base
//! term of the same row and `eta`; a parameter whose derivative has a loss
//! term no base term matches takes the rebuilt path).
//!
//! A design's values are checked by the validator's own field rules
//! (`positive`, `non_negative`, the inertia tensor's) and the solvable range
//! before the increments are used; a value that fails any of them takes
//! the rebuilt path, so its error is the file validator's, word for word.

use super::derivative::matrix_derivative;
use super::evaluate::{Design, Study};
use super::metric::Metric;
use super::param::{Parameter, Target};
use crate::assembly::{assemble, SystemMatrices};
use crate::model::{ComplexStiffness, Model, MAX_COEFFICIENT};
use crate::response::OutputMaps;
use crate::solve::modal::ModalForm;
use nalgebra::DMatrix;

/// One parameter's increment: per matrix (m, c, k, ku, cu, fu), the
/// non-zero entries of `dS/dp` (column-major index, value).
#[derive(Debug, Clone)]
struct Increment {
    entries: [Vec<(usize, f64)>; 6],
}

/// The base of the fast path.
#[derive(Debug, Clone)]
struct Linear {
    s0: SystemMatrices,
    outputs: OutputMaps,
    p0: Vec<f64>,
    increments: Vec<Increment>,
    /// Square of a bound on every lever arm of the model (m^2, >= 1).
    lever2: f64,
    /// Per loss-factor term of `s0`, `dk/dp_j` of its static stiffness.
    loss_rates: Vec<Vec<f64>>,
}

/// What a study precomputes for its fast path.
#[derive(Debug, Clone, Default)]
pub(crate) struct Fast {
    linear: Option<Box<Linear>>,
}

fn mats(s: &SystemMatrices) -> [&DMatrix<f64>; 6] {
    [&s.m, &s.c, &s.k, &s.ku, &s.cu, &s.fu]
}

fn mats_mut(s: &mut SystemMatrices) -> [&mut DMatrix<f64>; 6] {
    [
        &mut s.m, &mut s.c, &mut s.k, &mut s.ku, &mut s.cu, &mut s.fu,
    ]
}

impl Linear {
    fn new(base: &Model, params: &[Parameter]) -> Option<Linear> {
        if !params.iter().all(|p| p.target().enters_linearly()) {
            return None;
        }
        let s0 = assemble(base);
        let loss_factor = |k: &ComplexStiffness| match k {
            ComplexStiffness::LossFactor {
                stiffness,
                loss_factor,
            } => Some((*stiffness, *loss_factor)),
            ComplexStiffness::Table(_) => None,
        };
        if s0
            .frequency_dependent
            .iter()
            .any(|t| loss_factor(&t.stiffness).is_none())
        {
            return None; // a measured table
        }
        let p0: Vec<f64> = params.iter().map(|p| p.value(base)).collect();
        let mut increments = Vec::with_capacity(params.len());
        let mut loss_rates = vec![vec![0.0; params.len()]; s0.frequency_dependent.len()];
        for (j, p) in params.iter().enumerate() {
            let ds = matrix_derivative(base, p.target());
            for d in &ds.frequency_dependent {
                let (dk, eta) = loss_factor(&d.stiffness)?;
                let t = s0.frequency_dependent.iter().position(|t| {
                    t.b == d.b && loss_factor(&t.stiffness).is_some_and(|(_, e)| e == eta)
                })?;
                loss_rates[t][j] += dk;
            }
            let mut entries: [Vec<(usize, f64)>; 6] = Default::default();
            for (k, a) in mats(&ds).into_iter().enumerate() {
                entries[k] = a
                    .iter()
                    .enumerate()
                    .filter(|(_, &d)| d != 0.0)
                    .map(|(i, &d)| (i, d))
                    .collect();
            }
            increments.push(Increment { entries });
        }
        let f = base.file();
        let mut far: f64 = 1.0;
        let mut see = |v: &[f64]| far = v.iter().fold(far, |a, x| a.max(x.abs()));
        if let Some(b) = &f.body {
            see(&b.cog);
        }
        see(&f.powertrain.cog);
        for m in &f.mounts {
            see(&m.position);
        }
        for w in &f.wheels {
            see(&w.position);
        }
        for l in &f.links {
            see(&l.powertrain_point);
            see(&l.body_point);
        }
        for s in &f.seat_tracks {
            see(&s.position);
        }
        let lever = 2.0 * far;
        Some(Linear {
            s0,
            outputs: OutputMaps::new(base).without_mount_forces(),
            p0,
            increments,
            lever2: lever * lever,
            loss_rates,
        })
    }

    /// Whether `v` on `t` certainly passes the file validator: its field
    /// rule (the validator's own function) and the solvable range.
    fn passes(&self, study: &Study, t: Target, v: f64, values: &[f64]) -> bool {
        use crate::rules::{non_negative, positive};
        if v.abs() * self.lever2 > MAX_COEFFICIENT {
            return false;
        }
        let path = "";
        match t {
            Target::MountStiffness { .. }
            | Target::MountDamping { .. }
            | Target::SuspensionStiffness { .. }
            | Target::SuspensionDamping { .. }
            | Target::TireDamping { .. }
            | Target::LinkStiffness { .. }
            | Target::LinkDamping { .. } => non_negative(path, v).is_ok(),
            Target::TireStiffness { .. }
            | Target::PowertrainMass
            | Target::BodyMass
            | Target::BodyRollInertia
            | Target::BodyPitchInertia
            | Target::UnsprungMass { .. } => positive(path, v).is_ok(),
            Target::PowertrainInertia { .. } => {
                let f = super::param::edit(study.base().file(), study.params(), values);
                let i = &f.powertrain.inertia;
                crate::model::inertia_tensor(
                    i.ixx.unwrap_or(f64::NAN),
                    i.iyy.unwrap_or(f64::NAN),
                    i.izz.unwrap_or(f64::NAN),
                    [i.ixy, i.iyz, i.izx],
                )
                .is_ok()
            }
            Target::MountPosition { .. }
            | Target::Hydraulic { .. }
            | Target::PowertrainCog { .. }
            | Target::BodyCog { .. } => false,
        }
    }

    /// The design's matrices by increments (and its loss terms' stiffness).
    fn matrices(&self, values: &[f64]) -> SystemMatrices {
        let mut s = self.s0.clone();
        for (term, rates) in s.frequency_dependent.iter_mut().zip(&self.loss_rates) {
            if let ComplexStiffness::LossFactor { stiffness, .. } = &mut term.stiffness {
                for ((&rate, &v), &v0) in rates.iter().zip(values).zip(&self.p0) {
                    *stiffness += (v - v0) * rate;
                }
            }
        }
        for ((inc, &v), &v0) in self.increments.iter().zip(values).zip(&self.p0) {
            let dv = v - v0;
            if dv == 0.0 {
                continue;
            }
            for (a, entries) in mats_mut(&mut s).into_iter().zip(&inc.entries) {
                let a = a.as_mut_slice();
                for &(i, d) in entries {
                    a[i] += dv * d;
                }
            }
        }
        s
    }
}

impl Fast {
    /// No fast path: every design rebuilt from its file (a body given by
    /// FRFs, coupled per design).
    pub(crate) fn off() -> Fast {
        Fast { linear: None }
    }

    pub(crate) fn new(base: &Model, params: &[Parameter], metrics: &[Metric]) -> Fast {
        let forces = metrics.iter().any(|m| m.kind().reads_mount_forces());
        Fast {
            linear: if forces {
                None
            } else {
                Linear::new(base, params).map(Box::new)
            },
        }
    }

    /// Whether designs take the increments.
    pub(crate) fn applies(&self) -> bool {
        self.linear.is_some()
    }

    /// The design by increments, or `None` when they do not apply to it
    /// (the caller then rebuilds the model from its file).
    pub(crate) fn design(&self, study: &Study, values: &[f64]) -> Option<Design> {
        let lin = self.linear.as_ref()?;
        for (p, &v) in study.params().iter().zip(values) {
            if !lin.passes(study, p.target(), v, values) {
                return None;
            }
        }
        Some(Design::from_matrices(
            lin.matrices(values),
            lin.outputs.clone(),
            values.to_vec(),
        ))
    }
}

/// The modal form of a design's matrices, checked by its residual at its
/// default frequencies and at the band's ends; `None` when it refuses (a
/// model with a measured table, near-defective or close poles, a residual
/// too large): the caller then solves directly.
pub(crate) fn modal_form(s: &SystemMatrices, band: (f64, f64)) -> Option<ModalForm> {
    ModalForm::with_check(s, &[band.0, band.1]).ok()
}
