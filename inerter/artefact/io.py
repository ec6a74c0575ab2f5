"""Atomic HDF5 artefacts with provenance, and schema-checked readers.

Every artefact's root carries the attributes ``schema``, ``inerter_version``,
``created_utc``, ``command``, ``config_text``, ``config_sha256``, ``inputs``
(JSON: path -> sha256) and ``seeds`` (JSON).  A writer fills the file through
a callback; the file is written to a temporary name in the same folder and
renamed into place only when the callback succeeded, so a failure leaves no
partial artefact.
"""

from __future__ import annotations

import contextlib
import datetime as _dt
import hashlib
import json
import os
import shlex
import sys
import tempfile
from collections.abc import Callable, Iterable, Iterator
from pathlib import Path

import h5py
import numpy as np

from inerter import __version__
from inerter.errors import InputError

#: Schemas this version of inerter writes and reads (name -> one-line description).
SCHEMAS: dict[str, str] = {
    "inerter-rig/1": "four-post rig session (docs/rig-format.md)",
    "inerter-params/1": "estimated parameter set: the model later stages load",
    "inerter-validation/1": "model vs measurement FRF comparison",
    "inerter-refined/1": "refined parameter set with the effects added",
    "inerter-lap/1": "lap-time simulation result",
    "inerter-pareto/1": "Pareto sets of the setup optimisation",
    "inerter-decision/1": "setup chosen by lap time from the Pareto sets",
    "inerter-sdof/1": "SDOF inerter study (chapter 3)",
}


def register_schema(name: str, description: str) -> None:
    """Add a schema name that readers accept."""
    SCHEMAS[name] = description


def file_sha256(path: str | Path) -> str:
    """sha256 of a file's bytes."""
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        for chunk in iter(lambda: fh.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()


def write_artefact(path: str | Path, schema: str, fill: Callable[[h5py.File], None], *,
                   config_text: str | None = None, config_path: str | Path | None = None,
                   inputs: Iterable[str | Path] = (), seeds: dict | None = None,
                   force: bool = False, command: list[str] | None = None,
                   extra_attrs: dict | None = None) -> Path:
    """Write an artefact atomically.

    Parameters
    ----------
    path : path
        Destination.  An existing file is an error unless ``force``.
    schema : str
        A name from :data:`SCHEMAS`.
    fill : callable
        ``fill(h5file)`` writes the payload.
    config_text, config_path : optional
        The config the stage ran with (text stored verbatim, with its sha256).
    inputs : paths
        Input files; their sha256 are recorded.
    seeds : dict
        Seeds used (JSON-serialisable).
    force : bool
        Overwrite an existing file.
    command : list of str
        The command line (default ``sys.argv``).

    Returns
    -------
    Path
        The written path.
    """
    if schema not in SCHEMAS:
        raise ValueError(f"unknown schema {schema!r}")
    out = Path(path)
    if out.exists() and not force:
        raise InputError("output exists; pass --force to overwrite", file=out)
    if out.parent and not out.parent.exists():
        out.parent.mkdir(parents=True, exist_ok=True)
    cmd = command if command is not None else sys.argv
    fd, tmp = tempfile.mkstemp(prefix=f".{out.name}.", suffix=".tmp", dir=out.parent or ".")
    os.close(fd)
    try:
        with h5py.File(tmp, "w") as h5:
            a = h5.attrs
            a["schema"] = schema
            a["inerter_version"] = __version__
            a["created_utc"] = _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds")
            a["command"] = " ".join(shlex.quote(str(c)) for c in cmd)
            text = config_text or ""
            a["config_text"] = text
            a["config_path"] = "" if config_path is None else str(config_path)
            a["config_sha256"] = hashlib.sha256(text.encode()).hexdigest() if text else ""
            a["inputs"] = json.dumps({str(p): file_sha256(p) for p in inputs})
            a["seeds"] = json.dumps(seeds or {})
            for k, v in (extra_attrs or {}).items():
                a[k] = v
            fill(h5)
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)  # mkstemp creates 0600; give the file the usual permissions
        os.replace(tmp, out)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise
    return out


