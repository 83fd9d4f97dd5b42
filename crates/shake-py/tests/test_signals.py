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

import os
import signal
import subprocess
import sys
import textwrap
import time

import pytest

pytestmark = pytest.mark.skipif(sys.platform != "linux", reason="POSIX signals and RLIMIT_AS")

POINTS = 5_000_000

CTRL_C_CHILD = textwrap.dedent(
    """
    import sys, time
    import numpy as np
    import shake

    parallel = sys.argv[1] == "parallel"
    m = shake.Model.example("sedan-hem")
    f = np.linspace(0.5, 30.0, {points})
    print("ready", flush=True)
    try:
        # without mount forces: the result is 4.8 GB rather than 8.6 GB
        m.frequency_response(f, parallel=parallel, mount_forces=False)
    except KeyboardInterrupt:
        caught = time.monotonic()
        print("interrupted", repr(caught), flush=True)
    else:
        print("finished", flush=True)
        sys.exit(1)
    r = m.frequency_response([5.0, 10.0], parallel=parallel)
    print("alive", len(r), flush=True)
    """
).format(points=POINTS)


@pytest.mark.parametrize("mode", ["parallel", "serial"])
def test_ctrl_c_interrupts_a_long_sweep_within_a_second(tmp_path, mode):
    script = tmp_path / "child.py"
    script.write_text(CTRL_C_CHILD, encoding="utf-8")
    child = subprocess.Popen([sys.executable, str(script), mode], stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE, text=True)
    try:
        assert child.stdout.readline().strip() == "ready"
        time.sleep(3.0)  # past allocating the result, well into the sweep (tens of seconds)
        assert child.poll() is None, "the sweep ended before the signal"
        sent = time.monotonic()
        os.kill(child.pid, signal.SIGINT)
        out, err = child.communicate(timeout=120)
    finally:
        if child.poll() is None:
            child.kill()
            child.wait()
    assert child.returncode == 0, out + err
    lines = out.splitlines()
    assert lines[0].startswith("interrupted "), out + err
    latency = float(lines[0].split()[1]) - sent
    print(f"{mode}: KeyboardInterrupt {latency * 1e3:.0f} ms after SIGINT")
    assert 0.0 < latency < 1.0, f"KeyboardInterrupt {latency:.3f} s after SIGINT"
    assert lines[1] == "alive 2", out + err


MEMORY_CHILD = textwrap.dedent(
    """
    import resource
    import numpy as np
    import shake

    m = shake.Model.example("sedan-hem")
    f = np.linspace(0.5, 30.0, {points})
    m.frequency_response(f[:1000])            # thread pool and caches made before the limit
    with open("/proc/self/statm") as s:
        in_use = int(s.read().split()[0]) * resource.getpagesize()
    # Address space for what the process has plus 1 GiB: the result of this
    # sweep (about 9 GB, mostly complex128 arrays) cannot be allocated.
    limit = in_use + (1 << 30)
    resource.setrlimit(resource.RLIMIT_AS, (limit, limit))
    try:
        m.frequency_response(f)
    except MemoryError as e:
        print("MemoryError", e, flush=True)
    else:
        print("no error")
        raise SystemExit(1)
    r = m.frequency_response([5.0, 10.0])
    print("alive", len(r), float(abs(r.seat_track_acceleration).max()) > 0, flush=True)
    """
).format(points=POINTS)


def test_sweep_too_large_for_memory_is_memory_error(tmp_path):
    script = tmp_path / "child.py"
    script.write_text(MEMORY_CHILD, encoding="utf-8")
    p = subprocess.run([sys.executable, str(script)], capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, f"exit {p.returncode}\n{p.stdout}{p.stderr}"  # not SIGABRT (-6)
    lines = p.stdout.splitlines()
    assert lines[0].startswith("MemoryError "), p.stdout + p.stderr
    assert "GB of memory" in lines[0], lines[0]  # the size that did not fit
    assert lines[1] == "alive 2 True", p.stdout + p.stderr
