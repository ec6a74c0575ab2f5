"""MLOA level 1: shortest-path and minimum-curvature lines, their crossing points and sections.

Thesis section 6.4.1-6.4.3.  A line is the lateral offset ``n_i`` [m] (left
positive) of each point of the track's planning grid, ``P_i = C_i + n_i N_i``
with the centreline point ``C_i`` and unit left normal ``N_i``; this is eq.
(6.29)'s ``P_i = LB_i + alpha_i (UB_i - LB_i)`` with ``alpha_i = (n_i - lo_i) /
(hi_i - lo_i)`` between the bounds

    lo_i = -(w_right_i - half_width),   hi_i = w_left_i - half_width

(the track limits less the car's half width and a margin).  Both problems are
NLPs in ``n`` with these bounds (eq. 6.30), built with casadi and solved by
IPOPT with exact second derivatives:

* shortest path (SP): ``J = sum_i |P_{i+1} - P_i|`` (eq. 6.31-6.32; the
  thesis prints the increment as ``sqrt(x_i^2 + y_i^2)``, the chord length
  ``sqrt(dx_i^2 + dy_i^2)`` is meant);
* minimum curvature (MCP): ``J = sum_i k_i^2`` (eq. 6.35 without its square
  root, which has the same minimiser), ``k_i = dpsi_i / ds_i`` (eq. 6.34) with
  the turning angle ``dpsi_i = atan2(a x b, a . b)`` between the chords
  ``a = P_i - P_{i-1}`` and ``b = P_{i+1} - P_i`` (the heading difference of
  eq. 6.34 without its 2 pi wrap) and ``ds_i = (|a| + |b|) / 2``.

On a closed circuit the point after the last is the first, which is the
continuity condition ``alpha_1 = alpha_n`` (eq. 6.33) built into the indexing.

The crossing points of the two lines split the lap into sections (fig. 6-17);
section ``j`` of the racing line is ``eps_j SP + (1 - eps_j) MCP`` (eq. 6.36,
6.38).  At a crossing the two lines coincide, so the blended line is
continuous whatever the weights; a smooth ramp of length ``transition`` around
each section boundary also makes it tangent-continuous.  The thesis also splits
the lap at the start line (k crossings give m = k + 1 sections), which suits
its lap that starts and ends there; on a closed lap the two lines generally lie
apart at the start line, so two different weights there make the line swerve
across the track within the ramp.  By default the section holding the start
line therefore runs across it (m = k; ``split_at_start=True`` gives the
thesis's split).  :meth:`LevelOne.blend_line` evaluates the line for numpy
weights or casadi symbols (for the level-2 NLP).
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Callable

import casadi as ca
import numpy as np

from inerter.errors import AnalysisError, InputError
from inerter.progress import progress
from inerter.track.sections import (
    CROSSING_TOL,
    MIN_SECTION,
    TRANSITION,
    crossing_points,
    section_weights,
    sections_from_crossings,
)
from inerter.track.track import Track

__all__ = [  # the section kernels are re-exported from inerter.track.sections
    "CROSSING_TOL", "DEFAULT_DS", "DEFAULT_HALF_WIDTH", "LINE_OBJECTIVES", "LevelOne", "MIN_SECTION",
    "TRANSITION", "blend_line", "crossing_points", "level1_lines", "line_points", "minimum_curvature",
    "offset_bounds", "path_curvature", "path_length", "plan", "register_objective", "section_weights",
    "sections_from_crossings", "shortest_path", "solve_line",
]

DEFAULT_DS = 5.0          # [m] planning grid spacing
DEFAULT_HALF_WIDTH = 1.0  # [m] car half width + margin kept from each boundary

_IPOPT = {"ipopt.print_level": 0, "print_time": False, "ipopt.sb": "yes", "ipopt.tol": 1e-9,
          "ipopt.max_iter": 1000}


# -- geometry kernels (numpy arrays or casadi column vectors) -------------------------------
def _is_casadi(v) -> bool:
    return isinstance(v, (ca.SX, ca.MX, ca.DM))


def _shift(v, k: int):
    """``v[i + k]`` cyclically (numpy or casadi column)."""
    if _is_casadi(v):
        n = v.shape[0]
        k %= n
        return ca.vertcat(v[k:], v[:k]) if k else v
    return np.roll(v, -k)


def line_points(track: Track, n):
    """Points of the line at offsets ``n`` [m] on the track's grid: ``(x, y)`` [m], eq. (6.29)."""
    nx, ny = -np.sin(track.psi), np.cos(track.psi)
    if _is_casadi(n):
        return ca.DM(track.x) + ca.DM(nx) * n, ca.DM(track.y) + ca.DM(ny) * n
    n = np.asarray(n, dtype=float)
    return track.x + n * nx, track.y + n * ny


