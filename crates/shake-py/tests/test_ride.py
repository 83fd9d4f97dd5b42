"""Ride comfort from Python: the numbers are the core's and the CLI's (the
RMS, weighted RMS and PSDs of `Model.ride` equal `shake-cli ride --json` and
`ride_psd.csv` bit for bit), and an independent numpy computation from the
FRFs and docs/ride.md's formulas agrees: the input cross-spectral matrix
S_ij(f) = G(f) g exp(-j 2 pi f (x_i - x_j) / v) (for the correlated and
independent coherences, whose g is 0 or 1), the output PSD h S h^H and the
trapezoidal RMS, and the ISO 2631-1 Wk weighting built from its transfer
functions. Axes are fixed and documented; bad arguments raise ValueError
(or TypeError) naming the argument; a random time history is reproducible
from its seed and its metrics are the CLI's."""

from __future__ import annotations

import csv
import json
import pickle
import subprocess

import numpy as np
import pytest

import shake
from conftest import other_thread_ran_during

import pandas as pd  # a test dependency: never skipped

SEAT = "accel:seat.driver"
#: The CLI's default ride grid, 0.4:100:0.05 Hz.
GRID = np.minimum(0.4 + 0.05 * np.arange(1993), 100.0)  # the CLI's 0.4:100:0.05, never above 100 Hz


@pytest.fixture(scope="module")
def ride_c60(hem):
    return hem.ride(shake.Road.iso8608("C"), 60.0, GRID)


def cli_json(shake_cli, *args):
    out = subprocess.run(
        [str(shake_cli), "ride", *args, "--json"], check=True, capture_output=True, text=True
    ).stdout
    return json.loads(out)


# --- Python = CLI = core ------------------------------------------------------


def test_ride_equals_the_cli(hem, shake_cli, ride_c60):
    j = cli_json(shake_cli, "example:sedan-hem", "--road", "C", "--speed-kmh", "60")
    row = j["results"][0]
    assert row["response"] == SEAT
    assert ride_c60.rms(SEAT) == row["rms"]
    assert ride_c60.weighted_rms(SEAT) == row["weighted_rms"]
    assert ride_c60.comfort(SEAT) == row["comfort"]
    assert ride_c60.band_coverage()["note"] == j["band_coverage"]["note"]


def test_ride_with_the_clis_defaults(hem, shake_cli, tmp_path, ride_c60):
    """`m.ride("C", 60)` is `shake-cli ride MODEL --road C --speed-kmh 60`:
    the class by name and the CLI's default grid, the same frequencies and
    numbers to the bit."""
    r = hem.ride("C", 60)
    j = cli_json(shake_cli, "example:sedan-hem", "--road", "C", "--speed-kmh", "60")
    grid = j["frequency_hz"]
    assert (grid["start"], grid["stop"], grid["step"], grid["points"]) == (0.4, 100.0, 0.05, len(r.frequency_hz))
    subprocess.run([str(shake_cli), "ride", "example:sedan-hem", "--road", "C", "--speed-kmh", "60",
                    "--out", str(tmp_path / "o"), "-q"], check=True)
    with open(tmp_path / "o" / "ride_psd.csv", newline="", encoding="utf-8") as f:
        cli_f = sorted({float(row[0]) for row in list(csv.reader(f))[1:]})
    np.testing.assert_array_equal(r.frequency_hz, cli_f)
    assert r.weighted_rms(SEAT) == j["results"][0]["weighted_rms"]
    assert r.rms(SEAT) == j["results"][0]["rms"]
    with pytest.raises(ValueError):
        hem.ride("Z", 60)
    with pytest.raises(TypeError):
        hem.ride(3, 60)


