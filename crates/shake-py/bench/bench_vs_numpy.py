"""shake's sweep against numpy's batched solve of the same system, side by side.

Model sedan-hem, a 20 000-point grid (0.5..30 Hz by default). numpy builds
``D(w) = K - w^2 M + j w C`` and ``B(w) = Ku + j w Cu`` from ``m.matrices()``
for every frequency at once, solves ``D X = B`` with one batched
``np.linalg.solve`` and forms the seat-track vertical acceleration
``A_z + A_rx (y - y_b) - A_ry (x - x_b)``, ``A = -w^2 X``, with the seat
position and body CoG from ``m.to_dict()`` (set up once, not timed). shake's ``m.frequency_response``
computes that and every other output (displacements, mount forces,
hydraulic stiffness; accelerations are formed from the displacement when
read); "lean" is the same call with ``mount_forces=False``, which computes
what numpy computes here (all DOFs and the seat tracks). Times are medians over --repeats runs,
interleaved; the check is the largest elementwise relative difference of
the seat-track acceleration and of the displacement.

    python bench_vs_numpy.py [--points 20000] [--repeats 7]

Exit status 1 if the results disagree by more than --tolerance (1e-9).
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time

import numpy as np

import shake


def numpy_setup(m: shake.Model):
    """What numpy needs, computed once (as shake's Model assembles once):
    the matrices, the body DOF indices, the body CoG and the seat positions."""
    mats = m.matrices()
    d = m.to_dict()
    dofs = m.dof_names
    body = (dofs.index("body.z"), dofs.index("body.rx"), dofs.index("body.ry"))
    seats = np.array([s["position"] for s in d.get("seat_tracks", [])]).reshape(-1, 2)
    return mats, body, d["body"]["cog"], seats


def numpy_sweep(setup, f: np.ndarray):
    """Displacement (n_freq, n_dof, n_in) and seat-track acceleration
    (n_freq, n_seat, n_in) by numpy's batched solve."""
    mats, (iz, irx, iry), (xb, yb, _), seats = setup
    w = 2.0 * np.pi * f
    w_ = w[:, None, None]
    D = mats["K"] - w_**2 * mats["M"] + 1j * w_ * mats["C"]
    B = mats["Ku"] + 1j * w_ * mats["Cu"]
    X = np.linalg.solve(D, B)
    A = -(w_**2) * X
    seat = (
        A[:, None, iz, :]
        + A[:, None, irx, :] * (seats[None, :, 1, None] - yb)
        - A[:, None, iry, :] * (seats[None, :, 0, None] - xb)
    )
    return X, seat


def max_relative(a: np.ndarray, b: np.ndarray) -> float:
    """Largest |a - b| / |b| over the elements (0/0 counts as 0)."""
    den = np.abs(b)
    num = np.abs(a - b)
    with np.errstate(divide="ignore", invalid="ignore"):
        rel = np.where(den > 0, num / den, np.where(num > 0, np.inf, 0.0))
    return float(rel.max())


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--model", default="sedan-hem")
    parser.add_argument("--points", type=int, default=20_000)
    parser.add_argument("--repeats", type=int, default=7)
    parser.add_argument("--tolerance", type=float, default=1e-9)
    args = parser.parse_args(argv)

    m = shake.Model.example(args.model)
    f = np.linspace(0.5, 30.0, args.points)

    # warm up (thread pool, caches), then check agreement
    setup = numpy_setup(m)
    r = m.frequency_response(f)
    X, seat = numpy_sweep(setup, f)
    err_seat = max_relative(r.seat_track_acceleration, seat)
    err_disp = max_relative(r.displacement, X)
    serial = m.frequency_response(f, parallel=False)
    identical = np.array_equal(serial.displacement, r.displacement) and np.array_equal(
        serial.seat_track_acceleration, r.seat_track_acceleration
    )
    del r, serial

    lean = m.frequency_response(f, mount_forces=False)
    full = m.frequency_response(f)
    identical = identical and np.array_equal(lean.displacement, full.displacement) and np.array_equal(
        lean.seat_track_acceleration, full.seat_track_acceleration
    )
    del lean, full
    cases = {
        "numpy batched solve": lambda: numpy_sweep(setup, f),
        "shake, parallel": lambda: m.frequency_response(f),
        "shake, serial": lambda: m.frequency_response(f, parallel=False),
        "shake, parallel, lean": lambda: m.frequency_response(f, mount_forces=False),
    }
    times = {k: [] for k in cases}
    for _ in range(args.repeats):
        for name, run in cases.items():
            t0 = time.perf_counter()
            out = run()
            del out
            times[name].append(time.perf_counter() - t0)
    med = {k: statistics.median(v) for k, v in times.items()}

    n = args.points
    print(f"model {args.model}, {len(m.dof_names)} DOF, {len(m.input_names)} inputs, "
          f"{n} frequencies, median of {args.repeats}")
    for name, t in med.items():
        print(f"  {name:22s} {t * 1e3:9.2f} ms   {t / n * 1e6:7.3f} us/frequency")
    ratio_p = med["numpy batched solve"] / med["shake, parallel"]
    ratio_s = med["numpy batched solve"] / med["shake, serial"]
    ratio_l = med["numpy batched solve"] / med["shake, parallel, lean"]
    print(f"speed ratio numpy/shake: {ratio_p:.1f}x parallel, {ratio_s:.1f}x serial (target >= 5x)")
    print(f"speed ratio numpy/shake with numpy's outputs only (lean: mount_forces=False): "
          f"{ratio_l:.1f}x parallel")
    print(f"max relative difference: seat-track {err_seat:.2e}, displacement {err_disp:.2e} "
          f"(tolerance {args.tolerance:g})")
    print(f"parallel identical to serial, lean identical to full: {identical}")
    ok = err_seat <= args.tolerance and err_disp <= args.tolerance and identical
    print("agree" if ok else "DISAGREE")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
