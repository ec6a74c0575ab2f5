"""All tyre links of a ride model evaluated together, with lift-off.

Tyre models (:mod:`inerter.model.tyres`) hold scalar parameters; the bank groups links
of the same model class and, when the class broadcasts over array-valued parameters
(checked once against link-by-link evaluation), evaluates a whole group in one call.
Classes that do not broadcast are evaluated link by link.  Models listed in
:data:`FUSED` also have a fused kernel on the stacked ``[x, v]`` array (fewer array
operations per time step); it is used only if it reproduces the model's own ``force``
at probe points.
"""

from __future__ import annotations

import numpy as np

from inerter.model.ride.dampers import damper_step_ratio
from inerter.model.ride.model import RideModel


def _stacked(tyres: list):
    """An instance of the tyres' class whose parameters are arrays over the links, or None."""
    cls = type(tyres[0])
    obj = object.__new__(cls)
    names = list(tyres[0].as_dict())
    for k in names:
        setattr(obj, k, np.array([getattr(t, k) for t in tyres], dtype=float))
    rng = np.random.default_rng(0)  # fixed probe points: deterministic
    x = rng.normal(scale=0.01, size=(3, len(tyres)))
    v = rng.normal(scale=0.2, size=(3, len(tyres)))
    try:
        got = np.asarray(obj.force(x, v), dtype=float)
        want = np.stack(
            [np.asarray(t.force(x[:, i], v[:, i]), dtype=float) for i, t in enumerate(tyres)], axis=1
        )
    except Exception:  # noqa: BLE001 -- any failure means "does not broadcast"
        return None
    if got.shape != want.shape or not np.allclose(got, want, rtol=1e-12, atol=1e-9):
        return None
    return obj


#: model name -> builder(tyres, weight) of f([x, v]) -> w F(x, v): fused kernels (verified at use)
FUSED: dict = {}


def fused(name: str):
    """Register a fused-kernel builder for the tyre model ``name``."""

    def deco(fn):
        FUSED[name] = fn
        return fn

    return deco


@fused("exponential")
def _fused_exponential(tyres, w):
    """w F = w (a e^{-b|x|} + k_t0) x + w (d e^{-n|v|} + c_t0) v, eq. (5.7)-(5.8), on y = [x, v]."""
    p = {k: np.array([getattr(t, k) for t in tyres]) for k in ("a", "b", "k_t0", "d", "n", "c_t0")}
    rate = -np.concatenate([p["b"], p["n"]])
    amp = np.concatenate([w * p["a"], w * p["d"]])
    floor = np.concatenate([w * p["k_t0"], w * p["c_t0"]])
    nt = len(tyres)

    def force(y):
        g = (np.exp(np.abs(y) * rate) * amp + floor) * y
        return g[..., :nt] + g[..., nt:]

    return force


@fused("linear")
def _fused_linear(tyres, w):
    """w F = w (k_t x + c_t v) on y = [x, v]."""
    coef = np.concatenate([w * np.array([t.k_t for t in tyres]), w * np.array([t.c_t for t in tyres])])
    nt = len(tyres)

    def force(y):
        g = y * coef
        return g[..., :nt] + g[..., nt:]

    return force


