"""A FrequencyResponse has the documented fixed axes, dtypes and units, and
its arrays satisfy the contract's equations: D(w) X = Ku + j w Cu,
A = -w^2 X, the seat-track and mount-force formulas of docs/theory.md. The
peaks match the reference numbers of tests/data/reference.json; parallel sweeps equal serial
ones bit for bit; the long table holds exactly the arrays' values."""

from __future__ import annotations

import numpy as np
import pytest

import shake
from conftest import FREQUENCY_TOL_HZ, MAGNITUDE_TOL, REFERENCE, reference_seat_peaks

# Driver's seat-track peaks in 4..25 Hz, (m/s^2)/m, of the reference file.
REFERENCE_PEAKS = reference_seat_peaks()
BAND = tuple(REFERENCE["band_hz"])
SEAT = "accel:seat." + REFERENCE["seat_track"]


def test_shapes_and_dtypes(hem, rubber, grid):
    for m in (hem, rubber):
        r = m.frequency_response(grid)
        nf, nd, ni = len(grid), len(m.dof_names), len(m.input_names)
        ns, nm, nh = len(m.seat_track_names), len(m.mount_names), len(m.hydraulic_mount_names)
        assert r.frequency_hz.shape == (nf,) and r.frequency_hz.dtype == np.float64
        for name, shape in [
            ("displacement", (nf, nd, ni)),
            ("acceleration", (nf, nd, ni)),
            ("seat_track_acceleration", (nf, ns, ni)),
            ("mount_force", (nf, nm, 3, ni)),
            ("hydraulic_stiffness", (nf, nh)),
        ]:
            a = getattr(r, name)
            assert isinstance(a, np.ndarray), name
            assert a.shape == shape and a.dtype == np.complex128, name
        assert len(r) == nf
        assert r.dof_names == m.dof_names and r.input_names == m.input_names
        assert r.seat_track_names == m.seat_track_names and r.mount_names == m.mount_names
        assert r.hydraulic_mount_names == m.hydraulic_mount_names


def test_axes_never_squeezed(hem):
    r = hem.frequency_response([10.0])
    assert r.displacement.shape == (1, 14, 4)
    assert r.seat_track_acceleration.shape == (1, 1, 4)
    assert r.mount_force.shape == (1, 4, 3, 4)
    assert r.hydraulic_stiffness.shape == (1, 1)
    assert r.response("accel:seat.driver").shape == (1, 4)


def test_arrays_are_read_only_views(hem_response):
    r = hem_response
    for name in ("frequency_hz", "displacement", "acceleration", "seat_track_acceleration",
                 "mount_force", "hydraulic_stiffness"):
        a = getattr(r, name)
        assert not a.flags.writeable, name
        with pytest.raises(ValueError):
            a[(0,) * a.ndim] = 1.0
        with pytest.raises(ValueError):
            a.flags.writeable = True
        b = a.copy()
        b[(0,) * b.ndim] = 1.0  # copies are writable
    view = r.response("disp:body.z")
    assert not view.flags.writeable
    # views share the result's memory: no copy per access
    assert np.shares_memory(r.displacement, r.displacement)
    assert np.shares_memory(r.response("disp:body.z"), r.displacement)


def test_arrays_outlive_the_result(hem, grid):
    r = hem.frequency_response(grid)
    d = r.displacement
    expected = d.copy()
    del r
    import gc

    gc.collect()
    np.testing.assert_array_equal(d, expected)


def test_frequencies_as_given(hem):
    f = [12.0, 3.0, 0.0, 7.5]  # any order, 0 Hz allowed
    r = hem.frequency_response(f)
    np.testing.assert_array_equal(r.frequency_hz, f)
    ints = hem.frequency_response(np.array([3, 12]))
    np.testing.assert_array_equal(ints.displacement, r.displacement[[1, 0]])
    f32 = hem.frequency_response(np.array([3.0, 12.0], dtype=np.float32))
    np.testing.assert_array_equal(f32.displacement, r.displacement[[1, 0]])
    strided = np.array([3.0, -1.0, 12.0])[::2]
    np.testing.assert_array_equal(hem.frequency_response(strided).displacement, r.displacement[[1, 0]])


def test_solves_the_equations(hem, rubber, grid):
    for m in (hem, rubber):
        r = m.frequency_response(grid)
        mats = m.matrices()
        w = 2 * np.pi * grid[:, None, None]
        D = mats["K"] - w**2 * mats["M"] + 1j * w * mats["C"]
        B = mats["Ku"] + 1j * w * mats["Cu"]
        X = r.displacement
        residual = np.abs(D @ X - B).max(axis=(1, 2))
        scale = np.abs(D).max(axis=(1, 2)) * np.abs(X).max(axis=(1, 2)) + np.abs(B).max(axis=(1, 2))
        assert np.all(residual <= 1e-12 * scale)
        np.testing.assert_allclose(r.acceleration, -(w**2) * X, rtol=1e-14, atol=0)


