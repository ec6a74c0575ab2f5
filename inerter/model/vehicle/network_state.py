"""The state a suspension network's realisation holds for a given compression.

A network's realisation (:func:`inerter.model.networks.realise`, put per axle by
:func:`.dynamics.combine_corners` and reduced by :func:`.dynamics.residualise`) is driven by the
compression *rate*: ``x' = A x + B v``, ``F = C x + D v``.  Its springs are integrators (the zero
eigenvalues of ``A``): what they hold is the compression the network has carried since it was at
rest, and nothing in the dynamics corrects it afterwards (``d/dt`` of that component of ``x`` is
``v``'s share alone).  A lap's start state therefore fixes each spring's free length for the whole
lap, and a start state taken from another set-up's lap (a warm start) gives the new springs the old
ones' forces at the old compression: on the Bahrain-like lap a spring x 1.25 then sat 3.8 mm
(front) and 7.8 mm (rear) off its own ride height all lap (docs/lts.md, session 25).  This module
gives the state of *this* network at a compression and rate: the springs' part from the
compression (the zero state is the network at rest at zero compression, the static equilibrium
that eq. (B.12)'s vertical rows perturb about), the damped part at its steady state for a
constant rate.
"""

from __future__ import annotations

import numpy as np

#: eigenvalues of ``A`` with ``|lambda|`` at most this (times ``max(1, |A|)``) are the springs'
#: integrators [1/s]
ZERO_TOL = 1e-9


def rest_state(A, B, compression: float, rate: float, zero_tol: float = ZERO_TOL) -> np.ndarray:
    """Network state at ``compression`` reached from rest, moving at a constant ``rate``.

    ``x = P0 B z - A^D B v``: ``P0`` projects onto the kernel of ``A`` (the integrators) along
    its range, ``A^D`` is the group inverse on the range (the damped modes' steady state for a
    constant rate).  Both come from the real Schur form with the zero eigenvalues first and the
    similarity that decouples the two blocks (as :func:`.dynamics.residualise`).

    Parameters
    ----------
    A : array (n, n)
        Realisation's state matrix [1/s] (zero eigenvalues semisimple: a passive network's).
    B : array (n,)
        Input vector (input: compression rate [m/s]).
    compression : float
        Compression from the network's unloaded length [m] (the zero state's).
    rate : float
        Compression rate [m/s].
    zero_tol : float
        Relative bound below which an eigenvalue counts as zero.

    Returns
    -------
    array (n,)
        The state, in the realisation's coordinates.
    """
    from scipy.linalg import schur

    A = np.atleast_2d(np.asarray(A, float))
    B = np.asarray(B, float).reshape(-1)
    n = B.size
    if n == 0:
        return np.zeros(0)
    tol = zero_tol * max(1.0, float(np.max(np.abs(A))))
    S, Z, k = schur(A, output="real", sort=lambda re, im: np.hypot(re, im) <= tol)
    S12, S22 = S[:k, k:], S[k:, k:]
    # W = [[I, X], [0, I]] with X S22 = S12 (S11 = 0) makes W^-1 S W block diagonal
    X = np.linalg.solve(S22.T, S12.T).T if k and k < n else np.zeros((k, n - k))
    bz = Z.T @ B
    xi1 = (bz[:k] - X @ bz[k:]) * float(compression)          # the integrators: what was carried
    xi2 = -np.linalg.solve(S22, bz[k:]) * float(rate) if k < n else np.zeros(0)
    return Z @ np.concatenate([xi1 + X @ xi2, xi2])


def suspension_key(model) -> np.ndarray:
    """The axle realisations of a :class:`.dynamics.SingleTrackModel` as one vector: equal for
    equal set-ups (the same numbers through the same code), so a warm start can tell whether its
    network states are this car's."""
    parts = []
    for s in (model.front, model.rear):
        A = np.atleast_2d(np.asarray(s.A, float))
        parts += [np.array([float(A.shape[0])]), A.ravel(), np.ravel(s.B), np.ravel(s.C),
                  np.array([float(np.ravel(s.D)[0]), float(s.b_direct)])]
    return np.concatenate(parts)


def rest_networks(model, x) -> np.ndarray:
    """State ``x`` of ``model`` with both axles' network states replaced by :func:`rest_state` at
    the axles' compressions and rates in ``x`` (unsprung minus body heave above the axle, as in
    eq. (B.12)'s vertical rows); the rest of ``x`` is kept."""
    from inerter.model.vehicle.dynamics import IDX, N_MECH

    x = np.array(x, float)
    c = model.chassis
    zb = {"f": x[IDX["z_s"]] - c.a * x[IDX["phi"]], "r": x[IDX["z_s"]] + c.b * x[IDX["phi"]]}
    wb = {"f": x[IDX["w"]] - c.a * x[IDX["q"]], "r": x[IDX["w"]] + c.b * x[IDX["q"]]}
    k = N_MECH
    for axle, s in (("f", model.front), ("r", model.rear)):
        n = s.n_states
        comp, rate = x[IDX[f"z_u{axle}"]] - zb[axle], x[IDX[f"w_u{axle}"]] - wb[axle]
        x[k:k + n] = rest_state(s.A, s.B, comp, rate)
        k += n
    return x
