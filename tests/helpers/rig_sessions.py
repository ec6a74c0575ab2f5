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
