"""The track: centreline, heading, curvature and widths as functions of distance.

A :class:`Track` holds samples on a grid of the distance ``s`` along its
centreline (thesis section 6.2.6, figure 6-9: ``x_t(s), y_t(s), psi_t(s),
k_t(s)``) plus the widths to the left and right boundaries.  Conventions:

* ``s`` [m] starts at 0 at the start/finish line; for a closed circuit the
  samples are an open list (``s[-1] < length``, the sample at ``length`` is the
  first one again); for an open track ``s[-1] == length``;
* heading ``psi`` [rad] is measured from the x axis, counter-clockwise,
  unwrapped (continuous along ``s``);
* curvature ``kappa = dpsi/ds`` [1/m] (eq. 6.34) is positive in a left-hand
  corner; the lateral offset ``n`` [m] is positive to the left, so the left
  boundary is at ``n = w_left`` and the right one at ``n = -w_right``.

Between samples, positions, heading and curvature are interpolated with cubic
splines (periodic for closed circuits) and widths linearly.
"""

from __future__ import annotations

import dataclasses
from functools import cached_property

import numpy as np
from scipy.interpolate import CubicSpline
from scipy.spatial import cKDTree

from inerter.errors import InputError
from inerter.track.smoothing import (
    arc_length,
    chord_parameter,
    curve_spline,
    heading_curvature,
    smooth_uniform,
)

#: Default smoothing length [m] for measured centrelines (see inerter.track.smoothing).
DEFAULT_SMOOTHING_LENGTH = 20.0


