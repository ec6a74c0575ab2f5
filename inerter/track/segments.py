"""Tracks built from a segment description: straights, arcs and clothoid transitions.

A segment list defines the curvature as a piecewise-linear function of the
distance ``s``: a straight has ``kappa = 0``, an arc ``kappa = +-1/R`` (left
positive) and a clothoid ramps the curvature linearly from the end of the
previous segment to the start of the next one (for a closed circuit the
neighbours wrap around).  Heading is the exact integral of the curvature
(``dpsi/ds = kappa``, eq. 6.34) and the position the integral of
``(cos psi, sin psi)`` (Simpson's rule on sub-steps of at most 0.25 m).

A closed circuit must end where it started with the start heading (plus a
whole turn).  Digitising a layout by hand never achieves that exactly, so the
description names a few parameters (``closure.adjust``, e.g. a straight's
length and an arc's angle) that a least-squares solve changes, as little as
possible, until the end meets the start; ``closure.length`` optionally fixes
the lap length too.

YAML format (quantities accept unit strings)::

    name: oval
    closed: true
    ds: 1 m                       # output spacing
    width: 12 m                   # total width, split evenly (or width_left / width_right)
    start: {x: 0 m, y: 0 m, heading: 0 deg}
    segments:
      - {type: straight, length: 300 m, name: front}
      - {type: clothoid, length: 40 m}
      - {type: arc, radius: 80 m, angle: 180 deg, turn: left, name: north}
      - ...
    closure: {adjust: [front.length, north.angle, back.length], length: 1200 m}

Each segment may override ``width`` / ``width_left`` / ``width_right``.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
from scipy.interpolate import CubicHermiteSpline
from scipy.optimize import least_squares

from inerter.config import ConfigNode
from inerter.errors import InputError
from inerter.track.track import Track

#: the longest segment or circuit [m], the largest arc radius [m] and the widest track [m] a
#: layout may give: bounds around every circuit (the longest, the Nordschleife, is 20.8 km), so a
#: value past them is a unit slip (a clothoid in parsecs ended in numpy's traceback)
MAX_LENGTH, MAX_RADIUS, MAX_WIDTH = 30000.0, 1.0e5, 100.0

#: Segment types by name (filled by :func:`register_segment`).
SEGMENT_TYPES: dict[str, type] = {}

_STEP = 0.25  # [m] largest integration sub-step
_CLOSURE_TOL = 1e-6  # [m] / [rad] closure residual accepted


def register_segment(name: str) -> Callable[[type], type]:
    """Class decorator adding a segment type to :data:`SEGMENT_TYPES`."""
    def deco(cls: type) -> type:
        cls.kind = name
        SEGMENT_TYPES[name] = cls
        return cls
    return deco


class Segment:
    """A piece of track: its adjustable parameters and its curvature at both ends.

    Subclasses define ``from_node`` (parse a YAML mapping), ``params`` (name ->
    value [SI]) and ``profile(params, k_prev, k_next) -> (length, k0, k1)``.
    """

    kind = ""
    params: dict[str, float]

    def __init__(self, params: dict[str, float], name: str, widths: tuple[float | None, float | None]):
        self.params, self.name, self.widths = params, name, widths

    def profile(self, p: dict[str, float], k_prev: float, k_next: float) -> tuple[float, float, float]:
        raise NotImplementedError

    def fixed_curvature(self, p: dict[str, float]) -> float | None:
        """The segment's own (constant) curvature [1/m], or None for a transition."""
        _, k0, k1 = self.profile(p, math.nan, math.nan)
        return None if math.isnan(k0) or k0 != k1 else k0


@register_segment("straight")
class Straight(Segment):
    @classmethod
    def from_node(cls, node: ConfigNode) -> dict:
        return {"length": node.quantity("length", "m", min=0, strict_min=True, max=MAX_LENGTH)}

    def profile(self, p, k_prev, k_next):
        return p["length"], 0.0, 0.0


