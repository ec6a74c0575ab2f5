"""All tyre links of a ride model evaluated together, with lift-off.

Tyre models (:mod:`inerter.model.tyres`) hold scalar parameters; the bank groups links
of the same model class and, when the class broadcasts over array-valued parameters
(checked once against link-by-link evaluation), evaluates a whole group in one call.
Classes that do not broadcast are evaluated link by link.
"""

from __future__ import annotations

import numpy as np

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
        want = np.stack([np.asarray(t.force(x[:, i], v[:, i]), dtype=float) for i, t in enumerate(tyres)], axis=1)
    except Exception:  # noqa: BLE001 -- any failure means "does not broadcast"
        return None
    if got.shape != want.shape or not np.allclose(got, want, rtol=1e-12, atol=1e-9):
        return None
    return obj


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
        for cls, idx in by_cls.items():
            tyres = [links[i].tyre for i in idx]
            obj = _stacked(tyres) if len(tyres) > 1 else tyres[0]
            self.groups.append((np.array(idx), obj, tyres))

    def force(self, x: np.ndarray, v: np.ndarray) -> np.ndarray:
        """Total dynamic force of each link, ``w F(x, v)`` [N] (before lift-off)."""
        if len(self.groups) == 1 and self.groups[0][1] is not None:
            return self.weight * self.groups[0][1].force(x, v)
        out = np.empty(np.broadcast_shapes(x.shape, v.shape))
        for idx, obj, tyres in self.groups:
            if obj is not None:
                out[..., idx] = obj.force(x[..., idx], v[..., idx])
            else:
                for j, t in zip(idx, tyres):
                    out[..., j] = t.force(x[..., j], v[..., j])
        return self.weight * out

    def correction(self, x: np.ndarray, v: np.ndarray, static: np.ndarray) -> np.ndarray:
        """``f`` [N]: nonlinear-with-lift-off force minus the linearised force."""
        lin = self.kw * x + self.cw * v
        F = lin if self.linear else self.force(x, v)
        return np.maximum(F, -static) - lin  # contact force cannot pull


__all__ = ["TyreBank"]
