//! The model file: a serde mirror of the YAML described in
//! the repository's `docs/model-file.md` and nothing else. Reading is bounded (file size,
//! nesting depth); unknown and duplicate fields are rejected here; physical
//! validity is checked when a [`ModelFile`] is turned into a [`crate::Model`]
//! (see [`crate::model`]), and every failure names the field path and, for
//! text, the line.

pub mod conversion;
pub(crate) mod emit;
mod engine;
mod excitation;
mod frame;
mod link;
mod load_case;
mod locate;
mod nesting;
mod number;
pub mod orientation;
mod read;
mod static_curve;
mod table;
mod units;

pub use conversion::{Converted, CONVERSIONS};
pub use engine::{BalanceMassFile, EngineFile, EngineLayout, GasAmplitudeFile, GasTorqueFile};
pub use excitation::{ExcitationFile, TorqueAxisFile, CRANK};
pub use frame::Frame;
pub use link::LinkFile;
pub use load_case::{LoadCaseFile, PointForceFile};
pub use locate::Locations;
pub use nesting::MAX_NESTING_DEPTH;
pub use read::{model_text_from_bytes, read_model_text, MAX_MODEL_FILE_BYTES};
pub use static_curve::{
    curve_columns, CurveColumns, DynamicRateFile, StaticCurveFile, StaticCurvesFile,
    CURVE_CSV_HEADERS,
};
pub use table::{
    columns as table_columns, csv_headers_described, CsvContext, CsvHeader, ExtrapolateFile,
    MeasuredAxesFile, TableColumns, TableFile, TableForm, BARE_REAL_IMAG_HEADER, CSV_HEADERS,
    CSV_HEADER_TEXTS, MAX_TABLE_FILE_BYTES, MAX_TABLE_POINTS, REAL_IMAG_HEADER,
    STORAGE_LOSS_HEADER,
};
pub use units::{Dimension, ForceUnit, LengthUnit, MassUnit, UnitsFile};

use crate::error::{one_line, ModelError};
use indexmap::IndexMap;
use serde::{Deserialize, Serialize};

/// The message of a required field that is absent.
pub(crate) const MISSING_FIELD: &str = "required field is missing";

/// The whole model file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelFile {
    /// Model name.
    pub name: String,
    /// Free text.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
    /// Units the file's numbers are written in; default SI (see `units.rs`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub units: Option<UnitsFile>,
    /// Axes the file's positions, directions and tensors are written in;
    /// default the VCS (see `frame.rs`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub frame: Option<Frame>,
    /// The sprung body (3 DOF); absent in a powertrain-only model, whose
    /// mounts attach to rigid ground.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub body: Option<BodyFile>,
    /// The powertrain (6 DOF).
    pub powertrain: PowertrainFile,
    /// Powertrain mounts, rubber or hydraulic; one or more.
    pub mounts: Vec<MountFile>,
    /// Wheels: unsprung mass, suspension and tire; road inputs follow this
    /// order. None (and omitted) in a powertrain-only model.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub wheels: Vec<WheelFile>,
    /// Body points whose vertical acceleration is reported.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub seat_tracks: Vec<SeatTrackFile>,
    /// Engine excitations on the powertrain, inputs after the wheels
    /// (the repository's docs/excitation.md); none: road inputs only.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub excitations: Vec<ExcitationFile>,
    /// Two-point links (torque struts) between the powertrain and the body.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub links: Vec<LinkFile>,
    /// Named static load cases (the repository's docs/statics.md).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub load_cases: Vec<LoadCaseFile>,
}

/// `s` as a YAML key or string value that reads back as this string
/// (plain where nothing else could read it, else quoted), for model-file
/// lines printed for users.
pub fn yaml_key(s: &str) -> String {
    emit::string(s)
}

