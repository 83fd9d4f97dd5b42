"""The Nastran include of `shake-cli export --nastran`, read back by an
independent reader (pyNastran, from PyPI).

pyNastran needs numpy < 2, so it lives in an environment of its own
(run-tests.sh makes it from requirements-nastran.txt and names its
interpreter in $SHAKE_NASTRAN_PYTHON); a small script there dumps what it read
as JSON. The checks: every mount and link is a CBUSH between two GRIDs at its
points, in a CORD2R with its axes; the PBUSH holds its static rates and
viscous damping; and where the stiffness depends on frequency the PBUSHT's
tables give K(f) + j 2 pi f B(f) = K*(f) at every table frequency, K*(f) from
the model file's numbers (k (1 + j eta) + j w c) or, for the hydraulic mount,
from shake's `hydraulic_mount_stiffness`."""

from __future__ import annotations

import json
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest
import yaml

import shake

READER = r"""
import json, sys
from pyNastran.bdf.bdf import read_bdf
m = read_bdf(sys.argv[1], xref=False, debug=None, punch=True)
out = {
    "nodes": {i: list(map(float, n.xyz)) for i, n in m.nodes.items()},
    "coords": {i: {"origin": list(map(float, c.origin)), "axes": [list(map(float, c.i)), list(map(float, c.j)), list(map(float, c.k))]}
               for i, c in m.coords.items() if i != 0},
    "elements": {i: {"type": e.type, "pid": e.pid, "nodes": e.nodes, "cid": e.cid} for i, e in m.elements.items()},
    "pbush": {i: {"k": p.Ki, "b": p.Bi} for i, p in m.properties.items()},
    "pbusht": {i: {"k": p.k_tables, "b": p.b_tables} for i, p in m.pbusht.items()},
    "tables": {i: {"x": list(map(float, t.x)), "y": list(map(float, t.y))} for i, t in m.tables_d.items()},
}
json.dump(out, sys.stdout)
"""

FREQ = ("1:100:0.5", np.arange(1.0, 100.0 + 1e-9, 0.5))


@pytest.fixture(scope="module")
def nastran_python() -> str:
    given = os.environ.get("SHAKE_NASTRAN_PYTHON")
    if not given:
        if os.environ.get("CI"):
            pytest.fail("SHAKE_NASTRAN_PYTHON is not set: run-tests.sh makes the pyNastran environment")
        pytest.skip("SHAKE_NASTRAN_PYTHON is not set (run-tests.sh makes the pyNastran environment)")
    return given


def the_model(shake_cli) -> dict:
    """sedan-hem with every kind of direction: a lumped hydraulic mount,
    viscous rubber, loss factors, rotational rates, a measured axis and a
    link with a loss factor (SI, as `shake-cli example` prints it)."""
    text = subprocess.run([str(shake_cli), "example", "sedan-hem"], check=True, capture_output=True, text=True).stdout
    doc = yaml.safe_load(text)
    mounts = {m["name"]: m for m in doc["mounts"]}
    mounts["left"].pop("damping", None)
    mounts["left"]["loss_factor"] = [0.12, 0.10, 0.15]
    mounts["left"]["rotational_stiffness"] = [150.0, 150.0, 80.0]
    mounts["left"]["rotational_loss_factor"] = [0.1, 0.1, 0.2]
    rear = mounts["rear"]
    rear["stiffness"][2] = 0.0
    rear["damping"][2] = 0.0
    rear["measured"] = {"w": {"frequency_hz": [0.5, 20.0, 120.0], "storage": [40.0e3, 44.0e3, 52.0e3],
                              "loss_angle_deg": [4.0, 7.0, 9.0]}}
    doc["links"] = [{"name": "torque-strut", "powertrain_point": [0.25, 0.0, 0.45], "body_point": [0.55, 0.1, 0.40],
                     "stiffness": 3.0e5, "loss_factor": 0.2}]
    return doc


