"""Candidates' laps by continuation along the Pareto front (``lts.warm_start: chain``).

A minimum-time lap of the MLOA is a local optimum that depends on where its window sweeps start
(docs/lts.md, session 11: laps of one set-up started from five different solutions spread over
30 ms on the Bahrain-like lap).  Started from one base lap, every candidate inherits the base's
progress, and those far from the base pay for the distance: the base candidate is favoured
(damping x 0.7 and x 1.4 both came out slower than the base x 1.0 by 17 and 41 ms, while
each of them, solved afresh, was 13 ms faster and 13 ms slower).  Here the candidates are put on
a path through the design space (nearest neighbours) and solved along it in two lanes that run
side by side: forward from one end afresh, each candidate from its predecessor's solution, and
backward from the other end afresh, each from its successor's; once the lanes have crossed, a
step starts from the better of its neighbour's two laps.  Every candidate keeps its faster lap.
Each warm lap then starts from a nearby set-up and every candidate is solved twice, from either
side (the ends afresh and warm), so no candidate is the base, and the laps along the path change
by what the set-up changes.

Nothing is pickled: a lap's solution travels (and is checkpointed) as a float vector
(:func:`pack_warm`).
"""

from __future__ import annotations

import numpy as np

from inerter.solver.optimiser.runner import Outcome


def pack_warm(warm: dict) -> np.ndarray:
    """A warm start (name -> float array) as one float vector: for each name (sorted) its
    length and characters, then its shape's size and the values."""
    parts = [np.array([float(len(warm))])]
    for name in sorted(warm):
        codes = np.array([float(ord(ch)) for ch in name])
        vals = np.atleast_1d(np.asarray(warm[name], float)).ravel()
        scalar = np.ndim(warm[name]) == 0
        parts += [np.array([float(len(codes))]), codes, np.array([float(vals.size), float(scalar)]), vals]
    return np.concatenate(parts)


def unpack_warm(vec) -> dict:
    """The inverse of :func:`pack_warm`."""
    vec = np.asarray(vec, float)
    out, i = {}, 1
    for _ in range(int(vec[0])):
        n = int(vec[i])
        name = "".join(chr(int(c)) for c in vec[i + 1:i + 1 + n])
        i += 1 + n
        size, scalar = int(vec[i]), bool(vec[i + 1])
        vals = vec[i + 2:i + 2 + size].copy()
        out[name] = float(vals[0]) if scalar else vals
        i += 2 + size
    return out


def pack_lap(trace: np.ndarray, warm: dict | None) -> np.ndarray:
    """A chain step's result: ``[len(trace), trace, packed warm]`` (no warm: an empty tail)."""
    trace = np.asarray(trace, float)
    tail = pack_warm(warm) if warm else np.zeros(0)
    return np.concatenate([[float(trace.size)], trace, tail])


def unpack_lap(vec) -> tuple[np.ndarray, dict | None]:
    """The inverse of :func:`pack_lap`: (packed trace, warm or None)."""
    vec = np.asarray(vec, float)
    n = int(vec[0])
    tail = vec[1 + n:]
    return vec[1:1 + n], (unpack_warm(tail) if tail.size else None)


def chain_order(X: np.ndarray) -> list[int]:
    """A path through the candidates' designs: nearest neighbours, from the one farthest from
    their centroid (an end of the front).

    The designs ``X`` (n, d) are scaled by each variable's range over the candidates (a variable
    they share is left out); ties go to the lower index, so the order is deterministic.
    """
    X = np.atleast_2d(np.asarray(X, float))
    n = len(X)
    if n == 0:
        return []
    span = np.ptp(X, axis=0)
    Z = (X - X.min(axis=0)) / np.where(span > 0, span, 1.0)
    first = int(np.argmax(np.linalg.norm(Z - Z.mean(axis=0), axis=1)))
    order, left = [first], set(range(n)) - {first}
    while left:
        cand = sorted(left)
        dist = np.linalg.norm(Z[cand] - Z[order[-1]], axis=1)
        nxt = cand[int(np.argmin(dist))]
        order.append(nxt)
        left.remove(nxt)
    return order


def chain_lanes(order: list[int]) -> list[list[tuple[int, int | None]]]:
    """The two lanes of a chain, as lists of steps ``(candidate, start_from)``.

    Forward: the first candidate afresh (``None``), each next one from its predecessor's
    solution.  Backward: the last candidate afresh, each previous one from its successor's
    solution.  Step ``j`` of both lanes is one round of :func:`run_chains`: a step starts from
    the best lap its source has *before* the round (the other lane's too, once the lanes have
    crossed), so the two laps of a round never wait for each other and run side by side.  Each
    end has a fresh lap and a warm one, each inner candidate two warm ones, from either side.
    One candidate: one lane of one fresh lap.

    Since session 26 (before: one lane, forward, the last candidate afresh, then backward from
    the better of its successor's two laps; the same 2N laps, one after the other): with
    ``--workers 2`` and more, the lanes nearly halve a layout's wall clock (3 candidates on the
    Bahrain-like lap: 280 s instead of 494 s).  Where the lanes have not crossed yet a step
    starts from its own lane's lap only; after the crossing both lanes start from the better of
    two (the forward pass did not before).
    """
    n = len(order)
    if n == 0:
        return []
    forward = [(order[0], None)] + [(order[k], order[k - 1]) for k in range(1, n)]
    if n == 1:
        return [forward]
    backward = [(order[-1], None)] + [(order[k], order[k + 1]) for k in range(n - 2, -1, -1)]
    return [forward, backward]


def chain_laps(n: int) -> int:
    """How many laps a chain of ``n`` candidates runs (both lanes)."""
    return sum(len(lane) for lane in chain_lanes(list(range(n))))


