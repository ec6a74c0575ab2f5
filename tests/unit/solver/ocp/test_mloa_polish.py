"""The whole-lap solve after the window sweeps (``polish_iter``): it only ever replaces the
sweeps' lap by a cheaper flying lap within the track, reports what it did, and a periodic lap it
calls converged ends as it starts."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from lap_nlps import RIDE

from inerter.solver.ocp.mloa import solve_mloa
from inerter.solver.ocp.mloa_nlp import FLYING_TOL
from inerter.solver.ocp.mloa_polish import better


@dataclasses.dataclass
class _ScriptedNlp:
    """The few fields of a LapNlp that ``mloa_polish._whole_lap`` reads (its solves scripted)."""

    lb: np.ndarray
    ub: np.ndarray
    y0: np.ndarray
    p: object = 1
    x_end: object = 1
    x_start: np.ndarray | None = None
    p_value: object = None
    line_reset: tuple = ()


@pytest.fixture(scope="module")
def laps(car, oval):
    quick = {"window_iter": 10, "max_sweeps": 2, "sweep_tol": 0.0}   # the same sweeps in both
    return {n: solve_mloa(car, oval, dict(quick, polish_iter=n), ride=RIDE, progress=False)
            for n in (0, 60)}


def test_the_whole_lap_starts_from_the_sweeps_lap_and_only_improves_it(laps):
    plain, pol = laps[0], laps[60]
    rep = pol["polish"]
    assert plain["polish"] is None and "polish" not in plain["timings_s"]
    # the same sweeps ran first (deterministic): the whole-lap solve started from their lap
    assert rep["lap_before_s"] == pytest.approx(plain["lap_time_s"], rel=1e-12)
    assert 0 < rep["iterations"] <= 60 and rep["n_evaluations"] >= rep["iterations"]
    assert pol["n_evaluations"] == plain["n_evaluations"] + rep["n_evaluations"]
    assert pol["iterations"] == plain["iterations"] + rep["iterations"]
    stages = [h.get("stage") for h in pol["iterations_log"]]
    assert stages.count("whole lap") == rep["iterations"] and "whole lap" not in stages[:plain["iterations"]]
    cost = {k: r["cost"] for k, r in laps.items()}
    if rep["taken"]:
        assert pol["lap_time_s"] == pytest.approx(rep["lap_after_s"], rel=1e-12)
        assert cost[60] < cost[0]
    else:
        assert pol["lap_time_s"] == pytest.approx(plain["lap_time_s"], rel=1e-12)
    assert pol["within_track"]
    # the returned decision is its lap: re-simulated from its own start (a warm start at fixed
    # controls reproduces it)
    u = pol["histories"]["u"]
    assert u[-1] >= u[0] - FLYING_TOL
    if pol["converged"]:
        assert abs(u[-1] - u[0]) <= FLYING_TOL      # periodic: it ends as it starts


def test_the_whole_lap_solve_gets_its_evaluation_window(car, oval, monkeypatch):
    # the window (polish_stall_eval) is the whole-lap solve's own: the windows' solves run without
    import inerter.solver.ocp.mloa_nlp as mn
    import inerter.solver.ocp.mloa_polish as mp

    seen = []

    def solve(nlp, st, task, stall_eval=0, periodic=False):
        seen.append(stall_eval)
        return mn.solve_lbfgsb(nlp, st, task, stall_eval=stall_eval, periodic=periodic)

    monkeypatch.setattr(mp, "solve_lbfgsb", solve)
    lap = solve_mloa(car, oval, {"window_iter": 5, "max_sweeps": 1, "polish_iter": 3,
                                 "polish_stall_eval": 7}, ride=RIDE, progress=False)
    assert lap["polish"] is not None and seen and set(seen) == {7}


def test_better_takes_only_a_cheaper_flying_lap_within_the_track():
    before = (30.0, 0.5, 30.2, -0.05, -0.3)
    assert better(before, (29.9, 0.5, 30.1, -0.05, -0.3), FLYING_TOL)
    assert not better(before, (29.9, 0.5, 30.3, -0.05, -0.3), FLYING_TOL)     # dearer
    assert not better(before, (29.9, 0.5, 30.1, 0.01, -0.3), FLYING_TOL)      # 1 cm off the track
    assert not better(before, (29.9, 0.5, 30.1, -0.05, 0.2), FLYING_TOL)      # ends 0.2 m/s slow
    assert not better(before, (np.nan, 0.5, np.nan, -0.05, -0.3), FLYING_TOL)


def test_no_whole_lap_solve_once_the_time_limit_is_spent(car, oval):
    lap = solve_mloa(car, oval, {"window_iter": 5, "max_sweeps": 1, "time_limit": 1e-3}, ride=RIDE,
                     progress=False)
    assert lap["polish"] is None and "polish" not in lap["timings_s"]
    assert not lap["converged"]


def test_sweep_tol_hands_the_lap_to_the_whole_lap_solve_after_one_unsplit_sweep(car, oval, laps):
    # a sweep_tol no sweep can miss (10 %): the first unsplit sweep ends the sweeps, unconverged,
    # and the whole-lap solve goes on from its lap
    lap = solve_mloa(car, oval, {"window_iter": 10, "max_sweeps": 4, "polish_iter": 5,
                                 "sweep_tol": 0.1}, ride=RIDE, progress=False)
    unsplit = {w["sweep"] for w in lap["windows"] if not w.get("split")}
    assert len(unsplit) == 1
    assert "sweep_tol" in lap["message"] and lap["polish"] is not None
    assert lap["polish"]["iterations"] <= 5
    # with sweep_tol 0 the sweeps run to tol (or max_sweeps): more than one unsplit sweep here
    assert len({w["sweep"] for w in laps[0]["windows"] if not w.get("split")}) == 2


@pytest.mark.parametrize("sweep_tol, converged, iterations, held",
                         [(0.1, True, 0, 0), (0.0, False, 0, 0), (0.1, True, 6, 0), (0.0, False, 6, 0),
                          (0.1, False, 6, 3)])
def test_a_lap_the_whole_lap_solve_finds_stationary_is_converged_if_the_sweeps_stopped_on_their_gain(
        car, oval, monkeypatch, sweep_tol, converged, iterations, held):
    # the whole-lap solver finds no descent from the sweeps' lap (Norisring, session 12), or its
    # stall test holds after a few iterations without a better lap (session 18): the lap is
    # converged when the sweeps handed it over (sweep_tol), not when they ran out (max_sweeps),
    # and not when the run that found it stationary held some decisions (session 22)
    import inerter.solver.ocp.mloa_polish as mp

    def stationary(nlp, rep, y, st, bar, time_left=0.0):
        return {"y": np.array(y, float), "x_start": None, "values": rep["evaluate"](y), "success": True,
                "return_status": "converged: no descent", "iterations": iterations, "n_eval": 1,
                "carries": 0, "history": [], "held": np.arange(held), "fragile": False}

    monkeypatch.setattr(mp, "polish", stationary)
    lap = solve_mloa(car, oval, {"window_iter": 10, "max_sweeps": 1, "split_sweeps": 0,
                                 "sweep_tol": sweep_tol}, ride=RIDE, progress=False)
    assert lap["polish"]["taken"] is False
    assert lap["converged"] is (converged and lap["within_track"])
    assert ("stationary at the sweeps' lap" in lap["message"]) is converged


@pytest.mark.parametrize("polished, sweeps, margin, fragile", [
    (True, True, 0.1, False),       # the whole lap's lap survives: not fragile
    (False, True, 0.1, True),       # it spins from 0.1 m/s off, the sweeps' lap does not
    (False, False, 0.1, False),     # both spin: the test cannot tell them apart
    (False, True, 0.0, False),      # spin_margin 0: no test
])
def test_fragile_is_the_windows_start_speed_test_over_the_whole_lap(monkeypatch, polished, sweeps, margin,
                                                                    fragile):
    import inerter.solver.ocp.mloa_robust as mr
    from inerter.solver.ocp.mloa_polish import _fragile

    y_sweeps, y_polished = np.zeros(3), np.ones(3)
    x_sweeps, x_polished = np.full(4, 20.0), np.full(4, 21.0)
    inp = type("Inp", (), {"n_steps": 50, "n_controls": 2, "n_sections": 1})()
    nlp = type("Nlp", (), {"inp": inp})()
    calls = []

    def survives(nlp_, y, x, a, e, p, n_dec, m):
        calls.append((a, e, p, n_dec, m))
        return polished if y is y_polished or np.array_equal(y, y_polished) else sweeps

    monkeypatch.setattr(mr, "survives", survives)
    out = {"y": y_polished, "x_start": x_polished}
    assert _fragile(nlp, out, y_sweeps, x_sweeps, margin) is fragile
    # the whole lap, from step 0 to the last, with the lap's decision layout and the margin
    assert all(c == (0, 50, 2, 3, margin) for c in calls)


def test_a_fragile_whole_lap_is_not_taken_and_the_sweeps_lap_stays(car, oval, laps, monkeypatch):
    import inerter.solver.ocp.mloa_polish as mp

    monkeypatch.setattr(mp, "_fragile", lambda *a, **k: True)
    quick = {"window_iter": 10, "max_sweeps": 2, "sweep_tol": 0.0, "polish_iter": 60}
    lap = solve_mloa(car, oval, quick, ride=RIDE, progress=False)
    rep, plain = lap["polish"], laps[0]
    assert laps[60]["polish"]["taken"]     # (the whole lap found a better lap here: refused now)
    assert rep["fragile"] is True and rep["taken"] is False
    assert "spun the car from a start 0.1 m/s off, the sweeps' lap kept" in lap["message"]
    assert lap["lap_time_s"] == pytest.approx(plain["lap_time_s"], rel=1e-12)
    assert laps[60]["polish"]["fragile"] is False


def test_spin_step_is_the_first_step_either_perturbed_start_leaves_finite_states(monkeypatch):
    import inerter.solver.ocp.mloa_robust as mr
    from inerter.model.vehicle.dynamics import IDX, STATE_NAMES
    from inerter.solver.ocp.mloa_polish import spin_step

    inp = type("Inp", (), {"n_steps": 50, "n_controls": 2, "n_sections": 1})()
    nlp = type("Nlp", (), {"inp": inp})()
    x = np.zeros(len(STATE_NAMES))
    x[IDX["u"]], x[IDX["omega_f"]], x[IDX["omega_r"]] = 20.0, 60.0, 60.0
    spins = {}          # start speed -> first step with a NaN (absent: none)

    def stretch(nlp_, y, x_, a, e, p, n_dec):
        assert (a, e, p, n_dec) == (0, 50, 2, 3)
        X = np.zeros((len(x_), e - a))
        k = spins.get(round(float(x_[IDX["u"]]), 6))
        if k is not None:
            X[3, k:] = np.nan
        return X

    monkeypatch.setattr(mr, "simulate_stretch", stretch)
    assert spin_step(nlp, np.zeros(3), x, 0.1) is None
    spins.update({20.1: 31, 19.9: 17})                     # both spin: the earlier step
    assert spin_step(nlp, np.zeros(3), x, 0.1) == 17
    spins.pop(19.9)
    assert spin_step(nlp, np.zeros(3), x, 0.1) == 31
    assert spin_step(nlp, np.zeros(3), x, 0.0) is None     # spin_margin 0: no test
    assert spin_step(nlp, np.zeros(3), None, 0.1) is None  # no start state: no test


def test_held_decisions_are_the_spinning_windows_up_to_the_spin(car, oval):
    from lap_nlps import oval_nlp

    from inerter.solver.ocp.mloa_polish import held_decisions
    from inerter.solver.ocp.mloa_windows import first_influence, window_plan

    _, inp, _, _ = oval_nlp(car, oval)
    first = first_influence(inp, inp.n_controls + inp.n_sections)
    plan = window_plan(inp.nodes, inp.v_ref_nodes, inp.n_steps)
    assert len(plan) >= 2
    for a, b, _ in plan:
        before = set()
        for k in np.linspace(a, b - 1, 5).astype(int):
            D = held_decisions(inp, int(k))
            assert np.all((first[D] >= a) & (first[D] <= k))
            # every decision the window's stretch up to k sees first is held, none after k
            np.testing.assert_array_equal(D, np.flatnonzero((first >= a) & (first <= k)))
            assert before <= set(D.tolist())              # a later spin holds more
            before = set(D.tolist())
        assert before                                     # the window has decisions of its own


def test_a_fragile_whole_lap_is_solved_again_with_the_spinning_window_held(car, oval, laps, monkeypatch):
    """The first whole-lap run is fragile (monkeypatched), its spin at the middle of the lap: the
    second run starts from the sweeps' lap with that window's decisions held at the sweeps'
    values, and its robust lap is the answer."""
    import inerter.solver.ocp.mloa_polish as mp

    runs, sweeps_y = [], {}
    real_whole = mp._whole_lap

    def whole_lap(nlp, rep, y, st, bar, name, t_end, held, totals):
        sweeps_y["y"] = np.array(y)
        out = real_whole(nlp, rep, y, st, bar, name, t_end, held, totals)
        out["fragile"] = not runs                       # the first run only
        runs.append((name, held.copy(), out))
        return out

    monkeypatch.setattr(mp, "_whole_lap", whole_lap)
    monkeypatch.setattr(mp, "spin_step", lambda nlp, y, x, m: nlp.inp.n_steps // 2)
    quick = {"window_iter": 10, "max_sweeps": 2, "sweep_tol": 0.0, "polish_iter": 60}
    lap = solve_mloa(car, oval, quick, ride=RIDE, progress=False)
    assert len(runs) == 2 and not runs[0][1].any()
    held = runs[1][1]
    assert "decisions held off a spin edge" in runs[1][0] and held.any()
    out = runs[1][2]
    np.testing.assert_array_equal(out["held"], np.flatnonzero(held))
    # the held decisions kept the sweeps' values; others moved
    np.testing.assert_array_equal(out["y"][held], sweeps_y["y"][held])
    assert np.any(out["y"][~held] != sweeps_y["y"][~held])
    rep = lap["polish"]
    assert rep["held"] == int(held.sum()) and rep["fragile"] is False
    if rep["taken"]:
        assert "decisions held at the sweeps' values" in lap["message"]
        assert lap["lap_time_s"] == pytest.approx(rep["lap_after_s"], rel=1e-12)
    assert laps[60]["polish"]["held"] == 0                # a lap that was not fragile held nothing


def _stiffer_dampers():
    from inerter.parameters.car import CarParameters

    ride = CarParameters.load(RIDE)
    c = {k: float(ride.corners[k].network.values["c_s"]) for k in ("FL", "RL")}
    return ride.with_network_values("front", c_s=1.2 * c["FL"]).with_network_values("rear", c_s=1.2 * c["RL"])


#: the oval's quick laps without the periodic start: they converge (with it the quick base lap
#: ends 1.5-2 m/s faster than it starts, which is no warm lap for the whole-lap solve)
OPEN = {"window_iter": 10, "max_sweeps": 2, "sweep_tol": 0.0, "polish_iter": 400, "periodic_start": False}


@pytest.fixture(scope="module")
def open_base(car, oval):
    return solve_mloa(car, oval, OPEN, ride=RIDE, progress=False)


@pytest.fixture(scope="module")
def warm_laps(car, oval, open_base):
    """Another set-up (dampers x 1.2) warm from the converged oval lap, with and without
    ``warm_whole_lap``."""
    assert open_base["converged"]
    ride = _stiffer_dampers()
    return {flag: solve_mloa(car, oval, dict(OPEN, warm_whole_lap=flag), ride=ride, progress=False,
                             warm=open_base["warm"]) for flag in (True, False)}


def test_a_warm_lap_is_the_whole_lap_solve_from_the_warm_lap_without_sweeps(warm_laps):
    whole, swept = warm_laps[True], warm_laps[False]
    rep = whole["polish"]
    assert whole["started_from"] == "warm" and rep["from"] == "warm start" and rep["taken"]
    assert whole["windows"] == [] and "warm_whole_lap" in whole["timings_s"]
    assert "polish" not in whole["timings_s"]              # no second whole-lap solve after it
    assert whole["converged"] and whole["within_track"]
    assert whole["lap_time_s"] == pytest.approx(rep["lap_after_s"], rel=1e-12)
    # the report counts the solve once: its iterates after the warm lap, its evaluations
    assert whole["iterations"] == rep["iterations"] + 1 and whole["n_evaluations"] == rep["n_evaluations"]
    stages = [h.get("stage") for h in whole["iterations_log"]]
    assert stages[0] is None and stages[1:] == ["whole lap"] * rep["iterations"]
    # the same warm lap swept instead (the setting off): the windows ran and the whole lap after them
    assert swept["windows"] and swept["polish"]["from"] == "sweeps"
    assert "warm_whole_lap" not in swept["timings_s"]
    u = whole["histories"]["u"]
    assert u[-1] >= u[0] - FLYING_TOL      # a flying lap


@pytest.mark.parametrize("why", ["off the track", "unconverged"])
def test_a_warm_lap_the_whole_lap_solve_does_not_take_is_swept(car, oval, open_base, monkeypatch, why):
    import inerter.solver.ocp.mloa_polish as mp

    if why == "off the track":
        monkeypatch.setattr(mp, "WARM_EXCESS", -1e9)     # every warm lap counts as off the track
    else:
        real = mp.polish
        monkeypatch.setattr(mp, "polish", lambda *a, **k: dict(real(*a, **k), success=False))
    res = solve_mloa(car, oval, dict(OPEN, warm_whole_lap=True), ride=_stiffer_dampers(), progress=False,
                     warm=open_base["warm"])
    assert res["started_from"] == "warm" and res["windows"]
    assert res["polish"] is None or res["polish"]["from"] == "sweeps"
    assert np.isfinite(res["lap_time_s"])


def test_the_whole_lap_keeps_the_lap_that_ends_as_it_starts_over_a_cheaper_one_that_does_not(monkeypatch):
    # the whole-lap solves of the F1 car on the hairpin (session 29), scripted: each solve's lap
    # ends faster than it starts, each carried start raises the start and the line deviation;
    # the sixth lap ends as it starts.  By cost alone the second (0.18 m/s off) was kept and the
    # lap reported unconverged
    from contextlib import nullcontext
    from types import SimpleNamespace

    import inerter.solver.ocp.mloa_periodic as mper
    import inerter.solver.ocp.mloa_polish as mp
    from inerter.solver.ocp.mloa_settings import MloaSettings

    laps = [(21.0697, 1.220, 21.6796, -0.091, -0.443), (21.0309, 1.282, 21.6719, -0.090, -0.182),
            (21.0066, 1.338, 21.6758, -0.092, -0.151), (20.9853, 1.391, 21.6806, -0.086, -0.131),
            (20.9636, 1.452, 21.6897, -0.082, -0.103), (20.9462, 1.510, 21.7011, -0.078, -0.084)]
    solves = iter(range(len(laps)))

    class Periodic:
        def __init__(self, *a):
            pass

        def values(self, y):
            return laps[int(y[0])]

        def carry(self):
            return 0.1

    def solve(whole, sub, task, stall_eval=0, periodic=False):
        k = next(solves)
        # (the last decision: the start speed, which these solves leave where it was)
        return {"recorder": SimpleNamespace(history=[{}, {"cost": laps[k][2]}]), "n_eval": 2,
                "y": np.array([float(k), 0.0]), "success": True, "return_status": "converged: stall"}

    monkeypatch.setattr(mper, "PeriodicStart", Periodic)
    monkeypatch.setattr(mper, "lap_eval_function", lambda nlp, q1, q2: None)
    monkeypatch.setattr(mp, "solve_lbfgsb", solve)
    monkeypatch.setattr(mp, "_fragile", lambda *a: False)
    nlp = _ScriptedNlp(np.zeros(2), np.full(2, 9.0), np.zeros(2))
    rep = {"x_start": np.zeros(3), "evaluate": lambda y: (21.14, 1.1, 21.693, -0.09, -0.013)}
    totals = {"n_eval": 0, "carries": 0, "history": []}
    out = mp._whole_lap(nlp, rep, np.zeros(2), MloaSettings(), lambda *a, **k: nullcontext(), "whole lap",
                        np.inf, np.zeros(2, bool), totals)
    # (the first lap that does not end as it starts hands the start speed to the solves: the
    # second solve owns it, no carry before it; this script's laps stay off by then)
    assert out["values"] == laps[-1] and out["success"] and totals["carries"] == 4
    # without a periodic start the cheapest valid lap of the solves, as before
    assert mp._rank(laps[1], None) < mp._rank(laps[-1], None)
    assert mp._rank(laps[-1], object()) < mp._rank(laps[1], object())


def test_a_lap_that_ends_as_it_starts_replaces_one_that_does_not_whatever_the_cost():
    from inerter.solver.ocp.mloa_polish import replaces

    sweeps_off = (21.14, 1.1, 21.690, -0.09, -0.3)      # ends 0.3 m/s faster than it starts
    periodic = (20.95, 1.5, 21.701, -0.08, -0.05)
    assert replaces(sweeps_off, periodic, FLYING_TOL, periodic=True)
    assert not replaces(sweeps_off, periodic, FLYING_TOL, periodic=False)   # no periodic start: cost
    sweeps_flying = (21.14, 1.1, 21.690, -0.09, -0.01)
    assert not replaces(sweeps_flying, periodic, FLYING_TOL, periodic=True)  # both flying: cost
    assert not replaces(sweeps_off, (20.95, 1.5, 21.701, 0.01, -0.05), FLYING_TOL, periodic=True)  # off track


def test_a_periodic_whole_lap_solves_for_its_start_speed_once_a_held_start_does_not_end_as_it_starts(
        monkeypatch):
    # periodic: the first solve holds the sweeps' start; its lap ends 0.44 m/s faster than it
    # starts, so the next solve owns the start speed (the last decision, within PERIODIC_RANGE)
    # and asks the lap to end as it starts (periodic=True); the start speed it found is written
    # into the start, the decision back to 0, so the lap returned is the same lap from a plain start
    from contextlib import nullcontext
    from types import SimpleNamespace

    import inerter.solver.ocp.mloa_periodic as mper
    import inerter.solver.ocp.mloa_polish as mp
    from inerter.model.vehicle.dynamics import IDX, STATE_NAMES
    from inerter.solver.ocp.mloa_nlp import start_state
    from inerter.solver.ocp.mloa_settings import MloaSettings

    laps = {0.1: (21.07, 1.22, 21.68, -0.09, -0.44), 0.3: (21.08, 1.19, 21.672, -0.09, 0.001)}

    class Periodic:
        def __init__(self, nlp, *a):
            self.nlp = nlp

        def set(self, x):
            self.nlp.x_start = np.array(x, float)

        def values(self, y):
            assert y[-1] == 0.0          # (the start speed lives in the start by now)
            return laps[float(y[0])]

        def carry(self):
            raise AssertionError("no carry: the start speed is solved for")

    calls = []

    def solve(whole, sub, task, stall_eval=0, periodic=False):
        calls.append((periodic, whole.lb[-1], whole.ub[-1]))
        y = np.array([0.3, 0.02]) if periodic else np.array([0.1, 0.0])
        return {"recorder": SimpleNamespace(history=[{}, {"cost": 21.6}]), "n_eval": 2,
                "y": y, "success": True, "return_status": "converged: stall"}

    monkeypatch.setattr(mper, "PeriodicStart", Periodic)
    monkeypatch.setattr(mper, "lap_eval_function", lambda nlp, q1, q2: None)
    monkeypatch.setattr(mp, "solve_lbfgsb", solve)
    monkeypatch.setattr(mp, "_fragile", lambda *a: False)
    x0 = np.arange(1.0, len(STATE_NAMES) + 2)
    nlp = _ScriptedNlp(np.array([-1.0, 0.0]), np.array([1.0, 0.0]), np.zeros(2))
    rep = {"x_start": x0, "evaluate": lambda y: (21.14, 1.1, 21.693, -0.09, -0.013)}
    totals = {"n_eval": 0, "carries": 0, "history": []}
    out = mp._whole_lap(nlp, rep, np.zeros(2), MloaSettings(), lambda *a, **k: nullcontext(), "whole lap",
                        np.inf, np.zeros(2, bool), totals)
    assert calls == [(False, 0.0, 0.0), (True, -mp.PERIODIC_RANGE, mp.PERIODIC_RANGE)]
    assert out["success"] and totals["carries"] == 0 and out["values"] == laps[0.3]
    assert out["y"].tolist() == [0.3, 0.0]
    np.testing.assert_array_equal(out["x_start"], start_state(x0, 0.02))
    assert out["x_start"][IDX["u"]] == pytest.approx(1.02 * x0[IDX["u"]], rel=1e-15)
    assert nlp.lb[-1] == 0.0 and nlp.ub[-1] == 0.0      # (the caller's NLP keeps its bounds)
