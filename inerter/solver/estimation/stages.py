"""The thesis's staged suspension fit (section 4.5.5) on per-run dynamic stiffnesses.

Stage 1 -- setups without inerters: the conventional network (inerter branch removed)
gives k_s, c_s, k_m, k_i.  Stage 2 -- the first setup with inerters: the inerter-branch
parameters (b_s, k_m2, c_m2, c_m3) with stage 1 held.  Stage 3 -- every later setup: only
the inertance(s).  Without a conventional setup, stages 1 and 2 merge (stage "12"); a layout
without inerters fits every setup on its own.  Each axle (left and
right corners pooled) is fitted separately.  When the network has an installation spring in
series at its top, the strut potentiometer (which does not span it) gives a second FRF,
K_unit = 1 / (1/K - 1/k_i), which makes k_i identifiable (the wheel FRF alone cannot
separate k_i from k_m: the conventional type 2 has 3 coefficients for 4 parameters).
"""

from __future__ import annotations

import numpy as np

from inerter.errors import AnalysisError
from inerter.model.networks import UNITS, parse_network, remove_inerters
from inerter.solver.estimation.network_fit import FitData, fit_network

AXLE_CORNERS = {"front": (0, 1), "rear": (2, 3)}


def _datasets(net, frfs: list, axle: str, band: tuple, k_inst: str | None) -> list[FitData]:
    idx = AXLE_CORNERS[axle]
    om, kw, ww, ku, wu, ni = [], [], [], [], [], []
    for fr in frfs:
        sel = (fr.freq >= band[0]) & (fr.freq <= band[1])
        for i in idx:
            om.append(fr.omega[sel])
            kw.append(fr.derived["k_wheel"][i][sel])
            ww.append(fr.weights["k_wheel"][i][sel])
            ku.append(fr.derived["k_unit"][i][sel])
            wu.append(fr.weights["k_unit"][i][sel])
            ni.append(fr.n_independent[sel])
    om, kw, ww, ku, wu, ni = (np.concatenate(v) for v in (om, kw, ww, ku, wu, ni))
    good = np.isfinite(kw) & np.isfinite(ku) & (np.abs(kw) > 0) & (np.abs(ku) > 0) & (ww > 0) & (wu > 0)
    om, kw, ww, ku, wu, ni = (v[good] for v in (om, kw, ww, ku, wu, ni))
    n_ind = float(np.sum(ni))
    cache = {}

    def wheel_model(omega, vals):  # both data sets share omega: evaluate K once per call
        key = (id(omega), tuple(sorted(vals.items())))
        if cache.get("key") != key:
            cache["key"], cache["K"] = key, net.dynamic_stiffness(omega, vals)
        return cache["K"]

    wheel = FitData(wheel_model, om, kw, ww, n_ind)
    if k_inst is None:  # no series installation spring: the strut measures the same stiffness
        return [wheel, FitData(wheel_model, om, ku, wu, n_ind)]

    def unit_model(omega, vals):
        return 1.0 / (1.0 / wheel_model(omega, vals) - 1.0 / vals[k_inst])

    return [wheel, FitData(unit_model, om, ku, wu, n_ind)]


def _widen_by_jackknife(fit, net, runs, free, fixed, axle, band, k_inst, settings) -> None:
    """With three or more runs, raise each standard error to the leave-one-run-out jackknife's
    (refits started at the full solution): run-to-run scatter the per-point noise model misses."""
    if len(runs) < 3:
        return
    start = {n: (fit.values[n], free[n][1], free[n][2]) for n in fit.names}
    vals = []
    for k in range(len(runs)):
        sub = runs[:k] + runs[k + 1 :]
        data = _datasets(net, sub, axle, band, k_inst if k_inst in net.parameters else None)
        try:
            r = fit_network(data, start, fixed, n_starts=1, seed=settings.seed)
        except AnalysisError:
            return
        vals.append([np.log(r.values[n]) for n in fit.names])
    v = np.asarray(vals)
    n = len(v)
    sd = np.sqrt((n - 1) / n * np.sum((v - v.mean(axis=0)) ** 2, axis=0))  # in log space, as the fit
    for name, s_log in zip(fit.names, sd, strict=True):
        jk = fit.values[name] * np.expm1(s_log)
        if np.isfinite(fit.stderr[name]) and jk > fit.stderr[name]:
            fit.stderr[name] = float(jk)
            if jk > settings.rel_se_flag * fit.values[name] and "poorly_determined" not in fit.flags[name]:
                fit.flags[name].append("poorly_determined")


