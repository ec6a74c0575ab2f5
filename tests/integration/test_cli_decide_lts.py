"""`inerter decide` with the real lts stage (QSS on a short test track): the lap of every
candidate equals what `inerter lts` computes for the same config."""

import json
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from cli.main import app
from inerter.artefact import write_artefact, write_tree
from inerter.objectives.optimise import run_optimise
from inerter.parameters.car import CarParameters

ROOT = Path(__file__).resolve().parents[2]

OPT = """
seed: 5
design:
  front.c_s: {design: [850 N*s/m, 3500 N*s/m], doe: [750 N*s/m, 4000 N*s/m]}
  rear.b_s:  {design: [1 kg, 40 kg], doe: [0 kg, 45 kg]}
objectives: {frequency: {points: 40}}
doe: {points: [10, 10, 10], validation: 4, kriging_starts: 1}
nsga: {population: 10, generations: 2}
sqp: {enabled: false}
"""


@pytest.fixture(scope="module")
def setup(tmp_path_factory):
    d = tmp_path_factory.mktemp("declts")
    car = CarParameters.load(ROOT / "configs" / "cars" / "thesis_test_car.yaml")
    params = d / "params.h5"
    write_artefact(params, "inerter-params/1", lambda h5: write_tree(h5.create_group("car"), car.to_tree()))
    (d / "opt.yaml").write_text(OPT)
    run_optimise(d / "opt.yaml", params, d / "pareto.h5")
    lts = d / "lts.yaml"
    lts.write_text(
        f"car: {ROOT / 'configs' / 'cars' / 'generic_formula.yaml'}\n"
        f"track: {ROOT / 'tracks' / 'hairpin.yaml'}\nmethod: qss\nstep: 5 m\n"
    )
    dec = d / "decide.yaml"
    dec.write_text(f"candidates: 2\ncluster: maxmin\nlts: {{config: {lts}, method: qss}}\n")
    return d, params, lts, dec


def test_decide_qss_equals_lts(setup):
    d, params, lts, dec = setup
    res = CliRunner().invoke(
        app, ["decide", str(dec), str(d / "pareto.h5"), "-o", str(d / "dec.h5"), "--json"]
    )
    assert res.exit_code == 0, res.output
    rep = json.loads(res.stdout)
    from inerter.solver.ocp.lap import run_lts

    ref = run_lts(lts, output=d / "lap.h5", params=params, progress=False)
    for L in rep["layouts"].values():
        for c in L["candidates"]:
            # QSS is quasi-static: it takes only the ride set's static (heave) rates, which dampers
            # and inerters do not change, so every candidate's lap is the lts stage's lap for this
            # config up to round-off in those rates (measured 6e-12 relative)
            assert c["lap_time_s"] == pytest.approx(ref["lap_time_s"], rel=1e-9)
    assert rep["inerter_gain_s"] == pytest.approx(0.0, abs=1e-9)
    assert np.isfinite(rep["layouts"]["inerter"]["chosen"]["lap_time_s"])


def test_bad_lts_config_exit_2(setup, tmp_path):
    d, params, lts, dec = setup
    bad = tmp_path / "lts.yaml"
    bad.write_text(
        f"car: {ROOT / 'configs' / 'cars' / 'nope.yaml'}\ntrack: {ROOT / 'tracks' / 'hairpin.yaml'}\n"
    )
    cfg = tmp_path / "d.yaml"
    cfg.write_text(f"lts: {{config: {bad}}}\n")
    res = CliRunner().invoke(app, ["decide", str(cfg), str(d / "pareto.h5"), "-o", str(tmp_path / "o.h5")])
    assert res.exit_code == 2 and "car" in res.stderr and len(res.stderr.strip().splitlines()) == 1


def test_lts_config_path_is_relative_to_the_decide_config(tmp_path, monkeypatch):
    # A decide config's lts path resolves from the config file's folder (as lts configs resolve
    # their car and track), so the shipped configs work from any working directory.
    from pathlib import Path

    from inerter.config import load_yaml
    from inerter.objectives.decide import load_decide_config

    repo = Path(__file__).resolve().parents[2]
    monkeypatch.chdir(tmp_path)
    node, _ = load_yaml(repo / "configs" / "decide" / "demo.yaml")
    cfg = load_decide_config(node, (repo / "configs" / "decide").resolve())
    shipped = repo / "configs" / "lts" / "demo_bahrain_qss_ride.yaml"
    assert Path(cfg["lts_config"]).resolve() == shipped.resolve()
    assert Path(cfg["lts_config"]).exists()


