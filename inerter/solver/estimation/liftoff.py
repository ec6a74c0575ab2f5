"""Tyre lift-off detection: a run whose pad load falls below a fraction of the static
load (the contact force cannot pull; the linear model does not hold through it).
"""

from __future__ import annotations

import numpy as np

#: default fraction of the static corner load below which a run counts as lifting off
LIFTOFF_FRACTION = 0.10


def detect_liftoff(
    pad_load: np.ndarray,
    static_load: np.ndarray,
    time: np.ndarray,
    f_start: float,
    f_end: float,
    duration: float,
    fraction: float = LIFTOFF_FRACTION,
) -> dict:
    """Check one run for pad loads below ``fraction`` of static.

    Parameters
    ----------
    pad_load : array (4, n)
        Total pad loads FL, FR, RL, RR [N] (compression positive).
    static_load : array (4,)
        Static corner loads [N].
    time : array (n,)
        [s]
    f_start, f_end, duration : float
        Sweep of the run (eq. 4.12: f = f0 k^t), to say at which frequency it happened.
    fraction : float
        Threshold as a fraction of static.

    Returns
    -------
    dict
        ``lifted`` (bool), ``min_ratio`` per corner, ``corners`` that lifted, ``first_time_s``,
        ``freq_range_hz`` [lo, hi] of the samples below the threshold (None when not lifted).
    """
    ratio = np.asarray(pad_load, float) / np.asarray(static_load, float)[:, None]
    below = ratio < fraction
    any_below = below.any(axis=0)
    corners = [c for c, hit in zip(("FL", "FR", "RL", "RR"), below.any(axis=1), strict=True) if hit]
    out = {
        "lifted": bool(any_below.any()),
        "min_ratio": np.round(ratio.min(axis=1), 4).tolist(),
        "corners": corners,
        "first_time_s": None,
        "freq_range_hz": None,
        "threshold": fraction,
    }
    if out["lifted"]:
        t = np.asarray(time)[any_below]
        k = (f_end / f_start) ** (1.0 / duration)  # eq. (4.12)
        out["first_time_s"] = float(t.min())
        out["freq_range_hz"] = [float(f_start * k ** t.min()), float(f_start * k ** t.max())]
    return out
