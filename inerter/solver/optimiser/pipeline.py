"""The surrogate-based optimisation of one layout (fig. 7-8): DoE -> Kriging -> NSGA-II -> SQP -> true model.

:func:`optimise_layout` is problem-agnostic: it takes a module-level function
``evaluate(payload) -> vector`` of the *true* model (all reported quantities,
the optimised targets among them), a payload maker, the design and DoE boxes
and the settings.  True-model evaluations go through an
:class:`~inerter.solver.optimiser.runner.EvaluationRunner` and are recorded in
a :class:`~inerter.solver.optimiser.checkpoint.Checkpoint` as they finish,
together with the fitted surrogates and every NSGA-II state; a resumed run
skips what is recorded and, all steps being deterministic, ends with the same
numbers as an uninterrupted one.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from inerter.errors import AnalysisError
from inerter.progress import log, progress
from inerter.solver.optimiser.checkpoint import Checkpoint
from inerter.solver.optimiser.nsga import NsgaSettings, NsgaState, non_dominated, run_nsga
from inerter.solver.optimiser.runner import EvaluationRunner
from inerter.solver.optimiser.sqp import refine_front
from inerter.solver.optimiser.surrogate import KrigingSurrogate, validation_errors


@dataclass
class StudySettings:
    """Settings of one surrogate-based optimisation (defaults: section 7.5, Tables 7-3, 7-8).

    ``doe_points[j]`` is the LHS size for target j (80, 80, 120 in the thesis).
    """

    doe_points: list[int] = field(default_factory=lambda: [80, 80, 120])
    validation_points: int = 50
    validation_space: str = "doe"  # "doe" (thesis) or "design"
    nsga: NsgaSettings = field(default_factory=NsgaSettings)
    sqp: bool = True
    sqp_maxiter: int = 50
    kriging_starts: int = 5
    chunk: int = 8  # design points per true-model task
    seed: int = 1


def lhs(lower, upper, n: int, seed: int) -> np.ndarray:
    """A maximin Latin hypercube of ``n`` points in the box (smt LHS)."""
    from smt.sampling_methods import LHS

    xl = np.c_[np.asarray(lower, float), np.asarray(upper, float)]
    return np.asarray(LHS(xlimits=xl, criterion="maximin", seed=int(seed))(int(n)), float)


def _true(name, batch, X, evaluate, payload, runner, ckpt, m, label, chunk) -> tuple:
    """Evaluate the true model at X through the runner in chunks of ``chunk`` points.

    Each task evaluates one chunk (``evaluate(payload(X[rows])) -> (k, m)``; a vectorised model
    amortises its overhead, and Dask tasks are not too small).  Chunks are checkpointed as
    ``name/batch/c<chunk>`` as they finish.  A failed chunk marks its points failed; a non-finite
    row marks that point failed.
    """
    key = f"{name}/{batch}/c{chunk}"
    rows = [slice(i, min(i + chunk, len(X))) for i in range(0, len(X), chunk)]
    done = ckpt.outcomes(key) if ckpt is not None else {}
    done = {i: o for i, o in done.items() if i < len(rows)}
    with progress(f"{label}: {batch} ({len(X)} true-model runs)", total=len(X)) as task:
        task.advance(sum(rows[i].stop - rows[i].start for i in done))

        def hook(o):
            if ckpt is not None:
                ckpt.record(key, o)
            task.advance(rows[o.index].stop - rows[o.index].start)

        outs = runner.map(evaluate, [payload(X[r]) for r in rows], skip=done, on_result=hook)
    vals = np.full((len(X), m), np.nan)
    errors = []
    for r, o in zip(rows, outs, strict=True):
        k = r.stop - r.start
        v = np.asarray(o.value, float) if o.ok else None
        if v is not None and v.size == k * m:
            vals[r] = v.reshape(k, m)
        else:
            errors.append(o.error or f"chunk returned {None if v is None else v.shape} values")
    ok = np.all(np.isfinite(vals), axis=1)
    return vals, ok, errors


def optimise_layout(
    name: str,
    evaluate: Callable[[Any], Any],
    payload: Callable[[np.ndarray], Any],
    *,
    n_values: int,
    targets: list[int],
    design: tuple,
    doe: tuple,
    settings: StudySettings,
    runner: EvaluationRunner,
    ckpt: Checkpoint | None = None,
) -> dict:
    """Run the whole optimisation of one layout.

    Parameters
    ----------
    name : str
        Layout name (checkpoint keys).
    evaluate : callable
        Module-level ``evaluate(payload) -> array (k, n_values)``: the true model on a chunk of
        k design points (NaN rows for points that failed).
    payload : callable
        ``payload(X)`` builds the task payload for design points X (k, d) [SI].
    n_values : int
        Number of values per point ``evaluate`` returns.
    targets : list of int
        Indices of the optimised objectives in that vector.
    design, doe : (lower, upper)
        Optimisation box (Table 7-6) and the larger DoE box (Table 7-7).
    settings : StudySettings
    runner : EvaluationRunner
    ckpt : Checkpoint, optional

    Returns
    -------
    dict
        Arrays and summaries (see docs/optimise.md).
    """
    s = settings
    lo, hi = (np.asarray(b, float) for b in design)
    dlo, dhi = (np.asarray(b, float) for b in doe)
    if len(s.doe_points) != len(targets):
        raise AnalysisError(f"{len(s.doe_points)} DoE sizes for {len(targets)} objectives")
    sizes = sorted(set(s.doe_points))
    designs = {n: lhs(dlo, dhi, n, s.seed + n) for n in sizes}
    X_doe = np.vstack([designs[n] for n in sizes])
    V_doe, ok_doe, err_doe = _true(
        name, "doe", X_doe, evaluate, payload, runner, ckpt, n_values, name, s.chunk
    )
    if not ok_doe.any():
        raise AnalysisError(
            f"{name}: every true-model DoE evaluation failed, e.g. {err_doe[0] if err_doe else '?'}"
        )
    if err_doe:
        log(f"{name}: {len(err_doe)} DoE evaluations failed, e.g. {err_doe[0]}")
    offset = {n: sum(sizes[:k]) for k, n in enumerate(sizes)}

    # -- one Kriging model per target ---------------------------------------
    surrogates: list[KrigingSurrogate] = []
    with progress(f"{name}: Kriging fits", total=len(targets)) as task:
        for j, (t, n) in enumerate(zip(targets, s.doe_points, strict=False)):
            key = f"{name}/surrogate/{j}"
            tree = ckpt.load_state(key) if ckpt is not None else None
            if tree is not None:
                sur = KrigingSurrogate.from_tree(tree)
            else:
                rows = slice(offset[n], offset[n] + n)
                okr = ok_doe[rows]
                sur = KrigingSurrogate(dlo, dhi).fit(
                    X_doe[rows][okr], V_doe[rows][okr, t], n_start=s.kriging_starts, seed=s.seed
                )
                if ckpt is not None:
                    ckpt.save_state(key, sur.to_tree())
            surrogates.append(sur)
            task.advance()

    def predict(X):
        return np.column_stack([sur.predict(X) for sur in surrogates])

    # -- validation on random points (Table 7-3) ------------------------------
    rng = np.random.default_rng(s.seed + 7)
    vlo, vhi = (dlo, dhi) if s.validation_space == "doe" else (lo, hi)
    X_val = vlo + rng.random((s.validation_points, lo.size)) * (vhi - vlo)
    V_val, ok_val, _ = _true(
        name, "validation", X_val, evaluate, payload, runner, ckpt, n_values, name, s.chunk
    )
    P_val = predict(X_val)
    accuracy = [validation_errors(P_val[ok_val, j], V_val[ok_val, t]) for j, t in enumerate(targets)]

    # -- NSGA-II on the surrogates, checkpointed per generation ---------------
    skey = f"{name}/nsga"
    tree = ckpt.load_state(skey) if ckpt is not None else None
    state = NsgaState.from_tree(tree) if tree is not None else None
    with progress(f"{name}: NSGA-II on surrogates", total=s.nsga.generations) as task:
        task.advance(0 if state is None else state.generation)
        state = run_nsga(
            predict,
            lo,
            hi,
            s.nsga,
            state=state,
            on_state=(lambda st: ckpt.save_state(skey, st.to_tree())) if ckpt else None,
            on_generation=lambda g: task.advance(),
        )
    nd = non_dominated(state.F)
    X_nsga, F_nsga = state.X[nd], state.F[nd]

    # -- SQP refinement of each non-dominated point ---------------------------
    if s.sqp:
        rkey = f"{name}/sqp"
        tree = ckpt.load_state(rkey) if ckpt is not None else None
        if tree is None:
            with progress(f"{name}: SQP refinement", total=None):
                X_ref, F_ref, improved = refine_front(predict, X_nsga, F_nsga, lo, hi, maxiter=s.sqp_maxiter)
            if ckpt is not None:
                ckpt.save_state(rkey, {"X": X_ref, "F": F_ref, "improved": improved.astype(np.int8)})
        else:
            X_ref, F_ref, improved = tree["X"], tree["F"], tree["improved"].astype(bool)
    else:
        X_ref, F_ref, improved = X_nsga, F_nsga, np.zeros(len(X_nsga), bool)
    keep = non_dominated(F_ref)
    X_par, F_sur = X_ref[keep], F_ref[keep]
    order = np.lexsort(F_sur.T[::-1])
    X_par, F_sur = X_par[order], F_sur[order]

    # -- re-evaluation of the final set on the true model ----------------------
    V_par, ok_par, err_par = _true(
        name, "pareto", X_par, evaluate, payload, runner, ckpt, n_values, name, s.chunk
    )
    F_true = V_par[:, targets]
    pareto_err = [validation_errors(F_sur[ok_par, j], F_true[ok_par, j]) for j in range(len(targets))]
    return {
        "design_lower": lo,
        "design_upper": hi,
        "doe_lower": dlo,
        "doe_upper": dhi,
        "doe_X": X_doe,
        "doe_values": V_doe,
        "doe_ok": ok_doe,
        "surrogates": [sur.to_tree() for sur in surrogates],
        "validation_X": X_val,
        "validation_values": V_val,
        "validation_pred": P_val,
        "validation_ok": ok_val,
        "accuracy": accuracy,
        "nsga_X": state.X,
        "nsga_F": state.F,
        "generations": state.generation,
        "sqp_improved": int(np.sum(improved)),
        "sqp_tried": int(len(improved)),
        "pareto_X": X_par,
        "pareto_F_surrogate": F_sur,
        "pareto_values": V_par,
        "pareto_ok": ok_par,
        "pareto_F_true": F_true,
        "pareto_error": pareto_err,
        "failed": {
            "doe": int((~ok_doe).sum()),
            "validation": int((~ok_val).sum()),
            "pareto": int((~ok_par).sum()),
        },
    }
