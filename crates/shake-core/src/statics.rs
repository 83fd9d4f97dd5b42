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
use crate::model::{DofKind, Model, StaticCurve, MOUNT_AXES as AXES, POWERTRAIN};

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
    /// (n_cases, n_mounts, 3), N/m: each axis's static (tangent) rate at the
    /// case's deflection: its static curve's slope, else its linear rate
    /// (`K*(0)` along a hydraulic mount's w).
    pub mount_rate: Array3<f64>,
    /// (n_cases, n_mounts, 3), m: the distance from the deflection to the
    /// nearer stop of the axis's static curve, negative past it; infinite
    /// where no stops are given.
    pub mount_clearance: Array3<f64>,
    /// (n_cases, 3), N: the mounts' and links' resultant force on the body, VCS.
    pub resultant_force: Array2<f64>,
    /// Largest relative residual `|f - F(q)| / |f|` of the solves.
    pub residual: f64,
    /// Most Newton steps one case took (0: every mount linear, one solve).
    pub iterations: usize,
    /// What a case does that an engineer must know: a mount past its stop,
    /// a deflection beyond the data of its static curve.
    pub warnings: Vec<String>,
}

/// Most Newton steps per load case.
pub const MAX_NEWTON_STEPS: usize = 100;
/// Most halvings of one Newton step in its line search.
const MAX_HALVINGS: usize = 40;

/// One mount axis with a static curve, as the solve sees it.
struct CurveAxis<'m> {
    mount: usize,
    axis: usize,
    curve: &'m StaticCurve,
    /// The axis's linear rate in the assembled `K` (taken out of it).
    linear: f64,
    /// The deflection as a row over the free DOFs: `d = b . q_f`.
    b: DVector<f64>,
}

/// The stiffness system of the free DOFs: `K0` (every curve axis's linear
/// rate taken out), the curve axes, and the LU of the start of Newton's
/// method: the linear `K_ff` (the whole solve when no axis has a curve), or
/// where it is singular (a curve axis with a zero `stiffness` the only
/// support) the tangent of the unloaded mounts.
struct System<'m> {
    /// The assembled mass matrix (the loads' `M r(a)`).
    m: DMatrix<f64>,
    free: Vec<usize>,
    kff: DMatrix<f64>,
    lu: nalgebra::LU<f64, nalgebra::Dyn, nalgebra::Dyn>,
    k0: DMatrix<f64>,
    curves: Vec<CurveAxis<'m>>,
}

fn singular() -> Error {
    Error::Solve(SolveError::Singular { frequency_hz: 0.0 })
}

/// The LU of `a`, or `None` where a pivot is at rounding level of the largest entry.
fn factor(a: &DMatrix<f64>) -> Option<nalgebra::LU<f64, nalgebra::Dyn, nalgebra::Dyn>> {
    let lu = a.clone().lu();
    let scale = a.amax();
    let u = lu.u();
    let ok =
        scale.is_finite() && scale > 0.0 && (0..a.nrows()).all(|i| u[(i, i)].abs() > 1e-13 * scale);
    ok.then_some(lu)
}

impl<'m> System<'m> {
    fn new(model: &'m Model, support: Support, outputs: &OutputMaps) -> Result<Self, Error> {
        let s = assemble(model);
        let dofs = model.dofs();
        let n = dofs.len();
        let free: Vec<usize> = (0..n)
            .filter(|&i| {
                support == Support::FullVehicle
                    || POWERTRAIN.contains(&i)
                    || matches!(dofs.kind(i), DofKind::Fluid(_))
            })
            .collect();
        let kff = DMatrix::from_fn(free.len(), free.len(), |i, j| s.k[(free[i], free[j])]);
        let linear = factor(&kff);
        let mut curves = Vec::new();
        let mut x = vec![Complex64::new(0.0, 0.0); n];
        for (m, mount) in model.mounts().iter().enumerate() {
            for (axis, curve) in mount.static_curves.iter().enumerate() {
                let Some(curve) = curve else { continue };
                let b = DVector::from_fn(free.len(), |i, _| {
                    x[free[i]] = Complex64::new(1.0, 0.0);
                    let d = outputs.value(0.0, ResponseId::MountDeflection { mount: m, axis }, &x);
                    x[free[i]] = Complex64::new(0.0, 0.0);
                    d.re
                });
                curves.push(CurveAxis {
                    mount: m,
                    axis,
                    curve,
                    linear: mount.stiffness[axis],
                    b,
                });
            }
        }
        let mut k0 = kff.clone();
        for c in &curves {
            k0 -= c.linear * &c.b * c.b.transpose();
        }
        let lu = match linear {
            Some(lu) => lu,
            None if !curves.is_empty() => {
                let mut unloaded = k0.clone();
                for c in &curves {
                    unloaded += c.curve.force_and_slope(0.0).1 * &c.b * c.b.transpose();
                }
                factor(&unloaded).ok_or_else(singular)?
            }
            None => return Err(singular()),
        };
        Ok(Self {
            m: s.m,
            free,
            kff,
            lu,
            k0,
            curves,
        })
    }

