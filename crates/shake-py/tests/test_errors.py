"""Every failure is a Python exception of the documented class, never a
PanicException or a crash: model errors are ModelError (a ShakeError and a
ValueError) naming the field path and line; a singular system is SolveError
(a ShakeError and an ArithmeticError) with the frequency; bad arguments are
ValueError or TypeError."""

from __future__ import annotations

import pickle
import random

import numpy as np
import pytest

import shake
from conftest import CORE_EXAMPLES

SOURCE = (CORE_EXAMPLES / "sedan-hem.yaml").read_text(encoding="utf-8")


def line_of(text: str, needle: str) -> int:
    return text[: text.index(needle)].count("\n") + 1


def test_exception_tree():
    assert issubclass(shake.ModelError, shake.ShakeError)
    assert issubclass(shake.ModelError, ValueError)
    assert issubclass(shake.SolveError, shake.ShakeError)
    assert issubclass(shake.SolveError, ArithmeticError)
    assert issubclass(shake.ShakeError, Exception)
    assert not issubclass(shake.ShakeError, ValueError)


def test_model_error_names_path_and_line():
    text = SOURCE.replace("track_area: 1.5e-4", "track_area: -1.5e-4")
    with pytest.raises(shake.ModelError) as info:
        shake.Model.from_yaml_str(text)
    e = info.value
    assert e.path == "mounts[0].hydraulic.track_area"
    assert e.line == line_of(text, "track_area") and e.column == 7
    assert e.file is None
    assert str(e) == f"mounts[0].hydraulic.track_area: must be > 0, got -0.00015 (line {e.line}, column 7)"


@pytest.mark.parametrize(
    "old, new, path, message",
    [
        ("    damping: [80.0, 80.0, 150.0]\n", "    damping: [80.0, 80.0, 150.0]\n    stopp: 1\n",
         "mounts[0].stopp", "unknown field `stopp`"),
        ("  mass: 1150.0\n", "", "body.mass", "required field is missing"),
        ("mass: 1150.0", "mass: .nan", "body.mass", "must be a finite number"),
        ("mass: 1150.0", "mass: heavy", "body.mass", "invalid type"),
        ("name: left", "name: right", "mounts[1].name", "duplicate name `right`"),
        ("stiffness: [60.0e+3, 30.0e+3, 40.0e+3]", "stiffness: [60.0e+3, -30.0e+3, 40.0e+3]",
         "mounts[2].stiffness[1]", "must be >= 0"),
        ("axes: {u: [1.0, 0.0, 0.0], w: [0.0, 0.0, 1.0]}", "axes: {u: [1.0, 0.0, 0.0], w: [1.0, 0.0, 1.0]}",
         "mounts[3].axes", "orthogonal"),
    ],
)
def test_model_errors(old, new, path, message):
    assert old in SOURCE
    text = SOURCE.replace(old, new, 1)
    with pytest.raises(shake.ModelError) as info:
        shake.Model.from_yaml_str(text)
    e = info.value
    assert e.path.startswith(path), (e.path, str(e))
    assert message in str(e)
    assert path in str(e)
    assert isinstance(e.line, int) and e.line >= 1 and f"(line {e.line}" in str(e)


def test_model_error_from_file_names_the_file(tmp_path):
    path = tmp_path / "car.yaml"
    path.write_text(SOURCE.replace("track_area: 1.5e-4", "track_area: 0"), encoding="utf-8")
    with pytest.raises(shake.ModelError) as info:
        shake.Model.from_yaml(path)
    e = info.value
    assert e.file == str(path)
    assert str(e).startswith(f"{path}: mounts[0].hydraulic.track_area: must be > 0")
    assert e.line == line_of(SOURCE, "track_area")


def test_missing_file_is_os_error(tmp_path):
    missing = tmp_path / "missing.yaml"
    with pytest.raises(FileNotFoundError) as info:
        shake.Model.from_yaml(missing)
    assert info.value.filename == str(missing) and info.value.errno == 2
    with pytest.raises(IsADirectoryError) as info:
        shake.Model.from_yaml(tmp_path)
    assert info.value.filename == str(tmp_path)


