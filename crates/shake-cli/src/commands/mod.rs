//! The subcommands, and what they share: reading a model and sweeping it
//! with a progress bar.

mod check;
mod compare;
mod compare_idle;
mod compare_ride;
mod convert;
pub(crate) mod engine;
mod example;
mod export;
mod fit_mount;
pub mod idle;
mod modes;
mod paths;
pub mod ride;
mod ride_time;
mod run;
mod shell;
mod statics;
mod study;

pub use check::check;
pub use compare::compare;
pub use convert::convert;
pub use engine::engine;
pub use example::example;
pub use export::export;
pub use fit_mount::{fit_mount, FitMountArgs, FIT_MOUNT_AFTER_HELP};
pub use idle::idle;
pub use modes::modes;
pub use paths::paths;
pub use ride::ride;
pub use run::run;
pub use shell::{completions, man};
pub use statics::statics;
pub use study::{study, StudyArgs, STUDY_AFTER_HELP};

use crate::error::{CliError, Result};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use shake_core::{FrequencyResponse, Model, ResponseSolver, SweepOptions};
use std::io::IsTerminal;
use std::path::PathBuf;

/// Prefix of a built-in model on the command line.
pub const EXAMPLE_PREFIX: &str = "example:";

/// Sweeps longer than this show a progress bar (when stderr is a terminal).
pub const PROGRESS_MIN_FREQUENCIES: usize = 20_000;

/// A model and where it came from (for messages and plot titles).
pub struct Loaded {
    /// The validated model.
    pub model: Model,
    /// The file path as given, `<stdin>` or `example:NAME`.
    pub source: String,
    /// The files it was read from: the model file and its table files
    /// (an output directory must not hold any of them).
    pub inputs: Vec<PathBuf>,
    /// What looks implausible in the model (`shake_core::plausibility`).
    pub warnings: Vec<shake_core::Note>,
    /// The operating point the model's mounts were linearised at
    /// (`--operating-point`), described for headers.
    pub operating_point: Option<String>,
}

impl Loaded {
    /// The header line naming the model, its source and its operating point.
    pub fn model_line(&self) -> String {
        let mut line = format!("model: {} ({})", self.model.name(), self.source);
        if let Some(op) = &self.operating_point {
            line.push_str("; ");
            line.push_str(op);
        }
        line
    }
}

impl Loaded {
    /// Writes the operating point's line into a text result, if there is one.
    pub fn write_operating_point(&self, out: &mut String) {
        if let Some(op) = &self.operating_point {
            out.push_str(op);
            out.push('\n');
        }
    }
}

/// As [`load_model`], then, with `--operating-point CASE`, the model
/// linearised at that load case's static equilibrium (body held): each
/// mount axis with a static curve takes its dynamic rate there. Without the
/// flag the model is as read.
pub fn load_model_at(spec: &str, op: &crate::args::OperatingPointArgs) -> Result<Loaded> {
    let mut loaded = load_model(spec)?;
    let Some(case) = &op.operating_point else {
        return Ok(loaded);
    };
    let input = |e: shake_core::ArgumentError| {
        CliError::Input(format!(
            "--operating-point: {}: {}",
            loaded.source, e.message
        ))
    };
    let case = shake_core::statics::operating_case(&loaded.model, case).map_err(input)?;
    let (model, point) = match shake_core::statics::at_operating_point(&loaded.model, &case) {
        Ok(r) => r,
        Err(shake_core::Error::Argument(e)) => return Err(input(e)),
        Err(e) => return Err(CliError::core(&loaded.source, e)),
    };
    for w in &point.warnings {
        crate::quiet::warn(&format!("warning: {}: {w}", loaded.source));
    }
    loaded.operating_point = Some(point.describe(&loaded.model));
    loaded.model = model;
    Ok(loaded)
}

/// Reads `spec`: `example:NAME` for a built-in model, `-` for standard
/// input (relative table files then need an absolute path), else a file
/// path. Every failure is bad input (exit 2), and names the file, line and
/// field.
pub fn load_model(spec: &str) -> Result<Loaded> {
    let loaded = load_model_keeping_warnings(spec)?;
    for w in &loaded.warnings {
        crate::quiet::warn(&format!("warning: {}: {w}", loaded.source));
    }
    Ok(loaded)
}