def test_to_pandas_equals_ride_psd_csv(shake_cli, tmp_path, ride_c60):
    subprocess.run(
        [str(shake_cli), "ride", "example:sedan-hem", "--road", "C", "--speed-kmh", "60",
         "--out", str(tmp_path / "o")],
        check=True, capture_output=True,
    )
    with open(tmp_path / "o" / "ride_psd.csv", newline="", encoding="utf-8") as f:
        header, *rows = list(csv.reader(f))
    cli = pd.DataFrame(
        {name: [row[i] if name in ("response", "unit") else float(row[i]) for row in rows]
         for i, name in enumerate(header)}
    )
    df = ride_c60.to_pandas()
    assert list(df.columns) == header == ["frequency_hz", "response", "psd", "unit"]
    assert list(df["unit"].astype(str)) == list(cli["unit"])
    seat = df[df["response"] == SEAT]
    assert set(seat["unit"].astype(str)) == {"(m/s^2)^2/Hz"}
    assert len(df) == len(cli) == len(GRID) * len(ride_c60.response_names)
    assert list(df["response"].astype(str)) == list(cli["response"])
    np.testing.assert_array_equal(df["frequency_hz"].to_numpy(), cli["frequency_hz"].to_numpy())
    np.testing.assert_array_equal(df["psd"].to_numpy(), cli["psd"].to_numpy())


def test_speed_dependence_matches_the_cli_sweep(hem, shake_cli):
    j = cli_json(shake_cli, "example:sedan-hem", "--road", "B", "--speed-kmh", "30:120:30")
    road = shake.Road.iso8608("B")
    for row in j["results"]:
        r = hem.ride(road, row["speed_kmh"], GRID)
        assert r.weighted_rms(SEAT) == row["weighted_rms"]
        assert r.rms(SEAT) == row["rms"]


# --- an independent numpy computation --------------------------------------------


def wk_numpy(f):
    """ISO 2631-1 Wk from its transfer functions (Annex A), numpy only."""
    s = 2j * np.pi * np.asarray(f, float)
    w = lambda hz: 2 * np.pi * hz  # noqa: E731
    q = 1 / np.sqrt(2)
    hp = s**2 / (s**2 + s * w(0.4) / q + w(0.4) ** 2)
    lp = w(100.0) ** 2 / (s**2 + s * w(100.0) / q + w(100.0) ** 2)
    av = (1 + s / w(12.5)) / (1 + s / (0.63 * w(12.5)) + (s / w(12.5)) ** 2)
    step = (s**2 + s * w(2.37) / 0.91 + w(2.37) ** 2) / (s**2 + s * w(3.35) / 0.91 + w(3.35) ** 2)
    return hp * lp * av * step


@pytest.mark.parametrize("coherence, g_other_line", [("correlated", 1.0), ("independent", 0.0)])
def test_h_s_hH_and_the_trapezoid_by_numpy(hem, coherence, g_other_line):
    speed_kmh = 72.0
    v = speed_kmh / 3.6
    f = GRID
    r = hem.ride(shake.Road.iso8608("D"), speed_kmh, f, coherence)
    # G(f) = Gd(f/v)/v, Gd(n) = 1024e-6 (n/0.1)^-2 on 0.011..2.83 cycles/m.
    n = f / v
    G = np.where((n >= 0.011) & (n <= 2.83), 1024e-6 * (n / 0.1) ** -2 / v, 0.0)
    wheels = hem.to_dict()["wheels"]
    x = np.array([w["position"][0] for w in wheels])
    y = np.array([w["position"][1] for w in wheels])
    same_line = np.sign(y)[:, None] == np.sign(y)[None, :]
    g = np.where(same_line, 1.0, g_other_line)
    S = (G[:, None, None] * g[None] * np.exp(-2j * np.pi * f[:, None, None]
                                            * (x[:, None] - x[None, :])[None] / v))
    np.testing.assert_allclose(r.input_psd, S, rtol=1e-12, atol=1e-14 * G.max())
    h = hem.frequency_response(f).seat_track_acceleration[:, 0, :]  # (n_freq, 4)
    psd = np.einsum("fi,fij,fj->f", h, S, h.conj()).real
    np.testing.assert_allclose(r.psd(SEAT), psd, rtol=1e-10, atol=1e-12 * psd.max())
    np.testing.assert_allclose(r.seat_track_psd[:, 0], psd, rtol=1e-10, atol=1e-12 * psd.max())
    trap = lambda y: float(np.sum(0.5 * (y[1:] + y[:-1]) * np.diff(f)))  # noqa: E731
    assert r.rms(SEAT) == pytest.approx(np.sqrt(trap(psd)), rel=1e-10)
    assert r.weighted_rms(SEAT, "Wk") == pytest.approx(
        np.sqrt(trap(np.abs(wk_numpy(f)) ** 2 * psd)), rel=1e-10
    )


