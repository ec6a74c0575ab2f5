"""A YAML mapping that knows where it came from and which keys were read.

``ConfigNode`` wraps a mapping loaded with ``yaml.safe_load``; every accessor
converts and validates one field and raises :class:`InputError` naming the
file, the dotted key path and what was expected.  Keys that nobody reads are
an error too: call :meth:`ConfigNode.done` after reading a mapping.
"""

from __future__ import annotations

import hashlib
from collections.abc import Iterable
from pathlib import Path
from typing import Any

import yaml

from inerter.config.units import to_si
from inerter.errors import InputError

_MISSING = object()


class ConfigNode:
    """A validated view of a YAML mapping.

    Parameters
    ----------
    data : dict
        The mapping.
    file : str
        The file it came from (for messages).
    path : str
        The dotted key path of this mapping inside the file ("" at the root).
    """

    def __init__(self, data: dict, file: str = "<config>", path: str = "") -> None:
        if not isinstance(data, dict):
            raise InputError(f"got {type(data).__name__}", file=file, field=path or "<root>",
                             expected="a mapping")
        self.data = data
        self.file = str(file)
        self.path = path
        self._read: set[str] = set()

    # -- helpers -------------------------------------------------------
    def key(self, name: str) -> str:
        """The dotted path of ``name`` below this node."""
        return f"{self.path}.{name}" if self.path else str(name)

    def error(self, name: str, message: str, expected: str | None = None) -> InputError:
        """An :class:`InputError` about field ``name`` of this node."""
        return InputError(message, file=self.file, field=self.key(name), expected=expected)

    def __contains__(self, name: str) -> bool:
        return name in self.data

    def keys(self) -> list[str]:
        return list(self.data.keys())

    def _raw(self, name: str, default: Any) -> Any:
        self._read.add(name)
        if name in self.data and self.data[name] is not None:
            return self.data[name]
        if default is _MISSING:
            raise self.error(name, "missing required key")
        return default

    # -- typed accessors -----------------------------------------------
    def quantity(self, name: str, unit: str, default: Any = _MISSING, *, min: float | None = None,
                 max: float | None = None, strict_min: bool = False) -> float:
        """A number in SI unit ``unit`` (unit strings accepted), range-checked."""
        raw = self._raw(name, default)
        if raw is None:
            return None  # type: ignore[return-value]
        val = to_si(raw, unit, file=self.file, field=self.key(name))
        self._check_range(name, val, unit, min, max, strict_min)
        return val

    def _check_range(self, name, val, unit, lo, hi, strict_min=False):
        unit = "" if unit in ("1", "") else unit     # (a plain number: "value 5 out of range")
        if lo is not None and (val < lo or (strict_min and val == lo)):
            op = ">" if strict_min else ">="
            raise self.error(name, f"value {val:g} {unit}".rstrip() + " out of range",
                             expected=f"{op} {lo:g} {unit}".rstrip())
        if hi is not None and val > hi:
            raise self.error(name, f"value {val:g} {unit}".rstrip() + " out of range",
                             expected=f"<= {hi:g} {unit}".rstrip())

    def quantities(self, name: str, unit: str, default: Any = _MISSING, *, length: int | None = None,
                   min: float | None = None, max: float | None = None) -> list[float]:
        """A list of numbers (or one number broadcast when ``length`` is given)."""
        raw = self._raw(name, default)
        if raw is None:
            return None  # type: ignore[return-value]
        if not isinstance(raw, (list, tuple)):
            if length is None:
                raise self.error(name, f"got {raw!r}", expected=f"a list of quantities in {unit}")
            raw = [raw] * length
        if length is not None and len(raw) != length:
            raise self.error(name, f"got {len(raw)} values", expected=f"{length} values")
        out = []
        for i, item in enumerate(raw):
            v = to_si(item, unit, file=self.file, field=f"{self.key(name)}[{i}]")
            self._check_range(name, v, unit, min, max)
            out.append(v)
        return out

    def string(self, name: str, default: Any = _MISSING, *, choices: Iterable[str] | None = None) -> str:
        """A string, optionally one of ``choices``."""
        raw = self._raw(name, default)
        if raw is None:
            return None  # type: ignore[return-value]
        if not isinstance(raw, str):
            raise self.error(name, f"got {type(raw).__name__} {raw!r}", expected="a string")
        if choices is not None:
            choices = list(choices)
            if raw not in choices:
                raise self.error(name, f"unknown value {raw!r}", expected="one of " + ", ".join(choices))
        return raw

    def integer(self, name: str, default: Any = _MISSING, *, min: int | None = None,
                max: int | None = None) -> int:
        """An integer, range-checked."""
        raw = self._raw(name, default)
        if raw is None:
            return None  # type: ignore[return-value]
        if isinstance(raw, bool) or not isinstance(raw, int):
            raise self.error(name, f"got {type(raw).__name__} {raw!r}", expected="an integer")
        self._check_range(name, raw, "", min, max)
        return int(raw)

    def boolean(self, name: str, default: Any = _MISSING) -> bool:
        raw = self._raw(name, default)
        if not isinstance(raw, bool):
            raise self.error(name, f"got {raw!r}", expected="true or false")
        return raw

    def sub(self, name: str, default: Any = _MISSING) -> ConfigNode:
        """The child mapping ``name`` as a ConfigNode (``default={}`` makes it optional)."""
        raw = self._raw(name, default)
        if raw is None:
            return None  # type: ignore[return-value]
        if not isinstance(raw, dict):
            raise self.error(name, f"got {type(raw).__name__}", expected="a mapping")
        return ConfigNode(raw, self.file, self.key(name))

    def items(self, name: str, default: Any = _MISSING) -> list[ConfigNode]:
        """A list of mappings as ConfigNodes."""
        raw = self._raw(name, default)
        if not isinstance(raw, list):
            raise self.error(name, f"got {type(raw).__name__}", expected="a list of mappings")
        return [ConfigNode(item, self.file, f"{self.key(name)}[{i}]") for i, item in enumerate(raw)]

    def raw(self, name: str, default: Any = _MISSING) -> Any:
        """The untyped value (the caller validates it)."""
        return self._raw(name, default)

    def done(self) -> None:
        """Raise if the mapping holds keys nobody read (a typo is an error, not a no-op)."""
        unknown = [k for k in self.data if k not in self._read]
        if unknown:
            valid = ", ".join(sorted(self._read)) or "none"
            raise self.error(str(unknown[0]), "unknown key", expected=f"one of {valid}")


def read_text(path: str | Path, encoding: str = "utf-8") -> str:
    """The text of an input file; a missing or unreadable file is one :class:`InputError` line."""
    p = Path(path)
    try:
        return p.read_text(encoding=encoding)
    except FileNotFoundError:
        raise InputError("file not found", file=p) from None
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(f"cannot read: {exc}", file=p) from None


def load_yaml(path: str | Path) -> tuple[ConfigNode, str]:
    """Load a YAML config with ``safe_load``.

    Returns
    -------
    node : ConfigNode
        The root mapping.
    text : str
        The file's text (stored in artefacts with its sha256).
    """
    p = Path(path)
    text = read_text(p)
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f"line {mark.line + 1}" if mark is not None else "<yaml>"
        raise InputError(f"invalid YAML: {getattr(exc, 'problem', exc)}", file=p, field=where) from None
    if data is None:
        data = {}
    return ConfigNode(data, str(p)), text


def sha256_text(text: str) -> str:
    return hashlib.sha256(text.encode("utf-8")).hexdigest()
