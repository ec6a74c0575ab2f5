"""``inerter rig import CONFIG -o OUT.h5``: a rig's CSV exports + YAML channel map -> inerter-rig/1."""

from __future__ import annotations

from pathlib import Path
from typing import Optional

import typer

from cli.common import FORCE, JSON, OUTPUT, PLOTS, check_output, plots_dir, print_table, run
from inerter.rig.importer import import_rig


def rig_import(config: Path = typer.Argument(..., help="Import config (YAML channel map, runs, static data; "
                                                       "see docs/rig-format.md).", dir_okay=False),
               output: Path = OUTPUT, force: bool = FORCE, json_: bool = JSON,
               plots: Optional[Path] = PLOTS) -> None:
    """Convert a rig's text/CSV exports (one file per run) into an inerter-rig/1 session file."""
    check_output(output, force)

    def render(rep: dict) -> None:
        typer.echo(f"{rep['output']}: {rep['schema']}, {rep['vehicle']}, {rep['sample_rate_hz']:g} Hz, "
                   f"{rep['n_runs']} runs")
        rows = [[rid, r["mode"], r["setup"], r["amplitude_mm"], f"{r['f_start_hz']:g}-{r['f_end_hz']:g}",
                 r["n_samples"], max(r["actuator_peak_mm"])] for rid, r in rep["runs"].items()]
        print_table(rows, ["run", "mode", "setup", "amplitude [mm]", "band [Hz]", "samples",
                           "post peak [mm]"])

    run(lambda: import_rig(config, output, force=force, plots=plots_dir(plots)), json_=json_, render=render)
