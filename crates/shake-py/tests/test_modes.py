"""Modes in Python: `Model.modes()` and `Model.powertrain_modes()`.

Checked against the system matrices (mass normalisation, orthogonality,
the energy formula), against closed forms (a symmetric powertrain on four
identical mounts), against reference values of sedan-hem, and against the
CLI (`shake-cli modes --json` and its CSV files), number for number."""

from __future__ import annotations

import csv
import json
import math
import subprocess

import numpy as np
import pytest

import shake
from conftest import FREQUENCY_TOL_HZ, reference_natural_hz

MODELS = ["sedan-hem", "sedan-rubber"]


POWERTRAIN_DOFS = [f"powertrain.{a}" for a in ("x", "y", "z", "rx", "ry", "rz")]


@pytest.fixture(scope="module", params=MODELS)
def model(request) -> shake.Model:
    return shake.Model.example(request.param)


def condensed_powertrain_stiffness(m: shake.Model) -> np.ndarray:
    """Static stiffness seen by the powertrain with the body held fixed: the
    fluid DOFs condensed out of K (K_pp - K_pf K_ff^-1 K_fp)."""
    k = m.matrices()["K"]
    p = list(range(6))
    f = [i for i, d in enumerate(m.dof_names) if d.endswith(".fluid")]
    kpp = k[np.ix_(p, p)]
    if not f:
        return kpp
    return kpp - k[np.ix_(p, f)] @ np.linalg.solve(k[np.ix_(f, f)], k[np.ix_(f, p)])


# --- whole vehicle --------------------------------------------------------------


def test_modes_shapes_dtypes_and_read_only(model):
    """Vectors are (n_modes,), matrices (n_dof, n_modes) with n_modes ==
    n_dof, of the documented dtypes, C-ordered and read-only; labels follow
    the model."""
    md = model.modes()
    n = len(model.dof_names)
    assert isinstance(md, shake.Modes) and len(md) == n
    for name, shape, dtype in [
        ("frequency_hz", (n,), np.float64),
        ("damped_frequency_hz", (n,), np.float64),
        ("damping_ratio", (n,), np.float64),
        ("overdamped", (n,), np.bool_),
        ("rigid_body", (n,), np.bool_),
        ("shapes", (n, n), np.float64),
        ("damped_shapes", (n, n), np.complex128),
        ("energy_percent", (n, n), np.float64),
    ]:
        a = getattr(md, name)
        assert a.shape == shape and a.dtype == dtype, name
        assert a.flags.c_contiguous and not a.flags.writeable, name
        with pytest.raises(ValueError):
            a.flat[0] = 0
    assert md.dof_names == model.dof_names
    assert len(md.names) == n and all(isinstance(s, str) and s for s in md.names)


def test_modes_equal_natural_frequencies(model):
    """The undamped frequencies are Model.natural_frequencies(), bit for bit, ascending."""
    md = model.modes()
    np.testing.assert_array_equal(md.frequency_hz, model.natural_frequencies())
    assert np.all(np.diff(md.frequency_hz) > 0)


def test_shapes_mass_normalised_and_k_orthogonal(model):
    """shapes.T M shapes == I and shapes.T K shapes == diag((2 pi f)^2),
    with M and K from Model.matrices() (fails if the binding transposed
    or reordered the core's column-major matrix)."""
    md, mats = model.modes(), model.matrices()
    phi = md.shapes
    n = phi.shape[1]
    np.testing.assert_allclose(phi.T @ mats["M"] @ phi, np.eye(n), rtol=0, atol=1e-9)
    w2 = (2 * np.pi * md.frequency_hz) ** 2
    np.testing.assert_allclose(phi.T @ mats["K"] @ phi, np.diag(w2), rtol=0, atol=1e-7 * w2.max())
    # Sign convention: the largest component of each shape is positive.
    assert np.all(phi[np.abs(phi).argmax(axis=0), np.arange(n)] > 0)


def test_energy_percent(model):
    """Each energy column sums to 100 and equals 100 phi_ij (M phi_j)_i / (phi_j^T M phi_j)."""
    md, m = model.modes(), model.matrices()["M"]
    e = md.energy_percent
    np.testing.assert_allclose(e.sum(axis=0), 100.0, rtol=0, atol=1e-9)
    phi = md.shapes
    mp = m @ phi
    expected = 100 * phi * mp / np.einsum("ij,ij->j", phi, mp)
    np.testing.assert_allclose(e, expected, rtol=0, atol=1e-9)


