"""Benchmark of the network kernels on the thesis type-2 layout (fig. 5-21).

Targets (chosen for the estimation and optimiser loops, which evaluate
thousands of candidate parameter sets over a rig band of ~200 frequencies):

* admittance (tree fast path), 1000 parameter sets x 200 frequencies: 20 ms
* exact rational function, 1000 parameter sets: 20 ms
* state-space realisation, 1000 parameter sets: 50 ms
* single parameter set dynamic stiffness at 200 frequencies (optimiser inner loop): 0.5 ms

Prints the median of repeated runs and its ratio to the target (< 1 is good).
"""

from __future__ import annotations

import os
import time

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np  # noqa: E402

from inerter.model.networks import layout_expression, parse_network, realise  # noqa: E402


def median_time(fn, repeat: int = 7) -> float:
    fn()
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return float(np.median(times))


def main() -> None:
    net = parse_network(layout_expression("type2"))
    rng = np.random.default_rng(0)
    ranges = {"spring": (1e4, 1e6), "damper": (1e2, 1e4), "inerter": (1.0, 50.0)}
    batch = {k: np.exp(rng.uniform(*np.log(ranges[kind]), 1000)) for k, kind in net.kinds.items()}
    single = {k: float(v[0]) for k, v in batch.items()}
    omega = 2 * np.pi * np.linspace(0.5, 40.0, 200)
    cases = [
        ("admittance 1000 sets x 200 freqs", lambda: net.admittance(1j * omega, batch), 20e-3),
        ("rational 1000 sets", lambda: net.rational(batch), 20e-3),
        ("realise 1000 sets", lambda: realise(net, batch), 50e-3),
        ("dynamic_stiffness 1 set x 200 freqs", lambda: net.dynamic_stiffness(omega, single), 0.5e-3),
    ]
    for name, fn, target in cases:
        t = median_time(fn)
        print(f"{name:40s} {t * 1e3:9.3f} ms   target {target * 1e3:7.3f} ms   ratio {t / target:6.3f}")
    ss = realise(net, batch)
    err = np.max(np.abs(ss.admittance(1j * omega) / net.admittance(1j * omega, batch) - 1))
    print(f"{'max rel. error realisation vs tree':40s} {err:9.2e}")


if __name__ == "__main__":
    main()
