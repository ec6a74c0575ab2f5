"""``inerter rig simulate CONFIG -o OUT.h5``: the virtual four-post rig."""

from __future__ import annotations

from pathlib import Path
from typing import Optional

import typer

from cli.common import FORCE, JSON, OUTPUT, SEED, check_output, check_seed, run


def simulate(
    config: Path = typer.Argument(..., help="Virtual rig session YAML (configs/rig/*.yaml)."),
    output: Path = OUTPUT,
    seed: Optional[int] = SEED,
    json_: bool = JSON,
    force: bool = FORCE,
) -> None:
    """Simulate a rig session (static tests and swept-sine runs) and write inerter-rig/1."""
    from inerter.rig.virtual_command import run_simulate

    check_output(output, force)
    check_seed(seed)

    def render(rep: dict) -> None:
        typer.echo(f"{rep['n_runs']} runs at {rep['sample_rate_hz']:g} Hz -> {rep['output']}")
        for rid, lo in rep["liftoff"].items():
            typer.echo(f"  {rid}: min pad load / static {min(lo['min_pad_ratio']):.2f}")

    run(lambda: run_simulate(config, output, seed=seed, force=force), json_=json_, render=render)
