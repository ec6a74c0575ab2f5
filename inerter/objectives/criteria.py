"""The suspension objectives of section 7.4: J1 mechanical grip, J2 aerodynamic grip, J3 balance.

Inputs are half-car FRFs per unit road displacement, for the front-road and
rear-road inputs separately, sampled on one frequency grid (the last axis);
leading axes broadcast (a batch of setups).  Modal FRFs follow the
decomposition of :mod:`inerter.objectives.weighting`: unit heave lifts both
axles by 1, unit (length-scaled) pitch lifts them by ``2a/wb`` and ``-2b/wb``.
"""

from __future__ import annotations

import numpy as np


def modal(h_front, h_rear, a: float, b: float) -> tuple[np.ndarray, np.ndarray]:
    """Heave and pitch FRFs from the per-axle-input FRFs.

    Parameters
    ----------
    h_front, h_rear : complex arrays (..., n_f)
        Response to a unit front / rear road input.
    a, b : float
        CoG to front / rear axle [m].

    Returns
    -------
    heave, pitch : complex arrays (..., n_f)
        Response to unit pure heave (z_rF = z_rR = 1) and unit pitch
        (z_rF = 2a/wb, z_rR = -2b/wb), eq. (7.5)-(7.6) inverted.
    """
    wb = a + b
    hf, hr = np.asarray(h_front), np.asarray(h_rear)
    return hf + hr, (2 * a / wb) * hf - (2 * b / wb) * hr


def weighted_rms(frf, weight) -> np.ndarray:
    """RMS over the frequency samples of WF * |FRF|, eq. (7.9), (7.13), (7.15)."""
    return np.sqrt(np.mean((np.asarray(weight) * np.abs(frf)) ** 2, axis=-1))


def cog_shift(cpl_front, cpl_rear, w_front: float, w_rear: float, wb: float):
    """Longitudinal shift of the dynamic CoG, eq. (7.14), linearised about the static loads.

    ``E = (1 - WDist_Dyn) wb - a`` with ``WDist_Dyn`` = front share of the total
    (static + dynamic) load, eq. (4.23).  To first order in the dynamic loads
    ``E = wb (W_F dF_R - W_R dF_F) / W^2``, a linear FRF [m per m of road input].

    Parameters
    ----------
    cpl_front, cpl_rear : complex arrays
        Contact-patch-load FRFs [N/m].
    w_front, w_rear : float
        Static axle loads [N].
    wb : float
        Wheelbase [m].
    """
    W = w_front + w_rear
    return wb * (w_front * np.asarray(cpl_rear) - w_rear * np.asarray(cpl_front)) / W**2


def weighted_objectives(
    frf: dict,
    wf_heave,
    wf_pitch,
    *,
    a: float,
    b: float,
    w_front: float,
    w_rear: float,
    q_front: float = 0.5,
    q_rear: float = 0.5,
) -> np.ndarray:
    """J1, J2, J3 of eq. (7.4)-(7.16).

    Parameters
    ----------
    frf : dict
        ``{"cpl_front", "cpl_rear", "rh_front", "rh_rear"}`` -> (h_front_input, h_rear_input)
        complex arrays (..., n_f) [N/m, m/m].
    wf_heave, wf_pitch : arrays (n_f,)
        Modal weights, eq. (7.7)-(7.8).
    a, b : float
        CoG to axles [m].
    w_front, w_rear : float
        Static axle loads [N].
    q_front, q_rear : float
        Axle weights q_f, q_r of eq. (7.4), (7.12) in [0, 1].

    Returns
    -------
    array (..., 3)
        J1 [N/m], J2 [m/m], J3 [m/m].
    """
    wb = a + b
    modes = {k: modal(*frf[k], a, b) for k in ("cpl_front", "cpl_rear", "rh_front", "rh_rear")}
    j1 = j2 = j3 = 0.0
    for m, wf in enumerate((wf_heave, wf_pitch)):  # eq. (7.10), (7.11), (7.16): heave + pitch
        j1 = (
            j1
            + q_front * weighted_rms(modes["cpl_front"][m], wf)
            + q_rear * weighted_rms(modes["cpl_rear"][m], wf)
        )
        j2 = (
            j2
            + q_front * weighted_rms(modes["rh_front"][m], wf)
            + q_rear * weighted_rms(modes["rh_rear"][m], wf)
        )
        e = cog_shift(modes["cpl_front"][m], modes["cpl_rear"][m], w_front, w_rear, wb)
        j3 = j3 + weighted_rms(e, wf)
    return np.stack(np.broadcast_arrays(j1, j2, j3), axis=-1)
