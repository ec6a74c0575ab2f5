"""First-order state-space form of a ride model (the time-domain simulation's linear part).

States ``X = [q, q', z_1, ..., z_E]``: coordinates, their rates and the internal states
of every element's realisation (:func:`inerter.model.networks.realise`, ``b_direct``
joining the mass matrix).  Inputs ``u = [r, r', f, f_d]``: post displacements and rates, a
per-tyre-link force correction ``f`` [N] (the nonlinear tyre minus its linearisation, see
:mod:`.simulate`; zero for the linear model) and a force correction ``f_d`` [N] per
digressive element (:mod:`.dampers`, in parallel with the element: in its force ``F_e``)::

    X' = A X + Bu u
    s  = Cs X + Ds u        signals [q, q'', F_e, F_t, r] of :mod:`.model`
    y  = Cy X + Dy u        tyre deflections and rates [x_t, v_t] per link, then the
                            unit travel rates of the digressive elements (G_e q' minus
                            the installation spring's deflection rate, wheel frame)
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from inerter.model.networks import realise
from inerter.model.ride.dampers import digressive_elements
from inerter.model.ride.model import RideModel


@dataclass
class LinearSystem:
    """Batched matrices (leading axis = batch) of the state-space form."""

    A: np.ndarray
    Bu: np.ndarray
    Cs: np.ndarray
    Ds: np.ndarray
    Cy: np.ndarray
    Dy: np.ndarray
    n_r: int
    n_t: int
    n_d: int = 0
    digressive: tuple = ()  # element index of each f_d input

    @property
    def n(self) -> int:
        return self.A.shape[-1]


def state_space(model: RideModel) -> LinearSystem:
    """Assemble the state-space form of ``model`` (see the module docstring)."""
    B, nq = model.B, model.n_q
    nr, nt = len(model.inputs), len(model.tyres)
    dig = digressive_elements(model)
    nd = len(dig)
    nu = 2 * nr + nt + nd
    reals = []
    for el in model.elements:
        ss = realise(el.spec.network, el.spec.values)
        reals.append(
            tuple(
                np.broadcast_to(np.asarray(x, dtype=float), (B,) + np.shape(x)[np.ndim(ss.D) :])
                for x in (ss.A, ss.B, ss.C, ss.D, ss.b_direct)
            )
        )
    nz = [r[0].shape[-1] for r in reals]
    # one filter per digressive element behind an installation spring (see below)
    filt = {e: nz[e] for e in dig if model.elements[e].k_inst is not None}
    n = 2 * nq + sum(nz) + sum(filt.values())
    zoff = np.cumsum([2 * nq] + nz)[:-1]
    foff = dict(zip(filt, np.cumsum([2 * nq + sum(nz)] + list(filt.values()))[:-1], strict=True))
    Meff = model.M.copy()
    Kx = np.zeros((B, nq, n))  # generalised force Q = Kx X + Ku u (inerters moved to Meff)
    Ku = np.zeros((B, nq, nu))
    v = slice(nq, 2 * nq)
    for el, (_, _, Ce, De, be), o, k in zip(model.elements, reals, zoff, nz, strict=True):
        GG = el.G[:, :, None] * el.G[:, None, :]
        Meff += be[:, None, None] * GG
        Kx[:, :, o : o + k] -= el.G[:, :, None] * Ce[:, None, :]
        Kx[:, :, v] -= De[:, None, None] * GG
    for i, t in enumerate(model.tyres):
        k, c = t.tyre.linearised()
        Kx[:, t.u, t.u] -= t.weight * k
        Kx[:, t.u, nq + t.u] -= t.weight * c
        Ku[:, t.u, t.road] += t.weight * k
        Ku[:, t.u, nr + t.road] += t.weight * c
        Ku[:, t.u, 2 * nr + i] += 1.0
    # Excess force f_d of a digressive element.  Without installation spring it acts across
    # the element: F_f = f_d.  Behind one (series(k_i, unit), f_d in parallel with the unit)
    # the terminal force is F_f = H f_d, H = k_i / (k_i + K_unit) = 1 - K_e(s) / k_i with K_e
    # the element's own dynamic stiffness: a copy w of its realisation driven by f_d / k_i,
    # w' = A_e w + (A_e B_e / k_i) f_d, F_f = (1 - C_e B_e / k_i) f_d - C_e w (exact).
    fgain = {}
    for j, e in enumerate(dig):
        el, (Ae, Be, Ce, _, _) = model.elements[e], reals[e]
        col = 2 * nr + nt + j
        if e in filt:
            ki = el.k_inst
            g = 1.0 - np.einsum("bi,bi->b", Ce, Be) / ki
            o, k = foff[e], filt[e]
            Kx[:, :, o : o + k] += el.G[:, :, None] * Ce[:, None, :]
        else:
            g = np.ones(B)
        fgain[e] = g
        Ku[:, :, col] -= g[:, None] * el.G
    Minv = np.linalg.inv(Meff)
    Ax, Au = Minv @ Kx, Minv @ Ku  # q'' = Ax X + Au u
    A = np.zeros((B, n, n))
    Bu = np.zeros((B, n, nu))
    A[:, :nq, v] = np.eye(nq)
    A[:, v] = Ax
    Bu[:, v] = Au
    for el, (Ae, Be, _, _, _), o, k in zip(model.elements, reals, zoff, nz, strict=True):
        A[:, o : o + k, o : o + k] = Ae
        A[:, o : o + k, v] = Be[:, :, None] * el.G[:, None, :]
    for j, e in enumerate(dig):
        if e in filt:
            Ae, Be = reals[e][0], reals[e][1]
            o, k = foff[e], filt[e]
            A[:, o : o + k, o : o + k] = Ae
            Bu[:, o : o + k, 2 * nr + nt + j] = (
                np.einsum("bij,bj->bi", Ae, Be) / model.elements[e].k_inst[:, None]
            )
    ns = model.n_sig
    Cs = np.zeros((B, ns, n))
    Ds = np.zeros((B, ns, nu))
    Cs[:, :nq, :nq] = np.eye(nq)
    Cs[:, nq : 2 * nq], Ds[:, nq : 2 * nq] = Ax, Au
    for i, (el, (_, _, Ce, De, be), o, k) in enumerate(zip(model.elements, reals, zoff, nz, strict=True)):
        row = model.sig("F", i)  # F = C z + D G q' + b G q''
        Cs[:, row, o : o + k] = Ce
        Cs[:, row, v] += De[:, None] * el.G
        Cs[:, row] += be[:, None] * np.einsum("bj,bjn->bn", el.G, Ax)
        Ds[:, row] += be[:, None] * np.einsum("bj,bjn->bn", el.G, Au)
    for j, e in enumerate(dig):
        Ds[:, model.sig("F", e), 2 * nr + nt + j] += fgain[e]
        if e in filt:
            o, k = foff[e], filt[e]
            Cs[:, model.sig("F", e), o : o + k] -= reals[e][2]
    Cy = np.zeros((B, 2 * nt + nd, n))
    Dy = np.zeros((B, 2 * nt + nd, nu))
    for j, e in enumerate(dig):  # unit (strut-side) travel rate of each digressive element
        el, (Ae, Be, Ce, _, _), o, k = model.elements[e], reals[e], zoff[e], nz[e]
        if el.k_inst is None:
            Cy[:, 2 * nt + j, v] = el.G
            continue
        # series(k_inst, unit): F = Ce z (no feedthrough behind a spring), F' = k_inst (G q' - v_unit)
        # -> v_unit = (1 - Ce Be / k_inst) G q' - (Ce Ae / k_inst) z
        ki = el.k_inst[:, None]
        Cy[:, 2 * nt + j, v] = (1.0 - np.einsum("bi,bi->b", Ce, Be)[:, None] / ki) * el.G
        Cy[:, 2 * nt + j, o : o + k] = -np.einsum("bi,bij->bj", Ce, Ae) / ki
        # (the unit motion caused by the excess's own force through k_i is left out: the
        # law is evaluated explicitly; including its fast filter states destabilised it)
    for i, t in enumerate(model.tyres):
        k, c = t.tyre.linearised()
        row = model.sig("Ft", i)
        Cs[:, row, t.u] = -t.weight * k
        Cs[:, row, nq + t.u] = -t.weight * c
        Ds[:, row, t.road] = t.weight * k
        Ds[:, row, nr + t.road] = t.weight * c
        Ds[:, row, 2 * nr + i] = 1.0
        Cy[:, i, t.u] = -1.0
        Cy[:, nt + i, nq + t.u] = -1.0
        Dy[:, i, t.road] = 1.0
        Dy[:, nt + i, nr + t.road] = 1.0
    Ds[:, model.sig("r") : model.sig("r") + nr, :nr] = np.eye(nr)
    return LinearSystem(A, Bu, Cs, Ds, Cy, Dy, nr, nt, nd, tuple(dig))


def state_space_frf(model: RideModel, freqs, outputs, U: np.ndarray) -> np.ndarray:
    """FRF of ``outputs`` from the state-space form, (batch, F, channels, m): a cross-check
    of :func:`~inerter.model.ride.frf.frequency_response` by an independent route."""
    sys = state_space(model)
    w = 2 * np.pi * np.asarray(freqs, dtype=float)
    s = 1j * w
    nr = sys.n_r
    Uu = np.zeros((w.size, sys.Bu.shape[-1], U.shape[1]), complex)
    Uu[:, :nr] = U
    Uu[:, nr : 2 * nr] = s[:, None, None] * U
    Msys = s[None, :, None, None] * np.eye(sys.n) - sys.A[:, None]
    X = np.linalg.solve(Msys, sys.Bu[:, None] @ Uu[None])
    S, blocks = model.output_matrix(outputs)
    out = (S @ sys.Cs)[:, None] @ X + (S @ sys.Ds)[:, None] @ Uu[None]
    return out, blocks


__all__ = ["LinearSystem", "state_space", "state_space_frf"]
