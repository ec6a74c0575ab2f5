"""``inerter validate PARAMS.h5 RIG.h5... -o VALIDATION.h5``: model vs measurement FRFs."""

from __future__ import annotations

from pathlib import Path
from typing import Optional

import typer

from cli.common import FORCE, JSON, OUTPUT, PLOTS, check_output, plots_dir, print_table, run


def render_tables(rep: dict, title: str = "validation errors [%]") -> None:
    """Table 5-21 (full band) and the chosen band, runs as columns."""
    runs = list(rep["runs"])
    for key, sub in (("table_full", "full band"), ("table_band", "{:g}-{:g} Hz".format(*rep["band_hz"]))):
        rows = [[label] + [vals[r] for r in runs] for label, vals in rep[key].items()]
        print_table(rows, ["channel"] + runs, title=f"{title}, {sub}")


def validate(
    params: Path = typer.Argument(..., help="inerter-params/1 file (estimate or refine)."),
    rigs: list[Path] = typer.Argument(..., help="One or more inerter-rig/1 files."),
    output: Path = OUTPUT,
    band: Optional[str] = typer.Option(None, "--band", help="Error band F0,F1 in Hz (default 0.5,20)."),
    json_: bool = JSON,
    plots: Optional[Path] = PLOTS,
    force: bool = FORCE,
) -> None:
    """Simulate the model with each run's measured post inputs and compare FRFs (eq. 5.11, 5.12)."""
    from inerter.solver.validation.command import run_validate

    check_output(output, force)

    def render(rep: dict) -> None:
        render_tables(rep)
        typer.echo(
            f"overall error: {rep['overall_error_full']:.2f} % (full band), "
            f"{rep['overall_error_band']:.2f} % ({rep['band_hz'][0]:g}-{rep['band_hz'][1]:g} Hz)"
        )
        for e in rep["effects_not_simulated"]:
            typer.echo(f"note: refined effect {e} is not part of the ride model; validated without it")
        typer.echo(f"wrote {rep['output']}")

    run(
        lambda: run_validate(params, rigs, output, band=band, force=force, plots=plots_dir(plots)),
        json_=json_,
        render=render,
    )
