"""Survey: the MLOA's initial guess on every circuit of the racetrack database.

The generic formula car with the thesis test car's suspension (ISO B road, seed 1) on each
circuit of ``../shared/tracks/racetrack-database/tracks`` (none of them a test fixture): whether
the initial-guess stage of ``solve_mloa`` (corner search + back-off, ``mloa_guess``) finds a lap,
its time against the QSS on the same minimum-curvature line, the lowest factor on the reference
speed it needed, how many corners sit at the search's floor, and the wall time.  A circuit where
no guess is found is a circuit where ``inerter lts --method mloa`` exits 1.  It is not a timed
target; session 4's run: 25 of 25 circuits, guesses 1.02-1.16 x the QSS (docs/lts.md).

    .venv/bin/python bench/bench_mloa_survey.py [CIRCUIT ...]
"""

from __future__ import annotations

import os
import sys
import tempfile
import time
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
TRACKS = ROOT / ".." / "shared" / "tracks" / "racetrack-database" / "tracks"


def survey(names: list[str]) -> int:
    """Print one row per circuit; returns the number of circuits without an initial guess."""
    from inerter.errors import InerterError
    from inerter.model.vehicle.car import load_car
    from inerter.parameters.car import CarParameters
    from inerter.solver.ocp import mloa_guess
    from inerter.solver.ocp.mloa import MloaSettings, _drivers, lap_model
    from inerter.solver.ocp.mloa_inputs import build_inputs, default_lines, mcp_path, qss_reference
    from inerter.solver.ocp.mloa_sim import ClosedLoopCar
    from inerter.solver.ocp.qss import solve_qss
    from inerter.track.io import load_track
    from inerter.track.road import generate, iso8608

    car = load_car(ROOT / "configs" / "cars" / "generic_formula.yaml")[0]
    ride = CarParameters.load(ROOT / "configs" / "cars" / "thesis_test_car.yaml")
    st = MloaSettings()
    model = lap_model(car, ride, st)
    g0, w, oref = iso8608("B")
    jit_dir = tempfile.mkdtemp(prefix="inerter_survey_jit_")
    print(f"{'circuit':14s} {'L [m]':>6s} {'steps':>6s} {'guess':>5s} {'lap [s]':>8s} {'qss [s]':>8s} "
          f"{'ratio':>6s} {'f_min':>5s} {'corners':>7s} {'at 0.7':>6s} {'wall':>6s}  note")
    failed = 0
    for name in names:
        t0 = time.perf_counter()
        trk = load_track(TRACKS / f"{name}.csv")
        road = generate(trk.length, g0=g0, waviness=w, omega_ref=oref, seed=1)
        ok, lap, q, fmin, n_corners, n_floor, k, note = False, np.nan, np.nan, np.nan, 0, 0, 0, ""
        try:
            lines = default_lines(trk, st)
            q = solve_qss(car, mcp_path(trk, lines))["lap_time_s"]
            loop = ClosedLoopCar(model, *_drivers(st))
            inp = build_inputs(loop, trk, st, lines=lines, v_ref=qss_reference(car, trk, lines), road=road)
            loop = ClosedLoopCar(model, *_drivers(st, inp))
            k = inp.n_steps
            step_pid = loop.step_function(pid=True, name="rk4_pid", jit=True, jit_dir=jit_dir)
            step = loop.step_function(pid=False, jit=True, jit_dir=jit_dir)
            windows = mloa_guess.corner_windows(inp.nodes, inp.v_ref_nodes, float(inp.nodes[-1]))
            n_corners = len(windows)
            _, _, lap, factor = mloa_guess.initial_guess(loop, inp, step_pid, step, st)
            fmin = float(factor.min())
            n_floor = sum(1 for k0, k1 in windows if np.any(factor[k0 + 1:k1 + 1] <= 0.7 + 1e-9))
            ok = True
        except InerterError as exc:
            note = str(exc).splitlines()[0][:120]
            failed += 1
        wall = time.perf_counter() - t0
        print(f"{name:14s} {trk.length:6.0f} {k:6d} {'yes' if ok else 'NO':>5s} {lap:8.2f} {q:8.2f} "
              f"{lap / q:6.3f} {fmin:5.2f} {n_corners:7d} {n_floor:6d} {wall:5.1f}s  {note}", flush=True)
    return failed


def main() -> None:
    if not TRACKS.is_dir():
        print("mloa survey: ../shared absent, skipped")
        return
    names = sys.argv[1:] or sorted(p.stem for p in TRACKS.glob("*.csv"))
    failed = survey(names)
    print(f"mloa survey: {len(names) - failed} of {len(names)} circuits have an initial guess")


if __name__ == "__main__":
    main()
