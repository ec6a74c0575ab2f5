"""Corners, straights and the summary characteristics of a track (Table 6-2).

Definitions (documented defaults, all overridable):

* a **corner** is a contiguous stretch where ``|kappa| > kappa_min`` with one
  sign (left positive), after joining stretches of the same sign separated by
  less than ``merge_gap`` of near-straight track, that turns the car by at
  least ``min_angle``.  Defaults: ``kappa_min = 1/500 1/m`` (a radius of 500 m;
  a flat-out kink is no corner), ``merge_gap = 30 m`` (a double-apex corner is
  one corner), ``min_angle = 15 deg``;
* a **straight** is a stretch between two corners at least ``min_length``
  (default 200 m) long; its length runs from the end of one corner (where
  ``|kappa|`` falls below ``kappa_min``) to the start of the next.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from inerter.track.track import Track

KAPPA_MIN = 1.0 / 500.0      # [1/m]
MERGE_GAP = 30.0             # [m]
MIN_ANGLE = math.radians(15.0)  # [rad]
MIN_STRAIGHT = 200.0         # [m]


@dataclasses.dataclass(frozen=True)
class Corner:
    """A corner: ``start``/``end``/``apex`` distances [m] (``end`` may exceed the lap length when
    the corner spans the start line), ``direction`` "left"/"right", ``angle`` the signed heading
    change [rad] and ``min_radius`` [m]."""

    start: float
    end: float
    apex: float
    direction: str
    angle: float
    min_radius: float


def _runs(labels: np.ndarray, closed: bool) -> list[tuple[int, int, int]]:
    """Runs of equal labels as ``(label, first, stop)``; for a closed track a run crossing the
    end continues past ``len(labels)`` (indices modulo the length)."""
    n = len(labels)
    change = np.flatnonzero(labels[1:] != labels[:-1]) + 1
    starts = np.concatenate([[0], change])
    stops = np.concatenate([change, [n]])
    runs = [(int(labels[a]), int(a), int(b)) for a, b in zip(starts, stops, strict=True)]
    if closed and len(runs) > 1 and runs[0][0] == runs[-1][0]:
        lab, a, _ = runs.pop()
        runs[0] = (lab, a, runs[0][2] + n)
        runs = runs[1:] + runs[:1]
    return runs


def find_corners(track: Track, *, kappa_min: float = KAPPA_MIN, merge_gap: float = MERGE_GAP,
                 min_angle: float = MIN_ANGLE) -> list[Corner]:
    """The corners of a track (see module docstring), in driving order.

    Parameters
    ----------
    track : Track
        A uniformly sampled track (see :meth:`Track.resample`).
    kappa_min : float
        Curvature threshold [1/m].
    merge_gap : float
        Same-direction stretches closer than this are one corner [m].
    min_angle : float
        Smallest heading change of a corner [rad].

    Returns
    -------
    list of Corner
    """
    n, ds = track.n_points, track.ds
    kappa = track.kappa
    labels = np.where(np.abs(kappa) > kappa_min, np.sign(kappa), 0).astype(int)
    if not np.any(labels):
        return []
    runs = [r for r in _runs(labels, track.closed) if r[0] != 0]
    merged: list[list[int]] = []
    for lab, a, b in runs:
        if merged and merged[-1][0] == lab and (a - merged[-1][2]) * ds < merge_gap \
                and np.all(labels[np.arange(merged[-1][2], a) % n] == 0):
            merged[-1][2] = b
        else:
            merged.append([lab, a, b])
    if track.closed and len(merged) > 1:
        lab, a, b = merged[0]
        last = merged[-1]
        gap = a + n - last[2]
        if last[0] == lab and gap * ds < merge_gap and np.all(labels[np.arange(last[2], a + n) % n] == 0):
            merged[0] = [lab, last[1] - n, b]
            merged.pop()
    corners = []
    for lab, a, b in merged:
        idx = np.arange(a, b) % n
        angle = float(np.sum(kappa[idx]) * ds)
        if abs(angle) < min_angle:
            continue
        apex = int(idx[np.argmax(np.abs(kappa[idx]))])
        start = a * ds if a >= 0 else a * ds + track.length
        corners.append(Corner(start=float(start), end=float(start + (b - a) * ds), apex=float(track.s[apex]),
                              direction="left" if lab > 0 else "right", angle=angle,
                              min_radius=float(1.0 / np.max(np.abs(kappa[idx])))))
    corners.sort(key=lambda c: c.start)
    return corners


def find_straights(track: Track, corners: list[Corner] | None = None, *,
                   min_length: float = MIN_STRAIGHT, **corner_options) -> list[tuple[float, float]]:
    """Straights: gaps between corners of at least ``min_length``.

    Parameters
    ----------
    track : Track
        A uniformly sampled track.
    corners : list of Corner, optional
        Its corners (default :func:`find_corners` with ``corner_options``).
    min_length : float
        Shortest straight [m].
    **corner_options
        Passed to :func:`find_corners`.

    Returns
    -------
    list of (float, float)
        ``(start, end)`` distances [m] (``end`` may exceed the lap length).
    """
    if corners is None:
        corners = find_corners(track, **corner_options)
    if not corners:
        return [(0.0, track.length)] if track.length >= min_length else []
    gaps = [(a.end, b.start) for a, b in zip(corners[:-1], corners[1:], strict=True)]
    if track.closed:
        gaps.append((corners[-1].end, corners[0].start + track.length))
    else:
        gaps = [(0.0, corners[0].start)] + gaps + [(corners[-1].end, track.length)]
    return [(float(a), float(b)) for a, b in gaps if b - a >= min_length]


def characteristics(track: Track, *, min_length: float = MIN_STRAIGHT, **corner_options) -> dict:
    """The Table 6-2 summary of a track.

    Parameters
    ----------
    track : Track
        A uniformly sampled track.
    min_length : float
        Shortest straight [m] (see :func:`find_straights`).
    **corner_options
        Passed to :func:`find_corners`.

    Returns
    -------
    dict
        ``length`` [m], ``corners``, ``right_corners``, ``left_corners``, ``straights``,
        ``longest_straight`` [m], ``mean_width`` [m], ``min_width`` [m], ``max_width`` [m].
    """
    corners = find_corners(track, **corner_options)
    straights = find_straights(track, corners, min_length=min_length)
    width = track.w_left + track.w_right
    return {
        "length": track.length,
        "corners": len(corners),
        "right_corners": sum(c.direction == "right" for c in corners),
        "left_corners": sum(c.direction == "left" for c in corners),
        "straights": len(straights),
        "longest_straight": max((b - a for a, b in straights), default=0.0),
        "mean_width": float(np.mean(width)),
        "min_width": float(np.min(width)),
        "max_width": float(np.max(width)),
    }