def test_seat_track_formula(hem_response, hem):
    r = hem_response
    d = hem.to_dict()
    xb, yb, _ = d["body"]["cog"]
    x, y = d["seat_tracks"][0]["position"]
    a = r.acceleration
    i = {n: k for k, n in enumerate(r.dof_names)}
    expected = a[:, i["body.z"]] + a[:, i["body.rx"]] * (y - yb) - a[:, i["body.ry"]] * (x - xb)
    np.testing.assert_allclose(r.seat_track_acceleration[:, 0], expected, rtol=1e-12,
                               atol=1e-12 * np.abs(expected).max())


def test_rubber_mount_force_formula(hem_response, hem):
    """Force of the rubber mount `left` (default axes u = X, w = Z) on the body:
    diag(k + j w c) (u_powertrain(p) - u_body(p))."""
    r = hem_response
    d = hem.to_dict()
    mount = next(mm for mm in d["mounts"] if mm["name"] == "left")
    p = np.array(mount["position"])
    rp = p - np.array(d["powertrain"]["cog"])
    rb = p - np.array(d["body"]["cog"])
    q = r.displacement  # (f, dof, in)
    t, th = q[:, 0:3], q[:, 3:6]
    u_p = t + np.cross(th, rp, axisa=1, axisb=0, axisc=1)
    zb, thx, thy = q[:, 6], q[:, 7], q[:, 8]
    u_b = np.stack([thy * rb[2], -thx * rb[2], zb + thx * rb[1] - thy * rb[0]], axis=1)
    w = 2 * np.pi * r.frequency_hz[:, None, None]
    k = np.array(mount["stiffness"])[None, :, None] + 1j * w * np.array(mount["damping"])[None, :, None]
    expected = k * (u_p - u_b)
    got = r.mount_force[:, r.mount_names.index("left")]
    np.testing.assert_allclose(got, expected, rtol=1e-10, atol=1e-10 * np.abs(expected).max())


def test_hydraulic_stiffness_matches_model(hem_response, hem, grid):
    np.testing.assert_allclose(
        hem_response.hydraulic_stiffness[:, 0], hem.hydraulic_mount_stiffness("right", grid), rtol=1e-14
    )


def test_response_names_and_units(hem_response):
    r = hem_response
    names = r.response_names
    nd, ns, nm = len(r.dof_names), len(r.seat_track_names), len(r.mount_names)
    # per mount: force x, y, z, u, v, w, deflection u, v, w, isolation u,
    # v, w; then the resultant force and moment
    assert len(names) == len(set(names)) == 2 * nd + ns + 12 * nm + 6
    assert names[:nd] == [f"disp:{d}" for d in r.dof_names]
    assert names[nd:2 * nd] == [f"accel:{d}" for d in r.dof_names]
    assert names[2 * nd] == "accel:seat.driver"
    first = 2 * nd + ns
    assert names[first:first + 12] == [
        f"{kind}:mount.right.{a}"
        for kind, axes in [("force", "xyzuvw"), ("deflection", "uvw"), ("isolation", "uvw")]
        for a in axes
    ]
    assert names[-6:] == [f"{q}:body.resultant.{a}" for q in ("force", "moment") for a in "xyz"]
    units = dict(zip(names, r.response_units))
    assert units["disp:body.z"] == "m/m"
    assert units["disp:body.rx"] == "rad/m"
    assert units["accel:body.z"] == "(m/s^2)/m"
    assert units["accel:powertrain.ry"] == "(rad/s^2)/m"
    assert units["accel:seat.driver"] == "(m/s^2)/m"
    assert units["force:mount.right.z"] == units["force:mount.right.w"] == "N/m"
    assert units["deflection:mount.right.w"] == "m/m"
    assert units["isolation:mount.right.w"] == "1"
    assert units["moment:body.resultant.y"] == "(N m)/m"
    for n in names:
        assert r.response_unit(n) == units[n]


