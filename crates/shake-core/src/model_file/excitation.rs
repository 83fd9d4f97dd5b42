//! `excitations[i]`: the serde mirror of one engine excitation, a unit
//! torque about an axis or a unit force along a direction at a point of the
//! powertrain (the repository's docs/excitation.md). Rules (a direction not zero, `at` only
//! for a force, names unique among the inputs) are checked on validation.

use super::engine::EngineFile;
use super::number;
use serde::de::{self, Deserializer, SeqAccess, Visitor};
use serde::ser::{SerializeSeq, Serializer};
use serde::{Deserialize, Serialize};
use std::fmt;

/// The word for "about the crank axis" in `torque: crank`.
pub const CRANK: &str = "crank";

/// `excitations[i]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ExcitationFile {
    /// Unique among the inputs (wheels and excitations); the input's name.
    pub name: String,
    /// A unit torque (N m) about this axis through the powertrain CoG.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub torque: Option<TorqueAxisFile>,
    /// A unit force (N) along this VCS direction.
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "number::optional_array"
    )]
    pub force: Option<[f64; 3]>,
    /// m, VCS: the powertrain point the force acts at; default its CoG.
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "number::optional_array"
    )]
    pub at: Option<[f64; 3]>,
    /// An engine given by its crank train: the forces and moments its
    /// moving parts and gas torque put on the powertrain, order by order
    /// (six inputs, `<name>.fx` .. `<name>.mz`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub engine: Option<EngineFile>,
}

/// `excitations[i].torque`: `crank` (the axis `powertrain.crank_axis`) or
/// `[ex, ey, ez]`, a VCS direction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TorqueAxisFile {
    /// About the crank axis.
    Crank,
    /// About this VCS direction (any length but zero).
    Axis([f64; 3]),
}

impl Serialize for TorqueAxisFile {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            TorqueAxisFile::Crank => s.serialize_str(CRANK),
            TorqueAxisFile::Axis(v) => {
                let mut seq = s.serialize_seq(Some(3))?;
                for x in v {
                    seq.serialize_element(x)?;
                }
                seq.end()
            }
        }
    }
}

struct TorqueVisitor;

impl<'de> Visitor<'de> for TorqueVisitor {
    type Value = TorqueAxisFile;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        write!(f, "`{CRANK}` or an axis [ex, ey, ez]")
    }
    fn visit_str<E: de::Error>(self, v: &str) -> Result<TorqueAxisFile, E> {
        if v == CRANK {
            Ok(TorqueAxisFile::Crank)
        } else {
            Err(E::custom(format!(
                "expected `{CRANK}` or an axis [ex, ey, ez], got \"{v}\""
            )))
        }
    }
    fn visit_seq<A: SeqAccess<'de>>(self, seq: A) -> Result<TorqueAxisFile, A::Error> {
        number::array_in_seq::<A, 3>(seq).map(TorqueAxisFile::Axis)
    }
}

impl<'de> Deserialize<'de> for TorqueAxisFile {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_any(TorqueVisitor)
    }
}
