//! An engine given by its crank train: the forces and moments its moving
//! parts and its gas torque put on the powertrain at each engine order
//! (the repository's docs/excitation.md, "An engine from its geometry").
//!
//! Frame: the crank turns at `w` (rad/s) positively about the unit crank
//! axis `x`; `c` is the cylinder axis (a V's bisector) perpendicular to
//! it, `s = x cross c`, and `u(beta) = cos(beta) c + sin(beta) s` the
//! direction at angle `beta` about `x`. Cylinder `i` stands along
//! `u(alpha_i)` at `p_i` along the crank axis from the crank's centre `O`;
//! its crank pin is at `u(theta + phi_i)` at crank angle `theta = w t`, so
//! its piston is `psi_i = theta + phi_i - alpha_i` past top dead centre.
//! On the powertrain act, at constant crank speed:
//!
//! ```text
//! F = sum_i -m_rec xddot(psi_i) u(alpha_i)           reciprocating masses
//!   + sum_i m_rot r w^2 u(theta + phi_i)             rotating masses
//!   + sum_b m_b e_b (q_b w)^2 u(q_b theta + gamma_b) balance masses
//! M_O = sum (p x) cross F_part - (T_inertia + T_gas) x
//! T_inertia = sum_i -m_rec xddot(psi_i) x'(psi_i)
//! ```
//!
//! `T_inertia + T_gas` is the torque on the crankshaft; the powertrain
//! takes its reaction. A quantity `q(t) = Re(Q e^(j n theta))` has the
//! phasor `Q` at order `n`; the piston's series are [`SliderCrank`]'s, so
//! every harmonic is exact (not the first terms of a series in `r / l`).

use super::slider_crank::{SliderCrank, MAX_LAMBDA};
use super::solvable::lever;
use crate::amplitude::Amplitude;
use crate::error::{ArgumentError, ModelError};
use crate::model_file::{EngineFile, EngineLayout, GasAmplitudeFile};
use crate::rules::{finite, non_negative, positive, unit};
use nalgebra::Vector3;
use num_complex::Complex64;

/// Most cylinders an engine may have.
pub const MAX_CYLINDERS: usize = 24;
/// Most balance masses an engine may have.
pub const MAX_BALANCE_MASSES: usize = 16;
/// Most gas-torque orders an engine may have.
pub const MAX_GAS_ORDERS: usize = 64;
/// Largest speed multiple of a balance mass, and largest gas-torque order.
pub const MAX_ENGINE_ORDER: f64 = 48.0;
/// The six inputs an engine lowers into, after its name and a dot: forces
/// along VCS x, y, z at the crank's centre, then torques about them.
pub const ENGINE_INPUTS: [&str; 6] = ["fx", "fy", "fz", "mx", "my", "mz"];

/// Orders closer than this count as the same.
const ORDER_TOL: f64 = 1e-9;

/// A sum of parts below this share of their sizes is balanced: exactly 0
/// (what is left is the rounding of the parts).
const BALANCED: f64 = 1e-12;

/// One cylinder of an engine.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cylinder {
    /// m, along the crank axis from the crank's centre.
    pub position: f64,
    /// rad, the cylinder's axis about the crank axis from the cylinder axis `c`.
    pub axis_angle: f64,
    /// rad, its crank pin's angle at crank angle 0, from `c`.
    pub pin_angle: f64,
}

/// A mass turning about the crank axis at a multiple of the crank speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BalanceMass {
    /// kg.
    pub mass: f64,
    /// m, from the axis.
    pub radius: f64,
    /// rad, at crank angle 0, from `c`.
    pub angle: f64,
    /// Its speed over the crank's (negative: turning against it).
    pub speed: f64,
    /// m, along the crank axis from the crank's centre.
    pub position: f64,
}

/// The gas torque on the crankshaft at one order.
#[derive(Debug, Clone, PartialEq)]
pub struct GasTorque {
    /// The engine order.
    pub order: f64,
    /// N m against rpm.
    pub amplitude: Amplitude,
    /// deg, relative to cylinder 1's top dead centre.
    pub phase_deg: f64,
}

/// The load of an engine at one order: complex amplitudes, VCS.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EngineLoad {
    /// N (or kg m per (rad/s)^2): the force on the powertrain at the crank's centre.
    pub force: Vector3<Complex64>,
    /// N m (or kg m^2 per (rad/s)^2): the moment on the powertrain about the crank's centre.
    pub moment: Vector3<Complex64>,
}

