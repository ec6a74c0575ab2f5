"""The closed-loop car as casadi Functions: one RK4 step in distance, and its outputs.

The car (``SingleTrackModel``) driven by the preview steering and the
yaw-feedback pedal (or, for the initial guess, the PID speed tracker) is
integrated in distance with the classical RK4 scheme; one step is an SX
Function and a lap is its ``mapaccum`` (so casadi's algorithmic
differentiation gives exact gradients of the whole lap).

Per-step inputs hold the values at the step's start, middle and end (RK4 keeps
its fourth order with distance-varying inputs):

numeric part (``N_NUM`` per sub-point)
    ``kappa_t, zr_f, dzr_f, zr_r, dzr_r, v_ref, n_mcp, dn, slope_mcp, slope_dn, dv_ref/dt,
    kappa_mcp, dkappa`` (the last two: curvature of the minimum-curvature line and the
    shortest path's minus it, for the steering's yaw-rate reference)
    then per preview point ``L, A, D, sin dpsi, cos dpsi, K, n_mcp, dn``;
decision part (``N_DEC`` per sub-point)
    ``u_tb, eps(s), eps(s + L_1) ... eps(s + L_P)``.
"""

from __future__ import annotations

import os
from dataclasses import dataclass

import casadi as ca
import numpy as np

from inerter.model.vehicle.driver import preview_errors
from inerter.model.vehicle.dynamics import IDX, SingleTrackModel, rk4_step
from inerter.solver.ocp import jit_cache

N_BASE = 13
N_PER_PREVIEW = 8

#: signals recorded along the lap (the lap artefact's histories)
OUTPUT_NAMES: tuple[str, ...] = (
    "steer", "u_tb", "pedal", "speed", "f_ts", "fz_f", "fz_r", "fx_f", "fy_f", "fx_r", "fy_r",
    "kappa_f_ss", "kappa_r_ss", "alpha_f_ss", "alpha_r_ss", "h_f", "h_r", "drag", "lift_f", "lift_r",
    "t_drive", "t_bf", "t_br", "fn_f", "fn_r", "n_target", "ax", "ay",
)


def jit_available() -> bool:
    """True when a C compiler for casadi's just-in-time compilation is on the PATH."""
    return jit_cache.compiler() is not None


@dataclass(frozen=True)
class Layout:
    """Sizes of the per-sub-point input vectors."""

    n_preview: int

    @property
    def n_num(self) -> int:
        return N_BASE + N_PER_PREVIEW * self.n_preview

    @property
    def n_dec(self) -> int:
        return 2 + self.n_preview


