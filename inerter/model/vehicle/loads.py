"""Quasi-static four-wheel loads with aero downforce and steady-state load transfer.

Point-mass car with a rigid body: longitudinal transfer ``m a_x h / l`` between the axles and a
lateral transfer moment ``m a_y h`` shared by the axles in the ratio ``lltd_front``, both limited
where a wheel lifts (:func:`wheel_loads`; past both axles the car rolls over,
:func:`rollover_lateral`).  With ride-height dependent aero the downforce changes the ride
heights (axle heave rates), which change the downforce: a short fixed-point iteration finds
the consistent state.  Works on numpy arrays (broadcast) and, except for the iteration count,
on casadi symbols.
"""

from __future__ import annotations

from inerter.model.vehicle import ops

#: wheel loads are floored at this value [N] (a wheel in the air still gets a tiny potential)
FZ_MIN = 30.0


def _clip(x, lo, hi):
    return ops.fmin(ops.fmax(x, lo), hi)


def wheel_loads(m, g, lf, lr, h, track_front, track_rear, lltd_front, down_front, down_rear, ax, ay):
    """Steady-state vertical loads of the four wheels.

    The longitudinal transfer ``m a_x h / l`` (eq. (6.3)-(6.4) of the point-mass car) moves load
    between the axles until one of them is unloaded; the lateral transfer moment ``m a_y h`` is
    shared by the axles in the ratio ``lltd_front`` until an axle's inner wheel lifts (moment
    ``F_axle t / 2``), the rest then going to the other axle (a roll-stiff chassis).  Past both
    axles' capacities the car would roll over (:func:`rollover_lateral`); the loads then stay at
    both inner wheels lifted.  So the four loads always sum to the weight plus the downforce,
    and a higher CoG never adds load (an unlimited transfer put more load on the outer wheel
    than its axle carries, and so more grip: the generic car's QSS lap on the Bahrain-like track
    came out 3 s faster with its CoG at 0.6 m than at 0.28 m).

    Parameters
    ----------
    m : float
        Mass [kg].
    g : float
        Gravity [m/s^2].
    lf, lr : float
        CoG to front / rear axle [m].
    h : float
        CoG height [m].
    track_front, track_rear : float
        Track widths [m].
    lltd_front : float
        Front share of the lateral load-transfer moment [-].
    down_front, down_rear : array_like
        Aerodynamic downforce on each axle [N].
    ax, ay : array_like
        Longitudinal (forward +) and lateral (left +) acceleration [m/s^2].

    Returns
    -------
    fl, fr, rl, rr : array_like
        Wheel loads [N], floored at :data:`FZ_MIN`.
    """
    axle_f, axle_r = axle_loads(m, g, lf, lr, h, down_front, down_rear, ax)
    cap_f = 0.5 * axle_f * track_front   # moment [N m] that lifts the axle's inner wheel
    cap_r = 0.5 * axle_r * track_rear
    m_f = lltd_front * m * ay * h        # each axle's share of the moment m a_y h [N m]
    m_r = (1.0 - lltd_front) * m * ay * h
    r0 = _clip(m_r, -cap_r, cap_r)
    f1 = _clip(m_f + (m_r - r0), -cap_f, cap_f)   # what the rear cannot take goes to the front,
    m_r = _clip(r0 + (m_f + (m_r - r0) - f1), -cap_r, cap_r)   # what the front cannot, to the rear
    dlat_f = f1 / track_front  # per-wheel change, front
    dlat_r = m_r / track_rear  # per-wheel change, rear
    fl = ops.fmax(0.5 * axle_f - dlat_f, FZ_MIN)
    fr = ops.fmax(0.5 * axle_f + dlat_f, FZ_MIN)
    rl = ops.fmax(0.5 * axle_r - dlat_r, FZ_MIN)
    rr = ops.fmax(0.5 * axle_r + dlat_r, FZ_MIN)
    return fl, fr, rl, rr


