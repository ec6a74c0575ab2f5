"""A flying lap that starts as it ends: the window sweeps' start state (``periodic_start``).

A flying lap's start state is its own end state: the car crosses the line as it left it a
lap earlier.  The whole-lap NLP (:mod:`.mloa_nlp`) can make the start speed a decision
(``start_range``) and ask the end to be at least as fast; after the sweeps, the whole-lap solve
of a periodic lap owns the start speed and asks the end to match it (:mod:`.mloa_polish`); the
window sweeps
(:mod:`.mloa_windows`) own no decision at the line, so with a start state fixed at the initial
guess's, the last window must reach the guess's end speed whatever its line costs (Monza with
``k_understeer`` 0.3: the Parabolica's exit, the lap's last corner, ends 0.6 m past the track
margin, docs/lts.md session 9).  With ``periodic_start`` (:class:`PeriodicStart`):

* each sweep starts where the lap of the sweep before it ended (:meth:`PeriodicStart.carry`:
  the end state with the time and the speed tracker's integral restarted, as the initial
  guess's flying start), so its first window is solved again from there; the initial guess's
  lap, whose decisions stay, is first settled onto its own end (:meth:`PeriodicStart.settle`:
  simulated again until the start speed moves by less than :data:`SETTLE_TOL`, 1-2 passes).
  Settling every sweep's lap that way was tried and dropped: a first window solved to the limit
  can be on the edge of a spin (Monza's first chicane: from the lap's own end, +0.012 m/s and
  +1.07 m at the line, the car spins at s = 985 m), so the first window must be solved again
  from the new start;
* the last window's exit state is the next lap's start, so its horizon goes on over the
  line: from its exit state (time and integral restarted) through the first window's
  committed stretch (to the braking point of the lap's second corner), with the first
  window's decisions fixed, whose time, line deviation and track limits count in its NLP
  like the next corner in every other window's; the flying-lap condition (end speed at least
  the start speed) is dropped: the end *is* the next start.  (A linear price of the exit
  state, the lap time's gradient with respect to its start, was tried first: on a small oval
  it bought 3.6 m/s of exit speed from which the first corner spun the car.)

A sweep converges only when its lap ends within ``FLYING_TOL`` of its start speed.  Without it
(:meth:`EndTerms.fixed`), the start is the initial guess's and the last window keeps the
condition against it.
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

from inerter.model.vehicle.dynamics import IDX

#: the start state has settled when the start speed moves by less than this [m/s]
#: (1 mm/s at the line is ~20 us of lap time)
SETTLE_TOL = 1e-3

#: passes of the lap at most to settle the start (each a whole-lap simulation)
SETTLE_PASSES = 5


@dataclass
class EndTerms:
    """How the lap's last window ends at the line.

    ``wrap`` > 0: its horizon goes on over the line through the next lap's steps
    ``0..wrap-1`` from its own exit state (:class:`mloa_windows.WindowTemplate`); else the end
    must keep the speed ``u_ref`` [m/s] (``u_end >= u_ref - FLYING_TOL``).
    """

    u_ref: float
    wrap: int = 0

    @classmethod
    def fixed(cls, x_start: np.ndarray) -> EndTerms:
        """The end at least as fast as the start ``x_start``."""
        return cls(float(np.asarray(x_start, float)[IDX["u"]]), 0)


def line_state(x_end: np.ndarray, reset) -> np.ndarray:
    """The next lap's start from this lap's end state ``x_end``: the ``reset`` entries set to 0.

    Parameters
    ----------
    x_end : array (nx,)
        State at the line at the end of the lap.
    reset : sequence of int
        Entries that restart at the line (the time [s], the speed tracker's integral).
    """
    x = np.array(x_end, float).ravel()
    x[list(reset)] = 0.0
    return x


def lap_eval_function(nlp, q1: float, q2: float) -> ca.Function:
    """The whole lap ``(y, x_start) -> (lap, rms, cost, max excess, flying, end state)`` of
    ``nlp`` (cost ``q1 lap + q2 rms``), the evaluator :class:`PeriodicStart` takes."""
    P, _ = nlp.params()

    def build():
        return ca.Function("lap_eval", [nlp.y, P], [nlp.lap, nlp.rms, q1 * nlp.lap + q2 * nlp.rms,
                                                    ca.mmax(nlp.excess), nlp.flying, nlp.x_end])

    # once per lap's expressions: the sweeps, the whole lap after them (and its held-decision
    # runs) and a warm whole lap share it (``nlp.memo``, which copies of ``nlp`` share)
    return nlp.function(("lap_eval", q1, q2), build)


class PeriodicStart:
    """The lap's start state moved with its end (module docstring).

    ``lap_eval`` is the whole lap ``(y, x_start) -> (lap, rms, cost, max excess, flying,
    x_end)``; the start lives in ``nlp.x_start`` and ``nlp.p_value`` (the parameter of the
    whole-lap expressions), which :meth:`set` keeps together.
    """

    def __init__(self, nlp, lap_eval: ca.Function, reset) -> None:
        self.nlp, self.lap_eval, self.reset = nlp, lap_eval, tuple(int(i) for i in reset)
        self.passes = 0           # whole-lap simulations spent settling
        self.x_end: np.ndarray | None = None    # the end state of the lap last valued

    def set(self, x: np.ndarray) -> None:
        """Make ``x`` the lap's start state."""
        self.nlp.x_start = np.array(x, float)
        self.nlp.p_value = ca.DM(self.nlp.x_start)

    def values(self, y: np.ndarray, x: np.ndarray | None = None):
        """``(lap, rms, cost, max excess, flying)`` of decision ``y`` from start ``x`` (default:
        the lap's); keeps its end state."""
        x = self.nlp.x_start if x is None else x
        out = self.lap_eval(y, ca.DM(np.asarray(x, float)))
        self.x_end = np.asarray(out[5], float).ravel()
        return tuple(float(v) for v in out[:5])

    def settle(self, y: np.ndarray):
        """Set the start to the end of the lap of ``y`` until they agree; returns its values.

        For a lap whose decisions stay (the initial guess).  A lap that spins from the new start
        keeps the start it had.
        """
        x = np.array(self.nlp.x_start, float)
        vals = self.values(y, x)
        x_end = self.x_end
        self.passes += 1
        for _ in range(SETTLE_PASSES - 1):
            if not np.all(np.isfinite(x_end)):
                break
            x_new = line_state(x_end, self.reset)
            if abs(float(x_new[IDX["u"]]) - float(x[IDX["u"]])) <= SETTLE_TOL:
                break
            new_vals = self.values(y, x_new)
            self.passes += 1
            if not np.isfinite(new_vals[2]):
                break
            x, vals, x_end = x_new, new_vals, self.x_end
        self.set(x)
        self.x_end = x_end
        return vals

    def carry(self) -> float:
        """The next sweep starts where the lap last valued ended; returns the start speed's
        change [m/s] (0: that lap spun, the start stays)."""
        if self.x_end is None or not np.all(np.isfinite(self.x_end)):
            return 0.0
        x_new = line_state(self.x_end, self.reset)
        moved = float(x_new[IDX["u"]] - self.nlp.x_start[IDX["u"]])
        self.set(x_new)
        return moved

    def end_terms(self, plan) -> EndTerms:
        """The last window's end for the window ``plan``: over the line through the first
        window's committed stretch (a lap of one window: the flying-lap condition against the
        current start)."""
        wrap = int(plan[0][1]) if len(plan) > 1 else 0
        return EndTerms(float(self.nlp.x_start[IDX["u"]]), wrap)


__all__ = ["EndTerms", "PeriodicStart", "lap_eval_function", "line_state", "SETTLE_TOL", "SETTLE_PASSES"]
