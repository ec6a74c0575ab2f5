"""Import a rig's text/CSV exports (one file per run) into an ``inerter-rig/1`` session.

A YAML config (documented in ``docs/rig-format.md``, example in ``tests/fixtures/rig_csv/``)
maps columns to channels with their raw unit, calibration (``sensitivity`` such as ``100 mV/g``),
``offset`` and ``scale``, and carries the run attributes, setups and static measurements.  Units
are converted once, here: ``value_SI = to_SI((raw - offset) * scale / sensitivity)``.  In the
units of acceleration channels ``g`` is standard gravity (9.80665 m/s^2), not gram.

Every problem is one :class:`~inerter.errors.InputError` line naming the config key or the CSV
file, line and column; the data checks of the format (:func:`inerter.rig.format.check_session`)
are reported against the CSV column the channel came from.
"""

from __future__ import annotations

import csv
import datetime as _dt
import json
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pint
import yaml

from inerter.config import ConfigNode, load_yaml, read_text
from inerter.config.units import is_number_text, registry
from inerter.errors import InputError
from inerter.progress import progress
from inerter.rig.format import (
    CHANNELS,
    CORNERS,
    MODES,
    SCHEMA,
    RigRun,
    RigSession,
    RigSetup,
    RigStatic,
    channel_name,
    check_session,
    session_summary,
    write_rig,
)

_ACCELERATIONS = ("pad_acc", "body_acc", "hub_acc")
_G = re.compile(r"(?<![A-Za-z_])g(?![A-Za-z_0-9])")


@dataclass(frozen=True)
class ChannelMap:
    """How one quantity's four columns become SI: value = factor * (raw - offset)."""

    columns: tuple[str, str, str, str]
    factor: np.ndarray        # (4,) SI per raw unit, scale and sensitivity included
    offset: np.ndarray        # (4,) in the raw unit


@dataclass(frozen=True)
class CsvLayout:
    delimiter: str | None
    comment: str
    skip_rows: int
    decimal: str
    time_column: str | None
    time_factor: float        # s per time unit


# ----------------------------------------------------------------------------- units
def _quantity(text, node: ConfigNode, field: str, acceleration: bool) -> pint.Quantity:
    """A pint quantity from a config value (number = dimensionless)."""
    ureg = registry()
    if isinstance(text, bool) or not isinstance(text, (int, float, str)):
        raise node.error(field, f"got {text!r}", "a number or a quantity string")
    if isinstance(text, (int, float)):
        return ureg.Quantity(float(text))
    s = _G.sub("g0", text) if acceleration else text
    try:
        q = ureg.Quantity(s.strip())
    except Exception:
        raise node.error(field, f"cannot parse {text!r} as a quantity", "e.g. '100 mV/g'") from None
    return q if isinstance(q, pint.Quantity) else ureg.Quantity(float(q))


def _per_corner(node: ConfigNode, key: str, default) -> list:
    raw = node.raw(key, default)
    if isinstance(raw, (list, tuple)):
        if len(raw) != 4:
            raise node.error(key, f"got {len(raw)} values", "one value or 4 (FL, FR, RL, RR)")
        return list(raw)
    return [raw] * 4


