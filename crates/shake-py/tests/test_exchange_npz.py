"""The columnar copies of `run --format npz` (frf.npz) and `idle --format
npz` (order.npz), read by numpy itself (no pickle): the same axes,
labels, units and numbers as frf.csv / order.csv (bit for bit) and as the
Python API's results."""

from __future__ import annotations

import subprocess
import zipfile

import numpy as np
import pytest

import shake
from test_cli import read_csv


def test_frf_npz_is_frf_csv_as_labelled_arrays(shake_cli, tmp_path, hem):
    out = tmp_path / "o"
    subprocess.run([str(shake_cli), "run", "example:sedan-hem", "--format", "csv,npz", "--out", str(out), "-q"],
                   check=True)
    assert zipfile.ZipFile(out / "frf.npz").testzip() is None
    with np.load(out / "frf.npz", allow_pickle=False) as z:
        arrays = {k: z[k] for k in z.files}
    assert sorted(arrays) == ["frequency_hz", "frf", "input", "response", "unit"]
    f, names, inputs, frf, unit = (arrays[k] for k in ("frequency_hz", "response", "input", "frf", "unit"))
    assert frf.dtype == np.complex128 and frf.shape == (len(f), len(names), len(inputs))
    assert unit.shape == (len(names), len(inputs))
    # the CSV, row by row (frequency, response, input; C order)
    table = read_csv(out / "frf.csv")
    assert len(table) == frf.size
    np.testing.assert_array_equal(np.repeat(f, len(names) * len(inputs)), table["frequency_hz"])
    assert list(np.tile(np.repeat(names, len(inputs)), len(f))) == list(table["response"])
    assert list(np.tile(inputs, len(f) * len(names))) == list(table["input"])
    np.testing.assert_array_equal(frf.reshape(-1).real, table["real"])
    np.testing.assert_array_equal(frf.reshape(-1).imag, table["imag"])
    assert list(np.tile(unit.reshape(-1), len(f))) == list(table["unit"])
    # and the Python API's result on the CLI's grid
    r = hem.frequency_response(f)
    np.testing.assert_array_equal(r.frequency_hz, f)
    assert list(names) == r.response_names and list(inputs) == r.input_names
    for k, name in enumerate(names):
        np.testing.assert_array_equal(frf[:, k, :], r.response(name))
        assert list(unit[k]) == [r.response_unit(name, j) for j in range(len(inputs))]


def test_order_npz_is_order_csv_as_labelled_arrays(shake_cli, tmp_path, hem):
    out = tmp_path / "o"
    subprocess.run([str(shake_cli), "idle", "example:sedan-hem", "--rpm", "600:3000:10", "--order", "2",
                    "--torque", "60", "--format", "csv,npz", "--out", str(out), "-q"], check=True)
    with np.load(out / "order.npz", allow_pickle=False) as z:
        a = {k: z[k] for k in z.files}
    assert sorted(a) == ["frequency_hz", "order", "response", "rpm", "unit", "value"]
    assert a["order"].shape == () and a["order"] == 2.0
    n, m = len(a["rpm"]), len(a["response"])
    assert a["value"].shape == (n, m) and a["unit"].shape == (m,)
    np.testing.assert_array_equal(a["frequency_hz"], 2 * a["rpm"] / 60)
    table = read_csv(out / "order.csv")
    assert len(table) == n * m
    # (numpy's abs and the CLI's hypot may differ in the last bit)
    np.testing.assert_allclose(np.abs(a["value"]).reshape(-1), table["magnitude"], rtol=1e-15, atol=0)
    np.testing.assert_allclose(np.degrees(np.angle(a["value"])).reshape(-1), table["phase_deg"], rtol=0,
                               atol=1e-12)
    assert list(np.tile(a["unit"], n)) == list(table["unit"])
    o = hem.order_response(a["rpm"], order=2, amplitude=60.0)
    for k in (0, m // 2, m - 1):
        name = str(a["response"][k])
        np.testing.assert_array_equal(a["value"][:, k], o.response(name))
        assert a["unit"][k] == o.response_unit(name)


def test_npz_needs_out_and_compare_refuses_it(shake_cli, tmp_path):
    for args in (["idle", "example:sedan-hem", "--format", "npz", "--report", str(tmp_path / "r.html")],
                 ["compare", "example:sedan-hem", "example:sedan-rubber", "--format", "npz",
                  "--out", str(tmp_path / "c")]):
        p = subprocess.run([str(shake_cli), *args], capture_output=True, text=True, cwd=tmp_path)
        assert p.returncode == 2, (args, p.stderr)
        assert "npz" in p.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == []


@pytest.fixture(scope="module")
def hem():
    return shake.Model.example("sedan-hem")