def test_isotropic_input_psd_is_hermitian_with_G_on_the_diagonal(ride_c60):
    S = ride_c60.input_psd
    np.testing.assert_allclose(S, np.conj(np.swapaxes(S, 1, 2)), rtol=0, atol=1e-15 * np.abs(S).max())
    G = shake.Road.iso8608("C").temporal_psd(ride_c60.frequency_hz, 60.0)
    for i in range(4):
        np.testing.assert_allclose(S[:, i, i].real, G, rtol=1e-12)
    # |S_ij| <= G: coherence at most 1; eigenvalues >= 0 (a PSD matrix).
    assert np.all(np.abs(S) <= G[:, None, None] * (1 + 1e-12))
    assert np.linalg.eigvalsh(S).min() >= -1e-12 * G.max()


def test_weighting_matches_its_transfer_functions_and_keeps_shapes():
    f = np.array([[0.5, 1.0], [8.0, 80.0]])
    w = shake.weighting("Wk", f)
    assert w.shape == (2, 2) and w.dtype == np.complex128
    np.testing.assert_allclose(w, wk_numpy(f), rtol=1e-12)
    assert shake.weighting("wk", 1.0).shape == ()
    assert f"{abs(shake.weighting('Wk', 1.0)):.3f}" == "0.482"
    assert set(shake.WEIGHTINGS) >= {"Wk", "Wd", "Wc", "We", "Wj", "Wf"}
    with pytest.raises(ValueError, match="weighting"):
        shake.weighting("Wz", 1.0)
    with pytest.raises(ValueError, match="frequency_hz"):
        shake.weighting("Wk", [1.0, -1.0])
    with pytest.raises(ValueError, match="frequency_hz"):
        shake.weighting("Wk", np.nan)


# --- axes and the result's contents -------------------------------------------------


def test_axes_are_fixed_and_read_only(ride_c60):
    r = ride_c60
    assert r.frequency_hz.shape == (1993,)
    assert r.input_psd.shape == (1993, 4, 4) and r.input_psd.dtype == np.complex128
    assert r.seat_track_psd.shape == (1993, 1) and r.seat_track_psd.dtype == np.float64
    assert r.input_names == ["LF", "RF", "LR", "RR"]
    assert r.seat_track_names == ["driver"]
    assert r.response_names[0] == SEAT
    assert r.speed_kmh == 60.0 and r.speed_m_s == pytest.approx(60 / 3.6, rel=1e-15)
    for a in (r.frequency_hz, r.input_psd, r.seat_track_psd):
        assert not a.flags.writeable
    assert r.psd_unit(SEAT) == "(m/s^2)^2/Hz"
    assert r.weighted_rms(SEAT, "Wk") < r.rms(SEAT)
    c = r.band_coverage("Wk")
    assert c["complete"] and c["band_hz"] == (0.4, 100.0)
    assert r.band_coverage("Wf")["complete"] is False
    assert "class C" in repr(r)


