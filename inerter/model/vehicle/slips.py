"""Tyre slips that produce given forces: inversion of a tyre's pure-slip curves (numpy).

The QSS solver knows forces, not slips.  For its histories each wheel's share of the axle force
(in proportion to the wheel's potential, i.e. equal utilisation) is turned into the slip angle
or slip ratio of the rising branch of the tyre's pure-slip curve by bisection.  Combined slip is
not inverted (the two inversions are independent), which is adequate for plotting histories.
"""

from __future__ import annotations

import numpy as np

_N_BISECT = 40


def _peak(fn, grid, fz):
    """Slip of the force peak on ``grid`` for each load (the rising branch ends there)."""
    vals = np.abs(fn(grid[:, None], fz[None, :]))
    return grid[np.argmax(vals, axis=0)], vals.max(axis=0)


def invert_pure(fn, force, fz, slip_max: float) -> np.ndarray:
    """Slip x in [0, x_peak] with |fn(x, fz)| = |force| (clipped at the peak), signed like ``force``.

    Parameters
    ----------
    fn : callable
        ``fn(slip, fz) -> force`` of one tyre (pure slip), vectorised.
    force, fz : ndarray
        Wanted force [N] and load [N].
    slip_max : float
        Upper end of the search grid [-] or [rad].
    """
    force = np.asarray(force, float)
    fz = np.broadcast_to(np.asarray(fz, float), force.shape).ravel()
    target = np.abs(force).ravel()
    grid = np.linspace(0.0, slip_max, 61)
    hi, fpk = _peak(fn, grid, fz)
    target = np.minimum(target, fpk)
    lo = np.zeros_like(hi)
    for _ in range(_N_BISECT):
        mid = 0.5 * (lo + hi)
        below = np.abs(fn(mid, fz)) < target
        lo, hi = np.where(below, mid, lo), np.where(below, hi, mid)
    return (0.5 * (lo + hi) * np.sign(force).ravel()).reshape(force.shape)


def axle_slips(car, fz, fy_front, fy_rear, f_long) -> dict:
    """Per-wheel slip angles and slip ratios that carry the QSS forces.

    Parameters
    ----------
    car : LapCar
    fz : tuple of 4 ndarray
        Wheel loads FL, FR, RL, RR [N].
    fy_front, fy_rear : ndarray
        Axle lateral forces [N].
    f_long : ndarray
        Total longitudinal tyre force [N] (drive > 0 on the driven axles, braking < 0 on all
        wheels in proportion to their potentials).

    Returns
    -------
    dict with ``alpha_fl ... alpha_rr`` [rad] and ``kappa_fl ... kappa_rr`` [-].
    """
    names = ("fl", "fr", "rl", "rr")
    tyres = (car.tyre_front, car.tyre_front, car.tyre_rear, car.tyre_rear)
    pots = [t.peak_forces(f) for t, f in zip(tyres, fz, strict=True)]
    fy_axle = (fy_front, fy_front, fy_rear, fy_rear)
    pair = ((0, 1), (0, 1), (2, 3), (2, 3))
    driven = {"rear": (2, 3), "front": (0, 1), "all": (0, 1, 2, 3)}[car.drive]
    fx_drive_pot = sum(pots[i][0] for i in driven)
    fx_all_pot = sum(p[0] for p in pots)
    out = {}
    for i, (name, tyre) in enumerate(zip(names, tyres, strict=True)):
        a, b = pair[i]
        share_y = pots[i][1] / (pots[a][1] + pots[b][1])
        fy = fy_axle[i] * share_y
        fx = np.where(
            f_long > 0,
            f_long * (pots[i][0] / fx_drive_pot if i in driven else 0.0),
            f_long * pots[i][0] / fx_all_pot,
        )
        out[f"alpha_{name}"] = invert_pure(lambda x, z, t=tyre: t.forces(0.0 * x, x, z)[1], fy, fz[i], 0.35)
        out[f"kappa_{name}"] = invert_pure(lambda x, z, t=tyre: t.forces(x, 0.0 * x, z)[0], fx, fz[i], 0.4)
    return out
