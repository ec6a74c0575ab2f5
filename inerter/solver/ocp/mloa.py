"""MLOA level 2: transient minimum-time lap with suspension dynamics (section 6.4).

The decision vector is the throttle/brake control points on a variable grid
plus one racing-line weight ``eps`` per section, eq. (6.36)-(6.38), (6.42).
The car (9-DOF single track, :mod:`inerter.model.vehicle.dynamics`) is driven
by the closed-loop preview steering along the blended line and by the pedal
with yaw-rate feedback (:mod:`inerter.model.vehicle.driver`); it is integrated
in distance with RK4 (:mod:`.mloa_sim`) as a casadi ``mapaccum`` so IPOPT
(limited-memory Hessian) gets exact gradients.  The cost is
``q1 * lap time + q2 * RMS deviation from the target line``, eq. (6.40)-(6.41);
track limits are one smooth-max (Kreisselmeier-Steinhauser) constraint on the
lateral offset, and the lap must end at least as fast as it started (a flying
lap).  The initial guess is the PID run along the reference speed profile,
eq. (6.39) (the QSS profile when one is given).

Public entry: :func:`solve_mloa`; its settings are :class:`.mloa_settings.MloaSettings` (re-exported
here).
"""

from __future__ import annotations

import contextlib
import gc
import tempfile
import time

import numpy as np

from inerter import progress as _progress
from inerter.errors import AnalysisError, InerterError, InputError
from inerter.model.vehicle.driver import PEDAL_DRIVERS, SPEED_DRIVERS, STEERING_DRIVERS, make_driver
from inerter.model.vehicle.dynamics import IDX, SingleTrackModel
from inerter.model.vehicle.network_state import suspension_key
from inerter.solver.ocp.mloa_guess import initial_guess, warm_guess
from inerter.solver.ocp.mloa_inputs import LapInputs, build_inputs, default_lines, qss_reference
from inerter.solver.ocp.mloa_nlp import FLYING_TOL, NLP_SOLVERS, build_lap_nlp, start_state
from inerter.solver.ocp.mloa_settings import MloaSettings
from inerter.solver.ocp.mloa_sim import OUTPUT_NAMES, ClosedLoopCar, StepMaps, jit_available


def _auto_kd(inp: LapInputs) -> float:
    """Feed-forward gain of the speed tracker: full brake at the reference's hardest
    deceleration [s^2/m] (``kd: auto``), so the tracker brakes where the reference does
    instead of waiting for a speed error (the threshold caps keep the wheels rolling)."""
    rate = inp.pn[10]
    decel = float(-np.min(rate))
    return 1.0 / decel if decel > 0.5 else 0.0


def _drivers(st: MloaSettings, inp: LapInputs | None = None):
    def build(key, registry, spec):
        spec = dict(spec)
        name = spec.pop("model", None)
        if spec.get("kd") == "auto":
            spec["kd"] = 0.0 if inp is None else _auto_kd(inp)
        for k, v in spec.items():
            if isinstance(v, list):
                spec[k] = tuple(v)
        try:
            return make_driver(registry, name, **spec)
        except InputError as exc:
            raise InputError(exc.message, field=f"mloa.{key}.{exc.field}", expected=exc.expected) from None
    return (build("steering", STEERING_DRIVERS, st.steering), build("pedal", PEDAL_DRIVERS, st.pedal),
            build("speed_driver", SPEED_DRIVERS, st.speed_driver))


@contextlib.contextmanager
def _quiet(description: str, total=None):
    """A progress context that shows nothing (``progress=False``)."""
    yield _progress.null_task()


