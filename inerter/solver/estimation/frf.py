"""Swept-sine input (eq. 4.12) and whole-record FRF estimation with coherence.

The rig drives an exponential sweep f = f0 k^t (eq. 4.12) with constant peak velocity (CPV).
Its frequency changes by a factor k every second, so Welch's H1 with segments short enough to
average (a few seconds) sees a different frequency band in every segment and is biased at low
frequency (6-10 % at 1 Hz for 0.5-40 Hz in 60 s).  Here the spectra are taken over the whole
record and the FRF is estimated per frequency band:

1. remove the mean of input x and output y (static loads and offsets), rfft over the whole
   record (no window; a short cosine taper only where the record does not start or end at rest);
2. for each point f_c of a log-spaced grid inside the swept band, take the DFT bins within the
   grid cell (and at least ``min_bins`` nearest bins) and fit, by least squares, a local
   polynomial model of the FRF in frequency, Y_m = (h_0 + h_1 (f_m - f_c) + h_2 (f_m - f_c)^2) X_m;
   H(f_c) = h_0.  With one coefficient this is H1 = sum(Y X*) / sum(|X|^2) over the band; the
   quadratic model removes the bias of averaging a curved FRF across the band, so the estimate is
   exact for noise-free data;
3. coherence gamma^2(f_c) = 1 - (K / (K - p)) * sum|Y - H X|^2 / sum|Y|^2 over the K bins of the
   band (p model coefficients): the fraction of output power the linear model explains, with the
   residual scaled to an unbiased noise-power estimate.  With p = 1 it is the classical band
   coherence |sum Y X*|^2 / (sum|X|^2 sum|Y|^2).  It is 1 for noise-free linear data and falls
   where noise or nonlinearity dominates.

Phase is the argument of the complex estimate, so it stays right at small amplitude ratios (thesis
section 5.5.1 found wrong phases from peak timing below ~10 %).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Sweep:
    """A CPV exponential sweep (eq. 4.12) sampled at ``fs``.

    Attributes
    ----------
    t : ndarray (n,)
        Time [s].
    displacement, velocity, acceleration : ndarray (n,)
        Post motion [m], [m/s], [m/s^2] (analytic derivatives).
    frequency : ndarray (n,)
        Instantaneous frequency f0 k^t [Hz].
    rate : float
        Sweep rate k [1/s], k = (f1 / f0)^(1 / duration).
    """

    t: np.ndarray
    displacement: np.ndarray
    velocity: np.ndarray
    acceleration: np.ndarray
    frequency: np.ndarray
    rate: float


def cpv_sweep(f0: float, f1: float, duration: float, amplitude: float, fs: float) -> Sweep:
    """Constant-peak-velocity exponential sweep, eq. (4.12).

    x(t) = a k^-t sin(phi(t)),  phi(t) = 2 pi f0 (k^t - 1) / ln k,  f(t) = f0 k^t,
    so the displacement amplitude a f0 / f(t) falls as the frequency rises and the peak velocity
    2 pi f0 a stays constant.

    Parameters
    ----------
    f0, f1 : float
        Start and end frequency [Hz], 0 < f0 < f1.
    duration : float
        Sweep duration [s]; samples t = 0, 1/fs, ... < duration.
    amplitude : float
        Displacement amplitude at f0 [m] (Table 4-7 gives it in mm).
    fs : float
        Sample rate [Hz].

    Returns
    -------
    Sweep
    """
    if not (0 < f0 < f1) or duration <= 0 or fs <= 0:
        raise ValueError("cpv_sweep needs 0 < f0 < f1, duration > 0 and fs > 0")
    t = np.arange(int(round(duration * fs))) / fs
    lk = np.log(f1 / f0) / duration
    k = float(np.exp(lk))
    decay = np.exp(-lk * t)                                  # k^-t
    freq = f0 / decay                                        # eq. (4.12): f = f0 k^t
    phi = 2 * np.pi * f0 * np.expm1(lk * t) / lk
    s, c = np.sin(phi), np.cos(phi)
    w0 = 2 * np.pi * f0
    x = amplitude * decay * s
    v = amplitude * (w0 * c - lk * decay * s)
    a = amplitude * (lk ** 2 * decay * s - w0 * lk * c - w0 * 2 * np.pi * freq * s)
    return Sweep(t=t, displacement=x, velocity=v, acceleration=a, frequency=freq, rate=k)
