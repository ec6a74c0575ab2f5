"""Smoothing and spline kernels for planar curves parametrised by distance.

A measured or digitised centreline (GPS points, a racetrack-database CSV) is
noisy at the scale of a metre; its curvature, a second derivative, amplifies
that noise into spikes.  The curve is therefore low-pass filtered before the
curvature is taken:

* the points are interpolated by a cubic spline in their chord length and
  resampled uniformly;
* ``x`` and ``y`` are filtered with the transfer function of a cubic smoothing
  spline (Reinsch), ``H(lambda) = 1 / (1 + (L / lambda)**4)`` for a wavelength
  ``lambda`` [m].  The **smoothing length** ``L`` [m] is the wavelength whose
  amplitude is halved; shorter features fall off as ``(lambda / L)**4`` and
  longer ones are kept (a 100 m corner feature loses 0.2 % at L = 20 m);
* the filtered points are interpolated by a cubic spline again (periodic for a
  closed circuit) and heading and curvature are taken from its analytic first
  and second derivatives, ``kappa = (x' y'' - y' x'') / (x'^2 + y'^2)^(3/2)``.

Closed curves are filtered with the FFT (exactly periodic); open ones are
extended by an odd reflection about their ends (3 L long), the straight line
joining the extension's ends is taken out before and added back after the FFT
filter, and the result is cropped: the end points and tangents stay put and
no wrap-around jump rings into the data.
"""

from __future__ import annotations

import numpy as np
from scipy.interpolate import CubicSpline


def smoothing_gain(wavelength, length):
    """Gain of the smoothing filter.

    Parameters
    ----------
    wavelength : array_like
        Wavelength [m] (``inf`` for the mean).
    length : float
        Smoothing length L [m]; 0 disables smoothing.

    Returns
    -------
    ndarray
        ``1 / (1 + (L / wavelength)**4)`` [-].
    """
    lam = np.asarray(wavelength, dtype=float)
    if length <= 0:
        return np.ones_like(lam)
    with np.errstate(divide="ignore"):
        ratio = np.where(np.isinf(lam), 0.0, length / lam)
    return 1.0 / (1.0 + ratio**4)


def smooth_uniform(values, spacing, length, closed):
    """Low-pass filter uniformly spaced samples (see module docstring).

    Parameters
    ----------
    values : ndarray, shape (n,) or (n, k)
        Samples along the curve (columns filtered independently).
    spacing : float
        Sample spacing [m].
    length : float
        Smoothing length L [m]; 0 returns the input.
    closed : bool
        Periodic samples (the last sample is not a repeat of the first).

    Returns
    -------
    ndarray
        Filtered samples, same shape.
    """
    v = np.asarray(values, dtype=float)
    if length <= 0:
        return v.copy()
    if closed:
        ext, pad = v, 0
    else:
        # odd reflection about both ends: no step at the ends, so no ringing
        pad = min(len(v) - 1, int(np.ceil(3.0 * length / spacing)))
        head = 2.0 * v[0] - v[pad:0:-1]
        tail = 2.0 * v[-1] - v[-2:-pad - 2:-1]
        ext = np.concatenate([head, v, tail])
    n = ext.shape[0]
    # remove the straight line joining the extension's ends (the filter keeps straight lines), so the
    # FFT's implied periodic continuation has no jump; its kink lies 3 L away from the data
    ramp = np.linspace(0.0, 1.0, n).reshape((-1,) + (1,) * (ext.ndim - 1))
    trend = ext[:1] + (ext[-1:] - ext[:1]) * ramp if not closed else 0.0
    ext = ext - trend
    freq = np.fft.rfftfreq(n, d=spacing)             # [cycles/m]
    with np.errstate(divide="ignore"):
        wavelength = np.where(freq > 0, 1.0 / np.where(freq > 0, freq, 1.0), np.inf)
    gain = smoothing_gain(wavelength, length)
    spec = np.fft.rfft(ext, axis=0)
    shape = (-1,) + (1,) * (ext.ndim - 1)
    out = np.fft.irfft(spec * gain.reshape(shape), n=n, axis=0) + trend
    return out[pad:pad + len(v)] if not closed else out


def chord_parameter(x, y, closed):
    """Cumulative chord length of a polyline.

    Parameters
    ----------
    x, y : ndarray, shape (n,)
        Points [m].
    closed : bool
        Include the closing chord from the last point to the first.

    Returns
    -------
    t : ndarray, shape (n + 1,) if closed else (n,)
        Cumulative chord length [m], starting at 0.
    """
    if closed:
        x = np.append(x, x[0])
        y = np.append(y, y[0])
    return np.concatenate([[0.0], np.cumsum(np.hypot(np.diff(x), np.diff(y)))])


def curve_spline(t, values, closed):
    """A cubic spline through samples, periodic for closed curves.

    Parameters
    ----------
    t : ndarray, shape (n + 1,) if closed else (n,)
        Parameter values (from :func:`chord_parameter`).
    values : ndarray, shape (n, k)
        Samples (for closed curves without the repeated first sample).
    closed : bool
        Periodic spline.

    Returns
    -------
    CubicSpline
    """
    v = np.asarray(values, dtype=float)
    if closed:
        return CubicSpline(t, np.concatenate([v, v[:1]], axis=0), bc_type="periodic", axis=0)
    return CubicSpline(t, v, bc_type="not-a-knot", axis=0)


def arc_length(spline, t):
    """Arc length along a planar spline curve at parameter values ``t``.

    Five-point Gauss-Legendre quadrature on each interval of ``t``: exact for
    the polynomial pieces to far below a millimetre per kilometre.

    Parameters
    ----------
    spline : CubicSpline
        Curve ``t -> (x, y)``.
    t : ndarray, shape (m,)
        Increasing parameter values; intervals should not span many knots.

    Returns
    -------
    ndarray, shape (m,)
        Arc length from ``t[0]`` [m].
    """
    nodes, weights = np.polynomial.legendre.leggauss(5)
    a, b = t[:-1], t[1:]
    half = 0.5 * (b - a)
    tq = (0.5 * (a + b))[:, None] + half[:, None] * nodes[None, :]
    d = spline(tq.ravel(), 1).reshape(tq.shape + (2,))
    speed = np.hypot(d[..., 0], d[..., 1])
    seg = half * (speed @ weights)
    return np.concatenate([[0.0], np.cumsum(seg)])


def heading_curvature(d1, d2):
    """Heading and curvature from first and second derivatives of a curve.

    Parameters
    ----------
    d1, d2 : ndarray, shape (..., 2)
        ``(x', y')`` and ``(x'', y'')`` with respect to any parameter.

    Returns
    -------
    psi : ndarray
        Heading ``atan2(y', x')`` [rad], unwrapped along the last sample axis.
    kappa : ndarray
        Signed curvature, positive turning left [1/m].
    """
    psi = np.unwrap(np.arctan2(d1[..., 1], d1[..., 0]))
    speed = np.hypot(d1[..., 0], d1[..., 1])
    kappa = (d1[..., 0] * d2[..., 1] - d1[..., 1] * d2[..., 0]) / speed**3
    return psi, kappa
