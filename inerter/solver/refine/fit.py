"""Joint frequency-domain fit of a :class:`~.model.RefineModel` to measured run FRFs.

The residual is the eq. (5.11)/(5.12) summand as a complex number, (H_model - H_meas) x
norm x 100, split into real and imaginary parts, over every run, channel, corner and grid
frequency; its mean modulus is the validation error, so the least-squares fit minimises
(an L2 version of) the very number refine reports.  Positive parameters are fitted in log
space (bounds: a factor :data:`SPAN` either side of the start unless the effect gives its
own).  Standard errors: Gauss-Newton covariance at the optimum, residual variance inflated
by the ratio of grid points to independent points (neighbouring FRF grid points share DFT
bins), so they are not over-confident.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import least_squares

from inerter.errors import AnalysisError
from inerter.solver.refine.data import CHANNELS, SCORED, run_error
from inerter.solver.refine.kernel import predict
from inerter.solver.refine.model import RefineModel

SPAN = 1e3
#: keys fitted on a linear scale (may be negative): submass position
LINEAR = {("extra", "submass", "x")}


@dataclass
class FitResult:
    model: RefineModel
    keys: list
    values: dict  # key -> value
    stderr: dict  # key -> standard error (nan where not estimable)
    cost: float
    nfev: int
    errors: dict = field(default_factory=dict)  # run id -> error [%]


def residuals(model: RefineModel, runs: list, channels=CHANNELS) -> np.ndarray:
    """Real vector of normalised complex residuals [%] of all runs."""
    preds = predict(model, runs)
    parts = []
    for r, p in zip(runs, preds, strict=True):
        for q in channels:
            d = 100.0 * (p[q] - r.H[q]) * r.norm[q]
            parts += [d.real.ravel(), d.imag.ravel()]
    return np.concatenate(parts)


def errors(model: RefineModel, runs: list, channels=SCORED) -> dict:
    """Run id -> mean eq. 5.11/5.12 error [%] over ``channels``."""
    return {r.run_id: run_error(r, p, channels) for r, p in zip(runs, predict(model, runs), strict=True)}


def mean_error(errs: dict) -> float:
    return float(np.mean(list(errs.values()))) if errs else float("nan")


def fit(
    model: RefineModel,
    runs: list,
    keys: list,
    *,
    bounds: dict | None = None,
    max_nfev: int = 60,
    channels=CHANNELS,
) -> FitResult:
    """Least-squares fit of the parameters ``keys`` of ``model`` (a copy is returned).

    Parameters
    ----------
    model : RefineModel
        Start values.
    runs : list of RunData
    keys : list of parameter keys (see :mod:`.model`)
    bounds : dict, optional
        key -> (lower, upper) in the parameter's units.
    max_nfev : int
        Function evaluations (iterations) of ``scipy.optimize.least_squares``.
    """
    m = model.copy()
    if not keys:
        return FitResult(m, [], {}, {}, float(np.sum(residuals(m, runs, channels) ** 2)), 0, errors(m, runs))
    bounds = bounds or {}
    lin = np.array([k in LINEAR for k in keys])
    x0 = np.array([m.get(k) for k in keys], float)
    lo, hi = np.empty_like(x0), np.empty_like(x0)
    for i, k in enumerate(keys):
        b = bounds.get(k)
        if lin[i]:
            lo[i], hi[i] = b if b else (x0[i] - 10.0, x0[i] + 10.0)
        else:
            if not x0[i] > 0:
                raise AnalysisError(
                    f"parameter {k} starts at {x0[i]:g}; refine fits positive values in log space"
                )
            bl, bh = b if b else (x0[i] / SPAN, x0[i] * SPAN)
            lo[i], hi[i] = np.log(bl), np.log(bh)
            x0[i] = np.log(x0[i])
    x0 = np.clip(x0, lo + 1e-9 * np.abs(lo), hi - 1e-9 * np.abs(hi))

    def apply(z):
        for i, k in enumerate(keys):
            m.set(k, float(z[i] if lin[i] else np.exp(z[i])))

    def fun(z):
        apply(z)
        return residuals(m, runs, channels)

    sol = least_squares(
        fun, x0, bounds=(lo, hi), method="trf", x_scale="jac", max_nfev=max_nfev, xtol=1e-6, ftol=1e-6
    )
    apply(sol.x)
    J = sol.jac
    n, p = J.shape
    n_ind = 2.0 * len(channels) * 4 * sum(r.n_independent for r in runs)
    s2 = float(np.sum(sol.fun**2)) / max(n - p, 1) * max(1.0, n / max(n_ind, 1.0))
    try:
        cov = np.linalg.pinv(J.T @ J) * s2
        se_t = np.sqrt(np.clip(np.diag(cov), 0, None))
    except np.linalg.LinAlgError:
        se_t = np.full(p, np.nan)
    vals, ses = {}, {}
    for i, k in enumerate(keys):
        v = m.get(k)
        vals[k] = v
        ses[k] = float(se_t[i] if lin[i] else abs(v) * se_t[i])
    return FitResult(m, list(keys), vals, ses, float(2 * sol.cost), int(sol.nfev), errors(m, runs))
