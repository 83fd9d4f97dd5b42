//! Mount and link responses in their own axes, and the resultant on the
//! body, against a direct computation here from the DOF displacements and
//! each element's stiffness and damping (not the library's kinematics or
//! lowering):
//!
//! - rigid-body point motion `u = t + theta x r` on the powertrain and
//!   `(0, 0, z) + (rx, ry, 0) x r` on the body;
//! - deflection `delta = R^T (u_powertrain(p) - u_body(p))`, force on the
//!   body in mount axes `(k + j w c) delta` per axis, a hydraulic mount's
//!   `w` adding the fluid's `k1 (delta_w - a x_f)`, `k1 = A_p^2 / C_1`,
//!   `a = A_i / A_p`; a bushing's moment `(k_r + j w c_r) R^T (theta_p -
//!   theta_b)`; VCS values `R` times the local ones;
//! - a link's deflection `e . (u_powertrain(p) - u_body(b))` and force along
//!   itself `k (1 + j eta) delta` (or `(k + j w c) delta`);
//! - isolation `(R^T u_powertrain)_a / (R^T u_body)_a`;
//! - the resultant `sum F`, `sum r x F + M` about the body's centre of
//!   gravity, which Newton-Euler on the powertrain fixes independently:
//!   `F_R = -m_p a_cog`, `M_R = -I alpha - (c_p - c_b) x m_p a_cog`.
//!
//! The single-response path (order analyses, peaks) equals the stored one,
//! and a powertrain on ground has no isolation and its resultant about the
//! powertrain's centre of gravity.

use crate::common;

use nalgebra::{Matrix3, Vector3};
use num_complex::Complex64;
use shake_core::{Model, ResponseId, SweepOptions};
use std::f64::consts::TAU;

type C3 = [Complex64; 3];
const ZERO: Complex64 = Complex64::new(0.0, 0.0);

/// GENERAL with a bushing's rotational rates on mount `c`, two links (one
/// viscous, one with a loss factor) and two excitations.
fn model_text() -> String {
    let text = common::GENERAL.replace(
        "    damping: [40.0, 30.0, 30.0]\n",
        "    damping: [40.0, 30.0, 30.0]\n    rotational_stiffness: [900.0, 700.0, 400.0]\n    rotational_damping: [2.0, 1.5, 1.0]\n",
    );
    format!(
        "{text}links:
  - {{name: strut, powertrain_point: [0.25, 0.0, 0.45], body_point: [0.55, 0.05, 0.40], stiffness: 3.0e+5, damping: 200.0}}
  - {{name: upper, powertrain_point: [-0.2, 0.3, 0.9], body_point: [-0.2, 0.6, 1.1], stiffness: 1.0e+5, loss_factor: 0.2}}
excitations:
  - {{name: crank, torque: crank}}
  - {{name: vertical, force: [0, 0, 1], at: [0.25, -0.15, 0.80]}}
"
    )
}

fn model() -> Model {
    let m = Model::from_yaml_str(&model_text()).unwrap();
    assert!(m.mounts()[2].rotational.is_some());
    m
}

fn cross(a: &Vector3<f64>, f: &C3) -> C3 {
    [
        a.y * f[2] - a.z * f[1],
        a.z * f[0] - a.x * f[2],
        a.x * f[1] - a.y * f[0],
    ]
}

fn rot(r: &Matrix3<f64>, v: &C3) -> C3 {
    std::array::from_fn(|i| (0..3).map(|j| v[j] * r[(i, j)]).sum())
}

fn rot_t(r: &Matrix3<f64>, v: &C3) -> C3 {
    rot(&r.transpose(), v)
}

/// The DOF solution of one frequency and input, by DOF name.
struct Motion<'a> {
    model: &'a Model,
    x: Vec<Complex64>,
}

