//! Static equilibrium of the mounting system: where the powertrain sits
//! under its weight, an acceleration field and a torque about the crank
//! axis, and what each mount carries there (the repository's docs/statics.md).
//!
//! With the body held (a mount supplier's and an OEM's check) the free
//! DOFs are the powertrain's six and the hydraulic mounts' fluid DOFs; for
//! the full vehicle every DOF is free and the wheels stand on their tyres
//! (road inputs zero). With `K` the assembled static stiffness (each
//! hydraulic mount's fluid DOF free, so its axial rate is `K*(0)`) and `f`
//! the load,
//!
//! ```text
//! K_ff q_f = f_f,   q_held = 0,
//! f = M r(a) + (0, T e) + sum_p (F_p, (p - cog) x F_p)   (powertrain rows)
//! ```
//!
//! `r(a)` the DOF vector of a rigid translation by the acceleration field
//! `a` (m/s^2; gravity `(0, 0, -g)`, `g = 9.80665`): each translation DOF
//! takes `a` along its axis, a wheel hop `a_z`, rotations and fluid DOFs
//! nothing; `e` the crank axis. Each mount's deflection (powertrain-side
//! minus body-side displacement of the mount point, in its axes u, v, w),
//! its force on the body (N) and moment (N m, rotational rates only) are
//! the dynamic responses `deflection:mount.<m>.*`, `force:mount.<m>.u|v|w`
//! at 0 Hz of the static displacement, so statics and dynamics share one
//! sign rule. Invariant (tested): with the body held, the mounts' forces on
//! the body sum to the load on the powertrain, and their moments too.

use crate::assembly::assemble;
use crate::error::{ArgumentError, Error, SolveError};
use crate::model::{DofKind, Model, POWERTRAIN};
use crate::response::{OutputMaps, ResponseId};
use nalgebra::{DMatrix, DVector, Vector3};
use ndarray::{Array2, Array3};
use num_complex::Complex64;

pub use crate::model::{LoadCase, PointForce, MAX_LOAD_CASES, STANDARD_GRAVITY};

/// What holds the powertrain's mounts.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Support {
    /// The body held fixed: the mounting system alone (a powertrain-only
    /// model always is).
    BodyHeld,
    /// The whole vehicle, its wheels on their tyres.
    FullVehicle,
}

/// The acceleration field of the cases [`cases`] makes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Field {
    /// 1 g along -Z: the case `gravity`.
    Gravity,
    /// This field, m/s^2, VCS: the case `acceleration`.
    Acceleration([f64; 3]),
    /// None: the torques alone.
    None,
}

/// The load cases of a static analysis, in order: the field alone
/// (`gravity` or `acceleration`; none without a field), then the field
/// plus each of `torques` about the crank axis (N m), then the model's
/// load cases named in `named`. An argument error `load_cases` names a
/// load case the model lacks (and lists its cases).
pub fn cases(
    model: &Model,
    field: Field,
    torques: &[f64],
    named: &[&str],
) -> Result<Vec<LoadCase>, ArgumentError> {
    let (base, acceleration) = match field {
        Field::Gravity => ("gravity", LoadCase::gravity().acceleration),
        Field::Acceleration(a) => ("acceleration", a),
        Field::None => ("", [0.0; 3]),
    };
    let mut out = Vec::new();
    if !base.is_empty() {
        out.push(LoadCase {
            name: base.to_string(),
            acceleration,
            crank_torque: 0.0,
            forces: Vec::new(),
        });
    }
    for &t in torques {
        let torque = format!("{} N m about the crank axis", crate::error::Hz(t));
        out.push(LoadCase {
            name: if base.is_empty() {
                torque
            } else {
                format!("{base} + {torque}")
            },
            acceleration,
            crank_torque: t,
            forces: Vec::new(),
        });
    }
    for name in named {
        match model.load_cases().iter().find(|c| c.name == *name) {
            Some(c) => out.push(c.clone()),
            None => {
                let known: Vec<&str> = model.load_cases().iter().map(|c| c.name.as_str()).collect();
                return Err(ArgumentError::new(
                    "load_cases",
                    format!(
                        "no load case named `{name}`; the model's: {}",
                        if known.is_empty() {
                            "none (a `load_cases:` list in the model file)".to_string()
                        } else {
                            known.join(", ")
                        }
                    ),
                ));
            }
        }
    }
    Ok(out)
}