class ClosedLoopCar:
    """The car plus its driver, as distance-domain right-hand sides and casadi Functions.

    Parameters
    ----------
    model : SingleTrackModel
    steering : PreviewSteering
    pedal : YawFeedbackPedal
    speed_driver : PidSpeed
    """

    def __init__(self, model: SingleTrackModel, steering, pedal, speed_driver) -> None:
        self.model = model
        self.steering = steering
        self.pedal = pedal
        self.speed_driver = speed_driver
        self.layout = Layout(len(steering.preview_times))
        self.n_model = model.n_states
        #: the driver's own states (the steering's line-holding integral) follow the car's
        self.n_driver = int(getattr(steering, "n_states", 0))
        self.nx = self.n_model + self.n_driver

    # -- one sub-point ---------------------------------------------------
    def _driver(self, x, pn, pd):
        P = self.layout.n_preview
        n, xi = x[IDX["n"]], x[IDX["xi"]]
        eps0 = pd[1]
        n_t0 = pn[6] + pn[7] * eps0
        slope = pn[8] + pn[9] * eps0
        lev, geo, gains, ntar = [], [], [], []
        for i in range(P):
            b = N_BASE + N_PER_PREVIEW * i
            lev.append(pn[b])
            geo.append((pn[b + 1], pn[b + 2], pn[b + 3], pn[b + 4]))
            gains.append(pn[b + 5])
            ntar.append(pn[b + 6] + pn[b + 7] * pd[2 + i])
        errs = preview_errors(n, xi, lev, geo, ntar)
        # the line-holding state, when the steering has one (other steering models need not take it)
        extra = {"integral": x[self.n_model]} if self.n_driver else {}
        steer = self.steering.steer(n - n_t0, xi - ca.atan(slope), errs, gains, **extra)
        k_yaw = getattr(self.steering, "k_yaw", 0.0)
        if k_yaw:   # yaw-rate damping about the target line's yaw rate u * kappa_line
            r_ref = x[IDX["u"]] * (pn[11] + pn[12] * eps0)
            steer = steer - k_yaw * (x[IDX["r"]] - r_ref)
        k_us = getattr(self.steering, "k_understeer", 0.0)
        if k_us:    # the slip angles' part of the steady-state steer (PreviewSteering)
            steer = steer + k_us * (x[IDX["alpha_f"]] - x[IDX["alpha_r"]])
        return steer, n_t0

    def rhs(self, x, pn, pd, pid: bool):
        """dx/ds of the closed loop at one sub-point (PID mode appends the error integral)."""
        m = self.model
        xm = x[:self.n_model]
        steer, n_t0 = self._driver(x, pn, pd)
        if pid:   # speed-tracking driver; the decision pedal pd[0] is added to its output
            # the decision pedal also shifts the tracked reference (PidSpeed.offset_speed)
            err = self.speed_driver.reference(pn[5], pd[0]) - xm[IDX["u"]]
            u_cmd = self.speed_driver.pedal(err, x[self.nx], pn[10]) + pd[0]
        else:
            u_cmd = pd[0]
        u_tbc = self.pedal.pedal(u_cmd, xm[IDX["r"]])
        dxds, out = m.space_derivative(xm, steer, u_tbc, pn[0:5])
        if self.n_driver:   # the line-holding integral, leaky (PreviewSteering.k_integral), in time
            z = x[self.n_model]
            e = xm[IDX["n"]] - n_t0
            dxds = ca.vertcat(dxds, out["f_ts"] * (e - z / self.steering.integral_time))
        if pid:   # the tracker's error integral (in time: F_ts converts d/dt to d/ds)
            dxds = ca.vertcat(dxds, out["f_ts"] * self.speed_driver.integral_rate(err, x[self.nx], pn[10]))
        out.update(steer=steer, u_tb=u_cmd, pedal=u_tbc, n_target=n_t0)
        return dxds, out

    # -- casadi functions --------------------------------------------------
    def step_function(self, pid: bool = False, name: str = "rk4", jit: bool = False,
                      jit_flags: str = "-O2", jit_dir: str | None = None) -> ca.Function:
        """``F(x, pn3, pd3, h) -> x_next``: one RK4 step (inputs at start, middle, end).

        ``jit`` compiles it (and, on demand, its derivatives) to C with the system
        compiler (``jit_flags``: -O2 runs the lap's simulation and its adjoint about 1.7x
        faster than -O0, measured on the Bahrain-like lap, for ~1 s more compilation); :func:`jit_available`
        tells whether a compiler is there; its compile steps reuse the object files of
        earlier runs (:mod:`.jit_cache`).  ``jit_dir`` is the directory of the
        generated C sources and shared objects (casadi writes them to the current
        working directory otherwise); it must outlive the Function and its
        derivatives (see ``solve_mloa``, which uses a temporary directory).
        """
        L = self.layout
        nx = self.nx + (1 if pid else 0)
        x = ca.SX.sym("x", nx)
        pn = ca.SX.sym("pn", 3 * L.n_num)
        pd = ca.SX.sym("pd", 3 * L.n_dec)
        h = ca.SX.sym("h")
        subs = [(pn[j * L.n_num:(j + 1) * L.n_num], pd[j * L.n_dec:(j + 1) * L.n_dec]) for j in range(3)]

        def f(xx, sub):
            return self.rhs(xx, sub[0], sub[1], pid)[0]

        xn = rk4_step(f, x, subs, h)
        # the road, line and reference inputs and the steps are numbers along the lap: no solve
        # differentiates with respect to them, so the step's reverse mode leaves their adjoints
        # out (8994 -> 8313 instructions, the gradient the same to the last bit; session 28)
        names = (["x", "pn", "pd", "h"], ["x_next"])
        opts = {"is_diff_in": [True, False, True, False]}
        if jit:
            # the compile steps go through the object-file cache of :mod:`.jit_cache` (when on)
            jit_options = {"flags": jit_flags.split(), "verbose": False, **jit_cache.compiler_option()}
            if jit_dir is not None:
                jit_options["directory"] = os.path.join(jit_dir, "")   # casadi wants the trailing separator
            opts.update({"jit": True, "compiler": "shell", "jit_name": f"jit_{name}",
                         "jit_options": jit_options, "jit_cleanup": True})
        return ca.Function(name, [x, pn, pd, h], [xn], *names, opts)

    def output_function(self, pid: bool = False) -> ca.Function:
        """``G(x, pn, pd) -> signals`` (:data:`OUTPUT_NAMES`) at one point."""
        L = self.layout
        nx = self.nx + (1 if pid else 0)
        x = ca.SX.sym("x", nx)
        pn = ca.SX.sym("pn", L.n_num)
        pd = ca.SX.sym("pd", L.n_dec)
        dxds, o = self.rhs(x, pn, pd, pid)
        o["ax"] = o["du"] - x[IDX["r"]] * x[IDX["v"]]
        o["ay"] = o["dv"] + x[IDX["r"]] * x[IDX["u"]]
        vals = [o[k] for k in OUTPUT_NAMES]
        return ca.Function("outputs", [x, pn, pd], [ca.vertcat(*vals)], ["x", "pn", "pd"], ["y"])


