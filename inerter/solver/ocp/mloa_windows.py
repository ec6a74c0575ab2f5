"""The MLOA's NLP solved corner by corner: a receding horizon over the lap (``solver: windows``).

The whole-lap NLP (:mod:`.mloa_nlp`) is one single-shooting problem over ~20 000
RK4 steps: a control point at the first corner moves every state after it, and a
quasi-Newton solver on ~300 such variables wanders (the track-limit excess moves
by metres between iterations) and stops at its budget.  But a lap is almost
separable: what one corner's controls do to the next corners passes through the
state at the next braking point.  So the same decision vector (control points and
section weights, eq. 6.36-6.38) and the same cost (eq. 6.40-6.41) are minimised
window by window, in lap order:

* window ``i`` starts ``before`` the braking point of corner ``i``
  (:func:`mloa_guess.corner_windows`) and its *horizon* runs to the exit of corner
  ``i + 1`` (the last one to the finish line);
* its decisions are every control point and section weight whose first influence
  on the lap (the first step its interpolation row, its preview or its target line
  touches) lies inside the horizon; decisions whose first influence lies before
  the next window's start are *committed* (no later window changes them), the rest
  are only a warm start for the next window;
* it is simulated from the state the committed windows before it left (exact: the
  decisions it does not own do not touch the steps before it), with the track
  limits at every node of the horizon, the time at the horizon's end as the lap
  time and the RMS line deviation linearised about the current lap
  (``d rms = d S / (2 H rms)``, ``S`` the horizon's sum of ``h dev^2`` and ``H`` the
  lap length), solved by :data:`mloa_nlp.NLP_SOLVERS` (``window_solver``);
* the next corner's braking zone is inside the horizon, so a window cannot buy exit
  speed that the next corner then cannot shed;
* with ``periodic_start`` (:mod:`.mloa_periodic`) the lap starts as it ends: each sweep
  starts where the lap before it ended, and the last window's horizon goes on over the line;
  a decision that touches both the lap's end and its start (the weight of the section over
  the line, the first control point) is no window's: after the windows of each unsplit sweep
  they alone are solved from where their run into the line begins, over the line
  (:func:`line_window`).

A *sweep* is one pass over the windows; sweeps repeat (each starting from the last
one's decision) until a sweep lowers the whole lap's cost by less than ``tol``
(relative) with every window's NLP converged: a block-coordinate descent on the
lap's NLP whose blocks are the corners.  A window keeps its start point when its
solution is not better over its horizon, but a later sweep can still end slower
(a window's new exit state can leave the next window's old offsets worse off than
its solve recovers), so the best lap over the sweeps is returned.  A window with no start
point that does not spin (the windows before it, each checked over its own horizon and the
next one's, together handed it a state from which every offset tried spins) undoes those
windows, latest first, instead of ending the solve (:meth:`_Chain._revert`).  A solution
that spins the car from its start state with the speed ``spin_margin`` (0.1 m/s) higher or
lower, before the next window's horizon ends, gives way to a point between it and its start
point (:mod:`.mloa_robust`): the next sweep moves that start state.

The first ``split_sweeps`` sweeps use the machine's second core: windows ``0..k-1`` are
solved here while windows ``k..`` are solved in a forked process from the state the lap had
at the sweep's start (:mod:`.mloa_split`; ``k`` after a long straight, where a stale
start state is soon forgotten).  The next, unsplit sweep starts from
the true merged lap; only an unsplit sweep can declare convergence.

Each window is a small NLP (20-70 variables over 0.2-1 km) and an iteration costs
what a whole-lap iteration costs times the horizon's share of the lap; one sweep
gets much further than the whole-lap solvers in the same time (Bahrain-like lap:
130.51 s after one sweep in ~90 s, against 133.6 s after 88 whole-lap IPOPT
iterations in the same time; four sweeps converge, 130.30 s, docs/lts.md).
"""

from __future__ import annotations

import dataclasses
import time

import numpy as np
from scipy import sparse

from inerter.model.vehicle.dynamics import IDX
from inerter.solver.ocp.mloa_guess import corner_windows
from inerter.solver.ocp.mloa_nlp import FLYING_TOL, LapNlp, Recorder, run_finite, simulate_stretch
from inerter.solver.ocp.mloa_periodic import EndTerms, PeriodicStart, lap_eval_function
from inerter.solver.ocp.mloa_robust import robust_solution, window_feasible
from inerter.solver.ocp.mloa_split import split_index, split_sweep, straight_time, window_work
from inerter.solver.ocp.mloa_window_nlp import WindowProblem, slip_excess


