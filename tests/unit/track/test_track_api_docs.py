"""Meta-test: every public function of the track package and level 1 documents its parameters."""

import inspect

import pytest

import inerter.solver.ocp.line as line
import inerter.track as track
import inerter.track.road as road
import inerter.track.sections as sections


def _public():
    for mod in (track, line, road, sections):
        names = getattr(mod, "__all__", None) or [n for n in vars(mod) if not n.startswith("_")]
        for name in names:
            obj = getattr(mod, name)
            if inspect.isfunction(obj) and obj.__module__.startswith(MINE):
                yield f"{obj.__module__}.{name}", obj
            elif inspect.isclass(obj) and obj.__module__.startswith(MINE):
                for meth_name, meth in vars(obj).items():
                    if inspect.isfunction(meth) and not meth_name.startswith("_"):
                        yield f"{obj.__module__}.{name}.{meth_name}", meth


MINE = ("inerter.track", "inerter.solver.ocp.line")
CASES = sorted(dict(_public()).items())


@pytest.mark.parametrize("name, func", CASES, ids=[c[0] for c in CASES])
def test_parameters_are_documented(name, func):
    doc = inspect.getdoc(func) or ""
    assert doc, f"{name} has no docstring"
    params = [p for p in inspect.signature(func).parameters if p not in ("self", "cls")]
    params = [p for p in params if inspect.signature(func).parameters[p].kind
              not in (inspect.Parameter.VAR_KEYWORD, inspect.Parameter.VAR_POSITIONAL)]
    # a one-line docstring may name its parameters in prose; longer ones list them
    missing = [p for p in params if p not in doc]
    assert not missing, f"{name}: undocumented parameters {missing}"
