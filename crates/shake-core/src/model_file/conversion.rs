//! Conversion of a model file into SI units and the VCS, once, on load:
//! [`to_si_vcs`] turns a file as written (any `units`, any `frame`, inertia
//! about a reference point or as principal moments, mount axes as Euler
//! angles or a rotation matrix) into the canonical file (SI, VCS, inertia
//! about the CoG, axes as u and w) that validation and everything after it
//! sees. Formulas: the repository's docs/units-and-frames.md.
//!
//! Units and frames are applied by ONE table, [`CONVERSIONS`]: each row
//! names a field by its path, with `[]` for any index
//! (`mounts[].hydraulic.track_area`), its physical [`Dimension`] and its
//! [`Kind`] (scalar, vector, tensor, ...). Every number of the file is
//! reached by walking the file's tree, and a number that no row covers is an
//! error, so a test with any model using a new field fails until its row
//! exists. **Adding a numeric field is one row here**, for example:
//!
//! ```text
//! row("excitations[].at", D::LENGTH, K::Vector),        // a point
//! row("excitations[].force", D::NONE, K::Vector),       // a direction
//! row("excitations[].torque", D::NONE, K::Vector),      // an axis (the word `crank` is left alone)
//! row("mounts[].loss_factor", D::NONE, K::Scalar),      // per axis: each element alone
//! row("mounts[].rotational_stiffness", D::ROTATIONAL_STIFFNESS, K::Scalar),
//! row("mounts[].measured.u.frequency_hz", D::FREQUENCY, K::Scalar), // a table column
//! row("mounts[].measured.u.storage", D::STIFFNESS, K::Scalar),
//! row("links[].body_point", D::LENGTH, K::Vector),
//! ```
//!
//! Numbers read from elsewhere (a CSV table) never pass through the table.

use super::frame::Frame;
use super::orientation::{self, Convention};
use super::units::{Dimension, UnitsFile};
use super::{AxesFile, ModelFile, Products, MISSING_FIELD};
use crate::error::ModelError;
use crate::note::Note;
use crate::rules::{finite, positive, unit, AXES_NOTE_TOL, AXES_ORTHOGONALITY_TOL};
use nalgebra::{Matrix2, Matrix3, Vector3};
use serde_yaml::{Number, Value};
use std::collections::HashMap;

/// How a field changes with the frame (every kind is also scaled by its dimension).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// A number, or a sequence of numbers each converted alone (the three
    /// rates of a mount along its own axes, a column of a table): frame-free.
    Scalar,
    /// Three components of a point or direction: `S v`.
    Vector,
    /// The (x, y) components of a point: the upper 2x2 block of `S`.
    PlanarVector,
    /// A sequence of [`Kind::Vector`]s (principal axes).
    Vectors,
    /// A rotation matrix, row by row, from local axes to the file's: `S R`.
    Rotation,
    /// A mapping holding a symmetric tensor's `ixx iyy izz ixy iyz izx`, products
    /// as integrals (`ixy = integral(x y dm)`): `S I S^T`. Its other keys have rows of their own.
    Tensor,
    /// Angles of an orientation: not scaled; the frame is applied to the
    /// rotation they describe when it is resolved (below).
    Orientation,
}

/// One row of [`CONVERSIONS`].
#[derive(Debug, Clone, Copy)]
pub struct Conversion {
    /// Field path, `[]` for any index.
    pub field: &'static str,
    /// Physical dimension.
    pub dimension: Dimension,
    /// How the frame acts on it.
    pub kind: Kind,
}

const fn row(field: &'static str, dimension: Dimension, kind: Kind) -> Conversion {
    Conversion {
        field,
        dimension,
        kind,
    }
}

use Dimension as D;
use Kind as K;