/// As [`load_model`], keeping the plausibility warnings in
/// [`Loaded::warnings`] without printing them (`check` lists them itself).
pub fn load_model_keeping_warnings(spec: &str) -> Result<Loaded> {
    let input = |e: shake_core::ModelError| CliError::Input(e.to_string());
    let (text, source, dir) = if let Some(name) = spec.strip_prefix(EXAMPLE_PREFIX) {
        let text = shake_core::example_yaml(name)
            .ok_or_else(|| CliError::Input(shake_core::unknown_example(name).to_string()))?;
        (text.to_string(), spec.to_string(), None)
    } else if spec == crate::table_file::STDIN {
        let source = crate::table_file::STDIN_SHOWN;
        let bytes = crate::table_file::read_text(
            std::path::Path::new(spec),
            source,
            shake_core::model_file::MAX_MODEL_FILE_BYTES,
        )?;
        (bytes, source.to_string(), None)
    } else {
        // The error names the file itself (and the limit or byte offset).
        let text = shake_core::model_file::read_model_text(spec).map_err(input)?;
        // Relative table files (`file:` of a measured mount) are read next to the model file.
        let dir = shake_core::model::base_dir_of(std::path::Path::new(spec)).to_path_buf();
        (text, spec.to_string(), Some(dir))
    };
    let model =
        Model::from_yaml_str_in(&text, dir.as_deref()).map_err(|e| CliError::model(&source, &e))?;
    let mut inputs = Vec::new();
    if dir.is_some() {
        inputs.push(PathBuf::from(spec));
    }
    inputs.extend(model.file().table_files().map(PathBuf::from));
    inputs.extend(model.frf_body().map(|b| b.file.clone()));
    let mut warnings = shake_core::plausibility::warnings(&model);
    shake_core::model_file::Locations::set_lines(&text, &mut warnings);
    Ok(Loaded {
        model,
        source,
        inputs,
        warnings,
        operating_point: None,
    })
}

/// Says on standard error that `what` (an analysis of the whole vehicle
/// that has no coupled form: its modes, its statics, its exchange files)
/// uses the model's rigid body when its body is also given by FRFs.
pub fn note_rigid_body(loaded: &Loaded, what: &str) {
    if loaded.model.frf_body().is_some() {
        crate::quiet::warn(&format!(
            "note: {}: {what} use the model's rigid body; its body's FRFs (body.frf) are \
             coupled in the frequency responses (run, idle, compare, ride, paths, study)",
            loaded.source
        ));
    }
}

/// The frequency-response solver of a loaded model: coupled with its
/// body's FRFs when the model file gives `body.frf` (the file read here),
/// else assembled; an error names the model's source.
pub fn response_solver(loaded: &Loaded) -> Result<ResponseSolver> {
    ResponseSolver::of(&loaded.model).map_err(|e| CliError::core(&loaded.source, e))
}

/// The input error of a result `--format uff58` cannot hold (an abscissa
/// six significant digits cannot carry, a non-finite value), naming the
/// flag and the model's source.
pub fn uff_error(source: &str, e: shake_core::ArgumentError) -> CliError {
    CliError::Input(format!("{source}: --format uff58: {e}"))
}

/// Sweeps `freqs`, with a progress bar on long sweeps when stderr is a terminal.
pub fn sweep(
    loaded: &Loaded,
    solver: &ResponseSolver,
    freqs: &[f64],
    serial: bool,
) -> Result<FrequencyResponse> {
    let options = SweepOptions { parallel: !serial };
    for w in solver.outside_data(freqs) {
        crate::quiet::warn(&format!("warning: {}: {w}", loaded.source));
    }
    let bar = (freqs.len() > PROGRESS_MIN_FREQUENCIES
        && std::io::stderr().is_terminal()
        && !crate::quiet::is_quiet())
    .then(|| {
        let bar =
            ProgressBar::with_draw_target(Some(freqs.len() as u64), ProgressDrawTarget::stderr());
        if let Ok(style) = ProgressStyle::with_template(
            "{msg} [{wide_bar}] {human_pos}/{human_len} frequencies, {eta} left",
        ) {
            bar.set_style(style.progress_chars("=> "));
        }
        bar.set_message(format!("sweeping {}", loaded.model.name()));
        bar
    });
    let result = match &bar {
        Some(bar) => solver.sweep_controlled(freqs, options, &|n| {
            bar.inc(n as u64);
            std::ops::ControlFlow::Continue(())
        }),
        None => solver.sweep(freqs, options),
    };
    if let Some(bar) = bar {
        bar.finish_and_clear();
    }
    result.map_err(|e| CliError::core(&loaded.source, e))
}
