//! `excitations[i].engine`: the serde mirror of an engine given by its
//! crank train (the repository's docs/excitation.md, "An engine from its
//! geometry"). Counts and lists are read as numbers and checked on
//! validation (whole numbers, lengths, ranges), so a unit conversion that
//! rewrites numbers never changes their meaning.

use super::number;
use serde::de::{self, Deserializer, SeqAccess, Visitor};
use serde::{Deserialize, Serialize};
use std::fmt;

/// How the cylinders stand around the crank axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum EngineLayout {
    /// All cylinders along `cylinder_axis`.
    #[default]
    Inline,
    /// Two banks `bank_angle_deg` apart, `cylinder_axis` their bisector;
    /// odd cylinders (1, 3, ...) on bank A at `+bank_angle_deg / 2` about
    /// the crank axis (the bank a crank pin reaches first from the
    /// bisector), even ones on bank B at `-bank_angle_deg / 2`; cylinders
    /// 1 and 2 share the first throw, 3 and 4 the next.
    V,
    /// Two opposed banks (a V of 180 deg).
    Flat,
}

/// `excitations[i].engine`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EngineFile {
    /// Number of cylinders (a whole number, 1 to 24).
    #[serde(deserialize_with = "number::number")]
    pub cylinders: f64,
    /// Inline (default), V or flat.
    #[serde(default)]
    pub layout: EngineLayout,
    /// deg, the angle between the two banks of a V (0 < angle < 180).
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "number::optional_number"
    )]
    pub bank_angle_deg: Option<f64>,
    /// deg, each cylinder's crank-pin angle about the crank axis (in the
    /// direction of rotation) at crank angle 0, from `cylinder_axis`; one
    /// per cylinder (cylinders of a V sharing a pin repeat its angle).
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "number::optional_list"
    )]
    pub crank_angles_deg: Option<Vec<f64>>,
    /// The cylinders (1-based) in the order they fire, for an evenly firing
    /// four-stroke engine: sets the crank-pin angles instead of
    /// `crank_angles_deg`.
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "number::optional_list"
    )]
    pub firing_order: Option<Vec<f64>>,
    /// m, the piston's stroke (twice the crank radius); or `crank_radius`.
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "number::optional_number"
    )]
    pub stroke: Option<f64>,
    /// m, the crank radius; or `stroke`.
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "number::optional_number"
    )]
    pub crank_radius: Option<f64>,
    /// m, the con-rod's length between its eyes.
    #[serde(deserialize_with = "number::number")]
    pub con_rod_length: f64,
    /// kg per cylinder: piston, pin, rings and the con-rod's small-end share.
    #[serde(deserialize_with = "number::number")]
    pub reciprocating_mass: f64,
    /// kg per cylinder at the crank radius: the crank pin, the con-rod's
    /// big-end share and the crank webs' unbalance, net of the crank's own
    /// counterweights when they are not given as `balance_masses`.
    #[serde(default, deserialize_with = "number::number")]
    pub rotating_mass: f64,
    /// m, the distance between neighbouring crank throws along the crank
    /// axis (a V's two cylinders on one throw share its position).
    #[serde(default, deserialize_with = "number::number")]
    pub cylinder_spacing: f64,
    /// VCS direction of the cylinders (a V's or flat engine's bank
    /// bisector); default +Z, made perpendicular to the crank axis.
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "number::optional_array"
    )]
    pub cylinder_axis: Option<[f64; 3]>,
    /// m, VCS: the crank's centre (on the crank axis, midway between the
    /// outer throws); default the powertrain CoG.
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "number::optional_array"
    )]
    pub at: Option<[f64; 3]>,
    /// Counterweights and balance-shaft masses, each turning about the
    /// crank axis at a multiple of the crank speed.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub balance_masses: Vec<BalanceMassFile>,
    /// The gas torque on the crankshaft, one entry per engine order.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub gas_torque: Vec<GasTorqueFile>,
}

/// `excitations[i].engine.balance_masses[j]`: a mass turning about the
/// crank axis.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BalanceMassFile {
    /// kg.
    #[serde(deserialize_with = "number::number")]
    pub mass: f64,
    /// m, its centre's distance from the axis it turns about.
    #[serde(deserialize_with = "number::number")]
    pub radius: f64,
    /// deg, its angle about the crank axis at crank angle 0, from
    /// `cylinder_axis`.
    #[serde(default, deserialize_with = "number::number")]
    pub angle_deg: f64,
    /// Its speed as a multiple of the crank's: 1 a counterweight, 2 a
    /// second-order balance shaft, negative against the crank's rotation.
    #[serde(default = "one", deserialize_with = "number::number")]
    pub speed: f64,
    /// m, its position along the crank axis from the crank's centre.
    #[serde(default, deserialize_with = "number::number")]
    pub position: f64,
}

fn one() -> f64 {
    1.0
}

/// `excitations[i].engine.gas_torque[j]`: the gas torque on the
/// crankshaft at one engine order.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GasTorqueFile {
    /// The engine order (finite, > 0; half orders for a four-stroke's cycle).
    #[serde(deserialize_with = "number::number")]
    pub order: f64,
    /// N m: one amplitude at every rpm, or one per entry of `rpm`.
    pub amplitude: GasAmplitudeFile,
    /// rpm of a table: strictly increasing, > 0, one per amplitude.
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "number::optional_list"
    )]
    pub rpm: Option<Vec<f64>>,
    /// deg, its phase at the order relative to cylinder 1's top dead centre
    /// (crank angle 0).
    #[serde(default, deserialize_with = "number::number")]
    pub phase_deg: f64,
}

/// A gas-torque amplitude: one number or a list (a table with `rpm`).
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum GasAmplitudeFile {
    /// N m at every rpm.
    Constant(f64),
    /// N m at each of `rpm`.
    Table(Vec<f64>),
}

struct AmplitudeVisitor;

impl<'de> Visitor<'de> for AmplitudeVisitor {
    type Value = GasAmplitudeFile;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        write!(f, "an amplitude in N m, or a list of them (one per `rpm`)")
    }
    fn visit_f64<E: de::Error>(self, v: f64) -> Result<Self::Value, E> {
        Ok(GasAmplitudeFile::Constant(v))
    }
    fn visit_i64<E: de::Error>(self, v: i64) -> Result<Self::Value, E> {
        Ok(GasAmplitudeFile::Constant(v as f64))
    }
    fn visit_u64<E: de::Error>(self, v: u64) -> Result<Self::Value, E> {
        Ok(GasAmplitudeFile::Constant(v as f64))
    }
    fn visit_seq<A: SeqAccess<'de>>(self, seq: A) -> Result<Self::Value, A::Error> {
        number::list_in_seq(seq).map(GasAmplitudeFile::Table)
    }
}

impl<'de> Deserialize<'de> for GasAmplitudeFile {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_any(AmplitudeVisitor)
    }
}