def test_roads():
    c = shake.Road.iso8608("c")
    assert c == shake.Road.iso8608("C") != shake.Road.iso8608("D")
    law = shake.Road.power_law(256e-6, 2.0)  # class C's PSD, not named a class
    assert law.iso8608_class is None
    np.testing.assert_array_equal(law.spatial_psd([0.05, 1.0]), c.spatial_psd([0.05, 1.0]))
    assert c.iso8608_class == "C" and not c.is_profile and not c.extrapolates
    assert c.band_cycles_per_m == (0.011, 2.83)
    n = np.array([0.005, 0.1, 1.0, 3.0])
    np.testing.assert_allclose(c.spatial_psd(n), [0.0, 256e-6, 256e-8, 0.0], rtol=1e-14)
    e = c.extrapolate()
    assert e.extrapolates and e.spatial_psd(3.0) == pytest.approx(256e-6 * (30.0) ** -2)
    t = shake.Road.table([0.011, 2.83], 256e-6 * (np.array([0.011, 2.83]) / 0.1) ** -2)
    assert t.spatial_psd(0.5) == pytest.approx(c.spatial_psd(0.5), rel=1e-12)
    p = shake.Road.profile([0.0, 1.0, 2.0], [0.0, 0.01, 0.0], [0.0, 0.0, 0.0])
    assert p.is_profile and p.band_cycles_per_m is None
    for road in (c, e, t, p):
        assert pickle.loads(pickle.dumps(road)) == road


def test_bad_roads_raise_value_error_naming_the_argument():
    with pytest.raises(ValueError, match="class"):
        shake.Road.iso8608("Z")
    with pytest.raises(ValueError, match="gd_n0"):
        shake.Road.power_law(-1.0)
    with pytest.raises(ValueError, match="waviness"):
        shake.Road.power_law(1e-4, w=0.0)
    with pytest.raises(ValueError, match="n"):
        shake.Road.table([1.0], [1e-4])
    with pytest.raises(ValueError, match="distance"):
        shake.Road.profile([0.0], [0.0], [0.0])
    with pytest.raises(ValueError, match="distance"):
        shake.Road.profile([0.0, 2.0, 1.0], [0.0] * 3, [0.0] * 3)
    with pytest.raises(ValueError, match="left"):
        shake.Road.profile([0.0, 1.0], [0.0, np.nan], [0.0, 0.0])
    with pytest.raises(TypeError):
        shake.Road.iso8608(3)  # type: ignore[arg-type]
    with pytest.raises(TypeError):
        shake.Road()  # type: ignore[call-arg]


def test_bad_ride_arguments(hem):
    c = shake.Road.iso8608("C")
    with pytest.raises(ValueError, match="speed_kmh: must be finite and > 0 km/h"):
        hem.ride(c, 0.0, GRID)
    with pytest.raises(ValueError, match="speed_kmh"):
        hem.ride(c, float("nan"), GRID)
    with pytest.raises(ValueError, match="speed_kmh"):
        hem.ride(c, 1e9, GRID)  # beyond the core's limit
    with pytest.raises(ValueError, match="speed_kmh"):
        c.temporal_psd(1.0, -5.0)
    with pytest.raises(ValueError, match="speed_kmh"):
        hem.ride_time_history(c, -1.0, 1.0, 0.005)
    with pytest.raises(ValueError, match="coherence"):
        hem.ride(c, 60.0, GRID, "sideways")
    with pytest.raises(ValueError, match="frequency_hz"):
        hem.ride(c, 10.0, np.arange(50.0, 60.0, 0.5))  # outside the road's band
    with pytest.raises(ValueError, match="frequency_hz"):
        hem.ride(c, 60.0, [1.0])
    with pytest.raises(ValueError, match="frequency_hz"):
        hem.ride(c, 60.0, [2.0, 1.0, 3.0])
    with pytest.raises(ValueError, match="road"):
        hem.ride(shake.Road.profile([0.0, 100.0], [0.0, 0.0], [0.0, 0.0]), 60.0, GRID)
    with pytest.raises(TypeError, match="road"):
        hem.ride(3, 60.0, GRID)  # type: ignore[arg-type]  (a class name is a str: "C")
    with pytest.raises(TypeError, match="speed_kmh"):
        hem.ride(c, "60", GRID)  # type: ignore[arg-type]
    r = hem.ride(c, 60.0, GRID)
    with pytest.raises(ValueError, match="response"):
        r.psd("accel:nowhere")
    with pytest.raises(ValueError, match="weighting"):
        r.weighted_rms(SEAT, "Wz")
    with pytest.raises(ValueError, match="m/s\\^2"):
        r.comfort("accel:body.rx")


