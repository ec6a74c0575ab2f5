"""Static rig measurements: weights and distributions (eq. 4.1-4.6), installation
ratio and unsprung mass by regression (eq. 4.7).

Corners are ordered FL, FR, RL, RR throughout.
"""

from __future__ import annotations

import numpy as np

G = 9.80665  # standard gravity [m/s^2]


def weight_summary(corner_mass: np.ndarray, wheelbase: float) -> dict:
    """Total mass, weight distributions and CoG position from corner weights.

    Parameters
    ----------
    corner_mass : array (4,)
        Corner weights as masses [kg] (FL, FR, RL, RR).
    wheelbase : float
        Wheelbase [m].

    Returns
    -------
    dict
        ``total_mass`` [kg] (eq. 4.1), ``long_wdist``, ``lat_wdist``, ``diag_wdist`` [%]
        (eq. 4.2-4.4), ``a`` and ``b`` [m] (eq. 4.5-4.6; CoG to front and rear axle, by
        moment balance: the front axle carries M g b / wb).
    """
    w = np.asarray(corner_mass, dtype=float)
    fl, fr, rl, rr = w
    tot = fl + fr + rl + rr  # eq. (4.1)
    long_ = (fl + fr) / tot * 100.0  # eq. (4.2)
    lat = (fl + rl) / tot * 100.0  # eq. (4.3)
    diag = (fl + rr) / tot * 100.0  # eq. (4.4)
    # eq. (4.5) prints b = (1 - Long_WDist) wb, but by moment balance (front load = M g b / wb)
    # that product is the CoG-to-FRONT distance; we keep the physics: a = (1 - Long_WDist) wb
    a = (1.0 - long_ / 100.0) * wheelbase  # eq. (4.5), moment balance
    b = wheelbase - a  # eq. (4.6)
    return {"total_mass": tot, "long_wdist": long_, "lat_wdist": lat, "diag_wdist": diag, "a": a, "b": b}


def sprung_summary(corner_mass: np.ndarray, unsprung_mass: np.ndarray, wheelbase: float) -> dict:
    """Sprung mass and its CoG position (the re-calculation after eq. 4.6).

    Parameters
    ----------
    corner_mass, unsprung_mass : array (4,)
        Corner weights and unsprung masses [kg].
    wheelbase : float
        [m]

    Returns
    -------
    dict
        ``sprung_mass`` [kg], ``sprung_long_wdist`` [%], ``a_sprung``, ``b_sprung`` [m].
    """
    ws = np.asarray(corner_mass, float) - np.asarray(unsprung_mass, float)
    s = weight_summary(ws, wheelbase)
    return {
        "sprung_mass": s["total_mass"],
        "sprung_long_wdist": s["long_wdist"],
        "a_sprung": s["a"],
        "b_sprung": s["b"],
        "sprung_corner_mass": ws,
    }


def regression_slope(x: np.ndarray, y: np.ndarray) -> tuple[float, float, float]:
    """Least-squares slope of y = m x + c with its standard error.

    Parameters
    ----------
    x, y : array (n,)
        Samples.

    Returns
    -------
    slope, stderr, r2 : float
    """
    x = np.asarray(x, float)
    y = np.asarray(y, float)
    xm, ym = x - x.mean(), y - y.mean()
    sxx = float(xm @ xm)
    if sxx <= 0.0 or x.size < 3:
        return float("nan"), float("inf"), 0.0
    m = float(xm @ ym) / sxx
    res = ym - m * xm
    dof = max(x.size - 2, 1)
    se = float(np.sqrt((res @ res) / dof / sxx))
    syy = float(ym @ ym)
    r2 = 1.0 - float(res @ res) / syy if syy > 0 else 0.0
    return m, se, r2


def unsprung_mass_from_test(pad_force: np.ndarray, hub_acc: np.ndarray) -> tuple[float, float]:
    """Unsprung mass from the disconnected-corner test, CPL = m_u * a_hub (eq. 4.7).

    Parameters
    ----------
    pad_force : array (n,)
        Dynamic pad load [N] (static part removed or not: the intercept absorbs it).
    hub_acc : array (n,)
        Hub acceleration [m/s^2].

    Returns
    -------
    m_u, stderr : float
        [kg]
    """
    m, se, _ = regression_slope(hub_acc, pad_force)  # eq. (4.7)
    return m, se


def installation_ratio_from_test(actuator_disp: np.ndarray, strut_disp: np.ndarray) -> tuple[float, float]:
    """Installation ratio IR = wheel travel / damper-line travel from the springs-off test.

    The gradient of actuator displacement against strut displacement (fig. 4-27).

    Returns
    -------
    ir, stderr : float
        [-]
    """
    m, se, _ = regression_slope(strut_disp, actuator_disp)
    return m, se
