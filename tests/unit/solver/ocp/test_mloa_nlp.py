"""The MLOA's NLP solvers on small problems with known optima (no car), and the flying start."""

from __future__ import annotations

import casadi as ca
import numpy as np
import pytest

from inerter.model.vehicle.dynamics import IDX, STATE_NAMES
from inerter.solver.ocp.mloa import MloaSettings
from inerter.solver.ocp.mloa_nlp import (
    NLP_SOLVERS,
    SPEED_STATES,
    LapNlp,
    solve_lbfgsb,
    stalled,
    start_state,
)


class _Task:
    def __init__(self):
        self.n = 0

    def advance(self, n=1, **kw):
        self.n += n


def _toy(n_nodes: int = 50) -> LapNlp:
    """A 'lap' whose time falls as the car runs wider: lap = 10 + (y0 - 0.3)^2 - 0.05 y1, the offset
    along the lap is y1 * sin(pi s) (peak y1 at mid-lap), the limit is 1 m: the optimum
    runs exactly to the limit (y1 = 1, less the penalty margin) with y0 = 0.3."""
    y = ca.MX.sym("y", 3)
    s = np.linspace(0.0, 1.0, n_nodes)
    n = y[1] * ca.DM(np.sin(np.pi * s))
    excess = ca.vertcat(n - 1.0, -n - 1.0)
    h = np.full(n_nodes, 1.0 / n_nodes)
    return LapNlp(y=y, lap=10.0 + (y[0] - 0.3) ** 2 - 0.05 * y[1], rms=0.0 * y[2] + 0.1,
                  excess=excess, h2=np.concatenate([h, h]), flying=y[2] - 0.5,
                  y0=np.zeros(3), lb=-2 * np.ones(3), ub=2 * np.ones(3), n_design=3)


@pytest.mark.parametrize("solver", ["ipopt", "lbfgsb"])    # (windows: test_mloa_windows.py, on a lap)
def test_solvers_find_the_constrained_optimum_of_a_toy_lap(solver):
    # tol 1e-10: run to the optimum (the default 1e-6 relative cost reduction stops ~1 cm short)
    st = MloaSettings(solver=solver, max_iter=200, q2=0.0, tol=1e-10)
    rep = NLP_SOLVERS[solver](_toy(), st, _Task())
    y = np.asarray(rep["y"], float)
    assert rep["success"], rep["return_status"]
    assert y[0] == pytest.approx(0.3, abs=1e-3)
    if solver == "ipopt":
        # the KS smooth max over 100 nodes overestimates the max by at most log(100)/rho = 0.23 m
        # at rho 20 1/m; the peak node's excess is then about -0.05 m
        assert 1.0 - np.log(100) / st.ks_rho < y[1] <= 1.0 + 1e-6
    else:
        # exterior penalty from margin 0.02 m inside the limit, with a smooth (softplus) onset of
        # width 0.02 m that already pulls a little inside that line: the optimum lies between
        # 1 - margin - 2 width and 1 - margin (+ its equilibrium violation, ~5e-4 m here)
        assert 1.0 - st.penalty_margin - 2 * st.penalty_width < y[1] < 1.0 - st.penalty_margin + 1e-3
        assert y[1] < 1.0
    lap, rms, cost, exc, fly = rep["evaluate"](y)
    assert exc <= 1e-3 and fly <= 1e-2
    assert rep["recorder"].iterations >= 2 and rep["recorder"].best is not None


def _end_and_start(periodic_y0=(0.0, 0.0)) -> LapNlp:
    """A 'lap' with an end speed y0 and a start speed y1 [m/s, relative]: lap = 10 + (y0 - 1)^2 / 2
    + y1^2 / 2, flying = y1 - y0.  With the end only asked to be at least as fast, the optimum
    ends 1 m/s faster than it starts (y0 = 1, y1 = 0); a lap that ends as it starts has y0 = y1
    = 0.5."""
    y = ca.MX.sym("y", 2)
    h = np.full(10, 0.1)
    return LapNlp(y=y, lap=10.0 + 0.5 * (y[0] - 1.0) ** 2 + 0.5 * y[1] ** 2, rms=0.0 * y[1] + 0.1,
                  excess=ca.DM(-np.ones(20)) + 0.0 * y[1], h2=np.concatenate([h, h]),
                  flying=y[1] - y[0], y0=np.array(periodic_y0, float), lb=-2 * np.ones(2),
                  ub=2 * np.ones(2), n_design=2)


