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


# ---- static curves and the operating point ---------------------------------


@pytest.fixture(scope="module")
def i4() -> shake.Model:
    return shake.Model.example("sedan-hem-i4")


def _curve(d, f):
    """An independent static curve: SciPy's PCHIP, carried on along its end
    slopes beyond the data."""
    from scipy.interpolate import PchipInterpolator

    d, f = np.asarray(d, float), np.asarray(f, float)
    p = PchipInterpolator(d, f, extrapolate=False)
    dp = p.derivative()

    def force(x):
        if x < d[0]:
            return f[0] + float(dp(d[0])) * (x - d[0])
        if x > d[-1]:
            return f[-1] + float(dp(d[-1])) * (x - d[-1])
        return float(p(x))

    def slope(x):
        return float(dp(min(max(x, d[0]), d[-1])))

    return force, slope


def _curve_axes(model):
    """Per mount axis with a static curve: its linear rate, the row of its
    deflection over the powertrain's six DOFs (rigid-body kinematics about
    the CoG) and the SciPy curve."""
    d = model.to_dict()
    cog = np.array(d["powertrain"]["cog"], float)
    out = []
    for m in d["mounts"]:
        curves = m.get("static_curve") or {}
        axes = m.get("axes") or {}
        u = np.array(axes.get("u", [1.0, 0.0, 0.0]), float)
        w = np.array(axes.get("w", [0.0, 0.0, 1.0]), float)
        u, w = u / np.linalg.norm(u), w / np.linalg.norm(w)
        frame = {"u": u, "v": np.cross(w, u), "w": w}
        arm = np.array(m["position"], float) - cog
        for i, a in enumerate("uvw"):
            if a in curves:
                e = frame[a]
                b = np.concatenate([e, np.cross(arm, e)])
                force, slope = _curve(curves[a]["deflection"], curves[a]["force"])
                out.append((m["name"], i, m["stiffness"][i], b, force, slope))
    return out


def test_static_curves_against_an_independent_root_finder(i4):
    from scipy.optimize import root

    mats = i4.matrices()
    k, mass = mats["K"], mats["M"]
    names = i4.dof_names
    free = [i for i, d in enumerate(names) if d.startswith("powertrain.") or d.endswith(".fluid")]
    axes = _curve_axes(i4)
    assert [(a[0], a[1]) for a in axes] == [("left", 2), ("front", 0), ("rear", 0)]
    n = len(free)
    rows = []
    for _, _, k_lin, b6, force, slope in axes:
        b = np.zeros(n)
        b[:6] = b6  # the powertrain's six DOFs lead the free ones; the body is held
        rows.append((k_lin, b, force, slope))
    k0 = k[np.ix_(free, free)] - sum(k_lin * np.outer(b, b) for k_lin, b, _, _ in rows)
    crank = np.array(i4.to_dict()["powertrain"].get("crank_axis", [0.0, 1.0, 0.0]), float)  # default +Y
    crank /= np.linalg.norm(crank)
    r = i4.static(torque=300.0, load_cases=True)
    assert r.cases[:2] == ["gravity", "gravity + 300 N m about the crank axis"]
    torques = [0.0, 300.0, 300.0, -120.0]  # gravity, --torque, drive_1st, coast
    for c, torque in enumerate(torques):
        a = np.zeros(len(names))
        for x, axis in enumerate("xyz"):
            a[names.index(f"powertrain.{axis}")] = [0.0, 0.0, -G][x]
        f = (mass @ a)[free]
        f[3:6] += torque * crank

        def residual(q):
            out = f - k0 @ q
            for _, b, force, _ in rows:
                out -= b * force(b @ q)
            return out

        def jacobian(q):
            return -(k0 + sum(slope(b @ q) * np.outer(b, b) for _, b, _, slope in rows))

        q0 = np.linalg.solve(k[np.ix_(free, free)], f)
        sol = root(residual, q0, jac=jacobian, method="hybr", tol=1e-14)
        # Converged to rounding level (hybr may say no further improvement is possible).
        assert np.linalg.norm(residual(sol.x)) <= 1e-10 * np.linalg.norm(f), sol.message
        np.testing.assert_allclose(r.powertrain_displacement[c], sol.x[:6], rtol=1e-9, atol=1e-12)
        for (name, axis, _, b6, force, slope), (_, b, _, _) in zip(axes, rows):
            j = i4.mount_names.index(name)
            dq = b @ sol.x
            np.testing.assert_allclose(r.mount_deflection[c, j, axis], dq, rtol=1e-9, atol=1e-12)
            np.testing.assert_allclose(r.mount_load[c, j, axis], force(dq), rtol=1e-9)
            # The tangent rate is the curve's slope there (and its finite difference).
            h = 1e-9
            fd = (force(dq + h) - force(dq - h)) / (2 * h)
            np.testing.assert_allclose(r.mount_rate[c, j, axis], slope(dq), rtol=1e-9)
            np.testing.assert_allclose(r.mount_rate[c, j, axis], fd, rtol=1e-5)
    # The held body carries the weight, curves and all.
    m = i4.to_dict()["powertrain"]["mass"]
    np.testing.assert_allclose(r.resultant_force[:, 2], -m * G, rtol=1e-10)
    assert r.newton_steps >= 1 and r.residual < 1e-10


