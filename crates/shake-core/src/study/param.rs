//! Design parameters: a path into the model file with element names for
//! list indices and axis letters for vector indices
//! (`mounts.right.stiffness.u` = `mounts[0].stiffness[0]` of the converted
//! file, SI, VCS). A design sets each parameter to an absolute SI value on
//! the base model's converted file ([`Model::file`]), which is then
//! validated exactly like a file: the same rules and messages, the error
//! naming the file path (`mounts[0].stiffness[0]`) and the parameter.
//!
//! Grammar (the repository's docs/study.md):
//!
//! ```text
//! mounts.<name>.stiffness.<u|v|w>      N/m      (not an axis given by a measured table)
//! mounts.<name>.damping.<u|v|w>        N s/m    (not an axis given by a measured table)
//! mounts.<name>.position.<x|y|z>       m
//! mounts.<name>.hydraulic.<field>      SI       (lumped hydraulic mounts only)
//! powertrain.mass                      kg
//! powertrain.cog.<x|y|z>               m
//! powertrain.inertia.<ixx|iyy|izz|ixy|iyz|izx>   kg m^2 (about the CoG, VCS)
//! body.mass | body.roll_inertia | body.pitch_inertia | body.cog.<x|y|z>
//! wheels.<name>.unsprung_mass          kg
//! wheels.<name>.suspension.<stiffness|damping>, wheels.<name>.tire.<stiffness|damping>
//! links.<name>.<stiffness|damping>     N/m, N s/m (not a link given by a table)
//! ```

use crate::error::{ArgumentError, ModelError};
use crate::model::{ComplexStiffness, Model};
use crate::model_file::ModelFile;

/// Which number of the model a parameter sets (indices into the model's
/// lists; axis 0,1,2 = u,v,w for mount axes and x,y,z for positions).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Target {
    /// `mounts[mount].stiffness[axis]`, N/m.
    MountStiffness {
        /// Mount index.
        mount: usize,
        /// 0, 1, 2 = u, v, w.
        axis: usize,
    },
    /// `mounts[mount].damping[axis]`, N s/m.
    MountDamping {
        /// Mount index.
        mount: usize,
        /// 0, 1, 2 = u, v, w.
        axis: usize,
    },
    /// `mounts[mount].position[axis]`, m, VCS.
    MountPosition {
        /// Mount index.
        mount: usize,
        /// 0, 1, 2 = x, y, z.
        axis: usize,
    },
    /// `mounts[mount].hydraulic.<field>` of a lumped hydraulic mount.
    Hydraulic {
        /// Mount index.
        mount: usize,
        /// Which of the six fields.
        field: HydraulicField,
    },
    /// `powertrain.mass`, kg.
    PowertrainMass,
    /// `powertrain.cog[axis]`, m.
    PowertrainCog {
        /// 0, 1, 2 = x, y, z.
        axis: usize,
    },
    /// `powertrain.inertia.<component>`, kg m^2.
    PowertrainInertia {
        /// Which moment or product.
        component: InertiaComponent,
    },
    /// `body.mass`, kg.
    BodyMass,
    /// `body.cog[axis]`, m.
    BodyCog {
        /// 0, 1, 2 = x, y, z.
        axis: usize,
    },
    /// `body.roll_inertia`, kg m^2.
    BodyRollInertia,
    /// `body.pitch_inertia`, kg m^2.
    BodyPitchInertia,
    /// `wheels[wheel].unsprung_mass`, kg.
    UnsprungMass {
        /// Wheel index.
        wheel: usize,
    },
    /// `wheels[wheel].suspension.stiffness`, N/m.
    SuspensionStiffness {
        /// Wheel index.
        wheel: usize,
    },
    /// `wheels[wheel].suspension.damping`, N s/m.
    SuspensionDamping {
        /// Wheel index.
        wheel: usize,
    },
    /// `wheels[wheel].tire.stiffness`, N/m.
    TireStiffness {
        /// Wheel index.
        wheel: usize,
    },
    /// `wheels[wheel].tire.damping`, N s/m.
    TireDamping {
        /// Wheel index.
        wheel: usize,
    },
    /// `links[link].stiffness`, N/m.
    LinkStiffness {
        /// Link index.
        link: usize,
    },
    /// `links[link].damping`, N s/m.
    LinkDamping {
        /// Link index.
        link: usize,
    },
}

