"""Benchmark: ``estimate`` on a 20-run virtual rig session of the thesis test car.

Target (issue 3): a 20-run session estimated in under 60 s on 2 cores.  The session (Table 4-7
amplitudes on the conventional setup, setups 1-5 of Tables 5-11..5-15 in heave, 60 s sweeps
0.5-40 Hz) is simulated first (timed separately, not part of the target).  Prints the times,
the ratio to the target and the worst errors against the truth.
"""

from __future__ import annotations

import copy
import os
import sys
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
from inerter.solver.estimation.pipeline import estimate  # noqa: E402

REPO = Path(__file__).resolve().parents[1]
TARGET_S = 60.0


def session_config() -> dict:
    cfg = yaml.safe_load((REPO / "configs" / "rig" / "thesis_session.yaml").read_text())
    runs = [
        {"setup": "conventional", "mode": m, "amplitude": f"{a} mm"}
        for m, amps in (
            ("heave", (20, 25, 30, 35)),
            ("pitch", (20, 25, 30)),
            ("roll", (20, 25)),
            ("warp", (4, 8)),
        )
        for a in amps
    ]
    runs += [{"setup": f"setup{i}", "mode": "heave", "amplitude": "25 mm"} for i in range(1, 6)]
    runs += [{"setup": f"setup{i}", "mode": "heave", "amplitude": "20 mm"} for i in (1, 3, 5)]
    runs += [{"setup": "setup5", "mode": "heave", "amplitude": "35 mm"}]  # lifts off
    cfg["runs"] = runs
    assert len(runs) == 20
    return cfg


def main() -> int:
    with tempfile.TemporaryDirectory() as d:
        t0 = time.perf_counter()
        sess, rep = simulate_session(load_session(ConfigNode(copy.deepcopy(session_config()), "bench")))
        path = write_rig(Path(d) / "bench_rig.h5", sess, dtype="float32")
        t_sim = time.perf_counter() - t0
        node = ConfigNode(
            yaml.safe_load((REPO / "configs" / "estimate" / "thesis.yaml").read_text()), "thesis.yaml"
        )
        t0 = time.perf_counter()
        res = estimate([path], load_settings(node))
        t_est = time.perf_counter() - t0
    truth = rep["truth"]
    worst = {}
    for p in res.report["parameters"]:
        if p["stage"] in ("1", "2", "3", "12"):
            tv = truth["setups"][p["setup"].split("+")[0]]["values"][p["axle"]][p["name"]]
            err = abs(p["value"] / tv - 1)
            if err > worst.get(p["name"], (0, ""))[0]:
                worst[p["name"]] = (err, f"{p['axle']}/{p['setup']}")
    print(f"virtual rig: {len(sess.runs)} runs x 60 s simulated in {t_sim:.1f} s")
    print(
        f"estimate: {len(sess.runs)} runs ({res.report['n_used']} used, "
        f"{len(res.report['lifted_off'])} lifted off) in {t_est:.2f} s; target {TARGET_S:.0f} s; "
        f"ratio {t_est / TARGET_S:.3f}"
    )
    for name, (err, where) in sorted(worst.items()):
        print(f"  worst |error| {name:5s} {100 * err:6.2f} %  ({where})")
    return 0 if t_est < TARGET_S else 1


if __name__ == "__main__":
    sys.exit(main())
