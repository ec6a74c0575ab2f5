"""9-DOF single-track vehicle with pitch, heave, unsprung masses and wheel spins (appendix B).

The model of fig. 6-3: a sprung body (longitudinal, lateral, yaw, heave, pitch),
front and rear unsprung masses moving vertically and front and rear wheels
spinning, eq. (B.1)-(B.14); roll is neglected as in the thesis.  Suspension
forces come from the per-corner networks' state space (the estimated or
refined ride model) and the nonlinear vertical tyre; planar tyre forces from a
combined-slip tyre whose slips lag their steady-state values through
load-dependent relaxation lengths, eq. (6.9).

Frames and signs (SI): x forward, y left, z up.  Pitch ``phi`` is positive
nose-down.  Vertical coordinates are perturbations from the static
equilibrium, in the road-aligned frame (small angles), so the
``q*u``, ``q*w`` and ``u*w`` coupling terms of eq. (B.12) cancel against the
kinematics of a road-aligned heave and are not written.  Suspension
compression and tyre deflection are positive in compression.

Instead of the global position ``x_v, y_v`` and heading ``Psi_v`` of eq.
(B.14) the state holds the lateral offset ``n`` from the track centreline
(eq. 6.24's ``d``) and the heading relative to the centreline
``xi = Psi_v - Psi_t`` (Casanova's curvilinear coordinates); the global pose
follows from the track at any time.  The independent variable is the
centreline distance ``s``, eq. (6.21)-(6.23).

Everything here is written in casadi operations so that one function builds
both the numeric model (floats) and the symbolic one (SX) used by the MLOA
solver for exact derivatives.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any, Protocol

import casadi as ca
import numpy as np

G = 9.81  # [m/s^2]
#: smallest ``1 - n kappa_t`` in dt/ds (eq. 6.23; :meth:`SingleTrackModel.time_per_distance`) [-]
MIN_PATH_FACTOR = 0.05

#: Names of the mechanical states, in order (network states follow them).
STATE_NAMES: tuple[str, ...] = (
    "n", "xi", "u", "v", "r",            # offset [m], rel. heading [rad], body vel. [m/s], yaw rate [rad/s]
    "phi", "q", "z_s", "w",              # pitch [rad] (nose-down +), pitch rate, heave [m], heave rate
    "z_uf", "w_uf", "z_ur", "w_ur",      # unsprung heave [m] and rate [m/s]
    "omega_f", "omega_r",                # wheel spin [rad/s]
    "kappa_f", "kappa_r", "alpha_f", "alpha_r",  # transient slips, eq. (6.9)
    "t",                                 # elapsed time [s], eq. (6.25)-(6.27)
)
N_MECH = len(STATE_NAMES)
IDX = {name: i for i, name in enumerate(STATE_NAMES)}

#: Names of the exogenous inputs at one distance point (road and track).
INPUT_NAMES: tuple[str, ...] = ("kappa_t", "zr_f", "dzr_f", "zr_r", "dzr_r")


class VehicleParts(Protocol):
    """Force submodels the dynamics needs (casadi-symbol friendly).

    Every method takes and returns casadi SX/MX or floats; axle values are
    totals over the axle's two wheels.
    """

    def tyre_forces(self, axle: str, kappa: Any, alpha: Any, fz: Any) -> tuple[Any, Any]:
        """Combined-slip planar forces (Fx, Fy) [N] of one axle in the wheel frame."""

    def relaxation_lengths(self, axle: str, fz: Any) -> tuple[Any, Any]:
        """Longitudinal and lateral relaxation lengths [m] at axle load ``fz`` [N]."""

    def aero(self, h_f: Any, h_r: Any, speed: Any) -> tuple[Any, Any, Any]:
        """Drag [N], front and rear downforce [N] at ride heights [m] and speed [m/s]."""

    def drive_torque(self, throttle: Any, omega_r: Any, speed: Any) -> Any:
        """Engine torque at the rear wheels [N m] (engine map x gear chosen by speed)."""

    def brake_torques(self, brake: Any) -> tuple[Any, Any]:
        """Front and rear axle brake torques [N m] at pedal ``brake`` in [0, 1] (with bias)."""

    def rolling_resistance(self, fz_total: Any, speed: Any) -> Any:
        """Rolling-resistance force [N]."""


@dataclass(frozen=True)
class Chassis:
    """Rigid-body numbers of the single-track model (axle totals).

    Parameters
    ----------
    m_s : float
        Sprung mass [kg].
    m_uf, m_ur : float
        Front and rear unsprung mass, both wheels [kg].
    i_yy, i_zz : float
        Sprung-body pitch and yaw inertia about its CoG [kg m^2].
    a, b : float
        CoG to front and rear axle [m].
    h_cog : float
        CoG height above ground [m].
    r_wf, r_wr : float
        Wheel rolling radii [m].
    j_wf, j_wr : float
        Spin inertia of both wheels of an axle [kg m^2] (rear includes driveline).
    ride_height_f, ride_height_r : float
        Static ride heights [m] at the axles (aero map inputs).
    h_pitch : float
        Height at which longitudinal tyre forces reach the body [m]; 0 = ground
        (no anti-dive/anti-squat geometry).
    """

    m_s: float
    m_uf: float
    m_ur: float
    i_yy: float
    i_zz: float
    a: float
    b: float
    h_cog: float
    r_wf: float
    r_wr: float
    j_wf: float
    j_wr: float
    ride_height_f: float
    ride_height_r: float
    h_pitch: float = 0.0

    @property
    def m_total(self) -> float:
        return self.m_s + self.m_uf + self.m_ur

    @property
    def wheelbase(self) -> float:
        return self.a + self.b

    def static_spring_loads(self) -> tuple[float, float]:
        """Static sprung load on the front and rear springs [N]."""
        l = self.wheelbase
        return self.m_s * G * self.b / l, self.m_s * G * self.a / l

    def static_tyre_loads(self) -> tuple[float, float]:
        """Static vertical load on the front and rear tyres [N]."""
        f, r = self.static_spring_loads()
        return f + self.m_uf * G, r + self.m_ur * G


@dataclass(frozen=True)
class AxleSuspension:
    """One axle's suspension (both corners) and vertical tyres.

    Parameters
    ----------
    A, B, C, D, b_direct : arrays
        Block state space of the axle's networks driven by the suspension
        compression rate [m/s]: ``x' = A x + B v``, ``F = C x + D v + b_direct dv/dt``
        (the sum of the corners' realisations, wheel-equivalent).
    tyre_force : callable
        ``tyre_force(x, v)`` -> dynamic vertical force of the axle's tyres [N]
        at deflection ``x`` [m] (compression +) and rate ``v`` [m/s].
    """

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: float
    b_direct: float
    tyre_force: Callable[[Any, Any], Any]

    @property
    def n_states(self) -> int:
        return int(np.asarray(self.A).shape[0])


def combine_corners(realisations: Sequence[Any]) -> tuple[np.ndarray, np.ndarray, np.ndarray, float, float]:
    """Put corner realisations in parallel (same compression rate, forces add).

    Parameters
    ----------
    realisations : sequence
        Objects with ``A (n,n), B (n,), C (n,), D, b_direct`` (``realise()`` output).

    Returns
    -------
    A, B, C, D, b_direct
        Block-diagonal axle state space.
    """
    blocks = [np.atleast_2d(np.asarray(r.A, float)) for r in realisations]
    sizes = [blk.shape[0] if blk.size else 0 for blk in blocks]
    n = sum(sizes)
    A = np.zeros((n, n))
    B = np.zeros(n)
    C = np.zeros(n)
    k = 0
    for r, m in zip(realisations, sizes, strict=True):
        if m:
            A[k:k + m, k:k + m] = np.asarray(r.A, float).reshape(m, m)
            B[k:k + m] = np.asarray(r.B, float).reshape(m)
            C[k:k + m] = np.asarray(r.C, float).reshape(m)
        k += m
    D = float(sum(float(np.asarray(r.D)) for r in realisations))
    bd = float(sum(float(np.asarray(r.b_direct)) for r in realisations))
    return A, B, C, D, bd


def residualise(A, B, C, D, lam_cut: float):
    """Remove network modes faster than ``lam_cut`` by singular perturbation.

    Modes with ``|lambda| > lam_cut`` [1/s] (e.g. an installation spring in
    series with a damper: ``k/c`` of several thousand 1/s) are far above the
    ride band; explicit RK4 would need a step below ``2.8/|lambda|`` for them.
    They are decoupled (real Schur form + Sylvester equation) and set to their
    quasi-steady state, so the admittance is exact at DC and its error grows
    like ``omega / |lambda|`` (about 6 % in the fast branch at 40 Hz for
    ``|lambda| = 4400 1/s``).

    Parameters
    ----------
    A (n, n), B (n,), C (n,), D : network realisation (input rate [m/s], output force [N]).
    lam_cut : float
        Modes faster than this are residualised [1/s].

    Returns
    -------
    A_r, B_r, C_r, D_r
        Reduced realisation in modal coordinates (zero state = static equilibrium).
    """
    from scipy.linalg import schur, solve_sylvester

    A = np.atleast_2d(np.asarray(A, float))
    B = np.asarray(B, float).reshape(-1)
    C = np.asarray(C, float).reshape(-1)
    n = A.shape[0]
    if n == 0:
        return A, B, C, float(D)
    S, Z, k = schur(A, output="real", sort=lambda re, im: np.hypot(re, im) <= lam_cut)
    if k == n:
        return A, B, C, float(D)
    S11, S12, S22 = S[:k, :k], S[:k, k:], S[k:, k:]
    bz, cz = Z.T @ B, C @ Z
    X = solve_sylvester(S11, -S22, S12) if k else np.zeros((0, n - k))
    b1 = bz[:k] + X @ bz[k:]
    c2 = cz[k:] - cz[:k] @ X
    d_r = float(D) - float(c2 @ np.linalg.solve(S22, bz[k:]))
    return S11, b1, cz[:k], d_r


def _smooth_min(a, b, eps: float):
    """min(a, b) blended over ``|a - b| < eps`` (a hyperbola; differentiable)."""
    return 0.5 * (a + b - ca.sqrt((a - b) ** 2 + eps * eps))


def _smooth_max0(x, eps: float):
    """max(x, 0) with a C1 quadratic blend over ``|x| < eps`` (differentiable lift-off, exact outside)."""
    blend = (x + eps) ** 2 / (4.0 * eps)
    return ca.if_else(x >= eps, x, ca.if_else(x <= -eps, 0.0, blend))


@dataclass
class SingleTrackModel:
    """The 9-DOF single-track car: chassis numbers, axle suspensions and force submodels.

    Call :meth:`time_derivative` for dx/dt (eq. B.12-B.13) and
    :meth:`space_derivative` for dx/ds (eq. 6.21-6.23).
    """

    chassis: Chassis
    front: AxleSuspension
    rear: AxleSuspension
    parts: VehicleParts
    min_speed: float = 2.0           # [m/s] guard of the time-space factor
    liftoff_width: float = 50.0      # [N] smoothing of tyre lift-off
    torque_smoothing: float = 20.0   # [N m] smoothing of the threshold torque caps
    _mass_inv: np.ndarray = field(init=False, repr=False)

    def __post_init__(self) -> None:
        c = self.chassis
        bf, br = self.front.b_direct, self.rear.b_direct
        # vertical mass matrix on [w_dot, q_dot, w_uf_dot, w_ur_dot]: a network's
        # direct inertance couples body and wheel accelerations (F = ... + b dv/dt)
        M = np.array([
            [c.m_s + bf + br, -c.a * bf + c.b * br, -bf, -br],
            [-c.a * bf + c.b * br, c.i_yy + c.a ** 2 * bf + c.b ** 2 * br, c.a * bf, -c.b * br],
            [-bf, c.a * bf, c.m_uf + bf, 0.0],
            [-br, -c.b * br, 0.0, c.m_ur + br],
        ])
        self._mass_inv = np.linalg.inv(M)

    @property
    def n_states(self) -> int:
        return N_MECH + self.front.n_states + self.rear.n_states

    def state_names(self) -> list[str]:
        return list(STATE_NAMES) + [f"net_f{i}" for i in range(self.front.n_states)] + [
            f"net_r{i}" for i in range(self.rear.n_states)]

    # ------------------------------------------------------------------
    def outputs(self, x, steer, u_tb, inp) -> dict[str, Any]:
        """Forces and derived signals at state ``x`` (casadi or float vector).

        Parameters
        ----------
        x : vector (n_states,)
            State, order :meth:`state_names`.
        steer : scalar
            Road-wheel steering angle [rad].
        u_tb : scalar
            Closed-loop throttle/brake control in [-1, 1], eq. (6.13).
        inp : vector (5,)
            Exogenous inputs ``INPUT_NAMES``: track curvature [1/m], road height
            [m] and road slope dz/ds [-] under the front and rear wheels.
        """
        c = self.chassis
        S = {name: x[i] for i, name in enumerate(STATE_NAMES)}
        nf = self.front.n_states
        xf = x[N_MECH:N_MECH + nf]
        xr = x[N_MECH + nf:self.n_states]
        u, v, r = S["u"], S["v"], S["r"]
        us = ca.fmax(u, self.min_speed)
        speed = ca.sqrt(u * u + v * v)

        # vertical kinematics: body points above the axles, compressions, ride heights
        zbf = S["z_s"] - c.a * S["phi"]
        zbr = S["z_s"] + c.b * S["phi"]
        wbf = S["w"] - c.a * S["q"]
        wbr = S["w"] + c.b * S["q"]
        comp_f, comp_r = S["z_uf"] - zbf, S["z_ur"] - zbr
        rate_f, rate_r = S["w_uf"] - wbf, S["w_ur"] - wbr
        h_f, h_r = c.ride_height_f + zbf, c.ride_height_r + zbr

        # vertical tyre: deflection from road, smooth lift-off (contact cannot pull)
        fz0f, fz0r = c.static_tyre_loads()
        xtf, xtr = inp[1] - S["z_uf"], inp[3] - S["z_ur"]
        vtf, vtr = inp[2] * u - S["w_uf"], inp[4] * u - S["w_ur"]
        fzf = _smooth_max0(fz0f + self.front.tyre_force(xtf, vtf), self.liftoff_width)
        fzr = _smooth_max0(fz0r + self.rear.tyre_force(xtr, vtr), self.liftoff_width)

        # tyre slips (steady state), wheel-frame velocities
        vyf_b = v + c.a * r
        cd, sd = ca.cos(steer), ca.sin(steer)
        vxw_f = ca.fmax(u * cd + vyf_b * sd, self.min_speed)
        vyw_f = -u * sd + vyf_b * cd
        alpha_f_ss = -ca.atan(vyw_f / vxw_f)
        alpha_r_ss = -ca.atan((v - c.b * r) / us)
        kappa_f_ss = (S["omega_f"] * c.r_wf - vxw_f) / vxw_f
        kappa_r_ss = (S["omega_r"] * c.r_wr - us) / us

        fxw_f, fyw_f = self.parts.tyre_forces("front", S["kappa_f"], S["alpha_f"], fzf)
        fx_r, fy_r = self.parts.tyre_forces("rear", S["kappa_r"], S["alpha_r"], fzr)
        fx_f = fxw_f * cd - fyw_f * sd
        fy_f = fxw_f * sd + fyw_f * cd

        drag, lift_f, lift_r = self.parts.aero(h_f, h_r, speed)
        throttle = ca.fmax(u_tb, 0.0)
        brake = ca.fmax(-u_tb, 0.0)
        t_drive = self.parts.drive_torque(throttle, S["omega_r"], speed)
        t_bf, t_br = self.parts.brake_torques(brake)
        hold_fn = getattr(self.parts, "limiter_hold", None)
        hold = hold_fn(S["omega_r"], speed, t_br + fx_r * c.r_wr, c.j_wr) if hold_fn else None
        if hold is not None:
            # the rev limiter as a governor (powertrain.limiter_hold): the map's torque, or the
            # torque that holds the engine at its limit, whichever is smaller, never below zero
            w = self.torque_smoothing
            t_drive = _smooth_min(t_drive, _smooth_max0(hold, w), w)
        caps = getattr(self.parts, "torque_caps", None)
        if caps is not None:
            # the driver at the threshold: torques capped by what the tyres can take at the
            # quasi-static loads (static + downforce + longitudinal transfer of the current tyre
            # forces), so load fluctuations from the road still slip the tyres
            transfer = (fx_f + fx_r - drag) * c.h_cog / (c.a + c.b)
            cap_f, cap_r = caps(fz0f + lift_f - transfer, fz0r + lift_r + transfer, fyw_f, fy_r)
            if cap_f is not None:
                w = self.torque_smoothing
                if getattr(self.parts, "keep_bias", False):
                    # the driver eases the pedal until the first axle is at its threshold: the
                    # brake bias is kept (as in the QSS envelope), the other axle keeps a reserve
                    tf1, tr1 = self.parts.brake_torques(1.0)
                    tf1, tr1 = ca.fmax(tf1, 1e-6), ca.fmax(tr1, 1e-6)
                    b_cap = _smooth_min(cap_f / tf1, cap_r / tr1, w / (tf1 + tr1))
                    brake = ca.fmax(_smooth_min(brake, b_cap, w / (tf1 + tr1)), 0.0)
                    t_bf, t_br = self.parts.brake_torques(brake)
                t_bf = _smooth_min(t_bf, cap_f, w)
                # rear: the net of engine (drive or engine braking) and brake torque is capped both
                # ways (traction control, no locking on the overrun); the engine side takes the cut
                net_r = t_drive - t_br
                net_r = -_smooth_min(-_smooth_min(net_r, cap_r, w), cap_r, w)
                t_drive = net_r + t_br
        f_roll = self.parts.rolling_resistance(fzf + fzr, speed)
        return dict(speed=speed, us=us, h_f=h_f, h_r=h_r, comp_f=comp_f, comp_r=comp_r,
                    rate_f=rate_f, rate_r=rate_r, fz_f=fzf, fz_r=fzr, xf=xf, xr=xr,
                    kappa_f_ss=kappa_f_ss, kappa_r_ss=kappa_r_ss, alpha_f_ss=alpha_f_ss,
                    alpha_r_ss=alpha_r_ss, fx_f=fx_f, fy_f=fy_f, fx_r=fx_r, fy_r=fy_r,
                    fxw_f=fxw_f, drag=drag, lift_f=lift_f, lift_r=lift_r, t_drive=t_drive,
                    t_bf=t_bf, t_br=t_br, f_roll=f_roll, vxw_f=vxw_f, S=S)

    def time_derivative(self, x, steer, u_tb, inp):
        """dx/dt of the 9-DOF model, eq. (B.12)-(B.13), plus network and slip states.

        Returns
        -------
        xdot : casadi vector (n_states,)
            Time derivative; the last mechanical entry (``t``) is 1.
        out : dict
            The intermediate signals of :meth:`outputs`.
        """
        c = self.chassis
        o = self.outputs(x, steer, u_tb, inp)
        S = o["S"]
        u, v, r = S["u"], S["v"], S["r"]
        mt = c.m_total
        me = c.m_uf * c.a - c.m_ur * c.b

        # planar body, eq. (B.12) rows 1, 2, 5 with (B.13)
        fx_sum = o["fx_f"] + o["fx_r"] - o["drag"] - o["f_roll"]
        du = (fx_sum + mt * r * v - (c.m_ur * c.b - c.m_uf * c.a) * r * r) / mt
        fy_sum = o["fy_f"] + o["fy_r"]
        mz = c.a * o["fy_f"] - c.b * o["fy_r"]
        izt = c.i_zz + c.m_uf * c.a ** 2 + c.m_ur * c.b ** 2
        # [mt me; me izt] [v_dot; r_dot] = [fy - mt r u; mz - me r u]
        det = mt * izt - me * me
        rhs1, rhs2 = fy_sum - mt * r * u, mz - me * r * u
        dv = (izt * rhs1 - me * rhs2) / det
        dr = (mt * rhs2 - me * rhs1) / det

        # suspension networks: x' = A x + B v, F = C x + D v (+ b dv/dt in the mass matrix)
        fs = self.front
        rs = self.rear
        dxf = ca.mtimes(ca.DM(fs.A), o["xf"]) + ca.DM(fs.B) * o["rate_f"] if fs.n_states else ca.SX(0, 1)
        dxr = ca.mtimes(ca.DM(rs.A), o["xr"]) + ca.DM(rs.B) * o["rate_r"] if rs.n_states else ca.SX(0, 1)
        fnf = (ca.dot(ca.DM(fs.C), o["xf"]) if fs.n_states else 0.0) + fs.D * o["rate_f"]
        fnr = (ca.dot(ca.DM(rs.C), o["xr"]) if rs.n_states else 0.0) + rs.D * o["rate_r"]

        # vertical dynamics (perturbation from static equilibrium), eq. (B.12) rows 3, 4, 6, 7
        fxt = o["fx_f"] + o["fx_r"]
        fz0f, fz0r = c.static_tyre_loads()
        rhs = ca.vertcat(
            fnf + fnr - o["lift_f"] - o["lift_r"],
            -c.a * fnf + c.b * fnr + c.a * o["lift_f"] - c.b * o["lift_r"]
            - (c.h_cog - c.h_pitch) * fxt,
            (o["fz_f"] - fz0f) - fnf,
            (o["fz_r"] - fz0r) - fnr,
        )
        acc = ca.mtimes(ca.DM(self._mass_inv), rhs)

        # wheel spin, eq. (B.12)-(B.13) rows 8, 9 (brake torque opposes a forward spin)
        dwf = (-o["t_bf"] - o["fxw_f"] * c.r_wf) / c.j_wf
        dwr = (o["t_drive"] - o["t_br"] - o["fx_r"] * c.r_wr) / c.j_wr

        # transient slips: (sigma/|Vx|) dx'/dt + x' = x_ss, eq. (6.9)
        skf, saf = self.parts.relaxation_lengths("front", o["fz_f"])
        skr, sar = self.parts.relaxation_lengths("rear", o["fz_r"])
        vf, vr = o["vxw_f"], o["us"]
        dkf = vf / skf * (o["kappa_f_ss"] - S["kappa_f"])
        dkr = vr / skr * (o["kappa_r_ss"] - S["kappa_r"])
        daf = vf / saf * (o["alpha_f_ss"] - S["alpha_f"])
        dar = vr / sar * (o["alpha_r_ss"] - S["alpha_r"])

        # curvilinear pose: n' and xi' (the track curvature enters through d/ds below)
        dn = u * ca.sin(S["xi"]) + v * ca.cos(S["xi"])
        dxi = r
        xdot = ca.vertcat(dn, dxi, du, dv, dr, S["q"], acc[1], S["w"], acc[0],
                          S["w_uf"], acc[2], S["w_ur"], acc[3], dwf, dwr,
                          dkf, dkr, daf, dar, 1.0, dxf, dxr)
        o.update(fn_f=fnf, fn_r=fnr, du=du, dv=dv, dr=dr)
        return xdot, o

    def time_per_distance(self, x, kappa_t):
        """dt/ds of a car off the centreline, eq. (6.23).

        ``F_ts = (1 - n kappa_t) / (u cos xi - v sin xi)``, guarded below by
        ``min_speed`` so a spun car gives a large but finite time, and with ``1 - n kappa_t``
        at least :data:`MIN_PATH_FACTOR`: a car beyond the centre of the centreline's curvature
        (``n kappa_t > 1``, far off the track on the inside of a tight corner) would otherwise
        run the lap's time backwards and look fast (Budapest, 20 m off the track at 2.4 km).
        Inside the track limits ``1 - n kappa_t >= 1 - w / R`` (0.4 for a 6 m half-width and a
        10 m radius), so the guard does not act there.
        """
        n, xi, u, v = x[IDX["n"]], x[IDX["xi"]], x[IDX["u"]], x[IDX["v"]]
        vs = u * ca.cos(xi) - v * ca.sin(xi)
        return ca.fmax(1.0 - n * kappa_t, MIN_PATH_FACTOR) / ca.fmax(vs, self.min_speed)

    def space_derivative(self, x, steer, u_tb, inp):
        """dx/ds = F_ts * f(x, u), eq. (6.21); the heading is made track-relative.

        Returns
        -------
        dxds : casadi vector (n_states,)
        out : dict
            Signals of :meth:`outputs` plus ``f_ts`` [s/m].
        """
        xdot, o = self.time_derivative(x, steer, u_tb, inp)
        fts = self.time_per_distance(x, inp[0])
        dxds = fts * xdot
        # xi = Psi_v - Psi_t: d(Psi_t)/ds = kappa_t
        dxds[IDX["xi"]] = dxds[IDX["xi"]] - inp[0]
        o["f_ts"] = fts
        return dxds, o


def _time_jacobian(model: SingleTrackModel) -> ca.Function:
    """``J(x)``: the Jacobian of dx/dt with the steering and the pedal at 0 and a flat straight road."""
    x = ca.SX.sym("x", model.n_states)
    xdot, _ = model.time_derivative(x, 0.0, 0.0, ca.DM.zeros(len(INPUT_NAMES)))
    return ca.Function("car_jacobian", [x], [ca.jacobian(xdot, x)])


def stability_step(model: SingleTrackModel, speeds, safety: float = 0.8) -> np.ndarray:
    """Largest stable RK4 distance step [m] at each speed, from the linearised car.

    The time-domain Jacobian at straight running is computed by casadi; RK4 is
    stable for ``|lambda| dt < 2.78`` on the negative real axis (2.83 on the
    imaginary one), so ``ds = safety * 2.78 V / max |lambda|``.

    Parameters
    ----------
    speeds : array
        Forward speeds [m/s].
    """
    jac = _time_jacobian(model)
    out = []
    for v in np.atleast_1d(np.asarray(speeds, float)):
        lam = np.abs(np.linalg.eigvals(np.asarray(jac(static_state(model, float(v)))))).max()
        out.append(safety * 2.78 * v / max(lam, 1e-9))
    return np.asarray(out)


#: the vertical block of the state: body pitch and heave, both unsprung masses (network states follow)
VERTICAL_STATES = ("phi", "q", "z_s", "w", "z_uf", "w_uf", "z_ur", "w_ur")


def vertical_modes(model: SingleTrackModel, speed: float) -> tuple[np.ndarray, np.ndarray]:
    """Damped vertical modes of the car rolling straight at ``speed`` [m/s], lowest first.

    The eigenvalues of the time-domain Jacobian's vertical block (body pitch and heave, the
    unsprung masses and the suspension-network states) at :func:`static_state`: the tyres
    linearised at static, the aero map's ride-height stiffness at that speed.

    Returns
    -------
    f : array [Hz]
        Undamped natural frequencies ``|lambda| / 2 pi`` of the oscillatory modes.
    zeta : array [-]
        Their damping ratios ``-Re(lambda) / |lambda|``.
    """
    J = np.asarray(_time_jacobian(model)(static_state(model, speed)))
    vert = [IDX[k] for k in VERTICAL_STATES] + list(range(N_MECH, model.n_states))
    lam = np.linalg.eigvals(J[np.ix_(vert, vert)])
    lam = lam[lam.imag > 1e-6]
    lam = lam[np.argsort(np.abs(lam))]
    return np.abs(lam) / (2 * np.pi), -lam.real / np.abs(lam)


def static_state(model: SingleTrackModel, speed: float) -> np.ndarray:
    """State at the static equilibrium rolling straight at ``speed`` [m/s] (perturbations zero)."""
    x = np.zeros(model.n_states)
    c = model.chassis
    x[IDX["u"]] = speed
    x[IDX["omega_f"]] = speed / c.r_wf
    x[IDX["omega_r"]] = speed / c.r_wr
    return x


def rk4_step(f: Callable, x, s_inputs: Sequence[Any], h):
    """One classical Runge-Kutta step of ``dx/ds = f(x, p)``.

    Parameters
    ----------
    f : callable
        ``f(x, p) -> dx/ds``.
    x : vector
        State at the start of the step.
    s_inputs : (p0, p_mid, p1)
        The exogenous inputs at the start, middle and end of the step (keeps the
        fourth order for distance-varying inputs).
    h : float or symbol
        Step [m].
    """
    p0, pm, p1 = s_inputs
    k1 = f(x, p0)
    k2 = f(x + 0.5 * h * k1, pm)
    k3 = f(x + 0.5 * h * k2, pm)
    k4 = f(x + h * k3, p1)
    return x + h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
