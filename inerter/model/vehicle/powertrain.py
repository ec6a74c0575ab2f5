"""Engine, gearbox, brakes and rolling resistance (thesis sec. 6.2.2, eq. 6.2-6.6).

Engines are chosen from :data:`ENGINES` (``power_curve``, ``torque_map``) and rolling-resistance
laws from :data:`ROLLING`.  The gearbox selects its gear by forward speed (upshift when the
engine would pass the shift speed of the gear) and multiplies each ratio by the final drive
(G_R = eta_i eta_F).  Brakes split a total torque by a fixed bias (eq. 6.5-6.6) or, with
``bias: ideal``, by the tyres' potentials.  Functions accept floats, numpy arrays or casadi symbols
unless stated otherwise.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from inerter.config import ConfigNode
from inerter.errors import InputError
from inerter.model.vehicle import ops
from inerter.model.vehicle.registry import Registry
from inerter.model.vehicle.tables import Table2

#: engine model registry: name -> class
ENGINES: Registry = Registry("engine")
#: rolling-resistance model registry: name -> class
ROLLING: Registry = Registry("rolling_resistance", default="constant")


class Engine:
    """Interface: full-load and part-load torque as a function of engine speed."""

    name = "?"
    omega_min: float = 0.0
    omega_max: float = math.inf

    def torque(self, throttle, omega):
        """Engine torque [N m] at ``throttle`` in [0, 1] and engine speed ``omega`` [rad/s]."""
        raise NotImplementedError

    def power(self, throttle, omega):
        """Engine power [W] = torque * omega."""
        return self.torque(throttle, omega) * omega


@ENGINES.register("power_curve")
class PowerCurveEngine(Engine):
    """Full-load power as a cubic through three points: P_max at n_peak (zero slope) and
    P_max - P_drop at n_begin and n_end; torque = throttle * P(n)/omega.

    The speed is clamped to [omega_min, omega_max] before the cubic is evaluated (defaults
    0.75 n_begin and 1.2 n_end, as the TUM laptime-simulation does), negative power is cut to 0.
    """

    def __init__(self, p_max, p_drop, n_begin, n_peak, n_end, omega_min=None, omega_max=None):
        if not n_begin < n_peak < n_end:
            raise ValueError("need n_begin < n_peak < n_end")
        self.p_max, self.p_drop = float(p_max), float(p_drop)
        self.n_begin, self.n_peak, self.n_end = float(n_begin), float(n_peak), float(n_end)
        self.omega_min = 0.75 * self.n_begin if omega_min is None else float(omega_min)
        self.omega_max = 1.2 * self.n_end if omega_max is None else float(omega_max)
        a = np.array(
            [
                [n_begin**3, n_begin**2, n_begin, 1.0],
                [3 * n_peak**2, 2 * n_peak, 1.0, 0.0],
                [n_peak**3, n_peak**2, n_peak, 1.0],
                [n_end**3, n_end**2, n_end, 1.0],
            ]
        )
        b = np.array([p_max - p_drop, 0.0, p_max, p_max - p_drop])
        self.coef = np.linalg.solve(a, b)

    @classmethod
    def from_config(cls, node: ConfigNode, **_) -> PowerCurveEngine:
        kw = dict(
            p_max=node.quantity("max_power", "W", min=0.0, strict_min=True),
            p_drop=node.quantity("power_drop", "W", min=0.0),
            n_begin=node.quantity("speed_begin", "rad/s", min=0.0, strict_min=True),
            n_peak=node.quantity("speed_peak", "rad/s", min=0.0, strict_min=True),
            n_end=node.quantity("speed_end", "rad/s", min=0.0, strict_min=True),
            omega_min=node.quantity("speed_min", "rad/s", None, min=0.0),
            omega_max=node.quantity("speed_max", "rad/s", None, min=0.0),
        )
        try:
            return cls(**kw)
        except ValueError as exc:
            raise node.error("speed_peak", str(exc)) from None

    def full_power(self, omega):
        """Full-load power [W] at engine speed ``omega`` [rad/s]."""
        n = ops.fmin(ops.fmax(omega, self.omega_min), self.omega_max)
        c = self.coef
        return ops.fmax(((c[0] * n + c[1]) * n + c[2]) * n + c[3], 0.0)

    def torque(self, throttle, omega):
        return throttle * self.full_power(omega) / ops.fmax(omega, 1e-3)




def limiter_hold(omega_w, omega_lim_w, load, inertia: float, tau: float):
    """The wheel torque [N m] that brings the driven wheels' spin ``omega_w`` [rad/s] to the rev
    limit's ``omega_lim_w`` [rad/s] (the engine's limit over the overall ratio) within the time
    ``tau`` [s]: ``load + J (omega_lim - omega) / tau``, with ``load`` [N m] what the wheels
    resist with (brake plus tyre force times radius) and ``J`` [kg m^2] their spin inertia.

    With it the wheel spin obeys ``d omega / dt = (omega_lim - omega) / tau`` wherever the engine
    would exceed it: a governor, the mean of an ignition cut that hunts about the limit, whose
    stiffness ``1 / tau`` does not depend on the torque map (a fade's slope, ``1.5 T / band``
    times the ratio squared over ``J``, is thousands per second in the low gears, which no
    explicit integrator step of the lap resolves: docs/lts.md session 27).  The caller takes the
    smaller of this and the map's torque, and not less than zero (numpy or casadi).
    """
    return load + inertia * (omega_lim_w - omega_w) / tau


def limiter_fade(omega, omega_max: float, band: float):
    """The rev limiter's torque factor [-]: 1 up to ``omega_max``, 0 from ``omega_max + band`` on,
    between them ``1 - t^2 (3 - 2 t)``, ``t = (omega - omega_max) / band`` (C1: no jump in the
    torque or its slope).

    Parameters
    ----------
    omega : float, array or casadi
        Engine speed [rad/s].
    omega_max : float
        Rev limit [rad/s].
    band : float
        Width of the fade [rad/s], > 0.
    """
    t = ops.fmin(ops.fmax((omega - omega_max) / band, 0.0), 1.0)
    return 1.0 - t * t * (3.0 - 2.0 * t)


@ENGINES.register("torque_map")
class TorqueMapEngine(Engine):
    """2-D lookup table torque(throttle, speed) (thesis fig. 6-5), optionally power-limited.

    Bilinear (or, with ``interpolation: spline``, cubic-spline) interpolation, clamped at the table
    edges in throttle and at the lowest speed.  Above the highest speed of the table (the rev
    limit, ``omega_max``) the torque is zero (the rev limiter), or, with ``limiter_band`` > 0
    [rad/s], fades out over that band (:func:`limiter_fade`): zero from ``omega_max +
    limiter_band`` on.  ``power_limit`` [W] caps the torque to P_lim/omega.

    The fade (session 26; the default stays the cut, ``limiter_band`` 0): with the cut, an MLOA
    lap whose engine touched the limit for one RK4 step (wheel spin out of a corner near a shift)
    had a lap time that jumped by 0.5-1 ms when a pedal offset moved by 1e-6, and the whole-lap
    L-BFGS-B stopped there; with a 145-rpm fade the generic formula car's lap went on.  The
    high-downforce car's Bahrain-like lap, whose shift speed lies 200 rpm below its limit, came out
    2.3 s slower with a 150-rpm fade: the fade's slope is too stiff for the lap's RK4 step in the
    low gears and the engine chattered through the band (docs/lts.md session 27), so the fade is
    a car's choice.  An ignition-cut limiter lets the engine hunt over some 100-200 rpm.

    ``limiter_time`` > 0 [s] (session 27) makes the limiter a governor instead: the map is held
    at its value at the limit above it (``torque(..., limited=False)``) and the lap's wheel-spin
    equation takes the smaller of that and the torque that brings the engine back to its limit
    within ``limiter_time`` (:func:`limiter_hold`); its stiffness is ``1 / limiter_time`` whatever
    the gear.  The QSS keeps the cut (its engine runs at road speed: the cut is its top-speed
    limit).  No shipped car uses it (faster on three high-downforce laps, unconverged on a fourth).
    """

    def __init__(self, throttle, speed, torque, power_limit=math.inf, interpolation="bilinear",
                 limiter_band=0.0, limiter_time=0.0):
        self.map = Table2(
            throttle, speed, torque, "engine", interpolation
        )  # (throttle [-], speed [rad/s]) -> [N m]
        self.throttle, self.speed, self.table = self.map.x, self.map.y, self.map.v
        self.power_limit = float(power_limit)
        self.omega_min, self.omega_max = float(self.speed[0]), float(self.speed[-1])
        self.limiter_band = float(limiter_band)
        if not self.limiter_band >= 0.0:
            raise ValueError(f"limiter_band must be >= 0, got {limiter_band!r}")
        self.limiter_time = float(limiter_time)
        if not self.limiter_time >= 0.0:
            raise ValueError(f"limiter_time must be >= 0, got {limiter_time!r}")
        if self.limiter_time > 0.0 and self.limiter_band > 0.0:
            raise ValueError("limiter_band and limiter_time are two limiters: give one")

    @classmethod
    def from_config(cls, node: ConfigNode, *, base_dir: Path | None = None, **_) -> TorqueMapEngine:
        thr = node.quantities("throttle", "1", min=0.0, max=1.0)
        spd = node.quantities("speed", "rad/s", min=0.0)
        if "torque_csv" in node:
            rel = node.string("torque_csv")
            p = Path(rel) if Path(rel).is_absolute() else (base_dir or Path(".")) / rel
            try:
                tab = np.loadtxt(p, delimiter=",", comments="#", ndmin=2)
            except (OSError, ValueError) as exc:
                raise node.error("torque_csv", f"cannot read {p}: {exc}", expected="a CSV table") from None
        else:
            rows = node.raw("torque")
            if not isinstance(rows, list) or not all(isinstance(r, list) for r in rows):
                raise node.error(
                    "torque", "not a list of rows", expected="one row of torques [N m] per throttle"
                )
            try:
                tab = np.array(rows, dtype=float)
            except (TypeError, ValueError):
                raise node.error("torque", "non-numeric entry", expected="numbers in N m") from None
        if not np.all(np.isfinite(tab)):
            raise node.error("torque", "non-finite torque", expected="finite numbers")
        plim = node.quantity("power_limit", "W", None, min=0.0, strict_min=True)
        plim = math.inf if plim is None else plim
        method = node.string("interpolation", "bilinear", choices=Table2.METHODS)
        band = node.quantity("limiter_band", "rad/s", 0.0, min=0.0)
        hold = node.quantity("limiter_time", "s", 0.0, min=0.0)
        if band > 0.0 and hold > 0.0:
            raise node.error("limiter_time", "given with limiter_band",
                             expected="one limiter: limiter_band (a fade) or limiter_time (a hold)")
        try:
            return cls(thr, spd, tab, plim, method, band, hold)
        except ValueError as exc:
            raise node.error("torque", str(exc)) from None

    def torque(self, throttle, omega, limited: bool = True):
        """Engine torque [N m]; ``limited=False``: the map held at its value at the limit above
        it (for a model that limits the speed itself, :func:`limiter_hold`)."""
        if not limited:
            tq = self.map(throttle, ops.fmin(omega, self.omega_max))
        elif self.limiter_band > 0.0:
            tq = self.map(throttle, omega) * limiter_fade(omega, self.omega_max, self.limiter_band)
        else:
            tq = ops.if_else(omega > self.omega_max, 0.0, self.map(throttle, omega))
        if math.isfinite(self.power_limit):
            tq = ops.fmin(tq, self.power_limit / ops.fmax(omega, 1e-3))
        return tq


class Gearbox:
    """Gear ratios eta_i, final drive eta_F, shift by speed; eq. (6.2)-(6.3).

    Parameters
    ----------
    ratios : sequence of float
        Gear ratios eta_i (engine speed / gearbox output speed) [-], first gear first.
    final_drive : float
        Final drive ratio eta_F [-].
    shift_speed : sequence of float
        Engine speed [rad/s] at which each gear is left for the next (the last entry is the
        limiter of top gear).
    efficiency : float
        Driveline efficiency eta_g [-].
    mass_factors : sequence of float
        Rotating-mass factors e_i [-] of the driveline in each gear (1 = none).
    """

    def __init__(self, ratios, final_drive, shift_speed, efficiency=1.0, mass_factors=None):
        self.ratios = np.asarray(ratios, float)
        self.final_drive = float(final_drive)
        n = len(self.ratios)
        self.shift_speed = np.broadcast_to(np.asarray(shift_speed, float), (n,)).copy()
        self.efficiency = float(efficiency)
        self.mass_factors = (
            np.ones(n)
            if mass_factors is None
            else np.broadcast_to(np.asarray(mass_factors, float), (n,)).copy()
        )

    @classmethod
    def from_config(cls, node: ConfigNode) -> Gearbox:
        ratios = node.quantities("ratios", "1", min=0.0, max=100.0)   # (an F1 first gear overall: 25)
        n = len(ratios)
        if n == 0 or any(r <= 0 for r in ratios):
            raise node.error("ratios", "need at least one positive ratio", expected="ratios > 0")
        if any(b >= a for a, b in zip(ratios, ratios[1:], strict=False)):
            raise node.error(
                "ratios", "ratios must decrease from first to top gear", expected="decreasing ratios"
            )
        final = node.quantity("final_drive", "1", 1.0, min=0.0, strict_min=True, max=50.0)
        if ratios[0] * final > 100.0:
            raise node.error("final_drive", f"first gear's overall ratio {ratios[0] * final:g}",
                             expected="ratios x final_drive <= 100 (engine turns per wheel turn)")
        gb = cls(
            ratios,
            final,
            node.quantities("shift_speed", "rad/s", length=n, min=0.0),
            node.quantity("efficiency", "1", 1.0, min=0.0, max=1.0, strict_min=True),
            node.quantities("mass_factors", "1", 1.0, length=n, min=1.0, max=5.0),
        )
        node.done()
        return gb

    @property
    def overall(self) -> np.ndarray:
        """Global ratios G_R = eta_i eta_F per gear (eq. 6.3)."""
        return self.ratios * self.final_drive

    def shift_road_speeds(self, radius: float) -> np.ndarray:
        """Road speeds [m/s] at which each gear reaches its shift speed (wheel radius [m])."""
        return self.shift_speed * radius / self.overall

    def gear_index(self, v, radius) -> np.ndarray:
        """Gear (0-based) at road speed ``v`` [m/s]: the lowest gear below its shift speed (numpy only)."""
        v = np.asarray(v, float)
        r = np.broadcast_to(np.asarray(radius, float), v.shape)
        omega = v[..., None] / r[..., None] * self.overall  # eq. (6.2)
        below = omega < self.shift_speed
        return np.where(below.any(axis=-1), np.argmax(below, axis=-1), len(self.ratios) - 1)

    def ratio_at_speed(self, v, radius, blend: float = 0.0):
        """(G_R, e_i) of the gear selected at road speed ``v`` (numpy or casadi).

        Parameters
        ----------
        v : float, array or casadi expression
            Road speed [m/s].
        radius : float
            Wheel radius [m].
        blend : float
            0: piecewise constant (the gear of :meth:`gear_index`).  > 0: each shift is
            spread over about ``+-2 blend`` of road speed [m/s] by a tanh weight,
            ``w = (1 - tanh((v - v_shift) / blend)) / 2`` between the gear below and above,
            so the ratio (and the wheel torque) is smooth in ``v``: a gradient-based lap
            optimiser sees no jump in the drive torque at a shift (a real shift is not
            instantaneous either: 0.3 m/s is ~30 ms of full-throttle acceleration).
        """
        vs = self.shift_road_speeds(1.0) * radius
        G = self.overall
        g_out, e_out = G[-1] + 0.0 * v, self.mass_factors[-1] + 0.0 * v
        for k in range(len(G) - 2, -1, -1):
            if blend > 0.0:
                w = 0.5 * (1.0 - ops.tanh((v - vs[k]) / blend))
                g_out = w * G[k] + (1.0 - w) * g_out
                e_out = w * self.mass_factors[k] + (1.0 - w) * e_out
            else:
                g_out = ops.if_else(v < vs[k], G[k], g_out)
                e_out = ops.if_else(v < vs[k], self.mass_factors[k], e_out)
        return g_out, e_out

    def to_dict(self) -> dict:
        return {
            "ratios": self.ratios,
            "final_drive": self.final_drive,
            "shift_speed": self.shift_speed,
            "efficiency": self.efficiency,
            "mass_factors": self.mass_factors,
        }


class Brakes:
    """Brake torque T = T_bmax u_tb for u_tb < 0 (eq. 6.4), split by bias B_f (eq. 6.5-6.6).

    Parameters
    ----------
    max_torque : float
        Total maximum brake torque T_bMAX [N m] (all four wheels).
    bias : float or None
        Front share B_f [-]; ``None`` is an ideal (load-proportional) distribution.
    weak_side : str
        Which axles brake with equal torque left/right, so the less loaded wheel limits the axle:
        ``none``, ``front``, ``rear`` or ``both``.
    """

    WEAK_SIDES = ("none", "front", "rear", "both")

    def __init__(self, max_torque=math.inf, bias=None, weak_side="none"):
        self.max_torque = float(max_torque)
        self.bias = None if bias is None else float(bias)
        if weak_side not in self.WEAK_SIDES:
            raise ValueError(f"weak_side must be one of {self.WEAK_SIDES}")
        self.weak_side = weak_side

    @classmethod
    def from_config(cls, node: ConfigNode) -> Brakes:
        tq = node.quantity("max_torque", "N*m", None, min=0.0, strict_min=True)
        tq = math.inf if tq is None else tq
        raw = node.raw("bias", "ideal")
        if raw == "ideal":
            bias = None
        else:
            bias = node.quantity("bias", "1", min=0.0, max=1.0)
        b = cls(tq, bias, node.string("weak_side_limit", "none", choices=cls.WEAK_SIDES))
        node.done()
        return b

    def torques(self, u_tb):
        """(front, rear) brake torque [N m] (positive = retarding) for control u_tb in [-1, 1]."""
        if self.bias is None:
            raise InputError(
                "an ideal brake distribution has no fixed torque split",
                field="brakes.bias",
                expected="a number for the dynamic model",
            )
        t = self.max_torque * ops.fmax(-u_tb, 0.0)  # eq. (6.4)
        return t * self.bias, t * (1.0 - self.bias)  # eq. (6.5), (6.6)

    def to_dict(self) -> dict:
        return {
            "max_torque": self.max_torque,
            "bias": "ideal" if self.bias is None else self.bias,
            "weak_side_limit": self.weak_side,
        }


class RollingResistance:
    """Interface: rolling-resistance force from total tyre load and speed."""

    name = "?"

    def force(self, fz_total, v):
        """Rolling resistance [N] for total vertical tyre load ``fz_total`` [N] at speed ``v`` [m/s]."""
        raise NotImplementedError


@ROLLING.register("constant")
class ConstantRolling(RollingResistance):
    """F = f_r * sum(Fz)."""

    def __init__(self, coefficient: float) -> None:
        self.coefficient = float(coefficient)

    @classmethod
    def from_config(cls, node: ConfigNode, **_) -> ConstantRolling:
        return cls(node.quantity("coefficient", "1", min=0.0, max=0.5))

    def force(self, fz_total, v):
        return self.coefficient * fz_total + 0.0 * v


@ROLLING.register("speed_dependent")
class SpeedRolling(RollingResistance):
    """F = (f0 + f2 v^2) * sum(Fz)  (quadratic speed law)."""

    def __init__(self, f0: float, f2: float) -> None:
        self.f0, self.f2 = float(f0), float(f2)

    @classmethod
    def from_config(cls, node: ConfigNode, **_) -> SpeedRolling:
        return cls(node.quantity("f0", "1", min=0.0, max=0.5), node.quantity("f2", "s^2/m^2", min=0.0))

    def force(self, fz_total, v):
        return (self.f0 + self.f2 * v * v) * fz_total
