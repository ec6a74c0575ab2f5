"""Vertical tyre fits from rig data: linear (k_t, c_t) and the exponential tyre
(eq. 5.7-5.8), from the tyre dynamic stiffness K_tyre = CPL / x_tyre (eq. 4.16-4.19).

Stiffness is measurable where the tyre deflection is large (around the body mode, thesis:
3-12 Hz) and damping where the deflection rate is large (around the hub mode, 15-28 Hz).
The exponential law acts on the instantaneous deflection and rate, while a rig FRF sees
the first harmonic of the force over a cycle; the fit therefore matches the describing
function of eq. (5.7)-(5.8) to the measured k_t(X), c_t(V) (X, V: deflection and rate
amplitudes), so the fitted a, b, k_t0, d, n, c_t0 are those of the instantaneous law.
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import least_squares

from inerter.errors import AnalysisError
from inerter.model.tyres.vertical import ExponentialTyre
from inerter.solver.estimation.network_fit import residual_autocorrelation

_GL_X, _GL_W = np.polynomial.legendre.leggauss(48)
_THETA = (_GL_X + 1.0) * np.pi / 4.0  # nodes on [0, pi/2]
_W_THETA = _GL_W * np.pi / 4.0


def describing_exponential(amplitude: np.ndarray, k0: float, a: float, b: float) -> np.ndarray:
    """First-harmonic gain of F = (a exp(-b|x|) + k0) x for x = X sin(theta).

    k_eq(X) = (4/pi) * int_0^{pi/2} (a exp(-b X sin t) + k0) sin^2 t dt   (eq. 5.7 averaged)

    Parameters
    ----------
    amplitude : array
        Deflection (or rate) amplitude X [m] (or [m/s]).
    k0, a : float
        Asymptotic and initial-excess gain [N/m] (or [N s/m]).
    b : float
        Decay rate [1/m] (or [s/m]).

    Returns
    -------
    array
        Equivalent gain [N/m] (or [N s/m]).
    """
    x = np.asarray(amplitude, float)[..., None]
    s = np.sin(_THETA)
    return k0 + a * (4.0 / np.pi) * np.sum(_W_THETA * np.exp(-b * x * s) * s**2, axis=-1)


def _starts(x, y, w, free: dict, names: list) -> list:
    """Variable-projection starts: for each decay rate on a log grid, the floor and the excess
    are linear in the describing function, so solve them by weighted least squares."""
    b_name = names[2]
    lo, hi = free[b_name][1], free[b_name][2]
    s = np.sin(_THETA)
    out = []
    for b in np.geomspace(lo, hi, 40):
        g = (4.0 / np.pi) * np.sum(_W_THETA * np.exp(-b * x[:, None] * s) * s**2, axis=-1)
        A = np.stack([np.ones_like(x), g], axis=1) * (np.sqrt(w) / y)[:, None]
        coef, *_ = np.linalg.lstsq(A, np.sqrt(w), rcond=None)
        if np.all(coef > 0):
            resid = A @ coef - np.sqrt(w)
            out.append((float(resid @ resid), [coef[0], coef[1], b]))
    out.sort(key=lambda t: t[0])
    return [c for _, c in out[:4]]


def _log_fit(fun, x, y, w, free: dict, n_independent: float | None, seed: int, n_starts: int = 6) -> dict:
    names = list(free)
    lo = np.log([free[n][1] for n in names])
    hi = np.log([free[n][2] for n in names])
    p0 = np.clip(np.log([free[n][0] for n in names]), lo + 1e-9, hi - 1e-9)
    sw = np.sqrt(w)
    ok = y > 0
    x, y, sw = x[ok], y[ok], sw[ok]

    def resid(p):  # log error: symmetric in multiplicative noise
        return np.log(np.maximum(fun(x, *np.exp(p)), 1e-30) / y) * sw

    rng = np.random.default_rng(seed)
    starts = [p0] + [np.clip(np.log(c), lo + 1e-9, hi - 1e-9) for c in _starts(x, y, sw**2, free, names)]
    starts += [lo + rng.random(len(names)) * (hi - lo) for _ in range(n_starts - 1)]
    best = None
    for s in starts:
        r = least_squares(resid, s, bounds=(lo, hi), method="trf")
        if best is None or r.cost < best.cost:
            best = r
    m = y.size
    order = np.argsort(x)
    rho = residual_autocorrelation(best.fun[order])  # smooth misfit along the curve
    n_ind = float(m if n_independent is None else n_independent) * (1.0 - rho) / (1.0 + rho)
    n_ind = float(min(max(n_ind, len(names) + 1), m))
    s2 = float(best.fun @ best.fun) / m * n_ind / max(n_ind - len(names), 1.0)
    jac = best.jac * np.sqrt(n_ind / m)
    cov = np.linalg.pinv(jac.T @ jac, rcond=1e-12) * s2
    sd = np.sqrt(np.clip(np.diag(cov), 0, None))
    vals = np.exp(best.x)
    with np.errstate(invalid="ignore", divide="ignore"):
        corr = np.where(np.outer(sd, sd) > 0, cov / np.outer(sd, sd), 0.0)
    return {
        "values": dict(zip(names, vals.tolist(), strict=True)),
        "stderr": {
            n: float(v * np.expm1(e)) if e < 50 else float("inf")
            for n, v, e in zip(names, vals, sd, strict=True)
        },
        "corr": corr,
        "at_bound": [
            n for n, p, l, h in zip(names, best.x, lo, hi, strict=True) if min(p - l, h - p) < 1e-3 * (h - l)
        ],
        "rms_rel_residual": float(np.sqrt(np.mean((best.fun / np.maximum(sw, 1e-12)) ** 2))),
    }


def fit_linear_tyre(freq_k, k_t, w_k, freq_c, c_t, w_c, n_ind_k=None, n_ind_c=None) -> dict:
    """Linear tyre: weighted means of k_t(f) over the stiffness band and c_t(f) over the
    damping band (eq. 4.18-4.19), each with a standard error.

    Parameters
    ----------
    freq_k, k_t, w_k : arrays
        Frequencies [Hz], measured stiffness [N/m] and weights in the stiffness band.
    freq_c, c_t, w_c : arrays
        The same for damping [N s/m] in the damping band.
    n_ind_k, n_ind_c : float, optional
        Independent points in each band.

    Returns
    -------
    dict
        ``values`` {k_t, c_t}, ``stderr``.
    """
    out_v, out_s = {}, {}
    for name, y, w, n_ind in (("k_t", k_t, w_k, n_ind_k), ("c_t", c_t, w_c, n_ind_c)):
        y = np.asarray(y, float)
        w = np.asarray(w, float)
        ok = np.isfinite(y) & (w > 0)
        if ok.sum() < 3:
            raise AnalysisError(f"tyre fit: too few coherent points for {name}")
        y, w = y[ok], w[ok]
        mu = float(np.sum(w * y) / np.sum(w))
        var = float(np.sum(w * (y - mu) ** 2) / np.sum(w))
        n = float(y.size if n_ind is None else max(min(n_ind, y.size), 2))
        out_v[name], out_s[name] = mu, float(np.sqrt(var / (n - 1)))
    return {"values": out_v, "stderr": out_s}


def fit_exponential_tyre(
    defl_amp,
    k_t,
    w_k,
    rate_amp,
    c_t,
    w_c,
    *,
    n_ind_k=None,
    n_ind_c=None,
    seed: int = 0,
    bounds: dict | None = None,
) -> dict:
    """Exponential tyre, eq. (5.7)-(5.8), through its describing function.

    Parameters
    ----------
    defl_amp, k_t, w_k : arrays
        Deflection amplitude X [m], stiffness [N/m] and weights (stiffness band).
    rate_amp, c_t, w_c : arrays
        Deflection-rate amplitude V [m/s], damping [N s/m] and weights (damping band).
    bounds : dict, optional
        name -> (initial, lower, upper) overriding the defaults.

    Returns
    -------
    dict
        ``values`` {a, b, k_t0, d, n, c_t0}, ``stderr``, ``flags``.
    """
    kk = np.asarray(k_t, float)
    cc = np.asarray(c_t, float)
    kmed, cmed = float(np.nanmedian(kk)), float(np.nanmedian(cc))
    free_k = {
        "k_t0": (0.8 * kmed, 1e-3 * kmed, 10 * kmed),
        "a": (0.5 * kmed, 1e-4 * kmed, 20 * kmed),
        "b": (500.0, 1.0, ExponentialTyre.MAXIMA["b"]),
    }
    free_c = {
        "c_t0": (0.3 * cmed, 1e-4 * cmed, 10 * cmed),
        "d": (2 * cmed, 1e-3 * cmed, 100 * cmed),
        "n": (20.0, 0.05, ExponentialTyre.MAXIMA["n"]),
    }
    for dct in (free_k, free_c):
        for n in dct:
            if bounds and n in bounds:
                dct[n] = bounds[n]
    out = {"values": {}, "stderr": {}, "flags": {}}
    for free, x, y, w, n_ind, order in (
        (free_k, defl_amp, kk, w_k, n_ind_k, ("k_t0", "a", "b")),
        (free_c, rate_amp, cc, w_c, n_ind_c, ("c_t0", "d", "n")),
    ):
        x, y, w = (np.asarray(v, float) for v in (x, y, w))
        ok = np.isfinite(x) & np.isfinite(y) & (w > 0) & (x > 0)
        if ok.sum() < 6:
            raise AnalysisError(f"exponential tyre fit: too few coherent points for {order}")
        r = _log_fit(
            lambda xx, k0, a, b: describing_exponential(xx, k0, a, b),
            x[ok],
            y[ok],
            w[ok],
            {n: free[n] for n in order},
            n_ind,
            seed,
        )
        for n in order:
            v, s = r["values"][n], r["stderr"][n]
            out["values"][n], out["stderr"][n] = v, s
            fl = ["at_bound"] if n in r["at_bound"] else []
            if not np.isfinite(s) or s > 0.05 * v:
                fl.append("poorly_determined")
            out["flags"][n] = fl
        out[f"rms_rel_residual_{order[0]}"] = r["rms_rel_residual"]
    return out
