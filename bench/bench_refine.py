"""Benchmark: ``inerter refine`` on a 20-run session (target: under 5 minutes on 2 cores).

The session is the refine demo car (configs/rig/refine_demo.yaml: thesis test car, truth with
the exponential tyre of Table 5-8, declared linear) with 20 runs: three setups, heave at three
amplitudes, pitch and roll -- simulated first by the virtual rig (not timed).  Timed: the whole
library stage (estimate of the declared model, run data, declared fit, diagnosis, candidate
screening, held-out scoring, final fit), as ``inerter refine`` runs it.

Prints the wall time, the ratio to the 300 s target (< 1 is good), and what refine found.
"""

from __future__ import annotations

import os
import tempfile
import time
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("INERTER_NO_PROGRESS", "1")

import yaml  # noqa: E402

from inerter.config.node import ConfigNode  # noqa: E402
from inerter.rig.format import write_rig  # noqa: E402
from inerter.rig.virtual import simulate_session  # noqa: E402
from inerter.rig.virtual_config import load_session  # noqa: E402
from inerter.solver.estimation.config import load_settings  # noqa: E402
from inerter.solver.refine.command import refine  # noqa: E402
from inerter.solver.refine.loop import RefineSettings  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
TARGET_S = 300.0


def session_config() -> dict:
    cfg = yaml.safe_load((ROOT / "configs/rig/refine_demo.yaml").read_text())
    runs = []
    for setup in ("conventional", "setup1", "setup3"):
        for amp in ("5 mm", "10 mm", "15 mm"):
            runs.append({"setup": setup, "mode": "heave", "amplitude": amp})
        runs.append({"setup": setup, "mode": "pitch", "amplitude": "10 mm"})
        runs.append({"setup": setup, "mode": "roll", "amplitude": "10 mm"})
    runs += [
        {"setup": "conventional", "mode": "warp", "amplitude": "5 mm"},
        {"setup": "setup1", "mode": "heave", "amplitude": "20 mm"},
        {"setup": "setup3", "mode": "heave", "amplitude": "20 mm"},
        {"setup": "setup3", "mode": "warp", "amplitude": "5 mm"},
        {"setup": "setup1", "mode": "pitch", "amplitude": "5 mm"},
    ]
    cfg["runs"] = runs
    return cfg


def main() -> None:
    cfg = session_config()
    with tempfile.TemporaryDirectory() as d:
        rig = Path(d) / "bench20.h5"
        t0 = time.perf_counter()
        sess, _ = simulate_session(load_session(ConfigNode(cfg, "bench")))
        write_rig(rig, sess, dtype="float32")
        t_sim = time.perf_counter() - t0
        t0 = time.perf_counter()
        rep, _ = refine([str(rig)], load_settings(None, layout="type1", tyre="linear"), RefineSettings())
        t = time.perf_counter() - t0
    print(
        f"session: {len(sess.runs)} runs of {cfg['sweep']['duration']} simulated in {t_sim:.1f} s (not timed)"
    )
    print(f"refine (20 runs): {t:.1f} s; target {TARGET_S:.0f} s; ratio {t / TARGET_S:.3f}")
    print(
        f"effects added: {rep['effects_added']}; held-out error {rep['error_before']:.2f} % -> "
        f"{rep['error_after']:.2f} %; in-sample {rep['in_sample_before']:.2f} % -> "
        f"{rep['in_sample_after']:.2f} %"
    )


if __name__ == "__main__":
    main()
