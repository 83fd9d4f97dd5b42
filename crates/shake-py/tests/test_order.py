"""Engine-order analysis from Python. Invariants: Python = CLI = Rust (the
table of `OrderResponse.to_pandas()` equals the CLI's order.csv bit for bit,
and the idle values `shake-cli idle --json` prints are the Python ones at the
idle speed); f = order rpm / 60; the response is linear in the amplitude
(exactly twice for twice the torque) and a table interpolates linearly in
rpm; the resultant force is the sum of the mount forces on the body;
`input_names` lists the wheels then the excitations, and the units per
(response, input) pair follow the input's kind; bad input raises ValueError
(or TypeError for a wrong type), never a crash."""

from __future__ import annotations

import csv
import json
import subprocess

import numpy as np
import pytest

import shake
from conftest import CORE_EXAMPLES

import pandas as pd  # a test dependency: never skipped

RPM = np.arange(600.0, 3000.0 + 1e-9, 10.0)
EXCITATIONS = """excitations:
  - name: engine
    torque: crank
  - name: unbalance
    force: [0.0, 0.0, 1.0]
    at: [0.1, 0.2, 0.6]
"""


@pytest.fixture(scope="module")
def excited_text() -> str:
    return (CORE_EXAMPLES / "sedan-hem.yaml").read_text(encoding="utf-8") + EXCITATIONS


@pytest.fixture(scope="module")
def excited(excited_text) -> shake.Model:
    return shake.Model.from_yaml_str(excited_text)


def test_inputs_and_excitation_names(hem, excited):
    assert hem.excitation_names == []
    assert hem.input_names == ["LF", "RF", "LR", "RR"]
    assert excited.excitation_names == ["engine", "unbalance"]
    assert excited.input_names == ["LF", "RF", "LR", "RR", "engine", "unbalance"]
    assert "2 excitations" in repr(excited) and "4 wheels" in repr(excited)
    r = excited.frequency_response([5.0, 10.0])
    assert r.input_names == excited.input_names
    assert r.seat_track_acceleration.shape == (2, 1, 6)
    # Road inputs alone are unchanged by the excitations.
    road = hem.frequency_response([5.0, 10.0])
    np.testing.assert_array_equal(r.seat_track_acceleration[:, :, :4], road.seat_track_acceleration)


def test_force_input_matrix(hem, excited, excited_text):
    """Fu's excitation columns are the generalized forces: a unit torque
    about the crank axis (+Y) is 1 N m on powertrain.ry; a unit force along
    +Z at p is (0, 0, 1) and the moment (p - cog) x z on the powertrain."""
    mats = excited.matrices()
    n = len(excited.dof_names)
    assert mats["Fu"].shape == mats["Ku"].shape == (n, 6)
    np.testing.assert_array_equal(mats["Fu"][:, :4], 0.0)
    np.testing.assert_array_equal(mats["Ku"][:, 4:], 0.0)
    np.testing.assert_array_equal(mats["Ku"][:, :4], hem.matrices()["Ku"])
    dof = {d: i for i, d in enumerate(excited.dof_names)}
    torque = np.zeros(n)
    torque[dof["powertrain.ry"]] = 1.0
    np.testing.assert_allclose(mats["Fu"][:, 4], torque, atol=1e-15)
    cog = np.array(excited.to_dict()["powertrain"]["cog"])
    arm = np.array([0.1, 0.2, 0.6]) - cog
    force = np.zeros(n)
    force[dof["powertrain.z"]] = 1.0
    for axis, value in zip(("rx", "ry", "rz"), np.cross(arm, [0.0, 0.0, 1.0])):
        force[dof[f"powertrain.{axis}"]] = value
    np.testing.assert_allclose(mats["Fu"][:, 5], force, atol=1e-15)