    /// `f - K0 q - sum b F(b . q)`.
    fn residual(&self, f: &DVector<f64>, q: &DVector<f64>) -> DVector<f64> {
        let mut r = f - &self.k0 * q;
        for c in &self.curves {
            r.axpy(-c.curve.force(c.b.dot(q)), &c.b, 1.0);
        }
        r
    }

    /// `K0 + sum F'(b . q) b b^T`.
    fn tangent(&self, q: &DVector<f64>) -> DMatrix<f64> {
        let mut j = self.k0.clone();
        for c in &self.curves {
            let (_, slope) = c.curve.force_and_slope(c.b.dot(q));
            j += slope * &c.b * c.b.transpose();
        }
        j
    }

    /// The equilibrium of load `f` (free DOFs), its relative residual and
    /// the Newton steps taken.
    fn solve(&self, name: &str, f: &DVector<f64>) -> Result<(DVector<f64>, f64, usize), Error> {
        let q = self.lu.solve(f).ok_or_else(singular)?;
        if q.iter().any(|v| !v.is_finite()) {
            return Err(Error::Solve(SolveError::Overflow { frequency_hz: 0.0 }));
        }
        let scale = f.norm();
        if scale == 0.0 {
            return Ok((q, 0.0, 0));
        }
        if self.curves.is_empty() {
            return Ok((q.clone(), (&self.kff * &q - f).norm() / scale, 0));
        }
        // Newton's method from the linear solution, each step halved until
        // the residual falls (Armijo), to rounding level of the load.
        let (mut q, mut r) = (q.clone(), self.residual(f, &q));
        let fail = |iterations: usize, r: &DVector<f64>| {
            Error::Solve(SolveError::NoStaticEquilibrium {
                case: name.to_string(),
                iterations,
                residual: r.norm() / scale,
            })
        };
        for step in 0..MAX_NEWTON_STEPS {
            let norm = r.norm();
            if norm <= 1e-14 * scale {
                return Ok((q, norm / scale, step));
            }
            let delta = factor(&self.tangent(&q))
                .and_then(|lu| lu.solve(&r))
                .filter(|d| d.iter().all(|v| v.is_finite()));
            let mut accepted = None;
            if let Some(delta) = delta {
                let mut alpha = 1.0;
                for _ in 0..MAX_HALVINGS {
                    let trial = &q + alpha * &delta;
                    let rt = self.residual(f, &trial);
                    if rt.norm() < (1.0 - 1e-4 * alpha) * norm {
                        accepted = Some((trial, rt));
                        break;
                    }
                    alpha *= 0.5;
                }
            }
            match accepted {
                Some((qn, rn)) => (q, r) = (qn, rn),
                // No step lowers the residual: rounding level reached, or none.
                None if norm <= 1e-10 * scale => return Ok((q, norm / scale, step)),
                None => return Err(fail(step, &r)),
            }
        }
        if r.norm() <= 1e-10 * scale {
            return Ok((q, r.norm() / scale, MAX_NEWTON_STEPS));
        }
        Err(fail(MAX_NEWTON_STEPS, &r))
    }
}