def test_model_error_from_dict_has_path_but_no_line(hem):
    for value, message in [(-1.0, "must be > 0, got -1"), (float("nan"), "must be a finite number, got NaN"),
                           (float("inf"), "must be a finite number, got inf"), ("x", "invalid type")]:
        d = hem.to_dict()
        d["mounts"][0]["hydraulic"]["track_area"] = value
        with pytest.raises(shake.ModelError) as info:
            shake.Model.from_dict(d)
        e = info.value
        assert e.path == "mounts[0].hydraulic.track_area", str(e)
        assert message in str(e)
        assert e.line is None and "line" not in str(e)
    d = hem.to_dict()
    del d["wheels"][2:]
    with pytest.raises(shake.ModelError, match="wheels"):
        shake.Model.from_dict(d)
    with pytest.raises(TypeError):
        shake.Model.from_dict([("name", "x")])
    d = hem.to_dict()
    d["body"]["mass"] = object()
    with pytest.raises(TypeError):
        shake.Model.from_dict(d)


def test_model_error_pickles():
    with pytest.raises(shake.ModelError) as info:
        shake.Model.from_yaml_str("name: x\n")
    e = pickle.loads(pickle.dumps(info.value))
    assert isinstance(e, shake.ModelError)
    assert (str(e), e.path, e.line, e.column) == (str(info.value), info.value.path, info.value.line, info.value.column)


@pytest.fixture(scope="module")
def floating() -> shake.Model:
    """sedan-rubber with every mount's stiffness and damping zero: the
    powertrain has no path to ground, so D(0) is singular."""
    d = shake.Model.example("sedan-rubber").to_dict()
    for mount in d["mounts"]:
        mount["stiffness"] = [0.0, 0.0, 0.0]
        mount["damping"] = [0.0, 0.0, 0.0]
    return shake.Model.from_dict(d)


def test_solve_error(floating):
    with pytest.raises(shake.SolveError) as info:
        floating.frequency_response([2.0, 1.0, 0.0, 3.0])
    e = info.value
    assert e.frequency_hz == 0.0
    assert "singular at 0 Hz" in str(e)
    assert isinstance(e, ArithmeticError) and isinstance(e, shake.ShakeError)
    back = pickle.loads(pickle.dumps(e))
    assert back.frequency_hz == 0.0 and str(back) == str(e)
    # away from 0 Hz the mass term makes it solvable
    assert np.all(np.isfinite(floating.frequency_response([1.0, 5.0]).displacement))
    with pytest.raises(shake.SolveError):
        shake.compare(floating, shake.Model.example("sedan-rubber"), [0.0, 1.0, 2.0])


BAD_FREQUENCIES = [
    ([np.nan], ValueError),
    ([1.0, np.inf], ValueError),
    ([-1.0], ValueError),
    ([5.0, -0.5], ValueError),
    ([], ValueError),
    (np.zeros((2, 3)), ValueError),
    ([[1.0]], ValueError),
    (5.0, ValueError),
    ([1, [2]], (ValueError, TypeError)),  # ragged: ValueError from numpy >= 1.24, object dtype before
    ("abc", TypeError),
    (["1", "2"], TypeError),
    ([1 + 1j], TypeError),
    ([True, False], TypeError),
    (None, TypeError),
    ([None], TypeError),
    ({"a": 1}, TypeError),
    (object(), TypeError),
]


@pytest.mark.parametrize("frequency_hz, error", BAD_FREQUENCIES, ids=[repr(f)[:20] for f, _ in BAD_FREQUENCIES])
def test_bad_frequencies(hem, rubber, frequency_hz, error):
    with pytest.raises(error, match="frequency_hz"):
        hem.frequency_response(frequency_hz)
    with pytest.raises(error, match="frequency_hz"):
        hem.hydraulic_mount_stiffness("right", frequency_hz)
    with pytest.raises(error, match="frequency_hz"):
        shake.compare(rubber, hem, frequency_hz)


