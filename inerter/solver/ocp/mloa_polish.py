"""The whole lap after the window sweeps (``MloaSettings.polish_iter``).

The window sweeps (:mod:`.mloa_windows`) are a block-coordinate descent: each window's NLP moves
its own decisions with the rest of the lap held.  Where the lap couples its windows (a racing
line whose exit sets the next corner's entry, a top-speed straight where the line costs nothing
but leads somewhere), the sweeps stop at a point that is stationary for every window but not for
the whole lap, and which such point depends on where they started.  On the Bahrain-like lap
(docs/lts.md, session 11) laps of one set-up from different starts, all converged, spread over
30 ms; L-BFGS-B on the whole lap from two of them (130.267 and 130.282 s) reached 130.182 and
130.187 s.  This runs that whole-lap solver (:func:`.mloa_nlp.solve_lbfgsb`) from the sweeps'
chosen lap and start, with its own iteration budget.
"""

from __future__ import annotations

import dataclasses
import time

import casadi as ca
import numpy as np

from inerter.solver.ocp.mloa_nlp import FLYING_TOL, solve_lbfgsb, start_state

#: how far [m] past the track's edge a warm lap may go for :func:`warm_whole_lap` to start from it
#: (a flying lap too): the warm laps of damping x 0.7-1.4, inertance x 0.5-2 and spring x 1.25 on
#: the Bahrain-like lap went up to 0.14 m past it and the whole lap brought them back; the
#: warm laps that were no flying lap (downforce x 1.05 and more, inertance x 3) went 0.24-0.93 m
#: past it (docs/lts.md session 24)
WARM_EXCESS = 0.25

#: bound on the relative start-speed change [-] a periodic whole-lap solve may make (its last
#: decision, ``sigma_0`` of :mod:`.mloa_nlp`): the start carried to the end by the solves
#: before it moved by 1.5 m/s of ~60 (the F1 car on the hairpin, session 29)
PERIODIC_RANGE = 0.05

#: times the whole-lap solve is run again with more of the sweeps' decisions held where its lap
#: sat on a spin edge (:func:`polish`)
HOLD_TRIES = 2


