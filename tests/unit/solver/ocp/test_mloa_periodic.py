"""A flying lap that starts as it ends (``periodic_start``): the settled start, the last window's
horizon over the line, and a solved oval lap whose start speed is its end speed."""

from __future__ import annotations

import casadi as ca
import numpy as np
import pytest
from lap_nlps import RIDE, oval_nlp

from inerter.model.vehicle.dynamics import IDX
from inerter.solver.ocp.mloa import solve_mloa
from inerter.solver.ocp.mloa_nlp import simulate_stretch
from inerter.solver.ocp.mloa_periodic import (
    SETTLE_TOL,
    EndTerms,
    PeriodicStart,
    lap_eval_function,
    line_state,
)
from inerter.solver.ocp.mloa_window_nlp import WindowProblem
from inerter.solver.ocp.mloa_windows import first_influence, window_plan


@pytest.fixture(scope="module")
def setup(car, oval):
    st, inp, x0, nlp0 = oval_nlp(car, oval)
    reset = (IDX["t"], len(x0) - 1)                 # the time and the speed tracker's integral
    return oval_nlp(car, oval, line_reset=reset)


def _lap_eval(nlp):
    return lap_eval_function(nlp, 1.0, 0.5)


def test_line_state_restarts_the_reset_entries_and_keeps_the_rest():
    x = np.arange(1.0, 6.0)
    out = line_state(x, (0, 4))
    np.testing.assert_array_equal(out, [0.0, 2.0, 3.0, 4.0, 0.0])
    np.testing.assert_array_equal(x, np.arange(1.0, 6.0))      # (a copy)


def test_settle_makes_the_laps_start_its_own_end(setup):
    st, inp, x0, nlp = setup
    p, m = inp.n_controls, inp.n_sections
    start = PeriodicStart(nlp, _lap_eval(nlp), nlp.line_reset)
    # the start on the line at 0.9 x the reference is not the end of the lap it starts
    X = simulate_stretch(nlp, nlp.y0, x0, 0, inp.n_steps, p, p + m)
    assert abs(X[IDX["u"], -1] - x0[IDX["u"]]) > 10 * SETTLE_TOL
    vals = start.settle(nlp.y0)
    xs = nlp.x_start
    X = simulate_stretch(nlp, nlp.y0, xs, 0, inp.n_steps, p, p + m)
    # the settled start is the end of its own lap to the tolerance (the start's influence fades
    # within the lap: each pass shrinks the mismatch; one more pass moves it less than SETTLE_TOL)
    assert abs(X[IDX["u"], -1] - xs[IDX["u"]]) <= SETTLE_TOL
    np.testing.assert_allclose(line_state(X[:, -1], nlp.line_reset), xs, atol=1e-2)
    assert xs[IDX["t"]] == 0.0 and xs[-1] == 0.0
    # the values are those of that lap, and the whole-lap parameter moved with the start
    assert vals[0] == pytest.approx(X[IDX["t"], -1], abs=1e-9)
    np.testing.assert_array_equal(np.asarray(nlp.p_value).ravel(), xs)
    assert 2 <= start.passes <= 5 and abs(vals[4]) <= SETTLE_TOL


