#!/usr/bin/env bash
# Runs every test of the project: the Rust workspace (core, CLI and the
# top-level acceptance tests of tests/: unit, integration, doc tests) and the
# Python package (built and installed into a fresh virtual environment by
# crates/shake-py/run-tests.sh, then pytest on its tests and the top-level
# Python tests).
set -euo pipefail
cd "$(dirname "$0")/.."

echo "== cargo test (shake-core, shake-cli, top-level tests/)"
cargo test --workspace --exclude shake-py

echo "== python package (shake-py)"
bash crates/shake-py/run-tests.sh
