"""Overhead of the Python layer: ``m.frequency_response(f)`` timed in Python
against the same core sweep timed inside Rust (``shake._shake._sweep_seconds``,
which times ``Solver::sweep`` plus freeing its result, with the same
precomputed solver and options). The calls alternate, one of each per round,
so both see the same machine load; the ratio is of the medians.

    python overhead.py [--points 20000] [--repeats 21]
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time

import numpy as np

import shake
from shake import _shake


def measure(m: shake.Model, f: np.ndarray, repeats: int, parallel: bool):
    """(median Python seconds, median Rust seconds)."""
    m.frequency_response(f, parallel=parallel)  # warm up
    py, rs = [], []
    for _ in range(repeats):
        t0 = time.perf_counter()
        r = m.frequency_response(f, parallel=parallel)
        del r
        py.append(time.perf_counter() - t0)
        rs.extend(_shake._sweep_seconds(m._inner, f, 1, parallel))
    return statistics.median(py), statistics.median(rs)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--model", default="sedan-hem")
    parser.add_argument("--points", type=int, default=20_000)
    parser.add_argument("--repeats", type=int, default=21)
    args = parser.parse_args(argv)
    m = shake.Model.example(args.model)
    f = np.linspace(0.5, 30.0, args.points)
    worst = 0.0
    for parallel in (False, True):
        py, rs = measure(m, f, args.repeats, parallel)
        ratio = py / rs
        worst = max(worst, ratio)
        mode = "parallel" if parallel else "serial"
        print(f"{mode:8s} python {py * 1e3:8.2f} ms  rust {rs * 1e3:8.2f} ms  ratio {ratio:.3f}")
    print(f"worst ratio {worst:.3f} (target <= 1.2)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
