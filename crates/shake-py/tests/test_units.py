"""Model files in other units and axes from Python: a file in mm and ISO
8855 axes with Euler angles and inertia about a reference point gives the
same matrices as the same car in SI/VCS; rounded direction cosines are
re-orthogonalised with a note (``Model.notes``); every new bad input is a
ModelError (a ValueError) naming the field path and line; and every number
shake writes as YAML (the built-in examples, ``to_yaml`` of converted
models) reads back as a number, equal to the model's value, with PyYAML,
a YAML 1.1 parser."""

from __future__ import annotations

from typing import Any, Iterator, Tuple

import numpy as np
import pytest
import yaml  # a test dependency (requirements-test.txt): never skipped

import shake
from conftest import CORE_EXAMPLES

SOURCE = (CORE_EXAMPLES / "sedan-hem.yaml").read_text(encoding="utf-8")
AXES = "axes: {u: [1.0, 0.0, 0.0], w: [0.0, 0.0, 1.0]}"


def with_(old: str, new: str, text: str = SOURCE) -> str:
    assert text.count(old) == 1, old
    return text.replace(old, new)


def iso_mm() -> str:
    """sedan-hem's powertrain written in mm/ISO 8855, inertia about a point
    50 mm below the CoG, the rear mount's axes as Euler angles (yaw 180 deg:
    ISO +X forward is VCS +X rearward turned half a turn), all by hand."""
    t = with_("name: sedan-hem\n", "name: sedan-hem\nunits: {length: mm}\nframe: iso8855\n")
    # Lengths (mm, x and y negated); wheels and seats in 2D.
    for old, new in [
        ("cog: [1.20, 0.0, 0.55]", "cog: [-1200, 0, 550]"),
        ("cog: [-0.05, 0.05, 0.60]", "cog: [50, -50, 600]"),
        ("position: [-0.05, 0.45, 0.75]", "position: [50, -450, 750]"),
        ("position: [-0.05, -0.40, 0.70]", "position: [50, 400, 700]"),
        ("position: [-0.35, 0.0, 0.40]", "position: [350, 0, 400]"),
        ("position: [0.30, 0.0, 0.35]", "position: [-300, 0, 350]"),
        ("position: [0.0, -0.77]", "position: [0, 770]"),
        ("position: [0.0, 0.77]", "position: [0, -770]"),
        ("position: [2.70, -0.76]", "position: [-2700, 760]"),
        ("position: [2.70, 0.76]", "position: [-2700, -760]"),
        ("position: [1.40, -0.37]", "position: [-1400, 370]"),
        ("roll_inertia: 420.0", "roll_inertia: 420.0e+6"),
        ("pitch_inertia: 1650.0", "pitch_inertia: 1650.0e+6"),
        # Per mm: stiffness N/mm, damping N s/mm.
        ("[110.0e+3, 110.0e+3, 200.0e+3]", "[110, 110, 200]"),
        ("[80.0, 80.0, 150.0]", "[0.08, 0.08, 0.15]"),
        ("[100.0e+3, 80.0e+3, 180.0e+3]", "[100, 80, 180]"),
        ("[60.0, 60.0, 100.0]", "[0.06, 0.06, 0.1]"),
        ("[60.0e+3, 30.0e+3, 40.0e+3]", "[60, 30, 40]"),
        ("[40.0, 30.0, 30.0]", "[0.04, 0.03, 0.03]"),
        ("[80.0e+3, 30.0e+3, 40.0e+3]", "[80, 30, 40]"),
        ("[50.0, 30.0, 30.0]", "[0.05, 0.03, 0.03]"),
        ("piston_area: 5.0e-3", "piston_area: 5000"),
        ("track_area: 1.5e-4", "track_area: 150"),
        ("track_damping: 1.47", "track_damping: 1.47e-3"),
        ("upper_compliance: 1.25e-10", "upper_compliance: 1.25e+5"),
        ("lower_compliance: 5.0e-9", "lower_compliance: 5.0e+6"),
        (AXES, "axes: {euler: {sequence: zyx, angles_deg: [180, 0, 0]}}"),
    ]:
        t = t.replace(old, new)
    # Inertia about P = CoG - (0, 0, 50 mm): ixx, iyy grow by m d^2 = 180 * 0.05^2 = 0.45 kg m^2;
    # products in ISO axes: ixy keeps its sign, iyz and izx flip.
    t = with_(
        "inertia: {ixx: 12.5, iyy: 7.2, izz: 11.6, ixy: 0.8, iyz: 0.4, izx: 1.5}",
        "inertia: {ixx: 12.95e+6, iyy: 7.65e+6, izz: 11.6e+6, ixy: 0.8e+6, iyz: -0.4e+6, "
        "izx: -1.5e+6, about: [50, -50, 550]}",
        t,
    )
    t = t.replace("suspension: {stiffness: 26.0e+3, damping: 1800.0}", "suspension: {stiffness: 26, damping: 1.8}")
    t = t.replace("suspension: {stiffness: 22.0e+3, damping: 1600.0}", "suspension: {stiffness: 22, damping: 1.6}")
    return t.replace("tire: {stiffness: 200.0e+3}", "tire: {stiffness: 200}")


