"""The type stub `shake/__init__.pyi` describes the runtime module exactly:
the same public names; for every function and method the same parameter
names, kinds and defaults (read with inspect); the same decorators
(classmethod, property); the same base classes; and the annotated
attributes exist. Also: the stub and py.typed ship with the package, and
every public object has a numpydoc docstring."""

from __future__ import annotations

import ast
import inspect
from pathlib import Path

import numpy as np
import pytest

import shake

PACKAGE = Path(shake.__file__).parent
STUB = PACKAGE / "__init__.pyi"
NOT_CONSTRUCTIBLE = {"Model", "FrequencyResponse", "Modes", "PowertrainModes"}


def stub_tree() -> ast.Module:
    return ast.parse(STUB.read_text(encoding="utf-8"))


def public(name: str) -> bool:
    return not name.startswith("_") or name in ("__version__", "__init__", "__eq__", "__len__")


def stub_toplevel():
    out = {}
    for node in stub_tree().body:
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
            out[node.name] = node
        elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
            out[node.target.id] = node
        elif isinstance(node, ast.Assign):
            for t in node.targets:
                if isinstance(t, ast.Name):
                    out[t.id] = node
    return {k: v for k, v in out.items() if public(k)}


def decorators(node: ast.FunctionDef) -> set:
    return {d.id for d in node.decorator_list if isinstance(d, ast.Name)}


def stub_parameters(node: ast.FunctionDef, drop_first: bool):
    """[(name, kind, default)] with default `inspect.Parameter.empty`,
    `...` (any default) or the literal value."""
    a = node.args
    positional = a.posonlyargs + a.args
    defaults = [inspect.Parameter.empty] * (len(positional) - len(a.defaults)) + list(a.defaults)
    params = []
    for i, (arg, default) in enumerate(zip(positional, defaults)):
        kind = inspect.Parameter.POSITIONAL_ONLY if i < len(a.posonlyargs) else inspect.Parameter.POSITIONAL_OR_KEYWORD
        params.append((arg.arg, kind, default))
    if a.vararg:
        params.append((a.vararg.arg, inspect.Parameter.VAR_POSITIONAL, inspect.Parameter.empty))
    for arg, default in zip(a.kwonlyargs, a.kw_defaults):
        params.append((arg.arg, inspect.Parameter.KEYWORD_ONLY, inspect.Parameter.empty if default is None else default))
    if a.kwarg:
        params.append((a.kwarg.arg, inspect.Parameter.VAR_KEYWORD, inspect.Parameter.empty))
    if drop_first:
        params = params[1:]
    return params


def check_signature(obj, node: ast.FunctionDef, drop_first: bool, where: str):
    runtime = list(inspect.signature(obj).parameters.values())
    stub = stub_parameters(node, drop_first)
    assert [p.name for p in runtime] == [s[0] for s in stub], where
    for p, (name, kind, default) in zip(runtime, stub):
        assert p.kind == kind, f"{where}({name}): kind {p.kind} in the module, {kind} in the stub"
        if default is inspect.Parameter.empty:
            assert p.default is inspect.Parameter.empty, f"{where}({name}) has a default in the module only"
        else:
            assert p.default is not inspect.Parameter.empty, f"{where}({name}) has a default in the stub only"
            if not (isinstance(default, ast.Constant) and default.value is Ellipsis):
                assert ast.literal_eval(default) == p.default, f"{where}({name}) default differs"


def test_stub_and_marker_ship_with_the_package():
    assert STUB.is_file()
    assert (PACKAGE / "py.typed").is_file()


def test_same_public_names():
    stub = set(stub_toplevel())
    assert stub == set(shake.__all__), (stub ^ set(shake.__all__))
    for name in shake.__all__:
        assert hasattr(shake, name), name


