"""The ``inerter optimise`` stage: params file + config -> inerter-pareto/1.

For each layout (conventional: inerter branch removed; inerter: as estimated)
the surrogate pipeline of :mod:`inerter.solver.optimiser.pipeline` runs on the
true objectives of :mod:`inerter.objectives.model`.  Evaluations and optimiser
states are checkpointed in ``OUT.h5.partial``; the final artefact is written
atomically and the checkpoint removed.
"""

from __future__ import annotations

import hashlib
import json
import time
from pathlib import Path

import numpy as np

from inerter.artefact import file_sha256, read_artefact, read_tree, write_artefact, write_tree
from inerter.config import load_yaml
from inerter.errors import InputError
from inerter.objectives.model import (
    TARGET_INDEX,
    VALUE_NAMES,
    VALUE_UNITS,
    evaluate_payload,
    layout_car,
    layout_parameters,
    make_payload,
)
from inerter.objectives.study import OptimiseConfig, load_optimise_config
from inerter.progress import log
from inerter.solver.optimiser.checkpoint import Checkpoint, partial_path
from inerter.solver.optimiser.pipeline import optimise_layout
from inerter.solver.optimiser.runner import EvaluationRunner

PARAMS_SCHEMAS = ("inerter-params/1", "inerter-refined/1")


def load_car(params_path: str | Path, setup: str | None = None):
    """The car parameter set of an inerter-params/1 (or refined) file.

    ``/car`` (the default setup) or, with ``setup``, ``/setups/<setup>/car``.
    """
    from inerter.parameters.car import CarParameters

    key = "car" if setup is None else f"setups/{setup}/car"
    with read_artefact(params_path, PARAMS_SCHEMAS) as h5:
        if key not in h5:
            have = ", ".join(h5["setups"]) if "setups" in h5 else "none"
            raise InputError(
                f"no /{key} group",
                file=params_path,
                field=key,
                expected="a car parameter set (CarParameters.to_tree)"
                + ("" if setup is None else f"; setups: {have}"),
            )
        tree = read_tree(h5[key])
    car = CarParameters.from_tree(tree, file=params_path)
    if car.batch_size is not None:
        raise InputError(
            f"holds a batch of {car.batch_size} cars", file=params_path, field="car", expected="a single car"
        )
    return car


def layout_variables(cfg: OptimiseConfig, car, inerter: bool, params_path) -> tuple[list, object]:
    """The layout's car and the design variables it has (others dropped, e.g. b_s without inerter)."""
    lcar = layout_car(car, inerter)
    have = {ax: layout_parameters(lcar, ax) for ax in ("front", "rear")}
    full = {ax: layout_parameters(car, ax) for ax in ("front", "rear")}
    for v in cfg.variables:
        if v.parameter not in full[v.axle]:
            raise InputError(
                f"the {v.axle} network has no parameter {v.parameter!r}",
                file=params_path,
                field=f"design.{v.name}",
                expected="one of " + ", ".join(full[v.axle]),
            )
    return [v for v in cfg.variables if v.parameter in have[v.axle]], lcar


def _summary_layout(name, res, variables, targets) -> dict:
    tnames = [VALUE_NAMES[t] for t in targets]
    acc = {
        n: {"mean_pct": 100 * a["mean"], "max_pct": 100 * a["max"], "n": a["n"]}
        for n, a in zip(tnames, res["accuracy"], strict=False)
    }
    perr = {
        n: {"mean_pct": 100 * a["mean"], "max_pct": 100 * a["max"]}
        for n, a in zip(tnames, res["pareto_error"], strict=False)
    }
    V = res["pareto_values"]
    ok = res["pareto_ok"]
    best = {}
    for j, n in enumerate(VALUE_NAMES):
        if ok.any():
            i = int(np.nanargmin(np.where(ok, V[:, j], np.nan)))
            best[n] = {
                "value": float(V[i, j]),
                "x": dict(zip([v.name for v in variables], res["pareto_X"][i], strict=False)),
            }
    # agreement of the heuristic and the road-spectrum objectives over the Pareto set
    agree = {}
    if ok.sum() >= 3:
        from scipy.stats import spearmanr

        for k in range(3):
            rho = spearmanr(V[ok, k], V[ok, k + 3]).statistic
            agree[f"{VALUE_NAMES[k]}~{VALUE_NAMES[k + 3]}"] = float(rho)
    return {
        "variables": [v.name for v in variables],
        "n_pareto": int(len(res["pareto_X"])),
        "surrogate_accuracy": acc,
        "pareto_surrogate_error": perr,
        "sqp_improved": res["sqp_improved"],
        "sqp_tried": res["sqp_tried"],
        "failed_evaluations": res["failed"],
        "best": best,
        "spearman_weighted_vs_spectrum": agree,
    }


