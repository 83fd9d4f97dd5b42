"""The reference numbers of tests/data/reference.json come from a second,
independent implementation of docs/theory.md, tests/reference_model.py
(numpy only, shake used for the model data alone): it reproduces every
natural frequency and seat-track peak of the built-in pair within the file's
stated tolerance, and its seat-track FRF equals shake's on a grid (two
implementations agreeing). Its matrices are symmetric and a static unit heave
of all wheels moves every vertical DOF by one."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

import reference_model
import shake

REPO_ROOT = Path(__file__).resolve().parents[1]
REFERENCE = json.loads((REPO_ROOT / "tests" / "data" / "reference.json").read_text(encoding="utf-8"))
MODELS = sorted(REFERENCE["models"])
PEAK_CASES = [(model, wheel) for model in MODELS for wheel in REFERENCE["models"][model]["seat_track_peaks"]]
SEAT = REFERENCE["seat_track"]
#: Two double-precision implementations of the same linear solve agree far below this.
CROSS_CHECK_RTOL = 1e-9


def model_dict(name: str) -> dict:
    """The built-in model's fields as a plain dict (data only)."""
    return shake.Model.example(name).to_dict()


@pytest.mark.parametrize("model", MODELS)
def test_natural_frequencies_match_the_reference(model):
    expected = np.array(REFERENCE["models"][model]["natural_frequencies_hz"])
    computed = reference_model.natural_frequencies_hz(model_dict(model))
    assert computed.shape == expected.shape
    deviation = np.abs(computed - expected)
    assert deviation.max() <= REFERENCE["tolerance"]["frequency_hz"], (computed, deviation)


@pytest.mark.parametrize("model, wheel", PEAK_CASES)
def test_seat_track_peak_matches_the_reference(model, wheel):
    expected = REFERENCE["models"][model]["seat_track_peaks"][wheel]
    frequency_hz, magnitude = reference_model.seat_track_peak(
        model_dict(model), SEAT, wheel, REFERENCE["band_hz"])
    assert abs(frequency_hz - expected["frequency_hz"]) <= REFERENCE["tolerance"]["frequency_hz"]
    assert abs(magnitude - expected["magnitude"]) <= REFERENCE["tolerance"]["magnitude"]


@pytest.mark.parametrize("model", MODELS)
def test_seat_track_frf_equals_shake(model):
    grid = np.round(np.arange(0.5, 30.0 + 1e-9, 0.05), 10)
    independent = reference_model.seat_track_frf(model_dict(model), grid, SEAT)
    result = shake.Model.example(model).frequency_response(grid)
    assert list(result.input_names) == [w["name"] for w in model_dict(model)["wheels"]]
    from_shake = result.response("accel:seat." + SEAT)
    assert from_shake.shape == independent.shape
    np.testing.assert_allclose(independent, from_shake, rtol=CROSS_CHECK_RTOL,
                               atol=1e-12 * np.abs(from_shake).max())


@pytest.mark.parametrize("model", MODELS)
def test_matrices_are_symmetric_and_the_dof_order_is_shakes(model):
    system = reference_model.assemble(model_dict(model))
    assert system.dof_names == list(shake.Model.example(model).dof_names)
    for matrix in (system.M, system.K, system.C):  # symmetric to rounding
        assert np.abs(matrix - matrix.T).max() <= 1e-14 * np.abs(matrix).max()
    np.linalg.cholesky(system.M)  # positive definite


@pytest.mark.parametrize("model", MODELS)
def test_unit_heave_of_all_wheels_moves_every_vertical_dof_by_one(model):
    system = reference_model.assemble(model_dict(model))
    heave = np.linalg.solve(system.K, system.K_u @ np.ones(system.K_u.shape[1]))
    vertical = np.array([name.endswith(".z") for name in system.dof_names])
    assert vertical.sum() == 2 + system.K_u.shape[1]  # powertrain.z, body.z, one per wheel
    np.testing.assert_allclose(heave[vertical], 1.0, rtol=0, atol=1e-9)
    np.testing.assert_allclose(heave[~vertical], 0.0, rtol=0, atol=1e-9)