def window_plan(s: np.ndarray, v: np.ndarray, n_steps: int) -> list[tuple[int, int, int]]:
    """``(a, b, e)`` step ranges of the windows: start ``a``, next window's start ``b``, horizon end ``e``.

    Parameters
    ----------
    s, v : arrays (K+1,)
        Node distances [m] and reference speeds [m/s].
    n_steps : int
        K, the number of RK4 steps.
    """
    corners = corner_windows(s, v, float(s[-1]))
    starts = [0] + [k0 for k0, _ in corners[1:]]
    ends = [k1 for _, k1 in corners]
    plan = []
    for i, a in enumerate(starts):
        b = starts[i + 1] if i + 1 < len(starts) else n_steps
        e = ends[i + 1] if i + 1 < len(ends) else n_steps
        plan.append((a, b, max(min(e, n_steps), b)))
    if not plan:
        plan = [(0, n_steps, n_steps)]
    return plan


def first_influence(inp, n_design: int, wrap: bool = False) -> np.ndarray:
    """Index of the first step each decision touches (``n_steps``: none) [-].

    A decision touches a step when its interpolation row, its preview or its target line does.
    With ``wrap`` (a periodic lap, :mod:`.mloa_periodic`) a decision that crosses the line
    (:func:`crossing`) counts as touching none: no window owns it; the line window
    (:func:`line_window`) does.
    """
    first, start = _reach(inp, n_design)
    return np.where(start >= 0, inp.n_steps, first) if wrap else first


def crossing(inp, n_design: int) -> np.ndarray:
    """Which decisions cross the line [bool]: they touch the lap's first and last steps in two
    runs (the weight of the section over the line; the first control point, through the
    preview).  A decision that touches the whole lap in one run does not."""
    return _reach(inp, n_design)[1] >= 0


def line_window(inp, n_design: int, plan) -> tuple[np.ndarray, int] | None:
    """The decisions over the line and the window where the first of their runs into the line
    begins: ``(D, i)``, None when no decision crosses the line.

    On a periodic lap a decision over the line first touches the lap where its run into the
    line begins and goes on over the line into the next lap's start.  The first window, which
    owned it before (its first step is 0), saw only that start and moved it blind to the
    lap's last corners: on Monza the section over the line runs from 4640 m through the
    Parabolica and on to 968 m, and the first window (to 1079 m) left the Parabolica 0.18 m
    off the track, which no later window could repair (docs/lts.md session 18).  So after the
    windows of each unsplit sweep these decisions alone are solved from window ``i``'s start
    to the line and over it, like the last window (a few decisions: a few iterations).
    """
    _, start = _reach(inp, n_design)
    D = np.flatnonzero(start >= 0)
    if len(D) == 0:
        return None
    s0 = int(start[D].min())
    i = next(k for k, (a, b, _) in enumerate(plan) if a <= s0 < b or k == len(plan) - 1)
    return D, i


def _reach(inp, n_design: int):
    """``(first, start)`` steps of each decision (``first``: ``n_steps`` when it touches none;
    ``start``: the first step of its run into the line when it crosses the line, else -1)."""
    K = inp.n_steps
    p = inp.n_controls
    W = inp.target_map[2]
    maps = list(inp.dec_maps) + [sparse.hstack([sparse.csr_matrix((W.shape[0], p)), W], format="csr")]
    rows: list[list[np.ndarray]] = [[] for _ in range(n_design)]
    for M in maps:
        C = sparse.csc_matrix(M)
        C.eliminate_zeros()
        for c in range(min(C.shape[1], n_design)):
            r = C.indices[C.indptr[c]:C.indptr[c + 1]]
            if len(r):
                rows[c].append(r)
    first, start = np.full(n_design, K), np.full(n_design, -1)
    for c, parts in enumerate(rows):
        if not parts:
            continue
        r = np.unique(np.concatenate(parts))
        first[c] = int(r[0])
        gaps = np.diff(r)
        if r[0] == 0 and r[-1] == K - 1 and len(gaps) and gaps.max() > 1:
            start[c] = int(r[int(np.argmax(gaps)) + 1])     # after the widest gap
    return first, start


