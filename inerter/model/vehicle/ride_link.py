"""The lap car's link to the ride parameter set: quasi-static axle heave rates from the suspension.

A ride parameter set (:class:`inerter.parameters.car.CarParameters`: per-corner networks, installation
springs, vertical tyres, axle heave elements) comes from the car config's ``ride:`` key or from
``inerter lts --params``.  The QSS solver only needs its quasi-static content: per axle, the static
stiffness of each corner's wheel-frame network (installation spring in series) plus the axle's
heave element, in series with the tyre's linearised stiffness, summed over the two wheels.  These
replace the ``ride_height`` heave rates of the car config (the static ride heights stay).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from inerter.errors import InputError

_OMEGA_STATIC = 1e-9  # [rad/s] "static" frequency: damper branches add ~(c w)^2/k, 1e-20 relative (eq. 5.4)


def load_ride(ride):
    """A CarParameters from an object, a car ride YAML or an ``inerter-params/1`` file (default setup)."""
    from inerter.parameters.car import CarParameters

    if ride is None or isinstance(ride, CarParameters):
        return ride
    path = Path(ride)
    if path.suffix.lower() in (".h5", ".hdf5"):
        from inerter.parameters.params_file import load_car

        return load_car(path)
    return CarParameters.load(path)


def _static(spec) -> float:
    k = spec.network.dynamic_stiffness(np.array([_OMEGA_STATIC]), dict(spec.values))
    return float(np.real(np.ravel(k))[0])


def heave_rates(ride) -> tuple[float, float]:
    """Quasi-static axle heave rates (front, rear) [N/m] of a ride parameter set (single car)."""
    from inerter.model.ride.builders import corner_element

    if ride.batch_size is not None:
        raise InputError("a batch of cars", field="ride", expected="one ride parameter set")
    out = []
    for axle, names in (("front", ("FL", "FR")), ("rear", ("RL", "RR"))):
        ax = ride.axles[axle]
        heave = 0.0
        if ax.heave is not None:
            spec = ax.heave
            if ride.network_frame == "strut":
                spec = spec.scaled(1.0 / float(ax.heave_installation_ratio) ** 2)
            heave = _static(spec) / 2.0  # shared equally by the two wheels
        total = 0.0
        for name in names:
            k_s = _static(corner_element(ride, name, np.zeros(1)).spec) + heave
            k_t = float(ride.tyre(name).linearised()[0])
            if k_s <= 0 or k_t <= 0:
                raise InputError(
                    f"corner {name} has no static stiffness",
                    field=f"ride.corners.{name}",
                    expected="a spring in the suspension network",
                )
            total += 1.0 / (1.0 / k_s + 1.0 / k_t)
        out.append(total)
    return out[0], out[1]


def with_ride(car, ride):
    """``car`` with its ride-height heave rates taken from ``ride`` (unchanged without ride heights)."""
    params = load_ride(ride)
    if params is None or car.ride_height is None:
        return car, None
    kf, kr = heave_rates(params)
    rh = type(car.ride_height)(car.ride_height.front, car.ride_height.rear, kf, kr)
    return car.replace(ride_height=rh), (kf, kr)