/// `body`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BodyFile {
    /// kg, sprung mass without the powertrain.
    #[serde(deserialize_with = "number::number")]
    pub mass: f64,
    /// m, VCS.
    #[serde(deserialize_with = "number::array")]
    pub cog: [f64; 3],
    /// J_x, kg m^2, about the body CoG.
    #[serde(deserialize_with = "number::number")]
    pub roll_inertia: f64,
    /// J_y, kg m^2, about the body CoG.
    #[serde(deserialize_with = "number::number")]
    pub pitch_inertia: f64,
    /// The body as measured or from FE, known by its FRFs: a universal
    /// file (dataset 58) or a long CSV table, relative to the model file
    /// (the repository's docs/substructuring.md). Every frequency response
    /// (run, idle, compare, ride, paths, studies) couples the powertrain on
    /// its mounts to it; the rigid body above stays for the statics and the
    /// whole vehicle's modes.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub frf: Option<String>,
    /// The FRF file's point (node number or name) of each mount's and
    /// link's body-side end, by the mount's or link's name.
    #[serde(default, skip_serializing_if = "IndexMap::is_empty")]
    pub interface: IndexMap<String, PointName>,
    /// Receivers (vertical, z) in the FRF file: name and point.
    #[serde(default, skip_serializing_if = "IndexMap::is_empty")]
    pub receivers: IndexMap<String, PointName>,
    /// Microphones in the FRF file (sound pressure, Pa per N): name and
    /// point (`pressure:mic.<name>`).
    #[serde(default, skip_serializing_if = "IndexMap::is_empty")]
    pub microphones: IndexMap<String, PointName>,
    /// The FRF file's road input (vertical) under each wheel, by the
    /// wheel's name; none: the body's response to the engine only.
    #[serde(default, skip_serializing_if = "IndexMap::is_empty")]
    pub road: IndexMap<String, PointName>,
    /// Whether an FRF given one way stands for both (Maxwell-Betti
    /// reciprocity: then both ways, where given, must agree).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub reciprocal: bool,
}

/// A point of an FRF file: a node number or a name, as text.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
#[serde(transparent)]
pub struct PointName(pub String);

impl<'de> Deserialize<'de> for PointName {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Visitor;
        impl serde::de::Visitor<'_> for Visitor {
            type Value = PointName;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a point of the FRF file: a node number or a name")
            }
            fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<PointName, E> {
                Ok(PointName(v.to_string()))
            }
            fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<PointName, E> {
                Ok(PointName(v.to_string()))
            }
            fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<PointName, E> {
                if v.trim().is_empty() {
                    return Err(E::custom("a point name must not be empty"));
                }
                Ok(PointName(v.to_string()))
            }
        }
        d.deserialize_any(Visitor)
    }
}

/// `powertrain`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PowertrainFile {
    /// kg.
    #[serde(deserialize_with = "number::number")]
    pub mass: f64,
    /// m, VCS.
    #[serde(deserialize_with = "number::array")]
    pub cog: [f64; 3],
    /// kg m^2, about the CoG.
    pub inertia: InertiaFile,
    /// VCS direction of the crankshaft; default +Y (transverse engine).
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "number::optional_array"
    )]
    pub crank_axis: Option<[f64; 3]>,
}