def solve_windows(nlp: LapNlp, st, task) -> dict:
    """Sweeps of window NLPs (module docstring).  Returns the solver report (as :mod:`.mloa_nlp`)."""
    from inerter.solver.ocp.mloa_nlp import NLP_SOLVERS

    inp = nlp.inp
    p, m = inp.n_controls, inp.n_sections
    n_dec = p + m
    P, _ = nlp.params()
    F = lap_eval_function(nlp, st.q1, st.q2)
    periodic = PeriodicStart(nlp, F, nlp.line_reset) if st.periodic_start else None

    def evaluate(y):
        return tuple(float(v) for v in F(y, nlp.params()[1])[:5])

    rec = Recorder(evaluate, task)
    y = np.array(nlp.y0, float)
    # periodic: the initial guess's lap from its own end (its decisions stay), then each sweep
    # from the end of the lap before it
    vals = periodic.settle(y) if periodic is not None else evaluate(y)
    rec.record(y, vals, tag=np.array(nlp.x_start, float))
    plan = window_plan(inp.nodes, inp.v_ref_nodes, inp.n_steps)
    wrap = periodic is not None and len(plan) > 1
    first = first_influence(inp, n_dec, wrap=wrap)
    t_end = time.perf_counter() + st.time_limit if st.time_limit > 0 else np.inf
    ctx = _Chain(nlp, st, plan, first, p, n_dec, NLP_SOLVERS[st.window_solver], t_end)
    ctx.line = line_window(inp, n_dec, plan) if wrap else None
    straights = straight_time(inp, plan)
    log, n_eval, status, success, handed_over = [], 0, "", False, False
    cost = vals[2]
    sweep, n_whole = -1, 0        # max_sweeps counts the unsplit sweeps (a split one is ~half a sweep)
    x_before, start_kept = None, 0   # the start before the last carry; sweeps that went back to it
    while n_whole < int(st.max_sweeps):
        sweep += 1
        rms0 = vals[1] if np.isfinite(vals[1]) else 1.0     # (a warm start that spins: NaN)
        if periodic is not None:
            ctx.end = periodic.end_terms(plan)
        k = (split_index(window_work(nlp, y, plan, p, n_dec), straights)
             if sweep < st.split_sweeps and np.isfinite(cost) else 0)
        if k > 0:
            out = split_sweep(ctx, y, k, sweep, rms0, task)
        else:
            out = ctx.run(y, np.array(nlp.x_start, float), range(len(plan)), sweep, rms0, task)
        if k == 0 and out.get("spun_window") == 0 and periodic is not None and x_before is not None:
            # the start carried from the last lap's end spins the car in the first window
            # whatever its offsets (Austin, Nuerburgring: docs/lts.md session 13): this sweep
            # starts where the last one did (its lap from there was finite), unconverged
            periodic.set(x_before)
            ctx.end = periodic.end_terms(plan)
            log += out["log"]
            n_eval += out["n_eval"]
            out = ctx.run(y, np.array(nlp.x_start, float), range(len(plan)), sweep, rms0, task,
                          note=" (the last start)")
            out["all_ok"] = False
            start_kept += 1
            x_before = None
        split = bool(out.get("split"))
        n_whole += not split
        log += out["log"]
        n_eval += out["n_eval"]
        if out["status"]:
            status = out["status"]
            break
        new = periodic.values(y) if periodic is not None else evaluate(y)
        rec.record(y, new, tag=np.array(nlp.x_start, float))
        if periodic is not None:
            x_before = np.array(nlp.x_start, float) if np.isfinite(new[2]) else None
            periodic.carry()
        gain = cost - new[2]
        cost, vals = new[2], new
        periodic_ok = periodic is None or abs(new[4]) <= FLYING_TOL      # (it ends as it started)
        # (a sweep that raised the cost is no fixed point: the lap before it was better)
        if not split and out["all_ok"] and periodic_ok and abs(gain) <= st.tol * max(abs(cost), 1.0):
            success = True
            status = (f"converged: every window's NLP converged and sweep {sweep + 1} lowered the "
                      f"cost by {gain:.2e} (<= {st.tol:g} relative)")
            break
        status = f"{sweep + 1} sweeps: the last lowered the cost by {gain:.3g}" + (
            "" if periodic_ok else f" and ended {-new[4]:+.2f} m/s from its start speed")
        if st.polish_iter > 0 and not split and gain <= st.sweep_tol * max(abs(cost), 1.0):
            # the whole-lap solve (mloa_polish) takes it from here: it gets the last few ms for
            # less than another sweep costs; it, not the sweeps, decides "converged" (and carries
            # the start of a lap that does not end as it starts)
            status += f" (<= sweep_tol {st.sweep_tol:g} relative: the whole lap goes on)"
            handed_over = True
            break
    y_best = rec.choice() if rec.iterations else y
    if periodic is not None and rec.choice_tag() is not None:
        periodic.set(rec.choice_tag())          # (``evaluate`` then values the chosen lap)
    return {"success": success, "handed_over": handed_over,
            "return_status": status or "no sweep", "recorder": rec, "y": y_best,
            "evaluate": evaluate, "n_eval": n_eval, "windows": log,
            "x_start": np.array(nlp.x_start, float),
            "settle_passes": periodic.passes if periodic is not None else 0,
            "start_kept": start_kept}


