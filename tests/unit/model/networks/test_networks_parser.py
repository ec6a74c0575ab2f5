"""Parsing network expressions, error messages, layouts and inerter removal."""

import pytest

from inerter.errors import InputError
from inerter.model.networks import LAYOUTS, layout_expression, parse_network, remove_inerters


def test_parse_names_kinds_and_roundtrip():
    net = parse_network("series(k_i, parallel(K_s, series(c_s, k_m), spring(top), inerter(mass), b_s))")
    assert net.parameters == ("k_i", "K_s", "c_s", "k_m", "top", "mass", "b_s")
    assert net.kinds["top"] == "spring" and net.kinds["mass"] == "inerter" and net.kinds["K_s"] == "spring"
    assert parse_network(net.expression) == net
    assert parse_network("  parallel( k1 ,c1 )  ").expression == "parallel(k1, c1)"


def test_repeated_name_is_one_parameter():
    net = parse_network("parallel(series(k1, c1), series(k1, c1))")
    assert net.parameters == ("k1", "c1")


@pytest.mark.parametrize("text, column, fragment", [
    ("series(k1, c1", 14, "',' or ')' closing series("),
    ("parallel(k1,,c1)", 13, "a parameter name"),
    ("foo(k1)", 1, "unknown function 'foo'"),
    ("x1", 1, "cannot tell the kind"),
    ("series", 1, "needs '('"),
    ("", 1, "empty expression"),
    ("k1 c1", 4, "end of expression"),
    ("spring(series(k1))", 14, "')' closing spring("),
    ("parallel(k1, k2 + c1)", 17, "unexpected character '+'"),
    ("parallel(k1, damper(k1))", 21, "used as a damper but earlier as a spring"),
    ("parallel()", 10, "a parameter name"),
])
def test_parse_errors_say_where(text, column, fragment):
    with pytest.raises(InputError) as info:
        parse_network(text, file="car.yaml", field="front.suspension.network")
    msg = str(info.value)
    assert msg.startswith("car.yaml: front.suspension.network: bad network expression")
    assert f"at column {column}:" in msg
    assert fragment in msg
    assert "\n" not in msg


def test_parse_rejects_non_string():
    with pytest.raises(InputError, match="expected a network expression string"):
        parse_network(42)


def test_layouts():
    assert set(LAYOUTS) == {"type1", "bennett", "type2"}
    assert parse_network(layout_expression("type2")).parameters == (
        "k_i", "k_s", "c_s", "k_m", "k_m2", "c_m2", "b_s", "c_m3")
    assert layout_expression("type1", inerter=False) == "parallel(k_s, c_s)"
    assert layout_expression("bennett", inerter=False) == layout_expression("bennett")
    # conventional type 2: the whole inerter branch (top mount + friction) goes
    assert layout_expression("type2", inerter=False) == "series(k_i, parallel(k_s, series(c_s, k_m)))"
    with pytest.raises(InputError, match="unknown suspension layout 'type3'.*type1, bennett, type2"):
        layout_expression("type3")


@pytest.mark.parametrize("text, expected", [
    ("parallel(k, c, b)", "parallel(k, c)"),
    ("parallel(k, series(k2, parallel(c, b)))", "k"),        # series branch holding an inerter
    ("parallel(k, parallel(b, c_f))", "parallel(k, c_f)"),   # inerter in a parallel is dropped
    ("series(k_i, parallel(k, b))", "series(k_i, k)"),
    ("parallel(k, c)", "parallel(k, c)"),
])
def test_remove_inerters(text, expected):
    out = remove_inerters(parse_network(text))
    assert out.expression == expected
    assert not out.has_inerter


def test_remove_inerters_with_nothing_left():
    with pytest.raises(InputError, match="leaves no force path"):
        remove_inerters(parse_network("series(k, b)"))
    with pytest.raises(InputError, match="leaves no force path"):
        remove_inerters(parse_network("parallel(b1, inerter(m))"))
