//! Command-line arguments (clap derive). Grids and bands are parsed here by
//! [`crate::grid`], so a malformed `--freq` or `--band` is a usage error
//! (exit code 2) before any model is read.

use crate::grid::{Band, Grid};
pub use crate::ride_args::{CompareRideArgs, RideArgs};
use clap::{Args, Parser, Subcommand};
use std::path::PathBuf;

mod idle;
mod order;
mod paths;
pub use idle::IdleArgs;
pub use order::{AmplitudeKind, AmplitudeSpec, OrderArgs, DEFAULT_TORQUE_N_M};
pub use paths::{PathsArgs, PATHS_AFTER_HELP};

const ABOUT: &str = "Engine-shake analysis of a full-vehicle model: powertrain on rubber or \
hydraulic mounts, body, suspensions and tires, excited by road displacement under each wheel.";

const AFTER_HELP: &str = "\
MODEL is a model file (YAML, see docs/model-file.md), `-` for standard input, or \
`example:NAME` for a built-in model (`shake-cli example` lists them). --quiet prints \
nothing but errors (and data asked for on standard output).

Exit codes: 0 success; 2 bad input (model file, arguments, usage); 1 any other \
failure (singular solve, I/O error while writing output).";

/// The `shake-cli` command line.
#[derive(Debug, Parser)]
#[command(name = "shake-cli", version, about = ABOUT, after_help = AFTER_HELP)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
    /// Print nothing but errors: no summary, notes, warnings or progress
    /// (data asked for on standard output is still printed).
    #[arg(long, short, global = true)]
    pub quiet: bool,
}

/// Subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Sweep a model over a frequency grid and write FRFs, peaks and plots.
    #[command(after_help = RUN_AFTER_HELP)]
    Run(RunArgs),
    /// Compare the response peaks of models (A -> B, C, ...) on the same grid.
    #[command(after_help = COMPARE_AFTER_HELP)]
    Compare(CompareArgs),
    /// Validate a model and list its DOFs, inputs, mounts, seat tracks and
    /// undamped natural frequencies.
    Check(CheckArgs),
    /// Write a model as shake understands it: SI units, VCS axes, inertia
    /// about the CoG, mount axes as u and w (a model file that reads back equal).
    Convert(ConvertArgs),
    /// Write a model's mounts and links for another tool: a Nastran
    /// bulk-data include (GRID, CORD2R, CBUSH, PBUSH, PBUSHT, TABLED1) or
    /// Adams bushing property files.
    #[command(after_help = EXPORT_AFTER_HELP)]
    Export(ExportArgs),
    /// Modes of the full vehicle and of the powertrain mounting system
    /// (frequencies, damping, kinetic-energy distribution, torque roll axis).
    Modes(ModesArgs),
    /// Engine-order sweep (idle shake): the response to an engine excitation
    /// against engine speed, and its value at the idle speed.
    #[command(after_help = idle::IDLE_AFTER_HELP)]
    Idle(IdleArgs),
    /// Transfer paths of an engine-order response through a body given by
    /// its FRFs: each mount's and link's part of a receiver's response, the
    /// interface and blocked forces.
    #[command(after_help = PATHS_AFTER_HELP)]
    Paths(PathsArgs),
    /// Static equilibrium of the mounting system: the powertrain's
    /// displacement and each mount's deflection and load under the
    /// powertrain's weight and a torque about the crank axis.
    Static(StaticArgs),
    /// The forces and moments of an engine given by its crank train, order
    /// by order (engine frame and VCS), to check before an idle sweep.
    Engine(EngineArgs),
    /// Print a built-in model's YAML (a starting point for your own), or list
    /// the built-in models when NAME is omitted.
    Example(ExampleArgs),
    /// Fit the lumped hydraulic-mount model to measured dynamic stiffness
    /// (DATA.csv) and print the identified values, their uncertainty and a
    /// model-file snippet.
    #[command(name = "fit-mount", after_help = crate::commands::FIT_MOUNT_AFTER_HELP)]
    FitMount(crate::commands::FitMountArgs),
    /// Ride comfort on a road: seat-track RMS and ISO 2631-1 weighted RMS
    /// with the comfort reaction, per speed, or the time history on a
    /// measured or random road.
    #[command(after_help = crate::ride_args::RIDE_AFTER_HELP)]
    Ride(RideArgs),
    /// Design study: a design of experiments (full factorial, Latin
    /// hypercube, design table) or an optimisation of metrics over
    /// parameters, with sensitivities (STUDY.yaml, docs/study-cli.md).
    #[command(after_help = crate::commands::STUDY_AFTER_HELP)]
    Study(crate::commands::StudyArgs),
    /// Print a shell completion script on standard output, e.g.
    /// `shake-cli completions bash > ~/.local/share/bash-completion/completions/shake-cli`.
    Completions(CompletionsArgs),
    /// Print the man page (roff) of shake-cli, or of one of its commands, on
    /// standard output, e.g. `shake-cli man run | man -l -`.
    Man(ManArgs),
}

