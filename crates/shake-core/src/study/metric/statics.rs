//! The static metrics of a design (the repository's docs/study.md):
//!
//! ```text
//! deflection:<mount>:<u|v|w>:<case>   the mount's static deflection along the axis, m
//! load:<mount>:<u|v|w>:<case>         its static force on the body along the axis, N
//! ```
//!
//! `<case>` is `gravity` or a load case of the model file; the body is held
//! (the mounting system's own equilibrium, [`crate::statics`]); axes with a
//! static curve follow it.
//!
//! Gradient, by the implicit function theorem on the equilibrium
//! `g(x, p) = f(p)` of the free DOFs, with `g(x) = K x + sum_c r_c^T (F_c(r_c x)
//! - k_c r_c x)` (`r_c` the deflection row of curve axis `c`, `k_c` its
//! linear rate) and the tangent `J = dg/dx`:
//!
//! ```text
//! J dx = df - dK x + sum_c [ r_c^T (dk_c d_c + k_c dd_c - F_c' dd_c) + dr_c^T (k_c d_c - F_c) ]
//! ```
//!
//! (`d_c = r_c x`, `dd_c = dr_c x`; `dK`, `dr_c`, `dk_c` the exact matrix and
//! element derivatives of [`crate::study::derivative`]; `df = dM r(a)` plus the
//! moments of point forces about a moving CoG). The deflection's derivative
//! is `dr x + r dx`; a linear axis's load `L x` gives `dL x + L dx`, a curve
//! axis's `F'(d) (dr x + r dx)`. Invariant (tested): equal to the central
//! difference of the value.

use super::{MetricKind, Solves};
use crate::element;
use crate::error::{ArgumentError, Error};
use crate::model::{LoadCase, Model, MOUNT_AXES, POWERTRAIN};
use crate::statics::{equilibrium, rigid_field, static_response, Support};
use crate::study::evaluate::DesignContext;
use crate::study::sensitivity::GradientContext;
use nalgebra::{DMatrix, DVector, Vector3};

pub(crate) const GRAMMAR: &str =
    "deflection:<mount>:<u|v|w>:<load case> or load:<mount>:<u|v|w>:<load case>";

/// What a static metric reads.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StaticQuantity {
    /// The deflection along the axis, m.
    Deflection,
    /// The force on the body along the axis, N.
    Load,
}

/// One static metric: a mount axis's deflection or load in a load case.
#[derive(Debug, Clone, PartialEq)]
pub struct StaticMetric {
    /// Deflection or load.
    pub quantity: StaticQuantity,
    /// Mount index.
    pub mount: usize,
    /// Local axis, 0..3 for u, v, w.
    pub axis: usize,
    /// The load case.
    pub case: LoadCase,
}

impl StaticMetric {
    /// Parses the part after `deflection:` or `load:` (`shown` names the
    /// metric in errors).
    pub(crate) fn parse(
        quantity: StaticQuantity,
        rest: &str,
        model: &Model,
        shown: &str,
    ) -> Result<Self, ArgumentError> {
        let bad = |m: String| ArgumentError::new("metrics", format!("`{shown}`: {m}"));
        let parts: Vec<&str> = rest.splitn(3, ':').collect();
        let [mount, axis, case] = parts[..] else {
            return Err(bad(
                "expected deflection:<mount>:<u|v|w>:<load case> (or load:...)".into(),
            ));
        };
        let names: Vec<&str> = model.mounts().iter().map(|m| m.name.as_str()).collect();
        let mount = names.iter().position(|n| *n == mount).ok_or_else(|| {
            bad(format!(
                "unknown mount `{mount}`; the model's: {}",
                names.join(", ")
            ))
        })?;
        let axis = MOUNT_AXES
            .iter()
            .position(|a| *a == axis)
            .ok_or_else(|| bad(format!("unknown axis `{axis}`; expected u, v or w")))?;
        let case = if case == "gravity" {
            LoadCase::gravity()
        } else {
            let known: Vec<&str> = model.load_cases().iter().map(|c| c.name.as_str()).collect();
            model
                .load_cases()
                .iter()
                .find(|c| c.name == case)
                .cloned()
                .ok_or_else(|| {
                    bad(format!(
                        "no load case `{case}`; `gravity` or one of the model's: {}",
                        if known.is_empty() {
                            "none".to_string()
                        } else {
                            known.join(", ")
                        }
                    ))
                })?
        };
        Ok(Self {
            quantity,
            mount,
            axis,
            case,
        })
    }
}

impl MetricKind for StaticMetric {
    fn name(&self, model: &Model) -> String {
        format!(
            "{}:{}:{}:{}",
            match self.quantity {
                StaticQuantity::Deflection => "deflection",
                StaticQuantity::Load => "load",
            },
            model
                .mounts()
                .get(self.mount)
                .map_or_else(|| format!("#{}", self.mount), |m| m.name.clone()),
            MOUNT_AXES[self.axis],
            self.case.name
        )
    }

