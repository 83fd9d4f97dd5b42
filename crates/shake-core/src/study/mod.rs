//! Design studies.

pub mod doe;
pub mod optimize;
