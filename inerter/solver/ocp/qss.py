"""Quasi-steady-state (QSS) lap time: forward/backward passes on a fixed line.

The car's g-g-V envelope (:func:`inerter.model.vehicle.envelope.compute_ggv`) is computed once
on a speed grid; then on the line's curvature profile

1. the cornering limit ``v_c(s)`` solves ``|kappa| v^2 = ay_max(v)`` (vectorised);
2. a forward pass accelerates from the slowest apex with the envelope's full-throttle
   acceleration at the current point, ``v_{i+1}^2 = v_i^2 + 2 a_x(v_i, v_i^2 kappa_i) ds``,
   capped by ``v_c``;
3. a backward pass brakes into every apex, ``v_i^2 = v_{i+1}^2 + 2 b(v_i, v_i^2 kappa_i) ds``,
   solved for ``v_i`` by fixed-point iteration (implicit at the braking point);
4. the speed is the minimum of both passes and the time ``dt = 2 ds / (v_i + v_{i+1})``.

A closed circuit starts both passes at the slowest apex, so the lap is periodic (a flying lap).
Public entry: :func:`solve_qss`; histories of the state along the lap: :func:`qss_histories`.
"""

from __future__ import annotations

import dataclasses
import math
import time

import numpy as np

from inerter.errors import AnalysisError, InputError
from inerter.model.vehicle.envelope import GGV, LATERAL_CHECKS, compute_ggv, drive_force


@dataclasses.dataclass
class QSSOptions:
    """Settings of the QSS solver.

    Attributes
    ----------
    v_max : float
        Top of the speed grid [m/s] (the car never exceeds it).
    dv : float
        Speed-grid step of the envelope [m/s].
    n_frac : int
        Lateral fractions in the envelope tables.
    corner_margin : float
        Speed subtracted from every cornering limit [m/s] (a driver who does not hit the limit).
    mu_scale : float
        Track grip factor on every tyre potential [-].
    curvature_filter : float
        Width [m] of a centred moving average applied to the curvature (0: none).
    backward_iterations : int
        Fixed-point iterations of the implicit braking step.
    boost : bool
        Use the car's electric boost (within its energy per lap, first come first served).
    v_start : float or None
        Start speed of an open (point-to-point) line [m/s]; default the cornering limit.
    lateral_check : str
        ``loaded`` or ``static``, see :func:`inerter.model.vehicle.envelope.compute_ggv`.
    trail_braking : bool
        Let the car corner above ``ay_max`` while it brakes (the forward load transfer; see
        :mod:`inerter.model.vehicle.envelope_braking`): the passes are capped by the limit while
        braking, and above ``ay_max`` the forward pass must brake at least as much as holds the
        corner.  Default off (the envelope at a_x = 0, as the TUM laptime simulation).
    """

    v_max: float = 120.0
    dv: float = 0.5
    n_frac: int = 33
    corner_margin: float = 0.0
    mu_scale: float = 1.0
    curvature_filter: float = 0.0
    backward_iterations: int = 4
    boost: bool = False
    v_start: float | None = None
    lateral_check: str = "loaded"
    trail_braking: bool = False

    @classmethod
    def from_node(cls, node) -> QSSOptions:
        """Read the options from a config mapping (unknown keys are the caller's ``done()``)."""
        d = cls()
        return cls(
            v_max=node.quantity("v_max", "m/s", d.v_max, min=5.0, max=200.0),
            dv=node.quantity("dv", "m/s", d.dv, min=0.01, max=5.0),
            n_frac=node.integer("n_frac", d.n_frac, min=5, max=200),
            corner_margin=node.quantity("corner_margin", "m/s", d.corner_margin, min=0.0, max=10.0),
            mu_scale=node.quantity("mu_scale", "1", d.mu_scale, min=0.1, max=3.0),
            curvature_filter=node.quantity("curvature_filter", "m", d.curvature_filter, min=0.0),
            backward_iterations=node.integer("backward_iterations", d.backward_iterations, min=1, max=50),
            boost=node.boolean("boost", d.boost),
            v_start=node.quantity("v_start", "m/s", None, min=0.0),
            lateral_check=node.string("lateral_check", d.lateral_check, choices=LATERAL_CHECKS),
            trail_braking=node.boolean("trail_braking", d.trail_braking),
        )


def envelope_options(opt: QSSOptions) -> dict:
    """The keyword arguments of :func:`compute_ggv` that ``opt`` sets."""
    return dict(v_max=opt.v_max, dv=opt.dv, n_frac=opt.n_frac, mu_scale=opt.mu_scale,
                lateral_check=opt.lateral_check, trail_braking=opt.trail_braking)


