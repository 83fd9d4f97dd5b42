//! The integration tests of shake-core, one test binary (one link of the
//! library and its dependencies) with a module per subject.

mod common;
#[path = "../../../../tests/common/reference.rs"]
mod reference;
mod study_common;

mod against_reference;
mod closed_form;
mod compare;
mod conditioning;
mod consistent_modes;
mod doe;
mod engine;
mod excitation_laws;
mod excitation_model_file;
mod excitation_order;
mod fit_mount;
mod frequency_dependent;
mod hydraulic_mount;
mod kinematics;
mod matrices;
mod measured_inputs;
mod modal;
mod model_file;
mod modes;
mod mount_elements;
mod mount_forces;
mod mount_responses;
mod no_alloc;
mod optimize;
mod peak;
mod plausibility;
mod powertrain_only;
mod ride_coherence;
mod ride_comfort;
mod ride_layout;
mod ride_road;
mod ride_spectral;
mod ride_time;
mod ride_weighting;
mod ride_weighting_tables;
mod shared_facts;
mod solve;
mod static_curves;
mod statics;
mod study_derivative;
mod study_evaluate;
mod study_metric;
mod study_param;
mod study_sensitivity;
mod study_static;
mod study_tornado;
mod sweep_control;
mod units_frames;
mod validation;
mod yaml11_numbers;