def test_mode_names_follow_energy(model):
    """Each name starts with the plain name of the DOF that holds most of the
    mode's energy and its share, rounded, e.g. 'body bounce 61%'. Powertrain
    rotations are named relative to the crank axis (+Y in both models): roll
    about it (ry), yaw about the vertical (rz), pitch the third (rx)."""
    md = model.modes()
    plain = {"x": "fore-aft", "y": "lateral", "z": "bounce", "rx": "roll", "ry": "pitch", "rz": "yaw"}
    crank_y = {"rx": "pitch", "ry": "roll", "rz": "yaw"}
    for j, name in enumerate(md.names):
        i = int(np.argmax(md.energy_percent[:, j]))
        dof = md.dof_names[i]
        head, axis = dof.split(".", 1)[0], dof.rsplit(".", 1)[-1]
        if head == "powertrain" and axis in crank_y:
            label = f"powertrain {crank_y[axis]}"
        elif head in ("powertrain", "body"):
            label = f"{head} {plain[axis]}"
        elif head == "wheel":
            label = f"{dof.split('.')[1]} wheel hop"
        else:
            label = f"{dof.split('.')[1]} mount fluid"
        assert name.startswith(f"{label} {md.energy_percent[i, j]:.0f}%"), (name, dof)


def test_sedan_hem_reference_frequencies(hem):
    """The 14 undamped frequencies of sedan-hem are the reference values to 6e-4 Hz."""
    np.testing.assert_allclose(hem.modes().frequency_hz, reference_natural_hz("sedan-hem"),
                               rtol=0, atol=FREQUENCY_TOL_HZ)
    assert hem.modes().names[0] == "body bounce 61%"


def test_sedan_hem_damped_modes(hem):
    """Every mode of sedan-hem is underdamped: 0 < zeta < 1, 0 < f_d, no NaN;
    each damped shape's largest component is exactly 1."""
    md = hem.modes()
    assert not md.overdamped.any()
    assert np.all((md.damping_ratio > 0) & (md.damping_ratio < 1))
    assert np.all(md.damped_frequency_hz > 0)
    v = md.damped_shapes
    assert np.isfinite(v).all()
    imax = np.abs(v).argmax(axis=0)
    np.testing.assert_allclose(v[imax, np.arange(v.shape[1])], 1.0, rtol=0, atol=1e-12)


def test_modes_to_pandas(model):
    """One row per mode; the columns of modes.csv, equal to the attributes."""
    import pandas as pd  # a test dependency: never skipped
    md = model.modes()
    df = md.to_pandas()
    assert isinstance(df, pd.DataFrame)
    assert list(df.columns) == [
        "mode", "frequency_hz", "damped_frequency_hz", "damping_ratio", "overdamped",
        "rigid_body", "name",
    ] + [f"energy_percent:{d}" for d in md.dof_names]
    assert df["mode"].tolist() == list(range(1, len(md) + 1))
    np.testing.assert_array_equal(df["frequency_hz"], md.frequency_hz)
    np.testing.assert_array_equal(df["damping_ratio"], md.damping_ratio)
    assert df["overdamped"].dtype == bool
    assert df["name"].tolist() == md.names
    for i, d in enumerate(md.dof_names):
        np.testing.assert_array_equal(df[f"energy_percent:{d}"], md.energy_percent[i])


# --- powertrain mounting system -------------------------------------------------


def test_powertrain_shapes_dtypes(model):
    """(6,) frequencies, (6, 6) [dof, mode] matrices, (3,) axis, ints and
    floats of the documented types; static by default."""
    pm = model.powertrain_modes()
    assert isinstance(pm, shake.PowertrainModes) and len(pm) == 6
    for name, shape in [("frequency_hz", (6,)), ("shapes", (6, 6)), ("energy_percent", (6, 6)),
                        ("torque_roll_axis", (3,))]:
        a = getattr(pm, name)
        assert a.shape == shape and a.dtype == np.float64, name
        assert a.flags.c_contiguous and not a.flags.writeable, name
    assert pm.dof_names == POWERTRAIN_DOFS
    assert len(pm.names) == 6
    assert type(pm.roll_mode) is int and 0 <= pm.roll_mode < 6
    assert type(pm.roll_axis_angle_deg) is float and 0 <= pm.roll_axis_angle_deg <= 90
    assert pm.at_hz is None
    assert np.all(np.diff(pm.frequency_hz) > 0)