def test_bad_names(hem, hem_response):
    r = hem_response
    with pytest.raises(ValueError, match="unknown response `accel:seat.nobody`"):
        r.response("accel:seat.nobody")
    for name in ["", "disp:", "disp:body.q", "force:mount.right.q", "deflection:mount.right.x", "force:mount.nope.z", "speed:body.z"]:
        with pytest.raises(ValueError, match="unknown response"):
            r.response(name)
        with pytest.raises(ValueError, match="unknown response"):
            r.peak(name, "LF")
        with pytest.raises(ValueError, match="unknown response"):
            r.response_unit(name)
    with pytest.raises(TypeError):
        r.response(3)
    with pytest.raises(ValueError, match="unknown input `XX`"):
        r.peak("accel:seat.driver", "XX")
    for index in (4, -5):
        with pytest.raises(ValueError, match="out of range"):
            r.peak("accel:seat.driver", index)
    for bad in (1.0, None, True):
        with pytest.raises(TypeError):
            r.peak("accel:seat.driver", bad)
    with pytest.raises(ValueError, match="no hydraulic mount named `left`"):
        hem.hydraulic_mount_stiffness("left", [1.0])
    with pytest.raises(ValueError, match="no hydraulic mount named `nope`"):
        hem.hydraulic_mount_stiffness("nope", [1.0])
    with pytest.raises(TypeError):
        hem.hydraulic_mount_stiffness(None, [1.0])
    with pytest.raises(ValueError, match="no built-in model named `sedan`"):
        shake.Model.example("sedan")
    with pytest.raises(TypeError):
        shake.Model.example(1)
    with pytest.raises(TypeError):
        shake.Model.from_yaml_str(b"name: x")


@pytest.mark.parametrize(
    "band, error",
    [((25.0, 4.0), ValueError), ((4.0, 4.0), ValueError), ((-1.0, 4.0), ValueError),
     ((np.nan, 4.0), ValueError), ((4.0, np.inf), ValueError), ((40.0, 50.0), ValueError),
     ((4.0,), TypeError), ((1, 2, 3), TypeError), (5.0, TypeError), (("4", "25"), TypeError),
     ((None, 25.0), TypeError), ((True, 25.0), TypeError)],
)
def test_bad_bands(hem, rubber, hem_response, band, error):
    with pytest.raises(error, match="band"):
        hem_response.peak("accel:seat.driver", "LF", band=band)
    with pytest.raises(error, match="band"):
        shake.compare(rubber, hem, hem_response.frequency_hz, band=band)


@pytest.mark.parametrize("band", [(4.0, 40.0), (0.1, 25.0), (0.1, 40.0)])
def test_band_partly_outside_the_grid_is_rejected(hem, rubber, hem_response, band):
    """One rule for every face (the core's): the band lies inside the grid's range."""
    f = hem_response.frequency_hz
    with pytest.raises(ValueError, match=r"^band: .* is not inside the grid's range 0\.5\.\.30 Hz"):
        hem_response.peak("accel:seat.driver", "LF", band=band)
    with pytest.raises(ValueError, match=r"^band: .* is not inside the grid's range"):
        shake.compare(rubber, hem, f, band=band)
    hem_response.peak("accel:seat.driver", "LF", band=(float(f[0]), float(f[-1])))  # the ends pass


def test_peak_of_a_one_point_response_names_the_grid(hem):
    """No band was given: the message is about the grid, not a band."""
    r = hem.frequency_response([10.0])
    with pytest.raises(ValueError, match=r"^frequency_hz: a peak needs a grid of at least two frequencies, got 1$"):
        r.peak("accel:seat.driver", "LF")
    with pytest.raises(ValueError, match=r"^frequency_hz: a peak needs a grid of at least two"):
        shake.compare(hem, hem, [10.0])


def test_peak_needs_ascending_frequencies(hem):
    r = hem.frequency_response([10.0, 5.0, 12.0])
    with pytest.raises(ValueError, match="ascending"):
        r.peak("accel:seat.driver", "LF")
    with pytest.raises(ValueError, match="ascending"):
        shake.compare(hem, hem, [10.0, 5.0, 12.0])


def test_compare_needs_models(hem):
    with pytest.raises(TypeError, match="shake.Model"):
        shake.compare(hem, "sedan-rubber", [1.0, 2.0])


