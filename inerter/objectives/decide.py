"""The ``inerter decide`` stage: Pareto sets -> N representative setups -> lap times -> the fastest.

Section 7.5.3: each layout's Pareto set (true-model objectives) is clustered
into N setups spread over the front (:mod:`inerter.solver.optimiser.cluster`),
each setup is put into the car and driven round the circuit by the lap-time
simulation (``LAP_SIMULATORS``, default the lts stage's ``simulate_lap``),
and the fastest is chosen.  Laps run through the evaluation runner and are
checkpointed in ``OUT.h5.partial``; the result is an inerter-decision/1
artefact with a Table 7-11-style table and the lap-time gain of inerters
(conventional best minus inerter best; positive means inerters are faster,
reported whatever its sign).
"""

from __future__ import annotations

import hashlib
import json
import time
from pathlib import Path

import numpy as np

from inerter.artefact import file_sha256, read_artefact, read_tree, write_artefact, write_tree
from inerter.config import ConfigNode, load_yaml
from inerter.errors import AnalysisError, InputError
from inerter.objectives.decide_chain import chain_laps, lane_noise, pack_lap, ranking_margin, run_chains
from inerter.objectives.model import design_batch
from inerter.progress import log, progress
from inerter.solver.optimiser.checkpoint import Checkpoint, partial_path
from inerter.solver.optimiser.cluster import CLUSTERINGS, representatives
from inerter.solver.optimiser.runner import EvaluationRunner

#: name -> module-level ``simulate(payload) -> array [lap_time, n, s(n), v(n)]``
LAP_SIMULATORS: dict[str, object] = {}


def register_lap(name: str):
    def deco(fn):
        LAP_SIMULATORS[name] = fn
        return fn

    return deco


def pack_trace(lap_time: float, s, v, converged: bool = True) -> np.ndarray:
    """The flat float vector a lap task returns (checkpoint friendly, no pickle):
    ``[lap_time, n, s(n), v(n), converged]``."""
    s, v = np.asarray(s, float).ravel(), np.asarray(v, float).ravel()
    return np.r_[float(lap_time), float(s.size), s, v, float(bool(converged))]


def unpack_trace(vec) -> tuple[float, np.ndarray, np.ndarray]:
    vec = np.asarray(vec, float)
    n = int(vec[1])
    return float(vec[0]), vec[2 : 2 + n], vec[2 + n : 2 + 2 * n]


def trace_converged(vec) -> bool:
    """The converged flag of a packed lap (a vector without one, from an older checkpoint: True)."""
    vec = np.asarray(vec, float)
    n = int(vec[1])
    return bool(vec[2 + 2 * n]) if vec.size > 2 + 2 * n else True


@register_lap("lts")
def lts_lap(payload: dict) -> np.ndarray:
    """One lap of the lts stage with the candidate suspension.

    The lts stage's own loader and solver (``inerter.solver.ocp.lap.load_lts`` with the candidate
    car parameter set, then ``solve_lap``) drive it round the circuit of the lts config, exactly
    as ``inerter lts CONFIG --params ... --method ...`` would, without writing files; with
    ``payload["warm"]`` (:func:`base_warm`) the lap starts from the base lap's solution.  An
    unconverged lap (the best its solver found within its budget) is returned with its flag.
    """
    lap = _lts_solve(payload)
    h = lap.histories
    return pack_trace(lap.lap_time_s, h["s"], h["v"], lap.converged)


def _lts_solve(payload: dict):
    """The candidate's ``LapResult`` (warm-started from ``payload["warm"]`` when given)."""
    from inerter.parameters.car import CarParameters
    from inerter.solver.ocp.lap import load_lts, solve_lap

    car = CarParameters.from_tree(payload["car"])
    st = load_lts(payload["lts_config"], params=car, method=payload["method"], progress=False)
    st.problem.warm = payload.get("warm")
    lap = solve_lap(st.method, st.problem, st.sectors)
    if not np.isfinite(lap.lap_time_s):
        raise AnalysisError(f"the {payload['method']} lap has no finite lap time")
    return lap


