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
    super::note_rigid_body(&loaded, "the exported decks");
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

    let body_frf = match &args.body_frf {
        Some(path) => {
            let target = single_file::destination(path, "--body-frf")?;
            Some((
                target,
                body_frf_table(model, &args.freq.points())
                    .map_err(|e| CliError::Input(format!("{}: --body-frf: {e}", loaded.source)))?,
            ))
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
    if let Some((target, (table, snippet))) = body_frf {
        match target {
            Destination::Stdout => s.push_str(&table),
            Destination::File(path) => {
                single_file::write_atomic(&path, table.as_bytes())?;
                let given = args.body_frf.as_deref().unwrap_or(&path);
                let given = given.display().to_string();
                outln!(
                    s,
                    "wrote {}: the body of `{}` as FRFs at {} frequencies; to couple to it, \
                     in the model file (the path relative to it):",
                    printable(&given),
                    printable(model.name()),
                    args.freq.len()
                );
                s.push_str(&snippet.replace("FILE", &shake_core::model_file::yaml_key(&given)));
            }
        }
    }
    // Standard output holding the deck is data: no summary line in it.
    let deck_on_stdout = [&args.nastran, &args.body_frf]
        .iter()
        .any(|p| p.as_deref().is_some_and(|p| p.as_os_str() == "-"));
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

/// The body side of `model` as an FRF table at `frequency_hz` and the
/// model-file lines (`FILE` standing for the table's name) that couple to
/// it.
fn body_frf_table(
    model: &shake_core::Model,
    frequency_hz: &[f64],
) -> std::result::Result<(String, String), shake_core::Error> {
    use shake_core::substructure::{frf_table, BodyFrf};
    let body = BodyFrf::of_model(model, frequency_hz)?;
    let points = frf_table::model_points(&body, model.mounts().len());
    let wheels: Vec<String> = model.wheels().iter().map(|w| w.name.clone()).collect();
    let table = frf_table::write_csv(&body, &points, &wheels)?;
    let yaml = |s: &str| shake_core::model_file::yaml_key(s);
    let mut snippet = String::from("body:\n  frf: FILE\n  interface:\n");
    for (c, p) in &points.0 {
        let _ = writeln!(snippet, "    {}: {p}", yaml(c));
    }
    snippet.push_str("  receivers:\n");
    for (r, p) in &points.1 {
        let _ = writeln!(snippet, "    {}: {p}", yaml(r));
    }
    snippet.push_str("  road:\n");
    for w in &wheels {
        let _ = writeln!(snippet, "    {}: road", yaml(w));
    }
    Ok((table, snippet))
}