/// `shake-cli completions`.
#[derive(Debug, Args)]
pub struct CompletionsArgs {
    /// The shell: bash, zsh, fish, elvish or powershell.
    #[arg(value_name = "SHELL")]
    pub shell: clap_complete::Shell,
}

/// `shake-cli man`.
#[derive(Debug, Args)]
pub struct ManArgs {
    /// A command (`run`, `compare`, ...); without it the page of shake-cli itself.
    #[arg(value_name = "COMMAND")]
    pub command: Option<String>,
}

impl Command {
    /// Whether the command's standard output is data the user asked for
    /// (kept under `--quiet`), not a summary.
    pub fn prints_data(&self) -> bool {
        match self {
            Command::Example(_) | Command::Completions(_) | Command::Man(_) => true,
            Command::Convert(a) => a.out.as_os_str() == "-",
            Command::Export(a) => a.nastran.as_deref().is_some_and(|p| p.as_os_str() == "-"),
            Command::Modes(a) => a.json,
            Command::Idle(a) => a.json,
            Command::Paths(a) => a.json,
            Command::Engine(a) => a.json,
            Command::Static(a) => a.json,
            Command::FitMount(a) => a.json,
            Command::Ride(a) => a.json,
            Command::Study(a) => a.json,
            Command::Compare(a) => a.json,
            Command::Run(_) | Command::Check(_) => false,
        }
    }
}