# --- time domain -----------------------------------------------------------------------


def test_random_time_history_is_reproducible_and_equals_the_cli(hem, shake_cli):
    c = shake.Road.iso8608("C")
    a = hem.ride_time_history(c, 60.0, 20.0, 0.005, seed=7)
    b = hem.ride_time_history(c, 60.0, 20.0, 0.005, seed=7)
    d = hem.ride_time_history(c, 60.0, 20.0, 0.005, seed=8)
    np.testing.assert_array_equal(a.response(SEAT), b.response(SEAT))
    assert not np.array_equal(a.response(SEAT), d.response(SEAT))
    assert a.time_s.shape == a.response(SEAT).shape == a.weighted(SEAT).shape
    m = a.metrics(SEAT)
    assert set(m) == {"rms", "weighted_rms", "mtvv", "vdv", "crest_factor"}
    assert m["rms"] == pytest.approx(np.sqrt(np.mean(a.response(SEAT) ** 2)), rel=1e-9)
    j = cli_json(shake_cli, "example:sedan-hem", "--road", "C", "--speed-kmh", "60",
                 "--time-domain", "--duration-s", "20", "--seed", "7")
    assert j["results"][0] == {"response": SEAT, **m}
    df = a.to_pandas()
    assert list(df.columns) == ["time_s", "response", "value", "weighted", "unit"]
    assert len(df) == len(a.time_s)
    assert set(df["unit"].astype(str)) == {"m/s^2"}


def test_profile_time_history_and_bad_arguments(hem):
    d = np.linspace(0.0, 300.0, 3001)
    z = 0.01 * np.sin(2 * np.pi * d / 7.0)
    p = shake.Road.profile(d, z, 0.5 * z)
    h = hem.ride_time_history(p, 50.0, 10.0, 0.005)
    assert len(h) == len(h.time_s) > 1000
    assert h.metrics(SEAT)["weighted_rms"] > 0
    short = shake.Road.profile([0.0, 1.0], [0.0, 0.0], [0.0, 0.0])
    with pytest.raises(ValueError, match="wheelbase"):
        hem.ride_time_history(short, 50.0, 1.0, 0.005)
    with pytest.raises(ValueError, match="duration_s"):
        hem.ride_time_history(p, 50.0, -1.0, 0.005)
    with pytest.raises(ValueError, match="dt_s"):
        hem.ride_time_history(p, 50.0, 1.0, 0.0)
    with pytest.raises(TypeError, match="seed"):
        hem.ride_time_history(p, 50.0, 1.0, 0.005, seed=1.5)  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="seed"):
        hem.ride_time_history(p, 50.0, 1.0, 0.005, seed=-1)


# --- the GIL -----------------------------------------------------------------------------


@pytest.mark.parametrize("call", ["ride", "ride_time_history"])
def test_ride_releases_the_gil(hem, call):
    """Another Python thread runs while the work is in progress (as for the
    sweeps in test_threads.py: with a huge switch interval the interpreter
    never hands the GIL over by itself, so the other thread runs inside the
    call only if the call releases the GIL)."""
    road = shake.Road.iso8608("C")
    work = {
        "ride": lambda: hem.ride(road, 60.0, np.linspace(0.4, 100.0, 20_000), parallel=False),
        "ride_time_history": lambda: hem.ride_time_history(road, 60.0, 200.0, 0.002),
    }[call]
    seen = other_thread_ran_during(work)
    assert True in seen, f"the other thread never ran during {call}: {seen}"
