"""The data checks of ``inerter-rig/1`` (``docs/rig-format.md``): static arrays, run attributes,
channel shapes and values, clipping (:func:`detect_clipping`), post phasing and amplitude.

:func:`check_session` runs them all; :func:`inerter.rig.format.read_rig` and
:func:`~inerter.rig.format.write_rig` call it (and re-export both public functions).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from inerter.errors import InputError
from inerter.rig.session import (
    _STATIC_ATTRS,
    CHANNELS,
    CORNERS,
    MODES,
    SWEEPS,
    RigRun,
    RigSession,
    channel_name,
)

#: Clipping test: outer band around an extreme, as a fraction of the channel's range.
CLIP_BAND = 0.01
#: ... the inner band is CLIP_BAND / 16; a smooth peak puts ~1/4 of the outer count in it.
CLIP_RATIO = 0.5
#: ... and the inner band must hold at least this many samples.
CLIP_MIN_SAMPLES = 10
#: pad_load flat at its minimum below this fraction of its median is tyre lift-off, not clipping.
LIFT_OFF_FRACTION = 0.05
#: Accepted range of (peak post displacement) / amplitude_mm.
AMPLITUDE_RATIO = (0.5, 2.0)


def detect_clipping(x: np.ndarray) -> str | None:
    """Detect a flat-topped (clipped) channel.

    A smooth peak x(t) ~ x_max - c t^2 spends a time proportional to sqrt(b) within b of its
    extreme, so a band 16 times narrower holds about 1/4 of the samples of the wider one, whatever
    the frequency, sample rate or amplitude envelope of the sweep.  A clipped channel has a point
    mass at the rail: the narrow band holds nearly all of them.  The outer band is 1 % of the
    range (at least 32 quantisation steps, so coarse ADC steps do not look flat).

    Parameters
    ----------
    x : ndarray (n,)
        One channel.

    Returns
    -------
    str or None
        ``"max"``, ``"min"`` (the clipped extreme), ``"constant"``, or None when clean.
    """
    x = np.asarray(x, dtype=float)
    hi, lo = float(np.max(x)), float(np.min(x))
    span = hi - lo
    if span <= 1e-12 * max(abs(hi), abs(lo), 1e-300):
        return "constant"
    # quantisation step: the smallest step between distinct values near the extremes (uniform
    # converters step alike everywhere; sorting only those samples keeps this O(n))
    near = x[(hi - x <= 0.05 * span) | (x - lo <= 0.05 * span)]
    levels = np.unique(near)
    if levels.size < 6:
        levels = np.unique(x)
    q = float(np.min(np.diff(levels)))
    outer = max(CLIP_BAND * span, 32.0 * q)
    inner = outer / 16.0
    for name, dist in (("max", hi - x), ("min", x - lo)):
        n_in = np.count_nonzero(dist <= inner)
        if n_in >= CLIP_MIN_SAMPLES and n_in >= CLIP_RATIO * np.count_nonzero(dist <= outer):
            return name
    return None


def check_session(session: RigSession, path: str | Path) -> None:
    """Check a session against the inerter-rig/1 rules that need the data.

    Static arrays of four finite positive values, at least one run, known setup keys, modes and
    sweep, f_end > f_start, sample rate >= 2.5 f_end, 24 channels of equal length covering the
    sweep duration, finite samples, no clipped channel (:func:`detect_clipping`; a pad load flat at
    ~zero is tyre lift-off and allowed), post phasing matching the mode and a peak post
    displacement of 0.5-2 x the declared amplitude.

    Raises
    ------
    InputError
        Naming ``path`` and the HDF5 path of the offending object.
    """
    def err(where, message, expected=None):
        return InputError(message, file=path, field=where, expected=expected)

    fs = float(session.sample_rate_hz)
    if not np.isfinite(fs) or fs <= 0:
        raise err("/@sample_rate_hz", f"got {fs!r}", "a finite number > 0")
    s = session.static
    for name in ("corner_weight_kg", "installation_ratio", "unsprung_mass_kg"):
        v = getattr(s, name)
        if v is None and name == "unsprung_mass_kg":
            continue
        v = np.asarray(v, dtype=float)
        if v.shape != (4,) or not np.all(np.isfinite(v)) or np.any(v <= 0):
            raise err(f"/static/{name}", f"got {v.tolist()}", "4 finite values > 0 (FL, FR, RL, RR)")
    for name in _STATIC_ATTRS:
        v = getattr(s, name)
        if not np.isfinite(v) or v <= 0:
            raise err(f"/static/@{name}", f"got {v!r}", "a finite number > 0")
    if not session.runs:
        raise err("/runs", "no runs", "at least one run group")
    for rid, run in session.runs.items():
        g = f"/runs/{rid}"
        if run.setup not in session.setups:
            raise err(f"{g}/@setup", f"unknown setup {run.setup!r}",
                      "a key of /setups: " + (", ".join(session.setups) or "none defined"))
        if run.mode not in MODES:
            raise err(f"{g}/@mode", f"got {run.mode!r}", "one of " + ", ".join(MODES))
        if run.sweep not in SWEEPS:
            raise err(f"{g}/@sweep", f"got {run.sweep!r}", "one of " + ", ".join(SWEEPS))
        for name in ("amplitude_m", "f_start_hz", "f_end_hz", "duration_s"):
            v = getattr(run, name)
            if not np.isfinite(v) or v <= 0:
                raise err(f"{g}/@{name.replace('amplitude_m', 'amplitude_mm')}", f"got {v!r}",
                          "a finite number > 0")
        if run.f_end_hz <= run.f_start_hz:
            raise err(f"{g}/@f_end_hz", f"{run.f_end_hz:g} Hz is not above f_start_hz "
                      f"{run.f_start_hz:g} Hz", "f_end_hz > f_start_hz")
        if fs < 2.5 * run.f_end_hz:
            raise err("/@sample_rate_hz", f"{fs:g} Hz is below 2.5 x f_end_hz of run {rid} "
                      f"({run.f_end_hz:g} Hz)", f">= {2.5 * run.f_end_hz:g} Hz")
        _check_signals(run, g, fs, err)


def _check_signals(run: RigRun, g: str, fs: float, err) -> None:
    missing = [q for q in CHANNELS if q not in run.signals]
    if missing:
        raise err(f"{g}/{channel_name(missing[0], CORNERS[0])}", "missing channel")
    n = None
    for q in CHANNELS:
        arr = np.asarray(run.signals[q])
        if arr.ndim != 2 or arr.shape[0] != 4:
            raise err(f"{g}/{channel_name(q, CORNERS[0])}", f"signals[{q!r}] has shape {arr.shape}",
                      "shape (4, n)")
        if n is None:
            n = arr.shape[1]
        elif arr.shape[1] != n:
            raise err(f"{g}/{channel_name(q, CORNERS[0])}", f"has {arr.shape[1]} samples, others {n}",
                      "all channels of a run of equal length")
        for i, c in enumerate(CORNERS):
            where = f"{g}/{channel_name(q, c)}"
            bad = ~np.isfinite(arr[i])
            if bad.any():
                k = int(np.argmax(bad))
                raise err(where, f"non-finite sample {float(arr[i, k])} at index {k} (t = {k / fs:g} s)",
                          "finite values")
            clip = detect_clipping(arr[i])
            if clip == "min" and q == "pad_load" and np.min(arr[i]) <= LIFT_OFF_FRACTION * np.median(arr[i]):
                clip = None  # tyre lift-off: the contact force cannot pull
            if clip == "constant":
                raise err(where, "channel is constant (dead or disconnected sensor)", "a varying signal")
            if clip is not None:
                level = np.max(arr[i]) if clip == "max" else np.min(arr[i])
                raise err(where, f"channel is clipped (flat at its {clip}imum {level:g})",
                          "an unsaturated signal")
    if n < 0.99 * run.duration_s * fs - 1:
        raise err(g, f"{n} samples ({n / fs:g} s) do not cover duration_s = {run.duration_s:g} s",
                  f">= {int(np.ceil(0.99 * run.duration_s * fs - 1))} samples")
    _check_posts(run, g, err)


def _check_posts(run: RigRun, g: str, err) -> None:
    """Actuator displacements: the mode's post phasing (correlation with FL) and amplitude."""
    x = np.asarray(run.signals["actuator_disp"], dtype=float)
    x = x - x.mean(axis=1, keepdims=True)
    norm = np.sqrt(np.sum(x * x, axis=1))
    pattern = MODES[run.mode]
    signs = "".join("+" if p > 0 else "-" for p in pattern)
    for i, c in enumerate(CORNERS[1:], start=1):
        rho = float(np.dot(x[0], x[i]) / (norm[0] * norm[i]))
        if pattern[i] * pattern[0] * rho < 0.5:
            raise err(f"{g}/{channel_name('actuator_disp', c)}",
                      f"correlation with actuator_disp_FL is {rho:+.2f} in a {run.mode} run",
                      f"post phasing {signs} (FL FR RL RR)")
    # the CPV displacement is largest at f_start: the posts' peak must be of the declared amplitude
    # (a fade-in or tracking error lowers it a little; a unit slip is a factor 25.4 or 1000)
    # first peak of a k^-t sin(phi) at t ~ 1 / (4 f0), eq. (4.12): a k^(-1 / (4 f0))
    peak = float(np.max(np.abs(x)))
    k = (run.f_end_hz / run.f_start_hz) ** (1.0 / run.duration_s)
    expected = run.amplitude_m * k ** (-0.25 / run.f_start_hz)
    if not AMPLITUDE_RATIO[0] <= peak / expected <= AMPLITUDE_RATIO[1]:
        raise err(f"{g}/@amplitude_mm", f"{run.amplitude_m * 1e3:g} mm, but the posts move at most "
                  f"{peak * 1e3:.4g} mm", f"a peak post displacement within {AMPLITUDE_RATIO[0]:g}-"
                  f"{AMPLITUDE_RATIO[1]:g} x the sweep's first peak {expected * 1e3:.4g} mm")