def filter_curvature(kappa: np.ndarray, ds: float, width: float, closed: bool) -> np.ndarray:
    """Centred moving average of ``kappa`` over ``width`` [m] (odd window, wraps on closed lines)."""
    n = int(round(width / ds)) + 1
    if width <= 0 or n < 2:
        return np.asarray(kappa, float)
    n += (n + 1) % 2  # odd
    k = np.ones(n) / n
    h = n // 2
    ext = np.concatenate([kappa[-h:], kappa, kappa[:h]]) if closed else np.pad(kappa, h, mode="edge")
    return np.convolve(ext, k, mode="valid")


def _boost_force(car):
    """``f(v)``: the electric boost's tractive force [N] (zero below its minimum speed)."""
    e = car.electric

    def f(v):
        v = np.asarray(v, float)
        return np.where(v >= e.min_speed, drive_force(car, v, e.torque)[0], 0.0)

    return f


def speed_profile(
    ggv: GGV,
    kappa: np.ndarray,
    ds: np.ndarray,
    *,
    closed: bool = True,
    corner_margin: float = 0.0,
    v_start: float | None = None,
    boost_mask=None,
    ggv_boost: GGV | None = None,
    backward_iterations: int = 4,
) -> dict:
    """Forward/backward passes on a curvature profile.

    Parameters
    ----------
    ggv : GGV
        The car's envelope.
    kappa : ndarray (n,)
        Curvature at the samples [1/m].
    ds : ndarray (n,)
        Step from sample i to i+1 [m] (for a closed line the last step returns to sample 0).
    closed : bool
        Periodic lap.
    corner_margin : float
        Subtracted from the cornering limit [m/s].
    v_start : float, optional
        Start speed of an open line [m/s].
    boost_mask : ndarray of bool (n,), optional
        Steps where the boost envelope ``ggv_boost`` is used for acceleration.
    backward_iterations : int
        Fixed-point iterations of the implicit braking step.

    Returns
    -------
    dict with ``v`` (n + 1 samples for a closed line, the last the first again; n for an open one),
    ``v_corner``, ``v_forward``, ``v_backward``, ``limit`` (0 cornering, 1 accelerating, 2 braking).
    """
    kappa = np.asarray(kappa, float)
    n = len(kappa)
    vc = np.maximum(ggv.corner_speed(kappa) - corner_margin, ggv.v[0])
    # the passes' cap: the limit while braking where the envelope has one (trail_braking)
    vb = np.maximum(ggv.corner_speed(kappa, braking=True) - corner_margin, ggv.v[0])
    if closed:
        i0 = int(np.argmin(vc))
        order = np.roll(np.arange(n), -i0)
        k, d, c, cb = kappa[order], ds[order], vc[order], vb[order]
        k, c, cb = np.append(k, k[0]), np.append(c, c[0]), np.append(cb, cb[0])
        mask = None if boost_mask is None else np.append(boost_mask[order], False)
    else:
        order = np.arange(n)
        k, d, c, cb = kappa, ds[:-1] if len(ds) == n else ds, vc, vb
        mask = boost_mask
    m = len(k)
    # a closed lap is passed twice (the second lap starts with the first one's end state), so a
    # corner the car cannot hold at full power (its speed decays) still gives a periodic lap
    reps = 2 if closed else 1
    kk = np.concatenate([k[:-1]] * reps + [k[-1:]]) if closed else k
    dd = np.concatenate([d] * reps) if closed else d
    cc = np.concatenate([cb[:-1]] * reps + [cb[-1:]]) if closed else cb
    mm = None if mask is None else (np.concatenate([mask[:-1]] * reps + [mask[-1:]]) if closed else mask)
    M = len(kk)
    fwd = np.empty(M)
    fwd[0] = cc[0] if (closed or v_start is None) else min(v_start, cc[0])
    acc_fn, acc_boost = ggv.accel, (ggv_boost.accel if ggv_boost is not None else None)
    for i in range(M - 1):
        v = fwd[i]
        fn = acc_boost if (mm is not None and acc_boost is not None and mm[i]) else acc_fn
        a = fn(v, v * v * kk[i])
        fwd[i + 1] = min(math.sqrt(max(v * v + 2.0 * a * dd[i], 0.0)), cc[i + 1])
    bwd = np.empty(M)
    bwd[-1] = cc[-1]
    dec = ggv.decel
    for i in range(M - 2, -1, -1):
        w1 = bwd[i + 1]
        w = w1
        for _ in range(backward_iterations):
            b = dec(w, w * w * kk[i])
            w = math.sqrt(w1 * w1 + 2.0 * b * dd[i])
        bwd[i] = min(w, cc[i])
    if closed:  # forward: the second lap; backward: the first (it ran from the far end)
        fwd, bwd = fwd[M - m :], bwd[:m]
    v = np.minimum(fwd, bwd)
    # cornering where the speed is at or above the a_x = 0 limit (above it: braking to hold it)
    limit = np.where(v >= c - 1e-9, 0, np.where(fwd <= bwd, 1, 2))
    if closed:
        inv = np.argsort(order)
        unroll = lambda a: np.append(a[:-1][inv], a[:-1][inv][0])  # noqa: E731
        return {
            "v": unroll(v),
            "v_corner": vc,
            "v_forward": unroll(fwd),
            "v_backward": unroll(bwd),
            "limit": unroll(limit),
        }
    return {"v": v, "v_corner": vc, "v_forward": fwd, "v_backward": bwd, "limit": limit}


