"""Summarise any inerter artefact (``inerter show``)."""

from __future__ import annotations

from pathlib import Path

import h5py

from inerter.artefact.io import provenance, read_artefact


def summarise(path: str | Path) -> dict:
    """Provenance plus a listing of groups and datasets (shape, dtype).

    Returns
    -------
    dict
        ``{"file", "provenance", "datasets": {name: {"shape", "dtype"}}, "groups": [...]}``
    """
    with read_artefact(path) as h5:
        report = {"file": str(path), "provenance": provenance(h5), "datasets": {}, "groups": []}

        def visit(name, obj):
            if isinstance(obj, h5py.Dataset):
                report["datasets"][name] = {"shape": list(obj.shape), "dtype": str(obj.dtype)}
            else:
                report["groups"].append(name)

        h5.visititems(visit)
        summary = h5.attrs.get("summary")
        if summary is not None:
            import json
            report["summary"] = json.loads(summary)
    return report
