//! `load_cases[i]`: the serde mirror of a named static load case
//! (the repository's docs/statics.md): the acceleration field, a torque about
//! the crank axis and forces at powertrain points. Checked on validation.

use super::number;
use serde::{Deserialize, Serialize};

/// `load_cases[i]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LoadCaseFile {
    /// Unique among the load cases.
    pub name: String,
    /// Whether the case includes the powertrain's weight (1 g along -Z);
    /// default true. Left out when `acceleration` is given.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gravity: Option<bool>,
    /// m/s^2, VCS: the acceleration field instead of gravity (braking,
    /// cornering: braking at 0.6 g is `[-6.0, 0.0, -9.81]`, every mass pushed forward, -X).
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "number::optional_array"
    )]
    pub acceleration: Option<[f64; 3]>,
    /// N m: a torque on the powertrain about `powertrain.crank_axis`
    /// (positive along it; the engine's torque times the gear ratio).
    #[serde(default, deserialize_with = "number::number")]
    pub torque: f64,
    /// Forces on the powertrain at its points.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub forces: Vec<PointForceFile>,
}

/// `load_cases[i].forces[j]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PointForceFile {
    /// m, VCS: the powertrain point.
    #[serde(deserialize_with = "number::array")]
    pub at: [f64; 3],
    /// N, VCS.
    #[serde(deserialize_with = "number::array")]
    pub force: [f64; 3],
}