def solve_mloa(car, track, settings=None, ride=None, road=None, progress: bool = True, *,
               lines: dict | None = None, v_ref: tuple[np.ndarray, np.ndarray] | None = None,
               warm: dict | None = None) -> dict:
    """Minimum-time lap of the transient 9-DOF car (MLOA level 2, section 6.4.2).

    Parameters
    ----------
    car : SingleTrackModel or car object
        The vehicle; a car object (the lap-time car config) is turned into the
        model with the suspension of ``ride`` (see :mod:`.mloa_vehicle`).
    track : Track
        Closed circuit (``s, x, y, psi, kappa, w_left, w_right, length``).
    settings : MloaSettings, dict or None
    ride : optional
        Car parameter set whose per-corner networks and vertical tyres drive
        the suspension (an estimated or refined model).
    road : callable or object with ``height(s)``, optional
        Road height [m] along the centreline distance; ``None`` is a smooth road.
    progress : bool
        Show iterations, cost and lap time on stderr.
    lines : dict, optional
        ``{"s": s, "shortest": n_sp, "min_curvature": n_mcp}`` offsets [m] of
        the level-1 lines (MLOA level 1); default: the track module's lines,
        else the centreline.
    v_ref : (s, v), optional
        Reference speed profile for the initial guess (the QSS result).
    warm : dict, optional
        ``result["warm"]`` of an earlier lap on the same track and settings (another set-up
        of the car): its factors on the reference speed, control points and line weights
        start this lap instead of a new initial-guess search (only a flying-start PID lap is
        run); the reference speed itself is this car's own (its QSS sees downforce and mass,
        not dampers).  Laps of several set-ups warm-started from one base lap differ by what
        the set-up changes, not by where each search and solve happened to stop.  A car that
        spins on the base lap's controls (``solver: windows``: whose lap the solver cannot bring
        back within the track) falls back to its own search.

    Returns
    -------
    dict
        ``lap_time_s, converged, method, iterations, solve_time_s, message,
        cost, rms_deviation_m, max_track_excess_m, sections, eps,
        control_s, u_tb, s`` and ``histories`` (states and signals along the
        lap, :data:`OUTPUT_NAMES`), ``iterations_log``.
    """
    from threadpoolctl import threadpool_limits

    error = None
    # one BLAS thread: the lap must not depend on the machine's core count (the high-downforce
    # car's config lap came out 96.157 s with OpenBLAS on two threads, 96.099 s on one;
    # docs/lts.md session 21); the solve's vectors are too short for threads to pay
    with tempfile.TemporaryDirectory(prefix="inerter_mloa_jit_") as jit_dir, threadpool_limits(limits=1):
        try:
            result = _solve_mloa(car, track, settings, ride, road, progress, lines, v_ref, jit_dir, warm)
        except InerterError as exc:    # one-line errors: drop the frames that hold the jit'ed code
            error = exc.with_traceback(None)
            del exc
        gc.collect()   # the jit'ed Functions are gone (and their files deleted) before the directory
    if error is not None:
        raise error
    return result


def lap_model(car, ride, st: MloaSettings) -> SingleTrackModel:
    """The 9-DOF single-track model :func:`solve_mloa` drives for settings ``st``
    (:func:`mloa_vehicle.model_from_car` with the settings' relaxation floor, residualisation,
    threshold driver, brake limit and gear-shift blend)."""
    from inerter.solver.ocp.mloa_vehicle import model_from_car
    return model_from_car(car, ride=ride, min_relaxation=st.min_relaxation,
                          residualise_above=st.residualise_above,
                          threshold=st.threshold if st.threshold > 0 else None,
                          keep_bias=st.brake_limit == "bias", shift_blend=st.shift_blend)


def _slip_limit(st: MloaSettings, model: SingleTrackModel, inp: LapInputs) -> dict:
    """The window NLPs' slip-angle bound [rad] of settings ``st`` (``auto``: the car's own,
    :func:`.mloa_vehicle.auto_slip_limit`, up to the lap's top reference speed, at least
    ``slip_floor``)."""
    if st.slip_limit != "auto":
        return {"slip_limit": float(st.slip_limit)}
    from inerter.solver.ocp.mloa_vehicle import auto_slip_limit

    out = auto_slip_limit(model.parts.car, float(np.max(inp.v_ref_nodes)), st.slip_peak_factor)
    return dict(out, slip_limit=max(out["slip_limit"], float(st.slip_floor)))


