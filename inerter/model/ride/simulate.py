"""Time-domain simulation with nonlinear tyres and lift-off, batched over designs.

Scheme.  The linear model (tyres linearised about static equilibrium, :mod:`.statespace`)
is discretised exactly with a first-order hold on its inputs (``scipy.linalg.expm`` of
the augmented matrix; exact for piecewise-linear road displacement and rate)::

    X_{k+1} = Phi X_k + G0 u_k + G1 u_{k+1}

The tyre force correction ``f = max(F_tyre(x, v), -F_static) - (k x + c v)`` (nonlinear
tyre and lift-off: the contact force cannot pull) is an extra input, evaluated once per
step from the tyre deflection and rate at step k; its first-order hold uses the
second-order extrapolation ``f_{k+1} ~ 2 f_k - f_{k-1}``.  The scheme is exact for the
linear model and second-order accurate in the step for smooth nonlinear tyres.

Each step is a few array operations on all rows (designs) at once.  A single long run
(few rows) is cut into segments simulated side by side and stitched by parareal
iterations (:mod:`.segments`) whose coarse propagator is the exact linear map; the
result equals the step-by-step one to ``tol``.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import scipy.linalg

from inerter.errors import InputError
from inerter.model.ride.dampers import DamperBank
from inerter.model.ride.model import RideModel
from inerter.model.ride.statespace import LinearSystem, state_space
from inerter.model.ride.tyrebank import TyreBank, auto_substeps

CHUNK = 2000  # steps per block of precomputed inputs


@dataclass
class SimulationResult:
    """Time histories ``data[name]``: (batch,) + (N, channel); no batch axis for one car.

    ``static`` holds the static contact-patch load of each tyre link [N];
    ``lift_off`` the fraction of steps each link spent without contact; ``segments`` the
    number of parareal segments used (1: step by step), ``passes`` the fine passes,
    ``substeps`` the internal steps per sample of ``t``; ``rms[name]`` and ``peak[name]``
    ((batch,) + (channel,)) the RMS and largest magnitude of each output from
    ``stats_from`` on (over the internal steps; NaN samples skipped).
    """

    t: np.ndarray
    data: dict
    labels: dict
    static: np.ndarray
    lift_off: np.ndarray
    segments: int = 1
    passes: int = 1
    substeps: int = 1
    rms: dict = field(default_factory=dict)
    peak: dict = field(default_factory=dict)

    def __getitem__(self, name: str) -> np.ndarray:
        return self.data[name]


def _expm_balanced(M: np.ndarray) -> np.ndarray:
    """expm(M) computed on the diagonally balanced matrix (states in N, m, m/s differ by
    orders of magnitude; balancing keeps scaling-and-squaring accurate to rounding, so a
    design's numbers do not depend on the padding or batch it is computed in)."""
    _, (d, _) = scipy.linalg.matrix_balance(M, permute=False, separate=True)
    return scipy.linalg.expm(M * (1.0 / d)[:, None] * d[None, :]) * d[:, None] * (1.0 / d)[None, :]


def discretise(sys: LinearSystem, dt: float):
    """Exact FOH discretisation: Phi (B, n, n), G0, G1 (B, n, n_u)."""
    B, n, nu = sys.Bu.shape
    Maug = np.zeros((B, n + 2 * nu, n + 2 * nu))
    Maug[:, :n, :n] = sys.A * dt
    Maug[:, :n, n : n + nu] = sys.Bu * dt
    Maug[:, n : n + nu, n + nu :] = np.eye(nu)
    E = np.stack([_expm_balanced(m) for m in Maug])
    Phi, E12, E13 = E[:, :n, :n], E[:, :n, n : n + nu], E[:, :n, n + nu :]
    return Phi, E12 - E13, E13


def _refine(a: np.ndarray, k: int) -> np.ndarray:
    """Linear interpolation of a (lead, N, c) to k-times finer samples (first-order hold)."""
    N = a.shape[1]
    pos = np.arange((N - 1) * k + 1) / k
    i0 = np.minimum(pos.astype(int), N - 2)
    frac = (pos - i0)[None, :, None]
    return a[:, i0] + frac * (a[:, i0 + 1] - a[:, i0])


def _road(model: RideModel, t, road, road_velocity):
    t = np.asarray(t, dtype=float)
    if t.ndim != 1 or t.size < 2 or not np.all(np.isfinite(t)):
        raise InputError(
            "time vector must be 1-D, finite, >= 2 samples", field="t", expected="uniform samples"
        )
    dt = (t[-1] - t[0]) / (t.size - 1)
    if dt <= 0 or np.max(np.abs(np.diff(t) - dt)) > 1e-6 * dt:
        raise InputError("time vector is not uniformly increasing", field="t", expected="a uniform grid")
    nr = len(model.inputs)
    r = np.asarray(road, dtype=float)
    if r.ndim == 1 and nr == 1:
        r = r[:, None]
    if r.shape[-2:] != (t.size, nr) or r.ndim not in (2, 3) or (r.ndim == 3 and r.shape[0] != model.B):
        raise InputError(
            f"road of shape {r.shape}",
            field="road",
            expected=f"(N={t.size}, {nr}) or (batch={model.B}, N, {nr}) [m]",
        )
    if not np.all(np.isfinite(r)):
        raise InputError("road contains NaN or inf", field="road", expected="finite displacements [m]")
    if road_velocity is None:
        rd = np.gradient(r, dt, axis=-2)
    else:
        rd = np.asarray(road_velocity, dtype=float)
        if rd.ndim == 1 and nr == 1:
            rd = rd[:, None]
        if rd.shape != r.shape or not np.all(np.isfinite(rd)):
            raise InputError(
                f"road velocity of shape {rd.shape}",
                field="road_velocity",
                expected=f"finite, shape {r.shape} [m/s]",
            )
    lead = (r.shape[0],) if r.ndim == 3 else (1,)  # 1: one road shared by the batch
    return t, dt, r.reshape(lead + (t.size, nr)), rd.reshape(lead + (t.size, nr))


def tmm(a: np.ndarray, M: np.ndarray) -> np.ndarray:
    """Time-major products ``out[l, b] = a[b or 0, l] @ M[b]``: a (B or 1, L, k), M (B, k, o) -> (L, B, o).

    A shared ``a`` (leading 1) is one GEMM against all designs' matrices side by side;
    otherwise one GEMM per design."""
    B, k, o = M.shape
    L = a.shape[1]
    if a.shape[0] == 1:
        return (a[0] @ np.swapaxes(M, 0, 1).reshape(k, B * o)).reshape(L, B, o)
    out = np.empty((L, B, o))
    for b in range(B):
        np.matmul(a[b], M[b], out=out[:, b])
    return out


class Stepper:
    """The per-step map on rows: ``[X, f, f_prev] -> [X_next, y_next]`` plus the force laws.

    ``f`` holds every correction input: tyre links, then digressive elements; ``nt`` is
    their number (``sys.n_t + sys.n_d``) and :meth:`correct` evaluates them."""

    def __init__(self, model: RideModel, dt: float) -> None:
        self.model = model
        self.sys = sys = state_space(model)
        self.Phi, G0, G1 = discretise(sys, dt)
        n, nr, nt = sys.n, sys.n_r, sys.n_t + sys.n_d
        self.n, self.nr, self.nt = n, nr, nt
        G0r, G1r = G0[:, :, : 2 * nr], G1[:, :, : 2 * nr]
        G0f, G1f = G0[:, :, 2 * nr :], G1[:, :, 2 * nr :]
        top = np.concatenate([self.Phi, G0f + 2 * G1f, -G1f], axis=2)
        Cy = sys.Cy
        M = np.concatenate([top, Cy @ top], axis=1)  # (B, n + 2nt, n + 2nt)
        self.MT = np.swapaxes(M, 1, 2).copy()
        self.Dyr = sys.Dy[:, :, : 2 * nr]
        # V_k = [G0 u_k + G1 u_{k+1}; Cy (G0 u_k + G1 u_{k+1}) + Dy u_{k+1}] = Min^T [u_k, u_{k+1}]
        Min = np.concatenate(
            [np.concatenate([G0r, G1r], axis=2), np.concatenate([Cy @ G0r, Cy @ G1r + self.Dyr], axis=2)],
            axis=1,
        )
        self.MinT = np.ascontiguousarray(np.swapaxes(Min, 1, 2))  # (B, 4nr, n + ny)
        self.bank = TyreBank(model)
        self.dampers = DamperBank(model)
        self._ny_t = 2 * sys.n_t
        self.correct = self.bank.correction_y if not self.dampers.n else self._correct_all

    def _correct_all(self, y: np.ndarray, static: np.ndarray) -> np.ndarray:
        """Tyre corrections on ``y[..., :2 n_t]`` and digressive excess forces on the rest."""
        k = self._ny_t
        return np.concatenate(
            [self.bank.correction_y(y[..., :k], static), self.dampers.correction(y[..., k:])], -1
        )

    def inputs(self, ur: np.ndarray) -> np.ndarray:
        """Step inputs V (L, B, n + 2nt) for u = [r, r'] of shape (B or 1, L+1, 2nr).

        A leading 1 means the road is shared by the whole batch (one matrix product)."""
        U = np.concatenate([ur[:, :-1], ur[:, 1:]], axis=2)
        return tmm(U, self.MinT)

    def y0(self, X: np.ndarray, ur0: np.ndarray) -> np.ndarray:
        """Tyre deflections and rates [x_t, v_t] for states X (B, n) and inputs ur0 (B or 1, 2nr)."""
        ur0 = np.broadcast_to(ur0, (X.shape[0], ur0.shape[-1]))
        return np.einsum("bij,bj->bi", self.sys.Cy, X) + np.einsum("bij,bj->bi", self.Dyr, ur0)


def march(step: Stepper, V, static, X0, fprev0, y0, Xs=None, fs=None):
    """Advance rows through ``V.shape[2]`` steps.  Returns (X_end, f_last, y_end).

    Rows are grouped as (batch, P): ``V`` (L, B, P, m') (time first: each step reads and
    writes contiguous memory), ``static`` (B, 1, nt), ``X0`` (B, P, n), ``fprev0``, ``y0``
    likewise; each group shares the batch member's step matrix, so a step is one matrix
    product per design.  The states X_k and corrections f_k of every step are written to
    ``Xs`` (L, B, P, n) and ``fs`` (L, B, P, nt) if given.
    """
    n, nt = step.n, step.nt
    L, B, P = V.shape[:3]
    z = np.empty((B, P, n + 2 * nt))  # [X_k, f_k, f_{k-1}]
    z[..., :n], z[..., n + nt :] = X0, fprev0
    out = np.empty((B, P, V.shape[3]))  # [X_{k+1}, y_{k+1}]
    out[..., n:] = y0
    y = out[..., n:]
    corr = step.correct
    MT = step.MT[0] if B == 1 else step.MT
    zz, oo = (z[0], out[0]) if B == 1 else (z, out)
    fz = z[..., n : n + nt]
    for j in range(L):
        fz[...] = corr(y, static)
        if Xs is not None:
            Xs[j] = z[..., :n]
            fs[j] = fz
        np.matmul(zz, MT, out=oo)
        out += V[j]
        z[..., n + nt :] = fz
        z[..., :n] = out[..., :n]
    return z[..., :n].copy(), z[..., n + nt :].copy(), y.copy()


def simulate(
    model: RideModel,
    t,
    road,
    road_velocity=None,
    outputs=None,
    *,
    nonlinear: bool = True,
    segments: int | None = None,
    tol: float = 1e-7,
    substeps: int | None = None,
    store: bool = True,
    stats_from: float = 0.0,
) -> SimulationResult:
    """Simulate ``model`` driven by post displacements ``road`` on the uniform grid ``t``.

    Parameters
    ----------
    model : RideModel
    t : array_like (N,)
        Uniform time grid [s]; the model starts at rest in static equilibrium (let the
        road start at 0).
    road : array_like (N, n_posts) or (batch, N, n_posts)
        Post displacements [m] (one road for the whole batch, or one per design).
    road_velocity : array_like, optional
        Their rates [m/s] (default: ``numpy.gradient`` of ``road``).
    outputs : sequence of str, optional
        Output names (default all; ``wdist`` is eq. 4.23 of the total loads minus its
        static value [%], NaN while all wheels are airborne).
    nonlinear : bool
        False: linearised tyres and no lift-off (the exact discrete linear model).
    segments : int, optional
        Number of parareal segments (default: automatic, 1 for large batches).
    tol : float
        Parareal stopping tolerance on the state, relative to its largest value.
    substeps : int, optional
        Internal steps per sample of ``t`` (road interpolated linearly; default
        :func:`~inerter.model.ride.tyrebank.auto_substeps`, 1 for ordinary cars at 1 kHz).
    store : bool
        False: keep no time histories, only ``rms`` and ``peak`` (large batches).
    stats_from : float
        Time [s] from which ``rms`` and ``peak`` are accumulated (skip the start transient).

    Returns
    -------
    SimulationResult
    """
    from inerter.model.ride.segments import run_segmented

    t, dt, r, rd = _road(model, t, road, road_velocity)
    k_sub = int(substeps) if substeps is not None else (auto_substeps(model, dt) if nonlinear else 1)
    if k_sub < 1:
        raise InputError(f"substeps {k_sub}", field="substeps", expected=">= 1")
    t_out = t
    if k_sub > 1:
        r, rd, dt = _refine(r, k_sub), _refine(rd, k_sub), dt / k_sub
        t = t[0] + np.arange(r.shape[1]) * dt
    names = list(outputs) if outputs is not None else model.available_outputs()
    base = list(dict.fromkeys([n for n in names if n != "wdist"] + (["cpl"] if "wdist" in names else [])))
    step = Stepper(model, dt)
    if not nonlinear:
        step.bank.linear = True
        step.bank.static = np.full_like(step.bank.static, np.inf)
        step.dampers.active = False
    ur = np.concatenate([r, rd], axis=2)  # (B, N, 2nr)
    S, blocks = model.output_matrix(base)
    ft_rows = [model.sig("Ft", i) for i in range(len(model.tyres))]
    tr = lambda a: np.ascontiguousarray(np.swapaxes(a, 1, 2))  # noqa: E731
    nr2 = 2 * len(model.inputs)
    Cs_o = np.concatenate([S @ step.sys.Cs, step.sys.Cs[:, ft_rows]], axis=1)  # outputs, then tyre forces
    Ds_o = np.concatenate([S @ step.sys.Ds, step.sys.Ds[:, ft_rows]], axis=1)
    OxT, OrT, OfT = tr(Cs_o), tr(Ds_o[:, :, :nr2]), tr(Ds_o[:, :, nr2:])
    n_out = S.shape[1]
    labels = {k: lab for k, (_, lab) in blocks.items()}
    cols = dict(blocks)
    wd_col = None
    if "wdist" in names:  # eq. (4.23) of the total loads, appended as one more column
        W = model.static_axle_loads()
        front = [cols["cpl"][0].start + i for i, st in enumerate(model.stations) if st.axle == "front"]
        rear = [cols["cpl"][0].start + i for i, st in enumerate(model.stations) if st.axle == "rear"]
        wd0 = 100 * W["front"] / (W["front"] + W["rear"])
        wd_col, labels["wdist"] = n_out, ("front",)
        cols["wdist"] = (slice(n_out, n_out + 1), ("front",))
    n_col = n_out + (wd_col is not None)
    out = np.empty((model.B, t.size, n_col)) if store else None
    lifted = np.zeros((model.B, len(model.tyres)))
    sumsq, peak, count = np.zeros((model.B, n_col)), np.zeros((model.B, n_col)), np.zeros((model.B, n_col))
    k_stats = int(np.ceil((stats_from - t[0]) / dt - 1e-9)) if stats_from > t[0] else 0
    static_links = np.stack([tl.static_load for tl in model.tyres], axis=-1)

    def sink(k0, Xs, fs):
        """Outputs of steps k0.. from time-major states Xs (L, B, n) and corrections fs (L, B, nt)."""
        L = Xs.shape[0]
        o = tmm(ur[:, k0 : k0 + L], OrT)
        for b in range(model.B):
            o[:, b] += Xs[:, b] @ OxT[b] + fs[:, b] @ OfT[b]
        lifted[:] += np.sum(o[:, :, n_out:] + static_links <= 1e-9 * static_links, axis=0)
        ob = o[:, :, :n_out]
        if wd_col is not None:
            FF = W["front"] + ob[:, :, front].sum(axis=2)
            FR = W["rear"] + ob[:, :, rear].sum(axis=2)
            with np.errstate(divide="ignore", invalid="ignore"):  # NaN while every wheel is airborne
                wd = 100 * FF / (FF + FR) - wd0  # eq. (4.23)
            ob = np.concatenate([ob, wd[:, :, None]], axis=2)
        if store:
            out[:, k0 : k0 + L] = np.swapaxes(ob, 0, 1)
        tail = ob[max(0, k_stats - k0) :]
        if tail.shape[0]:
            ok = np.isfinite(tail)
            sumsq[:] += np.square(np.where(ok, tail, 0.0)).sum(axis=0)
            count[:] += ok.sum(axis=0)
            peak[:] = np.maximum(peak, np.where(ok, np.abs(tail), 0.0).max(axis=0))

    segments_used, passes = run_segmented(step, ur, segments, tol, sink)
    with np.errstate(invalid="ignore", divide="ignore"):
        rms_all = np.sqrt(sumsq / count)
    rms = {k: rms_all[:, cols[k][0]] for k in names}
    peaks = {k: peak[:, cols[k][0]] for k in names}
    data = {k: out[:, :, cols[k][0]] for k in names} if store else {}
    labels = {k: labels[k] for k in names}
    static, frac = static_links, lifted / t.size
    if k_sub > 1:
        data = {k: v[:, ::k_sub] for k, v in data.items()}
    if model.batch is None:
        data = {k: v[0] for k, v in data.items()}
        rms, peaks = {k: v[0] for k, v in rms.items()}, {k: v[0] for k, v in peaks.items()}
        static, frac = static[0], frac[0]
    return SimulationResult(t_out, data, labels, static, frac, segments_used, passes, k_sub, rms, peaks)


__all__ = ["SimulationResult", "Stepper", "discretise", "march", "simulate"]
