"""Benchmarks of the lap-time stage: measured numbers and their ratio to the targets.

QSS (``bench_qss``): a 5 km lap at 5 m steps must solve in < 1 s (envelope + passes); the F1 car
of the TUM laptime-simulation on the racetrack-database Sakhir raceline must land within 2 % of
that simulator's 89.20 s (88.39 s with boost); every other raceline is run for plausibility
(no reference times: average speeds are printed).  Reads ../shared (skipped when absent).
The MLOA part is added by the MLOA stage as ``bench_mloa``.
"""

from __future__ import annotations

import math
import os
import time
from pathlib import Path
from types import SimpleNamespace

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np  # noqa: E402

from inerter.model.vehicle.car import load_car  # noqa: E402
from inerter.model.vehicle.envelope import compute_ggv  # noqa: E402
from inerter.solver.ocp.qss import QSSOptions, solve_qss  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
LINES = ROOT / ".." / "shared" / "tracks" / "racetrack-database" / "racelines"
TUM = QSSOptions(lateral_check="static", curvature_filter=10.0)


def timed(fn, repeat=3):
    best, out = float("inf"), None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t0)
    return best, out


def report(name, value, target, unit="s", extra=""):
    print(
        f"{name:<46s} {value:9.3f} {unit:<3s} target {target:8.3f} {unit:<3s} "
        f"ratio {value / target:6.3f}  {extra}"
    )


def _synthetic_5km(ds=5.0):
    n = int(5000 / ds)
    s = np.arange(n) * ds
    kappa = 0.02 * np.sin(7 * np.pi * s / 5000.0) ** 6 - 0.01 * np.sin(3 * np.pi * s / 5000.0) ** 8
    return SimpleNamespace(s=s, kappa=kappa, closed=True, length=5000.0)


def bench_qss() -> None:
    car = load_car(ROOT / "configs" / "cars" / "f1_shanghai.yaml")[0]
    t, _ = timed(lambda: compute_ggv(car))
    report("qss: g-g-V envelope (240 speeds x 33)", t, 0.3)
    t, res = timed(lambda: solve_qss(car, _synthetic_5km()))
    report("qss: synthetic 5 km lap, 5 m steps", t, 1.0, extra=f"lap {res['lap_time_s']:.2f} s")
    if not LINES.is_dir():
        print("qss: ../shared absent, reference comparisons skipped")
        return
    from inerter.track.io import load_raceline

    sak = load_raceline(LINES / "Sakhir.csv", smoothing_length=0.0, ds=5.0)
    t, res = timed(lambda: solve_qss(car, sak, TUM))
    report("qss: F1 Sakhir solve time", t, 1.0)
    report(
        "qss: F1 Sakhir lap (TUM simulator 89.20 s)",
        res["lap_time_s"],
        89.20,
        "s",
        f"diff {100 * (res['lap_time_s'] / 89.20 - 1):+.2f} %",
    )
    boost = solve_qss(car, sak, QSSOptions(**{**TUM.__dict__, "boost": True}))
    report(
        "qss: F1 Sakhir lap with boost (TUM 88.39 s)",
        boost["lap_time_s"],
        88.39,
        "s",
        f"diff {100 * (boost['lap_time_s'] / 88.39 - 1):+.2f} %, "
        f"boost {boost['boost_energy_J'] / 1e6:.2f} MJ",
    )
    strict = solve_qss(car, sak, QSSOptions(curvature_filter=10.0))
    print(f"qss: F1 Sakhir, front axle checked under load transfer: {strict['lap_time_s']:.2f} s")
    print(f"{'circuit':<14s} {'length m':>9s} {'lap s':>8s} {'avg km/h':>9s} {'vmax km/h':>10s}")
    for p in sorted(LINES.glob("*.csv")):
        line = load_raceline(p, smoothing_length=0.0, ds=5.0)
        r = solve_qss(car, line, TUM)
        print(
            f"{p.stem:<14s} {line.length:9.1f} {r['lap_time_s']:8.2f} "
            f"{line.length / r['lap_time_s'] * 3.6:9.1f} {r['v'].max() * 3.6:10.1f}"
        )
    gen = load_car(ROOT / "configs" / "cars" / "generic_formula.yaml")[0]
    sak20 = load_raceline(LINES / "Sakhir.csv", ds=5.0)
    t, r = timed(lambda: solve_qss(gen, sak20))
    report("qss: generic formula car, Sakhir (map aero)", t, 1.0, extra=f"lap {r['lap_time_s']:.2f} s")
    assert math.isfinite(r["lap_time_s"])


def main() -> None:
    bench_qss()


if __name__ == "__main__":
    main()
