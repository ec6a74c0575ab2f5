"""The :class:`Network` object: a parsed tree plus evaluation of its admittance.

``Y(s) = F(s)/v(s)`` [N s/m] is the admittance seen between the two terminals
(force-current analogy, Smith 2002): spring k/s, damper c, inerter b s;
parallel Y = sum Y_i, series 1/Y = sum 1/Y_i (eq. 5.5 is the parallel case).
The dynamic stiffness is ``K(jw) = jw Y(jw)`` [N/m] (eq. 5.4, 4.13).

Values are a mapping ``name -> float or array``; arrays broadcast against
each other to a batch shape and results have shape ``batch_shape + s.shape``.
Keys that are not parameters of the network are ignored, so one parameter
set can feed several layouts.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from inerter.errors import InputError
from inerter.model.networks import polynomial
from inerter.model.networks.parser import parse_tree
from inerter.model.networks.tree import Element, Node, elements, prune, strip_inerters

#: SI unit of each element kind (for ConfigNode.quantity)
UNITS = {"spring": "N/m", "damper": "N*s/m", "inerter": "kg"}


def batch_values(names, kinds, values: Mapping, *, nonnegative: bool = False):
    """Validate ``values`` for parameters ``names`` and broadcast them to one batch shape.

    Returns
    -------
    vals : dict of str -> ndarray (float)
        Each broadcast to ``batch_shape``.
    batch_shape : tuple
    """
    if not isinstance(values, Mapping):
        raise InputError(f"got {type(values).__name__}", field="values",
                         expected="a mapping of parameter name -> value")
    raw = {}
    for name in names:
        if name not in values:
            raise InputError("missing value for network parameter", field=name,
                             expected=f"a {kinds[name]} value in {UNITS[kinds[name]]}")
        try:
            arr = np.asarray(values[name], dtype=float)
        except (TypeError, ValueError):
            raise InputError(f"got {values[name]!r}", field=name,
                             expected=f"a number or array in {UNITS[kinds[name]]}") from None
        if not np.all(np.isfinite(arr)):
            raise InputError("value is not finite", field=name, expected="finite numbers")
        if nonnegative and np.any(arr < 0):
            raise InputError(f"negative {kinds[name]} value {arr.min():g}", field=name,
                             expected=f">= 0 {UNITS[kinds[name]]}")
        raw[name] = arr
    try:
        shape = np.broadcast_shapes(*(a.shape for a in raw.values())) if raw else ()
    except ValueError:
        shapes = ", ".join(f"{n}{a.shape}" for n, a in raw.items())
        raise InputError(f"parameter arrays do not broadcast: {shapes}", field="values",
                         expected="arrays of one batch shape (or scalars)") from None
    return {n: np.broadcast_to(a, shape) for n, a in raw.items()}, shape


def zero_groups(names, vals: dict, shape: tuple):
    """Split a flattened batch by which parameters are exactly zero.

    Yields ``(zero_names, index)`` with ``index`` the flat batch positions sharing that pattern.
    """
    n = int(np.prod(shape)) if shape else 1
    names = list(names)
    mask = np.stack([vals[k].reshape(n) == 0 for k in names], axis=1) if names else np.zeros((n, 0), bool)
    if n == 0:  # an empty batch keeps the full structure
        yield frozenset(), np.arange(0)
        return
    patterns, inverse = np.unique(mask, axis=0, return_inverse=True)
    inverse = np.asarray(inverse).reshape(n)
    for g, pattern in enumerate(patterns):
        zero = frozenset(k for k, z in zip(names, pattern, strict=True) if z)
        yield zero, np.flatnonzero(inverse == g)


def _leaf(kind: str, value, s, inv_s, zero_s: bool, stiffness: bool):
    """Leaf value and its 'no force' mask (zero value, or zero admittance at s = 0)."""
    # admittance leaves k/s, c, b s; stiffness leaves (times s) k, c s, b s^2
    dead = value == 0
    if kind == "spring":
        y = value.astype(complex) if stiffness else value * inv_s  # broadcasts later
    elif kind == "damper":
        y = value * s if stiffness else value.astype(complex)
        if stiffness and zero_s:
            dead = dead | (s == 0)
    else:
        y = value * (s * s) if stiffness else value * s
        if zero_s:
            dead = dead | (s == 0)
    if zero_s and dead.any():  # 0 * inf at s = 0
        y = np.where(dead, 0.0, y)
    return y, dead


def _evaluate(node: Node, vals: dict, s, inv_s, zero_s: bool, stiffness: bool):
    """(value, dead) of a subtree; ``dead`` marks where it transmits no force.

    Admittances of springs are infinite at s = 0 (``zero_s``); the series rule
    then uses reciprocals (1/inf = 0), otherwise the cheaper pairwise
    Y1 Y2 / (Y1 + Y2).
    """
    if isinstance(node, Element):
        return _leaf(node.kind, vals[node.name], s, inv_s, zero_s, stiffness)
    parts = [_evaluate(c, vals, s, inv_s, zero_s, stiffness) for c in node.children]
    out, dead = parts[0]
    if node.op == "parallel":
        for y, d in parts[1:]:
            out = out + y
            dead = dead & d
        return out, dead
    with np.errstate(divide="ignore", invalid="ignore"):
        if stiffness or not zero_s:
            for y, _ in parts[1:]:
                out = out * y / (out + y)
        else:
            total = 1.0 / out
            for y, _ in parts[1:]:
                total = total + 1.0 / y
            out = np.where(total == 0, np.inf, 1.0 / total)
    for _, d in parts[1:]:
        dead = dead | d
    if dead.any():  # a zero-admittance child disconnects the series branch (0/0 gives nan)
        out = np.where(dead, 0.0, out)
    return out, dead


def _finish(result, shape):
    out, dead = result
    if dead.any():
        out = np.where(dead, 0.0, out)
    return np.array(np.broadcast_to(out, shape), dtype=complex)


def _evaluate_root(node: Node, vals: dict, s, batch: tuple, stiffness: bool):
    zero = s == 0
    shape = batch + s.shape
    if stiffness:  # all leaves finite: complex arithmetic throughout
        return _finish(_evaluate(node, vals, s, None, bool(zero.any()), True), shape)
    if not zero.any():
        return _finish(_evaluate(node, vals, s, 1.0 / s, False, False), shape)
    # Y(0) is real: evaluate the s = 0 entries in real arithmetic, where k/0 = inf and 1/inf = 0
    flat = {k: v.reshape(batch + (1,)) for k, v in vals.items()}
    out = np.empty(shape, dtype=complex)
    nonzero = s[~zero]
    if nonzero.size:
        out[..., ~zero] = _finish(_evaluate(node, flat, nonzero, 1.0 / nonzero, False, False),
                                  batch + nonzero.shape)
    count = int(zero.sum())
    with np.errstate(divide="ignore", invalid="ignore"):
        y0 = _finish(_evaluate(node, flat, np.zeros(count), np.full(count, np.inf), True, False),
                     batch + (count,))
    out[..., zero] = y0.real
    return out


@dataclass(frozen=True)
class Network:
    """A series-parallel network of springs, dampers and inerters.

    Build one with :func:`parse_network`.  ``parameters`` lists the parameter
    names in order of appearance, ``kinds`` maps each to "spring", "damper" or
    "inerter" and ``units`` to its SI unit.
    """

    tree: Node

    @property
    def expression(self) -> str:
        """The canonical expression text (re-parses to the same network)."""
        return self.tree.expression()

    def __str__(self) -> str:
        return self.expression

    @cached_property
    def parameters(self) -> tuple:
        """Parameter names in order of first appearance."""
        seen = {}
        for e in elements(self.tree):
            seen.setdefault(e.name, e.kind)
        return tuple(seen)

    @cached_property
    def kinds(self) -> dict:
        """Parameter name -> element kind ("spring", "damper", "inerter")."""
        return {e.name: e.kind for e in elements(self.tree)}

    @property
    def units(self) -> dict:
        """Parameter name -> SI unit ("N/m", "N*s/m", "kg"), for ``ConfigNode.quantity``."""
        return {name: UNITS[kind] for name, kind in self.kinds.items()}

    @property
    def has_inerter(self) -> bool:
        """True if any element is an inerter."""
        return any(e.kind == "inerter" for e in elements(self.tree))

    def _vals(self, values, s):
        vals, shape = batch_values(self.parameters, self.kinds, values)
        s = np.asarray(s)
        if not np.all(np.isfinite(s)):
            raise InputError("frequencies are not finite", field="s", expected="finite values")
        expand = shape + (1,) * s.ndim
        return {k: v.reshape(expand) for k, v in vals.items()}, s.astype(complex), shape

    def admittance(self, s, values: Mapping) -> np.ndarray:
        """Admittance Y(s) = F/v [N s/m] by complex arithmetic on the tree (fast path).

        Parameters
        ----------
        s : complex array_like
            Laplace variable [rad/s], e.g. ``1j * omega``.  At s = 0 a spring path gives inf.
        values : mapping of str -> float or ndarray, shape batch_shape
            Element values [N/m, N s/m, kg]; zero-valued elements are handled
            as described in :mod:`inerter.model.networks.tree`.

        Returns
        -------
        ndarray, complex, shape batch_shape + s.shape
        """
        vals, s, batch = self._vals(values, s)
        return _evaluate_root(self.tree, vals, s, batch, stiffness=False)  # eq. (5.5) for type 1

    def dynamic_stiffness(self, omega, values: Mapping) -> np.ndarray:
        """Dynamic stiffness K(jw) = jw Y(jw) [N/m], eq. (5.4); finite at w = 0.

        Parameters
        ----------
        omega : array_like
            Angular frequencies [rad/s].
        values : mapping
            As for :meth:`admittance`.

        Returns
        -------
        ndarray, complex, shape batch_shape + omega.shape
        """
        omega = np.asarray(omega, dtype=float)
        vals, s, batch = self._vals(values, 1j * omega)
        return _evaluate_root(self.tree, vals, s, batch, stiffness=True)  # K = s Y, eq. (5.4)

    def rational(self, values: Mapping):
        """Admittance as a rational function computed exactly by polynomial algebra.

        Parameters
        ----------
        values : mapping
            As for :meth:`admittance`.

        Returns
        -------
        num, den : ndarray, shape batch_shape + (m,)
            Coefficients of Y(s) = num(s)/den(s) in descending powers of s
            (``numpy.polyval`` / ``scipy.signal.freqs`` order), padded with
            leading zeros to a common length over the batch.  Common factors
            s^j are cancelled.  A network with no force path gives 0/1.
        """
        vals, shape = batch_values(self.parameters, self.kinds, values)
        n = int(np.prod(shape)) if shape else 1
        flat = {k: v.reshape(n) for k, v in vals.items()}
        pieces = []
        for zero, idx in zero_groups(self.parameters, flat, (n,)):
            tree = prune(self.tree, zero)
            if tree is None:
                num, den = np.zeros((len(idx), 1)), np.ones((len(idx), 1))
            else:
                num, den = polynomial.tree_rational(tree, {k: v[idx] for k, v in flat.items()})
            pieces.append((idx, num, den))
        m = max(max(p[1].shape[1], p[2].shape[1]) for p in pieces)
        num_out, den_out = np.zeros((n, m)), np.zeros((n, m))
        for idx, num, den in pieces:
            num_out[idx] = polynomial.pad_to(num, m)
            den_out[idx] = polynomial.pad_to(den, m)
        if n:
            num_out, den_out = _trim(num_out, den_out)
        m = num_out.shape[1]
        return num_out.reshape(shape + (m,)), den_out.reshape(shape + (m,))


def _trim(num, den):
    while num.shape[1] > 1 and not num[:, 0].any() and not den[:, 0].any():
        num, den = num[:, 1:], den[:, 1:]
    return num, den


def parse_network(text: str, *, file=None, field=None) -> Network:
    """Parse a network expression such as ``"series(k_i, parallel(k_s, c_s, b_s))"``.

    Names starting with k are springs [N/m], c dampers [N s/m], b inerters [kg];
    ``spring(x)``, ``damper(x)``, ``inerter(x)`` give any name a kind.  No ``eval``.

    Raises
    ------
    InputError
        On a malformed expression, naming the column (and ``file``/``field`` if given).
    """
    return Network(parse_tree(text, file=file, field=field))


def remove_inerters(net: Network) -> Network:
    """The conventional counterpart of ``net``: its inerter branches removed.

    An inerter in parallel is dropped; a series branch (of a parallel
    combination) containing an inerter is removed whole; an inerter in series
    with everything disconnects the network, which is an :class:`InputError`.
    """
    tree = strip_inerters(net.tree)
    if tree is None:
        raise InputError(f"removing the inerters of {net.expression!r} leaves no force path",
                         field="network", expected="a layout with a path free of inerters")
    return Network(tree)
