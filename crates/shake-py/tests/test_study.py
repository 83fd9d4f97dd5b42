"""shake.Study: many designs in one Rust call give what the one-by-one
Python loop gives (edit to_dict, Model.from_dict, frequency_response, the
refined peaks) to 1e-6; a design's row is the same to the bit whatever
else is in the call (batched = single, parallel = serial, any order); the
result's axes are fixed (n_designs, n_metrics), never squeezed; bad input
is a clear ValueError naming the argument, and a failed design is a NaN
row, a DesignWarning or DesignError naming it, never lost results for the
others; evaluation releases the GIL and stops on Ctrl-C; the analytic
gradient equals central differences of the metrics; the optimisers find
the known optimum of a closed-form problem (natural frequencies rise with
every stiffness, Weyl's monotonicity: the optimum of a frequency over a
box of rates is its corner, and with a lower bound on it the bound)."""

from __future__ import annotations

import pickle
import subprocess
import sys
import warnings

import numpy as np
import pandas as pd  # a test dependency: never skipped
import pytest

import shake
from conftest import lines_after_ctrl_c, lines_of_memory_limited_child, other_thread_ran_during

SEAT = "accel:seat.driver"
BAND = (4.0, 25.0)
RATES = [f"mounts.{m}.stiffness.{a}" for m in ("right", "left") for a in "uvw"]
PEAK = f"peak:{SEAT}:LF+RF"
PEAK_HZ = f"peak_hz:{SEAT}:LF+RF"


@pytest.fixture(scope="module")
def study(hem, grid) -> shake.Study:
    return shake.Study(hem, RATES, [PEAK, PEAK_HZ], grid, band=BAND)


@pytest.fixture(scope="module")
def designs(study) -> np.ndarray:
    rng = np.random.default_rng(7)
    return rng.uniform(0.7, 1.3, size=(12, len(RATES))) * study.base_values


def loop_one(hem, grid, design):
    """The one-by-one way: edit the dict, rebuild, sweep, refine both peaks."""
    d = hem.to_dict()
    for k, mount in enumerate(("right", "left")):
        i = [m["name"] for m in d["mounts"]].index(mount)
        d["mounts"][i]["stiffness"] = [float(v) for v in design[3 * k : 3 * k + 3]]
    model = shake.Model.from_dict(d)
    r = model.frequency_response(grid)
    peaks = [r.peak(SEAT, i, band=BAND) for i in ("LF", "RF")]
    best = max(peaks, key=lambda p: p.magnitude)
    return model, best.magnitude, best.frequency_hz


def test_labels_units_and_base_values(study, hem):
    assert study.param_names == RATES
    assert study.metric_names == [PEAK, PEAK_HZ]
    assert study.param_units == ["N/m"] * 6
    assert study.units[PEAK_HZ] == "Hz" and study.units[RATES[0]] == "N/m"
    d = hem.to_dict()["mounts"]
    np.testing.assert_array_equal(study.base_values, d[0]["stiffness"] + d[1]["stiffness"])
    assert study.band == BAND and study.model == hem


def test_evaluate_equals_the_python_loop(study, designs, hem, grid):
    values = study.evaluate(designs)
    for row, design in zip(values, designs):
        _, magnitude, frequency = loop_one(hem, grid, design)
        assert row[0] == pytest.approx(magnitude, rel=1e-6)
        assert row[1] == pytest.approx(frequency, rel=1e-6)


def test_model_at_is_the_edited_file(study, designs, hem, grid):
    model, _, _ = loop_one(hem, grid, designs[3])
    assert study.model_at(designs[3]) == model
    assert study.model_at(study.base_values) == hem


def test_batched_equals_single_and_serial_to_the_bit(study, designs):
    batched = study.evaluate(designs)
    singles = np.vstack([study.evaluate([d]) for d in designs])
    serial = study.evaluate(designs, parallel=False)
    reversed_ = study.evaluate(designs[::-1])[::-1]
    assert batched.tobytes() == singles.tobytes()
    assert batched.tobytes() == serial.tobytes()
    assert batched.tobytes() == reversed_.tobytes()


