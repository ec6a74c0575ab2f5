"""The four-post rig session format ``inerter-rig/1``: data model, validated reader, writer.

The format is a fixed contract written by other tools too; ``docs/rig-format.md`` is its
specification.  In short: HDF5, SI units, z up, corners ``FL, FR, RL, RR`` (arrays of four in
that order); root attributes ``schema``, ``rig``, ``sample_rate_hz``, ``vehicle``, ``created``;
``/static`` (corner weights, installation ratios, optional unsprung masses, wheelbase, tracks);
``/setups/<id>`` (YAML description, ``inerter_fitted``); ``/runs/<id>`` (sweep attributes and 24
channels ``<quantity>_<corner>`` with a ``units`` attribute).

In Python the session is a :class:`RigSession` whose fields carry their unit in the name, all SI
except frequencies in Hz (``amplitude_m`` is stored in the file as ``amplitude_mm``).
:func:`read_rig` accepts any file that has the attributes of the spec (provenance attributes are
optional) and raises one :class:`~inerter.errors.InputError` line naming the file, the HDF5 path
and what was expected; :func:`write_rig` writes through
:func:`inerter.artefact.write_artefact` (atomic, provenance) after the same checks.
"""

from __future__ import annotations

import datetime as _dt
from collections.abc import Iterable
from dataclasses import dataclass, field
from pathlib import Path

import h5py
import numpy as np
import yaml

from inerter.artefact.io import read_artefact, write_artefact
from inerter.errors import InputError

SCHEMA = "inerter-rig/1"
RIG = "four-post"
CORNERS: tuple[str, ...] = ("FL", "FR", "RL", "RR")
#: channel quantity -> the ``units`` attribute its datasets must carry (SI).
CHANNELS: dict[str, str] = {
    "actuator_disp": "m",
    "pad_acc": "m/s^2",
    "pad_load": "N",
    "body_acc": "m/s^2",
    "hub_acc": "m/s^2",
    "strut_disp": "m",
}
#: mode -> post phasing (FL, FR, RL, RR).
MODES: dict[str, tuple[int, int, int, int]] = {
    "heave": (1, 1, 1, 1),
    "pitch": (1, 1, -1, -1),
    "roll": (1, -1, 1, -1),
    "warp": (1, -1, -1, 1),
}
SWEEPS: tuple[str, ...] = ("exponential-cpv",)
_STATIC_ATTRS = ("wheelbase_m", "track_front_m", "track_rear_m")


def channel_name(quantity: str, corner: str) -> str:
    """The dataset name of a channel, e.g. ``channel_name("body_acc", "FL") == "body_acc_FL"``."""
    return f"{quantity}_{corner}"


@dataclass
class RigStatic:
    """Static measurements of the car on the rig (``/static``).

    Attributes
    ----------
    corner_weight_kg : ndarray (4,)
        Corner weights [kg] (eq. 4.1-4.6 use them).
    installation_ratio : ndarray (4,)
        Wheel travel / damper-line travel [-].
    wheelbase_m, track_front_m, track_rear_m : float
        Geometry [m].
    unsprung_mass_kg : ndarray (4,) or None
        Measured unsprung masses [kg] (eq. 4.7), if measured.
    """

    corner_weight_kg: np.ndarray
    installation_ratio: np.ndarray
    wheelbase_m: float
    track_front_m: float
    track_rear_m: float
    unsprung_mass_kg: np.ndarray | None = None


@dataclass
class RigSetup:
    """One physical setup (``/setups/<id>``): settings as YAML text, inerters fitted or not."""

    description: str
    inerter_fitted: bool

    def settings(self) -> object:
        """The description parsed with ``yaml.safe_load``."""
        return yaml.safe_load(self.description)


@dataclass
class RigRun:
    """One swept-sine run (``/runs/<id>``).

    Attributes
    ----------
    mode : str
        ``heave``, ``pitch``, ``roll`` or ``warp`` (post phasing :data:`MODES`).
    amplitude_m : float
        Post displacement amplitude at ``f_start_hz`` [m] (file: ``amplitude_mm``).
    f_start_hz, f_end_hz : float
        Swept band [Hz], exponential sweep f = f0 k^t, eq. (4.12).
    duration_s : float
        Sweep duration [s].
    setup : str
        A key of :attr:`RigSession.setups`.
    signals : dict
        Quantity (a key of :data:`CHANNELS`) -> array (4, n) in SI, rows in :data:`CORNERS` order.
    sweep : str
        ``"exponential-cpv"`` (constant peak velocity).
    """

    mode: str
    amplitude_m: float
    f_start_hz: float
    f_end_hz: float
    duration_s: float
    setup: str
    signals: dict[str, np.ndarray]
    sweep: str = "exponential-cpv"

    @property
    def n_samples(self) -> int:
        """Samples per channel."""
        return int(next(iter(self.signals.values())).shape[-1]) if self.signals else 0

    def channel(self, quantity: str, corner: str) -> np.ndarray:
        """One channel, e.g. ``run.channel("hub_acc", "RL")`` [SI]."""
        return self.signals[quantity][CORNERS.index(corner)]


