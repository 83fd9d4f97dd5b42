//! The validated model: a vehicle that is physically valid by construction.
//!
//! A [`Model`] is only made from a [`ModelFile`] through validation (see
//! `validate.rs`), so every mass is positive, every stiffness non-negative,
//! every inertia tensor positive definite and every mount frame orthonormal.
//! Positions are VCS (X rearward, Y right, Z up), units SI.

mod complex_stiffness;
mod dof;
mod engine;
mod excitation;
mod frf_body;
mod load_case;
mod measured;
mod slider_crank;
mod solvable;
mod static_curve;
mod validate;

pub use crate::note::Note;
pub use crate::rules::{AXES_NOTE_TOL, AXES_ORTHOGONALITY_TOL};
pub use complex_stiffness::{ComplexStiffness, Extrapolate, StiffnessTable};
pub use dof::{Axis, DofKind, DofMap, RigidBody, BODY_RX, BODY_RY, BODY_Z, POWERTRAIN};
pub use engine::{
    BalanceMass, Cylinder, Engine, EngineLoad, GasTorque, ENGINE_INPUTS, MAX_BALANCE_MASSES,
    MAX_CYLINDERS, MAX_ENGINE_ORDER, MAX_GAS_ORDERS,
};
pub use excitation::{Excitation, ExcitationKind};
pub use frf_body::FrfBody;
pub use load_case::{LoadCase, PointForce, MAX_LOAD_CASES, MAX_POINT_FORCES, STANDARD_GRAVITY};
pub use measured::AXES as MOUNT_AXES;
pub use slider_crank::{SliderCrank, MAX_LAMBDA};
pub use solvable::{MAX_COEFFICIENT, MAX_LEVER_M};
pub use static_curve::StaticCurve;
pub(crate) use validate::inertia_tensor;

use crate::error::ModelError;
use crate::model_file::{Locations, ModelFile};
use nalgebra::{Matrix3, Vector3};
use std::path::Path;

/// The directory relative table files of the model file at `path` are read
/// from (`.` for a bare file name).
pub fn base_dir_of(path: &Path) -> &Path {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    }
}

/// The sprung body: bounce, roll and pitch about its CoG.
#[derive(Debug, Clone, PartialEq)]
pub struct Body {
    /// kg, without the powertrain.
    pub mass: f64,
    /// m, VCS.
    pub cog: Vector3<f64>,
    /// J_x, kg m^2.
    pub roll_inertia: f64,
    /// J_y, kg m^2.
    pub pitch_inertia: f64,
}

/// The powertrain: a 6-DOF rigid body.
#[derive(Debug, Clone, PartialEq)]
pub struct Powertrain {
    /// kg.
    pub mass: f64,
    /// m, VCS.
    pub cog: Vector3<f64>,
    /// Inertia tensor about the CoG, kg m^2, positive definite:
    /// `[[Ixx, -Ixy, -Izx], [-Ixy, Iyy, -Iyz], [-Izx, -Iyz, Izz]]`.
    pub inertia: Matrix3<f64>,
    /// Unit vector along the crankshaft, VCS.
    pub crank_axis: Vector3<f64>,
}