const RUN_AFTER_HELP: &str = "\
Files of the result in --out (the directory holds one complete result and nothing else):
  frf.csv               frequency_hz,response,input,real,imag,magnitude,phase_deg,unit; one row
                        per frequency (outermost), response (disp:<dof>, accel:<dof>,
                        accel:seat.<seat>; per mount force:mount.<mount>.<x|y|z|u|v|w>,
                        moment:mount.<mount>.<x|y|z> (rotational rates),
                        deflection:mount.<mount>.<u|v|w>, isolation:mount.<mount>.<u|v|w>;
                        per link force:link.<link>.<x|y|z|u>, deflection:link.<link>.u; the
                        resultant force:body.resultant.<x|y|z>, moment:body.resultant.<x|y|z>)
                        and input (the wheels, then the model's excitations); per metre of road
                        displacement under the input wheel, per N of an excitation force, per
                        N m of a torque, as `unit` says (an isolation is a ratio, unit 1: 20
                        log10 |ratio| dB); numbers are exact (shortest round-trip); not
                        written with --no-frf or without csv in --format
  frf.uff               (--format uff58) the same FRFs as UFF dataset 58: one record per
                        response and input, numerator and denominator units, node and
                        direction per docs/exchange.md, 12 significant digits
  frf.npz               (--format npz) the same FRFs as NumPy arrays: frequency_hz, response,
                        input, frf (frequency x response x input, complex128) and unit
  peaks.csv             response,input,unit,frequency_hz,magnitude,at_band_edge,band; the
                        largest response in the band, refined off the grid
  mount_stiffness.csv   frequency_hz,mount,real,imag,magnitude,loss_angle_deg; axial dynamic
                        stiffness of each hydraulic mount, body held fixed (only when the
                        model has hydraulic mounts)
  seat_<seat>.svg       seat-track vertical acceleration magnitude, one line per input (names
                        other than letters, digits, - _ . are escaped: `b!` -> seat_b+21.svg)
  body_acceleration.svg body bounce, roll and pitch acceleration magnitude per input
  mount_<mount>.svg     hydraulic mount dynamic stiffness magnitude and loss angle
  report.html           the report: the model as understood, peaks, interactive plots (one
                        self-contained file: opens offline in any browser)
  run.txt               what was run: model, grid, band, files
  .shake-output.json    the manifest: which shake command wrote the directory, and its files

--out must be new, empty or a previous shake output; it is locked while a run writes it (a
second run into it fails), and replaced as a whole with one rename when the run succeeds:
readers see the old result or the new one, never a mix, and a failed or interrupted run
(SIGINT, SIGTERM) leaves it as it was. See docs/output-directory.md.

Examples:
  shake-cli run example:sedan-hem
  shake-cli run car.yaml --freq 1:40:0.02 --band 5:20 --out car-out";

const COMPARE_AFTER_HELP: &str = "\
Changes are 100 (B - A) / A, for the peak frequency and the peak magnitude. With several
variants (compare A B C ...) each is compared against A in turn, its tables headed by its letter;
the seat-track overlays hold every model (A solid, each variant dashed in its own colour),
comparison.csv every variant's rows (b_model names it), and the idle and ride files take the
variant's letter (compare_idle_B.svg, compare_ride_C.csv) when there is more than one.
--json prints, per variant, its peaks against A and its idle quantities.

The idle block (leave it out with --no-idle) is the other side of the mount trade-off: the
engine excitation (--excitation, default each model's only one or the crank-axis torque
`crank_torque`) at order --order against --rpm, as `shake-cli idle` computes it: seat-track
acceleration (m/s^2) and force transmitted to the body (N) of both models at the idle speed and
their largest over the rpm range, with the ratio |B| / |A|.

Examples:
  shake-cli compare example:sedan-rubber example:sedan-hem
  shake-cli compare a.yaml b.yaml --all --out a-vs-b
  shake-cli compare example:sedan-rubber example:sedan-hem example:sedan-hem-hysteretic --json
  shake-cli compare a.yaml b.yaml --road C --speed-kmh 30:120:5 --out a-vs-b (a_w too; docs/ride-usage.md)";

/// The frequency grid and peak band, shared by `run` and `compare`.
#[derive(Debug, Args)]
pub struct SweepArgs {
    /// Frequency grid in Hz: points START + i STEP up to STOP (inclusive when
    /// STOP lies on the grid).
    #[arg(
        long,
        help = freq_help(),
        value_name = "START:STOP:STEP",
        default_value = "0.5:30:0.05",
        allow_hyphen_values = true,
        value_parser = Grid::parse
    )]
    pub freq: Grid,
    /// Band in Hz in which peaks are searched; must lie within the grid.
    #[arg(
        long,
        help = band_help(),
        value_name = "LO:HI",
        allow_hyphen_values = true,
        value_parser = Band::parse
    )]
    pub band: Option<Band>,
    /// Sweep on one thread instead of all cores (the results are identical).
    #[arg(long)]
    pub serial: bool,
}

fn freq_help() -> String {
    format!(
        "Frequency grid in Hz: points START + i STEP up to STOP (inclusive when STOP lies \
         on the grid); at most {} points",
        crate::grid::MAX_POINTS
    )
}

fn band_help() -> String {
    let (lo, hi) = shake_core::DEFAULT_PEAK_BAND_HZ;
    format!(
        "Band in Hz in which peaks are searched; must lie within the grid. [default: \
         {lo}:{hi} clipped to the grid, or the whole grid when no grid point lies in \
         {lo}..{hi} Hz]"
    )
}

/// A file format of a result's response table.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum TableFormat {
    /// CSV with exact numbers (shortest round-trip).
    Csv,
    /// Universal File Format dataset 58 (ASCII), one record per response
    /// and input, 12 significant digits.
    Uff58,
    /// NumPy .npz, the response table as labelled arrays (exact float64 and
    /// complex128; `run` and `idle`).
    Npz,
}

/// `--format`, shared by `run`, `compare` and `idle`.
#[derive(Debug, Clone, Args)]
pub struct FormatArgs {
    /// Formats of the response table in --out: `csv` (exact numbers), `uff58`
    /// (Universal File Format dataset 58, the test lab's format: one record per
    /// response and input, node and direction per docs/exchange.md), `npz`
    /// (NumPy arrays with labelled axes, `run` and `idle`); comma-separated or
    /// repeated for several
    #[arg(
        long = "format",
        value_name = "FORMAT",
        value_enum,
        value_delimiter = ',',
        default_value = "csv"
    )]
    pub formats: Vec<TableFormat>,
}

