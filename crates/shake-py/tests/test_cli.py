"""The Python package and the CLI give the same numbers: for the same model
and grid, `r.to_pandas()` equals the CLI's frf.csv (same rows in the same
order, real and imaginary parts bit for bit), `r.peak` equals peaks.csv and
`m.hydraulic_mount_stiffness` equals mount_stiffness.csv.

The CLI is $SHAKE_CLI, or built with `cargo build -p shake-cli` (the test is
skipped only when neither is available)."""

from __future__ import annotations

import csv
import subprocess

import numpy as np
import pytest

import shake
from conftest import CORE_EXAMPLES

import pandas as pd  # a test dependency: never skipped

CASES = {
    "sedan-hem (file)": (str(CORE_EXAMPLES / "sedan-hem.yaml"), lambda: shake.Model.from_yaml(CORE_EXAMPLES / "sedan-hem.yaml")),
    "sedan-rubber (built-in)": ("example:sedan-rubber", lambda: shake.Model.example("sedan-rubber")),
}


def read_csv(path):
    """A CSV as a DataFrame, numbers parsed by float() (exact round trip)."""
    with open(path, newline="", encoding="utf-8") as f:
        header, *rows = list(csv.reader(f))
    columns = {}
    for i, name in enumerate(header):
        values = [row[i] for row in rows]
        try:
            columns[name] = np.array([float(v) for v in values])
        except ValueError:
            columns[name] = values
    return pd.DataFrame(columns)


@pytest.fixture(scope="module", params=sorted(CASES))
def cli_run(request, shake_cli, tmp_path_factory):
    model_arg, make = CASES[request.param]
    out = tmp_path_factory.mktemp("cli")
    subprocess.run(
        [str(shake_cli), "run", model_arg, "--freq", "1:30:0.25", "--band", "4:25", "--out", str(out)],
        check=True,
        capture_output=True,
        text=True,
    )
    return make(), out


def test_frf_csv_equals_to_pandas(cli_run):
    m, out = cli_run
    cli = read_csv(out / "frf.csv")
    assert list(cli.columns) == ["frequency_hz", "response", "input", "real", "imag", "magnitude", "phase_deg", "unit"]
    f = cli["frequency_hz"].unique()
    np.testing.assert_allclose(f, np.arange(1.0, 30.0 + 1e-9, 0.25), rtol=0, atol=1e-12)
    df = m.frequency_response(f).to_pandas()
    assert len(df) == len(cli)
    np.testing.assert_array_equal(df["frequency_hz"], cli["frequency_hz"])
    assert list(df["response"].astype(str)) == list(cli["response"])
    assert list(df["input"].astype(str)) == list(cli["input"])
    np.testing.assert_array_equal(df["real"], cli["real"])
    np.testing.assert_array_equal(df["imag"], cli["imag"])
    # one magnitude and one phase function (the core's): equal to the bit
    np.testing.assert_array_equal(df["magnitude"], cli["magnitude"])
    np.testing.assert_array_equal(df["phase_deg"], cli["phase_deg"])
    assert list(df["unit"].astype(str)) == list(cli["unit"])


def test_peaks_csv_equals_peak(cli_run):
    m, out = cli_run
    peaks = read_csv(out / "peaks.csv")
    assert len(peaks) > 0
    r = m.frequency_response(np.arange(1.0, 30.0 + 1e-9, 0.25))
    for row in peaks.itertuples(index=False):
        assert row.band == "4:25" == "{:g}:{:g}".format(*shake.DEFAULT_PEAK_BAND_HZ)  # one default
        p = r.peak(row.response, row.input, band=(4.0, 25.0))
        assert r.response_unit(row.response) == row.unit
        assert p.frequency_hz == pytest.approx(row.frequency_hz, rel=1e-12), row
        assert p.magnitude == pytest.approx(row.magnitude, rel=1e-12), row
        assert str(p.at_band_edge).lower() == str(row.at_band_edge).lower(), row


def test_mount_stiffness_csv(cli_run):
    m, out = cli_run
    path = out / "mount_stiffness.csv"
    if not m.hydraulic_mount_names:
        assert not path.exists()
        return
    table = read_csv(path)
    for name in m.hydraulic_mount_names:
        rows = table[table["mount"] == name]
        k = m.hydraulic_mount_stiffness(name, rows["frequency_hz"].to_numpy())
        np.testing.assert_array_equal(k.real, rows["real"])
        np.testing.assert_array_equal(k.imag, rows["imag"])
        assert set(rows["unit"]) == {"N/m"}