impl Motion<'_> {
    fn dof(&self, name: &str) -> Complex64 {
        let i = self.model.dofs().names().iter().position(|n| n == name);
        i.map_or(ZERO, |i| self.x[i])
    }
    fn powertrain_rotation(&self) -> C3 {
        ["rx", "ry", "rz"].map(|a| self.dof(&format!("powertrain.{a}")))
    }
    fn body_rotation(&self) -> C3 {
        [self.dof("body.rx"), self.dof("body.ry"), ZERO]
    }
    fn powertrain_point(&self, p: &Vector3<f64>) -> C3 {
        let t = ["x", "y", "z"].map(|a| self.dof(&format!("powertrain.{a}")));
        let r = p - self.model.powertrain().cog;
        let w = self.powertrain_rotation();
        let turn = [
            w[1] * r.z - w[2] * r.y,
            w[2] * r.x - w[0] * r.z,
            w[0] * r.y - w[1] * r.x,
        ];
        std::array::from_fn(|i| t[i] + turn[i])
    }
    fn body_point(&self, p: &Vector3<f64>) -> C3 {
        let Some(body) = self.model.body() else {
            return [ZERO; 3];
        };
        let r = p - body.cog;
        let w = self.body_rotation();
        [
            w[1] * r.z,
            -w[0] * r.z,
            self.dof("body.z") + w[0] * r.y - w[1] * r.x,
        ]
    }
}

/// Everything one connection gives, computed here.
struct Expected {
    force_local: C3,
    force: C3,
    moment: C3,
    deflection: C3,
    isolation: C3,
}

fn mount_expected(model: &Model, m: usize, omega: f64, q: &Motion) -> Expected {
    let mount = &model.mounts()[m];
    let r = mount.axes;
    let (up, ub) = (
        q.powertrain_point(&mount.position),
        q.body_point(&mount.position),
    );
    let d: C3 = std::array::from_fn(|i| up[i] - ub[i]);
    let (delta, active, passive) = (rot_t(&r, &d), rot_t(&r, &up), rot_t(&r, &ub));
    let mut force_local: C3 = std::array::from_fn(|a| {
        Complex64::new(mount.stiffness[a], omega * mount.damping[a]) * delta[a]
    });
    if let Some(h) = &mount.hydraulic {
        let k1 = h.piston_area.powi(2) / h.upper_compliance;
        let a = h.track_area / h.piston_area;
        let fluid = q.dof(&format!("mount.{}.fluid", mount.name));
        force_local[2] += (delta[2] - fluid * a) * k1;
    }
    let moment = match &mount.rotational {
        Some(rr) => {
            let (tp, tb) = (q.powertrain_rotation(), q.body_rotation());
            let rel = rot_t(&r, &std::array::from_fn(|i| tp[i] - tb[i]));
            let local: C3 = std::array::from_fn(|a| {
                Complex64::new(rr.stiffness[a], omega * rr.damping[a]) * rel[a]
            });
            rot(&r, &local)
        }
        None => [ZERO; 3],
    };
    Expected {
        force: rot(&r, &force_local),
        force_local,
        moment,
        deflection: delta,
        isolation: std::array::from_fn(|a| active[a] / passive[a]),
    }
}

/// `(force along the link, deflection)` of link `l`.
fn link_expected(model: &Model, l: usize, omega: f64, q: &Motion) -> (Complex64, Complex64) {
    let link = &model.links()[l];
    let e = (link.body_point - link.powertrain_point).normalize();
    let (up, ub) = (
        q.powertrain_point(&link.powertrain_point),
        q.body_point(&link.body_point),
    );
    let delta: Complex64 = (0..3).map(|i| (up[i] - ub[i]) * e[i]).sum();
    let z = match link.name.as_str() {
        "upper" => Complex64::new(link.stiffness, 0.2 * link.stiffness),
        _ => Complex64::new(link.stiffness, omega * link.damping),
    };
    (z * delta, delta)
}

fn close(got: Complex64, want: Complex64, scale: f64, what: &str) {
    assert!(
        (got - want).norm() <= 1e-9 * scale,
        "{what}: {got} vs {want} (scale {scale:e})"
    );
}

