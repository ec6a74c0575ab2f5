"""Virtual rig sessions for the refine tests (helpers for the tests and the bench): a type-1 car
with a linear tyre declared, and a truth that adds one effect (short sweeps, six runs, 80 Hz export)."""

import copy

from rig_sessions import small_type1_car

from inerter.config.node import ConfigNode
from inerter.rig.format import write_rig
from inerter.rig.virtual import simulate_session
from inerter.rig.virtual_config import load_session
from inerter.rig.virtual_effects import EFFECTS as TRUTH_EFFECTS
from inerter.solver.estimation.config import load_settings
from inerter.solver.refine.command import refine
from inerter.solver.refine.loop import RefineSettings

BASE = {
    "vehicle": "refine test car",
    "seed": 3,
    "rates": {"internal": "800 Hz", "export": "80 Hz"},
    "sweep": {"f_start": "0.8 Hz", "f_end": "25 Hz", "duration": "16 s"},
    **small_type1_car(),
    "setups": [
        {"id": "conventional", "inerter": False},
        {"id": "light", "values": {"front": {"b_s": "8 kg"}, "rear": {"b_s": "10 kg"}}},
        {"id": "heavy", "values": {"front": {"b_s": "25 kg"}, "rear": {"b_s": "35 kg"}}},
    ],
    "runs": [
        {"setup": "conventional", "mode": "heave", "amplitude": "5 mm"},
        {"setup": "conventional", "mode": "heave", "amplitude": "15 mm"},
        {"setup": "conventional", "mode": "pitch", "amplitude": "10 mm"},
        {"setup": "conventional", "mode": "roll", "amplitude": "10 mm"},
        {"setup": "light", "mode": "heave", "amplitude": "10 mm"},
        {"setup": "heavy", "mode": "heave", "amplitude": "10 mm"},
    ],
}
#: the virtual rig may still carry the effect names used before docs/interfaces.md fixed them
_OLD = {"unsprung_mass_from_inertance": "unsprung_mass_growth", "damper_digressive": "digressive_damper"}


def truth_name(name: str) -> str:
    return name if name in TRUTH_EFFECTS else _OLD[name]


def config(**changes) -> dict:
    cfg = copy.deepcopy(BASE)
    cfg.update(changes)
    return cfg


def write_session(path, cfg: dict) -> dict:
    sess, rep = simulate_session(load_session(ConfigNode(cfg, "<test>")))
    write_rig(path, sess, dtype="float32")
    return rep


#: the loop's defaults except two (not three) candidates cross-validated per round: the same
#: logic at less cost, for a fast suite
FAST = RefineSettings(n_scored=2)


def run_refine(rigs, settings: RefineSettings = FAST) -> dict:
    report, _ = refine([str(r) for r in rigs], load_settings(None, layout="type1", tyre="linear"), settings)
    return report
