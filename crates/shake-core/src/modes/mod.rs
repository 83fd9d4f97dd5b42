//! Modes of the whole vehicle and of the powertrain mounting system
//! (theory in the repository's docs/theory.md, "Modes").
//!
//! - [`eigen`]: undamped and damped eigen numerics, rigid-body and unstable
//!   directions, kinetic-energy distributions;
//! - [`naming`]: plain names of DOFs and modes (powertrain rotations relative
//!   to the crank axis) and the `energy_percent:<dof>` table names;
//! - [`vehicle`]: the full vehicle's undamped modes with their damped partners;
//! - [`powertrain`]: the powertrain on its mounts, body held fixed; the
//!   torque roll axis and how the torque-roll mode is chosen;
//! - [`mod@participation`]: which modes each excitation drives;
//! - [`stiffness`]: static, reference-frequency or consistent stiffness of
//!   frequency-dependent mounts.
//!
//! The model-level entry points (`Model::modes`, `Model::powertrain_modes`,
//! ...) are in the crate's convenience layer.

pub mod eigen;
pub mod naming;
pub mod participation;
pub mod powertrain;
pub mod stiffness;
pub mod vehicle;

pub use eigen::{damped, energy_percent, undamped, DampedMode, Undamped};
pub use naming::{dof_plain_name, energy_percent_name, mode_name, mode_names, CrankFrame};
pub use participation::{participation, Participation};
pub use powertrain::{PowertrainModes, CRANK_FRAME_ROWS};
pub use stiffness::{ModeStiffness, CONSISTENT_TOLERANCE, MAX_CONSISTENT_ITERATIONS};
pub use vehicle::Modes;