    fn unit(&self, _model: &Model) -> String {
        match self.quantity {
            StaticQuantity::Deflection => "m",
            StaticQuantity::Load => "N",
        }
        .into()
    }

    fn solves(&self) -> Solves {
        Solves::Nothing
    }

    fn value(&self, cx: &mut DesignContext<'_>) -> Result<f64, Error> {
        let model = cx.design.model(cx.study)?;
        let r = static_response(model, std::slice::from_ref(&self.case), Support::BodyHeld)?;
        Ok(match self.quantity {
            StaticQuantity::Deflection => r.mount_deflection[[0, self.mount, self.axis]],
            StaticQuantity::Load => r.mount_load[[0, self.mount, self.axis]],
        })
    }

    /// Its derivative by each target (see the module docs), with the
    /// study's matrix derivatives and element tangents.
    fn gradient(&self, cx: &mut GradientContext<'_>) -> Result<Vec<f64>, Error> {
        let (model, targets, ds, tangents) = (cx.model, &cx.targets, &cx.ds, &cx.tangents);
        let eq = equilibrium(model, &self.case)?;
        let x = &eq.x;
        let n = x.len();
        let lu = eq.tangent.clone().lu();
        let field = rigid_field(model, self.case.acceleration);
        // Every curve axis: mount, axis, lowering, curve.
        let lowered: Vec<_> = (0..model.mounts().len())
            .map(|m| element::lower_mount(model, m))
            .collect();
        let curves: Vec<(usize, usize, &crate::model::StaticCurve)> = model
            .mounts()
            .iter()
            .enumerate()
            .flat_map(|(m, mount)| {
                mount
                    .static_curves
                    .iter()
                    .enumerate()
                    .filter_map(move |(a, c)| c.as_ref().map(|c| (m, a, c)))
            })
            .collect();
        let row = |m: usize, a: usize| lowered[m].b.row(a).transpose();
        let (mm, aa) = (self.mount, self.axis);
        let own_curve = model.mounts()[mm].static_curves[aa].as_ref();
        let mut out = Vec::with_capacity(targets.len());
        for ((&t, ds), tans) in targets.iter().zip(ds).zip(tangents) {
            // The derivative of mount m's lowering for this target: (dB, dk).
            let of = |m: usize| tans.iter().find(|e| e.mount == Some(m)).map(|e| &e.tangent);
            let d_row = |m: usize, a: usize| -> DVector<f64> {
                of(m).map_or_else(|| DVector::zeros(n), |tg| tg.b.row(a).transpose())
            };
            let mut rhs = &ds.m * &field - &ds.k * x;
            if let crate::study::param::Target::PowertrainCog { axis } = t {
                // d((p - cog) x F)/d cog_axis = -(e_axis x F).
                let mut e = Vector3::zeros();
                e[axis] = 1.0;
                for p in &self.case.forces {
                    let dm = -e.cross(&Vector3::from(p.force));
                    for i in 0..3 {
                        rhs[POWERTRAIN.start + 3 + i] += dm[i];
                    }
                }
            }
            for &(m, a, curve) in &curves {
                let (r, dr) = (row(m, a), d_row(m, a));
                let k = lowered[m].stiffness[(a, a)];
                let dk = of(m).map_or(0.0, |tg| tg.stiffness[(a, a)]);
                let (d, dd) = (r.dot(x), dr.dot(x));
                let (force, slope) = curve.force_and_slope(d);
                rhs += &r * (dk * d + k * dd - slope * dd) + &dr * (k * d - force);
            }
            let rhs_f = DVector::from_fn(eq.free.len(), |i, _| rhs[eq.free[i]]);
            let dq = lu
                .solve(&rhs_f)
                .ok_or(Error::Solve(crate::error::SolveError::Singular {
                    frequency_hz: 0.0,
                }))?;
            let mut dx = DVector::zeros(n);
            for (i, &dof) in eq.free.iter().enumerate() {
                dx[dof] = dq[i];
            }
            let (r, dr) = (row(mm, aa), d_row(mm, aa));
            let d_deflection = dr.dot(x) + r.dot(&dx);
            out.push(match (self.quantity, own_curve) {
                (StaticQuantity::Deflection, _) => d_deflection,
                (StaticQuantity::Load, Some(c)) => c.force_and_slope(r.dot(x)).1 * d_deflection,
                (StaticQuantity::Load, None) => {
                    let l: DMatrix<f64> = lowered[mm].stiffness.rows(0, 3) * &lowered[mm].b;
                    let dl: DMatrix<f64> = match of(mm) {
                        Some(tg) => {
                            tg.stiffness.rows(0, 3) * &lowered[mm].b
                                + lowered[mm].stiffness.rows(0, 3) * &tg.b
                        }
                        None => DMatrix::zeros(3, n),
                    };
                    dl.row(aa).transpose().dot(x) + l.row(aa).transpose().dot(&dx)
                }
            });
        }
        Ok(out)
    }
}