@dataclasses.dataclass(frozen=True, eq=False)
class Track:
    """A track sampled along its centreline.

    Attributes
    ----------
    s : ndarray, shape (n,)
        Distance along the centreline [m], increasing, ``s[0] == 0``.
    x, y : ndarray, shape (n,)
        Centreline position [m].
    psi : ndarray, shape (n,)
        Heading [rad], unwrapped.
    kappa : ndarray, shape (n,)
        Curvature [1/m], positive to the left.
    w_left, w_right : ndarray, shape (n,)
        Distance from the centreline to the left / right boundary [m].
    length : float
        Length of the centreline [m] (a full lap for a closed circuit).
    closed : bool
        Closed circuit (s is periodic with period ``length``).
    name : str
        A label.
    """

    s: np.ndarray
    x: np.ndarray
    y: np.ndarray
    psi: np.ndarray
    kappa: np.ndarray
    w_left: np.ndarray
    w_right: np.ndarray
    length: float
    closed: bool = True
    name: str = ""

    def __post_init__(self) -> None:
        n = len(self.s)
        for f in ("s", "x", "y", "psi", "kappa", "w_left", "w_right"):
            arr = np.asarray(getattr(self, f), dtype=float)
            if arr.shape != (n,):
                raise ValueError(f"Track.{f} has shape {arr.shape}, expected ({n},)")
            if not np.all(np.isfinite(arr)):
                raise ValueError(f"Track.{f} holds non-finite values")
            arr.setflags(write=False)
            object.__setattr__(self, f, arr)
        if n < 3 or np.any(np.diff(self.s) <= 0) or self.s[0] != 0.0:
            raise ValueError("Track.s must start at 0 and increase (>= 3 samples)")
        end = self.s[-1]
        if (self.closed and not self.length > end) or (not self.closed and abs(self.length - end) > 1e-9):
            raise ValueError("Track.length inconsistent with s and closed")
        object.__setattr__(self, "length", float(self.length))

    # -- grid --------------------------------------------------------------
    @property
    def n_points(self) -> int:
        """Number of samples."""
        return len(self.s)

    @property
    def ds(self) -> float:
        """Mean sample spacing [m]."""
        return self.length / (self.n_points if self.closed else self.n_points - 1)

    @property
    def turning(self) -> float:
        """Total change of heading over the track [rad] (about +-2 pi for a circuit)."""
        if not self.closed:
            return float(self.psi[-1] - self.psi[0])
        return float(np.unwrap(np.append(self.psi, self.psi[0]))[-1] - self.psi[0])

    def wrap(self, s):
        """Map distances into the track: modulo the lap when closed, clipped when open."""
        s = np.asarray(s, dtype=float)
        return np.mod(s, self.length) if self.closed else np.clip(s, 0.0, self.length)

    # -- interpolants (built on first use) ----------------------------------
    def _nodes(self, values):
        if self.closed:
            return np.append(self.s, self.length), np.concatenate([values, values[:1]], axis=0)
        return self.s, values

    @cached_property
    def _splines(self):
        bc = "periodic" if self.closed else "not-a-knot"
        t, xy = self._nodes(np.column_stack([self.x, self.y]))
        rate = self.turning / self.length if self.closed else 0.0
        _, psi_d = self._nodes(self.psi - rate * self.s)
        if self.closed:
            psi_d[-1] = psi_d[0]
        _, kap = self._nodes(self.kappa)
        return (CubicSpline(t, xy, bc_type=bc, axis=0), CubicSpline(t, psi_d, bc_type=bc), rate,
                CubicSpline(t, kap, bc_type=bc))

    def position(self, s):
        """Centreline position at ``s``: ``(x, y)`` [m], arrays shaped like ``s``."""
        xy = self._splines[0](self.wrap(s))
        return xy[..., 0], xy[..., 1]

    def heading(self, s):
        """Centreline heading at ``s`` [rad] (continuous within one lap)."""
        sw = self.wrap(s)
        _, psi_d, rate, _ = self._splines
        return psi_d(sw) + rate * sw

    def curvature(self, s):
        """Centreline curvature at ``s`` [1/m]."""
        return self._splines[3](self.wrap(s))

    def widths(self, s):
        """Widths ``(w_left, w_right)`` at ``s`` [m] (linear interpolation)."""
        sw = self.wrap(s)
        t, w = self._nodes(np.column_stack([self.w_left, self.w_right]))
        return np.interp(sw, t, w[:, 0]), np.interp(sw, t, w[:, 1])

    def normal(self, s):
        """Unit normal pointing left at ``s``: ``(-sin psi, cos psi)``."""
        psi = self.heading(s)
        return -np.sin(psi), np.cos(psi)

    def offset_point(self, s, n):
        """The point at lateral offset ``n`` [m] (left positive) from the centreline at ``s``.

        Returns
        -------
        x, y : ndarray
            Position [m], broadcast over ``s`` and ``n``.
        """
        x, y = self.position(s)
        nx, ny = self.normal(s)
        return x + np.asarray(n) * nx, y + np.asarray(n) * ny

    def boundaries(self):
        """Left and right boundary polylines on the sample grid: ``(xl, yl), (xr, yr)`` [m]."""
        nx, ny = -np.sin(self.psi), np.cos(self.psi)
        return ((self.x + self.w_left * nx, self.y + self.w_left * ny),
                (self.x - self.w_right * nx, self.y - self.w_right * ny))

    # -- derived tracks ------------------------------------------------------
    def resample(self, ds: float) -> Track:
        """The same track on a uniform grid of spacing close to ``ds`` [m].

        The spacing is adjusted so that a whole number of steps fits the length.
        """
        if not ds > 0:
            raise InputError(f"spacing {ds!r} m", field="ds", expected="> 0 m")
        steps = max(3, int(round(self.length / ds)))
        if self.closed:
            s = np.linspace(0.0, self.length, steps, endpoint=False)
        else:
            s = np.linspace(0.0, self.length, steps + 1)
        x, y = self.position(s)
        wl, wr = self.widths(s)
        return Track(s, x, y, self.heading(s), self.curvature(s), wl, wr, self.length, self.closed,
                     self.name)

    def project(self, x, y, *, ordered: bool = False):
        """Curvilinear coordinates ``(s, n)`` of points: nearest centreline point and offset.

        Parameters
        ----------
        x, y : array_like
            Points [m], within about a sample spacing of the width of the track.
        ordered : bool
            The points are a line in driving order (e.g. a racing line).  Where
            the nearest centreline point lies on another branch of the circuit
            (the crossover of a figure-eight such as Suzuka), the foot point
            is restarted between those of the neighbouring points.

        Returns
        -------
        s : ndarray
            Distance of the foot point [m].
        n : ndarray
            Lateral offset, left positive [m].
        """
        px, py = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
        _, idx = cKDTree(np.column_stack([self.x, self.y])).query(np.column_stack([px.ravel(), py.ravel()]))
        s = self.s[idx]
        qx, qy = px.ravel(), py.ravel()
        if ordered and s.size > 2:
            s = self._continue_branch(s, qx, qy)
        for _ in range(4):  # Newton on the tangential error, curvature included
            cx, cy = self.position(s)
            psi = self.heading(s)
            tx, ty = np.cos(psi), np.sin(psi)
            along = (qx - cx) * tx + (qy - cy) * ty
            off = -(qx - cx) * ty + (qy - cy) * tx
            s = s + along / np.maximum(1.0 - self.curvature(s) * off, 0.1)
            s = self.wrap(s)
        cx, cy = self.position(s)
        nx, ny = self.normal(s)
        n = (qx - cx) * nx + (qy - cy) * ny
        return s.reshape(px.shape), n.reshape(px.shape)

    def _continue_branch(self, s, qx, qy):
        """Replace foot points that jump to another branch (see :meth:`project`)."""
        chord = np.concatenate([[0.0], np.cumsum(np.hypot(np.diff(qx), np.diff(qy)))])
        total = chord[-1] + (np.hypot(qx[0] - qx[-1], qy[0] - qy[-1]) if self.closed else 0.0)
        guess = s[0] + chord * (self.length / total)
        half = 0.5 * self.length
        dev = np.mod(s - guess + half, self.length) - half if self.closed else s - guess
        # the line's own progress tracks the centreline's to a few percent; a branch jump is far off
        good = np.abs(dev) < 0.1 * self.length
        if good.all() or good.sum() < 2:
            return s
        idx = np.arange(s.size)
        if self.closed:
            s_good = np.unwrap(s[good], period=self.length)
            return self.wrap(np.interp(idx, idx[good], s_good))
        return np.where(good, s, np.interp(idx, idx[good], s[good]))

    def follow(self, n, *, smoothing_length: float = 0.0, name: str | None = None) -> Track:
        """The track whose centreline is the line at offsets ``n`` [m] on this track's grid.

        Widths become the distances from the line to this track's boundaries,
        ``w_left - n`` and ``w_right + n``, measured along this track's normals.
        This is how a racing line is handed to a lap-time solver that drives
        along a Track's centreline.  The line's points are interpolated with
        ``smoothing_length`` [m] (0: exactly); ``name`` labels the result.
        """
        n = np.asarray(n, dtype=float)
        if n.shape != self.s.shape:
            raise ValueError(f"offsets have shape {n.shape}, expected {self.s.shape}")
        x, y = self.offset_point(self.s, n)
        # a line on a limit has width 0 there (clip the rounding, not real excursions)
        wl = np.where(np.abs(self.w_left - n) < 1e-9, 0.0, self.w_left - n)
        wr = np.where(np.abs(self.w_right + n) < 1e-9, 0.0, self.w_right + n)
        return from_centreline(x, y, wl, wr, closed=self.closed,
                               smoothing_length=smoothing_length, ds=self.ds,
                               name=name if name is not None else f"{self.name} line")

    # -- plain data ----------------------------------------------------------
    def to_dict(self) -> dict:
        """A nested dict of arrays and scalars (for ``inerter.artefact.write_tree``)."""
        return {f.name: getattr(self, f.name) for f in dataclasses.fields(self)}

    @classmethod
    def from_dict(cls, data: dict) -> Track:
        """Inverse of :meth:`to_dict` (also accepts ``read_tree``'s numpy scalars)."""
        kw = {f.name: data[f.name] for f in dataclasses.fields(cls)}
        kw.update(length=float(kw["length"]), closed=bool(kw["closed"]), name=str(kw["name"]))
        return cls(**kw)


