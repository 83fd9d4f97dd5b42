"""Hydraulic-mount identification from Python: the fit recovers the sedan's
hydraulic mount from the model's own dynamic stiffness (groups to 1e-6 at
the default chamber ratio, which is the sedan's), gives exactly what the CLI
gives for the same data (Python = CLI = the Rust core), refuses data that
cannot support the model with ValueError and the reason, and its result has
its documented shapes, units and table."""

from __future__ import annotations

import json
import re
import subprocess
import warnings

import numpy as np
import pytest

import shake

F = np.linspace(0.5, 40.0, 120)


@pytest.fixture(scope="module")
def measured(hem):
    return hem.hydraulic_mount_stiffness("right", F)


def test_recovers_the_sedan_mount(hem, measured):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        fit = shake.fit_hydraulic_mount(F, measured)
    d = hem.to_dict()["mounts"][0]
    h = d["hydraulic"]
    a2 = (h["track_area"] / h["piston_area"]) ** 2
    truth = {
        "k_w": d["stiffness"][2],
        "c_w": d["damping"][2],
        "k1": h["piston_area"] ** 2 / h["upper_compliance"],
        "k2": h["piston_area"] ** 2 / h["lower_compliance"],
        "m_i/a^2": h["track_mass"] / a2,
        "b_i/a^2": h["track_damping"] / a2,
    }
    assert list(fit.groups) == list(truth)
    for name, value in truth.items():
        assert fit.groups[name] == pytest.approx(value, rel=1e-6), name
    for name in ("track_mass", "track_damping", "upper_compliance", "lower_compliance"):
        assert fit.hydraulic[name] == pytest.approx(h[name], rel=1e-6), name
    assert fit.rms_storage_percent < 1e-6 and fit.rms_loss_angle_deg < 1e-6
    assert fit.warnings == []
    k = fit.dynamic_stiffness(F)
    assert k.shape == F.shape and k.dtype == np.complex128
    np.testing.assert_allclose(k, measured, rtol=1e-9)
    assert fit.units["m_i/a^2"] == "kg" and fit.units["fluid_frequency_hz"] == "Hz"
    df = fit.to_pandas()
    assert list(df.columns) == [
        "frequency_hz", "storage_n_per_m", "loss_angle_deg",
        "fit_storage_n_per_m", "fit_loss_angle_deg",
    ]
    assert len(df) == len(F)
    np.testing.assert_allclose(df["storage_n_per_m"], measured.real)
    y = fit.to_yaml("bench test")
    assert "identified by shake fit-mount from bench test" in y
    assert "stiffness: [K_U, K_V, " in y


def test_python_equals_cli(measured, shake_cli, tmp_path):
    path = tmp_path / "hem.csv"
    rows = "".join(
        f"{float(f)!r},{float(k.real)!r},{float(k.imag)!r}\n" for f, k in zip(F, measured)
    )
    path.write_text("frequency_hz,real,imag\n" + rows)
    out = subprocess.run(
        [str(shake_cli), "fit-mount", str(path), "--json", "--piston-area", "4e-3"],
        capture_output=True, text=True, check=True,
    ).stdout
    doc = json.loads(out)
    fit = shake.fit_hydraulic_mount(F, measured, piston_area=4e-3)
    for name, value in fit.groups.items():
        assert doc["groups"][name]["value"] == value, name
        assert doc["groups"][name]["uncertainty"] == fit.uncertainty[name], name
    for name, value in fit.identified.items():
        assert doc["identified"][name]["value"] == value, name
    assert doc["hydraulic"] == fit.hydraulic
    assert doc["yaml"] == fit.to_yaml(str(path))


def test_unsupported_data_are_refused(measured):
    below = F < 6.0
    with pytest.raises(ValueError, match="no loss-angle peak inside the data's range"):
        shake.fit_hydraulic_mount(F[below], measured[below])
    with pytest.raises(ValueError, match="has 5 points"):
        shake.fit_hydraulic_mount(F[:5], measured[:5])
    with pytest.raises(ValueError, match=r"stiffness\[3\]: storage stiffness"):
        bad = measured.copy()
        bad[3] = -1.0
        shake.fit_hydraulic_mount(F, bad)
    with pytest.raises(ValueError, match="stiffness: has 119 values for 120 frequencies"):
        shake.fit_hydraulic_mount(F, measured[1:])
    with pytest.raises(ValueError, match="chamber_ratio: must be finite and > 0"):
        shake.fit_hydraulic_mount(F, measured, chamber_ratio=0.0)
    with pytest.raises(TypeError, match="piston_area"):
        shake.fit_hydraulic_mount(F, measured, piston_area="big")  # type: ignore[arg-type]


def test_an_undetermined_value_warns(hem):
    # Without rubber damping c_w cannot be told from a small value.
    m = shake.Model.from_dict(
        {**hem.to_dict(), "mounts": [
            {**hem.to_dict()["mounts"][0], "damping": [80.0, 80.0, 0.0]},
            *hem.to_dict()["mounts"][1:],
        ]}
    )
    k = m.hydraulic_mount_stiffness("right", F)
    rng = np.random.default_rng(5)
    noisy = k.real * (1 + 0.01 * rng.standard_normal(F.size))
    phi = np.angle(k) * (1 + 0.01 * rng.standard_normal(F.size))
    data = noisy * (1 + 1j * np.tan(phi))
    with pytest.warns(UserWarning, match="c_w is not determined by the data"):
        fit = shake.fit_hydraulic_mount(F, data)
    assert any(w.startswith("c_w is not determined") for w in fit.warnings)


