"""The virtual rig's truth model: a full car (heave, pitch, roll, four unsprung masses,
optional sprung submass) on four posts, any suspension network per corner, a vertical tyre
per corner that cannot pull (lift-off), simulated in the time domain for a batch of runs.

Coordinates (z up, SI): q = [z, theta, phi, z_FL, z_FR, z_RL, z_RR, (z_sub)]; pitch theta is
positive nose down, roll phi positive left up.  The body point above corner i moves
z - l_i theta + y_i phi with l = (a, a, -b, -b), y = (t_f/2, -t_f/2, t_r/2, -t_r/2).

Integration: the linear part (body, unsprung masses, networks via ``realise``, tyres
linearised) is discretised exactly (matrix exponential, input held at the step midpoint);
the nonlinear rest (tyre law minus its linearisation, lift-off clamp, corner residual
forces such as a digressive damper) enters as a generalised force, integrated with a
predictor-corrector (Heun) step.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
from scipy.linalg import expm

from inerter.model.networks import realise

CORNERS = ("FL", "FR", "RL", "RR")


@dataclass
class TruthCar:
    """Rigid-body data of the truth model (SI).

    Attributes
    ----------
    sprung_mass : float  [kg]
    pitch_inertia, roll_inertia : float  [kg m^2]
    a, b : float  sprung CoG to front / rear axle [m]
    track_front, track_rear : float  [m]
    tyres : list of 4 vertical tyres (``force(x, v)``, ``linearised()``)
    submass : dict or None  {mass [kg], stiffness [N/m], damping [N s/m], x [m] ahead of CoG, y [m] left}
    """

    sprung_mass: float
    pitch_inertia: float
    roll_inertia: float
    a: float
    b: float
    track_front: float
    track_rear: float
    tyres: list
    submass: dict | None = None

    @property
    def wheelbase(self) -> float:
        return self.a + self.b

    def lever(self) -> tuple[np.ndarray, np.ndarray]:
        """Longitudinal (l, ahead of CoG) and lateral (y, left) corner positions [m]."""
        tf, tr = self.track_front / 2, self.track_rear / 2
        return np.array([self.a, self.a, -self.b, -self.b]), np.array([tf, -tf, tr, -tr])

    def static_loads(self, unsprung_mass: np.ndarray, g: float = 9.80665) -> np.ndarray:
        """Static contact loads [N], shape (..., 4): the sprung mass (at the CoG) and the submass
        (at x ahead, y left of it) split by the lever rule on each axle and across each track."""
        loads = np.zeros(4)
        l, y = self.lever()
        sub = self.submass or {}
        for m, x0, y0 in (
            (self.sprung_mass, 0.0, 0.0),
            (sub.get("mass", 0.0), sub.get("x", 0.0), sub.get("y", 0.0)),
        ):
            front = m * (self.b + x0) / self.wheelbase  # moment balance about the rear axle
            for i, ax_load in enumerate((front, front, m - front, m - front)):
                t = self.track_front if i < 2 else self.track_rear
                side = 0.5 + (y0 / t if y[i] > 0 else -y0 / t)  # lateral lever rule
                loads[i] += ax_load * side
        return (loads + np.asarray(unsprung_mass)) * g


@dataclass
class CornerForces:
    """Extra nonlinear corner forces F(v_rel) [N] in parallel with the network (e.g. a
    digressive damper's excess over its linear rate); ``fn(v) -> F`` on arrays (batch, 4)."""

    fn: Callable[[np.ndarray], np.ndarray] | None = None


@dataclass
class Assembled:
    """Continuous-time matrices of a batch (see :func:`assemble`)."""

    A: np.ndarray  # (B, N, N)
    Bu: np.ndarray  # (B, N, 8)  inputs r (4), rdot (4)
    Bq: np.ndarray  # (B, N, nq) generalised residual forces
    nq: int
    T: np.ndarray  # (4, nq) body points
    E: np.ndarray  # (4, nq) relative (compression) coordinates
    net_slices: list = field(default_factory=list)
    nets: list = field(default_factory=list)  # per corner StateSpace
    k_lin: np.ndarray = None
    c_lin: np.ndarray = None


def assemble(car: TruthCar, nets: list, values: list, unsprung_mass: np.ndarray) -> Assembled:
    """Build the batched linear system.

    Parameters
    ----------
    car : TruthCar
    nets : list of 4 Network
        Suspension network per corner (all runs of the batch share the structure).
    values : list of 4 dict
        name -> array (B,) element values per corner.
    unsprung_mass : array (B, 4)
        [kg]

    Returns
    -------
    Assembled
    """
    m_u = np.atleast_2d(np.asarray(unsprung_mass, float))
    B = m_u.shape[0]
    sub = car.submass
    nq = 8 if sub else 7
    l, y = car.lever()
    T = np.zeros((4, nq))
    T[:, 0], T[:, 1], T[:, 2] = 1.0, -l, y
    E = -T.copy()
    for i in range(4):
        E[i, 3 + i] += 1.0
    ss = [
        realise(n, {k: np.broadcast_to(np.asarray(v, float), (B,)) for k, v in vals.items()})
        for n, vals in zip(nets, values, strict=True)
    ]
    sizes = [s.A.shape[-1] for s in ss]
    nx = int(sum(sizes))
    N = 2 * nq + nx
    M = np.zeros((B, nq, nq))
    M[:, 0, 0], M[:, 1, 1], M[:, 2, 2] = car.sprung_mass, car.pitch_inertia, car.roll_inertia
    M[:, 3:7, 3:7] = m_u[:, :, None] * np.eye(4)
    K = np.zeros((B, nq, nq))
    C = np.zeros((B, nq, nq))
    kl = np.array([t.linearised()[0] for t in car.tyres])
    cl = np.array([t.linearised()[1] for t in car.tyres])
    for i in range(4):
        K[:, 3 + i, 3 + i] += kl[i]
        C[:, 3 + i, 3 + i] += cl[i]
    if sub:
        es = np.zeros(nq)
        es[7], es[0], es[1], es[2] = 1.0, -1.0, sub["x"], -sub["y"]
        M[:, 7, 7] = sub["mass"]
        K += sub["stiffness"] * np.outer(es, es)
        C += sub["damping"] * np.outer(es, es)
    A = np.zeros((B, N, N))
    A[:, :nq, nq : 2 * nq] = np.eye(nq)
    Fq = np.zeros((B, nq, N))  # generalised force (non-inertial) as a function of state
    Fq[:, :, :nq] -= K
    Fq[:, :, nq : 2 * nq] -= C
    slices, off = [], 2 * nq
    for i, s in enumerate(ss):
        e = E[i]
        ee = np.outer(e, e)
        M += s.b_direct[:, None, None] * ee
        Fq[:, :, nq : 2 * nq] -= s.D[:, None, None] * ee
        n = sizes[i]
        sl = slice(off, off + n)
        slices.append(sl)
        Fq[:, :, sl] -= e[None, :, None] * s.C[:, None, :]
        A[:, sl, sl] = s.A
        A[:, sl, nq : 2 * nq] = s.B[:, :, None] * e[None, None, :]
        off += n
    Minv = np.linalg.inv(M)
    A[:, nq : 2 * nq, :] = Minv @ Fq
    G = np.zeros((B, nq, 8))
    for i in range(4):
        G[:, 3 + i, i] = kl[i]
        G[:, 3 + i, 4 + i] = cl[i]
    Bu = np.zeros((B, N, 8))
    Bu[:, nq : 2 * nq] = Minv @ G
    Bq = np.zeros((B, N, nq))
    Bq[:, nq : 2 * nq] = Minv
    return Assembled(A=A, Bu=Bu, Bq=Bq, nq=nq, T=T, E=E, net_slices=slices, nets=ss, k_lin=kl, c_lin=cl)


def _discretise(A, Bin, dt):
    """Exact zero-order-hold discretisation, batched: Phi = e^{A dt}, Gamma = int e^{As} ds B."""
    B, N, _ = A.shape
    m = Bin.shape[-1]
    big = np.zeros((B, N + m, N + m))
    big[:, :N, :N] = A * dt
    big[:, :N, N:] = Bin * dt
    ex = expm(big)
    return ex[:, :N, :N], ex[:, :N, N:]


def _vectorised(tyres: list):
    """One tyre object whose parameters are arrays (4,), when all corners share a model class
    with a ``PARAMETERS`` table (the registry's elementwise numpy laws); else None."""
    cls = type(tyres[0])
    params = getattr(cls, "PARAMETERS", None)
    if not params or any(type(t) is not cls for t in tyres):
        return None
    v = object.__new__(cls)
    for k in params:
        setattr(v, k, np.array([getattr(t, k) for t in tyres], float))
    return v


def simulate(
    car: TruthCar,
    nets: list,
    values: list,
    unsprung_mass: np.ndarray,
    road: Callable[[np.ndarray], tuple],
    duration: float,
    fs: float,
    *,
    corner_forces: CornerForces | None = None,
    chunk: int = 2000,
    progress=None,
) -> dict:
    """Simulate a batch of rig runs from rest.

    Parameters
    ----------
    car : TruthCar
    nets, values, unsprung_mass : see :func:`assemble`
    road : callable
        ``road(t) -> (r, rdot, rddot)`` post displacement, velocity, acceleration, each
        (B, len(t), 4) [m, m/s, m/s^2] for times t (s).
    duration : float
        [s]
    fs : float
        Internal sample rate [Hz].
    corner_forces : CornerForces, optional
        Extra nonlinear corner forces as a function of the relative velocity.
    chunk : int
        Steps per block of output evaluation.
    progress : object with ``advance(n)``, optional

    Returns
    -------
    dict of arrays (B, n, 4) at ``fs`` (float32)
        ``t`` (n,), ``post_disp``, ``post_acc``, ``body_acc``, ``hub_acc``, ``pad_load``
        (static + dynamic) [N], ``susp_force`` [N] (network plus extra corner forces),
        ``net_force`` [N] (network
        only), ``wheel_travel`` (hub minus body) [m].
    """
    asm = assemble(car, nets, values, unsprung_mass)
    m_u = np.atleast_2d(np.asarray(unsprung_mass, float))
    Bn = m_u.shape[0]
    dt = 1.0 / fs
    nsteps = int(round(duration * fs)) + 1
    nq = asm.nq
    Phi, Gam = _discretise(asm.A, np.concatenate([asm.Bu, asm.Bq], axis=2), dt)
    Gu, Gq = Gam[:, :, :8], Gam[:, :, 8:]
    N = Phi.shape[-1]
    PG = np.ascontiguousarray(np.concatenate([Phi, Gu], axis=2))  # one product per step
    W = car.static_loads(m_u)
    kl, cl = asm.k_lin, asm.c_lin
    E = asm.E
    cf = corner_forces.fn if corner_forces is not None else None
    linear_tyres = all(getattr(t, "name", "") == "linear" for t in car.tyres)
    vector_tyre = _vectorised(car.tyres)

    def tyre_force(d, dd):
        if linear_tyres:
            return kl * d + cl * dd
        if vector_tyre is not None:
            return vector_tyre.force(d, dd)
        return np.stack([car.tyres[i].force(d[:, i], dd[:, i]) for i in range(4)], axis=1)

    def residual(X, r, rd):
        zu, zud = X[:, 3:7], X[:, nq + 3 : nq + 7]
        d, dd = r - zu, rd - zud
        ft = tyre_force(d, dd)
        contact = np.maximum(ft, -W)  # total load W + ft cannot be negative
        Q = np.zeros((Bn, nq))
        Q[:, 3:7] = contact - (kl * d + cl * dd)  # nonlinear rest of the tyre force
        if cf is not None:
            v = X[:, nq : 2 * nq] @ E.T
            Q -= cf(v) @ E
        return Q, contact

    t = np.arange(nsteps) * dt
    X = np.zeros((Bn, N))
    out = {
        k: np.zeros((Bn, nsteps, 4), np.float32)
        for k in (
            "post_disp",
            "post_acc",
            "body_acc",
            "hub_acc",
            "pad_load",
            "susp_force",
            "net_force",
            "wheel_travel",
        )
    }
    for k0 in range(0, nsteps, chunk):
        k1 = min(k0 + chunk, nsteps)
        tc = t[k0:k1]
        r, rd, rdd = road(tc)
        rm, rdm, _ = road(tc + dt / 2)
        rn, rdn, _ = road(tc + dt)
        Xs = np.zeros((Bn, k1 - k0, N))
        Qs = np.zeros((Bn, k1 - k0, nq))
        Cs = np.zeros((Bn, k1 - k0, 4))
        Z = np.zeros((Bn, N + 8, 1))
        U = np.concatenate([rm, rdm], axis=2)
        for j in range(k1 - k0):
            Q, contact = residual(X, r[:, j], rd[:, j])
            Xs[:, j], Qs[:, j], Cs[:, j] = X, Q, contact
            Z[:, :N, 0] = X
            Z[:, N:, 0] = U[:, j]
            base = (PG @ Z)[..., 0]
            active = Q.any()
            Xp = base + (Gq @ Q[..., None])[..., 0] if active else base
            Qp, _ = residual(Xp, rn[:, j], rdn[:, j])
            if active or Qp.any():  # Heun corrector on the nonlinear generalised force
                X = base + (Gq @ (0.5 * (Q + Qp))[..., None])[..., 0]
            else:
                X = base
        # outputs of the block
        u = np.concatenate([r, rd], axis=2)
        Xd = (
            np.einsum("bij,bkj->bki", asm.A, Xs)
            + np.einsum("bij,bkj->bki", asm.Bu, u)
            + np.einsum("bij,bkj->bki", asm.Bq, Qs)
        )
        q, qd, qdd = Xs[..., :nq], Xs[..., nq : 2 * nq], Xd[..., nq : 2 * nq]
        F = np.zeros((Bn, k1 - k0, 4))
        for i, (sl, s) in enumerate(zip(asm.net_slices, asm.nets, strict=True)):
            e = E[i]
            F[..., i] = (
                np.einsum("bn,bkn->bk", s.C, Xs[..., sl])
                + s.D[:, None] * (qd @ e)
                + s.b_direct[:, None] * (qdd @ e)
            )
        out["net_force"][:, k0:k1] = F
        if cf is not None:
            F += cf(qd @ E.T)
        out["post_disp"][:, k0:k1] = r
        out["post_acc"][:, k0:k1] = rdd
        out["body_acc"][:, k0:k1] = qdd @ asm.T.T
        out["hub_acc"][:, k0:k1] = qdd[..., 3:7]
        out["pad_load"][:, k0:k1] = W[:, None, :] + Cs
        out["susp_force"][:, k0:k1] = F
        out["wheel_travel"][:, k0:k1] = q @ E.T
        if progress is not None:
            progress.advance(k1 - k0)
    out["t"] = t
    return out
