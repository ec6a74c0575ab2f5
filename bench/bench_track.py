"""Benchmarks of the track module and MLOA level 1: measured wall times and their ratio to targets.

Targets: a racetrack-database circuit loads (smoothing, arc-length grid) in 0.2 s; the Bahrain-like
segment circuit builds and closes in 1 s; level 1 (SP + MCP NLPs, crossings) solves Sakhir in a
few seconds (target 5 s); a two-line road profile for one lap at 5 cm spacing synthesises in 0.5 s.
Reads ../shared for the real circuits (skipped when absent).
"""

from __future__ import annotations

import os
import time
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

from inerter.solver.ocp.line import plan  # noqa: E402
from inerter.track import characteristics, load_track  # noqa: E402
from inerter.track.road import generate, iso8608  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
DB = ROOT / ".." / "shared" / "tracks" / "racetrack-database" / "tracks"


def timed(fn, repeat=3):
    best, out = float("inf"), None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t0)
    return best, out


def report(name, seconds, target, extra=""):
    print(f"{name:<44s} {seconds:8.3f} s   target {target:6.2f} s   ratio {seconds / target:5.2f}  {extra}")


def main() -> None:
    t, bahrain = timed(lambda: load_track(ROOT / "tracks" / "bahrain.yaml"))
    c = characteristics(bahrain)
    report("bahrain.yaml build + closure", t, 1.0,
           f"{c['length']:.1f} m, {c['corners']} corners ({c['right_corners']} R / {c['left_corners']} L), "
           f"{c['straights']} straights, longest {c['longest_straight']:.0f} m")
    t, res = timed(lambda: plan(bahrain), repeat=1)
    s = res.summary()
    report("level 1 on bahrain.yaml (ds 5 m)", t, 5.0,
           f"{res.track.n_points} points, {res.n_sections} sections, SP {s['shortest']['length']:.1f} m, "
           f"MCP max curvature {s['min_curvature']['max_curvature']:.4f} 1/m")
    g0, w, ref = iso8608("C")
    t, _ = timed(lambda: generate(bahrain.length, g0=g0, waviness=w, omega_ref=ref, seed=1, ds=0.05))
    report("road profile, 2 lines, 5.4 km at 5 cm", t, 0.5)
    if not (DB / "Sakhir.csv").exists():
        print("../shared absent: real circuits skipped")
        return
    t, sakhir = timed(lambda: load_track(DB / "Sakhir.csv"))
    report("Sakhir.csv load + smoothing", t, 0.2, f"{sakhir.length:.1f} m, {sakhir.n_points} points")
    t0 = time.perf_counter()
    for p in sorted(DB.glob("*.csv")):
        load_track(p)
    report("all 25 racetrack-database circuits", time.perf_counter() - t0, 25 * 0.2)
    t, res = timed(lambda: plan(sakhir), repeat=1)
    s = res.summary()
    report("level 1 on Sakhir (ds 5 m)", t, 5.0,
           f"{res.track.n_points} points, {res.n_sections} sections, SP {s['shortest']['length']:.1f} m "
           f"({s['solver']['shortest']['iterations']} it), MCP {s['min_curvature']['length']:.1f} m "
           f"({s['solver']['min_curvature']['iterations']} it)")


if __name__ == "__main__":
    main()
