"""One window of the MLOA's window sweeps as an NLP (:mod:`.mloa_windows`).

A window is steps ``a..e-1`` of the lap driven from the state the windows before it left, with
the entries ``D`` of the lap's decision vector free and the rest held.  Its NLP is built once per
window as casadi expressions of those decisions and of parameters (the start state, the held
decisions' contributions, the RMS linearisation's scale), so every later sweep only sets numbers
(:class:`WindowTemplate`); :class:`WindowProblem` is one sweep's instance of it.
"""

from __future__ import annotations

import casadi as ca
import numpy as np
from scipy import sparse

from inerter.model.vehicle.dynamics import IDX
from inerter.solver.ocp.mloa_inputs import _to_casadi
from inerter.solver.ocp.mloa_nlp import LapNlp
from inerter.solver.ocp.mloa_periodic import EndTerms


def _fixed_part(Ms, y: np.ndarray, D: np.ndarray) -> np.ndarray:
    """``Ms @ y`` with the entries ``D`` of ``y`` left out (a window's constant part) [numpy]."""
    y_fix = np.array(y[:Ms.shape[1]], float)
    y_fix[D[D < Ms.shape[1]]] = 0.0
    return Ms @ y_fix


def _free_part(Ms, D: np.ndarray, yl):
    """The part of ``Ms @ y`` that the entries ``D`` of ``y`` contribute, as an expression of the
    symbols ``yl`` (None: no entry of ``D`` in ``Ms``)."""
    Dm = D[D < Ms.shape[1]]
    if len(Dm) == 0:
        return None
    return ca.mtimes(_to_casadi(Ms[:, Dm]), yl[:len(Dm)])


#: metres of track-limit excess per radian of slip angle beyond ``slip_limit`` (the window NLPs'
#: exterior penalty and feasibility test weigh both alike: 0.1 m per 0.57 deg)
SLIP_SCALE = 10.0


def slip_excess(alpha, slip_limit: float, sqrt=ca.sqrt):
    """Excess [m] of slip angles ``alpha`` [rad] over ``slip_limit`` [rad] as the window NLPs
    weigh it: ``SLIP_SCALE (|alpha| - slip_limit)`` with a smooth ``|alpha|``.  ``sqrt``:
    ``ca.sqrt`` for casadi expressions, ``np.sqrt`` for arrays."""
    return SLIP_SCALE * (sqrt(alpha * alpha + 1e-6) - slip_limit)


class _Segment:
    """Steps ``a..e-1`` of a window driven from state ``x_in``: the decision maps' rows there,
    their parameters (the contributions of the decisions the window does not own) and the
    states, line deviation and constraint excesses as expressions of the window's decisions
    ``yl`` (the entries ``D`` of the lap's decision vector)."""

    def __init__(self, nlp: LapNlp, D: np.ndarray, yl, a: int, e: int, x_in) -> None:
        inp = nlp.inp
        p = inp.n_controls
        n = e - a
        # the rows of the decision maps (p_value needs them in every sweep)
        self._maps = [sparse.csr_matrix(M)[a:e] for M in inp.dec_maps]
        self._target = sparse.csr_matrix(inp.target_map[2])[a:e]
        # decisions are ordered (controls, section weights): D's control entries come first
        c_rows = [ca.MX.sym(f"pd{i}", 1, n) for i in range(len(inp.dec_maps))]
        rows = []
        for Ms, c in zip(self._maps, c_rows, strict=True):
            lin = _free_part(Ms, D, yl)
            rows.append(c if lin is None else c + lin.T)
        X = nlp.maps(x_in, ca.DM(nlp.pn[:, a:e]), ca.vertcat(*rows), inp.h[a:e])
        n_nodes = X[IDX["n"], :].T
        n_mcp, dn, _ = inp.target_map
        De = D[D >= p] - p
        c_w = ca.MX.sym("w_eps", n)
        lin = _free_part(self._target, De, yl[len(D) - len(De):])
        w_eps = c_w if lin is None else c_w + lin
        dev = n_nodes - (ca.DM(n_mcp[a:e]) + ca.DM(dn[a:e]) * w_eps)
        h = np.asarray(inp.h[a:e], float)
        excess = [n_nodes - ca.DM(inp.w_left_lim[a:e]), -n_nodes - ca.DM(inp.w_right_lim[a:e])]
        if nlp.slip_limit > 0:      # the slip-angle bound, in metres of track-limit excess
            for name in ("alpha_f", "alpha_r"):
                alpha = X[IDX[name], :].T
                excess.append(slip_excess(alpha, nlp.slip_limit))
        self.X, self.S = X, ca.sum1(ca.DM(h) * dev ** 2)
        self.excess, self.weights = excess, [h] * len(excess)
        self.params = [*[c.T for c in c_rows], c_w]
        self.D, self.p = D, p

    def p_value(self, y: np.ndarray) -> list[np.ndarray]:
        """The segment's parameter values for decision ``y`` (entries ``D`` left out)."""
        D, p = self.D, self.p
        return [*[_fixed_part(Ms, y, D) for Ms in self._maps],
                _fixed_part(self._target, y[p:], D[D >= p] - p)]


