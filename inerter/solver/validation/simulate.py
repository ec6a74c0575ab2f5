"""Drive the ride model with a run's measured post displacements (time domain).

The full-car model (:func:`inerter.model.ride.full_car`: nonlinear tyres, lift-off) is
simulated at an internal rate of at least :data:`MIN_INTERNAL_HZ` (the measured post
signals are band-limited interpolated up by an integer factor), and its outputs are
decimated back to the rig rate with the same zero-phase polyphase filter, giving the
channels a rig would have recorded from the model: ``body_acc``, ``hub_acc``,
``pad_load`` (static + dynamic, compression positive) and ``strut_disp``.  The car's
sprung submass and digressive dampers are simulated (:mod:`inerter.model.ride`).
"""

from __future__ import annotations

import dataclasses

import numpy as np
from scipy.signal import resample_poly

from inerter.model.ride import full_car
from inerter.model.ride.simulate import simulate
from inerter.parameters.car import CORNERS, CarParameters, split_series_spring
from inerter.rig.format import RigRun

MIN_INTERNAL_HZ = 1000.0


def split_installation_spring(car: CarParameters, name: str | None) -> CarParameters:
    """Move a top-level series spring ``name`` out of each corner network into
    ``Corner.installation_stiffness`` (so the model's strut potentiometer does not span it).

    Files written by estimate and refine already store it there; this keeps older files
    (``series(k_i, ...)`` inside the network) reading correctly.  Corners that already
    have an installation stiffness are left alone."""
    if not name:
        return car
    corners = {}
    for cn in CORNERS:
        c = car.corners[cn]
        spec, k = (
            (c.network, None)
            if c.installation_stiffness is not None
            else split_series_spring(c.network, name)
        )
        corners[cn] = c if k is None else dataclasses.replace(c, network=spec, installation_stiffness=k)
    return car.replace(corners=corners)


def simulate_run(
    car: CarParameters, run: RigRun, fs: float, *, min_internal_hz: float = MIN_INTERNAL_HZ
) -> dict:
    """Channels the model produces for the run's measured post displacements.

    Parameters
    ----------
    car : CarParameters
        One car (no batch); installation springs already split off.
    run : RigRun
        The measured run (its ``actuator_disp`` drives the model).
    fs : float
        Rig sample rate [Hz].
    min_internal_hz : float
        Lowest internal simulation rate [Hz].

    Returns
    -------
    dict
        ``actuator_disp``, ``pad_acc`` (measured, passed through), ``body_acc``, ``hub_acc``,
        ``pad_load`` [N], ``strut_disp`` [m]: arrays (4, n); and ``lift_off`` (4,), the
        fraction of time each tyre spent without contact.
    """
    up = max(1, int(np.ceil(min_internal_hz / fs)))
    act = np.asarray(run.signals["actuator_disp"], float)
    n = act.shape[1]
    road = resample_poly(act - act[:, :1], up, 1, axis=1).T if up > 1 else (act - act[:, :1]).T
    road = np.ascontiguousarray(road)
    t = np.arange(road.shape[0]) / (fs * up)
    model = full_car(car)
    res = simulate(model, t, road, outputs=["body_acc", "hub_acc", "cpl", "strut_disp"])
    static = car.static_loads()
    out = {"actuator_disp": act, "pad_acc": np.asarray(run.signals["pad_acc"], float)}
    for name, q in (
        ("body_acc", "body_acc"),
        ("hub_acc", "hub_acc"),
        ("pad_load", "cpl"),
        ("strut_disp", "strut_disp"),
    ):
        y = res[q]
        y = resample_poly(y, 1, up, axis=0) if up > 1 else y
        y = y[:n].T
        if name == "pad_load":
            y = y + static[:, None]
        out[name] = y
    out["lift_off"] = np.asarray(res.lift_off, float)
    return out