/// The table: every numeric field of the model file, its dimension and kind.
pub const CONVERSIONS: &[Conversion] = &[
    row("body.mass", D::MASS, K::Scalar),
    row("body.cog", D::LENGTH, K::Vector),
    // Moments about the body's own x and y axes: a frame only flips axes.
    row("body.roll_inertia", D::INERTIA, K::Scalar),
    row("body.pitch_inertia", D::INERTIA, K::Scalar),
    row("powertrain.mass", D::MASS, K::Scalar),
    row("powertrain.cog", D::LENGTH, K::Vector),
    row("powertrain.inertia", D::INERTIA, K::Tensor),
    row("powertrain.inertia.about", D::LENGTH, K::Vector),
    row(
        "powertrain.inertia.principal_moments",
        D::INERTIA,
        K::Scalar,
    ),
    row("powertrain.inertia.principal_axes", D::NONE, K::Vectors),
    row("powertrain.crank_axis", D::NONE, K::Vector),
    row("mounts[].position", D::LENGTH, K::Vector),
    row("mounts[].axes.u", D::NONE, K::Vector),
    row("mounts[].axes.w", D::NONE, K::Vector),
    row("mounts[].axes.matrix", D::NONE, K::Rotation),
    row("mounts[].axes.euler.angles_deg", D::NONE, K::Orientation),
    row("mounts[].stiffness", D::STIFFNESS, K::Scalar),
    row("mounts[].damping", D::DAMPING, K::Scalar),
    row("mounts[].hydraulic.piston_area", D::AREA, K::Scalar),
    row("mounts[].hydraulic.track_area", D::AREA, K::Scalar),
    row("mounts[].hydraulic.track_mass", D::MASS, K::Scalar),
    row("mounts[].hydraulic.track_damping", D::DAMPING, K::Scalar),
    row(
        "mounts[].hydraulic.upper_compliance",
        D::COMPLIANCE,
        K::Scalar,
    ),
    row(
        "mounts[].hydraulic.lower_compliance",
        D::COMPLIANCE,
        K::Scalar,
    ),
    row("wheels[].position", D::LENGTH, K::PlanarVector),
    row("wheels[].unsprung_mass", D::MASS, K::Scalar),
    row("wheels[].suspension.stiffness", D::STIFFNESS, K::Scalar),
    row("wheels[].suspension.damping", D::DAMPING, K::Scalar),
    row("wheels[].tire.stiffness", D::STIFFNESS, K::Scalar),
    row("wheels[].tire.damping", D::DAMPING, K::Scalar),
    row("seat_tracks[].position", D::LENGTH, K::PlanarVector),
    row("mounts[].loss_factor", D::NONE, K::Scalar),
    row(
        "mounts[].rotational_stiffness",
        D::ROTATIONAL_STIFFNESS,
        K::Scalar,
    ),
    row(
        "mounts[].rotational_damping",
        D::ROTATIONAL_DAMPING,
        K::Scalar,
    ),
    row("mounts[].rotational_loss_factor", D::NONE, K::Scalar),
    row("mounts[].data_range_hz", D::FREQUENCY, K::Scalar),
    // Measured tables (inline; a CSV file's numbers are SI and never pass here).
    row("mounts[].measured.u.frequency_hz", D::FREQUENCY, K::Scalar),
    row("mounts[].measured.u.storage", D::STIFFNESS, K::Scalar),
    row("mounts[].measured.u.loss_angle_deg", D::NONE, K::Scalar),
    row("mounts[].measured.u.real", D::STIFFNESS, K::Scalar),
    row("mounts[].measured.u.imag", D::STIFFNESS, K::Scalar),
    row("mounts[].measured.v.frequency_hz", D::FREQUENCY, K::Scalar),
    row("mounts[].measured.v.storage", D::STIFFNESS, K::Scalar),
    row("mounts[].measured.v.loss_angle_deg", D::NONE, K::Scalar),
    row("mounts[].measured.v.real", D::STIFFNESS, K::Scalar),
    row("mounts[].measured.v.imag", D::STIFFNESS, K::Scalar),
    row("mounts[].measured.w.frequency_hz", D::FREQUENCY, K::Scalar),
    row("mounts[].measured.w.storage", D::STIFFNESS, K::Scalar),
    row("mounts[].measured.w.loss_angle_deg", D::NONE, K::Scalar),
    row("mounts[].measured.w.real", D::STIFFNESS, K::Scalar),
    row("mounts[].measured.w.imag", D::STIFFNESS, K::Scalar),
    row(
        "mounts[].hydraulic_table.frequency_hz",
        D::FREQUENCY,
        K::Scalar,
    ),
    row("mounts[].hydraulic_table.storage", D::STIFFNESS, K::Scalar),
    row(
        "mounts[].hydraulic_table.loss_angle_deg",
        D::NONE,
        K::Scalar,
    ),
    row("mounts[].hydraulic_table.real", D::STIFFNESS, K::Scalar),
    row("mounts[].hydraulic_table.imag", D::STIFFNESS, K::Scalar),
    row("links[].table.frequency_hz", D::FREQUENCY, K::Scalar),
    row("links[].table.storage", D::STIFFNESS, K::Scalar),
    row("links[].table.loss_angle_deg", D::NONE, K::Scalar),
    row("links[].table.real", D::STIFFNESS, K::Scalar),
    row("links[].table.imag", D::STIFFNESS, K::Scalar),
    row("links[].powertrain_point", D::LENGTH, K::Vector),
    row("links[].body_point", D::LENGTH, K::Vector),
    row("links[].stiffness", D::STIFFNESS, K::Scalar),
    row("links[].damping", D::DAMPING, K::Scalar),
    row("links[].loss_factor", D::NONE, K::Scalar),
    // Excitations: a point, and directions (only the direction counts; the
    // word `crank` is not a number and is left alone).
    row("excitations[].at", D::LENGTH, K::Vector),
    row("excitations[].force", D::NONE, K::Vector),
    row("excitations[].torque", D::NONE, K::Vector),
    // An engine's crank train (counts and angles are pure numbers).
    row("excitations[].engine.cylinders", D::NONE, K::Scalar),
    row("excitations[].engine.bank_angle_deg", D::NONE, K::Scalar),
    row("excitations[].engine.crank_angles_deg", D::NONE, K::Scalar),
    row("excitations[].engine.firing_order", D::NONE, K::Scalar),
    row("excitations[].engine.stroke", D::LENGTH, K::Scalar),
    row("excitations[].engine.crank_radius", D::LENGTH, K::Scalar),
    row("excitations[].engine.con_rod_length", D::LENGTH, K::Scalar),
    row(
        "excitations[].engine.reciprocating_mass",
        D::MASS,
        K::Scalar,
    ),
    row("excitations[].engine.rotating_mass", D::MASS, K::Scalar),
    row(
        "excitations[].engine.cylinder_spacing",
        D::LENGTH,
        K::Scalar,
    ),
    row("excitations[].engine.cylinder_axis", D::NONE, K::Vector),
    row("excitations[].engine.at", D::LENGTH, K::Vector),
    row(
        "excitations[].engine.balance_masses[].mass",
        D::MASS,
        K::Scalar,
    ),
    row(
        "excitations[].engine.balance_masses[].radius",
        D::LENGTH,
        K::Scalar,
    ),
    row(
        "excitations[].engine.balance_masses[].angle_deg",
        D::NONE,
        K::Scalar,
    ),
    row(
        "excitations[].engine.balance_masses[].speed",
        D::NONE,
        K::Scalar,
    ),
    row(
        "excitations[].engine.balance_masses[].position",
        D::LENGTH,
        K::Scalar,
    ),
    row(
        "excitations[].engine.gas_torque[].order",
        D::NONE,
        K::Scalar,
    ),
    row(
        "excitations[].engine.gas_torque[].amplitude",
        D::TORQUE,
        K::Scalar,
    ),
    row("excitations[].engine.gas_torque[].rpm", D::NONE, K::Scalar),
    row(
        "excitations[].engine.gas_torque[].phase_deg",
        D::NONE,
        K::Scalar,
    ),
    // Static load cases.
    row("mounts[].static_curve.u.deflection", D::LENGTH, K::Scalar),
    row("mounts[].static_curve.u.force", D::FORCE, K::Scalar),
    row("mounts[].static_curve.u.stops", D::LENGTH, K::Scalar),
    row("mounts[].static_curve.u.dynamic_ratio", D::NONE, K::Scalar),
    row(
        "mounts[].static_curve.u.dynamic_rate.preload",
        D::FORCE,
        K::Scalar,
    ),
    row(
        "mounts[].static_curve.u.dynamic_rate.rate",
        D::STIFFNESS,
        K::Scalar,
    ),
    row("mounts[].static_curve.v.deflection", D::LENGTH, K::Scalar),
    row("mounts[].static_curve.v.force", D::FORCE, K::Scalar),
    row("mounts[].static_curve.v.stops", D::LENGTH, K::Scalar),
    row("mounts[].static_curve.v.dynamic_ratio", D::NONE, K::Scalar),
    row(
        "mounts[].static_curve.v.dynamic_rate.preload",
        D::FORCE,
        K::Scalar,
    ),
    row(
        "mounts[].static_curve.v.dynamic_rate.rate",
        D::STIFFNESS,
        K::Scalar,
    ),
    row("mounts[].static_curve.w.deflection", D::LENGTH, K::Scalar),
    row("mounts[].static_curve.w.force", D::FORCE, K::Scalar),
    row("mounts[].static_curve.w.stops", D::LENGTH, K::Scalar),
    row("mounts[].static_curve.w.dynamic_ratio", D::NONE, K::Scalar),
    row(
        "mounts[].static_curve.w.dynamic_rate.preload",
        D::FORCE,
        K::Scalar,
    ),
    row(
        "mounts[].static_curve.w.dynamic_rate.rate",
        D::STIFFNESS,
        K::Scalar,
    ),
    row("load_cases[].acceleration", D::ACCELERATION, K::Vector),
    row("load_cases[].torque", D::TORQUE, K::Scalar),
    row("load_cases[].forces[].at", D::LENGTH, K::Vector),
    row("load_cases[].forces[].force", D::FORCE, K::Vector),
];