def test_units_per_response_and_input(excited):
    r = excited.frequency_response([5.0, 10.0])
    assert r.response_unit("accel:seat.driver") == "(m/s^2)/m"  # one argument: per metre of road
    assert r.response_unit("accel:seat.driver", "LF") == "(m/s^2)/m"
    assert r.response_unit("accel:seat.driver", "engine") == "(m/s^2)/(N m)"
    assert r.response_unit("accel:seat.driver", 5) == "(m/s^2)/N"
    assert r.response_unit("accel:seat.driver", -1) == "(m/s^2)/N"
    assert r.response_unit("force:mount.right.z", "engine") == "N/(N m)"
    assert r.response_unit("disp:powertrain.rx", "unbalance") == "rad/N"
    with pytest.raises(ValueError, match="unknown input `nope`"):
        r.response_unit("accel:seat.driver", "nope")
    with pytest.raises(ValueError, match="out of range"):
        r.response_unit("accel:seat.driver", 6)
    df = r.to_pandas()
    assert list(df.columns) == ["frequency_hz", "response", "input", "real", "imag", "magnitude", "phase_deg", "unit"]
    row = df[(df.response == "accel:seat.driver") & (df.input == "engine")]
    assert set(row["unit"].astype(str)) == {"(m/s^2)/(N m)"}
    for (name, inp), unit in df.groupby(["response", "input"], observed=True)["unit"].first().items():
        assert r.response_unit(name, inp) == unit


def test_order_response_shapes_and_frequency(hem):
    o = hem.order_response(RPM, order=2, amplitude=60.0)
    assert o.excitation == "crank_torque" and o.excitation_unit == "N m" and o.order == 2.0
    assert len(o) == len(RPM) == 241
    np.testing.assert_array_equal(o.rpm, RPM)
    np.testing.assert_allclose(o.frequency_hz, 2.0 * RPM / 60.0, rtol=1e-15)
    np.testing.assert_array_equal(o.amplitude, np.full(241, 60.0))
    a = o.response("accel:seat.driver")
    assert a.shape == (241,) and a.dtype == np.complex128
    assert o.response_unit("accel:seat.driver") == "m/s^2"
    assert o.response_unit("force:mount.right.z") == "N"
    assert o.resultant_force.shape == (241, 3) and o.resultant_force.dtype == np.complex128
    assert not o.rpm.flags.writeable and not o.resultant_force.flags.writeable
    with pytest.raises(ValueError, match="unknown response"):
        o.response("accel:seat.nobody")


def test_resultant_force_is_the_sum_of_the_mount_forces(hem):
    o = hem.order_response(RPM[::20])
    for k, axis in enumerate("xyz"):
        total = sum(o.response(f"force:mount.{m}.{axis}") for m in hem.mount_names)
        np.testing.assert_allclose(o.resultant_force[:, k], total, rtol=1e-12, atol=1e-12 * np.abs(total).max())


def test_per_mount_forces_and_the_former_names(hem):
    o = hem.order_response(RPM[::20])
    # the right (hydraulic) mount's own vertical force is not the resultant
    w = o.response("force:mount.right.w")
    assert w.shape == (len(o.rpm),) and o.response_unit("force:mount.right.w") == "N"
    assert o.response_unit("moment:body.resultant.x") == "N m"
    assert o.response_unit("isolation:mount.right.w") == "1"
    with pytest.warns(DeprecationWarning, match="resultant_force"):
        np.testing.assert_array_equal(o.transmitted_force, o.resultant_force)
    with pytest.warns(DeprecationWarning, match="resultant_force_magnitude"):
        np.testing.assert_array_equal(o.transmitted_force_magnitude, o.resultant_force_magnitude)


def test_linear_in_the_amplitude(hem):
    a60 = hem.order_response(RPM, amplitude=60.0).response("accel:seat.driver")
    a30 = hem.order_response(RPM, amplitude=30.0).response("accel:seat.driver")
    np.testing.assert_array_equal(a60, 2.0 * a30)
    # the response per unit torque is the FRF column of the torque input
    unit = hem.order_response(RPM, amplitude=1.0).response("accel:seat.driver")
    np.testing.assert_allclose(a60, 60.0 * unit, rtol=1e-14)
    # a table (two forms) interpolates linearly: amplitude = rpm / 10
    ramp = (np.array([500.0, 4000.0]), np.array([50.0, 400.0]))
    for table in (ramp, np.column_stack(ramp)):
        o = hem.order_response(RPM, amplitude=table)
        np.testing.assert_allclose(o.amplitude, RPM / 10.0, rtol=1e-14)
        np.testing.assert_allclose(o.response("accel:seat.driver"), RPM / 10.0 * unit, rtol=1e-12)


