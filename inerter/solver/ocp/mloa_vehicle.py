"""From the lap-time car and the ride parameter set to the 9-DOF single-track model.

:func:`model_from_car` joins

* the lap car (``inerter.model.vehicle.car.LapCar``): mass, CoG, inertias,
  tyres (Pacejka / friction ellipse), aero (constant or ride-height map),
  engine map, gearbox by speed, brakes with bias, rolling resistance, static
  ride heights;
* the ride model (``inerter.parameters.car.CarParameters``, from a car YAML or
  an ``inerter-params/1`` file, i.e. an estimated or refined model): the
  per-corner suspension networks in the wheel frame (installation spring and
  strut-frame conversion as the ride models do), axle heave elements, the
  unsprung masses and the nonlinear vertical tyres.

The two corners of an axle act in parallel in the single-track model (roll is
neglected, so the anti-roll springs carry no load).  Lap-car submodels are
evaluated per wheel at half the axle load and doubled.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

import casadi as ca
import numpy as np

from inerter.errors import InputError
from inerter.model.vehicle.dynamics import (
    AxleSuspension,
    Chassis,
    SingleTrackModel,
    combine_corners,
    residualise,
)
from inerter.model.vehicle.powertrain import limiter_hold

#: Wheel + tyre spin inertia assumed when the car config gives none [kg m^2 per wheel]
#: (a 13-inch formula-car wheel and tyre, ~0.5-1 kg m^2; the value only sets how fast
#: the slip ratio settles, not the grip).
DEFAULT_WHEEL_INERTIA = 0.8


def _smooth_abs(x, eps):
    return ca.sqrt(x * x + eps * eps)


#: casadi kernels of the vertical tyres (``inerter.model.tyres`` registry names):
#: the numpy models there do not accept symbols, so the same equations are written here.
VERTICAL_TYRE_KERNELS: dict[str, Callable[[Any, Any, dict], Any]] = {
    "linear": lambda x, v, p: p["k_t"] * x + p["c_t"] * v,
    "exponential": lambda x, v, p: (
        (p["a"] * ca.exp(-p["b"] * _smooth_abs(x, 1e-5)) + p["k_t0"]) * x      # eq. (5.7)
        + (p["d"] * ca.exp(-p["n"] * _smooth_abs(v, 1e-4)) + p["c_t0"]) * v),  # eq. (5.8)
}


def vertical_tyre_function(model: str, params: dict, n_tyres: float = 2.0):
    """Dynamic force [N] of ``n_tyres`` vertical tyres of registry name ``model``."""
    if model not in VERTICAL_TYRE_KERNELS:
        raise InputError(f"vertical tyre {model!r} has no casadi kernel", field="tyre.model",
                         expected="one of " + ", ".join(sorted(VERTICAL_TYRE_KERNELS)))
    kern = VERTICAL_TYRE_KERNELS[model]
    p = {k: float(v) for k, v in params.items()}
    return lambda x, v: n_tyres * kern(x, v, p)


class CarParts:
    """The lap car's force submodels behind the ``dynamics.VehicleParts`` protocol."""

    def __init__(self, car, min_relaxation: float, threshold: float | None = None,
                 keep_bias: bool = False, shift_blend: float = 0.0) -> None:
        self.car = car
        self.shift_blend = float(shift_blend)
        self.min_relaxation = float(min_relaxation)
        self.threshold = None if threshold is None else float(threshold)
        self.keep_bias = bool(keep_bias)
        self._tyres = {"front": car.tyre_front, "rear": car.tyre_rear}
        if car.drive != "rear":
            raise InputError(f"drive {car.drive!r}", field="powertrain.drive",
                             expected="rear (the MLOA single-track model is RWD, section 6.2.2)")

    #: load [N] per wheel below which the tyre is evaluated at this load and its forces scaled
    #: down linearly: Magic Formula factors are 0/0 at zero load (a lifted wheel)
    FZ_FLOOR = 10.0

    def tyre_forces(self, axle, kappa, alpha, fz):
        fzw = 0.5 * fz
        fz_eval = ca.fmax(fzw, self.FZ_FLOOR)
        fx, fy = self._tyres[axle].forces(kappa, alpha, fz_eval)
        scale = fzw / fz_eval
        return 2.0 * fx * scale, 2.0 * fy * scale

    def torque_caps(self, fz_f, fz_r, fy_f, fy_r):
        """Axle torque limits of a driver braking and accelerating at the threshold [N m].

        ``threshold`` times the longitudinal force the axle's tyres still have on their
        friction envelope while they carry ``fy`` (:meth:`LapTyre.fx_remaining`), at the
        quasi-static loads ``fz`` the caller passes, times the wheel radius; ``(None, None)``
        when the car has no threshold (every pedal command goes to the wheels).
        """
        if self.threshold is None:
            return None, None
        caps = []
        for axle, fz, fy in (("front", fz_f, fy_f), ("rear", fz_r, fy_r)):
            tyre = self._tyres[axle]
            fzw = ca.fmax(0.5 * fz, self.FZ_FLOOR)
            fxm, fym = tyre.peak_forces(fzw)
            n = tyre.ellipse_exponent
            # the friction envelope's remaining Fx (LapTyre.fx_remaining), with a floor of
            # CAP_FLOOR Fx_max inside the root so its derivative stays finite at full lateral use
            util = ca.fmin(ca.fabs(0.5 * fy) / fym, 1.0)
            rem = (ca.fmax(1.0 - util ** n, 0.0) + self.CAP_FLOOR ** n) ** (1.0 / n)
            caps.append(self.threshold * 2.0 * fxm * rem * tyre.radius)
        return caps[0], caps[1]

    #: share of the longitudinal potential left to the torque caps when the lateral force uses
    #: the whole friction envelope (keeps the caps differentiable)
    CAP_FLOOR = 0.05

    def relaxation_lengths(self, axle, fz):
        sk, sa = self._tyres[axle].relaxation_lengths(ca.fmax(0.5 * fz, self.FZ_FLOOR))
        return ca.fmax(sk, self.min_relaxation), ca.fmax(sa, self.min_relaxation)

    def aero(self, h_f, h_r, speed):
        down_f, down_r, drag = self.car.aero.forces(speed, h_f, h_r)   # eq. (6.11)-(6.12)
        return drag, down_f, down_r

    def aero_coefficients(self, h_f, h_r):
        return self.car.aero.coefficients(h_f, h_r)

    def drive_torque(self, throttle, omega_r, speed):
        gb, eng = self.car.gearbox, self.car.engine
        g_r, _ = gb.ratio_at_speed(speed, self.car.tyre_rear.radius, blend=self.shift_blend)
        omega_e = omega_r * g_r                                          # eq. (6.2)
        if self.limiter_time > 0.0:      # the speed is held by limiter_hold, not by the map's cut
            return eng.torque(throttle, omega_e, limited=False) * g_r * gb.efficiency
        return eng.torque(throttle, omega_e) * g_r * gb.efficiency       # eq. (6.3)

    @property
    def limiter_time(self) -> float:
        """The engine's rev-limiter hold time [s] (0: the map's cut or fade limits the speed)."""
        return float(getattr(self.car.engine, "limiter_time", 0.0))

    def limiter_hold(self, omega_r, speed, load, inertia):
        """The rear wheel torque [N m] that holds the engine at its limit (:func:`limiter_hold`),
        or None when the engine has no hold time."""
        if self.limiter_time <= 0.0:
            return None
        g_r, _ = self.car.gearbox.ratio_at_speed(speed, self.car.tyre_rear.radius,
                                                 blend=self.shift_blend)
        return limiter_hold(omega_r, self.car.engine.omega_max / g_r, load, inertia, self.limiter_time)

    def gear(self, speed):
        return np.asarray(self.car.gearbox.gear_index(np.asarray(speed, float),
                                                      self.car.tyre_rear.radius)) + 1

    def brake_torques(self, brake):
        br = self.car.brakes
        if br.bias is not None and np.isfinite(br.max_torque):
            return br.torques(-brake)                                    # eq. (6.4)-(6.6)
        bias, t_max = self.brake_fallback()
        t = t_max * brake                                                # eq. (6.4)
        return t * bias, t * (1.0 - bias)                                # eq. (6.5)-(6.6)

    def brake_fallback(self) -> tuple[float, float]:
        """Fixed bias and maximum torque for a car whose config gives an ideal split or no limit.

        The dynamic model needs a fixed split (eq. 6.5-6.6): the ideal one at the
        tyres' peak deceleration, ``B_f = (l_r + h mu) / l``; and a finite torque:
        enough to reach that deceleration with the downforce at 90 m/s.
        """
        car, br = self.car, self.car.brakes
        g = float(car.gravity)
        fz_f = car.mass * g * car.lr / car.wheelbase
        mu = float(np.asarray(car.tyre_front.mu(0.5 * fz_f)[0]))
        bias = br.bias if br.bias is not None else min((car.lr + car.h_cog * mu) / car.wheelbase, 0.9)
        if np.isfinite(br.max_torque):
            return bias, br.max_torque
        down_f, down_r, _ = car.aero.forces(90.0, *self._static_heights())
        t_max = mu * (car.mass * g + float(down_f) + float(down_r)) * car.tyre_front.radius
        return bias, t_max

    def _static_heights(self):
        rh = self.car.ride_height
        return (0.0, 0.0) if rh is None else (rh.front, rh.rear)

    def rolling_resistance(self, fz_total, speed):
        return self.car.rolling.force(fz_total, speed)