def test_the_same_car_in_mm_and_iso8855_has_the_same_matrices():
    a = shake.Model.example("sedan-hem").matrices()
    m = shake.Model.from_yaml_str(iso_mm())
    b = m.matrices()
    assert m.notes == []
    for key in a:
        scale = np.abs(a[key]).max()
        assert np.abs(a[key] - b[key]).max() <= 1e-12 * scale, key
    # to_yaml is the model as understood: SI and VCS, reading back equal.
    text = m.to_yaml()
    assert "units" not in text and "frame" not in text and "euler" not in text
    assert shake.Model.from_yaml_str(text) == m


def test_rounded_direction_cosines_give_a_note():
    m = shake.Model.from_yaml_str(
        with_(AXES, "axes: {u: [0.981, 0.0343, -0.1908], w: [0.1907, 0.0067, 0.9816]}")
    )
    assert len(m.notes) == 1
    note = m.notes[0]
    line = SOURCE[: SOURCE.index(AXES)].count("\n") + 1
    assert note.startswith("mounts[3].axes: u re-orthogonalised") and "1.72e-5" in note, note
    assert note.endswith(f"(line {line})"), note
    assert shake.Model.example("sedan-hem").notes == []


@pytest.mark.parametrize(
    "old, new, path",
    [
        (AXES, "axes: {euler: {sequence: xyq, angles_deg: [1, 2, 3]}}", "mounts[3].axes.euler.sequence"),
        (AXES, "axes: {u: [1.0, 0.0, 0.01], w: [0.0, 0.0, 1.0]}", "mounts[3].axes"),
        (AXES, "axes: {matrix: [[1, 0, 0], [0, -1, 0], [0, 0, 1]]}", "mounts[3].axes.matrix"),
        ("name: sedan-hem\n", "name: sedan-hem\nframe: iso\n", "frame"),
        ("name: sedan-hem\n", "name: sedan-hem\nunits: {mass: lb}\n", "units.mass"),
        ("ixy: 0.8,", "ixy: 0.8, products: sign,", "powertrain.inertia.products"),
    ],
)
def test_new_bad_inputs_are_model_errors_with_path_and_line(old, new, path):
    text = with_(old, new)
    with pytest.raises(ValueError) as e:
        shake.Model.from_yaml_str(text)
    assert isinstance(e.value, shake.ModelError)
    key = path.split(".")[-1]
    line = text[: text.index(new) + new.index(key)].count("\n") + 1
    assert f"{path}: " in str(e.value), str(e.value)
    assert f"(line {line}," in str(e.value), (str(e.value), line)


def leaves(value: Any, path: str = "") -> Iterator[Tuple[str, Any]]:
    if isinstance(value, dict):
        for k, v in value.items():
            yield from leaves(v, f"{path}.{k}" if path else str(k))
    elif isinstance(value, list):
        for i, v in enumerate(value):
            yield from leaves(v, f"{path}[{i}]")
    else:
        yield path, value


def assert_numbers_survive_yaml_1_1(text: str, model: shake.Model) -> None:
    loaded = dict(leaves(yaml.safe_load(text)))
    expected = dict(leaves(model.to_dict()))
    numbers = [p for p, v in expected.items() if isinstance(v, (int, float)) and not isinstance(v, bool)]
    assert len(numbers) > 30
    for p in numbers:
        v = loaded.get(p, 0.0)  # a default left out of the text
        assert isinstance(v, (int, float)) and not isinstance(v, bool), (p, v)
        assert v == expected[p], (p, v, expected[p])


def test_every_number_shake_writes_reads_as_a_number_in_yaml_1_1():
    for path in sorted(CORE_EXAMPLES.glob("*.yaml")):
        m = shake.Model.example(path.stem)
        assert_numbers_survive_yaml_1_1(path.read_text(encoding="utf-8"), m)
        assert_numbers_survive_yaml_1_1(m.to_yaml(), m)
    converted = shake.Model.from_yaml_str(iso_mm())
    assert_numbers_survive_yaml_1_1(converted.to_yaml(), converted)
    tiny = shake.Model.from_yaml_str(with_("upper_compliance: 1.25e-10", "upper_compliance: 1e-10"))
    assert "1.0e-10" in tiny.to_yaml()
    assert_numbers_survive_yaml_1_1(tiny.to_yaml(), tiny)