def _fill(h5, cfg, results, variables_by_layout, targets, car, params_path, report):
    h5.attrs["summary"] = json.dumps(report)
    h5.attrs["params_path"] = str(params_path)
    h5.attrs["params_sha256"] = file_sha256(params_path)
    h5.attrs["value_names"] = json.dumps(list(VALUE_NAMES))
    h5.attrs["value_units"] = json.dumps(list(VALUE_UNITS))
    h5.attrs["targets"] = json.dumps([VALUE_NAMES[t] for t in targets])
    write_tree(h5.create_group("car"), car.to_tree())
    st = h5.create_group("settings")
    st.attrs["objectives"] = json.dumps(cfg.objectives.__dict__)
    st.attrs["study"] = json.dumps(
        {k: (v.__dict__ if hasattr(v, "__dict__") else v) for k, v in cfg.study.__dict__.items()}
    )
    for name, res in results.items():
        g = h5.create_group(f"layouts/{name}")
        vs = variables_by_layout[name]
        g.attrs["inerter"] = bool(cfg.layouts[name])
        tree = {
            "variables": np.array([v.name for v in vs]),
            "units": np.array([v.unit for v in vs]),
            "design_lower": res["design_lower"],
            "design_upper": res["design_upper"],
            "doe_lower": res["doe_lower"],
            "doe_upper": res["doe_upper"],
            "doe": {"X": res["doe_X"], "values": res["doe_values"], "ok": res["doe_ok"].astype(np.int8)},
            "validation": {
                "X": res["validation_X"],
                "values": res["validation_values"],
                "predicted": res["validation_pred"],
                "ok": res["validation_ok"].astype(np.int8),
            },
            "nsga": {"X": res["nsga_X"], "F": res["nsga_F"], "generations": res["generations"]},
            "pareto": {
                "X": res["pareto_X"],
                "F_surrogate": res["pareto_F_surrogate"],
                "F_true": res["pareto_F_true"],
                "values": res["pareto_values"],
                "ok": res["pareto_ok"].astype(np.int8),
            },
            "surrogates": {VALUE_NAMES[t]: s for t, s in zip(targets, res["surrogates"], strict=False)},
        }
        write_tree(g, tree)


def run_optimise(
    config: str | Path,
    params: str | Path,
    out: str | Path,
    *,
    workers: int | None = None,
    scheduler: str | None = None,
    resume: bool = False,
    force: bool = False,
    plots: Path | None = None,
) -> dict:
    """Run the optimise stage and write the inerter-pareto/1 artefact; returns the report."""
    t0 = time.perf_counter()
    node, text = load_yaml(config)
    cfg = load_optimise_config(node)
    out = Path(out)
    if out.exists() and not force:
        raise InputError("output exists; pass --force to overwrite", file=out)
    car = load_car(params, cfg.setup)
    targets = TARGET_INDEX[cfg.objectives.target]
    fp = hashlib.sha256((text + file_sha256(params)).encode()).hexdigest()
    ckpt = Checkpoint(partial_path(out), fp, resume=resume)
    results, summaries, vbl = {}, {}, {}
    with EvaluationRunner.from_options(workers, scheduler, cfg.retries) as runner:
        for name, with_inerter in cfg.layouts.items():
            variables, lcar = layout_variables(cfg, car, with_inerter, params)
            if not variables:
                raise InputError(
                    f"layout {name!r} keeps no design variable",
                    file=config,
                    field="design",
                    expected="at least one variable the layout's network has",
                )
            vbl[name] = variables
            tree = lcar.to_tree()
            key = hashlib.sha256(json.dumps(name + fp).encode()).hexdigest()[:16]
            vpairs = [(v.axle, v.parameter) for v in variables]
            payload = lambda x, t=tree, k=key, vp=vpairs: make_payload(t, k, cfg.objectives, vp, x)  # noqa: E731
            lo = np.array([v.design[0] for v in variables])
            hi = np.array([v.design[1] for v in variables])
            dlo = np.array([v.doe[0] for v in variables])
            dhi = np.array([v.doe[1] for v in variables])
            log(f"layout {name}: {len(variables)} variables ({', '.join(v.name for v in variables)})")
            res = optimise_layout(
                name,
                evaluate_payload,
                payload,
                n_values=len(VALUE_NAMES),
                targets=targets,
                design=(lo, hi),
                doe=(dlo, dhi),
                settings=cfg.study,
                runner=runner,
                ckpt=ckpt,
            )
            results[name] = res
            summaries[name] = _summary_layout(name, res, variables, targets)
    report = {
        "ok": all(r["pareto_ok"].any() for r in results.values()),
        "output": str(out),
        "objectives": [VALUE_NAMES[t] for t in targets],
        "values": list(VALUE_NAMES),
        "units": dict(zip(VALUE_NAMES, VALUE_UNITS, strict=False)),
        "thesis_table_7_3_pct": {"J1": [0.33, 0.96], "J2": [0.31, 1.05], "J3": [1.77, 5.76]},
        "layouts": summaries,
        "wall_time_s": time.perf_counter() - t0,
    }
    write_artefact(
        out,
        "inerter-pareto/1",
        lambda h5: _fill(h5, cfg, results, vbl, targets, car, params, report),
        config_text=text,
        config_path=config,
        inputs=[params],
        seeds={"seed": cfg.study.seed},
        force=force,
    )
    ckpt.discard()
    if plots is not None:
        from inerter.objectives.plots import pareto_plots

        report["plots"] = pareto_plots(results, vbl, targets, plots)
    return report
