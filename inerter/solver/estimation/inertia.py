"""Body mass and inertias from rig runs: the apparent mass of eq. (5.1) generalised to
pitch and roll, J = M(jw) / theta''(jw), with the moments of the four measured
suspension forces (eq. 4.14) about the CoG.
"""

from __future__ import annotations

import numpy as np

from inerter.solver.estimation.derived import body_moments, body_motion


def apparent_inertia(
    force: np.ndarray,
    body_acc: np.ndarray,
    mode: str,
    *,
    a: float,
    b: float,
    track_front: float,
    track_rear: float,
) -> np.ndarray:
    """Apparent sprung mass (heave) or inertia (pitch, roll) as a complex FRF.

    Parameters
    ----------
    force : complex array (4, m)
        Suspension forces into the body at FL, FR, RL, RR [N].
    body_acc : complex array (4, m)
        Body accelerations above the wheels [m/s^2].
    mode : {"heave", "pitch", "roll"}
        Which body degree of freedom.
    a, b : float
        CoG to front and rear axle [m].
    track_front, track_rear : float
        [m]

    Returns
    -------
    complex array (m,)
        [kg] for heave, [kg m^2] for pitch and roll.
    """
    mom = body_moments(force, a, b, track_front, track_rear)[mode]
    acc = body_motion(body_acc, a + b, track_front, track_rear, a)[mode]
    return mom / acc  # eq. (5.1) per degree of freedom


def band_estimate(
    value: np.ndarray, weight: np.ndarray, n_independent: float | None = None
) -> tuple[float, float]:
    """Weighted mean of the real part over a band and its standard error.

    Parameters
    ----------
    value : complex array (m,)
        Apparent mass or inertia.
    weight : array (m,)
        Weights (coherence).
    n_independent : float, optional
        Independent points among the m.

    Returns
    -------
    mean, stderr : float
    """
    v = np.real(np.asarray(value))
    w = np.asarray(weight, float)
    ok = np.isfinite(v) & (w > 0)
    v, w = v[ok], w[ok]
    if v.size < 3:
        return float("nan"), float("inf")
    mu = float(np.sum(w * v) / np.sum(w))
    var = float(np.sum(w * (v - mu) ** 2) / np.sum(w))
    n = float(v.size if n_independent is None else max(min(n_independent * v.size / ok.size, v.size), 2))
    return mu, float(np.sqrt(var / (n - 1)))