def load_ride(ride):
    """A CarParameters from an object, a car ride YAML or an ``inerter-params/1`` file."""
    from inerter.parameters.car import CarParameters
    if ride is None or isinstance(ride, CarParameters):
        return ride
    path = Path(ride)
    if path.suffix in (".h5", ".hdf5"):   # an estimated/refined set: its default setup
        from inerter.parameters.params_file import load_car as load_params_car
        return load_params_car(path)
    return CarParameters.load(path)


def _same_spec(a, b) -> bool:
    return a.expression == b.expression and set(a.values) == set(b.values) and all(
        np.array_equal(np.asarray(a.values[k]), np.asarray(b.values[k])) for k in a.values)


def _axle_suspension(ride, axle: str, lam_cut: float) -> AxleSuspension:
    from inerter.model.networks import parse_network, realise
    from inerter.model.ride.builders import corner_element
    names = ("FL", "FR") if axle == "front" else ("RL", "RR")
    specs = [corner_element(ride, name, np.zeros(1)).spec for name in names]
    if _same_spec(*specs):  # identical corners moving together: one realisation, doubled
        specs = [specs[0].scaled(2.0)]
    reals = [realise(parse_network(sp.expression), dict(sp.values)) for sp in specs]
    ax = ride.axles[axle]
    if ax.heave is not None:           # third element on the axle heave travel (wheel frame)
        spec = ax.heave
        if ride.network_frame == "strut":
            spec = spec.scaled(1.0 / float(ax.heave_installation_ratio) ** 2)
        reals.append(realise(parse_network(spec.expression), dict(spec.values)))
    A, B, C, D, bd = combine_corners(reals)
    A, B, C, D = residualise(A, B, C, D, lam_cut)
    tyre = ride.corners[names[0]].tyre
    if ride.corners[names[1]].tyre != tyre:
        raise InputError("left and right vertical tyres differ", field=f"corners.{names[1]}.tyre",
                         expected="equal tyres on an axle (single-track model)")
    return AxleSuspension(A, B, C, D, bd, vertical_tyre_function(tyre.model, dict(tyre.params)))