/// The static equilibrium of each load case. Axes are fixed: cases, then
/// mounts in model order, then u, v, w (or x, y, z of a moment).
#[derive(Debug, Clone)]
pub struct StaticResponse {
    /// The load cases' names, in order.
    pub cases: Vec<String>,
    /// How the mounts were held.
    pub support: Support,
    /// The model's DOF names.
    pub dof_names: Vec<String>,
    /// The mounts' names, in model order.
    pub mount_names: Vec<String>,
    /// (n_cases, n_dof): every DOF's static displacement, m or rad (held DOFs 0).
    pub displacement: Array2<f64>,
    /// (n_cases, 6): the powertrain's x, y, z (m) and rx, ry, rz (rad) at its CoG.
    pub powertrain_displacement: Array2<f64>,
    /// (n_cases, n_mounts, 3), m: powertrain side minus body side of each
    /// mount point, along its u, v, w.
    pub mount_deflection: Array3<f64>,
    /// (n_cases, n_mounts, 3), N: each mount's force on the body along u, v, w.
    pub mount_load: Array3<f64>,
    /// (n_cases, n_mounts, 3), N m: each mount's moment on the body about
    /// VCS x, y, z (0 for a mount without rotational rates).
    pub mount_moment: Array3<f64>,
    /// (n_cases, 3), N: the mounts' and links' resultant force on the body, VCS.
    pub resultant_force: Array2<f64>,
    /// Largest relative residual `|K q - f| / |f|` of the solves.
    pub residual: f64,
}

/// The static equilibrium of `model` under `cases` (at least one, at most
/// [`MAX_LOAD_CASES`]; every number finite), held as `support` says (a
/// powertrain-only model is always held at its mounts' body side).
///
/// Errors: an argument error naming `cases[k]` for a bad case; a
/// [`SolveError::Singular`] at 0 Hz when the supports do not hold the model
/// in some direction (no static equilibrium).
pub fn static_response(
    model: &Model,
    cases: &[LoadCase],
    support: Support,
) -> Result<StaticResponse, Error> {
    if cases.is_empty() || cases.len() > MAX_LOAD_CASES {
        return Err(ArgumentError::new(
            "cases",
            format!(
                "needs 1 to {MAX_LOAD_CASES} load cases, got {}",
                cases.len()
            ),
        )
        .into());
    }
    for (k, c) in cases.iter().enumerate() {
        check_case(k, c)?;
    }
    let s = assemble(model);
    let dofs = model.dofs();
    let n = dofs.len();
    let support = if model.body().is_none() {
        Support::BodyHeld
    } else {
        support
    };
    let free: Vec<usize> = (0..n)
        .filter(|&i| {
            support == Support::FullVehicle
                || POWERTRAIN.contains(&i)
                || matches!(dofs.kind(i), DofKind::Fluid(_))
        })
        .collect();
    let kff = DMatrix::from_fn(free.len(), free.len(), |i, j| s.k[(free[i], free[j])]);
    let lu = kff.clone().lu();
    let singular = || Error::Solve(SolveError::Singular { frequency_hz: 0.0 });
    // A pivot at rounding level of the largest entry: no stiffness path.
    let scale = kff.amax();
    let u = lu.u();
    if !(scale.is_finite() && scale > 0.0)
        || (0..free.len()).any(|i| u[(i, i)].abs() <= 1e-13 * scale)
    {
        return Err(singular());
    }
    let outputs = OutputMaps::new(model);
    let labels = outputs.labels().clone();
    let n_m = model.mounts().len();
    let n_c = cases.len();
    let mut out = StaticResponse {
        cases: cases.iter().map(|c| c.name.clone()).collect(),
        support,
        dof_names: dofs.names().to_vec(),
        mount_names: model.mounts().iter().map(|m| m.name.clone()).collect(),
        displacement: Array2::zeros((n_c, n)),
        powertrain_displacement: Array2::zeros((n_c, 6)),
        mount_deflection: Array3::zeros((n_c, n_m, 3)),
        mount_load: Array3::zeros((n_c, n_m, 3)),
        mount_moment: Array3::zeros((n_c, n_m, 3)),
        resultant_force: Array2::zeros((n_c, 3)),
        residual: 0.0,
    };
    let mut x = vec![Complex64::new(0.0, 0.0); n];
    for (k, case) in cases.iter().enumerate() {
        let f = load_vector(model, &s.m, case);
        let ff = DVector::from_fn(free.len(), |i, _| f[free[i]]);
        let q = lu.solve(&ff).ok_or_else(singular)?;
        if q.iter().any(|v| !v.is_finite()) {
            return Err(Error::Solve(SolveError::Overflow { frequency_hz: 0.0 }));
        }
        let r = (&kff * &q - &ff).norm() / ff.norm().max(f64::MIN_POSITIVE);
        out.residual = out.residual.max(if ff.norm() == 0.0 { 0.0 } else { r });
        x.iter_mut().for_each(|v| *v = Complex64::new(0.0, 0.0));
        for (i, &d) in free.iter().enumerate() {
            x[d] = Complex64::new(q[i], 0.0);
            out.displacement[[k, d]] = q[i];
        }
        for i in 0..6 {
            out.powertrain_displacement[[k, i]] = x[i].re;
        }
        let value = |id: ResponseId| outputs.value(0.0, id, &x).re + 0.0;
        for m in 0..n_m {
            for axis in 0..3 {
                out.mount_deflection[[k, m, axis]] =
                    value(ResponseId::MountDeflection { mount: m, axis });
                out.mount_load[[k, m, axis]] =
                    value(ResponseId::MountForceLocal { mount: m, axis });
                let moment = ResponseId::MountMoment { mount: m, axis };
                if moment.check(&labels).is_ok() {
                    out.mount_moment[[k, m, axis]] = value(moment);
                }
            }
        }
        if labels.has_connections() {
            for axis in 0..3 {
                out.resultant_force[[k, axis]] = value(ResponseId::ResultantForce(axis));
            }
        }
    }
    Ok(out)
}

