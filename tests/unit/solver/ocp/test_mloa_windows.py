"""The MLOA's window-by-window NLP (``solver: windows``): its plan, the decisions each window
owns, and a solved lap on a small oval against the whole-lap solver and the QSS."""

from __future__ import annotations

import numpy as np
import pytest
from lap_nlps import RIDE

from inerter.solver.ocp.mloa import MloaSettings, _drivers, solve_mloa
from inerter.solver.ocp.mloa_inputs import build_inputs, default_lines, mcp_path
from inerter.solver.ocp.mloa_sim import ClosedLoopCar
from inerter.solver.ocp.mloa_vehicle import model_from_car
from inerter.solver.ocp.mloa_windows import (
    LINE_WINDOW_NOTE,
    crossing,
    first_influence,
    line_window,
    window_plan,
)


def test_window_plan_tiles_the_lap_and_each_horizon_reaches_the_next_corner():
    s = np.linspace(0.0, 3000.0, 3001)
    # three corners: speed dips at 500, 1500 and 2500 m
    v = 60.0 - sum(30.0 * np.exp(-((s - c) / 60.0) ** 2) for c in (500.0, 1500.0, 2500.0))
    plan = window_plan(s, v, len(s) - 1)
    assert len(plan) == 3
    assert plan[0][0] == 0 and plan[-1][1] == len(s) - 1 and plan[-1][2] == len(s) - 1
    apexes = (500.0, 1500.0, 2500.0)
    for i, (a, b, e) in enumerate(plan):
        assert a < b <= e
        if i + 1 < len(plan):
            assert plan[i + 1][0] == b            # the windows tile the lap
            assert s[e] > apexes[i + 1]           # the next corner's braking zone is inside


def test_first_influence_is_the_first_step_a_decision_moves(car, oval):
    st = MloaSettings(f_max=20.0)
    loop = ClosedLoopCar(model_from_car(car, RIDE), *_drivers(st))
    inp = build_inputs(loop, oval, st, v_ref=(np.array([0.0, 1.0]), np.array([20.0, 20.0])))
    n = inp.n_controls + inp.n_sections
    first = first_influence(inp, n)
    y0 = np.concatenate([np.zeros(inp.n_controls), inp.eps_initial])
    base = inp.pd_numeric(y0[:inp.n_controls], y0[inp.n_controls:])
    n_mcp, dn, W = inp.target_map
    for c in list(range(0, inp.n_controls, 5)) + list(range(inp.n_controls, n)):
        y = y0.copy()
        y[c] += 0.1
        moved = np.flatnonzero(np.any(inp.pd_numeric(y[:inp.n_controls], y[inp.n_controls:]) != base, axis=0)
                               | (W @ (y - y0)[inp.n_controls:] != 0))
        assert len(moved) and moved[0] == first[c], c




def test_on_a_periodic_lap_the_decisions_over_the_line_are_the_line_windows(car, oval):
    st = MloaSettings(f_max=20.0)
    loop = ClosedLoopCar(model_from_car(car, RIDE), *_drivers(st))
    inp = build_inputs(loop, oval, st, v_ref=(np.array([0.0, 1.0]), np.array([20.0, 20.0])))
    n, K = inp.n_controls + inp.n_sections, inp.n_steps
    plain, wrap, cross = first_influence(inp, n), first_influence(inp, n, wrap=True), crossing(inp, n)
    y0 = np.concatenate([np.zeros(inp.n_controls), inp.eps_initial])
    base = inp.pd_numeric(y0[:inp.n_controls], y0[inp.n_controls:])
    W = inp.target_map[2]
    runs = {}
    for c in range(n):
        y = y0.copy()
        y[c] += 0.1
        moved = np.flatnonzero(np.any(inp.pd_numeric(y[:inp.n_controls], y[inp.n_controls:]) != base, axis=0)
                               | (W @ (y - y0)[inp.n_controls:] != 0))
        gaps = np.diff(moved)
        over = moved[0] == 0 and moved[-1] == K - 1 and gaps.max(initial=0) > 1
        assert cross[c] == over, c
        if over:        # two runs, the lap's start and its end: no window's (first step K)
            assert plain[c] == 0 and wrap[c] == K, c
            runs[c] = moved[np.argmax(gaps) + 1]
        else:
            assert wrap[c] == plain[c] < K, c
    # the first control point crosses the line through the preview (the oval's one section
    # weight touches the whole lap in one run: it does not; Monza's section over the line runs
    # 4640-5790 m and on to 968 m, docs/lts.md session 18)
    assert list(runs) == [0]
    plan = window_plan(inp.nodes, inp.v_ref_nodes, K)
    D, i = line_window(inp, n, plan)
    np.testing.assert_array_equal(D, [0])
    a, b, _ = plan[i]
    assert a <= runs[0] < b and runs[0] > K // 2          # the window its run into the line starts in


