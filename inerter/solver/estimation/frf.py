"""Swept-sine input (eq. 4.12) and whole-record FRF estimation with coherence.

The rig drives an exponential sweep f = f0 k^t (eq. 4.12) with constant peak velocity (CPV).
Its frequency changes by a factor k every second, so Welch's H1 with segments short enough to
average (a few seconds) sees a different frequency band in every segment and is biased at low
frequency (6-10 % at 1 Hz for 0.5-40 Hz in 60 s).  Here the spectra are taken over the whole
record and the FRF is estimated per frequency band:

1. remove the mean of input x and output y (static loads and offsets) and take the rfft of the
   whole record, unwindowed: when the rig starts and ends at rest the DFT relation Y = H X is
   exact bin by bin (an optional cosine ramp at the record's end, ``taper_s``, for records cut
   while the rig still moves);
2. on a log-spaced grid inside the swept band, fit for each point f_c a local polynomial model
   of the FRF across neighbouring DFT bins by least squares,
   Y_m = (h_0 + h_1 u_m + ... + h_d u_m^d) X_m,  u_m ~ (f_m - f_c),   H(f_c) = h_0.
   With d = 0 this is H1 = sum(Y X*) / sum(|X|^2) over the band; the default d = 4 removes the
   bias of averaging a curved FRF across the band, so noise-free data give the exact FRF
   (tests: < 0.05 % for a zeta = 0.05 mode at 1.5 Hz in a 60 s record).  H uses the bins of
   the grid cell, or the d + 1 nearest bins where the cell holds fewer (low frequencies: the
   resolution is the record's 1/T);
3. coherence gamma^2(f_c) = 1 - K sigma^2 / sum|Y|^2 from a fit over at least ``min_bins`` bins
   (K bins, p = d + 1 coefficients), sigma^2 = sum|Y - model|^2 / (K - p) the unbiased noise
   power per bin: the fraction of output power the linear model explains.  With p = 1 it is
   the classical band coherence |sum Y X*|^2 / (sum|X|^2 sum|Y|^2).  It is 1 for noise-free
   linear data and falls where noise or nonlinearity dominates.  The same sigma^2 gives the
   standard error of H (``FRF.std``), for weighting fits.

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


@dataclass(frozen=True)
class FRF:
    """A frequency response estimate on a grid.

    Attributes
    ----------
    freq : ndarray (m,)
        Grid frequencies [Hz].
    H : ndarray (..., m) complex
        Output / input [output unit per input unit].
    coherence : ndarray (..., m)
        gamma^2 in [0, 1] (module docstring).
    std : ndarray (..., m)
        Standard error of ``H`` (same unit; from the band's residual noise power and the local
        model), for weighting fits: |H - H_true| is within ~2 std at 95 % of the points.
    bins : ndarray (m,) int
        DFT bins behind ``H`` at each grid point (the grid cell's bins, or the ``degree + 1``
        nearest where the cell holds fewer; the coherence and ``std`` use at least ``min_bins``).
    """

    freq: np.ndarray
    H: np.ndarray
    coherence: np.ndarray
    std: np.ndarray
    bins: np.ndarray

    @property
    def magnitude(self) -> np.ndarray:
        """|H| [output unit per input unit]."""
        return np.abs(self.H)

    @property
    def phase_deg(self) -> np.ndarray:
        """arg H [deg], in (-180, 180]."""
        return np.degrees(np.angle(self.H))


def frequency_grid(f_lo: float, f_hi: float, points_per_decade: float = 40.0) -> np.ndarray:
    """Log-spaced frequencies from ``f_lo`` to ``f_hi`` inclusive [Hz]."""
    if not (0 < f_lo < f_hi):
        raise ValueError("frequency_grid needs 0 < f_lo < f_hi")
    n = max(2, int(np.ceil(np.log10(f_hi / f_lo) * points_per_decade)) + 1)
    return np.geomspace(f_lo, f_hi, n)


def _taper(n: int, fs: float, ramp_s: float) -> np.ndarray:
    """A cosine ramp down over the last ``ramp_s`` seconds of an n-sample record (1 before)."""
    m = min(int(round(ramp_s * fs)), n // 2)
    w = np.ones(n)
    if m > 0:
        w[n - m:] = 0.5 * (1 + np.cos(np.pi * (np.arange(m) + 0.5) / m))
    return w


def frf_whole_record(x: np.ndarray, y: np.ndarray, fs: float, band: tuple[float, float], *,
                     points_per_decade: float = 40.0, min_bins: int = 9, degree: int = 4,
                     taper_s: float = 0.0) -> FRF:
    """Whole-record FRF H = Y/X and coherence on a log grid inside ``band`` (module docstring).

    Parameters
    ----------
    x : ndarray (..., n)
        Input record (e.g. post displacement [m]).
    y : ndarray (..., n)
        Output record(s), broadcast against ``x``.
    fs : float
        Sample rate [Hz].
    band : (float, float)
        Frequency range of the grid [Hz]; keep it inside the swept band.
    points_per_decade : float
        Grid density.
    min_bins : int
        At least this many DFT bins (nearest to the grid point) per estimate; more where the
        grid cell is wider.  Must exceed ``degree + 1`` so the coherence has residual freedom.
    degree : int
        Degree of the local polynomial model of H across a band (0 = classical band H1).
    taper_s : float
        Cosine ramp down over the record's last ``taper_s`` seconds (default 0: none).  For
        records cut while the rig still moves; keep it shorter than the time the sweep spends
        above the band (it tapers offsets left after mean removal too).

    Returns
    -------
    FRF
    """
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    n = x.shape[-1]
    if y.shape[-1] != n:
        raise ValueError("x and y need the same number of samples")
    p = degree + 1
    if min_bins < p + 1:
        raise ValueError("min_bins must exceed degree + 1")
    w = _taper(n, fs, taper_s)
    X = np.fft.rfft((x - x.mean(axis=-1, keepdims=True)) * w, axis=-1)
    Y = np.fft.rfft((y - y.mean(axis=-1, keepdims=True)) * w, axis=-1)
    X, Y = np.broadcast_arrays(X, Y)
    f = np.fft.rfftfreq(n, 1.0 / fs)
    df = fs / n
    f_min, f_max = df * (min_bins // 2 + 1), fs / 2 - df * (min_bins // 2 + 1)
    if not (f_min <= band[0] < band[1] <= f_max):
        raise ValueError(f"band {band[0]:g}-{band[1]:g} Hz is outside what a {n / fs:g} s record at "
                         f"{fs:g} Hz resolves ({f_min:g}-{f_max:g} Hz)")
    grid = frequency_grid(band[0], band[1], points_per_decade)
    edges = np.sqrt(grid[1:] * grid[:-1])
    lo_edges = np.concatenate([[grid[0] ** 2 / edges[0]], edges])
    hi_edges = np.concatenate([edges, [grid[-1] ** 2 / edges[-1]]])
    batch = X.shape[:-1]
    H = np.empty(batch + grid.shape, complex)
    coh = np.empty(batch + grid.shape)
    std = np.empty(batch + grid.shape)
    bins = np.empty(grid.shape, int)
    for k, fc in enumerate(grid):
        lo = max(int(np.ceil(lo_edges[k] / df)), 1)
        hi = min(int(np.floor(hi_edges[k] / df)) + 1, f.size)
        wide = _widen(lo, hi, fc / df, min_bins, f.size)
        h, coh[..., k], sigma2, g00 = _band_fit(X, Y, f, fc, *wide, p)
        narrow = _widen(lo, hi, fc / df, p, f.size)
        if narrow != wide:                     # few bins per cell: H from the nearest p bins
            H[..., k], _, _, g00 = _band_fit(X, Y, f, fc, *narrow, p)
        else:
            H[..., k] = h
        std[..., k] = np.sqrt(sigma2 * g00)
        bins[k] = narrow[1] - narrow[0]
    return FRF(freq=grid, H=H, coherence=coh, std=std, bins=bins)


def _widen(lo: int, hi: int, centre: float, k_min: int, n_bins: int) -> tuple[int, int]:
    """Bins [lo, hi) widened to at least ``k_min`` bins around ``centre`` (in bins), inside (0, n)."""
    if hi - lo < k_min:
        lo = int(np.floor(centre - (k_min - 1) / 2))
        lo = min(max(lo, 1), n_bins - k_min)
        hi = lo + k_min
    return lo, hi


def _band_fit(X: np.ndarray, Y: np.ndarray, f: np.ndarray, fc: float, lo: int, hi: int,
              p: int) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Local polynomial FRF model over bins [lo, hi).

    Returns H(fc), the coherence, the residual noise power per bin (NaN without residual
    freedom) and the variance factor of H(fc) (its variance is noise power x factor)."""
    K = hi - lo
    u = (f[lo:hi] - fc) / (f[1] * K)                       # normalised offset, |u| <~ 1
    Xk, Yk = X[..., lo:hi], Y[..., lo:hi]
    A = Xk[..., :, None] * (u[:, None] ** np.arange(p))     # (..., K, p) model columns
    coef, g00 = _lstsq(A, Yk)
    res = Yk - np.einsum("...kp,...p->...k", A, coef)
    power = np.sum(np.abs(Yk) ** 2, axis=-1)
    if K <= p:                                             # interpolation: no residual freedom
        return coef[..., 0], np.full(power.shape, np.nan), np.full(power.shape, np.nan), g00
    sigma2 = np.sum(np.abs(res) ** 2, axis=-1) / (K - p)    # noise power per bin
    with np.errstate(invalid="ignore", divide="ignore"):
        coh = np.clip(1.0 - np.where(power > 0, K * sigma2 / power, 1.0), 0.0, 1.0)
    return coef[..., 0], coh, sigma2, g00


