#!/usr/bin/env bash
# Tests of the Python package, from a clean checkout:
#   1. builds the wheel an analyst installs (build-wheel.sh: abi3, release,
#      manylinux_2_28-checked), unless $SHAKE_WHEEL names one already built,
#   2. prepares the test environments (test-envs.sh: the virtual
#      environment, default .venv-test in the repository or the directory
#      given as $1, with requirements-test.txt; the pyNastran one beside it,
#      named in $SHAKE_NASTRAN_PYTHON; chromium) and installs the wheel into
#      the first,
#   3. builds shake-cli (the tests compare with its frf.csv),
#   4. runs pytest on crates/shake-py/tests and the repository's top-level
#      tests/ (cross-face acceptance), with SHAKE_WHEEL set, so that
#      tests/test_wheel.py installs the same wheel into a fresh environment
#      without cargo; extra arguments go to pytest.
# Exits non-zero if any step or any test fails.
#
#   bash crates/shake-py/run-tests.sh [VENV_DIR] [PYTEST_ARGS...]
#
# Environment: PYTHON (interpreter for the venvs, default python3),
# CARGO_TARGET_DIR (honoured by cargo and maturin), SHAKE_CLI (use this
# binary instead of building one), SHAKE_WHEEL (use this wheel instead of
# building one).
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
venv="${1:-$repo/.venv-test}"
shift $(( $# > 0 ? 1 : 0 ))
case "$venv" in /*) ;; *) venv="$PWD/$venv" ;; esac
python="${PYTHON:-python3}"

cd "$repo"

if [ -z "${SHAKE_WHEEL:-}" ]; then
    SHAKE_WHEEL="$(bash "$here/build-wheel.sh" | tail -n 1)"
fi
export SHAKE_WHEEL
echo "   SHAKE_WHEEL=$SHAKE_WHEEL"

bash "$here/test-envs.sh" "$venv"
vpy="$venv/bin/python"
export SHAKE_NASTRAN_PYTHON="$venv-nastran/bin/python"

echo "== pip install the wheel"
start=$(date +%s)
# The version does not change between builds: remove the installed package
# (also under its former distribution name) so that this wheel is installed.
"$vpy" -m pip uninstall --quiet --yes engine-shake shake >/dev/null 2>&1 || true
"$vpy" -m pip install --quiet --disable-pip-version-check "$SHAKE_WHEEL"
echo "   installed in $(( $(date +%s) - start )) s: $("$vpy" -c 'import shake; print("shake", shake.__version__, "from", shake.__file__)')"

if [ -z "${SHAKE_CLI:-}" ]; then
    echo "== cargo build -p shake-cli"
    cargo build --quiet -p shake-cli
    target_dir="$(cargo metadata --format-version 1 --no-deps | "$vpy" -c 'import json, sys; print(json.load(sys.stdin)["target_directory"])')"
    export SHAKE_CLI="$target_dir/debug/shake-cli"
fi
echo "   SHAKE_CLI=$SHAKE_CLI"

echo "== pytest crates/shake-py/tests and the top-level tests/"
cd "$here"
exec "$vpy" -m pytest -ra tests "$repo/tests" "$@"
