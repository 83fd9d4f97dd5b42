//! `shake-acceptance`: the workspace's top-level tests and benchmarks.
//!
//! This package has no code of its own. Its `tests/` run one case through
//! every face of shake (the Rust core, the `shake-cli` binary and, from
//! `tests/test_acceptance.py`, the Python package) against the independent
//! reference numbers of `tests/data/reference.json`, and check that the
//! figures the README quotes are those numbers. Its `benches/` are the
//! criterion benchmarks of the sweep (`cargo bench`).