impl Target {
    /// Whether `M`, `C`, `K`, `K_u`, `C_u` and `F_u` depend on this number
    /// linearly (rates, dampings, masses, inertias), so their derivative
    /// is constant; positions, CoGs and hydraulic fields enter through
    /// lever arms or ratios.
    pub fn enters_linearly(self) -> bool {
        !matches!(
            self,
            Target::MountPosition { .. }
                | Target::Hydraulic { .. }
                | Target::PowertrainCog { .. }
                | Target::BodyCog { .. }
        )
    }
}

/// The six fields of a lumped hydraulic mount (`mounts[i].hydraulic.*`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum HydraulicField {
    /// A_p, m^2.
    PistonArea,
    /// A_i, m^2.
    TrackArea,
    /// m_i, kg.
    TrackMass,
    /// b_i, N s/m.
    TrackDamping,
    /// C_1, m^5/N.
    UpperCompliance,
    /// C_2, m^5/N.
    LowerCompliance,
}

impl HydraulicField {
    /// Every field, in the order of [`crate::model::Hydraulic::fields`].
    pub const ALL: [HydraulicField; 6] = [
        HydraulicField::PistonArea,
        HydraulicField::TrackArea,
        HydraulicField::TrackMass,
        HydraulicField::TrackDamping,
        HydraulicField::UpperCompliance,
        HydraulicField::LowerCompliance,
    ];
    fn index(self) -> usize {
        Self::ALL.iter().position(|&f| f == self).unwrap_or(0)
    }
    /// The model-file name, e.g. `track_area`.
    pub fn name(self) -> &'static str {
        HYDRAULIC_NAMES[self.index()]
    }
    /// SI unit.
    pub fn unit(self) -> &'static str {
        ["m^2", "m^2", "kg", "N s/m", "m^5/N", "m^5/N"][self.index()]
    }
}

const HYDRAULIC_NAMES: [&str; 6] = [
    "piston_area",
    "track_area",
    "track_mass",
    "track_damping",
    "upper_compliance",
    "lower_compliance",
];

/// A component of the powertrain's inertia tensor about its CoG, VCS, with
/// the sign convention of the converted file: the tensor is
/// `[[Ixx, -Ixy, -Izx], [-Ixy, Iyy, -Iyz], [-Izx, -Iyz, Izz]]`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum InertiaComponent {
    /// Moment about x.
    Ixx,
    /// Moment about y.
    Iyy,
    /// Moment about z.
    Izz,
    /// Product xy.
    Ixy,
    /// Product yz.
    Iyz,
    /// Product zx.
    Izx,
}

impl InertiaComponent {
    /// Every component.
    pub const ALL: [InertiaComponent; 6] = [
        InertiaComponent::Ixx,
        InertiaComponent::Iyy,
        InertiaComponent::Izz,
        InertiaComponent::Ixy,
        InertiaComponent::Iyz,
        InertiaComponent::Izx,
    ];
    /// The model-file name, e.g. `ixx`.
    pub fn name(self) -> &'static str {
        match self {
            InertiaComponent::Ixx => "ixx",
            InertiaComponent::Iyy => "iyy",
            InertiaComponent::Izz => "izz",
            InertiaComponent::Ixy => "ixy",
            InertiaComponent::Iyz => "iyz",
            InertiaComponent::Izx => "izx",
        }
    }
}

use crate::model::MOUNT_AXES;
const XYZ: [&str; 3] = ["x", "y", "z"];

/// One design parameter: its path and the number of the model it sets.
#[derive(Debug, Clone, PartialEq)]
pub struct Parameter {
    path: String,
    target: Target,
}