def lap_time_of(v: np.ndarray, ds: np.ndarray) -> np.ndarray:
    """Cumulative time [s] at the samples of a speed profile (trapezoidal in 1/v: 2 ds/(v_i + v_{i+1}))."""
    dt = 2.0 * ds / (v[:-1] + v[1:])
    return np.concatenate([[0.0], np.cumsum(dt)])


def xy_line(x, y, *, step: float = 5.0, closed: bool = True, smoothing_length: float = 0.0):
    """A line from x, y points [m] (driving order): a Track of :mod:`inerter.track` resampled every
    ``step`` [m], its curvature from the (optionally smoothed) interpolating spline."""
    from inerter.track.track import from_centreline

    x, y = np.asarray(x, float), np.asarray(y, float)
    zero = np.zeros_like(x)
    return from_centreline(x, y, zero, zero, closed=closed, smoothing_length=smoothing_length, ds=step)


def _line_arrays(line, closed: bool | None):
    if isinstance(line, (tuple, list, np.ndarray)):  # raw (x, y) points
        x, y = line
        line = xy_line(x, y, closed=True if closed is None else closed)
    s = np.asarray(line.s, float)
    kappa = np.asarray(line.kappa, float)
    is_closed = bool(getattr(line, "closed", True) if closed is None else closed)
    length = float(getattr(line, "length", s[-1]))
    if is_closed:
        ds = np.diff(np.append(s, length))
    else:
        ds = np.diff(s)
    if len(s) < 3 or np.any(ds <= 0) or not np.all(np.isfinite(kappa)):
        raise InputError("the line needs at least 3 increasing samples and finite curvature", field="line")
    return s, kappa, ds, is_closed, length


def solve_qss(car, line, options: QSSOptions | None = None, *, closed: bool | None = None) -> dict:
    """Quasi-steady-state lap of ``car`` on a fixed ``line``.

    Parameters
    ----------
    car : LapCar
    line : Track, object with ``s``, ``kappa`` (and ``closed``, ``length``), or ``(x, y)``
        The line driven (a racing line or a centreline), sampled at the QSS step; raw points are
        made a line by :func:`xy_line` (5 m steps, interpolating spline).
    options : QSSOptions
    closed : bool, optional
        Override ``line.closed``.

    Returns
    -------
    dict
        ``lap_time_s, converged, method, solve_time_s, s, t, v, kappa, v_corner, limit, ggv`` and
        the boost bookkeeping (``boost_energy_J``).
    """
    t0 = time.perf_counter()
    opt = options or QSSOptions()
    s, kappa, ds, is_closed, length = _line_arrays(line, closed)
    if opt.curvature_filter > 0:
        kappa = filter_curvature(kappa, float(np.median(ds)), opt.curvature_filter, is_closed)
    ggv = compute_ggv(car, **envelope_options(opt))
    kw = dict(
        closed=is_closed,
        corner_margin=opt.corner_margin,
        v_start=opt.v_start,
        backward_iterations=opt.backward_iterations,
    )
    prof = speed_profile(ggv, kappa, ds, **kw)
    boost_used = 0.0
    if opt.boost:
        if car.electric is None:
            raise InputError("boost requested but the car has no powertrain.electric section", field="boost")
        ggv_b = compute_ggv(car, extra_drive=_boost_force(car), **envelope_options(opt))
        prof, boost_used = _boost_iterations(car, ggv, ggv_b, kappa, ds, prof, kw)
    v = prof["v"]
    if not np.all(np.isfinite(v)) or np.any(v <= 0):
        raise AnalysisError("QSS speed profile is not positive and finite")
    s_out = np.append(s, length) if is_closed else s
    t = lap_time_of(v, ds if is_closed else ds[: len(v) - 1])
    return {
        "method": "qss",
        "converged": True,
        "lap_time_s": float(t[-1]),
        "solve_time_s": time.perf_counter() - t0,
        "s": s_out,
        "t": t,
        "v": v,
        "kappa": np.append(kappa, kappa[0]) if is_closed else kappa,
        "v_corner": np.append(prof["v_corner"], prof["v_corner"][0]) if is_closed else prof["v_corner"],
        "limit": prof["limit"],
        "ds": ds,
        "closed": is_closed,
        "ggv": ggv,
        "boost_energy_J": boost_used,
    }


