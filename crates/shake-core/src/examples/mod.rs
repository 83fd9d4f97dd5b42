//! Built-in example models, embedded in the crate so everything runs without
//! a file: `sedan-hem` (14 DOF, a hydraulic mount on the right) and
//! `sedan-rubber` (the same car with that mount's main rubber only, 13 DOF),
//! whose rubber is viscously damped as in the paper the model follows; and
//! the same pair with the rubber damped as rubber is, by a loss factor of
//! 0.12 (`sedan-hem-hysteretic`, `sedan-rubber-hysteretic`); and
//! `sedan-hem-i4`, `sedan-hem` with its inline-four engine given by the
//! crank train (an `engine:` excitation). Which mount
//! system is better depends on that choice (see the section "Rubber
//! damping" of the repository's docs/theory.md).

use crate::error::ArgumentError;

/// Names of the built-in models.
pub const EXAMPLES: [&str; 5] = [
    "sedan-hem",
    "sedan-rubber",
    "sedan-hem-hysteretic",
    "sedan-rubber-hysteretic",
    "sedan-hem-i4",
];

/// The YAML text of a built-in model.
pub fn example_yaml(name: &str) -> Option<&'static str> {
    match name {
        "sedan-hem" => Some(include_str!("sedan-hem.yaml")),
        "sedan-rubber" => Some(include_str!("sedan-rubber.yaml")),
        "sedan-hem-hysteretic" => Some(include_str!("sedan-hem-hysteretic.yaml")),
        "sedan-rubber-hysteretic" => Some(include_str!("sedan-rubber-hysteretic.yaml")),
        "sedan-hem-i4" => Some(include_str!("sedan-hem-i4.yaml")),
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
