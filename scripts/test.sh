#!/usr/bin/env bash
# Runs every test of the project: the Rust workspace (core, CLI and the
# top-level acceptance tests of tests/: unit, integration, doc tests) and the
# Python package (crates/shake-py/run-tests.sh: installs the analysts' abi3
# manylinux wheel into the test virtual environment and runs pytest on the
# package's tests and the top-level Python tests; one of them installs the
# same wheel into a fresh environment without cargo and runs the README quick
# starts there).
#
# The release wheel (crates/shake-py/build-wheel.sh) builds, and the Python
# test environments are prepared (crates/shake-py/test-envs.sh), while the
# Rust tests build and run: the wheel has its own profile and target
# directory, so nothing is shared to wait for, and both cores stay busy while
# one compiles the core alone. Each build takes longer so (on two cores the
# Rust tests' build 403-574 s instead of 200 s, the wheel's 330-480 s instead
# of 173 s); the whole command took 568-764 s so (seven clean clones, median
# 688 s), against 636 s one after the other (one). Set SHAKE_WHEEL to a built
# wheel to skip that build.
set -euo pipefail
cd "$(dirname "$0")/.."

start=$(date +%s)
logs="$(mktemp -d)"
wheel_pid=""
envs_pid=""
# Each background job is its own process group where setsid exists (util-linux),
# so that a failure here stops maturin, cargo and pip too.
trap 'for p in $wheel_pid $envs_pid; do kill -- "-$p" 2>/dev/null || kill "$p" 2>/dev/null; done; rm -rf "$logs"' EXIT
detached=""
if command -v setsid >/dev/null 2>&1; then detached=setsid; fi
if [ -z "${SHAKE_WHEEL:-}" ]; then
    echo "== building the release wheel in the background"
    $detached bash crates/shake-py/build-wheel.sh > "$logs/wheel" 2> "$logs/wheel.log" &
    wheel_pid=$!
fi
echo "== preparing the Python test environments in the background"
$detached bash crates/shake-py/test-envs.sh > "$logs/envs.log" 2>&1 &
envs_pid=$!

echo "== cargo test (shake-core, shake-cli, top-level tests/)"
cargo test --workspace --exclude shake-py
rust=$(( $(date +%s) - start ))

# Waits for background job $1 (pid in variable $2), shows its log $3 and
# fails with message $4 if it failed.
finish() {
    local pid="${!2}" rc=0
    wait "$pid" || rc=$?
    printf -v "$2" '%s' ""
    grep -v '^ *\(Compiling\|Downloaded\|Downloading\)' "$3" || true
    if [ "$rc" != 0 ]; then
        echo "error: $4 (exit status $rc)" >&2
        exit 1
    fi
    echo "   $1 ready $(( $(date +%s) - start - rust )) s after the Rust tests"
}
echo "== the Python test environments (prepared beside the Rust tests)"
finish "environments" envs_pid "$logs/envs.log" "the Python test environments could not be prepared"
if [ -n "$wheel_pid" ]; then
    echo "== the release wheel (built beside the Rust tests)"
    finish "wheel" wheel_pid "$logs/wheel.log" "the wheel did not build"
    SHAKE_WHEEL="$(tail -n 1 "$logs/wheel")"
    export SHAKE_WHEEL
fi

# The Python tests compare with the CLI: the binary cargo test just built
# (a separate `cargo build -p shake-cli` would resolve other features and
# rebuild the core).
target_dir="$(cargo metadata --format-version 1 --no-deps | python3 -c 'import json, sys; print(json.load(sys.stdin)["target_directory"])')"
export SHAKE_CLI="${SHAKE_CLI:-$target_dir/debug/shake-cli}"

echo "== python package (shake-py)"
python_start=$(date +%s)
bash crates/shake-py/run-tests.sh
echo "== every test passed in $(( $(date +%s) - start )) s: the Rust tests in ${rust} s (the wheel building beside them), the Python part in $(( $(date +%s) - python_start )) s"
