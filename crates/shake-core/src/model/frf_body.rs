//! The model file's body known by its FRFs (`body.frf`, `body.interface`,
//! `body.receivers`, `body.microphones`, `body.road`), validated: every
//! mount and link has its interface point, receivers are named, the road inputs are the model's
//! wheels, all or none. The file itself is read when a coupled analysis
//! asks for it ([`crate::substructure::read_body`]).

use crate::error::ModelError;
use crate::model_file::{BodyFile, PointName};
use indexmap::IndexMap;
use std::path::PathBuf;

/// The FRF file of the body and its points.
#[derive(Debug, Clone, PartialEq)]
pub struct FrfBody {
    /// The file (absolute when the model was read from a file).
    pub file: PathBuf,
    /// Each mount's, then each link's, point in the file (model order).
    pub interface: Vec<(String, String)>,
    /// Each receiver and its point (vertical), in file order.
    pub receivers: Vec<(String, String)>,
    /// Each microphone and its point (sound pressure), in file order.
    pub microphones: Vec<(String, String)>,
    /// Each wheel and the point of its road input, in the model's wheel
    /// order; empty: engine inputs only.
    pub road: Vec<(String, String)>,
    /// An FRF given one way stands for both.
    pub reciprocal: bool,
}

fn bad(path: impl Into<String>, message: impl Into<String>) -> ModelError {
    ModelError::new(path, message)
}

/// `body`'s FRF part, for a model whose mounts, links and wheels are
/// `connectors` and `wheels` (names, in model order); `in_directory`: the
/// model was read from a file, whose directory a relative path is in.
pub fn validate(
    body: &BodyFile,
    connectors: &[&str],
    wheels: &[&str],
    in_directory: bool,
) -> Result<Option<FrfBody>, ModelError> {
    let Some(file) = &body.frf else {
        for (given, field) in [
            (!body.interface.is_empty(), "interface"),
            (!body.receivers.is_empty(), "receivers"),
            (!body.microphones.is_empty(), "microphones"),
            (!body.road.is_empty(), "road"),
            (body.reciprocal, "reciprocal"),
        ] {
            if given {
                return Err(bad(
                    format!("body.{field}"),
                    "belongs to a body given by its FRFs: give the file as body.frf",
                ));
            }
        }
        return Ok(None);
    };
    if file.trim().is_empty() {
        return Err(bad("body.frf", "the FRF file's path is empty"));
    }
    if std::path::Path::new(file).is_relative() && !in_directory {
        return Err(bad(
            "body.frf",
            format!(
                "`{file}` is a relative path, and this model was not read from a file, so there \
                 is no directory to resolve it in: give an absolute path, or read the model \
                 from its file"
            ),
        ));
    }
    let points = |field: &str,
                  map: &IndexMap<String, PointName>,
                  names: &[&str],
                  what: &str|
     -> Result<Vec<(String, String)>, ModelError> {
        if let Some(unknown) = map.keys().find(|k| !names.contains(&k.as_str())) {
            return Err(bad(
                format!("body.{field}.{unknown}"),
                format!(
                    "the model has no {what} `{unknown}` (it has: {})",
                    names.join(", ")
                ),
            ));
        }
        Ok(names
            .iter()
            .filter_map(|n| map.get(*n).map(|p| (n.to_string(), p.0.clone())))
            .collect())
    };
    let interface = points("interface", &body.interface, connectors, "mount or link")?;
    if interface.len() != connectors.len() {
        let missing: Vec<&str> = connectors
            .iter()
            .copied()
            .filter(|c| !body.interface.contains_key(*c))
            .collect();
        return Err(bad(
            "body.interface",
            format!(
                "every mount and link needs its point in the FRF file: {} missing",
                missing.join(", ")
            ),
        ));
    }
    if body.receivers.is_empty() && body.microphones.is_empty() {
        return Err(bad(
            "body.receivers",
            "name at least one receiver (a seat track, the steering wheel) or microphone and its \
             point",
        ));
    }
    if let Some(twice) = body
        .microphones
        .keys()
        .find(|k| body.receivers.contains_key(*k))
    {
        return Err(bad(
            format!("body.microphones.{twice}"),
            format!("`{twice}` is a receiver too: give each receiver and microphone its own name"),
        ));
    }
    let named = |map: &IndexMap<String, PointName>| -> Vec<(String, String)> {
        map.iter().map(|(n, p)| (n.clone(), p.0.clone())).collect()
    };
    let (receivers, microphones) = (named(&body.receivers), named(&body.microphones));
    let road = points("road", &body.road, wheels, "wheel")?;
    if !road.is_empty() && road.len() != wheels.len() {
        return Err(bad(
            "body.road",
            format!(
                "give the road input under every wheel ({}) or none",
                wheels.join(", ")
            ),
        ));
    }
    Ok(Some(FrfBody {
        file: PathBuf::from(file),
        interface,
        receivers,
        microphones,
        road,
        reciprocal: body.reciprocal,
    }))
}