def _boost_iterations(car, ggv, ggv_b, kappa, ds, prof, kw, iterations: int = 6):
    """First-come-first-served boost: on full-throttle steps above the boost's minimum speed,
    from the start of the lap until the energy per lap is spent; re-run until the set is stable.

    The energy drawn from the store is the wheel power of :func:`_boost_force` over the driveline
    and motor efficiencies (the motor's power is given at its shaft), times the step's time.
    """
    e = car.electric
    bf = _boost_force(car)

    def step_energy(p):
        v = p["v"]
        dt = 2.0 * ds[: len(v) - 1] / (v[:-1] + v[1:])
        return bf(v[:-1]) * v[:-1] / (car.gearbox.efficiency * e.efficiency) * dt

    mask = np.zeros(len(kappa), bool)
    for _ in range(iterations):
        energy = np.where(prof["limit"][:-1] == 1, step_energy(prof), 0.0)  # full-throttle steps
        new_mask = (np.cumsum(energy) <= e.energy) & (energy > 0)
        if np.array_equal(new_mask, mask):
            break
        mask = new_mask
        prof = speed_profile(ggv, kappa, ds, boost_mask=mask, ggv_boost=ggv_b, **kw)
    return prof, float(np.sum(step_energy(prof)[mask[: len(prof["v"]) - 1]]))


def qss_histories(car, result: dict) -> dict:
    """Histories along a QSS lap: accelerations, loads, aero, ride heights, gears, controls, slips.

    Returns a dict of arrays on the samples of ``result["s"]`` (see :mod:`inerter.solver.ocp.lap`).
    """
    from inerter.model.vehicle.loads import aero_state, car_wheel_loads
    from inerter.model.vehicle.slips import axle_slips

    v, s = result["v"], result["s"]
    dsv = np.diff(s)
    ax = np.empty_like(v)
    ax[:-1] = (v[1:] ** 2 - v[:-1] ** 2) / (2.0 * dsv)
    ax[-1] = ax[0] if result["closed"] else ax[-2]
    ay = v**2 * result["kappa"]
    aero = aero_state(car, v, ax)
    fz = car_wheel_loads(car, v, ax, ay, aero)
    cl_a, balance, cd_a = car.aero.coefficients(
        aero["h_front"] if car.ride_height else 0 * v, aero["h_rear"] if car.ride_height else 0 * v
    )
    r = car.driven_tyre.rolling_radius(v)
    gear = car.gearbox.gear_index(v, r)
    omega = v / r * car.gearbox.overall[gear]
    f_full, e_i = drive_force(car, v)
    res = aero["drag"] + car.rolling.force(sum(fz), v)
    f_long = car.mass * ax + res  # tyre force the motion needs [N]
    throttle = np.clip(
        np.where(f_long > 0, (car.mass * e_i * ax + res) / np.maximum(f_full, 1e-9), 0.0), 0, 1
    )
    b_max = np.interp(v, result["ggv"].v, result["ggv"].ax_brk[:, 0])
    brake = np.clip(np.where(f_long < 0, -f_long / (car.mass * b_max), 0.0), 0.0, 1.0)
    l = car.wheelbase
    fy_f, fy_r = car.mass * ay * car.lr / l, car.mass * ay * car.lf / l
    slips = axle_slips(car, fz, fy_f, fy_r, f_long)
    return {
        "s": s,
        "t": result["t"],
        "v": v,
        "ax": ax,
        "ay": ay,
        "kappa": result["kappa"],
        "fz_fl": fz[0],
        "fz_fr": fz[1],
        "fz_rl": fz[2],
        "fz_rr": fz[3],
        "down_front": aero["down_front"],
        "down_rear": aero["down_rear"],
        "drag": aero["drag"],
        "h_front": aero["h_front"],
        "h_rear": aero["h_rear"],
        "pitch": np.arctan2(aero["h_front"] - aero["h_rear"], l),
        "cl_a": cl_a,
        "balance": balance,
        "cd_a": cd_a,
        "gear": gear + 1,
        "engine_speed": omega,
        "throttle": throttle,
        "brake": brake,
        "u_tb": throttle - brake,
        "v_corner": result["v_corner"],
        "limit": result["limit"],
        **slips,
    }
