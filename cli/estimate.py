"""``inerter estimate [CONFIG] RIG.h5... -o PARAMS.h5``: rig data -> estimated parameter sets."""

from __future__ import annotations

from pathlib import Path
from typing import Optional

import typer

from cli.common import FORCE, JSON, OUTPUT, PLOTS, check_output, plots_dir, print_table, run


def estimate(
    files: list[Path] = typer.Argument(..., help="[CONFIG.yaml] then one or more inerter-rig/1 files."),
    output: Path = OUTPUT,
    layout: Optional[str] = typer.Option(
        None, "--layout", help="Network layout or expression (default type2 without a config)."
    ),
    tyre: Optional[str] = typer.Option(None, "--tyre", help="Tyre fit: linear or exponential."),
    json_: bool = JSON,
    plots: Optional[Path] = PLOTS,
    force: bool = FORCE,
) -> None:
    """Estimate masses, suspension networks, tyres and inertias from four-post rig runs."""
    from inerter.solver.estimation.command import run_estimate

    check_output(output, force)

    def render(rep: dict) -> None:
        rows = [
            [
                p["axle"],
                p["setup"],
                p["name"],
                p["value"],
                p["unit"],
                "-" if p["stderr"] is None else p["stderr"],
                ",".join(p["flags"]) or "",
            ]
            for p in rep["parameters"]
        ]
        print_table(
            rows, ["axle", "setup", "name", "value", "unit", "stderr", "flags"], title="estimated parameters"
        )
        for rid, lo in rep["lifted_off"].items():
            typer.echo(
                f"lift-off: run {rid} ({', '.join(lo['corners'])}, {lo['freq_range_hz'][0]:.1f}-"
                f"{lo['freq_range_hz'][1]:.1f} Hz) not fitted"
            )
        typer.echo(f"wrote {rep['output']}")

    run(
        lambda: run_estimate(files, output, layout=layout, tyre=tyre, force=force, plots=plots_dir(plots)),
        json_=json_,
        render=render,
    )
