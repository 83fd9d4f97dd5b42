//! The end-to-end tests of shake-cli, one test binary with a module per
//! command or concern; every test runs the built binary
//! (`CARGO_BIN_EXE_shake-cli`).

mod common;
#[path = "../../../../tests/common/reference.rs"]
mod reference;

mod acceptance;
mod check_example;
mod compare;
mod convert;
mod engine;
mod excitation_units;
mod export;
mod failures;
mod faults;
mod fit_mount;
mod hostile;
mod idle;
mod measured_mounts;
mod modes;
mod paths;
mod powertrain_only;
mod ride;
mod run;
mod shell;
mod statics;
mod study;
