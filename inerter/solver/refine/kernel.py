"""Frequency-domain full car driven by a run's measured post FRFs (refine's model).

Coordinates q = [z, theta, phi, u_FL, u_FR, u_RL, u_RR, (s)] (z up, theta nose up, phi left
up, s a sprung submass).  The body point above corner i moves T_i q = z + x_i theta + y_i phi;
the corner network (dynamic stiffness K_i(jw), eq. 5.4) acts on the travel g_i q = u_i - T_i q
(compression positive) and the tyre Z_i = k_eq + jw c_eq on r_i - u_i, r the measured post
FRF.  Per frequency

    [-w^2 M + sum_i K_i g_i g_i^T + sum_i Z_i e_i e_i^T + Z_s g_s g_s^T] q = sum_i Z_i e_i r_i

Nonlinear elements enter through describing functions at the run's measured amplitudes:
the tyre (eq. 5.7-5.8, ``VerticalTyre.harmonic``) and a bilinear (digressive) damper across
the wheel, whose first-harmonic excess damping is :func:`bilinear_excess_gain`.
Outputs (per metre of FL post): body and hub accelerations, dynamic pad load, strut
displacement ((g_i q - F_net / k_inst) / IR).
"""

from __future__ import annotations

import numpy as np

from inerter.model.networks import parse_network
from inerter.model.tyres import make_vertical_tyre
from inerter.solver.refine.model import AXLE_OF, AXLES, RefineModel

_NET_CACHE: dict = {}


def _net(expr: str):
    if expr not in _NET_CACHE:
        _NET_CACHE[expr] = parse_network(expr)
    return _NET_CACHE[expr]


def bilinear_excess_gain(v_amp, knee, dc) -> np.ndarray:
    """First-harmonic equivalent damping [N s/m] of the excess force of a bilinear damper.

    The excess over the low-speed rate is a dead zone: f(v) = dc (|v| - knee) sign(v) above
    the knee velocity; for v = V sin(wt) its describing function is

    ``N(V) = dc [1 - (2/pi) (asin(rho) + rho sqrt(1 - rho^2))]``, rho = knee / V (0 for V <= knee).

    Parameters
    ----------
    v_amp : array_like
        Velocity amplitude V [m/s].
    knee : float
        Knee velocity [m/s].
    dc : float
        High-speed rate minus low-speed rate [N s/m] (negative for a digressive damper).
    """
    v = np.maximum(np.asarray(v_amp, float), 1e-12)
    rho = np.clip(knee / v, 0.0, 1.0)
    return dc * (1.0 - (2.0 / np.pi) * (np.arcsin(rho) + rho * np.sqrt(1.0 - rho**2)))


def describing_tyre(tyre, x_amp, v_amp, nodes: int = 16) -> tuple:
    """First-harmonic (k_eq, c_eq) of a tyre at deflection and rate amplitudes.

    The formula of ``VerticalTyre.harmonic`` (``k_eq = (4/pi) int_0^{pi/2} k_t(X sin t) sin^2 t dt``,
    likewise c_eq) with ``nodes`` Gauss-Legendre nodes instead of 96: the integrands are smooth,
    16 nodes agree with 96 to < 1e-6 relative for the exponential law at rig amplitudes (tested).
    """
    s, weight = _nodes(nodes)
    x = np.abs(np.asarray(x_amp, float))[..., None] * s
    v = np.abs(np.asarray(v_amp, float))[..., None] * s
    return np.sum(tyre.stiffness(x) * weight, axis=-1), np.sum(tyre.damping(v) * weight, axis=-1)


_NODES: dict = {}


def _nodes(n: int) -> tuple:
    """sin(t) and (4/pi) w sin^2(t) at n Gauss-Legendre nodes on [0, pi/2] (cached)."""
    if n not in _NODES:
        t, w = np.polynomial.legendre.leggauss(n)
        t = (t + 1.0) * np.pi / 4.0
        w = w * np.pi / 4.0
        _NODES[n] = (np.sin(t), (4.0 / np.pi) * w * np.sin(t) ** 2)
    return _NODES[n]


def geometry(m: RefineModel) -> tuple:
    """Corner positions x (ahead of CoG) and y (left) [m]."""
    tf, tr = m.track_front / 2, m.track_rear / 2
    return np.array([m.a, m.a, -m.b, -m.b]), np.array([tf, -tf, tr, -tr])


