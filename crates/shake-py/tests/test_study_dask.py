"""Study.evaluate on a Dask cluster (a LocalCluster of 2 worker processes)
gives the local result bit for bit and in the same order, whatever the
chunking, with the same failed designs at the same indices; bad arguments
fail before any task runs."""

from __future__ import annotations

import numpy as np
import pytest

import shake
from shake._dask import default_chunk_size

import distributed  # noqa: E402  (a test dependency, requirements-test.txt: never skipped)

RATES = [f"mounts.{m}.stiffness.{a}" for m in ("right", "left") for a in "uvw"]
METRICS = ["peak:accel:seat.driver:LF+RF", "peak_hz:accel:seat.driver:LF+RF"]


@pytest.fixture(scope="module")
def client():
    with distributed.LocalCluster(
        n_workers=2, processes=True, threads_per_worker=1, dashboard_address=None
    ) as cluster, distributed.Client(cluster) as c:
        yield c


@pytest.fixture(scope="module")
def study(hem, grid):
    return shake.Study(hem, RATES, METRICS, grid, band=(4, 25))


@pytest.fixture(scope="module")
def designs(study):
    rng = np.random.default_rng(11)
    d = rng.uniform(0.7, 1.3, size=(41, len(RATES))) * study.base_values
    d[5, 0] = -1.0  # an invalid design among valid ones
    d[30, 4] = -2.0
    return d


def test_default_chunk_size():
    assert default_chunk_size(41, 2) == 11
    assert default_chunk_size(1, 8) == 1
    assert default_chunk_size(100, 0) == 50


@pytest.mark.parametrize("chunk_size", [None, 1, 7, 1000])
def test_dask_equals_local_bit_for_bit(client, study, designs, chunk_size):
    local = study.evaluate(designs, errors="ignore")
    local_errors = study.to_pandas()["error"].tolist()
    remote = study.evaluate(designs, errors="ignore", client=client, chunk_size=chunk_size)
    assert remote.shape == local.shape
    assert remote.tobytes() == local.tobytes()
    assert study.to_pandas()["error"].tolist() == local_errors
    assert [i for i, e in enumerate(local_errors) if e] == [5, 30]


def test_dask_failed_designs_warn_and_raise_as_locally(client, study, designs):
    with pytest.warns(shake.DesignWarning) as w:
        study.evaluate(designs, client=client)
    assert [str(x.message).split(":")[0] for x in w] == ["design 5", "design 30"]
    with pytest.raises(shake.DesignError) as e:
        study.evaluate(designs, errors="raise", client=client, chunk_size=4)
    assert [i for i, _ in e.value.errors] == [5, 30]


@pytest.mark.parametrize(
    "bad, match",
    [(np.zeros((0, 6)), "designs"), (np.ones((3, 5)), "designs"), (np.full((3, 6), np.nan), "designs")],
)
def test_dask_bad_arrays_fail_as_locally(client, study, bad, match):
    with pytest.raises(ValueError, match=match):
        study.evaluate(bad, client=client)


def test_bad_chunk_size(client, study, designs):
    with pytest.raises(ValueError, match="chunk_size"):
        study.evaluate(designs, client=client, chunk_size=0)
    with pytest.raises(TypeError, match="chunk_size"):
        study.evaluate(designs, client=client, chunk_size=2.5)
    with pytest.raises(ValueError, match="chunk_size: only with a Dask client"):
        study.evaluate(designs, chunk_size=3)
    with pytest.raises(TypeError, match="client"):
        study.evaluate(designs, client=object())