def test_powertrain_shapes_against_matrices(model):
    """With M_pp (powertrain block of M) and the statically condensed mount
    stiffness: shapes.T M_pp shapes == I, shapes.T K shapes ==
    diag((2 pi f)^2); energy columns sum to 100."""
    pm = model.powertrain_modes()
    mpp = model.matrices()["M"][:6, :6]
    k = condensed_powertrain_stiffness(model)
    phi = pm.shapes
    np.testing.assert_allclose(phi.T @ mpp @ phi, np.eye(6), rtol=0, atol=1e-9)
    w2 = (2 * np.pi * pm.frequency_hz) ** 2
    np.testing.assert_allclose(phi.T @ k @ phi, np.diag(w2), rtol=0, atol=1e-7 * w2.max())
    np.testing.assert_allclose(pm.energy_percent.sum(axis=0), 100.0, rtol=0, atol=1e-9)


def symmetric_powertrain(crank_axis=None, hydraulic=False):
    """sedan-rubber with its powertrain replaced: diagonal inertia, CoG at
    (0, 0, z), four identical mounts at (+-a, +-b, z) on default axes."""
    d = shake.Model.example("sedan-hem" if hydraulic else "sedan-rubber").to_dict()
    p = dict(mass=180.0, ixx=12.0, iyy=8.0, izz=10.0, a=0.2, b=0.3, z=0.6,
             ku=50.0e+3, kv=40.0e+3, kw=100.0e+3)
    pt = {"mass": p["mass"], "cog": [0.0, 0.0, p["z"]],
          "inertia": {"ixx": p["ixx"], "iyy": p["iyy"], "izz": p["izz"], "ixy": 0.0, "iyz": 0.0, "izx": 0.0}}
    if crank_axis is not None:
        pt["crank_axis"] = crank_axis
    d["powertrain"] = pt
    d["mounts"] = [
        {"name": f"m{i}", "position": [sx * p["a"], sy * p["b"], p["z"]],
         "stiffness": [p["ku"], p["kv"], p["kw"]], "damping": [50.0, 50.0, 80.0]}
        for i, (sx, sy) in enumerate([(1, 1), (1, -1), (-1, 1), (-1, -1)])
    ]
    return shake.Model.from_dict(d), p


def test_powertrain_closed_form():
    """Four identical mounts at (+-a, +-b, z_cog), diagonal inertia: six
    uncoupled modes, each 100 % in one DOF, at sqrt(4 k_u/m), sqrt(4 k_v/m),
    sqrt(4 k_w/m), sqrt(4 k_w b^2/Ixx), sqrt(4 k_w a^2/Iyy),
    sqrt(4 (k_u b^2 + k_v a^2)/Izz) (rad/s, over 2 pi for Hz)."""
    m, p = symmetric_powertrain()
    w = {
        "powertrain.x": math.sqrt(4 * p["ku"] / p["mass"]),
        "powertrain.y": math.sqrt(4 * p["kv"] / p["mass"]),
        "powertrain.z": math.sqrt(4 * p["kw"] / p["mass"]),
        "powertrain.rx": math.sqrt(4 * p["kw"] * p["b"] ** 2 / p["ixx"]),
        "powertrain.ry": math.sqrt(4 * p["kw"] * p["a"] ** 2 / p["iyy"]),
        "powertrain.rz": math.sqrt(4 * (p["ku"] * p["b"] ** 2 + p["kv"] * p["a"] ** 2) / p["izz"]),
    }
    expected_hz = {d: v / (2 * math.pi) for d, v in w.items()}
    assert len({round(f, 6) for f in expected_hz.values()}) == 6  # distinct, so the modes are unique
    pm = m.powertrain_modes()
    for j in range(6):
        i = int(np.argmax(pm.energy_percent[:, j]))
        dof = pm.dof_names[i]
        assert pm.energy_percent[i, j] == pytest.approx(100.0, abs=1e-9), (j, dof)
        assert pm.frequency_hz[j] == pytest.approx(expected_hz[dof], rel=1e-12), dof
    np.testing.assert_allclose(np.sort(pm.frequency_hz), sorted(expected_hz.values()), rtol=1e-12)


