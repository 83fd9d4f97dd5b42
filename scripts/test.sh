#!/usr/bin/env bash
# Runs every test of the project: the Rust workspace (core and CLI: unit,
# integration, doc tests) and the Python package (crates/shake-py/run-tests.sh:
# builds the analysts' abi3 manylinux wheel once, installs it into the test
# virtual environment and runs pytest, which also installs the same wheel into
# a fresh environment without cargo and runs the README quick starts there).
set -euo pipefail
cd "$(dirname "$0")/.."

echo "== cargo test (shake-core, shake-cli)"
cargo test --workspace --exclude shake-py

echo "== python package (shake-py)"
bash crates/shake-py/run-tests.sh
