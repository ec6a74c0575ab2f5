"""Bench: decide's MLOA laps as the decide stage runs them (``lts.warm_start: chain``).

    OPENBLAS_NUM_THREADS=1 .venv/bin/python bench/bench_decide.py [N] [--workers W]

N candidates of one layout (default 3): the thesis test car's suspension with its dampers scaled
over x 0.7 .. x 1.4 (the two ends and evenly between), each driven round the Bahrain-like lap
(generic formula car, ISO 8608 class B road, seed 1, ``split_sweeps: 0`` as configs/decide/thesis.yaml
advises when the laps fill the cores) by ``decide_chain.run_chains`` with the decide stage's own
lap task, on a pool of W worker processes (default 2): the chain's two lanes side by side.
Printed: the wall time, the laps, each candidate's two laps, and the wall time scaled to the
issue's goal (decide's 20 laps in 5 minutes) at this bench's seconds per lap.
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

from inerter.objectives.decide import lts_chain_lap, unpack_trace  # noqa: E402
from inerter.objectives.decide_chain import chain_laps, lane_noise, ranking_margin, run_chains  # noqa: E402
from inerter.parameters.car import CarParameters  # noqa: E402
from inerter.solver.optimiser.checkpoint import Checkpoint  # noqa: E402
from inerter.solver.optimiser.runner import EvaluationRunner  # noqa: E402

LTS = """car: {root}/configs/cars/generic_formula.yaml
track: {root}/tracks/bahrain.yaml
line: min_curvature
method: mloa
step: 5 m
seed: 1
mloa:
  solver: windows
  split_sweeps: 0
road:
  iso_class: B
"""


def main(n: int, workers: int) -> None:
    ride = CarParameters.load(ROOT / "configs" / "cars" / "thesis_test_car.yaml")
    factors = np.linspace(0.7, 1.4, n) if n > 1 else np.array([1.0])
    with tempfile.TemporaryDirectory() as tmp:
        lts = Path(tmp) / "lts.yaml"
        lts.write_text(LTS.format(root=ROOT))
        payloads = []
        for f in factors:
            car = ride.with_network_values("front", c_s=f * float(ride.corners["FL"].network.values["c_s"]))
            car = car.with_network_values("rear", c_s=f * float(ride.corners["RL"].network.values["c_s"]))
            payloads.append({"car": car.to_tree(), "lts_config": str(lts), "method": "mloa"})
        t0 = time.perf_counter()
        with EvaluationRunner("processes" if workers > 1 else "serial", workers=workers) as runner:
            out = run_chains(runner, Checkpoint(Path(tmp) / "c.partial", "bench"), {"a": payloads},
                             {"a": factors[:, None]}, lts_chain_lap)["a"]
        wall = time.perf_counter() - t0
    laps = chain_laps(n)
    bests = [unpack_trace(r["outcome"].value)[0] if r["outcome"].ok else float("nan") for r in out]
    for f, best, row in zip(factors, bests, out, strict=True):
        passes = ", ".join("failed" if p is None else f"{p:.3f}" for p in row["passes"])
        print(f"decide chain: damping x {f:.3f}: lap {best:.3f} s (lanes: {passes})")
    noise = lane_noise([r["passes"] for r in out])
    rank = ranking_margin(bests, noise["path_noise_s"])
    if noise["path_noise_s"] is not None and rank["chosen_margin_s"] is not None:
        print(f"decide chain: path noise (largest lane gap) {1e3 * noise['path_noise_s']:.1f} ms, median "
              f"{1e3 * noise['path_noise_median_s']:.1f} ms; the fastest leads by "
              f"{1e3 * rank['chosen_margin_s']:.1f} ms: ranking resolved {rank['ranking_resolved']}")
    per_lap = wall / laps
    goal = 20 * per_lap
    print(f"{'decide chain: wall time':<46s} {wall:9.3f} s   {laps} laps of {n} candidates on "
          f"{workers} worker(s), {per_lap:.1f} s per lap")
    print(f"{'decide chain: 20 laps at this rate':<46s} {goal:9.3f} s   target  300.000 s   "
          f"ratio {goal / 300.0:6.3f}  (the issue's goal: decide's 20 laps in 5 minutes)")


if __name__ == "__main__":
    args = sys.argv[1:]
    w = 2
    if "--workers" in args:
        i = args.index("--workers")
        w = int(args[i + 1])
        del args[i:i + 2]
    main(int(args[0]) if args else 3, w)