def test_response_by_name(hem_response):
    r = hem_response
    i = {n: k for k, n in enumerate(r.dof_names)}
    np.testing.assert_array_equal(r.response("disp:body.z"), r.displacement[:, i["body.z"]])
    np.testing.assert_array_equal(r.response("accel:wheel.LF.z"), r.acceleration[:, i["wheel.LF.z"]])
    np.testing.assert_array_equal(r.response("accel:seat.driver"), r.seat_track_acceleration[:, 0])
    np.testing.assert_array_equal(r.response("force:mount.right.z"), r.mount_force[:, 0, 2])
    np.testing.assert_array_equal(r.response("force:mount.front.y"), r.mount_force[:, 2, 1])
    np.testing.assert_array_equal(r.response("disp:mount.right.fluid"), r.displacement[:, i["mount.right.fluid"]])
    for n in r.response_names:
        assert r.response(n).shape == (len(r), 4)
        assert not r.response(n).flags.writeable


def test_mount_responses_in_mount_axes(hem_response, hem):
    """In the mount's own axes: the force is R^T of the VCS force, the
    deflection R^T (u_powertrain(p) - u_body(p)), the isolation the ratio of
    the two sides' motions; the resultant is the sum of the mount forces and
    their moments about the body's centre of gravity."""
    r = hem_response
    d = hem.to_dict()
    body_cog = np.array(d["body"]["cog"])
    total_f = np.zeros((len(r), 3, 4), complex)
    total_m = np.zeros((len(r), 3, 4), complex)
    q = r.displacement
    t, th = q[:, 0:3], q[:, 3:6]
    zb, thx, thy = q[:, 6], q[:, 7], q[:, 8]
    for k, name in enumerate(r.mount_names):
        mount = next(mm for mm in d["mounts"] if mm["name"] == name)
        axes = mount.get("axes", {"u": [1, 0, 0], "w": [0, 0, 1]})
        u, w = np.array(axes["u"], float), np.array(axes["w"], float)
        u, w = u / np.linalg.norm(u), w / np.linalg.norm(w)
        rot = np.stack([u, np.cross(w, u), w], axis=1)  # columns u, v, w
        f_vcs = r.mount_force[:, k]
        f_local = np.stack([r.response(f"force:mount.{name}.{a}") for a in "uvw"], axis=1)
        np.testing.assert_allclose(f_local, np.einsum("ji,fjn->fin", rot, f_vcs), rtol=1e-10, atol=1e-10 * np.abs(f_vcs).max())
        p = np.array(mount["position"])
        rp, rb = p - np.array(d["powertrain"]["cog"]), p - body_cog
        u_p = t + np.cross(th, rp, axisa=1, axisb=0, axisc=1)
        u_b = np.stack([thy * rb[2], -thx * rb[2], zb + thx * rb[1] - thy * rb[0]], axis=1)
        local = lambda v: np.einsum("ji,fjn->fin", rot, v)  # noqa: E731
        deflection = np.stack([r.response(f"deflection:mount.{name}.{a}") for a in "uvw"], axis=1)
        np.testing.assert_allclose(deflection, local(u_p - u_b), rtol=1e-10, atol=1e-12)
        isolation = np.stack([r.response(f"isolation:mount.{name}.{a}") for a in "uvw"], axis=1)
        np.testing.assert_allclose(isolation, local(u_p) / local(u_b), rtol=1e-9)
        total_f += f_vcs
        total_m += np.cross(rb, f_vcs, axisb=1, axisc=1)
    for k, a in enumerate("xyz"):
        np.testing.assert_allclose(r.response(f"force:body.resultant.{a}"), total_f[:, k], rtol=1e-10, atol=1e-10 * np.abs(total_f).max())
        np.testing.assert_allclose(r.response(f"moment:body.resultant.{a}"), total_m[:, k], rtol=1e-10, atol=1e-10 * np.abs(total_m).max())
    with pytest.raises(ValueError, match="no rotational rates"):
        r.response("moment:mount.right.x")


def test_to_pandas(hem_response):
    import pandas as pd  # a test dependency: never skipped
    r = hem_response
    df = r.to_pandas()
    assert list(df.columns) == ["frequency_hz", "response", "input", "real", "imag", "magnitude", "phase_deg", "unit"]
    nr, ni, nf = len(r.response_names), len(r.input_names), len(r)
    assert len(df) == nf * nr * ni
    assert df["frequency_hz"].dtype == np.float64 and df["real"].dtype == np.float64
    # row order: frequency (outer), response, input (inner), as in the CLI's frf.csv
    assert list(df["response"].iloc[:ni]) == [r.response_names[0]] * ni
    assert list(df["input"].iloc[:ni]) == r.input_names
    assert (df["frequency_hz"].iloc[: nr * ni] == r.frequency_hz[0]).all()
    for name in ("accel:seat.driver", "disp:body.ry", "force:mount.right.x"):
        sub = df[df["response"] == name]
        z = r.response(name)
        for j, w in enumerate(r.input_names):
            s = sub[sub["input"] == w]
            np.testing.assert_array_equal(s["frequency_hz"], r.frequency_hz)
            np.testing.assert_array_equal(s["real"], z[:, j].real)
            np.testing.assert_array_equal(s["imag"], z[:, j].imag)
            np.testing.assert_allclose(s["magnitude"], np.abs(z[:, j]), rtol=1e-15)
            np.testing.assert_allclose(s["phase_deg"], np.degrees(np.arctan2(z[:, j].imag, z[:, j].real)),
                                       rtol=1e-13, atol=1e-12)
    assert isinstance(df["response"].dtype, pd.CategoricalDtype)