#: lap methods whose candidates' laps start from other laps' solutions (``lts.warm_start``)
WARM_METHODS = ("mloa",)
#: ``lts.warm_start``: ``chain`` (default; :mod:`inerter.objectives.decide_chain`), ``base`` (every
#: candidate from the first candidate's lap) or ``none`` (each afresh)
WARM_STARTS = ("chain", "base", "none")


def _warm_mode(cfg: dict) -> str:
    """How the candidates' laps start: the config's ``warm_start`` for a warm method of the lts
    simulator, else ``none``."""
    if cfg["simulator"] == "lts" and cfg["method"] in WARM_METHODS:
        return cfg["warm_start"]
    return "none"


def lts_chain_lap(payload: dict) -> np.ndarray:
    """:func:`lts_lap` that also returns the lap's solution, for the next lap of a chain
    (:func:`inerter.objectives.decide_chain.pack_lap`)."""
    lap = _lts_solve(payload)
    h = lap.histories
    return pack_lap(pack_trace(lap.lap_time_s, h["s"], h["v"], lap.converged), lap.warm)


def base_warm(payload: dict) -> dict | None:
    """The warm start the candidates' laps share: the lap of ``payload`` (the first candidate).

    ``warm_start: base``.  A minimum-time solver stops in a local optimum near where it
    started; laps warm-started from one base lap inherit its progress, which favours the base
    (docs/lts.md session 11; the default ``chain`` in :mod:`.decide_chain` starts each lap from
    a neighbour instead).
    """
    lap = _lts_solve(payload)
    return lap.warm


def load_decide_config(node: ConfigNode, base: Path) -> dict:
    """Validate a decide config (configs/decide/*.yaml)."""
    cfg = {
        "seed": node.integer("seed", 1, min=0),
        "candidates": node.integer("candidates", 10, min=1, max=200),
        "cluster": node.string("cluster", "kmeans", choices=list(CLUSTERINGS)),
        "simulator": node.string("simulator", "lts", choices=list(LAP_SIMULATORS)),
        "layouts": node.raw("layouts", None),
        "retries": node.integer("retries", 1, min=0, max=10),
    }
    lts = node.sub("lts", {})
    path = lts.string("config", None)
    cfg["lts_config"] = None if path is None else str((base / path) if not Path(path).is_absolute() else path)
    from inerter.solver.ocp.lap import METHODS  # every registered lap method (qss, qss-ride, mloa, ...)

    cfg["method"] = lts.string("method", "qss", choices=list(METHODS))
    cfg["corner_window"] = lts.quantity("corner_window", "m", 300.0, min=0, strict_min=True)
    ws = lts.raw("warm_start", "chain")
    if isinstance(ws, bool):          # the former boolean: true was one base lap, false none
        ws = "base" if ws else "none"
    if ws not in WARM_STARTS:
        raise lts.error("warm_start", f"got {ws!r}", expected="one of " + ", ".join(WARM_STARTS))
    cfg["warm_start"] = ws
    lts.done()
    if cfg["simulator"] == "lts":
        if cfg["lts_config"] is None:
            raise lts.error("config", "missing required key", expected="the path of an lts stage config")
        if not Path(cfg["lts_config"]).exists():
            raise lts.error("config", f"file not found: {cfg['lts_config']}", expected="an lts config file")
    lay = cfg["layouts"]
    if lay is not None and (not isinstance(lay, list) or not all(isinstance(x, str) for x in lay)):
        raise node.error("layouts", f"got {lay!r}", expected="a list of layout names")
    node.done()
    return cfg


def read_pareto(path: str | Path) -> dict:
    """The Pareto sets, variables, targets and car of an inerter-pareto/1 file."""
    from inerter.parameters.car import CarParameters

    with read_artefact(path, "inerter-pareto/1") as h5:
        targets = json.loads(h5.attrs["targets"])
        names = json.loads(h5.attrs["value_names"])
        car = CarParameters.from_tree(read_tree(h5["car"]), file=path)
        layouts = {}
        for name, g in h5["layouts"].items():
            t = read_tree(g)
            layouts[name] = {
                "variables": [str(v) for v in t["variables"]],
                "units": [str(u) for u in t["units"]],
                "inerter": bool(g.attrs["inerter"]),
                "X": t["pareto"]["X"],
                "values": t["pareto"]["values"],
                "ok": t["pareto"]["ok"].astype(bool),
            }
    return {"targets": targets, "value_names": names, "car": car, "layouts": layouts}