def test_lbfgsb_periodic_asks_the_lap_to_end_as_it_starts_not_faster():
    from inerter.solver.ocp.mloa_nlp import FLYING_WEIGHT, periodic_penalty

    st = MloaSettings(solver="lbfgsb", max_iter=200, q2=0.0, tol=1e-12)
    one_sided = solve_lbfgsb(_end_and_start(), st, _Task())
    periodic = solve_lbfgsb(_end_and_start(), st, _Task(), periodic=True)
    y1, y2 = np.asarray(one_sided["y"], float), np.asarray(periodic["y"], float)
    # one-sided: the softplus penalty at -1 m/s is ~1e-7, so the free optimum (1, 0)
    assert y1 == pytest.approx([1.0, 0.0], abs=1e-3)
    # periodic: the penalty's curvature W (1 + ln 2) ~ 17 against the lap's 1 holds the lap within
    # 0.5 / 17 ~ 0.03 m/s of ending as it starts, around y0 = y1 = 0.5
    assert abs(y2[1] - y2[0]) < 0.05 and y2 == pytest.approx([0.5, 0.5], abs=0.05)
    # the penalty: symmetric, flat where the lap ends as it starts, curvature W (1 + ln 2) (read
    # 1e-6 m/s off 0: the softplus's max(x, 0) and |x| pieces, smooth in sum, have their kink at
    # 0, where algorithmic differentiation takes one side of each)
    f = ca.MX.sym("f")
    P = ca.Function("P", [f], [periodic_penalty(f), ca.gradient(periodic_penalty(f), f),
                               ca.hessian(periodic_penalty(f), f)[0]])
    assert float(P(0.3)[0]) == pytest.approx(float(P(-0.3)[0]), rel=1e-12)
    assert float(P(0.0)[1]) == pytest.approx(0.0, abs=1e-12)
    assert float(P(1e-6)[2]) == pytest.approx(FLYING_WEIGHT * (1 + np.log(2)), rel=1e-6)


def _kinked() -> LapNlp:
    """lap = 10 + max(y0, -2 y0): the minimum on the kink at y0 = 0, within the track (y1 idle)."""
    y = ca.MX.sym("y", 2)
    h = np.full(10, 0.1)
    return LapNlp(y=y, lap=10.0 + ca.fmax(y[0], -2.0 * y[0]) + 0.0 * y[1], rms=0.0 * y[1] + 0.1,
                  excess=ca.DM(-np.ones(20)) + 0.0 * y[1], h2=np.concatenate([h, h]),
                  flying=-1.0 + 0.0 * y[1], y0=np.zeros(2), lb=-np.ones(2), ub=np.ones(2), n_design=2)


def test_lbfgsb_at_a_kink_with_no_descent_from_a_fresh_start_is_converged():
    # lap = 10 + max(y0, -2 y0) at y0 = 0: the minimum sits on the kink, where casadi's derivative
    # takes one branch (slope 1 or -2); every step along the descent it suggests raises the lap
    # (2 a or a): the line search fails ('ABNORMAL'), and so does a fresh restart from the best point
    rep = NLP_SOLVERS["lbfgsb"](_kinked(), MloaSettings(max_iter=50, q2=0.0, gtol=0.0), _Task())
    assert rep["success"] and "no descent" in rep["return_status"], rep["return_status"]
    assert rep["restarts"] >= 1
    assert np.asarray(rep["y"], float)[0] == pytest.approx(0.0, abs=1e-9)


def test_stalled_over_the_lowest_merit_after_each_evaluation():
    lowest = [10.0, 9.0, 9.0, 9.0, 9.0]
    assert not stalled(lowest, 1e-5, 4)            # the start (10) is in the window
    assert stalled(lowest + [9.0], 1e-5, 4)        # the last 4 evaluations: 9 -> 9
    assert not stalled(lowest + [8.9], 1e-5, 4)
    assert not stalled(lowest[:3], 1e-5, 4)        # fewer evaluations than the window


def test_lbfgsb_with_an_evaluation_window_stops_failed_line_searches_sooner():
    # at the kink every line search fails and the restarts and backtracking kicks run before
    # "no descent" is said; with stall_eval the same point is converged within the window
    st = MloaSettings(max_iter=50, q2=0.0, gtol=0.0)
    full = NLP_SOLVERS["lbfgsb"](_kinked(), st, _Task())
    short = solve_lbfgsb(_kinked(), st, _Task(), stall_eval=5)
    assert full["success"] and short["success"]
    assert "evaluations" in short["return_status"], short["return_status"]
    assert short["n_eval"] <= 5 < full["n_eval"]
    assert np.asarray(short["y"], float)[0] == pytest.approx(0.0, abs=1e-9)


def test_lbfgsb_evaluation_window_leaves_a_productive_solve_alone():
    # every evaluation of the toy lap's solve lowers its cost: the same iterates with the window
    st = MloaSettings(max_iter=200, q2=0.0, tol=1e-10)
    a = NLP_SOLVERS["lbfgsb"](_toy(), st, _Task())
    b = solve_lbfgsb(_toy(), st, _Task(), stall_eval=40)
    assert b["n_eval"] == a["n_eval"] and b["return_status"] == a["return_status"]
    np.testing.assert_array_equal(np.asarray(a["y"], float), np.asarray(b["y"], float))