impl EngineLoad {
    fn zero() -> Self {
        let z = Vector3::from_element(Complex64::new(0.0, 0.0));
        Self {
            force: z,
            moment: z,
        }
    }
    /// The weights of the engine's six inputs ([`ENGINE_INPUTS`] order).
    pub fn inputs(&self) -> [Complex64; 6] {
        let (f, m) = (self.force, self.moment);
        [f.x, f.y, f.z, m.x, m.y, m.z]
    }
    /// `self * k`.
    fn scaled(&self, k: f64) -> Self {
        Self {
            force: self.force * Complex64::new(k, 0.0),
            moment: self.moment * Complex64::new(k, 0.0),
        }
    }
}

/// A validated engine.
#[derive(Debug, Clone, PartialEq)]
pub struct Engine {
    /// The excitation's name; its inputs are `<name>.fx` .. `<name>.mz`.
    pub name: String,
    /// Index of `<name>.fx` among the model's excitations; the other five follow.
    pub first_excitation: usize,
    /// Unit vector, VCS: the crank axis `x`, the crank turning positively about it.
    pub crank_axis: Vector3<f64>,
    /// Unit vector, VCS: the cylinder axis `c` (perpendicular to `x`).
    pub cylinder_axis: Vector3<f64>,
    /// m, VCS: the crank's centre `O`.
    pub at: Vector3<f64>,
    /// m.
    pub crank_radius: f64,
    /// m.
    pub con_rod_length: f64,
    /// kg per cylinder.
    pub reciprocating_mass: f64,
    /// kg per cylinder, at the crank radius.
    pub rotating_mass: f64,
    /// In file order (cylinder 1 first).
    pub cylinders: Vec<Cylinder>,
    /// Counterweights and balance shafts.
    pub balance_masses: Vec<BalanceMass>,
    /// Gas torque per order.
    pub gas_torque: Vec<GasTorque>,
    crank: SliderCrank,
}

impl Engine {
    /// The names of the six inputs.
    pub fn input_names(&self) -> [String; 6] {
        ENGINE_INPUTS.map(|s| format!("{}.{s}", self.name))
    }

    /// `u(beta)`.
    fn direction(&self, beta: f64) -> Vector3<f64> {
        let s = self.crank_axis.cross(&self.cylinder_axis);
        self.cylinder_axis * beta.cos() + s * beta.sin()
    }

    /// The phasor at order `n` of `k u(q theta + gamma)`, `q = +-n`.
    fn rotating(&self, k: f64, q: f64, gamma: f64) -> Vector3<Complex64> {
        let j = Complex64::new(0.0, 1.0);
        let s = self
            .crank_axis
            .cross(&self.cylinder_axis)
            .map(Complex64::from);
        let c = self.cylinder_axis.map(Complex64::from);
        let (phase, sign) = if q > 0.0 {
            (gamma, -1.0)
        } else {
            (-gamma, 1.0)
        };
        (c + s * (j * sign)) * Complex64::from_polar(k, phase)
    }

