"""A tiny math shim so that every submodel works on floats, numpy arrays and casadi symbols.

The lap-time submodels are used twice: vectorised over numpy arrays by the QSS
solver, and symbolically inside casadi by the MLOA optimal-control solver.  Each
function here dispatches on its arguments: if any argument is a casadi ``SX``,
``MX`` or ``DM``, the casadi function is used, otherwise numpy's.  Numeric
inputs give numpy results (0-d arrays are returned as floats).
"""

from __future__ import annotations

import numpy as np

try:  # casadi is a hard dependency, but keep the numeric path importable without it
    import casadi as _ca

    _CA_TYPES: tuple = (_ca.SX, _ca.MX, _ca.DM)
except ImportError:  # pragma: no cover
    _ca = None
    _CA_TYPES = ()


def is_symbolic(*args) -> bool:
    """True if any argument is a casadi SX/MX/DM object."""
    return any(isinstance(a, _CA_TYPES) for a in args) if _CA_TYPES else False


def _num(x):
    out = np.asarray(x, dtype=float)
    return float(out) if out.ndim == 0 else out


def _unary(np_fn, ca_name):
    def fn(x):
        if is_symbolic(x):
            return getattr(_ca, ca_name)(x)
        return _num(np_fn(np.asarray(x, dtype=float)))

    fn.__name__ = ca_name
    fn.__doc__ = f"Elementwise {ca_name} (numpy or casadi)."
    return fn


sin = _unary(np.sin, "sin")
cos = _unary(np.cos, "cos")
tan = _unary(np.tan, "tan")
atan = _unary(np.arctan, "atan")
tanh = _unary(np.tanh, "tanh")
exp = _unary(np.exp, "exp")
sqrt = _unary(np.sqrt, "sqrt")
fabs = _unary(np.abs, "fabs")
sign = _unary(np.sign, "sign")


def atan2(y, x):
    """Elementwise atan2(y, x) (numpy or casadi)."""
    if is_symbolic(y, x):
        return _ca.atan2(y, x)
    return _num(np.arctan2(y, x))


def fmax(a, b):
    """Elementwise maximum (numpy or casadi)."""
    if is_symbolic(a, b):
        return _ca.fmax(a, b)
    return _num(np.maximum(a, b))


def fmin(a, b):
    """Elementwise minimum (numpy or casadi)."""
    if is_symbolic(a, b):
        return _ca.fmin(a, b)
    return _num(np.minimum(a, b))


def power(a, b):
    """Elementwise a**b (numpy or casadi)."""
    if is_symbolic(a, b):
        return a**b
    return _num(np.power(a, b))


def if_else(cond, a, b):
    """``a`` where ``cond`` else ``b`` (numpy ``where`` or casadi ``if_else``)."""
    if is_symbolic(cond, a, b):
        return _ca.if_else(cond, a, b)
    return _num(np.where(cond, a, b))


def smooth_abs(x, eps: float = 1e-6):
    """sqrt(x^2 + eps^2): a differentiable |x| for the optimal-control path."""
    return sqrt(x * x + eps * eps)