def test_the_crank_torque_of_the_file_is_the_default(hem, excited):
    a = excited.order_response(RPM, excitation="engine").response("accel:seat.driver")
    b = hem.order_response(RPM).response("accel:seat.driver")
    np.testing.assert_allclose(a, b, rtol=1e-12)
    f = excited.order_response(RPM, amplitude=100.0, excitation="unbalance")
    assert f.excitation == "unbalance" and f.excitation_unit == "N"


def test_value_at_rpm_is_solved_there(hem):
    o = hem.order_response(RPM, amplitude=([500.0, 4000.0], [50.0, 400.0]))
    idle = o.value_at_rpm(755.0)  # between grid points: solved, not interpolated
    direct = hem.order_response([755.0], amplitude=([500.0, 4000.0], [50.0, 400.0]))
    assert idle.rpm.tolist() == [755.0] and idle.amplitude[0] == pytest.approx(75.5, rel=1e-14)
    np.testing.assert_array_equal(idle.response("accel:seat.driver"), direct.response("accel:seat.driver"))
    np.testing.assert_array_equal(idle.resultant_force, direct.resultant_force)
    np.testing.assert_allclose(
        idle.resultant_force_magnitude, np.sqrt((np.abs(idle.resultant_force) ** 2).sum(axis=1)), rtol=1e-15
    )
    with pytest.raises(ValueError, match="rpm"):
        o.value_at_rpm(5000.0)  # beyond the table
    with pytest.raises(ValueError, match="rpm"):
        o.value_at_rpm(0.0)
    with pytest.raises(TypeError, match="rpm"):
        o.value_at_rpm("750")  # type: ignore[arg-type]


def test_to_pandas_is_the_core_table(hem):
    o = hem.order_response(RPM[:3])
    df = o.to_pandas()
    assert list(df.columns) == ["rpm", "frequency_hz", "response", "magnitude", "phase_deg", "unit"]
    assert df.attrs["excitation"] == "crank_torque"
    names = list(df["response"].astype(str).unique())
    assert "accel:seat.driver" in names and "force:body.resultant.z" in names
    row = df[(df.rpm == 610.0) & (df.response == "accel:seat.driver")]
    z = o.response("accel:seat.driver")[1]
    assert row["magnitude"].item() == abs(z)
    assert row["phase_deg"].item() == pytest.approx(np.degrees(np.angle(z)), abs=1e-12)
    assert row["unit"].item() == o.response_unit("accel:seat.driver") == "m/s^2"
    force = df[(df.rpm == 610.0) & (df.response == "force:body.resultant.z")]
    assert force["unit"].item() == "N"


def read_csv(path):
    with open(path, newline="", encoding="utf-8") as f:
        header, *rows = list(csv.reader(f))
    return header, rows


def test_python_equals_cli(hem, shake_cli, tmp_path):
    out = tmp_path / "o"
    subprocess.run(
        [str(shake_cli), "idle", "example:sedan-hem", "--rpm", "600:3000:10", "--order", "2",
         "--torque", "60", "--out", str(out)],
        check=True, capture_output=True, text=True,
    )
    header, rows = read_csv(out / "order.csv")
    df = hem.order_response(RPM, order=2, amplitude=60.0).to_pandas()
    assert header == list(df.columns)
    assert len(rows) == len(df)
    np.testing.assert_array_equal(df["rpm"], [float(r[0]) for r in rows])
    np.testing.assert_array_equal(df["frequency_hz"], [float(r[1]) for r in rows])
    assert list(df["response"].astype(str)) == [r[2] for r in rows]
    np.testing.assert_array_equal(df["magnitude"], [float(r[3]) for r in rows])
    np.testing.assert_array_equal(df["phase_deg"], [float(r[4]) for r in rows])
    assert list(df["unit"].astype(str)) == [r[5] for r in rows]
    # the idle values
    p = subprocess.run(
        [str(shake_cli), "idle", "example:sedan-hem", "--idle-rpm", "800", "--json"],
        check=True, capture_output=True, text=True,
    )
    j = json.loads(p.stdout)
    o = hem.order_response(RPM).value_at_rpm(800.0)
    assert j["idle"]["seat_track_acceleration_m_s2"]["driver"]["magnitude"] == abs(o.response("accel:seat.driver")[0])
    assert j["idle"]["resultant_force_n"]["magnitude"] == o.resultant_force_magnitude[0]