/// The static equilibrium of `model` under `cases` (at least one, at most
/// [`MAX_LOAD_CASES`]; every number finite), held as `support` says (a
/// powertrain-only model is always held at its mounts' body side). Mount
/// axes with a static curve follow it (Newton's method from the linear
/// solution, at most [`MAX_NEWTON_STEPS`] steps with a line search); all
/// others are linear.
///
/// Errors: an argument error naming `cases[k]` for a bad case; a
/// [`SolveError::Singular`] at 0 Hz when the supports do not hold the model
/// in some direction; [`SolveError::NoStaticEquilibrium`] (with the last
/// residual) where Newton's method finds none.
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
    let support = if model.body().is_none() {
        Support::BodyHeld
    } else {
        support
    };
    let outputs = OutputMaps::new(model);
    let sys = System::new(model, support, &outputs)?;
    let dofs = model.dofs();
    let n = dofs.len();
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
        mount_rate: Array3::zeros((n_c, n_m, 3)),
        mount_clearance: Array3::from_elem((n_c, n_m, 3), f64::INFINITY),
        resultant_force: Array2::zeros((n_c, 3)),
        residual: 0.0,
        iterations: 0,
        warnings: Vec::new(),
    };
    let linear_rates: Vec<[f64; 3]> = model.mounts().iter().map(static_rates).collect();
    let mut x = vec![Complex64::new(0.0, 0.0); n];
    for (k, case) in cases.iter().enumerate() {
        let f = load_vector(model, &sys.m, case);
        let ff = DVector::from_fn(sys.free.len(), |i, _| f[sys.free[i]]);
        let (q, residual, steps) = sys.solve(&case.name, &ff)?;
        out.residual = out.residual.max(residual);
        out.iterations = out.iterations.max(steps);
        x.iter_mut().for_each(|v| *v = Complex64::new(0.0, 0.0));
        for (i, &d) in sys.free.iter().enumerate() {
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
                out.mount_rate[[k, m, axis]] = linear_rates[m][axis];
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
        // The curve axes: their load is the curve's, not the linear rate's.
        for c in &sys.curves {
            let (m, axis) = (c.mount, c.axis);
            let d = out.mount_deflection[[k, m, axis]];
            let (load, slope) = c.curve.force_and_slope(d);
            let linear = out.mount_load[[k, m, axis]];
            out.mount_load[[k, m, axis]] = load;
            out.mount_rate[[k, m, axis]] = slope;
            let e = model.mounts()[m].axes.column(axis).into_owned();
            for i in 0..3 {
                out.resultant_force[[k, i]] += (load - linear) * e[i];
            }
            let label = format!(
                "load case `{}`: mount `{}` {}",
                case.name,
                model.mounts()[m].name,
                AXES[axis]
            );
            if let Some([lo, hi]) = c.curve.stops {
                let clearance = (d - lo).min(hi - d);
                out.mount_clearance[[k, m, axis]] = clearance;
                if clearance < 0.0 {
                    out.warnings.push(format!(
                        "{label} deflects {:.3} mm, past its stop at {:.3} mm",
                        d * 1e3,
                        if d < lo { lo } else { hi } * 1e3
                    ));
                }
            }
            let (lo, hi) = c.curve.range();
            if d < lo || d > hi {
                out.warnings.push(format!(
                    "{label} deflects {:.3} mm, beyond its static curve's data ({:.3} to {:.3} \
                     mm): the curve is carried on along its end slope",
                    d * 1e3,
                    lo * 1e3,
                    hi * 1e3
                ));
            }
        }
    }
    Ok(out)
}

