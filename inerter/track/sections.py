"""Crossing points of two lines, the sections between them and smooth section weights (fig. 6-17).

Used by MLOA level 1 (:mod:`inerter.solver.ocp.line`): the shortest-path and
minimum-curvature lines cross at points the car must pass whatever its line;
the lap is split into sections there and each section gets its own racing-line
weight (eq. 6.38).  These kernels work on any two offset profiles along a
track's distance.
"""

from __future__ import annotations

import numpy as np

CROSSING_TOL = 0.05       # [m] |SP - MCP| below this counts as "on both lines"
MIN_SECTION = 50.0        # [m] crossings closer than this are dropped in pairs
TRANSITION = 30.0         # [m] length of the weight ramp at a section boundary


def crossing_points(s, d, length: float, closed: bool, *, tol: float = CROSSING_TOL,
                    min_section: float = MIN_SECTION) -> np.ndarray:
    """Where the difference ``d = n_SP - n_MCP`` [m] changes sign.

    Samples with ``|d| <= tol`` count as "on both lines": a sign change across
    such a stretch puts the crossing in its middle (the lines run together
    there, e.g. both on the inside kerb), a sign change between neighbours is
    located by linear interpolation.  Stretches of one sign shorter than
    ``min_section`` are noise: their two crossings are dropped together.

    Parameters
    ----------
    s : ndarray, shape (n,)
        Distances [m], increasing, within ``[0, length)``.
    d : ndarray, shape (n,)
        Offset difference [m].
    length : float
        Lap length [m].
    closed : bool
        Closed circuit (crossings are looked for across the start line too).
    tol, min_section : float
        See above [m].

    Returns
    -------
    ndarray
        Crossing distances [m], sorted, in ``[0, length)``.
    """
    s, d = np.asarray(s, float), np.asarray(d, float)
    sign = np.where(d > tol, 1, np.where(d < -tol, -1, 0))
    idx = np.flatnonzero(sign)
    if idx.size < 2:
        return np.zeros(0)
    pairs = list(zip(idx[:-1], idx[1:], strict=True))
    if closed:
        pairs.append((idx[-1], idx[0] + len(s)))
    n = len(s)
    s_ext = np.concatenate([s, s + length])
    d_ext = np.concatenate([d, d])
    out = []
    for a, b in pairs:
        if sign[a % n] == sign[b % n]:
            continue
        if b == a + 1:
            sc = s_ext[a] - d_ext[a] * (s_ext[b] - s_ext[a]) / (d_ext[b] - d_ext[a])
        else:
            sc = 0.5 * (s_ext[a + 1] + s_ext[b - 1])
        out.append(sc % length if closed else sc)
    crossings = sorted(out)
    # drop pairs enclosing a too short stretch (a crossing and its return)
    changed = True
    while changed and len(crossings) >= 2:
        changed = False
        gaps = np.diff(crossings + ([crossings[0] + length] if closed else []))
        j = int(np.argmin(gaps))
        if gaps[j] < min_section:
            k = (j + 1) % len(crossings)
            for i in sorted({j, k}, reverse=True):
                crossings.pop(i)
            changed = True
    return np.asarray(crossings)


def sections_from_crossings(crossings, length: float, closed: bool, *,
                            split_at_start: bool = False) -> np.ndarray:
    """Sections ``(start, end)`` [m] between crossing points, in driving order.

    ``crossings`` [m] lie in ``[0, length)`` of a ``closed`` circuit or an open track.

    With ``split_at_start`` (the thesis's choice, m = k + 1) the start line
    also bounds a section; otherwise the section spanning the start line has
    ``start < 0``.  Without crossings the lap is one section.
    """
    c = [float(v) for v in crossings]
    if not c:
        return np.array([[0.0, length]])
    if not closed or split_at_start:
        edges = [0.0] + [v for v in c if 0.0 < v < length] + [length]
        return np.column_stack([edges[:-1], edges[1:]])
    edges = [c[-1] - length] + c
    return np.column_stack([edges[:-1], edges[1:]])


def _smoothstep(u):
    u = np.clip(u, 0.0, 1.0)
    return u * u * (3.0 - 2.0 * u)


def section_weights(sections, s, length: float, closed: bool, transition: float) -> np.ndarray:
    """Weights ``W[i, j]`` of section ``j`` at distance ``s[i]``: a smooth partition of unity.

    ``sections`` are ``(start, end)`` rows [m] from :func:`sections_from_crossings` on a track
    of ``length`` [m], ``closed`` or open.

    Inside a section its weight is 1; across each boundary the weight passes
    from one section to the next by a smoothstep ``3u^2 - 2u^3`` over
    ``transition`` [m] centred on the boundary (no ramp at the ends of an open
    track).  ``transition`` is capped at the shortest section so ramps never
    overlap.

    Returns
    -------
    ndarray, shape (len(s), m)
    """
    sec = np.asarray(sections, float)
    m = len(sec)
    s = np.asarray(s, float).ravel()
    lengths = sec[:, 1] - sec[:, 0]
    t = min(float(transition), float(lengths.min())) if m > 1 else 0.0
    q = np.mod(s, length) if closed else s
    W = np.zeros((len(s), m))
    for j, (a, b) in enumerate(sec):
        u = np.mod(q - a, length) if closed else q - a
        inside = u < (b - a) if closed else (q >= a) & ((q < b) | (j == m - 1))
        if t <= 0:
            W[inside, j] = 1.0
            continue
        d_start, d_end = u, (b - a) - u
        w = np.where(inside, 1.0, 0.0)
        has_prev = closed or j > 0
        has_next = closed or j < m - 1
        near_start = inside & (d_start < t / 2) & has_prev
        near_end = inside & (d_end < t / 2) & has_next
        w = np.where(near_start, _smoothstep(0.5 + d_start / t), w)
        w = np.where(near_end, _smoothstep(0.5 + d_end / t), w)
        W[:, j] += w
        # what this section gives away near its ends goes to its neighbours
        if has_prev:
            W[near_start, (j - 1) % m] += 1.0 - w[near_start]
        if has_next:
            W[near_end, (j + 1) % m] += 1.0 - w[near_end]
    return W
