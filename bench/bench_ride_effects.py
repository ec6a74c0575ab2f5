"""Cost of the sprung submass and the digressive dampers in the ride models.

Same inputs as bench_ride.py (CPV sweep 0.5 -> 40 Hz in 60 s at 1 kHz, 20 mm at f0, heave)
on the thesis car without effects, with a sprung submass (20 kg, 11 Hz), with digressive
dampers on all four corners (knee 0.05 m/s, c_high = c_s / 2), and with both.  Targets
(bench_ride): one full-car 60 s run at 1 kHz < 0.25 s; a batch of 100 half-car designs
(60 s, 1 kHz, nonlinear tyre) < 6.6 s.

Run: ``OPENBLAS_NUM_THREADS=1 .venv/bin/python bench/bench_ride_effects.py``
"""

from __future__ import annotations

import dataclasses
import os
import sys
from pathlib import Path

import numpy as np

os.environ.setdefault("INERTER_NO_PROGRESS", "1")
sys.path.insert(0, str(Path(__file__).resolve().parent))

from bench_ride import CAR, report, swept_sine, timed  # noqa: E402

from inerter.model.ride import full_car, half_car, simulate  # noqa: E402
from inerter.parameters import CarParameters  # noqa: E402
from inerter.parameters.car import DigressiveDamper, SprungSubmass  # noqa: E402


def variants(car: CarParameters) -> dict:
    sub = SprungSubmass(20.0, 20.0 * (2 * np.pi * 11.0) ** 2, 150.0, x=0.3)
    corners = {
        k: dataclasses.replace(
            c, digressive=DigressiveDamper(c.network.values["c_s"], 0.05, 0.5 * c.network.values["c_s"])
        )
        for k, c in car.corners.items()
    }
    return {
        "plain": car,
        "submass": car.replace(sprung_submass=sub),
        "digressive": car.replace(corners=corners),
        "both": car.replace(corners=corners, sprung_submass=sub),
    }


def main() -> None:
    car = CarParameters.load(CAR)
    t, r = swept_sine()
    for name, c in variants(car).items():
        model = full_car(c)
        best, med, cpu, res = timed(
            lambda m=model: simulate(m, t, np.repeat(r[:, None], 4, 1), outputs=["cpl"])
        )
        report(f"full car 60 s 1 kHz [{name}] (segments {res.segments})", best, med, cpu, 0.25)
    cs = np.linspace(700.0, 3500.0, 100)
    rms_plain = None
    for name, c in variants(car).items():
        batch = c.with_network_values("front", c_s=cs)
        if c.corners["FL"].digressive is not None:  # keep c_low = c_s for every design
            corners = dict(batch.corners)
            for k in ("FL", "FR"):
                corners[k] = dataclasses.replace(corners[k], digressive=DigressiveDamper(cs, 0.05, 0.5 * cs))
            batch = batch.replace(corners=corners)
        model = half_car(batch)
        with np.errstate(over="ignore", invalid="ignore"):
            best, med, cpu, res = timed(
                lambda m=model: simulate(m, t, np.stack([r, r], 1), outputs=["cpl"], store=False), repeat=1
            )
        report(f"half car x100 60 s 1 kHz [{name}]", best, med, cpu, 6.6)
        rms = res.rms["cpl"][:, 0]
        rms_plain = rms if rms_plain is None else rms_plain
        bad = ~(np.isfinite(rms) & (rms < 2.0 * rms_plain))
        worst = cs[bad].min() if bad.any() else None
        print(
            f"  front CPL rms > 2x the plain car's (unbounded growth) in {bad.sum()} of 100 designs"
            + (f" (c_s >= {worst:.0f} N s/m)" if worst is not None else ""),
            flush=True,
        )


if __name__ == "__main__":
    main()
