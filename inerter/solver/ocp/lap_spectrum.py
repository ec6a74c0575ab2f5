"""Frequency content of a lap's tyre loads (fig. 6-33): the road-to-load response and the load PSD.

The lap histories are sampled in distance; the ride modes live in time, so both are first
resampled uniformly in time.  Pure numpy/scipy functions.
"""

from __future__ import annotations

import numpy as np
from scipy.signal import csd, welch


def resample_in_time(t: np.ndarray, *signals: np.ndarray, fs: float = 200.0):
    """Signals sampled at times ``t`` [s] (increasing), linearly resampled at ``fs`` [Hz].

    Returns
    -------
    tu : array
        Uniform times [s].
    resampled : list of arrays
    """
    t = np.asarray(t, float)
    tu = np.arange(t[0], t[-1], 1.0 / fs)
    return tu, [np.interp(tu, t, np.asarray(x, float)) for x in signals]


def load_response(t: np.ndarray, road: np.ndarray, load: np.ndarray, *, fs: float = 200.0,
                  nperseg: int = 2048) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """H1 estimate of the contact-patch-load response to the road under the wheel.

    ``|H1(f)| = |P_zF(f) / P_zz(f)|`` [N/m] (Welch cross- and auto-spectra of the road
    height ``road`` [m] and the tyre load ``load`` [N], means removed), with the
    load's PSD [N^2/Hz] (fig. 6-33 shows this response: body mode ~3 Hz, hub mode ~15 Hz).

    Parameters
    ----------
    t : array
        Times of the samples [s] (increasing; the lap's ``t`` history).
    road, load : arrays
        Road height under the wheel [m] and the tyre load [N] at those times.
    fs : float
        Resampling rate [Hz] (above twice the highest mode of interest).
    nperseg : int
        Welch segment length [samples] (frequency resolution fs / nperseg).

    Returns
    -------
    f : array [Hz]
    h : array [N/m]
        |H1| (nan where the road has no power).
    psd : array [N^2/Hz]
        Load PSD.
    """
    _, (z, fz) = resample_in_time(t, road, load, fs=fs)
    n = min(int(nperseg), len(z))
    f, pzf = csd(z - z.mean(), fz - fz.mean(), fs=fs, nperseg=n)
    _, pzz = welch(z - z.mean(), fs=fs, nperseg=n)
    _, pff = welch(fz - fz.mean(), fs=fs, nperseg=n)
    with np.errstate(divide="ignore", invalid="ignore"):
        h = np.where(pzz > 1e-30 * max(float(pzz.max()), 1e-300), np.abs(pzf) / pzz, np.nan)
    return f, h, pff


def peak_frequency(f: np.ndarray, h: np.ndarray, band: tuple[float, float], *,
                   min_prominence: float = 0.1) -> float:
    """Frequency [Hz] of the most prominent peak of ``h`` within ``band`` [Hz].

    A peak is a local maximum of ``log10 h`` on the whole grid that stands at least
    ``min_prominence`` above the higher of the two minima that separate it from higher ground
    (:func:`scipy.signal.find_peaks`; 0.1 = 26 %).  So a response still rising at the band's edge
    has no mode there (a load response rises from the body bump towards the hub mode), a shoulder
    is not a mode, and the wiggles of an H1 estimate (a few %) are not either.  NaN when the band
    holds no such peak.
    """
    from scipy.signal import find_peaks

    f, h = np.asarray(f, float), np.asarray(h, float)
    good = np.isfinite(h) & (h > 0)
    if not np.any(good):
        return float("nan")
    lg = np.where(good, np.log10(np.where(good, h, 1.0)), -np.inf)
    lg = np.where(good, lg, np.min(lg[good]) - 10.0)      # a gap is a deep valley, not a peak
    peaks, props = find_peaks(lg, prominence=min_prominence)
    inside = (f[peaks] >= band[0]) & (f[peaks] <= band[1])
    if not np.any(inside):
        return float("nan")
    return float(f[peaks[inside][np.argmax(props["prominences"][inside])]])
