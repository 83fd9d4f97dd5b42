"""scripts/bench_study.py, the side-by-side bench of a study (the Python
loop against Study.evaluate), runs and finds both sides agreeing to 1e-6 on
a few designs; its timings are printed, not asserted (the bench is for
measuring, docs/study-python.md has the figures)."""

from __future__ import annotations

import subprocess
import sys

from conftest import REPO_ROOT

SCRIPT = REPO_ROOT / "scripts" / "bench_study.py"


def test_bench_study_agrees_on_a_few_designs():
    p = subprocess.run(
        [sys.executable, str(SCRIPT), "--designs", "12", "--repeats", "1"],
        capture_output=True, text=True, timeout=600,
    )
    assert p.returncode == 0, p.stdout + p.stderr
    lines = p.stdout.splitlines()
    assert any(l.startswith("python loop") and "designs/s" in l for l in lines), p.stdout
    assert any(l.startswith("Study.evaluate") and "designs/s" in l for l in lines), p.stdout
    assert lines[-1].startswith("agree: largest relative difference"), p.stdout
