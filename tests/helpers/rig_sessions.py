"""Virtual rig session configs for tests (the shipped thesis session, shortened)."""

from pathlib import Path

import yaml

THESIS = Path(__file__).resolve().parents[2] / "configs" / "rig" / "thesis_session.yaml"


def short_config(seed=1, duration="8 s", runs=None, **over):
    """The shipped thesis session with short sweeps and few runs (fast tests)."""
    cfg = yaml.safe_load(THESIS.read_text())
    cfg["seed"] = seed
    cfg["sweep"]["duration"] = duration
    cfg["runs"] = runs or [
        {"setup": "conventional", "mode": "heave", "amplitude": "25 mm"},
        {"setup": "setup5", "mode": "heave", "amplitude": "35 mm"},
    ]
    cfg.update(over)
    return cfg


#: The small type-1 test car of the validate/refine tests: body, tyres and suspension of a
#: thesis-like car (Tables 5-7, 5-8) in virtual-rig session form.
SMALL_TYPE1_CAR = {
    "car": {
        "sprung_mass": "250 kg",
        "pitch_inertia": "30.5 kg*m^2",
        "roll_inertia": "28 kg*m^2",
        "wheelbase": "1565 mm",
        "front_weight_distribution": 0.505,
        "track_front": "1320 mm",
        "track_rear": "1210 mm",
        "unsprung_mass": {"front": "14 kg", "rear": "15 kg"},
        "installation_ratio": {"front": 1.52, "rear": 1.57},
        "tyre": {
            "model": "linear",
            "front": {"k_t": "190 N/mm", "c_t": "250 N*s/m"},
            "rear": {"k_t": "185 N/mm", "c_t": "300 N*s/m"},
        },
    },
    "suspension": {
        "network": "type1",
        "front": {"k_s": "38 N/mm", "c_s": "1200 N*s/m", "b_s": "8.6 kg"},
        "rear": {"k_s": "35.5 N/mm", "c_s": "1180 N*s/m", "b_s": "11.5 kg"},
    },
}


def small_type1_car():
    """A fresh copy of :data:`SMALL_TYPE1_CAR` (``car`` and ``suspension`` keys of a session)."""
    import copy

    return copy.deepcopy(SMALL_TYPE1_CAR)


#: An exponential vertical tyre (eq. 5.7-5.8) with Table 5-8-like values [SI; b in 1/m, n in s/m].
EXP_TYRE = {
    "model": "exponential",
    "front": {
        "a": "171000 N/m",
        "b": 1250,
        "k_t0": "195000 N/m",
        "d": "3850 N*s/m",
        "n": 45,
        "c_t0": "200 N*s/m",
    },
    "rear": {
        "a": "178000 N/m",
        "b": 1200,
        "k_t0": "185000 N/m",
        "d": "4100 N*s/m",
        "n": 50,
        "c_t0": "350 N*s/m",
    },
}