def polish(nlp, rep: dict, y: np.ndarray, st, bar, time_left: float = 0.0) -> dict:
    """Whole-lap L-BFGS-B from the window solver's lap ``y`` (report ``rep``).

    With ``periodic_start`` the lap must end as it starts.  The first solve holds the start (the
    sweeps' own); when its lap ends more than :data:`~.mloa_nlp.FLYING_TOL` from its start speed
    (ending faster costs a held start nothing), the next solve owns the start speed (the last
    decision, within :data:`PERIODIC_RANGE`) and its penalty asks the end speed to be the start
    speed, neither slower nor faster (``solve_lbfgsb(periodic=True)``); the start speed found is
    then written into the start (:func:`_bake`).  Before (session 30) the start was carried to
    the end instead, and each carry raised it again: the F1 car on the hairpin went through six
    solves whose starts crept up by 0.44, 0.18, 0.15, 0.13, 0.10, 0.08 m/s to a lap dearer than
    the sweeps' (cost 21.701 against 21.693).  A lap that still does not end as it starts (the
    start's other states, or the range) has its start carried to its end
    (:meth:`.mloa_periodic.PeriodicStart.carry`) and the solve goes on from there, within the
    one budget.

    A lap that spins the car from a start ``spin_margin`` off where the sweeps' lap does not
    (:func:`_fragile`: the windows' own test, which the whole-lap solve does not know) is not
    the answer.  The solve is run again from the sweeps' lap with the decisions of the window
    where that lap spun held at the sweeps' values (:func:`held_decisions`: those whose first
    influence lies between the window's start and the spin), up to :data:`HOLD_TRIES` times,
    each adding the window of its own lap's spin; each run has its own ``polish_iter`` budget.
    Norisring (ISO B; docs/lts.md, sessions 21 and 22): the whole lap had put the last hairpin's
    exit on the edge of a power-on spin; with the decisions of the window it spun in held, the
    second run found a lap 54 ms faster than the sweeps' that survives the test, converged.

    Parameters
    ----------
    nlp : LapNlp
        The lap's expressions; its start is a parameter, set to the windows' chosen start
        (``rep["x_start"]``, the periodic flying start of the lap ``y``).
    rep : dict
        The window solver's report.
    y : array
        Its chosen decision.
    st : MloaSettings
        ``polish_iter`` is the budget; the penalties, ``tol``, ``gtol``, ``stall_iter`` and
        ``polish_stall_eval`` (its evaluation window) are the whole-lap solver's;
        ``spin_margin`` the start-speed change a lap must survive.
    bar : callable
        The progress-bar factory (``bar(name, total=...)``).
    time_left : float
        What is left of the lap's ``time_limit`` [s] (0: no limit); the solves stop there.

    Returns
    -------
    dict
        ``y`` and ``x_start`` (the lap and its start), ``values`` (``(lap, rms, cost, max excess,
        flying)``), ``success`` (the last solve's stall test met and, periodic, the lap ending as
        it starts), ``return_status``, ``iterations`` (= ``len(history)``), ``n_eval``, ``carries``,
        ``history`` (the solves' iterates, numbered from 0, without their starts), ``held`` (the
        decisions held at the sweeps' values in the run returned) and ``fragile`` (its lap spins
        the car from a start ``spin_margin`` off and the sweeps' lap does not; the caller keeps
        the sweeps' lap).
    """
    y = np.array(y, float)
    t_end = time.perf_counter() + time_left if time_left > 0 else np.inf
    totals = {"n_eval": 0, "carries": 0, "history": []}
    held = np.zeros(len(y), bool)
    out: dict = {}
    for attempt in range(HOLD_TRIES + 1):
        if attempt and time.perf_counter() >= t_end:
            break
        name = "mloa: whole lap" + (f", {int(held.sum())} decisions held off a spin edge" if attempt else "")
        run = _whole_lap(nlp, rep, y, st, bar, name, t_end, held, totals)
        if attempt == 0 or not run["fragile"] or better(out["values"], run["values"], FLYING_TOL):
            # a held run replaces the run before it only as a robust lap or a cheaper one
            out = run
        if not run["fragile"]:
            break
        k = spin_step(nlp, run["y"], run["x_start"], st.spin_margin)
        more = held_decisions(nlp.inp, k) if k is not None else np.zeros(0, int)
        more = more[~held[more]]
        if len(more) == 0:
            break
        held[more] = True
    out.update(iterations=len(totals["history"]), n_eval=totals["n_eval"], carries=totals["carries"],
               history=totals["history"])
    return out