/// Levenshtein distance of two strings (characters).
pub(crate) fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    let mut cur = vec![0; b.len() + 1];
    for (i, ca) in a.chars().enumerate() {
        cur[0] = i + 1;
        for (j, &cb) in b.iter().enumerate() {
            let sub = prev[j] + usize::from(ca != cb);
            cur[j + 1] = sub.min(prev[j + 1] + 1).min(cur[j] + 1);
        }
        std::mem::swap(&mut prev, &mut cur);
    }
    prev[b.len()]
}

/// The entries of `known` closest to `wanted` by edit distance (at most a
/// third of its length, at least 2), best first, at most five.
pub(crate) fn close_matches<'a>(wanted: &str, known: &'a [String]) -> Vec<&'a str> {
    let limit = (wanted.chars().count() / 3).max(2);
    let mut scored: Vec<(usize, &str)> = known
        .iter()
        .map(|k| (edit_distance(wanted, k), k.as_str()))
        .filter(|&(d, _)| d <= limit)
        .collect();
    scored.sort();
    scored.into_iter().take(5).map(|(_, k)| k).collect()
}

impl Parameter {
    /// Parses a parameter path against `model` (grammar in the module
    /// docs). An unknown path is an error (argument `params`) listing the
    /// close matches; a parameter the model cannot honour (the stiffness of
    /// an axis given by a measured table, a hydraulic field of a mount that
    /// is not lumped-hydraulic) an error saying why.
    pub fn parse(path: &str, model: &Model) -> Result<Parameter, ArgumentError> {
        let err = |m: String| ArgumentError::new("params", m);
        let target = match find(path, model) {
            Some(t) => t,
            None => {
                let all = Parameter::all(model);
                let shown = crate::error::one_line(path);
                let close = close_matches(path, &all);
                let hint = if close.is_empty() {
                    format!(
                        "parameters look like `mounts.<name>.stiffness.<u|v|w>`, \
                         `powertrain.mass`, `wheels.<name>.tire.stiffness` (docs/study.md); \
                         this model has {} of them, e.g. `{}`",
                        all.len(),
                        all.first().map_or("", |s| s.as_str())
                    )
                } else {
                    format!(
                        "did you mean {}?",
                        close
                            .iter()
                            .map(|c| format!("`{c}`"))
                            .collect::<Vec<_>>()
                            .join(", ")
                    )
                };
                return Err(err(format!("unknown parameter `{shown}`; {hint}")));
            }
        };
        if let Some(why) = refusal(target, model) {
            return Err(err(format!("`{path}` cannot be set: {why}")));
        }
        Ok(Parameter {
            path: path.to_string(),
            target,
        })
    }

    /// The parameter's path, e.g. `mounts.right.stiffness.u`.
    pub fn path(&self) -> &str {
        &self.path
    }

    /// The number it sets.
    pub fn target(&self) -> Target {
        self.target
    }

    /// SI unit of its value.
    pub fn unit(&self) -> &'static str {
        match self.target {
            Target::MountStiffness { .. }
            | Target::SuspensionStiffness { .. }
            | Target::TireStiffness { .. }
            | Target::LinkStiffness { .. } => "N/m",
            Target::MountDamping { .. }
            | Target::SuspensionDamping { .. }
            | Target::TireDamping { .. }
            | Target::LinkDamping { .. } => "N s/m",
            Target::MountPosition { .. }
            | Target::PowertrainCog { .. }
            | Target::BodyCog { .. } => "m",
            Target::Hydraulic { field, .. } => field.unit(),
            Target::PowertrainMass | Target::BodyMass | Target::UnsprungMass { .. } => "kg",
            Target::PowertrainInertia { .. }
            | Target::BodyRollInertia
            | Target::BodyPitchInertia => "kg m^2",
        }
    }

    /// Its value in `model` (SI, VCS: the converted file's number).
    pub fn value(&self, model: &Model) -> f64 {
        get(model.file(), self.target)
    }

    /// The path of the number in the converted file, e.g. `mounts[0].stiffness[0]`.
    pub fn file_path(&self) -> String {
        file_path(self.target)
    }

    /// Every parameter path `model` has, in file order (refused ones left out).
    pub fn all(model: &Model) -> Vec<String> {
        all_targets(model)
            .into_iter()
            .filter(|&t| refusal(t, model).is_none())
            .map(|t| path_of(t, model))
            .collect()
    }
}