impl FormatArgs {
    /// Whether `format` was asked for.
    pub fn has(&self, format: TableFormat) -> bool {
        self.formats.contains(&format)
    }

    /// An input error when a file format is asked for with no --out to
    /// write it into (`has_out`), before any work.
    pub fn check_out(&self, has_out: bool) -> crate::error::Result<()> {
        for (format, name) in [(TableFormat::Uff58, "uff58"), (TableFormat::Npz, "npz")] {
            if self.has(format) && !has_out {
                return Err(crate::error::CliError::Input(format!(
                    "--format {name} writes its file into --out: give --out DIR"
                )));
            }
        }
        Ok(())
    }
}

/// `--operating-point`, shared by the commands that solve the dynamics.
#[derive(Debug, Clone, Default, Args)]
pub struct OperatingPointArgs {
    /// Linearise the mounts at a static equilibrium first (body held): each
    /// mount axis with a `static_curve` takes its dynamic rate there (its
    /// slope times `dynamic_ratio`, or its `dynamic_rate` table at the
    /// preload). CASE: `gravity`, or `drive:NAME` with a load case of the
    /// model file. Stated in the headers; without it the rates are as given.
    #[arg(long = "operating-point", value_name = "CASE")]
    pub operating_point: Option<String>,
}

/// `shake-cli run`.
#[derive(Debug, Args)]
pub struct RunArgs {
    /// Model file, `-` for standard input, or `example:NAME` for a built-in model.
    #[arg(value_name = "MODEL")]
    pub model: String,
    #[command(flatten)]
    pub operating_point: crate::args::OperatingPointArgs,
    #[command(flatten)]
    pub sweep: SweepArgs,
    /// Output directory: created if missing, locked while written, replaced
    /// as a whole on success; must be new, empty or a previous shake output.
    #[arg(long, short, value_name = "DIR", default_value = "shake-out")]
    pub out: PathBuf,
    /// Do not write frf.csv or frf.uff (frf.csv has n_freq x n_responses x
    /// n_inputs rows, about 39 kB per frequency for the 14-DOF sedan-hem);
    /// peaks, mount stiffness and plots are still written.
    #[arg(long)]
    pub no_frf: bool,
    #[command(flatten)]
    pub format: FormatArgs,
    /// Plot the seat-track and body acceleration magnitudes on log axes
    /// (the mount stiffness plots stay linear).
    #[arg(long)]
    pub log: bool,
}

/// `shake-cli compare`.
#[derive(Debug, Args)]
pub struct CompareArgs {
    /// Model A (the baseline), a file or `example:NAME`.
    #[arg(value_name = "A")]
    pub a: String,
    /// The variants B, C, ... (one or more, at most 25), each a file or
    /// `example:NAME`: each compared against A.
    #[arg(value_name = "B", required = true, num_args = 1..)]
    pub b: Vec<String>,
    /// Every model at this operating point (see `run --operating-point`).
    #[command(flatten)]
    pub operating_point: OperatingPointArgs,
    #[command(flatten)]
    pub sweep: SweepArgs,
    /// Print every response common to both models, not only the seat tracks
    /// and body accelerations.
    #[arg(long)]
    pub all: bool,
    /// Also write comparison.csv (every row), seat-track overlay plots
    /// (compare_seat_<seat>.svg), the idle overlay (compare_idle.svg) and
    /// report.html (all of it on one interactive page) into DIR.
    #[arg(long, short, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// `--format uff58` also writes compare.uff into --out: every model's
    /// FRFs as UFF dataset 58, the model's number (A 1, B 2, ...) as each
    /// record's load case.
    #[command(flatten)]
    pub format: FormatArgs,
    /// Write the report (the models, the peak changes, the overlays and the
    /// idle block, interactive, one file that opens offline) to FILE without
    /// --out (with --out it is report.html there).
    #[arg(long, value_name = "FILE.html", conflicts_with = "out")]
    pub report: Option<PathBuf>,
    #[command(flatten)]
    pub ride: CompareRideArgs,
    /// The idle block: the engine excitation of both models against rpm.
    #[command(flatten)]
    pub order: OrderArgs,
    /// Leave out the idle block (road peaks only).
    #[arg(long = "no-idle")]
    pub no_idle: bool,
    /// Print JSON (per variant its peaks against A and its idle quantities)
    /// instead of the tables.
    #[arg(long)]
    pub json: bool,
}

