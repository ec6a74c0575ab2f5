"""Split sweeps (:mod:`inerter.solver.ocp.mloa_split`): where a sweep is split, the expected work of
its windows, and the second process that cannot change a number."""

from __future__ import annotations

import numpy as np
import pytest


def test_split_index_balances_the_work_of_the_two_halves():
    from inerter.solver.ocp.mloa_split import split_index

    # no overlap: 300 | 300; equal windows: the middle
    assert split_index([100, 100, 100, 300], overlap=0) == 3
    assert split_index(np.ones(6), overlap=0) == 3
    # one window of overlap: the second half also solves window k-1 (work 1 + 2 | 2 + 1 here)
    assert split_index(np.ones(5), overlap=1) == 3
    assert split_index([100, 100, 100, 300], overlap=1) == 3      # 300 | 100 + 300 beats 200 | 500
    # each half keeps a window of its own; too few windows: no split
    assert split_index([900, 10, 10], overlap=1) == 2
    assert split_index([100, 100], overlap=1) == 0
    assert split_index([100], overlap=0) == 0
    # with the straights: the balanced window after the longest straight, if long enough
    work = np.ones(8)
    assert split_index(work, straight=[0, 9, 2, 3, 6, 4, 2, 9], overlap=1) == 4   # 4 | 5 of 8
    assert split_index(work, straight=[0, 9, 2, 3, 4, 4, 2, 9], overlap=1) == 0   # none >= 5 s
    assert split_index(work, straight=[0, 9, 2, 3, 4, 7, 2, 9], overlap=1, max_share=0.55) == 0
    assert split_index(work, straight=[0, 9, 2, 3, 4, 7, 2, 9], overlap=1) == 5   # 5 | 4 of 8


def test_straight_time_is_the_reference_time_since_the_last_apex():
    import types

    from inerter.solver.ocp.mloa_split import straight_time

    s = np.linspace(0.0, 1000.0, 1001)
    v = np.where(s < 200.0, 20.0 + 0.1 * np.abs(s - 100.0), 30.0 + 0.05 * (s - 200.0))  # apex at 100 m
    inp = types.SimpleNamespace(nodes=s, v_ref_nodes=v)
    T = straight_time(inp, [(50, 0, 0), (600, 0, 0)])
    assert T[0] == 0.0                                        # no apex before 50 m
    exact = 10.0 * np.log(30.0 / 20.0) + 20.0 * np.log(50.0 / 30.0)   # int ds / v, 100 -> 600 m
    assert T[1] == pytest.approx(exact, rel=1e-4)             # (trapezoids on 1 m steps)


def test_run_aside_returns_the_result_computed_in_a_second_process_or_here_on_failure():
    import multiprocessing as mp
    import os

    from inerter.solver.ocp.mloa_split import run_aside

    parent = os.getpid()
    state = {"n": 0}

    def where():
        state["n"] += 1                     # the child's copy: not seen here
        return os.getpid(), state["n"]

    pid, n = run_aside(where)()
    if "fork" in mp.get_all_start_methods():
        assert pid != parent and state["n"] == 0 and n == 1

    def fails_aside():
        if os.getpid() != parent:
            raise RuntimeError("only in the second process")
        return "here"

    assert run_aside(fails_aside)() == "here"      # the child failed: run again in this process


def test_run_aside_in_a_daemonic_process_runs_here():
    # dask's and the pools' worker processes are daemonic and may not start children: the
    # second half then runs in the worker itself (same numbers)
    import multiprocessing as mp

    if "fork" not in mp.get_all_start_methods():
        pytest.skip("no fork on this platform")
    ctx = mp.get_context("fork")
    q = ctx.Queue()
    proc = ctx.Process(target=_aside_in_daemon, args=(q,), daemon=True)
    proc.start()
    proc.join(60)
    assert q.get(timeout=5) == "ok"


def _aside_in_daemon(q):
    import os

    from inerter.solver.ocp.mloa_split import run_aside

    me = os.getpid()
    q.put("ok" if run_aside(os.getpid)() == me else "ran elsewhere")


