"""Documentation cannot drift: every ```python block of README.md runs (in
order, in one namespace), the docstring examples pass as doctests, the
example script writes its PNG, and the benchmark scripts run and agree with
numpy to 1e-9. (Speed is measured by the bench scripts, never asserted in a
test: bench/overhead.py and bench/bench_vs_numpy.py print medians and ratios.)"""

from __future__ import annotations

import doctest
import os
import re
import subprocess
import sys

import pytest

import shake
from conftest import PACKAGE_DIR


def readme_blocks():
    text = (PACKAGE_DIR / "README.md").read_text(encoding="utf-8")
    return re.findall(r"```python\n(.*?)```", text, flags=re.S)


def test_readme_python_blocks_run(tmp_path, monkeypatch, capsys):
    import pandas  # noqa: F401  (a test dependency: never skipped)
    blocks = readme_blocks()
    assert len(blocks) >= 4
    monkeypatch.chdir(tmp_path)
    namespace: dict = {}
    for i, code in enumerate(blocks):
        exec(compile(code, f"README.md python block {i + 1}", "exec"), namespace)
    out = capsys.readouterr().out
    assert "driver seat, LF input: " in out
    assert "mounts[0].hydraulic.track_area: must be > 0" in out
    assert "body bounce 61%" in out and "torque roll axis [" in out
    assert (tmp_path / "car.yaml").is_file()


def test_doctests():
    """The public objects live in shake._api but carry __module__ = "shake",
    so doctest finds their examples through the package."""
    failures, tried = doctest.testmod(shake, optionflags=doctest.NORMALIZE_WHITESPACE, report=True)
    assert tried >= 10
    assert failures == 0


def run_script(*args, timeout=600):
    return subprocess.run([sys.executable, *map(str, args)], capture_output=True, text=True,
                          timeout=timeout, env={**os.environ, "MPLBACKEND": "Agg"})


def test_example_script_writes_png(tmp_path):
    import matplotlib  # noqa: F401  (a test dependency: never skipped)
    out = tmp_path / "seat.png"
    p = run_script(PACKAGE_DIR / "examples" / "seat_track_hem_vs_rubber.py", out, "--step", "0.05")
    assert p.returncode == 0, p.stderr
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert out.stat().st_size > 20_000


def test_bench_vs_numpy_agrees():
    p = run_script(PACKAGE_DIR / "bench" / "bench_vs_numpy.py", "--points", "2000", "--repeats", "1")
    assert p.returncode == 0, p.stdout + p.stderr
    assert "agree" in p.stdout and "speed ratio numpy/shake" in p.stdout


def test_overhead_script_runs():
    p = run_script(PACKAGE_DIR / "bench" / "overhead.py", "--points", "2000", "--repeats", "3")
    assert p.returncode == 0, p.stdout + p.stderr
    assert "worst ratio" in p.stdout


def test_every_python_model_method_the_docs_name_exists():
    """`Model.name` (Python's dotted form, not Rust's `Model::name`) in the
    docs and READMEs names a real attribute of shake.Model."""
    from conftest import REPO_ROOT
    pages = sorted((REPO_ROOT / "docs").glob("*.md")) + [REPO_ROOT / "README.md", PACKAGE_DIR / "README.md"]
    named = set()
    for page in pages:
        named.update(re.findall(r"`(?:shake\.)?Model\.([A-Za-z_]\w*)", page.read_text(encoding="utf-8")))
    assert "from_yaml" in named
    missing = sorted(n for n in named if not hasattr(shake.Model, n))
    assert not missing, missing
