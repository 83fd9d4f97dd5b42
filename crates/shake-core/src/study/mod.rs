//! Design studies: many variants of one model, each a vector of parameter
//! values applied to the base model's file and validated like a file
//! ([`param`]), measured by named metrics ([`metric`]: refined peaks,
//! natural and powertrain-mode frequencies, decoupling, loss-angle peak,
//! ride, idle, static deflections and loads; one file each, holding its
//! value, fast path and gradient), evaluated in parallel ([`evaluate`]) by
//! a fast path where it is exact (the `fast` module). Grammar, formulas and units: the repository's docs/study.md.
//!
//! Invariants: a design's metrics do not depend on the batch it is in, on
//! its order or on the thread count (to the bit); a bad design gives a NaN
//! row and a [`DesignError`] and never stops the others; the fast path
//! agrees with the direct solve (`evaluate_direct`) to rounding.
//!
//! ```
//! use shake_core::{Model, Study};
//!
//! let model = Model::example("sedan-hem").unwrap();
//! let f: Vec<f64> = (0..=590).map(|i| 0.5 + 0.05 * i as f64).collect(); // Hz
//! let study = Study::new(
//!     &model,
//!     &["mounts.right.stiffness.w", "mounts.left.stiffness.w"],
//!     &["peak:accel:seat.driver:LF+RF", "powertrain_hz:roll"],
//!     &f,
//!     (4.0, 25.0),
//! )
//! .unwrap();
//! // Two designs (rows), one absolute SI value (N/m) per parameter; the
//! // second has a negative rate: its row is NaN, its error names it.
//! let e = study.evaluate(&[240e3, 150e3, -1.0, 150e3]).unwrap();
//! assert!(e.values[0] > 0.0 && e.values[1] > 0.0); // (m/s^2)/m, Hz
//! assert!(e.values[2].is_nan() && e.errors[0].design == 1);
//! ```

pub mod derivative;
pub mod doe;
pub mod evaluate;
pub(crate) mod fast;
pub mod metric;
pub mod optimize;
pub mod param;
pub mod sensitivity;

pub use evaluate::{DesignError, Evaluation, Study};
pub use metric::statics as static_metric;
pub use metric::{Metric, ModePick};
pub use param::{apply, HydraulicField, InertiaComponent, Parameter, Target};
pub use sensitivity::{frf_derivative, tornado, Gradient, TornadoBar};
pub use static_metric::{StaticMetric, StaticQuantity};