def _channel_map(node: ConfigNode, quantity: str) -> ChannelMap:
    """Parse ``channels.<quantity>``: columns, unit, sensitivity, offset, scale."""
    acc = quantity in _ACCELERATIONS
    target = CHANNELS[quantity]
    cols = node.raw("columns")
    if not (isinstance(cols, list) and len(cols) == 4 and all(isinstance(c, str) and c for c in cols)):
        raise node.error("columns", f"got {cols!r}", "4 column names (FL, FR, RL, RR)")
    unit_text = node.string("unit")
    unit = _quantity(unit_text, node, "unit", acc)
    ureg = registry()
    factor, offset = np.empty(4), np.empty(4)
    sens = _per_corner(node, "sensitivity", 1.0)
    offs = _per_corner(node, "offset", 0.0)
    scale = _per_corner(node, "scale", 1.0)
    for i in range(4):
        def where(key: str, i: int = i) -> str:
            return f"{key}[{i}]" if isinstance(node.data.get(key), list) else key

        s = _quantity(sens[i], node, where("sensitivity"), acc)
        if s.magnitude == 0 or not np.isfinite(s.magnitude):
            raise node.error(where("sensitivity"), f"got {sens[i]!r}", "a finite non-zero calibration")
        sc = scale[i]
        if isinstance(sc, bool) or not isinstance(sc, (int, float)) or not np.isfinite(sc) or sc == 0:
            raise node.error(where("scale"), f"got {sc!r}", "a non-zero number")
        try:
            factor[i] = float((unit / s).to(ureg.Unit(target.replace("^", "**"))).magnitude) * sc
        except pint.DimensionalityError:
            if "sensitivity" not in node:
                raise node.error("unit", f"{unit_text!r} is not a {target} quantity",
                                 f"a {target} unit, or a sensitivity such as '100 mV/g'") from None
            raise node.error(where("sensitivity"), f"{unit_text!r} / {sens[i]!r} is not a {target} quantity",
                             f"unit / sensitivity convertible to {target}") from None
        o = _quantity(offs[i], node, where("offset"), acc)
        try:
            offset[i] = float(o.to(unit.units).magnitude) if not o.dimensionless else float(o.magnitude)
        except pint.DimensionalityError:
            raise node.error(where("offset"), f"{offs[i]!r} is not in {unit_text!r}",
                             f"a number or a quantity in {unit_text}") from None
    node.done()
    return ChannelMap(tuple(cols), factor, offset)


# ----------------------------------------------------------------------------- CSV
def _layout(node: ConfigNode) -> CsvLayout:
    delim = node.string("delimiter", None)
    if delim is not None and len(delim.replace("\\t", "\t")) != 1:
        raise node.error("delimiter", f"got {delim!r}", "one character, e.g. ',' ';' or '\\t'")
    time_unit = node.quantity("time_unit", "s", 1.0, min=0, strict_min=True)
    out = CsvLayout(delimiter=None if delim is None else delim.replace("\\t", "\t"),
                    comment=node.string("comment", "#"), skip_rows=node.integer("skip_rows", 0, min=0),
                    decimal=node.string("decimal", ".", choices=[".", ","]),
                    time_column=node.string("time_column", None), time_factor=time_unit)
    node.done()
    return out


def read_csv_columns(path: Path, layout: CsvLayout, wanted: list[str]) -> dict[str, np.ndarray]:
    """Read the named columns of a rig export as float arrays (one clear error per problem)."""
    text = read_text(path, encoding="utf-8-sig")  # exports from Windows tools may start with a BOM
    lines = [(i + 1, ln) for i, ln in enumerate(text.splitlines())][layout.skip_rows:]
    lines = [(n, ln) for n, ln in lines
             if ln.strip() and not (layout.comment and ln.lstrip().startswith(layout.comment))]
    if len(lines) < 2:
        raise InputError("no header and data rows", file=path, expected="a header line and data lines")
    delim = layout.delimiter
    if delim is None:
        header = lines[0][1]
        counts = {d: header.count(d) for d in (",", ";", "\t")}
        delim = max(counts, key=counts.get) if max(counts.values()) > 0 else ","
    rows = list(csv.reader((ln for _, ln in lines), delimiter=delim))
    header = [h.strip() for h in rows[0]]
    if len(set(header)) != len(header):
        dup = next(h for h in header if header.count(h) > 1)
        raise InputError(f"duplicate column {dup!r}", file=path, field=f"line {lines[0][0]}")
    for name in wanted:
        if name not in header:
            shown = ", ".join(header[:12]) + (", ..." if len(header) > 12 else "")
            raise InputError(f"missing column {name!r}", file=path, field=f"line {lines[0][0]}",
                             expected=f"one of the header's columns: {shown}")
    if len(rows) != len(lines):
        raise InputError("a quoted field spans lines", file=path, expected="one record per line")
    for (lineno, _), row in zip(lines[1:], rows[1:], strict=True):
        if len(row) != len(header):
            raise InputError(f"has {len(row)} fields", file=path, field=f"line {lineno}",
                             expected=f"{len(header)} fields like the header")
    out = {}
    for name in wanted:
        j = header.index(name)
        cells = [r[j].strip() for r in rows[1:]]
        if layout.decimal == ",":
            cells = [c.replace(",", ".") for c in cells]
        try:
            out[name] = np.array(cells, dtype=float)
        except ValueError:
            k = next(k for k, c in enumerate(cells) if not is_number_text(c))
            raise InputError(f"cell {rows[k + 1][j]!r} is not a number", file=path,
                             field=f"line {lines[k + 1][0]}, column {name!r}",
                             expected="a number") from None
        bad = ~np.isfinite(out[name])
        if bad.any():
            k = int(np.argmax(bad))
            raise InputError(f"non-finite value {rows[k + 1][j].strip()!r}", file=path,
                             field=f"line {lines[k + 1][0]}, column {name!r}", expected="a finite number")
    return out


