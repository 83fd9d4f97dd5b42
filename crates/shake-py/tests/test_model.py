"""A Model exposes the core model unchanged: its labels in the contract's
order, real symmetric system matrices, the reference natural frequencies and
the hydraulic mount's closed-form stiffness; and it round-trips through
dict, YAML, pickle and copy to an equal model."""

from __future__ import annotations

import copy
import pickle

import numpy as np
import pytest

import shake
from conftest import CORE_EXAMPLES, FREQUENCY_TOL_HZ, REFERENCE, reference_natural_hz


def test_examples_listed():
    assert shake.EXAMPLES == ("sedan-hem", "sedan-rubber", "sedan-hem-hysteretic", "sedan-rubber-hysteretic", "sedan-hem-i4")
    for name in shake.EXAMPLES:
        m = shake.Model.example(name)
        assert m.name == name
        assert m.warnings == []


def test_implausible_models_warn(hem):
    """Inertia a million times too small (kg m^2 left in a millimetre file)
    is a valid model and a ModelWarning naming the field; Model.warnings
    lists the same lines."""
    d = hem.to_dict()
    for k in ("ixx", "iyy", "izz", "ixy", "iyz", "izx"):
        d["powertrain"]["inertia"][k] *= 1e-6
    with pytest.warns(shake.ModelWarning) as record:
        m = shake.Model.from_dict(d)
    assert [str(w.message) for w in record] == m.warnings
    assert m.warnings[0].startswith("powertrain.inertia: the radius of gyration")
    assert len(m.warnings) == 2 and m.warnings[1].startswith("mounts: the powertrain's mode(s)")
    assert issubclass(shake.ModelWarning, UserWarning)


def test_constructors_agree(hem, tmp_path):
    path = CORE_EXAMPLES / "sedan-hem.yaml"
    text = path.read_text(encoding="utf-8")
    assert shake.Model.from_yaml(path) == hem
    assert shake.Model.from_yaml(str(path)) == hem
    assert shake.Model.from_yaml_str(text) == hem
    assert shake.Model.from_dict(hem.to_dict()) == hem
    out = tmp_path / "car.yaml"
    out.write_text(hem.to_yaml(), encoding="utf-8")
    assert shake.Model.from_yaml(out) == hem


def test_labels(hem, rubber):
    assert hem.name == "sedan-hem"
    assert hem.dof_names == [
        "powertrain.x", "powertrain.y", "powertrain.z",
        "powertrain.rx", "powertrain.ry", "powertrain.rz",
        "body.z", "body.rx", "body.ry",
        "wheel.LF.z", "wheel.RF.z", "wheel.LR.z", "wheel.RR.z",
        "mount.right.fluid",
    ]
    assert len(rubber.dof_names) == 13 and "mount.right.fluid" not in rubber.dof_names
    assert hem.input_names == ["LF", "RF", "LR", "RR"]
    assert hem.seat_track_names == ["driver"]
    assert hem.mount_names == ["right", "left", "front", "rear"]
    assert hem.hydraulic_mount_names == ["right"]
    assert rubber.hydraulic_mount_names == []
    for names in (hem.dof_names, hem.input_names, hem.mount_names):
        assert all(isinstance(n, str) for n in names)


def test_matrices(hem):
    mats = hem.matrices()
    n, n_in = len(hem.dof_names), len(hem.input_names)
    assert sorted(mats) == ["C", "Cu", "Fu", "K", "Ku", "M"]
    np.testing.assert_array_equal(mats["Fu"], 0.0)  # no excitations: no force input
    for key, shape in [("M", (n, n)), ("C", (n, n)), ("K", (n, n)), ("Ku", (n, n_in)), ("Cu", (n, n_in)),
                       ("Fu", (n, n_in))]:
        a = mats[key]
        assert isinstance(a, np.ndarray) and a.dtype == np.float64 and a.shape == shape, key
        assert a.flags.c_contiguous and a.flags.writeable, key
        assert np.all(np.isfinite(a)), key
    for key in "MCK":
        a = mats[key]
        np.testing.assert_allclose(a, a.T, rtol=0, atol=1e-9 * np.abs(a).max(), err_msg=key)
    assert np.all(np.linalg.eigvalsh(mats["M"]) > 0)
    d = hem.to_dict()
    # C order, not a transposed copy of nalgebra's column-major storage:
    # the powertrain mass sits on the diagonal of its translation DOFs, the
    # tire stiffness feeds the wheel's own row of Ku.
    assert mats["M"][0, 0] == pytest.approx(d["powertrain"]["mass"])
    assert mats["M"][6, 6] == pytest.approx(d["body"]["mass"])
    i_lf = hem.dof_names.index("wheel.LF.z")
    assert mats["Ku"][i_lf, 0] == pytest.approx(d["wheels"][0]["tire"]["stiffness"])
    assert mats["Ku"][i_lf, 1] == 0.0
    assert mats["Ku"][:9].any() == False  # noqa: E712  (the road acts through the tires only)
    # fresh arrays each call
    mats["M"][0, 0] = -1.0
    assert hem.matrices()["M"][0, 0] > 0


