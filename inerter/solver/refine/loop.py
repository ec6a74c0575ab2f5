"""The refine loop: declared fit -> diagnose -> candidates -> held-out scoring -> accept or stop.

Scoring: K-fold cross-validation over runs ordered by setup, mode and amplitude (fold =
position mod K, so each fold holds other amplitudes and other setups).  A fold refits the
model on the other runs; setups absent from the training runs get their inertances fitted
on the held-out run alone (nuisance parameters: nothing else is refitted there).  A
candidate's score is its held-out error times (1 + penalty x its parameter count); the
best is accepted only if the score is below ``(1 - min_gain)`` times the current held-out
error.  Screening: every applicable candidate is first fitted on all runs; the best
``n_scored`` by in-sample error go on to cross-validation.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from inerter.errors import AnalysisError
from inerter.progress import log, progress
from inerter.solver.refine.data import SCORED
from inerter.solver.refine.diagnose import diagnose
from inerter.solver.refine.effects import EFFECTS
from inerter.solver.refine.fit import errors, fit, mean_error
from inerter.solver.refine.kernel import predict
from inerter.solver.refine.model import RefineModel, key_name


@dataclass
class RefineSettings:
    """Loop settings (configs/refine/*.yaml, section ``refine``)."""

    candidates: tuple = tuple(EFFECTS)
    folds: int = 3
    min_gain: float = 0.08  # held-out error must fall by 8 % (relative) after the penalty
    penalty: float = 0.01  # per added parameter, relative
    max_effects: int = 4
    n_scored: int = 3
    max_nfev: int = 20  # least-squares evaluations per held-out fold
    screen_nfev: int = 12  # ... per screening fit
    stride: int = 2  # keep every 2nd point of the estimate's FRF grid


@dataclass
class RefineOutcome:
    model: RefineModel
    base: RefineModel
    history: list = field(default_factory=list)
    report: dict = field(default_factory=dict)
    final_fit: object = None


def _order(runs):
    return sorted(
        range(len(runs)), key=lambda j: (runs[j].setup, runs[j].mode, runs[j].amplitude, runs[j].run_id)
    )


def _keys(model: RefineModel, extra: list, setups=None) -> list:
    keys = model.base_keys(setups)
    return keys + [k for k in extra if k not in keys]


def cross_validate(model: RefineModel, runs: list, extra: list, bounds: dict, s: RefineSettings) -> tuple:
    """Held-out error [%] (mean over runs) and per-run held-out errors."""
    order = _order(runs)
    K = min(s.folds, len(runs))
    if K < 2:
        e = errors(model, runs)
        return mean_error(e), e
    out = {}
    for k in range(K):
        test = [runs[j] for i, j in enumerate(order) if i % K == k]
        train = [runs[j] for i, j in enumerate(order) if i % K != k]
        tr_setups = {r.setup for r in train}
        f = fit(model, train, _keys(model, extra, tr_setups), bounds=bounds, max_nfev=s.max_nfev)
        m = f.model
        nuis = [
            ("inert", st, ax, n)
            for st in {r.setup for r in test} - tr_setups
            if st in m.inertance
            for ax in m.inertance[st]
            for n in m.inertance[st][ax]
        ]
        if nuis:
            m = fit(m, test, nuis, max_nfev=s.max_nfev).model
        out.update(errors(m, test))
    return mean_error(out), out


def channel_table(model: RefineModel, runs: list) -> dict:
    """Table 5-21 layout of in-sample errors: row label -> run id -> axle-mean error [%]."""
    from inerter.solver.refine.data import pointwise

    labels = {"body_acc": "Body Acc", "pad_load": "CPL", "hub_acc": "Hub Acc", "strut_disp": "Strut Disp"}
    out = {}
    preds = predict(model, runs)
    pws = [pointwise(r, p) for r, p in zip(runs, preds, strict=True)]
    for q, lab in labels.items():
        for ax, idx in (("front", [0, 1]), ("rear", [2, 3])):
            row = {r.run_id: float(pw[q][idx].mean()) for r, pw in zip(runs, pws, strict=True)}
            out[f"{ax.capitalize()} {lab}"] = row
    return out


def run_loop(
    model0: RefineModel, runs: list, s: RefineSettings, context: dict | None = None
) -> RefineOutcome:
    """Fit the declared model, then add effects while the held-out error falls clearly.

    ``context`` carries data effects may use for start values (``tyre_start``: the
    estimate's exponential tyre fit per axle).
    """
    unknown = [c for c in s.candidates if c not in EFFECTS]
    if unknown:
        raise AnalysisError(f"unknown effect {unknown[0]!r}")
    with progress("refine: declared model", total=1) as task:
        base = fit(model0, runs, model0.base_keys(), max_nfev=2 * s.max_nfev)
        task.advance()
    current, extra, bounds = base.model, [], {}
    cv_cur, cv_runs = cross_validate(current, runs, extra, bounds, s)
    cv_base, cv_base_runs = cv_cur, cv_runs
    ins_cur = mean_error(errors(current, runs))
    history, considered = [], []
    diag0 = diagnose(current, runs, predict(current, runs))
    for rnd in range(s.max_effects):
        diag = diagnose(current, runs, predict(current, runs))
        diag["context"] = context or {}
        cands = []
        names = [n for n in s.candidates if n not in current.effects]
        with progress(f"refine: round {rnd + 1} screening", total=len(names)) as task:
            for name in names:
                eff = EFFECTS[name]()
                why = eff.applicable(current, runs)
                if why:
                    considered.append({"round": rnd + 1, "effect": name, "skipped": why})
                    task.advance()
                    continue
                m_c, keys_c, b_c = eff.add(current, runs, diag)
                bb = {**bounds, **b_c}
                ex = extra + [k for k in keys_c if k[0] == "extra"]
                f = fit(m_c, runs, _keys(m_c, ex), bounds=bb, max_nfev=s.screen_nfev)
                cands.append(
                    {
                        "effect": name,
                        "eff": eff,
                        "fit": f,
                        "keys": keys_c,
                        "extra": ex,
                        "bounds": bb,
                        "in_sample": mean_error(f.errors),
                    }
                )
                task.advance()
        cands.sort(key=lambda c: c["in_sample"])
        scored = [c for c in cands[: s.n_scored] if c["in_sample"] < ins_cur * (1 - 0.5 * s.min_gain)]
        for c in cands:
            considered.append(
                {
                    "round": rnd + 1,
                    "effect": c["effect"],
                    "in_sample_error": c["in_sample"],
                    "n_params": len(c["keys"]),
                    "held_out_error": None,
                }
            )
        with progress(f"refine: round {rnd + 1} held-out scoring", total=len(scored)) as task:
            for c in scored:
                c["held_out"], c["held_out_runs"] = cross_validate(
                    c["fit"].model, runs, c["extra"], c["bounds"], s
                )
                c["score"] = c["held_out"] * (1 + s.penalty * len(c["keys"]))
                for row in considered:
                    if row.get("round") == rnd + 1 and row["effect"] == c["effect"] and "skipped" not in row:
                        row["held_out_error"], row["score"] = c["held_out"], c["score"]
                task.advance()
        best = min(scored, key=lambda c: c["score"]) if scored else None
        if best is None or best["score"] >= cv_cur * (1 - s.min_gain):
            log(f"refine: round {rnd + 1}: no candidate lowers the held-out error clearly; stop")
            break
        eff = best["eff"]
        history.append(
            {
                "effect": best["effect"],
                "round": rnd + 1,
                "meaning": eff.meaning,
                "signature": eff.signature,
                "evidence": eff.evidence(diag),
                "held_out_before": cv_cur,
                "held_out_after": best["held_out"],
                "in_sample_before": ins_cur,
                "in_sample_after": best["in_sample"],
                "keys": best["keys"],
            }
        )
        log(f"refine: added {best['effect']}: held-out error {cv_cur:.3g} % -> {best['held_out']:.3g} %")
        current, extra, bounds = best["fit"].model, best["extra"], best["bounds"]
        cv_cur, cv_runs, ins_cur = best["held_out"], best["held_out_runs"], best["in_sample"]
    final = fit(current, runs, _keys(current, extra), bounds=bounds, max_nfev=2 * s.max_nfev)
    current = final.model
    diag = diagnose(current, runs, predict(current, runs))
    diag.pop("context", None)
    for h in history:
        h["parameters"] = {
            key_name(k): {"value": final.values.get(k, current.get(k)), "stderr": final.stderr.get(k)}
            for k in h.pop("keys")
        }
    out = RefineOutcome(model=current, base=base.model, history=history, final_fit=final)
    out.report = {
        "effects_added": [h["effect"] for h in history],
        "effects": history,
        "error_before": cv_base,
        "error_after": cv_cur,
        "in_sample_before": mean_error(errors(base.model, runs)),
        "in_sample_after": mean_error(final.errors),
        "held_out_before_runs": cv_base_runs,
        "held_out_after_runs": cv_runs,
        "table_before": channel_table(base.model, runs),
        "table_after": channel_table(current, runs),
        "candidates": considered,
        "diagnosis": diag,
        "diagnosis_before": diag0,
        "unexplained": [dict(c, where=f"{c['channel']} in the {c['band']} band") for c in diag["structured"]],
        "metric": "mean of eq. 5.11 (body, hub acceleration) and eq. 5.12 (pad load) errors over "
        "runs, corners and frequencies [%]",
        "scored_channels": list(SCORED),
        "settings": {
            "folds": s.folds,
            "min_gain": s.min_gain,
            "penalty": s.penalty,
            "candidates": list(s.candidates),
        },
    }
    if not np.isfinite(cv_cur):
        raise AnalysisError("refine: held-out error is not finite")
    return out