@pytest.fixture(scope="module")
def exported(shake_cli, nastran_python, tmp_path_factory):
    tmp = tmp_path_factory.mktemp("nastran")
    doc = the_model(shake_cli)
    model_path = tmp / "car.yaml"
    model_path.write_text(yaml.safe_dump(doc, sort_keys=False))
    bdf = tmp / "car.bdf"
    subprocess.run([str(shake_cli), "export", str(model_path), "--nastran", str(bdf), "--freq", FREQ[0],
                    "--id-offset", "5000000", "-q"], check=True, capture_output=True, text=True)
    read = subprocess.run([nastran_python, "-c", READER, str(bdf)], check=True, capture_output=True, text=True)
    deck = json.loads(read.stdout)
    deck = {key: {int(i): v for i, v in value.items()} for key, value in deck.items()}
    return doc, shake.Model.from_yaml(model_path), deck


def rounded(values):
    """As the deck writes them: 10 significant digits, one rounding."""
    return np.array([float("%.9e" % v) for v in values])


def test_every_mount_and_link_is_a_cbush_in_its_own_axes(exported):
    doc, model, deck = exported
    mounts, links = doc["mounts"], doc["links"]
    assert len(deck["elements"]) == len(mounts) + len(links)
    for k, m in enumerate(mounts, start=1):
        eid = 5_000_000 + 1000 + k
        e = deck["elements"][eid]
        assert e["type"] == "CBUSH" and e["pid"] == eid and e["cid"] == eid
        ga, gb = e["nodes"]
        assert (ga, gb) == (5_000_000 + 1000 + k, 5_000_000 + 2000 + k)
        np.testing.assert_array_equal(deck["nodes"][ga], rounded(m["position"]))
        np.testing.assert_array_equal(deck["nodes"][gb], rounded(m["position"]))
        axes = m.get("axes", {"u": [1.0, 0.0, 0.0], "w": [0.0, 0.0, 1.0]})
        u, w = np.array(axes["u"]), np.array(axes["w"])
        frame = deck["coords"][eid]
        np.testing.assert_allclose(frame["axes"], [u, np.cross(w, u), w], atol=1e-9)
        np.testing.assert_allclose(frame["origin"], m["position"], atol=1e-12)
    for k, link in enumerate(links, start=1):
        eid = 5_000_000 + 3000 + k
        ga, gb = deck["elements"][eid]["nodes"]
        np.testing.assert_array_equal(deck["nodes"][ga], rounded(link["powertrain_point"]))
        np.testing.assert_array_equal(deck["nodes"][gb], rounded(link["body_point"]))
        along = np.subtract(link["body_point"], link["powertrain_point"])
        np.testing.assert_allclose(deck["coords"][eid]["axes"][0], along / np.linalg.norm(along), atol=1e-9)


def direction_k_star(doc, model, name, axis, f):
    """K*(f) of one mount direction from the model file's numbers (u, v, w,
    then rotations), or shake's hydraulic-mount stiffness."""
    m = next(m for m in doc["mounts"] if m["name"] == name)
    w = 2 * np.pi * f
    if axis == 2 and "hydraulic" in m:
        return np.asarray(model.hydraulic_mount_stiffness(name, f))
    if axis == 2 and "measured" in m:
        return None  # checked against shake's own table in its own test
    if axis < 3:
        k = m["stiffness"][axis]
        c = m.get("damping", [0.0] * 3)[axis]
        eta = m.get("loss_factor", [0.0] * 3)[axis]
    else:
        k = m["rotational_stiffness"][axis - 3]
        c = m.get("rotational_damping", [0.0] * 3)[axis - 3]
        eta = m.get("rotational_loss_factor", [0.0] * 3)[axis - 3]
    return k * (1 + 1j * eta) + 1j * w * c