# ----------------------------------------------------------------------------- the session
def import_session(config_path: str | Path) -> tuple[RigSession, str, list[Path]]:
    """Build a :class:`RigSession` from an import config and its CSV files.

    Returns
    -------
    session : RigSession
        Validated with :func:`inerter.rig.format.check_session`.
    config_text : str
        The config's text (provenance).
    inputs : list of Path
        The files read (config first), for the artefact's input hashes.
    """
    cfg_path = Path(config_path)
    root, text = load_yaml(cfg_path)
    vehicle = root.string("vehicle")
    created = root.raw("created", None)
    if created is None:
        created = _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds")
    elif isinstance(created, (_dt.datetime, _dt.date)):   # YAML parses unquoted timestamps
        created = created.isoformat()
    elif not isinstance(created, str):
        raise root.error("created", f"got {created!r}", "an ISO 8601 date-time")
    fs_cfg = root.quantity("sample_rate", "Hz", None, min=0, strict_min=True)
    layout = _layout(root.sub("csv", {}))
    static = _static(root.sub("static"))
    setups = _setups(root.sub("setups"))
    cmap_node = root.sub("channels")
    maps = {q: _channel_map(cmap_node.sub(q), q) for q in CHANNELS}
    cmap_node.done()
    runs, sources, fs_seen = {}, {}, None
    inputs = [cfg_path]
    run_nodes = root.items("runs")
    root.done()                                  # config typos fail before any CSV is read
    with progress("importing runs", total=len(run_nodes)) as task:
        for rn in run_nodes:
            rid, run, fs_run, src, csv_path = _run(rn, cfg_path.parent, layout, maps, setups, fs_cfg)
            task.advance()
            if rid in runs:
                raise rn.error("id", f"duplicate run id {rid!r}", "unique run ids")
            if fs_seen is not None and abs(fs_run / fs_seen - 1) > 1e-3:
                raise rn.error("file", f"sample rate {fs_run:g} Hz differs from the first run's "
                               f"{fs_seen:g} Hz", "one sample rate for the session")
            fs_seen = fs_seen or fs_run
            runs[rid], sources[rid] = run, src
            inputs.append(csv_path)
    if not runs:
        raise root.error("runs", "no runs", "at least one run")
    session = RigSession(sample_rate_hz=float(fs_seen), vehicle=vehicle, static=static, setups=setups,
                         runs=runs, created=created)
    try:
        check_session(session, cfg_path)
    except InputError as err:
        raise _relocate(err, sources) from None
    return session, text, inputs


def _static(node: ConfigNode) -> RigStatic:
    um = node.quantities("unsprung_mass", "kg", None, length=4, min=0)
    st = RigStatic(corner_weight_kg=np.array(node.quantities("corner_weight", "kg", length=4, min=0)),
                   installation_ratio=np.array(node.quantities("installation_ratio", "1", length=4, min=0)),
                   wheelbase_m=node.quantity("wheelbase", "m", min=0, strict_min=True),
                   track_front_m=node.quantity("track_front", "m", min=0, strict_min=True),
                   track_rear_m=node.quantity("track_rear", "m", min=0, strict_min=True),
                   unsprung_mass_kg=None if um is None else np.array(um))
    for name, v in (("corner_weight", st.corner_weight_kg), ("installation_ratio", st.installation_ratio),
                    ("unsprung_mass", st.unsprung_mass_kg)):
        if v is not None and np.any(v <= 0):
            raise node.error(name, f"got {v.tolist()}", "4 values > 0 (FL, FR, RL, RR)")
    node.done()
    return st


