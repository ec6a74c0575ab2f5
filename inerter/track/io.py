"""Loading tracks and racing lines from files; the format is chosen by the file suffix.

* ``.yaml`` / ``.yml``: a segment description (:mod:`inerter.track.segments`);
* ``.csv``: the open racetrack-database format (TUMFTM): a header comment
  ``# x_m,y_m,w_tr_right_m,w_tr_left_m`` and one centreline point per line,
  about 5 m apart, closed circuit with the last point not repeated.  Racing
  lines (``racelines/*.csv``) hold ``# x_m,y_m`` only.  Columns are found by
  their header names (a first line of names without the ``#`` is a header too);
  without a header the order above is assumed.
"""

from __future__ import annotations

import csv
from collections.abc import Callable
from pathlib import Path

import numpy as np

from inerter.config import load_yaml, read_text
from inerter.config.units import is_number_text
from inerter.errors import InputError
from inerter.track.segments import SegmentLayout
from inerter.track.track import DEFAULT_SMOOTHING_LENGTH, Track, from_centreline

_CENTRELINE_COLUMNS = ("x_m", "y_m", "w_tr_right_m", "w_tr_left_m")
_LINE_COLUMNS = ("x_m", "y_m")


def read_columns(path: str | Path, columns: tuple[str, ...],
                 optional: tuple[str, ...] = ()) -> dict[str, np.ndarray]:
    """Read named numeric columns of a CSV file with an optional ``# name,name`` header (or a
    first line of names without the ``#``).

    ``optional`` columns are returned only when the header names them.

    Raises
    ------
    InputError
        Missing file or column, a non-numeric or non-finite entry (naming the line).
    """
    p = Path(path)
    text = read_text(p)
    header: list[str] | None = None
    rows: list[tuple[int, list[str]]] = []
    for lineno, line in enumerate(text.splitlines(), start=1):
        stripped = line.strip()
        if not stripped:
            continue
        if stripped.startswith("#"):
            if header is None and not rows:
                header = [h.strip() for h in next(csv.reader([stripped.lstrip("#")]))]
            continue
        cells = [c.strip() for c in next(csv.reader([stripped]))]
        if header is None and not rows and not any(is_number_text(c) for c in cells):
            header = cells       # a plain header row (as pandas' to_csv writes it)
            continue
        rows.append((lineno, cells))
    if header is None:
        header = list(columns)
    missing = [c for c in columns if c not in header]
    if missing:
        raise InputError(f"missing column {missing[0]!r}", file=p, field="header",
                         expected="columns " + ",".join(columns))
    index = {name: header.index(name) for name in columns + tuple(c for c in optional if c in header)}
    out = {name: np.empty(len(rows)) for name in index}
    for k, (lineno, cells) in enumerate(rows):
        if len(cells) < len(header):
            raise InputError(f"{len(cells)} values", file=p, field=f"line {lineno}",
                             expected=f"{len(header)} values ({','.join(header)})")
        for name, j in index.items():
            try:
                val = float(cells[j])
            except ValueError:
                raise InputError(f"{cells[j]!r} is not a number", file=p, field=f"line {lineno}: {name}",
                                 expected="a number") from None
            if not np.isfinite(val):
                raise InputError(f"{cells[j]!r}", file=p, field=f"line {lineno}: {name}",
                                 expected="a finite number")
            out[name][k] = val
    if len(rows) < 4:
        raise InputError(f"{len(rows)} data lines", file=p, field="points", expected="at least 4 points")
    return out


def _load_csv(path: Path, *, smoothing_length: float | None, ds: float | None, closed: bool) -> Track:
    cols = read_columns(path, _CENTRELINE_COLUMNS)
    return from_centreline(cols["x_m"], cols["y_m"], cols["w_tr_left_m"], cols["w_tr_right_m"],
                           closed=closed, ds=ds, name=path.stem, file=str(path),
                           smoothing_length=DEFAULT_SMOOTHING_LENGTH if smoothing_length is None
                           else smoothing_length)


def _load_yaml(path: Path, *, smoothing_length: float | None, ds: float | None, closed: bool) -> Track:
    node, _ = load_yaml(path)
    layout = SegmentLayout(node)
    track = layout.track()
    if not track.name:
        track = Track(**{**track.to_dict(), "name": path.stem})
    return track if ds is None else track.resample(ds)


#: Track loaders by file suffix.
TRACK_LOADERS: dict[str, Callable[..., Track]] = {".csv": _load_csv, ".yaml": _load_yaml, ".yml": _load_yaml}


def load_track(path: str | Path, *, smoothing_length: float | None = None, ds: float | None = None,
               closed: bool = True) -> Track:
    """Load a track; the format follows the suffix (see module docstring).

    Parameters
    ----------
    path : path
        A ``.yaml`` segment description or a racetrack-database ``.csv``.
    smoothing_length : float, optional
        Smoothing length for measured centrelines [m] (default
        :data:`inerter.track.track.DEFAULT_SMOOTHING_LENGTH`); segment tracks
        are exact and not smoothed.
    ds : float, optional
        Output spacing [m] (default: the file's).
    closed : bool
        A CSV centreline is a closed circuit (YAML files say so themselves).

    Returns
    -------
    Track
    """
    p = Path(path)
    loader = TRACK_LOADERS.get(p.suffix.lower())
    if loader is None:
        raise InputError(f"unknown track file type {p.suffix!r}", file=p,
                         expected="one of " + ", ".join(sorted(TRACK_LOADERS)))
    if not p.exists():
        raise InputError("file not found", file=p)
    return loader(p, smoothing_length=smoothing_length, ds=ds, closed=closed)


def load_raceline(path: str | Path, track: Track | None = None, *,
                  smoothing_length: float | None = None, ds: float | None = None) -> Track:
    """Load a fixed racing line (``# x_m,y_m`` CSV, closed, last point not repeated) as a Track.

    Parameters
    ----------
    path : path
        The line's CSV file.
    track : Track, optional
        The circuit it belongs to; when given, the returned widths are the
        distances from the line to that track's boundaries (so the line knows
        its limits), otherwise they are zero.
    smoothing_length : float, optional
        As for :func:`load_track`.
    ds : float, optional
        Output spacing [m].

    Returns
    -------
    Track
        The line as a track's centreline: ``s`` is the distance along the line,
        ``kappa`` the line's curvature.
    """
    p = Path(path)
    cols = read_columns(p, _LINE_COLUMNS)
    x, y = cols["x_m"], cols["y_m"]
    if track is None:
        wl = wr = np.zeros_like(x)
    else:
        s, n = track.project(x, y, ordered=True)
        tl, tr = track.widths(s)
        wl, wr = tl - n, tr + n
        if np.any(wl < 0) or np.any(wr < 0):
            i = int(np.flatnonzero((wl < 0) | (wr < 0))[0])
            raise InputError(f"point {i} lies {abs(min(wl[i], wr[i])):.2f} m outside the track "
                             f"{track.name!r}", file=p, field=f"point {i}",
                             expected="a line within the track")
    sm = DEFAULT_SMOOTHING_LENGTH if smoothing_length is None else smoothing_length
    return from_centreline(x, y, wl, wr, closed=True, smoothing_length=sm, ds=ds, name=f"{p.stem} raceline",
                           file=str(p))