class _Chain:
    """The windows of a sweep, run in lap order from a given state (one half or the whole lap)."""

    def __init__(self, nlp, st, plan, first, p, n_dec, local, t_end) -> None:
        self.nlp, self.st, self.plan, self.first = nlp, st, plan, first
        self.p, self.n_dec, self.local, self.t_end = p, n_dec, local, t_end
        self.cache: dict = {}      # WindowTemplate per window, kept over the sweeps
        self.end: EndTerms | None = None     # the last window's end terms (None: fixed start)
        self.line: tuple[np.ndarray, int] | None = None     # (:func:`line_window`)

    def run(self, y: np.ndarray, x: np.ndarray, windows, sweep: int, rms0: float, task,
            note: str = "") -> dict:
        """Solve ``windows`` (indices into the plan) in order from state ``x``; updates ``y``."""
        nlp, st, plan, first, p, n_dec, cache = (self.nlp, self.st, self.plan, self.first, self.p,
                                                 self.n_dec, self.cache)
        inp = nlp.inp
        log, n_eval, all_ok = [], 0, True
        y_start, x_at, x_run = y.copy(), {}, np.array(x, float)
        for i in windows:
            a, b, e = plan[i]
            x_at[i] = x
            t_window = time.perf_counter()
            remaining = self.t_end - t_window
            if remaining <= 0:
                return {"log": log, "n_eval": n_eval, "all_ok": False, "status": "time limit reached"}
            if np.any((first >= a) & (first < e)):
                prob = _start_problem(nlp, y, a, b, e, x, rms0, cache, first, p, self.end)
                if prob is None:
                    back = self._revert(y, y_start, x_at, i, rms0)
                    if back is None:
                        return {"log": log, "n_eval": n_eval, "all_ok": False, "spun_window": i,
                                "status": (f"sweep {sweep + 1}: the car spins in window {i + 1} "
                                           f"({inp.nodes[a]:.0f}-{inp.nodes[b]:.0f} m) from every "
                                           "start tried")}
                    j, x, prob = back
                    all_ok = False
                    for entry in log:
                        if j <= entry["window"] - 1 < i:
                            entry["reverted"] = True
                            entry["status"] += (f"; reverted: window {i + 1} had no start that "
                                                "does not spin")
                sub_st = dataclasses.replace(st, max_iter=int(st.window_iter), solver=st.window_solver,
                                             time_limit=0.0 if not np.isfinite(remaining) else remaining)
                label = f"mloa sweep {sweep + 1} window {i + 1}/{len(plan)}{note}"
                rep, y_w, before, after = self._solve(prob, sub_st, task, label)
                n_eval += int(rep.get("n_eval", 0)) or rep["recorder"].iterations
                e_next = plan[i + 1][2] if i + 1 < len(plan) else e
                extended = ""
                X_on = _run_on(nlp, y, prob, y_w, x, e_next, p, n_dec)    # (None: nothing beyond)
                if _leaves_track(nlp, y, prob, y_w, x, e_next, p, n_dec, X_on):
                    # the solution runs the car off the track beyond its horizon, where its start
                    # point does not: solve it again over the next window's horizon too (which sees
                    # the corner it would arrive at too fast; Silverstone, docs/lts.md session 17)
                    wide = _start_problem(nlp, y, a, b, e_next, x, rms0, cache, first, p, self.end)
                    if wide is not None and wide.e > e:
                        rep_w, y_ww, before_w, after_w = self._solve(wide, sub_st, task, label + " (wider)")
                        n_eval += int(rep_w.get("n_eval", 0)) or rep_w["recorder"].iterations
                        prob, rep, y_w, before, after = wide, rep_w, y_ww, before_w, after_w
                        extended = (f"; solved again to {inp.nodes[wide.e]:.0f} m: it ran off the "
                                    "track beyond its horizon")
                        X_on = _run_on(nlp, y, prob, y_w, x, e_next, p, n_dec)   # (None unless cut short)
                D = prob.D
                kept = X_on is not None and _downstream_check(nlp, y, prob, y_w, x, e_next, p, n_dec, X_on)
                if kept:
                    y_w, after = prob.nlp.y0, before
                elif y_w is not prob.nlp.y0:
                    # a solution on the edge of a spin gives way (mloa_robust)
                    y_r, fragile, cost_r = robust_solution(nlp, y, prob.D, prob.nlp.y0, y_w, x, prob.a,
                                                           max(e_next, prob.e), p, n_dec, rep["evaluate"],
                                                           st.spin_margin)
                    if fragile:
                        y_w, after = y_r, cost_r
                        extended += fragile
                ok = bool(rep["success"])
                all_ok &= ok
                y[D] = y_w
                X = np.asarray(prob.states(y_w))
                log.append({"sweep": sweep + 1, "window": i + 1, "s_start_m": float(inp.nodes[a]),
                            "s_end_m": float(inp.nodes[e]), "n_decisions": int(len(D)),
                            "iterations": int(rep["recorder"].iterations), "converged": ok,
                            "status": str(rep["return_status"]) + extended + (
                                "; kept the start point: the solution spins the car in the next "
                                "window" if kept else ""),
                            "cost_change": float(after - before),
                            "wall_s": float(time.perf_counter() - t_window), "split": False,
                            "reverted": False})
            else:
                X = simulate_stretch(nlp, y, x, a, e, p, n_dec)
            if a < b < inp.n_steps:
                x = X[:, b - a - 1]
        if self.line is not None and len(windows) == len(plan) and self.end is not None:
            entry, n = self._line(y, x_run, sweep, rms0, task, note)
            log += entry
            n_eval += n
            all_ok &= all(w["converged"] for w in entry)
        return {"log": log, "n_eval": n_eval, "all_ok": all_ok, "status": ""}

    def _line(self, y, x0, sweep, rms0, task, note):
        """The line window (:func:`line_window`) of a whole sweep run from ``x0``: its decisions
        from their window's start to the line and over it; updates ``y``.  Returns ``(log,
        n_eval)`` (nothing when the time is up or the car spins from its start point)."""
        nlp, st, p, n_dec = self.nlp, self.st, self.p, self.n_dec
        inp = nlp.inp
        D, i = self.line
        a = self.plan[i][0]
        remaining = self.t_end - time.perf_counter()
        if remaining <= 0:
            return [], 0
        t0 = time.perf_counter()
        x = x0 if a == 0 else simulate_stretch(nlp, y, x0, 0, a, p, n_dec)[:, -1]
        if not np.all(np.isfinite(x)):
            return [], 0
        prob = WindowProblem(nlp, y, D, a, inp.n_steps, x, rms0, self.cache, self.end)
        if _spin_step(prob) is not None or (prob.wraps() and not prob.lap_finite()):
            return [], 0
        sub_st = dataclasses.replace(st, max_iter=int(st.window_iter), solver=st.window_solver,
                                     time_limit=0.0 if not np.isfinite(remaining) else remaining)
        label = f"mloa sweep {sweep + 1} line window{note}"
        rep, y_w, before, after = self._solve(prob, sub_st, task, label)
        kept = ""
        y_new = y.copy()
        y_new[D] = y_w
        if run_finite(nlp, y_new, x0, 0, inp.n_steps, p, n_dec) or not run_finite(
                nlp, y, x0, 0, inp.n_steps, p, n_dec):
            y[D] = y_w
        else:
            # its decisions also steer the lap's start, driven from the lap's own start state
            # and on past the horizon's stretch over the line, which the window does not see:
            # on Zandvoort the F1 car's section weight over the line spun it at 1073 m from the
            # lap's start, after every window had converged (docs/lts.md session 31)
            after = before
            kept = "; kept the start point: the solution spins the car from the lap's start"
        n = int(rep.get("n_eval", 0)) or rep["recorder"].iterations
        return [{"sweep": sweep + 1, "window": len(self.plan) + 1, "s_start_m": float(inp.nodes[a]),
                 "s_end_m": float(inp.nodes[inp.n_steps]), "n_decisions": int(len(D)),
                 "iterations": int(rep["recorder"].iterations), "converged": bool(rep["success"]),
                 "status": str(rep["return_status"]) + kept + LINE_WINDOW_NOTE,
                 "cost_change": float(after - before), "wall_s": float(time.perf_counter() - t0),
                 "split": False, "reverted": False}], n

    def _solve(self, prob, sub_st, task, label):
        """One window's solve: ``(report, decision, cost before, cost after)``; the solution is
        the window's start point unless it is feasible and no worse (or the start is infeasible)."""
        rep = self.local(prob.nlp, sub_st, _Sub(task, label))
        y_w = np.asarray(rep["y"] if rep["y"] is not None else prob.nlp.y0, float)
        v0, vw = rep["evaluate"](prob.nlp.y0), rep["evaluate"](y_w)
        before, after = v0[2], vw[2]
        better = after <= before or not window_feasible(v0)
        if not (better and window_feasible(vw)):
            y_w, after = prob.nlp.y0, before          # keep the window's start point
        return rep, y_w, before, after

    def _revert(self, y, y_start, x_at, i, rms0):
        """Undo this run's windows before window ``i``, latest first, until ``i`` has a start point.

        The windows before ``i`` saw their own horizons only: together they can hand window ``i``
        a start state from which every offset tried spins the car (Spielberg on a smooth road
        with a corner search since taken back, sweep 1: window 4, 1800 m long, docs/lts.md).
        The decisions from window ``j`` on are set back to their values at this run's start
        (whose lap was finite) for ``j = i - 1, i - 2, ...``; the first ``j`` after which
        window ``i`` has a start point wins.  Updates ``y``.

        Returns ``(j, x, prob)``: the first window undone, the state at window ``i``'s start
        and its problem; None when undoing every window does not help.
        """
        nlp, plan, first, p, cache = self.nlp, self.plan, self.first, self.p, self.cache
        a, b, e = plan[i]
        for j in sorted((w for w in x_at if w < i), reverse=True):
            a_j = plan[j][0]
            cand = y.copy()
            back = np.flatnonzero(first >= a_j)     # (y's last entry, the start speed, stays)
            cand[back] = y_start[back]
            x_i = x_at[j]
            if a > a_j:
                X = simulate_stretch(nlp, cand, x_at[j], a_j, a, p, self.n_dec)
                x_i = X[:, a - a_j - 1]
            if not np.all(np.isfinite(x_i)):
                continue
            prob = _start_problem(nlp, cand, a, b, e, x_i, rms0, cache, first, p, self.end)
            if prob is not None:
                y[:] = cand
                return j, x_i, prob
        return None


