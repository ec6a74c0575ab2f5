"""Benchmark of the rig data path: write, read + validate, and whole-record FRFs of a session.

Session: 20 runs of the thesis sweep (0.5 -> 40 Hz in 60 s, section 4.5.3) at 500 Hz, 24
channels each (float32, gzip), like a shipped virtual-rig session.  Targets, chosen so that the
rig data path takes a small share of the 60 s the estimate stage may spend on a 20-run session:

* write_rig (float32, gzip): 5 s
* read_rig with every check (units, NaN, clipping, phasing): 5 s
* run_frfs of all 5 output quantities x 4 corners for 20 runs (0.55-36 Hz, 40 points/decade): 5 s

Prints measured times and the ratio to the target (< 1 is good).
"""

from __future__ import annotations

import os
import tempfile
import time
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np  # noqa: E402
from scipy import signal  # noqa: E402

from inerter.rig import CHANNELS, MODES, RigRun, RigSession, RigSetup, RigStatic, read_rig, write_rig  # noqa: E402
from inerter.solver.estimation.frf import cpv_sweep, run_frfs  # noqa: E402

FS, N_RUNS = 500.0, 20


def make_session() -> RigSession:
    rng = np.random.default_rng(0)
    sw = cpv_sweep(0.5, 40.0, 60.0, 0.02, FS)
    t = np.arange(sw.t.size + int(2 * FS)) / FS
    x0 = np.concatenate([sw.displacement, np.zeros(t.size - sw.t.size)])
    a0 = np.concatenate([sw.acceleration, np.zeros(t.size - sw.t.size)])
    w = 2 * np.pi * np.array([2.0, 14.0])
    body = signal.lsim(([0.7 * w[0], w[0] ** 2], [1, 0.7 * w[0], w[0] ** 2]), a0, t)[1]
    hub = signal.lsim(([0.6 * w[1], w[1] ** 2], [1, 0.6 * w[1], w[1] ** 2]), a0, t)[1]
    runs = {}
    modes = list(MODES)
    for r in range(N_RUNS):
        mode = modes[r % 4]
        sig = {}
        for q in CHANNELS:
            base = {"actuator_disp": x0, "pad_acc": a0, "pad_load": 1500 + 2e4 * x0, "body_acc": body,
                    "hub_acc": hub, "strut_disp": 0.01 + 0.5 * x0}[q]
            sig[q] = np.stack([p * (base - base.mean()) + base.mean() for p in MODES[mode]])
            sig[q] += 1e-3 * np.std(base) * rng.standard_normal(sig[q].shape)
        runs[f"r{r:02d}_{mode}"] = RigRun(mode=mode, amplitude_m=0.02, f_start_hz=0.5, f_end_hz=40.0,
                                          duration_s=60.0, setup="s", signals=sig)
    static = RigStatic(np.array([122.0, 123, 179, 200]), np.full(4, 1.5), 1.6, 1.25, 1.2)
    return RigSession(FS, "bench", static, {"s": RigSetup("k: 1", False)}, runs)


def timed(fn):
    t0 = time.perf_counter()
    out = fn()
    return time.perf_counter() - t0, out


def main() -> None:
    session = make_session()
    with tempfile.TemporaryDirectory() as d:
        path = Path(d) / "bench.h5"
        t_write, _ = timed(lambda: write_rig(path, session, dtype="float32"))
        size = path.stat().st_size / 1e6
        t_read, back = timed(lambda: read_rig(path))
    t_frf, _ = timed(lambda: [run_frfs(r, FS) for r in back.runs.values()])
    n = sum(r.n_samples for r in session.runs.values())
    print(f"session: {N_RUNS} runs x 24 channels x {n // N_RUNS} samples ({size:.1f} MB float32 gzip)")
    for name, t, target in (("write_rig", t_write, 5.0), ("read_rig + checks", t_read, 5.0),
                            ("run_frfs, 20 runs x 20 FRFs", t_frf, 5.0)):
        print(f"{name:30s} {t:7.2f} s   target {target:.1f} s   ratio {t / target:.2f}")


if __name__ == "__main__":
    main()