/// `powertrain.inertia`: moments and products, kg m^2, about the CoG, or
/// about the point `about`, or as principal moments along principal axes.
/// Products are `ixy = integral(x y dm)` unless `products: tensor` says they
/// are the tensor's off-diagonal entries (`-integral(x y dm)`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InertiaFile {
    /// I_xx (with `ixx`, `iyy`, `izz`; not with `principal_moments`).
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "number::optional_number"
    )]
    pub ixx: Option<f64>,
    /// I_yy.
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "number::optional_number"
    )]
    pub iyy: Option<f64>,
    /// I_zz.
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "number::optional_number"
    )]
    pub izz: Option<f64>,
    /// I_xy, default 0.
    #[serde(default, deserialize_with = "number::number")]
    pub ixy: f64,
    /// I_yz, default 0.
    #[serde(default, deserialize_with = "number::number")]
    pub iyz: f64,
    /// I_zx, default 0.
    #[serde(default, deserialize_with = "number::number")]
    pub izx: f64,
    /// Sign convention of `ixy`, `iyz`, `izx`; default `integral`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub products: Option<Products>,
    /// The point the moments and products are taken about (file frame and
    /// units); default the CoG. Moved to the CoG by the parallel-axis theorem.
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "number::optional_array"
    )]
    pub about: Option<[f64; 3]>,
    /// Principal moments `[I_1, I_2, I_3]` (instead of `ixx` .. `izx`).
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "number::optional_array"
    )]
    pub principal_moments: Option<[f64; 3]>,
    /// Principal axes, one direction per moment (with `principal_moments`).
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "number::optional_rows"
    )]
    pub principal_axes: Option<[[f64; 3]; 3]>,
}

/// `powertrain.inertia.products`: what the products of inertia are.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Products {
    /// `ixy = integral(x y dm)` (default); the tensor holds `-ixy`.
    Integral,
    /// `ixy` is the tensor's entry, `-integral(x y dm)`.
    Tensor,
}

/// `mounts[i]`. `Default` (all zero, no options) lets code that builds one
/// name only the fields it sets (`..Default::default()`).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MountFile {
    /// Unique among mounts.
    pub name: String,
    /// m, VCS; the powertrain and body points coincide here.
    #[serde(deserialize_with = "number::array")]
    pub position: [f64; 3],
    /// Local axes; default u = +X, w = +Z.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub axes: Option<AxesFile>,
    /// k_u, k_v, k_w, N/m.
    #[serde(deserialize_with = "number::array")]
    pub stiffness: [f64; 3],
    /// c_u, c_v, c_w, N s/m; default 0.
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "number::optional_array"
    )]
    pub damping: Option<[f64; 3]>,
    /// Present for a hydraulic mount.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub hydraulic: Option<HydraulicFile>,
    /// Hysteretic loss factors `[eta_u, eta_v, eta_w]`: `k (1 + j eta)` per axis.
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "number::optional_array"
    )]
    pub loss_factor: Option<[f64; 3]>,
    /// Measured complex stiffness per axis, replacing that axis's
    /// stiffness, damping and loss factor.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub measured: Option<MeasuredAxesFile>,
    /// A hydraulic mount given by its measured axial dynamic stiffness (along
    /// w) instead of the lumped fluid model: no fluid DOF.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub hydraulic_table: Option<TableFile>,
    /// Static load-deflection curves per local axis (statics and the
    /// operating point; the repository's docs/statics.md).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub static_curve: Option<StaticCurvesFile>,
    /// Rotational stiffness about u, v, w, N m/rad.
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "number::optional_array"
    )]
    pub rotational_stiffness: Option<[f64; 3]>,
    /// Rotational damping about u, v, w, N m s/rad; default 0.
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "number::optional_array"
    )]
    pub rotational_damping: Option<[f64; 3]>,
    /// Rotational loss factors about u, v, w; default 0.
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "number::optional_array"
    )]
    pub rotational_loss_factor: Option<[f64; 3]>,
    /// `[lo, hi]`, Hz: the frequencies the mount's data cover (a fitted or
    /// supplier's mount); a sweep beyond them is warned about.
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "number::optional_array"
    )]
    pub data_range_hz: Option<[f64; 2]>,
}

/// `mounts[i].axes`: the mount's local axes in the file frame, as the
/// u and w directions, as Euler angles, or as a rotation matrix (one form).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AxesFile {
    /// u axis.
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "number::optional_array"
    )]
    pub u: Option<[f64; 3]>,
    /// w axis (the fluid axis of a hydraulic mount).
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "number::optional_array"
    )]
    pub w: Option<[f64; 3]>,
    /// Euler angles of the rotation from the file axes to u, v, w.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub euler: Option<EulerFile>,
    /// Rotation matrix, row by row; its columns are u, v, w.
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "number::optional_rows"
    )]
    pub matrix: Option<[[f64; 3]; 3]>,
}

