//! Built-in example models, embedded in the crate so everything runs without
//! a file: `sedan-hem` (14 DOF, a hydraulic mount on the right) and
//! `sedan-rubber` (the same car with that mount's main rubber only, 13 DOF).

use crate::error::ArgumentError;
use crate::model::Model;

/// Names of the built-in models.
pub const EXAMPLES: [&str; 2] = ["sedan-hem", "sedan-rubber"];

/// The YAML text of a built-in model.
pub fn example_yaml(name: &str) -> Option<&'static str> {
    match name {
        "sedan-hem" => Some(include_str!("sedan-hem.yaml")),
        "sedan-rubber" => Some(include_str!("sedan-rubber.yaml")),
        _ => None,
    }
}

/// The one error for an unknown built-in model name: it lists the names.
pub fn unknown_example(name: &str) -> ArgumentError {
    ArgumentError::new(
        "example",
        format!(
            "no built-in model named `{name}`; built-in models: {}",
            EXAMPLES.join(", ")
        ),
    )
}

impl Model {
    /// A built-in model by name (see [`EXAMPLES`]); [`unknown_example`]'s
    /// error for any other name.
    pub fn example(name: &str) -> Result<Model, ArgumentError> {
        let text = example_yaml(name).ok_or_else(|| unknown_example(name))?;
        Ok(Model::from_yaml_str(text).expect("built-in models are valid"))
    }
}
