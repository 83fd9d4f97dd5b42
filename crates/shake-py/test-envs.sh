#!/usr/bin/env bash
# The environments the Python tests run in, without the package itself
# (run-tests.sh installs the wheel into the first one):
#   1. the test virtual environment (default: .venv-test in the repository,
#      or the directory given as $1; reused if it exists) with the test
#      dependencies (requirements-test.txt),
#   2. a second environment beside it ($VENV_DIR-nastran) with pyNastran
#      (requirements-nastran.txt: it needs numpy < 2), the independent reader
#      of the Nastran export,
#   3. Debian's chromium where no chromium is on PATH (the browser tests of
#      report.html; apt-get, as root or through sudo).
# Idempotent: a second run finds everything in place in a few seconds, so
# scripts/test.sh runs it beside the Rust build and run-tests.sh again.
#
#   bash crates/shake-py/test-envs.sh [VENV_DIR]
#
# Environment: PYTHON (interpreter for the venvs, default python3).
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
venv="${1:-$repo/.venv-test}"
case "$venv" in /*) ;; *) venv="$PWD/$venv" ;; esac
python="${PYTHON:-python3}"

# Creates the virtual environment $1 unless it exists, and pip-installs
# the requirements file $2 into it (extra pip arguments after).
environment() {
    local dir="$1" requirements="$2" start
    shift 2
    if [ ! -x "$dir/bin/python" ]; then
        echo "== creating virtual environment $dir"
        "$python" -m venv "$dir"
        # keep the environment out of git status
        printf '*\n' > "$dir/.gitignore"
    fi
    echo "== pip install $requirements"
    start=$(date +%s)
    "$dir/bin/python" -m pip install --quiet --disable-pip-version-check "$@" -r "$here/$requirements"
    echo "   installed in $(( $(date +%s) - start )) s"
}

environment "$venv" requirements-test.txt
# pyNastran needs numpy < 2: an environment of its own, its pins exact
environment "$venv-nastran" requirements-nastran.txt --no-deps

if ! command -v chromium >/dev/null 2>&1 && ! command -v chromium-browser >/dev/null 2>&1; then
    echo "== apt-get install chromium (the browser tests of report.html)"
    start=$(date +%s)
    sudo=""
    if [ "$(id -u)" != 0 ]; then sudo="sudo"; fi
    $sudo apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends chromium >/dev/null
    echo "   installed in $(( $(date +%s) - start )) s: $(chromium --version 2>/dev/null)"
fi