    /// The inertia load at `order` per `w^2`: kg m (force) and kg m^2
    /// (moment about the crank's centre), VCS. Zero at an order no part
    /// moves at.
    pub fn inertia(&self, order: f64) -> EngineLoad {
        let mut out = EngineLoad::zero();
        // The sizes of the parts summed: a sum far below them is balanced, exactly 0.
        let (mut force_scale, mut moment_scale) = (0.0f64, 0.0f64);
        let x = self.crank_axis.map(Complex64::from);
        let mut add = |force: Vector3<Complex64>, position: f64| {
            let moment = (x * Complex64::from(position)).cross(&force);
            force_scale += force.iter().map(|v| v.norm()).sum::<f64>();
            moment_scale += moment.iter().map(|v| v.norm()).sum::<f64>();
            out.moment += moment;
            out.force += force;
        };
        let mut torque_about_crank = Complex64::new(0.0, 0.0);
        let mut torque_scale = 0.0;
        let n = order.round();
        let whole = (order - n).abs() < ORDER_TOL && n >= 1.0;
        if whole {
            let h = n as usize;
            let j = Complex64::new(0.0, 1.0);
            // Per unit mass and w^2: -xddot / w^2 = -x'' = h^2 a_h (cosine).
            let push = -self.crank.acceleration(h) * self.reciprocating_mass;
            let torque_sin = -self.reciprocating_mass * self.crank.torque(h);
            let mut torque = Complex64::new(0.0, 0.0);
            for c in &self.cylinders {
                let shift = Complex64::from_polar(1.0, n * (c.pin_angle - c.axis_angle));
                let axis = self.direction(c.axis_angle).map(Complex64::from);
                add(axis * (shift * push), c.position);
                // A sin(n psi) has the phasor -j A.
                torque += -j * torque_sin * shift;
                torque_scale += torque_sin.abs();
                if h == 1 && self.rotating_mass > 0.0 {
                    let k = self.rotating_mass * self.crank_radius;
                    add(self.rotating(k, 1.0, c.pin_angle), c.position);
                }
            }
            torque_about_crank = torque;
        }
        for b in &self.balance_masses {
            if (b.speed.abs() - order).abs() < ORDER_TOL {
                let k = b.mass * b.radius * b.speed * b.speed;
                add(self.rotating(k, b.speed, b.angle), b.position);
            }
        }
        out.moment -= x * torque_about_crank;
        moment_scale += torque_scale;
        let clean = |v: &mut Vector3<Complex64>, scale: f64| {
            for z in v.iter_mut() {
                for part in [&mut z.re, &mut z.im] {
                    if part.abs() <= BALANCED * scale {
                        *part = 0.0;
                    }
                }
            }
        };
        clean(&mut out.force, force_scale);
        clean(&mut out.moment, moment_scale);
        out
    }

    /// The whole load at `order` and `rpm`: the inertia load at
    /// `w = 2 pi rpm / 60` and the reaction to the gas torque, N and N m. An
    /// argument error `rpm` when a gas-torque table does not cover `rpm`.
    pub fn load(&self, order: f64, rpm: f64) -> Result<EngineLoad, ArgumentError> {
        let w = 2.0 * std::f64::consts::PI * rpm / 60.0;
        let mut out = self.inertia(order).scaled(w * w);
        for g in &self.gas_torque {
            if (g.order - order).abs() < ORDER_TOL {
                let a = g.amplitude.at(&[rpm]).map_err(|e| {
                    ArgumentError::new(
                        "rpm",
                        format!(
                            "the gas torque of `{}` at order {}: {}",
                            self.name, g.order, e.message
                        ),
                    )
                })?[0];
                let t = Complex64::from_polar(a, g.phase_deg.to_radians());
                out.moment -= self.crank_axis.map(Complex64::from) * t;
            }
        }
        Ok(out)
    }
}

