"""``inerter lts CONFIG -o LAP.h5``: lap-time simulation (QSS or MLOA) of a car on a track."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Optional

import typer

from cli.common import FORCE, JSON, OUTPUT, PLOTS, SEED, check_output, check_seed, plots_dir, print_table, run


def lts(
    config: Path = typer.Argument(..., help="lts stage config (configs/lts/*.yaml).", dir_okay=False),
    output: Path = OUTPUT,
    params: Optional[Path] = typer.Option(
        None, "--params", help="Ride parameter set (inerter-params/1).", dir_okay=False
    ),
    method: Optional[str] = typer.Option(None, "--method", help="qss or mloa (overrides the config)."),
    track: Optional[Path] = typer.Option(
        None, "--track", help="Track file (overrides the config).", dir_okay=False
    ),
    car: Optional[Path] = typer.Option(
        None, "--car", help="Car config (overrides the config).", dir_okay=False
    ),
    line: Optional[Path] = typer.Option(
        None, "--line", help="Racing line CSV (overrides the config).", dir_okay=False
    ),
    json_: bool = JSON,
    plots: Optional[Path] = PLOTS,
    force: bool = FORCE,
    seed: Optional[int] = SEED,
) -> None:
    """Simulate a lap; write the inerter-lap/1 artefact (lap and sector times, all histories)."""
    check_output(output, force)
    check_seed(seed)

    def body() -> dict:
        from inerter import progress
        from inerter.solver.ocp.lap import run_lts

        with progress.progress("lap-time simulation", total=None):
            return run_lts(
                config,
                output=output,
                params=params,
                method=method,
                track=track,
                car=car,
                line=line,
                plots=plots_dir(plots),
                force=force,
                seed=seed,
                progress=progress.enabled(),
            )

    def render(rep: dict) -> None:
        rows = [["lap", f"{rep['lap_time_s']:.3f}"]]
        rows += [[f"sector {i + 1}", f"{t:.3f}"] for i, t in enumerate(rep["sector_times_s"])]
        print_table(
            rows, ["", "time [s]"], title=f"{rep['method']}: {rep['car']} on {Path(rep['line']).stem}"
        )
        typer.echo(
            f"converged: {rep['converged']}  solve time {rep['solve_time_s']:.2f} s  -> {rep['output']}"
        )
        modes = rep.get("tyre_load_peaks_hz")
        if modes:   # fig. 6-33 (MLOA laps): front / rear, "-" where there is no peak

            def pair(x):
                return " / ".join("-" if v is None or not math.isfinite(v) else f"{v:.1f}" for v in x)

            lin, spec = modes["linearised"], modes["spectrum"]
            typer.echo(f"tyre-load modes [Hz, front / rear]: hub {pair(lin['hub'])} (linearised at the "
                       f"lap's states), {pair(lin['hub_full'])} (full car, both roads); load spectrum: "
                       f"body {pair(spec['body'])}, hub {pair(spec['hub'])}")

    run(body, json_=json_, render=render)
