"""Config loading: unit strings, ranges, unknown keys, one-line errors naming file and key."""

import pytest

from inerter.config import ConfigNode, load_yaml, to_si
from inerter.errors import InputError


def test_unit_strings_convert_to_si():
    assert to_si("38 N/mm", "N/m") == pytest.approx(38000.0)
    assert to_si("500 lbf/in", "N/m") == pytest.approx(87563.4, rel=1e-5)
    assert to_si("1.26 kg*cm^2", "kg*m^2") == pytest.approx(1.26e-4)
    assert to_si(12, "kg") == 12.0


@pytest.mark.parametrize("value", ["20 N", "abc", True, float("nan"), [1]])
def test_bad_quantities_raise_input_error(value):
    with pytest.raises(InputError):
        to_si(value, "N/m", file="car.yaml", field="k_s")


def test_error_line_names_file_field_expected(tmp_path):
    p = tmp_path / "car.yaml"
    p.write_text("mass:\n  sprung: '-3 kg'\n")
    node, _ = load_yaml(p)
    with pytest.raises(InputError) as exc:
        node.sub("mass").quantity("sprung", "kg", min=0)
    msg = str(exc.value)
    assert str(p) in msg and "mass.sprung" in msg and "expected >= 0 kg" in msg
    assert "\n" not in msg


def test_unknown_key_is_an_error(tmp_path):
    p = tmp_path / "c.yaml"
    p.write_text("mass: 1\nmas: 2\n")
    node, _ = load_yaml(p)
    node.quantity("mass", "kg")
    with pytest.raises(InputError, match="mas: unknown key"):
        node.done()


def test_missing_and_wrong_type():
    n = ConfigNode({"a": "x", "n": 1.5, "s": 3}, "f.yaml")
    with pytest.raises(InputError, match="missing required key"):
        n.quantity("b", "m")
    with pytest.raises(InputError, match="expected an integer"):
        n.integer("n")
    with pytest.raises(InputError, match="expected a string"):
        n.string("s")
    with pytest.raises(InputError, match="expected one of"):
        n.string("a", choices=["y", "z"])


def test_invalid_yaml_and_missing_file(tmp_path):
    p = tmp_path / "bad.yaml"
    p.write_text("a: [1, 2\n")
    with pytest.raises(InputError, match="invalid YAML"):
        load_yaml(p)
    with pytest.raises(InputError, match="file not found"):
        load_yaml(tmp_path / "none.yaml")


def test_quantities_list_and_broadcast():
    n = ConfigNode({"w": ["100 kg", 101, 102, 103], "ir": 1.5}, "f.yaml")
    assert n.quantities("w", "kg", length=4) == [100, 101, 102, 103]
    assert n.quantities("ir", "1", length=4) == [1.5] * 4
    with pytest.raises(InputError, match="expected 3 values"):
        n.quantities("w", "kg", length=3)