/// Validates `excitations[k].engine` (`path` that field) of the excitation
/// `name`, whose inputs start at excitation index `first_excitation`;
/// `crank_axis` is the powertrain's and `cog` its CoG.
pub(super) fn validate(
    path: &str,
    e: &EngineFile,
    name: &str,
    first_excitation: usize,
    crank_axis: Vector3<f64>,
    cog: Vector3<f64>,
) -> Result<Engine, ModelError> {
    let at = |f: &str| format!("{path}.{f}");
    let err = |f: &str, m: String| Err(ModelError::new(at(f), m));
    let n = e.cylinders;
    if !(n.is_finite() && n.fract() == 0.0 && (1.0..=MAX_CYLINDERS as f64).contains(&n)) {
        return err(
            "cylinders",
            format!("must be a whole number from 1 to {MAX_CYLINDERS}, got {n}"),
        );
    }
    let n = n as usize;
    let bank = match (e.layout, e.bank_angle_deg) {
        (EngineLayout::Inline, None) => 0.0,
        (EngineLayout::Flat, None) => 180.0,
        (EngineLayout::V, Some(b)) => {
            if !(finite(&at("bank_angle_deg"), b)? > 0.0 && b < 180.0) {
                return err(
                    "bank_angle_deg",
                    format!("a V's banks stand between 0 and 180 deg apart, got {b}"),
                );
            }
            b
        }
        (EngineLayout::V, None) => {
            return err(
                "bank_angle_deg",
                "a V engine needs its bank angle (deg between the banks)".into(),
            )
        }
        (layout, Some(_)) => {
            return err(
                "bank_angle_deg",
                format!(
                    "only a `v` engine has a bank angle (this one is `{}`)",
                    if layout == EngineLayout::Flat {
                        "flat"
                    } else {
                        "inline"
                    }
                ),
            )
        }
    };
    let banks = if e.layout == EngineLayout::Inline {
        1
    } else {
        2
    };
    if !n.is_multiple_of(banks) {
        return err(
            "cylinders",
            format!("a two-bank engine has an even number of cylinders, got {n}"),
        );
    }
    let r = match (e.stroke, e.crank_radius) {
        (Some(s), None) => positive(&at("stroke"), s)? / 2.0,
        (None, Some(r)) => positive(&at("crank_radius"), r)?,
        (Some(_), Some(_)) => {
            return err(
                "crank_radius",
                "give either `stroke` or `crank_radius`, not both".into(),
            )
        }
        (None, None) => {
            return Err(ModelError::new(
                path,
                "needs `stroke` or `crank_radius` (m)",
            ))
        }
    };
    let l = positive(&at("con_rod_length"), e.con_rod_length)?;
    if r / l > MAX_LAMBDA {
        return err(
            "con_rod_length",
            format!(
                "{l} m is too short for a crank radius of {r} m: the ratio r / l is {:.3}, \
                 at most {MAX_LAMBDA} is supported",
                r / l
            ),
        );
    }
    let reciprocating_mass = non_negative(&at("reciprocating_mass"), e.reciprocating_mass)?;
    let rotating_mass = non_negative(&at("rotating_mass"), e.rotating_mass)?;
    let spacing = non_negative(&at("cylinder_spacing"), e.cylinder_spacing)?;
    let c = unit(
        &at("cylinder_axis"),
        e.cylinder_axis.unwrap_or([0.0, 0.0, 1.0]),
    )?;
    let c = c - crank_axis * crank_axis.dot(&c);
    if c.norm() < 1e-6 {
        return err(
            "cylinder_axis",
            "lies along the crank axis: give the cylinders' direction across it".into(),
        );
    }
    let cylinder_axis = c.normalize();
    let origin = match e.at {
        Some(p) => Vector3::from(crate::rules::finite_all(&at("at"), p)?),
        None => cog,
    };
    lever(&at("at"), origin - cog)?;
    let throws = n / banks;
    let half = (throws as f64 - 1.0) / 2.0;
    lever(&at("cylinder_spacing"), crank_axis * (spacing * half))?;
    let axis_deg = |i: usize| {
        if banks == 1 {
            0.0
        } else if i.is_multiple_of(2) {
            bank / 2.0
        } else {
            -bank / 2.0
        }
    };
    let pins_deg = pin_angles(path, e, n, &axis_deg)?;
    let cylinders = (0..n)
        .map(|i| Cylinder {
            position: spacing * ((i / banks) as f64 - half),
            axis_angle: axis_deg(i).to_radians(),
            pin_angle: pins_deg[i].to_radians(),
        })
        .collect();
    let balance_masses = balance(path, e, crank_axis)?;
    let gas_torque = gas(path, e)?;
    Ok(Engine {
        name: name.to_string(),
        first_excitation,
        crank_axis,
        cylinder_axis,
        at: origin,
        crank_radius: r,
        con_rod_length: l,
        reciprocating_mass,
        rotating_mass,
        cylinders,
        balance_masses,
        gas_torque,
        crank: SliderCrank::new(r, l),
    })
}

/// deg, each cylinder's pin angle: given, from an even four-stroke firing
/// order (`phi = alpha - 720 slot / n`), or 0 for a single cylinder.
fn pin_angles(
    path: &str,
    e: &EngineFile,
    n: usize,
    axis_deg: &dyn Fn(usize) -> f64,
) -> Result<Vec<f64>, ModelError> {
    let at = |f: &str| format!("{path}.{f}");
    match (&e.crank_angles_deg, &e.firing_order) {
        (Some(_), Some(_)) => Err(ModelError::new(
            at("firing_order"),
            "give either `crank_angles_deg` or `firing_order`, not both",
        )),
        (Some(a), None) => {
            if a.len() != n {
                return Err(ModelError::new(
                    at("crank_angles_deg"),
                    format!("needs one angle per cylinder ({n}), got {}", a.len()),
                ));
            }
            for (i, &x) in a.iter().enumerate() {
                finite(&format!("{}[{i}]", at("crank_angles_deg")), x)?;
            }
            Ok(a.clone())
        }
        (None, Some(order)) => {
            let p = at("firing_order");
            if order.len() != n {
                return Err(ModelError::new(
                    p,
                    format!(
                        "needs every cylinder once ({n}), got {} entries",
                        order.len()
                    ),
                ));
            }
            let mut slot = vec![usize::MAX; n];
            for (k, &c) in order.iter().enumerate() {
                let ok = c.fract() == 0.0 && c >= 1.0 && c <= n as f64;
                if !ok || slot[c as usize - 1] != usize::MAX {
                    return Err(ModelError::new(
                        format!("{p}[{k}]"),
                        format!("must name each cylinder 1 to {n} once, got {c}"),
                    ));
                }
                slot[c as usize - 1] = k;
            }
            Ok((0..n)
                .map(|i| axis_deg(i) - 720.0 * slot[i] as f64 / n as f64)
                .collect())
        }
        (None, None) if n == 1 => Ok(vec![0.0]),
        (None, None) => Err(ModelError::new(
            path,
            "needs `crank_angles_deg` (one per cylinder) or `firing_order`",
        )),
    }
}

