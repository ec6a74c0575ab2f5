"""CLI: ``inerter rig simulate`` --json equals the library; the file is valid inerter-rig/1;
--seed changes the noise only; bad config exits 2 with one line and no file."""

import json

import numpy as np
import pytest
import yaml
from rig_sessions import short_config
from typer.testing import CliRunner

from cli.main import app
from inerter.rig.format import read_rig
from inerter.rig.virtual_command import run_simulate

runner = CliRunner()
RUNS = [
    {"setup": "setup4", "mode": "warp", "amplitude": "8 mm", "duration": "4 s"},
    {"setup": "conventional", "mode": "heave", "amplitude": "20 mm", "duration": "4 s"},
]


def _config(d, **change):
    change.setdefault("rates", {"internal": "1000 Hz", "export": "125 Hz"})
    cfg = short_config(seed=21, runs=RUNS, **change)
    p = d / "session.yaml"
    p.write_text(yaml.safe_dump(cfg))
    return p


def test_json_equals_library_and_file_is_valid(tmp_path):
    cfg = _config(tmp_path)
    out = tmp_path / "rig.h5"
    r = runner.invoke(app, ["rig", "simulate", str(cfg), "-o", str(out), "--json"])
    assert r.exit_code == 0, r.output
    rep = json.loads(r.stdout)
    lib = run_simulate(cfg, tmp_path / "lib.h5")
    assert rep["static"]["unsprung_mass_kg"] == pytest.approx(lib["static"]["unsprung_mass_kg"], rel=1e-12)
    assert rep["liftoff"] == lib["liftoff"] and rep["truth"] == json.loads(json.dumps(lib["truth"]))
    a, b = read_rig(out), read_rig(tmp_path / "lib.h5")
    assert list(a.runs) == ["r01_setup4_warp_8mm", "r02_conventional_heave_20mm"]
    assert np.array_equal(
        a.runs["r01_setup4_warp_8mm"].signals["pad_load"], b.runs["r01_setup4_warp_8mm"].signals["pad_load"]
    )
    assert a.setups["setup4"].inerter_fitted and not a.setups["conventional"].inerter_fitted
    s = runner.invoke(
        app, ["rig", "simulate", str(cfg), "-o", str(tmp_path / "s.h5"), "--seed", "22", "--json"]
    )
    assert s.exit_code == 0, s.output
    c = read_rig(tmp_path / "s.h5")
    x, y = a.runs["r01_setup4_warp_8mm"].signals["hub_acc"], c.runs["r01_setup4_warp_8mm"].signals["hub_acc"]
    assert not np.array_equal(x, y)
    assert np.std(x - y) < 0.2  # same motion, different noise (0.05 m/s^2 per sensor)


@pytest.mark.parametrize(
    "change, needle",
    [
        ({"car": {"sprung_mass": "250 kg"}}, "car.pitch_inertia"),
        ({"noise": {"hub_acc": "-1 m/s^2"}}, "noise.hub_acc"),
        ({"suspension": {"network": "series(k_s", "front": {}, "rear": {}}}, "suspension.network"),
        ({"rates": {"internal": "1000 Hz", "export": "300 Hz"}}, "rates.internal"),
    ],
)
def test_bad_config_exits_2_one_line_no_file(tmp_path, change, needle):
    cfg = _config(tmp_path, **change)
    out = tmp_path / "rig.h5"
    r = runner.invoke(app, ["rig", "simulate", str(cfg), "-o", str(out)])
    assert r.exit_code == 2, r.output
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and needle in lines[0] and "session.yaml" in lines[0], r.stderr
    assert not out.exists()
