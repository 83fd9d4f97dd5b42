//! # shake-core: the engine-shake model
//!
//! A full-vehicle model for engine shake, after the 14-DOF model of the seed
//! paper: a 6-DOF powertrain on rubber or hydraulic mounts, a 3-DOF body
//! (bounce, roll, pitch), one unsprung mass per wheel on its suspension and
//! tire, and one fluid DOF in the inertia track of each hydraulic engine
//! mount. Elements lower into one generic form ([`element`]); the assembler
//! builds the real `M`, `C`, `K` and the input matrices ([`assembly`]):
//!
//! ```text
//! M qddot + C qdot + K q = K_u z_h + C_u zdot_h
//! D(w) X(w) = K_u + j w C_u,   D(w) = K - w^2 M + j w C
//! ```
//!
//! Column `j` of `X` is the response to unit road displacement under wheel
//! `j`; every output ([`response`]) is formed from it. Units are SI; frames
//! and the DOF order are in docs/theory.md (VCS: X rearward, Y right, Z up).
//!
//! ```
//! use shake_core::{Model, ResponseId};
//!
//! let model = Model::example("sedan-hem").unwrap();
//! let f: Vec<f64> = (1..=600).map(|i| i as f64 * 0.05).collect(); // Hz
//! let r = model.frequency_response(&f).unwrap();
//! let seat = ResponseId::parse("accel:seat.driver", &r.labels).unwrap();
//! let lf = r.input_index("LF").unwrap();
//! let peak = shake_core::find_peak(&model.solver(), &r, seat, lf, (4.0, 25.0)).unwrap();
//! assert!(peak.frequency_hz > 4.0 && peak.magnitude > 0.0); // (m/s^2)/m
//! ```
#![warn(missing_docs)]

pub mod assembly;
mod convenience;
pub mod element;
pub mod error;
pub mod examples;
pub mod model;
pub mod model_file;
pub mod modes;
pub mod response;
pub mod solve;

pub use assembly::{assemble, SystemMatrices};
pub use error::{ArgumentError, Error, ModelError, Result, SolveError};
pub use examples::{example_yaml, EXAMPLES};
pub use model::Model;
pub use model_file::ModelFile;
pub use response::{
    compare, compare_sweeps, find_peak, Comparison, ComparisonRow, FrequencyResponse, Labels, Peak,
    ResponseId, Swept,
};
pub use solve::{Solver, SweepOptions, Workspace};
