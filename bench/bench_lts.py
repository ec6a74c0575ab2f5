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
    t, tb = timed(lambda: solve_qss(car, sak, QSSOptions(**{**TUM.__dict__, "trail_braking": True})))
    report("qss: F1 Sakhir, trail_braking", tb["lap_time_s"], 89.20, "s",
           f"diff {100 * (tb['lap_time_s'] / 89.20 - 1):+.2f} %, solve {t:.2f} s")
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
    t, tb = timed(lambda: solve_qss(gen, sak20, QSSOptions(trail_braking=True)))
    report("qss: same, trail_braking", t, 1.0,
           extra=f"lap {tb['lap_time_s']:.2f} s ({100 * (tb['lap_time_s'] / r['lap_time_s'] - 1):+.2f} %)")
    assert math.isfinite(r["lap_time_s"])


def bench_qss_ride() -> None:
    """qss-ride: the FRFs and sigma tables once, then the 5 km lap on the expected grip and aero."""
    from inerter.model.vehicle.ride_link import load_ride, with_ride
    from inerter.solver.ocp.qss_ride import ride_grip, solve_qss_ride
    from inerter.track.road import generate, iso8608

    car = load_car(ROOT / "configs" / "cars" / "generic_formula.yaml")[0]  # ride-height aero map
    ride = load_ride(ROOT / "configs" / "cars" / "thesis_test_car.yaml")
    car, _ = with_ride(car, ride)
    g0, n, ref = iso8608("B")
    road = generate(5000.0, g0=g0, waviness=n, seed=1, omega_ref=ref, ds=0.05)
    line = _synthetic_5km()
    t, grip = timed(lambda: ride_grip(ride, road, 120.0))
    report("qss-ride: FRFs + sigma tables (400 f x 60 v)", t, 0.3)
    plain = solve_qss(car, line)["lap_time_s"]
    t, res = timed(lambda: solve_qss_ride(car, line, grip))
    report("qss-ride: synthetic 5 km lap, 5 m steps", t, 1.0,
           extra=f"lap {res['lap_time_s']:.3f} s (plain qss {plain:.3f} s, ISO B)")


# -- MLOA (added by the MLOA stage) -------------------------------------------------------------
def _mloa_lap(car, track, ride, settings, road=None, warm=None):
    from inerter.solver.ocp.mloa import solve_mloa

    t0 = time.perf_counter()
    res = solve_mloa(car, track, settings, ride=ride, road=road, progress=False, warm=warm)
    return time.perf_counter() - t0, res


def _load_response(res, band):
    """Peak frequency [Hz] in ``band`` of the contact-patch load response to the road (fig. 6-33)."""
    from inerter.solver.ocp.lap_spectrum import load_response, peak_frequency

    h = res["histories"]
    out = {}
    for load, road in (("fz_f", "zr_f"), ("fz_r", "zr_r")):
        f, resp, _ = load_response(h["t"], h[road], h[load])
        out[load] = peak_frequency(f, resp, band)
    return out


def _linearised_peaks(car, ride, res, settings=None) -> str:
    """Where the lap model, linearised at the lap's own states (driver held), puts the load
    response's peaks: the vertical block against its own wheel's road (the hub mode), with the
    other axle's road a wheelbase away, and with the slip coupling (the full car), the last being
    what the lap's H1 estimate measures (``inerter.solver.ocp.lap_linear``)."""
    from inerter.solver.ocp.lap_linear import lap_load_frf
    from inerter.solver.ocp.mloa import MloaSettings, lap_model

    model = lap_model(car, ride, MloaSettings(**(settings or {})))
    f = np.linspace(1.0, 30.0, 291)
    hub = (f >= 8.0) & (f <= 30.0)
    parts = []
    for label, vo, both in (("vertical block, own road", True, False), ("+ other axle's road", True, True),
                            ("full car, own road", False, False), ("full car, both roads", False, True)):
        m = lap_load_frf(model, res["histories"], f, both_inputs=both, vertical_only=vo)
        fh = f[hub][np.argmax(m[hub], axis=0)]
        parts.append(f"{label} {fh[0]:.1f} / {fh[1]:.1f}")
    return "; ".join(parts)