#[test]
fn mount_and_link_responses_equal_a_direct_computation() {
    let model = model();
    let f = common::grid(0.7, 2.9, 20);
    let r = model.solver().sweep(&f, SweepOptions::default()).unwrap();
    let labels = &r.labels;
    let body_cog = model.body().unwrap().cog;
    let value = |id: ResponseId, i: usize, j: usize| r.value(id.check(labels).unwrap(), i, j);
    let mut checked = 0;
    for (i, &fi) in f.iter().enumerate() {
        let omega = TAU * fi;
        for j in 0..labels.inputs.len() {
            let q = Motion {
                model: &model,
                x: (0..labels.dofs.len())
                    .map(|d| r.displacement[[i, d, j]])
                    .collect(),
            };
            let (mut total_f, mut total_m) = ([ZERO; 3], [ZERO; 3]);
            let mut scale = 1e-12f64;
            for m in 0..model.mounts().len() {
                let e = mount_expected(&model, m, omega, &q);
                let s = e
                    .force
                    .iter()
                    .chain(&e.moment)
                    .map(|v| v.norm())
                    .sum::<f64>();
                scale = scale.max(s);
                let s_d = e.deflection.iter().map(|v| v.norm()).sum::<f64>() + 1e-300;
                let arm = cross(&(model.mounts()[m].position - body_cog), &e.force);
                for a in 0..3 {
                    let (mount, axis) = (m, a);
                    let what = |w: &str| format!("{w} mount {m} axis {a} f={fi} input {j}");
                    close(
                        value(ResponseId::MountForce { mount, axis }, i, j),
                        e.force[a],
                        s,
                        &what("VCS force"),
                    );
                    close(
                        value(ResponseId::MountForceLocal { mount, axis }, i, j),
                        e.force_local[a],
                        s,
                        &what("local force"),
                    );
                    close(
                        value(ResponseId::MountDeflection { mount, axis }, i, j),
                        e.deflection[a],
                        s_d,
                        &what("deflection"),
                    );
                    let iso = value(ResponseId::MountIsolation { mount, axis }, i, j);
                    close(
                        iso,
                        e.isolation[a],
                        e.isolation[a].norm(),
                        &what("isolation"),
                    );
                    if model.mounts()[m].rotational.is_some() {
                        close(
                            value(ResponseId::MountMoment { mount, axis }, i, j),
                            e.moment[a],
                            s,
                            &what("moment"),
                        );
                    }
                    total_f[a] += e.force[a];
                    total_m[a] += arm[a] + e.moment[a];
                }
                checked += 1;
            }
            for l in 0..model.links().len() {
                let (fu, delta) = link_expected(&model, l, omega, &q);
                let link = &model.links()[l];
                let e = (link.body_point - link.powertrain_point).normalize();
                let fv: C3 = std::array::from_fn(|a| fu * e[a]);
                scale = scale.max(fu.norm());
                close(
                    value(ResponseId::LinkForce { link: l, axis: 3 }, i, j),
                    fu,
                    fu.norm() + 1e-300,
                    "link force u",
                );
                close(
                    value(ResponseId::LinkDeflection(l), i, j),
                    delta,
                    delta.norm() + 1e-300,
                    "link deflection",
                );
                let arm = cross(&(link.body_point - body_cog), &fv);
                for a in 0..3 {
                    close(
                        value(ResponseId::LinkForce { link: l, axis: a }, i, j),
                        fv[a],
                        fu.norm() + 1e-300,
                        "link VCS force",
                    );
                    total_f[a] += fv[a];
                    total_m[a] += arm[a];
                }
                checked += 1;
            }
            for a in 0..3 {
                close(
                    value(ResponseId::ResultantForce(a), i, j),
                    total_f[a],
                    scale,
                    "resultant force",
                );
                close(
                    value(ResponseId::ResultantMoment(a), i, j),
                    total_m[a],
                    scale,
                    "resultant moment",
                );
            }
        }
    }
    assert_eq!(checked, f.len() * 6 * 6);
}

/// `(F_R, M_R)` from Newton-Euler on the powertrain under a road input:
/// the powertrain touches only its mounts and links, so what they put on
/// the body is minus the powertrain's inertia forces.
fn newton_euler(model: &Model, r: &shake_core::FrequencyResponse, i: usize, j: usize) -> (C3, C3) {
    let pt = model.powertrain();
    let a = r.acceleration();
    let lin: C3 = std::array::from_fn(|k| -a[[i, k, j]] * pt.mass);
    let ang: C3 = std::array::from_fn(|k| {
        -(0..3)
            .map(|b| a[[i, 3 + b, j]] * pt.inertia[(k, b)])
            .sum::<Complex64>()
    });
    let reference = model.body().map_or(pt.cog, |b| b.cog);
    let shift = cross(&(pt.cog - reference), &lin);
    (lin, std::array::from_fn(|k| ang[k] + shift[k]))
}

