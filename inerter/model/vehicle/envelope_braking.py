"""The lateral limit while braking (:func:`.envelope.compute_ggv`'s ``trail_braking``).

``ay_max(v)`` is the lateral limit at a_x = 0.  A deceleration moves load from the rear axle to
the front one.  Where the front axle limits cornering at a_x = 0 (its share of the lateral force,
m a_y l_r / l, meets its potential first), that load lifts the limit: the car corners harder
while it brakes, up to the deceleration at which the rear axle (unloaded, and braking its share)
or the front (braking its share) runs out.  A QSS on ``ay_max`` alone cannot enter a corner
faster than its steady-state speed, which a transient car (the MLOA) can and does.

For every speed of the grid the lateral limit ``ay_lat(v, b)`` is found by bisection at
decelerations ``b`` from 0 to the straight-line maximum; ``ay_brk(v)`` is its largest value, and
on ``ay = ay_max + g (ay_brk - ay_max)`` (``g`` uniform in [0, 1]) the tables give the least and
the largest deceleration at which ``ay`` holds.  A car limited by its rear axle at a_x = 0 has
``ay_brk = ay_max`` (no such band).
"""

from __future__ import annotations

import numpy as np

from inerter.model.vehicle.envelope import brake_capacity, drive_left

#: decelerations per speed at which the lateral limit is found
N_DECEL = 25
#: refinements of the peak (17 samples over the two intervals about the best one)
REFINE = 3
#: points of the tables between ay_max and ay_brk
N_BAND = 17


