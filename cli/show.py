"""``inerter show FILE.h5``: summarise any artefact."""

from __future__ import annotations

from pathlib import Path

import typer

from cli.common import JSON, run
from inerter.artefact.show import summarise


def show(file: Path = typer.Argument(..., help="An inerter HDF5 artefact."), json_: bool = JSON) -> None:
    """Summarise an artefact: schema, provenance, summary and datasets."""

    def render(rep: dict) -> None:
        p = rep["provenance"]
        typer.echo(f"{rep['file']}: {p['schema']} (inerter {p['inerter_version']}, {p['created_utc']})")
        typer.echo(f"  command: {p['command']}")
        if p["config_sha256"]:
            typer.echo(f"  config sha256: {p['config_sha256']}")
        for path, sha in p["inputs"].items():
            typer.echo(f"  input {path}: {sha[:16]}")
        if p["seeds"]:
            typer.echo(f"  seeds: {p['seeds']}")
        for k, v in (rep.get("summary") or {}).items():
            if not isinstance(v, (dict, list)):
                typer.echo(f"  {k}: {v}")
        typer.echo(f"  {len(rep['datasets'])} datasets in {len(rep['groups'])} groups")

    run(lambda: summarise(file), json_=json_, render=render)
