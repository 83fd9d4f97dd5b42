"""Designs of experiments for :meth:`Study.evaluate`: full factorial, Latin
hypercube (seeded) and a design table (CSV), the Rust core's generators
(``shake_core::study::doe``), so the designs are those of ``shake-cli
study``, bit for bit. Every result is a C-ordered ``(n_designs, n_params)``
float64 array, one column per parameter in the order of ``bounds`` (or of
the study's parameters for a table). At most ``MAX_DESIGNS`` rows.

- full factorial: parameter ``j`` takes ``L_j >= 2`` levels evenly spaced
  over ``[lo_j, hi_j]`` (both ends exactly); every combination, the last
  parameter varying fastest (``prod L_j`` rows);
- Latin hypercube of ``n``: each parameter's range cut into ``n`` equal
  strata, each stratum of each parameter holding exactly one design, at a
  uniform point inside it (ChaCha8 seeded by ``seed``: the same designs on
  every platform).
"""

from __future__ import annotations

import numbers
import os
from typing import TYPE_CHECKING, Any, List, Tuple, Union

import numpy as np

from . import _shake

if TYPE_CHECKING:  # pragma: no cover
    from ._study import Study

__all__ = ["MAX_DESIGNS", "full_factorial", "latin_hypercube", "read_design_table"]

#: Most designs a generator or table may give.
MAX_DESIGNS: int = _shake.DOE_MAX_DESIGNS


def _pairs(bounds: Any) -> List[Tuple[float, float]]:
    try:
        b = np.asarray(bounds, dtype=np.float64)
    except (TypeError, ValueError):
        raise TypeError(f"bounds: expected pairs (lo, hi) of numbers, got {bounds!r}") from None
    if b.ndim != 2 or b.shape[1] != 2:
        raise ValueError(f"bounds: expected pairs (lo, hi), one per parameter, got shape {b.shape}")
    return [(float(lo), float(hi)) for lo, hi in b]


def _count(value: Any, argument: str) -> int:
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Integral):
        raise TypeError(f"{argument}: expected an integer, got {type(value).__name__}")
    if value < 0:
        raise ValueError(f"{argument}: must be >= 0, got {value}")
    return int(value)


def full_factorial(bounds: Any, levels: Any) -> np.ndarray:
    """Every combination of evenly spaced levels of each parameter.

    Parameters
    ----------
    bounds : sequence of (float, float)
        ``(lo, hi)`` per parameter, finite, ``lo <= hi``.
    levels : int or sequence of int
        Levels per parameter (>= 2), or one number for all.

    Returns
    -------
    numpy.ndarray
        ``(prod(levels), n_params)`` float64, the last parameter varying fastest.

    Raises
    ------
    ValueError
        For bounds with lo > hi or not finite (naming ``bounds[j]``),
        levels < 2, or more than :data:`MAX_DESIGNS` designs.
    """
    b = _pairs(bounds)
    if isinstance(levels, (int, np.integer)) and not isinstance(levels, bool):
        lv = [_count(levels, "levels")] * len(b)
    else:
        lv = [_count(v, "levels") for v in levels]
    return _shake.full_factorial(b, lv)


def latin_hypercube(bounds: Any, n: int, seed: int = 0) -> np.ndarray:
    """A Latin hypercube of ``n`` designs, reproducible from ``seed``.

    Parameters
    ----------
    bounds : sequence of (float, float)
        ``(lo, hi)`` per parameter, finite, ``lo <= hi``.
    n : int
        Designs, 1 to :data:`MAX_DESIGNS`.
    seed : int, default 0
        Seed (0 to 2^64 - 1): the same seed gives the same designs on every platform.

    Returns
    -------
    numpy.ndarray
        ``(n, n_params)`` float64.

    Raises
    ------
    ValueError
        For bad bounds (naming ``bounds[j]``), ``n`` of 0 or too many.
    """
    return _shake.latin_hypercube(_pairs(bounds), _count(n, "n"), _count(seed, "seed"))


def read_design_table(path: Union[str, "os.PathLike[str]"], study: "Study") -> np.ndarray:
    """The designs of a CSV table whose header names the study's parameters.

    Parameters
    ----------
    path : str or os.PathLike
        A CSV file: a header naming each parameter path of ``study`` once
        (any order), then one row of numbers per design (``#`` comments and
        blank lines are skipped).
    study : Study
        The study whose parameters the columns are.

    Returns
    -------
    numpy.ndarray
        ``(n_rows, n_params)`` float64, columns in the study's parameter order.

    Raises
    ------
    ValueError
        For a missing, unknown or repeated column or a bad number (the
        message gives the line and column).
    OSError
        If the file cannot be read.
    """
    with open(os.fspath(path), encoding="utf-8") as f:
        text = f.read()
    return _shake.read_design_table(text, study.param_names)
