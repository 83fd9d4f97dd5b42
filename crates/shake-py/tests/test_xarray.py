"""`to_xarray()` on every result: fixed, named dimensions (never squeezed,
even with one point), coordinates that are the result's own labels, units
as attributes or coordinates, and values equal to the result's accessors
(the numbers `to_pandas()` and the CLI's CSVs hold)."""

from __future__ import annotations

import numpy as np
import pytest

import shake



@pytest.fixture(scope="module")
def hem():
    return shake.Model.example("sedan-hem")


def test_order_response(hem):
    o = hem.order_response([700.0, 800.0, 900.0], order=2, amplitude=60.0)
    a = o.to_xarray()
    assert a.dims == ("rpm", "response") and a.dtype == np.complex128
    np.testing.assert_array_equal(a["rpm"], o.rpm)
    np.testing.assert_array_equal(a["frequency_hz"], o.frequency_hz)
    assert a["frequency_hz"].dims == ("rpm",) and a["frequency_hz"].attrs["units"] == "Hz"
    assert list(a["response"].values) == o.response_names
    seat = "accel:seat.driver"
    np.testing.assert_array_equal(a.sel(response=seat), o.response(seat))
    assert a["unit"].sel(response=seat) == "m/s^2"
    assert a["unit"].sel(response="force:mount.right.w") == "N"
    assert a.attrs["order"] == 2.0 and a.attrs["excitation"] == o.excitation
    # one speed keeps its dimension
    assert o.value_at_rpm(800.0).to_xarray().shape == (1, len(o.response_names))


def test_ride_response_and_time_history(hem):
    r = hem.ride("C", 60)
    a = r.to_xarray()
    assert a.dims == ("frequency_hz", "response")
    np.testing.assert_array_equal(a["frequency_hz"], r.frequency_hz)
    seat = "accel:seat.driver"
    np.testing.assert_array_equal(a.sel(response=seat), r.psd(seat))
    assert a["unit"].sel(response=seat) == r.psd_unit(seat) == "(m/s^2)^2/Hz"
    df = r.to_pandas()
    np.testing.assert_array_equal(a.values.reshape(-1), df["psd"].to_numpy())

    h = hem.ride_time_history(shake.Road.iso8608("C"), 60.0, 4.0, 0.005, seed=3)
    d = h.to_xarray()
    assert d["value"].dims == d["weighted"].dims == ("time_s", "response")
    np.testing.assert_array_equal(d["time_s"], h.time_s)
    np.testing.assert_array_equal(d["value"].sel(response=seat), h.response(seat))
    np.testing.assert_array_equal(d["weighted"].sel(response=seat), h.weighted(seat))
    assert d["value"].attrs["units"] == "m/s^2" and d.attrs["speed_kmh"] == 60.0


def test_modes_and_powertrain_modes(hem):
    m = hem.modes()
    d = m.to_xarray()
    assert d["shape"].dims == ("dof", "mode") and d["energy_percent"].dims == ("dof", "mode")
    assert list(d["mode"].values) == list(range(1, len(m.frequency_hz) + 1))
    np.testing.assert_array_equal(d["frequency_hz"], m.frequency_hz)
    np.testing.assert_array_equal(d["shape"], m.shapes)
    np.testing.assert_array_equal(d["damping_ratio"], m.damping_ratio)
    assert list(d["name"].values) == m.names and list(d["dof"].values) == m.dof_names
    # the energy shares of each mode sum to 100 %
    np.testing.assert_allclose(d["energy_percent"].sum("dof"), 100.0, rtol=1e-9)

    p = hem.powertrain_modes()
    e = p.to_xarray()
    assert e["shape"].shape == (6, 6)
    np.testing.assert_array_equal(e["energy_percent"], p.energy_percent)
    np.testing.assert_array_equal(e["frequency_hz"], p.frequency_hz)


