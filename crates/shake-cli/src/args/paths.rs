//! Arguments of `shake-cli paths`.

use super::order::OrderArgs;
use clap::Args;
use std::path::PathBuf;

/// Help text after the options of `paths`.
pub const PATHS_AFTER_HELP: &str = "\
The model's body is given by its FRFs (body.frf, body.interface, body.receivers in the model
file; docs/substructuring.md): the powertrain on its mounts is coupled to them at the engine
order's frequencies (Lagrange-multiplier frequency-based substructuring), and the receiver's
vertical acceleration is split into its transfer paths, one per mount or link and VCS
direction: the body's FRF from that interface point to the receiver times the coupled
interface force. The paths sum to the coupled response exactly. The table ranks them at the
idle speed; `share` is each path's part of the total in phase with it (the shares sum to
100 %, a negative share cancels).

Files of the result in --out (the directory holds one complete result and nothing else):
  paths.csv             rpm,frequency_hz,receiver,path,direction,real,imag,magnitude,phase_deg,
                        unit: every path (ranked at idle) and `total` at each engine speed
  interface_forces.csv  rpm,frequency_hz,connector,direction, the coupled and the blocked
                        force (real, imag, magnitude; N), VCS
  paths.svg             the total and the largest paths against rpm (and the variant's total)
  paths_what_if.csv     (--what-if) paths.csv of the variant
  paths.txt             what was run: model, body, receiver, excitation, grid, files
  .shake-output.json    the manifest (see docs/output-directory.md)

Examples:
  shake-cli paths car.yaml --receiver driver --rpm 600:3000:10 --torque 60
  shake-cli paths car.yaml --receiver driver --idle-rpm 800 --out car-paths
  shake-cli paths car.yaml --torque 60 --what-if mounts.rear.stiffness.w=60e3";

/// `shake-cli paths`.
#[derive(Debug, Args)]
pub struct PathsArgs {
    /// Model file (its body given by FRFs), `-` for standard input.
    #[arg(value_name = "MODEL")]
    pub model: String,
    #[command(flatten)]
    pub operating_point: crate::args::OperatingPointArgs,
    #[command(flatten)]
    pub order: OrderArgs,
    /// The receiver (one of body.receivers); default: the only one.
    #[arg(long, value_name = "NAME")]
    pub receiver: Option<String>,
    /// Also write the tables and the plot into DIR: created if missing,
    /// locked while written, replaced as a whole on success; must be new,
    /// empty or a previous shake output.
    #[arg(long, short, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// What if PARAM were VALUE (SI; a study parameter such as
    /// `mounts.right.stiffness.w=150e3`, docs/study.md): the variant is
    /// recoupled to the same FRFs (read once) and its paths shown beside
    /// the model's; repeat to change several.
    #[arg(long = "what-if", value_name = "PARAM=VALUE")]
    pub what_if: Vec<String>,
    /// Print the paths at idle as JSON instead of a table.
    #[arg(long)]
    pub json: bool,
}
