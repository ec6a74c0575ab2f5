"""validate simulates the sprung submass and digressive damper of a parameter file: on a
virtual session whose truth has both (the rig's independent implementation), the car with
the true effects validates better than the same car without them."""

import copy
import dataclasses

import numpy as np
import pytest
from rig_sessions import small_type1_car

from inerter.config.node import ConfigNode
from inerter.parameters.car import DigressiveDamper, NetworkSpec, SprungSubmass
from inerter.parameters.params_file import read_params, write_params
from inerter.rig.format import read_rig, write_rig
from inerter.rig.virtual import simulate_session
from inerter.rig.virtual_config import load_session
from inerter.solver.estimation.config import load_settings
from inerter.solver.estimation.pipeline import estimate
from inerter.solver.validation.compare import build_report, validate_session

# a small type-1 session (short sweeps, 80 Hz export), as the validation conftest's BASE
BASE = {
    "vehicle": "validation effects car",
    "seed": 11,
    "rates": {"internal": "800 Hz", "export": "80 Hz"},
    "sweep": {"f_start": "0.8 Hz", "f_end": "25 Hz", "duration": "14 s"},
    **small_type1_car(),
    "setups": [
        {"id": "conventional", "inerter": False},
        {"id": "setup1", "values": {"front": {"b_s": "8.6 kg"}, "rear": {"b_s": "11.5 kg"}}},
    ],
    "runs": [
        {"setup": "conventional", "mode": "heave", "amplitude": "10 mm"},
        {"setup": "conventional", "mode": "pitch", "amplitude": "10 mm"},
        {"setup": "conventional", "mode": "roll", "amplitude": "10 mm"},
        {"setup": "setup1", "mode": "heave", "amplitude": "12 mm"},
    ],
}
SUB = {"mass": 20.0, "stiffness": 20.0 * (2 * np.pi * 11.0) ** 2, "damping": 150.0}
KNEE, C_HIGH = 0.04, 400.0
TRUTH = {
    "front": {"k_s": 38000.0, "c_s": 1200.0, "b_s": 8.6},
    "rear": {"k_s": 35500.0, "c_s": 1180.0, "b_s": 11.5},
}


@pytest.fixture(scope="module")
def effects_case(tmp_path_factory):
    d = tmp_path_factory.mktemp("validation_effects")
    cfg = copy.deepcopy(BASE)
    cfg["effects"] = {
        "sprung_submass": {
            "mass": f"{SUB['mass']} kg",
            "stiffness": SUB["stiffness"],
            "damping": SUB["damping"],
        },
        "damper_digressive": {
            "knee_velocity": {"front": KNEE, "rear": KNEE},
            "high_speed_rate": {"front": C_HIGH, "rear": C_HIGH},
        },
    }
    sess, _ = simulate_session(load_session(ConfigNode(cfg, "<test>")))
    rig = write_rig(d / "rig.h5", sess, dtype="float32")
    res = estimate([rig], load_settings(None, layout="type1", tyre="linear"))
    params = d / "params.h5"
    write_params(params, res, summary_json="{}")
    return read_params(params), read_rig(rig)


def _truth_cars(pf, effects: bool):
    """The estimate's masses, geometry and tyres with the truth networks (and effects)."""
    cars = {}
    for sid, car in pf.cars.items():
        corners = {}
        for cn, c in car.corners.items():
            vals = TRUTH["front" if cn[0] == "F" else "rear"]
            spec = NetworkSpec(c.network.expression, {k: vals[k] for k in c.network.values})
            dig = DigressiveDamper(vals["c_s"], KNEE, C_HIGH) if effects else None
            corners[cn] = dataclasses.replace(c, network=spec, digressive=dig)
        cars[sid] = car.replace(
            corners=corners,
            pitch_inertia=30.5,  # the truth's body (the submass sits at the CoG: nothing to add)
            roll_inertia=28.0,
            sprung_submass=SprungSubmass(**SUB) if effects else None,
        )
    summary = {**pf.summary, "effects_added": ["sprung_submass", "damper_digressive"]}
    return dataclasses.replace(pf, cars=cars, summary=summary)


def test_effects_are_simulated_and_explain_the_rig(effects_case):
    pf, sess = effects_case
    with_fx = validate_session(_truth_cars(pf, True), sess)
    without = validate_session(_truth_cars(pf, False), sess)
    assert with_fx.report["effects_not_simulated"] == []
    assert without.report["effects_not_simulated"] == ["sprung_submass", "damper_digressive"]
    e_with, e_without = with_fx.report["overall_error_band"], without.report["overall_error_band"]
    # the true model leaves noise and estimator error only; without the 11 Hz submass and
    # the bilinear damper the body response near the body and submass modes is wrong
    assert e_with < 0.6 * e_without, (e_with, e_without)
    body = [k for k in with_fx.report["table_band"] if "Body Acc" in k]
    for row in body:
        w = np.mean(list(with_fx.report["table_band"][row].values()))
        wo = np.mean(list(without.report["table_band"][row].values()))
        assert w < wo, (row, w, wo)


def test_effects_not_simulated_for_older_files(effects_case):
    pf, _ = effects_case
    old = dataclasses.replace(pf, summary={"effects_added": ["damper_top_mount", "sprung_submass"]})
    assert build_report([], (0.5, 20.0), old)["effects_not_simulated"] == ["sprung_submass"]
