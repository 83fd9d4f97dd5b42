//! `shake-cli example [NAME]`: a built-in model's YAML, or the list of them.

use crate::args::ExampleArgs;
use crate::error::{CliError, Result};
use shake_core::{example_yaml, Model, EXAMPLES};

/// Runs `shake-cli example`.
pub fn example(args: &ExampleArgs) -> Result<String> {
    let mut out = String::new();
    match &args.name {
        Some(name) => {
            let yaml = example_yaml(name).ok_or_else(|| {
                CliError::Input(format!(
                    "unknown built-in model `{name}`; built-in models: {}",
                    EXAMPLES.join(", ")
                ))
            })?;
            out.push_str(yaml);
            if !yaml.ends_with('\n') {
                outln!(out);
            }
        }
        None => {
            outln!(
                out,
                "built-in models (use as `example:NAME`, or `shake-cli example NAME > my.yaml`):"
            );
            let w = EXAMPLES.iter().map(|n| n.len()).max().unwrap_or(0);
            for name in EXAMPLES {
                let description = Model::example(name)
                    .ok()
                    .and_then(|m| m.file().description.clone())
                    .unwrap_or_default();
                outln!(out, "  {name:<w$}  {description}");
            }
        }
    }
    Ok(out)
}
