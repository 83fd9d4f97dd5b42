"""Static equilibrium from Python. Invariants: fixed axes (cases, mounts,
u v w) and the documented case order; with the body held the mounts' forces
on the body sum to the powertrain's weight; the powertrain's displacement
equals an independent numpy solve of the assembled stiffness (fluid DOFs
free) under the weight; Python = CLI (`shake-cli static --json`); bad input
raises TypeError or ValueError."""

from __future__ import annotations

import json
import subprocess

import numpy as np
import pytest

import shake

G = 9.80665


@pytest.fixture(scope="module")
def hem() -> shake.Model:
    return shake.Model.example("sedan-hem")


def test_axes_and_cases(hem):
    r = hem.static(torque=150.0)
    assert r.cases == ["gravity", "gravity + 150 N m about the crank axis"]
    assert r.mount_names == hem.mount_names
    n_m = len(hem.mount_names)
    assert r.powertrain_displacement.shape == (2, 6)
    assert r.mount_deflection.shape == (2, n_m, 3)
    assert r.mount_load.shape == (2, n_m, 3)
    assert not r.mount_load.flags.writeable
    one = hem.static()
    assert one.cases == ["gravity"] and one.mount_load.shape == (1, n_m, 3)
    df = r.to_pandas()
    assert list(df.columns[:2]) == ["case", "mount"] and len(df) == 2 * n_m
    assert r.residual < 1e-12


def test_the_mounts_carry_the_weight(hem):
    r = hem.static(torque=-200.0)
    m = hem.to_dict()["powertrain"]["mass"]
    np.testing.assert_allclose(r.resultant_force[:, 2], -m * G, rtol=1e-10)
    np.testing.assert_allclose(r.resultant_force[:, :2], 0.0, atol=1e-9 * m * G)


def test_displacement_against_an_independent_solve(hem):
    mats = hem.matrices()
    k, mass = mats["K"], mats["M"]
    names = hem.dof_names
    free = [i for i, d in enumerate(names) if d.startswith("powertrain.") or d.endswith(".fluid")]
    r_vec = np.zeros(len(names))
    r_vec[names.index("powertrain.z")] = -G
    f = mass @ r_vec
    q = np.linalg.solve(k[np.ix_(free, free)], f[free])
    got = hem.static().powertrain_displacement[0]
    np.testing.assert_allclose(got, q[:6], rtol=1e-9, atol=1e-15)


def test_python_equals_cli(hem, shake_cli):
    out = subprocess.run(
        [str(shake_cli), "static", "example:sedan-hem", "--torque", "150", "--json"],
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    cli = json.loads(out)
    r = hem.static(torque=150.0)
    assert [c["name"] for c in cli["cases"]] == r.cases
    for k, case in enumerate(cli["cases"]):
        for j, mount in enumerate(case["mounts"]):
            assert mount["name"] == r.mount_names[j]
            for i, a in enumerate("uvw"):
                assert mount["load_n"][a] == r.mount_load[k, j, i]
                assert mount["deflection_m"][a] == r.mount_deflection[k, j, i]


def test_full_vehicle_and_bad_input(hem):
    full = hem.static(full_vehicle=True)
    assert full.full_vehicle
    # The mounts carry the same loads whether the body is held or stands on its tyres.
    np.testing.assert_allclose(full.mount_load, hem.static().mount_load, rtol=1e-9, atol=1e-9)
    with pytest.raises(TypeError, match="torque"):
        hem.static(torque="150")
    with pytest.raises(ValueError, match="nothing to solve"):
        hem.static(gravity=False)
    with pytest.raises(ValueError, match="acceleration"):
        hem.static(acceleration=(0.0, float("nan"), -G))


def test_named_load_cases():
    text = shake.Model.example("sedan-hem").to_yaml() + (
        "load_cases:\n"
        "  - {name: drive_1st, torque: 1800}\n"
        "  - {name: tow, gravity: false, forces: [{at: [0.1, 0.3, 0.7], force: [500, 0, 0]}]}\n"
    )
    m = shake.Model.from_yaml_str(text)
    assert m.load_case_names == ["drive_1st", "tow"]
    r = m.static(load_cases=True)
    assert r.cases == ["gravity", "drive_1st", "tow"]
    np.testing.assert_allclose(r.resultant_force[2], [500.0, 0.0, 0.0], atol=1e-9)
    only = m.static(gravity=False, load_cases=["tow"])
    assert only.cases == ["tow"]
    np.testing.assert_array_equal(only.mount_load[0], r.mount_load[2])
    with pytest.raises(ValueError, match="no load case named `nope`"):
        m.static(load_cases=["nope"])
    with pytest.raises(TypeError, match="load_cases"):
        m.static(load_cases="tow")