def test_fixed_axes_never_squeezed(hem, grid):
    one = shake.Study(hem, RATES[:1], [PEAK], grid)
    v = one.evaluate([one.base_values])
    assert v.shape == (1, 1) and v.dtype == np.float64
    assert one.evaluate(np.array([[1.0e5], [2.0e5], [3.0e5]])).shape == (3, 1)


def test_values_from_factors_scale_the_base_values(study):
    f = np.array([0.5, 1.0, 1.5, 2.0, 1.0, 0.9])
    np.testing.assert_array_equal(study.values_from_factors(f), f * study.base_values)
    two = study.values_from_factors(np.vstack([f, f]))
    assert two.shape == (2, 6)


def test_unknown_parameter_lists_close_matches(hem, grid):
    with pytest.raises(ValueError, match=r"params") as e:
        shake.Study(hem, ["mounts.rihgt.stiffness.u"], [PEAK], grid)
    assert "mounts.right.stiffness.u" in str(e.value)


def test_unknown_metric_is_an_error(hem, grid):
    with pytest.raises(ValueError, match=r"metrics"):
        shake.Study(hem, RATES, ["peak:accel:seat.nobody:LF"], grid)
    with pytest.raises(TypeError, match=r"metrics: expected a list"):
        shake.Study(hem, RATES, PEAK, grid)


@pytest.mark.parametrize(
    "bad, match",
    [
        (np.zeros((0, 6)), r"designs"),
        (np.ones((2, 5)), r"designs"),
        (np.full((2, 6), np.nan), r"designs"),
        (np.full((2, 6), np.inf), r"designs"),
    ],
)
def test_bad_design_arrays_are_value_errors_naming_designs(study, bad, match):
    with pytest.raises(ValueError, match=match):
        study.evaluate(bad)


def test_one_design_as_1d_is_refused_with_the_hint(study):
    with pytest.raises(ValueError, match=r"for one design pass \[design\]"):
        study.evaluate(study.base_values)
    with pytest.raises(TypeError, match="designs"):
        study.evaluate([["a"] * 6])
    with pytest.raises(ValueError, match="errors"):
        study.evaluate([study.base_values], errors="loud")


def test_an_invalid_design_among_valid_ones(study, designs):
    good = study.evaluate(designs[:4])
    bad = designs[:4].copy()
    bad[1, 2] = -1.0  # right mount, w rate < 0
    with pytest.warns(shake.DesignWarning, match=r"design 1: .*stiffness") as w:
        values = study.evaluate(bad)
    assert len(w) == 1
    assert np.isnan(values[1]).all()
    rest = [0, 2, 3]
    assert values[rest].tobytes() == good[rest].tobytes()
    # errors="raise": every design still ran; the exception carries them
    with pytest.raises(shake.DesignError, match=r"1 of 4 designs failed: design 1") as e:
        study.evaluate(bad, errors="raise")
    assert isinstance(e.value, ValueError)
    assert e.value.values[rest].tobytes() == good[rest].tobytes()
    assert [i for i, _ in e.value.errors] == [1]
    copy = pickle.loads(pickle.dumps(e.value))
    assert copy.errors == e.value.errors
    # errors="ignore": no warning, the reasons in to_pandas
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        study.evaluate(bad, errors="ignore")
    df = study.to_pandas()
    assert list(df.columns) == RATES + [PEAK, PEAK_HZ, "error"]
    assert df.index.name == "design" and len(df) == 4
    assert df["error"][0] == "" and "stiffness" in df["error"][1]
    np.testing.assert_array_equal(df[RATES].to_numpy(), bad)


def test_to_pandas_before_any_evaluation_is_an_error(hem, grid):
    with pytest.raises(ValueError, match="evaluate"):
        shake.Study(hem, RATES, [PEAK], grid).to_pandas()


def test_study_pickles_and_evaluates_the_same(study, designs):
    copy = pickle.loads(pickle.dumps(study))
    assert copy.param_names == study.param_names and copy.metric_names == study.metric_names
    assert copy.evaluate(designs).tobytes() == study.evaluate(designs).tobytes()