/// The fluid part of a hydraulic engine mount (HEM), acting along the mount's w axis.
#[derive(Debug, Clone, PartialEq)]
pub struct Hydraulic {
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

impl Hydraulic {
    /// The six parameters under their model-file names (`mounts[i].hydraulic.*`), SI.
    pub fn fields(&self) -> [(&'static str, f64); 6] {
        [
            ("piston_area", self.piston_area),
            ("track_area", self.track_area),
            ("track_mass", self.track_mass),
            ("track_damping", self.track_damping),
            ("upper_compliance", self.upper_compliance),
            ("lower_compliance", self.lower_compliance),
        ]
    }
    /// `a = A_i / A_p`.
    pub fn area_ratio(&self) -> f64 {
        self.track_area / self.piston_area
    }
    /// `k1 = A_p^2 / C_1`, N/m: upper chamber.
    pub fn k1(&self) -> f64 {
        self.piston_area * self.piston_area / self.upper_compliance
    }
    /// `k2 = A_p^2 / C_2`, N/m: lower chamber.
    pub fn k2(&self) -> f64 {
        self.piston_area * self.piston_area / self.lower_compliance
    }
}

/// A powertrain mount: main rubber on three local axes, plus fluid if hydraulic.
#[derive(Debug, Clone, PartialEq)]
pub struct Mount {
    /// Unique among mounts.
    pub name: String,
    /// m, VCS; the powertrain and body attachment points.
    pub position: Vector3<f64>,
    /// Orthonormal local frame: columns u, v, w in VCS components (`v = w x u`).
    pub axes: Matrix3<f64>,
    /// k_u, k_v, k_w, N/m.
    pub stiffness: [f64; 3],
    /// c_u, c_v, c_w, N s/m.
    pub damping: [f64; 3],
    /// Present for a hydraulic mount with the lumped fluid model.
    pub hydraulic: Option<Hydraulic>,
    /// Per local axis u, v, w: a loss factor or a measured table (`None`:
    /// `k + j w c` from `stiffness` and `damping` alone). Where present,
    /// `stiffness` holds its static stiffness (the repository's docs/theory.md,
    /// "Frequency-dependent elements").
    pub complex_stiffness: [Option<ComplexStiffness>; 3],
    /// A hydraulic mount given by its measured axial characteristic:
    /// `complex_stiffness[2]` is that table, and there is no fluid DOF.
    pub measured_hydraulic: bool,
    /// Rotational stiffness about the local axes (a bushing), when given.
    pub rotational: Option<Rotational>,
    /// Per local axis u, v, w: the static load-deflection curve, where
    /// given (statics and the operating point; `stiffness` stays the rate
    /// without an operating point).
    pub static_curves: [Option<StaticCurve>; 3],
    /// The frequencies its data cover, Hz (`lo < hi`), where given: a
    /// sweep beyond them is warned about ([`crate::Solver::outside_data`]).
    pub data_range_hz: Option<(f64, f64)>,
}

impl Mount {
    /// Whether this is a hydraulic mount, lumped or measured.
    pub fn is_hydraulic(&self) -> bool {
        self.hydraulic.is_some() || self.measured_hydraulic
    }

    /// What kind of mount this is, for tables and headers:
    /// `hydraulic (lumped)`, `hydraulic (table)` or `rubber`.
    pub fn kind_label(&self) -> &'static str {
        match (&self.hydraulic, self.measured_hydraulic) {
            (Some(_), _) => "hydraulic (lumped)",
            (None, true) => "hydraulic (table)",
            (None, false) => "rubber",
        }
    }
}

/// Rotational stiffness of a mount about its local axes u, v, w.
#[derive(Debug, Clone, PartialEq)]
pub struct Rotational {
    /// N m/rad (static, where `complex_stiffness` is given).
    pub stiffness: [f64; 3],
    /// N m s/rad.
    pub damping: [f64; 3],
    /// Loss factors, per axis.
    pub complex_stiffness: [Option<ComplexStiffness>; 3],
}

/// A two-point link (torque strut) between a powertrain point and a body
/// point, acting along the line between them.
#[derive(Debug, Clone, PartialEq)]
pub struct Link {
    /// Unique among links.
    pub name: String,
    /// m, VCS.
    pub powertrain_point: Vector3<f64>,
    /// m, VCS.
    pub body_point: Vector3<f64>,
    /// Unit vector from the powertrain point to the body point.
    pub direction: Vector3<f64>,
    /// Axial stiffness, N/m (static, where `complex_stiffness` is given).
    pub stiffness: f64,
    /// Axial damping, N s/m.
    pub damping: f64,
    /// Loss factor or measured table.
    pub complex_stiffness: Option<ComplexStiffness>,
}

/// A vertical spring and damper.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpringDamper {
    /// N/m.
    pub stiffness: f64,
    /// N s/m.
    pub damping: f64,
}

/// A wheel: unsprung mass on a suspension above and a tire below.
#[derive(Debug, Clone, PartialEq)]
pub struct Wheel {
    /// Unique among wheels; also the road input's name.
    pub name: String,
    /// m, VCS x and y of suspension and tire.
    pub position: [f64; 2],
    /// kg.
    pub unsprung_mass: f64,
    /// Between the body point above the wheel and the unsprung mass.
    pub suspension: SpringDamper,
    /// Between the unsprung mass and the road.
    pub tire: SpringDamper,
}

