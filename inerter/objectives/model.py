"""True-model objectives of a car parameter set: half-car FRFs -> J1-J3 and S1-S3.

:func:`objective_values` is the kernel the optimiser's DoE, validation and
Pareto re-evaluation call (through the evaluation runner, one payload per
design point, see :func:`evaluate_payload`).  It sets the design variables on
the car's front/rear corner networks as a batch
(:meth:`CarParameters.with_network_values`), asks the half-car ride model for
the exact FRFs of the contact-patch loads and ride heights to each axle's road
input, and returns per design the vector of :data:`VALUE_NAMES`.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from inerter.config import ConfigNode
from inerter.errors import InputError

#: the vector every true-model evaluation returns
VALUE_NAMES = ("J1", "J2", "J3", "S1", "S2", "S3")
VALUE_UNITS = ("N/m", "m/m", "m/m", "N", "m", "m")
TARGET_INDEX = {"weighted": [0, 1, 2], "spectrum": [3, 4, 5]}


def layout_car(car, inerter: bool):
    """The car with (``inerter=True``: unchanged) or without its inerter branches.

    The conventional layout applies the networks module's ``remove_inerters`` to every
    corner network and keeps the values of the parameters that remain.
    """
    if inerter:
        return car
    from inerter.model.networks import parse_network, remove_inerters
    from inerter.parameters.car import NetworkSpec

    corners = {}
    for name, c in car.corners.items():
        net = remove_inerters(parse_network(c.network.expression))
        vals = {k: v for k, v in c.network.values.items() if k in net.parameters}
        corners[name] = dataclasses.replace(c, network=NetworkSpec(net.expression, vals))
    return dataclasses.replace(car, corners=corners)


def layout_parameters(car, axle: str) -> tuple[str, ...]:
    """Network parameter names of an axle's (front-left or rear-left) corner."""
    corner = "FL" if axle == "front" else "RL"
    return tuple(car.corners[corner].network.values)


def design_batch(car, variables, X):
    """A batch car with design variables ``[(axle, parameter), ...]`` set from X (n, d)."""
    X = np.atleast_2d(np.asarray(X, float))
    out = car
    for axle in ("front", "rear"):
        vals = {par: X[:, j] for j, (ax, par) in enumerate(variables) if ax == axle}
        if vals:
            out = out.with_network_values(axle, **vals)
    if not any(True for _ in variables):
        raise InputError("no design variables", field="design")
    return out


def ride_frfs(car, omega) -> dict:
    """Half-car FRFs per unit front and rear road input.

    Returns
    -------
    dict
        ``cpl_front``, ``cpl_rear`` (axle dynamic contact-patch loads [N/m]) and
        ``rh_front``, ``rh_rear`` (ride heights, eq. 4.22 [m/m]), each a pair
        (response to the front road input, response to the rear road input) of complex
        arrays (batch..., n_f).
    """
    from inerter.model.ride import frequency_response, half_car

    fr = frequency_response(half_car(car), np.asarray(omega) / (2 * np.pi), outputs=["cpl", "ride_height"])
    i_f, i_r = fr.inputs.index("front"), fr.inputs.index("rear")
    out = {}
    for short, key in (("cpl", "cpl"), ("rh", "ride_height")):
        d = np.moveaxis(np.asarray(fr[key]), -3, -1)  # (..., channel, input, freq)
        for axle in ("front", "rear"):
            ch = fr.labels[key].index(axle)
            out[f"{short}_{axle}"] = (d[..., ch, i_f, :], d[..., ch, i_r, :])
    return out


def objective_values(car, settings, variables, X) -> np.ndarray:
    """J1-J3 (eq. 7.4-7.16) and S1-S3 (road spectrum) for a batch of designs.

    Parameters
    ----------
    car : CarParameters
        The layout's car (single, not batched).
    settings : ObjectiveSettings
        Speed, axle weights, band, road.
    variables : list of (axle, parameter)
    X : array (n, d)
        Design values [SI].

    Returns
    -------
    array (n, 6)
        In :data:`VALUE_NAMES` order.
    """
    from inerter.objectives.criteria import weighted_objectives
    from inerter.objectives.road import make_road, spectrum_objectives
    from inerter.objectives.weighting import modal_weights

    s = settings
    f = np.linspace(s.f_min, s.f_max, s.points)
    omega = 2 * np.pi * f
    batch = design_batch(car, variables, X)
    frf = ride_frfs(batch, omega)
    a, b = float(np.mean(car.a)), float(np.mean(car.b))
    loads = np.asarray(car.static_loads(), float)
    w_front, w_rear = float(loads[..., :2].sum()), float(loads[..., 2:].sum())
    wh, wp = modal_weights(omega, s.speed, a, b)
    kw = dict(a=a, b=b, w_front=w_front, w_rear=w_rear, q_front=s.q_front, q_rear=s.q_rear)
    J = weighted_objectives(frf, wh, wp, **kw)
    road = make_road(ConfigNode(dict(s.road), "<road>", "objectives.road"))
    S = spectrum_objectives(frf, f, road.psd(f, s.speed), speed=s.speed, **kw)
    return np.concatenate([np.atleast_2d(J), np.atleast_2d(S)], axis=-1)


# -- the runner's task ------------------------------------------------------------------
_CAR_CACHE: dict[str, object] = {}


def make_payload(car_tree: dict, car_key: str, settings, variables, X) -> dict:
    """Plain-data payload of one task: design points X (k, d) (shipped to workers)."""
    X = np.atleast_2d(np.asarray(X, float))
    return {
        "car": car_tree,
        "car_key": car_key,
        "settings": dataclasses.asdict(settings),
        "variables": [list(v) for v in variables],
        "x": X.tolist(),
    }


def evaluate_payload(payload: dict) -> np.ndarray:
    """Module-level task for the evaluation runner: k designs -> (k, 6) values.

    The chunk is evaluated as one batch; if that raises, point by point, with NaN rows for
    the points that fail (the pipeline records them as failed).  All failing re-raises.
    """
    from inerter.objectives.study import ObjectiveSettings
    from inerter.parameters.car import CarParameters

    key = payload["car_key"]
    car = _CAR_CACHE.get(key)
    if car is None:
        car = CarParameters.from_tree(payload["car"])
        _CAR_CACHE.clear()
        _CAR_CACHE[key] = car
    settings = ObjectiveSettings(**payload["settings"])
    variables = [tuple(v) for v in payload["variables"]]
    X = np.atleast_2d(np.asarray(payload["x"], float))
    try:
        return objective_values(car, settings, variables, X)
    except Exception:  # noqa: BLE001 - isolate the bad point(s)
        if len(X) == 1:
            raise
    rows, last = [], None
    for x in X:
        try:
            rows.append(objective_values(car, settings, variables, x[None, :])[0])
        except Exception as exc:  # noqa: BLE001
            rows.append(np.full(len(VALUE_NAMES), np.nan))
            last = exc
    if all(np.isnan(r).all() for r in rows):
        raise last
    return np.array(rows)
