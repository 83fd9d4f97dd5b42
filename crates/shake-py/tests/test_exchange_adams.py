"""The Adams bushing property files of `shake-cli export --adams DIR`, read
back by a TeimOrbit reader written here from the format's rules (blocks in
brackets, `KEY = value` lines, `{column names}` tables, `$` comments),
independent of the writer. No reader of Adams property files is on PyPI.

The checks: one file per mount and link, named after it; SI units; per
direction the curve is linear with slope K and the damping constant C, where
K + j 2 pi f C is shake's K*(f) at --at-hz f (the model file's numbers, or
the hydraulic mount's stiffness from `hydraulic_mount_stiffness`), and
without --at-hz the static rate and viscous damping; bushings.csv gives the
points and axes; a bad frequency writes nothing."""

from __future__ import annotations

import csv
import subprocess
from pathlib import Path
from typing import Any, Dict

import numpy as np
import pytest
import yaml

import shake
from test_exchange_nastran import direction_k_star, the_model

CURVES = ["X_FORCE", "Y_FORCE", "Z_FORCE", "X_TORQUE", "Y_TORQUE", "Z_TORQUE"]
DAMPING = ["TX", "TY", "TZ", "RX", "RY", "RZ"]


def read_teim_orbit(path: Path) -> Dict[str, Any]:
    """Blocks of a TeimOrbit file: a dict of `KEY = value` (strings
    unquoted, numbers as float) or, for a table, `{"columns": [...],
    "rows": [[...], ...]}`; the `(COMMENTS)` strings under "comments"."""
    blocks: Dict[str, Any] = {}
    block = None
    for raw in path.read_text(encoding="ascii").splitlines():
        line = raw.strip()
        if not line or line.startswith("$"):
            continue
        if line.startswith("[") and line.endswith("]"):
            block = line[1:-1]
            blocks[block] = {}
            continue
        assert block is not None, raw
        here = blocks[block]
        if line == "(COMMENTS)":
            here["comments"] = []
        elif line.startswith("{") and line.endswith("}"):
            if "comments" in here and line == "{comment_string}":
                continue
            here["columns"] = line[1:-1].split()
            here["rows"] = []
        elif line.startswith("'") and "comments" in here:
            here["comments"].append(line[1:-1])
        elif "=" in line and "columns" not in here:
            key, value = (s.strip() for s in line.split("=", 1))
            here[key] = value[1:-1] if value.startswith("'") else float(value)
        else:
            here["rows"].append([float(v) for v in line.split()])
    return blocks


@pytest.fixture(scope="module", params=[None, 25.0], ids=["static", "at-25-hz"])
def exported(request, shake_cli, tmp_path_factory):
    tmp = tmp_path_factory.mktemp("adams")
    doc = the_model(shake_cli)
    model_path = tmp / "car.yaml"
    model_path.write_text(yaml.safe_dump(doc, sort_keys=False))
    out = tmp / "bushings"
    at = [] if request.param is None else ["--at-hz", str(request.param)]
    subprocess.run([str(shake_cli), "export", str(model_path), "--adams", str(out), *at, "-q"],
                   check=True, capture_output=True, text=True)
    return doc, shake.Model.from_yaml(model_path), out, request.param


def test_one_file_per_element_with_si_units(exported):
    doc, _, out, at_hz = exported
    names = [f"mount_{m['name']}.bus" for m in doc["mounts"]] + [f"link_{l['name']}.bus" for l in doc["links"]]
    assert sorted(p.name for p in out.iterdir()) == sorted(
        names + ["bushings.csv", "export.txt", ".shake-output.json"])
    for name in names:
        b = read_teim_orbit(out / name)
        assert b["MDI_HEADER"]["FILE_TYPE"] == "bus"
        assert b["UNITS"] == {"LENGTH": "meter", "ANGLE": "radians", "FORCE": "newton", "MASS": "kg",
                              "TIME": "second"}
        assert set(CURVES) <= set(b)
        assert b["X_FORCE"]["columns"] == ["disp", "force"]
        assert b["X_TORQUE"]["columns"] == ["angle", "torque"]
        said = " ".join(b["MDI_HEADER"]["comments"])
        assert ("static rates" in said) == (at_hz is None)


def slope_and_damping(b, axis):
    rows = np.array(b[CURVES[axis]]["rows"])
    x, force = rows[:, 0], rows[:, 1]
    assert len(x) >= 3 and np.all(np.diff(x) > 0) and x[0] == -x[-1]
    k = force[-1] / x[-1]
    # linear through the origin
    np.testing.assert_allclose(force, k * x, rtol=1e-15, atol=1e-300)
    return k, b["DAMPING"][DAMPING[axis]]