@pytest.mark.parametrize(
    "kwargs, error, match",
    [
        ({"rpm": [0.0, 1000.0]}, ValueError, "rpm"),
        ({"rpm": [-600.0]}, ValueError, "rpm"),
        ({"rpm": [np.nan]}, ValueError, "rpm"),
        ({"rpm": []}, ValueError, "rpm"),
        ({"rpm": [[600.0]]}, ValueError, "1-D"),
        ({"rpm": ["600"]}, TypeError, "real numbers"),
        ({"order": 0.0}, ValueError, "order"),
        ({"order": -2.0}, ValueError, "order"),
        ({"order": float("nan")}, ValueError, "order"),
        ({"order": "2"}, TypeError, "order"),
        ({"amplitude": float("nan")}, ValueError, "amplitude"),
        ({"amplitude": True}, TypeError, "amplitude"),
        ({"amplitude": "60"}, TypeError, "amplitude"),
        ({"amplitude": ([700.0, 2000.0], [60.0, 60.0])}, ValueError, "rpm"),
        ({"amplitude": ([600.0, 3000.0], [60.0])}, ValueError, "length"),
        ({"amplitude": np.zeros((3, 3))}, ValueError, "two columns"),
        ({"excitation": "nope"}, ValueError, "nope"),
        ({"excitation": 3}, TypeError, "excitation"),
    ],
)
def test_bad_input(hem, kwargs, error, match):
    args = {"rpm": RPM, **kwargs}
    with pytest.raises(error, match=match):
        hem.order_response(**args)


def test_several_excitations_need_a_name(excited):
    with pytest.raises(ValueError, match="unbalance"):
        excited.order_response(RPM)


def test_model_file_errors_name_the_field(excited_text):
    for old, new, path in [
        ("torque: crank", "torque: [0.0, 0.0, 0.0]", "excitations[0].torque"),
        ("torque: crank\n", "torque: crank\n    at: [0.0, 0.0, 0.0]\n", "excitations[0].at"),
        ("force: [0.0, 0.0, 1.0]", "force: [.nan, 0.0, 1.0]", "excitations[1].force"),
    ]:
        with pytest.raises(shake.ModelError) as info:
            shake.Model.from_yaml_str(excited_text.replace(old, new, 1))
        assert info.value.path.startswith(path), (path, str(info.value))


def test_several_excitations_sum_with_their_phases():
    """``excitations={name: (amplitude, phase_deg)}`` sums each excitation's
    response with its complex weight ``a e^(j phi)``."""
    text = shake.Model.example("sedan-hem").to_yaml() + (
        "excitations:\n"
        "  - {name: crank, torque: crank}\n"
        "  - {name: shaking, force: [0, 0, 1], at: [0.1, 0.0, 0.6]}\n"
    )
    m = shake.Model.from_yaml_str(text)
    rpm = RPM[::20]
    both = m.order_response(rpm, excitations={"crank": (60.0, 0.0), "shaking": (250.0, 90.0)})
    assert both.loads == [("crank", "N m", 0.0), ("shaking", "N", 90.0)]
    crank = m.order_response(rpm, amplitude=1.0, excitation="crank")
    shaking = m.order_response(rpm, amplitude=1.0, excitation="shaking")
    for name in ["accel:seat.driver", "force:mount.right.w", "moment:body.resultant.y"]:
        want = 60.0 * crank.response(name) + 250.0j * shaking.response(name)
        np.testing.assert_allclose(both.response(name), want, rtol=1e-10, atol=1e-12 * np.abs(want).max())
    # a bare amplitude is phase 0; a table works per excitation
    table = (np.array([500.0, 3500.0]), np.array([100.0, 400.0]))
    one = m.order_response(rpm, excitations={"crank": 60.0, "shaking": (table, 0.0)})
    assert one.loads[1] == ("shaking", "N", 0.0)
    with pytest.raises(TypeError, match="not both"):
        m.order_response(rpm, excitation="crank", excitations={"crank": 60.0})
    with pytest.raises(TypeError, match="mapping"):
        m.order_response(rpm, excitations=[("crank", 60.0)])
    with pytest.raises(ValueError, match="unknown excitation `nope`"):
        m.order_response(rpm, excitations={"crank": 60.0, "nope": 1.0})
    with pytest.raises(ValueError, match="phase of `shaking` must be finite"):
        m.order_response(rpm, excitations={"crank": 60.0, "shaking": (1.0, float("nan"))})


