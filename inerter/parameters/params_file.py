"""The ``inerter-params/1`` artefact: estimated car parameter sets and their evidence.

Layout (HDF5, SI)::

    /                  attrs: schema, provenance (write_artefact), summary (estimate report JSON),
                              default_setup
    /car               the default setup's CarParameters tree (inerter.parameters.car)
    /setups/<id>/car   one CarParameters tree per setup; attrs inerter_fitted, network
    /parameters        table, one row per estimated parameter: name, axle, setup, stage, unit,
                       flags (JSON list), source_runs (JSON list) as strings; value, stderr,
                       rel_stderr as float (NaN where none)
    /fits/<i>          one network fit: attrs axle, setup, stage, network, runs (JSON); datasets
                       free (names), value, stderr, corr (n, n), residual
    /frf/<run>         per run: freq [Hz]; channels/<q> and derived/<name> complex FRFs against
                       the FL actuator; coherence/<q>; weights/<name> (inverse relative variance)
    /tyre/<axle>       measured k_t vs deflection amplitude and c_t vs rate amplitude

Readers for validate, lts and optimise: :func:`read_params` (everything) and
:func:`load_car` (one CarParameters).
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from inerter.artefact.io import read_artefact, read_tree, write_artefact, write_tree
from inerter.errors import InputError
from inerter.parameters.car import CarParameters

SCHEMA = "inerter-params/1"
_STR_COLS = ("name", "axle", "setup", "stage", "unit")
_NUM_COLS = ("value", "stderr", "rel_stderr")


@dataclass
class ParamsFile:
    """Contents of an inerter-params/1 file."""

    cars: dict  # setup -> CarParameters
    default_setup: str
    parameters: list  # entries as in the estimate report
    summary: dict = field(default_factory=dict)
    frf: dict = field(default_factory=dict)

    @property
    def car(self) -> CarParameters:
        """The default setup's car."""
        return self.cars[self.default_setup]

    def parameter(self, name: str, axle: str, setup: str | None = None) -> dict:
        """One estimate entry (``setup=None``: the default setup's or a setup-independent one)."""
        want = (setup or self.default_setup, "all")
        hits = [p for p in self.parameters if p["name"] == name and p["axle"] == axle and p["setup"] in want]
        if not hits:
            raise InputError(f"no estimate of {name!r} for {axle!r}", field="parameters")
        return hits[0]


def _table(entries: list) -> dict:
    out = {c: np.array([str(e[c]) for e in entries]) for c in _STR_COLS}
    for c in _NUM_COLS:
        out[c] = np.array([np.nan if e.get(c) is None else float(e[c]) for e in entries])
    out["flags"] = np.array([json.dumps(list(e.get("flags", []))) for e in entries])
    out["source_runs"] = np.array([json.dumps(list(e.get("source_runs", []))) for e in entries])
    return out


def _untable(t: dict) -> list:
    n = len(t["name"]) if "name" in t else 0
    rows = []
    for i in range(n):
        r = {c: str(t[c][i]) for c in _STR_COLS}
        for c in _NUM_COLS:
            v = float(t[c][i])
            r[c] = None if np.isnan(v) else v
        r["flags"] = json.loads(str(t["flags"][i]))
        r["source_runs"] = json.loads(str(t["source_runs"][i]))
        rows.append(r)
    return rows


