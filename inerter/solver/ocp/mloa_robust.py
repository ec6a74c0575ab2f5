"""Window solutions on the edge of a spin: the start-speed test and the step back from it.

A window NLP minimises time to the friction limit; its solution can sit on a cliff where
the car keeps its line from the state it was solved from and spins from one a few cm/s
away.  Such a state comes the next sweep: the windows before it or, for the first window,
the lap's end carried over the line (:mod:`.mloa_periodic`) move its start.  On Norisring
(docs/lts.md, session 19) the first window's sweep-1 solution spun the car in the hairpin
at 520 m when the lap arrived at the line 0.02 m/s slower than the start it was solved
from; the last window's horizon over the line and the next sweep's first window then had no
finite start, and the lap stayed 2 % above the QSS.

A solution passes when the car it drives from the window's start state with the speed
``±margin`` (the lateral and yaw velocities and the wheel spins scaled with it, so the
slips stay) stays finite to the end of the next window's horizon.  One that fails is
replaced by the first point ``y0 + t (y_w - y0)``, ``t = 1/2, 1/4, 1/8``, that passes and
costs no more than the start point and is feasible; else by the start point, when that one passes.
"""
from __future__ import annotations

import numpy as np

from inerter.model.vehicle.dynamics import IDX
from inerter.solver.ocp.mloa_nlp import FLYING_TOL, simulate_stretch

#: the start-speed change a window's solution must survive [m/s] (0.36 km/h: a driver's
#: lap-to-lap scatter at the line is larger; the lap's carry moved it by 0.02-0.6 m/s); the
#: default of the MLOA's ``spin_margin`` setting
SPIN_MARGIN = 0.1

#: the steps back along the solution's direction tried when it fails the test
BACK_STEPS = (0.5, 0.25, 0.125)

_SCALED = tuple(IDX[k] for k in ("u", "v", "r", "omega_f", "omega_r"))


def speed_perturbed(x: np.ndarray, du: float) -> np.ndarray:
    """State ``x`` with the speed ``u`` changed by ``du`` [m/s]; ``v``, ``r`` and the wheel
    spins scaled by the same ratio (same slips, same path curvature).

    Parameters
    ----------
    x : array (nx,)
        State (:data:`inerter.model.vehicle.dynamics.STATE_NAMES`).
    du : float
        Speed change [m/s].
    """
    x = np.array(x, float).ravel()
    u = x[IDX["u"]]
    k = (u + du) / u if abs(u) > 1e-6 else 1.0
    x[list(_SCALED)] *= k
    return x


def first_spin(nlp, y: np.ndarray, x: np.ndarray, a: int, e: int, p: int, n_dec: int,
               margin: float = SPIN_MARGIN) -> int | None:
    """The first step [-] of ``a..e-1`` whose state is not finite when decision ``y`` drives the
    car from ``x`` with the speed ``+margin`` or ``-margin`` [m/s] (the earlier of the two); None
    when both stay finite (or ``margin`` is 0)."""
    if e <= a or margin <= 0:
        return None
    first = None
    for du in (margin, -margin):
        X = np.asarray(simulate_stretch(nlp, y, speed_perturbed(x, du), a, e, p, n_dec))
        bad = ~np.all(np.isfinite(X), axis=0)
        if bad.any():
            k = a + int(np.argmax(bad))
            first = k if first is None else min(first, k)
    return first


def survives(nlp, y: np.ndarray, x: np.ndarray, a: int, e: int, p: int, n_dec: int,
             margin: float = SPIN_MARGIN) -> bool:
    """True when decision ``y`` keeps every state finite from steps ``a`` to ``e`` driven from
    ``x`` with the speed ``+margin`` and ``-margin`` [m/s] (:func:`first_spin` finds none)."""
    return first_spin(nlp, y, x, a, e, p, n_dec, margin) is None


def window_feasible(values) -> bool:
    """A window solver's ``evaluate`` values ``(lap, rms, cost, max excess, flying)`` are feasible."""
    lap, rms, cost, exc, fly = values
    return bool(np.isfinite(cost) and exc <= 1e-3 and fly <= FLYING_TOL)


def robust_solution(nlp, y: np.ndarray, D: np.ndarray, y0: np.ndarray, y_w: np.ndarray,
                    x: np.ndarray, a: int, e: int, p: int, n_dec: int, evaluate,
                    margin: float = SPIN_MARGIN):
    """The window's solution ``y_w`` or the point that replaces it (module docstring).

    Parameters
    ----------
    nlp : LapNlp
        The whole lap's NLP (its step maps simulate).
    y : array (n,)
        The lap's decision (entries ``D`` are the window's).
    D : array of int
        The window's decision indices.
    y0, y_w : array (len(D),)
        The window's start point and solution.
    x : array (nx,)
        State at the window's first step ``a``.
    a, e : int
        First step and the step to survive to [-].
    p, n_dec : int
        Control points; decisions in the lap's simulation.
    evaluate : callable
        The window's ``(lap, rms, cost, max excess, flying)`` at a window decision.
    margin : float
        Start-speed change to survive [m/s].

    Returns
    -------
    (array, str, float)
        The decision kept for the window, a note ("" when ``y_w`` passed or stays) and its cost
        (NaN when ``y_w`` stays: the caller has it).
    """
    def full(v):
        out = np.array(y, float)
        out[D] = v
        return out

    if survives(nlp, full(y_w), x, a, e, p, n_dec, margin):
        return y_w, "", np.nan
    if not survives(nlp, full(y0), x, a, e, p, n_dec, margin):
        return y_w, "", np.nan      # the start point is no better: the solution stays
    cost0 = float(evaluate(y0)[2])
    for t in BACK_STEPS:
        v = y0 + t * (y_w - y0)
        vals = evaluate(v)
        if (window_feasible(vals) and vals[2] <= cost0
                and survives(nlp, full(v), x, a, e, p, n_dec, margin)):
            return v, (f"; stepped back to {t:g} of the solution: it spun the car from a start "
                       f"{margin:g} m/s off"), float(vals[2])
    return y0, f"; kept the start point: the solution spun the car from a start {margin:g} m/s off", cost0


__all__ = ["SPIN_MARGIN", "speed_perturbed", "first_spin", "survives", "robust_solution", "window_feasible"]