@pytest.mark.parametrize("key", sorted(REFERENCE_PEAKS))
def test_reference_peaks(key):
    model, wheel = key
    f_ref, mag_ref = REFERENCE_PEAKS[key]
    m = shake.Model.example(model)
    r = m.frequency_response(np.arange(BAND[0], BAND[1] + 1e-9, 0.05))
    p = r.peak(SEAT, wheel, band=BAND)
    assert isinstance(p, shake.Peak) and isinstance(p, tuple)
    assert p.frequency_hz == pytest.approx(f_ref, rel=0, abs=FREQUENCY_TOL_HZ)
    assert p.magnitude == pytest.approx(mag_ref, rel=0, abs=MAGNITUDE_TOL)
    assert p.at_band_edge is False


def test_peak_does_not_depend_on_grid(hem):
    coarse = hem.frequency_response(np.arange(4.0, 25.0 + 1e-9, 0.1)).peak("accel:seat.driver", "LF", (4, 25))
    fine = hem.frequency_response(np.arange(4.0, 25.0 + 1e-9, 0.01)).peak("accel:seat.driver", "LF", (4, 25))
    assert coarse.frequency_hz == pytest.approx(fine.frequency_hz, abs=1e-6)
    assert coarse.magnitude == pytest.approx(fine.magnitude, rel=1e-9)


def test_peak_arguments(hem_response):
    r = hem_response
    by_name = r.peak("accel:seat.driver", "RF", band=(4, 25))
    assert r.peak("accel:seat.driver", 1, band=(4.0, 25.0)) == by_name
    assert r.peak("accel:seat.driver", np.int64(1), band=[4, 25]) == by_name
    assert r.peak("accel:seat.driver", -3, band=(4, 25)) == by_name
    f, mag, edge = r.peak("accel:seat.driver", "RF", band=(np.float64(4), 25))
    assert (f, mag, edge) == tuple(by_name)
    whole = r.peak("accel:body.z", "LF")  # default band: the whole grid
    assert r.frequency_hz[0] <= whole.frequency_hz <= r.frequency_hz[-1]
    edge = r.peak("accel:seat.driver", "LF", band=(20, 25))  # falling response: max at 20 Hz
    assert edge.at_band_edge and edge.frequency_hz == pytest.approx(20.0, abs=1e-6)


def test_parallel_equals_serial(hem, rubber):
    f = np.linspace(0.0, 40.0, 3001)  # many blocks of 64 frequencies
    for m in (hem, rubber):
        a = m.frequency_response(f, parallel=True)
        b = m.frequency_response(f, parallel=False)
        for name in ("displacement", "acceleration", "seat_track_acceleration", "mount_force",
                     "hydraulic_stiffness"):
            np.testing.assert_array_equal(getattr(a, name), getattr(b, name), err_msg=name)


def test_repr(hem_response):
    assert repr(hem_response) == "<shake.FrequencyResponse 591 frequencies 0.5..30 Hz, 14 DOF, 4 inputs>"
    with pytest.raises(AttributeError):
        hem_response.displacement = None
    with pytest.raises(TypeError):
        shake.FrequencyResponse()


def test_without_mount_forces_the_other_outputs_are_identical(hem, grid):
    """mount_forces=False drops the mount outputs and changes nothing else."""
    full = hem.frequency_response(grid)
    lean = hem.frequency_response(grid, mount_forces=False)
    np.testing.assert_array_equal(lean.displacement, full.displacement)
    np.testing.assert_array_equal(lean.seat_track_acceleration, full.seat_track_acceleration)
    np.testing.assert_array_equal(lean.hydraulic_stiffness, full.hydraulic_stiffness)
    assert lean.mount_force.shape == (len(grid), 0, 3, len(hem.input_names))
    assert lean.mount_names == []
    assert not any(n.startswith("force:") for n in lean.response_names)
    with pytest.raises(ValueError):
        lean.response("force:mount.right.z")
    assert lean.peak("accel:seat.driver", "LF", band=(4, 25)) == full.peak("accel:seat.driver", "LF", band=(4, 25))


