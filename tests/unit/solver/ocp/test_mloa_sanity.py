"""Physical sanity of the MLOA lap (issue #5): more downforce is faster, more mass is slower, a
rougher road costs time, each seen by the transient lap with its ride dynamics, not only by the QSS
(``test_qss.py``, ``test_generic_high_downforce.py``) or the expected-grip QSS (``test_qss_ride.py``).

The generic formula car with the thesis suspension on the 490 m oval (30 m corners at 23-34 m/s,
where its downforce works), a cheap solve (two sweeps of 15 iterations per window, no whole-lap
solve): each variant starts from the base lap's decision (decide's warm start) and is solved
with the same settings, and is compared with the base car solved the same way from its own lap
(``again``: two more sweeps from the base lap gain 89 ms by themselves), so the difference is the
car's or the road's, not the solver's budget.  Measured against ``again`` (session 22,
``docs/lts.md``): downforce +20 % -0.37 s, mass +10 % +0.31 s, an ISO 8608 class C road +0.30 s,
front and rear damping x 2 +0.18 s (x 0.5 -0.06 s; x 0.7-1.4 within +-10 ms) on a 16.00 s lap.
The thresholds are about half of those: far above the scatter between warm starts (+-10 ms
here), far below the effects.
"""

from __future__ import annotations

import copy

import numpy as np
import pytest
from lap_nlps import RIDE

from inerter.parameters.car import CarParameters
from inerter.solver.ocp.mloa import solve_mloa
from inerter.track.road import generate, iso8608

CHEAP = {"window_iter": 15, "max_sweeps": 2, "polish_iter": 0, "load_modes": False}


@pytest.fixture(scope="module")
def ride():
    return CarParameters.load(RIDE)


@pytest.fixture(scope="module")
def base(car, oval, ride):
    return solve_mloa(car, oval, dict(CHEAP), ride=ride, progress=False)


@pytest.fixture(scope="module")
def again(car, oval, ride, base):
    """The base car solved from its own lap with the variants' settings: their reference."""
    return _warm(car, oval, ride, base)


def _warm(car, oval, ride, base, road=None):
    lap = solve_mloa(car, oval, dict(CHEAP), ride=ride, road=road, progress=False, warm=base["warm"])
    assert np.isfinite(lap["lap_time_s"]) and lap["within_track"]
    return lap


def _more_downforce(car, factor):
    """``car`` with its C_L map times ``factor``, its C_D map as it was."""
    aero = copy.copy(car.aero)
    cl = car.aero.cl
    aero.cl = lambda hf, hr: factor * cl(hf, hr)
    return car.replace(aero=aero)


def test_the_base_lap_is_a_lap(base, again):
    # the oval's QSS on the same lines is 16.79 s; the band of test_mloa_windows.py
    assert 15.5 < base["lap_time_s"] < 17.0 and base["within_track"]
    assert again["lap_time_s"] <= base["lap_time_s"]     # its warm start is the base lap


def test_more_downforce_is_faster(car, oval, ride, base, again):
    lap = _warm(_more_downforce(car, 1.2), oval, ride, base)
    assert lap["lap_time_s"] < again["lap_time_s"] - 0.2         # measured -0.37 s
    # the car it drove had more downforce (lift_f, lift_r: the axles' downforce [N], positive down)
    def downforce(h):
        return np.mean(np.asarray(h["lift_f"]) + np.asarray(h["lift_r"]))
    assert downforce(lap["histories"]) > 1.1 * downforce(base["histories"])


def test_more_mass_is_slower(car, oval, ride, base, again):
    lap = _warm(car.replace(mass=1.1 * car.mass), oval, ride, base)
    assert lap["lap_time_s"] > again["lap_time_s"] + 0.15        # measured +0.31 s


def test_a_rougher_road_costs_time_and_works_the_tyres(car, oval, ride, base, again):
    g0, w, oref = iso8608("C")
    road = generate(oval.length, g0=g0, waviness=w, omega_ref=oref, seed=1)
    lap = _warm(car, oval, ride, base, road=road)
    assert lap["lap_time_s"] > again["lap_time_s"] + 0.15        # measured +0.30 s
    # the road reached the contact patches: the load fluctuates more about its mean
    for key in ("fz_f", "fz_r"):
        rough = np.std(np.diff(lap["histories"][key]))
        smooth = np.std(np.diff(base["histories"][key]))
        assert rough > 2.0 * smooth, key


def test_the_lap_sees_the_dampers(car, oval, ride, base, again):
    """The ride dynamics are in the lap: twice the front and rear damping (``c_s`` of the thesis
    network) costs time on this smooth oval (the tyre loads follow the pitch and heave transients
    more stiffly; measured +0.18 s), which the QSS of the same car cannot see."""
    front, rear = (float(ride.corners[k].network.values["c_s"]) for k in ("FL", "RL"))
    stiff = ride.with_network_values("front", c_s=2.0 * front).with_network_values("rear", c_s=2.0 * rear)
    lap = _warm(car, oval, stiff, base)
    assert lap["lap_time_s"] > again["lap_time_s"] + 0.08        # measured +0.18 s