/// `shake-cli static`.
#[derive(Debug, Args)]
pub struct StaticArgs {
    /// Model file, `-` for standard input, or `example:NAME` for a built-in model.
    #[arg(value_name = "MODEL")]
    pub model: String,
    /// A torque about the crank axis on the powertrain, N m (positive along
    /// `powertrain.crank_axis`; an engine torque times the gear ratio), on
    /// top of gravity: one load case each (repeat it for drive and coast).
    #[arg(long, value_name = "N_M", allow_hyphen_values = true, value_parser = finite("N_M"))]
    pub torque: Vec<f64>,
    /// The acceleration field, m/s^2, VCS, instead of gravity (1 g along
    /// -Z): e.g. `-6,0,-9.81` braking at 0.6 g (X is rearward: braking pushes every mass forward, -X).
    #[arg(long, value_name = "AX,AY,AZ", allow_hyphen_values = true, value_parser = vector3("AX,AY,AZ"))]
    pub acceleration: Option<[f64; 3]>,
    /// A load case of the model file's `load_cases:` (repeat it for several),
    /// after the gravity and torque cases.
    #[arg(long = "load-case", value_name = "NAME")]
    pub load_case: Vec<String>,
    /// No gravity: the torques and named load cases alone.
    #[arg(long = "no-gravity", conflicts_with = "acceleration")]
    pub no_gravity: bool,
    /// The whole vehicle on its tyres instead of the body held.
    #[arg(long = "full-vehicle")]
    pub full_vehicle: bool,
    /// Print JSON instead of the tables.
    #[arg(long)]
    pub json: bool,
    /// Also write static.csv (per case, mount and axis), static.json and a
    /// plot per mount with static curves (static_curve_<mount>.svg: each
    /// curve with its stops and the cases' operating points) into DIR:
    /// created if missing, replaced as a whole on success.
    #[arg(long, short, value_name = "DIR")]
    pub out: Option<std::path::PathBuf>,
}

/// Three finite numbers separated by commas, for `what`.
fn vector3(what: &'static str) -> impl Fn(&str) -> Result<[f64; 3], String> + Clone {
    move |s: &str| {
        let parts: Vec<&str> = s.split(',').collect();
        if parts.len() != 3 {
            return Err(format!(
                "{what}: three numbers separated by commas, got {} in `{s}`",
                parts.len()
            ));
        }
        let mut v = [0.0; 3];
        for (x, p) in v.iter_mut().zip(parts) {
            *x = finite(what)(p)?;
        }
        Ok(v)
    }
}

/// A finite number, for `what`.
fn finite(what: &'static str) -> impl Fn(&str) -> Result<f64, String> + Clone {
    move |s: &str| {
        let v: f64 = s
            .trim()
            .parse()
            .map_err(|_| format!("{what}: `{}` is not a number", s.trim()))?;
        if v.is_finite() {
            Ok(v)
        } else {
            Err(format!("{what} must be finite, got {}", s.trim()))
        }
    }
}

/// `shake-cli engine`.
#[derive(Debug, Args)]
pub struct EngineArgs {
    /// Model file, `-` for standard input, or `example:NAME` for a built-in model.
    #[arg(value_name = "MODEL")]
    pub model: String,
    /// Engine speeds, rpm (comma-separated or repeated).
    #[arg(
        long,
        value_name = "RPM",
        value_delimiter = ',',
        default_value = "750,3000",
        allow_hyphen_values = true,
        value_parser = order::positive("RPM", " rpm")
    )]
    pub rpm: Vec<f64>,
    /// Engine orders (comma-separated or repeated); default 1-4, the gas
    /// torque's orders and the balance masses' speeds.
    #[arg(
        long,
        value_name = "ORDER",
        value_delimiter = ',',
        allow_hyphen_values = true,
        value_parser = order::positive("ORDER", "")
    )]
    pub order: Vec<f64>,
    /// The engine (an `excitations:` name); default the model's only one.
    #[arg(long, value_name = "NAME")]
    pub engine: Option<String>,
    /// Print JSON instead of the table.
    #[arg(long)]
    pub json: bool,
}