/// A body point whose vertical acceleration is reported.
#[derive(Debug, Clone, PartialEq)]
pub struct SeatTrack {
    /// Unique among seat tracks.
    pub name: String,
    /// m, VCS x and y.
    pub position: [f64; 2],
}

/// A validated full-vehicle model. See the crate docs for the equations.
#[derive(Debug, Clone)]
pub struct Model {
    file: ModelFile,
    body: Option<Body>,
    frf_body: Option<FrfBody>,
    powertrain: Powertrain,
    mounts: Vec<Mount>,
    wheels: Vec<Wheel>,
    seat_tracks: Vec<SeatTrack>,
    excitations: Vec<Excitation>,
    engines: Vec<Engine>,
    links: Vec<Link>,
    load_cases: Vec<LoadCase>,
    dofs: DofMap,
    notes: Vec<Note>,
}

impl PartialEq for Model {
    /// Two models are equal when their files are: everything else is derived.
    fn eq(&self, other: &Self) -> bool {
        self.file == other.file
    }
}

impl Model {
    /// Converts a parsed file into SI units and the VCS (see
    /// [`crate::model_file::conversion`]) and validates it. Errors name the
    /// field path (no line: there is no text) and, for a converted value,
    /// the value as written.
    pub fn from_file(file: ModelFile) -> Result<Self, ModelError> {
        Self::from_file_in(file, None)
    }

    /// As [`Model::from_file`], resolving relative table files in
    /// `base_dir` (the model file's directory). Without one, a relative
    /// table path is an error saying so.
    pub fn from_file_in(file: ModelFile, base_dir: Option<&Path>) -> Result<Self, ModelError> {
        let c = crate::model_file::conversion::to_si_vcs(file)?;
        let csv = crate::model_file::CsvContext {
            base_dir,
            stiffness_unit: c.stiffness_unit.as_deref(),
        };
        validate::validate(c.file, c.notes, csv).map_err(|e| c.written.explain(e))
    }

    /// Parses and validates YAML 1.2 (or JSON) text. Errors carry the field
    /// path and the 1-based line and column.
    pub fn from_yaml_str(text: &str) -> Result<Self, ModelError> {
        Self::from_yaml_str_in(text, None)
    }

    /// As [`Model::from_yaml_str`], resolving relative table files (`file:`
    /// of a measured table) in `base_dir`, the model file's directory.
    pub fn from_yaml_str_in(text: &str, base_dir: Option<&Path>) -> Result<Self, ModelError> {
        let located = |mut e: ModelError| {
            if e.line.is_none() {
                if let Some((line, column)) = Locations::of(text).find(&e.path) {
                    e.line = Some(line);
                    e.column = Some(column);
                }
            }
            e
        };
        let file = ModelFile::from_yaml_str(text).map_err(located)?;
        let mut model = Self::from_file_in(file, base_dir).map_err(located)?;
        Locations::set_lines(text, &mut model.notes);
        Ok(model)
    }

    /// Reads, parses and validates a model file. Reading is bounded by
    /// [`crate::model_file::MAX_MODEL_FILE_BYTES`], and the file must be UTF-8
    /// (see [`crate::model_file::read_model_text`]).
    /// Relative table files are read from the model file's directory.
    pub fn from_path(path: impl AsRef<std::path::Path>) -> Result<Self, ModelError> {
        let path = path.as_ref();
        Self::from_yaml_str_in(
            &crate::model_file::read_model_text(path)?,
            Some(base_dir_of(path)),
        )
    }

    /// Parses and validates the raw bytes of a model file; `source` names it
    /// in the errors for oversized or non-UTF-8 input (see
    /// [`crate::model_file::model_text_from_bytes`]).
    pub fn from_yaml_bytes(bytes: Vec<u8>, source: &str) -> Result<Self, ModelError> {
        Self::from_yaml_str(&crate::model_file::model_text_from_bytes(bytes, source)?)
    }