class TyreBank:
    """Force correction ``f = max(w F(x, v), -F_static) - w (k x + c v)`` for every link.

    ``x``, ``v`` have shape (..., n_t); ``F_static`` (rows, n_t) is the static load of each
    link (all ``w`` tyres); the linear part (k, c) is each tyre's ``linearised()``.
    """

    def __init__(self, model: RideModel) -> None:
        links = model.tyres
        self.n = len(links)
        self.weight = np.array([t.weight for t in links])
        lin = np.array([t.tyre.linearised() for t in links])
        self.kw = self.weight * lin[:, 0]
        self.cw = self.weight * lin[:, 1]
        self.static = np.stack([t.static_load for t in links], axis=-1)  # (B, n_t)
        self.groups = []
        by_cls: dict = {}
        for i, t in enumerate(links):
            by_cls.setdefault(type(t.tyre), []).append(i)
        self.linear = all(getattr(cls, "name", "") == "linear" for cls in by_cls)
        for _cls, idx in by_cls.items():
            tyres = [links[i].tyre for i in idx]
            obj = _stacked(tyres) if len(tyres) > 1 else tyres[0]
            self.groups.append((np.array(idx), obj, tyres))
        self.linw = np.concatenate([self.kw, self.cw])
        self._fused = self._build_fused()

    def _build_fused(self):
        """The fused kernel of the bank's single model, if registered and it checks out."""
        if len(self.groups) != 1:
            return None
        tyres = self.groups[0][2]
        builder = FUSED.get(getattr(type(tyres[0]), "name", ""))
        if builder is None:
            return None
        fn = builder(tyres, self.weight)
        rng = np.random.default_rng(1)
        y = np.concatenate(
            [rng.normal(scale=0.01, size=(4, self.n)), rng.normal(scale=0.2, size=(4, self.n))], 1
        )
        want = self.force(y[:, : self.n], y[:, self.n :])
        return fn if np.allclose(fn(y), want, rtol=1e-12, atol=1e-9) else None

    def correction_y(self, y: np.ndarray, static: np.ndarray) -> np.ndarray:
        """:meth:`correction` on the stacked ``y = [x, v]`` (..., 2 n_t)."""
        nt = self.n
        g = y * self.linw
        lin = g[..., :nt] + g[..., nt:]
        if self.linear:
            return np.maximum(lin, -static) - lin
        F = self._fused(y) if self._fused is not None else self.force(y[..., :nt], y[..., nt:])
        return np.maximum(F, -static) - lin  # contact force cannot pull

    def force(self, x: np.ndarray, v: np.ndarray) -> np.ndarray:
        """Total dynamic force of each link, ``w F(x, v)`` [N] (before lift-off)."""
        if len(self.groups) == 1 and self.groups[0][1] is not None:
            return self.weight * self.groups[0][1].force(x, v)
        out = np.empty(np.broadcast_shapes(x.shape, v.shape))
        for idx, obj, tyres in self.groups:
            if obj is not None:
                out[..., idx] = obj.force(x[..., idx], v[..., idx])
            else:
                for j, t in zip(idx, tyres, strict=True):
                    out[..., j] = t.force(x[..., j], v[..., j])
        return self.weight * out

    def correction(self, x: np.ndarray, v: np.ndarray, static: np.ndarray) -> np.ndarray:
        """``f`` [N]: nonlinear-with-lift-off force minus the linearised force."""
        lin = self.kw * x + self.cw * v
        F = lin if self.linear else self.force(x, v)
        return np.maximum(F, -static) - lin  # contact force cannot pull


RHO_MAX = 0.5  # largest explicit-correction step ratio accepted (see :func:`auto_substeps`)


def _tangent_spread(tyre, k_lin: float, c_lin: float) -> tuple:
    """Largest deviation of the tyre's tangent (dF/dx, dF/dv) from its linearisation over
    |x| <= 50 mm, |v| <= 2 m/s, and at lift-off (the whole linear force is corrected)."""
    x, v = np.meshgrid(np.linspace(-0.05, 0.05, 41), np.linspace(-2.0, 2.0, 81))
    try:
        kx, cv = (np.asarray(a, dtype=float) for a in tyre.jacobian(x, v))
    except NotImplementedError:
        hx, hv = 1e-7, 1e-5
        kx = (tyre.force(x + hx, v) - tyre.force(x - hx, v)) / (2 * hx)
        cv = (tyre.force(x, v + hv) - tyre.force(x, v - hv)) / (2 * hv)
    return max(np.max(np.abs(kx - k_lin)), k_lin), max(np.max(np.abs(cv - c_lin)), c_lin)


def auto_substeps(model: RideModel, dt: float) -> int:
    """Internal steps per output step that keep the explicit tyre correction well inside
    its stability region: ``dc dt / m_u`` and ``sqrt(dk / m_u) dt`` at most ``RHO_MAX``,
    with dk, dc the tangent spread of :func:`_tangent_spread` and m_u the hub mass.
    1 for ordinary cars at 1 kHz (thesis car: 0.31 and 0.16)."""
    rho = 0.0
    for t in model.tyres:
        m_u = float(np.min(model.M[:, t.u, t.u]))
        k_lin, c_lin = t.tyre.linearised()
        dk, dc = _tangent_spread(t.tyre, k_lin, c_lin)
        rho = max(rho, t.weight * dc * dt / m_u, np.sqrt(t.weight * dk / m_u) * dt)
    rho = max(rho, damper_step_ratio(model, dt))  # digressive dampers, same explicit scheme
    return max(1, int(np.ceil(rho / RHO_MAX)))


__all__ = ["FUSED", "RHO_MAX", "TyreBank", "auto_substeps", "fused"]