def test_importing_shake_imports_neither_dask_nor_scipy():
    code = "import sys, shake; print(sorted(m for m in ('dask', 'distributed', 'scipy') if m in sys.modules))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"


def test_evaluate_releases_the_gil(study):
    many = np.repeat(study.base_values[None, :], 400, axis=0)
    seen = other_thread_ran_during(lambda: study.evaluate(many))
    assert True in seen, f"the other thread never ran during Study.evaluate: {seen}"


@pytest.mark.skipif(sys.platform != "linux", reason="POSIX signals")
@pytest.mark.parametrize("mode", ["parallel", "serial"])
def test_ctrl_c_stops_an_evaluation_within_a_second(tmp_path, mode):
    prepare = """
        import numpy as np
        import shake

        m = shake.Model.example("sedan-hem")
        rates = [f"mounts.{k}.stiffness.{a}" for k in ("right", "left") for a in "uvw"]
        f = np.round(np.arange(0.5, 30.0 + 1e-9, 0.05), 10)
        study = shake.Study(m, rates, ["peak:accel:seat.driver:LF+RF"], f)
        # 400 000 designs x 591 frequencies: under the core's work cap, minutes of work
        designs = np.random.default_rng(0).uniform(0.7, 1.3, (400_000, 6)) * study.base_values
    """
    after = """
        print("alive", study.evaluate(designs[:2]).shape, flush=True)
    """
    lines, _ = lines_after_ctrl_c(tmp_path, mode, prepare, "study.evaluate(designs, parallel=parallel)",
                                  after, wait_s=2.0)
    assert lines == ["alive (2, 1)"], lines


# --- optimisation -----------------------------------------------------------------

W_RATES = ["mounts.right.stiffness.w", "mounts.left.stiffness.w"]


@pytest.fixture(scope="module")
def frequency_study(hem, grid):
    """natural_hz:<k> of the mode that depends most on the two w rates."""
    names = [f"natural_hz:{k}" for k in range(1, len(hem.dof_names) + 1)]
    s = shake.Study(hem, W_RATES, names, grid)
    lo, hi = s.evaluate([s.base_values * 0.5, s.base_values * 1.5])
    k = int(np.argmax((hi - lo) / lo))
    assert (hi - lo)[k] / lo[k] > 0.05, "no frequency depends on the w rates"
    return shake.Study(hem, W_RATES, [names[k]], grid)


def test_natural_frequency_rises_with_every_rate(frequency_study):
    """The premise of the known optima below (Weyl: K + dK, dK >= 0)."""
    base = frequency_study.base_values
    rng = np.random.default_rng(3)
    f = frequency_study.values_from_factors(rng.uniform(0.5, 1.5, size=(30, 2)))
    up = f.copy()
    up[:, 0] *= 1.1
    assert np.all(frequency_study.evaluate(up)[:, 0] >= frequency_study.evaluate(f)[:, 0])
    assert base.shape == (2,)


#: Each method with its iteration arguments: the core's (the CLI's) and scipy's.
METHODS = {
    "gradient": {},
    "differential_evolution": {"seed": 1, "maxiter": 60},
    "scipy:slsqp": {"maxiter": 60},
    "scipy:differential_evolution": {"seed": 1, "maxiter": 60},
}
#: Relative accuracy each method reaches on the active-bound problem.
BOUND_TOL = {"gradient": 1e-4, "differential_evolution": 2e-3, "scipy:slsqp": 1e-4,
             "scipy:differential_evolution": 2e-3}


@pytest.mark.parametrize("method", list(METHODS))
@pytest.mark.parametrize("maximize", [False, True])
def test_optimizers_find_the_corner_of_a_monotone_frequency(frequency_study, method, maximize):
    s = frequency_study
    metric = s.metric_names[0]
    lo, hi = 0.5 * s.base_values, 1.5 * s.base_values
    corner = hi if maximize else lo
    expected = s.evaluate([corner])[0, 0]
    r = s.optimize(metric, list(zip(lo, hi)), method=method, maximize=maximize, **METHODS[method])
    assert r.objective == pytest.approx(expected, rel=1e-4), (r, r.x, corner)
    assert r.feasible and r.violation == 0.0 and r.history and r.model == s.model_at(r.x)
    assert r.metrics[metric] == r.objective and r.method == method
    table = r.history_to_pandas()
    assert list(table.columns) == ["iteration", "evaluations", "objective", "violation"] + W_RATES
    assert np.all(np.diff(table["evaluations"]) >= 0) and table["evaluations"].iloc[-1] <= r.n_evaluations


