"""Shared fixtures: the built-in models, a standard grid, the repository
layout, the independent reference numbers (their one copy,
tests/data/reference.json at the repository root, which states their
provenance and tolerance) and the CLI binary (built with cargo when not
given by $SHAKE_CLI)."""

from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path
from typing import List, Tuple

import numpy as np
import pytest

import shake

PACKAGE_DIR = Path(__file__).resolve().parents[1]  # crates/shake-py
REPO_ROOT = PACKAGE_DIR.parents[1]
CORE_EXAMPLES = REPO_ROOT / "crates" / "shake-core" / "src" / "examples"

#: The independent reference numbers of the built-in pair.
REFERENCE = json.loads((REPO_ROOT / "tests" / "data" / "reference.json").read_text(encoding="utf-8"))
#: Largest accepted |computed - reference|: frequencies (Hz) and magnitudes ((m/s^2)/m).
FREQUENCY_TOL_HZ: float = REFERENCE["tolerance"]["frequency_hz"]
MAGNITUDE_TOL: float = REFERENCE["tolerance"]["magnitude"]


def reference_natural_hz(model: str) -> list:
    """Reference undamped natural frequencies of a built-in model, Hz, ascending."""
    return REFERENCE["models"][model]["natural_frequencies_hz"]


def reference_seat_peaks() -> dict:
    """{(model, wheel): (frequency_hz, magnitude)} of the reference seat-track peaks."""
    return {
        (model, wheel): (p["frequency_hz"], p["magnitude"])
        for model, data in REFERENCE["models"].items()
        for wheel, p in data["seat_track_peaks"].items()
    }


@pytest.fixture(scope="session")
def hem() -> shake.Model:
    return shake.Model.example("sedan-hem")


@pytest.fixture(scope="session")
def rubber() -> shake.Model:
    return shake.Model.example("sedan-rubber")


@pytest.fixture(scope="session")
def grid() -> np.ndarray:
    """0.5..30 Hz by 0.05 Hz (591 points)."""
    return np.round(np.arange(0.5, 30.0 + 1e-9, 0.05), 10)


@pytest.fixture(scope="session")
def hem_response(hem, grid) -> shake.FrequencyResponse:
    return hem.frequency_response(grid)


@pytest.fixture(scope="session")
def shake_cli() -> Path:
    """Path of the shake-cli binary: $SHAKE_CLI, else `cargo build -p shake-cli`."""
    given = os.environ.get("SHAKE_CLI")
    if given:
        path = Path(given)
        assert path.is_file(), f"SHAKE_CLI={given} is not a file"
        return path
    cargo = shutil.which("cargo")
    if cargo is None:
        pytest.skip("cargo is not on PATH and SHAKE_CLI is not set: cannot build shake-cli")
    subprocess.run(
        [cargo, "build", "--quiet", "-p", "shake-cli"], cwd=REPO_ROOT, check=True
    )
    meta = subprocess.run(
        [cargo, "metadata", "--format-version", "1", "--no-deps"],
        cwd=REPO_ROOT,
        check=True,
        capture_output=True,
        text=True,
    )
    target = Path(json.loads(meta.stdout)["target_directory"])
    exe = target / "debug" / ("shake-cli.exe" if os.name == "nt" else "shake-cli")
    assert exe.is_file(), f"cargo build -p shake-cli did not produce {exe}"
    return exe


def other_thread_ran_during(work) -> list:
    """Runs ``work()`` up to 10 times while another Python thread waits to
    record whether ``work`` is in progress; returns what it recorded.

    The switch interval is raised so that the interpreter never takes the
    GIL from the main thread by itself: the other thread can record True
    only if ``work`` releases the GIL. (No clock is read: the check is what
    ran, not how long it took.) The other thread is woken before ``work`` and
    must then wait for the GIL; a few attempts cover the OS scheduling it
    late."""
    import sys
    import threading

    state = {"inside": False}
    seen: list = []
    old = sys.getswitchinterval()
    sys.setswitchinterval(1000.0)
    try:
        for _ in range(10):
            go = threading.Event()

            def other():
                go.wait()
                seen.append(state["inside"])

            t = threading.Thread(target=other)
            t.start()
            go.set()
            state["inside"] = True
            work()
            state["inside"] = False
            t.join()
            if seen[-1]:
                break
    finally:
        sys.setswitchinterval(old)
    return seen


