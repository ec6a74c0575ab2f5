"""Bounded, coherence-weighted, multi-start fit of a suspension network to a measured
dynamic stiffness (chapter 4.5.5: constrained least squares instead of fminsearch).

The model is any callable ``K(omega, values)`` (e.g. ``Network.dynamic_stiffness``,
eq. 5.4).  Free parameters are fitted in log space inside their bounds (positivity and
scale-free steps); fixed parameters are held.  Every estimate carries a standard error
from the Jacobian and the residual variance, corrected for the frequency-point
oversampling of the measured FRF, and the correlation matrix; parameters the data cannot
pin down are flagged instead of being reported as exact.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import least_squares

from inerter.errors import AnalysisError

#: relative standard error above which a parameter is flagged "poorly_determined"
REL_SE_FLAG = 0.05
#: multi-start stops once this many starts reached the same best cost
AGREE_STOP = 3
#: |correlation| above which a pair is flagged "highly_correlated"
CORR_FLAG = 0.98


@dataclass
class FitResult:
    """Outcome of :func:`fit_network` (values and standard errors in SI)."""

    names: list[str]
    values: dict[str, float]
    stderr: dict[str, float]
    corr: np.ndarray
    flags: dict[str, list[str]]
    fixed: dict[str, float]
    cost: float
    rms_rel_residual: float
    chi2_reduced: float
    n_points: int
    n_independent: float
    starts: int
    success: bool
    residual: np.ndarray = field(repr=False, default=None)

    def report(self) -> dict:
        """A JSON-friendly summary."""
        return {
            "free": list(self.names),
            "values": dict(self.values),
            "stderr": dict(self.stderr),
            "flags": {k: v for k, v in self.flags.items() if v},
            "fixed": dict(self.fixed),
            "corr": np.round(self.corr, 4).tolist(),
            "rms_rel_residual": self.rms_rel_residual,
            "chi2_reduced": self.chi2_reduced,
            "n_points": self.n_points,
            "n_independent": self.n_independent,
            "starts": self.starts,
        }


@dataclass
class FitData:
    """One measured dynamic stiffness and the model that predicts it.

    Attributes
    ----------
    model : callable
        ``model(omega, values) -> K`` complex [N/m]; omega [rad/s], values name -> float.
    omega : array (m,)
        [rad/s] (points of several runs may be concatenated).
    k_meas : complex array (m,)
        Measured dynamic stiffness [N/m].
    weight : array (m,)
        Non-negative weights: the inverse relative variance of each point
        (:func:`inverse_variance_weight`).
    n_independent : float, optional
        Statistically independent points among the m (an FRF grid denser than the record's 1/T
        resolution carries correlated noise); default m.
    """

    model: Callable[[np.ndarray, dict], np.ndarray]
    omega: np.ndarray
    k_meas: np.ndarray
    weight: np.ndarray
    n_independent: float | None = None


def inverse_variance_weight(rel_variances, floor: float = 0.01) -> np.ndarray:
    """Weight 1 / (sum of relative variances + floor^2) of a ratio of FRF estimates.

    ``floor`` [-] is a relative error no estimate beats (model and sensor calibration
    error), so a spuriously perfect coherence cannot dominate a fit.
    """
    return 1.0 / (np.sum(np.asarray(rel_variances, float), axis=0) + floor**2)


def residual_autocorrelation(res: np.ndarray) -> float:
    """Lag-1 autocorrelation of a residual sequence, clipped to [0, 0.95] [-]."""
    r = np.asarray(res, float)
    den = float(r @ r)
    if r.size < 3 or den <= 0:
        return 0.0
    return float(np.clip((r[1:] @ r[:-1]) / den, 0.0, 0.95))


def _clean(d: FitData):
    om = np.asarray(d.omega, float)
    k = np.asarray(d.k_meas, complex)
    w = np.sqrt(np.clip(np.asarray(d.weight, float), 0.0, None))
    good = np.isfinite(k) & np.isfinite(w) & (np.abs(k) > 0) & (w > 0)
    n_ind = good.sum() if d.n_independent is None else d.n_independent * good.sum() / max(om.size, 1)
    if good.all():  # keep the caller's omega object (models may cache on it)
        return d.omega, k, w, float(n_ind)
    return om[good], k[good], w[good], float(n_ind)


def _covariance(jac: np.ndarray, s2: float) -> np.ndarray:
    """Gauss-Newton covariance; directions the data do not see get infinite variance."""
    _, sv, vt = np.linalg.svd(jac, full_matrices=False)
    n = vt.shape[0]
    tol = max(sv.max(initial=0.0), 1e-300) * 1e-7
    inv = np.where(sv > tol, 1.0 / np.maximum(sv, 1e-300) ** 2, np.inf)
    cov = np.zeros((n, n))
    for i in range(n):
        vv = np.outer(vt[i], vt[i])
        if np.isfinite(inv[i]):
            cov += vv * inv[i]
        else:  # unidentifiable direction: every parameter loading on it is undetermined
            cov += np.where(np.abs(vv) > 1e-6, np.inf, 0.0)
    return cov * s2


def fit_network(
    datasets: list[FitData],
    free: dict[str, tuple[float, float, float]],
    fixed: dict[str, float],
    *,
    n_starts: int = 8,
    seed: int = 0,
    rel_se_flag: float = REL_SE_FLAG,
) -> FitResult:
    """Fit free network parameters to one or more measured dynamic stiffnesses.

    The residual of every data point is ``sqrt(w) log(K_model / K_meas)`` (log-magnitude and
    phase error; unbiased for multiplicative noise, unlike a relative error divided by the
    noisy measurement), with ``w`` the inverse relative variance of the measured point (see
    :func:`inverse_variance_weight` of the FRFs' standard errors).

    Parameters
    ----------
    datasets : list of FitData
        Measured FRFs with their models (e.g. wheel and damper-line dynamic stiffness).
    free : dict
        name -> (initial, lower, upper) in SI; bounds must satisfy 0 < lower < upper.
    fixed : dict
        name -> value held constant.
    n_starts : int
        At most this many starts: the initial guess plus log-uniform seeded draws; the search
        stops early once :data:`AGREE_STOP` starts reached the same best cost.
    seed : int
        Seed of the start draws.
    rel_se_flag : float
        Relative standard error above which a parameter is flagged.

    Returns
    -------
    FitResult
    """
    names = list(free)
    clean = [(d.model,) + _clean(d) for d in datasets]
    m = sum(c[1].size for c in clean)
    n_ind = sum(c[4] for c in clean)
    if m <= len(names):
        raise AnalysisError(f"network fit: {m} usable points for {len(names)} parameters")
    lo = np.log([free[n][1] for n in names])
    hi = np.log([free[n][2] for n in names])
    p0 = np.clip(np.log([free[n][0] for n in names]), lo + 1e-9, hi - 1e-9)

    def resid(p):
        vals = dict(fixed)
        vals.update({n: float(np.exp(v)) for n, v in zip(names, p, strict=True)})
        out = []
        for model, om, k, w, _ in clean:
            km = np.asarray(model(om, vals))
            # complex log error: log-magnitude and phase, symmetric in multiplicative noise
            e = (np.log(np.abs(km) / np.abs(k)) + 1j * np.angle(km / k)) * w
            out += [e.real, e.imag]
        return np.concatenate(out)

    rng = np.random.default_rng(seed)
    starts = [p0] + [lo + rng.random(len(names)) * (hi - lo) for _ in range(max(n_starts, 1) - 1)]
    best, agree, used = None, 0, 0
    for s in starts:
        used += 1
        try:
            r = least_squares(
                resid, s, bounds=(lo, hi), method="trf", xtol=1e-10, ftol=1e-10, max_nfev=200 * len(names)
            )
        except (ValueError, np.linalg.LinAlgError):
            continue
        if best is not None and abs(r.cost - best.cost) <= 1e-6 * max(best.cost, 1e-300):
            agree += 1
        elif best is None or r.cost < best.cost:
            best, agree = r, 1
        if agree >= AGREE_STOP:  # the best minimum was found again from independent starts
            break
    if best is None or not np.isfinite(best.cost):
        raise AnalysisError("network fit failed from every start")
    p, res = best.x, best.fun
    rho = residual_autocorrelation(res)
    # oversampled grid and smooth misfit both make neighbouring residuals correlated: count
    # the independent information as n_ind (1 - rho) / (1 + rho) (AR(1) effective sample size)
    n_ind = n_ind * (1.0 - rho) / (1.0 + rho)
    n_ind = float(min(max(n_ind, len(names) + 1), m))
    # 2m residuals carry the information of 2 n_ind independent ones (oversampled FRF grid)
    s2 = float(res @ res) / (2 * m) * (2 * n_ind) / max(2 * n_ind - len(names), 1.0)
    chi2 = float(res @ res) / max(2 * m - len(names), 1)
    cov = _covariance(best.jac * np.sqrt(n_ind / m), s2)
    sd_log = np.sqrt(np.clip(np.diag(cov), 0, None))
    vals = {n: float(np.exp(v)) for n, v in zip(names, p, strict=True)}
    se = {
        n: float(vals[n] * np.expm1(sd)) if sd < 50 else float("inf")
        for n, sd in zip(names, sd_log, strict=True)
    }
    with np.errstate(invalid="ignore", divide="ignore"):
        corr = cov / np.outer(sd_log, sd_log)
    corr = np.where(np.isfinite(corr), corr, 0.0)
    np.fill_diagonal(corr, 1.0)
    flags: dict[str, list[str]] = {n: [] for n in names}
    for i, n in enumerate(names):
        if min(p[i] - lo[i], hi[i] - p[i]) < 1e-3 * max(hi[i] - lo[i], 1e-9):
            flags[n].append("at_bound")
        if not np.isfinite(se[n]):
            flags[n].append("unidentifiable")
        elif se[n] > rel_se_flag * vals[n]:
            flags[n].append("poorly_determined")
        for j in range(len(names)):
            if j != i and abs(corr[i, j]) > CORR_FLAG:
                flags[n].append(f"highly_correlated:{names[j]}")
    wall = np.concatenate([np.concatenate([c[3], c[3]]) for c in clean])
    rms = float(np.sqrt(np.mean((res / np.maximum(wall, 1e-12)) ** 2) * 2))
    return FitResult(
        names=names,
        values=vals,
        stderr=se,
        corr=corr,
        flags=flags,
        fixed=dict(fixed),
        cost=float(best.cost),
        chi2_reduced=chi2,
        rms_rel_residual=rms,
        n_points=m,
        n_independent=n_ind,
        starts=used,
        success=bool(best.success),
        residual=res,
    )