def _telling_corner(traces: dict, window: float):
    """The distance window where the best laps' speeds differ most (fig. 7-21)."""
    if len(traces) < 2:
        return None
    (s1, v1), (s2, v2) = list(traces.values())[:2]
    if s1.size < 2 or s2.size < 2:
        return None
    grid = np.linspace(max(s1[0], s2[0]), min(s1[-1], s2[-1]), 2000)
    dv = np.abs(np.interp(grid, s1, v1) - np.interp(grid, s2, v2))
    s0 = float(grid[int(np.argmax(dv))])
    return (s0 - window / 2, s0 + window / 2)


def run_decide(
    config: str | Path,
    pareto: str | Path,
    out: str | Path,
    *,
    workers: int | None = None,
    scheduler: str | None = None,
    resume: bool = False,
    force: bool = False,
    plots: Path | None = None,
) -> dict:
    """Run the decide stage and write the inerter-decision/1 artefact; returns the report."""
    from inerter.objectives.model import layout_car

    t0 = time.perf_counter()
    node, text = load_yaml(config)
    # relative paths resolve from the config file's folder, as in lts configs
    cfg = load_decide_config(node, Path(config).resolve().parent)
    out = Path(out)
    if out.exists() and not force:
        raise InputError("output exists; pass --force to overwrite", file=out)
    par = read_pareto(pareto)
    names = cfg["layouts"] or list(par["layouts"])
    for n in names:
        if n not in par["layouts"]:
            raise InputError(
                f"no layout {n!r} in the Pareto file",
                file=config,
                field="layouts",
                expected="one of " + ", ".join(par["layouts"]),
            )
    tidx = [par["value_names"].index(t) for t in par["targets"]]
    fp = hashlib.sha256((text + file_sha256(pareto)).encode()).hexdigest()
    ckpt = Checkpoint(partial_path(out), fp, resume=resume)
    sim = LAP_SIMULATORS[cfg["simulator"]]
    prepared = {}
    for name in names:
        d = par["layouts"][name]
        ok = d["ok"]
        X, V = d["X"][ok], d["values"][ok]
        if len(X) == 0:
            raise AnalysisError(f"layout {name!r} has no valid Pareto point")
        F = V[:, tidx]
        idx = representatives(F, cfg["candidates"], cfg["cluster"], cfg["seed"])
        lcar = layout_car(par["car"], d["inerter"])
        axes_par = [tuple(v.split(".", 1)) for v in d["variables"]]
        payloads = []
        for i in idx:
            one = design_batch(lcar, axes_par, X[i][None, :])
            tree = _single(one).to_tree()
            payloads.append({"car": tree, "lts_config": cfg["lts_config"], "method": cfg["method"]})
        prepared[name] = {"d": d, "X": X, "V": V, "F": F, "idx": idx, "payloads": payloads}
    mode = _warm_mode(cfg)
    with EvaluationRunner.from_options(workers, scheduler, cfg["retries"]) as runner:
        _run_laps(runner, ckpt, cfg, mode, prepared, sim)
    layouts, plot_data = {}, {}
    for name, prep in prepared.items():
        layouts[name], plot_data[name] = _layout_report(prep, par, mode)
        if layouts[name]["failed_laps"]:
            log(f"{name}: {layouts[name]['failed_laps']} laps failed, e.g. {layouts[name]['errors'][0]}")
    best_t = {n: (l["chosen"]["lap_time_s"] if l["chosen"] else None) for n, l in layouts.items()}
    conv = [n for n in layouts if not layouts[n]["inerter"]]
    iner = [n for n in layouts if layouts[n]["inerter"]]
    gain = gain_resolved = None
    if conv and iner and best_t[conv[0]] is not None and best_t[iner[0]] is not None:
        gain = best_t[conv[0]] - best_t[iner[0]]
        noises = [layouts[n]["path_noise_s"] for n in (conv[0], iner[0])]
        if all(z is not None for z in noises):
            # the gain is a difference of two laps, each carrying its own path noise
            gain_resolved = bool(abs(gain) > max(noises))
    window = _telling_corner(
        {n: p["trace"] for n, p in plot_data.items() if p["trace"] is not None}, cfg["corner_window"]
    )
    for p in plot_data.values():
        p["corner"] = window
    report = {
        "ok": all(l["chosen"] is not None for l in layouts.values()),
        "output": str(out),
        "method": cfg["method"],
        "cluster": cfg["cluster"],
        "layouts": layouts,
        "table_7_11": _table(layouts),
        "inerter_gain_s": gain,
        # |gain| beyond both layouts' path noise (None: not run as chains)
        "inerter_gain_resolved": gain_resolved,
        "thesis_inerter_gain_s": 0.7,
        "telling_corner_m": None if window is None else list(window),
        "wall_time_s": time.perf_counter() - t0,
    }

    def fill(h5):
        h5.attrs["summary"] = json.dumps(report)
        for n, p in plot_data.items():
            g = h5.create_group(f"layouts/{n}")
            write_tree(
                g,
                {
                    "candidates_X": p["X"],
                    "candidates_F": p["cand_F"],
                    "lap_times": p["lap_times"],
                    "variables": np.array(par["layouts"][n]["variables"]),
                    "chosen": -1 if p["best"] is None else int(p["best"]),
                },
            )
            if p["trace"] is not None:
                write_tree(g.create_group("best_trace"), {"s": p["trace"][0], "v": p["trace"][1]})

    write_artefact(
        out,
        "inerter-decision/1",
        fill,
        config_text=text,
        config_path=config,
        inputs=[pareto] + ([cfg["lts_config"]] if cfg["lts_config"] else []),
        seeds={"seed": cfg["seed"]},
        force=force,
    )
    ckpt.discard()
    if plots is not None:
        from inerter.objectives.plots import decision_plots

        report["plots"] = decision_plots(plot_data, plots)
    return report