def test_copy_returns_the_same_immutable_object(hem_response):
    import copy

    assert copy.copy(hem_response) is hem_response
    assert copy.deepcopy(hem_response) is hem_response
    assert copy.deepcopy([hem_response])[0] is hem_response


@pytest.mark.parametrize("mount_forces", [True, False])
def test_pickle_sweeps_again_to_identical_numbers(hem, mount_forces):
    import pickle

    f = np.array([0.5, 3.0, 9.4, 11.1, 20.0])
    r = hem.frequency_response(f, mount_forces=mount_forces)
    back = pickle.loads(pickle.dumps(r))
    assert isinstance(back, shake.FrequencyResponse)
    assert back.response_names == r.response_names and back.mount_names == r.mount_names
    for name in ("frequency_hz", "displacement", "seat_track_acceleration", "mount_force",
                 "hydraulic_stiffness"):
        a, b = getattr(r, name), getattr(back, name)
        assert a.shape == b.shape and np.array_equal(a, b), name  # bit for bit, not close
    assert back.peak("accel:seat.driver", "LF") == r.peak("accel:seat.driver", "LF")


def test_the_input_argument_is_input_name(hem_response):
    """``input_name`` (not ``input``, a builtin) names the input, by name or index."""
    by_position = hem_response.peak("accel:seat.driver", "LF")
    assert hem_response.peak("accel:seat.driver", input_name="LF") == by_position
    assert hem_response.peak("accel:seat.driver", input_name=0) == by_position
    assert hem_response.response_unit("accel:seat.driver", input_name="LF") == "(m/s^2)/m"
    with pytest.raises(TypeError):
        hem_response.peak("accel:seat.driver", input="LF")  # type: ignore[call-arg]


def test_to_xarray_has_fixed_labelled_dimensions_and_the_units(hem_response):
    xr = pytest.importorskip("xarray")  # a test dependency: installed by run-tests.sh
    r = hem_response
    a = r.to_xarray()
    assert isinstance(a, xr.DataArray) and a.dtype == np.complex128
    assert a.dims == ("frequency_hz", "response", "input")
    assert a.shape == (len(r.frequency_hz), len(r.response_names), len(r.input_names))
    np.testing.assert_array_equal(a["frequency_hz"], r.frequency_hz)
    assert a["frequency_hz"].attrs["units"] == "Hz"
    assert list(a["response"].values) == list(r.response_names)
    assert list(a["input"].values) == list(r.input_names)
    # every response's values for every input, and its unit per input
    for name in ("accel:seat.driver", "force:mount.right.w", "isolation:mount.right.w", "disp:powertrain.rx"):
        np.testing.assert_array_equal(a.sel(response=name).values, r.response(name))
        for j, input_name in enumerate(r.input_names):
            assert a["unit"].sel(response=name, input=input_name).item() == r.response_unit(name, input_name)
    # the same numbers as to_pandas, one selection never squeezes the others
    df = r.to_pandas()
    row = df[(df["response"] == "accel:seat.driver") & (df["input"] == "LF")]
    np.testing.assert_array_equal(a.sel(response="accel:seat.driver", input="LF").values.real, row["real"])
    assert a.isel(frequency_hz=[0]).dims == a.dims


def test_notebook_summaries_are_escaped_html(hem, hem_response):
    page = hem._repr_html_()
    assert page.startswith("<p>&lt;shake.Model") and "<td>right</td><td>hydraulic</td>" in page
    r = hem_response
    table = r._repr_html_()
    rows = table.split("<tbody>")[1].count("<tr>")
    assert rows == len(r.seat_track_names) * len(r.input_names)
    lf = np.abs(r.response("accel:seat.driver")[:, r.input_names.index("LF")])
    assert f"<td>{lf.max():.5g}</td>" in table and "(m/s^2)/m" in table


def test_a_hostile_name_stays_text_in_a_notebook():
    from conftest import CORE_EXAMPLES

    text = (CORE_EXAMPLES / "sedan-hem.yaml").read_text()
    assert "  - name: right" in text
    m = shake.Model.from_yaml_str(text.replace("  - name: right", '  - name: "<b>x</b>"', 1))
    assert "<b>" not in m._repr_html_() and "&lt;b&gt;x&lt;/b&gt;" in m._repr_html_()
