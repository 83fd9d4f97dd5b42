"""A body given by its FRFs, coupled to the powertrain on its mounts:
against an independent Lagrange-multiplier FBS written here in numpy (the
textbook form pyFBS's examples use, ``Y_c = Y - Y B^T (B Y B^T)^-1 B Y``,
over the uncoupled admittances), with the body's FRFs generated here from a
modal model with flexible modes and written as a UFF 58 file by pyuff (an
independent writer; its binary 58b output is not used: pyuff 2.5.8 cannot
read back the binary files it writes, whose byte counts are half the data.
The Rust tests read binary files written by the format's rules).

The powertrain side is built here from the model file's numbers: the
powertrain's mass and inertia, rubber mounts with their axes along the VCS,
rates and viscous damping, a torque about the crank axis (+Y).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, Dict, List

import numpy as np
import pytest
import yaml

import shake

pyuff = pytest.importorskip("pyuff")

#: Interface nodes of the four mounts, and the receiver's node.
NODES = {"right": 101, "left": 102, "front": 103, "rear": 104}
SEAT = 201
RPM = np.arange(600.0, 2401.0, 30.0)  # order 2: 20 to 80 Hz in 1 Hz steps
FREQ = np.arange(10.0, 100.5, 0.5)
TORQUE_N_M = 60.0


def _model_file() -> Dict[str, Any]:
    """sedan-hem with rubber mounts only (the hydraulic one made rubber),
    every mount's axes the VCS, no products of inertia, no excitations."""
    doc = yaml.safe_load(shake.Model.example("sedan-hem").to_yaml())
    for m in doc["mounts"]:
        m.pop("hydraulic", None)
        m.pop("axes", None)
    inertia = doc["powertrain"]["inertia"]
    for k in ("ixy", "iyz", "izx"):
        inertia[k] = 0.0
    doc.pop("excitations", None)
    return doc


def _body_frfs(points: List[int]) -> np.ndarray:
    """``(n_f, n, n)`` receptance (m/N) of a body with 6 suspension modes
    (1 to 2.5 Hz) and 8 flexible ones (22 to 70 Hz), mass-normalised random
    shapes at ``points`` x (x, y, z) and the seat's z (last row)."""
    rng = np.random.default_rng(7)
    n = 3 * len(points) + 1
    omega = 2 * np.pi * np.concatenate([np.linspace(1.0, 2.5, 6), np.linspace(22.0, 70.0, 8)])
    zeta = np.full(omega.size, 0.03)
    shapes = rng.normal(size=(n, omega.size)) / np.sqrt(400.0)
    w = 2 * np.pi * FREQ
    den = omega[None, :] ** 2 - w[:, None] ** 2 + 2j * zeta[None, :] * omega[None, :] * w[:, None]
    return np.einsum("ik,fk,jk->fij", shapes, 1.0 / den, shapes)


def _write_uff(path: Path, y: np.ndarray, binary: bool) -> None:
    """Every FRF of ``y`` as a dataset 58 record (receptance: displacement
    over force), written by pyuff."""
    ends = [(node, d) for node in NODES.values() for d in (1, 2, 3)] + [(SEAT, 3)]
    uff = pyuff.UFF(str(path))
    sets = []
    for a, (rn, rd) in enumerate(ends):
        for b, (fn, fd) in enumerate(ends[:-1]):
            sets.append(
                pyuff.prepare_58(
                    binary=1 if binary else 0,
                    func_type=4,
                    rsp_node=rn,
                    rsp_dir=rd,
                    ref_node=fn,
                    ref_dir=fd,
                    rsp_ent_name="seat" if rn == SEAT else f"P{rn}",
                    ref_ent_name=f"P{fn}",
                    ordinate_spec_data_type=8,
                    orddenom_spec_data_type=13,
                    abscissa_spec_data_type=18,
                    ordinate_axis_units_lab="m",
                    orddenom_axis_units_lab="N",
                    abscissa_axis_units_lab="Hz",
                    data=y[:, a, b],
                    x=FREQ,
                    abscissa_spacing=1,
                    abscissa_min=float(FREQ[0]),
                    abscissa_inc=float(FREQ[1] - FREQ[0]),
                    id1=f"{rn}:{rd} / {fn}:{fd}",
                )
            )
    uff.write_sets(sets, mode="overwrite")


