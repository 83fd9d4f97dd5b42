//! The model file: a serde mirror of the YAML of CONVENTIONS.md and nothing
//! else. Unknown fields are rejected here; physical validity is checked when a
//! [`ModelFile`] is turned into a [`crate::Model`] (see [`crate::model`]),
//! and every failure names the field path and, for text, the line.

mod locate;

pub use locate::Locations;

use crate::error::ModelError;
use serde::{Deserialize, Serialize};

/// The whole model file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelFile {
    /// Model name.
    pub name: String,
    /// Free text.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
    /// The sprung body (3 DOF).
    pub body: BodyFile,
    /// The powertrain (6 DOF).
    pub powertrain: PowertrainFile,
    /// Powertrain mounts, rubber or hydraulic; one or more.
    pub mounts: Vec<MountFile>,
    /// Wheels: unsprung mass, suspension and tire; road inputs follow this order.
    pub wheels: Vec<WheelFile>,
    /// Body points whose vertical acceleration is reported.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub seat_tracks: Vec<SeatTrackFile>,
}

/// `body`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BodyFile {
    /// kg, sprung mass without the powertrain.
    pub mass: f64,
    /// m, VCS.
    pub cog: [f64; 3],
    /// J_x, kg m^2, about the body CoG.
    pub roll_inertia: f64,
    /// J_y, kg m^2, about the body CoG.
    pub pitch_inertia: f64,
}

/// `powertrain`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PowertrainFile {
    /// kg.
    pub mass: f64,
    /// m, VCS.
    pub cog: [f64; 3],
    /// kg m^2, about the CoG.
    pub inertia: InertiaFile,
    /// VCS direction of the crankshaft; default +Y (transverse engine).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub crank_axis: Option<[f64; 3]>,
}

/// `powertrain.inertia`: moments and products (`ixy = integral(x y dm)`), kg m^2.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InertiaFile {
    /// I_xx.
    pub ixx: f64,
    /// I_yy.
    pub iyy: f64,
    /// I_zz.
    pub izz: f64,
    /// I_xy, default 0.
    #[serde(default)]
    pub ixy: f64,
    /// I_yz, default 0.
    #[serde(default)]
    pub iyz: f64,
    /// I_zx, default 0.
    #[serde(default)]
    pub izx: f64,
}

/// `mounts[i]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MountFile {
    /// Unique among mounts.
    pub name: String,
    /// m, VCS; the powertrain and body points coincide here.
    pub position: [f64; 3],
    /// Local axes; default u = +X, w = +Z.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub axes: Option<AxesFile>,
    /// k_u, k_v, k_w, N/m.
    pub stiffness: [f64; 3],
    /// c_u, c_v, c_w, N s/m; default 0.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub damping: Option<[f64; 3]>,
    /// Present for a hydraulic mount.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub hydraulic: Option<HydraulicFile>,
}

/// `mounts[i].axes`: VCS components of the local u and w axes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AxesFile {
    /// u axis.
    pub u: [f64; 3],
    /// w axis (the fluid axis of a hydraulic mount).
    pub w: [f64; 3],
}

/// `mounts[i].hydraulic`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HydraulicFile {
    /// A_p, m^2.
    pub piston_area: f64,
    /// A_i, m^2.
    pub track_area: f64,
    /// m_i, kg.
    pub track_mass: f64,
    /// b_i, N s/m.
    pub track_damping: f64,
    /// C_1, m^5/N.
    pub upper_compliance: f64,
    /// C_2, m^5/N.
    pub lower_compliance: f64,
}

/// `wheels[i]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WheelFile {
    /// Unique among wheels; also the name of the road input.
    pub name: String,
    /// m, VCS x and y where suspension and tire act.
    pub position: [f64; 2],
    /// kg.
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
    pub stiffness: f64,
    /// N s/m; default 0.
    #[serde(default)]
    pub damping: f64,
}

/// `seat_tracks[i]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SeatTrackFile {
    /// Unique among seat tracks.
    pub name: String,
    /// m, VCS x and y of the body point.
    pub position: [f64; 2],
}

impl ModelFile {
    /// Parses YAML 1.2 text (JSON is accepted too). Errors name the field path
    /// and line. The result is not yet validated.
    pub fn from_yaml_str(text: &str) -> Result<Self, ModelError> {
        serde_yaml::from_str(text).map_err(|e| serde_error(&e))
    }

    /// The file as YAML text.
    pub fn to_yaml_string(&self) -> String {
        serde_yaml::to_string(self).expect("a model file always serialises")
    }

    /// The file as JSON text (JSON is YAML 1.2: [`ModelFile::from_yaml_str`] reads it).
    /// Non-finite numbers cannot occur: a validated model has none.
    pub fn to_json_string(&self) -> String {
        serde_json::to_string(self).expect("a model file always serialises")
    }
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
    for prefix in ["missing field `", "unknown field `"] {
        if let Some(rest) = message.strip_prefix(prefix) {
            if let Some((field, _)) = rest.split_once('`') {
                path = if path.is_empty() || path == "." {
                    field.to_string()
                } else {
                    format!("{path}.{field}")
                };
                if prefix.starts_with("missing") {
                    message = "required field is missing".to_string();
                }
            }
        }
    }
    ModelError {
        path,
        line: e.location().map(|l| l.line()),
        column: e.location().map(|l| l.column()),
        message,
    }
}
