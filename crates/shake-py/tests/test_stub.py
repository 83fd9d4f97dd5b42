"""Types cannot drift from the code: the stub of the compiled module,
`shake/_shake.pyi`, matches the built `shake._shake` (checked by
`mypy.stubtest`: names, parameters, defaults, properties); the package,
whose annotations live in `_api.py` and `__init__.py` (there is no second,
hand-written stub of them), passes `mypy --strict` against that stub, and
so does a user's script calling the API; the stub and py.typed ship with
the package. Also: every public object has a numpydoc docstring."""

from __future__ import annotations

import inspect
import os
import subprocess
import sys
from pathlib import Path

import pytest

import shake
from conftest import PACKAGE_DIR

PACKAGE = Path(shake.__file__).parent
SOURCE = PACKAGE_DIR / "python"
CONFIG = PACKAGE_DIR / "pyproject.toml"

import mypy  # noqa: F401  (a test dependency: never skipped)

# A user's script: the public API as an analyst calls it, types as documented.
USER_SCRIPT = """
from typing import List, Tuple
import numpy as np
import numpy.typing as npt
import shake

m: shake.Model = shake.Model.example("sedan-hem")
r: shake.FrequencyResponse = m.frequency_response(np.arange(1.0, 30.0, 0.5), parallel=False)
a: np.ndarray = r.seat_track_acceleration
p: shake.Peak = r.peak("accel:seat.driver", "LF", band=(4.0, 25.0))
f: float = p.frequency_hz
names: List[str] = r.response_names
md: shake.Modes = m.modes()
pm: shake.PowertrainModes = m.powertrain_modes(at_hz=10.0)
i: int = pm.roll_mode
c: shake.Comparison = shake.compare(shake.Model.example("sedan-rubber"), m, [5.0, 10.0])
band: Tuple[float, float] = c.band
try:
    shake.Model.from_yaml_str("name: x")
except shake.ModelError as e:
    where: str = e.path
"""


@pytest.fixture(scope="module")
def mypy_cache(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """One mypy cache for this module's runs: the first checks numpy, pandas
    and xarray's stubs (about 13 s), the others reuse them (mypy's
    incremental mode re-checks whatever changed, the files under test
    always)."""
    return tmp_path_factory.mktemp("mypy-cache")


def run_mypy(*args: str, cwd: Path, cache: Path) -> subprocess.CompletedProcess:
    env = {**os.environ, "MYPYPATH": str(SOURCE)}
    return subprocess.run(
        [sys.executable, "-m", "mypy", "--config-file", str(CONFIG), "--cache-dir", str(cache), *args],
        cwd=cwd, env=env, capture_output=True, text=True, timeout=600,
    )


def test_stub_and_marker_ship_with_the_package():
    assert (PACKAGE / "_shake.pyi").is_file()
    assert (PACKAGE / "py.typed").is_file()
    assert not (PACKAGE / "__init__.pyi").exists(), "the annotated sources are the only types"


def test_stubtest_compiled_module_matches_its_stub(tmp_path):
    """stubtest imports the installed shake._shake and compares it with
    the stub in the source tree, both ways."""
    env = {**os.environ, "MYPYPATH": str(SOURCE)}
    p = subprocess.run(
        [sys.executable, "-m", "mypy.stubtest", "shake._shake", "--mypy-config-file", str(CONFIG)],
        cwd=tmp_path, env=env, capture_output=True, text=True, timeout=600,
    )
    assert p.returncode == 0, p.stdout + p.stderr


def test_stubtest_finds_a_wrong_stub(tmp_path):
    """The check above can fail: a stub with a renamed parameter is reported."""
    stub = (SOURCE / "shake" / "_shake.pyi").read_text(encoding="utf-8")
    wrong = stub.replace("def example(name: str)", "def example(model_name: str)")
    assert wrong != stub
    pkg = tmp_path / "stubs" / "shake"
    pkg.mkdir(parents=True)
    (pkg / "__init__.pyi").write_text("", encoding="utf-8")
    (pkg / "_shake.pyi").write_text(wrong, encoding="utf-8")
    env = {**os.environ, "MYPYPATH": str(tmp_path / "stubs")}
    p = subprocess.run(
        [sys.executable, "-m", "mypy.stubtest", "shake._shake", "--mypy-config-file", str(CONFIG)],
        cwd=tmp_path, env=env, capture_output=True, text=True, timeout=600,
    )
    assert p.returncode != 0 and "shake._shake.Model.example" in p.stdout, p.stdout + p.stderr


def test_mypy_strict_on_the_package(tmp_path, mypy_cache):
    p = run_mypy("-p", "shake", cwd=tmp_path, cache=mypy_cache)
    assert p.returncode == 0, p.stdout + p.stderr


def test_mypy_strict_on_a_user_script(tmp_path, mypy_cache):
    script = tmp_path / "user.py"
    script.write_text(USER_SCRIPT, encoding="utf-8")
    p = run_mypy(str(script), cwd=tmp_path, cache=mypy_cache)
    assert p.returncode == 0, p.stdout + p.stderr
    bad = tmp_path / "bad.py"
    bad.write_text("import shake\nx: int = shake.Model.example('sedan-hem').name\n", encoding="utf-8")
    p = run_mypy(str(bad), cwd=tmp_path, cache=mypy_cache)
    assert p.returncode != 0 and "Incompatible types in assignment" in p.stdout, p.stdout


def numpydoc_ok(doc: str) -> bool:
    return bool(doc) and len(doc.strip().splitlines()[0]) > 0


@pytest.mark.parametrize("name", sorted(n for n in shake.__all__ if n not in ("__version__", "EXAMPLES")))
def test_docstrings(name):
    obj = getattr(shake, name)
    assert numpydoc_ok(inspect.getdoc(obj)), name
    if inspect.isfunction(obj):
        doc = inspect.getdoc(obj)
        assert "Parameters\n----------" in doc and "Returns\n-------" in doc, name
    if inspect.isclass(obj):
        for mname, raw in vars(obj).items():
            if mname.startswith("_") or mname in getattr(obj, "_fields", ()):
                continue
            target = raw.__func__ if isinstance(raw, classmethod) else raw
            doc = inspect.getdoc(target)
            assert numpydoc_ok(doc), f"{name}.{mname} has no docstring"
            if inspect.isfunction(target):
                params = [p for p in inspect.signature(target).parameters if p not in ("self", "cls")]
                assert "Returns\n-------" in doc, f"{name}.{mname}: no Returns section"
                if params:
                    assert "Parameters\n----------" in doc, f"{name}.{mname}: no Parameters section"
                    for p in params:
                        assert p in doc.split("Returns")[0], f"{name}.{mname}: parameter {p} undocumented"