class WindowTemplate:
    """One window's NLP as expressions of its decisions and of parameters (built once per window).

    The window ``(a, e, D)`` is the same NLP in every sweep but for numbers: the start state
    ``x_a``, the contributions of the decisions it does not own (:func:`_fixed_part`) and the
    RMS linearisation's scale.  Those are the parameter vector ``P``,
    so its casadi Functions (the window solver's cost and gradient, ``memo``) are built once
    and reused by every later sweep (the session-8 profile: ~0.4 s per window and sweep for
    the symbolic gradient alone).  The parameters enter as the constants did before: the
    numbers are the same.

    The lap's last window (``e`` the last step) ends at the line.  With ``wrap`` > 0
    (``periodic_start``, :mod:`.mloa_periodic`) its exit state is the next lap's start: the
    horizon goes on over the line, from that state with the time and the ``line_reset``
    entries restarted, through steps ``0..wrap-1`` (the first window's committed stretch, its
    decisions fixed), whose time, line deviation and limits count too.  Else the end must be
    at least as fast as the parameter ``u_ref`` (the flying-lap condition).
    """

    def __init__(self, nlp: LapNlp, D: np.ndarray, a: int, e: int, wrap: int = 0) -> None:
        inp = nlp.inp
        yl = ca.MX.sym("yw", len(D))
        x_a = ca.MX.sym("x_a", len(nlp.x_start))
        seg = _Segment(nlp, D, yl, a, e, x_a)
        X = seg.X
        lap, S, excess, weights = X[IDX["t"], -1], seg.S, list(seg.excess), list(seg.weights)
        scale = ca.MX.sym("rms_scale")
        segments, end = [seg], []
        wrap = int(wrap) if e == inp.n_steps else 0
        flying = ca.MX(-1.0)
        if wrap > 0:               # over the line: the next lap's first stretch
            mask = np.ones(X.shape[0])
            mask[list(nlp.line_reset)] = 0.0
            over = _Segment(nlp, D, yl, 0, wrap, X[:, -1] * ca.DM(mask))
            lap, S = lap + over.X[IDX["t"], -1], S + over.S
            excess += over.excess
            weights += over.weights
            segments.append(over)
        elif e == inp.n_steps:     # the flying-lap condition
            u_ref = ca.MX.sym("u_ref")
            flying = u_ref - X[IDX["u"], -1]
            end = [u_ref]
        rms = S / scale                                            # d rms = dS / (2 H rms)
        self.P = ca.vertcat(x_a, *seg.params, scale, *[q for g in segments[1:] for q in g.params], *end)
        self.parts = (yl, lap, rms, ca.vertcat(*excess), np.concatenate(weights), flying)
        self.states = ca.Function("window_states", [yl, self.P], [X])
        self.lap = ca.Function("window_lap", [yl, self.P], [lap])
        self.memo: dict = {}
        self.D, self.a, self.e, self.wrap = D, a, e, wrap
        self._segments, self._end = segments, bool(end)

    def p_value(self, nlp: LapNlp, y: np.ndarray, x_a: np.ndarray, rms0: float,
                end: EndTerms | None = None) -> np.ndarray:
        """The parameters for decision ``y`` (entries ``D`` left out), start ``x_a``, RMS ``rms0``
        and, for the lap's last window, the flying-lap condition's ``end.u_ref`` (default: the
        lap's start speed)."""
        H = float(np.sum(nlp.inp.h))
        first, *others = self._segments
        parts = [np.asarray(x_a, float).ravel(), *first.p_value(y), [2.0 * H * max(rms0, 1e-3)]]
        for g in others:
            parts += g.p_value(y)
        if self._end:
            end = end or EndTerms.fixed(nlp.x_start)
            parts.append([end.u_ref])
        return np.concatenate(parts)


class WindowProblem:
    """One window's NLP (a :class:`LapNlp` over the horizon) and its state trajectory.

    Its constraints are the track limits at every node of the horizon and, when the lap's
    ``slip_limit`` is set, ``|alpha| <= slip_limit`` on both axles' transient slip angles.
    ``cache`` keeps the :class:`WindowTemplate` of each window over the sweeps.
    """

    def __init__(self, nlp: LapNlp, y: np.ndarray, D: np.ndarray, a: int, e: int,
                 x_a: np.ndarray, rms0: float, cache: dict, end: EndTerms | None = None) -> None:
        wrap = end.wrap if end is not None else 0
        key = (a, e, D.tobytes(), wrap)
        if key not in cache:
            cache[key] = WindowTemplate(nlp, D, a, e, wrap)
        tpl = cache[key]
        pv = ca.DM(tpl.p_value(nlp, y, x_a, rms0, end))     # (a DM: numpy's ~70k entries cost 5 ms a call)
        yl, lap, rms, excess, h2, flying = tpl.parts
        self.nlp = LapNlp(yl, lap, rms, excess, h2, flying, np.array(y[D], float), nlp.lb[D], nlp.ub[D],
                          len(D), p=tpl.P, p_value=pv, memo=tpl.memo)
        self._tpl, self._pv = tpl, pv
        self.D, self.a, self.e = D, a, e

    def states(self, y_w) -> ca.DM:
        """The horizon's states for the window's decisions ``y_w``."""
        return self._tpl.states(y_w, self._pv)

    def wraps(self) -> bool:
        """True when the horizon goes on over the line (:class:`WindowTemplate`)."""
        return self._tpl.wrap > 0

    def lap_finite(self) -> bool:
        """True when the window's time (over the line too) is finite at its start point."""
        return bool(np.isfinite(float(self._tpl.lap(self.nlp.y0, self._pv))))


__all__ = ["SLIP_SCALE", "WindowTemplate", "WindowProblem", "slip_excess"]