def _solve_mloa(car, track, settings, ride, road, progress, lines, v_ref, jit_dir, warm=None) -> dict:
    """:func:`solve_mloa` with the jit's files in ``jit_dir``."""
    show = bool(progress)
    t_start = time.perf_counter()
    st = settings if isinstance(settings, MloaSettings) else MloaSettings.from_mapping(settings or {})
    model = car if isinstance(car, SingleTrackModel) else lap_model(car, ride, st)
    steering, pedal, speed_driver = _drivers(st)
    loop = ClosedLoopCar(model, steering, pedal, speed_driver)

    if lines is None:
        lines = default_lines(track, st)
    reference = "given" if v_ref is not None else "eq. 6.39"
    if v_ref is None and not isinstance(car, SingleTrackModel):
        try:   # the QSS profile of the same car on the minimum-curvature line
            v_ref = qss_reference(car, track, lines)
            reference = "qss"
        except (ImportError, InerterError) as exc:
            if show:
                _progress.log(f"mloa: no QSS reference ({exc}); using eq. 6.39")
    inp: LapInputs = build_inputs(loop, track, st, lines=lines, v_ref=v_ref, road=road)
    if st.speed_driver.get("kd") == "auto":    # the tracker's feed-forward follows the reference
        loop = ClosedLoopCar(model, *_drivers(st, inp))
    K = inp.n_steps
    slip = _slip_limit(st, model, inp)
    if show:
        _progress.log(f"mloa: {K} RK4 steps, {inp.n_controls} control points, {inp.n_sections} sections; "
                      f"slip angles within {slip['slip_limit']:.3f} rad")

    use_jit = jit_available() if st.jit == "auto" else bool(st.jit)
    jit_status = "compiled" if use_jit else "off"
    try:
        step_pid = loop.step_function(pid=True, name="rk4_pid", jit=use_jit, jit_flags=st.jit_flags,
                                      jit_dir=jit_dir)
        step = loop.step_function(pid=False, jit=use_jit, jit_flags=st.jit_flags, jit_dir=jit_dir)
    except RuntimeError as exc:          # no working compiler: the interpreted functions are exact too
        if st.jit is True or st.jit_flags != MloaSettings.jit_flags:
            # asked for (jit: true, or flags of one's own): a failure is the config's, not a
            # missing compiler's; interpreting would run ~5x slower without a word
            raise InputError("the jit compilation failed (the compiler's message is above)",
                             field="mloa.jit_flags" if st.jit_flags != MloaSettings.jit_flags else "mloa.jit",
                             expected="flags the C compiler accepts, or jit: auto") from None
        if show:
            _progress.log(f"mloa: jit compilation failed ({str(exc).splitlines()[0]}); interpreting")
        jit_status = "failed, interpreted"
        step_pid, step = loop.step_function(pid=True, name="rk4_pid"), loop.step_function()

    timings = {"setup": time.perf_counter() - t_start}
    eps_default = inp.eps_initial
    p, m = inp.n_controls, inp.n_sections
    bar = _progress.progress if show else _quiet
    # a warm start the solver cannot bring back within the track on this car falls back to a
    # search of its own (second pass); the setup above (inputs, jit) is shared
    for warm_try in ([warm, None] if warm is not None else [None]):
        # -- initial guess: PID along the reference speed, eq. (6.39) ----------
        t_mark = time.perf_counter()
        started = "initial guess"
        inp.eps_initial = eps_default
        if warm_try is not None:
            try:
                u0, x0, t_pid, factor, eps0 = warm_guess(loop, inp, step_pid, warm_try,
                                                         allow_spin=st.solver == "windows")
                inp.eps_initial = eps0
                started = "warm"
            except AnalysisError as exc:     # this car spins on the base lap's controls
                if show:
                    _progress.log(f"mloa: {exc}; searching an initial guess instead")
        if started != "warm":
            u0, x0, t_pid, factor = initial_guess(loop, inp, step_pid, step, st)
        timings["initial_guess"] = time.perf_counter() - t_mark
        t_mark = time.perf_counter()
        # -- the NLP, eq. (6.42) ------------------------------------------------
        if st.speed_feedback:
            step_nlp, pn_nlp = step_pid, inp.pn_scaled_reference(factor)
        else:
            step_nlp, pn_nlp = step, inp.pn
        u_lim = st.offset_limit if st.speed_feedback else 1.0
        reset = (IDX["t"], len(x0) - 1) if st.speed_feedback else (IDX["t"],)   # (the PID integral)
        nlp = build_lap_nlp(inp, step_nlp, x0, pn_nlp, u0, u_lim, st.start_range, slip["slip_limit"],
                            line_reset=reset)
        # the bar counts recorded iterates: the start and one per sweep (windows) or iteration
        total = (st.max_sweeps + st.split_sweeps if st.solver == "windows" else st.max_iter) + 1
        timings["nlp_build"] = time.perf_counter() - t_mark
        t_mark = time.perf_counter()
        rep = None
        if started == "warm" and st.solver == "windows" and st.warm_whole_lap and st.polish_iter > 0:
            # the whole lap follows the set-up's optimum from the warm lap (mloa_polish); the
            # sweeps run only when it does not take the lap
            from inerter.solver.ocp.mloa_polish import warm_whole_lap

            left = st.time_limit - (time.perf_counter() - t_start) if st.time_limit > 0 else 0.0
            rep = warm_whole_lap(nlp, st, bar, time_left=left) if st.time_limit <= 0 or left > 0 else None
            timings["warm_whole_lap"] = time.perf_counter() - t_mark
            if rep is None and show:
                _progress.log("mloa: the whole lap from the warm start is not taken; sweeping the windows")
        if rep is None:
            with bar("mloa", total=total) as task:
                rep = NLP_SOLVERS[st.solver](nlp, st, task)
        timings["nlp_solve"] = time.perf_counter() - t_mark
        rec, y_sol = rep["recorder"], rep["y"]
        status = str(rep["return_status"])
        converged = bool(rep["success"])
        if y_sol is None:
            y_sol = nlp.y0
        lap_end, _, _, exc, fly = rep["evaluate"](y_sol)
        spun = not _states_finite(inp, rep.get("x_start", x0), y_sol, nlp.maps, pn_nlp, p + m)
        if started == "warm" and (spun or not (np.isfinite(lap_end) and exc <= 1e-3)):
            if show:
                why = "spins the car" if spun else "stays off the track"
                _progress.log(f"mloa: the warm start {why} ({status}); searching an initial guess instead")
            continue
        break
    polish_report = rep.get("whole_lap")
    x_chosen = rep.get("x_start", x0)
    time_left = st.time_limit - (time.perf_counter() - t_start) if st.time_limit > 0 else 0.0
    if st.solver == "windows" and polish_report is None and st.polish_iter > 0 and np.isfinite(lap_end) and (
            st.time_limit <= 0 or time_left > 0):
        # the whole lap from the sweeps' lap (mloa_polish): the windows stop where each window
        # is stationary, not the lap
        from inerter.solver.ocp.mloa_polish import polish, replaces

        t_mark = time.perf_counter()
        before = rep["evaluate"](y_sol)
        prep = polish(nlp, rep, y_sol, st, bar, time_left=time_left)
        after = prep["values"]
        improved = replaces(before, after, FLYING_TOL, bool(st.periodic_start and prep["success"]))
        fragile = improved and prep["fragile"]
        taken = improved and not fragile
        if fragile:
            status = (f"{status}; whole lap: its lap ({after[0]:.3f} s) spun the car from a start "
                      f"{st.spin_margin:g} m/s off, the sweeps' lap kept")
        elif taken:
            y_sol, converged = prep["y"], bool(prep["success"])
            if prep["x_start"] is not None:
                x_chosen = prep["x_start"]
            lap_end, exc, fly = after[0], after[3], after[4]
            status = f"{status}; whole lap: {prep['return_status']}"
            if len(prep["held"]):
                status += (f" ({len(prep['held'])} decisions held at the sweeps' values where its first lap "
                           f"spun the car from a start {st.spin_margin:g} m/s off)")
        elif prep["success"] and not len(prep["held"]) and (converged or rep.get("handed_over")):
            # the whole-lap solver's own test finds the sweeps' lap stationary (no descent from
            # it, or its stall test met without a better lap: Norisring and YasMarina, session
            # 18, 6 iterations); when the sweeps, too, stopped on their gain (tol or sweep_tol),
            # not on max_sweeps or the time, the lap is converged (not when the run that says so
            # held some of the sweeps' decisions: it is stationary in the others only)
            converged = True
            status = f"{status}; whole lap: stationary at the sweeps' lap ({prep['return_status']})"
        rec.history += [dict(h, iteration=rec.iterations + h["iteration"], stage="whole lap")
                        for h in prep["history"]]
        polish_report = {"taken": taken, "fragile": bool(fragile), "converged": bool(prep["success"]),
                         "from": "sweeps",
                         "status": str(prep["return_status"]), "iterations": int(prep["iterations"]),
                         "n_evaluations": int(prep["n_eval"]), "carries": int(prep["carries"]),
                         "held": int(len(prep["held"])),
                         "lap_before_s": float(before[0]), "lap_after_s": float(after[0])}
        timings["polish"] = time.perf_counter() - t_mark
        if show:
            verdict = "taken" if taken else "the sweeps' lap kept"
            _progress.log(f"mloa: whole lap {before[0]:.3f} -> {after[0]:.3f} s ({verdict}; "
                          f"{prep['return_status']})")
    if not (exc <= 1e-3 and fly <= FLYING_TOL):
        converged = False
    x_start = start_state(x_chosen, float(y_sol[p + m]))
    result = _result(loop, inp, x_start, y_sol[:p + m], step_nlp, st, pn_nlp, st.speed_feedback)
    after_sweeps = polish_report is not None and polish_report["from"] == "sweeps"   # (warm: in rep)
    extra_it = polish_report["iterations"] if after_sweeps else 0
    extra_ev = polish_report["n_evaluations"] if after_sweeps else 0
    result.update(converged=converged, message=status, iterations=rec.iterations + extra_it,
                  solve_time_s=time.perf_counter() - t_start, iterations_log=rec.history,
                  initial_guess_lap_time_s=t_pid, initial_guess_speed_scale=float(factor.min()),
                  reference_speed=reference, timings_s=timings, solver=st.solver,
                  start_speed_change=float(x_start[IDX["u"]] / x0[IDX["u"]] - 1.0),
                  settle_passes=int(rep.get("settle_passes", 0)), start_kept=int(rep.get("start_kept", 0)),
                  n_evaluations=int(rep.get("n_eval", 0)) + extra_ev,
                  restarts=int(rep.get("restarts", 0)), started_from=started,
                  slip_limit_rad=slip["slip_limit"], jit=jit_status,
                  solver_times_s=rep.get("solver_times_s", {}), windows=rep.get("windows", []),
                  polish=polish_report,
                  warm={"v_ref_s": inp.nodes, "v_ref": inp.v_ref_nodes, "factor": factor, "x0": x_start,
                        "control_s": inp.control_s, "u": y_sol[:p], "eps": y_sol[p:p + m],
                        "suspension": suspension_key(model)})
    hist = result.get("histories", {})
    # the lap-time car: the one given, or the one behind a given SingleTrackModel's parts (a model
    # built otherwise has no engine to report on)
    lap_car = getattr(model.parts, "car", None) if isinstance(car, SingleTrackModel) else car
    if "omega_r" in hist and "speed" in hist and hasattr(lap_car, "engine") and hasattr(lap_car, "gearbox"):
        # how often the engine sat at its rev limit: a cut or a fade chatters there at the
        # lap's step (docs/lts.md session 27), the hold does not
        from inerter.solver.ocp.mloa_vehicle import rev_limit_report

        rl = rev_limit_report(lap_car, hist["omega_r"], hist["speed"], st.shift_blend)
        result["rev_limit"] = rl
        if show and rl["limiter"] in ("cut", "fade") and rl["steps_at_limit"] > 0:
            _progress.log(f"mloa: the engine ran at its rev limit in {rl['steps_at_limit']} steps with "
                          f"the limiter's {rl['limiter']}, which chatters at the lap's step there "
                          "(engine.limiter_time is a governor that does not; docs/lts.md session 27)")
    if st.load_modes and np.isfinite(result["lap_time_s"]):
        # fig. 6-33's body and hub modes at the lap's states (lap_linear.lap_load_modes)
        from inerter.solver.ocp.lap_linear import lap_load_modes

        t_mark = time.perf_counter()
        result["load_modes"] = lap_load_modes(model, result["histories"])
        timings["load_modes"] = time.perf_counter() - t_mark
    if show:
        _progress.log(f"mloa: lap {result['lap_time_s']:.3f} s, converged={converged} ({status}), "
            f"{result['iterations']} iterations, {result['solve_time_s']:.1f} s")
    return result