/// A mount's static rate per axis without a curve: its stiffness, and
/// along a lumped hydraulic mount's w its `K*(0)`.
fn static_rates(m: &crate::model::Mount) -> [f64; 3] {
    let mut k = m.stiffness;
    if let Some(h) = &m.hydraulic {
        k[2] = crate::element::hydraulic_mount::axial_dynamic_stiffness(m, h, 0.0).re;
    }
    k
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

/// `r(a)`: the DOF vector of a rigid translation by the field `a` (m/s^2).
pub(crate) fn rigid_field(model: &Model, a: [f64; 3]) -> DVector<f64> {
    let dofs = model.dofs();
    DVector::from_fn(dofs.len(), |i, _| match dofs.kind(i) {
        DofKind::Translation(_, axis) => a[axis.index()],
        DofKind::WheelHop(_) => a[2],
        _ => 0.0,
    })
}

/// The equilibrium of one case with the body held, as the study's
/// derivatives need it: the free DOFs, every DOF's displacement `x` (held
/// ones 0) and the tangent stiffness `J` of the free DOFs there.
pub(crate) struct Equilibrium {
    pub free: Vec<usize>,
    pub x: DVector<f64>,
    pub tangent: DMatrix<f64>,
}

/// See [`Equilibrium`].
pub(crate) fn equilibrium(model: &Model, case: &LoadCase) -> Result<Equilibrium, Error> {
    check_case(0, case)?;
    let outputs = OutputMaps::new(model);
    let sys = System::new(model, Support::BodyHeld, &outputs)?;
    let f = load_vector(model, &sys.m, case);
    let ff = DVector::from_fn(sys.free.len(), |i, _| f[sys.free[i]]);
    let (q, _, _) = sys.solve(&case.name, &ff)?;
    let mut x = DVector::zeros(model.dofs().len());
    for (i, &d) in sys.free.iter().enumerate() {
        x[d] = q[i];
    }
    let tangent = sys.tangent(&q);
    Ok(Equilibrium {
        free: sys.free,
        x,
        tangent,
    })
}

/// `f = M r(a) + (0, T e) + sum (F, (p - cog) x F)` over every DOF.
fn load_vector(model: &Model, m: &DMatrix<f64>, case: &LoadCase) -> DVector<f64> {
    let mut f = m * rigid_field(model, case.acceleration);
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

/// One mount axis's rate at an operating point.
#[derive(Debug, Clone, PartialEq)]
pub struct OperatingRate {
    /// Mount index, model order.
    pub mount: usize,
    /// Local axis: 0, 1, 2 for u, v, w.
    pub axis: usize,
    /// m: the static deflection there.
    pub deflection: f64,
    /// N: the static load there (the mount's force on the body).
    pub load: f64,
    /// N/m: the static curve's slope there.
    pub static_rate: f64,
    /// N/m: the dynamic rate the dynamics use (`dynamic_ratio` times the
    /// slope, or the dynamic-rate table at the load).
    pub dynamic_rate: f64,
    /// N/m: the axis's rate without the operating point (`stiffness`).
    pub rate_before: f64,
}

/// Where the dynamics are linearised: a load case's static equilibrium
/// (body held), and the rate it gives each mount axis with a static curve.
#[derive(Debug, Clone, PartialEq)]
pub struct OperatingPoint {
    /// The load case's name.
    pub case: String,
    /// One per mount axis with a static curve, mounts in model order.
    pub rates: Vec<OperatingRate>,
    /// The static solve's warnings (stops, curve data), and a dynamic-rate
    /// table read beyond its preloads.
    pub warnings: Vec<String>,
}

impl OperatingPoint {
    /// One line for a result's header, e.g. ``operating point `gravity`:
    /// left.w 312.4 kN/m (was 250.0), ...``.
    pub fn describe(&self, model: &Model) -> String {
        let rates: Vec<String> = self
            .rates
            .iter()
            .map(|r| {
                format!(
                    "{}.{} {:.1} kN/m at {:.3} mm (was {:.1})",
                    model.mounts()[r.mount].name,
                    AXES[r.axis],
                    r.dynamic_rate * 1e-3,
                    r.deflection * 1e3,
                    r.rate_before * 1e-3
                )
            })
            .collect();
        format!(
            "operating point `{}` (mount rates at its static deflection, body held): {}",
            self.case,
            rates.join(", ")
        )
    }
}

/// The load case an operating point names: `gravity`, `drive:<name>` or
/// `<name>` (a load case of the model). An argument error
/// `operating_point` says what it accepts.
pub fn operating_case(model: &Model, spec: &str) -> Result<LoadCase, ArgumentError> {
    if spec == "gravity" {
        return Ok(LoadCase::gravity());
    }
    let name = spec.strip_prefix("drive:").unwrap_or(spec);
    cases(model, Field::None, &[], &[name])
        .map_err(|e| {
            ArgumentError::new(
                "operating_point",
                format!(
                "`{spec}`: takes `gravity`, or `drive:<name>` with a load case of the model; {}",
                e.message
            ),
            )
        })?
        .pop()
        .ok_or_else(|| ArgumentError::new("operating_point", "no load case"))
}

/// `model` linearised at the static equilibrium of `case` (body held): each
/// mount axis with a static curve takes its dynamic rate there as its
/// `stiffness`; everything else is unchanged. An argument error
/// `operating_point` when no mount axis has a static curve (the rates
/// would not change).
pub fn at_operating_point(
    model: &Model,
    case: &LoadCase,
) -> Result<(Model, OperatingPoint), Error> {
    if model
        .mounts()
        .iter()
        .all(|m| m.static_curves.iter().all(Option::is_none))
    {
        return Err(ArgumentError::new(
            "operating_point",
            format!(
                "no mount of `{}` has a `static_curve`, so its rates have no operating point to \
                 follow (the repository's docs/statics.md)",
                model.name()
            ),
        )
        .into());
    }
    let r = static_response(model, std::slice::from_ref(case), Support::BodyHeld)?;
    let mut point = OperatingPoint {
        case: case.name.clone(),
        rates: Vec::new(),
        warnings: r.warnings,
    };
    let mut file = model.file().clone();
    for (m, mount) in model.mounts().iter().enumerate() {
        for (axis, curve) in mount.static_curves.iter().enumerate() {
            let Some(curve) = curve else { continue };
            let deflection = r.mount_deflection[[0, m, axis]];
            let (dynamic_rate, beyond) = curve.dynamic_rate(deflection);
            if beyond {
                point.warnings.push(format!(
                    "operating point `{}`: mount `{}` {} carries {:.1} N, beyond the preloads of \
                     its dynamic-rate table: its end rate is used",
                    case.name,
                    mount.name,
                    AXES[axis],
                    r.mount_load[[0, m, axis]]
                ));
            }
            file.mounts[m].stiffness[axis] = dynamic_rate;
            point.rates.push(OperatingRate {
                mount: m,
                axis,
                deflection,
                load: r.mount_load[[0, m, axis]],
                static_rate: r.mount_rate[[0, m, axis]],
                dynamic_rate,
                rate_before: mount.stiffness[axis],
            });
        }
    }
    let linearised = Model::from_file(file)?;
    Ok((linearised, point))
}
