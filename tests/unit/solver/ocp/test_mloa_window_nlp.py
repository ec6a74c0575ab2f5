"""One window of the sweeps as an NLP (``mloa_window_nlp``): its constraints and its reuse over sweeps."""

from __future__ import annotations

import numpy as np
from lap_nlps import oval_nlp

from inerter.solver.ocp.mloa_windows import first_influence


def test_the_slip_limit_adds_both_axles_slip_angles_to_a_windows_constraints(car, oval):
    import dataclasses

    import casadi as ca

    from inerter.model.vehicle.dynamics import IDX
    from inerter.solver.ocp.mloa_window_nlp import SLIP_SCALE, WindowProblem

    st, inp, x0, nlp = oval_nlp(car, oval)
    e = inp.n_steps // 3                                    # the first corner is inside
    first = first_influence(inp, inp.n_controls + inp.n_sections)
    D = np.flatnonzero(first < e)
    plain = WindowProblem(nlp, nlp.y0, D, 0, e, x0, 1.0, {})
    bound = WindowProblem(dataclasses.replace(nlp, slip_limit=0.02), nlp.y0, D, 0, e, x0, 1.0, {})
    exc = ca.Function("exc", [bound.nlp.y, bound.nlp.p], [bound.nlp.excess])
    ex_plain = np.asarray(ca.Function("exc", [plain.nlp.y, plain.nlp.p], [plain.nlp.excess])(
        plain.nlp.y0, plain.nlp.p_value)).ravel()
    ex = np.asarray(exc(bound.nlp.y0, bound.nlp.p_value)).ravel()
    assert len(ex) == 2 * len(ex_plain) and len(bound.nlp.h2) == len(ex)
    np.testing.assert_array_equal(ex[:len(ex_plain)], ex_plain)      # the track limits unchanged
    X = np.asarray(bound.states(bound.nlp.y0))
    for j, name in enumerate(("alpha_f", "alpha_r")):
        rows = ex[len(ex_plain) + j * e:len(ex_plain) + (j + 1) * e]
        # SLIP_SCALE x (|alpha| - limit) at every node, |alpha| smoothed by 1e-3 rad
        np.testing.assert_allclose(rows, SLIP_SCALE * (np.abs(X[IDX[name]]) - 0.02), atol=SLIP_SCALE * 1e-3)
    # the corner needs more than 0.02 rad somewhere: the bound binds, the start point is infeasible
    assert ex[len(ex_plain):].max() > 0


def test_a_windows_nlp_built_once_gives_the_numbers_of_a_fresh_one_for_other_values(car, oval):
    """WindowTemplate: the second sweep's problem of a window (another start state, other fixed
    decisions, another RMS) reuses the first one's expressions and solver Functions, and its
    cost, gradient and states are those of a problem built afresh from the same values."""
    import dataclasses

    from inerter.solver.ocp.mloa_nlp import solve_lbfgsb
    from inerter.solver.ocp.mloa_window_nlp import WindowProblem

    st, inp, x0, nlp = oval_nlp(car, oval)
    n_dec = inp.n_controls + inp.n_sections
    first = first_influence(inp, n_dec)
    a, e = inp.n_steps // 3, 2 * inp.n_steps // 3
    D = np.flatnonzero((first >= a) & (first < e))
    assert 0 < len(D) and np.any(first < a)          # decisions before the window reach into it
    rng = np.random.default_rng(7)
    x_a = np.asarray(nlp.maps(x0, nlp.pn[:, :a], inp.pd_numeric(nlp.y0[:inp.n_controls],
                                                                   nlp.y0[inp.n_controls:n_dec])[:, :a],
                              inp.h[:a]))[:, -1]
    cache: dict = {}
    sub = dataclasses.replace(st, max_iter=3, solver="lbfgsb", time_limit=0.0)

    class _Task:
        def advance(self, *args, **kwargs):
            pass

    first_prob = WindowProblem(nlp, nlp.y0, D, a, e, x_a, 0.5, cache)
    solve_lbfgsb(first_prob.nlp, sub, _Task())
    memo = dict(first_prob.nlp.memo)
    assert len(cache) == 1 and len(memo) == 1
    # the next sweep: other offsets everywhere, a faster start, another RMS
    y2 = nlp.y0.copy()
    y2[:inp.n_controls] += 0.05 * rng.normal(size=inp.n_controls)
    x2 = x_a.copy()
    x2[0] *= 1.01
    again = WindowProblem(nlp, y2, D, a, e, x2, 0.8, cache)
    fresh = WindowProblem(nlp, y2, D, a, e, x2, 0.8, {})
    assert len(cache) == 1 and again.nlp.y is first_prob.nlp.y     # the expressions were reused
    rep_again = solve_lbfgsb(again.nlp, sub, _Task())
    assert again.nlp.memo.keys() == memo.keys() and all(again.nlp.memo[k] is memo[k] for k in memo)
    rep_fresh = solve_lbfgsb(fresh.nlp, sub, _Task())
    np.testing.assert_array_equal(rep_again["y"], rep_fresh["y"])
    assert rep_again["evaluate"](rep_again["y"]) == rep_fresh["evaluate"](rep_fresh["y"])
    np.testing.assert_array_equal(np.asarray(again.states(again.nlp.y0)),
                                  np.asarray(fresh.states(fresh.nlp.y0)))
    # and the values moved with the parameters: not the first problem's numbers
    lap_first = solve_lbfgsb(first_prob.nlp, sub, _Task())["evaluate"](first_prob.nlp.y0)[0]
    assert rep_again["evaluate"](again.nlp.y0)[0] != lap_first