/// The components of a [`Kind::Tensor`] mapping.
const TENSOR_KEYS: [&str; 6] = ["ixx", "iyy", "izz", "ixy", "iyz", "izx"];

/// A file in SI and the VCS, what was noted on the way, and how its
/// converted values were written.
#[derive(Debug, Clone)]
pub struct Converted {
    /// The canonical file: SI, VCS, inertia about the CoG, axes as u and w.
    pub file: ModelFile,
    /// Notes (e.g. axes re-orthogonalised), with field paths.
    pub notes: Vec<Note>,
    /// How the converted values were written.
    pub written: Written,
    /// The file's stiffness unit when it was not N/m (`N/mm`, ...): a table
    /// CSV must then state its unit in its header.
    pub stiffness_unit: Option<String>,
}

/// Field path -> the value as written, with its unit and frame, for each
/// value conversion changed.
#[derive(Debug, Clone, Default)]
pub struct Written(HashMap<String, String>);

impl Written {
    /// `e` (an error found in the converted file) with the value as written
    /// in the file, when conversion changed it.
    pub fn explain(&self, mut e: ModelError) -> ModelError {
        if let Some(w) = self.0.get(&e.path) {
            e.message = format!("{}; as written: {w}", e.message);
        }
        e
    }
}

/// The field path `path` with every index replaced by `[]`.
pub fn pattern(path: &str) -> String {
    let mut out = String::with_capacity(path.len());
    let mut in_index = false;
    for c in path.chars() {
        match c {
            '[' => {
                in_index = true;
                out.push_str("[]");
            }
            ']' => in_index = false,
            _ if in_index => {}
            _ => out.push(c),
        }
    }
    out
}