def _more_downforce(car, factor: float):
    """``car`` with its C_L map times ``factor`` (its C_D map unchanged: the drag follows the heights)."""
    import copy

    aero = copy.copy(car.aero)
    cl = car.aero.cl
    aero.cl = lambda hf, hr: factor * cl(hf, hr)
    return car.replace(aero=aero)


def _model_modes(car, ride) -> None:
    """The lap model's own vertical modes and the ride model's at the loaded tyres' tangent."""
    import dataclasses

    from inerter.model.ride import half_car
    from inerter.model.ride.statespace import state_space
    from inerter.model.vehicle.dynamics import vertical_modes
    from inerter.objectives.model import ride_frfs
    from inerter.parameters.specs import TyreSpec
    from inerter.solver.ocp.mloa_vehicle import model_from_car

    lap_model = model_from_car(car, ride)
    for v in (5.0, 60.0):
        f, z = vertical_modes(lap_model, v)
        print(f"mloa: the lap model's vertical modes at {v:.0f} m/s (tyres linearised at static): "
              + ", ".join(f"{fi:.2f} Hz ({zi:.2f})" for fi, zi in zip(f, z, strict=True)))
    # under the aero load and on the road the exponential tyre works near its floor k_t0 (its
    # tangent stiffness 10 mm from static) with the damping of 0.1 m/s (secant), far softer and
    # less damped than at static
    corners = {}
    for name, c in ride.corners.items():
        t = c.tyre.make()
        k = float(t.jacobian(0.01, 0.1)[0])
        lin = TyreSpec("linear", {"k_t": k, "c_t": float(t.damping(0.1))})
        corners[name] = dataclasses.replace(c, tyre=lin)
    loaded = ride.replace(corners=corners)
    A = np.asarray(state_space(half_car(loaded)).A)
    lam = np.linalg.eigvals(A.reshape(A.shape[-2:]))
    fn = np.sort(np.abs(lam[lam.imag > 1e-6])) / (2 * np.pi)
    f = np.linspace(8.0, 30.0, 2201)
    h = np.abs(ride_frfs(loaded, 2 * np.pi * f)["cpl_front"][0])
    print("mloa: the ride model with the tyres at that loaded tangent: modes "
          + ", ".join(f"{x:.2f}" for x in fn)
          + f" Hz; front contact-patch-load FRF peak {f[np.argmax(h)]:.2f} Hz")


