//! `shake-cli export MODEL --nastran FILE.bdf`: the model's mounts and links
//! as a Nastran bulk-data include ([`shake_core::exchange::nastran`]), at
//! an operating point when asked. FILE follows the single-file rule
//! ([`crate::output::single_file`]); the deck is formed whole, every check
//! passed, before FILE is touched.

use super::load_model_at;
use crate::args::ExportArgs;
use crate::error::{printable, CliError, Result};
use crate::output::single_file::{self, Destination};
use shake_core::exchange::nastran::{bulk_data, NastranOptions};

/// Runs `shake-cli export`.
pub fn export(args: &ExportArgs) -> Result<String> {
    let destination = single_file::destination(&args.nastran, "--nastran")?;
    let loaded = load_model_at(&args.model, &args.operating_point)?;
    let options = NastranOptions {
        frequency_hz: args.freq.points(),
        id_offset: args.id_offset,
    };
    let deck = bulk_data(&loaded.model, &options)
        .map_err(|e| CliError::Input(format!("{}: --nastran: {e}", loaded.source)))?;
    let mut s = String::new();
    match destination {
        Destination::Stdout => s = deck,
        Destination::File(target) => {
            single_file::write_atomic(&target, deck.as_bytes())?;
            let n = loaded.model.mounts().len() + loaded.model.links().len();
            loaded.write_operating_point(&mut s);
            outln!(
                s,
                "wrote {}: {n} CBUSH elements (mounts and links of `{}`), tables at {} frequencies",
                printable(&args.nastran.display().to_string()),
                printable(loaded.model.name()),
                args.freq.len()
            );
        }
    }
    Ok(s)
}
