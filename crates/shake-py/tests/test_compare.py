"""shake.compare is the core's comparison as a table: one row per response
and input present in both models, each side's refined peak equal to
FrequencyResponse.peak on the same grid, changes in percent as
100 (b - a) / a; it goes into pandas directly."""

from __future__ import annotations

import pickle

import numpy as np
import pytest

import shake
from conftest import FREQUENCY_TOL_HZ, MAGNITUDE_TOL, reference_seat_peaks

# The CLI's comparison.csv header (the contract both faces keep).
COLUMNS = [
    "response", "input", "unit", "band",
    "a_model", "a_frequency_hz", "a_magnitude", "a_at_band_edge",
    "b_model", "b_frequency_hz", "b_magnitude", "b_at_band_edge",
    "frequency_change_percent", "magnitude_change_percent",
]
NUMERIC = [c for c in COLUMNS if c not in ("response", "input", "unit", "band", "a_model", "b_model")]
F = np.arange(4.0, 25.0 + 1e-9, 0.05)


@pytest.fixture(scope="module")
def table(rubber, hem):
    return shake.compare(rubber, hem, F, band=(4.0, 25.0))


def test_columns_and_rows(table, rubber, hem):
    assert isinstance(table, dict) and isinstance(table, shake.Comparison)
    assert list(table) == COLUMNS
    assert (table.a_name, table.b_name, table.band) == ("sedan-rubber", "sedan-hem", (4.0, 25.0))
    n = len(table["response"])
    assert all(len(v) == n for v in table.values())
    # every response of the rubber car exists in the HEM car (the fluid DOF
    # is extra in b), but the isolations (ratios, with no peak to compare)
    r = rubber.frequency_response([1.0])
    linear = [name for name in r.response_names if not name.startswith("isolation:")]
    assert n == len(linear) * len(r.input_names)
    assert list(table["response"][:4]) == [r.response_names[0]] * 4
    assert list(table["input"][:4]) == ["LF", "RF", "LR", "RR"]
    for key in NUMERIC:
        assert isinstance(table[key], np.ndarray), key
    assert set(table["band"]) == {(4.0, 25.0)}
    assert set(table["a_model"]) == {"sedan-rubber"} and set(table["b_model"]) == {"sedan-hem"}
    assert table["a_at_band_edge"].dtype == np.bool_
    assert "disp:mount.right.fluid" not in table["response"]


def test_values_match_peaks(table, rubber, hem):
    ra, rb = rubber.frequency_response(F), hem.frequency_response(F)
    for i in range(0, len(table["response"]), 7):
        resp, wheel = table["response"][i], table["input"][i]
        pa = ra.peak(resp, wheel, band=(4.0, 25.0))
        pb = rb.peak(resp, wheel, band=(4.0, 25.0))
        assert (table["a_frequency_hz"][i], table["a_magnitude"][i], table["a_at_band_edge"][i]) == tuple(pa)
        assert (table["b_frequency_hz"][i], table["b_magnitude"][i], table["b_at_band_edge"][i]) == tuple(pb)
        assert table["unit"][i] == ra.response_unit(resp)
        if pa.magnitude > 0:
            assert table["magnitude_change_percent"][i] == pytest.approx(100 * (pb.magnitude - pa.magnitude) / pa.magnitude)
        assert table["frequency_change_percent"][i] == pytest.approx(100 * (pb.frequency_hz - pa.frequency_hz) / pa.frequency_hz)


def test_reference_rows(table):
    rows = {(r, w): i for i, (r, w) in enumerate(zip(table["response"], table["input"]))}
    peaks = reference_seat_peaks()
    for wheel in ("LF", "RF"):
        i = rows[("accel:seat.driver", wheel)]
        for side, model in (("a", "sedan-rubber"), ("b", "sedan-hem")):
            f_ref, mag_ref = peaks[(model, wheel)]
            assert table[f"{side}_frequency_hz"][i] == pytest.approx(f_ref, rel=0, abs=FREQUENCY_TOL_HZ)
            assert table[f"{side}_magnitude"][i] == pytest.approx(mag_ref, rel=0, abs=MAGNITUDE_TOL)


def test_pandas(table):
    import pandas as pd  # a test dependency: never skipped
    df = table.to_pandas()
    assert list(df.columns) == COLUMNS and len(df) == len(table["response"])
    assert df.attrs == {"a_name": "sedan-rubber", "b_name": "sedan-hem", "band": (4.0, 25.0)}
    pd.testing.assert_frame_equal(pd.DataFrame(table), df, check_flags=False)
    assert df.attrs and not pd.DataFrame(table).attrs


def test_default_band_and_parallel(rubber, hem):
    whole = shake.compare(rubber, hem, F)
    assert whole.band == (4.0, F[-1])
    serial = shake.compare(rubber, hem, F, parallel=False)
    for key in COLUMNS:
        assert np.array_equal(np.asarray(whole[key]), np.asarray(serial[key])), key


def test_pickle_and_repr(table):
    back = pickle.loads(pickle.dumps(table))
    assert isinstance(back, shake.Comparison) and back.band == table.band and back.a_name == table.a_name
    assert list(back["response"]) == list(table["response"])
    assert repr(table) == "<shake.Comparison 'sedan-rubber' vs 'sedan-hem', 276 rows, band 4..25 Hz>"