def test_pbusht_tables_give_shakes_dynamic_stiffness(exported):
    doc, model, deck = exported
    f = FREQ[1]
    checked = []
    for k, m in enumerate(doc["mounts"], start=1):
        pid = 5_000_000 + 1000 + k
        pbush = deck["pbush"][pid]
        tables = deck["pbusht"].get(pid)
        for axis in range(6):
            if axis >= 3 and "rotational_stiffness" not in m:
                assert pbush["k"][axis] is None
                continue
            dynamic = tables is not None and tables["k"][axis] is not None
            frequency_dependent = ("hydraulic" in m and axis == 2) or ("measured" in m and axis == 2) or any(
                m.get(key, [0.0] * 3)[axis % 3] > 0
                for key in (["loss_factor"] if axis < 3 else ["rotational_loss_factor"]))
            assert dynamic == frequency_dependent, (m["name"], axis)
            if not dynamic:
                # frequency-independent: k + j w c from the PBUSH alone
                assert pbush["k"][axis] == rounded([m["stiffness"][axis]])[0]
                assert pbush["b"][axis] == rounded([m.get("damping", [0.0] * 3)[axis]])[0]
                continue
            tk, tb = deck["tables"][tables["k"][axis]], deck["tables"][tables["b"][axis]]
            np.testing.assert_array_equal(tk["x"], rounded(f))
            np.testing.assert_array_equal(tb["x"], rounded(f))
            expected = direction_k_star(doc, model, m["name"], axis, f)
            if expected is None:
                continue
            # bit for bit with the exact values rounded once to 10 digits
            np.testing.assert_array_equal(tk["y"], rounded(expected.real))
            np.testing.assert_array_equal(tb["y"], rounded(expected.imag / (2 * np.pi * f)))
            k_star = np.array(tk["y"]) + 1j * 2 * np.pi * f * np.array(tb["y"])
            np.testing.assert_allclose(k_star, expected, rtol=1e-9)
            checked.append((m["name"], axis))
    assert ("right", 2) in checked and ("left", 4) in checked and ("left", 0) in checked
    # the hydraulic mount's static rate is K*(0), the fluid at rest
    right = 1 + [m["name"] for m in doc["mounts"]].index("right")
    k0 = model.hydraulic_mount_stiffness("right", [0.0])[0].real
    assert deck["pbush"][5_000_000 + 1000 + right]["k"][2] == rounded([k0])[0]
    # the link: K*(f) = k (1 + j eta) along its axis only
    link = doc["links"][0]
    tables = deck["pbusht"][5_000_000 + 3001]
    assert tables["k"][1:] == [None] * 5
    ky = deck["tables"][tables["k"][0]]["y"]
    by = deck["tables"][tables["b"][0]]["y"]
    np.testing.assert_array_equal(ky, rounded(np.full(f.shape, link["stiffness"])))
    np.testing.assert_array_equal(by, rounded(link["stiffness"] * link["loss_factor"] / (2 * np.pi * f)))


def test_the_measured_axis_follows_its_table(exported):
    """A measured axis's K(f) and B(f) pass through the table's own points
    (PCHIP interpolates storage and loss angle through them)."""
    doc, model, deck = exported
    rear = 1 + [m["name"] for m in doc["mounts"]].index("rear")
    tables = deck["pbusht"][5_000_000 + 1000 + rear]
    ky = np.array(deck["tables"][tables["k"][2]]["y"])
    by = np.array(deck["tables"][tables["b"][2]]["y"])
    f = FREQ[1]
    loss = np.degrees(np.arctan2(2 * np.pi * f * by, ky))
    table = doc["mounts"][rear - 1]["measured"]["w"]
    # at the table's own frequencies inside the grid (20 Hz) storage and loss angle are the table's
    i = int(np.argmin(abs(f - 20.0)))
    assert ky[i] == pytest.approx(table["storage"][1], rel=1e-9)
    assert loss[i] == pytest.approx(table["loss_angle_deg"][1], abs=1e-7)
    assert np.all(np.diff(ky) > 0)  # PCHIP of an increasing table stays monotone


def test_refusals(shake_cli, tmp_path):
    hold = tmp_path / "keep.bdf"
    hold.write_text("precious")
    for args, needle in [
        (["--freq", "0:10:1"], "table frequencies are finite and > 0 Hz"),
        (["--id-offset", "99999000"], "the largest a Nastran field holds"),
    ]:
        r = subprocess.run([str(shake_cli), "export", "example:sedan-hem", "--nastran", str(hold), *args],
                           capture_output=True, text=True)
        assert r.returncode == 2 and needle in r.stderr, r.stderr
        assert hold.read_text() == "precious"
