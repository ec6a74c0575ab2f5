"""The MLOA's nonlinear programme, eq. (6.40)-(6.42), and the solvers that solve it.

The lap is one casadi expression of the decision vector ``y = (u, eps, sigma_0)``:
control points ``u`` (throttle/brake, or offsets on the speed-tracking pedal),
one racing-line weight ``eps`` per section, and the relative start speed
``sigma_0`` (the lap is flying: it must end at least as fast as it started, so
the start speed is a decision and not the initial guess's).  Its pieces:

``lap``       the lap time [s] (the time state at the end of the RK4 map)
``rms``       the RMS deviation from the blended target line [m], eq. (6.40)
``excess``    the signed distance past each track limit at every node [m] (> 0: off)
``flying``    start speed minus end speed [m/s] (<= 0: a flying lap)

Solvers (registry :data:`NLP_SOLVERS`, chosen by ``MloaSettings.solver``):

``lbfgsb`` (default)
    Exterior penalty, L-BFGS-B.  The cost is ``q1 lap + q2 rms`` (eq. 6.41)
    plus ``W sum_k h_k softplus(excess_k + margin)^2`` over every node and a
    penalty on ``flying > 0``.  Every node's penalty acts on its own, so each
    corner sees its own track limit (a single aggregated constraint only sees
    the worst corner, and the others run into spins); the problem is bound
    constrained and one simulation plus one adjoint sweep give the cost and its
    exact gradient.  ``margin`` keeps the optimum inside the real limits (the
    penalty's equilibrium violation is ~1e-4 m at the default weight).
``ipopt``
    The thesis's constrained form: ``min z`` s.t. ``q1 lap + q2 rms <= z``, a
    Kreisselmeier-Steinhauser smooth max of the excesses ``<= 0`` and
    ``flying <= 0`` (epigraph form: one simulation and three adjoint sweeps per
    iteration), IPOPT with a limited-memory Hessian.

Both report every iteration (cost, lap time, RMS deviation, feasibility) to a
:class:`Recorder` and return the best feasible iterate when they stop early.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass

import casadi as ca
import numpy as np

from inerter.model.vehicle.dynamics import IDX
from inerter.solver.ocp.mloa_sim import StepMaps

#: a lap counts as flying when it ends at most this much slower than it started [m/s]
#: (0.1 m/s at the line changes the lap time by about a millisecond)
FLYING_TOL = 0.1

#: states scaled with the start speed (the rest of the flying start state is kept)
SPEED_STATES = ("u", "v", "r", "omega_f", "omega_r")


@dataclass
class LapNlp:
    """The lap as expressions of the decision vector (see module docstring)."""

    y: ca.MX                 # decision vector (p + m + 1)
    lap: ca.MX
    rms: ca.MX
    excess: ca.MX            # (2K,) [m]
    h2: np.ndarray           # (2K,) node weights (the steps) of ``excess``
    flying: ca.MX
    y0: np.ndarray
    lb: np.ndarray
    ub: np.ndarray
    n_design: int            # p + m + 1
    # what a solver needs to rebuild parts of the lap (``solver: windows``)
    inp: object = None       # LapInputs
    step: ca.Function | None = None
    maps: object = None      # StepMaps of ``step``
    pn: np.ndarray | None = None
    x_start: np.ndarray | None = None
    slip_limit: float = 0.0  # bound on the slip angles in the window NLPs [rad] (0: none)
    # parameters of the expressions (a window's start state and fixed decisions) and the
    # solvers' Functions built from them, kept for the next solve with other values
    p: ca.MX | None = None
    p_value: ca.DM | np.ndarray | None = None
    memo: dict | None = None
    x_end: ca.MX | None = None   # the state at the end of the lap (whole-lap expressions only)
    line_reset: tuple = ()       # state entries that restart at the line (time, PID integral)

    def params(self) -> tuple[ca.MX, ca.DM]:
        """The parameter symbol and its value (empty without parameters)."""
        if self.p is None:
            return ca.MX.sym("p", 0), ca.DM.zeros(0)
        return self.p, ca.DM(self.p_value)

    def function(self, key, build: Callable) -> ca.Function:
        """``build()`` once per ``key`` for these expressions (every time without a memo)."""
        if self.memo is None:
            return build()
        if key not in self.memo:
            self.memo[key] = build()
        return self.memo[key]


def start_state(x0, sigma0):
    """``x0`` with its speeds (:data:`SPEED_STATES`) scaled by ``1 + sigma0`` (numpy or casadi)."""
    symbolic = isinstance(x0, (ca.MX, ca.SX))
    if not symbolic:
        x0 = np.asarray(x0, float)
    scale = np.zeros(x0.shape[0])
    for name in SPEED_STATES:
        scale[IDX[name]] = 1.0
    if symbolic or isinstance(sigma0, (ca.MX, ca.SX)):
        return (x0 if symbolic else ca.DM(x0)) * (1 + sigma0 * ca.DM(scale))
    return x0 * (1.0 + float(sigma0) * scale)


def build_lap_nlp(inp, step: ca.Function, x0: np.ndarray, pn: np.ndarray, u0: np.ndarray,
                  u_lim: float, start_range: float, slip_limit: float = 0.0,
                  line_reset=None) -> LapNlp:
    """The lap's expressions for RK4 step ``step`` from the flying start ``x0``.

    Parameters
    ----------
    inp : LapInputs
    step : casadi Function
        One RK4 step ``(x, pn, pd, h) -> x_next``.
    x0 : array
        Flying start state of the initial guess.
    pn : array
        Numeric per-step inputs.
    u0 : array (p,)
        Initial control points.
    u_lim : float
        Bound on the control points.
    start_range : float
        Bound on the relative start-speed change ``|sigma_0|`` (0: the start is fixed).
    slip_limit : float
        Bound on both axles' slip angles [rad] that the window NLPs add to the track limits
        (:class:`mloa_windows.WindowProblem`; 0: none).
    line_reset : sequence of int, optional
        State entries that restart at 0 at the line (default: the time; with the speed
        tracker in the loop also its integral, the last entry): a periodic start
        (:mod:`.mloa_periodic`) takes the rest from the lap's end.
    """
    p, m = inp.n_controls, inp.n_sections
    Y = ca.MX.sym("y", p + m + 1)
    PD = inp.pd_symbolic(Y[:p], Y[p:p + m])
    x0 = np.asarray(x0, float)
    Xs = ca.MX.sym("x_start", len(x0))     # the flying start: a parameter (``solver: windows``
    X0 = start_state(Xs, Y[p + m])         # moves it with the lap's end, ``periodic_start``)
    maps = StepMaps(step)
    X = maps(X0, ca.DM(pn), PD, inp.h)
    lap = X[IDX["t"], -1]
    n_nodes = X[IDX["n"], :].T
    dev = n_nodes - inp.target_nodes(Y[p:p + m])
    h = np.asarray(inp.h, float)
    rms = ca.sqrt(ca.sum1(ca.DM(h) * dev ** 2) / float(np.sum(h)) + 1e-12)   # eq. (6.40)
    excess = ca.vertcat(n_nodes - ca.DM(inp.w_left_lim), -n_nodes - ca.DM(inp.w_right_lim))
    flying = X0[IDX["u"]] - X[IDX["u"], -1]
    y0 = np.concatenate([u0, inp.eps_initial, [0.0]])
    lb = np.concatenate([-u_lim * np.ones(p), np.zeros(m), [-start_range]])
    ub = np.concatenate([u_lim * np.ones(p), np.ones(m), [start_range]])
    return LapNlp(Y, lap, rms, excess, np.concatenate([h, h]), flying, y0, lb, ub, p + m + 1,
                  inp=inp, step=step, maps=maps, pn=np.asarray(pn, float), x_start=x0.copy(),
                  slip_limit=float(slip_limit), p=Xs, p_value=ca.DM(x0), memo={}, x_end=X[:, -1],
                  line_reset=tuple(line_reset) if line_reset is not None else (IDX["t"],))


class Recorder:
    """Iteration log, progress line and the best feasible iterate.

    ``evaluate(y) -> (lap, rms, cost, max_excess, flying)`` in plain floats; an
    iterate is feasible when ``max_excess <= feas_tol`` and ``flying <= speed_tol``.
    :meth:`choice` is the best feasible iterate, else the one that leaves the track least.
    """

    def __init__(self, evaluate: Callable, task, feas_tol: float = 1e-3,
                 speed_tol: float | None = None) -> None:
        speed_tol = FLYING_TOL if speed_tol is None else speed_tol
        self.evaluate, self.task = evaluate, task
        self.feas_tol, self.speed_tol = feas_tol, speed_tol
        self.iterations = 0
        self.best: tuple | None = None      # (merit, y, tag) of the best feasible iterate
        self.least: tuple | None = None     # (max excess, y, tag) of finite iterates
        self.last: np.ndarray | None = None
        self._last_tag = None
        self.history: list[dict] = []

    def record(self, y: np.ndarray, values=None, merit: float | None = None, tag=None) -> None:
        """Log iterate ``y``; the best feasible one is the lowest ``merit`` (default: the cost).

        ``tag`` is kept with it and returned by :meth:`choice_tag` (the window sweeps: the lap's
        start state, which moves with ``periodic_start``)."""
        lap, rms, cost, exc, fly = values if values is not None else self.evaluate(y)
        feasible = bool(np.isfinite(cost) and exc <= self.feas_tol and fly <= self.speed_tol)
        self.history.append({"iteration": self.iterations, "cost": cost, "lap_time_s": lap,
                             "rms_deviation_m": rms, "max_track_excess_m": exc, "feasible": feasible})
        merit = cost if merit is None else merit
        entry = (np.array(y, float), tag)
        if feasible and (self.best is None or merit < self.best[0]):
            self.best = (merit, *entry)
        if np.isfinite(cost) and np.isfinite(exc) and (self.least is None or exc < self.least[0]):
            self.least = (float(exc), *entry)
        self.last = entry[0]
        self._last_tag = tag
        self.iterations += 1
        self.task.advance(1, description=f"mloa it {self.iterations}: cost {cost:.4f}, lap {lap:.3f} s")

    def _chosen(self):
        if self.best is not None:
            return self.best[1:]
        if self.least is not None:
            return self.least[1:]
        return self.last, self._last_tag

    def choice(self) -> np.ndarray | None:
        """The best feasible iterate; without one, the finite iterate with the least track-limit
        excess (an unconverged lap is reported as the closest to a valid one, not the last
        tried); else the last."""
        return self._chosen()[0]

    def choice_tag(self):
        """The ``tag`` recorded with :meth:`choice` (None: none was given)."""
        return self._chosen()[1]


#: the unit [-] in which a periodic whole-lap solve moves the relative start speed (1 %: about as
#: far as a pedal offset's unit moves the lap; :func:`solve_lbfgsb`)
START_UNIT = 0.01

#: weight [s/(m/s)^2] and onset width [m/s] of the flying-lap penalty (end speed below start speed)
FLYING_WEIGHT, FLYING_WIDTH = 10.0, 0.1


def simulate_stretch(nlp, y, x, a, e, p, n_dec) -> np.ndarray:
    """States after steps ``a..e-1`` of the car driven by decision ``y`` from state ``x`` at ``a``."""
    pd = nlp.inp.pd_numeric(y[:p], y[p:n_dec])[:, a:e]
    return nlp.maps(x, nlp.pn[:, a:e], pd, nlp.inp.h[a:e])


def run_finite(nlp, y, x, a, e, p, n_dec) -> bool:
    """True when the car driven by decision ``y`` from state ``x`` at step ``a`` keeps every state
    finite to ``e`` (a spin can leave the last state finite: docs/lts.md session 19)."""
    return e <= a or bool(np.isfinite(simulate_stretch(nlp, y, x, a, e, p, n_dec)).all())


def periodic_penalty(flying):
    """The two-sided flying-lap penalty [s] of a periodic lap: ``W (softplus(f)^2 +
    softplus(-f)^2)`` of ``flying`` ``f`` [m/s] (start minus end speed), weight and width those of
    the one-sided penalty (:data:`FLYING_WEIGHT`, :data:`FLYING_WIDTH`).

    Symmetric, so its slope is 0 where the lap ends as it starts; its curvature there,
    ``W (1 + ln 2)`` ~ 17 s/(m/s)^2, holds a start whose speed buys ~0.1 s of lap time per m/s
    within ~0.01 m/s of its end.
    """
    return FLYING_WEIGHT * (_softplus(flying, FLYING_WIDTH) ** 2 + _softplus(-flying, FLYING_WIDTH) ** 2)


def _softplus(x, width: float):
    """Smooth max(x, 0) [units of x], overflow-free: max(x, 0) + w log(1 + exp(-|x| / w))."""
    return ca.fmax(x, 0.0) + width * ca.log1p(ca.exp(-ca.fabs(x) / width))


class _Stop(Exception):
    """Raised inside the cost function when the wall-clock limit is reached."""


class _Stalled(Exception):
    """Raised inside the cost function when the last ``stall_eval`` evaluations gained nothing
    (:func:`stalled` over evaluations)."""


def solve_lbfgsb(nlp: LapNlp, st, task, stall_eval: int = 0, periodic: bool = False) -> dict:
    """Exterior-penalty L-BFGS-B (see module docstring).  Returns the solver report.

    ``stall_eval`` > 0: converged also when the last ``stall_eval`` evaluations lowered the
    penalised cost by less than ``st.tol`` (relative; :func:`stalled` over the evaluations), the whole-lap
    solve's ``MloaSettings.polish_stall_eval``.

    ``periodic``: the lap must end as fast as it starts, neither slower nor faster (a flying
    lap whose start is its own end, :mod:`.mloa_polish`): the flying-lap penalty acts on both
    signs of ``flying`` (:func:`periodic_penalty`), and L-BFGS-B moves the start speed (the last
    decision) in units of :data:`START_UNIT` (the solver's variable is ``y / scale``).
    """
    from scipy.optimize import minimize

    P, pv = nlp.params()
    # the solver's variables z = y / scale: 1 everywhere but, periodic, the start speed.  Its own
    # unit (relative) made the penalty's curvature along it ~17 u^2 ~ 1e5 s against the pedal
    # offsets' ~1-10: the F1 car's whole lap on the hairpin, owning its start from the sweeps'
    # lap on, stalled after 8 iterations at their cost 21.6931; in START_UNIT it made 67
    # iterations to 21.6657 (docs/lts.md session 30)
    scale = np.ones(len(nlp.y0))
    if periodic:
        scale[-1] = START_UNIT
    z_lb, z_ub = np.asarray(nlp.lb, float) / scale, np.asarray(nlp.ub, float) / scale

    def build():
        excess = _softplus(nlp.excess + st.penalty_margin, st.penalty_width)
        pen = st.penalty_weight * ca.sum1(ca.DM(nlp.h2) * excess ** 2)
        pen_fly = periodic_penalty(nlp.flying) if periodic else FLYING_WEIGHT * _softplus(
            nlp.flying, FLYING_WIDTH) ** 2
        cost = st.q1 * nlp.lap + st.q2 * nlp.rms
        J = cost + pen + pen_fly
        return ca.Function("mloa_cost", [nlp.y, P], [J, ca.gradient(J, nlp.y), nlp.lap, nlp.rms, cost,
                                                     ca.mmax(nlp.excess), nlp.flying])

    Fp = nlp.function(("lbfgsb", st.q1, st.q2, st.penalty_margin, st.penalty_width, st.penalty_weight,
                       bool(periodic)), build)

    recent: dict = {}      # the last few points' outputs: scipy asks again for its start and restarts

    def F(y):
        key = np.asarray(y, float).tobytes()
        out = recent.get(key)
        if out is None:
            out = Fp(y, pv)
            recent[key] = out
            while len(recent) > 4:
                del recent[next(iter(recent))]
        return out

    rec = Recorder(None, task)
    cache: dict = {}
    t_end = time.perf_counter() + st.time_limit if st.time_limit > 0 else np.inf
    n_eval = [0]
    out0 = F(nlp.y0)       # the start, evaluated once: its value and slope are the first "good" pair
    good = [float(out0[0]), np.asarray(out0[1], float).ravel() * scale]
    lowest = [float(out0[0])]   # the lowest merit after each evaluation (stall_eval), [0]: the start

    def fun(z):
        if time.perf_counter() > t_end:
            raise _Stop
        n_eval[0] += 1
        if stall_eval and stalled(lowest, st.tol, stall_eval):
            raise _Stalled
        y = np.asarray(z, float) * scale
        out = [np.asarray(v, float).ravel() for v in F(y)]
        j, g = float(out[0][0]), out[1] * scale
        if not (np.isfinite(j) and np.all(np.isfinite(g))):
            # the car spun (the distance-domain model has no time left): a clearly worse value
            # with the last good slope makes the line search bracket and shorten the step
            f_ok, g_ok = good
            lowest.append(lowest[-1])
            return f_ok + max(1.0, 0.1 * abs(f_ok)), g_ok
        good[:] = [j, g]
        lowest.append(min(lowest[-1], j))
        cache[y.tobytes()] = (tuple(float(v[0]) for v in (out[2], out[3], out[4], out[5], out[6])), j)
        return j, g

    merits: list[float] = []
    seen: dict = {}        # the values of every recorded iterate: the caller's evaluate() reuses them

    def evaluate(y):
        y = np.asarray(y, float)
        return seen.get(y.tobytes()) or _values(F, y)

    def callback(z):
        y = np.asarray(z, float) * scale
        vals, j = cache.get(y.tobytes()) or _values(F, y, with_merit=True)
        rec.record(y, vals, merit=j)
        seen[y.tobytes()] = vals
        cache.clear()
        merits.append(j)
        if stalled(merits, st.tol, st.stall_iter):
            raise StopIteration

    if not (np.isfinite(float(out0[0])) and np.all(np.isfinite(np.asarray(out0[1], float)))):
        return {"success": False, "return_status": "the initial guess's lap or its gradient is not finite",
                "recorder": rec, "n_eval": 1, "restarts": 0, "y": nlp.y0,
                "evaluate": lambda y: _values(F, y)}
    vals0 = tuple(float(out0[i]) for i in (2, 3, 4, 5, 6))
    rec.record(nlp.y0, vals0, merit=float(out0[0]))
    seen[np.asarray(nlp.y0, float).tobytes()] = vals0
    z, status, success, restarts = np.asarray(nlp.y0, float) / scale, "", False, 0
    bounds = list(zip(z_lb, z_ub, strict=True))
    budget = int(st.max_iter)
    try:
        while budget > 0:
            res = minimize(fun, z, jac=True, method="L-BFGS-B", bounds=bounds, callback=callback,
                           options={"maxiter": budget, "ftol": FTOL, "gtol": float(st.gtol),
                                    "maxcor": 20})
            budget -= max(int(res.nit), 1)
            status = str(res.message)
            if stalled(merits, st.tol, st.stall_iter):
                success = True
                status = (f"converged: the penalised cost fell by less than {st.tol:g} (relative) "
                          f"over the last {st.stall_iter} iterations")
                break
            if res.success:
                success = True
                break
            if "ABNORMAL" in status and res.nit == 0 and restarts > 0:
                # a fresh start (no curvature memory: the projected steepest descent) from the
                # best point found no step that lowers the cost.  Its line search asks for the
                # Wolfe curvature condition, which a kink (pedal or grip saturation) can deny
                # every step; a plain backtracking search along the same direction asks only
                # for a lower cost (:func:`_kick`)
                kicked = _kick(fun, z, z_lb, z_ub) if restarts <= st.restarts else None
                if kicked is not None:
                    z = kicked
                    restarts += 1
                    try:
                        callback(z)
                    except StopIteration:
                        success = True
                        status = (f"converged: the penalised cost fell by less than {st.tol:g} "
                                  f"(relative) over the last {st.stall_iter} iterations")
                        break
                    continue
                # stationary to the lap's resolution (at the 1e-6 scale of the offsets), as far
                # as a gradient method can tell
                success = True
                status = ("converged: no descent along the projected steepest-descent direction "
                          "from the best point (a fresh line search failed at a kink of the lap)")
                break
            if "ABNORMAL" not in status:
                break
            # the line search failed at a kink (pedal or grip saturation): restart from the
            # best point with a fresh curvature memory (a restart that cannot move either is the
            # kink case above)
            restarts += 1
            z = rec.best[1] / scale if rec.best is not None else np.asarray(res.x, float)
            if restarts > st.restarts:
                break
    except _Stop:
        status = "time limit reached"
    except _Stalled:
        success = True
        status = (f"converged: the penalised cost fell by less than {st.tol:g} (relative) over the "
                  f"last {stall_eval} evaluations (failed line searches at a kink of the lap)")
        n_eval[0] -= 1      # (the evaluation asked for was not made)
    return {"success": success, "return_status": status, "recorder": rec, "n_eval": n_eval[0],
            "restarts": restarts, "y": rec.choice(), "evaluate": evaluate}


#: the backtracking steps of :func:`_kick`: the largest moves a decision by this much [-], each
#: next one is ``KICK_SHRINK`` times shorter, down to ``KICK_STEPS`` tries
KICK_FIRST, KICK_SHRINK, KICK_STEPS = 0.1, 0.25, 10


def _kick(fun, y: np.ndarray, lb: np.ndarray, ub: np.ndarray) -> np.ndarray | None:
    """A point that lowers ``fun`` along the projected steepest descent from ``y``, or None.

    ``fun(y) -> (f, grad)``.  Backtracking from a step that moves the largest component by
    :data:`KICK_FIRST`, shrinking by :data:`KICK_SHRINK`, projected onto the bounds; the first
    step with a lower value wins (no curvature condition: at a kink of the lap none holds).
    """
    f0, g = fun(y)
    g = np.asarray(g, float).ravel()
    d = -g
    d[((y <= lb) & (d < 0)) | ((y >= ub) & (d > 0))] = 0.0      # (bounds that are active)
    big = float(np.max(np.abs(d))) if len(d) else 0.0
    if not (np.isfinite(f0) and big > 0):
        return None
    t = KICK_FIRST / big
    for _ in range(KICK_STEPS):
        trial = np.clip(y + t * d, lb, ub)
        f, _ = fun(trial)
        if np.isfinite(f) and f < f0:
            return trial
        t *= KICK_SHRINK
    return None


#: scipy's own relative-reduction test per iteration, left at machine level: a single short
#: line-search step is no sign of convergence on this problem (see :func:`stalled`)
FTOL = 1e-13


def stalled(merits: list[float], tol: float, window: int) -> bool:
    """True when the last ``window`` entries of ``merits`` lowered the cost by less than ``tol``
    (relative).

    L-BFGS-B's own test looks at one iteration; on the lap, where a line search at a
    kink of the pedal or grip saturation can make one short step and the next
    iterations go on improving, that stops early (on the Bahrain-like lap after 3 of
    ~40 productive iterations).  Over a window of iterations it does not.

    :func:`solve_lbfgsb`'s ``stall_eval`` applies the same test to the lowest cost after each
    evaluation (``merits[0]``: the start).  Where the line searches fail at a kink, an
    iteration can cost dozens of evaluations, and the restarts and backtracking kicks more:
    the whole-lap solve of a warm-started lap (Bahrain-like, inertance x 2; docs/lts.md
    session 23) made 5 iterations in 181 evaluations (55 s) that lowered the cost by 6e-6
    (relative) in all.
    """
    if len(merits) <= window:
        return False
    old, new = merits[-window - 1], merits[-1]
    return (old - new) <= tol * max(abs(new), 1.0)


def _values(F: ca.Function, y, with_merit: bool = False):
    """``(lap, rms, cost, max excess, flying)`` at ``y`` (with ``with_merit``: and the merit)."""
    out = F(y)
    vals = tuple(float(out[i]) for i in (2, 3, 4, 5, 6))
    return (vals, float(out[0])) if with_merit else vals


def solve_ipopt(nlp: LapNlp, st, task) -> dict:
    """Epigraph KS-constrained IPOPT (the thesis's constrained form).  Returns the solver report."""
    cost = st.q1 * nlp.lap + st.q2 * nlp.rms                                         # eq. (6.41)
    gl = nlp.excess
    gmax = ca.mmax(gl)
    ks = gmax + ca.log(ca.sum1(ca.exp(st.ks_rho * (gl - gmax)))) / st.ks_rho
    g = ca.vertcat(ks, nlp.flying)
    P, pv = nlp.params()
    ev = ca.Function("lap_eval", [nlp.y, P], [nlp.lap, nlp.rms, cost, gmax, nlp.flying])

    def evaluate(y):
        return tuple(float(v) for v in ev(y, pv))

    # epigraph form: min z s.t. cost(y) <= z.  IPOPT evaluates f, g, grad f and jac g in
    # separate calls, each re-simulating the lap; with the cost among the constraints the
    # objective and its gradient are free (one simulation + 3 adjoint sweeps per iteration).
    Z = ca.MX.sym("z")
    W = ca.vertcat(nlp.y, Z)
    cost0 = evaluate(nlp.y0)[2]
    w0 = np.append(nlp.y0, cost0 if np.isfinite(cost0) else 0.0)
    rec = Recorder(evaluate, task)
    cb = _IpoptCallback(nlp.n_design + 1, 3, rec, nlp.n_design)
    ipopt = {"hessian_approximation": "limited-memory", "max_iter": int(st.max_iter),
             "tol": float(st.tol), "acceptable_tol": max(float(st.tol) * 100, 1e-4),
             "acceptable_iter": 5, "print_level": 0, "sb": "yes",
             "limited_memory_max_history": 20, "mu_strategy": "adaptive",
             "nlp_scaling_method": "gradient-based"}
    if st.time_limit > 0:
        ipopt["max_wall_time"] = float(st.time_limit)
    solver = ca.nlpsol("mloa", "ipopt", {"x": W, "p": P, "f": Z, "g": ca.vertcat(g, cost - Z)},
                       {"ipopt": ipopt, "print_time": False, "iteration_callback": cb,
                        # line-search trials that spin the car evaluate to NaN; IPOPT rejects
                        # them (backtracking) but casadi would print a warning for each one
                        "show_eval_warnings": False, "iteration_callback_ignore_errors": False})
    try:
        sol = solver(x0=w0, p=pv, lbx=np.append(nlp.lb, -np.inf), ubx=np.append(nlp.ub, np.inf),
                     lbg=-np.inf, ubg=0.0)
        y = np.asarray(sol["x"]).ravel()[:nlp.n_design]
        stats = solver.stats()
    except RuntimeError as exc:
        stats = {"success": False, "return_status": f"solver error: {exc}"}
        y = rec.last if rec.last is not None else nlp.y0
    status = str(stats.get("return_status", ""))
    success = bool(stats.get("success", False)) or status == "Solved_To_Acceptable_Level"
    lap, rms, c, exc, fly = evaluate(y)
    if not (success and exc <= 1e-3 and fly <= FLYING_TOL):
        success = False
        chosen = rec.choice()
        if chosen is not None:
            y = chosen
    return {"success": success, "return_status": status, "recorder": rec, "y": y,
            "evaluate": evaluate,
            "solver_times_s": {k[len("t_wall_"):]: float(v) for k, v in stats.items()
                               if k.startswith("t_wall_") and isinstance(v, (int, float))}}


class _IpoptCallback(ca.Callback):
    """IPOPT's iteration callback feeding a :class:`Recorder` (design part of x only)."""

    def __init__(self, nx: int, ng: int, rec: Recorder, n_design: int) -> None:
        ca.Callback.__init__(self)
        self.nx, self.ng, self.rec, self.n_design = nx, ng, rec, n_design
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
        self.rec.record(np.asarray(arg[0]).ravel()[:self.n_design].copy())
        return [0]


def solve_windows(nlp: LapNlp, st, task) -> dict:
    """The lap's NLP window by window (:mod:`.mloa_windows`)."""
    from inerter.solver.ocp.mloa_windows import solve_windows as solve
    return solve(nlp, st, task)


#: NLP solvers by name: ``f(LapNlp, settings, progress task) -> report``
NLP_SOLVERS: dict[str, Callable] = {"lbfgsb": solve_lbfgsb, "ipopt": solve_ipopt,
                                    "windows": solve_windows}