/// `shake-cli check`.
#[derive(Debug, Args)]
pub struct CheckArgs {
    /// Model file, `-` for standard input, or `example:NAME` for a built-in model.
    #[arg(value_name = "MODEL")]
    pub model: String,
}

/// `shake-cli convert`.
#[derive(Debug, Args)]
pub struct ConvertArgs {
    /// Model file, `-` for standard input, or `example:NAME` for a built-in model.
    #[arg(value_name = "IN")]
    pub model: String,
    /// Where to write the converted model file: `-` for standard output; a
    /// new or regular file (or a link to one) is replaced atomically with
    /// its mode kept; anything else (a FIFO, a device, a directory) is
    /// refused; never IN. See docs/output-directory.md.
    #[arg(value_name = "OUT")]
    pub out: PathBuf,
}

const EXPORT_AFTER_HELP: &str = "\
The Nastran include holds, per mount and link, two GRIDs (GA on the powertrain side, GB on
the body side; coincident for a mount), a CORD2R with the element's axes (x = u, y = v, z = w
for a mount, x along a link), a CBUSH in those axes, a PBUSH with the static rates K and the
viscous damping B, and, for each direction whose stiffness depends on frequency (a loss
factor, a measured table, a hydraulic mount), a PBUSHT with TABLED1s at the --freq points:
K(f) = Re K*(f) and B(f) = Im K*(f) / (2 pi f), so K + j 2 pi f B is shake's K*(f). Units SI
(m, N, s). Ids per docs/exchange.md, plus --id-offset.

FILE follows the single-file rule of `convert`: `-` is standard output, a new or regular
file is replaced atomically, anything else is refused.

The Adams directory (--adams DIR) holds one bushing property file per element,
`mount_<name>.bus` and `link_<name>.bus` (TeimOrbit; units meter, radians, newton, kg,
second): six linear force or torque curves K x and six damping constants C, linear at
--at-hz f (K = Re K*(f), C = Im K*(f) / (2 pi f): exact at f) or static rates and viscous
damping without it; `bushings.csv` gives each element's I (powertrain) and J (body) points
and axes, which a property file cannot hold. DIR is an output directory like `run --out`:
replaced whole or not at all.

--body-frf FILE.csv writes the model's body side (rigid body, suspensions, tires; no
powertrain, mounts or links) as FRFs at the --freq points, receptance in m/N from each mount's
and link's body point (x, y, z) to every such point and to each seat track (z), and the
response to the road under each wheel (m/m), then prints the model-file lines (body.frf,
body.interface, body.receivers, body.road) that couple to it (docs/substructuring.md).

Examples:
  shake-cli export example:sedan-hem --nastran mounts.bdf
  shake-cli export example:sedan-hem --body-frf body.csv --freq 5:60:0.25
  shake-cli export car.yaml --nastran car-mounts.bdf --freq 1:100:0.5 --id-offset 9000000
  shake-cli export example:sedan-hem --adams bushings --at-hz 25";

