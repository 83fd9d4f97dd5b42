//! Design studies: many variants of one model, each a vector of parameter
//! values applied to the base model's file and validated like a file
//! ([`param`]), measured by named metrics ([`metric`]: refined peaks,
//! natural and powertrain-mode frequencies, decoupling, loss-angle peak,
//! ride, idle), evaluated in parallel ([`evaluate`]) by a fast path where
//! it is exact ([`fast`]). Grammar, formulas and units: docs/study.md.
//!
//! Invariants: a design's metrics do not depend on the batch it is in, on
//! its order or on the thread count (to the bit); a bad design gives a NaN
//! row and a [`DesignError`] and never stops the others; the fast path
//! agrees with the direct solve (`evaluate_direct`) to rounding.

pub mod derivative;
pub mod doe;
pub mod evaluate;
pub(crate) mod fast;
pub mod metric;
pub mod optimize;
pub mod param;
pub mod sensitivity;

pub use evaluate::{DesignError, Evaluation, Study};
pub use metric::{Metric, ModePick};
pub use param::{apply, HydraulicField, InertiaComponent, Parameter, Target};