def lap_ride(car, ride=None):
    """The ride parameter set the lap car drives: ``ride`` (a set or a path), else the car
    config's ``ride:``; an :class:`InputError` when there is none or it is a batch."""
    ride = load_ride(ride if ride is not None else getattr(car, "ride", None))
    if ride is None:
        raise InputError("the MLOA needs a suspension model", field="ride",
                         expected="a ride parameter set (--params, or ride: in the car config)")
    if ride.batch_size is not None:
        raise InputError("a batch of cars", field="ride", expected="a single car parameter set")
    return ride


def lap_masses(car, ride) -> tuple[float, float, float, float, float]:
    """Unsprung axle masses, sprung mass [kg], pitch inertia and sprung yaw inertia [kg m^2]
    of the single-track car: the car config's total mass and inertias less the ride set's
    unsprung masses at the axles.  :class:`InputError` naming the field when they do not fit
    (a cheap check, run by ``inerter lts`` before any solving)."""
    m_uf = sum(float(ride.corners[c].unsprung_mass) for c in ("FL", "FR"))
    m_ur = sum(float(ride.corners[c].unsprung_mass) for c in ("RL", "RR"))
    m_s = float(car.mass) - m_uf - m_ur
    if m_s <= 0:
        raise InputError(f"unsprung masses {m_uf + m_ur:g} kg exceed the car mass {car.mass:g} kg",
                         field="ride.corners", expected="unsprung mass below the total mass")
    i_yy = float(car.pitch_inertia) or float(ride.pitch_inertia)
    if i_yy <= 0:
        raise InputError("no pitch inertia", field="mass.pitch_inertia", expected="> 0 kg*m^2")
    a, b = float(car.lf), float(car.lr)
    i_zz = float(car.yaw_inertia) - m_uf * a * a - m_ur * b * b
    if i_zz <= 0:
        what = ("not given (the MLOA's car yaws)" if float(car.yaw_inertia) == 0.0
                else f"{float(car.yaw_inertia):g} kg*m^2 is too small for the unsprung masses at the axles")
        raise InputError(what, field="mass.yaw_inertia",
                         expected=f"> {m_uf * a * a + m_ur * b * b:g} kg*m^2")
    return m_uf, m_ur, m_s, i_yy, i_zz


