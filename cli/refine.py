"""``inerter refine [CONFIG] RIG.h5... -o REFINED.h5``: add the effects the rig data ask for."""

from __future__ import annotations

from pathlib import Path
from typing import Optional

import typer

from cli.common import FORCE, JSON, OUTPUT, PLOTS, check_output, plots_dir, print_table, run


def refine(
    files: list[Path] = typer.Argument(..., help="[CONFIG.yaml] then one or more inerter-rig/1 files."),
    output: Path = OUTPUT,
    layout: Optional[str] = typer.Option(None, "--layout", help="Declared network layout or expression."),
    tyre: Optional[str] = typer.Option(None, "--tyre", help="Declared tyre: linear or exponential."),
    json_: bool = JSON,
    plots: Optional[Path] = PLOTS,
    force: bool = FORCE,
) -> None:
    """Fit the declared model, diagnose its residuals, add effects while held-out errors fall."""
    from inerter.solver.refine.command import run_refine

    check_output(output, force)

    def render(rep: dict) -> None:
        for h in rep["effects"]:
            typer.echo(
                f"added {h['effect']} ({h['meaning']}): held-out error {h['held_out_before']:.2f} % -> "
                f"{h['held_out_after']:.2f} %; evidence {h['evidence']}"
            )
            rows = [
                [k, v["value"], "-" if v["stderr"] is None else v["stderr"]]
                for k, v in h["parameters"].items()
            ]
            print_table(rows, ["parameter", "value", "stderr"], title=h["effect"])
        if not rep["effects"]:
            typer.echo("no effect lowers the held-out error clearly: the declared model stays")
        rows = [
            [
                lab,
                sum(rep["table_before"][lab].values()) / len(rep["table_before"][lab]),
                sum(rep["table_after"][lab].values()) / len(rep["table_after"][lab]),
            ]
            for lab in rep["table_before"]
        ]
        print_table(rows, ["channel", "before [%]", "after [%]"], title="in-sample error (mean over runs)")
        typer.echo(f"held-out error: {rep['error_before']:.2f} % -> {rep['error_after']:.2f} %")
        for u in rep["unexplained"]:
            typer.echo(f"unexplained residual: {u['where']} ({u['error']:.2f} % vs noise {u['noise']:.2f} %)")
        typer.echo(f"wrote {rep['output']}")

    run(
        lambda: run_refine(files, output, layout=layout, tyre=tyre, force=force, plots=plots_dir(plots)),
        json_=json_,
        render=render,
    )