def test_functions_and_classes_match():
    samples = {
        "ModelError": shake.ModelError("m"),
        "SolveError": shake.SolveError("m", 1.0),
        "Comparison": shake.compare(shake.Model.example("sedan-rubber"), shake.Model.example("sedan-hem"),
                                    np.linspace(4.0, 25.0, 43)),
    }
    checked = 0
    for name, node in stub_toplevel().items():
        obj = getattr(shake, name)
        if isinstance(node, ast.FunctionDef):
            check_signature(obj, node, drop_first=False, where=name)
            checked += 1
        elif isinstance(node, ast.ClassDef):
            assert inspect.isclass(obj), name
            bases = [ast.unparse(b) for b in node.bases]
            if bases != ["NamedTuple"]:
                # Private implementation bases (shake._api._Wrapper) are not API.
                runtime_bases = [b.__name__ for b in obj.__bases__ if b is not object and not b.__name__.startswith("_")]
                stub_bases = [b.split("[")[0].split(".")[-1] for b in bases]
                assert runtime_bases == [{"Dict": "dict"}.get(b, b) for b in stub_bases], name
            else:
                assert issubclass(obj, tuple) and hasattr(obj, "_fields"), name
            members = {}
            for item in node.body:
                if isinstance(item, ast.FunctionDef) and public(item.name):
                    members[item.name] = item
                elif isinstance(item, ast.AnnAssign):
                    attr = item.target.id
                    if bases == ["NamedTuple"]:
                        continue
                    holder = samples.get(name, obj)
                    assert hasattr(holder, attr), f"{name}.{attr} is in the stub but not the module"
            if bases == ["NamedTuple"]:
                fields = [i.target.id for i in node.body if isinstance(i, ast.AnnAssign)]
                assert list(obj._fields) == fields, name
                continue
            runtime_members = {
                k for k, v in vars(obj).items()
                if public(k) and (callable(v) or isinstance(v, (property, classmethod, staticmethod)))
                and k not in ("__hash__",)
            }
            if name in NOT_CONSTRUCTIBLE:  # made by factories; the stub hides __init__
                runtime_members.discard("__init__")
                with pytest.raises(TypeError):
                    obj()
            assert set(members) == runtime_members, (name, set(members) ^ runtime_members)
            for mname, item in members.items():
                raw = inspect.getattr_static(obj, mname)
                decos = decorators(item)
                where = f"{name}.{mname}"
                if "property" in decos:
                    assert isinstance(raw, property), f"{where} should be a property"
                    checked += 1
                    continue
                if "classmethod" in decos:
                    assert isinstance(raw, classmethod), f"{where} should be a classmethod"
                    check_signature(getattr(obj, mname), item, drop_first=True, where=where)
                else:
                    assert not isinstance(raw, (property, classmethod)), where
                    check_signature(raw, item, drop_first=False, where=where)
                checked += 1
    assert checked >= 40


def numpydoc_ok(doc: str) -> bool:
    return bool(doc) and len(doc.strip().splitlines()[0]) > 0


@pytest.mark.parametrize("name", sorted(n for n in shake.__all__ if n not in ("__version__", "EXAMPLES")))
def test_docstrings(name):
    obj = getattr(shake, name)
    assert numpydoc_ok(inspect.getdoc(obj)), name
    if inspect.isfunction(obj):
        doc = inspect.getdoc(obj)
        assert "Parameters\n----------" in doc and "Returns\n-------" in doc, name
    if inspect.isclass(obj):
        for mname, raw in vars(obj).items():
            if mname.startswith("_") or mname in getattr(obj, "_fields", ()):
                continue
            target = raw.__func__ if isinstance(raw, classmethod) else raw
            doc = inspect.getdoc(target)
            assert numpydoc_ok(doc), f"{name}.{mname} has no docstring"
            if inspect.isfunction(target):
                params = [p for p in inspect.signature(target).parameters if p not in ("self", "cls")]
                assert "Returns\n-------" in doc, f"{name}.{mname}: no Returns section"
                if params:
                    assert "Parameters\n----------" in doc, f"{name}.{mname}: no Parameters section"
                    for p in params:
                        assert p in doc.split("Returns")[0], f"{name}.{mname}: parameter {p} undocumented"