#[test]
fn the_resultant_obeys_newton_euler_on_the_powertrain() {
    let grounded = Model::from_yaml_str(&format!(
        "{}excitations:\n  - {{name: vertical, force: [0, 0, 1], at: [0.2, 0.1, 0.7]}}\n",
        common::powertrain_only_yaml("sedan-hem")
    ))
    .unwrap();
    let text = model_text();
    let plain = Model::from_yaml_str(&text[..text.find("excitations:").unwrap()]).unwrap();
    for m in [common::hem(), plain, grounded] {
        let f = common::grid(0.9, 1.7, 25);
        let r = m.solver().sweep(&f, SweepOptions::default()).unwrap();
        let n_road = m.wheels().len();
        for i in 0..f.len() {
            for j in 0..n_road.max(1) {
                let (want_f, want_m) = newton_euler(&m, &r, i, j);
                // The grounded model's only input is a force on the
                // powertrain: add it (and its moment) to the balance.
                let (want_f, want_m) = if n_road == 0 {
                    let at = Vector3::new(0.2, 0.1, 0.7) - m.powertrain().cog;
                    let one = [ZERO, ZERO, Complex64::new(1.0, 0.0)];
                    let arm = cross(&at, &one);
                    (
                        std::array::from_fn(|k| want_f[k] + one[k]),
                        std::array::from_fn(|k| want_m[k] + arm[k]),
                    )
                } else {
                    (want_f, want_m)
                };
                let scale = want_f.iter().chain(&want_m).map(|v| v.norm()).sum::<f64>() + 1e-9;
                for k in 0..3 {
                    let what = format!("{} f={} input {j} axis {k}", m.name(), f[i]);
                    close(
                        r.value(ResponseId::ResultantForce(k), i, j),
                        want_f[k],
                        scale,
                        &what,
                    );
                    close(
                        r.value(ResponseId::ResultantMoment(k), i, j),
                        want_m[k],
                        scale,
                        &what,
                    );
                }
            }
        }
    }
}

#[test]
fn one_response_solved_alone_equals_the_sweep() {
    let model = model();
    let solver = model.solver();
    let f = [3.3, 11.0, 47.5];
    let r = solver.sweep(&f, SweepOptions::default()).unwrap();
    let mut ws = solver.workspace();
    for id in r.response_ids() {
        for (i, &fi) in f.iter().enumerate() {
            for j in 0..r.labels.inputs.len() {
                let alone = solver.response_at(fi, id, j, &mut ws).unwrap();
                let swept = r.value(id, i, j);
                let name = id.name(&r.labels);
                close(alone, swept, swept.norm() + 1e-300, &name);
            }
        }
    }
}

#[test]
fn every_name_parses_back_and_missing_responses_are_refused() {
    let model = model();
    let r = model.frequency_response(&[5.0]).unwrap();
    let labels = &r.labels;
    let ids = r.response_ids();
    // 15 DOFs (two fluid DOFs) twice, 2 seat tracks; per mount 12 (+3
    // moments for `c`);
    // per link 5; the resultant's 6.
    assert_eq!(ids.len(), 2 * 15 + 2 + 4 * 12 + 3 + 2 * 5 + 6);
    for id in &ids {
        assert_eq!(ResponseId::parse(&id.name(labels), labels).unwrap(), *id);
    }
    for name in [
        "force:mount.c.u",
        "moment:mount.c.y",
        "deflection:mount.a.w",
        "isolation:mount.d.v",
        "force:link.upper.u",
        "force:link.strut.z",
        "deflection:link.strut.u",
        "force:body.resultant.y",
        "moment:body.resultant.z",
    ] {
        assert!(
            ids.contains(&ResponseId::parse(name, labels).unwrap()),
            "{name}"
        );
    }
    for (name, why) in [
        ("moment:mount.a.x", "no rotational rates"),
        ("moment:mount.c.u", "unknown response"),
        ("deflection:mount.a.x", "unknown response"),
        ("isolation:mount.a.z", "unknown response"),
        ("deflection:link.strut.x", "unknown response"),
        ("force:link.strut.v", "unknown response"),
        ("force:body.resultant.u", "unknown response"),
        ("force:link.nope.u", "unknown response"),
        ("torque:mount.a.x", "unknown response"),
    ] {
        let e = ResponseId::parse(name, labels).unwrap_err();
        assert!(e.message.contains(why), "{name}: {e}");
    }
    // On rigid ground: no isolation.
    let grounded = Model::from_yaml_str(&common::powertrain_only_yaml("sedan-hem")).unwrap();
    let l = grounded.solver().outputs().labels().clone();
    assert!(!l.body);
    let e = ResponseId::parse("isolation:mount.right.w", &l).unwrap_err();
    assert!(e.message.contains("no body"), "{e}");
    assert!(ResponseId::parse("force:body.resultant.z", &l).is_ok());
}