def test_no_input_panics():
    """Random corruptions of a model file and odd arguments: only ModelError,
    ValueError or TypeError (a PanicException is a BaseException, so it
    would escape the except clauses and fail the test)."""
    rng = random.Random(20240613)
    pieces = list(":-[]{},#&*!|>'\"%@` \n\t0123456789.eE+") + ["nan", ".inf", "~", "null", "1e999", "-0", "\x00", "\ufeff"]
    for _ in range(400):
        s = list(SOURCE)
        for _ in range(rng.randint(1, 6)):
            pos = rng.randrange(len(s))
            op = rng.random()
            if op < 0.4:
                del s[pos]
            elif op < 0.8:
                s.insert(pos, rng.choice(pieces))
            else:
                del s[pos : pos + rng.randint(1, 40)]
        try:
            m = shake.Model.from_yaml_str("".join(s))
        except shake.ModelError:
            continue
        try:
            r = m.frequency_response([0.0, 4.0, 9.0, 25.0])
            m.natural_frequencies()
            m.matrices()
            for name in r.response_names[:: max(1, len(r.response_names) // 5)]:
                r.peak(name, 0, band=(4.0, 25.0))
        except (ValueError, shake.ShakeError):
            pass
    for text in ["", "[", "[" * 50_000, "a: " * 5000 + "1", "\x00", "name: x\n" * 3, "- 1\n- 2"]:
        with pytest.raises(shake.ModelError):
            shake.Model.from_yaml_str(text)


@pytest.mark.filterwarnings("ignore::shake.ModelWarning")  # a 1e-300 kg body is implausible
@pytest.mark.parametrize("value", [0.0, 1e-300, 1e300, 1.7e308, 5e-324])
def test_extreme_but_valid_numbers_do_not_panic(hem, value):
    """An extreme value is refused by the field's name, or the model solves
    to finite numbers, or the solve fails with a SolveError that names the
    frequency: never a panic, never a NaN or infinite result."""
    paths = [("body", "mass"), ("powertrain", "inertia", "ixx"), ("wheels", 0, "tire", "stiffness"),
             ("mounts", 0, "hydraulic", "track_mass"), ("mounts", 1, "damping", 2)]
    for path in paths:
        d = hem.to_dict()
        node = d
        for key in path[:-1]:
            node = node[key]
        node[path[-1]] = value
        field = "".join(f"[{k}]" if isinstance(k, int) else f".{k}" for k in path)[1:]
        try:
            m = shake.Model.from_dict(d)
        except shake.ModelError as e:
            # The field itself, or the whole it belongs to (the inertia tensor).
            assert e.path and field.startswith(e.path), (field, value, str(e))
            continue
        try:
            r = m.frequency_response([0.0, 1.0, 10.0, 1e6])
            f = m.natural_frequencies()
            peak = r.peak("accel:seat.driver", "LF")
        except shake.SolveError as e:
            assert "Hz" in str(e) or "mode" in str(e) or "singular" in str(e), (path, value, str(e))
            continue
        for a in (r.displacement, r.acceleration, r.mount_force, f, np.array(peak[:2])):
            assert np.isfinite(a).all(), (path, value)


@pytest.mark.parametrize("value", ["no", "", 0, 1, None, 1.0])
def test_flags_must_be_bool(hem, rubber, value):
    """`parallel="no"` must not be read as True: every flag takes only a bool."""
    f = [5.0, 10.0]
    with pytest.raises(TypeError, match="parallel: expected True or False"):
        hem.frequency_response(f, parallel=value)
    with pytest.raises(TypeError, match="mount_forces: expected True or False"):
        hem.frequency_response(f, mount_forces=value)
    with pytest.raises(TypeError, match="parallel: expected True or False"):
        shake.compare(rubber, hem, f, parallel=value)
    assert len(hem.frequency_response(f, parallel=np.bool_(False))) == 2


@pytest.mark.parametrize(
    "value, message",
    [
        (10**309, "out of range: |value| must be at most 1.798e+308, got an integer of 310 digits"),
        (-(10**400), "out of range"),
        (np.float32("nan"), "must be a finite number, got NaN"),
        (np.float32("inf"), "must be a finite number, got inf"),
        (np.float16("-inf"), "must be a finite number, got -inf"),
        (1e309, "must be a finite number, got inf"),  # the literal 1e309 is inf in Python
    ],
)
def test_from_dict_numbers_out_of_range_or_not_finite(hem, value, message):
    d = hem.to_dict()
    d["mounts"][0]["hydraulic"]["track_area"] = value
    with pytest.raises(shake.ModelError) as info:
        shake.Model.from_dict(d)
    assert str(info.value).startswith("mounts[0].hydraulic.track_area: "), str(info.value)
    assert message in str(info.value)
    assert info.value.path == "mounts[0].hydraulic.track_area" and info.value.line is None


def test_from_dict_numpy_values_in_lists(hem):
    """numpy scalars inside lists are numbers; a non-finite one is named by its index."""
    d = hem.to_dict()
    d["mounts"][1]["stiffness"] = [np.float32(1e5), np.int64(80000), np.float64(180000.0)]
    assert shake.Model.from_dict(d).to_dict()["mounts"][1]["stiffness"] == [1e5, 80000.0, 180000.0]
    d["mounts"][1]["stiffness"] = np.array([1e5, np.nan, 1e5], dtype=np.float32)
    with pytest.raises(shake.ModelError, match=r"^mounts\[1\]\.stiffness\[1\]: must be a finite number"):
        shake.Model.from_dict(d)


def test_from_yaml_non_utf8_is_model_error(tmp_path):
    """A file that is not UTF-8 is a ModelError naming the file, not a UnicodeDecodeError."""
    path = tmp_path / "latin1.yaml"
    path.write_bytes(SOURCE.replace("Front-wheel-drive", "Fr\xe9d\xe9ric's").encode("latin-1"))
    with pytest.raises(shake.ModelError) as info:
        shake.Model.from_yaml(path)
    e = info.value
    assert not isinstance(e, UnicodeError)
    assert str(e).count(str(path)) == 1, str(e)  # named once, not prefixed twice
    assert "is not UTF-8 text" in str(e) and e.file == str(path)
    assert e.line == line_of(SOURCE, "Front-wheel-drive")
    assert "\n" not in str(e)


def test_from_yaml_file_too_large_is_model_error(tmp_path):
    """Reading is bounded: a file past the core's size cap is refused, not read to the end."""
    path = tmp_path / "huge.yaml"
    with open(path, "wb") as f:
        f.truncate(17 * 1024 * 1024)  # sparse: 17 MiB of zero bytes
    with pytest.raises(shake.ModelError, match="larger than the limit") as info:
        shake.Model.from_yaml(path)
    assert info.value.file == str(path)


def test_high_frequencies_are_rejected_or_finite(hem):
    """Frequencies past the core's documented limit are argument errors (no NaN
    stiffness), a reference frequency of the modes included; powertrain modes at
    the limit stay finite and
    equal the high-frequency limit of the hydraulic mount (fluid column decoupled:
    the storage stiffness saturates), here taken at 1e9 Hz."""
    for call in (lambda: hem.frequency_response([5.0, 1e160]),
                 lambda: hem.hydraulic_mount_stiffness("right", [1e160])):
        with pytest.raises(ValueError, match=r"^frequency_hz: entry \d+ is 1e160 Hz: frequencies must be at most"):
            call()
    with pytest.raises(ValueError, match=r"^at_hz: 1e300 Hz: frequencies must be at most 1e12 Hz"):
        hem.powertrain_modes(at_hz=1e300)
    huge = hem.powertrain_modes(at_hz=1e12).frequency_hz  # the limit itself
    limit = hem.powertrain_modes(at_hz=1e9).frequency_hz
    assert np.all(np.isfinite(huge)) and np.all(huge > 0)
    np.testing.assert_allclose(huge, limit, rtol=1e-9)
    assert not np.allclose(huge, hem.powertrain_modes().frequency_hz, rtol=1e-3)  # not the static ones