/// `shake-cli export`.
#[derive(Debug, Args)]
pub struct ExportArgs {
    /// Model file, `-` for standard input, or `example:NAME` for a built-in model.
    #[arg(value_name = "MODEL")]
    pub model: String,
    #[command(flatten)]
    pub operating_point: OperatingPointArgs,
    /// Write the mounts and links as a Nastran bulk-data include to FILE
    /// (`-`: standard output).
    #[arg(
        long,
        value_name = "FILE.bdf",
        required_unless_present_any = ["adams", "body_frf"]
    )]
    pub nastran: Option<PathBuf>,
    /// Write the model's rigid body, suspensions and tires as FRFs (the
    /// powertrain, mounts and links taken out) at the --freq points to
    /// FILE, a long CSV table a model's body.frf reads (`-`: standard
    /// output): a starting point, and a check of a coupled model against
    /// the assembled one.
    #[arg(long = "body-frf", value_name = "FILE.csv")]
    pub body_frf: Option<PathBuf>,
    /// Write the mounts and links as Adams bushing property files (one
    /// `.bus` per element) and `bushings.csv` (their points and axes) to
    /// DIR, an output directory like `run --out`.
    #[arg(long, value_name = "DIR")]
    pub adams: Option<PathBuf>,
    /// The frequency in Hz (> 0) the Adams bushings are linearised at: K =
    /// Re K*(f), C = Im K*(f) / (2 pi f) per direction; without it, static
    /// rates and viscous damping.
    #[arg(
        long = "at-hz",
        value_name = "HZ",
        requires = "adams",
        allow_hyphen_values = true
    )]
    pub at_hz: Option<f64>,
    /// Frequencies of the PBUSHT tables in Hz (all > 0): START + i STEP up to STOP.
    #[arg(
        long,
        value_name = "START:STOP:STEP",
        default_value = "1:200:1",
        value_parser = Grid::parse
    )]
    pub freq: Grid,
    /// Added to every id (GRID, CORD2R, CBUSH, PBUSH, PBUSHT, TABLED1), so
    /// the include does not collide with the model it joins.
    #[arg(long = "id-offset", value_name = "N", default_value_t = 0)]
    pub id_offset: u64,
}

/// `shake-cli modes`.
#[derive(Debug, Args)]
pub struct ModesArgs {
    /// Model file, `-` for standard input, or `example:NAME` for a built-in model.
    #[arg(value_name = "MODEL")]
    pub model: String,
    #[command(flatten)]
    pub operating_point: crate::args::OperatingPointArgs,
    /// Powertrain mount stiffness at this frequency in Hz (the storage part
    /// of the hydraulic mounts' dynamic stiffness) instead of static; also
    /// the storage stiffness of measured and loss-factor mounts in the
    /// full-vehicle modes.
    #[arg(
        long = "at-hz",
        visible_alias = "at",
        value_name = "HZ",
        allow_hyphen_values = true,
        value_parser = parse_hz
    )]
    pub at: Option<f64>,
    /// Each mode at its own frequency: iterate f = F(K(f)) on the
    /// frequency-dependent mount stiffness until it converges (the
    /// iterations are reported; an error if it does not converge).
    #[arg(long, conflicts_with = "at")]
    pub consistent: bool,
    /// Print the modes as JSON instead of tables:
    /// `{"modes": [{"frequency_hz", "damped_frequency_hz", "damping_ratio",
    /// "overdamped", "rigid_body", "name", "energy_percent": {dof: pct}}, ...],
    /// "powertrain": {"frequency_hz": [6], "energy_percent": [[6 modes] per
    /// dof], "torque_roll_axis": [3], ...}}`.
    #[arg(long)]
    pub json: bool,
    /// Also write modes.csv, mode_shapes.csv and powertrain_modes.csv into DIR.
    #[arg(long, short, value_name = "DIR")]
    pub out: Option<PathBuf>,
}

fn parse_hz(s: &str) -> Result<f64, String> {
    let v: f64 = s
        .trim()
        .parse()
        .map_err(|_| format!("`{s}` is not a number"))?;
    if !(v.is_finite() && v >= 0.0) {
        return Err(format!("must be finite and >= 0 Hz, got {s}"));
    }
    Ok(v)
}

/// `shake-cli example`.
#[derive(Debug, Args)]
pub struct ExampleArgs {
    /// Name of a built-in model; omit to list them.
    #[arg(value_name = "NAME")]
    pub name: Option<String>,
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::CommandFactory;

    #[test]
    fn clap_definition_is_consistent() {
        Cli::command().debug_assert();
    }

    #[test]
    fn defaults() {
        let cli = Cli::try_parse_from(["shake-cli", "run", "example:sedan-hem"]).unwrap();
        let Command::Run(run) = cli.command else {
            panic!("expected run");
        };
        assert_eq!(run.sweep.freq.len(), 591);
        assert!(run.sweep.band.is_none());
        assert!(!run.sweep.serial);
        assert_eq!(run.out, PathBuf::from("shake-out"));
        assert!(!run.no_frf);
    }

    #[test]
    fn bad_grid_is_a_usage_error() {
        let e = Cli::try_parse_from(["shake-cli", "run", "m.yaml", "--freq", "0:1:0"]).unwrap_err();
        assert_eq!(e.exit_code(), 2);
    }
}
