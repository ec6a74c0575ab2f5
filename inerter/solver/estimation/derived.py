"""Derived frequency responses of a rig run (chapter 4.5.5, eq. 4.13-4.23, 5.1).

All inputs are complex spectra (or FRFs) of measured channels against one common
reference, so every ratio below is independent of the reference.  Sign convention
(z up, compression positive): ``x_rel = x_hub - x_body`` (suspension compression),
``x_tyre = x_input - x_hub`` (tyre compression), ``F_susp = CPL - m_u * a_hub`` is the
force the suspension pushes into the body.  The thesis writes eq. (4.14) and (4.17) with
the opposite signs; the ratios (dynamic stiffnesses) come out the same.
"""

from __future__ import annotations

import numpy as np


def displacement_from_acceleration(acc: np.ndarray, omega: np.ndarray) -> np.ndarray:
    """x(jw) = a(jw) / (jw)^2 = -a / w^2  [m per reference unit]."""
    return -np.asarray(acc) / np.asarray(omega) ** 2


def suspension_force(cpl: np.ndarray, hub_acc: np.ndarray, m_u) -> np.ndarray:
    """Suspension force from the unsprung-mass equation of motion, eq. (4.14) [N].

    Parameters
    ----------
    cpl : complex array
        Dynamic contact-patch load (compression positive) [N].
    hub_acc : complex array
        Hub acceleration [m/s^2].
    m_u : float
        Unsprung mass [kg].
    """
    return np.asarray(cpl) - m_u * np.asarray(hub_acc)  # eq. (4.14), sign: force into the body


def relative_displacement(hub_acc, body_acc, omega) -> np.ndarray:
    """Suspension compression x_hub - x_body from the two accelerometers [m]."""
    return displacement_from_acceleration(np.asarray(hub_acc) - np.asarray(body_acc), omega)


def dynamic_stiffness(force, displacement) -> np.ndarray:
    """K_dyn = F / x, eq. (4.13) [N/m]."""
    return np.asarray(force) / np.asarray(displacement)  # eq. (4.13)


def tyre_deflection(input_disp, hub_acc, omega) -> np.ndarray:
    """Tyre compression x_input - x_hub, eq. (4.17) [m]."""
    return np.asarray(input_disp) - displacement_from_acceleration(hub_acc, omega)  # eq. (4.17)


def tyre_dynamic_stiffness(cpl, x_tyre) -> np.ndarray:
    """K_tyre = CPL / x_tyre, eq. (4.16) [N/m]."""
    return np.asarray(cpl) / np.asarray(x_tyre)  # eq. (4.16)


def tyre_stiffness_damping(k_tyre, omega) -> tuple[np.ndarray, np.ndarray]:
    """k_t = Re K (eq. 4.18) [N/m] and c_t = Im K / w (eq. 4.19) [N s/m]."""
    k_tyre = np.asarray(k_tyre)
    return k_tyre.real, k_tyre.imag / np.asarray(omega)  # eq. (4.18), (4.19)


def ride_height(body_acc, input_disp, omega) -> np.ndarray:
    """Dynamic ride height RH = x_s - x_input, eq. (4.22) [m]."""
    return displacement_from_acceleration(body_acc, omega) - np.asarray(input_disp)  # eq. (4.22)


def dynamic_weight_distribution(cpl_front, cpl_rear, static_front: float, static_rear: float) -> np.ndarray:
    """Linearised FRF of the dynamic front weight distribution, eq. (4.23) [% per reference unit].

    WDist = 100 (W_F + dF_F) / (W_F + W_R + dF_F + dF_R); to first order in the dynamic loads
    dWDist = 100 (W_R dF_F - W_F dF_R) / (W_F + W_R)^2.

    Parameters
    ----------
    cpl_front, cpl_rear : complex arrays
        Dynamic axle loads [N].
    static_front, static_rear : float
        Static axle loads [N].
    """
    tot = static_front + static_rear
    return 100.0 * (static_rear * np.asarray(cpl_front) - static_front * np.asarray(cpl_rear)) / tot**2


def apparent_mass(force, body_acc) -> np.ndarray:
    """Dynamic apparent mass m_dyn = F_susp / a_body, eq. (5.1) [kg]."""
    return np.asarray(force) / np.asarray(body_acc)  # eq. (5.1)


def body_motion(
    body_acc: np.ndarray, wheelbase: float, track_front: float, track_rear: float, a: float
) -> dict:
    """Heave at the CoG, pitch and roll accelerations from the four body accelerometers.

    Parameters
    ----------
    body_acc : complex array (4, ...)
        Body acceleration above FL, FR, RL, RR [m/s^2].
    wheelbase, track_front, track_rear : float
        [m]
    a : float
        CoG to front axle [m].

    Returns
    -------
    dict
        ``heave`` [m/s^2], ``pitch`` [rad/s^2] (nose down positive: front down), ``roll``
        [rad/s^2] (left up positive).
    """
    fl, fr, rl, rr = body_acc
    front, rear = (fl + fr) / 2, (rl + rr) / 2
    pitch = (rear - front) / wheelbase
    roll = ((fl - fr) / track_front + (rl - rr) / track_rear) / 2
    heave = front + a * pitch
    return {"heave": heave, "pitch": pitch, "roll": roll}


def body_moments(force: np.ndarray, a: float, b: float, track_front: float, track_rear: float) -> dict:
    """Heave force, pitch and roll moments of the four suspension forces about the CoG.

    Signs match :func:`body_motion` (pitch positive front down, roll positive left up).
    """
    fl, fr, rl, rr = force
    return {
        "heave": fl + fr + rl + rr,
        "pitch": -a * (fl + fr) + b * (rl + rr),
        "roll": track_front / 2 * (fl - fr) + track_rear / 2 * (rl - rr),
    }