def _chords(track: Track, n):
    x, y = line_points(track, n)
    return _shift(x, 1) - x, _shift(y, 1) - y   # chord i: P_i -> P_{i+1} (cyclic)


def path_length(track: Track, n):
    """Length of the line at offsets ``n`` on the grid of ``track`` [m], eq. (6.31)-(6.32).

    Includes the closing chord of a circuit; ``n`` may be a numpy array or a casadi column.
    """
    dx, dy = _chords(track, n)
    if _is_casadi(n):
        seg = ca.sqrt(dx**2 + dy**2)
        return ca.sum1(seg if track.closed else seg[:-1])
    seg = np.hypot(dx, dy)
    return float(np.sum(seg if track.closed else seg[:-1]))


def path_curvature(track: Track, n):
    """Discrete curvature of the line at each point [1/m], eq. (6.34) (see module docstring).

    For an open track the two end points get zero curvature.
    """
    ax, ay = _chords(track, n)
    bx, by = ax, ay
    ax, ay = _shift(ax, -1), _shift(ay, -1)     # chord P_{i-1} -> P_i
    if _is_casadi(n):
        turn = ca.atan2(ax * by - ay * bx, ax * bx + ay * by)
        ds = 0.5 * (ca.sqrt(ax**2 + ay**2) + ca.sqrt(bx**2 + by**2))
        kap = turn / ds
        if not track.closed:
            mask = np.ones(track.n_points)
            mask[[0, -1]] = 0.0
            kap = kap * ca.DM(mask)
        return kap
    turn = np.arctan2(ax * by - ay * bx, ax * bx + ay * by)
    kap = turn / (0.5 * (np.hypot(ax, ay) + np.hypot(bx, by)))
    if not track.closed:
        kap[[0, -1]] = 0.0
    return kap


def offset_bounds(track: Track, half_width: float):
    """Bounds ``(lo, hi)`` of the offset [m]: the limits less ``half_width``.

    Raises
    ------
    InputError
        Where the track is narrower than the car (``lo > hi``).
    """
    lo = -(track.w_right - half_width)
    hi = track.w_left - half_width
    bad = np.flatnonzero(lo > hi)
    if bad.size:
        i = int(bad[0])
        raise InputError(f"track {track.name!r} is {track.w_left[i] + track.w_right[i]:.2f} m wide at "
                         f"s = {track.s[i]:.1f} m", field="half_width",
                         expected=f"a car narrower than the track (half width {half_width:g} m)")
    return lo, hi


# -- the two NLPs ------------------------------------------------------------------------------
#: Level-1 line objectives by name: ``builder(track) -> J(n)`` for a casadi column ``n``.
LINE_OBJECTIVES: dict[str, Callable[[Track], Callable]] = {}


def register_objective(name: str):
    """Decorator adding a line objective ``builder(track) -> J(n)`` to :data:`LINE_OBJECTIVES`
    under ``name``."""
    def deco(builder):
        LINE_OBJECTIVES[name] = builder
        return builder
    return deco


@register_objective("shortest")
def _length_objective(track: Track):
    return lambda v: path_length(track, v)                      # eq. (6.32), [m]


@register_objective("min_curvature")
def _curvature_objective(track: Track):
    scale = track.ds**2   # sum (k_i ds)^2: O(turning angle^2), same minimiser as eq. (6.35)
    return lambda v: scale * ca.sumsqr(path_curvature(track, v))


def solve_line(track: Track, objective: str, *, half_width: float = DEFAULT_HALF_WIDTH, x0=None,
               ipopt_options: dict | None = None):
    """Solve one level-1 NLP (eq. 6.30): minimise a named objective over the offsets.

    Parameters
    ----------
    track : Track
        The planning grid (one decision variable per sample).
    objective : str
        A name from :data:`LINE_OBJECTIVES` ("shortest", "min_curvature").
    half_width : float
        Distance kept from each boundary [m].
    x0 : ndarray, optional
        Initial offsets [m] (default the centreline).
    ipopt_options : dict, optional
        Extra casadi/IPOPT options.

    Returns
    -------
    n : ndarray
        Offsets [m].
    stats : dict
        ``iterations``, ``seconds``, ``objective`` (its value at the solution).

    Raises
    ------
    AnalysisError
        IPOPT did not converge.
    """
    if objective not in LINE_OBJECTIVES:
        raise InputError(f"unknown line objective {objective!r}", field="objective",
                         expected="one of " + ", ".join(sorted(LINE_OBJECTIVES)))
    lo, hi = offset_bounds(track, half_width)
    x0 = np.zeros(track.n_points) if x0 is None else np.asarray(x0, dtype=float)
    v = ca.SX.sym("n", track.n_points)
    opts = dict(_IPOPT)
    opts.update(ipopt_options or {})
    solver = ca.nlpsol(objective, "ipopt", {"x": v, "f": LINE_OBJECTIVES[objective](track)(v)}, opts)
    start = time.perf_counter()
    sol = solver(x0=np.clip(x0, lo, hi), lbx=lo, ubx=hi)
    stats = solver.stats()
    if not stats.get("success", False):
        raise AnalysisError(f"{objective} line NLP did not converge on track {track.name!r}: "
                            f"{stats.get('return_status')}", field=objective)
    n = np.clip(np.asarray(sol["x"], dtype=float).ravel(), lo, hi)
    return n, {"iterations": int(stats.get("iter_count", -1)), "seconds": time.perf_counter() - start,
               "objective": float(sol["f"])}