def run_chains(runner, ckpt, payloads: dict, designs: dict, task, *, on_step=None) -> dict:
    """Every layout's chain, round by round; the steps of one round (both lanes of every layout,
    :func:`chain_lanes`) run side by side.

    Parameters
    ----------
    runner : EvaluationRunner
    ckpt : Checkpoint
        Each round's laps are recorded (batch ``lanes/<round>``, index: the step's position in
        the round: the layouts in order, each layout's forward lane before its backward one).
    payloads : dict
        Layout name -> list of lap payloads (one per candidate, without ``warm``).
    designs : dict
        Layout name -> the candidates' designs (n, d), for :func:`chain_order`.
    task : callable
        Module-level ``task(payload) -> pack_lap(...)``.
    on_step : callable, optional
        Called after each round with the number of laps it ran.

    Returns
    -------
    dict
        Layout name -> list (per candidate) of dicts ``{"outcome": Outcome of its faster lap
        (value: the packed trace), "passes": [lap time or None per lane, forward first]}``.

    A round's laps start from laps of earlier rounds only, and every round waits for all its
    laps: the numbers do not depend on the runner, its workers or the order laps finish in.
    """
    names = list(payloads)
    lanes = {n: chain_lanes(chain_order(designs[n])) for n in names}
    best: dict = {n: {} for n in names}      # candidate -> (lap time, trace, warm)
    passes: dict = {n: {} for n in names}    # candidate -> {lane: lap time or None}
    errors: dict = {n: {} for n in names}
    rounds = max((len(lane) for n in names for lane in lanes[n]), default=0)
    for j in range(rounds):
        active = [(n, li) for n in names for li, lane in enumerate(lanes[n]) if j < len(lane)]
        batch = []
        for n, li in active:
            k, src = lanes[n][li][j]
            pl = dict(payloads[n][k])
            if src is not None and src in best[n]:
                pl["warm"] = best[n][src][2]
            batch.append(pl)
        key = f"lanes/{j}"
        done = {i: o for i, o in ckpt.outcomes(key).items() if i < len(batch)}
        outs = runner.map(task, batch, skip=done, on_result=lambda o, key=key: ckpt.record(key, o))
        for (n, li), o in zip(active, outs, strict=True):   # after the round: its laps' starts are fixed
            k = lanes[n][li][j][0]
            if not o.ok:
                passes[n].setdefault(k, {})[li] = None
                errors[n].setdefault(k, o.error)
                continue
            trace, warm = unpack_lap(o.value)
            lap = float(trace[0])          # the packed trace starts with the lap time
            passes[n].setdefault(k, {})[li] = lap
            if k not in best[n] or lap < best[n][k][0]:
                best[n][k] = (lap, trace, warm)
        if on_step is not None:
            on_step(len(batch))
    out = {}
    for n in names:
        rows = []
        for k in range(len(payloads[n])):
            if k in best[n]:
                o = Outcome(k, True, best[n][k][1], "", 1)
            else:
                o = Outcome(k, False, None, errors[n].get(k, "no lap"), 1)
            laps = passes[n].get(k, {})
            rows.append({"outcome": o, "passes": [laps[li] for li in sorted(laps)]})
        out[n] = rows
    return out


def lane_noise(passes: list[list[float | None]]) -> dict:
    """How far apart one candidate's laps from the chain's two lanes came out: the solver-path
    noise of a lap, measured on the layout's own laps.

    Every candidate of a chain (two or more candidates) is solved twice, from either side, and
    keeps its faster lap; the two laps are local optima of one minimum-time problem, so their
    difference is what the start alone moves a lap by (docs/lts.md, session 26: 1-110 ms on the
    Bahrain-like lap).  Lap times of different set-ups closer than that are not ranked reliably.

    Parameters
    ----------
    passes : list of list of float or None
        Per candidate, its lap time [s] per lane (None: that lap failed).

    Returns
    -------
    dict
        ``path_noise_s``: the largest difference [s] between a candidate's two lanes;
        ``path_noise_median_s``: their median [s]; ``lanes_compared``: how many candidates had
        two finite laps.  The times are None when no candidate had two (one candidate, failed
        laps, or a layout not run as a chain).
    """
    diffs = [
        abs(p[0] - p[1])
        for p in passes
        if len(p) == 2 and all(t is not None and np.isfinite(t) for t in p)
    ]
    if not diffs:
        return {"path_noise_s": None, "path_noise_median_s": None, "lanes_compared": 0}
    return {
        "path_noise_s": float(max(diffs)),
        "path_noise_median_s": float(np.median(diffs)),
        "lanes_compared": len(diffs),
    }


def ranking_margin(laps, noise: float | None) -> dict:
    """Whether the fastest candidate's lead is larger than the path noise.

    Parameters
    ----------
    laps : array_like
        The candidates' lap times [s] (NaN: failed).
    noise : float or None
        The path noise [s] (:func:`lane_noise`), None when unknown.

    Returns
    -------
    dict
        ``chosen_margin_s``: the second-fastest lap minus the fastest [s] (None with fewer than
        two laps); ``ranking_resolved``: the margin exceeds the noise (None when either is
        unknown).  The noise is a difference of two laps of one set-up, the margin a difference
        of two laps of two set-ups: both carry one solver path each, so they compare directly.
    """
    t = np.sort(np.asarray(laps, float)[np.isfinite(np.asarray(laps, float))])
    margin = float(t[1] - t[0]) if t.size >= 2 else None
    resolved = None if margin is None or noise is None else bool(margin > noise)
    return {"chosen_margin_s": margin, "ranking_resolved": resolved}