/// The row for `path`, if any.
pub fn conversion(path: &str) -> Option<&'static Conversion> {
    let p = pattern(path);
    CONVERSIONS.iter().find(|r| r.field == p)
}

struct Walk {
    units: UnitsFile,
    frame: Frame,
    s: Matrix3<f64>,
    identity: bool,
    written: Written,
}

fn join(parent: &str, key: &str) -> String {
    if parent.is_empty() {
        key.to_string()
    } else {
        format!("{parent}.{key}")
    }
}

fn num(x: f64) -> Value {
    Value::Number(Number::from(x))
}

impl Walk {
    /// One number of dimension `d` at `path`, in SI; `framed` when the frame acts on it.
    fn leaf(
        &mut self,
        path: &str,
        d: Dimension,
        v: &Value,
        framed: bool,
    ) -> Result<f64, ModelError> {
        let x = v
            .as_f64()
            .ok_or_else(|| ModelError::new(path, "expected a number"))?;
        if self.identity {
            return Ok(x);
        }
        finite(path, x)?;
        let scaled = self.units.decade(d) != 0;
        if scaled || (framed && self.frame != Frame::Vcs) {
            let unit = self.units.symbol(d);
            let mut w = if unit.is_empty() {
                format!("{x}")
            } else {
                format!("{x} {unit}")
            };
            if framed && self.frame != Frame::Vcs {
                w.push_str(&format!(" ({})", self.frame.describe()));
            }
            self.written.0.insert(path.to_string(), w);
        }
        Ok(self.units.to_si(d, x))
    }