def _fake_mloa(monkeypatch, calls, *, converged, fresh_penalty=0.0, shift_x0=False):
    """Replace the MLOA by a fake whose lap time grows with the front damping (plus
    ``fresh_penalty`` when started afresh); every call is appended to ``calls``."""
    import inerter.solver.ocp.mloa as mloa

    def fake_solve(car, track, settings, ride=None, road=None, progress=True, *, lines=None, v_ref=None,
                   warm=None):
        c_s = float(ride.corners["FL"].network.values["c_s"])
        calls.append({"c_s": c_s, "warm": warm})
        s = np.linspace(0.0, track.length, 50)
        return {"method": "mloa", "lap_time_s": 30.0 + c_s / 1e3 + (fresh_penalty if warm is None else 0.0),
                "converged": converged, "solve_time_s": 0.1, "s": s,
                "histories": {"speed": np.full(50, 30.0)}, "iterations": 1,
                "warm": {"from_c_s": c_s, "x0": np.arange(3.0) + (c_s if shift_x0 else 0.0)}}

    monkeypatch.setattr(mloa, "solve_mloa", fake_solve)


def _mloa_decide(tmp_path, lts, pareto, lts_extra="", out="o.h5"):
    """``inerter decide --json`` of 2 candidates by the (fake) MLOA; returns the report."""
    cfg = tmp_path / "lts.yaml"
    cfg.write_text(lts.read_text().replace("method: qss", "method: mloa"))
    dm = tmp_path / "d.yaml"
    dm.write_text(f"candidates: 2\ncluster: maxmin\nlts: {{config: {cfg}, method: mloa{lts_extra}}}\n")
    res = CliRunner().invoke(app, ["decide", str(dm), str(pareto), "-o", str(tmp_path / out), "--json"])
    assert res.exit_code == 0, res.output
    return json.loads(res.stdout)


def test_decide_mloa_warm_start_base_starts_every_candidate_from_one_base_lap_and_keeps_unconverged_laps(
    setup, tmp_path, monkeypatch
):
    """With ``method: mloa, warm_start: base`` the first candidate's lap is solved once and its
    ``warm`` start handed to every candidate's lap (the MLOA itself is replaced by a fake: its lap
    time grows with the front damping, so the fastest candidate is known); an unconverged lap is
    kept and flagged."""
    d, params, lts, dec = setup
    calls = []
    _fake_mloa(monkeypatch, calls, converged=False)
    rep = _mloa_decide(tmp_path, lts, d / "pareto.h5", ", warm_start: base")
    for L in rep["layouts"].values():
        assert L["warm_start"] == "base" and L["unconverged_laps"] == len(L["candidates"]) == 2
        assert all(c["converged"] is False for c in L["candidates"])
        best = min(L["candidates"], key=lambda c: c["lap_time_s"])
        assert L["chosen"]["point"] == best["point"]
    # per layout: one base lap (no warm start), then each candidate from that base lap's warm start
    per_layout = len(calls) // len(rep["layouts"])
    assert per_layout == 3
    for k in range(0, len(calls), per_layout):
        base, cands = calls[k], calls[k + 1:k + per_layout]
        assert base["warm"] is None
        assert all(c["warm"]["from_c_s"] == base["c_s"] for c in cands)
        np.testing.assert_array_equal(cands[0]["warm"]["x0"], np.arange(3.0))
    # lts.warm_start: false solves every candidate afresh
    calls.clear()
    rep = _mloa_decide(tmp_path, lts, d / "pareto.h5", ", warm_start: false", out="o2.h5")
    assert all(c["warm"] is None for c in calls) and len(calls) == 2 * len(rep["layouts"])


