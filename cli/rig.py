"""``inerter rig ...``: four-post rig data.  Each subcommand lives in its own module, listed here."""

from __future__ import annotations

import importlib

import typer

app = typer.Typer(help="Four-post rig sessions (inerter-rig/1): import rig exports, simulate a virtual rig.",
                  no_args_is_help=True, add_completion=False)

# (module, function, command name); a new rig command adds one line here.
_COMMANDS = [
    ("cli.rig_import", "rig_import", "import"),
    ("cli.rig_simulate", "simulate", "simulate"),
]

for _mod, _attr, _name in _COMMANDS:
    try:
        _module = importlib.import_module(_mod)
    except ModuleNotFoundError as _exc:      # a command whose module has not landed yet
        if _exc.name != _mod:
            raise
        continue
    app.command(_name)(getattr(_module, _attr))
