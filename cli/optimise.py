"""``inerter optimise CONFIG --params PARAMS.h5 -o PARETO.h5``: setup optimisation (chapter 7)."""

from __future__ import annotations

from pathlib import Path
from typing import Optional

import typer

from cli.common import (
    FORCE,
    JSON,
    OUTPUT,
    PLOTS,
    RESUME,
    SCHEDULER,
    WORKERS,
    check_output,
    plots_dir,
    print_table,
    run,
)


def render(rep: dict) -> None:
    typer.echo(
        f"Pareto sets written to {rep['output']} ({rep['wall_time_s']:.1f} s); "
        f"objectives {', '.join(rep['objectives'])}"
    )
    ref = rep["thesis_table_7_3_pct"]
    for lay, d in rep["layouts"].items():
        rows = []
        for name, a in d["surrogate_accuracy"].items():
            e = d["pareto_surrogate_error"][name]
            t = ref.get(name, ["-", "-"])
            rows.append([name, a["mean_pct"], a["max_pct"], t[0], t[1], e["mean_pct"], e["max_pct"]])
        print_table(
            rows,
            [
                "objective",
                "val. mean %",
                "val. max %",
                "thesis mean %",
                "thesis max %",
                "Pareto mean %",
                "Pareto max %",
            ],
            title=f"{lay}: {d['n_pareto']} Pareto points, variables {', '.join(d['variables'])}",
        )
        fails = d["failed_evaluations"]
        if any(fails.values()):
            typer.echo(f"  failed evaluations: {fails}")


def optimise(
    config: Path = typer.Argument(
        ..., help="Optimise stage config (configs/optimise/*.yaml).", dir_okay=False
    ),
    params: Path = typer.Option(
        ..., "--params", help="inerter-params/1 file (estimate or refine).", dir_okay=False
    ),
    output: Path = OUTPUT,
    json_: bool = JSON,
    plots: Optional[Path] = PLOTS,
    workers: Optional[int] = WORKERS,
    scheduler: Optional[str] = SCHEDULER,
    resume: bool = RESUME,
    force: bool = FORCE,
) -> None:
    """Kriging + NSGA-II + SQP optimisation of dampers and inerters, conventional and with inerters."""
    from inerter.objectives.optimise import run_optimise

    check_output(output, force)
    run(
        lambda: run_optimise(
            config,
            params,
            output,
            workers=workers,
            scheduler=scheduler,
            resume=resume,
            force=force,
            plots=plots_dir(plots),
        ),
        json_=json_,
        render=render,
    )
