"""Single-degree-of-freedom system with a spring, a damper and an inerter to the base (chapter 3).

The mass ``M`` [kg] sits on a spring ``k`` [N/m], a damper ``c`` [N s/m] and an
inerter ``b`` [kg] in parallel, all connected to a moving base ``z``.  All
functions broadcast over their arguments (e.g. an array of inertances).
"""

from __future__ import annotations

import numpy as np

LN_2PCT = float(np.log(0.02))  # the 2 % settling band of eq. (3.34)


def natural_frequency(M, k, b=0.0):
    """Undamped natural frequency [rad/s], ``sqrt(k / (M + b))``.

    Parameters
    ----------
    M : array_like
        Mass [kg].
    k : array_like
        Spring stiffness [N/m].
    b : array_like
        Inertance [kg].
    """
    return np.sqrt(np.asarray(k, float) / (np.asarray(M, float) + b))  # eq. (3.25)


def damping_ratio(M, k, c, b=0.0):
    """Damping ratio [-], ``c / (2 sqrt((M + b) k))``  (eq. 3.26)."""
    return np.asarray(c, float) / (2.0 * np.sqrt((np.asarray(M, float) + b) * k))  # eq. (3.26)


def settling_time(M, k, c, b=0.0):
    """2 % settling time [s] of the free response.

    For an under-damped system this is eq. (3.34), ``|ln 0.02| / (xi w_n)``, the
    time at which the exponential envelope falls to 2 %.  For xi >= 1 the
    envelope is that of the slowest pole, ``w_n (xi - sqrt(xi^2 - 1))`` (an
    extension: the thesis defines tau_s for the under-damped case only).
    """
    wn = natural_frequency(M, k, b)
    xi = damping_ratio(M, k, c, b)
    rate = np.where(xi < 1.0, xi * wn, wn * (xi - np.sqrt(np.maximum(xi**2 - 1.0, 0.0))))
    with np.errstate(divide="ignore"):
        return -LN_2PCT / rate  # eq. (3.34)


def absorption_frequency(k, b):
    """Vibration-absorption frequency [rad/s], ``sqrt(k / b)`` (infinite without an inerter)."""
    b = np.asarray(b, float)
    with np.errstate(divide="ignore"):
        return np.sqrt(np.asarray(k, float) / b)


def high_frequency_transmissibility(M, b):
    """Limit of |X/Z| as w -> infinity [-], ``b / (M + b)``."""
    return np.asarray(b, float) / (np.asarray(M, float) + b)


def transmissibility(omega, M, k, c, b=0.0):
    """Complex transmissibility X/Z at angular frequency ``omega`` [rad/s].

    ``G(jw) = (k - b w^2 + j c w) / (k - (M + b) w^2 + j c w)``  (eq. 3.21); its
    magnitude is eq. (3.22).  The phase is taken from the complex value, which
    is eq. (3.23) on the correct branch (eq. 3.23's ``atan`` alone folds the
    phase into +-90 deg).
    """
    w = np.asarray(omega, float)
    jw = 1j * w
    return (b * jw**2 + c * jw + k) / ((M + b) * jw**2 + c * jw + k)  # eq. (3.21)


def free_response(t, M, k, c, b=0.0, x0=0.2, v0=0.0):
    """Displacement x(t) [m] released from ``x0`` [m], ``v0`` [m/s] with the base at rest.

    Under-damped eq. (3.30), critically damped eq. (3.32), over-damped eq. (3.33).
    Scalars for M, k, c, b; ``t`` [s] an array.
    """
    t = np.asarray(t, float)
    wn = float(natural_frequency(M, k, b))
    xi = float(damping_ratio(M, k, c, b))
    if np.isclose(xi, 1.0, rtol=0, atol=1e-12):
        return np.exp(-wn * t) * (x0 + (v0 + wn * x0) * t)  # eq. (3.32)
    if xi < 1.0:
        wd = wn * np.sqrt(1.0 - xi**2)
        return np.exp(-xi * wn * t) * (x0 * np.cos(wd * t)
                                      + (v0 + xi * wn * x0) / wd * np.sin(wd * t))  # eq. (3.30)
    r = np.sqrt(xi**2 - 1.0)
    A = v0 + wn * x0 * (xi + r)
    B = -v0 + wn * x0 * (-xi + r)
    return (A * np.exp((-xi + r) * wn * t) + B * np.exp((-xi - r) * wn * t)) / (2.0 * wn * r)  # eq. (3.33)


def study(M: float, k: float, c: float, inertances, x0: float = 0.2, v0: float = 0.0,
          f_max: float = 20.0, n_freq: int = 801, t_end: float = 3.0, n_time: int = 1501) -> dict:
    """The chapter-3 study of one SDOF for several inertances.

    Returns
    -------
    dict
        ``cases``: per inertance ``b`` [kg] the natural frequency [rad/s and Hz],
        damping ratio, settling time [s], absorption frequency [rad/s],
        high-frequency transmissibility; ``curves``: frequency [Hz], complex
        transmissibility (n_b, n_freq), time [s], free response (n_b, n_time).
    """
    bs = np.asarray(inertances, float)
    f = np.linspace(0.0, f_max, n_freq)
    t = np.linspace(0.0, t_end, n_time)
    cases = []
    G = np.empty((bs.size, f.size), complex)
    X = np.empty((bs.size, t.size))
    for i, b in enumerate(bs):
        wn = float(natural_frequency(M, k, b))
        xi = float(damping_ratio(M, k, c, b))
        cases.append({
            "inertance_kg": float(b),
            "natural_frequency_rad_s": wn,
            "natural_frequency_hz": wn / (2 * np.pi),
            "damping_ratio": xi,
            "regime": "under-damped" if xi < 1 else ("critically damped" if xi == 1 else "over-damped"),
            "settling_time_s": float(settling_time(M, k, c, b)),
            "absorption_frequency_rad_s": float(absorption_frequency(k, b)),
            "high_frequency_transmissibility": float(high_frequency_transmissibility(M, b)),
        })
        G[i] = transmissibility(2 * np.pi * f, M, k, c, b)
        X[i] = free_response(t, M, k, c, b, x0, v0)
    return {"inputs": {"mass_kg": M, "stiffness_n_m": k, "damping_ns_m": c, "x0_m": x0, "v0_m_s": v0},
            "cases": cases,
            "curves": {"frequency_hz": f, "transmissibility": G, "time_s": t, "displacement_m": X,
                       "inertance_kg": bs}}