def _states_finite(inp: LapInputs, x_chosen: np.ndarray, y: np.ndarray, maps: StepMaps, pn,
                   n_dec: int) -> bool:
    """Whether the lap of decision ``y`` from start ``x_chosen`` keeps every state finite
    (simulated with the NLP's own step maps ``maps``, which are built already).

    The lap evaluators' time and track excess can stay finite after a spin (casadi's ``fmax``
    passes over NaN, and the time integrates ``1 / max(u, u_min)``): on the hairpin, a lap warm
    from the base lap on an ISO C road reported 29.93 s with 3699 of its nodes NaN and the car
    rolling backwards at -12 m/s.  The states are what :func:`_result` reports, so they decide."""
    p = inp.n_controls
    x_start = start_state(x_chosen, float(y[n_dec]))
    X = np.asarray(maps(x_start, pn, inp.pd_numeric(y[:p], y[p:n_dec]), inp.h))
    return bool(np.all(np.isfinite(X)))


def _result(loop: ClosedLoopCar, inp: LapInputs, x0: np.ndarray, y: np.ndarray, step, st, pn, pid) -> dict:
    """Simulate the decision ``y`` and collect lap time, constraints and histories."""
    p = inp.n_controls
    u, eps = y[:p], y[p:]
    pd = inp.pd_numeric(u, eps)
    X = StepMaps(step)(x0, pn, pd, inp.h)
    X = np.column_stack([x0, X])
    # outputs at the nodes: start-of-step inputs, plus the end of the last step
    G = loop.output_function(pid=pid).map(inp.n_steps + 1)
    pn_nodes = np.column_stack([pn[:loop.layout.n_num, :], pn[-loop.layout.n_num:, -1]])
    pd_nodes = np.column_stack([pd[:loop.layout.n_dec, :], pd[-loop.layout.n_dec:, -1]])
    Y = np.asarray(G(X, pn_nodes, pd_nodes))
    n = X[IDX["n"]]
    # how far the car's side (the CoG + track_margin) goes past the nearer edge [m]; < 0 inside
    excess = np.maximum(n - inp.w_left_lim_all, -n - inp.w_right_lim_all)
    hist = {name: X[i] for i, name in enumerate(loop.model.state_names())}
    if loop.n_driver:   # the steering's line-holding integral [m s]
        hist["steer_integral"] = X[loop.n_model]
    if pid:
        hist["pid_integral"] = X[-1]
    hist["zr_f"], hist["zr_r"] = pn_nodes[1], pn_nodes[3]     # road under the wheels [m]
    hist["dzr_f"], hist["dzr_r"] = pn_nodes[2], pn_nodes[4]   # and its slope dz/ds [-]
    hist.update({name: Y[i] for i, name in enumerate(OUTPUT_NAMES)})
    hist.update(inp.extra_histories(loop.model, X, Y))
    lap = float(X[IDX["t"], -1]) if np.all(np.isfinite(X)) else float("nan")   # (a spun lap: no lap time)
    rms = float(np.sqrt(np.sum(inp.h * (n[1:] - Y[OUTPUT_NAMES.index("n_target"), 1:]) ** 2)
                        / np.sum(inp.h)))
    return {"method": "mloa", "lap_time_s": lap, "cost": st.q1 * lap + st.q2 * rms,
            "rms_deviation_m": rms, "max_track_excess_m": float(excess.max()),
            "within_track": bool(excess.max() <= 1e-6), "sections": inp.section_bounds.tolist(),
            "eps": eps.tolist(), "control_s": inp.control_s.tolist(), "u_tb": u.tolist(),
            "u_tb_is_offset": bool(pid),
            "s": inp.nodes, "histories": hist, "n_steps": inp.n_steps}
