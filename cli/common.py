"""Options shared by every subcommand, and the one place reports become output and exit codes.

A command body builds a report (a JSON-serialisable dict) by calling the
library, then hands a zero-argument callable to :func:`run`::

    @app.command()
    def sdof(..., json_: bool = JSON, plots: Optional[Path] = PLOTS):
        run(lambda: library_call(...), json_=json_, render=render_sdof)

:func:`run` prints the report as JSON on stdout (``--json``) or through the
human ``render`` function, turns :class:`InerterError` into one line on stderr
with exit code 2 (bad input) or 1 (analysis failed), and exits 1 when the
report says ``"converged": false`` or ``"ok": false``.
"""

from __future__ import annotations

import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any, Optional

import typer

from inerter.artefact.jsonify import to_json  # re-exported: cli modules import it from here
from inerter.errors import InerterError, InputError

JSON = typer.Option(False, "--json", help="Print a machine-readable JSON summary on stdout.")
FORCE = typer.Option(False, "--force", help="Overwrite the output file if it exists.")
PLOTS = typer.Option(None, "--plots", help="Write PNG plots into this folder.", file_okay=False)
OUTPUT = typer.Option(..., "-o", "--output", help="Output HDF5 artefact.", dir_okay=False)
SEED = typer.Option(None, "--seed", help="Random seed (overrides the config's).")
#: evaluation runner options (optimise, decide): local Dask workers, a running scheduler, resume
WORKERS = typer.Option(None, "--workers", help="Evaluate on a Dask LocalCluster of N worker processes.")
SCHEDULER = typer.Option(None, "--scheduler", help="Address of a running Dask scheduler (tcp://host:8786).")
RESUME = typer.Option(False, "--resume", help="Continue a killed run from OUT.h5.partial.")


def fail(err: InerterError) -> None:
    """Print one error line on stderr and exit with the error's code."""
    typer.echo(f"error: {err}", err=True)
    raise typer.Exit(err.exit_code)


def run(body: Callable[[], dict], *, json_: bool, render: Callable[[dict], None] | None = None) -> dict:
    """Run a command body and turn its report or error into output and an exit code."""
    try:
        report = body()
    except InerterError as err:
        fail(err)
    except KeyboardInterrupt:
        typer.echo("error: interrupted", err=True)
        raise typer.Exit(130) from None
    if json_:
        typer.echo(to_json(report))
    elif render is not None:
        render(report)
    else:
        typer.echo(to_json(report))
    if report.get("converged") is False or report.get("ok") is False:
        raise typer.Exit(1)
    return report


def check_output(path: Path, force: bool) -> None:
    """Refuse an existing output before any work is done (no partial artefact, no wasted run)."""
    if path.exists() and not force:
        fail(InputError("output exists; pass --force to overwrite", file=path))


def check_seed(seed: Optional[int]) -> None:
    """Refuse a negative ``--seed`` (numpy's generators take seeds >= 0) in one line."""
    if seed is not None and seed < 0:
        fail(InputError(f"got {seed}", field="--seed", expected="an integer >= 0"))


def plots_dir(plots: Optional[Path]) -> Optional[Path]:
    """Create the plot folder if asked for; plotting uses the Agg backend."""
    if plots is None:
        return None
    import matplotlib
    matplotlib.use("Agg")
    plots.mkdir(parents=True, exist_ok=True)
    return plots


def print_table(rows: list[list[Any]], header: list[str], title: str | None = None) -> None:
    """A plain table on stdout through rich."""
    from rich.console import Console
    from rich.markup import escape
    from rich.table import Table

    t = Table()
    for h in header:
        t.add_column(escape(h), no_wrap=True)  # "[kg]" would otherwise be read as markup
    for r in rows:
        t.add_row(*[f"{v:.4g}" if isinstance(v, float) else escape(str(v)) for v in r])
    # a pipe or a log file gets a wide console, so tables do not wrap into unreadable columns
    console = Console(width=None if sys.stdout.isatty() else 200)
    if title:   # its own line: a table's title wraps to the table's width ("qss: generic / formula ...")
        console.print(escape(title), style="bold", overflow="fold")
    console.print(t)


def entry_guard() -> None:
    """Keep worker processes (Dask LocalCluster, multiprocessing) from re-running the CLI."""
    sys.setrecursionlimit(max(sys.getrecursionlimit(), 10000))