def test_stops_warn_and_give_a_clearance(i4):
    with pytest.warns(shake.StaticWarning, match="mount `rear` u deflects .* past its stop"):
        r = i4.static(gravity=False, torque=800.0)
    assert any("past its stop" in w for w in r.warnings)
    j = i4.mount_names.index("rear")
    assert r.mount_clearance[0, j, 0] < 0.0
    assert np.isinf(r.mount_clearance[0, i4.mount_names.index("right"), 2])
    df = i4.static().to_pandas()
    assert {"rate_w_n_per_m", "clearance_u_m"} <= set(df.columns)


def test_the_operating_point_linearises_the_mounts(i4):
    op = i4.at_operating_point("drive:drive_1st")
    p = op.operating_point
    assert isinstance(p, shake.OperatingPoint) and p.case == "drive_1st"
    assert i4.operating_point is None
    assert p.description.startswith("operating point `drive_1st`")
    static = i4.static(gravity=True, load_cases=["drive_1st"])
    d = op.to_dict()
    for rate in p.rates:
        j = i4.mount_names.index(rate.mount)
        axis = "uvw".index(rate.axis)
        assert rate.deflection_m == static.mount_deflection[1, j, axis]
        assert rate.static_rate_n_per_m == static.mount_rate[1, j, axis]
        ratio = i4.to_dict()["mounts"][j]["static_curve"][rate.axis]["dynamic_ratio"]
        assert rate.dynamic_rate_n_per_m == pytest.approx(ratio * rate.static_rate_n_per_m, rel=1e-15)
        assert d["mounts"][j]["stiffness"][axis] == rate.dynamic_rate_n_per_m
        assert rate.rate_before_n_per_m == i4.to_dict()["mounts"][j]["stiffness"][axis]
    # Only the curve axes' rates changed: K differs by sum (k_dyn - k_lin) b b^T.
    names = i4.dof_names
    delta = op.matrices()["K"] - i4.matrices()["K"]
    expected = np.zeros_like(delta)
    for (name, axis, k_lin, b6, _, _) in _curve_axes(i4):
        rate = next(r for r in p.rates if r.mount == name and r.axis == "uvw"[axis])
        b = np.zeros(len(names))
        b[:6] = b6
        body = [names.index(x) for x in ("body.z", "body.rx", "body.ry")]
        # The body side of the mount moves with the body: z, rx, ry at the point.
        pos = np.array(next(m for m in i4.to_dict()["mounts"] if m["name"] == name)["position"], float)
        cog_b = np.array(i4.to_dict()["body"]["cog"], float)
        e = b6[:3]
        arm = pos - cog_b
        body_row = np.concatenate([e, np.cross(arm, e)])  # x y z rx ry rz of the body point
        b[body] = -body_row[[2, 3, 4]]
        expected += (rate.dynamic_rate_n_per_m - k_lin) * np.outer(b, b)
    np.testing.assert_allclose(delta, expected, atol=1e-6 * np.abs(i4.matrices()["K"]).max())
    # The modes move: a stiffer restrictor raises the powertrain's pitch-roll modes.
    assert not np.allclose(op.natural_frequencies(), i4.natural_frequencies())
    import pickle

    back = pickle.loads(pickle.dumps(op))
    assert back == op and back.operating_point is None


