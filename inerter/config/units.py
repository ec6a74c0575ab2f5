"""Unit strings at the load boundary: "500 lbf/in" -> 87563.5 [N/m].

Numbers in configs are SI.  A string is parsed by pint and converted to the
SI unit the field expects; a dimension mismatch is an :class:`InputError`.
"""

from __future__ import annotations

import functools
import math

import pint

from inerter.errors import InputError


@functools.lru_cache(maxsize=1)
def registry() -> pint.UnitRegistry:
    """The shared pint registry (created once)."""
    return pint.UnitRegistry()


def to_si(value, unit: str, *, file=None, field=None) -> float:
    """Convert a config value to the SI unit ``unit``.

    Parameters
    ----------
    value : float, int or str
        A number (taken as already SI) or a unit string such as ``"38 N/mm"``.
    unit : str
        The SI unit the field is stored in, e.g. ``"N/m"``, ``"kg"``, ``"1"``.
    file, field : str, optional
        Where the value came from, for the error message.

    Returns
    -------
    float
        The value in ``unit``.
    """
    plain = unit in ("1", "")   # a dimensionless field: its messages name no unit
    if isinstance(value, bool):
        raise InputError(
            f"got {value!r}", file=file, field=field, expected=f"a number or a quantity in {unit}"
        )
    if isinstance(value, (int, float)):
        out = float(value)
    elif isinstance(value, str):
        ureg = registry()
        try:
            q = ureg.Quantity(value.strip())
        except Exception:
            expected = "a number" if plain else f"a number or a unit string convertible to {unit}"
            raise InputError(f"cannot parse {value!r} as a quantity", file=file, field=field,
                             expected=expected) from None
        try:
            if isinstance(q, (int, float)):
                out = float(q)
                if unit not in ("1", ""):
                    raise pint.DimensionalityError("1", unit)
            else:
                out = float(q.to(unit).magnitude)
        except pint.DimensionalityError:
            raise InputError(f"{value!r} has the wrong dimension", file=file, field=field,
                             expected=f"a quantity convertible to {unit}") from None
    else:
        raise InputError(f"got {type(value).__name__} {value!r}", file=file, field=field,
                         expected="a number" if plain else f"a number or a quantity in {unit}")
    if not math.isfinite(out):
        raise InputError(f"got non-finite value {value!r}", file=file, field=field,
                         expected="a finite number" if plain else f"a finite number in {unit}")
    return out


def is_number_text(text: str) -> bool:
    """True when ``float`` reads the text (a CSV cell: ``"1e3"``, ``" -2 "``, ``"nan"``)."""
    try:
        float(text)
    except ValueError:
        return False
    return True
