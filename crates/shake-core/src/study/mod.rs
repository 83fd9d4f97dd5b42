//! Design studies (placeholder module root until the study core lands).

pub mod derivative;
pub mod param;
pub mod sensitivity;
