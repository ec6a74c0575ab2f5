"""``inerter decide CONFIG PARETO.h5 -o DECISION.h5``: choose the setup by lap time (section 7.5.3)."""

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


def _fmt(t):
    if t is None:
        return "failed"
    m, s = divmod(t, 60.0)
    return f"{int(m)}'{s:06.3f}" if m else f"{s:.3f}"


def render(rep: dict) -> None:
    lays = list(rep["layouts"])
    n = max(len(rep["layouts"][k]["candidates"]) for k in lays)
    rows = []
    for i in range(n):
        row = [i + 1]
        for k in lays:
            c = rep["layouts"][k]["candidates"]
            row.append(_fmt(c[i]["lap_time_s"]) if i < len(c) else "")
        rows.append(row)
    print_table(rows, ["solution point"] + lays, title=f"Lap times ({rep['method']}), cf. Table 7-11")
    for k in lays:
        ch = rep["layouts"][k]["chosen"]
        if ch:
            vs = ", ".join(f"{n}={v:.4g}" for n, v in ch["variables"].items())
            typer.echo(f"{k}: point {ch['point']} fastest, {_fmt(ch['lap_time_s'])} ({vs})")
        lay = rep["layouts"][k]
        if lay.get("ranking_resolved") is False:
            typer.echo(
                f"  note: point {ch['point']} leads by {lay['chosen_margin_s'] * 1e3:.0f} ms, but a "
                f"candidate's two chain laps differ by up to {lay['path_noise_s'] * 1e3:.0f} ms: the "
                "ranking is within the solver's path noise"
            )
        spread = lay.get("lap_time_spread_s")
        if spread is not None and spread < 1e-3:
            typer.echo(
                f"  note: the {k} candidates' laps differ by {spread:.1e} s: the {rep['method']} lap "
                "does not respond to this setup (qss is quasi-static; use mloa)"
            )
    g = rep["inerter_gain_s"]
    if g is not None:
        typer.echo(
            f"lap-time gain of inerters: {g:+.3f} s (positive = inerters faster; thesis ~0.7 s on Bahrain)"
        )
        if rep.get("inerter_gain_resolved") is False:
            typer.echo("  note: the gain is within the laps' path noise (see the notes above)")


def decide(
    config: Path = typer.Argument(..., help="Decide stage config (configs/decide/*.yaml).", dir_okay=False),
    pareto: Path = typer.Argument(..., help="inerter-pareto/1 file from `inerter optimise`.", dir_okay=False),
    output: Path = OUTPUT,
    json_: bool = JSON,
    plots: Optional[Path] = PLOTS,
    workers: Optional[int] = WORKERS,
    scheduler: Optional[str] = SCHEDULER,
    resume: bool = RESUME,
    force: bool = FORCE,
) -> None:
    """Cluster each Pareto set, run the lap-time simulation for each setup, choose the fastest."""
    from inerter.objectives.decide import run_decide

    check_output(output, force)
    run(
        lambda: run_decide(
            config,
            pareto,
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