def test_operating_point_python_equals_cli(i4, shake_cli):
    out = subprocess.run(
        [str(shake_cli), "modes", "example:sedan-hem-i4", "--operating-point", "gravity", "--json"],
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    cli = [m["frequency_hz"] for m in json.loads(out)["modes"]]
    np.testing.assert_allclose(i4.at_operating_point().natural_frequencies(), cli, rtol=1e-12)


def test_operating_point_bad_input(i4, hem):
    with pytest.raises(ValueError, match="no load case named `nope`"):
        i4.at_operating_point("drive:nope")
    with pytest.raises(ValueError, match="has a `static_curve`"):
        hem.at_operating_point()
    with pytest.raises(TypeError, match="case"):
        i4.at_operating_point(3)
    text = i4.to_yaml().replace("force: [-2600.0, -1500.0,", "force: [-2600.0, -2700.0,")
    with pytest.raises(shake.ModelError, match=r"static_curve\.w\.force\[1\].*must not decrease") as e:
        shake.Model.from_yaml_str(text)
    assert e.value.line is not None
    # No equilibrium: the whole weight on a curve that saturates below it.
    one = (
        "name: one\npowertrain:\n  mass: 150.0\n  cog: [0, 0, 0.5]\n  inertia: {ixx: 5, iyy: 5, izz: 5}\n"
        "mounts:\n  - name: m\n    position: [0, 0, 0.5]\n    stiffness: [1.0e+5, 2.0e+5, 3.0e+5]\n"
        "    rotational_stiffness: [1.0e+4, 1.0e+4, 1.0e+4]\n"
        "    static_curve: {w: {deflection: [-0.02, -0.01, 0, 0.01], force: [-1000, -1000, 0, 1000]}}\n"
    )
    m = shake.Model.from_yaml_str(one)
    with pytest.raises(shake.SolveError, match="no static equilibrium for load case `gravity`.*residual"):
        m.static()


def test_static_study_metrics_and_their_gradient(i4):
    """A study's static metrics are Model.static's numbers; their analytic
    gradient equals central differences taken through Model.from_dict (an
    independent path: the edited file re-read, the equilibrium re-solved)."""
    params = ["mounts.rear.position.x", "powertrain.mass", "mounts.front.stiffness.u"]
    metrics = ["deflection:rear:u:drive_1st", "load:left:w:gravity"]
    study = shake.Study(i4, params, metrics, frequency_hz=np.arange(1.0, 30.0, 0.5))
    v = study.base_values
    got = study.evaluate(v[None, :])[0]
    r = i4.static(load_cases=["drive_1st"])
    j_rear, j_left = i4.mount_names.index("rear"), i4.mount_names.index("left")
    assert got[0] == r.mount_deflection[1, j_rear, 0]
    assert got[1] == r.mount_load[0, j_left, 2]
    g = study.gradient(v)

    def metric_values(d):
        m = shake.Model.from_dict(d)
        s = m.static(load_cases=["drive_1st"])
        return np.array([s.mount_deflection[1, j_rear, 0], s.mount_load[0, j_left, 2]])

    for j, (path, value) in enumerate(zip(params, v)):
        h = 1e-6 * abs(value)

        def at(x):
            d = i4.to_dict()
            if path == "mounts.rear.position.x":
                d["mounts"][j_rear]["position"][0] = x
            elif path == "powertrain.mass":
                d["powertrain"]["mass"] = x
            else:
                d["mounts"][i4.mount_names.index("front")]["stiffness"][0] = x
            return metric_values(d)

        fd = (at(value + h) - at(value - h)) / (2 * h)
        # atol: rounding of the metric over the step (a curve axis's own rate moves nothing).
        for i in range(len(metrics)):
            np.testing.assert_allclose(g[i, j], fd[i], rtol=1e-5, atol=1e-8 * abs(got[i]) / abs(value))
    # front.u follows its static curve: its rate moves nothing, to rounding.
    assert np.all(np.abs(g[:, 2]) * v[2] <= 1e-12 * np.abs(got))
