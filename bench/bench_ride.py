"""Ride-model speed against the targets and against thesis Table 5-3.

Targets (issue 2): a batch of 100 half-car designs with the nonlinear tyre, 60 s at 1 kHz,
in < 6.6 s; one full-car 60 s run at 1 kHz in < 0.25 s; FRFs of 1000 half-car designs at
500 frequencies in < 1 s.  Table 5-3 (Simulink, 60 s at 200 Hz): half car 0.66 s, full
car 2.44 s per run.  Input: the constant-peak-velocity exponential swept sine of section
4.5.3 (eq. 4.12, 0.5 -> 40 Hz in 60 s, 20 mm at f0), heave.  Each case is timed 3 times;
the best and the median wall times are printed (the machine is shared).

Run: ``OPENBLAS_NUM_THREADS=1 .venv/bin/python bench/bench_ride.py``
"""

from __future__ import annotations

import os
import time
from pathlib import Path

import numpy as np

os.environ.setdefault("INERTER_NO_PROGRESS", "1")

from inerter.model.ride import frequency_response, full_car, half_car, simulate  # noqa: E402
from inerter.parameters import CarParameters  # noqa: E402

CAR = Path(__file__).resolve().parents[1] / "configs" / "cars" / "thesis_test_car.yaml"


def swept_sine(fs: float = 1000.0, T: float = 60.0, f0: float = 0.5, f1: float = 40.0, amp0: float = 0.02):
    """CPV exponential sweep (eq. 4.12): f = f0 k^t, displacement amplitude amp0 f0 / f."""
    t = np.arange(int(round(T * fs))) / fs
    k = (f1 / f0) ** (1 / T)
    phase = 2 * np.pi * f0 * (k**t - 1) / np.log(k)
    return t, amp0 * f0 / (f0 * k**t) * np.sin(phase) * np.clip(t / 0.5, 0, 1)


def timed(fn, repeat: int = 3):
    """Best and median wall time, and the CPU time of the best run (the machine is shared)."""
    times, out = [], None
    for _ in range(repeat):
        t0, c0 = time.perf_counter(), time.process_time()
        out = fn()
        times.append((time.perf_counter() - t0, time.process_time() - c0))
    best = min(times)
    return best[0], float(np.median([t[0] for t in times])), best[1], out


def report(
    name: str,
    best: float,
    median: float,
    cpu: float,
    target: float,
    thesis: float | None = None,
    per: int = 1,
):
    line = (
        f"{name}: best {best:.3f} s (cpu {cpu:.3f} s), median {median:.3f} s; target {target:g} s -> "
        f"ratio {best / target:.2f} (cpu {cpu / target:.2f})"
    )
    if thesis is not None:
        run = best / per
        line += f"; per run {run:.4f} s vs Table 5-3 {thesis:g} s (200 Hz) -> ratio {run / thesis:.3f}"
    print(line, flush=True)


def main() -> None:
    car = CarParameters.load(CAR)
    t, r = swept_sine()
    rng = np.random.default_rng(1)
    designs = car.with_network_values(c_s=rng.uniform(700, 3500, 100), b_s=rng.uniform(0, 60, 100))

    half = half_car(designs)
    road = np.stack([r, r], axis=1)
    best, med, cpu, res = timed(lambda: simulate(half, t, road, outputs=["cpl", "ride_height"]))
    report("half car, 100 designs, nonlinear tyre, 60 s @ 1 kHz", best, med, cpu, 6.6, 0.66, per=100)
    print(f"  lift-off fraction max {res.lift_off.max():.3f}; segments {res.segments}", flush=True)

    best, med, cpu, res = timed(lambda: simulate(half, t, road, outputs=["cpl", "ride_height"], store=False))
    report("  same, statistics only (store=False)", best, med, cpu, 6.6, 0.66, per=100)

    one_half = half_car(car)
    best, med, cpu, res = timed(lambda: simulate(one_half, t, road))
    report(
        "half car, 1 design, all outputs, 60 s @ 1 kHz (no target; vs full-car 0.25 s)",
        best,
        med,
        cpu,
        0.25,
        0.66,
    )
    print(f"  parareal segments {res.segments}, fine passes {res.passes}", flush=True)

    full = full_car(car)
    road4 = np.stack([r] * 4, axis=1)
    best, med, cpu, res = timed(lambda: simulate(full, t, road4))
    report("full car, 1 run, nonlinear tyre, all outputs, 60 s @ 1 kHz", best, med, cpu, 0.25, 2.44)
    print(f"  parareal segments {res.segments}, fine passes {res.passes}", flush=True)
    best, med, cpu, _ = timed(lambda: simulate(full, t, road4, segments=1), repeat=1)
    print(f"  (step by step: {best:.3f} s, cpu {cpu:.3f} s)", flush=True)

    freqs = np.geomspace(0.5, 40, 500)
    designs1000 = car.with_network_values(c_s=rng.uniform(700, 3500, 1000), b_s=rng.uniform(0, 60, 1000))
    model = half_car(designs1000)
    best, med, cpu, frf = timed(
        lambda: frequency_response(model, freqs, outputs=["cpl", "ride_height"], inputs="heave")
    )
    report("FRF, 1000 half-car designs x 500 frequencies (cpl, ride height)", best, med, cpu, 1.0)
    best, med, cpu, frf = timed(lambda: frequency_response(model, freqs, inputs=["heave", "pitch"]))
    report("FRF, 1000 half-car designs x 500 frequencies (all outputs, heave + pitch)", best, med, cpu, 1.0)


if __name__ == "__main__":
    main()