#: longest power-of-two map :class:`StepMaps` builds: casadi builds an unrolled RK4 map of 512
#: steps in ~6 ms (generic car, jit); inlined, a 4096-step stretch's expression takes ~0.03 s
MAX_CHUNK = 512


class StepMaps:
    """Any number of RK4 steps of one step Function, chained from a few cached unrolled maps.

    A solve simulates stretches of dozens of distinct lengths (the window horizons, the
    stretches between them, the guess's back-offs); building a ``mapaccum`` for each length
    cost ~0.2 s each, ~9 s of the Bahrain-like lap (session-8 profile).  A stretch is cut into
    :data:`MAX_CHUNK`-step chunks and the rest's binary decomposition (largest first), each
    chunk a map of its own power-of-two length built once.  Numeric stretches are the same
    numbers as one map of the stretch's length (every step is the same evaluation of ``step``
    on the same inputs); symbolic ones (MX decisions) are the same expressions, chained.

    Each map is unrolled (casadi's ``mapaccum`` option ``base`` -1: one call of ``step`` per
    step), and a symbolic stretch inlines its maps' calls into the caller's expression.  So the
    reverse sweep of a cost built on the stretch reads the states its forward sweep computed.
    casadi's default map is a tower of nested 10-step loops, whose reverse mode recomputes each
    level's forward trajectory (about three extra simulations per gradient).  Session 17,
    Bahrain-like lap's steps: simulation + gradient 23 -> 12 us per step; the simulation is the
    same to the last bit, the gradient's sums may group differently (~1e-15 relative).
    """

    def __init__(self, step: ca.Function) -> None:
        self.step = step
        self._maps: dict[int, ca.Function] = {}
        self._buffers: dict[int, tuple] = {}

    def _map(self, n: int) -> ca.Function:
        if n not in self._maps:
            self._maps[n] = self.step.mapaccum(f"{self.step.name()}_unrolled{n}", n, 1, {"base": -1})
        return self._maps[n]

    def _buffer(self, n: int) -> tuple:
        """``(FunctionBuffer, evaluate)`` of the ``n``-step map: numpy in and out without casadi's
        argument conversion (which costs ~3x the simulation: 111 numeric inputs per step)."""
        if n not in self._buffers:
            self._buffers[n] = self._map(n).buffer()
        return self._buffers[n]

    def _simulate(self, x, pn, pd, h: np.ndarray) -> np.ndarray:
        """The numeric stretch: each chunk evaluated on numpy buffers (column-major nonzeros)."""
        nx = self.step.size1_in(0)
        out = np.empty((nx, len(h)), order="F")
        x = np.array(x, float).ravel()
        pn, pd = np.asarray(pn, float), np.asarray(pd, float)
        for i, j in self.chunks(len(h)):
            fb, evaluate = self._buffer(j - i)
            args = [x, pn[:, i:j].ravel(order="F"), pd[:, i:j].ravel(order="F"), h[i:j].copy()]
            for k, a in enumerate(args):
                fb.set_arg(k, memoryview(a))
            res = out[:, i:j].reshape(-1, order="F")      # a view: F-ordered columns are contiguous
            fb.set_res(0, memoryview(res))
            evaluate()
            if fb.ret() != 0:
                raise RuntimeError(f"{self.step.name()}: evaluation of {j - i} steps failed ({fb.ret()})")
            x = out[:, j - 1].copy()
        return np.ascontiguousarray(out)     # row-major, as callers index states by row

    @staticmethod
    def chunks(n: int) -> list[tuple[int, int]]:
        """``(start, end)`` step ranges covering ``0..n-1`` (every length a power of two)."""
        out, i = [], 0
        while n - i >= MAX_CHUNK:
            out.append((i, i + MAX_CHUNK))
            i += MAX_CHUNK
        size = MAX_CHUNK // 2
        while i < n:
            if n - i >= size:
                out.append((i, i + size))
                i += size
            size //= 2
        return out

    def __call__(self, x, pn, pd, h):
        """States after each of the steps ``(nx, n)`` from ``x`` with per-step inputs ``pn``, ``pd``, ``h``.

        Parameters
        ----------
        x : array (nx,) or casadi
            Start state.
        pn, pd : arrays or casadi (rows, n)
            Numeric and decision inputs of each step.
        h : array (n,)
            Steps [m] (numeric).

        Returns
        -------
        numpy array when every input is numeric, else a casadi MX (the maps' calls inlined).
        """
        symbolic = any(isinstance(v, (ca.MX, ca.SX)) for v in (x, pn, pd))
        h = np.asarray(h, float).ravel()
        if not symbolic:
            return self._simulate(x, pn, pd, h)
        cols = []
        for i, j in self.chunks(len(h)):
            args = [ca.MX(v) for v in (x, pn[:, i:j], pd[:, i:j], ca.DM(h[i:j]).T)]
            X = self._map(j - i).call(args, True)[0]
            cols.append(X)
            x = X[:, -1]
        return ca.horzcat(*cols) if cols else ca.MX(self.step.size1_in(0), 0)