@dataclass
class RigSession:
    """A four-post rig session: static data, setups and runs, one sample rate for all channels."""

    sample_rate_hz: float
    vehicle: str
    static: RigStatic
    setups: dict[str, RigSetup]
    runs: dict[str, RigRun]
    created: str = field(default_factory=lambda: _dt.datetime.now(_dt.timezone.utc)
                         .isoformat(timespec="seconds"))

    def time(self, run_id: str) -> np.ndarray:
        """Sample times of a run [s], starting at 0."""
        return np.arange(self.runs[run_id].n_samples) / self.sample_rate_hz


# ----------------------------------------------------------------------------- checks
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


# ----------------------------------------------------------------------------- reading
class _Reader:
    """Typed access to an open file, raising one InputError line per problem."""

    def __init__(self, h5: h5py.File, path: Path) -> None:
        self.h5, self.path = h5, path

    def err(self, where: str, message: str, expected: str | None = None) -> InputError:
        return InputError(message, file=self.path, field=where, expected=expected)

    def group(self, name: str) -> h5py.Group:
        obj = self.h5.get(name)
        if not isinstance(obj, h5py.Group):
            raise self.err(f"/{name}", "missing group" if obj is None else "is not a group", "an HDF5 group")
        return obj

    def attr(self, obj: h5py.HLObject, name: str) -> object:
        where = f"{obj.name.rstrip('/')}/@{name}" if obj.name != "/" else f"/@{name}"
        if name not in obj.attrs:
            raise self.err(where, "missing attribute required by inerter-rig/1 (docs/rig-format.md)")
        val = obj.attrs[name]
        if isinstance(val, bytes):
            val = val.decode("utf-8", "replace")
        if isinstance(val, np.ndarray) and val.shape in ((), (1,)):
            val = val.reshape(()).item()
        if isinstance(val, np.generic):
            val = val.item()
        return val

    def string(self, obj, name: str, choices: Iterable[str] | None = None) -> str:
        val = self.attr(obj, name)
        where = f"{obj.name.rstrip('/')}/@{name}"
        if not isinstance(val, str):
            raise self.err(where, f"got {type(val).__name__} {val!r}", "a string")
        if choices is not None and val not in choices:
            raise self.err(where, f"got {val!r}", "one of " + ", ".join(choices))
        return val

    def number(self, obj, name: str, *, positive: bool = True) -> float:
        val = self.attr(obj, name)
        where = f"{obj.name.rstrip('/')}/@{name}"
        if isinstance(val, bool) or not isinstance(val, (int, float)):
            raise self.err(where, f"got {type(val).__name__} {val!r}", "a number")
        if not np.isfinite(val) or (positive and val <= 0):
            raise self.err(where, f"got {val!r}", "a finite number > 0" if positive else "a finite number")
        return float(val)

    def boolean(self, obj, name: str) -> bool:
        val = self.attr(obj, name)
        if isinstance(val, bool) or (isinstance(val, int) and val in (0, 1)):
            return bool(val)
        raise self.err(f"{obj.name}/@{name}", f"got {val!r}", "a boolean")

    def vector(self, group: h5py.Group, name: str, required: bool = True) -> np.ndarray | None:
        where = f"{group.name}/{name}"
        ds = group.get(name)
        if ds is None:
            if not required:
                return None
            raise self.err(where, "missing dataset", "an array of 4 (FL, FR, RL, RR)")
        if not isinstance(ds, h5py.Dataset) or ds.dtype.kind not in "fiu" or ds.shape != (4,):
            raise self.err(where, f"got {getattr(ds, 'shape', '?')} {getattr(ds, 'dtype', 'group')}",
                           "a numeric array of shape (4,) (FL, FR, RL, RR)")
        arr = np.asarray(ds[()], dtype=float)
        if not np.all(np.isfinite(arr)) or np.any(arr <= 0):
            raise self.err(where, f"got {arr.tolist()}", "4 finite values > 0")
        return arr

    def channel(self, group: h5py.Group, name: str, unit: str) -> np.ndarray:
        where = f"{group.name}/{name}"
        ds = group.get(name)
        if ds is None:
            raise self.err(where, "missing channel", f"a 1-D float dataset in {unit}")
        if (not isinstance(ds, h5py.Dataset) or ds.ndim != 1 or ds.dtype.kind != "f"
                or ds.dtype.itemsize not in (4, 8)):                  # either byte order
            raise self.err(where, f"got {getattr(ds, 'shape', '?')} {getattr(ds, 'dtype', 'group')}",
                           "a 1-D float32 or float64 dataset")
        units = ds.attrs.get("units")
        if isinstance(units, bytes):
            units = units.decode("utf-8", "replace")
        if units is None:
            raise self.err(f"{where}/@units", "missing attribute", f"units = {unit!r}")
        if units != unit:
            raise self.err(f"{where}/@units", f"got {units!r}", f"{unit!r}")
        return np.asarray(ds[()], dtype=float)