@pytest.fixture(scope="module")
def lap(car, oval):
    return solve_mloa(car, oval, {"solver": "windows", "window_iter": 15, "max_sweeps": 3},
                      ride=RIDE, progress=False)


def test_window_solver_converges_within_the_band_of_the_qss_and_within_track(lap, car, oval):
    from inerter.solver.ocp.qss import QSSOptions, solve_qss
    line = mcp_path(oval, default_lines(oval, MloaSettings()))
    qss = solve_qss(car, line)["lap_time_s"]
    qss_tb = solve_qss(car, line, QSSOptions(trail_braking=True))["lap_time_s"]
    # the QSS on the minimum-curvature line: 16.79 s (16.61 s letting the car corner harder while
    # it brakes, trail_braking); issue #5 accepts -3 %/+2 % on the circuits.  On this oval of
    # 30 m radius corners without transitions the MLOA is faster still, 15.91 s (-4.3 % of the
    # trail-braking QSS): through each corner it brakes from 34 to 23 m/s at 1.04-1.07 x ay_max,
    # both axles at their peaks (the trail-braking envelope allows +3-4 % at 25-30 m/s with
    # lateral load transfer, which the single-track car does not have: -0.7 % of lap), its yaw
    # rate swinging about u/R (docs/lts.md sessions 10, 13).  So -5 % of the trail-braking QSS
    # here; the circuits keep the band (bench)
    assert qss_tb < qss
    assert 0.95 * qss_tb < lap["lap_time_s"] < 1.02 * qss_tb, (lap["lap_time_s"], qss_tb, qss)
    assert lap["within_track"]
    assert lap["lap_time_s"] < lap["initial_guess_lap_time_s"]
    assert lap["solver"] == "windows" and lap["windows"]
    # the lap returned is the best feasible one of the sweeps (a later sweep can end slower), or
    # the whole-lap solve's when that is cheaper (its own choice is by its penalised merit, so an
    # iterate of it may log a cost a little lower than the one it returns)
    feasible = [h["cost"] for h in lap["iterations_log"] if h["feasible"] and h.get("stage") != "whole lap"]
    if lap["polish"] and lap["polish"]["taken"]:
        assert lap["cost"] < min(feasible)
    else:
        assert lap["cost"] == pytest.approx(min(feasible), abs=1e-9)
    assert len(lap["iterations_log"]) >= 2          # the start and at least one sweep
    if lap["converged"]:
        assert "converged" in lap["message"]


def test_each_unsplit_sweep_ends_with_the_line_window(lap):
    # the oval's first control point crosses the line: after the windows of every unsplit sweep
    # it alone is solved from its window's start to the line and over it
    line = [w for w in lap["windows"] if w["status"].endswith(LINE_WINDOW_NOTE)]
    assert {w["sweep"] for w in line} == {w["sweep"] for w in lap["windows"] if not w["split"]}
    assert all(w["n_decisions"] == 1 and w["s_end_m"] == pytest.approx(lap["s"][-1]) for w in line)
    assert all(not w["split"] for w in line)


def test_window_solver_lap_is_the_lap_of_its_decision(lap, car, oval):
    # the windows' stitched trajectory is the lap: replaying the decision from its flying start
    # (a warm start with no iterations) gives the same time (1e-9 s: the same steps, in one map
    # instead of window by window).  (L-BFGS-B with no iterations returns its start exactly;
    # IPOPT would first push offsets that sit on their bounds inside them)
    again = solve_mloa(car, oval, {"solver": "lbfgsb", "max_iter": 0}, ride=RIDE, progress=False,
                       warm=lap["warm"])
    assert again["started_from"] == "warm"
    assert again["lap_time_s"] == pytest.approx(lap["lap_time_s"], abs=1e-9)