def _validate_points(x, y, w_left, w_right, file):
    arrays = []
    for name, a in (("x", x), ("y", y), ("w_left", w_left), ("w_right", w_right)):
        a = np.asarray(a, dtype=float)
        if a.ndim != 1:
            raise InputError(f"got shape {a.shape}", file=file, field=name, expected="a 1-D array")
        bad = np.flatnonzero(~np.isfinite(a))
        if bad.size:
            raise InputError(f"non-finite value at point {bad[0]}", file=file, field=name,
                             expected="finite numbers")
        arrays.append(a)
    if len({len(a) for a in arrays}) != 1:
        raise InputError("x, y and widths differ in length", file=file, field="points")
    for name, a in (("w_left", arrays[2]), ("w_right", arrays[3])):
        if np.any(a < 0):
            i = int(np.flatnonzero(a < 0)[0])
            raise InputError(f"negative width {a[i]:g} m at point {i}", file=file, field=name,
                             expected=">= 0 m")
    return arrays


def from_centreline(x, y, w_left, w_right, *, closed: bool = True,
                    smoothing_length: float = DEFAULT_SMOOTHING_LENGTH, ds: float | None = None,
                    name: str = "", file: str | None = None) -> Track:
    """Build a :class:`Track` from centreline points and widths.

    The points are smoothed (``smoothing_length``, see
    :mod:`inerter.track.smoothing`), re-parametrised by arc length and sampled
    every ``ds``; heading and curvature come from the spline's analytic
    derivatives.

    Parameters
    ----------
    x, y : array_like, shape (n,)
        Centreline points [m] in driving order.  For a closed circuit the last
        point should not repeat the first (a repeated point is dropped).
    w_left, w_right : array_like, shape (n,)
        Widths to the left and right boundary [m].
    closed : bool
        Closed circuit.
    smoothing_length : float
        Smoothing length L [m]; 0 interpolates the points exactly.
    ds : float, optional
        Output spacing [m]; default the median spacing of the input points.
    name : str
        A label.
    file : str, optional
        Source file, for error messages.

    Returns
    -------
    Track
    """
    x, y, wl, wr = _validate_points(x, y, w_left, w_right, file)
    keep = np.concatenate([[True], np.hypot(np.diff(x), np.diff(y)) > 1e-9])
    x, y, wl, wr = x[keep], y[keep], wl[keep], wr[keep]
    if closed and len(x) > 1 and np.hypot(x[-1] - x[0], y[-1] - y[0]) <= 1e-9:
        x, y, wl, wr = x[:-1], y[:-1], wl[:-1], wr[:-1]
    if len(x) < 4:
        raise InputError(f"only {len(x)} distinct points", file=file, field="points",
                         expected="at least 4 points")
    if smoothing_length < 0:
        raise InputError(f"{smoothing_length:g} m", file=file, field="smoothing_length", expected=">= 0 m")
    t = chord_parameter(x, y, closed)
    spacing = float(np.median(np.diff(t)))
    raw = curve_spline(t, np.column_stack([x, y]), closed)
    # uniform resampling in the chord parameter, fine enough for the filter
    h = spacing if smoothing_length <= 0 else min(spacing, smoothing_length / 4.0)
    if smoothing_length > 0:
        m = max(8, int(np.ceil(t[-1] / h)))
        tk = np.linspace(0.0, t[-1], m, endpoint=not closed)
        pts = smooth_uniform(raw(tk), t[-1] / (m if closed else m - 1), smoothing_length, closed)
        tk_full = np.append(tk, t[-1]) if closed else tk
        curve = curve_spline(tk_full, pts, closed)
    else:
        tk_full, curve = t, raw
    sk = arc_length(curve, tk_full)
    length = float(sk[-1])
    out_ds = spacing if ds is None else float(ds)
    if not out_ds > 0:
        raise InputError(f"{out_ds:g} m", file=file, field="ds", expected="> 0 m")
    steps = max(3, int(round(length / out_ds)))
    s = np.linspace(0.0, length, steps, endpoint=False) if closed else np.linspace(0.0, length, steps + 1)
    tq = _invert_arc_length(curve, tk_full, sk, s)
    pos, d1, d2 = curve(tq), curve(tq, 1), curve(tq, 2)
    psi, kappa = heading_curvature(d1, d2)
    wl_n = np.append(wl, wl[0]) if closed else wl
    wr_n = np.append(wr, wr[0]) if closed else wr
    # widths follow the raw chord parameter, which the smoothed curve shares
    return Track(s, pos[:, 0], pos[:, 1], psi, kappa, np.interp(tq, t, wl_n), np.interp(tq, t, wr_n),
                 length, closed, name)


def _invert_arc_length(curve, tk, sk, s):
    """Parameter values where the arc length of ``curve`` equals ``s`` (Newton, 3 steps)."""
    t = np.interp(s, sk, tk)
    idx = np.clip(np.searchsorted(tk, t, side="right") - 1, 0, len(tk) - 2)
    nodes, weights = np.polynomial.legendre.leggauss(5)
    for _ in range(3):
        a = tk[idx]
        half = 0.5 * (t - a)
        tq = (0.5 * (a + t))[:, None] + half[:, None] * nodes[None, :]
        d = curve(tq.ravel(), 1).reshape(tq.shape + (2,))
        partial = half * (np.hypot(d[..., 0], d[..., 1]) @ weights)
        speed = np.hypot(*curve(t, 1).T)
        t = t - (sk[idx] + partial - s) / speed
    return t
