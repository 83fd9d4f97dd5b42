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


# Every Python call that can run longer than a second, with a call that
# does (and the statement that shows the interpreter alive afterwards).
# Calls not listed are bounded by their input's caps to well under a
# second (modes, peaks, fits, single designs).
LONG_CALLS = {
    "frequency_response": (
        "f = np.linspace(0.5, 30.0, 5_000_000)",
        "m.frequency_response(f, mount_forces=False, parallel=parallel)",
    ),
    "ride": (
        "f = np.linspace(0.4, 100.0, 3_000_000)",
        "m.ride(shake.Road.iso8608('C'), 60.0, f, parallel=parallel)",
    ),
    "ride_time_history": (
        "",
        "m.ride_time_history(shake.Road.iso8608('C'), 60.0, 20971.0, 0.005)",
    ),
    "order_response": (
        "rpm = np.linspace(600.0, 6000.0, 5_000_000)",
        "m.order_response(rpm, 2.0, 60.0)",
    ),
}


@pytest.mark.parametrize("call", sorted(LONG_CALLS))
def test_every_long_call_stops_within_a_second_of_ctrl_c(tmp_path, call):
    setup, long_call = LONG_CALLS[call]
    prepare = f"""
        import numpy as np
        import shake

        m = shake.Model.example("sedan-hem")
        {setup}
    """
    after = """
        print("alive", len(m.frequency_response([5.0, 10.0])), flush=True)
    """
    lines, latency = lines_after_ctrl_c(tmp_path, "parallel", prepare, long_call, after, wait_s=1.0)
    print(f"{call}: KeyboardInterrupt {latency * 1e3:.0f} ms after SIGINT")
    assert lines == ["alive 2"], lines


@pytest.mark.parametrize(
    "too_large",
    [
        "m.ride(shake.Road.iso8608('C'), 60.0, np.linspace(0.4, 100.0, 3_000_000))",
        "m.ride_time_history(shake.Road.iso8608('C'), 60.0, 20971.0, 0.005)",
    ],
)
def test_rides_too_large_for_memory_are_memory_errors(tmp_path, too_large):
    prepare = """
        import numpy as np
        import shake

        m = shake.Model.example("sedan-hem")
        m.frequency_response(np.linspace(1.0, 10.0, 1000))   # thread pool made before the limit
    """
    after = """
        print("alive", len(m.frequency_response([5.0, 10.0])), flush=True)
    """
    # Both need well over 1 GB (the ride's frequency response about 5 GB, the
    # longest time history about 1.1 GB); the child gets 512 MiB more than it holds.
    lines = lines_of_memory_limited_child(tmp_path, prepare, too_large, after, headroom=1 << 29)
    assert "of memory" in lines[0], lines[0]
    assert lines[1] == "alive 2", lines
