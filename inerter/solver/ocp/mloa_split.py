"""Split sweeps: the MLOA's window sweep over two processes (``split_sweeps``).

A sweep of :mod:`.mloa_windows` is sequential: window ``i + 1`` starts where window ``i``
leaves the car.  A *split* sweep solves windows ``0..k-1`` in this process while windows
``k..`` are solved at the same time in a forked one (:func:`run_aside`), from the state the
lap had at the sweep's start; the next, unsplit sweep starts from the merged lap, and only
an unsplit sweep can declare convergence (docs/lts.md, "MLOA: session 5").

* Where the halves run cannot change a number: without fork, or in a daemonic process that
  may not have children, the second half runs here after the first, with the same result.
* The junction (the second half's stale start state) costs the next sweep work; so the split
  is after a long straight (:func:`straight_time`), where a difference in the start state
  dies out, between halves of about equal expected work (:func:`window_work`,
  :func:`split_index`), or not at all.
"""

from __future__ import annotations

import numpy as np

from inerter.model.vehicle.dynamics import IDX
from inerter.progress import null_task  # (the second process of a split sweep: the bar is the first's)
from inerter.solver.ocp.mloa_nlp import run_finite, simulate_stretch

#: windows a split sweep's second half solves before the first one it keeps (module docstring)
SPLIT_OVERLAP = 1
#: a split sweep's halves may each take at most this share of the sweep's work
SPLIT_MAX_SHARE = 0.65
#: the second half starts after at least this long on the throttle since the last apex [s]
SPLIT_MIN_STRAIGHT = 5.0


def split_index(work: np.ndarray, straight: np.ndarray | None = None, overlap: int | None = None,
                max_share: float | None = None, min_straight: float | None = None) -> int:
    """The first window a split sweep's second half keeps, or 0 for no split.

    The second half also solves the ``overlap`` windows before it (and drops them): its work
    is ``sum(work[k - overlap:])`` against the first half's ``sum(work[:k])``.  Among the
    windows where neither half has more than ``max_share`` of the work, the one after the
    longest ``straight`` (the time since the previous corner's apex [s]) is taken, when that
    is at least ``min_straight``: on the throttle, a difference in the start state dies out
    (the speed's at ~0.2-0.3 1/s: power and drag; the ride's in a second), so the second
    half's stale start state costs the next sweep little (:func:`split_sweep`).  Without
    ``straight``, the best-balanced window.  The defaults are the module's ``SPLIT_*``.
    """
    overlap = SPLIT_OVERLAP if overlap is None else overlap
    max_share = SPLIT_MAX_SHARE if max_share is None else max_share
    min_straight = SPLIT_MIN_STRAIGHT if min_straight is None else min_straight
    work = np.asarray(work, float)
    n = len(work)
    ks = np.arange(overlap + 1, n)
    if len(ks) == 0:
        return 0
    c = np.concatenate([[0.0], np.cumsum(work)])
    first, second = c[ks], c[n] - c[ks - overlap]
    if straight is None:
        return int(ks[int(np.argmin(np.abs(first - second)))])
    ok = np.maximum(first, second) <= max_share * c[n]
    T = np.where(ok, np.asarray(straight, float)[ks], -np.inf)
    best = int(np.argmax(T))
    return int(ks[best]) if T[best] >= min_straight else 0


def _reference_time(inp) -> np.ndarray:
    """Time along the reference speed profile at the nodes [s] (trapezoids in 1/v)."""
    v = np.asarray(inp.v_ref_nodes, float)
    return np.concatenate([[0.0], np.cumsum(np.diff(np.asarray(inp.nodes, float)) * 2.0 / (v[1:] + v[:-1]))])


def straight_time(inp, plan) -> np.ndarray:
    """Reference time from the previous corner's apex to each window's start [s] (0: none before)."""
    from scipy.signal import find_peaks

    t_ref = _reference_time(inp)
    apexes, _ = find_peaks(-np.asarray(inp.v_ref_nodes, float), prominence=1.0)   # mloa_guess's corners
    out = []
    for a, _, _ in plan:
        before = apexes[apexes < a]
        out.append(float(t_ref[a] - t_ref[before[-1]]) if len(before) else 0.0)
    return np.array(out)


def window_work(nlp, y: np.ndarray, plan, p: int, n_dec: int) -> np.ndarray:
    """Expected work of each window's solve [steps s]: its horizon's steps times its time to gain.

    An iteration costs about the horizon's steps; the iterations a window needs grow with how
    far its start lies from its optimum, which the time the lap of ``y`` loses over the horizon
    against the reference speed profile (the QSS's) measures.  The Bahrain-like lap's first
    sweep took 18.7, 11.9, 12.9, 12.1, 15.2, 3.6, 9.8, 0.6 and 0.4 s per window: halves of equal
    horizon steps would be 56 | 30 s, halves of equal work by this measure 43 | 42 s (no
    overlap).  It is computed from the lap, not from timings, so the split (and the lap) does
    not depend on the machine.  The floor (1 % of the horizon's reference time) keeps every
    weight positive.
    """
    inp = nlp.inp
    X = simulate_stretch(nlp, y, np.array(nlp.x_start, float), 0, inp.n_steps, p, n_dec)
    t = np.concatenate([[float(nlp.x_start[IDX["t"]])], X[IDX["t"]]])
    t_ref = _reference_time(inp)
    work = []
    for a, _, e in plan:
        ref = t_ref[e] - t_ref[a]
        gap = (t[e] - t[a]) - ref
        work.append((e - a) * max(gap, 0.01 * ref) if np.isfinite(gap) else float(e - a))
    return np.array(work)


