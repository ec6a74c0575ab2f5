"""Meta-test: the public API of networks and tyres is documented (python-control style)."""

import inspect

import pytest

import inerter.model.networks as networks
import inerter.model.tyres as tyres

PUBLIC = [getattr(networks, n) for n in networks.__all__] + [getattr(tyres, n) for n in tyres.__all__]


@pytest.mark.parametrize("obj", [o for o in PUBLIC if callable(o)], ids=lambda o: o.__name__)
def test_public_callables_have_docstrings(obj):
    assert inspect.getdoc(obj), obj
    if inspect.isclass(obj):
        for name, member in vars(obj).items():
            if name.startswith("_"):
                continue
            target = getattr(member, "fget", None) or getattr(member, "func", None) or member
            if callable(target):
                assert inspect.getdoc(target), f"{obj.__name__}.{name}"
