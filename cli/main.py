"""The ``inerter`` typer app.  Each subcommand lives in its own module; this file only wires them."""

from __future__ import annotations

import importlib

import typer

from inerter import __version__

app = typer.Typer(help="inerter: racing-car suspensions with inerters, from rig data to lap time.",
                  no_args_is_help=True, add_completion=False, pretty_exceptions_enable=False)

# (module, attribute, name): plain commands; sub-apps are typer.Typer objects.
_COMMANDS = [
    ("cli.show", "show", "show"),
    ("cli.sdof", "sdof", "sdof"),
    ("cli.optimise", "optimise", "optimise"),
    ("cli.decide", "decide", "decide"),
    ("cli.estimate", "estimate", "estimate"),
    ("cli.validate", "validate", "validate"),
    ("cli.refine", "refine", "refine"),
    ("cli.lts", "lts", "lts"),
]
_SUBAPPS: list[tuple[str, str, str]] = [
    ("cli.design", "app", "design"),
    ("cli.rig", "app", "rig"),
]


def _wire() -> None:
    for mod, attr, name in _COMMANDS:
        app.command(name)(getattr(importlib.import_module(mod), attr))
    for mod, attr, name in _SUBAPPS:
        app.add_typer(getattr(importlib.import_module(mod), attr), name=name)


@app.callback(invoke_without_command=True)
def _root(version: bool = typer.Option(False, "--version", help="Print the version and exit.")) -> None:
    if version:
        typer.echo(__version__)
        raise typer.Exit(0)


_wire()


def main() -> None:
    """Console-script entry point."""
    app()


if __name__ == "__main__":
    main()
