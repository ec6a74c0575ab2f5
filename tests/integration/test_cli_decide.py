"""`inerter decide` through the CLI with a registered analytic lap simulator (the lts one is tested
in test_cli_decide_lts.py): clustering, table, chosen setup, inerter gain, failures, resume."""

import json
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from cli.main import app
from inerter.artefact import read_artefact, write_artefact, write_tree
from inerter.objectives import decide as dec
from inerter.objectives.optimise import run_optimise
from inerter.parameters.car import CarParameters

ROOT = Path(__file__).resolve().parents[2]
CAR = ROOT / "configs" / "cars" / "thesis_test_car.yaml"

OPT = """
seed: 2
design:
  front.c_s: {design: [850 N*s/m, 3500 N*s/m], doe: [750 N*s/m, 4000 N*s/m]}
  rear.c_s:  {design: [850 N*s/m, 3500 N*s/m], doe: [750 N*s/m, 4000 N*s/m]}
  rear.b_s:  {design: [1 kg, 40 kg], doe: [0 kg, 45 kg]}
objectives: {frequency: {points: 60}}
doe: {points: [12, 12, 14], validation: 5, kriging_starts: 1}
nsga: {population: 16, generations: 4}
sqp: {maxiter: 5}
"""


def analytic_lap(payload):
    """Lap time from the setup: a bowl in front damping plus a small inertance bonus; raises on a
    rear damper above 3400 N s/m (a failed simulation)."""
    car = CarParameters.from_tree(payload["car"])
    fl, rl = car.corners["FL"].network.values, car.corners["RL"].network.values
    if rl["c_s"] > 3400:
        raise RuntimeError("solver diverged")
    t = 85.0 + ((fl["c_s"] - 2000.0) / 1000.0) ** 2 - 0.01 * rl.get("b_s", 0.0)
    s = np.linspace(0.0, 1000.0, 101)
    return dec.pack_trace(t, s, 60.0 - 0.1 * t + np.sin(s / 100.0))


@pytest.fixture(scope="module")
def pareto(tmp_path_factory):
    d = tmp_path_factory.mktemp("dec")
    car = CarParameters.load(CAR)
    params = d / "params.h5"
    write_artefact(params, "inerter-params/1", lambda h5: write_tree(h5.create_group("car"), car.to_tree()))
    (d / "opt.yaml").write_text(OPT)
    run_optimise(d / "opt.yaml", params, d / "pareto.h5")
    return d, d / "pareto.h5"


@pytest.fixture()
def sim(monkeypatch):
    monkeypatch.setitem(dec.LAP_SIMULATORS, "analytic", analytic_lap)


def _cfg(d, text):
    p = d / "decide.yaml"
    p.write_text(text)
    return p


def test_json_equals_library(pareto, sim, tmp_path):
    d, par = pareto
    cfg = _cfg(tmp_path, "simulator: analytic\ncandidates: 4\ncluster: kmeans\nseed: 3\n")
    out = tmp_path / "dec.h5"
    res = CliRunner().invoke(app, ["decide", str(cfg), str(par), "-o", str(out), "--json"])
    assert res.exit_code == 0, res.output
    rep = json.loads(res.stdout)
    lib = json.loads(json.dumps(dec.run_decide(cfg, par, tmp_path / "lib.h5")))
    for r in (rep, lib):
        r.pop("wall_time_s"), r.pop("output")
    assert rep == lib
    for lay in ("conventional", "inerter"):
        L = rep["layouts"][lay]
        laps = [c["lap_time_s"] for c in L["candidates"] if c["lap_time_s"] is not None]
        assert 1 <= len(L["candidates"]) <= 4
        assert L["chosen"]["lap_time_s"] == min(laps)
        # the analytic lap time of the chosen setup, recomputed from its variables
        v = L["chosen"]["variables"]
        expect = 85.0 + ((v["front.c_s"] - 2000.0) / 1000.0) ** 2 - 0.01 * v.get("rear.b_s", 0.0)
        assert L["chosen"]["lap_time_s"] == pytest.approx(expect, rel=1e-12)
        assert set(L["chosen"]["objectives"]) == {"J1", "J2", "J3", "S1", "S2", "S3"}
    gain = (
        rep["layouts"]["conventional"]["chosen"]["lap_time_s"]
        - rep["layouts"]["inerter"]["chosen"]["lap_time_s"]
    )
    assert rep["inerter_gain_s"] == pytest.approx(gain)
    with read_artefact(out, "inerter-decision/1") as h5:
        assert json.loads(h5.attrs["summary"])["inerter_gain_s"] == pytest.approx(gain)
        assert h5["layouts/inerter/best_trace/v"].shape == (101,)


