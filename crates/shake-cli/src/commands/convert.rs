//! `shake-cli convert IN OUT`: writes the model as shake understood it — SI
//! units, the VCS (X rearward, Y right, Z up), inertia about the CoG, mount
//! axes as u and w — as a model file that reads back to an equal model.
//! OUT follows the single-file rule ([`crate::output::single_file`]): `-`
//! is standard output, a missing or regular file (or a link to one) is
//! replaced atomically with its mode kept, anything else is refused; never
//! when IN is bad, and never over IN itself. IN `-` is standard input.

use super::load_model;
use crate::args::ConvertArgs;
use crate::error::{printable, CliError, Result};
use crate::output::single_file::{self, Destination};
use std::path::Path;

/// The converted file's header: what it is, in comment lines.
pub fn header(source: &str, notes: &[shake_core::Note]) -> String {
    let mut s = format!(
        "# {} converted by shake-cli convert: units SI (m, kg, N, s), frame VCS (X rearward,\n\
         # Y right, Z up), inertia about the CoG with ixy = integral(x y dm), mount axes as u and w.\n",
        printable(source)
    );
    for n in notes {
        s.push_str(&format!("# note: {}\n", printable(&n.to_string())));
    }
    s
}

/// Whether `a` and `b` name the same existing file.
fn same_file(a: &Path, b: &Path) -> bool {
    match (a.canonicalize(), b.canonicalize()) {
        (Ok(a), Ok(b)) => a == b,
        _ => false,
    }
}

/// Runs `shake-cli convert`.
pub fn convert(args: &ConvertArgs) -> Result<String> {
    let out = &args.out;
    // Checked before the model is read: a path shake may not write is
    // refused whatever IN holds.
    let destination = single_file::destination(out, "OUT")?;
    if let Destination::File(target) = &destination {
        if args.model != "-" && same_file(Path::new(&args.model), target) {
            return Err(CliError::Input(format!(
                "OUT {} is the input model file: convert never overwrites its input, give another path",
                printable(&out.display().to_string())
            )));
        }
    }
    let loaded = load_model(&args.model)?;
    let text = header(&loaded.source, loaded.model.notes()) + &loaded.model.to_yaml_string();
    let mut s = String::new();
    match destination {
        Destination::Stdout => {
            // Standard output is the file: the notes go to standard error.
            for n in loaded.model.notes() {
                crate::quiet::warn(&format!("note: {n}"));
            }
            s = text;
        }
        Destination::File(target) => {
            single_file::write_atomic(&target, text.as_bytes())?;
            for n in loaded.model.notes() {
                outln!(s, "note: {}", printable(&n.to_string()));
            }
            outln!(
                s,
                "wrote {} (SI units, VCS)",
                printable(&out.display().to_string())
            );
        }
    }
    Ok(s)
}
