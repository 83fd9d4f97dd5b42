#!/usr/bin/env python3
"""Side-by-side bench of a design study: the Python loop against Study.evaluate.

The case: sedan-hem, parameters the u, v, w rates of mounts ``right`` and
``left`` (SI, N/m), designs scattered uniformly within +-30 % of the base
rates (seeded), the metric the driver seat-track peak over the LF and RF
inputs, grid 0.5:30:0.05 Hz (591 points), peaks in 4-25 Hz.

(a) the Python loop: per design, edit ``Model.to_dict()``, rebuild with
    ``Model.from_dict``, sweep ``frequency_response`` and take the larger of
    the two refined peaks ``peak("accel:seat.driver", "LF"/"RF", band)``;
(b) ``shake.Study(...).evaluate(designs)``: one call for all designs.

Both run in ONE process on the SAME designs; each is timed ``--repeats``
times and the median is reported as designs per second, with the ratio.
The values must agree to 1e-6 (relative); the script exits 1 if they do
not (and 0 otherwise: there is no timing threshold).

    python scripts/bench_study.py [--designs 2000] [--repeats 3] [--seed 1]
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time

import numpy as np

import shake

MODEL = "sedan-hem"
MOUNTS = ("right", "left")
AXES = ("u", "v", "w")
RESPONSE = "accel:seat.driver"
INPUTS = ("LF", "RF")
BAND = (4.0, 25.0)
TOLERANCE = 1e-6


def grid() -> np.ndarray:
    """0.5:30:0.05 Hz, 591 points."""
    return np.round(0.5 + 0.05 * np.arange(591), 10)


def python_loop(base: shake.Model, designs: np.ndarray, f: np.ndarray) -> np.ndarray:
    """The study as a Python loop over designs (the way before Study)."""
    d0 = base.to_dict()
    index = {m["name"]: i for i, m in enumerate(d0["mounts"])}
    out = np.empty(designs.shape[0])
    for row, design in enumerate(designs):
        d = base.to_dict()
        for k, mount in enumerate(MOUNTS):
            d["mounts"][index[mount]]["stiffness"] = [float(v) for v in design[3 * k : 3 * k + 3]]
        r = shake.Model.from_dict(d).frequency_response(f)
        out[row] = max(r.peak(RESPONSE, i, band=BAND).magnitude for i in INPUTS)
    return out


def timed(repeats: int, work):  # type: ignore[no-untyped-def]
    """(median seconds, last result) of ``work()`` run ``repeats`` times."""
    seconds = []
    result = None
    for _ in range(repeats):
        start = time.perf_counter()
        result = work()
        seconds.append(time.perf_counter() - start)
    return statistics.median(seconds), result


def main(argv: list) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--designs", type=int, default=2000, help="number of designs (default 2000)")
    ap.add_argument("--repeats", type=int, default=3, help="timings of each side (default 3)")
    ap.add_argument("--seed", type=int, default=1, help="seed of the scattered designs")
    args = ap.parse_args(argv)
    if args.designs < 1 or args.repeats < 1:
        ap.error("--designs and --repeats must be >= 1")

    base = shake.Model.example(MODEL)
    f = grid()
    params = [f"mounts.{m}.stiffness.{a}" for m in MOUNTS for a in AXES]
    metric = f"peak:{RESPONSE}:{'+'.join(INPUTS)}"
    study = shake.Study(base, params, [metric], f, band=BAND)
    rng = np.random.default_rng(args.seed)
    factors = rng.uniform(0.7, 1.3, size=(args.designs, len(params)))
    designs = factors * study.base_values[None, :]

    t_loop, loop = timed(args.repeats, lambda: python_loop(base, designs, f))
    t_study, values = timed(args.repeats, lambda: study.evaluate(designs, errors="raise"))
    n = args.designs
    rate_loop, rate_study = n / t_loop, n / t_study
    print(f"case: {MODEL}, {len(params)} mount rates (+-30 %), {metric}, "
          f"{len(f)} frequencies 0.5:30:0.05 Hz, band {BAND[0]:g}-{BAND[1]:g} Hz, "
          f"{n} designs, median of {args.repeats}")
    print(f"python loop    : {rate_loop:12.0f} designs/s  ({t_loop:.3f} s)")
    print(f"Study.evaluate : {rate_study:12.0f} designs/s  ({t_study:.3f} s)")
    print(f"ratio          : {rate_study / rate_loop:12.1f} x")
    rel = np.abs(values[:, 0] - loop) / np.abs(loop)
    worst = float(np.max(rel))
    if not np.all(np.isfinite(values)) or worst > TOLERANCE:
        print(f"DISAGREE: largest relative difference {worst:.3e} > {TOLERANCE:g} "
              f"(design {int(np.argmax(rel))})")
        return 1
    print(f"agree: largest relative difference {worst:.3e} <= {TOLERANCE:g}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