def rev_limit_report(car, omega_r, speed, shift_blend: float = 0.0) -> dict:
    """How often a lap's engine ran at its rev limit, from its rear-wheel spin ``omega_r``
    [rad/s] and road ``speed`` [m/s] per step (numpy).

    Returns
    -------
    dict
        ``limiter`` ("cut", "fade", "hold", or "none": no finite limit, or an engine whose
        map is clamped there without cutting, as the power curve), ``limit_rad_s``,
        ``steps_at_limit`` (engine speed within 0.1 % of the limit or above), ``steps`` and
        ``max_engine_speed_rad_s``.  Where a cut or a fade is reached the lap's RK4 step
        chatters (docs/lts.md session 27); ``engine.limiter_time`` holds the engine there
        without chattering.
    """
    eng = car.engine
    lim = float(getattr(eng, "omega_max", np.inf))
    w = np.asarray(omega_r, float)
    if not np.isfinite(lim) or w.size == 0:
        return {"limiter": "none", "limit_rad_s": None, "steps_at_limit": 0, "steps": int(w.size),
                "max_engine_speed_rad_s": None}
    g, _ = car.gearbox.ratio_at_speed(np.asarray(speed, float), car.tyre_rear.radius, blend=shift_blend)
    we = w * np.asarray(g, float)
    kind = ("none" if not hasattr(eng, "limiter_band") else
            "hold" if getattr(eng, "limiter_time", 0.0) > 0 else
            "fade" if eng.limiter_band > 0 else "cut")
    return {"limiter": kind, "limit_rad_s": lim, "steps_at_limit": int(np.sum(we >= lim * (1 - 1e-3))),
            "steps": int(we.size), "max_engine_speed_rad_s": float(np.nanmax(we))}