def shortest_path(track: Track, **options):
    """Shortest path within the limits (eq. 6.30-6.33); ``solve_line(track, "shortest", ...)``."""
    return solve_line(track, "shortest", **options)


def minimum_curvature(track: Track, **options):
    """Minimum-curvature path within the limits (eq. 6.30, 6.33-6.35);
    ``solve_line(track, "min_curvature", ...)``; ``stats["objective"]`` is ``sum_i (k_i ds)^2``."""
    return solve_line(track, "min_curvature", **options)


# -- the level-1 result and the racing-line blend (eq. 6.36-6.38) ------------------------------
@dataclasses.dataclass(frozen=True, eq=False)
class LevelOne:
    """The two level-1 lines on a planning grid, their crossings and sections.

    Attributes
    ----------
    track : Track
        The planning grid (the input track resampled).
    n_shortest, n_min_curvature : ndarray, shape (n,)
        Offsets of the SP and MCP lines [m].
    lower, upper : ndarray, shape (n,)
        Offset bounds used [m].
    crossings : ndarray
        Crossing points [m].
    sections : ndarray, shape (m, 2)
        Section ``(start, end)`` [m] (``start < 0`` for a section spanning the start line).
    transition : float
        Weight ramp length [m].
    stats : dict
        Solver statistics of both NLPs.
    """

    track: Track
    n_shortest: np.ndarray
    n_min_curvature: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
    crossings: np.ndarray
    sections: np.ndarray
    transition: float
    stats: dict

    @property
    def n_sections(self) -> int:
        """Number m of racing-line weights."""
        return len(self.sections)

    def weights(self, s=None) -> np.ndarray:
        """Section weights at ``s`` (default the planning grid): shape (len(s), m)."""
        s = self.track.s if s is None else s
        return section_weights(self.sections, s, self.track.length, self.track.closed, self.transition)

    def offsets(self, s=None):
        """``(n_MCP, n_SP - n_MCP)`` at ``s`` [m] (periodic linear interpolation)."""
        if s is None:
            return self.n_min_curvature, self.n_shortest - self.n_min_curvature
        tr = self.track
        grid = np.append(tr.s, tr.length) if tr.closed else tr.s

        def at(v):
            vals = np.append(v, v[0]) if tr.closed else v
            return np.interp(tr.wrap(s), grid, vals)

        n_mcp = at(self.n_min_curvature)
        return n_mcp, at(self.n_shortest) - n_mcp

    def blend_line(self, eps, s=None):
        """The racing line for section weights ``eps`` (eq. 6.36-6.38).

        ``n(s) = n_MCP(s) + (n_SP(s) - n_MCP(s)) * sum_j W_j(s) eps_j``: eps = 1
        gives the shortest path, 0 the minimum-curvature path.

        Parameters
        ----------
        eps : array_like (m,) or casadi SX/MX/DM column (m, 1)
            Weights, normally in [0, 1].
        s : array_like, optional
            Distances [m] (default the planning grid).

        Returns
        -------
        ndarray (len(s),) or casadi column (len(s), 1)
            Offsets [m].
        """
        n_mcp, dn = self.offsets(s)
        W = self.weights(s)
        if _is_casadi(eps):
            if eps.shape != (self.n_sections, 1):
                raise ValueError(f"eps has shape {eps.shape}, expected ({self.n_sections}, 1)")
            return ca.DM(n_mcp) + ca.DM(dn) * ca.mtimes(ca.DM(W), eps)
        eps = np.asarray(eps, dtype=float)
        if eps.shape == ():
            eps = np.full(self.n_sections, float(eps))
        if eps.shape != (self.n_sections,):
            raise InputError(f"{eps.size} weights", field="eps",
                             expected=f"{self.n_sections} section weights")
        return n_mcp + dn * (W @ eps)

    def casadi_function(self, s=None) -> ca.Function:
        """``racing_line(eps) -> n`` as a casadi Function (for level-2 NLPs)."""
        eps = ca.SX.sym("eps", self.n_sections)
        return ca.Function("racing_line", [eps], [self.blend_line(eps, s)], ["eps"], ["n"])

    def line_track(self, eps, *, name: str | None = None) -> Track:
        """The line for weights ``eps`` (see :meth:`blend_line`) as a :class:`Track` named ``name``.

        Its ``s`` and ``kappa`` are the distance and curvature along the line.
        """
        return self.track.follow(self.blend_line(eps), name=name or f"{self.track.name} racing line")

    def summary(self) -> dict:
        """JSON-ready numbers: lengths, curvature measures, crossings and sections."""
        tr = self.track
        out = {"ds": tr.ds, "points": tr.n_points, "sections": self.n_sections,
               "crossings": self.crossings.tolist(), "section_bounds": self.sections.tolist()}
        for key, n in (("centreline", np.zeros(tr.n_points)), ("shortest", self.n_shortest),
                       ("min_curvature", self.n_min_curvature)):
            k = path_curvature(tr, n)
            out[key] = {"length": path_length(tr, n), "max_curvature": float(np.max(np.abs(k))),
                        "rms_curvature": float(np.sqrt(np.mean(k**2)))}
        out["solver"] = self.stats
        return out

    def to_dict(self) -> dict:
        """Plain arrays for ``inerter.artefact.write_tree``."""
        return {"track": self.track.to_dict(), "n_shortest": self.n_shortest,
                "n_min_curvature": self.n_min_curvature, "lower": self.lower, "upper": self.upper,
                "crossings": self.crossings, "sections": self.sections, "transition": self.transition}