/// `mounts[i].axes.euler` (see [`orientation`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EulerFile {
    /// Axes of the three elementary rotations, in order, e.g. `zyx`.
    pub sequence: String,
    /// The three angles, degrees, in the order of `sequence`.
    #[serde(deserialize_with = "number::array")]
    pub angles_deg: [f64; 3],
    /// Whether the rotations are about the moving axes (default) or the fixed ones.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub convention: Option<orientation::Convention>,
}

/// `mounts[i].hydraulic`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HydraulicFile {
    /// A_p, m^2.
    #[serde(deserialize_with = "number::number")]
    pub piston_area: f64,
    /// A_i, m^2.
    #[serde(deserialize_with = "number::number")]
    pub track_area: f64,
    /// m_i, kg.
    #[serde(deserialize_with = "number::number")]
    pub track_mass: f64,
    /// b_i, N s/m.
    #[serde(deserialize_with = "number::number")]
    pub track_damping: f64,
    /// C_1, m^5/N.
    #[serde(deserialize_with = "number::number")]
    pub upper_compliance: f64,
    /// C_2, m^5/N.
    #[serde(deserialize_with = "number::number")]
    pub lower_compliance: f64,
}

/// `wheels[i]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WheelFile {
    /// Unique among wheels; also the name of the road input.
    pub name: String,
    /// m, VCS x and y where suspension and tire act.
    #[serde(deserialize_with = "number::array")]
    pub position: [f64; 2],
    /// kg.
    #[serde(deserialize_with = "number::number")]
    pub unsprung_mass: f64,
    /// Suspension spring and damper.
    pub suspension: SpringDamperFile,
    /// Tire spring and damper.
    pub tire: SpringDamperFile,
}

/// A vertical spring and damper.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpringDamperFile {
    /// N/m.
    #[serde(deserialize_with = "number::number")]
    pub stiffness: f64,
    /// N s/m; default 0.
    #[serde(default, deserialize_with = "number::number")]
    pub damping: f64,
}

/// `seat_tracks[i]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SeatTrackFile {
    /// Unique among seat tracks.
    pub name: String,
    /// m, VCS x and y of the body point.
    #[serde(deserialize_with = "number::array")]
    pub position: [f64; 2],
}

impl ModelFile {
    /// Every measured table of the file (mount axes, hydraulic tables,
    /// links), in file order, for rewriting their `file` paths.
    pub fn tables_mut(&mut self) -> impl Iterator<Item = &mut TableFile> {
        let mounts = self.mounts.iter_mut().flat_map(|m| {
            let axes = m
                .measured
                .as_mut()
                .into_iter()
                .flat_map(|a| [a.u.as_mut(), a.v.as_mut(), a.w.as_mut()]);
            axes.chain([m.hydraulic_table.as_mut()]).flatten()
        });
        mounts.chain(self.links.iter_mut().filter_map(|l| l.table.as_mut()))
    }

    /// The `file` of every table read from a CSV file, in file order (after
    /// loading from a file: absolute paths).
    pub fn table_files(&self) -> impl Iterator<Item = &str> {
        let mounts = self.mounts.iter().flat_map(|m| {
            let axes = m
                .measured
                .as_ref()
                .into_iter()
                .flat_map(|a| [a.u.as_ref(), a.v.as_ref(), a.w.as_ref()]);
            axes.chain([m.hydraulic_table.as_ref()]).flatten()
        });
        let curves = self.mounts.iter().flat_map(|m| {
            m.static_curve
                .iter()
                .flat_map(|c| c.axes().into_iter().flatten())
                .filter_map(|c| c.file.as_deref())
        });
        mounts
            .chain(self.links.iter().filter_map(|l| l.table.as_ref()))
            .filter_map(|t| t.file.as_deref())
            .chain(curves)
    }