#: the end of the line window's log status (:meth:`_Chain._line`)
LINE_WINDOW_NOTE = " (the decisions over the line)"

#: a horizon cut short where the car spins ends this far before the spin [m]
SPIN_BACKOFF = 50.0


def _spin_step(prob: WindowProblem) -> int | None:
    """First step of the window's horizon (from ``a``) whose state is not finite, or None."""
    X = np.asarray(prob.states(prob.nlp.y0))
    bad = np.flatnonzero(~np.isfinite(X).all(axis=0))
    return None if len(bad) == 0 else int(bad[0])


def _start_problem(nlp, y, a, b, e, x, rms0, cache, first, p, end=None):
    """The window's problem from a start point whose lap is finite, or None.

    Later sweeps move a window's start state (the windows before it changed); its old
    pedal offsets may then spin the car beyond the part the previous window checked.
    The horizon is then cut ``SPIN_BACKOFF`` before the spin (the next window sees that
    corner again), else the offsets are reset to the speed tracker's (0).
    """
    inp = nlp.inp
    for reset in (False, True):
        y_try = y.copy()
        D = np.flatnonzero((first >= a) & (first < e))
        if reset:
            y_try[D[D < p]] = 0.0
        prob = WindowProblem(nlp, y_try, D, a, e, x, rms0, cache, end)
        k = _spin_step(prob)
        if k is None:
            if prob.wraps() and not prob.lap_finite():
                # over the line the next lap's first offsets spin the car from this exit (they
                # were solved from the lap's start, a limit lap can be that sensitive to it): the
                # flying-lap condition against the current start instead
                prob = WindowProblem(nlp, y_try, D, a, e, x, rms0, cache, EndTerms(end.u_ref, 0))
            return prob
        e_cut = int(np.searchsorted(inp.nodes, inp.nodes[a + k] - SPIN_BACKOFF))
        if e_cut > b:
            D = np.flatnonzero((first >= a) & (first < e_cut))
            prob = WindowProblem(nlp, y_try, D, a, e_cut, x, rms0, cache, end)
            if _spin_step(prob) is None:
                return prob
    return None