def test_decide_mloa_chain_solves_forward_and_back_and_keeps_each_candidates_faster_lap(
    setup, tmp_path, monkeypatch
):
    """The default ``warm_start: chain``: per layout the candidates are solved along a path in two
    lanes, round by round: forward from the first afresh, the next from its lap, and backward
    from the last afresh, the first from its lap; each keeps its faster lap (the fake MLOA is
    2 ms slower started afresh, so the warm laps win), and the solutions travel between the laps
    intact."""
    d, params, lts, dec = setup
    calls = []
    _fake_mloa(monkeypatch, calls, converged=True, fresh_penalty=0.002, shift_x0=True)
    rep = _mloa_decide(tmp_path, lts, d / "pareto.h5")
    n_lay = len(rep["layouts"])
    assert len(calls) == 4 * n_lay     # two rounds; in each, every layout's two lanes side by side
    for j, L in enumerate(rep["layouts"].values()):
        assert L["warm_start"] == "chain"
        # round r, layout j, lane (forward, backward): call r * 2 * n_lay + 2 * j + lane
        first, fresh, second, back = (calls[r * 2 * n_lay + 2 * j + ln] for r in range(2) for ln in range(2))
        assert first["warm"] is None and fresh["warm"] is None and fresh["c_s"] == second["c_s"]
        assert back["c_s"] == first["c_s"] != second["c_s"]
        assert second["warm"]["from_c_s"] == first["c_s"] and back["warm"]["from_c_s"] == fresh["c_s"]
        np.testing.assert_array_equal(back["warm"]["x0"], np.arange(3.0) + fresh["c_s"])
        for c in L["candidates"]:
            c_s = c["variables"]["front.c_s"]
            assert c["lap_time_s"] == pytest.approx(30.0 + c_s / 1e3, abs=1e-12)
            passes = [30.002 + c_s / 1e3, 30.0 + c_s / 1e3]
            assert c["passes_s"] == pytest.approx(passes if c_s == first["c_s"] else passes[::-1], abs=1e-12)
        # each candidate's lanes differ by the fake's 2 ms: the path noise; the lead is the laps' gap
        assert L["path_noise_s"] == pytest.approx(0.002, abs=1e-9) and L["lanes_compared"] == 2
        lead = abs(np.diff([c["lap_time_s"] for c in L["candidates"]])[0])
        assert L["chosen_margin_s"] == pytest.approx(lead, abs=1e-9)
        assert L["ranking_resolved"] is bool(lead > 0.002)
    gain = rep["inerter_gain_s"]
    assert rep["inerter_gain_resolved"] is bool(abs(gain) > 0.002)


def test_decide_says_when_the_lead_is_within_the_chains_path_noise(setup, tmp_path, monkeypatch):
    """A fake MLOA 1 s slower afresh: a candidate's two lanes differ by 1 s, more than any lead
    of the fake's laps (c_s / 1000 s), so neither layout's ranking nor the gain is resolved, and
    the human output says so."""
    d, params, lts, dec = setup
    _fake_mloa(monkeypatch, [], converged=True, fresh_penalty=1.0)
    rep = _mloa_decide(tmp_path, lts, d / "pareto.h5")
    assert all(L["ranking_resolved"] is False and L["path_noise_s"] == pytest.approx(1.0, abs=1e-9)
               for L in rep["layouts"].values())
    assert rep["inerter_gain_resolved"] is False
    dm = tmp_path / "d.yaml"
    res = CliRunner().invoke(app, ["decide", str(dm), str(d / "pareto.h5"), "-o", str(tmp_path / "h.h5"),
                                   "--plots", str(tmp_path / "plots")])
    assert res.exit_code == 0, res.output
    assert (tmp_path / "plots" / "decision_lap_times.png").stat().st_size > 0   # with each lane's ticks
    assert res.stdout.count("within the solver's path noise") == len(rep["layouts"])
    assert "up to 1000 ms" in res.stdout and "the gain is within the laps' path noise" in res.stdout


def test_a_bad_warm_start_is_bad_input(setup, tmp_path):
    d, params, lts, dec = setup
    cfg = tmp_path / "d.yaml"
    cfg.write_text(f"lts: {{config: {lts}, method: mloa, warm_start: sideways}}\n")
    res = CliRunner().invoke(app, ["decide", str(cfg), str(d / "pareto.h5"), "-o", str(tmp_path / "o.h5")])
    assert res.exit_code == 2 and len(res.stderr.strip().splitlines()) == 1
    assert "warm_start" in res.stderr and "chain, base, none" in res.stderr
    assert not (tmp_path / "o.h5").exists()