@pytest.mark.parametrize(
    "crank_axis, rotation",
    [(None, "powertrain.ry"), ([1.0, 0.0, 0.0], "powertrain.rx"), ([0.0, 0.0, -1.0], "powertrain.rz")],
)
def test_symmetric_torque_roll_axis_is_crank_axis(crank_axis, rotation):
    """With diagonal inertia the crank axis is a principal axis, so the torque
    roll axis equals it (default +Y), and the torque-roll mode is the pure
    rotation about it, 0 degrees off."""
    m, _ = symmetric_powertrain(crank_axis)
    pm = m.powertrain_modes()
    e = np.array([0.0, 1.0, 0.0] if crank_axis is None else crank_axis)
    np.testing.assert_allclose(pm.torque_roll_axis, e, rtol=0, atol=1e-15)
    j = pm.roll_mode
    assert pm.dof_names[int(np.argmax(pm.energy_percent[:, j]))] == rotation
    assert pm.roll_axis_angle_deg == pytest.approx(0.0, abs=1e-6)


def test_sedan_hem_torque_roll_axis(hem):
    """I tra is parallel to the crank axis e = +Y (tra is along I^-1 e), with
    I = [[Ixx, -Ixy, -Izx], [-Ixy, Iyy, -Iyz], [-Izx, -Iyz, Izz]] from
    to_dict(); tra is a unit vector pointing along e, independent of at_hz."""
    i = hem.to_dict()["powertrain"]["inertia"]
    inertia = np.array([
        [i["ixx"], -i["ixy"], -i["izx"]],
        [-i["ixy"], i["iyy"], -i["iyz"]],
        [-i["izx"], -i["iyz"], i["izz"]],
    ])
    e = np.array(hem.to_dict()["powertrain"].get("crank_axis", [0.0, 1.0, 0.0]))
    tra = hem.powertrain_modes().torque_roll_axis
    assert np.linalg.norm(tra) == pytest.approx(1.0, abs=1e-15)
    v = inertia @ tra
    np.testing.assert_allclose(np.cross(v, e), 0.0, rtol=0, atol=1e-12 * np.linalg.norm(v))
    assert v @ e > 0 and tra @ e > 0
    assert abs(tra @ e) < 1 - 1e-3  # products of inertia tilt it: the test is not trivial
    np.testing.assert_array_equal(hem.powertrain_modes(at_hz=12.5).torque_roll_axis, tra)


def test_at_hz_hydraulic_vs_rubber(hem, rubber):
    """A reference frequency changes the powertrain modes of sedan-hem (the
    hydraulic mount's storage stiffness rises with frequency) but not of
    sedan-rubber (frequency-independent mounts); at_hz is reported."""
    static, at = hem.powertrain_modes(), hem.powertrain_modes(at_hz=12.5)
    assert static.at_hz is None and at.at_hz == 12.5
    assert np.max(np.abs(at.frequency_hz / static.frequency_hz - 1)) > 1e-2
    assert np.all(at.frequency_hz >= static.frequency_hz - 1e-9)
    r0, r1 = rubber.powertrain_modes(), rubber.powertrain_modes(12.5)
    assert r1.at_hz == 12.5
    np.testing.assert_allclose(r1.frequency_hz, r0.frequency_hz, rtol=1e-12, atol=0)
    np.testing.assert_allclose(r1.energy_percent, r0.energy_percent, rtol=0, atol=1e-8)
    # Integers and numpy scalars are frequencies too.
    np.testing.assert_array_equal(hem.powertrain_modes(12).frequency_hz,
                                  hem.powertrain_modes(np.float32(12.0)).frequency_hz)
    np.testing.assert_array_equal(hem.powertrain_modes(0).frequency_hz,
                                  hem.powertrain_modes(0.0).frequency_hz)