def _track_excess(nlp, X: np.ndarray, a: int) -> float:
    """Largest excess [m] of states ``X`` after steps ``a, a+1, ...`` over the constraints of a
    window's NLP: the track limits and, when the lap has a ``slip_limit``, the slip angles'
    bound in metres (:func:`.mloa_window_nlp.slip_excess`); NaN when they are not finite."""
    inp = nlp.inp
    k = X.shape[1]
    n = X[IDX["n"], :]
    if not np.all(np.isfinite(X)):
        return float("nan")
    if not k:
        return -np.inf
    exc = np.maximum(n - inp.w_left_lim_all[a + 1:a + 1 + k], -n - inp.w_right_lim_all[a + 1:a + 1 + k])
    if getattr(nlp, "slip_limit", 0.0) > 0:
        # a car that has spun can stay finite: the GT-like car on the hairpin slid at 1.15 rad
        # in the next window's horizon after a window's solution that stayed within the track
        for name in ("alpha_f", "alpha_r"):
            exc = np.maximum(exc, slip_excess(X[IDX[name], :], nlp.slip_limit, np.sqrt))
    return float(np.max(exc))


def _run_on(nlp, y, prob, y_w, x, e_next, p, n_dec) -> np.ndarray | None:
    """States from window ``prob``'s start to ``e_next`` with its decisions ``y_w`` (the rest as
    in ``y``); None when there is nothing beyond its horizon or ``y_w`` is its start point."""
    if e_next <= prob.e or y_w is prob.nlp.y0:
        return None
    y_new = y.copy()
    y_new[prob.D] = y_w
    return simulate_stretch(nlp, y_new, x, prob.a, e_next, p, n_dec)