def write_params(
    path,
    result,
    *,
    summary_json: str,
    default_setup: str | None = None,
    config_text=None,
    config_path=None,
    inputs=(),
    seeds=None,
    force: bool = False,
) -> Path:
    """Write an estimate result as inerter-params/1.

    Parameters
    ----------
    path : path
    result : EstimateResult
        From :func:`inerter.solver.estimation.pipeline.estimate`.
    summary_json : str
        The CLI report as JSON (root attr ``summary``).
    default_setup : str, optional
        Setup stored as ``/car`` (default: the first setup with inerters that has a car, else the
        first with a car).
    """
    cars = {k: v for k, v in result.cars.items() if v is not None}
    if not cars:
        from inerter.errors import AnalysisError

        raise AnalysisError(
            "no setup has a complete car parameter set (missing pitch/roll runs or usable runs)"
        )
    if default_setup is None:
        fitted = [s for s in cars if result.report["setups"][s]["inerter_fitted"]]
        default_setup = (fitted or list(cars))[0]
    elif default_setup not in cars:
        raise InputError(
            f"unknown or incomplete setup {default_setup!r}",
            field="default_setup",
            expected="one of " + ", ".join(cars),
        )

    def fill(h5):
        h5.attrs["summary"] = summary_json
        h5.attrs["default_setup"] = default_setup
        write_tree(h5.create_group("car"), cars[default_setup].to_tree())
        sg = h5.create_group("setups")
        for sid, car in cars.items():
            g = sg.create_group(sid)
            g.attrs["inerter_fitted"] = bool(result.report["setups"][sid]["inerter_fitted"])
            g.attrs["network"] = result.report["setups"][sid]["network"]
            write_tree(g.create_group("car"), car.to_tree())
        write_tree(h5.create_group("parameters"), _table(result.report["parameters"]))
        fg = h5.create_group("fits")
        for i, f in enumerate(result.fits):
            g = fg.create_group(f"{i:03d}")
            for k in ("axle", "setup", "network"):
                g.attrs[k] = str(f[k])
            g.attrs["stage"] = str(f["stage"])
            g.attrs["runs"] = json.dumps(f["runs"])
            g.create_dataset(
                "free", data=np.array(f["free"], dtype=object), dtype=__import__("h5py").string_dtype()
            )
            g.create_dataset("value", data=np.array([f["values"][n] for n in f["free"]]))
            g.create_dataset("stderr", data=np.array([f["stderr"][n] for n in f["free"]]))
            g.create_dataset("corr", data=np.asarray(f["corr"], float))
            if f.get("residual") is not None:
                g.create_dataset("residual", data=np.asarray(f["residual"], float), compression="gzip")
        rg = h5.create_group("frf")
        for fr in result.frfs:
            write_tree(
                rg.create_group(fr.run_id),
                {
                    "freq": fr.freq,
                    "channels": fr.channels,
                    "coherence": fr.coherence,
                    "derived": {k: v for k, v in fr.derived.items()},
                    "weights": fr.weights,
                    "n_independent": fr.n_independent,
                },
                compression="gzip",
            )
            rg[fr.run_id].attrs.update({"setup": fr.setup, "mode": fr.mode, "amplitude_m": fr.amplitude})
        write_tree(h5.create_group("tyre"), result.tyre_data)

    return write_artefact(
        path,
        SCHEMA,
        fill,
        config_text=config_text,
        config_path=config_path,
        inputs=inputs,
        seeds=seeds,
        force=force,
    )


def read_params(path, *, frf: bool = False) -> ParamsFile:
    """Read an inerter-params/1 file.

    Parameters
    ----------
    path : path
    frf : bool
        Also load the per-run FRFs (``/frf``).
    """
    with read_artefact(path, SCHEMA) as h5:
        if "car" not in h5:
            raise InputError("missing group", file=path, field="/car", expected="a CarParameters tree")
        default = h5.attrs.get("default_setup", "default")
        default = default.decode() if isinstance(default, bytes) else str(default)
        cars = {}
        if "setups" in h5:
            for sid, g in h5["setups"].items():
                cars[sid] = CarParameters.from_tree(read_tree(g["car"]), file=path)
        cars.setdefault(default, CarParameters.from_tree(read_tree(h5["car"]), file=path))
        params = _untable(read_tree(h5["parameters"])) if "parameters" in h5 else []
        raw = h5.attrs.get("summary", "{}")
        summary = json.loads(raw.decode() if isinstance(raw, bytes) else raw or "{}")
        frfs = {rid: read_tree(g) for rid, g in h5["frf"].items()} if (frf and "frf" in h5) else {}
    return ParamsFile(cars=cars, default_setup=default, parameters=params, summary=summary, frf=frfs)


def load_car(path, setup: str | None = None) -> CarParameters:
    """The CarParameters of one setup (default: the file's default setup)."""
    pf = read_params(path)
    sid = setup or pf.default_setup
    if sid not in pf.cars:
        raise InputError(
            f"no setup {sid!r}", file=path, field="/setups", expected="one of " + ", ".join(pf.cars)
        )
    return pf.cars[sid]