def test_table_and_plots(pareto, sim, tmp_path):
    d, par = pareto
    cfg = _cfg(tmp_path, "simulator: analytic\ncandidates: 3\ncluster: maxmin\n")
    res = CliRunner().invoke(
        app, ["decide", str(cfg), str(par), "-o", str(tmp_path / "o.h5"), "--plots", str(tmp_path / "pl")]
    )
    assert res.exit_code == 0, res.output
    assert "Table 7-11" in res.stdout and "gain of inerters" in res.stdout
    assert {p.name for p in (tmp_path / "pl").iterdir()} == {
        "decision_candidates.png",
        "decision_lap_times.png",
        "decision_speed_trace.png",
    }


def test_failed_lap_recorded_and_resume(pareto, sim, tmp_path, monkeypatch):
    d, par = pareto
    cfg = _cfg(tmp_path, "simulator: analytic\ncandidates: 6\ncluster: maxmin\n")
    out = tmp_path / "o.h5"
    ref = dec.run_decide(cfg, par, tmp_path / "ref.h5")
    from inerter.solver.optimiser.checkpoint import Checkpoint

    orig = Checkpoint.record
    n = {"k": 0}

    def dying(self, batch, o):
        orig(self, batch, o)
        n["k"] += 1
        if n["k"] == 4:
            raise KeyboardInterrupt

    monkeypatch.setattr(Checkpoint, "record", dying)
    assert CliRunner().invoke(app, ["decide", str(cfg), str(par), "-o", str(out)]).exit_code == 130
    monkeypatch.setattr(Checkpoint, "record", orig)
    calls = {"n": 0}

    def counting(payload):
        calls["n"] += 1
        return analytic_lap(payload)

    monkeypatch.setitem(dec.LAP_SIMULATORS, "analytic", counting)
    res = CliRunner().invoke(app, ["decide", str(cfg), str(par), "-o", str(out), "--resume", "--json"])
    assert res.exit_code == 0, res.output
    rep = json.loads(res.stdout)
    total = sum(len(L["candidates"]) for L in rep["layouts"].values())
    assert calls["n"] == total - 4  # nothing finished was redone
    assert rep["layouts"] == json.loads(json.dumps(ref["layouts"]))
    failed = sum(L["failed_laps"] for L in rep["layouts"].values())
    rear = [c["variables"]["rear.c_s"] for L in rep["layouts"].values() for c in L["candidates"]]
    assert failed == sum(r > 3400 for r in rear)


def test_bad_inputs(pareto, tmp_path):
    d, par = pareto
    res = CliRunner().invoke(
        app, ["decide", str(_cfg(tmp_path, "candidates: 0\n")), str(par), "-o", str(tmp_path / "o.h5")]
    )
    assert res.exit_code == 2 and "candidates" in res.stderr and len(res.stderr.strip().splitlines()) == 1
    res = CliRunner().invoke(
        app, ["decide", str(_cfg(tmp_path, "lts: {method: qss}\n")), str(par), "-o", str(tmp_path / "o.h5")]
    )
    assert res.exit_code == 2 and "lts.config" in res.stderr
    res = CliRunner().invoke(
        app,
        [
            "decide",
            str(_cfg(tmp_path, "simulator: analytic\n")),
            str(d / "params.h5"),
            "-o",
            str(tmp_path / "o.h5"),
        ],
    )
    assert res.exit_code == 2 and "simulator" in res.stderr  # not registered outside the fixture


def test_unknown_layout(pareto, sim, tmp_path):
    d, par = pareto
    res = CliRunner().invoke(
        app,
        [
            "decide",
            str(_cfg(tmp_path, "layouts: [sport]\nsimulator: analytic\n")),
            str(par),
            "-o",
            str(tmp_path / "o.h5"),
        ],
    )
    assert res.exit_code == 2 and "sport" in res.stderr and "conventional" in res.stderr


def always_fails(payload):
    raise RuntimeError("no convergence")


def test_all_laps_failed_exit_1(pareto, monkeypatch, tmp_path):
    d, par = pareto
    monkeypatch.setitem(dec.LAP_SIMULATORS, "broken", always_fails)
    cfg = _cfg(tmp_path, "simulator: broken\ncandidates: 2\nretries: 0\n")
    res = CliRunner().invoke(app, ["decide", str(cfg), str(par), "-o", str(tmp_path / "o.h5"), "--json"])
    assert res.exit_code == 1                     # the analysis failed; the artefact still records it
    rep = json.loads(res.stdout)
    assert rep["ok"] is False and rep["inerter_gain_s"] is None
    for L in rep["layouts"].values():
        assert L["chosen"] is None and L["failed_laps"] == len(L["candidates"])
        assert "no convergence" in L["errors"][0]
    assert all(r["conventional"] is None for r in rep["table_7_11"]["rows"])