def _lm_fbs(doc: Dict[str, Any], y_body: np.ndarray) -> np.ndarray:
    """The seat's acceleration (m/s^2) under the crank torque at each order
    frequency: LM-FBS of substructure A (powertrain with its mounts, the
    mounts' body ends free) and B (the body's FRFs), interpolated onto the
    order frequencies linearly, as shake does (here they fall on the grid)."""
    p = doc["powertrain"]
    cog = np.array(p["cog"])
    inertia = p["inertia"]
    m_p = np.diag([p["mass"]] * 3 + [inertia["ixx"], inertia["iyy"], inertia["izz"]])
    freq = 2.0 * RPM / 60.0
    out = np.empty(freq.size, complex)
    for i, f in enumerate(freq):
        w = 2 * np.pi * f
        k = int(np.flatnonzero(np.isclose(FREQ, f))[0])
        n_a = 6 + 12
        z_a = np.zeros((n_a, n_a), complex)
        z_a[:6, :6] = -(w**2) * m_p
        for c, mount in enumerate(doc["mounts"]):
            r = np.array(mount["position"]) - cog
            skew = np.array([[0, -r[2], r[1]], [r[2], 0, -r[0]], [-r[1], r[0], 0]])
            t = np.hstack([np.eye(3), -skew])  # point motion = x + theta x r
            kc = np.diag(np.array(mount["stiffness"]) + 1j * w * np.array(mount["damping"]))
            e = slice(6 + 3 * c, 9 + 3 * c)
            z_a[:6, :6] += t.T @ kc @ t
            z_a[:6, e] -= t.T @ kc
            z_a[e, :6] -= kc @ t
            z_a[e, e] += kc
        y_a = np.linalg.inv(z_a)
        y_b = y_body[k]  # 12 interface rows/columns, then the seat (row only)
        n_b = 13
        y = np.zeros((n_a + n_b, n_a + n_b), complex)
        y[:n_a, :n_a] = y_a
        y[n_a:, n_a : n_a + 12] = y_b[:, :12]
        # the seat is a response only: its column (a force at the seat) is
        # never excited, so its admittance column stays zero
        bmat = np.zeros((12, n_a + n_b))
        bmat[:, 6:18] = np.eye(12)
        bmat[:, n_a : n_a + 12] = -np.eye(12)
        y_c = y - y @ bmat.T @ np.linalg.solve(bmat @ y @ bmat.T, bmat @ y)
        # crank torque about +Y on the powertrain: input rotation DOF ry (4)
        out[i] = -(w**2) * y_c[n_a + 12, 4] * TORQUE_N_M
    return out


def test_coupled_paths_agree_with_an_independent_lm_fbs(tmp_path: Path) -> None:
    doc = _model_file()
    y_body = _body_frfs(list(NODES.values()))
    # reciprocal by construction; the file gives both ways
    _write_uff(tmp_path / "body.uff", y_body, binary=False)
    doc["body"].update(
        frf="body.uff",
        interface={name: node for name, node in NODES.items()},
        receivers={"seat": SEAT},
    )
    (tmp_path / "car.yaml").write_text(yaml.safe_dump(doc), encoding="utf-8")
    model = shake.Model.from_yaml(tmp_path / "car.yaml")
    order = model.order_response(RPM, 2.0, TORQUE_N_M)
    paths = order.paths("seat")
    assert isinstance(paths, shake.TransferPaths)
    assert paths.contribution.shape == (RPM.size, 12)
    assert paths.paths[:3] == [("right", "x"), ("right", "y"), ("right", "z")]
    expected = _lm_fbs(doc, y_body)
    err = np.max(np.abs(paths.total - expected)) / np.max(np.abs(expected))
    assert err < 1e-9, err
    # the paths sum to the total; the shares to 100 %
    np.testing.assert_allclose(paths.contribution.sum(axis=1), paths.total, rtol=1e-12, atol=0)
    np.testing.assert_allclose(paths.share_percent().sum(axis=1), 100.0, rtol=1e-9)
    # the order response itself goes through the coupling: the receiver is
    # a seat track of it
    coupled = order.response("accel:seat.seat")
    np.testing.assert_allclose(coupled, paths.total, rtol=1e-12, atol=0)
    # a flexible body changes the response from the rigid one
    rigid = shake.Model.from_dict(_model_file()).order_response(RPM, 2.0, TORQUE_N_M)
    rigid_seat = rigid.response("accel:seat.driver")
    assert np.max(np.abs(np.abs(rigid_seat) - np.abs(paths.total)) / np.abs(rigid_seat)) > 0.1
    df = paths.to_pandas()
    assert len(df) == RPM.size * 13
    assert list(df.columns) == [
        "rpm",
        "frequency_hz",
        "receiver",
        "path",
        "direction",
        "real",
        "imag",
        "magnitude",
        "phase_deg",
        "share_percent",
        "unit",
    ]
    total = df[df["path"] == "total"]["magnitude"].to_numpy()
    np.testing.assert_allclose(total, np.abs(paths.total), rtol=1e-15)
    ranked = paths.ranked(at=750.0)
    i = int(np.flatnonzero(RPM == 750.0)[0])
    sizes = [abs(paths.contribution[i, paths.paths.index(p)]) for p in ranked]
    assert sizes == sorted(sizes, reverse=True)