@register_segment("arc")
class Arc(Segment):
    @classmethod
    def from_node(cls, node: ConfigNode) -> dict:
        out = {"radius": node.quantity("radius", "m", min=0, strict_min=True, max=MAX_RADIUS)}
        angle = node.quantity("angle", "rad", default=None, min=0, strict_min=True, max=4 * np.pi)
        length = node.quantity("length", "m", default=None, min=0, strict_min=True, max=MAX_LENGTH)
        if (angle is None) == (length is None):
            raise node.error("angle", "give exactly one of angle and length", expected="angle or length")
        out["angle" if angle is not None else "length"] = angle if angle is not None else length
        out["sign"] = 1.0 if node.string("turn", choices=["left", "right"]) == "left" else -1.0
        return out

    def profile(self, p, k_prev, k_next):
        k = p["sign"] / p["radius"]
        length = p["angle"] * p["radius"] if "angle" in p else p["length"]
        return length, k, k


@register_segment("clothoid")
class Clothoid(Segment):
    @classmethod
    def from_node(cls, node: ConfigNode) -> dict:
        return {"length": node.quantity("length", "m", min=0, strict_min=True, max=MAX_LENGTH)}

    def profile(self, p, k_prev, k_next):
        return p["length"], k_prev, k_next


def _widths(node: ConfigNode, default: tuple[float | None, float | None]):
    if "width" in node:
        w = node.quantity("width", "m", min=0, strict_min=True, max=MAX_WIDTH)
        return (w / 2.0, w / 2.0)
    left = node.quantity("width_left", "m", default=default[0], min=0, max=MAX_WIDTH / 2)
    right = node.quantity("width_right", "m", default=default[1], min=0, max=MAX_WIDTH / 2)
    return (left, right)


def parse_segments(node: ConfigNode) -> list[Segment]:
    """Parse ``node.items("segments")`` into :class:`Segment` objects."""
    segs = []
    names = set()
    for i, item in enumerate(node.items("segments")):
        kind = item.string("type", choices=sorted(SEGMENT_TYPES))
        cls = SEGMENT_TYPES[kind]
        params = cls.from_node(item)
        name = item.string("name", default=f"{i}")
        if name in names:
            raise item.error("name", f"duplicate segment name {name!r}", expected="unique names")
        names.add(name)
        seg = cls(params, name, _widths(item, (None, None)))
        item.done()
        segs.append(seg)
    if not segs:
        raise node.error("segments", "empty list", expected="at least one segment")
    for i in range(len(segs) - 1):
        if segs[i].kind == segs[i + 1].kind == "clothoid":
            raise node.error(f"segments[{i + 1}]", "two clothoids in a row",
                             expected="a straight or an arc between clothoids")
    return segs


def curvature_pieces(segs: list[Segment], values: list[dict], closed: bool) -> np.ndarray:
    """The piecewise-linear curvature: rows ``(length, k0, k1)`` [m, 1/m, 1/m]."""
    n = len(segs)
    fixed = [s.fixed_curvature(v) for s, v in zip(segs, values, strict=True)]

    def neighbour(i, step, table):
        j = i + step
        while 0 <= j < n or closed:
            j %= n
            if j == i:
                return 0.0
            if table[j] is not None:
                return table[j]
            j += step
        return 0.0

    rows = []
    for i, (seg, v) in enumerate(zip(segs, values, strict=True)):
        k_prev = neighbour(i, -1, fixed)
        k_next = neighbour(i, +1, fixed)
        rows.append(seg.profile(v, k_prev, k_next))
    return np.array(rows, dtype=float)


