"""The type stubs (pvc/_pvc.pyi) say what the runtime does: every function and constructor
has the runtime's parameters (names, kinds, defaults), and the defaults the docs state are the
ones the library uses (``pvc.defaults()``, read from the Rust ``Default``s)."""
import ast
import inspect
import pathlib
import re

import pytest

import pvc

ROOT = pathlib.Path(__file__).resolve().parents[2]
STUBS = ROOT / "crates" / "pvc-py" / "python" / "pvc" / "_pvc.pyi"


def _stub_functions():
    """(qualified name, ast.FunctionDef) of every top-level function and every __init__."""
    tree = ast.parse(STUBS.read_text())
    for node in tree.body:
        if isinstance(node, ast.FunctionDef):
            yield node.name, node
        elif isinstance(node, ast.ClassDef):
            for item in node.body:
                if isinstance(item, ast.FunctionDef) and item.name == "__init__":
                    yield node.name, item


def _params(fn):
    """[(name, kind, default or inspect._empty)] of a stub, `self` left out."""
    a = fn.args
    out = []
    positional = a.posonlyargs + a.args
    defaults = [inspect.Parameter.empty] * (len(positional) - len(a.defaults)) + [
        ast.literal_eval(d) for d in a.defaults
    ]
    for arg, d in zip(positional, defaults):
        if arg.arg != "self":
            out.append((arg.arg, "positional", d))
    if a.vararg:
        out.append((a.vararg.arg, "var_positional", inspect.Parameter.empty))
    for arg, d in zip(a.kwonlyargs, a.kw_defaults):
        out.append((arg.arg, "keyword_only", inspect.Parameter.empty if d is None else ast.literal_eval(d)))
    if a.kwarg:
        out.append((a.kwarg.arg, "var_keyword", inspect.Parameter.empty))
    return out


KINDS = {
    inspect.Parameter.POSITIONAL_ONLY: "positional",
    inspect.Parameter.POSITIONAL_OR_KEYWORD: "positional",
    inspect.Parameter.VAR_POSITIONAL: "var_positional",
    inspect.Parameter.KEYWORD_ONLY: "keyword_only",
    inspect.Parameter.VAR_KEYWORD: "var_keyword",
}


def _runtime_params(obj):
    sig = inspect.signature(obj)
    return [(p.name, KINDS[p.kind], p.default) for p in sig.parameters.values() if p.name != "self"]


def _agree(stub, runtime):
    """Same names, kinds and defaults; pyo3 renders a default it cannot spell (a `Some(..)`)
    as `...`, which then matches any stub default."""
    if len(stub) != len(runtime):
        return False
    return all(s[:2] == r[:2] and (r[2] is Ellipsis or s[2] == r[2]) for s, r in zip(stub, runtime))


# the calls whose signatures carry the defaults: they must be checkable
REQUIRED = {"solve", "simulate", "load_problem", "defaults", "Smoothing", "Pvc"}


def test_every_stub_signature_is_the_runtime_signature():
    compared = set()
    for name, fn in _stub_functions():
        obj = getattr(pvc, name, None)
        assert obj is not None, f"the stubs declare {name}, the module has no such name"
        try:
            runtime = _runtime_params(obj)
        except (ValueError, TypeError):
            assert name not in REQUIRED, f"{name}: no runtime signature to check"
            continue
        assert _agree(_params(fn), runtime), f"{name}: stub {_params(fn)} != runtime {runtime}"
        compared.add(name)
    assert REQUIRED <= compared, f"not compared: {REQUIRED - compared}"


def _documented_defaults():
    text = (ROOT / "docs" / "problem-format.md").read_text().split("## Defaults")[1].split("\n## ")[0]
    rows = re.findall(r"^\| `([^`]+)` \| ([^|]+) \|$", text, flags=re.M)
    return {k: v.strip() for k, v in rows}


def _same(value, text):
    if value is None:
        return text == "none"
    if isinstance(value, bool):
        return text == str(value).lower()
    if isinstance(value, str):
        return text == value
    return float(text) == value


def test_documented_defaults_are_the_values_in_use():
    doc, lib = _documented_defaults(), pvc.defaults()
    assert len(lib) > 30
    assert set(doc) == set(lib)
    for key, value in lib.items():
        assert _same(value, doc[key]), f"{key}: documented {doc[key]}, in use {value}"


@pytest.fixture(scope="module")
def spline():
    return pvc.Spline.through_waypoints([[0.0, 0.0], [0.5, 0.3], [1.0, 0.0]])


def test_arguments_left_out_take_the_rust_defaults(spline):
    d = pvc.defaults()
    s = pvc.Smoothing()
    assert (s.epsilon, s.weight_acceleration, s.weight_input, s.max_iterations) == (
        d["smoothing.time_slack"],
        d["smoothing.weight_acceleration"],
        d["smoothing.weight_input"],
        d["smoothing.max_iterations"],
    )
    limits = pvc.VelocityLimits([1.0, 1.0]), pvc.AccelerationLimits([2.0, 2.0])
    r = pvc.solve(spline, *limits, refinement=False)
    assert r.intervals == d["grid.intervals"]
    assert r.backend == "reachability"  # grid.backend "auto" picks the sweep for these limits
    p = pvc.Pvc(r)
    assert p.h == d["simulate.pvc.h"]