def _lstsq(A: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Batched complex least squares min |A c - y| via the normal equations (p is small).

    Returns the coefficients and the (0, 0) element of (A^H A)^-1 (variance factor of c_0)."""
    Ah = np.conj(np.swapaxes(A, -1, -2))
    G = Ah @ A
    r = np.einsum("...pk,...k->...p", Ah, y)
    try:
        Ginv = np.linalg.inv(G)
    except np.linalg.LinAlgError:
        raise ValueError("the input has no power in a band of the grid (is the post moving?)") from None
    return np.einsum("...pq,...q->...p", Ginv, r), Ginv[..., 0, 0].real


#: Output channels :func:`run_frfs` estimates by default, each against its own post.
RUN_OUTPUTS = ("pad_acc", "pad_load", "body_acc", "hub_acc", "strut_disp")


def swept_band(f_start: float, f_end: float, margin: float = 0.1) -> tuple[float, float]:
    """The band interior [f_start (1 + margin), f_end / (1 + margin)] [Hz]."""
    return f_start * (1 + margin), f_end / (1 + margin)


def run_frfs(run, fs: float, *, outputs: tuple[str, ...] = RUN_OUTPUTS, reference: str = "actuator_disp",
             band: tuple[float, float] | None = None, margin: float = 0.1, extra: dict | None = None,
             **options) -> dict[str, FRF]:
    """FRFs of one rig run: every output channel against the post input, per corner.

    Parameters
    ----------
    run : inerter.rig.RigRun
        The run (signals (4, n) per quantity, rows FL FR RL RR).
    fs : float
        Sample rate [Hz] (``RigSession.sample_rate_hz``).
    outputs : tuple of str
        Channel quantities to estimate.
    reference : str
        Input quantity (default the post displacement [m]; ``"pad_acc"`` gives accelerances).
    band : (float, float), optional
        Grid range [Hz]; default :func:`swept_band` of the run with ``margin``.
    extra : dict, optional
        Name -> array (4, n): further output records derived from the run in time (e.g. the
        suspension force of eq. 4.14), estimated in the same pass and returned under their names.
    **options
        Passed to :func:`frf_whole_record` (points_per_decade, min_bins, degree, taper_s).

    Returns
    -------
    dict
        Quantity -> :class:`FRF` with ``H`` and ``coherence`` of shape (4, m), corner c's output
        over corner c's input, in SI units per input unit.
    """
    from inerter.errors import InputError

    band = band or swept_band(run.f_start_hz, run.f_end_hz, margin)
    x = np.asarray(run.signals[reference], dtype=float)
    extra = dict(extra or {})
    names = tuple(outputs) + tuple(extra)
    y = np.stack([np.asarray(run.signals[q], dtype=float) for q in outputs]
                 + [np.asarray(v, dtype=float) for v in extra.values()])          # (q, 4, n)
    try:
        frf = frf_whole_record(x, y, fs, band, **options)                          # one FFT of x
    except ValueError as exc:
        raise InputError(str(exc), field="run", expected="a record resolving the swept band") from None
    return {q: FRF(freq=frf.freq, H=frf.H[i], coherence=frf.coherence[i], std=frf.std[i], bins=frf.bins)
            for i, q in enumerate(names)}