def test_window_work_is_horizon_steps_times_the_time_lost_to_the_reference():
    """``window_work`` on a toy lap: the car drives at ``1 + pd`` m/s against a 2 m/s reference."""
    import types

    import casadi as ca
    from scipy import sparse

    from inerter.model.vehicle.dynamics import IDX
    from inerter.solver.ocp.mloa_sim import StepMaps
    from inerter.solver.ocp.mloa_split import window_work

    K, nx = 100, len(IDX)
    x, pn, pd, h = ca.SX.sym("x", nx), ca.SX.sym("pn"), ca.SX.sym("pd"), ca.SX.sym("h")
    dt = ca.DM.zeros(nx, 1)
    dt[IDX["t"]] = 1.0
    step = ca.Function("step", [x, pn, pd, h], [x + dt * h / (1.0 + pd)])
    M = sparse.csr_matrix(np.ones((K, 1)))                # one decision: the speed offset everywhere
    inp = types.SimpleNamespace(h=np.ones(K), n_steps=K, nodes=np.arange(K + 1.0),
                                v_ref_nodes=np.full(K + 1, 2.0),
                                pd_numeric=lambda u, eps: (M @ np.asarray(u))[None, :])
    nlp = types.SimpleNamespace(step=step, maps=StepMaps(step), inp=inp, pn=np.zeros((1, K)),
                                x_start=np.zeros(nx))
    plan = [(0, 40, 60), (40, 100, 100)]
    # at 1 m/s the car loses 0.5 s per metre: 60 steps x 30 s, 60 steps x 30 s
    np.testing.assert_allclose(window_work(nlp, np.array([0.0]), plan, 1, 1), [60 * 30.0, 60 * 30.0])
    # at the reference speed nothing is lost: the floor, 1 % of the horizon's reference time
    np.testing.assert_allclose(window_work(nlp, np.array([1.0]), plan, 1, 1), [60 * 0.3, 60 * 0.3])


def _scripted_split(monkeypatch, spins):
    """split_sweep over a scripted chain of 4 windows split at window 2: the first half sets its
    decisions to 1, the second half its own to 2; ``spins(y)`` says whether a lap spins."""
    from types import SimpleNamespace

    import inerter.solver.ocp.mloa_split as ms

    n = 8
    first = np.array([0, 1, 2, 3, 4, 5, 6, 7, 8])       # decision i first acts at step i; the last: the start
    plan = [(0, 2, 3), (2, 4, 5), (4, 6, 7), (6, 8, 8)]

    class Ctx:
        def __init__(self):
            self.plan, self.first, self.p, self.n_dec = plan, first, 8, 8
            self.nlp = SimpleNamespace(x_start=np.zeros(2), inp=SimpleNamespace(n_steps=n))

        def run(self, y, x, windows, sweep, rms0, task, note=""):
            for i in windows:
                a = plan[i][0]
                nxt = plan[i + 1][0] if i + 1 < len(plan) else n
                y[(first >= a) & (first < nxt)] = 1.0 if note else 2.0
            return {"log": [{"window": i + 1, "status": "converged"} for i in windows], "n_eval": 1,
                    "all_ok": True, "status": ""}

    def stretch(nlp, y, x, a, e, p, n_dec):       # (the junction state)
        return np.zeros((2, max(e - a, 1)))

    def finite(nlp, y, x, a, e, p, n_dec):         # (the merged lap)
        assert (a, e) == (0, n)
        return not spins(np.asarray(y, float))

    monkeypatch.setattr(ms, "simulate_stretch", stretch)
    monkeypatch.setattr(ms, "run_finite", finite)
    monkeypatch.setattr(ms, "run_aside", lambda fn: fn)
    y = np.zeros(9)
    out = ms.split_sweep(Ctx(), y, 2, 0, 1.0, None)
    return y, out


def test_a_split_sweeps_second_half_that_spins_the_merged_lap_is_dropped(monkeypatch):
    # the F1 car on Zandvoort (session 30): the second half, solved from the stale state, spun the
    # car from the state the first half left; the sweeps then stopped at the initial guess's lap
    y, out = _scripted_split(monkeypatch, lambda y: bool(np.any(y == 2.0)))
    assert y[:4].tolist() == [1.0] * 4 and y[4:].tolist() == [0.0] * 5     # first half kept, second back
    assert not out["all_ok"] and out["split"]
    assert all("dropped" in w["status"] for w in out["log"] if w["window"] > 2)
    assert not any("dropped" in w["status"] for w in out["log"] if w["window"] <= 2)


def test_a_split_sweep_whose_first_half_alone_spins_the_lap_leaves_the_lap_before_it(monkeypatch):
    y, out = _scripted_split(monkeypatch, lambda y: bool(np.any(y != 0.0)))
    assert y.tolist() == [0.0] * 9 and not out["all_ok"]
    assert all(w["status"].endswith("alone") for w in out["log"])


def test_a_split_sweep_whose_merged_lap_holds_keeps_both_halves(monkeypatch):
    y, out = _scripted_split(monkeypatch, lambda y: False)
    assert y[:4].tolist() == [1.0] * 4 and y[4:8].tolist() == [2.0] * 4 and y[8] == 0.0
    assert out["all_ok"] and not any("dropped" in w["status"] for w in out["log"])