def lines_of_memory_limited_child(tmp_path: Path, prepare: str, too_large: str, after: str,
                                  headroom: int = 1 << 30) -> List[str]:
    """Runs a child Python that runs `prepare`, limits its address space to
    what it then holds plus `headroom` bytes (RLIMIT_AS, Linux), runs the statement
    `too_large` and prints ``MemoryError <message>`` if it raises
    MemoryError (else exits 1), then runs `after`. Asserts a clean exit (not
    SIGABRT: nothing panicked or aborted) and returns the child's stdout lines."""
    script = tmp_path / "child.py"
    script.write_text(
        textwrap.dedent(prepare)
        + textwrap.dedent(
            """
            import resource
            with open("/proc/self/statm") as s:
                in_use = int(s.read().split()[0]) * resource.getpagesize()
            limit = in_use + {headroom}
            resource.setrlimit(resource.RLIMIT_AS, (limit, limit))
            try:
                {too_large}
            except MemoryError as e:
                print("MemoryError", e, flush=True)
            else:
                print("no error")
                raise SystemExit(1)
            """
        ).format(too_large=too_large, headroom=headroom)
        + textwrap.dedent(after),
        encoding="utf-8",
    )
    p = subprocess.run([sys.executable, str(script)], capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, f"exit {p.returncode}\n{p.stdout}{p.stderr}"  # not SIGABRT (-6)
    lines = p.stdout.splitlines()
    assert lines and lines[0].startswith("MemoryError "), p.stdout + p.stderr
    return lines


def lines_after_ctrl_c(tmp_path: Path, mode: str, prepare: str, long_call: str, after: str,
                       wait_s: float) -> Tuple[List[str], float]:
    """Runs a child Python (``parallel`` is True when `mode` is
    ``"parallel"``) that runs `prepare`, prints ``ready`` and starts the
    statement `long_call`; `wait_s` seconds after ``ready`` it gets SIGINT.
    Asserts that `long_call` raised KeyboardInterrupt (it must not have
    finished) and that the child then ran `after` and exited cleanly.
    Returns the lines `after` printed and the seconds from the signal to the
    KeyboardInterrupt."""
    script = tmp_path / "child.py"
    script.write_text(
        'import sys, time\nparallel = sys.argv[1] == "parallel"\n'
        + textwrap.dedent(prepare)
        + textwrap.dedent(
            """
            print("ready", flush=True)
            try:
                {long_call}
            except KeyboardInterrupt:
                print("interrupted", repr(time.monotonic()), flush=True)
            else:
                print("finished", flush=True)
                sys.exit(1)
            """
        ).format(long_call=long_call)
        + textwrap.dedent(after),
        encoding="utf-8",
    )
    child = subprocess.Popen([sys.executable, str(script), mode], stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE, text=True)
    try:
        assert child.stdout is not None and child.stdout.readline().strip() == "ready"
        time.sleep(wait_s)
        assert child.poll() is None, "the call ended before the signal"
        sent = time.monotonic()
        os.kill(child.pid, signal.SIGINT)
        out, err = child.communicate(timeout=120)
    finally:
        if child.poll() is None:
            child.kill()
            child.wait()
    assert child.returncode == 0, out + err
    lines = out.splitlines()
    assert lines and lines[0].startswith("interrupted "), out + err
    latency = float(lines[0].split()[1]) - sent
    assert 0.0 < latency < 1.0, f"KeyboardInterrupt {latency:.3f} s after SIGINT"
    return lines[1:], latency
