"""The library side of ``inerter refine``: config/options -> estimate -> loop -> refined params.

Config (configs/refine/*.yaml): the keys of an estimate config (the declared model:
``network``, ``tyre``, bands, fit...) plus an optional ``refine`` mapping: ``candidates``
(list of effect names, default all), ``folds``, ``min_gain``, ``penalty``, ``max_effects``,
``n_scored``, ``max_nfev``, ``screen_nfev``, ``stride``.

The refined model is written with the params-file writer (schema inerter-params/1): one car
per setup with the network effects, tyre law and per-setup unsprung masses in it; effects
without a place in a CarParameters (sprung submass, digressive damper) and every fitted
effect parameter are in the ``/parameters`` table (stage ``refine``) and in the report
(root attribute ``summary``).
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np

from inerter.config.node import ConfigNode
from inerter.progress import progress
from inerter.solver.estimation.command import read_stage_inputs, write_stage_params
from inerter.solver.estimation.config import load_settings
from inerter.solver.estimation.pipeline import estimate, merge_sessions
from inerter.solver.estimation.tyre_fit import fit_exponential_tyre
from inerter.solver.refine.build import from_estimate, to_cars
from inerter.solver.refine.data import from_run_frf, measurement_noise
from inerter.solver.refine.effects import EFFECTS
from inerter.solver.refine.loop import RefineSettings, run_loop
from inerter.solver.refine.model import key_name

UNITS = {
    "k": "N/m",
    "c": "N*s/m",
    "b": "kg",
    "kappa": "kg/kg",
    "knee": "m/s",
    "c_high": "N*s/m",
    "mass": "kg",
    "stiffness": "N/m",
    "damping": "N*s/m",
    "x": "m",
}


def load_refine_settings(node: ConfigNode | None) -> RefineSettings:
    """The ``refine`` section (defaults without one)."""
    s = RefineSettings()
    if node is None:
        return s
    if "candidates" in node:
        raw = node.raw("candidates")
        if not isinstance(raw, list) or not all(isinstance(x, str) for x in raw):
            raise node.error("candidates", f"got {raw!r}", expected="a list of effect names")
        for x in raw:
            if x not in EFFECTS:
                raise node.error(
                    "candidates", f"unknown effect {x!r}", expected="one of " + ", ".join(EFFECTS)
                )
        s.candidates = tuple(raw)
    s.folds = node.integer("folds", s.folds, min=2, max=20)
    s.min_gain = node.quantity("min_gain", "1", s.min_gain, min=0.0, max=0.9)
    s.penalty = node.quantity("penalty", "1", s.penalty, min=0.0, max=1.0)
    s.max_effects = node.integer("max_effects", s.max_effects, min=0, max=len(EFFECTS))
    s.n_scored = node.integer("n_scored", s.n_scored, min=1, max=len(EFFECTS))
    s.max_nfev = node.integer("max_nfev", s.max_nfev, min=2, max=2000)
    s.screen_nfev = node.integer("screen_nfev", s.screen_nfev, min=2, max=2000)
    s.stride = node.integer("stride", s.stride, min=1, max=10)
    node.done()
    return s


def _tyre_start(res) -> dict:
    """The estimate's exponential describing-function fit of the measured tyre data (start values)."""
    out = {}
    for ax, d in (res.tyre_data or {}).items():
        try:
            r = fit_exponential_tyre(
                d["deflection_amplitude"],
                d["k_t"],
                d["weight_k"],
                d["rate_amplitude"],
                d["c_t"],
                d["weight_c"],
            )
            out[ax] = r["values"]
        except Exception:  # noqa: BLE001  (a failed start-value fit only costs the default start)
            continue
    return out


def _unit(name: str) -> str:
    for pref in ("c_high", "knee", "kappa", "mass", "stiffness", "damping"):
        if name.startswith(pref):
            return UNITS[pref]
    return UNITS.get(name, UNITS.get(name[:1], "1"))