def _setups(node: ConfigNode) -> dict[str, RigSetup]:
    out = {}
    for sid in node.keys():
        sn = node.sub(sid)
        desc = sn.raw("description", "")
        if isinstance(desc, (dict, list)):
            desc = yaml.safe_dump(desc, sort_keys=False)
        elif not isinstance(desc, str):
            raise sn.error("description", f"got {desc!r}", "YAML text or a mapping of the settings")
        out[str(sid)] = RigSetup(description=desc, inerter_fitted=sn.boolean("inerter_fitted"))
        sn.done()
    if not out:
        raise InputError("no setups", file=node.file, field=node.path, expected="at least one setup")
    node.done()
    return out


def _run(rn: ConfigNode, base: Path, layout: CsvLayout, maps: dict[str, ChannelMap],
         setups: dict[str, RigSetup], fs_cfg: float | None):
    rid = rn.string("id")
    if not re.fullmatch(r"[A-Za-z0-9_.\-]+", rid):
        raise rn.error("id", f"got {rid!r}", "letters, digits, '_', '-' or '.' (an HDF5 group name)")
    csv_path = base / rn.string("file")
    setup = rn.string("setup")
    if setup not in setups:
        raise rn.error("setup", f"unknown setup {setup!r}", "one of " + ", ".join(setups))
    over = rn.sub("columns", {})
    columns = {}
    for q, m in maps.items():
        cols = over.raw(q, None) if q in over else None
        if cols is not None and not (isinstance(cols, list) and len(cols) == 4
                                     and all(isinstance(c, str) for c in cols)):
            raise over.error(q, f"got {cols!r}", "4 column names (FL, FR, RL, RR)")
        columns[q] = tuple(cols) if cols is not None else m.columns
    over.done()
    run_attrs = dict(mode=rn.string("mode", choices=list(MODES)),
                     amplitude_m=rn.quantity("amplitude", "m", min=0, strict_min=True),
                     f_start_hz=rn.quantity("f_start", "Hz", min=0, strict_min=True),
                     f_end_hz=rn.quantity("f_end", "Hz", min=0, strict_min=True),
                     duration_s=rn.quantity("duration", "s", min=0, strict_min=True), setup=setup)
    rn.done()
    wanted = [c for q in CHANNELS for c in columns[q]]
    if layout.time_column:
        wanted.append(layout.time_column)
    data = read_csv_columns(csv_path, layout, list(dict.fromkeys(wanted)))
    fs = _sample_rate(data, layout, fs_cfg, csv_path, rn)
    signals, src = {}, {}
    for q, m in maps.items():
        signals[q] = np.stack([m.factor[i] * (data[columns[q][i]] - m.offset[i]) for i in range(4)])
        for i, c in enumerate(CORNERS):
            src[channel_name(q, c)] = (csv_path, columns[q][i])
    return rid, RigRun(signals=signals, **run_attrs), fs, src, csv_path


def _sample_rate(data, layout: CsvLayout, fs_cfg, path: Path, rn: ConfigNode) -> float:
    if not layout.time_column:
        if fs_cfg is None:
            raise rn.error("file", "no sample_rate in the config and no csv.time_column",
                           "sample_rate or a time column")
        return fs_cfg
    t = data[layout.time_column] * layout.time_factor
    dt = np.diff(t)
    step = float(np.median(dt)) if dt.size else 0.0
    if step <= 0 or np.max(np.abs(dt - step)) > 0.01 * step:
        k = int(np.argmax(np.abs(dt - step))) if dt.size else 0
        raise InputError(f"time column is not uniformly increasing (step {dt[k] if dt.size else 0:g} s "
                         f"at row {k + 2} vs median {step:g} s)", file=path,
                         field=f"column {layout.time_column!r}", expected="uniform sampling")
    fs = 1.0 / step
    if fs_cfg is not None and abs(fs / fs_cfg - 1) > 1e-3:
        raise InputError(f"time column gives {fs:g} Hz but sample_rate is {fs_cfg:g} Hz", file=path,
                         field=f"column {layout.time_column!r}", expected="agreement within 0.1 %")
    return fs_cfg if fs_cfg is not None else fs