    /// The `file` of every static curve given as a CSV, for rewriting.
    pub fn curve_files_mut(&mut self) -> impl Iterator<Item = &mut String> {
        self.mounts.iter_mut().flat_map(|m| {
            m.static_curve
                .iter_mut()
                .flat_map(|c| c.axes_mut().into_iter().flatten())
                .filter_map(|c| c.file.as_mut())
        })
    }

    /// Parses YAML 1.2 text (JSON is accepted too). Errors name the field path
    /// and line. Text nesting deeper than [`MAX_NESTING_DEPTH`] is rejected
    /// before it is parsed. The result is not yet validated.
    pub fn from_yaml_str(text: &str) -> Result<Self, ModelError> {
        parse_yaml(text)
    }

    /// The file as YAML text whose every number reads back as a number in
    /// YAML 1.1 parsers too (see `emit.rs`).
    pub fn to_yaml_string(&self) -> String {
        let value = serde_yaml::to_value(self).expect("a model file always serialises");
        emit::yaml(&value)
    }

    /// The file as JSON text (JSON is YAML 1.2: [`ModelFile::from_yaml_str`] reads it).
    /// Non-finite numbers cannot occur: a validated model has none.
    pub fn to_json_string(&self) -> String {
        serde_json::to_string(self).expect("a model file always serialises")
    }
}

/// Parses YAML 1.2 text into any serde type by the model file's rules
/// (nesting bounded, errors naming the field path and line; a study file
/// uses it too).
pub fn parse_yaml<T: serde::de::DeserializeOwned>(text: &str) -> Result<T, ModelError> {
    nesting::check_nesting(text)?;
    serde_yaml::from_str(text).map_err(|e| {
        let mut e = serde_error(&e);
        if e.message.starts_with("duplicate field") {
            // serde places it at the start of the mapping: point at the repeat.
            let at = Locations::of(text).repeat(&e.path);
            e.line = at.map(|a| a.0);
            e.column = at.map(|a| a.1);
        }
        e
    })
}

/// Turns a serde_yaml error (`path: message at line L column C`) into a
/// [`ModelError`]. For missing and unknown fields the field itself is appended
/// to the path, so the path names the field at fault.
fn serde_error(e: &serde_yaml::Error) -> ModelError {
    let mut text = e.to_string();
    if let Some(loc) = e.location() {
        let suffix = format!(" at line {} column {}", loc.line(), loc.column());
        if let Some(stripped) = text.strip_suffix(&suffix) {
            text = stripped.to_string();
        }
    }
    let (mut path, mut message) = match text.split_once(": ") {
        Some((p, m)) if !p.is_empty() && !p.contains(' ') => (p.to_string(), m.to_string()),
        _ => (String::new(), text.clone()),
    };
    // A path of keys that are not field names (a file that is not a model
    // file: `/etc/shadow`) is not shown.
    if !path
        .split(['.', '[', ']'])
        .all(|k| k.is_empty() || crate::error::is_field_name(k))
    {
        path = String::new();
    }
    message = crate::error::redact_quoted(&message);
    for prefix in ["missing field `", "unknown field `", "duplicate field `"] {
        if let Some(rest) = message.strip_prefix(prefix) {
            if let Some((field, _)) = rest
                .split_once('`')
                .filter(|(f, _)| crate::error::is_field_name(f))
            {
                path = if path.is_empty() || path == "." {
                    field.to_string()
                } else {
                    format!("{path}.{field}")
                };
                if prefix.starts_with("missing") {
                    message = MISSING_FIELD.to_string();
                }
            }
        }
    }
    ModelError {
        path: one_line(&path).into_owned(),
        message: one_line(&message).into_owned(),
        line: e.location().map(|l| l.line()),
        column: e.location().map(|l| l.column()),
    }
}