def refine(rigs: list, settings, rs: RefineSettings) -> tuple:
    """Run the whole stage (no file written).  Returns (report, EstimateResult for the writer)."""
    res = estimate(rigs, settings)
    sess, _ = merge_sessions(rigs)
    model0 = from_estimate(res, sess, settings)
    runs = []
    with progress("refine: run data", total=len(res.frfs)) as task:
        for fr in res.frfs:
            std = measurement_noise(sess.runs[fr.run_id], sess.sample_rate_hz, fr, rs.stride)
            runs.append(from_run_frf(fr, model0.static_load, rs.stride, std))
            task.advance()
    out = run_loop(model0, runs, rs, {"tyre_start": _tyre_start(res)})
    rep = out.report
    m = out.model
    template = next(c for c in res.cars.values() if c is not None)
    cars = to_cars(m, template, list(res.report["setups"]))
    entries = []
    fin = out.final_fit
    for k, v in fin.values.items():
        se = fin.stderr.get(k)
        name = k[-1]
        axle = k[2] if k[0] == "inert" else (k[1] if k[0] in ("shared", "tyre") else "body")
        setup = k[1] if k[0] == "inert" else "all"
        if k[0] == "extra" and name.endswith(("_front", "_rear")):
            name, axle = name.rsplit("_", 1)
        entries.append(
            {
                "name": name,
                "axle": axle,
                "setup": setup,
                "stage": "refine",
                "value": float(v),
                "unit": _unit(name),
                "stderr": se if se is not None and np.isfinite(se) else None,
                "rel_stderr": (se / abs(v)) if se is not None and np.isfinite(se) and v else None,
                "flags": [],
                "source_runs": [r.run_id for r in runs],
            }
        )
    new_setups = {}
    for sid, v in res.report["setups"].items():
        new_setups[sid] = dict(
            v,
            network=m.expression_for(sid),
            values={ax: m.values(sid, ax) if cars.get(sid) else None for ax in ("front", "rear")},
            car=True,
        )
    static_entries = [p for p in res.report["parameters"] if p["stage"] == "static"]
    report = {
        "ok": True,
        "declared": {"network": settings.network, "tyre": settings.tyre},
        "network": m.expression,
        "tyre_model": m.tyre["model"],
        "installation_spring": m.installation_spring,
        "rig_files": [str(p) for p in rigs],
        "n_runs": len(sess.runs),
        "n_used": len(runs),
        "lifted_off": res.report["lifted_off"],
        **rep,
        "refined_model": {
            "network": m.expression,
            "tyre": m.tyre,
            "extra": m.extra,
            "unsprung_mass": {sid: m.unsprung(sid).tolist() for sid in res.report["setups"]},
        },
        "parameters": static_entries + entries,
        "setups": new_setups,
        "fitted_parameters": {
            key_name(k): {"value": v, "stderr": fin.stderr.get(k)} for k, v in fin.values.items()
        },
    }
    result = dataclasses.replace(res, cars=cars, report=report, fits=[])
    return report, result


def run_refine(
    files: list,
    output: Path,
    *,
    layout: str | None = None,
    tyre: str | None = None,
    force: bool = False,
    plots: Path | None = None,
) -> dict:
    """``[CONFIG] RIG.h5...`` -> refined inerter-params/1 file; returns the report."""
    cfg, rigs, node, text = read_stage_inputs(files)
    rnode = None
    if node is not None and "refine" in node:
        rnode = node.sub("refine")
        node = ConfigNode({k: v for k, v in node.data.items() if k != "refine"}, node.file)
    settings = load_settings(node, layout=layout, tyre=tyre)
    rs = load_refine_settings(rnode)
    report, result = refine(rigs, settings, rs)
    report["output"] = str(output)
    if plots is not None:
        from inerter.solver.refine.plots import write_plots

        report["plots"] = write_plots(report, plots)
    write_stage_params(output, result, report, cfg, text, rigs, settings, force)
    return report