def _inline_four_weights(rpm):
    """The second-order phasors of ``sedan-hem-i4``'s engine on the
    powertrain, from a DFT of the exact slider-crank kinematics sampled in
    time (independent of the core's series): the vertical force (N) and
    the moment about the crank axis +Y (N m), the reaction to the inertia
    and gas torque on the crank."""
    m, r, l = 0.45, 0.0815 / 2, 0.1365
    theta = 2 * np.pi * np.arange(512) / 512
    force = np.zeros_like(theta)
    torque = np.zeros_like(theta)
    for pin in np.radians([0.0, 180.0, 180.0, 0.0]):
        psi = theta + pin
        d = l * l - (r * np.sin(psi)) ** 2
        g = r * r * np.sin(psi) * np.cos(psi)
        dx = -r * np.sin(psi) - g / np.sqrt(d)
        ddx = -r * np.cos(psi) - r * r * np.cos(2 * psi) / np.sqrt(d) - g * g / d**1.5
        force += -m * ddx
        torque += -m * ddx * dx
    phasor = lambda q: 2 / len(theta) * np.sum(q * np.exp(-2j * theta))  # noqa: E731
    w = 2 * np.pi * np.asarray(rpm) / 60
    gas = np.interp(rpm, [600, 1500, 3000, 6000], [50, 55, 62, 70]) * np.exp(-1j * np.radians(60))
    return phasor(force) * w**2, -(phasor(torque) * w**2 + gas)


def test_an_engine_order_response_is_its_crank_trains_load():
    """An engine given by its crank train (``sedan-hem-i4``) is the default
    load with a factor of 1; its order response is the sum of its inputs'
    unit responses weighted by the engine's own second-order force and
    moment, here from the exact kinematics."""
    m = shake.Model.example("sedan-hem-i4")
    assert m.engine_names == ["i4"]
    assert m.load_names == ["i4"]
    assert m.excitation_names == ["i4.fx", "i4.fy", "i4.fz", "i4.mx", "i4.my", "i4.mz"]
    rpm = np.array([700.0, 1300.0, 2900.0])
    engine = m.order_response(rpm, 2.0)
    assert engine.loads == [("i4", "1", 0.0)]
    fz, my = _inline_four_weights(rpm)
    unit_fz = m.order_response(rpm, 2.0, amplitude=1.0, excitation="i4.fz")
    unit_my = m.order_response(rpm, 2.0, amplitude=1.0, excitation="i4.my")
    for name in ["accel:seat.driver", "force:mount.right.w", "force:body.resultant.z"]:
        want = fz * unit_fz.response(name) + my * unit_my.response(name)
        np.testing.assert_allclose(engine.response(name), want, rtol=1e-9)
    # A factor and a phase scale it; a table that does not reach the rpm is a ValueError.
    twice = m.order_response(rpm, 2.0, excitations={"i4": (2.0, 90.0)})
    np.testing.assert_allclose(
        twice.response("accel:seat.driver"), 2j * engine.response("accel:seat.driver"), rtol=1e-12
    )
    with pytest.raises(ValueError, match="600-6000 rpm"):
        m.order_response([500.0], 2.0)
