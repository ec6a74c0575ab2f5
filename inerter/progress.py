"""Progress reporting (rich, on stderr) for work that takes more than a couple of seconds."""

from __future__ import annotations

import contextlib
import os
from collections.abc import Iterator

from rich.console import Console
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

_console = Console(stderr=True)


def enabled() -> bool:
    """Progress is shown unless INERTER_NO_PROGRESS is set (tests set it)."""
    return not os.environ.get("INERTER_NO_PROGRESS")


class _Task:
    def __init__(self, progress: Progress | None, task_id):
        self._p, self._id = progress, task_id

    def advance(self, n: float = 1.0, **fields) -> None:
        if self._p is not None:
            self._p.update(self._id, advance=n, **fields)

    def update(self, **kw) -> None:
        if self._p is not None:
            self._p.update(self._id, **kw)


def null_task() -> _Task:
    """A task that shows nothing (a solve whose progress another bar reports, or none)."""
    return _Task(None, None)


@contextlib.contextmanager
def progress(description: str, total: float | None = None) -> Iterator[_Task]:
    """Context manager yielding a task with ``advance()`` and ``update(description=...)``."""
    if not enabled():
        yield null_task()
        return
    cols = [TextColumn("[bold]{task.description}"), BarColumn(), MofNCompleteColumn(), TimeElapsedColumn()]
    with Progress(*cols, console=_console, transient=False) as p:
        tid = p.add_task(description, total=total)
        yield _Task(p, tid)


def log(message: str) -> None:
    """A one-line status message on stderr."""
    if enabled():
        _console.print(message)
