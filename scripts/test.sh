#!/usr/bin/env bash
# Runs every test of the project: the Rust workspace (core, CLI and the
# top-level acceptance tests of tests/: unit, integration, doc tests) and the
# Python package (crates/shake-py/run-tests.sh: builds the analysts' abi3
# manylinux wheel once, installs it into the test virtual environment and runs
# pytest on the package's tests and the top-level Python tests; one of them
# installs the same wheel into a fresh environment without cargo and runs the
# README quick starts there).
#
# The Python test environments (crates/shake-py/test-envs.sh: downloads and
# installs, little CPU) are prepared in the background while the Rust tests
# build and run. The wheel is built after them, not beside them: both builds
# are CPU-bound, and on two cores building them at once took longer than one
# after the other (the Rust tests' build 403 s instead of 200 s, with the
# wheel's 330 s instead of 173 s).
set -euo pipefail
cd "$(dirname "$0")/.."

start=$(date +%s)
logs="$(mktemp -d)"
# The background job is its own process group, so that a failure here stops
# pip and apt-get too.
envs_pid=""
trap '[ -n "$envs_pid" ] && kill -- "-$envs_pid" 2>/dev/null; rm -rf "$logs"' EXIT
echo "== preparing the Python test environments in the background"
setsid bash crates/shake-py/test-envs.sh > "$logs/envs.log" 2>&1 &
envs_pid=$!

echo "== cargo test (shake-core, shake-cli, top-level tests/)"
cargo test --workspace --exclude shake-py
rust=$(( $(date +%s) - start ))

echo "== the Python test environments (prepared beside the Rust tests)"
rc=0
wait "$envs_pid" || rc=$?
envs_pid=""
cat "$logs/envs.log"
if [ "$rc" != 0 ]; then
    echo "error: the Python test environments could not be prepared (exit status $rc)" >&2
    exit 1
fi

# The Python tests compare with the CLI: the binary cargo test just built
# (a separate `cargo build -p shake-cli` would resolve other features and
# rebuild the core).
target_dir="$(cargo metadata --format-version 1 --no-deps | python3 -c 'import json, sys; print(json.load(sys.stdin)["target_directory"])')"
export SHAKE_CLI="${SHAKE_CLI:-$target_dir/debug/shake-cli}"

echo "== python package (shake-py)"
python_start=$(date +%s)
bash crates/shake-py/run-tests.sh
echo "== every test passed in $(( $(date +%s) - start )) s: the Rust tests in ${rust} s, the Python part (the wheel's build included) in $(( $(date +%s) - python_start )) s"