def test_lbfgsb_stops_at_the_iteration_budget_unconverged():
    rep = NLP_SOLVERS["lbfgsb"](_toy(), MloaSettings(max_iter=1, q2=0.0), _Task())
    assert not rep["success"]


def test_start_state_scales_only_the_speeds():
    x0 = np.arange(1.0, len(STATE_NAMES) + 1.0)
    x1 = start_state(x0, 0.1)
    for name in STATE_NAMES:
        i = IDX[name]
        assert x1[i] == pytest.approx(x0[i] * (1.1 if name in SPEED_STATES else 1.0))
    s = ca.MX.sym("s")
    f = ca.Function("f", [s], [start_state(x0, s)])
    np.testing.assert_allclose(np.asarray(f(0.1)).ravel(), x1, rtol=1e-14)
    # the PID's integral (one more state) is kept
    xp = np.append(x0, 7.0)
    assert start_state(xp, 0.2)[-1] == 7.0


def test_unknown_solver_is_an_input_error():
    from inerter.config import ConfigNode
    from inerter.errors import InputError
    with pytest.raises(InputError, match="solver"):
        MloaSettings.from_config(ConfigNode({"solver": "newton"}, "lts.yaml", "mloa"))
    with pytest.raises(InputError, match="solver"):
        MloaSettings.from_mapping({"solver": "newton"})


def test_recorder_prefers_the_best_feasible_iterate_then_the_least_excess():
    from inerter.solver.ocp.mloa_nlp import Recorder

    rec = Recorder(lambda y: None, _Task())
    assert rec.choice() is None
    rec.record(np.array([1.0]), (100.0, 1.0, 100.5, 0.4, 0.0))     # 0.4 m outside the limits
    rec.record(np.array([2.0]), (90.0, 1.0, 90.5, 19.5, 0.0))      # faster, but 19.5 m outside
    rec.record(np.array([3.0]), (np.nan, 1.0, np.nan, np.nan, 0.0))  # spun
    assert rec.choice()[0] == 1.0                                    # the least excess, not the last
    rec.record(np.array([4.0]), (101.0, 1.0, 101.5, -0.1, 0.0))    # feasible
    rec.record(np.array([5.0]), (100.8, 1.0, 101.3, -0.2, 0.0))    # feasible and better
    assert rec.choice()[0] == 5.0 and rec.best[0] == pytest.approx(101.3)


def test_recorder_returns_the_tag_recorded_with_its_choice():
    # the window sweeps tag each lap with its start state (periodic_start moves it)
    from inerter.solver.ocp.mloa_nlp import Recorder

    rec = Recorder(lambda y: None, _Task())
    assert rec.choice_tag() is None
    rec.record(np.array([1.0]), (100.0, 1.0, 100.5, 0.4, 0.0), tag="off")          # infeasible
    assert rec.choice_tag() == "off"                                # (the least excess so far)
    rec.record(np.array([2.0]), (99.0, 1.0, 99.5, -0.1, 0.0), tag="best")
    rec.record(np.array([3.0]), (101.0, 1.0, 101.5, -0.1, 0.0), tag="last")
    assert rec.choice()[0] == 2.0 and rec.choice_tag() == "best"
    untagged = Recorder(lambda y: None, _Task())
    untagged.record(np.array([1.0]), (100.0, 1.0, 100.5, -0.1, 0.0))
    assert untagged.choice()[0] == 1.0 and untagged.choice_tag() is None


def test_kick_finds_a_lower_point_along_the_steepest_descent_or_none():
    # a kink the Wolfe line search cannot pass: f = |y0 - 1| + y1^2 (the window's penalised cost
    # at a pedal or grip saturation looks like this at the 1e-6 scale)
    from inerter.solver.ocp.mloa_nlp import _kick

    def fun(y):
        return abs(y[0] - 1.0) + y[1] ** 2, np.array([np.sign(y[0] - 1.0), 2.0 * y[1]])

    lb, ub = np.full(2, -5.0), np.full(2, 5.0)
    y = np.array([0.0, 1.0])
    out = _kick(fun, y, lb, ub)
    assert out is not None and fun(out)[0] < fun(y)[0]
    # the first step moves the largest component by 0.1: here it already lowers the value
    np.testing.assert_allclose(out, y + 0.1 * np.array([1.0, -2.0]) / 2.0)
    # at the minimum (zero slope there) and where every descent leaves the bounds: nothing
    assert _kick(fun, np.array([1.0, 0.0]), lb, ub) is None
    assert _kick(fun, np.array([0.0, 0.0]), np.array([0.0, 0.0]), np.array([0.0, 5.0])) is None
    # a value that only rises along the direction (a gradient pointing the wrong way): nothing
    assert _kick(lambda y: (float(-y @ y), y.copy()), np.array([1.0, 0.0]), lb, ub) is None