def _check_created(value: str, where: str, path) -> None:
    text = value[:-1] + "+00:00" if value.endswith("Z") else value
    try:
        _dt.datetime.fromisoformat(text)
    except ValueError:
        raise InputError(f"got {value!r}", file=path, field=where, expected="an ISO 8601 date-time") from None


def read_rig(path: str | Path) -> RigSession:
    """Read and validate an ``inerter-rig/1`` file.

    Parameters
    ----------
    path : path
        The HDF5 file (written by inerter or any tool following docs/rig-format.md).

    Returns
    -------
    RigSession
        Channels as float64 arrays in SI.

    Raises
    ------
    InputError
        One line naming the file, the HDF5 group/dataset/attribute and what was expected.
    """
    p = Path(path)
    with read_artefact(p, SCHEMA) as h5:
        r = _Reader(h5, p)
        root = h5["/"]
        r.string(root, "rig", choices=[RIG])
        fs = r.number(root, "sample_rate_hz")
        vehicle = r.string(root, "vehicle")
        created = r.string(root, "created")
        _check_created(created, "/@created", p)

        st = r.group("static")
        um = r.vector(st, "unsprung_mass_kg", required=False)
        static = RigStatic(corner_weight_kg=r.vector(st, "corner_weight_kg"),
                           installation_ratio=r.vector(st, "installation_ratio"),
                           unsprung_mass_kg=um,
                           **{k: r.number(st, k) for k in _STATIC_ATTRS})

        setups = {}
        for sid, g in r.group("setups").items():
            if not isinstance(g, h5py.Group):
                raise r.err(f"/setups/{sid}", "is not a group", "one group per setup")
            desc = r.string(g, "description")
            try:
                yaml.safe_load(desc)
            except yaml.YAMLError:
                raise r.err(f"/setups/{sid}/@description", "is not valid YAML",
                            "YAML text of the physical settings") from None
            setups[sid] = RigSetup(description=desc, inerter_fitted=r.boolean(g, "inerter_fitted"))

        runs = {}
        for rid, g in r.group("runs").items():
            if not isinstance(g, h5py.Group):
                raise r.err(f"/runs/{rid}", "is not a group", "one group per run")
            signals = _read_signals(r, g)
            runs[rid] = RigRun(mode=r.string(g, "mode", choices=list(MODES)),
                               amplitude_m=r.number(g, "amplitude_mm") * 1e-3,
                               f_start_hz=r.number(g, "f_start_hz"), f_end_hz=r.number(g, "f_end_hz"),
                               duration_s=r.number(g, "duration_s"),
                               sweep=r.string(g, "sweep", choices=list(SWEEPS)),
                               setup=r.string(g, "setup"), signals=signals)
    session = RigSession(sample_rate_hz=fs, vehicle=vehicle, static=static, setups=setups, runs=runs,
                         created=created)
    check_session(session, p)
    return session


def _read_signals(r: _Reader, g: h5py.Group) -> dict[str, np.ndarray]:
    """The 24 channels of a run as quantity -> (4, n), after checking they have equal lengths."""
    first: tuple[str, int] | None = None
    out = {}
    for q, unit in CHANNELS.items():
        rows = []
        for c in CORNERS:
            name = channel_name(q, c)
            arr = r.channel(g, name, unit)
            if first is None:
                first = (name, arr.size)
            elif arr.size != first[1]:
                raise r.err(f"{g.name}/{name}", f"has {arr.size} samples but {first[0]} has {first[1]}",
                            "all channels of a run of equal length")
            rows.append(arr)
        out[q] = np.stack(rows)
    return out