def bench_mloa() -> None:
    """MLOA: full lap of the shipped Bahrain-like track (target 120 s, goal 30 s, < 2 GB), its lap
    time against the QSS of the same car on the same line limits (-3 % / +2 %), the body and hub
    modes in the contact-patch load spectrum (fig. 6-33), and the sensitivities decide relies on
    (downforce, mass, road roughness, damping, inertance) on the smaller hairpin track."""
    import resource

    from inerter.parameters.car import CarParameters
    from inerter.solver.ocp.mloa import MloaSettings
    from inerter.solver.ocp.mloa_inputs import default_lines, mcp_path
    from inerter.track.io import load_track
    from inerter.track.road import generate, iso8608

    car = load_car(ROOT / "configs" / "cars" / "generic_formula.yaml")[0]
    ride = CarParameters.load(ROOT / "configs" / "cars" / "thesis_test_car.yaml")
    bahrain = load_track(ROOT / "tracks" / "bahrain.yaml")
    # the default solver (windows: up to 4 sweeps, up to 100 iterations per window); the whole-lap
    # IPOPT of session 2 is rerun below with the same wall-clock budget
    g0, w, oref = iso8608("B")
    road = generate(bahrain.length, g0=g0, waviness=w, omega_ref=oref, seed=1)
    t, res = _mloa_lap(car, bahrain, ride, {}, road=road)
    mem_self = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0 ** 2
    mem_child = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024.0 ** 2
    mem = mem_self + mem_child     # the split sweep's second process runs beside this one
    report("mloa: Bahrain-like full lap (ISO B road)", t, 120.0,
           extra=f"lap {res['lap_time_s']:.2f} s, converged {res['converged']}, {res['iterations']} it, "
                 f"{res['n_steps']} steps, within track {res['within_track']}")
    report("mloa: Bahrain-like full lap vs goal", t, 30.0)
    stages = ", ".join(f"{k} {v:.1f} s" for k, v in res["timings_s"].items())
    wins = res.get("windows", [])
    print(f"mloa: stages {stages}; {len(wins)} windows, {sum(w['converged'] for w in wins)} converged, "
          f"{sum(w['iterations'] for w in wins)} window iterations, {res['n_evaluations']} evaluations")
    print("mloa: session 1 (8 RK4 steps per period, separate f/g simulations, 40 iterations): "
          "560-640 s, ~50k steps, ~10 s per iteration")
    report("mloa: peak memory", mem, 2.0, unit="GB",
           extra=f"this process {mem_self:.2f} GB + the largest child {mem_child:.2f} GB")
    st = MloaSettings()
    lines = default_lines(bahrain, st)

    bahrain_mcp = mcp_path(bahrain, lines)

    def qss_on_mcp(c):   # the QSS on the MLOA's own minimum-curvature line
        return solve_qss(c, bahrain_mcp)["lap_time_s"]

    qss = qss_on_mcp(car)
    qss_tb = solve_qss(car, bahrain_mcp, QSSOptions(trail_braking=True))["lap_time_s"]
    report("mloa lap / qss lap (same car, MCP line)", res["lap_time_s"] / qss, 1.0, unit="-",
           extra=f"qss {qss:.2f} s ({res['lap_time_s'] / qss_tb:.3f} x {qss_tb:.2f} s with "
                 f"trail_braking), initial guess {res['initial_guess_lap_time_s']:.2f} s; "
                 "accepted -3 %/+2 %; the MLOA on an ISO B road, the QSS on a smooth one")
    t_s, r_s = _mloa_lap(car, bahrain, ride, {}, road=None)
    report("mloa lap / qss lap, both on a smooth road", r_s["lap_time_s"] / qss, 1.0, unit="-",
           extra=f"lap {r_s['lap_time_s']:.2f} s, converged {r_s['converged']}, within track "
                 f"{r_s['within_track']}, {t_s:.1f} s; the ISO B road costs "
                 f"{res['lap_time_s'] - r_s['lap_time_s']:+.2f} s")
    for solver in ("ipopt",):
        t2, r2 = _mloa_lap(car, bahrain, ride, {"max_iter": 100, "solver": solver,
                                                 "time_limit": t}, road=road)
        print(f"mloa: same lap, solver {solver} with the same wall-clock budget: lap "
              f"{r2['lap_time_s']:.2f} s ({r2['lap_time_s'] / qss:.3f} x qss), {r2['iterations']} it, "
              f"{r2.get('n_evaluations', 0)} evaluations, {t2:.1f} s, converged {r2['converged']}")
    # more downforce on the acceptance track, both laps warm-started from the base lap (the base
    # re-solved from itself is the reference, so the extra sweeps' own change cancels)
    more_cl = _more_downforce(car, 1.2)
    t_self, r_self = _mloa_lap(car, bahrain, ride, {}, road=road, warm=res["warm"])
    t_df, r_df = _mloa_lap(more_cl, bahrain, ride, {}, road=road, warm=res["warm"])
    warm_times = [t_self, t_df]
    dq_b = qss_on_mcp(more_cl) - qss
    print(f"mloa: Bahrain-like downforce +20 %: lap {r_df['lap_time_s']:.3f} s, delta "
          f"{r_df['lap_time_s'] - r_self['lap_time_s']:+.3f} s against the base re-solved from itself "
          f"({r_self['lap_time_s']:.3f} s); qss delta {dq_b:+.3f} s; converged {r_df['converged']}, "
          f"{t_df:.1f} s")
    # the set-up sensitivities decide ranks by, on the acceptance lap: warm from the base lap
    # (as decide's base start; docs/lts.md session 11 measures every start)
    def scaled(key, k):
        return ride.with_network_values(
            "front", **{key: k * float(ride.corners["FL"].network.values[key])}).with_network_values(
            "rear", **{key: k * float(ride.corners["RL"].network.values[key])})

    from inerter.model.vehicle.ride_link import with_ride

    def qss_ride_linked(r):   # the QSS with the heave rates of the ride set (the springs' aero platform)
        return qss_on_mcp(with_ride(car, r)[0])

    qss_linked = qss_ride_linked(ride)
    for label, r_var in (("damping x 0.7", scaled("c_s", 0.7)), ("damping x 1.4", scaled("c_s", 1.4)),
                         ("inertance x 2", scaled("b_s", 2.0)), ("spring x 1.25", scaled("k_s", 1.25))):
        t_v, v = _mloa_lap(car, bahrain, r_var, {}, road=road, warm=res["warm"])
        warm_times.append(t_v)
        print(f"mloa: Bahrain-like {label}: lap {v['lap_time_s']:.3f} s, delta "
              f"{v['lap_time_s'] - r_self['lap_time_s']:+.3f} s against the base re-solved from itself "
              f"(qss with the set-up's heave rates {qss_ride_linked(r_var) - qss_linked:+.3f} s); "
              f"converged {v['converged']}, {t_v:.1f} s")
    # the issue's real goal: decide's 20 laps (warm-started set-ups of one car) in 5 minutes
    report("mloa: decide's 20 warm laps (20 x their mean)", 20 * float(np.mean(warm_times)), 300.0,
           extra=f"mean of the {len(warm_times)} warm laps above {np.mean(warm_times):.1f} s "
                 f"(the base warm from itself included), one lap at a time")
    hdf = load_car(ROOT / "configs" / "cars" / "generic_high_downforce.yaml")[0]
    # its lts config (configs/lts/generic_hdf_bahrain_mloa.yaml) leaves 1.5 m for the tracking error
    t3, r3 = _mloa_lap(hdf, bahrain, None, {"line_clearance": 1.5}, road=road)
    q3 = qss_on_mcp(hdf)
    report("mloa: high-downforce car, Bahrain-like lap", t3, 120.0,
           extra=f"lap {r3['lap_time_s']:.2f} s = {r3['lap_time_s'] / q3:.3f} x qss ({q3:.2f} s), "
                 f"guess {r3['initial_guess_lap_time_s']:.2f} s, converged {r3['converged']}, "
                 f"{r3['n_steps']} steps, within track {r3['within_track']}")
    pk3, hub3 = _load_response(r3, (1.5, 6.0)), _load_response(r3, (8.0, 30.0))
    print(f"mloa: high-downforce car, tyre-load response peaks: body {pk3['fz_f']:.2f} / "
          f"{pk3['fz_r']:.2f} Hz, hub {hub3['fz_f']:.2f} / {hub3['fz_r']:.2f} Hz (front / rear; "
          "fig. 6-33: ~3 and ~15 Hz)")
    print("mloa: high-downforce car, hub peaks of the lap model linearised at the lap's states (Hz, "
          "front / rear): " + _linearised_peaks(hdf, None, r3, {"line_clearance": 1.5}))
    pk = _load_response(res, (1.5, 6.0))
    hub = _load_response(res, (8.0, 30.0))
    report("mloa: body-mode peak of the tyre load (front)", pk["fz_f"], 3.0, unit="Hz",
           extra=f"rear {pk['fz_r']:.2f} Hz")
    report("mloa: hub-mode peak of the tyre load (front)", hub["fz_f"], 15.0, unit="Hz",
           extra=f"rear {hub['fz_r']:.2f} Hz")
    print("mloa: hub peaks of the lap model linearised at the lap's states (Hz, front / rear; "
          "the first is the hub mode, the last what the lap's H1 sees): "
          + _linearised_peaks(car, ride, res))
    pz = res["load_modes"]["peaks_hz"]

    def pair(x):
        return " / ".join("-" if not np.isfinite(v) else f"{v:.1f}" for v in x)

    print(f"mloa: the lap's own report (tyre_load_peaks_hz, {res['timings_s']['load_modes']:.1f} s): "
          f"linearised hub {pair(pz['linearised']['hub'])}, full car {pair(pz['linearised']['hub_full'])}, "
          f"body {pair(pz['linearised']['body'])}; spectrum body {pair(pz['spectrum']['body'])}, "
          f"hub {pair(pz['spectrum']['hub'])} Hz")
    _model_modes(car, ride)

    hair = load_track(ROOT / "tracks" / "hairpin.yaml")
    quick = {"window_iter": int(os.environ.get("MLOA_BENCH_ITER_SMALL", "100"))}
    _, base = _mloa_lap(car, hair, ride, quick)
    variants = {
        "base, warm from itself": (car, ride, None),
        "downforce +20 %": (_more_downforce(car, 1.2), ride, None),
        "mass +10 %": (car.replace(mass=car.mass * 1.1), ride, None),
        "rough road (ISO C)": (car, ride, generate(hair.length, g0=iso8608("C")[0], waviness=w,
                                                   omega_ref=oref, seed=1)),
        "front+rear damping x 1.5": (car, ride.with_network_values(
            "front", c_s=1.5 * float(ride.corners["FL"].network.values["c_s"])).with_network_values(
            "rear", c_s=1.5 * float(ride.corners["RL"].network.values["c_s"])), None),
        "inertance x 2": (car, ride.with_network_values(
            "front", b_s=2 * float(ride.corners["FL"].network.values["b_s"])).with_network_values(
            "rear", b_s=2 * float(ride.corners["RL"].network.values["b_s"])), None),
    }
    print(f"mloa: hairpin base lap {base['lap_time_s']:.3f} s (converged {base['converged']}); every "
          f"variant starts from the base lap's decision (warm start) and runs up to {st.max_sweeps} "
          f"window sweeps (up to {quick['window_iter']} iterations per window); 'at fixed controls' "
          "is the warm "
          "start's own lap")
    from inerter.solver.ocp.mloa import solve_mloa
    hair_mcp = mcp_path(hair, default_lines(hair, st))
    q_base = solve_qss(car, hair_mcp)["lap_time_s"]
    ref = None
    for name, (c, r, rd) in variants.items():
        v = solve_mloa(c, hair, quick, ride=r, road=rd, progress=False, warm=base["warm"])
        if ref is None:
            ref = v
        d = v["lap_time_s"] - ref["lap_time_s"]
        d0 = v["initial_guess_lap_time_s"] - ref["initial_guess_lap_time_s"]
        dq = solve_qss(c, hair_mcp)["lap_time_s"] - q_base   # the QSS sees neither road nor dampers
        print(f"mloa: hairpin {name:<28s} lap {v['lap_time_s']:.3f} s  delta {d:+.3f} s; at fixed "
              f"controls {d0:+.3f} s; qss delta {dq:+.3f} s ({v['started_from']}, "
              f"converged {v['converged']})")
    print("mloa: hairpin downforce: this car's map raises C_D as the car sinks; on the hairpin (one "
          "19 m/s corner, the rest flat out) that drag outweighs the grip in both methods; with C_D "
          "held at its static value the QSS is faster (tests/unit/solver/ocp/test_qss.py)")