def integrate_pieces(pieces: np.ndarray, x0: float, y0: float, psi0: float, step: float = _STEP):
    """Heading and position along piecewise-linear curvature.

    Parameters
    ----------
    pieces : ndarray, shape (m, 3)
        Rows ``(length [m], k0 [1/m], k1 [1/m])``.
    x0, y0, psi0 : float
        Start position [m] and heading [rad].
    step : float
        Largest sub-step [m].

    Returns
    -------
    s, kappa, psi, x, y : ndarray
        On the sub-step nodes (first node at 0, last at the total length).
    """
    lengths, k0, k1 = pieces.T
    counts = np.maximum(1, np.ceil(lengths / step).astype(int))
    piece = np.repeat(np.arange(len(lengths)), counts)
    frac_a = np.concatenate([np.arange(c) / c for c in counts])
    h = (lengths / counts)[piece]
    starts = np.concatenate([[0.0], np.cumsum(lengths)])
    # heading at the start of each piece: exact integral of the linear curvature
    psi_start = psi0 + np.concatenate([[0.0], np.cumsum(lengths * (k0 + k1) / 2.0)])

    def psi_at(frac):
        u = frac * lengths[piece]
        return psi_start[piece] + k0[piece] * u + (k1[piece] - k0[piece]) * u**2 / (2.0 * lengths[piece])

    frac_b = frac_a + 1.0 / counts[piece]
    pa, pm, pb = psi_at(frac_a), psi_at(0.5 * (frac_a + frac_b)), psi_at(frac_b)
    dx = h / 6.0 * (np.cos(pa) + 4.0 * np.cos(pm) + np.cos(pb))   # Simpson
    dy = h / 6.0 * (np.sin(pa) + 4.0 * np.sin(pm) + np.sin(pb))
    s = np.append(starts[piece] + frac_a * lengths[piece], starts[-1])
    psi = np.append(pa, pb[-1])
    kap = np.append(k0[piece] + (k1[piece] - k0[piece]) * frac_a, k1[-1])
    x = x0 + np.concatenate([[0.0], np.cumsum(dx)])
    y = y0 + np.concatenate([[0.0], np.cumsum(dy)])
    return s, kap, psi, x, y