/// A slow heave of all four wheels together moves the whole car as one:
/// no mount or link deflects, and what the mounts put on the body is the
/// powertrain's own heave inertia, `F_R,z = m_p w^2` per metre (the
/// powertrain accelerates by `-w^2`), with no force across and no moment
/// beyond its lever arm.
#[test]
fn a_slow_rigid_heave_deflects_no_mount() {
    let model = model();
    let f = [1e-3];
    let w2 = (TAU * f[0]).powi(2);
    let r = model.solver().sweep(&f, SweepOptions::default()).unwrap();
    let labels = &r.labels;
    let heave = |id: ResponseId| -> Complex64 { (0..4).map(|j| r.value(id, 0, j)).sum() };
    let mut deflections = 0;
    for id in r.response_ids() {
        if let ResponseId::MountDeflection { .. } | ResponseId::LinkDeflection(_) = id {
            // a few w^2 m / k: 1e-8 m per metre of heave
            assert!(
                heave(id).norm() < 1e-6,
                "{}: {}",
                id.name(labels),
                heave(id)
            );
            deflections += 1;
        }
    }
    assert_eq!(deflections, 4 * 3 + 2);
    let body_z = labels.dofs.iter().position(|n| n == "body.z").unwrap();
    let z = heave(ResponseId::Displacement(body_z));
    assert!((z - 1.0).norm() < 1e-5, "the body rises by one: {z}");
    let mp = model.powertrain().mass;
    let fz = heave(ResponseId::ResultantForce(2));
    // to O(w^2): 1e-5 relative at 1 mHz
    let tol = 1e-5 * mp * w2;
    assert!((fz - mp * w2).norm() < tol, "F_R,z: {fz} vs {}", mp * w2);
    for k in 0..2 {
        let fk = heave(ResponseId::ResultantForce(k));
        assert!(fk.norm() < tol, "F_R,{k}: {fk}");
    }
    // its moment about the body's centre of gravity: (c_p - c_b) x (0, 0, F_z)
    let arm = model.powertrain().cog - model.body().unwrap().cog;
    let want = [arm.y * fz, -arm.x * fz, Complex64::new(0.0, 0.0)];
    for (k, want) in want.into_iter().enumerate() {
        let m = heave(ResponseId::ResultantMoment(k));
        assert!((m - want).norm() < tol, "M_R,{k}: {m} vs {want}");
    }
}

/// An isolation, a ratio of two responses, neither sums over the wheels'
/// inputs nor scales with them: a ride has no PSD and no time history of
/// it (an argument error saying so), and lists none.
#[test]
fn a_ride_has_no_spectrum_or_history_of_an_isolation() {
    use shake_core::ride::{Coherence, Road};
    let model = common::hem();
    let road = Road::iso8608("C").unwrap();
    let f = common::grid(0.5, 0.5, 60);
    let ride = model.ride(&road, 16.7, &f, Coherence::Correlated).unwrap();
    let iso = ResponseId::parse("isolation:mount.right.w", ride.labels()).unwrap();
    let e = ride.psd(iso).unwrap_err();
    assert!(
        e.message
            .contains("ratio of two responses, so it has no PSD"),
        "{e}"
    );
    assert!(!ride.psd_order().contains(&iso));
    assert!(ride.psd_order().len() + 4 * 3 == ResponseId::all(ride.labels()).len());
    let history = model
        .ride_time_history(&road, 16.7, 2.0, 0.01, 7, Coherence::Correlated)
        .unwrap();
    let e = history.response(iso).unwrap_err();
    assert!(e.message.contains("no time history"), "{e}");
    assert!(!history.response_ids().contains(&iso));
    let force = ResponseId::parse("force:mount.right.w", ride.labels()).unwrap();
    assert!(ride.psd(force).is_ok() && history.response(force).is_ok());
}