#: database circuits of ``bench_mloa_circuits`` (``INERTER_BENCH_CIRCUITS``: comma-separated
#: names, or ``all``): a fast one, a tight one, a twisty one and a long one.  Their roads
#: (``INERTER_BENCH_CIRCUIT_ROADS``: comma-separated ``smooth`` or ISO 8608 classes) default to
#: smooth, the QSS's own road, so that the ratio measures the MLOA and not the road
MLOA_CIRCUITS = ("Spielberg", "Norisring", "Monza", "Budapest")


def bench_mloa_circuits() -> None:
    """MLOA of the generic formula car on circuits of the racetrack database (none of them a
    fixture of the tests): its lap against the QSS on the same MCP line and road, or why it
    failed."""
    from inerter.errors import InerterError
    from inerter.parameters.car import CarParameters
    from inerter.solver.ocp.mloa import MloaSettings
    from inerter.solver.ocp.mloa_inputs import default_lines, mcp_path
    from inerter.track.io import load_track
    from inerter.track.road import generate, iso8608

    tracks = LINES.parent / "tracks"
    if not tracks.is_dir():
        print("mloa circuits: ../shared absent, skipped")
        return
    car = load_car(ROOT / "configs" / "cars" / "generic_formula.yaml")[0]
    ride = CarParameters.load(ROOT / "configs" / "cars" / "thesis_test_car.yaml")
    names = os.environ.get("INERTER_BENCH_CIRCUITS", ",".join(MLOA_CIRCUITS))
    names = sorted(p.stem for p in tracks.glob("*.csv")) if names == "all" else names.split(",")
    roads = os.environ.get("INERTER_BENCH_CIRCUIT_ROADS", "smooth").split(",")
    for name in names:
        trk = load_track(tracks / f"{name}.csv")
        mcp = mcp_path(trk, default_lines(trk, MloaSettings()))
        q = solve_qss(car, mcp)["lap_time_s"]
        q_tb = solve_qss(car, mcp, QSSOptions(trail_braking=True))["lap_time_s"]
        for cls in roads:
            road = None
            if cls != "smooth":
                g0, w, oref = iso8608(cls)
                road = generate(trk.length, g0=g0, waviness=w, omega_ref=oref, seed=1)
            label = f"{name} ({cls} road)" if cls == "smooth" else f"{name} (ISO {cls} road)"
            try:
                t, r = _mloa_lap(car, trk, ride, {}, road=road)
            except InerterError as exc:
                print(f"mloa circuits: {label}: failed ({exc}); qss {q:.2f} s")
                continue
            pol = r.get("polish") or {}
            whole = (f"; whole lap {pol['lap_before_s']:.2f} -> {pol['lap_after_s']:.2f} s, "
                     f"{pol['iterations']} it, {pol['status'][:60]}") if pol else ""
            print(f"mloa circuits: {label}: lap {r['lap_time_s']:.2f} s = {r['lap_time_s'] / q:.3f} x "
                  f"qss ({q:.2f} s; {r['lap_time_s'] / q_tb:.3f} x {q_tb:.2f} s with trail_braking), "
                  f"guess {r['initial_guess_lap_time_s']:.2f} s, within track "
                  f"{r['within_track']}, converged {r['converged']}, {t:.1f} s{whole}")


def machine_speed() -> float:
    """Seconds for a fixed workload (a scalar Python loop and small dense solves, one thread
    each, like the MLOA's step and line searches): the machine's speed at the time of the run.
    The VM's speed varies between sessions (session 12 measured the same MLOA iterations and
    evaluations as session 11 in 1.2x the time, and the QSS in 1.6x); compare sessions'
    timings through this number, not raw."""
    def work():
        acc = 0.0
        for i in range(2_000_000):
            acc += (i % 7) * 1e-3
        rng = np.random.default_rng(0)
        a = rng.standard_normal((60, 60)) + 60.0 * np.eye(60)
        for _ in range(3000):
            np.linalg.solve(a, a[:, 0])
        return acc
    return timed(work, repeat=3)[0]


def main() -> None:
    print(f"machine: fixed workload {machine_speed():.3f} s (the MLOA timings scale with it)")
    bench_qss()
    bench_qss_ride()
    bench_mloa()
    bench_mloa_circuits()


if __name__ == "__main__":
    main()