def test_the_last_windows_horizon_goes_on_over_the_line_from_its_exit_state(setup):
    st, inp, x0, nlp = setup
    p, m = inp.n_controls, inp.n_sections
    plan = window_plan(inp.nodes, inp.v_ref_nodes, inp.n_steps)
    assert len(plan) >= 2
    a, wrap = plan[-1][0], plan[0][1]
    e = inp.n_steps
    first = first_influence(inp, p + m)
    D = np.flatnonzero((first >= a) & (first < e))
    rng = np.random.default_rng(3)
    y = nlp.y0.copy()
    y[:p] += 0.05 * rng.normal(size=p)            # other decisions everywhere (the wrap uses them)
    x_a = simulate_stretch(nlp, y, x0, 0, a, p, p + m)[:, -1]
    over = WindowProblem(nlp, y, D, a, e, x_a, 1.0, {}, EndTerms(0.0, wrap))
    fixed = WindowProblem(nlp, y, D, a, e, x_a, 1.0, {}, EndTerms.fixed(x0))
    f_over = ca.Function("f", [over.nlp.y, over.nlp.p], [over.nlp.lap, over.nlp.excess, over.nlp.flying])
    f_fixed = ca.Function("f", [fixed.nlp.y, fixed.nlp.p], [fixed.nlp.lap, fixed.nlp.excess,
                                                            fixed.nlp.flying])
    lap_o, exc_o, fly_o = (np.asarray(v).ravel() for v in f_over(over.nlp.y0, over.nlp.p_value))
    lap_f, exc_f, fly_f = (np.asarray(v).ravel() for v in f_fixed(fixed.nlp.y0, fixed.nlp.p_value))
    # an independent replay: the horizon from x_a, then steps 0..wrap-1 of the lap from the exit
    # state with the time and integral restarted (1e-9 s: the same steps, other map lengths)
    X1 = simulate_stretch(nlp, y, x_a, a, e, p, p + m)
    X2 = simulate_stretch(nlp, y, line_state(X1[:, -1], nlp.line_reset), 0, wrap, p, p + m)
    assert lap_f[0] == pytest.approx(X1[IDX["t"], -1], abs=1e-9)
    assert lap_o[0] == pytest.approx(X1[IDX["t"], -1] + X2[IDX["t"], -1], abs=1e-9)
    assert X2[IDX["t"], -1] > 0.5
    # the limits of the stretch over the line count too; the flying-lap condition only without it
    n_h = e - a
    assert len(exc_o) == len(exc_f) + (len(exc_f) // n_h) * wrap
    np.testing.assert_allclose(exc_o[len(exc_f):len(exc_f) + wrap],
                               X2[IDX["n"]] - inp.w_left_lim[:wrap], atol=1e-9)
    assert fly_o[0] == -1.0
    assert fly_f[0] == pytest.approx(x0[IDX["u"]] - X1[IDX["u"], -1], abs=1e-9)


def test_carry_starts_the_next_sweep_where_the_lap_ended(setup):
    st, inp, x0, nlp = setup
    p, m = inp.n_controls, inp.n_sections
    start = PeriodicStart(nlp, _lap_eval(nlp), nlp.line_reset)
    start.set(x0)
    assert start.carry() == 0.0 and np.array_equal(nlp.x_start, x0)     # nothing valued yet
    start.values(nlp.y0)
    X = simulate_stretch(nlp, nlp.y0, x0, 0, inp.n_steps, p, p + m)
    moved = start.carry()
    np.testing.assert_allclose(nlp.x_start, line_state(X[:, -1], nlp.line_reset), rtol=1e-12, atol=1e-12)
    assert moved == pytest.approx(X[IDX["u"], -1] - x0[IDX["u"]], abs=1e-12)
    # a lap that spun leaves the start where it was
    start.x_end = np.full(len(x0), np.nan)
    kept = nlp.x_start.copy()
    assert start.carry() == 0.0 and np.array_equal(nlp.x_start, kept)


@pytest.fixture(scope="module")
def laps(car, oval):
    settings = {"window_iter": 10, "max_sweeps": 3}
    return {mode: solve_mloa(car, oval, dict(settings, periodic_start=mode), ride=RIDE, progress=False)
            for mode in (True, False)}


def test_a_periodic_lap_starts_from_an_end_and_a_fixed_one_keeps_the_guesss_start(laps):
    per, fixed = laps[True], laps[False]
    u_p, u_f = per["histories"]["u"], fixed["histories"]["u"]
    # both are flying laps: the end at least as fast as the start (FLYING_TOL)
    assert u_p[-1] >= u_p[0] - 0.1 and u_f[-1] >= u_f[0] - 0.1
    assert per["within_track"] and fixed["within_track"]
    # fixed: the initial guess's flying start.  The oval's start line lies on a corner's exit,
    # where the optimised lap is faster than the guess (the PID lap, backed off): the periodic
    # lap starts from an optimised lap's end, faster, and so is the faster lap
    assert fixed["start_speed_change"] == 0.0 and fixed["settle_passes"] == 0
    assert per["start_speed_change"] > 0.02 and per["settle_passes"] >= 1
    assert per["lap_time_s"] < fixed["lap_time_s"]
    # not converged in 3 sweeps of 10 iterations: the lap still ends faster than it starts (each
    # sweep carries ~1.3 m/s more over the line; 8 sweeps of 15 iterations: 28.706 / 28.704 m/s)
    assert not per["converged"] or abs(u_p[-1] - u_p[0]) <= 0.1
