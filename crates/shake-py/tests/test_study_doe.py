"""The designs of experiments are the core's (the generators of
`shake-cli study`): a Latin hypercube puts exactly one design in each of
the n strata of every parameter and is reproducible from its seed, bit for
bit; a full factorial is every combination of evenly spaced levels with
both bounds exact, the last parameter fastest; a design table's columns
are put in the study's parameter order; bad bounds, levels and tables are
ValueErrors naming the entry."""

from __future__ import annotations

import numpy as np
import pytest

import shake

BOUNDS = [(1.0e5, 3.0e5), (-0.1, 0.2), (50.0, 50.0)]


def test_latin_hypercube_one_design_per_stratum():
    n = 17
    d = shake.latin_hypercube(BOUNDS, n, seed=3)
    assert d.shape == (n, 3) and d.dtype == np.float64
    for j, (lo, hi) in enumerate(BOUNDS[:2]):
        assert np.all((d[:, j] >= lo) & (d[:, j] <= hi))
        strata = np.floor((d[:, j] - lo) / (hi - lo) * n).astype(int)
        assert sorted(strata) == list(range(n)), j
    assert np.all(d[:, 2] == 50.0)


def test_latin_hypercube_is_reproducible_from_its_seed():
    a = shake.latin_hypercube(BOUNDS, 9, seed=11)
    assert a.tobytes() == shake.latin_hypercube(BOUNDS, 9, seed=11).tobytes()
    assert a.tobytes() != shake.latin_hypercube(BOUNDS, 9, seed=12).tobytes()


def test_full_factorial_levels_and_order():
    d = shake.full_factorial(BOUNDS[:2], [2, 3])
    expected = [[1.0e5, -0.1], [1.0e5, 0.05], [1.0e5, 0.2],
                [3.0e5, -0.1], [3.0e5, 0.05], [3.0e5, 0.2]]
    np.testing.assert_allclose(d, expected, rtol=1e-15)
    assert d[2, 1] == 0.2 and d[3, 0] == 3.0e5  # the bounds exactly
    assert shake.full_factorial(BOUNDS, 2).shape == (8, 3)


@pytest.mark.parametrize(
    "call, match",
    [
        (lambda: shake.latin_hypercube([(2.0, 1.0)], 5), r"bounds\[0\]"),
        (lambda: shake.latin_hypercube([(0.0, 1.0), (0.0, np.nan)], 5), r"bounds\[1\]"),
        (lambda: shake.latin_hypercube([(0.0, 1.0)], 0), r"\bn\b"),
        (lambda: shake.full_factorial([(0.0, 1.0)], [1]), r"levels"),
        (lambda: shake.full_factorial([(0.0, 1.0)] * 2, [2]), r"levels"),
    ],
)
def test_bad_doe_arguments(call, match):
    with pytest.raises(ValueError, match=match):
        call()


def test_design_table_in_the_study_order(tmp_path, hem, grid):
    s = shake.Study(hem, ["mounts.right.stiffness.w", "mounts.left.stiffness.w"],
                    ["peak:accel:seat.driver:LF+RF"], grid)
    table = tmp_path / "designs.csv"
    table.write_text("# two designs\nmounts.left.stiffness.w,mounts.right.stiffness.w\n"
                     "180000,200000\n150000,250000\n", encoding="utf-8")
    d = shake.read_design_table(table, s)
    np.testing.assert_array_equal(d, [[200000.0, 180000.0], [250000.0, 150000.0]])
    assert s.evaluate(d).shape == (2, 1)
    table.write_text("mounts.left.stiffness.w,mounts.front.stiffness.w\n1,2\n", encoding="utf-8")
    with pytest.raises(ValueError, match="table"):
        shake.read_design_table(table, s)


STUDY_FILE = """
parameters:
  - path: mounts.left.stiffness.w
    lo: 1.2e5
    hi: 2.4e5
    levels: 3
  - path: mounts.front.stiffness.w
    lo: 3.0e4
    hi: 5.0e4
    levels: 2
metrics:
  - peak:accel:seat.driver:LF+RF
  - powertrain_hz:z
grid: "0.5:30:0.05"
band: "4:25"
sensitivity: false
doe:
  {doe}
"""


@pytest.mark.parametrize("doe", ["latin_hypercube: {n: 20, seed: 7}", "full_factorial: {}"])
def test_the_designs_and_metrics_are_those_of_shake_cli_study(tmp_path, shake_cli, hem, doe):
    """Same designs, bit for bit (the CLI writes shortest round-trip
    numbers), and the same metrics from Study.evaluate."""
    import subprocess

    import pandas as pd  # a test dependency: never skipped

    spec = tmp_path / "study.yaml"
    spec.write_text(STUDY_FILE.format(doe=doe), encoding="utf-8")
    out = tmp_path / "out"
    p = subprocess.run([str(shake_cli), "study", "example:sedan-hem", str(spec), "--out", str(out)],
                       capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, p.stdout + p.stderr
    table = pd.read_csv(out / "designs.csv", keep_default_na=False, engine="python")  # exact floats
    params = ["mounts.left.stiffness.w", "mounts.front.stiffness.w"]
    bounds = [(1.2e5, 2.4e5), (3.0e4, 5.0e4)]
    if doe.startswith("latin"):
        designs = shake.latin_hypercube(bounds, 20, seed=7)
    else:
        designs = shake.full_factorial(bounds, [3, 2])
    metrics = ["peak:accel:seat.driver:LF+RF", "powertrain_hz:z"]
    cli_grid = 0.5 + 0.05 * np.arange(591)  # the CLI's "0.5:30:0.05": start + i step
    study = shake.Study(hem, params, metrics, cli_grid, band=(4, 25))
    # the CLI's header cells are NAME [UNIT], with the units Python gives
    units = study.units
    assert units == {params[0]: "N/m", params[1]: "N/m", metrics[0]: "(m/s^2)/m", metrics[1]: "Hz"}
    column = {name: f"{name} [{unit}]" for name, unit in units.items()}
    assert list(table.columns) == ["design", *column.values(), "error"]
    assert table[[column[p] for p in params]].to_numpy(dtype=np.float64).tobytes() == designs.tobytes()
    values = study.evaluate(designs)
    assert table[[column[m] for m in metrics]].to_numpy(dtype=np.float64).tobytes() == values.tobytes()
    assert study.to_pandas().attrs["units"] == units