def split_sweep(ctx, y: np.ndarray, k: int, sweep: int, rms0: float, task) -> dict:
    """A sweep whose windows ``k..`` are solved at the same time as windows ``0..k-1``.

    Windows ``0..k-1`` run in this process as usual.  Windows ``k - SPLIT_OVERLAP..`` run at
    the same time in a second process (:func:`run_aside`), from the state at the first one's
    start on the lap before the sweep (the first half has not moved it yet); the overlap's
    windows bring that stale state closer to what the first half will leave at window ``k``,
    and are then dropped.  Each half commits the decisions whose first influence lies in its
    own stretch.  The next sweep starts from the true, merged lap; a split sweep cannot
    declare convergence.  The report has ``split`` True (False: the lap before the sweep spins
    before the junction, and the sweep ran unsplit).
    """
    nlp, plan = ctx.nlp, ctx.plan
    a_k = plan[k][0]
    j = k - SPLIT_OVERLAP
    x0 = np.array(nlp.x_start, float)
    x_j = simulate_stretch(nlp, y, x0, 0, plan[j][0], ctx.p, ctx.n_dec)[:, -1]
    if not np.all(np.isfinite(x_j)):     # the lap spins before the junction: an unsplit sweep
        return ctx.run(y, x0, range(len(plan)), sweep, rms0, task)
    y2, y_before = y.copy(), y.copy()

    def second_half():
        out = ctx.run(y2, x_j, range(j, len(plan)), sweep, rms0, null_task())
        out["log"] = [w for w in out["log"] if w["window"] > k]      # the overlap's windows: dropped
        return dict(out, y=y2)

    wait = run_aside(second_half)
    out1 = ctx.run(y, x0, range(k), sweep, rms0, task,
                   note=f" (windows {k + 1}-{len(plan)} in a second process)")
    out2 = wait()
    own = np.flatnonzero(ctx.first >= a_k)      # (a start-speed decision, last in y, is no window's)
    y[own] = out2["y"][own]
    dropped, n = "", nlp.inp.n_steps
    if not run_finite(nlp, y, x0, 0, n, ctx.p, ctx.n_dec):
        # the second half's decisions, solved from the stale state, spin the car from the state
        # the first half leaves (the F1 car on Zandvoort: the merged lap spun past 2234 m, the
        # next sweep had no start there and the sweeps stopped at the initial guess's lap): they
        # are dropped, and the next (unsplit) sweep solves those windows from the true state
        y[own] = y_before[own]
        dropped = "; dropped: with the first half's decisions the lap spun the car"
        if not run_finite(nlp, y, x0, 0, n, ctx.p, ctx.n_dec):   # (the first half's own spins it too)
            y[:] = y_before
            dropped = "; dropped: the merged lap spun the car, and so did the first half's alone"
    for entry in out1["log"] + out2["log"]:
        entry["split"] = True
    for entry in out2["log"] + (out1["log"] if dropped.endswith("alone") else []):
        entry["status"] += dropped
    return {"log": out1["log"] + out2["log"], "n_eval": out1["n_eval"] + out2["n_eval"],
            "all_ok": out1["all_ok"] and out2["all_ok"] and not dropped,
            "status": out1["status"] or out2["status"], "split": True}


def run_aside(fn):
    """Start ``fn()`` in a forked process; returns ``wait()``, which returns its result.

    Where the platform cannot fork, or the second process fails, ``wait`` runs ``fn`` here:
    the same numbers, only later (``fn`` must not depend on what this process does
    meanwhile; it gets a copy of the memory at the fork).
    """
    import multiprocessing as mp

    if "fork" not in mp.get_all_start_methods():
        return fn
    ctx = mp.get_context("fork")
    recv, send = ctx.Pipe(duplex=False)

    def target():
        try:
            send.send(("ok", fn()))
        except BaseException as exc:  # noqa: BLE001 - reported to the parent, which re-runs fn
            send.send(("error", f"{type(exc).__name__}: {exc}"))

    proc = ctx.Process(target=target, daemon=True)
    try:
        proc.start()
    except (AssertionError, OSError):     # a daemonic worker (dask, a pool) may have no children
        recv.close()
        send.close()
        return fn
    send.close()

    def wait():
        try:
            kind, value = recv.recv()
        except (EOFError, OSError):
            kind, value = "error", "the second process ended without a result"
        proc.join()
        recv.close()
        return value if kind == "ok" else fn()

    return wait

__all__ = ["split_index", "straight_time", "window_work", "split_sweep", "run_aside",
           "SPLIT_OVERLAP", "SPLIT_MAX_SHARE", "SPLIT_MIN_STRAIGHT"]