fn all_targets(model: &Model) -> Vec<Target> {
    let mut v = Vec::new();
    for (mount, m) in model.mounts().iter().enumerate() {
        for axis in 0..3 {
            v.push(Target::MountStiffness { mount, axis });
        }
        for axis in 0..3 {
            v.push(Target::MountDamping { mount, axis });
        }
        for axis in 0..3 {
            v.push(Target::MountPosition { mount, axis });
        }
        // Every mount's, so that a non-hydraulic one is refused with the
        // reason rather than unknown; `Parameter::all` leaves them out.
        let _ = m;
        for field in HydraulicField::ALL {
            v.push(Target::Hydraulic { mount, field });
        }
    }
    v.push(Target::PowertrainMass);
    v.extend((0..3).map(|axis| Target::PowertrainCog { axis }));
    v.extend(
        InertiaComponent::ALL
            .into_iter()
            .map(|component| Target::PowertrainInertia { component }),
    );
    if model.body().is_some() {
        v.push(Target::BodyMass);
        v.extend((0..3).map(|axis| Target::BodyCog { axis }));
        v.push(Target::BodyRollInertia);
        v.push(Target::BodyPitchInertia);
    }
    for wheel in 0..model.wheels().len() {
        v.push(Target::UnsprungMass { wheel });
        v.push(Target::SuspensionStiffness { wheel });
        v.push(Target::SuspensionDamping { wheel });
        v.push(Target::TireStiffness { wheel });
        v.push(Target::TireDamping { wheel });
    }
    for link in 0..model.links().len() {
        v.push(Target::LinkStiffness { link });
        v.push(Target::LinkDamping { link });
    }
    v
}

/// The path of `t` with the model's names.
fn path_of(t: Target, model: &Model) -> String {
    let mount = |i: usize| &model.mounts()[i].name;
    let wheel = |i: usize| &model.wheels()[i].name;
    match t {
        Target::MountStiffness { mount: m, axis } => {
            format!("mounts.{}.stiffness.{}", mount(m), MOUNT_AXES[axis])
        }
        Target::MountDamping { mount: m, axis } => {
            format!("mounts.{}.damping.{}", mount(m), MOUNT_AXES[axis])
        }
        Target::MountPosition { mount: m, axis } => {
            format!("mounts.{}.position.{}", mount(m), XYZ[axis])
        }
        Target::Hydraulic { mount: m, field } => {
            format!("mounts.{}.hydraulic.{}", mount(m), field.name())
        }
        Target::PowertrainMass => "powertrain.mass".into(),
        Target::PowertrainCog { axis } => format!("powertrain.cog.{}", XYZ[axis]),
        Target::PowertrainInertia { component } => {
            format!("powertrain.inertia.{}", component.name())
        }
        Target::BodyMass => "body.mass".into(),
        Target::BodyCog { axis } => format!("body.cog.{}", XYZ[axis]),
        Target::BodyRollInertia => "body.roll_inertia".into(),
        Target::BodyPitchInertia => "body.pitch_inertia".into(),
        Target::UnsprungMass { wheel: w } => format!("wheels.{}.unsprung_mass", wheel(w)),
        Target::SuspensionStiffness { wheel: w } => {
            format!("wheels.{}.suspension.stiffness", wheel(w))
        }
        Target::SuspensionDamping { wheel: w } => {
            format!("wheels.{}.suspension.damping", wheel(w))
        }
        Target::TireStiffness { wheel: w } => format!("wheels.{}.tire.stiffness", wheel(w)),
        Target::TireDamping { wheel: w } => format!("wheels.{}.tire.damping", wheel(w)),
        Target::LinkStiffness { link } => format!("links.{}.stiffness", model.links()[link].name),
        Target::LinkDamping { link } => format!("links.{}.damping", model.links()[link].name),
    }
}

