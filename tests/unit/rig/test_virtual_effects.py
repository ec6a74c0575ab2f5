"""Truth-model effects registry: canonical network rewrites and config errors."""

import numpy as np
import pytest

from inerter.config.node import ConfigNode
from inerter.errors import InputError
from inerter.model.networks import layout_expression, parse_network
from inerter.rig.virtual_effects import EFFECTS, TruthSpec, bilinear_excess, load_effects


def _ax(v):
    return {"front": v, "rear": v}


def test_type1_plus_parasitic_effects_is_type2_in_any_config_order():
    cfg = {
        "inerter_friction": {"c_m3": _ax(300)},
        "installation_stiffness": {"k_i": _ax(1.2e6)},
        "inerter_compliance": {"k_m2": _ax(1.8e5), "c_m2": _ax(380)},
        "damper_top_mount": {"k_m": _ax(2.2e5)},
    }
    spec = TruthSpec(layout_expression("type1"), {"front": {}, "rear": {}})
    for eff in load_effects(ConfigNode(cfg, "t.yaml", "effects")):
        eff.apply(spec)
    assert parse_network(spec.expression).expression == parse_network(layout_expression("type2")).expression
    assert spec.installation_spring == "k_i" and spec.values["rear"]["c_m3"] == 300


def test_unknown_and_duplicate_effects_are_input_errors():
    with pytest.raises(InputError, match="unknown effect"):
        load_effects(ConfigNode({"warp_drive": {}}, "t.yaml", "effects"))
    spec = TruthSpec(layout_expression("type2"), {"front": {}, "rear": {}})
    eff = load_effects(ConfigNode({"damper_top_mount": {"k_m": _ax(1e5)}}, "t.yaml", "effects"))[0]
    with pytest.raises(InputError, match="already has"):
        eff.apply(spec)
    assert set(EFFECTS) >= {
        "installation_stiffness",
        "damper_top_mount",
        "inerter_compliance",
        "inerter_friction",
        "unsprung_mass_from_inertance",
        "sprung_submass",
        "damper_digressive",
        "tyre_nonlinear",
    }


def test_bilinear_excess_is_zero_below_knee_and_linear_above():
    v = np.array([-0.3, -0.05, 0.0, 0.05, 0.3])
    out = bilinear_excess(v, 1200.0, 0.1, 400.0)
    assert np.allclose(out, [0.2 * 800, 0, 0, 0, -0.2 * 800])


def test_shipped_effects_session_is_type2_with_the_plain_session_values():
    from pathlib import Path

    from inerter.config.node import load_yaml
    from inerter.rig.virtual_config import load_session

    cfg = Path(__file__).resolve().parents[3] / "configs" / "rig"
    plain = load_session(load_yaml(cfg / "thesis_session.yaml")[0])
    fx = load_session(load_yaml(cfg / "thesis_effects_session.yaml")[0])
    assert parse_network(fx.spec.expression).expression == parse_network(plain.spec.expression).expression
    assert fx.spec.values == plain.spec.values
    assert fx.spec.installation_spring == "k_i" and fx.spec.submass["mass"] == 30.0
    assert fx.tyres["rear"].as_dict() == plain.tyres["rear"].as_dict()  # Table 5-8 either way