@pytest.mark.parametrize("method", list(METHODS))
def test_optimizers_stop_at_a_lower_bound_on_the_frequency(frequency_study, method):
    """min f subject to f >= f_b: the optimum is f_b (the bound is active)."""
    s = frequency_study
    metric = s.metric_names[0]
    lo, hi = 0.5 * s.base_values, 1.5 * s.base_values
    f_lo, f_hi = s.evaluate([lo, hi])[:, 0]
    f_b = f_lo + 0.4 * (f_hi - f_lo)
    kwargs = {**METHODS[method], "seed": 2} if "seed" in METHODS[method] else METHODS[method]
    r = s.optimize(metric, list(zip(lo, hi)), {metric: (f_b, None)}, method=method, **kwargs)
    assert r.objective == pytest.approx(f_b, rel=BOUND_TOL[method])
    # feasible: at most the core's relative tolerance below the bound
    assert r.objective >= f_b * (1 - shake.FEASIBILITY_TOLERANCE) and r.feasible
    assert r.violation == pytest.approx(max(0.0, (f_b - r.objective) / f_b), abs=1e-15)


@pytest.mark.parametrize("method", ["differential_evolution", "scipy:differential_evolution"])
def test_differential_evolution_without_a_feasible_design_is_an_infeasible_result(frequency_study, method):
    """No design meets f >= 2 f_hi: the result is marked infeasible (as the
    CLI reports it), not an error; its violation is relative, (2 f_hi - f) / (2 f_hi)."""
    s = frequency_study
    metric = s.metric_names[0]
    lo, hi = 0.5 * s.base_values, 1.5 * s.base_values
    f_hi = s.evaluate([hi])[0, 0]
    r = s.optimize(metric, list(zip(lo, hi)), {metric: (2.0 * f_hi, None)}, method=method, seed=3, maxiter=5)
    assert not r.feasible
    assert r.violation == pytest.approx((2.0 * f_hi - r.objective) / (2.0 * f_hi), rel=1e-12)
    assert 0.5 - 1e-12 <= r.violation < 0.75
    assert r.model == s.model_at(r.x)


@pytest.mark.parametrize("method", ["differential_evolution", "scipy:differential_evolution", "gradient"])
def test_an_optimisation_where_every_design_fails_says_why(hem, grid, method):
    """A failed design is infinitely bad: when all fail, a ValueError says
    so with the reason (as the CLI's study exits)."""
    s = shake.Study(hem, W_RATES, ["powertrain_hz:z"], grid)
    bounds = [(-2.0, -1.0), (-2.0, -1.0)]  # negative stiffness: every design invalid
    kwargs = {} if method == "gradient" else {"seed": 1, "maxiter": 3}
    with pytest.raises(ValueError, match=r"stiffness"):
        s.optimize("powertrain_hz:z", bounds, method=method, **kwargs)


@pytest.mark.parametrize("method", ["differential_evolution", "scipy:differential_evolution"])
def test_differential_evolution_is_reproducible_by_seed(frequency_study, method):
    s = frequency_study
    b = list(zip(0.5 * s.base_values, 1.5 * s.base_values))
    a = s.optimize(s.metric_names[0], b, method=method, seed=5, maxiter=10)
    c = s.optimize(s.metric_names[0], b, method=method, seed=5, maxiter=10)
    d = s.optimize(s.metric_names[0], b, method=method, seed=6, maxiter=10)
    assert a.x.tobytes() == c.x.tobytes()
    designs = [h.design.tobytes() for h in a.history]
    assert designs == [h.design.tobytes() for h in c.history]
    assert designs != [h.design.tobytes() for h in d.history], "another seed, the same search"


