//! # shake-core: the engine-shake model
//!
//! A full-vehicle model for engine shake (the 14-DOF full-vehicle model with
//! hydraulic engine mounts; theory and references in the repository's docs/theory.md): a 6-DOF powertrain on rubber or hydraulic mounts, a 3-DOF body
//! (bounce, roll, pitch), one unsprung mass per wheel on its suspension and
//! tire, and one fluid DOF in the inertia track of each hydraulic engine
//! mount. Elements lower into one generic form ([`element`]); the assembler
//! builds the real `M`, `C`, `K` and the input matrices ([`assembly`]):
//!
//! ```text
//! M qddot + C qdot + K q = K_u z_h + C_u zdot_h + F_u p
//! D(w) X(w) = K_u + j w C_u + F_u,   D(w) = K - w^2 M + j w C
//! ```
//!
//! Mounts and links may carry a complex, frequency-dependent stiffness (a
//! loss factor or a measured table interpolated by [`pchip`];
//! [`model::ComplexStiffness`]): `K` then holds its static value and `D(w)`
//! gains `sum_e b_e^T (k*_e(f) - k_static,e) b_e` (the repository's docs/frequency-dependent-mounts.md).
//!
//! Column `j` of `X` is the response to unit road displacement under wheel
//! `j`, then, after the wheels, to each engine excitation `p` of unit
//! amplitude (1 N or 1 N m on the powertrain, the repository's docs/excitation.md); every
//! output ([`response`]) is formed from it. Units are SI; frames
//! and the DOF order are given in the repository's docs/theory.md (VCS: X rearward, Y right,
//! Z up).
//!
//! The pipeline is one-way: model file ([`model_file`]) -> model ([`model`])
//! -> elements -> assembly -> solve ([`solve`], frequencies checked by the
//! leaf [`frequency`]) -> results ([`response`]) -> analyses ([`analysis`]:
//! peaks, comparisons; [`modes`]; [`statics`]) -> exchange files
//! ([`exchange`]: UFF 58). An order's amplitude
//! against rpm is the leaf [`amplitude`] (an engine's gas torque uses it). The `Model` methods that run an analysis
//! in one call (`solver`, `frequency_response`, ...) are thin wrappers kept
//! at the top.
//!
//! ```
//! use shake_core::{Model, ResponseId};
//!
//! let model = Model::example("sedan-hem").unwrap();
//! let f: Vec<f64> = (1..=600).map(|i| i as f64 * 0.05).collect(); // Hz
//! let r = model.frequency_response(&f).unwrap();
//! let seat = ResponseId::parse("accel:seat.driver", &r.labels).unwrap();
//! let lf = r.input_index("LF").unwrap();
//! let peak = shake_core::find_peak(&model.solver(), &r, seat, lf, shake_core::DEFAULT_PEAK_BAND_HZ).unwrap();
//! assert!(peak.frequency_hz > 4.0 && peak.magnitude > 0.0); // (m/s^2)/m
//! ```
#![warn(missing_docs)]

pub mod amplitude;
pub mod analysis;
pub mod assembly;
mod convenience;
pub mod csv;
pub mod element;
pub mod error;
pub mod examples;
pub mod exchange;
pub mod fit;
pub mod frequency;
pub mod memory;
pub mod model;
pub mod model_file;
pub mod modes;
mod note;
pub mod pchip;
pub mod plausibility;
pub mod response;
pub mod ride;
mod rules;
pub mod solve;
pub mod statics;
pub mod study;
pub mod substructure;
pub mod text_file;

pub use analysis::{
    compare, compare_sweeps, find_peak, find_peaks, Comparison, ComparisonRow, Peak,
    ResponseSolver, Swept, DEFAULT_PEAK_BAND_HZ,
};
pub use analysis::{
    default_excitation, load_names, order_response_of_loads, Amplitude, Load, LoadKind, LoadValues,
    OrderResponse, OrderRow, DEFAULT_EXCITATION,
};
pub use assembly::{assemble, SystemMatrices};
pub use error::{ArgumentError, Error, Hz, ModelError, Result, SolveError};
pub use examples::{example_yaml, unknown_example, EXAMPLES};
pub use fit::{fit_hydraulic_mount, FitOptions, MeasuredStiffness, MountFit};
pub use frequency::{check_frequencies, MAX_FREQUENCY_HZ};
pub use model::{Excitation, ExcitationKind, Model, Note};
pub use model_file::ModelFile;
pub use modes::ModeStiffness;
pub use response::{phase_deg, FrequencyResponse, InputKind, Labels, Quantity, ResponseId};
pub use solve::{Solver, SweepOptions, Workspace};
pub use study::{DesignError, Metric, Parameter, Study};