    fn numbers(
        &mut self,
        path: &str,
        d: Dimension,
        v: &Value,
        framed: bool,
    ) -> Result<Vec<f64>, ModelError> {
        match v {
            Value::Sequence(s) => s
                .iter()
                .enumerate()
                .map(|(i, x)| self.leaf(&format!("{path}[{i}]"), d, x, framed))
                .collect(),
            _ => Err(ModelError::new(path, "expected a sequence of numbers")),
        }
    }

    fn visit(&mut self, path: &str, v: &mut Value) -> Result<(), ModelError> {
        if let Some(row) = conversion(path) {
            return self.apply(row, path, v);
        }
        match v {
            Value::Mapping(m) => {
                for (k, item) in m.iter_mut() {
                    let key = k.as_str().unwrap_or("?");
                    self.visit(&join(path, key), item)?;
                }
                Ok(())
            }
            Value::Sequence(s) => {
                for (i, item) in s.iter_mut().enumerate() {
                    self.visit(&format!("{path}[{i}]"), item)?;
                }
                Ok(())
            }
            Value::Number(_) => Err(ModelError::new(
                path,
                format!(
                    "internal error: no unit and frame conversion for the numeric field `{}` \
                     (a row in model_file/conversion.rs CONVERSIONS)",
                    pattern(path)
                ),
            )),
            _ => Ok(()),
        }
    }

    fn apply(&mut self, row: &Conversion, path: &str, v: &mut Value) -> Result<(), ModelError> {
        let d = row.dimension;
        // A field that may also be a word (an untagged choice such as
        // `torque: crank`) has nothing to convert then.
        let sequence = matches!(v, Value::Sequence(_));
        if !sequence && !matches!(row.kind, K::Scalar | K::Tensor) {
            return Ok(());
        }
        match row.kind {
            K::Scalar => match v {
                Value::Sequence(s) => {
                    for (i, item) in s.iter_mut().enumerate() {
                        self.apply(row, &format!("{path}[{i}]"), item)?;
                    }
                }
                Value::Number(_) => *v = num(self.leaf(path, d, v, false)?),
                _ => {}
            },
            K::Orientation => {
                self.numbers(path, D::NONE, v, false)?;
            }
            K::Vector | K::PlanarVector => {
                let x = self.numbers(path, d, v, true)?;
                *v = Value::Sequence(self.rotate(&x).into_iter().map(num).collect());
            }
            K::Vectors | K::Rotation => {
                let Value::Sequence(rows) = v else {
                    return Ok(());
                };
                let mut m: Vec<Vec<f64>> = Vec::new();
                for (i, r) in rows.iter().enumerate() {
                    m.push(self.numbers(&format!("{path}[{i}]"), d, r, true)?);
                }
                let out: Vec<Vec<f64>> = if row.kind == K::Vectors {
                    m.iter().map(|x| self.rotate(x)).collect()
                } else if m.len() == 3 && m.iter().all(|r| r.len() == 3) {
                    let r = Matrix3::from_fn(|i, j| m[i][j]);
                    let sr = if self.identity { r } else { self.s * r };
                    (0..3)
                        .map(|i| (0..3).map(|j| sr[(i, j)]).collect())
                        .collect()
                } else {
                    m
                };
                *v = Value::Sequence(
                    out.into_iter()
                        .map(|r| Value::Sequence(r.into_iter().map(num).collect()))
                        .collect(),
                );
            }
            K::Tensor => {
                let Value::Mapping(map) = v else {
                    return Ok(());
                };
                let mut c = [0.0; 6];
                for (slot, key) in c.iter_mut().zip(TENSOR_KEYS) {
                    if let Some(x) = map.get(key) {
                        *slot = self.leaf(&join(path, key), d, x, true)?;
                    }
                }
                let [xx, yy, zz, xy, yz, zx] = c;
                #[rustfmt::skip]
                let t = Matrix3::new(
                    xx, -xy, -zx,
                    -xy, yy, -yz,
                    -zx, -yz, zz,
                );
                let t = if self.identity {
                    t
                } else {
                    self.s * t * self.s.transpose()
                };
                let out = [
                    t[(0, 0)],
                    t[(1, 1)],
                    t[(2, 2)],
                    -t[(0, 1)],
                    -t[(1, 2)],
                    -t[(0, 2)],
                ];
                for (x, key) in out.into_iter().zip(TENSOR_KEYS) {
                    if let Some(slot) = map.get_mut(key) {
                        *slot = num(x);
                    }
                }
                for (k, item) in map.iter_mut() {
                    let key = k.as_str().unwrap_or("?");
                    if !TENSOR_KEYS.contains(&key) {
                        self.visit(&join(path, key), item)?;
                    }
                }
            }
        }
        Ok(())
    }

