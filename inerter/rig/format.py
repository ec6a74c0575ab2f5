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

The data model lives in :mod:`inerter.rig.session` and the checks in :mod:`inerter.rig.checks`;
both are re-exported here.
"""

from __future__ import annotations

import datetime as _dt
from collections.abc import Iterable
from pathlib import Path

import h5py
import numpy as np
import yaml

from inerter.artefact.io import read_artefact, write_artefact
from inerter.errors import InputError
from inerter.rig.checks import (
    AMPLITUDE_RATIO,
    CLIP_BAND,
    CLIP_MIN_SAMPLES,
    CLIP_RATIO,
    LIFT_OFF_FRACTION,
    check_session,
    detect_clipping,
)
from inerter.rig.session import (
    _STATIC_ATTRS,
    CHANNELS,
    CORNERS,
    MODES,
    SWEEPS,
    RigRun,
    RigSession,
    RigSetup,
    RigStatic,
    channel_name,
)

SCHEMA = "inerter-rig/1"
RIG = "four-post"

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
        if units != unit and not _same_unit(units, unit):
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
        The producing command's report as JSON text (``inerter.artefact.to_json(report)``), stored in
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


__all__ = ["AMPLITUDE_RATIO", "CHANNELS", "CLIP_BAND", "CLIP_MIN_SAMPLES", "CLIP_RATIO", "CORNERS",
           "LIFT_OFF_FRACTION", "MODES", "RIG", "SCHEMA", "SWEEPS", "RigRun", "RigSession", "RigSetup",
           "RigStatic", "channel_name", "check_session", "detect_clipping", "read_rig", "session_summary",
           "write_rig"]


def _same_unit(got: str, unit: str) -> bool:
    """Whether the unit string ``got`` is ``unit`` written another way (``m/s**2``, ``m s^-2``,
    ``newton``): the same unit to a factor of exactly 1.  Another scale (``mm``) is not: the
    format's channels are SI (docs/rig-format.md)."""
    from inerter.config.units import registry

    try:
        return float(registry().Quantity(1.0, got).to(unit).magnitude) == 1.0
    except Exception:       # not a unit pint knows, or another dimension
        return False

