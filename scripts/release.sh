#!/usr/bin/env bash
# Builds and checks everything a release publishes, then (with --publish and
# the registries' credentials) publishes it:
#   1. the Python wheel (crates/shake-py/build-wheel.sh: abi3, manylinux_2_28)
#      and the source distribution (maturin sdist), into target/release-dist;
#   2. `twine check` on both (the metadata PyPI renders);
#   3. the wheel installed into a fresh virtual environment with no cargo on
#      PATH, and the README's Python quick start run there;
#   4. `cargo publish --dry-run` of shake-core and shake-cli (package, build
#      from the packaged sources, no upload).
# With --publish it then uploads: `twine upload` (TWINE_USERNAME=__token__,
# TWINE_PASSWORD=<PyPI token>) and `cargo publish -p shake-core -p shake-cli`
# (CARGO_REGISTRY_TOKEN=<crates.io token>). The project holds no credentials:
# publishing is this one command run by whoever does.
#
#   bash scripts/release.sh [--publish]
set -euo pipefail
cd "$(dirname "$0")/.."
repo="$PWD"
publish=0
case "${1:-}" in
    --publish) publish=1 ;;
    "") ;;
    *) echo "usage: bash scripts/release.sh [--publish]" >&2; exit 2 ;;
esac
python="${PYTHON:-python3}"
dist="$repo/target/release-dist"
rm -rf "$dist"
mkdir -p "$dist"

echo "== wheel"
wheel="$(bash crates/shake-py/build-wheel.sh "$dist" | tail -n 1)"
build_venv="${BUILD_VENV:-$repo/.venv-build}"
echo "== sdist"
"$build_venv/bin/python" -m maturin sdist --manifest-path crates/shake-py/Cargo.toml --out "$dist" >&2
sdist="$(ls "$dist"/engine_shake-*.tar.gz)"

echo "== twine check"
"$build_venv/bin/python" -m pip install --quiet --disable-pip-version-check "twine>=6,<7"
"$build_venv/bin/python" -m twine check --strict "$wheel" "$sdist"

echo "== the wheel in a fresh environment without cargo"
fresh="$(mktemp -d)"
trap 'rm -rf "$fresh"' EXIT
"$python" -m venv "$fresh/venv"
"$fresh/venv/bin/python" -m pip install --quiet --disable-pip-version-check "$wheel"
# The README's quick start, with PATH holding only the environment and the system.
quick="$(sed -n '/^## Python/,/^## /p' README.md | sed -n '/^```python$/,/^```$/p' | sed '1d;$d')"
(cd "$fresh" && env -i HOME="$fresh" PATH="$fresh/venv/bin:/usr/bin:/bin" \
    "$fresh/venv/bin/python" -c "$quick")
echo "   the quick start ran with shake $("$fresh/venv/bin/python" -c 'import shake; print(shake.__version__)')"

echo "== cargo publish --dry-run (shake-core, shake-cli)"
# cargo verifies shake-cli against the shake-core it just packaged, through a
# local registry overlay; a registry crate of one version is taken as never
# changing, so what an earlier run of the same version unpacked
# ($CARGO_HOME/registry/src/-<hash>/) and built (in the target directory)
# would be used instead of this tree's: remove the unpacked copy and build
# in a target directory of this release's own.
rm -rf "${CARGO_HOME:-$HOME/.cargo}"/registry/src/-*/shake-core-*
CARGO_TARGET_DIR="$dist/cargo-target" \
cargo publish --dry-run --quiet -p shake-core -p shake-cli

rm -rf "$dist/cargo-target"
echo "== built and checked:"
ls -l "$dist"
if [ "$publish" = 1 ]; then
    echo "== publishing"
    "$build_venv/bin/python" -m twine upload "$wheel" "$sdist"
    cargo publish -p shake-core -p shake-cli
else
    echo "(nothing uploaded: bash scripts/release.sh --publish uploads, with TWINE_PASSWORD and CARGO_REGISTRY_TOKEN set)"
fi