def predict(m: RefineModel, runs) -> list:
    """Model FRFs of the runs' measured channels: per run, channel -> complex (4, m).

    Runs sharing a frequency grid are solved together (one batched linear solve).
    """
    groups: dict = {}
    for j, r in enumerate(runs):
        groups.setdefault((r.freq.size, float(r.freq[0]), float(r.freq[-1])), []).append(j)
    out = [None] * len(runs)
    for idx in groups.values():
        res = _predict_group(m, [runs[j] for j in idx])
        for j, p in zip(idx, res, strict=True):
            out[j] = p
    return out


def _predict_group(m: RefineModel, runs: list) -> list:
    om = runs[0].omega
    R, nf = len(runs), om.size
    sub = m.extra.get("submass")
    nq = 8 if sub else 7
    x, y = geometry(m)
    T = np.zeros((4, nq))
    T[:, 0], T[:, 1], T[:, 2] = 1.0, x, y
    g = -T.copy()
    for i in range(4):
        g[i, 3 + i] += 1.0
    Knet = np.empty((R, 4, nf), complex)
    kinst = np.full((R, 4), np.inf)
    mu = np.empty((R, 4))
    cache: dict = {}
    c_lo = np.zeros((R, 4))
    for j, r in enumerate(runs):
        if r.setup not in cache:
            vals = {ax: m.values(r.setup, ax) for ax in AXLES}
            net = _net(m.expression_for(r.setup))
            cache[r.setup] = (
                vals,
                {ax: net.dynamic_stiffness(om, vals[ax]) for ax in AXLES},  # eq. (5.4)
                m.unsprung(r.setup),
            )
        vals, ds, mu_s = cache[r.setup]
        mu[j] = mu_s
        for i, ax in enumerate(AXLE_OF):
            Knet[j, i] = ds[ax]
            c_lo[j, i] = vals[ax].get("c_s", 0.0)
            if m.installation_spring and m.installation_spring in vals[ax]:
                kinst[j, i] = vals[ax][m.installation_spring]
    K = Knet
    dig = m.extra.get("digressive")
    if dig:
        vel = np.stack([r.wheel_vel_amp for r in runs])
        knee = np.array([dig[f"knee_{ax}"] for ax in AXLE_OF])[None, :, None]
        chi = np.array([dig[f"c_high_{ax}"] for ax in AXLE_OF])[None, :, None]
        K = Knet + 1j * om * bilinear_excess_gain(vel, knee, chi - c_lo[:, :, None])
    xt = np.stack([r.tyre_defl_amp for r in runs])  # (R, 4, nf)
    Z = np.empty((R, 4, nf), complex)
    for ax, sl in (("front", slice(0, 2)), ("rear", slice(2, 4))):
        tyre = make_vertical_tyre(m.tyre["model"], m.tyre[ax])
        k, c = describing_tyre(tyre, xt[:, sl], om * xt[:, sl])  # eq. (5.7)-(5.8), first harmonic
        Z[:, sl] = k + 1j * om * c
    post = np.stack([r.post for r in runs])
    M = np.zeros((R, nq, nq))
    M[:, 0, 0] = m.sprung_mass - (sub["mass"] if sub else 0.0)  # the static sprung mass holds the submass
    M[:, 1, 1], M[:, 2, 2] = m.pitch_inertia, m.roll_inertia
    M[:, 3:7, 3:7] = mu[:, :, None] * np.eye(4)
    gg = np.einsum("ia,ib->iab", g, g)
    D = -(om**2)[None, :, None, None] * M[:, None] + np.einsum("rif,iab->rfab", K, gg)
    for i in range(4):
        D[:, :, 3 + i, 3 + i] += Z[:, i]
    if sub:
        gs = np.zeros(nq)
        gs[7], gs[0], gs[1] = 1.0, -1.0, -sub.get("x", 0.0)
        D[:, :, 7, 7] += -(om**2) * sub["mass"]
        D = D + (sub["stiffness"] + 1j * om * sub["damping"])[None, :, None, None] * np.outer(gs, gs)
    rhs = np.zeros((R, nf, nq), complex)
    rhs[:, :, 3:7] = np.swapaxes(Z * post, 1, 2)
    q = np.linalg.solve(D, rhs[..., None])[..., 0]  # (R, nf, nq)
    travel = np.swapaxes(q @ g.T, 1, 2)  # (R, 4, nf)
    body = np.swapaxes(q @ T.T, 1, 2)
    hub = np.swapaxes(q[:, :, 3:7], 1, 2)
    w2 = om**2
    ir = np.asarray(m.installation_ratio, float)[None, :, None]
    strut = (travel - Knet * travel / kinst[:, :, None]) / ir
    ba, ha, pl = -w2 * body, -w2 * hub, Z * (post - hub)
    return [
        {"body_acc": ba[j], "hub_acc": ha[j], "pad_load": pl[j], "strut_disp": strut[j]} for j in range(R)
    ]
