"""SQP refinement of NSGA-II points: the hybrid MOEA + local search of section 7.5.2.

Each non-dominated point x0 with objectives f0 is refined by an
achievement-scalarising subproblem (augmented Chebyshev, reference point f0,
weights 1/range of the front), solved with scipy's SLSQP in the unit box::

    min_{u, t}  t + rho * sum_i w_i (f_i(x(u)) - f0_i)
    s.t.        w_i (f_i(x(u)) - f0_i) <= t,   0 <= u <= 1

With the reference at f0 the optimum can only improve every objective or stay,
so a refined point never loses the Pareto property the NSGA-II found (Deb & Goel
2001).  A result that is not at least as good as f0 in every objective is
discarded and x0 kept.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from scipy.optimize import minimize

ObjFun = Callable[[np.ndarray], np.ndarray]


def refine_point(
    fun: ObjFun, x0, f0, weights, lower, upper, *, rho: float = 1e-3, maxiter: int = 50, ftol: float = 1e-9
) -> tuple[np.ndarray, np.ndarray, bool]:
    """Refine one point; returns (x, f, improved)."""
    lo, hi = np.asarray(lower, float), np.asarray(upper, float)
    f0 = np.asarray(f0, float)
    w = np.asarray(weights, float)
    span = hi - lo
    cache: dict[bytes, np.ndarray] = {}

    def f_of(u):
        key = np.round(u, 14).tobytes()
        if key not in cache:
            cache[key] = np.asarray(fun((lo + np.clip(u, 0, 1) * span)[None, :]), float)[0]
        return cache[key]

    def obj(z):
        return z[-1] + rho * float(np.sum(w * (f_of(z[:-1]) - f0)))

    def cons(z):
        return z[-1] - w * (f_of(z[:-1]) - f0)

    u0 = (np.asarray(x0, float) - lo) / span
    z0 = np.r_[u0, 0.0]
    bounds = [(0.0, 1.0)] * len(u0) + [(None, None)]
    res = minimize(
        obj,
        z0,
        method="SLSQP",
        bounds=bounds,
        constraints=[{"type": "ineq", "fun": cons}],
        options={"maxiter": maxiter, "ftol": ftol},
    )
    u = np.clip(res.x[:-1], 0, 1)
    f = f_of(u)
    if np.all(np.isfinite(f)) and np.all(f <= f0 + 1e-12 * np.abs(f0)) and np.any(f < f0):
        return lo + u * span, f, True
    return np.asarray(x0, float), f0, False


def refine_front(fun: ObjFun, X, F, lower, upper, **kw) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Refine every point of a front; returns (X, F, improved mask)."""
    X, F = np.asarray(X, float), np.asarray(F, float)
    rng = F.max(0) - F.min(0)
    w = 1.0 / np.where(rng > 0, rng, 1.0)
    out = [refine_point(fun, x, f, w, lower, upper, **kw) for x, f in zip(X, F, strict=False)]
    return (np.array([o[0] for o in out]), np.array([o[1] for o in out]), np.array([o[2] for o in out]))
