//! The study file of `shake-cli study` (STUDY.yaml, docs/study-cli.md):
//! parameters with ranges, metrics, grid and band, and either a design of
//! experiments (`doe:`) or an optimisation (`optimize:`).
//!
//! Parse (serde, unknown fields refused, the model file's YAML rules), then
//! validate against the model, then build: every error is bad input (exit
//! 2) naming the study file, the line and the field, e.g.
//! `study.yaml:4:11: parameters[0].path: unknown parameter ... (did you mean ...)`.
//! Values are SI; a parameter given by `scale: [lo, hi]` is varied by
//! factors of its base value (design tables then hold factors for it).

use crate::error::{CliError, Result};
use crate::grid::{Band, Grid};
use serde::Deserialize;
use shake_core::model_file::{parse_yaml, Locations};
use shake_core::study::doe::MAX_DESIGNS;
use shake_core::study::optimize::{Constraint, Method, Objective};
use shake_core::study::{Metric, Parameter, Study};
use shake_core::{Model, ModelError};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Largest study file read, bytes.
pub const MAX_STUDY_FILE_BYTES: u64 = 1024 * 1024;

/// Largest design table read, bytes (64 MiB).
pub const MAX_TABLE_BYTES: u64 = 64 * 1024 * 1024;

/// Default levels per parameter of a full factorial.
pub const DEFAULT_LEVELS: usize = 3;

