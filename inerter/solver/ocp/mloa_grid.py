"""Grids of the MLOA: integration steps, the variable control grid and section weights.

Pure numpy; no casadi.  Distances are centreline distances [m] on a closed lap
of length ``length``.
"""

from __future__ import annotations

import numpy as np
from scipy import sparse


def integration_grid(s_ref: np.ndarray, v_ref: np.ndarray, length: float, dt: float,
                     ds_min: float, ds_max: float, ds_cap: np.ndarray | None = None) -> np.ndarray:
    """Integration nodes whose spacing follows the reference speed.

    The stiff and oscillatory modes of the car (hub modes, the wheel-spin /
    slip-relaxation loop) have fixed frequencies in *time*, so a fixed time
    step ``dt`` keeps the RK4 accuracy (and stability) uniform around the lap:
    ``ds = clip(V_ref dt, ds_min, ds_max)``.  The thesis's fixed 0.1 m is the
    special case ``V_ref = 15 m/s`` everywhere (section 6.5.1).

    Parameters
    ----------
    s_ref, v_ref : arrays
        Reference speed profile [m], [m/s].
    length : float
        Lap length [m].
    dt : float
        Target time step [s].
    ds_min, ds_max : float
        Step bounds [m].
    ds_cap : array, optional
        Further bound at ``s_ref`` [m] (the RK4 stability step of the car at
        that speed, :func:`~inerter.model.vehicle.dynamics.stability_step`).

    Returns
    -------
    nodes : array (K+1,)
        From 0 to ``length`` inclusive.
    """
    # cumulative "time" along the lap at the target spacing, then equal steps in it
    s_fine = np.linspace(0.0, length, max(int(length / max(ds_min, 1e-3)) + 1, 2))
    ds = np.interp(s_fine, s_ref, v_ref) * dt
    if ds_cap is not None:
        ds = np.minimum(ds, np.interp(s_fine, s_ref, ds_cap))
    ds = np.clip(ds, ds_min, ds_max)
    tau = np.concatenate([[0.0], np.cumsum(np.diff(s_fine) / ds[:-1])])
    k = max(int(np.ceil(tau[-1])), 1)
    return np.interp(np.linspace(0.0, tau[-1], k + 1), tau, s_fine)


def control_grid(s_ref: np.ndarray, v_ref: np.ndarray, kappa: np.ndarray, length: float,
                 spacing_min: float, spacing_max: float, *, t_active: float = 0.2,
                 t_calm: float = 1.0, kappa_corner: float = 1.0 / 400.0) -> np.ndarray:
    """Throttle/brake control points on a variable grid (fig. 6-16, eq. 6.37).

    Dense where the pedal moves (braking zones: the reference speed falls;
    corners: curvature above ``kappa_corner``), sparse on straights: the spacing
    is ``V_ref * t_active`` in active zones and ``V_ref * t_calm`` elsewhere,
    clipped to ``[spacing_min, spacing_max]`` (8-80 m in Table 6-1).

    Returns
    -------
    points : array (p,)
        Control distances in ``[0, length)``, starting at 0.
    """
    dv = np.gradient(v_ref, s_ref)
    active = (dv < -1e-3) | (np.abs(kappa) > kappa_corner)
    spacing = np.where(active, v_ref * t_active, v_ref * t_calm)
    spacing = np.clip(spacing, spacing_min, spacing_max)
    pts = [0.0]
    while True:
        here = float(np.interp(pts[-1], s_ref, spacing))
        # look ahead: never step over the start of a dense zone
        ahead = np.interp(np.linspace(pts[-1], pts[-1] + here, 16), s_ref, spacing)
        nxt = pts[-1] + float(ahead.min())
        if nxt >= length - 0.5 * spacing_min:
            break
        pts.append(nxt)
    return np.asarray(pts)


def interpolation_matrix(points: np.ndarray, s: np.ndarray, length: float) -> np.ndarray:
    """Periodic piecewise-linear interpolation from control points to distances.

    Returns
    -------
    Phi : scipy.sparse.csr_matrix (len(s), len(points))
        ``u(s) = Phi @ u_points``; the last interval wraps to the first point.
    """
    p = len(points)
    ext = np.concatenate([points, [length]])
    sq = np.mod(s, length)
    sq = np.where(np.isclose(s, length), length, sq)
    j = np.clip(np.searchsorted(ext, sq, side="right") - 1, 0, p - 1)
    w = (sq - ext[j]) / (ext[j + 1] - ext[j])
    rows = np.arange(len(s))
    return sparse.csr_matrix((np.concatenate([1.0 - w, w]),
                              (np.concatenate([rows, rows]), np.concatenate([j, (j + 1) % p]))),
                             shape=(len(s), p))


def section_weights(bounds: np.ndarray, s: np.ndarray, length: float, ramp: float) -> np.ndarray:
    """Racing-line section membership with smooth transitions (eq. 6.38).

    Parameters
    ----------
    bounds : array (m+1,)
        Section boundaries from 0 to ``length`` [m] (crossing points of the
        shortest and minimum-curvature lines, fig. 6-17).
    s : array
        Distances [m].
    ramp : float
        Length over which the weight passes from one section to the next [m]
        (at a crossing point the two lines coincide, so the ramp only smooths
        the line's slope).

    Returns
    -------
    W : array (len(s), m)
        Rows sum to 1; ``eps(s) = W @ eps_sections``.
    """
    m = len(bounds) - 1
    sq = np.mod(s, length)
    W = np.zeros((len(s), m))
    for i in range(m):
        lo, hi = bounds[i], bounds[i + 1]
        up = np.clip((sq - lo) / ramp + 0.5, 0.0, 1.0) if i > 0 else np.ones_like(sq)
        down = np.clip((hi - sq) / ramp + 0.5, 0.0, 1.0) if i < m - 1 else np.ones_like(sq)
        W[:, i] = np.minimum(up, down)
    W /= np.maximum(W.sum(axis=1, keepdims=True), 1e-12)
    return W


def crossing_sections(n_a: np.ndarray, n_b: np.ndarray, s: np.ndarray, length: float,
                      min_length: float) -> np.ndarray:
    """Section boundaries at the crossing points of two lines (fig. 6-17).

    Crossings closer than ``min_length`` to the previous boundary are merged.

    Returns
    -------
    bounds : array (m+1,)
        ``[0, s_1, ..., length]``.
    """
    d = np.asarray(n_a) - np.asarray(n_b)
    idx = np.nonzero(np.sign(d[:-1]) * np.sign(d[1:]) < 0)[0]
    out = [0.0]
    for i in idx:
        sc = s[i] - d[i] * (s[i + 1] - s[i]) / (d[i + 1] - d[i])
        if sc - out[-1] >= min_length and length - sc >= min_length:
            out.append(float(sc))
    out.append(float(length))
    return np.asarray(out)