def _whole_lap(nlp, rep: dict, y: np.ndarray, st, bar, name: str, t_end: float, held: np.ndarray,
               totals: dict) -> dict:
    """One whole-lap run of :func:`polish` from the sweeps' lap ``y`` and start, the decisions
    ``held`` fixed at their values in ``y``; adds its evaluations, carries and iterates to
    ``totals``."""
    from inerter.solver.ocp.mloa_periodic import PeriodicStart, lap_eval_function

    lb, ub = np.array(nlp.lb, float), np.array(nlp.ub, float)
    lb[held], ub[held] = y[held], y[held]
    whole = dataclasses.replace(nlp, y0=np.array(y, float), lb=lb, ub=ub)
    x_start = rep.get("x_start")
    if x_start is not None and nlp.p is not None:
        whole.x_start = np.array(x_start, float)
        whole.p_value = ca.DM(whole.x_start)
    periodic = None
    if st.periodic_start and nlp.p is not None and nlp.x_end is not None:
        periodic = PeriodicStart(whole, lap_eval_function(nlp, st.q1, st.q2), nlp.line_reset)
    # joint: the solve owns the start speed and asks the end to match it (module docstring), from
    # the first lap that does not end as it starts on
    budget, carries, joint = int(st.polish_iter), 0, False
    out: dict = {"y": np.array(y, float), "values": rep["evaluate"](y), "success": False,
                 "x_start": None if whole.x_start is None else np.array(whole.x_start),
                 "return_status": "no time left for the whole lap"}
    best: dict | None = None       # the cheapest flying lap within the track of the solves
    with bar(name, total=budget + 1) as task:
        while budget > 0 and time.perf_counter() < t_end:
            left = t_end - time.perf_counter() if np.isfinite(t_end) else 0.0
            sub = dataclasses.replace(st, solver="lbfgsb", max_iter=budget, time_limit=left)
            r = solve_lbfgsb(whole, sub, task, stall_eval=st.polish_stall_eval, periodic=joint)
            # the recorder's first entry is the solve's start (the lap before it)
            steps = r["recorder"].history[1:]
            budget -= max(len(steps), 1)
            totals["n_eval"] += int(r.get("n_eval", 0))
            n0 = len(totals["history"])
            totals["history"] += [dict(h, iteration=n0 + k) for k, h in enumerate(steps)]
            y_r = np.asarray(r["y"], float)
            if joint:
                y_r = _bake(periodic, y_r)
            vals = periodic.values(y_r) if periodic is not None else r["evaluate"](y_r)
            ends_as_starts = periodic is None or abs(vals[4]) <= FLYING_TOL
            out = {"y": y_r, "x_start": None if whole.x_start is None else np.array(whole.x_start),
                   "values": vals, "success": bool(r["success"]) and ends_as_starts,
                   "return_status": str(r["return_status"]) if ends_as_starts else
                   f"not a flying lap: it ends {-vals[4]:+.2f} m/s from its start speed (tolerance "
                   f"{FLYING_TOL:g} m/s) {'with the start speed solved for and ' if joint else 'after '}"
                   f"{carries} carried starts; last solve: {r['return_status']}"}
            # the best of the solves: valid (finite, within the track, ending at least as fast
            # as it starts), a lap that ends as it starts before one that does not, then the
            # cheaper.  (By cost alone, the F1 car on the hairpin kept its lap after the first
            # carried start, 0.18 m/s off its start, over the periodic lap five carries later:
            # each carry raised the start and the line deviation with it; session 29.)
            if better((np.nan, np.nan, np.inf), vals, FLYING_TOL) and (
                    best is None or _rank(vals, periodic) < _rank(best["values"], periodic)):
                best = out
            if ends_as_starts or not np.isfinite(vals[0]):
                break
            if not joint:
                # it ends faster than it starts (the held start): the next solves own it
                joint = True
                whole.lb, whole.ub = np.array(lb), np.array(ub)
                whole.lb[-1], whole.ub[-1] = -PERIODIC_RANGE, PERIODIC_RANGE
            elif periodic.carry() == 0.0:
                break
            else:
                carries += 1
            whole.y0 = y_r
    totals["carries"] += carries
    # a carried start can take the lap off the track: the cheapest valid lap of the solves is it
    if best is not None:
        out = best
    out["held"] = np.flatnonzero(held)
    out["fragile"] = best is not None and _fragile(nlp, out, y, x_start, st.spin_margin)
    return out


def _bake(periodic, y: np.ndarray) -> np.ndarray:
    """Write the start-speed decision of ``y`` (its last entry, relative) into the start of
    ``periodic`` (:func:`.mloa_nlp.start_state`); returns ``y`` with that entry 0, the same lap."""
    y = np.array(y, float)
    if y[-1] != 0.0:
        periodic.set(start_state(np.asarray(periodic.nlp.x_start, float), float(y[-1])))
        y[-1] = 0.0
    return y


def _rank(vals: tuple, periodic) -> tuple:
    """Order of a whole-lap solve's lap ``vals`` (``(lap, rms, cost, max excess, flying)``):
    ending as it starts (periodic, within :data:`~.mloa_nlp.FLYING_TOL`) first, then the cost."""
    return (periodic is not None and abs(vals[4]) > FLYING_TOL, vals[2])


