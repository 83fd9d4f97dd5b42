//! Arguments of `shake-cli idle`.

use super::order::OrderArgs;
use clap::Args;
use std::path::PathBuf;

/// Help text after the options of `idle`.
pub const IDLE_AFTER_HELP: &str = "\
The excitation acts on the powertrain at the engine-order frequency f = ORDER x rpm / 60 Hz,
with the amplitude given (constant, or from a table against rpm); every response is its complex
amplitude at that frequency: seat-track acceleration in m/s^2; each mount's force on the body
in its own axes u, v, w (and each link's along itself), in N; the resultant force (N) and moment
(N m) of all of them on the body. --excitation NAME@PHASE more than once sums several
excitations with their phases (degrees): each torque takes the torque amplitude, each force the
force amplitude.

Files of the result in --out (the directory holds one complete result and nothing else):
  order.csv                   rpm,frequency_hz,response,magnitude,phase_deg; one row per
                              engine speed (outermost) and response (csv in --format)
  order.uff                   (--format uff58) every response as a UFF dataset 58 order
                              function against rpm (the order its Z value), docs/exchange.md
  order.npz                   (--format npz) the same as NumPy arrays: rpm, frequency_hz, order,
                              response, value (rpm x response, complex128) and unit
  idle_seat_acceleration.svg  seat-track vertical acceleration amplitude against rpm
  idle_mount_force.svg        each mount's and link's force on the body in its own axes
  idle_resultant_force.svg    the resultant force on the body (x, y, z, |F_R|) against rpm
  report.html                 the report: model as understood, idle table, interactive plots
  idle.txt                    what was run: model, excitation, grid, files
  .shake-output.json          the manifest (see docs/output-directory.md)

Examples:
  shake-cli idle example:sedan-hem --rpm 600:3000:10 --order 2 --torque 60
  shake-cli idle car.yaml --torque-table torque.csv --idle-rpm 800 --out car-idle
  shake-cli idle car.yaml --excitation unbalance --force 150 --json
  shake-cli idle car.yaml --excitation engine --excitation shaking@90 --torque 60 --force 250";

/// `shake-cli idle`.
#[derive(Debug, Args)]
pub struct IdleArgs {
    /// Model file, `-` for standard input, or `example:NAME` for a built-in model.
    #[arg(value_name = "MODEL")]
    pub model: String,
    #[command(flatten)]
    pub operating_point: crate::args::OperatingPointArgs,
    #[command(flatten)]
    pub order: OrderArgs,
    /// Also write order.csv and the plots into DIR: created if missing,
    /// locked while written, replaced as a whole on success; must be new,
    /// empty or a previous shake output.
    #[arg(long, short, value_name = "DIR")]
    pub out: Option<PathBuf>,
    #[command(flatten)]
    pub format: crate::args::FormatArgs,
    /// Write the report (report.html: the model, the idle table and the plots,
    /// interactive, one file that opens offline) to FILE, without --out
    /// (with --out it is report.html there).
    #[arg(long, value_name = "FILE.html", conflicts_with = "out")]
    pub report: Option<PathBuf>,
    /// Print the idle values as JSON instead of a table.
    #[arg(long)]
    pub json: bool,
}
