//! Design studies.

pub mod doe;