def spin_step(nlp, y: np.ndarray, x_start, margin: float) -> int | None:
    """The first RK4 step [-] whose state is not finite when decision ``y`` drives the whole lap
    from ``x_start`` with the speed ``margin`` higher or lower (:func:`.mloa_robust.first_spin`
    over the whole lap), None when both stay finite or there is no start to perturb."""
    from inerter.solver.ocp.mloa_robust import first_spin

    if x_start is None:
        return None
    inp = nlp.inp
    K, p, n_dec = inp.n_steps, inp.n_controls, inp.n_controls + inp.n_sections
    return first_spin(nlp, np.asarray(y, float), np.asarray(x_start, float), 0, K, p, n_dec, margin)


def held_decisions(inp, k: int) -> np.ndarray:
    """The decisions [-] of the window step ``k`` lies in (:func:`.mloa_windows.window_plan`: from
    the window's start, before the corner's braking point, to the next window's) whose first
    influence on the lap (:func:`.mloa_windows.first_influence`) lies between that start and
    ``k``: the corner's braking, turn-in and exit as far as the car got."""
    from inerter.solver.ocp.mloa_windows import first_influence, window_plan

    n_dec = inp.n_controls + inp.n_sections
    plan = window_plan(inp.nodes, inp.v_ref_nodes, inp.n_steps)
    a = next((a for a, b, _ in plan if a <= k < b), plan[-1][0])
    first = first_influence(inp, n_dec)
    return np.flatnonzero((first >= a) & (first <= k))


def _fragile(nlp, out: dict, y: np.ndarray, x_start, margin: float) -> bool:
    """Whether the whole lap's lap ``out`` spins the car from its start with the speed
    ``margin`` higher or lower (:func:`.mloa_robust.survives` over the whole lap) while the
    sweeps' lap ``y`` from ``x_start`` does not: the windows' own test, which the whole-lap
    solve would otherwise step around.  Norisring (ISO B, session 21): the whole lap gained 20 ms
    and exited the last hairpin on the edge of a power-on spin, which 0.04 m/s more at the start
    line, or 12 um of front hub position, tipped over 1.6 km later."""
    from inerter.solver.ocp.mloa_robust import survives

    if margin <= 0 or x_start is None or out.get("x_start") is None:
        return False
    inp = nlp.inp
    K, p, n_dec = inp.n_steps, inp.n_controls, inp.n_controls + inp.n_sections
    if survives(nlp, out["y"], out["x_start"], 0, K, p, n_dec, margin):
        return False
    return survives(nlp, np.asarray(y, float), np.asarray(x_start, float), 0, K, p, n_dec, margin)


def better(values_before: tuple, values_after: tuple, flying_tol: float) -> bool:
    """Whether the polished lap replaces the windows' lap: finite, within the track (excess at
    most 1 mm past the margin), a flying lap, and a lower cost ``q1 T + q2 RMS``.

    ``values_*`` are ``(lap, rms, cost, max excess, flying)`` of the lap evaluators (only the
    cost of ``values_before`` is read).
    """
    lap, _, cost, exc, fly = values_after
    return bool(np.isfinite(lap) and exc <= 1e-3 and fly <= flying_tol and cost < values_before[2])


def replaces(values_before: tuple, values_after: tuple, flying_tol: float, periodic: bool) -> bool:
    """Whether the whole lap's lap replaces the sweeps': :func:`better`, or, with a periodic
    start, a valid lap that ends as it starts (within ``flying_tol``) in place of one that does
    not, whatever their costs.  Laps from different starts are different problems: a lap that
    ends faster than it starts is no flying lap, and its cost no measure (the F1 car on the
    hairpin: the sweeps' lap 21.140 s, ending 0.4 m/s faster than it starts, cost 21.68; the
    whole lap's periodic lap 20.946 s, cost 21.70 with the line deviation of the faster start;
    docs/lts.md session 29)."""
    if better(values_before, values_after, flying_tol):
        return True
    lap, _, _, exc, fly = values_after
    return bool(periodic and np.isfinite(lap) and exc <= 1e-3 and abs(fly) <= flying_tol
                and abs(values_before[4]) > flying_tol)