def _entries(fit, axle: str, setup: str, stage: int, runs: list, kinds: dict) -> list[dict]:
    out = []
    for n in fit.names:
        v, se = fit.values[n], fit.stderr[n]
        out.append(
            {
                "name": n,
                "axle": axle,
                "setup": setup,
                "stage": str(stage),
                "value": v,
                "unit": UNITS[kinds[n]],
                "stderr": se if np.isfinite(se) else None,
                "rel_stderr": (se / v) if np.isfinite(se) and v > 0 else None,
                "flags": list(fit.flags[n]),
                "source_runs": list(runs),
            }
        )
    return out


def staged_fit(frfs: list, setups: dict, settings, *, task=None) -> dict:
    """Fit every setup's network per axle.

    Parameters
    ----------
    frfs : list of RunFRF
        Usable (not lifted-off) runs.
    setups : dict
        setup id -> inerter_fitted (bool), in session order.
    settings : EstimateSettings

    Returns
    -------
    dict
        ``values``: setup -> axle -> {name: value}; ``networks``: setup -> expression;
        ``parameters``: list of entries; ``fits``: list of fit summaries (with residuals).
    """
    full = parse_network(settings.network)
    conv = remove_inerters(full)
    kinds = full.kinds
    inerter_params = [p for p in full.parameters if p not in conv.parameters]
    inertances = [p for p in full.parameters if kinds[p] == "inerter"]
    k_inst = settings.installation_spring
    by_setup = {sid: [f for f in frfs if f.setup == sid] for sid in setups}
    conv_setups = [s for s, fitted in setups.items() if not fitted and by_setup[s]]
    inert_setups = [s for s, fitted in setups.items() if fitted and by_setup[s]]
    if not conv_setups and not inert_setups:
        raise AnalysisError("no usable runs left for the suspension fit (all lifted off?)")
    band = settings.bands["suspension"]
    values = {s: {} for s in setups}
    params, fits = [], []

    def run_fit(net, runs, free_names, fixed, axle, setup, stage):
        free = {n: settings.bound(n, kinds[n]) for n in free_names}
        data = _datasets(net, runs, axle, band, k_inst if k_inst in net.parameters else None)
        fit = fit_network(
            data,
            free,
            fixed,
            n_starts=settings.n_starts,
            seed=settings.seed,
            rel_se_flag=settings.rel_se_flag,
        )
        _widen_by_jackknife(fit, net, runs, free, fixed, axle, band, k_inst, settings)
        ids = [r.run_id for r in runs]
        params.extend(_entries(fit, axle, setup, stage, ids, kinds))
        fits.append(
            {
                "axle": axle,
                "setup": setup,
                "stage": str(stage),
                "network": net.expression,
                "runs": ids,
                **fit.report(),
                "residual": fit.residual,
            }
        )
        if task is not None:
            task.advance()
        return {**fixed, **fit.values}

    for axle in ("front", "rear"):
        base = {}
        if conv_setups:
            runs = [f for s in conv_setups for f in by_setup[s]]
            base = run_fit(conv, runs, conv.parameters, {}, axle, "+".join(conv_setups), 1)
            for s in conv_setups:
                values[s][axle] = dict(base)
        for j, s in enumerate(inert_setups):
            if not inertances:  # a layout without inerters: every setup is fitted on its own
                values[s][axle] = run_fit(full, by_setup[s], list(full.parameters), {}, axle, s, 12)
            elif j == 0:
                free = inerter_params if base else list(full.parameters)
                first = run_fit(full, by_setup[s], free, base, axle, s, 2 if base else 12)
                values[s][axle] = first
            else:
                fixed = {k: v for k, v in first.items() if k not in inertances}
                values[s][axle] = run_fit(full, by_setup[s], inertances, fixed, axle, s, 3)
        for s in setups:
            if axle not in values[s]:
                values[s][axle] = None  # no usable run
    nets = {s: (full.expression if fitted else conv.expression) for s, fitted in setups.items()}
    return {"values": values, "networks": nets, "parameters": params, "fits": fits}