@contextlib.contextmanager
def read_artefact(path: str | Path, schema: str | tuple[str, ...] | None = None) -> Iterator[h5py.File]:
    """Open an artefact read-only after checking its schema.

    Parameters
    ----------
    path : path
        The file.
    schema : str or tuple of str, optional
        Accepted schema(s); ``None`` accepts any schema inerter knows.
    """
    p = Path(path)
    if not p.exists():
        raise InputError("file not found", file=p)
    try:
        h5 = h5py.File(p, "r")
    except OSError:
        raise InputError("not an HDF5 file", file=p) from None
    try:
        found = h5.attrs.get("schema")
        if isinstance(found, bytes):
            found = found.decode()
        if found is None:
            raise InputError("no schema attribute", file=p, field="schema", expected="an inerter artefact")
        wanted = (schema,) if isinstance(schema, str) else schema
        if found not in SCHEMAS:
            raise InputError(f"unknown schema {found!r}", file=p, field="schema",
                             expected="one of " + ", ".join(sorted(SCHEMAS)))
        if wanted is not None and found not in wanted:
            raise InputError(f"schema is {found!r}", file=p, field="schema", expected=" or ".join(wanted))
        yield h5
    finally:
        h5.close()


# -- plain-data (de)serialisation: nested dicts of arrays, numbers, strings --------
def write_tree(group: h5py.Group, data: dict, compression: str | None = "gzip") -> None:
    """Store a nested dict: dicts become groups, arrays datasets, scalars/strings attrs."""
    for key, val in data.items():
        key = str(key)
        if isinstance(val, dict):
            write_tree(group.require_group(key), val, compression)
        elif isinstance(val, np.ndarray) and val.ndim > 0:
            packable = compression and val.size > 64 and val.dtype != object
            kw = {"compression": compression} if packable else {}
            if val.dtype.kind == "U":
                group.create_dataset(key, data=val.astype(h5py.string_dtype()))
            else:
                group.create_dataset(key, data=val, **kw)
        elif isinstance(val, (list, tuple)):
            arr = np.asarray(val)
            if arr.dtype.kind in "U":
                group.create_dataset(key, data=arr.astype(object), dtype=h5py.string_dtype())
            elif arr.dtype.kind in "fciub":
                group.create_dataset(key, data=arr)
            else:
                group.attrs[key] = json.dumps(val)
        elif val is None:
            group.attrs[key] = "null"
        else:
            group.attrs[key] = val


def read_tree(group: h5py.Group) -> dict:
    """Inverse of :func:`write_tree` (strings decoded, arrays loaded)."""
    out: dict = {}
    for key, val in group.attrs.items():
        if isinstance(val, bytes):
            val = val.decode()
        if isinstance(val, np.generic):
            val = val.item()
        out[key] = None if (isinstance(val, str) and val == "null") else val
    for key, item in group.items():
        if isinstance(item, h5py.Group):
            out[key] = read_tree(item)
        else:
            arr = item[()]
            if item.dtype.kind == "O" or h5py.check_string_dtype(item.dtype) is not None:
                arr = np.array([x.decode() if isinstance(x, bytes) else x for x in np.ravel(arr)])
            out[key] = arr
    return out


def provenance(h5: h5py.File) -> dict:
    """The provenance attributes of an open artefact as a dict."""
    a = h5.attrs
    get = lambda k, d="": (a.get(k, d).decode() if isinstance(a.get(k, d), bytes) else a.get(k, d))  # noqa: E731
    return {
        "schema": get("schema"),
        "inerter_version": get("inerter_version"),
        "created_utc": get("created_utc"),
        "command": get("command"),
        "config_sha256": get("config_sha256"),
        "inputs": json.loads(get("inputs", "{}") or "{}"),
        "seeds": json.loads(get("seeds", "{}") or "{}"),
    }
