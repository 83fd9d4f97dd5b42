"""Evaluation of a :class:`~shake.Study` on a Dask cluster.

The designs are split into consecutive chunks; each chunk is one task,
the batched Rust call of :meth:`Study.evaluate` on a worker (the study is
pickled once, as its model and specification, and broadcast to the
workers); the results are gathered in chunk order and the design indices
of the errors shifted back to the whole array. A design's metrics do not
depend on the other designs of its call, so the result is identical, bit
for bit and in order, to the local evaluation.

Dask is an optional dependency (``pip install 'engine-shake[dask]'``):
this module imports nothing of it; the client passed in brings it.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any, List, Optional, Tuple

import numpy as np

if TYPE_CHECKING:  # pragma: no cover
    from ._study import Study

__all__ = ["evaluate_on", "default_chunk_size"]


def default_chunk_size(n_designs: int, n_workers: int) -> int:
    """``n_designs / (2 x n_workers)`` rounded up, at least 1: two tasks
    per worker, so that a slow task does not leave the others idle."""
    return max(1, math.ceil(n_designs / (2 * max(1, n_workers))))


def _n_workers(client: Any) -> int:
    info = client.scheduler_info()
    return len(info.get("workers", {}))


def evaluate_on(
    client: Any,
    study: "Study",
    designs: np.ndarray,
    chunk_size: Optional[int],
    parallel: bool,
) -> Tuple[np.ndarray, List[Tuple[int, str]]]:
    """``(values, errors)`` of ``designs`` (C-ordered ``(n, n_params)``
    float64) evaluated in chunks on ``client``'s workers."""
    from ._study import _chunk_of, _count

    for method in ("submit", "gather", "scatter", "scheduler_info"):
        if not callable(getattr(client, method, None)):
            raise TypeError(
                f"client: expected a dask.distributed.Client, got {type(client).__name__}"
            )
    n = designs.shape[0]
    if chunk_size is None:
        chunk = default_chunk_size(n, _n_workers(client))
    else:
        chunk = _count(chunk_size, "chunk_size")
        if chunk < 1:
            raise ValueError(f"chunk_size: must be >= 1, got {chunk}")
    # The core's checks of the whole array (empty, width, NaN), before any
    # task: an argument error names the array's own rows, not a chunk's.
    if n == 0 or designs.shape[1] != len(study.param_names) or not np.isfinite(designs).all():
        study._evaluate_local(designs, parallel)  # raises the core's ValueError
    remote = client.scatter(study, broadcast=True, hash=False)
    starts = list(range(0, n, chunk))
    futures = [
        client.submit(_chunk_of, remote, designs[s : s + chunk], parallel, pure=False)
        for s in starts
    ]
    try:
        results = client.gather(futures)
    except BaseException:
        client.cancel(futures)
        raise
    values = np.concatenate([v for v, _ in results], axis=0)
    errors = [(s + i, why) for s, (_, failed) in zip(starts, results) for i, why in failed]
    return values, errors
