"""Errors that cross the CLI boundary.

Every error a user can cause is an :class:`InputError` (exit code 2); an
analysis that ran but failed (no convergence, singular fit) is an
:class:`AnalysisError` (exit code 1).  The CLI prints ``str(err)`` as one line,
never a traceback.
"""

from __future__ import annotations

from pathlib import Path


class InerterError(Exception):
    """Base class of the errors the CLI turns into one line and an exit code."""

    exit_code = 1

    def __init__(self, message: str, *, file: str | Path | None = None,
                 field: str | None = None, expected: str | None = None) -> None:
        self.message = message
        self.file = None if file is None else str(file)
        self.field = field
        self.expected = expected
        super().__init__(str(self))

    def __str__(self) -> str:
        parts = []
        if self.file:
            parts.append(self.file)
        if self.field:
            parts.append(self.field)
        head = ": ".join(parts)
        text = f"{head}: {self.message}" if head else self.message
        if self.expected:
            text += f" (expected {self.expected})"
        return text


class InputError(InerterError):
    """Bad input: a config key, a value, a file, a channel.  Exit code 2."""

    exit_code = 2


class AnalysisError(InerterError):
    """The analysis ran but failed (did not converge, ill-posed).  Exit code 1."""

    exit_code = 1