def _run_laps(runner, ckpt, cfg: dict, mode: str, prepared: dict, sim) -> None:
    """Every layout's candidates' laps (``prepared[name]["outs"]``, and ``"passes"`` for a chain)."""
    if mode == "chain":
        total = sum(chain_laps(len(p["payloads"])) for p in prepared.values())
        with progress(f"{len(prepared)} chains of laps ({cfg['method']}, forward and back)",
                      total=total) as task:
            chains = run_chains(runner, ckpt, {n: p["payloads"] for n, p in prepared.items()},
                                {n: p["X"][p["idx"]] for n, p in prepared.items()}, lts_chain_lap,
                                on_step=task.advance)
        for name, rows in chains.items():
            prepared[name]["outs"] = [r["outcome"] for r in rows]
            prepared[name]["passes"] = [r["passes"] for r in rows]
    else:
        for name, prep in prepared.items():
            payloads = prep["payloads"]
            warm = _shared_warm(cfg, payloads, name) if mode == "base" else None
            if warm is not None:
                payloads = [{**pl, "warm": warm} for pl in payloads]
            prep["warm"] = warm
            key = f"{name}/laps"
            done = {i: o for i, o in ckpt.outcomes(key).items() if i < len(payloads)}
            with progress(f"{name}: {len(payloads)} laps ({cfg['method']})", total=len(payloads)) as task:
                task.advance(len(done))

                def hook(o, key=key, task=task):
                    ckpt.record(key, o)
                    task.advance()

                prep["outs"] = runner.map(sim, payloads, skip=done, on_result=hook)


