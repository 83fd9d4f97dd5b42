"""An analyst installs the wheel, not a Rust toolchain: the wheel built by
build-wheel.sh ($SHAKE_WHEEL, set by run-tests.sh) installs into a fresh
virtual environment whose PATH has no cargo or rustc (binary packages only,
so nothing can be compiled), and the README quick starts (this package's and
the repository's) run there against the installed package."""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

from conftest import PACKAGE_DIR, REPO_ROOT

WHEEL = os.environ.get("SHAKE_WHEEL")
pytestmark = pytest.mark.skipif(
    not WHEEL, reason="SHAKE_WHEEL is not set (run-tests.sh builds the wheel and sets it)"
)


def quick_start(readme: Path) -> str:
    """The ```python block of the first '## Quick start' or '## Python' section that has one."""
    text = readme.read_text(encoding="utf-8")
    for section in re.findall(r"^## (?:Quick start|Python)\n(.*?)(?=^## |\Z)", text, flags=re.S | re.M):
        block = re.search(r"```python\n(.*?)```", section, flags=re.S)
        if block:
            return block.group(1)
    raise AssertionError(f"{readme}: no python block in a quick start section")


def test_wheel_is_abi3_manylinux_and_ships_types():
    name = Path(WHEEL).name
    assert name.startswith("engine_shake-") and "-abi3-" in name and "manylinux_2_28" in name, name
    files = zipfile.ZipFile(WHEEL).namelist()
    for f in ("shake/__init__.py", "shake/_api.py", "shake/_shake.pyi", "shake/py.typed"):
        assert f in files, f
    assert not any(f.endswith("__init__.pyi") for f in files)


def test_wheel_carries_the_licence():
    """MIT OR Apache-2.0: both texts inside the wheel, the expression in its metadata."""
    wheel = zipfile.ZipFile(WHEEL)
    names = wheel.namelist()
    for licence in ("LICENSE-MIT", "LICENSE-APACHE"):
        inside = [f for f in names if f.endswith(f".dist-info/licenses/{licence}")]
        assert len(inside) == 1, (licence, names)
        assert wheel.read(inside[0]) == (REPO_ROOT / licence).read_bytes()
    metadata = next(f for f in names if f.endswith(".dist-info/METADATA"))
    text = wheel.read(metadata).decode()
    assert "License-Expression: MIT OR Apache-2.0" in text, text[:800]


def test_wheel_metadata_is_what_an_index_shows():
    """Requires-Python, classifiers and the published extras; the test
    suite's pinned dependencies are not among them (requirements-test.txt)."""
    wheel = zipfile.ZipFile(WHEEL)
    metadata = next(f for f in wheel.namelist() if f.endswith(".dist-info/METADATA"))
    text = wheel.read(metadata).decode()
    headers = [line.split(": ", 1) for line in text.split("\n\n", 1)[0].splitlines() if ": " in line]
    extras = sorted(v for k, v in headers if k == "Provides-Extra")
    assert extras == ["dask", "optimize", "pandas", "plot", "xarray"], extras
    assert ("Requires-Python", ">=3.9") in [tuple(h) for h in headers]
    classifiers = [v for k, v in headers if k == "Classifier"]
    for c in ("Typing :: Typed", "Programming Language :: Rust", "Topic :: Scientific/Engineering :: Physics"):
        assert c in classifiers, classifiers
    requires = [v for k, v in headers if k == "Requires-Dist"]
    assert not any("==" in r.split(";")[0] for r in requires), requires  # no pin
    assert "Description-Content-Type: text/markdown" in text


def test_wheel_quick_start_without_cargo(tmp_path):
    venv = tmp_path / "venv"
    subprocess.run([sys.executable, "-m", "venv", str(venv)], check=True)
    vbin = venv / "bin"
    # PATH: the new environment and the system directories without a Rust toolchain.
    dirs = [str(vbin)] + [
        d for d in os.environ.get("PATH", "").split(os.pathsep)
        if d and not (Path(d) / "cargo").exists() and not (Path(d) / "rustc").exists()
    ]
    path = os.pathsep.join(dirs)
    assert shutil.which("cargo", path=path) is None and shutil.which("rustc", path=path) is None
    env = {k: v for k, v in os.environ.items() if not k.startswith(("CARGO", "RUSTUP", "PYTHON"))}
    env.update(PATH=path, VIRTUAL_ENV=str(venv), MPLBACKEND="Agg")
    pip = [str(vbin / "python"), "-m", "pip", "install", "--quiet", "--disable-pip-version-check",
           "--only-binary", ":all:", WHEEL]
    p = subprocess.run(pip, env=env, capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, p.stdout + p.stderr

    work = tmp_path / "work"  # not the repository: `import shake` must find the installed one
    work.mkdir()
    outputs = {}
    for readme in (PACKAGE_DIR / "README.md", REPO_ROOT / "README.md"):
        code = "import shake, sys\nprint('from', shake.__file__)\n" + quick_start(readme)
        p = subprocess.run([str(vbin / "python"), "-c", code], cwd=work, env=env,
                           capture_output=True, text=True, timeout=300)
        assert p.returncode == 0, f"{readme}:\n{p.stdout}{p.stderr}"
        assert f"from {venv}" in p.stdout, p.stdout
        outputs[readme] = p.stdout
    # The package's quick start prints the driver's seat-track peak.
    assert re.search(r"driver seat, LF input: \d+\.\d \(m/s\^2\)/m at \d+\.\d{3} Hz",
                     outputs[PACKAGE_DIR / "README.md"]), outputs