class SegmentLayout:
    """A parsed segment description; :meth:`track` integrates it into a :class:`Track`."""

    def __init__(self, node: ConfigNode) -> None:
        self.file = node.file
        self.adjusted: dict[str, float] = {}
        self.name = node.string("name", default="")
        self.closed = node.boolean("closed", default=True)
        self.ds = node.quantity("ds", "m", default=1.0, min=0, strict_min=True, max=10.0)
        self.widths = _widths(node, (None, None))
        if None in self.widths:
            raise node.error("width", "missing track width", expected="width or width_left and width_right")
        start = node.sub("start", default={})
        self.x0 = start.quantity("x", "m", default=0.0)
        self.y0 = start.quantity("y", "m", default=0.0)
        self.psi0 = start.quantity("heading", "rad", default=0.0)
        start.done()
        self.segments = parse_segments(node)
        closure = node.sub("closure", default={})
        self.adjust = self._parse_adjust(closure)
        self.target_length = closure.quantity("length", "m", default=None, min=0, strict_min=True,
                                              max=MAX_LENGTH)
        closure.done()
        node.done()
        if self.adjust and not self.closed:
            raise node.error("closure", "only a closed circuit can be closed", expected="closed: true")
        first, last = self.segments[0].kind, self.segments[-1].kind
        if self.closed and len(self.segments) > 1 and first == last == "clothoid":
            raise node.error("segments[0]", "two clothoids in a row across the start line",
                             expected="a straight or an arc between clothoids")

    def _parse_adjust(self, closure: ConfigNode) -> list[tuple[int, str]]:
        raw = closure.raw("adjust", default=[])
        if not isinstance(raw, list):
            raise closure.error("adjust", f"got {raw!r}", expected="a list of segment.parameter names")
        by_name = {s.name: i for i, s in enumerate(self.segments)}
        out = []
        for item in raw:
            seg_name, _, par = str(item).rpartition(".")
            if seg_name not in by_name or par not in self.segments[by_name[seg_name]].params or par == "sign":
                valid = ", ".join(f"{s.name}.{p}" for s in self.segments for p in s.params if p != "sign")
                raise closure.error("adjust", f"unknown parameter {item!r}", expected=f"one of {valid}")
            out.append((by_name[seg_name], par))
        return out

    # -- closure -----------------------------------------------------------
    def _values(self, factors) -> list[dict]:
        values = [dict(s.params) for s in self.segments]
        for (i, par), f in zip(self.adjust, factors, strict=True):
            values[i][par] *= f
        return values

    def _end_state(self, factors):
        pieces = curvature_pieces(self.segments, self._values(factors), self.closed)
        s, _, psi, x, y = integrate_pieces(pieces, self.x0, self.y0, self.psi0)
        return s[-1], psi[-1], x[-1], y[-1]

    def closure_residuals(self, factors) -> np.ndarray:
        """End-to-start gaps ``[dx, dy, L_ref * dpsi, (length - target)]`` [m] with the adjusted
        parameters multiplied by ``factors``; ``L_ref`` is the lap length over 2 pi."""
        length, psi, x, y = self._end_state(factors)
        turns = round((psi - self.psi0) / (2.0 * math.pi))
        scale = max(length, 1.0) / (2.0 * math.pi)  # heading error as metres at the lap's radius
        res = [x - self.x0, y - self.y0, scale * (psi - self.psi0 - 2.0 * math.pi * turns)]
        if self.target_length is not None:
            res.append(length - self.target_length)
        return np.array(res)

    def solve_closure(self) -> np.ndarray:
        """Factors multiplying the adjusted parameters that close the circuit (ones when none)."""
        if not self.adjust:
            return np.ones(0)
        sol = least_squares(self.closure_residuals, np.ones(len(self.adjust)), bounds=(0.2, 5.0),
                            x_scale=1.0, xtol=1e-15, ftol=1e-15, gtol=1e-15, max_nfev=200 * len(self.adjust))
        return sol.x

    def track(self) -> Track:
        """Integrate the (closed) layout into a :class:`Track` sampled every ``ds``."""
        factors = self.solve_closure()
        if self.closed:
            res = self.closure_residuals(factors)
            if np.max(np.abs(res)) > _CLOSURE_TOL * max(1.0, self._end_state(factors)[0] / 1000.0):
                names = ", ".join(f"{self.segments[i].name}.{p}" for i, p in self.adjust) or "none"
                raise InputError(f"circuit does not close: end-start gap {np.round(res, 4).tolist()} m "
                                 f"with adjusted parameters [{names}]", file=self.file,
                                 field="closure.adjust",
                                 expected="at least 3 adjustable parameters (4 with closure.length) "
                                          "that can close the layout")
        values = self._values(factors)
        pieces = curvature_pieces(self.segments, values, self.closed)
        s_f, kap_f, psi_f, x_f, y_f = integrate_pieces(pieces, self.x0, self.y0, self.psi0)
        length = float(s_f[-1])
        keep = np.concatenate([[True], np.diff(s_f) > 0])
        s_f, kap_f, psi_f, x_f, y_f = s_f[keep], kap_f[keep], psi_f[keep], x_f[keep], y_f[keep]
        steps = max(3, int(round(length / self.ds)))
        if self.closed:
            s = np.linspace(0.0, length, steps, endpoint=False)
        else:
            s = np.linspace(0.0, length, steps + 1)
        xs = CubicHermiteSpline(s_f, x_f, np.cos(psi_f))(s)
        ys = CubicHermiteSpline(s_f, y_f, np.sin(psi_f))(s)
        l_all = pieces[:, 0]
        edges = np.concatenate([[0.0], np.cumsum(l_all)])
        idx = np.clip(np.searchsorted(edges, s, side="right") - 1, 0, len(pieces) - 1)
        u = s - edges[idx]
        l, k0, k1 = pieces[idx].T
        kap = k0 + (k1 - k0) * u / l
        turn = np.cumsum(l_all * (pieces[:, 1] + pieces[:, 2]) / 2.0)
        psi_edges = self.psi0 + np.concatenate([[0.0], turn])
        psi = psi_edges[idx] + k0 * u + (k1 - k0) * u**2 / (2.0 * l)   # exact integral of kappa
        wl = np.array([self.widths[0] if w[0] is None else w[0] for w in (g.widths for g in self.segments)])
        wr = np.array([self.widths[1] if w[1] is None else w[1] for w in (g.widths for g in self.segments)])
        self.adjusted = {f"{self.segments[i].name}.{p}": float(values[i][p]) for i, p in self.adjust}
        return Track(s, xs, ys, psi, kap, wl[idx], wr[idx], length, self.closed, self.name)


def track_from_segments(node: ConfigNode) -> Track:
    """Build a :class:`Track` from the segment description ``node`` (see module docstring)."""
    return SegmentLayout(node).track()
