#!/usr/bin/env bash
# Builds the wheel an analyst installs: one abi3 wheel (CPython 3.9 and
# newer), release build, manylinux_2_28-compliant, so it installs on any
# Linux with glibc 2.28 or newer (maturin's auditwheel check runs as part of
# the build and fails it on a non-compliant library). The machine's own
# glibc may be newer: zig (the `ziglang` package, maturin's `zig` extra)
# links against glibc 2.28's symbols instead.
#
#   bash crates/shake-py/build-wheel.sh [OUT_DIR]      # default OUT_DIR: target/wheels
#
# Prints the wheel's path as its last line. maturin and zig are pip-installed
# into a build environment (.venv-build in the repository, or $BUILD_VENV) when it
# is not there yet. Needs a Rust toolchain; installing the wheel does not:
#
#   pip install "target/wheels/engine_shake-<version>-cp39-abi3-manylinux_2_28_<arch>.whl"
#
# Environment: PYTHON (interpreter for the build environment, default python3),
# CARGO_TARGET_DIR (honoured by maturin).
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
out="${1:-$repo/target/wheels}"
case "$out" in /*) ;; *) out="$PWD/$out" ;; esac
venv="${BUILD_VENV:-$repo/.venv-build}"
python="${PYTHON:-python3}"
maturin_version="1.16.0"   # within pyproject.toml's build-system range
ziglang_version="0.17.1"

if [ ! -x "$venv/bin/python" ]; then
    "$python" -m venv "$venv" >&2
    printf '*\n' > "$venv/.gitignore"
fi
if [ "$("$venv/bin/python" -m maturin --version 2>/dev/null)" != "maturin $maturin_version" ] ||
    ! "$venv/bin/python" -m ziglang version >/dev/null 2>&1; then
    echo "== pip install maturin[zig]==$maturin_version" >&2
    "$venv/bin/python" -m pip install --quiet --disable-pip-version-check "maturin[zig]==$maturin_version" "ziglang==$ziglang_version" >&2
fi
# maturin runs zig as `python3 -m ziglang`: the build environment's python first.
export PATH="$venv/bin:$PATH"

echo "== maturin build --release --zig --compatibility manylinux_2_28" >&2
mkdir -p "$out"
start=$(date +%s)
# Only this build's wheel may be picked below: remove older ones of the package.
rm -f "$out"/engine_shake-*.whl
"$venv/bin/python" -m maturin build --quiet --release --zig --compatibility manylinux_2_28 \
    --manifest-path "$here/Cargo.toml" --out "$out" >&2
wheel="$(ls "$out"/engine_shake-*-abi3-*.whl)"
echo "   built in $(( $(date +%s) - start )) s" >&2
echo "$wheel"
