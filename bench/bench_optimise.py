"""Bench: surrogate-based optimisation vs the same optimisation on the true model (Table 7-5),
and the wall time of the whole optimise stage with the thesis settings.

    OPENBLAS_NUM_THREADS=1 .venv/bin/python bench/bench_optimise.py [--quick]

Case of Table 7-5: NSGA-II with 50 individuals for 25 generations, then SQP refinement, on the
inerter layout of the thesis test car (4 variables, Table 7-6/7-7 boxes).  "Surrogate" includes
the DoE (80/80/120 true-model runs), the Kriging fits, the optimisation on the surrogates and
the true-model re-evaluation of the final set; "true model" runs NSGA-II + SQP on the exact
half-car objectives directly (vectorised over the population).  Both fronts are compared by
the hypervolume of their true-model objectives (common normalisation).
"""

from __future__ import annotations

import os
import sys
import tempfile
import time
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("INERTER_NO_PROGRESS", "1")

import numpy as np  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from inerter.artefact import write_artefact, write_tree  # noqa: E402
from inerter.objectives.model import objective_values  # noqa: E402
from inerter.objectives.optimise import run_optimise  # noqa: E402
from inerter.objectives.study import ObjectiveSettings  # noqa: E402
from inerter.parameters.car import CarParameters  # noqa: E402
from inerter.solver.optimiser.nsga import NsgaSettings, non_dominated, run_nsga  # noqa: E402
from inerter.solver.optimiser.pipeline import StudySettings, optimise_layout  # noqa: E402
from inerter.solver.optimiser.runner import EvaluationRunner  # noqa: E402
from inerter.solver.optimiser.sqp import refine_front  # noqa: E402

THESIS_RATIO = 5988.0 / 375.0  # Table 7-5: original 5988 s vs Kriging 375 s


def _fun(car, s, variables):
    return lambda X: objective_values(car, s, variables, X)[:, :3]


def _hv(F, ref_lo, ref_hi):
    from pymoo.indicators.hv import HV

    Z = (F - ref_lo) / (ref_hi - ref_lo)
    return float(HV(ref_point=np.full(F.shape[1], 1.1))(Z))


def main(quick: bool) -> None:
    car = CarParameters.load(ROOT / "configs" / "cars" / "thesis_test_car.yaml")
    s = ObjectiveSettings(points=300)
    variables = [("front", "c_s"), ("rear", "c_s"), ("front", "b_s"), ("rear", "b_s")]
    lo, hi = np.array([850.0, 850, 1, 1]), np.array([3500.0, 3500, 40, 40])
    dlo, dhi = np.array([750.0, 750, 0, 0]), np.array([4000.0, 4000, 45, 45])
    nsga = NsgaSettings(pop_size=50, generations=10 if quick else 25, seed=1)
    fun = _fun(car, s, variables)

    from inerter.objectives.model import evaluate_payload, make_payload

    tree = car.to_tree()
    study = StudySettings(doe_points=[80, 80, 120], validation_points=50, nsga=nsga, sqp_maxiter=50, seed=1)
    t0 = time.perf_counter()
    with EvaluationRunner("serial") as r:
        res = optimise_layout(
            "bench",
            evaluate_payload,
            lambda x: make_payload(tree, "bench", s, variables, x),
            n_values=6,
            targets=[0, 1, 2],
            design=(lo, hi),
            doe=(dlo, dhi),
            settings=study,
            runner=r,
        )
    t_sur = time.perf_counter() - t0

    t0 = time.perf_counter()
    st = run_nsga(fun, lo, hi, nsga)
    nd = non_dominated(st.F)
    Xr, Fr, _ = refine_front(fun, st.X[nd], st.F[nd], lo, hi, maxiter=50)
    keep = non_dominated(Fr)
    F_true_opt = Fr[keep]
    t_true = time.perf_counter() - t0

    F_sur_opt = res["pareto_F_true"][res["pareto_ok"]]
    allF = np.vstack([F_sur_opt, F_true_opt])
    a, b = allF.min(0), allF.max(0)
    hv_s, hv_t = _hv(F_sur_opt, a, b), _hv(F_true_opt, a, b)
    print(
        "== surrogate vs true-model optimisation (inerter layout, NSGA-II 50 x "
        f"{nsga.generations} + SQP; Table 7-5 case)"
    )
    print(
        f"surrogate pipeline (DoE + fits + NSGA/SQP + re-evaluation): {t_sur:8.2f} s "
        f"({len(F_sur_opt)} Pareto points)"
    )
    print(
        f"true-model NSGA-II + SQP:                                  {t_true:8.2f} s "
        f"({len(F_true_opt)} Pareto points)"
    )
    print(
        f"speed-up true/surrogate: {t_true / t_sur:6.2f}x   (thesis Table 7-5: {THESIS_RATIO:.1f}x; "
        f"ratio to target {t_true / t_sur / THESIS_RATIO:.2f})"
    )
    print(
        f"hypervolume of the true-model objectives (common normalisation): surrogate {hv_s:.4f}, "
        f"true-model {hv_t:.4f} (ratio {hv_s / hv_t:.3f})"
    )
    acc = res["accuracy"]
    print(
        "Kriging validation (50 random DoE points), mean/max relative error [%]: "
        + ", ".join(f"J{k + 1} {100 * e['mean']:.2f}/{100 * e['max']:.2f}" for k, e in enumerate(acc))
        + "   (thesis Table 7-3: J1 0.33/0.96, J2 0.31/1.05, J3 1.77/5.76)"
    )

    cfg = ROOT / "configs" / "optimise" / ("demo.yaml" if quick else "thesis.yaml")
    with tempfile.TemporaryDirectory() as d:
        params = Path(d) / "params.h5"
        write_artefact(
            params, "inerter-params/1", lambda h5: write_tree(h5.create_group("car"), car.to_tree())
        )
        t0 = time.perf_counter()
        rep = run_optimise(cfg, params, Path(d) / "pareto.h5")
        t_stage = time.perf_counter() - t0
    target = 180.0  # "a few minutes at most" for the stage's share of make demo
    print(
        f"== whole optimise stage, {cfg.name} (both layouts, serial): {t_stage:.1f} s "
        f"(target < {target:.0f} s for the demo share; ratio {t_stage / target:.2f})"
    )
    for lay, dd in rep["layouts"].items():
        print(
            f"  {lay}: "
            + ", ".join(
                f"{k} {v['mean_pct']:.2f}/{v['max_pct']:.2f} %" for k, v in dd["surrogate_accuracy"].items()
            )
        )


if __name__ == "__main__":
    main("--quick" in sys.argv)
