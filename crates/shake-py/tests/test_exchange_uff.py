"""UFF 58 files written by `shake-cli --format uff58`, read back by an
independent reader (pyuff, from PyPI).

Every record's values are the exact values of frf.csv (shortest round trip)
rounded once to the 12 significant digits of the format: pyuff's numbers equal
Python's own `'%.11e' % value` parsed back, bit for bit. The abscissa, the
units, the function types and the node/direction of every record are checked
against what docs/exchange.md states."""

from __future__ import annotations

import subprocess

import numpy as np
import pytest

import shake
from test_cli import read_csv

pyuff = pytest.importorskip("pyuff")  # a pinned test dependency: installed by run-tests.sh

GRID = ("1:30:0.25", np.arange(1.0, 30.0 + 1e-9, 0.25))

# UFF specific data types (numerator and denominator) and function types.
DATA_TYPE = {"m": 8, "rad": 8, "m/s^2": 12, "rad/s^2": 12, "N": 9, "N m": 9}
INPUT_TYPE = {"m": 8, "N": 13, "N m": 13}


def run_cli(shake_cli, *args):
    return subprocess.run([str(shake_cli), *args], check=True, capture_output=True, text=True)


def rounded(values):
    """The values as the format writes them: 12 significant digits, one rounding."""
    return np.array([float("%.11e" % v) for v in values])


@pytest.fixture(scope="module")
def run_out(shake_cli, tmp_path_factory):
    out = tmp_path_factory.mktemp("uff")
    run_cli(shake_cli, "run", "example:sedan-hem", "--freq", GRID[0], "--format", "csv,uff58", "--out", str(out), "-q")
    return out


def test_frf_uff_holds_every_response_and_input_of_frf_csv(run_out):
    table = read_csv(run_out / "frf.csv")
    sets = pyuff.UFF(str(run_out / "frf.uff")).read_sets()
    pairs = table[["response", "input"]].drop_duplicates()
    assert len(sets) == len(pairs) > 300
    r = shake.Model.example("sedan-hem").frequency_response(GRID[1])
    seen = set()
    for s, (response, input_) in zip(sets, pairs.itertuples(index=False)):
        rows = table[(table["response"] == response) & (table["input"] == input_)]
        assert s["type"] == 58
        assert s["id1"] == f"{response} per {input_}"
        assert s["id2"] == "model sedan-hem"
        unit = rows["unit"].iloc[0]
        assert s["id4"] == f"unit {unit}"
        # the abscissa: an even grid in Hz, 0.25 Hz from 1 Hz
        assert s["abscissa_spacing"] == 1 and s["abscissa_spec_data_type"] == 18
        assert s["abscissa_axis_units_lab"] == "Hz"
        np.testing.assert_allclose(s["x"], GRID[1], rtol=1e-15, atol=0)
        # the values: frf.csv's exact numbers rounded once, bit for bit
        assert s["ord_data_type"] == 6 and len(s["data"]) == len(GRID[1])
        np.testing.assert_array_equal(s["data"].real, rounded(rows["real"]))
        np.testing.assert_array_equal(s["data"].imag, rounded(rows["imag"]))
        # the units: the response's SI unit over the input's (road inputs: m)
        if response.startswith("isolation"):
            assert unit == "1"
            assert s["func_type"] == 5  # a transmissibility: a ratio of two accelerations
            assert s["ordinate_spec_data_type"] == s["orddenom_spec_data_type"] == 12
        else:
            si = unit.removesuffix("/m").strip("()")
            assert f"({si})/m" == unit if " " in si or "/" in si else f"{si}/m" == unit
            assert s["func_type"] == 4
            assert s["ordinate_axis_units_lab"] == si
            assert s["ordinate_spec_data_type"] == DATA_TYPE[si]
            assert s["orddenom_axis_units_lab"] == "m"
            assert s["orddenom_spec_data_type"] == INPUT_TYPE["m"]
        # road inputs are the road under each wheel: node 2001 + i, +Z
        wheel = ["LF", "RF", "LR", "RR"].index(input_)
        assert (s["ref_node"], s["ref_dir"]) == (2001 + wheel, 3)
        key = (s["ordinate_spec_data_type"], s["func_type"], s["rsp_node"], s["rsp_dir"], s["ref_node"])
        assert key not in seen, (response, input_)  # one (node, direction) per response of a kind
        seen.add(key)


