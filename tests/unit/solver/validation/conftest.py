"""Small virtual rig sessions for the validation tests (short sweeps, low export rate)."""

import copy

import pytest
from rig_sessions import small_type1_car

from inerter.config.node import ConfigNode
from inerter.parameters.params_file import write_params
from inerter.rig.format import write_rig
from inerter.rig.virtual import simulate_session
from inerter.rig.virtual_config import load_session
from inerter.solver.estimation.config import load_settings
from inerter.solver.estimation.pipeline import estimate

BASE = {
    "vehicle": "validation test car",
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


def make_session(path, **changes):
    cfg = copy.deepcopy(BASE)
    cfg.update(changes)
    spec = load_session(ConfigNode(cfg, "<test>"))
    sess, rep = simulate_session(spec)
    write_rig(path, sess, dtype="float32")
    return rep


@pytest.fixture(scope="session")
def linear_case(tmp_path_factory):
    """A type-1, linear-tyre session, and the params file estimated from it with that model."""
    d = tmp_path_factory.mktemp("validation")
    rig = d / "rig.h5"
    truth = make_session(rig)
    res = estimate([rig], load_settings(None, layout="type1", tyre="linear"))
    params = d / "params.h5"
    write_params(params, res, summary_json="{}")
    return {"rig": rig, "params": params, "truth": truth, "result": res, "dir": d}
