"""Digressive (bilinear) dampers of a ride model: the time-domain force correction.

A corner with a :class:`~inerter.parameters.car.DigressiveDamper` keeps its linear network
(main damper at the low-speed rate ``c_low``); the simulation adds, in parallel with the
network element, the excess of the bilinear law over that rate,

    f(v) = (c_high - c_low) sign(v) (|v| - v_knee)   for |v| > v_knee, else 0,

on the unit's travel rate ``v`` (wheel frame: ``G q'``, minus the installation spring's
deflection rate when the element has one).  Behind an installation spring the excess acts
inside it, in parallel with the unit: its force reaches the terminals through k_i as
``H f``, ``H = k_i / (k_i + K_unit) = 1 - K_e(s) / k_i``, realised exactly by a copy of the
element's realisation (:mod:`.statespace`).  It enters the state-space form as an input,
evaluated once per step like the nonlinear tyre's correction (:mod:`.simulate`).  Below the
knee it vanishes, so the FRFs (small amplitude) are those of the linear network.

Approximation: the unit rate the law sees leaves out the unit motion caused by the excess's
own force through k_i (an explicit scheme cannot take it: including its fast states
diverged), an error of order |K_unit| / k_i (tests: 3.6 % of the peak contact load at
k_i = 2 MN/m, 0.4 % at 20 MN/m, against the exact series model).  Evaluating the law on the
terminal rate and bypassing k_i (the virtual rig's and refine's approximation) made the
thesis car's hub-on-k_i mode unstable for stiff, strongly digressive dampers.
"""

from __future__ import annotations

import numpy as np

from inerter.model.ride.model import RideModel


def bilinear_excess(v, v_knee, dc):
    """Force of a bilinear damper minus its low-speed linear part [N].

    Parameters
    ----------
    v : array_like
        Damper velocity [m/s] (compression positive).
    v_knee : array_like
        Knee velocity [m/s], > 0.
    dc : array_like
        High-speed minus low-speed rate, ``c_high - c_low`` [N s/m] (negative: digressive).

    Returns
    -------
    ndarray
        ``dc sign(v) (|v| - v_knee)`` above the knee, 0 below (broadcast shape).
    """
    v = np.asarray(v, dtype=float)
    return dc * (v - np.clip(v, -v_knee, v_knee))


def digressive_elements(model: RideModel) -> list:
    """Indices of the model's elements with a digressive damper law."""
    return [i for i, e in enumerate(model.elements) if e.digressive is not None]


class DamperBank:
    """Excess forces of every digressive element, rows (batch, ..., n_d) at once.

    ``active = False`` (the linear simulation) makes every correction zero."""

    def __init__(self, model: RideModel) -> None:
        self.index = digressive_elements(model)
        self.n = len(self.index)
        self.active = True
        if self.n:
            law = [model.elements[i].digressive for i in self.index]  # (c_low, v_knee, c_high) (B,)
            c_low = np.stack([d[0] for d in law], axis=-1)
            self.knee = np.stack([d[1] for d in law], axis=-1)[:, None, :]  # (B, 1, n_d)
            self.dc = (np.stack([d[2] for d in law], axis=-1) - c_low)[:, None, :]

    def correction(self, v: np.ndarray) -> np.ndarray:
        """Excess forces [N] for element travel rates ``v`` (B, rows, n_d) [m/s]."""
        if not self.active:
            return np.zeros_like(v)
        return bilinear_excess(v, self.knee, self.dc)


def damper_step_ratio(model: RideModel, dt: float) -> float:
    """Largest ``|c_high - c_low| g^T M^{-1} g dt`` of the digressive elements: the step ratio
    of their explicit correction (compare :data:`~inerter.model.ride.tyrebank.RHO_MAX`)."""
    idx = digressive_elements(model)
    if not idx:
        return 0.0
    Minv = np.linalg.inv(model.M)
    rho = 0.0
    for i in idx:
        el = model.elements[i]
        dc = np.abs(el.digressive[2] - el.digressive[0])
        inv_m = np.einsum("bi,bij,bj->b", el.G, Minv, el.G)
        rho = max(rho, float(np.max(dc * inv_m * dt)))
    return rho


__all__ = ["DamperBank", "bilinear_excess", "damper_step_ratio", "digressive_elements"]
