"""Exact batched polynomial algebra for network admittances.

Polynomials are arrays of shape ``(N, m)``: a batch of ``N`` coefficient rows in
*descending* powers of s (the ``numpy.polyval`` / ``scipy.signal`` convention).
A rational function is a pair ``(num, den)``.  Products and sums are computed
coefficient by coefficient, so the result is exact up to floating-point
rounding of the products (no root finding, no fitting).
"""

from __future__ import annotations

import numpy as np

from inerter.model.networks.tree import Element, Node


def poly_mul(p: np.ndarray, q: np.ndarray) -> np.ndarray:
    """Batched product of two polynomials, shapes ``(N, m)`` and ``(N, n)`` -> ``(N, m+n-1)``."""
    out = np.zeros((p.shape[0], p.shape[1] + q.shape[1] - 1))
    for i in range(p.shape[1]):
        out[:, i:i + q.shape[1]] += p[:, i:i + 1] * q
    return out


def poly_add(p: np.ndarray, q: np.ndarray) -> np.ndarray:
    """Batched sum of two polynomials (the shorter is padded with leading zeros)."""
    m = max(p.shape[1], q.shape[1])
    return _pad(p, m) + _pad(q, m)


def _pad(p: np.ndarray, m: int) -> np.ndarray:
    return np.concatenate([np.zeros((p.shape[0], m - p.shape[1])), p], axis=1)


def pad_to(p: np.ndarray, m: int) -> np.ndarray:
    """``p`` with leading zero coefficients so that it has ``m`` columns."""
    return _pad(p, m)


def _cancel(num: np.ndarray, den: np.ndarray):
    """Remove common factors s^j and leading zero columns shared by every row of the batch."""
    while num.shape[1] > 1 and den.shape[1] > 1 and not num[:, -1].any() and not den[:, -1].any():
        num, den = num[:, :-1], den[:, :-1]
    while num.shape[1] > 1 and not num[:, 0].any():
        num = num[:, 1:]
    while den.shape[1] > 1 and not den[:, 0].any():
        den = den[:, 1:]
    return num, den


def element_rational(kind: str, value: np.ndarray):
    """Admittance of one element as ``(num, den)``: k/s, c, b s."""
    one = np.ones((value.shape[0], 1))
    v = value[:, None]
    if kind == "spring":
        return v, np.concatenate([one, 0 * one], axis=1)
    if kind == "damper":
        return v, one
    return np.concatenate([v, 0 * v], axis=1), one


def tree_rational(node: Node, values: dict):
    """Admittance Y(s) = num(s)/den(s) of a (pruned) tree for a batch of values.

    Parallel: Y = sum Y_i, so num = n1 d2 + n2 d1 and den = d1 d2.  Series:
    1/Y = sum 1/Y_i, so num = n1 n2 and den = n1 d2 + n2 d1.  Common factors
    s^j (exact zeros in every row) are cancelled after each step.

    Parameters
    ----------
    node : Element or Combo
        A tree without zero-valued elements (see ``tree.prune``).
    values : dict of str -> ndarray, shape (N,)
        Element values [N/m, N s/m, kg].

    Returns
    -------
    num, den : ndarray, shape (N, m)
        Coefficients in descending powers of s; Y in [N s/m].
    """
    if isinstance(node, Element):
        return element_rational(node.kind, values[node.name])
    parts = [tree_rational(c, values) for c in node.children]
    num, den = parts[0]
    for n2, d2 in parts[1:]:
        if node.op == "parallel":
            num, den = poly_add(poly_mul(num, d2), poly_mul(n2, den)), poly_mul(den, d2)
        else:
            num, den = poly_mul(num, n2), poly_add(poly_mul(num, d2), poly_mul(n2, den))
        num, den = _cancel(num, den)
    return num, den


def polyval(coeffs: np.ndarray, s: np.ndarray) -> np.ndarray:
    """Evaluate batched polynomials ``(..., m)`` at ``s`` (any shape) -> ``(...,) + s.shape`` (Horner)."""
    coeffs = np.asarray(coeffs)
    s = np.asarray(s)
    c = coeffs.reshape(coeffs.shape[:-1] + (1,) * s.ndim + coeffs.shape[-1:])
    out = np.zeros(coeffs.shape[:-1] + s.shape, dtype=np.result_type(coeffs, s))
    for j in range(coeffs.shape[-1]):
        out = out * s + c[..., j]
    return out


__all__ = ["poly_mul", "poly_add", "pad_to", "element_rational", "tree_rational", "polyval"]