def test_powertrain_to_pandas(hem):
    """One row per mode, the columns of powertrain_modes.csv; the axis, the
    angle and at_hz are in .attrs."""
    import pandas as pd  # a test dependency: never skipped
    pm = hem.powertrain_modes(7.5)
    df = pm.to_pandas()
    assert list(df.columns) == ["mode", "frequency_hz", "name", "roll_mode", "rigid_body"] + [
        f"energy_percent:{d}" for d in POWERTRAIN_DOFS]
    assert isinstance(df, pd.DataFrame) and len(df) == 6
    np.testing.assert_array_equal(df["frequency_hz"], pm.frequency_hz)
    assert df["roll_mode"].tolist() == [j == pm.roll_mode for j in range(6)]
    for i, d in enumerate(POWERTRAIN_DOFS):
        np.testing.assert_array_equal(df[f"energy_percent:{d}"], pm.energy_percent[i])
    assert df.attrs == {"at_hz": 7.5, "torque_roll_axis": tuple(pm.torque_roll_axis),
                        "roll_axis_angle_deg": pm.roll_axis_angle_deg}


# --- errors and objects ------------------------------------------------------------


@pytest.mark.parametrize("bad", [float("nan"), -1.0, -1e-300, float("inf"), -float("inf"), np.nan])
def test_bad_at_hz_is_value_error(hem, bad):
    """NaN, infinite or negative at_hz: ValueError naming at_hz (not a ShakeError, not a panic)."""
    with pytest.raises(ValueError, match="^at_hz: ") as info:
        hem.powertrain_modes(at_hz=bad)
    assert not isinstance(info.value, shake.ShakeError)


@pytest.mark.parametrize("bad", ["12", b"12", True, np.True_, 1j, [12.0], np.array([12.0]), object()])
def test_non_numeric_at_hz_is_type_error(hem, bad):
    """A non-real at_hz (str, bool, complex, sequence): TypeError naming at_hz."""
    with pytest.raises(TypeError, match="^at_hz: "):
        hem.powertrain_modes(at_hz=bad)


def test_results_are_immutable_and_made_by_models(hem):
    """Modes and PowertrainModes cannot be made directly or modified; their
    repr names what they hold."""
    for cls in (shake.Modes, shake.PowertrainModes):
        with pytest.raises(TypeError):
            cls()
    md, pm = hem.modes(), hem.powertrain_modes()
    for obj in (md, pm):
        with pytest.raises(AttributeError):
            obj.frequency_hz = np.zeros(3)
        with pytest.raises(AttributeError):
            obj.extra = 1
    assert repr(md).startswith("<shake.Modes 14 modes")
    assert "static" in repr(pm) and "at 12.5 Hz" in repr(hem.powertrain_modes(12.5))


def test_arrays_outlive_their_result(hem):
    """A view keeps its result alive: the numbers survive dropping the result."""
    import gc

    md = hem.modes()
    expected = md.shapes.copy()
    shapes = md.shapes
    del md
    gc.collect()
    np.testing.assert_array_equal(shapes, expected)


# --- same numbers as the CLI ----------------------------------------------------------


def cli(shake_cli, *args) -> subprocess.CompletedProcess:
    return subprocess.run([str(shake_cli), *args], check=True, capture_output=True, text=True)


def same(py_value: float, cli_value) -> bool:
    """Equal, NaN in Python being null in JSON."""
    if cli_value is None:
        return math.isnan(py_value)
    return py_value == cli_value


@pytest.mark.parametrize("at_hz", [None, 12.5])
@pytest.mark.parametrize("name", MODELS)
def test_cli_json_equals_python(shake_cli, name, at_hz):
    """`shake-cli modes example:NAME --json [--at-hz F]` gives exactly (==)
    the numbers, names and indices of Python's modes() and powertrain_modes()."""
    args = ["modes", f"example:{name}", "--json"] + ([] if at_hz is None else ["--at-hz", str(at_hz)])
    doc = json.loads(cli(shake_cli, *args).stdout)
    m = shake.Model.example(name)
    md, pm = m.modes(), m.powertrain_modes(at_hz=at_hz)
    assert doc["model"] == name
    assert len(doc["modes"]) == len(md)
    for j, mode in enumerate(doc["modes"]):
        assert mode["frequency_hz"] == md.frequency_hz[j], j
        assert same(md.damped_frequency_hz[j], mode["damped_frequency_hz"]), j
        assert same(md.damping_ratio[j], mode["damping_ratio"]), j
        assert mode["overdamped"] == bool(md.overdamped[j]), j
        assert mode["rigid_body"] == bool(md.rigid_body[j]), j
        assert mode["name"] == md.names[j], j
        assert set(mode["energy_percent"]) == set(md.dof_names)
        for i, dof in enumerate(md.dof_names):
            assert mode["energy_percent"][dof] == md.energy_percent[i, j], (j, dof)
    p = doc["powertrain"]
    assert p["dof_names"] == pm.dof_names
    assert p["frequency_hz"] == pm.frequency_hz.tolist()
    assert p["energy_percent"] == pm.energy_percent.tolist()  # [dof][mode], as in Python
    assert p["torque_roll_axis"] == pm.torque_roll_axis.tolist()
    assert p["names"] == pm.names
    assert p["roll_mode"] == pm.roll_mode
    assert p["rigid_body"] == pm.rigid_body.tolist()
    assert p["roll_axis_angle_deg"] == pm.roll_axis_angle_deg
    assert p["at_hz"] == pm.at_hz