/// Every number of case `k` finite.
fn check_case(k: usize, c: &LoadCase) -> Result<(), ArgumentError> {
    let bad = |what: &str, v: f64| {
        ArgumentError::new(
            format!("cases[{k}].{what}"),
            format!("`{}`: must be finite, got {v}", c.name),
        )
    };
    for (i, &a) in c.acceleration.iter().enumerate() {
        if !a.is_finite() {
            return Err(bad(&format!("acceleration[{i}]"), a));
        }
    }
    if !c.crank_torque.is_finite() {
        return Err(bad("crank_torque", c.crank_torque));
    }
    for (j, p) in c.forces.iter().enumerate() {
        for (i, &v) in p.at.iter().chain(&p.force).enumerate() {
            if !v.is_finite() {
                let what = if i < 3 { "at" } else { "force" };
                return Err(bad(&format!("forces[{j}].{what}[{}]", i % 3), v));
            }
        }
    }
    Ok(())
}

/// `f = M r(a) + (0, T e) + sum (F, (p - cog) x F)` over every DOF.
fn load_vector(model: &Model, m: &DMatrix<f64>, case: &LoadCase) -> DVector<f64> {
    let dofs = model.dofs();
    let a = case.acceleration;
    let r = DVector::from_fn(dofs.len(), |i, _| match dofs.kind(i) {
        DofKind::Translation(_, axis) => a[axis.index()],
        DofKind::WheelHop(_) => a[2],
        _ => 0.0,
    });
    let mut f = m * r;
    let pt = model.powertrain();
    let e = pt.crank_axis * case.crank_torque;
    for i in 0..3 {
        f[3 + i] += e[i];
    }
    for p in &case.forces {
        let force = Vector3::from(p.force);
        let moment = (Vector3::from(p.at) - pt.cog).cross(&force);
        for i in 0..3 {
            f[i] += force[i];
            f[3 + i] += moment[i];
        }
    }
    f
}