def _leaves_track(nlp, y, prob, y_w, x, e_next, p, n_dec, X_on=None) -> bool:
    """True when window ``prob``'s solution ``y_w`` takes the car off the track, past the slip
    limit or into a spin between its horizon's end and ``e_next`` while its start point keeps it
    within them (a window that ends inside a corner complex: it cannot see the corner it arrives
    at too fast).  ``X_on``: the solution's states to ``e_next`` (:func:`_run_on`) when already
    simulated."""
    X_on = _run_on(nlp, y, prob, y_w, x, e_next, p, n_dec) if X_on is None else X_on
    if X_on is None:
        return False
    new = _track_excess(nlp, X_on, prob.a)
    if np.isfinite(new) and new <= 1e-3:
        return False
    y_old = y.copy()
    y_old[prob.D] = prob.nlp.y0
    old = _track_excess(nlp, simulate_stretch(nlp, y_old, x, prob.a, e_next, p, n_dec), prob.a)
    return bool(np.isfinite(old) and old <= 1e-3)


def _downstream_check(nlp, y, prob, y_w, x, e_next, p, n_dec, X_on=None) -> bool:
    """True when a window's solution must give way to its start point (the next window's sake).

    The window sees its horizon only; its new exit state can make the next window's current
    offsets spin the car beyond it (an exit faster than those offsets can shed).  The next
    window then has no finite start point.  So a solution that spins the car before the next
    window's horizon end ``e_next`` is replaced by the window's start point when that one does
    not; when both spin, the solution stays (the next window cuts its horizon or resets).
    """
    X_on = _run_on(nlp, y, prob, y_w, x, e_next, p, n_dec) if X_on is None else X_on
    if X_on is None or np.isfinite(X_on).all():
        return False
    y_old = y.copy()
    y_old[prob.D] = prob.nlp.y0
    return run_finite(nlp, y_old, x, prob.a, e_next, p, n_dec)


class _Sub:
    """Progress of a window's solve on the lap's bar: a description, no advance."""

    def __init__(self, task, prefix: str) -> None:
        self.task, self.prefix = task, prefix

    def advance(self, n=1, description: str = "") -> None:
        self.task.advance(0, description=f"{self.prefix}: {description}")


__all__ = ["solve_windows", "window_plan", "first_influence", "crossing", "line_window"]