/// The file path of `t`, e.g. `mounts[0].stiffness[0]`.
fn file_path(t: Target) -> String {
    match t {
        Target::MountStiffness { mount, axis } => format!("mounts[{mount}].stiffness[{axis}]"),
        Target::MountDamping { mount, axis } => format!("mounts[{mount}].damping[{axis}]"),
        Target::MountPosition { mount, axis } => format!("mounts[{mount}].position[{axis}]"),
        Target::Hydraulic { mount, field } => {
            format!("mounts[{mount}].hydraulic.{}", field.name())
        }
        Target::PowertrainMass => "powertrain.mass".into(),
        Target::PowertrainCog { axis } => format!("powertrain.cog[{axis}]"),
        Target::PowertrainInertia { component } => {
            format!("powertrain.inertia.{}", component.name())
        }
        Target::BodyMass => "body.mass".into(),
        Target::BodyCog { axis } => format!("body.cog[{axis}]"),
        Target::BodyRollInertia => "body.roll_inertia".into(),
        Target::BodyPitchInertia => "body.pitch_inertia".into(),
        Target::UnsprungMass { wheel } => format!("wheels[{wheel}].unsprung_mass"),
        Target::SuspensionStiffness { wheel } => format!("wheels[{wheel}].suspension.stiffness"),
        Target::SuspensionDamping { wheel } => format!("wheels[{wheel}].suspension.damping"),
        Target::TireStiffness { wheel } => format!("wheels[{wheel}].tire.stiffness"),
        Target::TireDamping { wheel } => format!("wheels[{wheel}].tire.damping"),
        Target::LinkStiffness { link } => format!("links[{link}].stiffness"),
        Target::LinkDamping { link } => format!("links[{link}].damping"),
    }
}

/// The target a path names in `model`, if any.
fn find(path: &str, model: &Model) -> Option<Target> {
    all_targets(model)
        .into_iter()
        .find(|&t| path_of(t, model) == path)
}

/// Why `model` cannot honour `t`, if it cannot.
fn refusal(t: Target, model: &Model) -> Option<String> {
    let table = |c: &Option<ComplexStiffness>| c.as_ref().is_some_and(|c| c.table().is_some());
    match t {
        Target::MountStiffness { mount, axis } | Target::MountDamping { mount, axis } => {
            let m = &model.mounts()[mount];
            table(&m.complex_stiffness[axis]).then(|| {
                format!(
                    "axis {} of mount `{}` is given by a measured table, which replaces its \
                     stiffness and damping",
                    MOUNT_AXES[axis], m.name
                )
            })
        }
        Target::Hydraulic { mount, .. } => {
            let m = &model.mounts()[mount];
            m.hydraulic.is_none().then(|| {
                format!(
                    "mount `{}` is not a lumped hydraulic mount (no `hydraulic` fields)",
                    m.name
                )
            })
        }
        Target::LinkStiffness { link } | Target::LinkDamping { link } => {
            let l = &model.links()[link];
            table(&l.complex_stiffness).then(|| {
                format!(
                    "link `{}` is given by a measured table, which replaces its stiffness and damping",
                    l.name
                )
            })
        }
        _ => None,
    }
}

/// The hydraulic field's value in a file mount.
fn hydraulic_mut(h: &mut crate::model_file::HydraulicFile, f: HydraulicField) -> &mut f64 {
    match f {
        HydraulicField::PistonArea => &mut h.piston_area,
        HydraulicField::TrackArea => &mut h.track_area,
        HydraulicField::TrackMass => &mut h.track_mass,
        HydraulicField::TrackDamping => &mut h.track_damping,
        HydraulicField::UpperCompliance => &mut h.upper_compliance,
        HydraulicField::LowerCompliance => &mut h.lower_compliance,
    }
}