def braking_lateral(state, car, v, ay_max, b_top, drive_axles, ay_table, iterations: int = 12):
    """Lateral limit while braking and the decelerations that hold it.

    Parameters
    ----------
    state : callable
        ``state(v, ax, ay) -> (pot, fyf_pot, fyr_pot, res)`` of :func:`.envelope.compute_ggv`
        (wheel loads and potentials [N], axle lateral potentials [N], drag + rolling resistance [N]).
    car : LapCar
    v : ndarray (nv,)
        Speed grid [m/s].
    ay_max : ndarray (nv,)
        Lateral limit at a_x = 0 [m/s^2].
    b_top : ndarray (nv,)
        Straight-line deceleration limit [m/s^2] (the top of the decelerations searched).
    drive_axles : (bool, bool)
        Driven front, rear axle.
    ay_table : ndarray (nv, nf)
        Lateral accelerations [m/s^2] (up to ``ay_max``) at which ``b_hold`` is wanted.
    iterations : int
        Bisection steps / 3 (as ``compute_ggv``).

    Returns
    -------
    ay_brk : ndarray (nv,)
        Lateral limit while braking [m/s^2], at least ``ay_max``.
    b_min, b_max : ndarray (nv, N_BAND)
        Least and largest deceleration [m/s^2] holding ``ay = ay_max + g (ay_brk - ay_max)``.
    b_hold : ndarray (nv, nf)
        Largest deceleration [m/s^2] at which ``ay_table`` holds (both axles cornering).

    Notes
    -----
    The decelerations at which a lateral acceleration holds are taken to be one interval (the
    lateral limit rises with the deceleration to one peak, then falls), so its ends are found by
    bisection from the peak of the sampled limit.
    """
    m, l = car.mass, car.wheelbase
    n_f, n_r = car.tyre_front.ellipse_exponent, car.tyre_rear.ellipse_exponent
    steps = 2 * iterations + 12     # bisection halvings: ~1e-11 of the bracket

    def holds(vv, b, ay):
        """Whether the car holds lateral ``ay`` at speed ``vv`` while decelerating at ``b``."""
        pot, fyf_pot, fyr_pot, res = state(vv, -b, ay)
        fyf, fyr = m * ay * car.lr / l, m * ay * car.lf / l   # yaw balance, as ay_max
        r_mean = 0.5 * (car.tyre_front.rolling_radius(vv) + car.tyre_rear.rolling_radius(vv))
        f_brake = m * b - res                                  # > 0 brakes, < 0 drives
        long_ok = np.where(
            f_brake >= 0.0,
            f_brake <= brake_capacity(car, pot, fyf_pot, fyr_pot, fyf, fyr, r_mean, n_f, n_r),
            -f_brake <= drive_left(pot, fyf_pot, fyr_pot, fyf, fyr, drive_axles, n_f, n_r),
        )
        return (fyf <= fyf_pot) & (fyr <= fyr_pot) & long_ok

    # the lateral limit at sampled decelerations, and its peak
    B = b_top[:, None] * np.linspace(0.0, 1.0, N_DECEL)[None, :]
    V = v[:, None] + 0.0 * B
    ay_lat = _boundary(lambda ay: holds(V, B, ay), np.zeros_like(B),
                       np.broadcast_to(2.0 * ay_max[:, None] + 5.0, B.shape).copy(), steps)
    rows = np.arange(len(v))
    k = np.argmax(ay_lat, axis=1)
    b_peak, a_peak = B[rows, k], ay_lat[rows, k]
    # the peak is usually a kink (where the front's rising and the rear's falling limits cross):
    # resample the two intervals about the best sample, REFINE times (error ~ (2/16)^3 of a step)
    width = b_top / (N_DECEL - 1)
    for _ in range(REFINE):
        lo_b = np.maximum(b_peak - width, 0.0)
        Bs = lo_b[:, None] + (np.minimum(b_peak + width, b_top) - lo_b)[:, None] * np.linspace(0.0, 1.0, 17)
        Vs = v[:, None] + 0.0 * Bs
        As = _boundary(lambda ay, Vs=Vs, Bs=Bs: holds(Vs, Bs, ay), np.zeros_like(Bs),
                       np.broadcast_to(2.0 * ay_max[:, None] + 5.0, Bs.shape).copy(), steps)
        k = np.argmax(As, axis=1)
        better = As[rows, k] > a_peak
        b_peak, a_peak = np.where(better, Bs[rows, k], b_peak), np.maximum(a_peak, As[rows, k])
        width = width / 8.0
    ay_brk = np.maximum(ay_max, a_peak)

    def ends(ay, least=True):
        """Least (or None) and largest deceleration holding ``ay`` (rows: speeds; ay <= ay_brk)."""
        vv, bp = v[:, None] + 0.0 * ay, b_peak[:, None] + 0.0 * ay
        b_lo = None
        if least:  # below it the front axle lacks load; it holds at the peak
            lo_fail = ~holds(vv, 0.0 * ay, ay)
            first = _boundary(lambda b: ~holds(vv, b, ay), 0.0 * ay, bp, steps, upper=True)
            b_lo = np.where(lo_fail, first, 0.0)
        top = b_top[:, None] + 0.0 * ay
        hi_ok = holds(vv, top, ay)
        b_hi = np.where(hi_ok, top, _boundary(lambda b: holds(vv, b, ay), bp, top, steps))
        return b_lo, b_hi

    g = np.linspace(0.0, 1.0, N_BAND)
    b_min, b_max = ends(ay_max[:, None] + g[None, :] * (ay_brk - ay_max)[:, None])
    _, b_hold = ends(np.minimum(ay_table, ay_brk[:, None]), least=False)
    return ay_brk, b_min, b_max, b_hold


def _boundary(pred, lo, hi, steps: int, upper: bool = False):
    """Bisection on whole arrays between ``lo`` (``pred`` true) and ``hi`` (false).

    Returns the last point where ``pred`` holds, or with ``upper`` the first where it fails
    (for a predicate "not yet feasible", the least feasible point).
    """
    lo, hi = np.array(lo, float), np.array(hi, float)
    for _ in range(steps):
        mid = 0.5 * (lo + hi)
        ok = pred(mid)
        lo, hi = np.where(ok, mid, lo), np.where(ok, hi, mid)
    return hi if upper else lo
