"""State-space realisation of a network: relative velocity in, force out.

::

    x' = A x + B v
    F  = C x + D v + b_direct dv/dt

``b_direct`` [kg] is the inertance straight across the terminals (an improper
admittance, e.g. suspension type 1, eq. 5.5); the vehicle model adds it to its
mass matrix.  The realisation is built recursively on the tree and is
physical: states are spring forces [N] and the velocities [m/s] of internal
nodes carrying inerters.  Each subtree is a system ``x' = A x + B u,
y = C x + D u + E u'`` in *admittance form* (u = v, y = F) or *impedance form*
(u = F, y = v).  Parallel combinations add admittance forms, series
combinations add impedance forms, and a subtree changes form by inverting its
system (``invert``):

* E > 0 (inerter / spring across the ports): the old input becomes a state;
* else D > 0 (damper across the ports): algebraic inversion, same states;
* else (strictly proper, e.g. springs in series): the constraint C x = y
  removes one state; the new system has E = 1/(C B).

Springs directly in parallel and inerters directly in series are merged into
one state.  Zero-valued elements are pruned first (see ``tree.prune``); when
the parameter sets of a batch prune differently, the smaller realisations
are padded with inert states (A = -1 [1/s], B = C = 0: uncontrollable,
unobservable, identically zero from rest) so the batch has one state count.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from inerter.errors import AnalysisError
from inerter.model.networks.network import Network, batch_values, zero_groups
from inerter.model.networks.tree import Element, Node, prune


@dataclass(frozen=True)
class StateSpace:
    """Batched realisation ``x' = A x + B v``, ``F = C x + D v + b_direct dv/dt``.

    Attributes
    ----------
    A : ndarray, shape batch_shape + (n, n)   [1/s]
    B : ndarray, shape batch_shape + (n,)
    C : ndarray, shape batch_shape + (n,)
    D : ndarray, shape batch_shape            [N s/m]
    b_direct : ndarray, shape batch_shape     [kg]
    """

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    b_direct: np.ndarray

    @property
    def n(self) -> int:
        """Number of states."""
        return self.A.shape[-1]

    def admittance(self, s) -> np.ndarray:
        """Y(s) = C (sI - A)^-1 B + D + b_direct s [N s/m], shape batch_shape + s.shape."""
        s = np.asarray(s, dtype=complex)
        batch = self.D.shape
        extra = (1,) * s.ndim
        out = (self.D.reshape(batch + extra) + self.b_direct.reshape(batch + extra) * s).astype(complex)
        if self.n:
            eye = np.eye(self.n)
            A = self.A.reshape(batch + extra + (self.n, self.n))
            M = s[..., None, None] * eye - A
            B = np.broadcast_to(self.B.reshape(batch + extra + (self.n, 1)), M.shape[:-1] + (1,))
            x = np.linalg.solve(M, B)[..., 0]
            out = out + np.sum(self.C.reshape(batch + extra + (self.n,)) * x, axis=-1)
        return out

    def dynamic_stiffness(self, omega) -> np.ndarray:
        """K(jw) = jw Y(jw) [N/m], eq. (5.4)."""
        s = 1j * np.asarray(omega, dtype=float)
        return s * self.admittance(s)


@dataclass
class _Sys:
    A: np.ndarray  # (N, n, n)
    B: np.ndarray  # (N, n)
    C: np.ndarray  # (N, n)
    D: np.ndarray  # (N,)
    E: np.ndarray  # (N,)
    has_d: bool    # D is a positive sum (structurally)
    has_e: bool    # E is a positive sum (structurally)

    @property
    def n(self) -> int:
        return self.A.shape[1]


def _empty(N: int, n: int = 0) -> tuple:
    return np.zeros((N, n, n)), np.zeros((N, n)), np.zeros((N, n))


def _integrator(gain: np.ndarray) -> _Sys:
    N = gain.shape[0]
    return _Sys(np.zeros((N, 1, 1)), gain[:, None].copy(), np.ones((N, 1)), np.zeros(N), np.zeros(N),
                False, False)


def _static(d: np.ndarray) -> _Sys:
    return _Sys(*_empty(d.shape[0]), d.copy(), np.zeros(d.shape[0]), True, False)


def _derivative(e: np.ndarray) -> _Sys:
    return _Sys(*_empty(e.shape[0]), np.zeros(e.shape[0]), e.copy(), False, True)


def _add(parts: list) -> _Sys:
    """Sum of systems driven by the same input (block-diagonal states)."""
    N = parts[0].D.shape[0]
    n = sum(p.n for p in parts)
    A, B, C = _empty(N, n)
    i = 0
    for p in parts:
        A[:, i:i + p.n, i:i + p.n] = p.A
        B[:, i:i + p.n] = p.B
        C[:, i:i + p.n] = p.C
        i += p.n
    return _Sys(A, B, C, sum(p.D for p in parts), sum(p.E for p in parts),
                any(p.has_d for p in parts), any(p.has_e for p in parts))


def _invert(sys: _Sys) -> _Sys:
    """The inverse system (input and output swapped)."""
    N, n = sys.D.shape[0], sys.n
    if sys.has_e:  # the old input becomes a state w: w' = (y - C x - D w)/E
        A = np.zeros((N, n + 1, n + 1))
        A[:, :n, :n] = sys.A
        A[:, :n, n] = sys.B
        A[:, n, :n] = -sys.C / sys.E[:, None]
        A[:, n, n] = -sys.D / sys.E
        B = np.zeros((N, n + 1))
        B[:, n] = 1.0 / sys.E
        C = np.zeros((N, n + 1))
        C[:, n] = 1.0
        return _Sys(A, B, C, np.zeros(N), np.zeros(N), False, False)
    if sys.has_d:  # u = (y - C x)/D
        d = sys.D
        A = sys.A - sys.B[:, :, None] * sys.C[:, None, :] / d[:, None, None]
        return _Sys(A, sys.B / d[:, None], -sys.C / d[:, None], 1.0 / d, np.zeros(N), True, False)
    # strictly proper: y = C x, y' = C A x + (C B) u;  x = B y/CB + Q z with Q spanning ker C
    cb = np.einsum("ni,ni->n", sys.C, sys.B)
    if n == 0 or np.any(cb <= 0):
        raise AnalysisError("network subtree has no leading Markov parameter (C B <= 0)")
    Q = np.swapaxes(np.linalg.svd(sys.C[:, None, :])[2][:, 1:, :], 1, 2)  # (N, n, n-1)
    proj = np.eye(n) - sys.B[:, :, None] * sys.C[:, None, :] / cb[:, None, None]
    PA = proj @ sys.A
    QT = np.swapaxes(Q, 1, 2)
    CA = np.einsum("ni,nij->nj", sys.C, sys.A)
    A = QT @ PA @ Q
    B = np.einsum("nij,nj->ni", QT @ PA, sys.B) / cb[:, None]
    C = -np.einsum("nj,njk->nk", CA, Q) / cb[:, None]
    D = -np.einsum("nj,nj->n", CA, sys.B) / cb ** 2
    return _Sys(A, B, C, D, 1.0 / cb, False, True)


def _admittance_form(node: Node, vals: dict) -> _Sys:
    if isinstance(node, Element):
        v = vals[node.name]
        return {"spring": _integrator, "damper": _static, "inerter": _derivative}[node.kind](v)
    if node.op == "series":
        return _invert(_impedance_form(node, vals))
    springs = [c for c in node.children if isinstance(c, Element) and c.kind == "spring"]
    parts = [_admittance_form(c, vals) for c in node.children if c not in springs]
    if springs:  # springs in parallel share one force state
        parts.append(_integrator(sum(vals[c.name] for c in springs)))
    return _add(parts)


def _impedance_form(node: Node, vals: dict) -> _Sys:
    if isinstance(node, Element):
        v = vals[node.name]
        return {"spring": _derivative, "damper": _static, "inerter": _integrator}[node.kind](1.0 / v)
    if node.op == "parallel":
        return _invert(_admittance_form(node, vals))
    inerters = [c for c in node.children if isinstance(c, Element) and c.kind == "inerter"]
    parts = [_impedance_form(c, vals) for c in node.children if c not in inerters]
    if inerters:  # inerters in series share one velocity state
        parts.append(_integrator(sum(1.0 / vals[c.name] for c in inerters)))
    return _add(parts)


def _pad(sys: _Sys, n: int) -> _Sys:
    N, m = sys.D.shape[0], sys.n
    A, B, C = _empty(N, n)
    A[:, :m, :m], B[:, :m], C[:, :m] = sys.A, sys.B, sys.C
    A[:, np.arange(m, n), np.arange(m, n)] = -1.0  # inert padding states
    return _Sys(A, B, C, sys.D, sys.E, sys.has_d, sys.has_e)


def realise(net: Network, values: Mapping) -> StateSpace:
    """State-space realisation of ``net`` for one or a batch of parameter sets.

    Parameters
    ----------
    net : Network
        The network (see :func:`parse_network`).
    values : mapping of str -> float or ndarray, shape batch_shape
        Element values >= 0 [N/m, N s/m, kg].

    Returns
    -------
    StateSpace
        ``A`` batch_shape + (n, n), ``B``, ``C`` batch_shape + (n,), ``D`` [N s/m]
        and ``b_direct`` [kg] of shape batch_shape; see the module docstring.

    Raises
    ------
    InputError
        Missing, non-finite or negative values, or arrays that do not broadcast.
    """
    vals, shape = batch_values(net.parameters, net.kinds, values, nonnegative=True)
    N = int(np.prod(shape)) if shape else 1
    flat = {k: v.reshape(N) for k, v in vals.items()}
    pieces = []
    for zero, idx in zero_groups(net.parameters, flat, (N,)):
        tree = prune(net.tree, zero)
        if tree is None:
            sys = _Sys(*_empty(len(idx)), np.zeros(len(idx)), np.zeros(len(idx)), False, False)
        else:
            sys = _admittance_form(tree, {k: v[idx] for k, v in flat.items()})
        pieces.append((idx, sys))
    n = max(p[1].n for p in pieces)
    A, B, C = _empty(N, n)
    D, E = np.zeros(N), np.zeros(N)
    for idx, sys in pieces:
        sys = _pad(sys, n)
        A[idx], B[idx], C[idx], D[idx], E[idx] = sys.A, sys.B, sys.C, sys.D, sys.E
    return StateSpace(A.reshape(shape + (n, n)), B.reshape(shape + (n,)), C.reshape(shape + (n,)),
                      D.reshape(shape), E.reshape(shape))


__all__ = ["StateSpace", "realise"]