def _layout_report(prep: dict, par: dict, mode: str) -> tuple[dict, dict]:
    """A layout's report entry (candidates, the chosen one) and its plot data."""
    d, X, V, F, idx, outs = prep["d"], prep["X"], prep["V"], prep["F"], prep["idx"], prep["outs"]
    laps, traces, errors, conv = [], [], [], []
    for o in outs:
        if o.ok:
            lt, s, v = unpack_trace(o.value)
            laps.append(lt)
            traces.append((s, v))
            conv.append(trace_converged(o.value))
        else:
            laps.append(float("nan"))
            traces.append(None)
            errors.append(o.error)
            conv.append(None)
    if errors and len(errors) == len(outs) and all(e.startswith("InputError: ") for e in errors):
        raise InputError(errors[0][len("InputError: ") :].split(" at /")[0])  # a bad lts config
    laps = np.array(laps)
    best = int(np.nanargmin(laps)) if np.isfinite(laps).any() else None
    cands = [
        {
            "point": k + 1,
            "pareto_index": int(i),
            "variables": dict(zip(d["variables"], map(float, X[i]), strict=False)),
            "objectives": dict(zip(par["value_names"], map(float, V[i]), strict=False)),
            "lap_time_s": None if not np.isfinite(laps[k]) else float(laps[k]),
            # an unconverged lap is the best its solver found (MLOA: its sweep budget)
            "converged": conv[k],
        }
        for k, i in enumerate(idx)
    ]
    if "passes" in prep:     # the chain: each pass's lap (forward first), the faster kept
        for c, p in zip(cands, prep["passes"], strict=True):
            c["passes_s"] = p
    layout = {
        "inerter": d["inerter"],
        "candidates": cands,
        "chosen": None if best is None else cands[best],
        "failed_laps": len(errors),
        "unconverged_laps": sum(c is False for c in conv),
        # how the laps started: "chain" (along the front, forward and back), "base" (all
        # from the first candidate's lap) or "none" (each afresh)
        "warm_start": mode if mode != "base" or prep.get("warm") is not None else "none",
        "errors": errors[:3],
        # max - min over the candidates; ~0 means the lap model does not see the setup
        "lap_time_spread_s": float(np.ptp(laps[np.isfinite(laps)]))
        if np.isfinite(laps).any()
        else None,
    }
    # the chain's two lanes per candidate measure how far a lap moves with its solver's start
    noise = lane_noise(prep.get("passes", []))
    layout.update(noise)
    layout.update(ranking_margin(laps, noise["path_noise_s"]))
    plot = {
        "front_F": F,
        "cand_F": F[idx],
        "lap_times": laps,
        "best": best,
        "trace": None if best is None else traces[best],
        "names": par["targets"],
        "X": X[idx],
        "passes": prep.get("passes"),
    }
    return layout, plot


def _shared_warm(cfg: dict, payloads: list, name: str) -> dict | None:
    """The base lap's warm start for a layout's candidates (``warm_start: base``), or None."""
    if not payloads:
        return None
    with progress(f"{name}: base lap ({cfg['method']}) for the warm starts", total=1) as task:
        try:
            warm = base_warm(payloads[0])
        except AnalysisError as exc:
            log(f"{name}: no base lap ({exc}); each candidate's lap starts afresh")
            warm = None
        task.advance()
    return warm


def _table(layouts: dict) -> dict:
    """Table 7-11: solution point -> lap time per layout [s] (None: failed)."""
    n = max((len(lay["candidates"]) for lay in layouts.values()), default=0)
    rows = []
    for i in range(n):
        row = {"point": i + 1}
        for name, lay in layouts.items():
            c = lay["candidates"]
            row[name] = c[i]["lap_time_s"] if i < len(c) else None
        rows.append(row)
    return {"columns": ["point", *layouts], "rows": rows}


def _single(batch_car):
    """A batch-of-one car as a single car (arrays of shape (1,) -> floats)."""
    import dataclasses

    from inerter.parameters.car import NetworkSpec

    corners = {}
    for k, c in batch_car.corners.items():
        vals = {
            n: (float(np.ravel(v)[0]) if isinstance(v, np.ndarray) else v)
            for n, v in c.network.values.items()
        }
        corners[k] = dataclasses.replace(c, network=NetworkSpec(c.network.expression, vals))
    return dataclasses.replace(batch_car, corners=corners)