def test_nodes_and_directions_follow_the_documented_numbering(run_out):
    sets = pyuff.UFF(str(run_out / "frf.uff")).read_sets()
    point = {s["id1"].rsplit(" per ", 1)[0]: (s["rsp_node"], s["rsp_dir"], s["rsp_ent_name"]) for s in sets}
    assert point["accel:powertrain.x"] == (1, 1, "powertrain")
    assert point["disp:powertrain.rz"] == (1, 6, "powertrain")
    assert point["accel:body.z"] == (2, 3, "body")
    assert point["accel:body.ry"] == (2, 5, "body")
    assert point["disp:wheel.LR.z"] == (1003, 3, "LR")
    assert point["accel:seat.driver"] == (3001, 3, "driver")
    m = shake.Model.example("sedan-hem")
    mounts = list(m.mount_names)
    right = mounts.index("right")
    assert point["force:mount.right.z"] == (4001 + right, 3, "right")
    assert point["force:mount.right.w"] == (5001 + right, 3, "right")
    assert point["deflection:mount.right.u"] == (5001 + right, 1, "right")
    assert point["disp:mount.right.fluid"] == (5001 + right, 0, "right")
    assert point["force:body.resultant.y"] == (3, 2, "resultant")
    assert point["moment:body.resultant.x"] == (3, 4, "resultant")


def test_order_uff_matches_order_csv(shake_cli, tmp_path):
    out = tmp_path / "idle"
    run_cli(shake_cli, "idle", "example:sedan-hem", "--rpm", "600:3000:20", "--format", "csv,uff58", "--out", str(out), "-q")
    table = read_csv(out / "order.csv")
    sets = pyuff.UFF(str(out / "order.uff")).read_sets()
    responses = list(dict.fromkeys(table["response"]))
    assert len(sets) == len(responses)
    rpm = np.arange(600.0, 3000.0 + 1e-9, 20.0)
    for s, response in zip(sets, responses):
        rows = table[table["response"] == response]
        assert s["func_type"] == 27 and s["abscissa_spec_data_type"] == 19  # order function against rpm
        assert s["z_axis_value"] == 2.0 and s["z_axis_spec_data_type"] == 20  # the order
        assert s["id1"] == f"{response} at order 2 of crank_torque"
        np.testing.assert_allclose(s["x"], rpm, rtol=1e-15, atol=0)
        # order.csv holds magnitude and phase: the record's complex amplitude has them to 12 digits
        np.testing.assert_allclose(np.abs(s["data"]), rows["magnitude"], rtol=2e-11, atol=0)
        big = rows["magnitude"].to_numpy() > 1e-9 * rows["magnitude"].max()
        phase = np.degrees(np.angle(s["data"]))[big]
        dphase = (phase - rows["phase_deg"].to_numpy()[big] + 180.0) % 360.0 - 180.0
        assert np.abs(dphase).max() < 1e-8


def test_compare_uff_numbers_each_model_as_a_load_case(shake_cli, tmp_path):
    out = tmp_path / "cmp"
    run_cli(shake_cli, "compare", "example:sedan-rubber", "example:sedan-hem", "--freq", GRID[0],
            "--format", "uff58", "--no-idle", "--out", str(out), "-q")
    sets = pyuff.UFF(str(out / "compare.uff")).read_sets()
    cases = [s["load_case_id"] for s in sets]
    assert sorted(set(cases)) == [1, 2] and cases == sorted(cases)
    assert {s["id2"] for s in sets if s["load_case_id"] == 1} == {"model sedan-rubber (A)"}
    assert {s["id2"] for s in sets if s["load_case_id"] == 2} == {"model sedan-hem (B)"}
    for case, model in [(1, "sedan-rubber"), (2, "sedan-hem")]:
        r = shake.Model.example(model).frequency_response(GRID[1])
        s = next(s for s in sets if s["load_case_id"] == case and s["id1"] == "accel:seat.driver per RF")
        exact = r.response("accel:seat.driver")[:, r.input_names.index("RF")]
        np.testing.assert_array_equal(s["data"].real, rounded(exact.real))
        np.testing.assert_array_equal(s["data"].imag, rounded(exact.imag))
