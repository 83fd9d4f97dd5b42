//! Built-in example models, embedded in the crate so everything runs without
//! a file: `sedan-hem` (14 DOF, a hydraulic mount on the right) and
//! `sedan-rubber` (the same car with that mount's main rubber only, 13 DOF).

use crate::error::ArgumentError;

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