def test_a_warm_start_that_spins_is_handed_to_the_window_solver_or_refused(car, oval):
    # the base lap's reference x 1.6 on the oval from the base lap's own flying start (a state on
    # the line at the reference speed): the flying lap spins (with the anti-windup speed tracker
    # x 1.45 still drives round, x 1.5 spins)
    from inerter.errors import AnalysisError
    from inerter.solver.ocp.mloa_guess import start_on_line, warm_guess
    from inerter.solver.ocp.mloa_inputs import qss_reference
    st = MloaSettings()
    loop = ClosedLoopCar(model_from_car(car, RIDE, threshold=st.threshold), *_drivers(st))
    lines = default_lines(oval, st)
    inp = build_inputs(loop, oval, st, lines=lines, v_ref=qss_reference(car, oval, lines))
    step_pid = loop.step_function(pid=True)
    warm = {"v_ref_s": inp.nodes, "factor": np.full(len(inp.nodes), 1.6), "control_s": inp.control_s,
            "u": np.zeros(inp.n_controls), "eps": inp.eps_initial,
            "x0": start_on_line(loop.model, inp, 1.0)}
    with pytest.raises(AnalysisError, match="spins"):
        warm_guess(loop, inp, step_pid, warm)
    u0, x0, t, factor, eps = warm_guess(loop, inp, step_pid, warm, allow_spin=True)
    assert np.isnan(t) and np.all(factor == 1.6)


def test_window_solver_repairs_or_replaces_a_warm_start_that_spins(lap, car, oval):
    warm = dict(lap["warm"], factor=1.6 * np.asarray(lap["warm"]["factor"]))
    res = solve_mloa(car, oval, {"window_iter": 15}, ride=RIDE, progress=False, warm=warm)
    assert np.isfinite(res["lap_time_s"]) and res["within_track"]
    assert res["started_from"] in ("warm", "initial guess")


