"""Two-dimensional lookup tables (aero maps, engine maps) for numpy and casadi alike.

``bilinear`` (default): bilinear interpolation on a regular grid, written out for numpy and a
casadi ``linear`` interpolant for symbols (the same numbers).  ``spline``: a cubic B-spline
(casadi ``bspline`` interpolant, smooth first derivatives for the optimal-control solver), used for
numbers too so both paths agree.  Inputs are clamped to the grid's edges.
"""

from __future__ import annotations

import numpy as np

from inerter.model.vehicle import ops


class Table2:
    """``f(x, y)`` from values on the grid ``x`` x ``y`` (both increasing).

    Parameters
    ----------
    x, y : array_like
        Grid breakpoints, strictly increasing, at least two each.
    values : array_like, shape (len(x), len(y))
        Table values.
    label : str
        Name of the casadi interpolant.
    method : {"bilinear", "spline"}
        Interpolation (a spline needs at least 4 breakpoints per axis).
    """

    METHODS = ("bilinear", "spline")

    def __init__(self, x, y, values, label: str = "table", method: str = "bilinear") -> None:
        self.x, self.y = np.asarray(x, float), np.asarray(y, float)
        self.v = np.asarray(values, float)
        if self.v.shape != (len(self.x), len(self.y)):
            raise ValueError(f"table shape {self.v.shape} != ({len(self.x)}, {len(self.y)})")
        if len(self.x) < 2 or len(self.y) < 2 or np.any(np.diff(self.x) <= 0) or np.any(np.diff(self.y) <= 0):
            raise ValueError("breakpoints must increase, at least two per axis")
        if method not in self.METHODS:
            raise ValueError(f"interpolation must be one of {self.METHODS}")
        if method == "spline" and (len(self.x) < 4 or len(self.y) < 4):
            raise ValueError("a spline table needs at least 4 breakpoints per axis")
        self.label, self.method = label, method
        self._ca = None

    def _casadi(self):
        if self._ca is None:
            import casadi as ca

            kind = "linear" if self.method == "bilinear" else "bspline"
            self._ca = ca.interpolant(self.label, kind, [self.x, self.y], self.v.ravel(order="F"))
        return self._ca

    def __call__(self, x, y):
        x = ops.fmin(ops.fmax(x, self.x[0]), self.x[-1])
        y = ops.fmin(ops.fmax(y, self.y[0]), self.y[-1])
        if ops.is_symbolic(x, y):
            import casadi as ca

            n = max(getattr(a, "shape", (1, 1))[0] for a in (x, y))

            def parts(a):
                rows = getattr(a, "shape", (1, 1))[0]
                return [a[i] for i in range(rows)] if rows > 1 else [a] * n

            f = self._casadi()
            vals = [f(ca.vertcat(a, b)) for a, b in zip(parts(x), parts(y), strict=True)]
            return vals[0] if n == 1 else ca.vertcat(*vals)
        xa, ya = np.broadcast_arrays(np.asarray(x, float), np.asarray(y, float))
        if self.method == "spline":
            pts = np.vstack([xa.ravel(), ya.ravel()])
            out = self._casadi()(pts).full().reshape(xa.shape)
            return float(out) if out.ndim == 0 else out
        i = np.clip(np.searchsorted(self.x, xa, side="right") - 1, 0, len(self.x) - 2)
        j = np.clip(np.searchsorted(self.y, ya, side="right") - 1, 0, len(self.y) - 2)
        tx = (xa - self.x[i]) / (self.x[i + 1] - self.x[i])
        ty = (ya - self.y[j]) / (self.y[j + 1] - self.y[j])
        v = self.v
        out = (
            (1 - tx) * (1 - ty) * v[i, j]
            + tx * (1 - ty) * v[i + 1, j]
            + (1 - tx) * ty * v[i, j + 1]
            + tx * ty * v[i + 1, j + 1]
        )
        return float(out) if out.ndim == 0 else out