    /// `S x` for 3 components, the (x, y) block for 2; other lengths as they are
    /// (the typed file has rejected them already).
    fn rotate(&self, x: &[f64]) -> Vec<f64> {
        if self.identity || self.frame == Frame::Vcs {
            return x.to_vec();
        }
        match x.len() {
            3 => (self.s * Vector3::new(x[0], x[1], x[2]))
                .iter()
                .copied()
                .collect(),
            2 => {
                let s2: Matrix2<f64> = self.s.fixed_view::<2, 2>(0, 0).into_owned();
                (s2 * nalgebra::Vector2::new(x[0], x[1]))
                    .iter()
                    .copied()
                    .collect()
            }
            _ => x.to_vec(),
        }
    }
}

/// The canonical file of `file`: see the module docs.
pub fn to_si_vcs(mut file: ModelFile) -> Result<Converted, ModelError> {
    let units = file.units.take().unwrap_or_default();
    let stiffness_unit =
        (units.decade(Dimension::STIFFNESS) != 0).then(|| units.symbol(Dimension::STIFFNESS));
    let frame = file.frame.take().unwrap_or_default();
    let s = frame.to_vcs();
    // Products as integrals from here on.
    let inertia = &mut file.powertrain.inertia;
    if inertia.products.take() == Some(Products::Tensor) {
        inertia.ixy = -inertia.ixy;
        inertia.iyz = -inertia.iyz;
        inertia.izx = -inertia.izx;
    }
    let mut walk = Walk {
        units,
        frame,
        s,
        identity: units.is_si() && frame == Frame::Vcs,
        written: Written::default(),
    };
    let mut value = serde_yaml::to_value(&file).expect("a model file always serialises");
    walk.visit("", &mut value)?;
    let mut file: ModelFile = serde_yaml::from_value(value).map_err(|e| {
        ModelError::new(
            "",
            format!("internal error: converted file does not read back: {e}"),
        )
    })?;
    let mut notes = Vec::new();
    inertia_about_cog(&mut file, &mut notes, &mut walk.written)?;
    for k in 0..file.mounts.len() {
        mount_axes(&mut file, k, s)?;
    }
    Ok(Converted {
        file,
        notes,
        written: walk.written,
        stiffness_unit,
    })
}

