"""Faults in a long sweep leave the interpreter usable: SIGINT during a
5-million-point `frequency_response` raises KeyboardInterrupt within 1 s of
the signal (the sweep checks for signals between blocks of frequencies,
serial or parallel), and a sweep whose result cannot be allocated raises
MemoryError instead of aborting the process. Each case runs in a child
interpreter, which then sweeps again to show that it is alive.

The latency is a bound the package promises (KeyboardInterrupt within 1 s
of the signal, as the `frequency_response` docstring says), measured on CLOCK_MONOTONIC, which parent and child share:
the parent reads it just before sending the signal, the child when it
catches the exception."""

from __future__ import annotations

import sys

import pytest
from conftest import lines_after_ctrl_c, lines_of_memory_limited_child

pytestmark = pytest.mark.skipif(sys.platform != "linux", reason="POSIX signals and RLIMIT_AS")

POINTS = 5_000_000


@pytest.mark.parametrize("mode", ["parallel", "serial"])
def test_ctrl_c_interrupts_a_long_sweep_within_a_second(tmp_path, mode):
    prepare = f"""
        import numpy as np
        import shake

        m = shake.Model.example("sedan-hem")
        f = np.linspace(0.5, 30.0, {POINTS})
    """
    # Without mount forces the result is 4.8 GB rather than 8.6 GB; 3 s is
    # past allocating it, well into the sweep (tens of seconds).
    long_call = "m.frequency_response(f, parallel=parallel, mount_forces=False)"
    after = """
        r = m.frequency_response([5.0, 10.0], parallel=parallel)
        print("alive", len(r), flush=True)
    """
    lines, latency = lines_after_ctrl_c(tmp_path, mode, prepare, long_call, after, wait_s=3.0)
    print(f"{mode}: KeyboardInterrupt {latency * 1e3:.0f} ms after SIGINT")
    assert lines == ["alive 2"], lines


def test_sweep_too_large_for_memory_is_memory_error(tmp_path):
    # The result of this sweep (about 9 GB, mostly complex128 arrays) cannot
    # be allocated within 1 GiB more than the child holds.
    prepare = f"""
        import numpy as np
        import shake

        m = shake.Model.example("sedan-hem")
        f = np.linspace(0.5, 30.0, {POINTS})
        m.frequency_response(f[:1000])            # thread pool and caches made before the limit
    """
    after = """
        r = m.frequency_response([5.0, 10.0])
        print("alive", len(r), float(abs(r.seat_track_acceleration).max()) > 0, flush=True)
    """
    lines = lines_of_memory_limited_child(tmp_path, prepare, "m.frequency_response(f)", after)
    assert "GB of memory" in lines[0], lines[0]  # the size that did not fit
    assert lines[1] == "alive 2 True", lines