@pytest.mark.parametrize(
    "bounds, match",
    [
        ([(2.0e5, 1.0e5), (1.0e5, 2.0e5)], r"bounds\[0\]: lo > hi"),
        ([(1.0e5, np.nan), (1.0e5, 2.0e5)], r"bounds\[0\]: must be finite"),
        ([(1.0e5, 2.0e5)], r"bounds: expected 2 pairs"),
    ],
)
def test_bad_bounds_are_value_errors(frequency_study, bounds, match):
    with pytest.raises(ValueError, match=match):
        frequency_study.optimize(frequency_study.metric_names[0], bounds)


def test_bad_constraints_and_method(frequency_study):
    s = frequency_study
    b = list(zip(0.5 * s.base_values, 1.5 * s.base_values))
    with pytest.raises(ValueError, match=r"lo > hi"):
        s.optimize(s.metric_names[0], b, {s.metric_names[0]: (12.0, 9.0)})
    with pytest.raises(ValueError, match=r"method"):
        s.optimize(s.metric_names[0], b, method="newton")
    with pytest.raises(ValueError, match=r"method"):
        s.optimize(s.metric_names[0], b, method="slsqp")  # scipy's, by its own name: scipy:slsqp
    with pytest.raises(ValueError, match=r"maxiter: the gradient method"):
        s.optimize(s.metric_names[0], b, method="gradient", maxiter=5)
    with pytest.raises(ValueError, match=r"population: only for"):
        s.optimize(s.metric_names[0], b, method="scipy:differential_evolution", population=20)
    with pytest.raises(ValueError, match=r"population"):
        s.optimize(s.metric_names[0], b, method="differential_evolution", population=3)
    with pytest.raises(ValueError, match=r"x0\[0\]"):
        s.optimize(s.metric_names[0], b, method="gradient", x0=2.0 * s.base_values)
    with pytest.raises(ValueError, match=r"metrics"):
        s.optimize("natural_hz:nope", b)


# --- gradient -------------------------------------------------------------------


def test_gradient_equals_central_differences(hem, grid):
    """Study.gradient (analytic) against central differences of evaluate,
    entry by entry, in the (n_metrics, n_params) layout."""
    params = ["mounts.right.stiffness.w", "mounts.left.stiffness.u", "powertrain.mass",
              "mounts.left.position.z"]
    metrics = [PEAK, PEAK_HZ, "natural_hz:7", "decoupling:roll"]
    s = shake.Study(hem, params, metrics, grid, band=BAND)
    x = s.base_values * np.array([1.1, 0.9, 1.05, 1.0])
    g = s.gradient(x)
    assert g.shape == (len(metrics), len(params)) and g.dtype == np.float64
    h = 1e-4 * np.abs(x)
    rows = []
    for j in range(len(params)):
        e = np.zeros(len(params))
        e[j] = h[j]
        rows.append(s.evaluate([x + e, x - e]))
    fd = np.array([(p[0] - p[1]) / (2 * h[j]) for j, p in enumerate(rows)]).T
    for i in range(len(metrics)):
        scale = np.max(np.abs(fd[i] * x))  # the row's largest elasticity x metric
        np.testing.assert_allclose(g[i] * x, fd[i] * x, rtol=1e-4, atol=1e-5 * scale,
                                   err_msg=metrics[i])


def test_gradient_of_an_invalid_design_names_the_field(study):
    bad = study.base_values.copy()
    bad[0] = -5.0
    with pytest.raises(shake.ModelError, match="stiffness"):
        study.gradient(bad)
    with pytest.raises(ValueError, match="design"):
        study.gradient(study.base_values[:3])


