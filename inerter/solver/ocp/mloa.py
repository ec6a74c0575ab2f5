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

Public entry: :func:`solve_mloa`.
"""

from __future__ import annotations

import contextlib
import gc
import tempfile
import time
from dataclasses import dataclass, field, fields

import casadi as ca
import numpy as np

from inerter import progress as _progress
from inerter.errors import AnalysisError, InerterError, InputError
from inerter.model.vehicle.driver import (
    PEDAL_DRIVERS,
    SPEED_DRIVERS,
    STEERING_DRIVERS,
    make_driver,
)
from inerter.model.vehicle.dynamics import IDX, SingleTrackModel, static_state
from inerter.solver.ocp.mloa_inputs import LapInputs, build_inputs, default_lines, qss_reference
from inerter.solver.ocp.mloa_sim import OUTPUT_NAMES, ClosedLoopCar, jit_available


def _jit_option(node, default):
    raw = node.raw("jit", default)
    if raw == "auto" or isinstance(raw, bool):
        return raw
    raise node.error("jit", f"got {raw!r}", expected="true, false or auto")


@dataclass
class MloaSettings:
    """Settings of the MLOA (defaults: Table 6-1 where it gives them).

    Attributes
    ----------
    f_max : float
        Highest ride frequency to resolve [Hz] (thesis: 0.5-40 Hz).
    steps_per_cycle : float
        RK4 steps per period of ``f_max``; the time step is
        ``1 / (f_max * steps_per_cycle)`` and the distance step follows the
        reference speed (see :func:`mloa_grid.integration_grid`), capped by the
        RK4 stability step (``stability_safety``).  Default 4: with the
        thesis suspension the stability cap at safety 0.5 (~4.5 steps per
        40 Hz period) binds at every speed anyway; against a 32-step reference
        the lap time agrees to < 1e-4 % and the road-to-tyre-load |H| to ~3 %
        rms below 30 Hz, ~10 % rms at 30-40 Hz (8 steps: ~1.6 % and ~2.4 %, at
        1.8x the steps and solve time).
    ds_min, ds_max : float
        Bounds of the distance step [m].
    spacing_min, spacing_max : float
        Control-point spacing [m] (Table 6-1: 8-80 m).
    section_min : float
        Shortest racing-line section [m] (when sections come from the lines' crossings).
    section_transition : float
        Length of the weight ramp between sections [m].
    line_clearance : float
        Level-1 lines keep ``track_margin + line_clearance`` from the boundaries [m]:
        room for the driver's tracking error inside the track-limit constraint.
    eps_initial : float
        Initial racing-line weight of every section (0 = minimum curvature).
    q1 : float
        Weight of the lap time [1/s], eq. (6.41).
    q2 : float
        Weight of the RMS line deviation [1/m], eq. (6.41).
    track_margin : float
        Distance kept from each boundary by the CoG [m] (half the car's width).
    ks_rho : float
        Sharpness of the smooth max of the track-limit constraint [1/m].
    max_iter, tol : int, float
        Stopping criteria (Table 6-1: 100, 1e-6).
    time_limit : float
        Wall-clock limit of the NLP solve [s] (0: none); the best lap so far is
        returned, ``converged=False``.
    lateral_acc, v_max : float
        Eq. (6.39) reference when no QSS profile is given [m/s^2], [m/s].
    steering, pedal, speed_driver : dict
        Driver parameters (name in ``"model"``).
    min_relaxation : float
        Floor of the tyre relaxation lengths [m] (near lift-off they vanish).
    residualise_above : float
        Suspension-network modes faster than this are residualised [1/s]
        (default 10 x 2 pi x 40 Hz; see ``dynamics.residualise``).
    stability_safety : float
        Fraction of the linearised RK4 stability step used (the car's modes stiffen
        away from straight running: 0.5 keeps a margin).
    speed_feedback : bool
        True: the control points are offsets added to the speed-tracking (PID)
        driver's pedal, which stays in the loop during the optimisation (its
        reference is the initial guess's); a closed longitudinal loop, like the
        yaw-rate feedback, keeps the single-shooting lap stable and the NLP
        starts exactly at the clean PID lap.  False: the thesis's open-loop
        pedal points (fitted to the PID run for the initial guess).
    contact_length : float
        The road is averaged over this length [m] (the tyre envelops shorter
        unevenness; a formula slick's contact patch is ~0.15-0.25 m long).
    offset_limit : float
        Bound on the pedal offsets of the speed-feedback transcription (2: an
        offset can override the tracker's full throttle or brake).
    guess_attempts, guess_backoff : int, float
        Initial guess: tries, and the factor on the reference speed before the
        first point where a try leaves the track.
    jit : bool or "auto"
        Compile the RK4 step to C (about 4x faster gradients); ``"auto"`` when a C
        compiler is found.
    jit_flags : str
        C compiler flags of the jit (-O0: fast compilation of the derivative code).
    """

    f_max: float = 40.0
    steps_per_cycle: float = 4.0
    ds_min: float = 0.05
    ds_max: float = 0.5
    spacing_min: float = 8.0
    spacing_max: float = 80.0
    section_min: float = 150.0
    section_transition: float = 30.0
    line_clearance: float = 0.5
    eps_initial: float = 0.2
    q1: float = 1.0
    q2: float = 0.5
    track_margin: float = 1.0
    ks_rho: float = 20.0
    max_iter: int = 100
    time_limit: float = 0.0
    tol: float = 1e-6
    lateral_acc: float = 25.0
    v_max: float = 90.0
    steering: dict = field(default_factory=lambda: {"model": "preview"})
    pedal: dict = field(default_factory=lambda: {"model": "yaw-feedback"})
    speed_driver: dict = field(default_factory=lambda: {"model": "pid"})
    min_relaxation: float = 0.1
    residualise_above: float = 2513.0
    stability_safety: float = 0.5
    contact_length: float = 0.2
    guess_attempts: int = 12
    speed_feedback: bool = True
    offset_limit: float = 2.0
    guess_backoff: float = 0.93
    jit: bool | str = "auto"
    jit_flags: str = "-O0"

    @classmethod
    def from_mapping(cls, data: dict, file: str = "<settings>") -> MloaSettings:
        """Settings from a plain mapping; unknown keys are an InputError."""
        names = {f.name: f for f in fields(cls)}
        kw = {}
        for k, v in (data or {}).items():
            if k not in names:
                raise InputError("unknown key", file=file, field=f"mloa.{k}",
                                 expected="one of " + ", ".join(sorted(names)))
            kw[k] = v
        return cls(**kw)

    @classmethod
    def from_config(cls, node) -> MloaSettings:
        """Settings from a ConfigNode (unit strings accepted, ranges checked)."""
        d = cls()
        kw = dict(
            f_max=node.quantity("f_max", "Hz", d.f_max, min=1.0, max=500.0),
            steps_per_cycle=node.quantity("steps_per_cycle", "1", d.steps_per_cycle, min=2.0, max=100.0),
            ds_min=node.quantity("ds_min", "m", d.ds_min, min=1e-3, max=5.0),
            ds_max=node.quantity("ds_max", "m", d.ds_max, min=1e-3, max=5.0),
            spacing_min=node.quantity("spacing_min", "m", d.spacing_min, min=1.0),
            spacing_max=node.quantity("spacing_max", "m", d.spacing_max, min=1.0),
            section_min=node.quantity("section_min", "m", d.section_min, min=1.0),
            section_transition=node.quantity("section_transition", "m", d.section_transition, min=0.1),
            line_clearance=node.quantity("line_clearance", "m", d.line_clearance, min=0.0),
            eps_initial=node.quantity("eps_initial", "1", d.eps_initial, min=0.0, max=1.0),
            q1=node.quantity("q1", "1/s", d.q1, min=0.0),
            q2=node.quantity("q2", "1/m", d.q2, min=0.0),
            track_margin=node.quantity("track_margin", "m", d.track_margin, min=0.0),
            ks_rho=node.quantity("ks_rho", "1/m", d.ks_rho, min=0.1),
            max_iter=node.integer("max_iter", d.max_iter, min=0),
            time_limit=node.quantity("time_limit", "s", d.time_limit, min=0.0),
            tol=node.quantity("tol", "1", d.tol, min=1e-12, max=1.0),
            lateral_acc=node.quantity("lateral_acc", "m/s^2", d.lateral_acc, min=1.0),
            v_max=node.quantity("v_max", "m/s", d.v_max, min=1.0),
            min_relaxation=node.quantity("min_relaxation", "m", d.min_relaxation, min=1e-3),
            residualise_above=node.quantity("residualise_above", "1/s", d.residualise_above, min=1.0),
            stability_safety=node.quantity("stability_safety", "1", d.stability_safety, min=0.05, max=1.0),
            contact_length=node.quantity("contact_length", "m", d.contact_length, min=0.0),
            speed_feedback=node.boolean("speed_feedback", d.speed_feedback),
            offset_limit=node.quantity("offset_limit", "1", d.offset_limit, min=0.01, max=2.0),
            guess_attempts=node.integer("guess_attempts", d.guess_attempts, min=1, max=50),
            guess_backoff=node.quantity("guess_backoff", "1", d.guess_backoff, min=0.5, max=0.999),
            jit=_jit_option(node, d.jit),
            jit_flags=node.string("jit_flags", d.jit_flags),
        )
        for name in ("steering", "pedal", "speed_driver"):
            kw[name] = dict(node.raw(name, getattr(d, name)))
        node.done()
        if kw["ds_min"] > kw["ds_max"]:
            raise node.error("ds_min", "larger than ds_max", expected=f"<= {kw['ds_max']:g} m")
        if kw["spacing_min"] > kw["spacing_max"]:
            raise node.error("spacing_min", "larger than spacing_max", expected=f"<= {kw['spacing_max']:g} m")
        return cls(**kw)

    @property
    def dt(self) -> float:
        """Target RK4 time step [s]."""
        return 1.0 / (self.f_max * self.steps_per_cycle)


def _drivers(st: MloaSettings):
    def build(registry, spec):
        spec = dict(spec)
        name = spec.pop("model")
        for k, v in spec.items():
            if isinstance(v, list):
                spec[k] = tuple(v)
        try:
            return make_driver(registry, name, **spec)
        except TypeError as exc:
            raise InputError(str(exc), field=f"mloa.{name}") from None
    return (build(STEERING_DRIVERS, st.steering), build(PEDAL_DRIVERS, st.pedal),
            build(SPEED_DRIVERS, st.speed_driver))


@contextlib.contextmanager
def _quiet(description: str, total=None):
    """A progress context that shows nothing (``progress=False``)."""
    class _T:
        def advance(self, *a, **k):
            pass
    yield _T()


class _Recorder(ca.Callback):
    """IPOPT iteration callback: progress line and the best feasible iterate.

    The NLP's variables are the design ``y`` (the first ``n_design``) and the
    epigraph variable; ``evaluate(y) -> (lap, rms, cost)``; an iterate is
    feasible when the design constraints (the first ``n_design_g`` of g) hold.
    """

    def __init__(self, nx: int, ng: int, evaluate, task, n_design: int, n_design_g: int) -> None:
        ca.Callback.__init__(self)
        self.nx, self.ng = nx, ng
        self.n_design, self.n_design_g = n_design, n_design_g
        self.evaluate, self.task = evaluate, task
        self.iterations = 0
        self.best: tuple[float, np.ndarray] | None = None
        self.last: np.ndarray | None = None
        self.history: list[dict] = []
        self.construct("mloa_iter", {})

    def get_n_in(self):
        return ca.nlpsol_n_out()

    def get_n_out(self):
        return 1

    def get_name_in(self, i):
        return ca.nlpsol_out(i)

    def get_name_out(self, i):
        return "ret"

    def get_sparsity_in(self, i):
        n = ca.nlpsol_out(i)
        if n == "f":
            return ca.Sparsity.scalar()
        if n in ("x", "lam_x"):
            return ca.Sparsity.dense(self.nx)
        if n in ("g", "lam_g"):
            return ca.Sparsity.dense(self.ng)
        return ca.Sparsity(0, 0)

    def eval(self, arg):
        y = np.asarray(arg[0]).ravel()[:self.n_design].copy()
        g = np.asarray(arg[2]).ravel()[:self.n_design_g]
        lap, rms, f = self.evaluate(y)
        feasible = bool(np.all(g <= 1e-3))
        self.history.append({"iteration": self.iterations, "cost": f, "lap_time_s": lap,
                             "rms_deviation_m": rms, "feasible": feasible})
        if feasible and (self.best is None or f < self.best[0]):
            self.best = (f, y)
        self.last = y
        self.iterations += 1
        self.task.advance(1, description=f"mloa it {self.iterations}: cost {f:.4f}, lap {lap:.3f} s")
        return [0]


def _initial_guess(loop, inp: LapInputs, step_pid, step, st: MloaSettings):
    """Initial controls from the PID run along the reference speed (eq. 6.39, fig. 6-19).

    The PID run is flying (started from the end state of a first pass); its
    pedal is fitted on the control grid and replayed open loop, which is what
    the NLP starts from.  Where that lap leaves the track or spins, the
    reference is lowered by ``1 - guess_backoff`` over the 200 m before and
    30 m after the first point off the track, and all is repeated, up to
    ``guess_attempts`` times; the best attempt (within the limits, else the
    one that stays on the track longest) is returned.

    Returns
    -------
    u0 : array (p,)
        Control points.
    x0 : array (nx,) or (nx + 1,)
        State at s = 0 (with the PID integral when ``speed_feedback``).
    t_pid : float
        Lap time of the PID run [s].
    factor : array (K + 1,)
        Factor applied to the reference speed at the nodes.
    """
    model = loop.model
    sim_pid = step_pid.mapaccum(inp.n_steps)
    sim = step.mapaccum(inp.n_steps)
    pd_line = inp.pd_numeric(np.zeros(inp.n_controls), inp.eps_initial)
    s_nodes = inp.nodes
    L = float(s_nodes[-1])
    factor = np.ones_like(s_nodes)
    best = None

    def first_off(X):
        n = X[IDX["n"]]
        bad = ~np.isfinite(X).all(axis=0)
        with np.errstate(invalid="ignore"):
            bad |= np.maximum(n - inp.w_left_lim, -n - inp.w_right_lim) > 0.0
        k = np.flatnonzero(bad)
        return None if len(k) == 0 else float(s_nodes[k[0] + 1])

    fly = None   # flying start of the previous try when its speed change left the lap's end alone
    for _ in range(max(st.guess_attempts, 1)):
        pn = inp.pn_scaled_reference(factor)
        X = None
        if fly is not None:     # one pass from the previous try's end state (saves a lap per retry)
            x = fly
            X = np.asarray(sim_pid(x, pn, pd_line, inp.h))
            if not np.all(np.isfinite(X)):
                X = None
        if X is None:           # a first pass from the static state, then the flying lap
            x1 = np.append(static_state(model, float(inp.v_ref_nodes[0] * factor[0])), 0.0)
            X1 = np.asarray(sim_pid(x1, pn, pd_line, inp.h))
            X, x = X1, x1
            if np.all(np.isfinite(X1)):
                x = X1[:, -1].copy()
                x[IDX["t"]] = 0.0
                x[-1] = 0.0
                X = np.asarray(sim_pid(x, pn, pd_line, inp.h))
                if not np.all(np.isfinite(X)):
                    X, x = X1, x1
        off = first_off(X)
        if st.speed_feedback:   # the NLP starts at this very lap (zero pedal offsets)
            score = (0, 0.0) if off is None else (1, -off)
            if np.all(np.isfinite(X)) and (best is None or score < best[0]):
                best = (score, np.zeros(inp.n_controls), x.copy(), float(X[IDX["t"], -1]), factor.copy())
            if off is None:
                break
        elif off is None:       # the PID lap is clean: replay its fitted pedal open loop
            u0 = inp.controls_from_history(loop, X, loop.speed_driver, factor)
            x0 = x[:model.n_states].copy()
            X_ol = np.asarray(sim(x0, inp.pn, inp.pd_numeric(u0, inp.eps_initial), inp.h))
            off = first_off(X_ol)
            score = (0, 0.0) if off is None else (1, -off)
            if best is None or score < best[0]:
                best = (score, u0, x0, float(X[IDX["t"], -1]), factor.copy())
            if off is None:
                break
        d = np.mod(off - s_nodes, L)           # distance back from the trouble spot
        window = (d <= 200.0) | (np.mod(s_nodes - off, L) <= 30.0)
        factor = np.where(window, factor * st.guess_backoff, factor)
        fly = None
        if np.all(np.isfinite(X)) and not np.any(window & ((s_nodes > L - 300.0) | (s_nodes < 30.0))):
            fly = X[:, -1].copy()
            fly[IDX["t"]] = 0.0
            fly[-1] = 0.0
    if best is None:
        raise AnalysisError("no initial guess: the PID run left the track at every reference speed tried",
                            expected=f"more guess_attempts than {st.guess_attempts} or a lower reference")
    return best[1], best[2], best[3], best[4]


def solve_mloa(car, track, settings=None, ride=None, road=None, progress: bool = True, *,
               lines: dict | None = None, v_ref: tuple[np.ndarray, np.ndarray] | None = None) -> dict:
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

    Returns
    -------
    dict
        ``lap_time_s, converged, method, iterations, solve_time_s, message,
        cost, rms_deviation_m, max_track_excess_m, sections, eps,
        control_s, u_tb, s`` and ``histories`` (states and signals along the
        lap, :data:`OUTPUT_NAMES`), ``iterations_log``.
    """
    with tempfile.TemporaryDirectory(prefix="inerter_mloa_jit_") as jit_dir:
        result = _solve_mloa(car, track, settings, ride, road, progress, lines, v_ref, jit_dir)
        gc.collect()   # the jit'ed Functions are gone (and their files deleted) before the directory
    return result


def _solve_mloa(car, track, settings, ride, road, progress, lines, v_ref, jit_dir) -> dict:
    """:func:`solve_mloa` with the jit's files in ``jit_dir``."""
    show = bool(progress)
    t_start = time.perf_counter()
    st = settings if isinstance(settings, MloaSettings) else MloaSettings.from_mapping(settings or {})
    if isinstance(car, SingleTrackModel):
        model = car
    else:
        from inerter.solver.ocp.mloa_vehicle import model_from_car
        model = model_from_car(car, ride=ride, min_relaxation=st.min_relaxation,
                               residualise_above=st.residualise_above)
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
    K = inp.n_steps
    if show:
        _progress.log(f"mloa: {K} RK4 steps, {inp.n_controls} control points, {inp.n_sections} sections")

    use_jit = jit_available() if st.jit == "auto" else bool(st.jit)
    try:
        step_pid = loop.step_function(pid=True, name="rk4_pid", jit=use_jit, jit_flags=st.jit_flags,
                                      jit_dir=jit_dir)
        step = loop.step_function(pid=False, jit=use_jit, jit_flags=st.jit_flags, jit_dir=jit_dir)
    except RuntimeError as exc:          # no working compiler: the interpreted functions are exact too
        if show:
            _progress.log(f"mloa: jit compilation failed ({str(exc).splitlines()[0]}); interpreting")
        step_pid, step = loop.step_function(pid=True, name="rk4_pid"), loop.step_function()

    timings = {"setup": time.perf_counter() - t_start}
    # -- initial guess: PID along the reference speed, eq. (6.39) --------------
    t_mark = time.perf_counter()
    u0, x0, t_pid, factor = _initial_guess(loop, inp, step_pid, step, st)

    timings["initial_guess"] = time.perf_counter() - t_mark
    t_mark = time.perf_counter()
    # -- the NLP, eq. (6.42) ----------------------------------------------------
    p, m = inp.n_controls, inp.n_sections
    Y = ca.MX.sym("y", p + m)
    PD = inp.pd_symbolic(Y[:p], Y[p:])
    if st.speed_feedback:
        step, pn_nlp = step_pid, inp.pn_scaled_reference(factor)
    else:
        pn_nlp = inp.pn
    sim = step.mapaccum(K)
    X = sim(ca.DM(x0), ca.DM(pn_nlp), PD, ca.DM(inp.h).T)
    lap_time = X[IDX["t"], -1]
    n_nodes = X[IDX["n"], :].T
    n_target = inp.target_nodes(Y[p:])
    dev = n_nodes - n_target
    rms = ca.sqrt(ca.sum1(ca.DM(inp.h) * dev ** 2) / float(np.sum(inp.h)) + 1e-12)   # eq. (6.40)
    cost = st.q1 * lap_time + st.q2 * rms                                            # eq. (6.41)
    gl = ca.vertcat(n_nodes - ca.DM(inp.w_left_lim), -n_nodes - ca.DM(inp.w_right_lim))
    gmax = ca.mmax(gl)
    ks = gmax + ca.log(ca.sum1(ca.exp(st.ks_rho * (gl - gmax)))) / st.ks_rho
    flying = x0[IDX["u"]] - X[IDX["u"], -1]
    g = ca.vertcat(ks, flying)
    evaluate = ca.Function("lap_eval", [Y], [lap_time, rms, cost])
    # epigraph form: min z s.t. cost(y) <= z.  IPOPT evaluates f, g, grad f and jac g in
    # separate calls, each re-simulating the lap; with the cost among the constraints the
    # objective and its gradient are free, and one simulation + 3 adjoint sweeps (jac g) serve
    # what took two simulations and 3 adjoint sweeps (measured 35-40 % of the solve time).
    Z = ca.MX.sym("z")
    W = ca.vertcat(Y, Z)
    g_nlp = ca.vertcat(g, cost - Z)

    y0 = np.concatenate([u0, inp.eps_initial])
    cost0 = float(evaluate(y0)[2])
    w0 = np.append(y0, cost0 if np.isfinite(cost0) else 0.0)
    u_lim = st.offset_limit if st.speed_feedback else 1.0
    lbx = np.concatenate([-u_lim * np.ones(p), np.zeros(m), [-np.inf]])
    ubx = np.concatenate([u_lim * np.ones(p), np.ones(m), [np.inf]])
    bar = _progress.progress if show else _quiet
    with bar("mloa", total=st.max_iter + 1) as task:
        rec = _Recorder(p + m + 1, 3, lambda y: tuple(float(v) for v in evaluate(y)), task,
                        n_design=p + m, n_design_g=2)
        ipopt = {"hessian_approximation": "limited-memory", "max_iter": int(st.max_iter),
                 "tol": float(st.tol), "acceptable_tol": max(float(st.tol) * 100, 1e-4),
                 "acceptable_iter": 5, "print_level": 0, "sb": "yes",
                 "limited_memory_max_history": 20, "mu_strategy": "adaptive",
                 "nlp_scaling_method": "gradient-based"}
        if st.time_limit > 0:
            ipopt["max_wall_time"] = float(st.time_limit)
        solver = ca.nlpsol("mloa", "ipopt", {"x": W, "f": Z, "g": g_nlp},
                           {"ipopt": ipopt, "print_time": False, "iteration_callback": rec,
                            # line-search trials that spin the car evaluate to NaN; IPOPT rejects
                            # them (backtracking) but casadi would print a warning for each one
                            "show_eval_warnings": False,
                            "iteration_callback_ignore_errors": False})
        timings["nlp_build"] = time.perf_counter() - t_mark
        t_mark = time.perf_counter()
        try:
            sol = solver(x0=w0, lbx=lbx, ubx=ubx, lbg=-np.inf, ubg=0.0)
            y_sol = np.asarray(sol["x"]).ravel()[:p + m]
            stats = solver.stats()
        except RuntimeError as exc:
            stats = {"success": False, "return_status": f"solver error: {exc}"}
            y_sol = rec.last if rec.last is not None else y0
    timings["nlp_solve"] = time.perf_counter() - t_mark
    status = str(stats.get("return_status", ""))
    converged = bool(stats.get("success", False)) or status == "Solved_To_Acceptable_Level"
    g_sol = np.asarray(ca.Function("gfun", [Y], [g])(y_sol)).ravel()
    if not (converged and np.all(g_sol <= 1e-3)):
        converged = False
        if rec.best is not None:
            y_sol = rec.best[1]
    result = _result(loop, inp, x0, y_sol, step, st, pn_nlp, st.speed_feedback)
    result.update(converged=converged, message=status, iterations=rec.iterations,
                  solve_time_s=time.perf_counter() - t_start, iterations_log=rec.history,
                  initial_guess_lap_time_s=t_pid, initial_guess_speed_scale=float(factor.min()),
                  reference_speed=reference, timings_s=timings,
                  solver_times_s={k[len("t_wall_"):]: float(v) for k, v in stats.items()
                                  if k.startswith("t_wall_") and isinstance(v, (int, float))})
    if show:
        _progress.log(f"mloa: lap {result['lap_time_s']:.3f} s, converged={converged} ({status}), "
            f"{rec.iterations} iterations, {result['solve_time_s']:.1f} s")
    return result


def _result(loop: ClosedLoopCar, inp: LapInputs, x0: np.ndarray, y: np.ndarray, step, st, pn, pid) -> dict:
    """Simulate the decision ``y`` and collect lap time, constraints and histories."""
    p = inp.n_controls
    u, eps = y[:p], y[p:]
    pd = inp.pd_numeric(u, eps)
    X = np.asarray(step.mapaccum(inp.n_steps)(x0, pn, pd, inp.h))
    X = np.column_stack([x0, X])
    # outputs at the nodes: start-of-step inputs, plus the end of the last step
    G = loop.output_function(pid=pid).map(inp.n_steps + 1)
    pn_nodes = np.column_stack([pn[:loop.layout.n_num, :], pn[-loop.layout.n_num:, -1]])
    pd_nodes = np.column_stack([pd[:loop.layout.n_dec, :], pd[-loop.layout.n_dec:, -1]])
    Y = np.asarray(G(X, pn_nodes, pd_nodes))
    n = X[IDX["n"]]
    excess = np.maximum(n - inp.w_left_lim_all, -n - inp.w_right_lim_all)
    hist = {name: X[i] for i, name in enumerate(loop.model.state_names())}
    if pid:
        hist["pid_integral"] = X[-1]
    hist["zr_f"], hist["zr_r"] = pn_nodes[1], pn_nodes[3]     # road under the wheels [m]
    hist.update({name: Y[i] for i, name in enumerate(OUTPUT_NAMES)})
    hist.update(inp.extra_histories(loop.model, X, Y))
    lap = float(X[IDX["t"], -1])
    rms = float(np.sqrt(np.sum(inp.h * (n[1:] - Y[OUTPUT_NAMES.index("n_target"), 1:]) ** 2)
                        / np.sum(inp.h)))
    return {"method": "mloa", "lap_time_s": lap, "cost": st.q1 * lap + st.q2 * rms,
            "rms_deviation_m": rms, "max_track_excess_m": float(excess.max() + st.track_margin),
            "within_track": bool(excess.max() <= 1e-6), "sections": inp.section_bounds.tolist(),
            "eps": eps.tolist(), "control_s": inp.control_s.tolist(), "u_tb": u.tolist(),
            "u_tb_is_offset": bool(pid),
            "s": inp.nodes, "histories": hist, "n_steps": inp.n_steps}
