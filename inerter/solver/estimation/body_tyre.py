"""Tyre and body stages of ``estimate``: the tyre fit per axle from the tyre dynamic stiffness
(eq. 4.16-4.19) over the stiffness and damping bands, and the sprung mass and body inertias
from heave, pitch and roll runs (eq. 5.1 per degree of freedom).
"""

from __future__ import annotations

import numpy as np

from inerter.errors import AnalysisError
from inerter.solver.estimation.inertia import apparent_inertia, band_estimate
from inerter.solver.estimation.tyre_fit import fit_exponential_tyre, fit_linear_tyre

#: fewer points than this in a tyre band: fall back to every measured frequency (flag outside_band)
MIN_BAND_POINTS = 12


def _tyre_points(frfs, corners, band_k, band_c):
    """Stiffness vs deflection amplitude and damping vs rate amplitude (eq. 4.18-4.19)."""
    xk, yk, wk, nk, xc, yc, wc, nc = ([] for _ in range(8))
    for fr in frfs:
        amp = fr.input_amplitude()
        sk = (fr.freq >= band_k[0]) & (fr.freq <= band_k[1])
        sc = (fr.freq >= band_c[0]) & (fr.freq <= band_c[1])
        for i in corners:
            X = np.abs(fr.derived["x_tyre"][i]) * amp
            xk.append(X[sk]), yk.append(fr.derived["k_t"][i][sk]), wk.append(fr.weights["k_tyre"][i][sk])
            nk.append(fr.n_independent[sk])
            (
                xc.append((X * fr.omega)[sc]),
                yc.append(fr.derived["c_t"][i][sc]),
                wc.append(fr.weights["k_tyre"][i][sc]),
            )
            nc.append(fr.n_independent[sc])
    cat = lambda v: np.concatenate(v) if v else np.zeros(0)  # noqa: E731
    return tuple(cat(v) for v in (xk, yk, wk, nk, xc, yc, wc, nc))


UNITS = {
    "k_t": "N/m",
    "c_t": "N*s/m",
    "a": "N/m",
    "b": "1/m",
    "k_t0": "N/m",
    "d": "N*s/m",
    "n": "s/m",
    "c_t0": "N*s/m",
}


def _fit_axle(frfs, corners, settings) -> tuple[dict, dict, list]:
    """One axle's tyre fit on the given runs: fit result, measured points, band fallbacks."""
    band_k, band_c = settings.bands["tyre_stiffness"], settings.bands["tyre_damping"]
    xk, yk, wk, nk, xc, yc, wc, nc = _tyre_points(frfs, corners, band_k, band_c)
    wide = []
    if yk.size < MIN_BAND_POINTS or yc.size < MIN_BAND_POINTS:  # band outside the swept range
        whole = _tyre_points(frfs, corners, (0.0, np.inf), (0.0, np.inf))
        if yk.size < MIN_BAND_POINTS:
            xk, yk, wk, nk = whole[:4]
            wide += ["k_t", "k_t0", "a", "b"]
        if yc.size < MIN_BAND_POINTS:
            xc, yc, wc, nc = whole[4:]
            wide += ["c_t", "c_t0", "d", "n"]
    data = {
        "deflection_amplitude": xk,
        "k_t": yk,
        "weight_k": wk,
        "rate_amplitude": xc,
        "c_t": yc,
        "weight_c": wc,
    }
    if settings.tyre == "linear":
        r = fit_linear_tyre(None, yk, wk, None, yc, wc, n_ind_k=nk.sum(), n_ind_c=nc.sum())
        r["flags"] = {k: [] for k in r["values"]}
    else:
        r = fit_exponential_tyre(
            xk, yk, wk, xc, yc, wc, n_ind_k=nk.sum(), n_ind_c=nc.sum(), seed=settings.seed
        )
    return r, data, wide


