"""Validation error metrics of the thesis (section 5.5.3).

Accelerations (eq. 5.11) are normalised by the input (actuator) acceleration FRF, forces
(eq. 5.12) by the static weight.  The rig FRFs are per metre of post displacement, so a
force FRF is first turned into the force amplitude of the run: times the post
displacement amplitude of the CPV sweep at that frequency (eq. 4.12).  W0 is read as the
static load on the measured corner (the CPL FRF is a variation of that load).  The strut
displacement (not scored by the thesis) is normalised by the input displacement, the
displacement analogue of eq. 5.11.
"""

from __future__ import annotations

import numpy as np

#: channel -> metric name ("acc": eq. 5.11, "force": eq. 5.12, "disp": displacement analogue)
CHANNEL_METRIC = {"body_acc": "acc", "hub_acc": "acc", "pad_load": "force", "strut_disp": "disp"}


def acceleration_error(h_exp, h_sim, h_input, axis=-1) -> np.ndarray:
    """Average acceleration error [%], eq. (5.11).

    Parameters
    ----------
    h_exp, h_sim : array_like, complex (..., N)
        Measured and simulated acceleration FRFs [m/s^2 per m].
    h_input : array_like (..., N)
        FRF of the input (actuator) acceleration [m/s^2 per m].
    axis : int
        Frequency axis.

    Returns
    -------
    ndarray
        ``100 mean_j |a_exp - a_sim| / |a_input|``.
    """
    d = np.abs(np.asarray(h_exp) - np.asarray(h_sim)) / np.abs(np.asarray(h_input))  # eq. (5.11)
    return 100.0 * np.mean(d, axis=axis)


def force_error(h_exp, h_sim, x_input, static_load, axis=-1) -> np.ndarray:
    """Average force error [%], eq. (5.12).

    Parameters
    ----------
    h_exp, h_sim : array_like, complex (..., N)
        Measured and simulated force FRFs [N/m].
    x_input : array_like (..., N)
        Post displacement amplitude at each frequency [m] (the run's actual input).
    static_load : array_like (...)
        W0 g [N].
    axis : int

    Returns
    -------
    ndarray
        ``100 mean_j |F_exp - F_sim| / (W0 g)`` with F = H x_input.
    """
    d = np.abs(np.asarray(h_exp) - np.asarray(h_sim)) * np.abs(x_input)
    return 100.0 * np.mean(d, axis=axis) / np.asarray(static_load, float)  # eq. (5.12)


def displacement_error(h_exp, h_sim, h_input_disp, axis=-1) -> np.ndarray:
    """Average displacement error [%]: eq. (5.11) with displacements (|x_exp - x_sim| / |x_input|)."""
    d = np.abs(np.asarray(h_exp) - np.asarray(h_sim)) / np.abs(np.asarray(h_input_disp))
    return 100.0 * np.mean(d, axis=axis)


def pointwise_error(channel: str, h_exp, h_sim, *, h_pad_acc, h_act, x_input, static_load) -> np.ndarray:
    """The summand of the channel's metric at every frequency [%] (its mean is the error).

    Parameters
    ----------
    channel : str
        A key of :data:`CHANNEL_METRIC`.
    h_exp, h_sim : complex (4, N)
    h_pad_acc, h_act : complex (4, N)
        Input acceleration and displacement FRFs of each corner's post.
    x_input : (N,)
        Post displacement amplitude [m].
    static_load : (4,)
        [N].
    """
    diff = np.abs(np.asarray(h_exp) - np.asarray(h_sim))
    kind = CHANNEL_METRIC[channel]
    if kind == "acc":
        return 100.0 * diff / np.abs(h_pad_acc)  # eq. (5.11)
    if kind == "force":
        return 100.0 * diff * np.abs(x_input) / np.asarray(static_load, float)[:, None]  # eq. (5.12)
    return 100.0 * diff / np.abs(h_act)


def channel_error(channel: str, h_exp, h_sim, mask=None, **kw) -> np.ndarray:
    """Per-corner error (4,) [%] of one channel over the frequencies in ``mask`` (all if None)."""
    p = pointwise_error(channel, h_exp, h_sim, **kw)
    if mask is not None:
        p = p[:, mask]
    if p.shape[-1] == 0:
        return np.full(p.shape[0], np.nan)
    return p.mean(axis=-1)