@pytest.mark.parametrize("name", sorted(REFERENCE["models"]))
def test_natural_frequencies_reference(name):
    m = shake.Model.example(name)
    f = m.natural_frequencies()
    assert f.dtype == np.float64 and f.shape == (len(m.dof_names),)
    assert np.all(np.diff(f) >= 0)
    np.testing.assert_allclose(f, reference_natural_hz(name), rtol=0, atol=FREQUENCY_TOL_HZ)


def test_natural_frequencies_match_matrices(hem, rubber):
    for m in (hem, rubber):
        mats = m.matrices()
        lam = np.linalg.eigvals(np.linalg.solve(mats["M"], mats["K"])).real
        expected = np.sort(np.sqrt(np.clip(lam, 0, None)) / (2 * np.pi))
        np.testing.assert_allclose(m.natural_frequencies(), expected, rtol=1e-8)


def test_hydraulic_mount_stiffness(hem):
    d = hem.to_dict()["mounts"][0]
    h = d["hydraulic"]
    f = np.array([0.0, 1.0, 9.63, 13.8, 50.0])
    k = hem.hydraulic_mount_stiffness("right", f)
    assert k.dtype == np.complex128 and k.shape == f.shape
    # docs/theory.md: K*(w) = k_w + j w c_w + k1 - (k1 a)^2 / ((k1 + k2) a^2 - w^2 m_i + j w b_i)
    w = 2 * np.pi * f
    a = h["track_area"] / h["piston_area"]
    k1 = h["piston_area"] ** 2 / h["upper_compliance"]
    k2 = h["piston_area"] ** 2 / h["lower_compliance"]
    expected = (d["stiffness"][2] + 1j * w * d["damping"][2] + k1
                - (k1 * a) ** 2 / ((k1 + k2) * a * a - w**2 * h["track_mass"] + 1j * w * h["track_damping"]))
    np.testing.assert_allclose(k, expected, rtol=1e-12)
    k0 = d["stiffness"][2] + h["piston_area"] ** 2 / (h["upper_compliance"] + h["lower_compliance"])
    assert k[0] == pytest.approx(k0, rel=1e-12)
    # a list and an int array work too
    np.testing.assert_array_equal(hem.hydraulic_mount_stiffness("right", [0, 1]), k[:2])
    np.testing.assert_array_equal(hem.hydraulic_mount_stiffness("right", np.array([0, 1])), k[:2])


def test_to_dict_is_plain_and_complete(hem):
    d = hem.to_dict()
    assert d["name"] == "sedan-hem"
    assert d["body"]["cog"] == [1.2, 0.0, 0.55]
    assert d["seat_tracks"][0] == {"name": "driver", "position": [1.4, -0.37]}
    assert len(d["wheels"]) == 4
    # A fresh copy, nested lists included: editing it leaves the model as it was.
    before = hem.to_dict()
    d["name"] = "changed"
    d["body"]["cog"][0] = 9.0
    d["mounts"][0]["stiffness"][2] = 1.0
    d["mounts"][0]["hydraulic"]["track_mass"] = 1.0
    d["wheels"].pop()
    assert hem.name == "sedan-hem"
    assert hem.to_dict() == before
    assert shake.Model.from_dict(before) == hem


def test_parameter_study_round_trip(hem, grid):
    """Editing the dict changes the model, and only what was edited."""
    d = hem.to_dict()
    d["mounts"][0]["hydraulic"]["track_damping"] = np.float64(3.0)  # numpy values are accepted
    d["body"]["cog"] = np.array(d["body"]["cog"])
    changed = shake.Model.from_dict(d)
    assert changed != hem
    assert changed.to_dict()["mounts"][0]["hydraulic"]["track_damping"] == 3.0
    d["mounts"][0]["hydraulic"]["track_damping"] = hem.to_dict()["mounts"][0]["hydraulic"]["track_damping"]
    assert shake.Model.from_dict(d) == hem
    a = hem.frequency_response(grid).seat_track_acceleration
    b = changed.frequency_response(grid).seat_track_acceleration
    assert not np.allclose(a, b)


def test_equality(hem, rubber):
    assert hem == shake.Model.example("sedan-hem")
    assert hem != rubber
    assert (hem == "sedan-hem") is False
    assert hem != 1
    with pytest.raises(TypeError):
        hash(hem)


@pytest.mark.parametrize("protocol", range(pickle.HIGHEST_PROTOCOL + 1))
def test_pickle(hem, rubber, protocol):
    for m in (hem, rubber):
        back = pickle.loads(pickle.dumps(m, protocol=protocol))
        assert isinstance(back, shake.Model)
        assert back == m
        assert back.dof_names == m.dof_names


def test_pickled_model_gives_identical_results(hem, grid):
    back = pickle.loads(pickle.dumps(hem))
    a = hem.frequency_response(grid, parallel=False)
    b = back.frequency_response(grid, parallel=False)
    np.testing.assert_array_equal(a.displacement, b.displacement)


def test_copy(hem):
    assert copy.copy(hem) == hem
    assert copy.deepcopy(hem) == hem


def test_immutable(hem):
    with pytest.raises(AttributeError):
        hem.name = "x"
    with pytest.raises(AttributeError):
        hem.anything = 1
    with pytest.raises(TypeError):
        shake.Model()


def test_repr(hem, rubber):
    assert repr(hem) == "<shake.Model 'sedan-hem': 14 DOF, 4 mounts (1 hydraulic), 4 wheels>"
    assert "13 DOF" in repr(rubber)
