"""Corner weights -> mass, weight distributions and CoG position (section 4.5.1)."""

from __future__ import annotations

import numpy as np

from inerter.errors import InputError

CORNERS = ("FL", "FR", "RL", "RR")


def weight_distribution(corner_weights, wheelbase=None) -> dict:
    """Total, front, cross and left weight fractions and the CoG's distances to the axles.

    Parameters
    ----------
    corner_weights : array_like, shape (4,)
        Corner weights FL, FR, RL, RR, as masses [kg] (the rig's load cells / g).
    wheelbase : float, optional
        Wheelbase [m]; with it, ``a`` and ``b`` are returned.

    Returns
    -------
    dict
        ``total_kg`` (eq. 4.1), ``front_pct`` (4.2), ``left_pct`` (4.3),
        ``cross_pct`` (4.4, FL + RR), and ``a_m``, ``b_m`` (4.5, 4.6) when the
        wheelbase is given.
    """
    w = np.asarray(corner_weights, float)
    if w.shape != (4,) or not np.all(np.isfinite(w)) or np.any(w <= 0):
        raise InputError(f"got {w.tolist()}", field="corner_weights",
                         expected="four positive finite corner weights FL, FR, RL, RR")
    fl, fr, rl, rr = w
    tot = fl + fr + rl + rr  # eq. (4.1)
    out = {
        "total_kg": tot,
        "front_pct": (fl + fr) / tot * 100.0,  # eq. (4.2)
        "left_pct": (fl + rl) / tot * 100.0,  # eq. (4.3)
        "cross_pct": (fl + rr) / tot * 100.0,  # eq. (4.4)
    }
    if wheelbase is not None:
        b = (1.0 - out["front_pct"] / 100.0) * wheelbase  # eq. (4.5)
        out["b_m"] = b
        out["a_m"] = wheelbase - b  # eq. (4.6)
    return {k: float(v) for k, v in out.items()}