/// Principal moments and axes into `ixx .. izx`, then moved to the CoG.
fn inertia_about_cog(
    file: &mut ModelFile,
    notes: &mut Vec<Note>,
    written: &mut Written,
) -> Result<(), ModelError> {
    let cog = file.powertrain.cog;
    let mass = file.powertrain.mass;
    let i = &mut file.powertrain.inertia;
    let at = |f: &str| format!("powertrain.inertia.{f}");
    match (i.principal_moments.take(), i.principal_axes.take()) {
        (Some(moments), Some(axes)) => {
            if i.ixx.is_some()
                || i.iyy.is_some()
                || i.izz.is_some()
                || [i.ixy, i.iyz, i.izx] != [0.0; 3]
            {
                return Err(ModelError::new(
                    at("principal_moments"),
                    "give either ixx, iyy, izz (and products) or principal_moments with \
                     principal_axes, not both",
                ));
            }
            let mut e = [Vector3::zeros(); 3];
            for k in 0..3 {
                positive(&at(&format!("principal_moments[{k}]")), moments[k])?;
                e[k] = unit(&at(&format!("principal_axes[{k}]")), axes[k])?;
            }
            let m = Matrix3::from_columns(&e);
            let err = orientation::orthonormality_error(&m);
            if err > AXES_ORTHOGONALITY_TOL {
                return Err(ModelError::new(
                    at("principal_axes"),
                    format!(
                        "principal axes must be orthogonal, largest |e_i . e_j| = {err:.3e} \
                         after normalising (at most {AXES_ORTHOGONALITY_TOL:e})"
                    ),
                ));
            }
            // Gram-Schmidt: e1 kept, e2 made orthogonal to it, e3 from both
            // (the sign of a principal axis does not matter).
            let (e2, _) = orientation::orthogonalise(e[1], e[0]);
            let e3 = e[0].cross(&e2);
            let e3 = if e3.dot(&e[2]) < 0.0 { -e3 } else { e3 };
            if err > AXES_NOTE_TOL {
                notes.push(Note::new(
                    at("principal_axes"),
                    format!(
                        "principal axes re-orthogonalised: largest |e_i . e_j| was {err:.2e} \
                         (within {AXES_ORTHOGONALITY_TOL:e})"
                    ),
                ));
            }
            let t = [e[0], e2, e3]
                .iter()
                .zip(moments)
                .fold(Matrix3::zeros(), |t, (e, l)| t + e * e.transpose() * l);
            set_tensor(i, &t);
        }
        (Some(_), None) => return Err(ModelError::new(at("principal_axes"), MISSING_FIELD)),
        (None, Some(_)) => return Err(ModelError::new(at("principal_moments"), MISSING_FIELD)),
        (None, None) => {
            for (f, v) in [("ixx", i.ixx), ("iyy", i.iyy), ("izz", i.izz)] {
                if v.is_none() {
                    return Err(ModelError::new(at(f), MISSING_FIELD));
                }
            }
        }
    }
    if let Some(p) = i.about.take() {
        for (k, x) in p.iter().enumerate() {
            finite(&at(&format!("about[{k}]")), *x)?;
        }
        for (k, x) in cog.iter().enumerate() {
            finite(&format!("powertrain.cog[{k}]"), *x)?;
        }
        positive("powertrain.mass", mass)?;
        // I_ref = I_cog + m (|d|^2 E - d d^T), d = cog - ref.
        let d = Vector3::from(cog) - Vector3::from(p);
        let shift = (Matrix3::identity() * d.norm_squared() - d * d.transpose()) * mass;
        let t = tensor(i) - shift;
        set_tensor(i, &t);
        written.0.insert(
            "powertrain.inertia".into(),
            format!(
                "given about [{}, {}, {}] m (VCS) and moved to the CoG by the parallel-axis theorem",
                p[0], p[1], p[2]
            ),
        );
    }
    Ok(())
}

fn tensor(i: &super::InertiaFile) -> Matrix3<f64> {
    let (xx, yy, zz) = (
        i.ixx.unwrap_or(0.0),
        i.iyy.unwrap_or(0.0),
        i.izz.unwrap_or(0.0),
    );
    #[rustfmt::skip]
    let t = Matrix3::new(
        xx, -i.ixy, -i.izx,
        -i.ixy, yy, -i.iyz,
        -i.izx, -i.iyz, zz,
    );
    t
}

fn set_tensor(i: &mut super::InertiaFile, t: &Matrix3<f64>) {
    i.ixx = Some(t[(0, 0)]);
    i.iyy = Some(t[(1, 1)]);
    i.izz = Some(t[(2, 2)]);
    i.ixy = -t[(0, 1)];
    i.iyz = -t[(1, 2)];
    i.izx = -t[(0, 2)];
}

/// The message for axes given half as u and w.
pub const AXES_PAIR: &str = "required field is missing: give both u and w, or leave out \
                             axes for the default u = +X, w = +Z";

