"""Driver models of the lap-time simulation (section 6.2.7, eq. 6.13-6.17, 6.39).

Three small controllers, each chosen by name from a registry:

- steering (:data:`STEERING_DRIVERS`): ``"preview"``, the nonlinear path-preview
  controller of Casanova (2000), eq. (6.15)-(6.17), with saturated terms;
- throttle/brake (:data:`PEDAL_DRIVERS`): ``"yaw-feedback"``, the single
  pedal of eq. (6.13) corrected by the yaw-rate feedback of eq. (6.14);
- speed tracking (:data:`SPEED_DRIVERS`): ``"pid"``, the closed loop that turns
  the curvature-limited speed profile of eq. (6.39) into an initial guess.

All functions use casadi operations, so they accept floats and casadi symbols.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, fields
from typing import Any

import casadi as ca
import numpy as np

from inerter.errors import InputError

STEERING_DRIVERS: dict[str, type] = {}
PEDAL_DRIVERS: dict[str, type] = {}
SPEED_DRIVERS: dict[str, type] = {}


def _register(registry: dict, name: str) -> Callable[[type], type]:
    def deco(cls: type) -> type:
        registry[name] = cls
        cls.name = name
        return cls
    return deco


#: field metadata of a driver parameter that must be > 0 (a limit, a width, a time; every other
#: number is a gain or a weight and must be >= 0)
POSITIVE = {"positive": True}


def check_driver_params(registry: dict, name: str, params: dict) -> None:
    """Raise an InputError (field: the parameter's name) for an unknown driver, an unknown
    parameter, a value of the wrong type (the dataclass default's: number, bool, string or
    sequence of numbers; ``kd: auto`` of the PID is resolved before), a negative number (or
    one that is not > 0 where the field's metadata is :data:`POSITIVE`), or a string not
    among the field's ``choices``."""
    if name not in registry:
        raise InputError(f"unknown driver {name!r}", field="model",
                         expected="one of " + ", ".join(sorted(registry)))
    known = {f.name: f for f in fields(registry[name])}
    for key, value in params.items():
        if key not in known:
            raise InputError("unknown parameter", field=str(key),
                             expected=f"one of {', '.join(sorted(known))} (driver {name!r})")
        meta = known[key].metadata
        d = known[key].default
        if isinstance(d, bool):
            ok, kind = isinstance(value, bool), "true or false"
        elif isinstance(d, (int, float)):
            ok, kind = _is_number(value), "a finite number"
        elif isinstance(d, tuple):
            ok = isinstance(value, (list, tuple)) and len(value) > 0 and all(_is_number(v) for v in value)
            kind = "a list of finite numbers"
        else:
            ok, kind = isinstance(value, str), "a string"
        if not ok:
            raise InputError(f"{value!r}", field=str(key), expected=kind)
        if isinstance(d, (int, float, tuple)) and not isinstance(d, bool):
            vals = value if isinstance(d, tuple) else [value]
            positive = bool(meta.get("positive"))
            if any(v < 0 or (positive and v == 0) for v in vals):
                raise InputError(f"{value!r} out of range", field=str(key),
                                 expected="> 0" if positive else ">= 0")
            if "below" in meta and any(v >= meta["below"] for v in vals):
                raise InputError(f"{value!r} out of range", field=str(key),
                                 expected=f">= 0 and < {meta['below']:g}")
        if "choices" in meta and value not in meta["choices"]:
            raise InputError(f"{value!r}", field=str(key), expected="one of " + ", ".join(meta["choices"]))


def _is_number(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and bool(np.isfinite(v))


def make_driver(registry: dict, name: str, **params: Any):
    """Instantiate the driver ``name`` of ``registry`` (parameters checked by
    :func:`check_driver_params`)."""
    check_driver_params(registry, name, params)
    return registry[name](**params)


def _sat(x, limit: float):
    """Smooth saturation ``limit * tanh(x / limit)`` (slope 1 at 0)."""
    return limit * ca.tanh(x / limit)


def _sabs(x, eps: float = 1e-3):
    """Smooth |x|."""
    return ca.sqrt(x * x + eps * eps)


def preview_geometry(track, s: np.ndarray, lever: np.ndarray) -> np.ndarray:
    """Centreline geometry of the preview points, in the centreline frame at ``s``.

    The preview point ``l_i`` lies ``L_i`` ahead of the CoG along the heading,
    eq. (6.15); its error is measured against the path at centreline distance
    ``s + L_i``.  This returns, per distance and lever, the centreline point at
    ``s + L`` expressed in the frame (tangent, normal) at ``s`` and the heading
    change, so that :func:`preview_errors` is a cheap closed form.

    Parameters
    ----------
    track : Track
        With ``position(s)``, ``heading(s)``, ``length``, ``closed``, ``turning``.
    s : array (K,)
        Distances where the driver acts [m].
    lever : array (K, P)
        Preview distances [m] per distance.

    Returns
    -------
    geo : array (K, P, 4)
        ``A`` (along) [m], ``D`` (across) [m], ``sin dpsi``, ``cos dpsi``.
    """
    s = np.asarray(s, float)
    sl = s[:, None] + np.asarray(lever, float)
    x0, y0 = track.position(s)
    x1, y1 = track.position(sl)
    p0 = track.heading(s)
    p1 = track.heading(sl)
    if track.closed:  # the heading gains one turn per lap
        p0 = p0 + track.turning * np.floor_divide(s, track.length)
        p1 = p1 + track.turning * np.floor_divide(sl, track.length)
    dx, dy = x1 - x0[:, None], y1 - y0[:, None]
    c, sn = np.cos(p0)[:, None], np.sin(p0)[:, None]
    along = c * dx + sn * dy
    across = -sn * dx + c * dy
    dpsi = p1 - p0[:, None]
    return np.stack([along, across, np.sin(dpsi), np.cos(dpsi)], axis=-1)


def preview_errors(n, xi, lever: Sequence[Any], geo: Sequence[Sequence[Any]], n_target: Sequence[Any]):
    """Lateral errors of the preview points from the target path, eq. (6.15)-(6.16).

    Parameters
    ----------
    n, xi : scalars
        Lateral offset from the centreline [m] and heading relative to it [rad].
    lever : sequence of P scalars
        Preview distances ``L_i`` [m].
    geo : sequence of P (A, D, sin dpsi, cos dpsi)
        From :func:`preview_geometry`.
    n_target : sequence of P scalars
        Target-path offset from the centreline at ``s + L_i`` [m].

    Returns
    -------
    list of P scalars
        Error [m], positive when the preview point is left of the path.
    """
    out = []
    for L, (A, D, sdp, cdp), nt in zip(lever, geo, n_target, strict=True):
        px = L * ca.cos(xi) - A          # preview point relative to the centreline point at s + L
        py = n + L * ca.sin(xi) - D
        out.append(-px * sdp + py * cdp - nt)
    return out


@_register(STEERING_DRIVERS, "preview")
@dataclass(frozen=True)
class PreviewSteering:
    """Path-preview steering with saturated terms, eq. (6.17).

    ``delta = -sat(K_1 e_1 + K_psi e_psi + sum_i K_i e_i)``; each term is
    saturated on its own and the sum at ``delta_max`` (smooth ``tanh``), so the
    tyres are not driven past their peak.  The preview distances are the
    optical lever ``L_i = T_i V`` (Casanova 2000) with ``V`` the reference
    speed at that point, never below ``lever_min``.  Preview gains follow the
    pure-pursuit geometry ``K_i = w_i * 2 l / L_i^2`` (``l`` wheelbase, weights
    ``w_i`` summing to 1), so they scale with the lever instead of being tuned
    per speed.

    Parameters
    ----------
    preview_times : sequence of float
        ``T_i`` [s].
    weights : sequence of float
        ``w_i`` [-].
    k_offset : float
        ``K_1`` on the error at the CoG [rad/m].
    k_heading : float
        ``K_psi`` on the heading error [rad/rad].
    term_limit : float
        Saturation of each term [rad].
    delta_max : float
        Saturation of the road-wheel angle [rad].
    lever_min : float
        Shortest preview distance [m].
    k_yaw : float
        Yaw-rate damping [rad/(rad/s)]: the road-wheel angle is corrected by
        ``-k_yaw (r - u kappa_line)`` about the target line's yaw rate (applied by the
        closed loop, which knows the line's curvature; 0: eq. 6.17 as printed).
    k_understeer : float
        Slip compensation [rad/rad], ``0 <= k < 1``: the closed loop adds
        ``k (alpha_f - alpha_r)`` (the transient slip angles) to the road-wheel angle.  On an
        arc the car needs ``delta = l kappa + alpha_f - alpha_r``; the preview terms give the
        kinematic ``l kappa`` at zero error, so without it the understeer part is bought with a
        path error (about 1.4 m per 0.015 rad at 40 m/s).  It feeds the slip back through the
        front slip's response to the steer (about 1): below 1 the loop gain stays below 1.
        Default 0.3 since session 10 (with the periodic flying lap of the window sweeps the
        database circuits, the Bahrain-like lap and the high-downforce car all land within
        +2 % of the QSS; at 0 Budapest, Norisring and Monza did not; docs/lts.md session 10).
        0: eq. 6.17 as printed.
    k_integral : float
        Line holding [rad/(m s)]: a leaky integral of the CoG's offset from the target line,
        ``z' = e - z / integral_time`` in time, adds ``K_I z`` to the preview terms (saturated at
        ``integral_limit``).  What the slip compensation leaves of the steady-state
        steer on a long arc is otherwise bought with a path error; the integral buys it with
        time instead, and the leak forgets it within a few ``integral_time`` after the arc.
        One more state in the closed loop (:class:`~inerter.solver.ocp.mloa_sim.ClosedLoopCar`).
        0 (default): no such state.  Experimental: it halves the path error but is no lap-time
        gain over the database circuits (Catalunya faster, YasMarina and Oschersleben much
        slower, where the target line is not one the car can hold at speed; docs/lts.md
        session 15).
    integral_time : float
        The leak's time constant [s].
    integral_limit : float
        Saturation of the integral's term [rad]: it only has to supply what the slip
        compensation leaves of the steady-state steer (~0.01-0.03 rad); more authority lets a
        long slow corner wind it up into a spin.
    """

    preview_times: tuple[float, ...] = field(default=(0.3, 0.6, 1.0), metadata=POSITIVE)
    weights: tuple[float, ...] = (0.4, 0.35, 0.25)
    k_offset: float = 0.0
    k_heading: float = 0.0
    term_limit: float = field(default=0.25, metadata=POSITIVE)
    delta_max: float = field(default=0.35, metadata=POSITIVE)
    lever_min: float = field(default=4.0, metadata=POSITIVE)
    k_yaw: float = 0.0
    k_understeer: float = field(default=0.3, metadata={"below": 1.0})
    k_integral: float = 0.0
    integral_time: float = field(default=2.0, metadata=POSITIVE)
    integral_limit: float = field(default=0.05, metadata=POSITIVE)

    @property
    def n_states(self) -> int:
        """States of the driver's own (the line-holding integral when ``k_integral`` > 0)."""
        return 1 if self.k_integral else 0

    def levers(self, v_ref: np.ndarray) -> np.ndarray:
        """Preview distances ``(K, P)`` [m] at reference speeds ``v_ref`` [m/s]."""
        t = np.asarray(self.preview_times, float)
        return np.maximum(np.asarray(v_ref, float)[:, None] * t[None, :], self.lever_min)

    def gains(self, levers: np.ndarray, wheelbase: float) -> np.ndarray:
        """Pure-pursuit preview gains ``(K, P)`` [rad/m]."""
        w = np.asarray(self.weights, float)
        return w[None, :] * 2.0 * wheelbase / levers ** 2

    def steer(self, e_offset, e_heading, errors: Sequence[Any], gains: Sequence[Any], integral=None):
        """Road-wheel angle [rad] (positive left) from the errors [m, rad], eq. (6.17).

        ``integral`` is the line-holding state ``z`` [m s] (``k_integral``; None: none)."""
        total = _sat(self.k_offset * e_offset, self.term_limit) + _sat(self.k_heading * e_heading,
                                                                        self.term_limit)
        if integral is not None and self.k_integral:
            total = total + _sat(self.k_integral * integral, self.integral_limit)
        for e, k in zip(errors, gains, strict=True):
            total = total + _sat(k * e, self.term_limit)
        return -_sat(total, self.delta_max)


@_register(PEDAL_DRIVERS, "yaw-feedback")
@dataclass(frozen=True)
class YawFeedbackPedal:
    """Single throttle/brake pedal with yaw-rate feedback, eq. (6.13)-(6.14).

    ``u_tbc = u_tb + K_r r`` with ``K_r`` of the opposite sign of the pedal:
    a large yaw rate eases the throttle or the brake (it never flips from one to
    the other).  Written as ``sign(u_tb) * max(|u_tb| - K_r |r|, 0)`` with
    smooth sign, abs and max so derivatives exist everywhere.

    Parameters
    ----------
    k_r : float
        Yaw-rate gain [1/(rad/s)].
    smoothing : float
        Width of the smooth sign/max [-].
    """

    k_r: float = 0.1
    smoothing: float = field(default=0.02, metadata=POSITIVE)

    def pedal(self, u_tb, yaw_rate):
        """Closed-loop pedal in [-1, 1] (positive throttle)."""
        eps = self.smoothing
        mag = _sabs(u_tb, eps) - self.k_r * _sabs(yaw_rate, 1e-3)
        mag = 0.5 * (mag + ca.sqrt(mag * mag + eps * eps))
        return ca.tanh(u_tb / eps) * ca.fmin(mag, 1.0)


@_register(SPEED_DRIVERS, "pid")
@dataclass(frozen=True)
class PidSpeed:
    """PID speed tracker of the initial-guess run (fig. 6-19).

    ``u_tb = sat(K_p e + K_i int e dt + K_d dV_ref/dt)``, ``e = V_ref - u``: the derivative
    term acts on the reference (a feedforward: it brakes when the reference falls, instead
    of waiting for the error to build up, and does not differentiate the measured speed).

    Parameters
    ----------
    kp : float
        [1/(m/s)].
    ki : float
        [1/m].
    kd : float
        [s^2/m]; multiplies the reference's rate dV_ref/dt [m/s^2] (0.06 gives full
        pedal for a reference falling at ~17 m/s^2; off by default: on the Bahrain lap
        with an ISO B road it made every initial-guess run diverge).
    saturation : str
        ``clip``: ``sat`` is a smooth clip to [-1, 1] (the identity inside, rounded over
        ``clip_width``), so a command of 1 is full pedal; ``tanh``: ``tanh`` (full pedal only
        as the command goes to infinity: on a straight where the car cannot reach the
        reference the integral has to wind up to ~2 for 97 % throttle).
    clip_width : float
        Rounding of the ``clip`` saturation [-].
    offset_speed : float
        Shift of the tracked reference per unit of the NLP's pedal offset [m/s]: the
        closed loop tracks ``V_ref + offset_speed * u_offset`` and adds ``u_offset`` to the
        pedal.  With 0 (eq. 6.39 as printed) the error integral takes a constant offset back
        within ``~K_p/K_i`` (12 s), and an offset of 1 buys only ``1/K_p`` (1.7 m/s), so the
        lap cannot be much faster than the guess's reference anywhere.  Default 5 (with the
        offsets' bound 2: up to 10 m/s above or below the guess's reference) since session 7,
        with the MLOA's ``slip_limit`` (docs/lts.md, session 7).  No effect on the initial
        guess (its offsets are 0).
    anti_windup : bool
        Conditional integration (:meth:`integral_rate`): the error integral stops growing
        while the command is beyond the saturation in the error's direction.  Without it
        the integral winds up wherever the car cannot reach the reference (on the
        straights the QSS top speed is ~1 m/s above the transient car's): on Norisring it
        reached 34 m (an integral term of 1.7) by the second hairpin, so the tracker held
        the throttle into the braking zone and on at the apex.  On by default, as is
        ``saturation: clip`` (both were off until session 4): with both the initial guesses
        are better (Bahrain-like lap 135.60 s against 135.79 s, oval 17.29 s against
        17.37 s), all 25 circuits of the racetrack database get one (21 without), and the
        window solver's lap of the Bahrain-like circuit is 130.51 s against 132.31 s.  The
        tracker stays in the NLP's loop: 4 whole-lap IPOPT iterations on the oval ended at
        17.22 s with it, 16.63 s without (``anti_windup: false, saturation: tanh``).
    """

    kp: float = 0.6
    ki: float = 0.05
    kd: float = 0.0
    saturation: str = field(default="clip", metadata={"choices": ("clip", "tanh")})
    clip_width: float = field(default=0.05, metadata=POSITIVE)
    anti_windup: bool = True
    offset_speed: float = 5.0

    def reference(self, v_ref, offset):
        """The tracked reference speed [m/s] for the NLP's pedal offset ``offset`` [-]."""
        return v_ref + self.offset_speed * offset

    def command(self, error, error_integral, error_rate):
        """The unsaturated command ``K_p e + K_i int e dt + K_d dV_ref/dt`` [-]."""
        return self.kp * error + self.ki * error_integral + self.kd * error_rate

    def _sat(self, c):
        if self.saturation == "tanh":
            return _sat(c, 1.0)
        w2 = self.clip_width ** 2
        return 0.5 * (ca.sqrt((c + 1.0) ** 2 + w2) - ca.sqrt((c - 1.0) ** 2 + w2))

    def pedal(self, error, error_integral, error_rate):
        """Pedal command in [-1, 1]."""
        return self._sat(self.command(error, error_integral, error_rate))

    def integral_rate(self, error, error_integral, error_rate, width: float = 0.1):
        """Time rate of the error integral [m/s].

        ``e`` while the command is inside [-1, 1] or the error pulls it back; ``e`` times
        a smooth step falling to 0 (over ``clip_width``) as the command passes the
        saturation while the error (smooth sign over ``width`` [m/s]) pushes it further.
        ``anti_windup=False``: ``e``.
        """
        if not self.anti_windup:
            return error
        c = self.command(error, error_integral, error_rate)
        w = max(self.clip_width, 1e-3)
        up = 0.5 * (1.0 + ca.tanh((c - 1.0) / w)) * 0.5 * (1.0 + ca.tanh(error / width))
        down = 0.5 * (1.0 + ca.tanh((-c - 1.0) / w)) * 0.5 * (1.0 - ca.tanh(error / width))
        return error * (1.0 - up - down)


def curvature_speed(kappa: np.ndarray, lateral_acc: float, v_max: float) -> np.ndarray:
    """Curvature-limited speed ``sqrt(a_y R)`` capped at ``v_max``, eq. (6.39).

    Parameters
    ----------
    kappa : array
        Path curvature [1/m].
    lateral_acc : float
        Assumed constant lateral acceleration [m/s^2].
    v_max : float
        Cap on straights [m/s].

    Returns
    -------
    array
        Reference speed [m/s].
    """
    k = np.maximum(np.abs(np.asarray(kappa, float)), 1e-9)
    return np.minimum(np.sqrt(lateral_acc / k), v_max)