def warm_whole_lap(nlp, st, bar, time_left: float = 0.0) -> dict | None:
    """A warm-started lap solved by the whole-lap L-BFGS-B alone (``warm_whole_lap``).

    A warm start (decide's laps: another set-up of the car from the base lap's solution) lies
    next to a local optimum of the new lap: the set-up moves the optimum a little and the
    whole-lap solver follows it, where the window sweeps solve each corner again from where the
    lap before it left the car.  So :func:`polish` runs from the warm lap itself (the same
    solve, tests, held-decision runs and periodic carries as after the sweeps), and its lap is
    the answer when it is worth it:

    * the warm lap is a flying lap and within :data:`WARM_EXCESS` of the track's edge, else the
      sweeps bring it back (more downforce: the reference speed the controls are offsets on
      has moved; a softer damper: the car spins on the base lap's controls);
    * the solve converged (its stall test; periodic: the lap ends as it starts) with no
      decision held and no fragile lap (a spin from a start ``spin_margin`` off), and its lap
      is within the track (1 mm) and a flying lap.

    Returns None when one of these fails (the caller runs the sweeps from the warm lap, as
    before), else a report as :func:`.mloa_windows.solve_windows`'s, with ``whole_lap`` the
    polish's own and ``nlp``'s start moved to the lap's (periodic carries).
    """
    from inerter.progress import null_task
    from inerter.solver.ocp.mloa_nlp import Recorder
    from inerter.solver.ocp.mloa_periodic import lap_eval_function

    F = lap_eval_function(nlp, st.q1, st.q2)

    def evaluate(y):
        return tuple(float(v) for v in F(y, nlp.params()[1])[:5])

    y0 = np.array(nlp.y0, float)
    start = evaluate(y0)
    flying = abs(start[4]) if st.periodic_start else start[4]     # (periodic: it ends as it starts)
    if not (np.isfinite(start[0]) and start[3] <= WARM_EXCESS and flying <= FLYING_TOL):
        return None
    x0 = None if nlp.x_start is None else np.array(nlp.x_start, float)
    prep = polish(nlp, {"x_start": x0, "evaluate": evaluate}, y0, st, bar, time_left=time_left)
    vals = prep["values"]
    taken = (bool(prep["success"]) and not prep["fragile"] and not len(prep["held"])
             and np.isfinite(vals[0]) and vals[3] <= 1e-3 and vals[4] <= FLYING_TOL)
    if not taken:
        return None
    if prep["x_start"] is not None and nlp.p is not None:
        nlp.x_start = np.array(prep["x_start"], float)
        nlp.p_value = ca.DM(nlp.x_start)
    rec = Recorder(evaluate, null_task())   # (the whole-lap solve has its own bar)
    rec.record(y0, start)
    rec.history += [dict(h, iteration=rec.iterations + h["iteration"], stage="whole lap")
                    for h in prep["history"]]
    rec.iterations += len(prep["history"])
    report = {"taken": True, "fragile": False, "converged": True, "from": "warm start",
              "status": str(prep["return_status"]), "iterations": int(prep["iterations"]),
              "n_evaluations": int(prep["n_eval"]), "carries": int(prep["carries"]), "held": 0,
              "lap_before_s": float(start[0]), "lap_after_s": float(vals[0])}
    return {"success": True, "handed_over": False, "recorder": rec, "y": np.array(prep["y"], float),
            "return_status": f"converged: the whole lap from the warm start ({prep['return_status']})",
            "evaluate": evaluate, "n_eval": int(prep["n_eval"]), "windows": [],
            "x_start": None if nlp.x_start is None else np.array(nlp.x_start, float),
            "whole_lap": report}
