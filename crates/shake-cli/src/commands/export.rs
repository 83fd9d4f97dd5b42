//! `shake-cli export MODEL --nastran FILE.bdf --adams DIR`: the model's
//! mounts and links as a Nastran bulk-data include
//! ([`shake_core::exchange::nastran`]) and as Adams bushing property files
//! ([`shake_core::exchange::adams`]), at an operating point when asked.
//! FILE follows the single-file rule ([`crate::output::single_file`]), DIR
//! the output-directory rule ([`crate::output::OutputDir`]); every file is
//! formed whole, every check passed, before anything is touched.

use super::load_model_at;
use crate::args::ExportArgs;
use crate::error::{printable, CliError, Result};
use crate::output::format::{field, Num};
use crate::output::names::file_stem;
use crate::output::single_file::{self, Destination};
use crate::output::OutputDir;
use shake_core::exchange::adams::{bushing_files, AdamsOptions, PropertyFile};
use shake_core::exchange::nastran::{bulk_data, NastranOptions};
use std::fmt::Write as _;

/// Header of `bushings.csv`.
pub const BUSHINGS_HEADER: &str = "element,kind,file,i_x_m,i_y_m,i_z_m,j_x_m,j_y_m,j_z_m,\
x_axis_x,x_axis_y,x_axis_z,y_axis_x,y_axis_y,y_axis_z,z_axis_x,z_axis_y,z_axis_z";

/// Runs `shake-cli export`.
pub fn export(args: &ExportArgs) -> Result<String> {
    let destination = match &args.nastran {
        Some(path) => Some(single_file::destination(path, "--nastran")?),
        None => None,
    };
    let loaded = load_model_at(&args.model, &args.operating_point)?;
    let model = &loaded.model;
    let refused = |flag: &str, e: shake_core::ArgumentError| {
        CliError::Input(format!("{}: {flag}: {e}", loaded.source))
    };
    // Everything is formed (and checked) before anything is written.
    let deck = match &destination {
        Some(_) => {
            let options = NastranOptions {
                frequency_hz: args.freq.points(),
                id_offset: args.id_offset,
            };
            Some(bulk_data(model, &options).map_err(|e| refused("--nastran", e))?)
        }
        None => None,
    };
    let adams = match &args.adams {
        Some(dir) => {
            let options = AdamsOptions { at_hz: args.at_hz };
            let files = bushing_files(model, &options).map_err(|e| refused("--adams", e))?;
            Some((dir, files))
        }
        None => None,
    };

    let mut s = String::new();
    let mut closing = Vec::new();
    if let Some((dir, files)) = adams {
        let mut out = OutputDir::create(dir, "export", &loaded.inputs)?;
        let names: Vec<String> = files.iter().map(bus_file).collect();
        for (file, name) in files.iter().zip(&names) {
            out.write_bytes(name, file.text.as_bytes())?;
        }
        out.write_bytes("bushings.csv", bushings_csv(&files, &names).as_bytes())?;
        let header = [
            loaded.model_line(),
            match args.at_hz {
                Some(f) => format!("Adams bushings linear at {} Hz", Num(f)),
                None => "Adams bushings: static rates and viscous damping".into(),
            },
        ];
        closing.push(out.finish(&header)?);
    }
    match (destination, deck) {
        (Some(Destination::Stdout), Some(deck)) => s = deck,
        (Some(Destination::File(target)), Some(deck)) => {
            single_file::write_atomic(&target, deck.as_bytes())?;
            let n = model.mounts().len() + model.links().len();
            let shown = args.nastran.as_deref().unwrap_or(&target);
            loaded.write_operating_point(&mut s);
            outln!(
                s,
                "wrote {}: {n} CBUSH elements (mounts and links of `{}`), tables at {} frequencies",
                printable(&shown.display().to_string()),
                printable(model.name()),
                args.freq.len()
            );
        }
        _ => {}
    }
    // Standard output holding the deck is data: no summary line in it.
    let deck_on_stdout = args
        .nastran
        .as_deref()
        .is_some_and(|p| p.as_os_str() == "-");
    if !deck_on_stdout {
        for line in closing {
            outln!(s, "{line}");
        }
    }
    Ok(s)
}

/// The file name of a property file: `mount_<name>.bus` or `link_<name>.bus`.
fn bus_file(file: &PropertyFile) -> String {
    format!("{}_{}.bus", file.kind, file_stem(&file.element))
}

/// `bushings.csv`: per element (mounts, then links, as the files) its
/// name, kind, file, I (powertrain) and J (body) points (VCS, m) and the
/// bushing's x, y, z axes (unit vectors, VCS).
fn bushings_csv(files: &[PropertyFile], names: &[String]) -> String {
    let mut s = format!("{BUSHINGS_HEADER}\n");
    for (f, name) in files.iter().zip(names) {
        let _ = write!(s, "{},{},{}", field(&f.element), f.kind, field(name));
        let (i, j) = (f.powertrain_point.iter(), f.body_point.iter());
        for v in i.chain(j).chain(f.axes.iter()) {
            let _ = write!(s, ",{}", Num(*v));
        }
        s.push('\n');
    }
    s
}