def test_mount_fit_is_immutable(measured):
    fit = shake.fit_hydraulic_mount(F, measured)
    with pytest.raises(AttributeError):
        fit.chamber_ratio = 1.0  # type: ignore[misc]
    with pytest.raises(TypeError):
        shake.MountFit()
    assert "MountFit(120 points" in repr(fit)


def test_the_docs_python_example_runs(capsys):
    from conftest import REPO_ROOT

    text = (REPO_ROOT / "docs" / "fit-mount.md").read_text(encoding="utf-8")
    blocks = re.findall(r"```python\n(.*?)```", text, flags=re.S)
    assert len(blocks) == 1
    exec(compile(blocks[0], "docs/fit-mount.md", "exec"), {})
    assert "identified by shake fit-mount from bench test" in capsys.readouterr().out


def test_a_loss_factor_rubber_is_fitted_by_its_own_form(hem, shake_cli, tmp_path):
    """The sedan mount with a constant loss factor 0.12 on its rubber (the
    model file's `loss_factor`, solved by the core's mount element):
    rubber="loss_factor" recovers every group (eta_w among them) to 1e-6 from
    the noiseless K*; the viscous form warns that its residuals are
    structured; the CLI's --rubber loss-factor gives the same numbers."""
    d = hem.to_dict()
    m = d["mounts"][0]
    assert m["name"] == "right" and "hydraulic" in m
    m["damping"][2] = 0.0
    m["loss_factor"] = [0.0, 0.0, 0.12]
    model = shake.Model.from_dict(d)
    k = model.hydraulic_mount_stiffness("right", F)
    h = m["hydraulic"]
    rho = h["upper_compliance"] / h["lower_compliance"]
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        fit = shake.fit_hydraulic_mount(F, k, rubber="loss_factor", chamber_ratio=rho,
                                        piston_area=h["piston_area"], track_area=h["track_area"])
    assert fit.rubber == "loss_factor" and fit.warnings == []
    assert list(fit.groups) == ["k_w", "eta_w", "k1", "k2", "m_i/a^2", "b_i/a^2"]
    assert fit.groups["eta_w"] == pytest.approx(0.12, rel=1e-6)
    assert fit.groups["k_w"] == pytest.approx(m["stiffness"][2], rel=1e-6)
    assert fit.identified["rubber_loss_stiffness"] == pytest.approx(0.12 * m["stiffness"][2], rel=1e-6)
    for name in ("track_mass", "track_damping", "upper_compliance", "lower_compliance"):
        assert fit.hydraulic[name] == pytest.approx(h[name], rel=1e-6), name
    np.testing.assert_allclose(fit.dynamic_stiffness(F), k, rtol=1e-9)
    assert "loss_factor: [0.0, 0.0, " in fit.to_yaml()

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        viscous = shake.fit_hydraulic_mount(F, k)
    assert any("residuals are structured" in str(w.message) for w in caught), caught
    assert viscous.rubber == "viscous" and viscous.residual_runs_z[0] < -3
    assert 0.0 < viscous.residual_correlation < 1.0

    path = tmp_path / "lf.csv"
    rows = "".join(f"{float(f)!r},{float(v.real)!r},{float(v.imag)!r}\n" for f, v in zip(F, k))
    path.write_text("frequency_hz,real,imag\n" + rows)
    out = subprocess.run([str(shake_cli), "fit-mount", str(path), "--json", "--rubber", "loss-factor"],
                         capture_output=True, text=True, check=True).stdout
    doc = json.loads(out)
    same = shake.fit_hydraulic_mount(F, k, rubber="loss_factor")
    for name, value in same.groups.items():
        assert doc["groups"][name]["value"] == value, name
    with pytest.raises(ValueError, match="rubber"):
        shake.fit_hydraulic_mount(F, k, rubber="hysteresis")


def test_a_mount_used_beyond_its_data_warns(hem):
    """`data_range_hz` (what fit-mount's snippet states): a sweep beyond it is
    a ModelWarning naming the mount and both ranges; one inside it is not."""
    d = hem.to_dict()
    d["mounts"][0]["data_range_hz"] = [5.0, 20.0]
    model = shake.Model.from_dict(d)
    with pytest.warns(shake.ModelWarning, match=r"1 to 30 Hz leaves 5 to 20 Hz, the data of mounts\[0\] \(right\)"):
        model.frequency_response(np.linspace(1.0, 30.0, 30))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        model.frequency_response(np.linspace(5.0, 20.0, 16))
    assert model.to_dict()["mounts"][0]["data_range_hz"] == [5.0, 20.0]
    d["mounts"][0]["data_range_hz"] = [20.0, 5.0]
    with pytest.raises(shake.ModelError, match=r"mounts\[0\]\.data_range_hz"):
        shake.Model.from_dict(d)