    /// The file this model was made from, as converted: SI units, VCS,
    /// inertia about the CoG, mount axes as u and w (for round trips and
    /// parameter studies).
    pub fn file(&self) -> &ModelFile {
        &self.file
    }
    /// What loading the model adjusted without an error (e.g. mount axes
    /// re-orthogonalised), in file order.
    pub fn notes(&self) -> &[Note] {
        &self.notes
    }
    /// The model as YAML text in SI units and the VCS, every number readable
    /// by YAML 1.1 parsers too; [`Model::from_yaml_str`] reads it back to an
    /// equal model. It is the file as converted, not filled in: optional fields
    /// that were left out (`description`, `crank_axis`, mount `axes`,
    /// `damping` and `hydraulic`, an empty `seat_tracks` or `excitations`) stay out, while
    /// numbers with a default (products of inertia, suspension and tire
    /// damping) are written with their value, 0 when they were left out.
    pub fn to_yaml_string(&self) -> String {
        self.file.to_yaml_string()
    }
    /// Model name.
    pub fn name(&self) -> &str {
        &self.file.name
    }
    /// The body; `None` for a powertrain-only model (mounts on rigid ground).
    pub fn body(&self) -> Option<&Body> {
        self.body.as_ref()
    }
    /// The body known by its FRFs (`body.frf`), if given: the file and
    /// its points (the repository's docs/substructuring.md).
    pub fn frf_body(&self) -> Option<&FrfBody> {
        self.frf_body.as_ref()
    }
    /// The powertrain.
    pub fn powertrain(&self) -> &Powertrain {
        &self.powertrain
    }
    /// Mounts in file order.
    pub fn mounts(&self) -> &[Mount] {
        &self.mounts
    }
    /// Hydraulic mounts in file order, with their index among all mounts.
    pub fn hydraulic_mounts(&self) -> impl Iterator<Item = (usize, &Mount, &Hydraulic)> {
        self.mounts
            .iter()
            .enumerate()
            .filter_map(|(i, m)| m.hydraulic.as_ref().map(|h| (i, m, h)))
    }
    /// Wheels in file order (= road-input order).
    pub fn wheels(&self) -> &[Wheel] {
        &self.wheels
    }
    /// Seat tracks in file order.
    pub fn seat_tracks(&self) -> &[SeatTrack] {
        &self.seat_tracks
    }
    /// Degrees of freedom, names and indices.
    pub fn dofs(&self) -> &DofMap {
        &self.dofs
    }
    /// Engine excitations in file order: inputs after the wheels.
    pub fn excitations(&self) -> &[Excitation] {
        &self.excitations
    }
    /// The engines given by their crank trains, in file order; each lowers
    /// into six of [`Model::excitations`] (`Engine::first_excitation`).
    pub fn engines(&self) -> &[Engine] {
        &self.engines
    }
    /// The named static load cases of the file's `load_cases:`, in file order.
    pub fn load_cases(&self) -> &[LoadCase] {
        &self.load_cases
    }
    /// The engine named `name`, if any.
    pub fn engine(&self, name: &str) -> Option<&Engine> {
        self.engines.iter().find(|e| e.name == name)
    }
    /// Excitation names, in order.
    pub fn excitation_names(&self) -> Vec<String> {
        self.excitations.iter().map(|e| e.name.clone()).collect()
    }
    /// Number of inputs: the wheels (road inputs `0..wheels().len()`), then
    /// the excitations.
    pub fn n_inputs(&self) -> usize {
        self.wheels.len() + self.excitations.len()
    }
    /// Two-point links in file order.
    pub fn links(&self) -> &[Link] {
        &self.links
    }
    /// Whether some element's stiffness is complex or depends on
    /// frequency (a loss factor or a measured table): then
    /// `D(w) != K - w^2 M + j w C` and the static `K` of
    /// [`crate::assemble`] is only the stiffness at 0 Hz.
    pub fn is_frequency_dependent(&self) -> bool {
        let any = |c: &[Option<ComplexStiffness>]| c.iter().any(Option::is_some);
        self.mounts.iter().any(|m| {
            any(&m.complex_stiffness)
                || m.rotational
                    .as_ref()
                    .is_some_and(|r| any(&r.complex_stiffness))
        }) || self.links.iter().any(|l| l.complex_stiffness.is_some())
    }
    /// Input names: the wheels (road inputs), then the excitations, in order.
    pub fn input_names(&self) -> Vec<String> {
        let wheels = self.wheels.iter().map(|w| &w.name);
        wheels
            .chain(self.excitations.iter().map(|e| &e.name))
            .cloned()
            .collect()
    }
}