@pytest.mark.skipif(sys.platform != "linux", reason="RLIMIT_AS")
def test_evaluation_too_large_for_memory_is_memory_error(tmp_path):
    # The result of 50 million designs x 14 metrics (5.6 GB of float64)
    # cannot be allocated within 1 GiB more than the child holds.
    prepare = """
        import numpy as np
        import shake

        m = shake.Model.example("sedan-hem")
        metrics = [f"natural_hz:{k}" for k in range(1, 15)]
        study = shake.Study(m, ["powertrain.mass"], metrics, [1.0])
        study.evaluate([study.base_values])    # thread pool and caches made before the limit
        designs = np.full((50_000_000, 1), study.base_values[0])   # 400 MB, made before the limit
    """
    after = """
        print("alive", study.evaluate(designs[:2]).shape, flush=True)
    """
    lines = lines_of_memory_limited_child(tmp_path, prepare, "study.evaluate(designs)", after)
    assert lines[1] == "alive (2, 14)", lines


def test_the_grid_argument_is_frequency_hz(hem, grid):
    """The grid is ``frequency_hz`` like everywhere in the package; the
    former ``freq=`` still works with a DeprecationWarning."""
    a = shake.Study(hem, RATES[:1], [PEAK], frequency_hz=grid)
    with pytest.warns(DeprecationWarning, match="frequency_hz"):
        b = shake.Study(hem, RATES[:1], [PEAK], freq=grid)
    designs = a.base_values[None, :] * np.array([[1.0], [0.9]])
    np.testing.assert_array_equal(a.evaluate(designs), b.evaluate(designs))
    with pytest.raises(TypeError, match="not both"):
        shake.Study(hem, RATES[:1], [PEAK], grid, freq=grid)
    with pytest.raises(TypeError, match="frequency_hz"):
        shake.Study(hem, RATES[:1], [PEAK])


OPTIMIZE_FILE = """\
parameters:
  - path: mounts.front.stiffness.w
    scale: [0.5, 2.0]
  - path: mounts.rear.stiffness.w
    scale: [0.5, 2.0]
metrics:
  - peak:accel:seat.driver:LF+RF
grid: "0.5:30:0.05"
band: "4:25"
sensitivity: false
optimize:
  objective: {{min: peak:accel:seat.driver:LF+RF}}
  constraints:
    powertrain_hz:z: [8.2, 9]
    decoupling:roll: {{min: 57}}
  {method}
"""


@pytest.mark.parametrize("method", ["gradient", "differential_evolution"])
def test_the_core_methods_give_the_result_of_shake_cli_study(tmp_path, shake_cli, hem, method):
    """One set of optimisers behind both faces: the same study through
    `shake-cli study` and Study.optimize gives the same best design and
    metrics, bit for bit (the CLI writes shortest round-trip numbers)."""
    import json

    settings = "method: gradient" if method == "gradient" else (
        "method: differential_evolution\n  seed: 4\n  population: 12\n  generations: 6")
    spec = tmp_path / "optimize.yaml"
    spec.write_text(OPTIMIZE_FILE.format(method=settings), encoding="utf-8")
    p = subprocess.run([str(shake_cli), "study", "example:sedan-hem", str(spec), "--out", str(tmp_path / "out"),
                        "--json"], capture_output=True, text=True, timeout=900)
    assert p.returncode == 0, p.stdout + p.stderr
    cli = json.loads(p.stdout)
    params = ["mounts.front.stiffness.w", "mounts.rear.stiffness.w"]
    grid = 0.5 + 0.05 * np.arange(591)  # the CLI's "0.5:30:0.05": start + i step
    study = shake.Study(hem, params, ["peak:accel:seat.driver:LF+RF"], grid, band=(4, 25))
    base = study.base_values
    kwargs = {} if method == "gradient" else {"seed": 4, "population": 12, "maxiter": 6}
    r = study.optimize("peak:accel:seat.driver:LF+RF", list(zip(0.5 * base, 2.0 * base)),
                       {"powertrain_hz:z": (8.2, 9), "decoupling:roll": (57, None)}, method=method, **kwargs)
    assert [float(cli["best"]["values"][name]) for name in params] == r.x.tolist()
    for name, value in r.metrics.items():
        assert float(cli["best"]["metrics"][name]) == value, name
    assert cli["evaluations"] == r.n_evaluations and cli["stopped"] == r.message
    assert cli["best"]["feasible"] == r.feasible and float(cli["best"]["violation"]) == r.violation