/// Mount `k`'s axes as u and w in the VCS (Euler angles and matrices resolved;
/// u and w were turned into the VCS by the table already).
fn mount_axes(file: &mut ModelFile, k: usize, s: Matrix3<f64>) -> Result<(), ModelError> {
    let at = |f: &str| format!("mounts[{k}].axes{f}");
    let Some(a) = file.mounts[k].axes.take() else {
        return Ok(());
    };
    let forms = usize::from(a.u.is_some() || a.w.is_some())
        + usize::from(a.euler.is_some())
        + usize::from(a.matrix.is_some());
    if forms != 1 {
        return Err(ModelError::new(
            at(""),
            "give exactly one of: u and w, euler, matrix (or leave out axes for the default \
             u = +X, w = +Z)",
        ));
    }
    let (u, w) = if let Some(e) = &a.euler {
        for (i, x) in e.angles_deg.iter().enumerate() {
            finite(&at(&format!(".euler.angles_deg[{i}]")), *x)?;
        }
        let r = orientation::euler(
            &e.sequence,
            e.angles_deg,
            e.convention.unwrap_or(Convention::Intrinsic),
        )
        .ok_or_else(|| {
            ModelError::new(
                at(".euler.sequence"),
                format!(
                    "unknown Euler sequence `{}`; known: {}",
                    crate::error::one_line(&e.sequence),
                    orientation::SEQUENCES.join(", ")
                ),
            )
        })?;
        let r = s * r;
        (r.column(0).into_owned(), r.column(2).into_owned())
    } else if let Some(m) = a.matrix {
        for (i, row) in m.iter().enumerate() {
            for (j, x) in row.iter().enumerate() {
                finite(&at(&format!(".matrix[{i}][{j}]")), *x)?;
            }
        }
        let r = Matrix3::from_fn(|i, j| m[i][j]);
        let err = orientation::orthonormality_error(&r);
        if err > AXES_ORTHOGONALITY_TOL {
            return Err(ModelError::new(
                at(".matrix"),
                format!(
                    "not a rotation: its columns u, v, w must be orthonormal, largest \
                     |R^T R - I| = {err:.3e} (at most {AXES_ORTHOGONALITY_TOL:e})"
                ),
            ));
        }
        let det = r.determinant();
        if det < 0.0 {
            return Err(ModelError::new(
                at(".matrix"),
                format!("a reflection, not a rotation (determinant {det:.4}): v must be w x u"),
            ));
        }
        (r.column(0).into_owned(), r.column(2).into_owned())
    } else {
        match (a.u, a.w) {
            (Some(u), Some(w)) => (Vector3::from(u), Vector3::from(w)),
            (None, _) => return Err(ModelError::new(at(".u"), AXES_PAIR)),
            (_, None) => return Err(ModelError::new(at(".w"), AXES_PAIR)),
        }
    };
    file.mounts[k].axes = Some(AxesFile {
        u: Some(u.into()),
        w: Some(w.into()),
        euler: None,
        matrix: None,
    });
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn patterns_and_words_in_vector_fields() {
        assert_eq!(
            pattern("mounts[12].axes.euler.angles_deg[0]"),
            "mounts[].axes.euler.angles_deg[]"
        );
        assert_eq!(
            conversion("mounts[3].position").map(|r| r.kind),
            Some(Kind::Vector)
        );
        assert!(conversion("mounts[3].name").is_none());
        let mut walk = Walk {
            units: UnitsFile::default(),
            frame: Frame::Iso8855,
            s: Frame::Iso8855.to_vcs(),
            identity: false,
            written: Written::default(),
        };
        // A word where a vector may stand is left alone; a vector is turned.
        let mut word = Value::String("crank".into());
        walk.apply(&row("x", D::NONE, K::Vector), "x", &mut word)
            .unwrap();
        assert_eq!(word, Value::String("crank".into()));
        let mut v: Value = serde_yaml::from_str("[1.0, 2.0, 3.0]").unwrap();
        walk.apply(&row("x", D::LENGTH, K::Vector), "x", &mut v)
            .unwrap();
        assert_eq!(
            v,
            serde_yaml::from_str::<Value>("[-1.0, -2.0, 3.0]").unwrap()
        );
        // A number without a row is an error naming its pattern.
        let mut n: Value = serde_yaml::from_str("{mounts: [{new_field: 1.0}]}").unwrap();
        let e = walk.visit("", &mut n).unwrap_err();
        assert_eq!(e.path, "mounts[0].new_field");
        assert!(e.message.contains("`mounts[].new_field`"), "{e}");
    }
}