def test_every_direction_states_shakes_dynamic_stiffness(exported):
    doc, model, out, at_hz = exported
    f = 25.0 if at_hz is None else at_hz
    checked = []
    for m in doc["mounts"]:
        b = read_teim_orbit(out / f"mount_{m['name']}.bus")
        for axis in range(6):
            k, c = slope_and_damping(b, axis)
            if axis >= 3 and "rotational_stiffness" not in m:
                assert (k, c) == (0.0, 0.0)
                continue
            if at_hz is None:
                if axis == 2 and "hydraulic" in m:
                    # the fluid at rest: K*(0)
                    want_k = model.hydraulic_mount_stiffness(m["name"], [0.0])[0].real
                    want_c = m["damping"][2]
                elif axis == 2 and "measured" in m:
                    continue
                else:
                    group = "" if axis < 3 else "rotational_"
                    want_k = m[f"{group}stiffness"][axis % 3]
                    want_c = m.get(f"{group}damping", [0.0] * 3)[axis % 3]
                np.testing.assert_allclose([k, c], [want_k, want_c], rtol=1e-14)
            else:
                expected = direction_k_star(doc, model, m["name"], axis, np.array([f]))
                if expected is None:
                    continue
                np.testing.assert_allclose(k + 2j * np.pi * f * c, expected[0], rtol=1e-13)
            checked.append((m["name"], axis))
    assert ("right", 2) in checked and ("left", 4) in checked and ("left", 0) in checked
    # the link: along its axis (x) only
    link = doc["links"][0]
    b = read_teim_orbit(out / f"link_{link['name']}.bus")
    k, c = slope_and_damping(b, 0)
    eta = link["loss_factor"] if at_hz is not None else 0.0
    np.testing.assert_allclose(k + 2j * np.pi * f * c, link["stiffness"] * (1 + 1j * eta), rtol=1e-13)
    assert all(slope_and_damping(b, a) == (0.0, 0.0) for a in range(1, 6))


def test_hydraulic_mount_at_the_frequency_asked(exported):
    """At 25 Hz the hydraulic mount is stiffer and more damped than its
    static rate says (above its notch): the file follows."""
    doc, model, out, at_hz = exported
    k, c = slope_and_damping(read_teim_orbit(out / "mount_right.bus"), 2)
    static = model.hydraulic_mount_stiffness("right", [0.0])[0].real
    k_25 = model.hydraulic_mount_stiffness("right", [25.0])[0]
    assert k_25.real > 1.5 * static
    if at_hz is None:
        assert k == pytest.approx(static, rel=1e-14) and c == doc["mounts"][0]["damping"][2]
    else:
        assert k == pytest.approx(k_25.real, rel=1e-14)
        assert c == pytest.approx(k_25.imag / (2 * np.pi * at_hz), rel=1e-14)


def test_bushings_csv_gives_points_and_axes(exported):
    doc, _, out, _ = exported
    with open(out / "bushings.csv", newline="", encoding="utf-8") as f:
        rows = list(csv.DictReader(f))
    assert [r["element"] for r in rows] == [m["name"] for m in doc["mounts"]] + [l["name"] for l in doc["links"]]
    for r, m in zip(rows, doc["mounts"]):
        assert r["kind"] == "mount" and r["file"] == f"mount_{m['name']}.bus"
        i = [float(r[f"i_{a}_m"]) for a in "xyz"]
        j = [float(r[f"j_{a}_m"]) for a in "xyz"]
        assert i == j == m["position"]
        axes = m.get("axes", {"u": [1.0, 0.0, 0.0], "w": [0.0, 0.0, 1.0]})
        u, w = np.array(axes["u"]), np.array(axes["w"])
        got = np.array([[float(r[f"{n}_axis_{a}"]) for a in "xyz"] for n in "xyz"])
        np.testing.assert_allclose(got, [u, np.cross(w, u), w], atol=1e-12)
    link, r = doc["links"][0], rows[-1]
    assert r["kind"] == "link"
    assert [float(r[f"i_{a}_m"]) for a in "xyz"] == link["powertrain_point"]
    assert [float(r[f"j_{a}_m"]) for a in "xyz"] == link["body_point"]
    along = np.subtract(link["body_point"], link["powertrain_point"])
    np.testing.assert_allclose([float(r[f"x_axis_{a}"]) for a in "xyz"], along / np.linalg.norm(along), atol=1e-12)


@pytest.mark.parametrize("hz", ["0", "-3", "nan", "inf", "2e12"])
def test_a_bad_frequency_writes_nothing(shake_cli, tmp_path, hz):
    p = subprocess.run([str(shake_cli), "export", "example:sedan-hem", "--adams", str(tmp_path / "o"),
                        "--at-hz", hz], capture_output=True, text=True)
    assert p.returncode == 2, p.stderr
    assert "--adams" in p.stderr or "--at-hz" in p.stderr
    assert not (tmp_path / "o").exists()