def _jackknife(frfs, corners, settings, names) -> dict:
    """Leave-one-run-out standard errors: run-to-run scatter the per-point noise model misses."""
    if len(frfs) < 3:
        return {}
    vals = []
    for k in range(len(frfs)):
        try:
            r, _, _ = _fit_axle(frfs[:k] + frfs[k + 1 :], corners, settings)
        except AnalysisError:
            return {}
        vals.append([r["values"][n] for n in names])
    v = np.asarray(vals)
    n = len(v)
    se = np.sqrt((n - 1) / n * np.sum((v - v.mean(axis=0)) ** 2, axis=0))
    return dict(zip(names, se.tolist(), strict=True))


def fit_tyres(frfs, settings) -> tuple[dict, dict, list]:
    """Tyre model per axle (settings.tyre): model/params, measured points, parameter entries.

    Each standard error is the larger of the fit's (Jacobian and residual variance) and the
    leave-one-run-out jackknife's, so run-to-run differences the describing function does not
    model (amplitude, mode) widen it honestly.
    """
    out, data, params = {}, {}, []
    for axle, corners in (("front", (0, 1)), ("rear", (2, 3))):
        r, data[axle], wide = _fit_axle(frfs, corners, settings)
        jk = _jackknife(frfs, corners, settings, list(r["values"]))
        for n, v in r["values"].items():
            se = max(r["stderr"][n], jk.get(n, 0.0))
            flags = [f for f in r["flags"][n] if f != "poorly_determined"]
            if not np.isfinite(se) or se > settings.rel_se_flag * v:
                flags.append("poorly_determined")
            if n in wide:
                flags.append("outside_band")
            params.append(
                {
                    "name": n,
                    "axle": axle,
                    "setup": "all",
                    "stage": "tyre",
                    "value": v,
                    "unit": UNITS[n],
                    "stderr": se if np.isfinite(se) else None,
                    "rel_stderr": se / v if np.isfinite(se) and v > 0 else None,
                    "flags": flags,
                    "source_runs": [f.run_id for f in frfs],
                }
            )
        out[axle] = {"model": settings.tyre, "params": dict(r["values"])}
    return out, data, params


def fit_inertias(frfs, static, a, b, settings) -> tuple[dict, list]:
    """Sprung mass (heave), pitch and roll inertia from the runs of those modes; values given in
    the config (``pitch_inertia``, ``roll_inertia``) stand in when a mode was not run."""
    band = settings.bands["inertia"]
    res, params = {}, []
    for mode, name, unit in (
        ("heave", "sprung_mass_dynamic", "kg"),
        ("pitch", "pitch_inertia", "kg*m^2"),
        ("roll", "roll_inertia", "kg*m^2"),
    ):
        vals, ws, ids = [], [], []
        for fr in frfs:
            if fr.mode != mode:
                continue
            sel = (fr.freq >= band[0]) & (fr.freq <= band[1])
            J = apparent_inertia(
                fr.derived["susp_force"][:, sel],
                fr.channels["body_acc"][:, sel],
                mode,
                a=a,
                b=b,
                track_front=static.track_front_m,
                track_rear=static.track_rear_m,
            )
            vals.append(J), ws.append(fr.coherence["body_acc"][:, sel].min(axis=0)), ids.append(fr.run_id)
        if not vals:
            known = settings.known.get(name)
            if known is not None:
                res[name] = known
                params.append(
                    {
                        "name": name,
                        "axle": "body",
                        "setup": "all",
                        "stage": "inertia",
                        "value": known,
                        "unit": unit,
                        "stderr": None,
                        "rel_stderr": None,
                        "flags": ["from_config"],
                        "source_runs": [],
                    }
                )
            continue
        v, w = np.concatenate(vals), np.concatenate(ws)
        mu, se = band_estimate(v, w)
        res[name] = mu
        params.append(
            {
                "name": name,
                "axle": "body",
                "setup": "all",
                "stage": "inertia",
                "value": mu,
                "unit": unit,
                "stderr": se if np.isfinite(se) else None,
                "rel_stderr": se / mu if mu else None,
                "flags": [] if se < 0.05 * abs(mu) else ["poorly_determined"],
                "source_runs": ids,
            }
        )
    return res, params