fn inertia_mut(i: &mut crate::model_file::InertiaFile, c: InertiaComponent) -> &mut f64 {
    fn moment(m: &mut Option<f64>) -> &mut f64 {
        m.get_or_insert(f64::NAN)
    }
    match c {
        InertiaComponent::Ixx => moment(&mut i.ixx),
        InertiaComponent::Iyy => moment(&mut i.iyy),
        InertiaComponent::Izz => moment(&mut i.izz),
        InertiaComponent::Ixy => &mut i.ixy,
        InertiaComponent::Iyz => &mut i.iyz,
        InertiaComponent::Izx => &mut i.izx,
    }
}

/// The number `t` names in `file` (a converted file: mounts as parsed
/// present, so the indices are valid for targets parsed against its model).
fn slot(file: &mut ModelFile, t: Target) -> &mut f64 {
    match t {
        Target::MountStiffness { mount, axis } => &mut file.mounts[mount].stiffness[axis],
        Target::MountDamping { mount, axis } => {
            &mut file.mounts[mount].damping.get_or_insert([0.0; 3])[axis]
        }
        Target::MountPosition { mount, axis } => &mut file.mounts[mount].position[axis],
        Target::Hydraulic { mount, field } => hydraulic_mut(
            file.mounts[mount]
                .hydraulic
                .as_mut()
                .expect("a hydraulic parameter is parsed for a lumped hydraulic mount"),
            field,
        ),
        Target::PowertrainMass => &mut file.powertrain.mass,
        Target::PowertrainCog { axis } => &mut file.powertrain.cog[axis],
        Target::PowertrainInertia { component } => {
            inertia_mut(&mut file.powertrain.inertia, component)
        }
        Target::BodyMass => &mut body(file).mass,
        Target::BodyCog { axis } => &mut body(file).cog[axis],
        Target::BodyRollInertia => &mut body(file).roll_inertia,
        Target::BodyPitchInertia => &mut body(file).pitch_inertia,
        Target::UnsprungMass { wheel } => &mut file.wheels[wheel].unsprung_mass,
        Target::SuspensionStiffness { wheel } => &mut file.wheels[wheel].suspension.stiffness,
        Target::SuspensionDamping { wheel } => &mut file.wheels[wheel].suspension.damping,
        Target::TireStiffness { wheel } => &mut file.wheels[wheel].tire.stiffness,
        Target::TireDamping { wheel } => &mut file.wheels[wheel].tire.damping,
        Target::LinkStiffness { link } => file.links[link].stiffness.get_or_insert(0.0),
        Target::LinkDamping { link } => file.links[link].damping.get_or_insert(0.0),
    }
}

fn body(file: &mut ModelFile) -> &mut crate::model_file::BodyFile {
    file.body
        .as_mut()
        .expect("a body parameter is parsed for a model with a body")
}

fn get(file: &ModelFile, t: Target) -> f64 {
    let mut f = file.clone();
    *slot(&mut f, t)
}

/// `file` with `values[i]` set on `params[i]` (no validation).
pub(crate) fn edit(file: &ModelFile, params: &[Parameter], values: &[f64]) -> ModelFile {
    let mut f = file.clone();
    for (p, &v) in params.iter().zip(values) {
        *slot(&mut f, p.target) = v;
    }
    f
}

/// The base model with `values[i]` (SI, absolute) set on `params[i]`,
/// validated exactly like a file (same rules, same messages; the error's
/// path is the file path, e.g. `mounts[0].stiffness[0]`, and its message
/// names the parameter that set it). Measured tables keep working: the
/// converted file holds their paths resolved to absolute ones.
///
/// # Panics
/// If `params` and `values` differ in length.
pub fn apply(base: &Model, params: &[Parameter], values: &[f64]) -> Result<Model, ModelError> {
    assert_eq!(params.len(), values.len(), "one value per parameter");
    let file = edit(base.file(), params, values);
    Model::from_file(file).map_err(|mut e| {
        if let Some(p) = params.iter().find(|p| p.file_path() == e.path) {
            e.message = format!("set by parameter `{}`: {}", p.path, e.message);
        } else if !params.is_empty() {
            let names: Vec<&str> = params.iter().map(|p| p.path.as_str()).collect();
            e.message = format!("{} (with parameters {})", e.message, names.join(", "));
        }
        e
    })
}