def plan(track: Track, *, ds: float = DEFAULT_DS, half_width: float = DEFAULT_HALF_WIDTH,
         crossing_tol: float = CROSSING_TOL, min_section: float = MIN_SECTION,
         transition: float = TRANSITION, split_at_start: bool = False,
         ipopt_options: dict | None = None) -> LevelOne:
    """Level 1 of the MLOA: SP and MCP lines, crossing points and sections.

    Parameters
    ----------
    track : Track
        The circuit (resampled to ``ds`` for planning).
    ds : float
        Planning grid spacing [m] (one offset per point).
    half_width : float
        Distance kept from each boundary [m] (car half width + margin).
    crossing_tol, min_section : float
        See :func:`inerter.track.sections.crossing_points` [m].
    transition : float
        Section-boundary ramp length [m] (see :func:`inerter.track.sections.section_weights`), > 0.
    split_at_start : bool
        The start line bounds a section too (the thesis's m = k + 1; see the
        module docstring for why the default is False on a closed lap).
    ipopt_options : dict, optional
        Extra IPOPT options.

    Returns
    -------
    LevelOne
    """
    if not transition > 0:
        raise InputError(f"{transition!r} m", field="transition", expected="> 0 m")
    if not half_width >= 0:
        raise InputError(f"{half_width!r} m", field="half_width", expected=">= 0 m")
    grid = track.resample(ds)
    lo, hi = offset_bounds(grid, half_width)
    with progress(f"level 1: racing lines on {track.name or 'track'}", total=2) as task:
        n_sp, st_sp = shortest_path(grid, half_width=half_width, ipopt_options=ipopt_options)
        task.advance()
        n_mcp, st_mcp = minimum_curvature(grid, half_width=half_width, ipopt_options=ipopt_options)
        task.advance()
    cross = crossing_points(grid.s, n_sp - n_mcp, grid.length, grid.closed, tol=crossing_tol,
                            min_section=min_section)
    secs = sections_from_crossings(cross, grid.length, grid.closed, split_at_start=split_at_start)
    return LevelOne(grid, n_sp, n_mcp, lo, hi, cross, secs, float(transition),
                    {"shortest": st_sp, "min_curvature": st_mcp})


def blend_line(level_one: LevelOne, eps, s=None):
    """Module-level form of :meth:`LevelOne.blend_line`: the line of ``level_one`` for weights ``eps`` at
    distances ``s`` (default its planning grid)."""
    return level_one.blend_line(eps, s)


def level1_lines(track: Track, **options) -> dict:
    """The level-1 lines of ``track`` as plain arrays: ``s`` [m] and offsets ``shortest``,
    ``min_curvature`` [m], plus ``crossings`` and ``sections`` (see :func:`plan` for ``options``)."""
    res = plan(track, **options)
    return {"s": res.track.s, "shortest": res.n_shortest, "min_curvature": res.n_min_curvature,
            "crossings": res.crossings, "sections": res.sections}
