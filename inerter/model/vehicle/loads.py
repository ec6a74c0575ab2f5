"""Quasi-static four-wheel loads with aero downforce and steady-state load transfer.

Point-mass car with a rigid body: longitudinal transfer ``m a_x h / l`` between the axles and a
lateral transfer moment ``m a_y h`` shared by the axles in the ratio ``lltd_front``.  With ride-
height dependent aero the downforce changes the ride heights (axle heave rates), which change the
downforce: a short fixed-point iteration finds the consistent state.  Works on numpy arrays
(broadcast) and, except for the iteration count, on casadi symbols.
"""

from __future__ import annotations

from inerter.model.vehicle import ops

#: wheel loads are floored at this value [N] (a wheel in the air still gets a tiny potential)
FZ_MIN = 30.0


def wheel_loads(m, g, lf, lr, h, track_front, track_rear, lltd_front, down_front, down_rear, ax, ay):
    """Steady-state vertical loads of the four wheels.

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
    l = lf + lr
    axle_f = m * g * lr / l + down_front - m * ax * h / l
    axle_r = m * g * lf / l + down_rear + m * ax * h / l
    dlat_f = lltd_front * m * ay * h / track_front  # per-wheel change, front
    dlat_r = (1.0 - lltd_front) * m * ay * h / track_rear  # per-wheel change, rear
    fl = ops.fmax(0.5 * axle_f - dlat_f, FZ_MIN)
    fr = ops.fmax(0.5 * axle_f + dlat_f, FZ_MIN)
    rl = ops.fmax(0.5 * axle_r - dlat_r, FZ_MIN)
    rr = ops.fmax(0.5 * axle_r + dlat_r, FZ_MIN)
    return fl, fr, rl, rr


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
    n = iterations if car.aero.depends_on_ride_height else 1
    for _ in range(n):
        df, dr, drag = car.aero.forces(v, hf, hr)
        hf, hr = rh.heights(df - dtrans, dr + dtrans)
        hf, hr = ops.fmax(hf, 0.0), ops.fmax(hr, 0.0)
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