/// The default grid, Hz (that of `shake-cli run`).
pub const DEFAULT_GRID: &str = "0.5:30:0.05";

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct StudyFile {
    parameters: Vec<ParamFile>,
    #[serde(default)]
    metrics: Vec<String>,
    #[serde(default)]
    grid: Option<String>,
    #[serde(default)]
    band: Option<String>,
    #[serde(default)]
    doe: Option<DoeFile>,
    #[serde(default)]
    optimize: Option<OptimizeFile>,
    #[serde(default)]
    sensitivity: Option<bool>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ParamFile {
    path: String,
    #[serde(default)]
    lo: Option<f64>,
    #[serde(default)]
    hi: Option<f64>,
    #[serde(default)]
    scale: Option<[f64; 2]>,
    #[serde(default)]
    levels: Option<usize>,
}

/// `doe:` is `full_factorial`, or a mapping with exactly one of
/// `full_factorial: {}`, `latin_hypercube: {n, seed}`, `table: FILE`.
#[derive(Debug)]
enum DoeFile {
    FullFactorial,
    LatinHypercube(LhsFile),
    Table(String),
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct DoeMap {
    #[serde(default)]
    full_factorial: Option<Empty>,
    #[serde(default)]
    latin_hypercube: Option<LhsFile>,
    #[serde(default)]
    table: Option<String>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Empty {}

const DOE_KINDS: &str = "`full_factorial`, `latin_hypercube: {n, seed}` or `table: FILE.csv`";

impl<'de> Deserialize<'de> for DoeFile {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        struct V;
        impl<'de> serde::de::Visitor<'de> for V {
            type Value = DoeFile;
            fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                write!(f, "{DOE_KINDS}")
            }
            fn visit_str<E: serde::de::Error>(self, v: &str) -> std::result::Result<DoeFile, E> {
                match v {
                    "full_factorial" => Ok(DoeFile::FullFactorial),
                    _ => Err(E::custom(format!(
                        "unknown design `{v}`: expected {DOE_KINDS}"
                    ))),
                }
            }
            fn visit_map<A: serde::de::MapAccess<'de>>(
                self,
                map: A,
            ) -> std::result::Result<DoeFile, A::Error> {
                use serde::de::Error;
                let m = DoeMap::deserialize(serde::de::value::MapAccessDeserializer::new(map))?;
                match (m.full_factorial, m.latin_hypercube, m.table) {
                    (Some(_), None, None) => Ok(DoeFile::FullFactorial),
                    (None, Some(l), None) => Ok(DoeFile::LatinHypercube(l)),
                    (None, None, Some(t)) => Ok(DoeFile::Table(t)),
                    _ => Err(A::Error::custom(format!("give exactly one of {DOE_KINDS}"))),
                }
            }
        }
        d.deserialize_any(V)
    }
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct LhsFile {
    n: usize,
    #[serde(default)]
    seed: u64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ObjectiveFile {
    #[serde(default)]
    min: Option<String>,
    #[serde(default)]
    max: Option<String>,
}

#[derive(Debug, Deserialize)]
#[serde(untagged)]
enum BoundsFile {
    Pair([f64; 2]),
    Sides(SidesFile),
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SidesFile {
    #[serde(default)]
    min: Option<f64>,
    #[serde(default)]
    max: Option<f64>,
}

#[derive(Debug, Clone, Copy, Deserialize, PartialEq)]
#[serde(rename_all = "snake_case")]
enum MethodFile {
    Gradient,
    DifferentialEvolution,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct OptimizeFile {
    objective: ObjectiveFile,
    #[serde(default)]
    constraints: BTreeMap<String, BoundsFile>,
    method: MethodFile,
    #[serde(default)]
    seed: u64,
    #[serde(default)]
    population: Option<usize>,
    #[serde(default)]
    generations: Option<usize>,
}

/// How a parameter varies.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Range {
    /// Absolute SI bounds.
    Absolute(f64, f64),
    /// Factors of the base value.
    Scale(f64, f64),
    /// No range (only with a design table, which gives SI values).
    None,
}

/// One parameter of the study, validated.
#[derive(Debug, Clone)]
pub struct ParamSpec {
    /// Its path.
    pub path: String,
    /// Its range.
    pub range: Range,
    /// Full-factorial levels.
    pub levels: usize,
}

/// What the study does.
#[derive(Debug, Clone)]
pub enum Plan {
    /// Full factorial over the ranges.
    FullFactorial,
    /// Latin hypercube.
    LatinHypercube {
        /// Designs.
        n: usize,
        /// Seed.
        seed: u64,
    },
    /// A design table file (path resolved against the study file's folder).
    Table(PathBuf),
    /// Optimisation.
    Optimize {
        /// Objective.
        objective: Objective,
        /// Constraints on metrics.
        constraints: Vec<Constraint>,
        /// Method.
        method: Method,
    },
}

/// A validated study file with its study.
pub struct Spec {
    /// The study (metrics: the listed ones, then those of the objective and
    /// constraints not listed).
    pub study: Study,
    /// The parameters, in study order.
    pub params: Vec<ParamSpec>,
    /// What to run.
    pub plan: Plan,
    /// Sensitivities at the base (DOE) or best (optimisation) design.
    pub sensitivity: bool,
    /// The grid.
    pub grid: Grid,
    /// The band.
    pub band: Band,
}

impl Spec {
    /// The SI bounds of each parameter (factors times the base value for
    /// `scale`); `None` when a parameter has no range.
    pub fn bounds(&self) -> Option<Vec<(f64, f64)>> {
        let base = self.study.base_values();
        self.params
            .iter()
            .zip(base)
            .map(|(p, b)| match p.range {
                Range::Absolute(lo, hi) => Some((lo, hi)),
                Range::Scale(lo, hi) => {
                    let (a, c) = (lo * b, hi * b);
                    Some((a.min(c), a.max(c)))
                }
                Range::None => None,
            })
            .collect()
    }

    /// The bounds in each parameter's own units (factors for `scale`).
    pub fn own_bounds(&self) -> Option<Vec<(f64, f64)>> {
        self.params
            .iter()
            .map(|p| match p.range {
                Range::Absolute(lo, hi) | Range::Scale(lo, hi) => Some((lo, hi)),
                Range::None => None,
            })
            .collect()
    }

    /// SI designs from designs in each parameter's own units, in place.
    pub fn to_si(&self, designs: &mut [f64]) {
        let base = self.study.base_values();
        let n = self.params.len();
        for row in designs.chunks_exact_mut(n) {
            for (j, p) in self.params.iter().enumerate() {
                if matches!(p.range, Range::Scale(..)) {
                    row[j] *= base[j];
                }
            }
        }
    }
}

/// Error at `path` of the study file `source`, located in `text`.
fn at(source: &str, locations: &Locations, path: &str, message: impl Into<String>) -> CliError {
    let mut e = ModelError::new(path, message);
    if let Some((line, column)) = locations.find(path) {
        e.line = Some(line);
        e.column = Some(column);
    }
    CliError::model(source, &e)
}

/// Reads and validates the study file at `path` against `model`.
pub fn read(path: &Path, model: &Model) -> Result<Spec> {
    let shown = path.display().to_string();
    let text = crate::table_file::read_text(path, &shown, MAX_STUDY_FILE_BYTES)?;
    let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
    parse(&text, &shown, &dir, model)
}

/// Validates study text `text` (from `source`, tables relative to `dir`).
pub fn parse(text: &str, source: &str, dir: &Path, model: &Model) -> Result<Spec> {
    let file: StudyFile = parse_yaml(text).map_err(|e| CliError::model(source, &e))?;
    // Positions are read (a second YAML pass) only when an error needs one.
    let loc = std::cell::OnceCell::new();
    let err = |path: &str, m: String| at(source, loc.get_or_init(|| Locations::of(text)), path, m);

    if file.parameters.is_empty() {
        return Err(err(
            "parameters",
            "at least one parameter is required".into(),
        ));
    }
    let mut params = Vec::with_capacity(file.parameters.len());
    for (i, p) in file.parameters.iter().enumerate() {
        let here = |f: &str| format!("parameters[{i}].{f}");
        Parameter::parse(&p.path, model).map_err(|e| err(&here("path"), e.message))?;
        if params.iter().any(|q: &ParamSpec| q.path == p.path) {
            return Err(err(&here("path"), format!("`{}` is given twice", p.path)));
        }
        let check = |lo: f64, hi: f64, field: &str| -> Result<()> {
            if !lo.is_finite() || !hi.is_finite() {
                return Err(err(&here(field), "bounds must be finite numbers".into()));
            }
            if lo > hi {
                return Err(err(
                    &here(field),
                    format!("lower bound {lo} is above upper bound {hi}"),
                ));
            }
            Ok(())
        };
        let range = match (p.lo, p.hi, p.scale) {
            (Some(lo), Some(hi), None) => {
                check(lo, hi, "lo")?;
                Range::Absolute(lo, hi)
            }
            (None, None, Some([lo, hi])) => {
                check(lo, hi, "scale")?;
                Range::Scale(lo, hi)
            }
            (None, None, None) => Range::None,
            (Some(_), None, None) | (None, Some(_), None) => {
                return Err(err(
                    &here(if p.lo.is_some() { "lo" } else { "hi" }),
                    "give both `lo` and `hi`".into(),
                ))
            }
            _ => {
                return Err(err(
                    &here("scale"),
                    "give either `lo` and `hi` (SI) or `scale: [lo, hi]` (factors), not both"
                        .into(),
                ))
            }
        };
        let levels = p.levels.unwrap_or(DEFAULT_LEVELS);
        if levels < 2 {
            return Err(err(
                &here("levels"),
                format!("must be at least 2, got {levels}"),
            ));
        }
        params.push(ParamSpec {
            path: p.path.clone(),
            range,
            levels,
        });
    }

    // Metrics: the listed ones, then those the objective and constraints name.
    let mut names: Vec<String> = Vec::new();
    let mut canonical: Vec<String> = Vec::new();
    let mut add = |name: &str, field: &str| -> Result<usize> {
        let m = Metric::parse(name, model).map_err(|e| err(field, e.message))?;
        let c = m.name(model);
        if let Some(k) = canonical.iter().position(|x| *x == c) {
            return Ok(k);
        }
        canonical.push(c);
        names.push(name.to_string());
        Ok(names.len() - 1)
    };
    for (i, m) in file.metrics.iter().enumerate() {
        add(m, &format!("metrics[{i}]"))?;
    }
    let plan = match (&file.doe, &file.optimize) {
        (Some(_), Some(_)) => {
            return Err(err(
                "optimize",
                "give either `doe` or `optimize`, not both".into(),
            ))
        }
        (None, None) => {
            return Err(err(
                "",
                "the study needs a `doe:` or an `optimize:` section".into(),
            ))
        }
        (Some(doe), None) => match doe {
            DoeFile::FullFactorial => {
                let designs = params
                    .iter()
                    .try_fold(1usize, |n, p| n.checked_mul(p.levels))
                    .filter(|&n| n <= MAX_DESIGNS);
                if designs.is_none() {
                    return Err(err(
                        "doe",
                        format!(
                            "the full factorial of the parameters' levels has more than \
                             {MAX_DESIGNS} designs: fewer `levels`, or a latin_hypercube"
                        ),
                    ));
                }
                Plan::FullFactorial
            }
            DoeFile::LatinHypercube(l) => {
                if l.n == 0 || l.n > MAX_DESIGNS {
                    return Err(err(
                        "doe.latin_hypercube.n",
                        format!("must be 1 to {MAX_DESIGNS} designs, got {}", l.n),
                    ));
                }
                Plan::LatinHypercube {
                    n: l.n,
                    seed: l.seed,
                }
            }
            DoeFile::Table(t) => Plan::Table(dir.join(t)),
        },
        (None, Some(o)) => {
            let (name, maximize) = match (&o.objective.min, &o.objective.max) {
                (Some(m), None) => (m, false),
                (None, Some(m)) => (m, true),
                _ => {
                    return Err(err(
                        "optimize.objective",
                        "give one of `min: METRIC` or `max: METRIC`".into(),
                    ))
                }
            };
            let field = if maximize {
                "optimize.objective.max"
            } else {
                "optimize.objective.min"
            };
            let objective = Objective {
                metric: add(name, field)?,
                maximize,
            };
            let mut constraints = Vec::new();
            for (name, b) in &o.constraints {
                let field = format!("optimize.constraints.{name}");
                let metric = add(name, &field)?;
                let (lo, hi) = match *b {
                    BoundsFile::Pair([lo, hi]) => (Some(lo), Some(hi)),
                    BoundsFile::Sides(SidesFile { min, max }) => (min, max),
                };
                if lo.is_none() && hi.is_none() {
                    return Err(err(&field, "give `min`, `max` or `[min, max]`".into()));
                }
                if let (Some(lo), Some(hi)) = (lo, hi) {
                    if lo > hi {
                        return Err(err(
                            &field,
                            format!("lower bound {lo} is above upper bound {hi}"),
                        ));
                    }
                }
                if [lo, hi].into_iter().flatten().any(|v| !v.is_finite()) {
                    return Err(err(&field, "bounds must be finite numbers".into()));
                }
                constraints.push(Constraint { metric, lo, hi });
            }
            let method = match o.method {
                MethodFile::Gradient => {
                    for (f, v) in [("population", o.population), ("generations", o.generations)] {
                        if v.is_some() {
                            return Err(err(
                                &format!("optimize.{f}"),
                                "only for `method: differential_evolution`".into(),
                            ));
                        }
                    }
                    Method::Gradient
                }
                MethodFile::DifferentialEvolution => Method::differential_evolution_with(
                    o.seed,
                    params.len(),
                    o.population,
                    o.generations,
                ),
            };
            Plan::Optimize {
                objective,
                constraints,
                method,
            }
        }
    };
    if names.is_empty() {
        return Err(err("metrics", "at least one metric is required".into()));
    }
    let needs_range = !matches!(plan, Plan::Table(_));
    if needs_range {
        if let Some(i) = params.iter().position(|p| p.range == Range::None) {
            return Err(err(
                &format!("parameters[{i}]"),
                "needs a range: `lo` and `hi` (SI) or `scale: [lo, hi]` (factors)".into(),
            ));
        }
    }

    let grid =
        Grid::parse(file.grid.as_deref().unwrap_or(DEFAULT_GRID)).map_err(|m| err("grid", m))?;
    let band = file
        .band
        .as_deref()
        .map(Band::parse)
        .transpose()
        .map_err(|m| err("band", m))?;
    let band = grid.peak_band(band).map_err(|m| err("band", m))?;
    let paths: Vec<&str> = params.iter().map(|p| p.path.as_str()).collect();
    let metric_refs: Vec<&str> = names.iter().map(String::as_str).collect();
    let study = Study::new(model, &paths, &metric_refs, &grid.points(), band.tuple())
        .map_err(|e| CliError::Input(format!("{source}: {e}")))?;
    Ok(Spec {
        study,
        params,
        plan,
        sensitivity: file.sensitivity.unwrap_or(true),
        grid,
        band,
    })
}