def read_csv(path):
    with open(path, newline="", encoding="utf-8") as f:
        header, *rows = list(csv.reader(f))
    return header, rows


@pytest.mark.parametrize("name", MODELS)
def test_cli_csv_equals_to_pandas(shake_cli, tmp_path, name):
    """`shake-cli modes --out DIR` writes modes.csv and powertrain_modes.csv
    with the columns of to_pandas() and the same numbers (exact round trip)."""
    import pandas  # noqa: F401  (a test dependency: never skipped)
    cli(shake_cli, "modes", f"example:{name}", "--at-hz", "9", "--out", str(tmp_path))
    m = shake.Model.example(name)
    for file, df in [("modes.csv", m.modes().to_pandas()),
                     ("powertrain_modes.csv", m.powertrain_modes(9.0).to_pandas())]:
        header, rows = read_csv(tmp_path / file)
        assert header == list(df.columns), file
        assert len(rows) == len(df), file
        for row, (_, expected) in zip(rows, df.iterrows()):
            for col, text in zip(header, row):
                value = expected[col]
                if isinstance(value, (bool, np.bool_)):
                    assert text == str(bool(value)).lower(), (file, col)
                elif isinstance(value, str):
                    assert text == value, (file, col)
                else:
                    assert same(float(value), None if text == "NaN" else float(text)), (file, col, text)


def test_a_free_body_has_three_rigid_body_modes_none_overdamped():
    """With no suspension the body floats: its bounce, roll and pitch are
    rigid-body modes (zero stiffness along the shape), flagged as such, with
    frequency 0 and damping ratio NaN, and never called overdamped; the
    vehicle's other modes and the powertrain's are not rigid."""
    d = shake.Model.example("sedan-hem").to_dict()
    for w in d["wheels"]:
        w["suspension"]["stiffness"] = 0.0
        w["suspension"]["damping"] = 0.0
    m = shake.Model.from_dict(d)
    md = m.modes()
    assert md.rigid_body.sum() == 3
    assert not (md.overdamped & md.rigid_body).any()
    np.testing.assert_array_equal(md.frequency_hz[md.rigid_body], 0.0)
    assert np.isnan(md.damping_ratio[md.rigid_body]).all()
    assert all(n.endswith("(rigid body)") for n, r in zip(md.names, md.rigid_body) if r)
    assert md.to_pandas()["rigid_body"].tolist() == md.rigid_body.tolist()
    assert not shake.Model.example("sedan-hem").modes().rigid_body.any()
    assert not m.powertrain_modes().rigid_body.any()


def test_powertrain_energy_in_the_crank_frame(hem, shake_cli):
    """The crank-frame energy table: for the transverse crank (+Y) the VCS
    rows permuted; the CLI's --json carries the same numbers (CLI = Python)."""
    pt = hem.powertrain_modes()
    assert pt.crank_frame_rows == ["x_crank", "y_crank", "z_crank", "roll", "pitch", "yaw"]
    crank = pt.energy_percent_crank
    np.testing.assert_allclose(crank[[1, 0, 2, 4, 3, 5]], pt.energy_percent, atol=1e-9)
    np.testing.assert_allclose(crank.sum(axis=0), 100.0, atol=1e-9)
    out = subprocess.run(
        [shake_cli, "modes", "example:sedan-hem", "--json"], capture_output=True, text=True, check=True
    ).stdout
    cli = json.loads(out)["powertrain"]
    assert cli["crank_frame_rows"] == pt.crank_frame_rows
    np.testing.assert_array_equal(np.array(cli["energy_percent_crank"]), crank)