def test_paths_of_a_model_without_frfs_or_an_unknown_receiver_are_value_errors(tmp_path: Path) -> None:
    order = shake.Model.example("sedan-hem").order_response(RPM, 2.0, TORQUE_N_M)
    with pytest.raises(ValueError, match="not given by FRFs"):
        order.paths("driver")
    doc = _model_file()
    _write_uff(tmp_path / "body.uff", _body_frfs(list(NODES.values())), False)
    doc["body"].update(frf="body.uff", interface=dict(NODES), receivers={"seat": SEAT})
    (tmp_path / "car.yaml").write_text(yaml.safe_dump(doc), encoding="utf-8")
    order = shake.Model.from_yaml(tmp_path / "car.yaml").order_response(RPM, 2.0, TORQUE_N_M)
    with pytest.raises(ValueError, match="unknown receiver `driver`"):
        order.paths("driver")
    # beyond the FRFs' 100 Hz: the order response (coupled) is refused
    with pytest.raises(ValueError, match="outside the FRFs of .*body.uff"):
        shake.Model.from_yaml(tmp_path / "car.yaml").order_response(np.array([3100.0]), 2.0)


def test_frequency_response_paths_of_the_road_and_an_excitation_sum_to_the_total(tmp_path: Path, shake_cli: Path) -> None:
    """The example's rigid body as FRFs (shake-cli export --body-frf), with
    the road: each input's paths and the road's direct path sum to the
    coupled response, which is the assembled model's."""
    import subprocess

    subprocess.run(
        [str(shake_cli), "export", "example:sedan-hem", "--body-frf", "body.csv", "--freq", "2:40:0.5", "-q"],
        cwd=tmp_path,
        check=True,
    )
    # a microphone: the seat's FRFs times 2e4 Pa/m (Pa/N, Pa/m; direction s)
    table = (tmp_path / "body.csv").read_text(encoding="utf-8").splitlines()
    mic = []
    for line in table[1:]:
        c = line.split(",")
        if c[1] == "3001":
            unit = {"m/N": "Pa/N", "m/m": "Pa/m"}[c[7]]
            mic.append(f"{c[0]},9001,s,{c[3]},{c[4]},{float(c[5]) * 2e4!r},{float(c[6]) * 2e4!r},{unit}")
    (tmp_path / "body.csv").write_text("\n".join(table + mic) + "\n", encoding="utf-8")
    doc = yaml.safe_load(shake.Model.example("sedan-hem").to_yaml())
    mounts = [m["name"] for m in doc["mounts"]]
    doc["body"].update(
        frf="body.csv",
        interface={name: 4001 + k for k, name in enumerate(mounts)},
        receivers={"driver": 3001},
        microphones={"ear": 9001},
        road={w["name"]: "road" for w in doc["wheels"]},
    )
    doc["excitations"] = [{"name": "engine_torque", "torque": "crank"}]
    (tmp_path / "car.yaml").write_text(yaml.safe_dump(doc), encoding="utf-8")
    model = shake.Model.from_yaml(tmp_path / "car.yaml")
    for key in ("frf", "interface", "receivers", "microphones", "road"):
        del doc["body"][key]
    full = shake.Model.from_dict(doc).frequency_response(np.arange(2.0, 40.5, 0.5))
    f = np.arange(2.0, 40.5, 0.5)
    r = model.frequency_response(f)
    # the sweep itself is coupled: the powertrain's DOFs, the receiver
    assert r.dof_names == full.dof_names[:6] and r.seat_track_names == ["driver"]
    np.testing.assert_allclose(r.seat_track_acceleration, full.seat_track_acceleration, rtol=1e-9, atol=0)
    for j, (name, unit) in enumerate([("LF", "(m/s^2)/m"), ("engine_torque", "(m/s^2)/(N m)")]):
        p = r.paths("driver", name)
        assert p.rpm is None and p.input == name and p.unit == unit
        k = full.input_names.index(name)
        assembled = full.seat_track_acceleration[:, 0, k]
        err = np.max(np.abs(p.total - assembled)) / np.max(np.abs(assembled))
        assert err < 1e-9, (name, err)
        np.testing.assert_allclose(p.contribution.sum(axis=1) + p.direct, p.total, rtol=1e-12, atol=0)
        assert bool(np.any(p.direct != 0)) == (j == 0)
        df = p.to_pandas()
        assert "rpm" not in df.columns and set(df["input"]) == {name}
        assert len(df) == f.size * (len(p.paths) + 2)
        shares = df.groupby("frequency_hz", observed=True)["share_percent"].sum() - 100.0
        # the total's own 100 % row and the parts' 100 %
        np.testing.assert_allclose(shares.to_numpy(), 100.0, rtol=1e-9)
    with pytest.raises(ValueError, match="unknown input `nosuch`"):
        r.paths("driver", "nosuch")
    # the microphone: 2e4 Pa per metre of the seat's displacement, its
    # paths in Pa per unit input
    w2 = (2 * np.pi * f) ** 2
    seat = full.seat_track_acceleration[:, 0, :] / -w2[:, None]
    np.testing.assert_allclose(r.response("pressure:mic.ear"), 2e4 * seat, rtol=1e-9, atol=0)
    p = r.paths("ear", "LF")
    assert p.unit == "Pa/m"
    np.testing.assert_allclose(p.contribution.sum(axis=1) + p.direct, p.total, rtol=1e-12, atol=0)