# ----------------------------------------------------------------------------- writing
def write_rig(path: str | Path, session: RigSession, *, force: bool = False, dtype: str = "float64",
              compression: str | None = "gzip", config_text: str | None = None,
              config_path: str | Path | None = None, inputs: Iterable[str | Path] = (),
              seeds: dict | None = None, summary: str | None = None, command: list[str] | None = None,
              check: bool = True) -> Path:
    """Write a session as ``inerter-rig/1`` atomically, with provenance.

    Parameters
    ----------
    path : path
        Output file; an existing file is refused unless ``force``.
    session : RigSession
        The data (SI).
    dtype : {"float64", "float32"}
        Storage type of the channels.
    compression : str or None
        HDF5 filter for the channels (``"gzip"`` with shuffle by default).
    config_text, config_path, inputs, seeds, command
        Provenance, passed to :func:`inerter.artefact.write_artefact`.
    summary : str, optional
        The producing command's report as JSON text (``cli.common.to_json(report)``), stored in
        the root attribute ``summary``.
    check : bool
        Validate the session first (the checks :func:`read_rig` applies).  Only tests that need
        an invalid file turn this off.
    """
    if dtype not in ("float64", "float32"):
        raise ValueError(f"dtype must be float64 or float32, not {dtype!r}")
    if check:
        check_session(session, Path(path))

    def fill(h5: h5py.File) -> None:
        a = h5.attrs
        a["rig"] = RIG
        a["sample_rate_hz"] = float(session.sample_rate_hz)
        a["vehicle"] = session.vehicle
        a["created"] = session.created
        if summary is not None:
            a["summary"] = summary
        st = h5.create_group("static")
        s = session.static
        st.create_dataset("corner_weight_kg", data=np.asarray(s.corner_weight_kg, float))
        st.create_dataset("installation_ratio", data=np.asarray(s.installation_ratio, float))
        if s.unsprung_mass_kg is not None:
            st.create_dataset("unsprung_mass_kg", data=np.asarray(s.unsprung_mass_kg, float))
        for k in _STATIC_ATTRS:
            st.attrs[k] = float(getattr(s, k))
        sg = h5.create_group("setups")
        for sid, setup in session.setups.items():
            g = sg.create_group(sid)
            g.attrs["description"] = setup.description
            g.attrs["inerter_fitted"] = bool(setup.inerter_fitted)
        rg = h5.create_group("runs")
        kw = {"compression": compression, "shuffle": True} if compression else {}
        for rid, run in session.runs.items():
            g = rg.create_group(rid)
            g.attrs["mode"] = run.mode
            g.attrs["amplitude_mm"] = float(run.amplitude_m) * 1e3
            g.attrs["f_start_hz"] = float(run.f_start_hz)
            g.attrs["f_end_hz"] = float(run.f_end_hz)
            g.attrs["duration_s"] = float(run.duration_s)
            g.attrs["sweep"] = run.sweep
            g.attrs["setup"] = run.setup
            for q, unit in CHANNELS.items():
                for i, c in enumerate(CORNERS):
                    ds = g.create_dataset(channel_name(q, c), data=np.asarray(run.signals[q][i], dtype),
                                          **kw)
                    ds.attrs["units"] = unit

    return write_artefact(path, SCHEMA, fill, config_text=config_text, config_path=config_path,
                          inputs=inputs, seeds=seeds, force=force, command=command)


def session_summary(session: RigSession) -> dict:
    """A JSON-serialisable overview: vehicle, sample rate, setups and runs (no samples)."""
    return {
        "vehicle": session.vehicle,
        "sample_rate_hz": session.sample_rate_hz,
        "corner_weight_kg": np.asarray(session.static.corner_weight_kg).tolist(),
        "n_runs": len(session.runs),
        "setups": {k: {"inerter_fitted": v.inerter_fitted} for k, v in session.setups.items()},
        "runs": {k: {"mode": r.mode, "setup": r.setup, "amplitude_mm": r.amplitude_m * 1e3,
                     "f_start_hz": r.f_start_hz, "f_end_hz": r.f_end_hz, "duration_s": r.duration_s,
                     "n_samples": r.n_samples} for k, r in session.runs.items()},
    }


__all__ = ["CHANNELS", "CORNERS", "MODES", "SCHEMA", "SWEEPS", "RigRun", "RigSession", "RigSetup",
           "RigStatic", "channel_name", "check_session", "detect_clipping", "read_rig", "session_summary",
           "write_rig"]