def test_static_response(hem):
    s = hem.static()
    d = s.to_xarray()
    assert d["deflection"].dims == ("case", "mount", "axis")
    assert list(d["axis"].values) == ["u", "v", "w"] and list(d["mount"].values) == s.mount_names
    np.testing.assert_array_equal(d["load"], s.mount_load)
    np.testing.assert_array_equal(d["powertrain_displacement"], s.powertrain_displacement)
    assert d["load"].attrs["units"] == "N" and d["rate"].attrs["units"] == "N/m"
    # the mounts carry the powertrain's weight: their vertical loads and the
    # resultant agree
    np.testing.assert_allclose(d["resultant_force"].sel(direction="z"), s.resultant_force[:, 2])


def test_mount_fit():
    f = np.linspace(1.0, 40.0, 60)
    k = shake.Model.example("sedan-hem").hydraulic_mount_stiffness("right", f)
    fit = shake.fit_hydraulic_mount(f, k)
    d = fit.to_xarray()
    np.testing.assert_array_equal(d["frequency_hz"], f)
    np.testing.assert_array_equal(d["measured"], k)
    np.testing.assert_allclose(d["fitted"], k, rtol=1e-6)
    assert d["measured"].attrs["units"] == "N/m"


def test_comparison(hem):
    c = shake.compare(shake.Model.example("sedan-rubber"), hem, np.arange(0.5, 30.0, 0.05), band=(4.0, 25.0))
    d = c.to_xarray()
    assert d["a_magnitude"].dims == ("row",)
    assert list(d["response"].values) == list(c["response"])
    assert list(d["unit"].values) == list(c["unit"])
    np.testing.assert_array_equal(d["magnitude_change_percent"], c["magnitude_change_percent"])
    assert d.attrs["a_name"] == c.a_name and list(d.attrs["band"]) == [4.0, 25.0]
    assert d["band"].dims == ("row", "edge")
    np.testing.assert_array_equal(d["band"].sel(edge="high"), 25.0)


def test_study(hem):
    study = shake.Study(hem, ["mounts.left.stiffness.w"], ["powertrain_hz:z"], np.arange(0.5, 30.0, 0.05))
    with pytest.raises(ValueError, match="nothing evaluated"):
        study.to_xarray()
    designs = np.array([[1.5e5], [1.8e5], [2.1e5]])
    values = study.evaluate(designs)
    d = study.to_xarray()
    assert d["value"].dims == ("design", "parameter") and d["metric_value"].dims == ("design", "metric")
    np.testing.assert_array_equal(d["value"], designs)
    np.testing.assert_array_equal(d["metric_value"], values)
    assert list(d["parameter_unit"].values) == ["N/m"] and list(d["metric_unit"].values) == ["Hz"]
    assert list(d["error"].values) == ["", "", ""]
    # a stiffer left mount raises the bounce frequency
    assert np.all(np.diff(d["metric_value"].sel(metric="powertrain_hz:z")) > 0)


def test_notebook_summaries_of_the_other_results(hem):
    m = hem.modes()
    page = m._repr_html_()
    assert page.count("<tr>") == 1 + len(m.frequency_hz)  # header and one row per mode
    assert f"<td>{m.frequency_hz[0]:.4g}</td>" in page and html_escaped(m.names[0]) in page
    p = hem.powertrain_modes()
    assert "(roll)</td>" in p._repr_html_() and p._repr_html_().count("<tr>") == 7
    o = hem.order_response([700.0, 800.0, 900.0], order=2, amplitude=60.0)
    seat = np.abs(o.response("accel:seat.driver"))
    page = o._repr_html_()
    assert f"<td>{seat.max():.5g}</td>" in page and f"<td>{o.rpm[np.argmax(seat)]:g}</td>" in page
    r = hem.ride("C", 60)
    assert f"<td>{r.weighted_rms('accel:seat.driver'):.4g}</td>" in r._repr_html_()


def html_escaped(text):
    import html

    return html.escape(text)