def model_from_car(car, ride=None, *, min_relaxation: float = 0.1, wheel_inertia: float | None = None,
                   residualise_above: float = 2513.0, threshold: float | None = None,
                   keep_bias: bool = False, shift_blend: float = 0.0) -> SingleTrackModel:
    """The 9-DOF single-track model of ``car`` with the suspension of ``ride``.

    Parameters
    ----------
    car : LapCar
        The lap-time car (``ride:`` in its config names the ride model when
        ``ride`` is not given).
    ride : CarParameters, path or None
        The ride parameter set (car YAML or ``inerter-params/1``).
    min_relaxation : float
        Floor of the relaxation lengths [m].
    wheel_inertia : float, optional
        Spin inertia per wheel [kg m^2] (default :data:`DEFAULT_WHEEL_INERTIA`).
    residualise_above : float
        Network modes faster than this [1/s] are residualised
        (:func:`~inerter.model.vehicle.dynamics.residualise`; default 10 x 2 pi 40 Hz).
    threshold : float, optional
        Brake and drive torques are capped at this fraction of what the tyres can
        transmit (:meth:`CarParts.torque_caps`): a driver at the threshold, who neither
        locks a wheel nor spins the rear ones; ``None``: no cap.
    keep_bias : bool
        With a threshold: the brake pedal is eased until the first axle reaches its cap,
        so the brake bias is kept (the QSS envelope's braking); False caps each axle on its
        own (ideal braking: both axles at the threshold together).
    shift_blend : float
        Road-speed width of the smooth gear shift [m/s] (:meth:`Gearbox.ratio_at_speed`;
        0: the gear jumps at its shift speed).
    """
    ride = lap_ride(car, ride)
    m_uf, m_ur, m_s, i_yy, i_zz = lap_masses(car, ride)
    a, b = float(car.lf), float(car.lr)
    jw = DEFAULT_WHEEL_INERTIA if wheel_inertia is None else float(wheel_inertia)
    rh = car.ride_height
    chassis = Chassis(m_s=m_s, m_uf=m_uf, m_ur=m_ur, i_yy=i_yy, i_zz=i_zz, a=a, b=b, h_cog=float(car.h_cog),
                      r_wf=float(car.tyre_front.radius), r_wr=float(car.tyre_rear.radius),
                      j_wf=2 * jw, j_wr=2 * jw,
                      ride_height_f=0.0 if rh is None else float(rh.front),
                      ride_height_r=0.0 if rh is None else float(rh.rear))
    return SingleTrackModel(chassis, _axle_suspension(ride, "front", residualise_above),
                            _axle_suspension(ride, "rear", residualise_above),
                            CarParts(car, min_relaxation, threshold, keep_bias, shift_blend))


def auto_slip_limit(car, v_max: float, factor: float, n_speeds: int = 25) -> dict:
    """The window NLPs' slip-angle bound for ``car``: ``factor`` times its tyres' latest peak.

    The slip angle of either axle's peak pure lateral force
    (:func:`~inerter.model.vehicle.tyre.peak_slip_angle`) at the quasi-static wheel loads of
    the single-track model (half the axle's static load plus its downforce at the ride heights
    of :func:`~inerter.model.vehicle.loads.aero_state`: :func:`~inerter.model.vehicle.loads.car_wheel_loads`
    without acceleration) from standstill to ``v_max``; the
    largest of these, times ``factor``.  A tyre's peak moves with load (the generic car's from
    6.8 deg at rest to 8.6 deg at 45 m/s), so the bound follows the car's own tyres and speeds.

    Parameters
    ----------
    car : LapCar
    v_max : float
        Highest speed of the lap [m/s].
    factor : float
        Bound over the peak's slip angle [-].
    n_speeds : int
        Speeds from 0 to ``v_max``.

    Returns
    -------
    dict
        ``slip_limit`` [rad], ``peak`` [rad] (the latest peak), ``axle`` and ``fz`` [N] (the wheel
        load where it lies).

    Raises
    ------
    InputError
        When a tyre's lateral force still rises at 0.6 rad (34 deg) at a load of the lap: the
        bound must then be given (``mloa.slip_limit``).
    """
    from inerter.model.vehicle.loads import car_wheel_loads
    from inerter.model.vehicle.tyre import peak_slip_angle

    v = np.linspace(0.0, max(float(v_max), 0.0), int(n_speeds))
    front, _, rear, _ = car_wheel_loads(car, v, 0.0, 0.0)      # (no acceleration: one wheel each)
    best = {"peak": -1.0}
    for axle, tyre, fz in (("front", car.tyre_front, front), ("rear", car.tyre_rear, rear)):
        fz = np.asarray(fz, float)
        peaks = peak_slip_angle(tyre, fz)
        if np.isnan(peaks).any():
            raise InputError(f"the {axle} tyres of {car.name!r} have no lateral-force peak below "
                             f"0.6 rad at {fz[np.isnan(peaks)][0]:.0f} N per wheel",
                             field="mloa.slip_limit", expected="a bound in rad (auto needs a peak)")
        i = int(np.argmax(peaks))
        if peaks[i] > best["peak"]:
            best = {"peak": float(peaks[i]), "axle": axle, "fz": float(fz[i])}
    return {"slip_limit": float(factor) * best["peak"], **best}
