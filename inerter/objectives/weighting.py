"""Modal weighting functions of the road input, eq. (7.5)-(7.8).

The thesis builds WF from an integrated-white-noise (IWN) road seen by the
front axle and the same road delayed by the wheelbase at the rear axle:
pure heave ``z_h = (a z_rR + b z_rF) / wb`` (7.5) and pitch
``phi = (z_rF - z_rR) / wb`` (7.6) are Fourier transformed and
``WF_heave = |Z_h| / (|Z_h| + |Phi|)`` (7.7), ``WF_pitch = |Phi| / (...)`` (7.8).

With ``Z_rR = Z_rF exp(-j w tau)``, ``tau = wb / V``, the road amplitude
cancels out of both ratios, so :func:`modal_weights` evaluates them in closed
form (the expectation of the FFT estimate, without its noise); the FFT route
is :func:`iwn_modal_weights` and the tests check they agree.

Pitch is made non-dimensional as the axle displacement it causes per unit
rotation about the mid-wheelbase, ``P = phi * wb / 2``, so a unit pure-pitch
input lifts the axles by ``+-1`` when a = b (the thesis calls both
"non-dimensional amplitude ratios" without giving the scale).
"""

from __future__ import annotations

import numpy as np


def modal_weights(omega, speed: float, a: float, b: float) -> tuple[np.ndarray, np.ndarray]:
    """Heave and pitch weights of a wheelbase-delayed road, eq. (7.5)-(7.8).

    Parameters
    ----------
    omega : array
        Angular frequency [rad/s].
    speed : float
        Forward speed V [m/s].
    a, b : float
        CoG to front / rear axle [m].

    Returns
    -------
    wf_heave, wf_pitch : arrays like omega
        Weights in [0, 1] summing to one.
    """
    w = np.asarray(omega, float)
    wb = a + b
    tau = wb / speed
    e = np.exp(-1j * w * tau)
    heave = np.abs(a * e + b) / wb  # |Z_h / Z_rF|, eq. (7.5)
    pitch = np.abs(1.0 - e) / wb * (wb / 2.0)  # |P / Z_rF| = |phi| wb / 2, eq. (7.6)
    tot = heave + pitch
    return heave / tot, pitch / tot  # eq. (7.7), (7.8)


def iwn_modal_weights(
    speed: float,
    a: float,
    b: float,
    *,
    length: float = 4000.0,
    dx: float = 0.01,
    seed: int = 0,
    bins: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The thesis' route: FFT of a simulated integrated-white-noise road (fig. 7-4, 7-5).

    Parameters
    ----------
    speed : float
        V [m/s].
    a, b : float
        CoG to axles [m].
    length, dx : float
        Road length and sample spacing [m].
    seed : int
        Noise seed.
    bins : array, optional
        Frequency bin edges [Hz] over which the spectra are averaged (band-averaging tames
        the FFT noise); default 60 bins from 0.5 to 30 Hz.

    Returns
    -------
    f : array
        Band centre frequencies [Hz].
    wf_heave, wf_pitch : arrays
    """
    rng = np.random.default_rng(seed)
    wb = a + b
    n = int(length / dx)
    lag = int(round(wb / dx))
    road = np.cumsum(rng.standard_normal(n + lag)) * np.sqrt(dx)  # integrated white noise
    z_f, z_r = road[lag:], road[:-lag]  # rear sees the front delayed by wb
    heave = (a * z_r + b * z_f) / wb  # eq. (7.5)
    pitch = (z_f - z_r) / wb * (wb / 2.0)  # eq. (7.6), scaled to length
    dt = dx / speed
    f = np.fft.rfftfreq(n, dt)
    win = np.hanning(n)  # the random walk's end jump would leak ~1/f^2
    H = np.abs(np.fft.rfft((heave - heave.mean()) * win))
    P = np.abs(np.fft.rfft((pitch - pitch.mean()) * win))
    edges = np.linspace(0.5, 30.0, 61) if bins is None else np.asarray(bins, float)
    idx = np.digitize(f, edges) - 1
    fc, wh, wp = [], [], []
    for k in range(len(edges) - 1):
        sel = idx == k
        if sel.any():
            h, p = H[sel].mean(), P[sel].mean()
            fc.append(0.5 * (edges[k] + edges[k + 1]))
            wh.append(h / (h + p))
            wp.append(p / (h + p))
    return np.array(fc), np.array(wh), np.array(wp)