def _toy_lap():
    """A toy lap of 30 unit steps, ``x' = sqrt(1 - pd)``: its state goes NaN (a spin) where a
    decision exceeds 1; control ``c`` of 3 acts on steps 10c..10c+9.  Returns ``(nlp, p)``."""
    import types

    import casadi as ca
    from scipy import sparse

    from inerter.solver.ocp.mloa_sim import StepMaps

    K, p = 30, 3
    x, pn, pd, h = ca.SX.sym("x"), ca.SX.sym("pn"), ca.SX.sym("pd"), ca.SX.sym("h")
    step = ca.Function("step", [x, pn, pd, h], [x + h * ca.sqrt(1.0 - pd)])
    rows = np.arange(K)
    M = sparse.csr_matrix((np.ones(K), (rows, rows // 10)), shape=(K, p))   # control c acts on 10c..10c+9
    inp = types.SimpleNamespace(h=np.ones(K), pd_numeric=lambda u, eps: (M @ np.asarray(u))[None, :])
    nlp = types.SimpleNamespace(step=step, maps=StepMaps(step), inp=inp, pn=np.zeros((1, K)))
    return nlp, p


def test_a_window_solution_that_spins_the_car_in_the_next_window_gives_way_to_its_start_point():
    """``_downstream_check`` on a toy lap whose state goes NaN (a spin) where a decision exceeds 1."""
    import types

    from inerter.solver.ocp.mloa_windows import _downstream_check

    nlp, p = _toy_lap()

    def check(y, y_start, y_w):
        prob = types.SimpleNamespace(a=0, e=10, D=np.array([0]), nlp=types.SimpleNamespace(y0=y_start))
        return _downstream_check(nlp, np.array(y, float), prob, np.array(y_w, float), np.zeros(1),
                                 20, p, p)

    assert not check([0.5, 0.5, 0.5], [0.5], [0.9])     # the solution is finite to the next horizon
    # control 1 (steps 10-19, the next window) spins the car on its own: both spin, the solution stays
    assert not check([0.5, 2.0, 0.5], [0.5], [0.9])
    # the solution spins the car where the start point did not: the start point is kept.  A toy
    # of a window's exit state that the next window's offsets cannot take: decision 0 here acts
    # on steps 0-9 only, so make it the one that spins and check only beyond the window's end
    prob_spin = types.SimpleNamespace(a=0, e=5, D=np.array([0]),
                                      nlp=types.SimpleNamespace(y0=np.array([0.5])))
    assert _downstream_check(nlp, np.array([0.5, 0.5, 0.5]), prob_spin, np.array([1.5]), np.zeros(1),
                             20, p, p)
    # no next window beyond the horizon, or the start point itself: nothing to check
    assert not _downstream_check(nlp, np.array([0.5, 0.5, 0.5]), prob_spin, np.array([1.5]), np.zeros(1),
                                 5, p, p)
    assert not _downstream_check(nlp, np.array([0.5, 0.5, 0.5]), prob_spin, prob_spin.nlp.y0, np.zeros(1),
                                 20, p, p)


def test_a_window_solution_that_runs_off_the_track_beyond_its_horizon_is_flagged():
    """``_leaves_track`` on the toy lap with a left limit 12 (the state plays the lateral offset):
    a solution that is on the track over its own horizon but sends the car off it before the
    next window's horizon ends, where the start point does not, is flagged (the chain then
    solves the window again over that horizon too)."""
    import types

    from inerter.solver.ocp.mloa_windows import _leaves_track, _track_excess

    nlp, p = _toy_lap()
    K = len(nlp.inp.h)
    nlp.inp.w_left_lim_all, nlp.inp.w_right_lim_all = np.full(K + 1, 12.0), np.full(K + 1, 100.0)

    def flagged(y_start, y_w, e_next=20, y_later=0.5):
        prob = types.SimpleNamespace(a=0, e=5, D=np.array([0]),
                                     nlp=types.SimpleNamespace(y0=np.array([y_start])))
        y_w = prob.nlp.y0 if y_w is None else np.array([y_w])
        return _leaves_track(nlp, np.array([y_start, y_later, y_later]), prob, y_w, np.zeros(1),
                             e_next, p, p)

    # start 0.9: 10 sqrt(0.1) + 10 sqrt(0.5) = 10.2 m at step 20; solution 0.5: 14.1 m, off from
    # step 17 on (its own horizon, steps 0-4, ends at 3.5 m)
    assert flagged(0.9, 0.5)
    assert not flagged(0.9, 0.8)              # 4.5 + 7.1 = 11.5 m: on the track
    assert not flagged(0.5, 0.4)              # the start point is off the track too
    assert flagged(0.9, 1.5)                  # the solution spins the car (NaN): off as well
    assert not flagged(0.9, 0.5, e_next=5)    # no next horizon beyond its own
    assert not flagged(0.9, None)             # the start point itself
    X = np.array([[3.0, 13.0, -101.0]])
    assert _track_excess(nlp, X, 0) == 1.0 and _track_excess(nlp, X * np.nan, 0) != 0.0
    assert _track_excess(nlp, np.array([[1.0, 2.0]]), 10) == -10.0


def test_a_car_past_the_slip_limit_exceeds_as_the_window_nlps_constraint_says():
    """``_track_excess`` counts the slip-angle bound in metres, as the window NLPs do: a car that
    slid at 1.15 rad (a spin with every state finite) within the track is over its limits."""
    import types

    from inerter.model.vehicle.dynamics import IDX
    from inerter.solver.ocp.mloa_window_nlp import SLIP_SCALE
    from inerter.solver.ocp.mloa_windows import _track_excess

    inp = types.SimpleNamespace(w_left_lim_all=np.full(4, 5.0), w_right_lim_all=np.full(4, 5.0))
    X = np.zeros((len(IDX), 3))
    X[IDX["n"]] = [1.0, 2.0, 1.0]                       # 3 m inside the left limit at most
    X[IDX["alpha_r"]] = [0.05, 1.15, 0.1]
    free, limited = (types.SimpleNamespace(inp=inp, slip_limit=lim) for lim in (0.0, 0.2))
    assert _track_excess(free, X, 0) == pytest.approx(-3.0)         # no slip limit: the track alone
    over = _track_excess(limited, X, 0)
    assert over == pytest.approx(SLIP_SCALE * (np.sqrt(1.15 ** 2 + 1e-6) - 0.2))     # 9.5 m
    X[IDX["alpha_r"], 1] = 0.15                        # within the slip limit: the track again
    assert _track_excess(limited, X, 0) == pytest.approx(-0.5, abs=1e-4)


def test_a_carried_start_that_spins_the_first_window_falls_back_to_the_last_start(car, oval, monkeypatch):
    # the first window has a start point only from the lap's first (settled) start: every
    # start carried from a lap's end "spins" it.  The sweep is then run again from the start the
    # sweep before it had (whose lap was finite) instead of ending the solve
    import inerter.solver.ocp.mloa_windows as mw

    real, seen = mw._start_problem, []

    def start_problem(nlp, y, a, b, e, x, *args, **kw):
        if a == 0:
            seen.append(np.array(x, float))
            if not np.allclose(x, seen[0], rtol=0.0, atol=1e-12):
                return None
        return real(nlp, y, a, b, e, x, *args, **kw)

    monkeypatch.setattr(mw, "_start_problem", start_problem)
    settings = {"window_iter": 8, "max_sweeps": 3, "split_sweeps": 0, "polish_iter": 0}
    res = solve_mloa(car, oval, settings, ride=RIDE, progress=False)
    assert res["start_kept"] == 2                       # sweeps 2 and 3 went back to the start
    assert {w["sweep"] for w in res["windows"]} == {1, 2, 3}
    assert "spins in window 1" not in res["message"]
    assert not res["converged"] and np.isfinite(res["lap_time_s"])
    # each sweep's first window was tried from the carried start, then solved from the first
    assert sum(not np.allclose(x, seen[0], rtol=0.0, atol=1e-12) for x in seen) == 2


def test_a_split_sweep_gives_the_same_lap_in_a_second_process_as_in_this_one(car, oval, monkeypatch):
    # the second half of a split sweep starts from the lap's state before the sweep, so where it
    # runs cannot change a number: forked (the default) and in this process (no fork) agree exactly
    import inerter.solver.ocp.mloa_split as ms

    # the oval's straights are short (2-3 s from apex to the next window): split it anyway
    monkeypatch.setattr(ms, "SPLIT_MIN_STRAIGHT", 0.0)
    monkeypatch.setattr(ms, "SPLIT_MAX_SHARE", 1.0)
    settings = {"window_iter": 8, "max_sweeps": 1, "split_sweeps": 1}    # max_sweeps: the unsplit ones
    forked = solve_mloa(car, oval, settings, ride=RIDE, progress=False)
    monkeypatch.setattr(ms, "run_aside", lambda fn: fn)
    here = solve_mloa(car, oval, settings, ride=RIDE, progress=False)
    assert forked["lap_time_s"] == here["lap_time_s"]
    split = [w for w in forked["windows"] if w.get("split")]
    assert split and {w["sweep"] for w in split} == {1}            # only the first sweep is split
    assert {w["sweep"] for w in forked["windows"]} <= {1, 2}         # then one unsplit sweep at most
    windows = {w["window"] for w in forked["windows"]
               if not w["status"].endswith(LINE_WINDOW_NOTE)}    # (unsplit only)
    assert {w["window"] for w in split} == windows
    assert forked["within_track"]
    # the oval's own rule (short straights): no split
    monkeypatch.undo()
    plain = solve_mloa(car, oval, dict(settings, max_sweeps=1), ride=RIDE, progress=False)
    assert not any(w["split"] for w in plain["windows"])


def test_a_window_without_a_start_point_undoes_the_windows_before_it(monkeypatch):
    """``_Chain._revert`` on a toy lap: window 2 has no start point from the state window 1's
    solution hands it, so window 1 is set back to the run's start (whose lap was fine)."""
    import inerter.solver.ocp.mloa_windows as mw

    nlp, p = _toy_lap()
    plan = [(0, 10, 20), (10, 20, 30), (20, 30, 30)]
    first = np.array([0, 10, 20])
    # a window has a start point only when the state handed to it is below 5 (a slow enough exit)
    monkeypatch.setattr(mw, "_start_problem",
                        lambda nlp, y, a, b, e, x, *args: "problem" if float(x[0]) < 5.0 else None)
    chain = mw._Chain(nlp, None, plan, first, p, p, None, np.inf)
    y_start = np.array([0.9, 0.5, 0.5])          # window 1's exit state: 10 sqrt(0.1) = 3.2
    y = np.array([0.5, 0.7, 0.5])                # after window 1's solve: 10 sqrt(0.5) = 7.1
    x_at = {0: np.zeros(1), 1: np.array([10 * np.sqrt(0.5)])}
    j, x_i, prob = chain._revert(y, y_start, x_at, 1, 1.0)
    assert (j, prob) == (0, "problem")
    np.testing.assert_allclose(x_i, [10 * np.sqrt(0.1)], rtol=1e-12)
    np.testing.assert_array_equal(y, y_start)    # window 1's decisions and the later ones set back
    # when even the run's start hands window 2 a state it cannot take, there is nothing to undo
    y = np.array([0.5, 0.7, 0.5])
    assert chain._revert(y, np.array([0.5, 0.5, 0.5]), x_at, 1, 1.0) is None
    np.testing.assert_array_equal(y, [0.5, 0.7, 0.5])      # and y is left as it was


def _scripted_line_window(monkeypatch, spins):
    """``_Chain._line`` on a scripted lap of 10 steps whose line window (from step 6) owns
    decisions 0 and 3 and sets them to 1; ``spins(y)`` says whether the lap from its start spins."""
    from types import SimpleNamespace

    import inerter.solver.ocp.mloa_windows as mw

    n, D = 10, np.array([0, 3])
    nlp = SimpleNamespace(inp=SimpleNamespace(nodes=np.arange(n + 1.0), n_steps=n))

    class Prob:
        def __init__(self, nlp, y, D, a, e, x, rms0, cache, end):
            self.nlp = SimpleNamespace(y0=np.array(y[D], float))

        def wraps(self):
            return False

    rep = {"success": True, "return_status": "converged", "recorder": SimpleNamespace(iterations=3),
           "n_eval": 3}

    def finite(nlp_, y, x, a, e, p, n_dec):
        assert (a, e) == (0, n)                      # the whole lap, from the lap's start
        return not spins(np.asarray(y, float))

    monkeypatch.setattr(mw, "WindowProblem", Prob)
    monkeypatch.setattr(mw, "_spin_step", lambda prob: None)
    monkeypatch.setattr(mw, "simulate_stretch", lambda *args: np.zeros((1, 6)))
    monkeypatch.setattr(mw, "run_finite", finite)
    chain = mw._Chain(nlp, MloaSettings(), [(0, 6, 8), (6, 10, 10)], None, 4, 4, None, np.inf)
    chain.line, chain.end = (D, 1), object()
    monkeypatch.setattr(chain, "_solve", lambda prob, st, task, label: (rep, np.ones(2), 5.0, 4.0))
    y = np.zeros(4)
    log, n_eval = chain._line(y, np.zeros(1), 0, 1.0, None, "")
    return y, log[0]


def test_a_line_window_solution_that_spins_the_lap_from_its_start_keeps_its_start_point(monkeypatch):
    # the F1 car with the high-downforce car's suspension on Zandvoort (session 31): the line
    # window's section weight also steers the lap's start, past the stretch its horizon sees, and
    # spun the car at 1073 m after every window of the sweep had converged
    y, entry = _scripted_line_window(monkeypatch, lambda y: bool(np.any(y == 1.0)))
    assert y.tolist() == [0.0] * 4
    assert "kept the start point: the solution spins the car from the lap's start" in entry["status"]
    assert entry["status"].endswith(LINE_WINDOW_NOTE) and entry["cost_change"] == 0.0
    # a lap that holds takes the solution; so does one that spun before it too (no worse)
    for spins in (lambda y: False, lambda y: True):
        y, entry = _scripted_line_window(monkeypatch, spins)
        assert y.tolist() == [1.0, 0.0, 0.0, 1.0] and entry["cost_change"] == -1.0
        assert "kept" not in entry["status"]


def test_lap_reports_its_tyre_load_modes(lap, car):
    # fig. 6-33 from every lap (lap_linear.lap_load_modes): the lap model linearised at its own
    # states; a smooth road gives no H1 spectrum (NaN)
    from inerter.solver.ocp.lap_linear import lap_load_frf
    from inerter.solver.ocp.mloa import lap_model

    modes = lap["load_modes"]
    lin, spec = modes["peaks_hz"]["linearised"], modes["peaks_hz"]["spectrum"]
    f = modes["freq_hz"]
    model = lap_model(car, RIDE, MloaSettings())
    np.testing.assert_allclose(modes["vertical"], lap_load_frf(model, lap["histories"], f, samples=100,
                                                               both_inputs=False, vertical_only=True))
    np.testing.assert_allclose(modes["full"], lap_load_frf(model, lap["histories"], f, samples=100))
    # a smooth road hardly works the tyres (their damping at rest flattens the hub mode): a peak,
    # where there is one, lies in its band
    assert all(np.isnan(x) or 8.0 <= x <= 30.0 for x in lin["hub"] + lin["hub_full"])
    assert np.all(np.isnan(spec["hub"])) and np.all(np.isnan(spec["body"]))
    assert lap["timings_s"]["load_modes"] < 10.0