fn balance(
    path: &str,
    e: &EngineFile,
    crank_axis: Vector3<f64>,
) -> Result<Vec<BalanceMass>, ModelError> {
    if e.balance_masses.len() > MAX_BALANCE_MASSES {
        return Err(ModelError::new(
            format!("{path}.balance_masses"),
            format!(
                "at most {MAX_BALANCE_MASSES} balance masses, got {}",
                e.balance_masses.len()
            ),
        ));
    }
    let mut out = Vec::with_capacity(e.balance_masses.len());
    for (k, b) in e.balance_masses.iter().enumerate() {
        let at = |f: &str| format!("{path}.balance_masses[{k}].{f}");
        let speed = finite(&at("speed"), b.speed)?;
        if speed == 0.0 || speed.abs() > MAX_ENGINE_ORDER {
            return Err(ModelError::new(
                at("speed"),
                format!(
                    "a multiple of the crank speed, not zero and at most {MAX_ENGINE_ORDER} \
                     in size, got {speed}"
                ),
            ));
        }
        let position = finite(&at("position"), b.position)?;
        lever(&at("position"), crank_axis * position)?;
        out.push(BalanceMass {
            mass: non_negative(&at("mass"), b.mass)?,
            radius: non_negative(&at("radius"), b.radius)?,
            angle: finite(&at("angle_deg"), b.angle_deg)?.to_radians(),
            speed,
            position,
        });
    }
    Ok(out)
}

fn gas(path: &str, e: &EngineFile) -> Result<Vec<GasTorque>, ModelError> {
    if e.gas_torque.len() > MAX_GAS_ORDERS {
        return Err(ModelError::new(
            format!("{path}.gas_torque"),
            format!(
                "at most {MAX_GAS_ORDERS} orders, got {}",
                e.gas_torque.len()
            ),
        ));
    }
    let mut out: Vec<GasTorque> = Vec::with_capacity(e.gas_torque.len());
    for (k, g) in e.gas_torque.iter().enumerate() {
        let at = |f: &str| format!("{path}.gas_torque[{k}].{f}");
        let order = finite(&at("order"), g.order)?;
        if !(order > 0.0 && order <= MAX_ENGINE_ORDER) {
            return Err(ModelError::new(
                at("order"),
                format!("must be > 0 and at most {MAX_ENGINE_ORDER}, got {order}"),
            ));
        }
        if out.iter().any(|o| (o.order - order).abs() < ORDER_TOL) {
            return Err(ModelError::new(
                at("order"),
                format!("order {order} is given twice"),
            ));
        }
        let amplitude = match (&g.amplitude, &g.rpm) {
            (GasAmplitudeFile::Constant(a), None) => Amplitude::Constant(*a),
            (GasAmplitudeFile::Table(a), Some(rpm)) => Amplitude::Table {
                rpm: rpm.clone(),
                amplitude: a.clone(),
            },
            (GasAmplitudeFile::Constant(_), Some(_)) => {
                return Err(ModelError::new(
                    at("amplitude"),
                    "with `rpm` give one amplitude per rpm (a list)",
                ))
            }
            (GasAmplitudeFile::Table(_), None) => {
                return Err(ModelError::new(
                    at("rpm"),
                    "a list of amplitudes needs the `rpm` they belong to",
                ))
            }
        };
        amplitude
            .at(&[])
            .map_err(|e| ModelError::new(at("amplitude"), e.message))?;
        out.push(GasTorque {
            order,
            amplitude,
            phase_deg: finite(&at("phase_deg"), g.phase_deg)?,
        });
    }
    Ok(out)
}