def axle_loads(m, g, lf, lr, h, down_front, down_rear, ax):
    """Front and rear axle loads [N] with the longitudinal transfer ``m a_x h / l``, each between
    nothing and the weight plus downforce (an axle in the air carries nothing; the expressions are
    the unlimited transfer's to the last bit wherever both axles carry load)."""
    l = lf + lr
    total = m * g + down_front + down_rear
    axle_f = _clip(m * g * lr / l + down_front - m * ax * h / l, 0.0, total)
    axle_r = _clip(m * g * lf / l + down_rear + m * ax * h / l, 0.0, total)
    return axle_f, axle_r


def rollover_lateral(m, g, lf, lr, h, track_front, track_rear, down_front, down_rear, ax=0.0):
    """Lateral acceleration [m/s^2] at which both inner wheels lift (the rigid car rolls over):
    ``(F_f t_f + F_r t_r) / (2 m h)`` with the axle loads ``F`` of :func:`axle_loads` (weight,
    downforce, longitudinal transfer); about ``1e9`` times larger at ``h = 0``.  Without aero and
    with equal tracks it is the static stability factor ``g t / (2 h)``."""
    axle_f, axle_r = axle_loads(m, g, lf, lr, h, down_front, down_rear, ax)
    return 0.5 * (axle_f * track_front + axle_r * track_rear) / (m * ops.fmax(h, 1e-9))


def car_rollover_lateral(car, ax, aero):
    """:func:`rollover_lateral` of a :class:`~inerter.model.vehicle.car.LapCar` (``aero`` from
    :func:`aero_state`)."""
    return rollover_lateral(car.mass, car.gravity, car.lf, car.lr, car.h_cog, car.track_front,
                            car.track_rear, aero["down_front"], aero["down_rear"], ax)


def aero_state(car, v, ax=0.0, iterations: int = 6):
    """Aero forces and ride heights of ``car`` at speed ``v`` and acceleration ``ax``.

    With a ride-height map, ride heights follow from the static heights minus the axle load
    change (downforce and longitudinal transfer) over the heave rates, iterated ``iterations``
    times (the map's sensitivity is small, so this contracts quickly).

    Returns
    -------
    dict with ``down_front``, ``down_rear``, ``drag`` [N], ``h_front``, ``h_rear`` [m]
    (nan without ride-height data).
    """
    rh = car.ride_height
    l = car.wheelbase
    dtrans = car.mass * ax * car.h_cog / l
    if rh is None:
        hf = hr = 0.0 * v + float("nan")
        df, dr, drag = car.aero.forces(v, 0.0 * v, 0.0 * v)
        return {"down_front": df, "down_rear": dr, "drag": drag, "h_front": hf, "h_rear": hr}
    hf, hr = rh.front + 0.0 * v, rh.rear + 0.0 * v
    hf_top, hr_top = rh.heights(-car.mass * car.gravity * car.lr / l, -car.mass * car.gravity * car.lf / l)
    n = iterations if car.aero.depends_on_ride_height else 1
    for _ in range(n):
        df, dr, drag = car.aero.forces(v, hf, hr)
        hf, hr = rh.heights(df - dtrans, dr + dtrans)
        # between the ground and the height at which the axle's wheels carry nothing (lift or
        # a load transfer unloading it fully: the suspension at full droop of a rigid car)
        hf = ops.fmin(ops.fmax(hf, 0.0), hf_top)
        hr = ops.fmin(ops.fmax(hr, 0.0), hr_top)
    df, dr, drag = car.aero.forces(v, hf, hr)
    return {"down_front": df, "down_rear": dr, "drag": drag, "h_front": hf, "h_rear": hr}


def car_wheel_loads(car, v, ax, ay, aero=None):
    """:func:`wheel_loads` for a :class:`~inerter.model.vehicle.car.LapCar` (aero from :func:`aero_state`)."""
    a = aero_state(car, v, ax) if aero is None else aero
    return wheel_loads(
        car.mass,
        car.gravity,
        car.lf,
        car.lr,
        car.h_cog,
        car.track_front,
        car.track_rear,
        car.lltd_front,
        a["down_front"],
        a["down_rear"],
        ax,
        ay,
    )