_RUN_KEYS = {"@amplitude_mm": "amplitude", "@f_start_hz": "f_start", "@f_end_hz": "f_end",
             "@duration_s": "duration", "@setup": "setup", "@mode": "mode"}


def _relocate(err: InputError, sources: dict[str, dict[str, tuple[Path, str]]]) -> InputError:
    """Point an error of check_session (HDF5 paths) at the CSV column or config key it came from."""
    field = err.field or ""
    m = re.fullmatch(r"/runs/([^/]+)/([A-Za-z_]+_(?:FL|FR|RL|RR))", field)
    if m and m.group(1) in sources and m.group(2) in sources[m.group(1)]:
        path, col = sources[m.group(1)][m.group(2)]
        return InputError(err.message, file=path, field=f"column {col!r} ({m.group(2)})",
                          expected=err.expected)
    m = re.fullmatch(r"/runs/([^/]+)(?:/(@\w+))?", field)
    if m and m.group(1) in sources:
        i = list(sources).index(m.group(1))
        key = _RUN_KEYS.get(m.group(2) or "", "file")
        return InputError(err.message, file=err.file, field=f"runs[{i}].{key}", expected=err.expected)
    if field == "/@sample_rate_hz":
        return InputError(err.message, file=err.file, field="sample_rate", expected=err.expected)
    return err


def import_rig(config_path: str | Path, output: str | Path, *, force: bool = False,
               plots: Path | None = None) -> dict:
    """``inerter rig import``: read the exports, validate, write ``inerter-rig/1``.

    ``plots`` (a folder) receives one PNG of the imported channels per run.

    Returns
    -------
    dict
        The report: output, schema, vehicle, sample rate, setups and per-run attributes with the
        measured peak post displacement [mm] beside the declared amplitude.
    """
    session, text, inputs = import_session(config_path)
    report = {"ok": True, "output": str(output), "schema": SCHEMA, **session_summary(session)}
    for (rid, run), path in zip(session.runs.items(), inputs[1:], strict=True):
        report["runs"][rid]["file"] = str(path)
        report["runs"][rid]["actuator_peak_mm"] = \
            (np.abs(run.signals["actuator_disp"]).max(axis=1) * 1e3).round(4).tolist()
    write_rig(output, session, force=force, config_text=text, config_path=config_path, inputs=inputs,
              summary=json.dumps(report), check=False)
    if plots is not None:
        report["plots"] = [str(p) for p in plot_runs(session, plots)]
    return report


def plot_runs(session: RigSession, folder: Path) -> list[Path]:
    """One PNG per run: the six channel quantities against time, four corners each (Agg)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    out = []
    for rid, run in session.runs.items():
        t = session.time(rid)
        fig, axes = plt.subplots(len(CHANNELS), 1, figsize=(9, 11), sharex=True)
        for ax, (q, unit) in zip(axes, CHANNELS.items(), strict=True):
            for i, c in enumerate(CORNERS):
                ax.plot(t, run.signals[q][i], lw=0.5, label=c)
            ax.set_ylabel(f"{q} [{unit}]", fontsize=8)
        axes[0].legend(ncol=4, fontsize=7, loc="upper right")
        axes[0].set_title(f"{rid}: {run.mode} {run.amplitude_m * 1e3:g} mm, {run.f_start_hz:g}-"
                          f"{run.f_end_hz:g} Hz, setup {run.setup}")
        axes[-1].set_xlabel("time [s]")
        fig.tight_layout()
        path = folder / f"{rid}.png"
        fig.savefig(path, dpi=90)
        plt.close(fig)
        out.append(path)
    return out


__all__ = ["ChannelMap", "CsvLayout", "import_rig", "import_session", "plot_runs", "read_csv_columns"]
