"""Physical sanity of the MLOA lap (issue #5): more downforce is faster, more mass is slower, a
rougher road costs time, each seen by the transient lap with its ride dynamics, not only by the QSS
(``test_qss.py``, ``test_generic_high_downforce.py``) or the expected-grip QSS (``test_qss_ride.py``).

The generic formula car with the thesis suspension on the 490 m oval (30 m corners at 23-34 m/s,
where its downforce works), a cheap solve (two sweeps of 15 iterations per window, no whole-lap
solve): each variant starts from the base lap's decision (decide's warm start) and is solved
with the same settings, and is compared with the base car solved the same way from its own lap
(``again``: two more sweeps from the base lap gain 89 ms by themselves), so the difference is the
car's or the road's, not the solver's budget.  Measured against ``again`` (sessions 22 and 25,
``docs/lts.md``): downforce +20 % -0.37 s, mass +10 % +0.31 s, an ISO 8608 class C road +0.29 s
on a 16.00 s lap.  The set-ups are compared on the class C road, each warm from the rough lap and
against the base car solved from it (``rough_again``): damping x 4 +1.13 s, inertance x 3
+0.065 s, both with the tyre loads scattering 1.4-1.5 times as much (damping x 0.5 / 2 / 3:
+0.009 / +0.059 / +0.154 s).  The thresholds are about half of those or less: above the scatter
between warm starts (+-10-20 ms here), below the effects.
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


@pytest.fixture(scope="module")
def road_c(oval):
    """An ISO 8608 class C road (seed 1) under the oval."""
    g0, w, oref = iso8608("C")
    return generate(oval.length, g0=g0, waviness=w, omega_ref=oref, seed=1)


@pytest.fixture(scope="module")
def rough(car, oval, ride, base, road_c):
    """The base car on the class C road, warm from the smooth base lap."""
    return _warm(car, oval, ride, base, road=road_c)


@pytest.fixture(scope="module")
def rough_again(car, oval, ride, rough, road_c):
    """The base car on the class C road solved from its own rough lap: the set-ups' reference."""
    return _warm(car, oval, ride, rough, road=road_c)


def _load_scatter(lap) -> np.ndarray:
    """The front and rear contact-patch loads' standard deviations over the lap [N]."""
    return np.array([np.std(lap["histories"][k]) for k in ("fz_f", "fz_r")])


def test_a_rougher_road_costs_time_and_works_the_tyres(base, again, rough):
    assert rough["lap_time_s"] > again["lap_time_s"] + 0.15       # measured +0.29 s
    # the road reached the contact patches: the load fluctuates more about its mean
    for key in ("fz_f", "fz_r"):
        assert np.std(np.diff(rough["histories"][key])) > 2.0 * np.std(np.diff(base["histories"][key])), key


def _scaled(ride, key: str, factor: float):
    f, r = (float(ride.corners[k].network.values[key]) for k in ("FL", "RL"))
    front = ride.with_network_values("front", **{key: factor * f})
    return front.with_network_values("rear", **{key: factor * r})


@pytest.mark.parametrize("key, factor, slower, scatter", [
    # measured (session 25): damping x 4 +1.13 s, loads' scatter x 1.51 / 1.45; inertance x 3
    # +0.065 s, x 1.38 / 1.50 (from a cold rough base: +0.46 s and +0.15 s, x 1.6 and x 1.4-1.5)
    ("c_s", 4.0, 0.2, 1.3),
    ("b_s", 3.0, 0.02, 1.2),
])
def test_the_lap_sees_the_dampers_and_the_inerter_on_a_rough_road(car, oval, ride, rough, rough_again, road_c,
                                                                   key, factor, slower, scatter):
    """The ride dynamics are in the lap: front and rear damping (``c_s`` of the thesis network)
    or inertance (``b_s``) well above the base stiffen the car's response to the class C road;
    the contact-patch loads scatter more and the lap is slower (the load-sensitive tyres lose
    grip), which the QSS of the same car cannot see.  On the smooth oval the dampers change the
    lap by no more than the +-20 ms between warm starts (damping x 0.5 / 2: +1 / -23 ms): until
    session 25 a warm start gave another set-up the base's network states in the wrong
    coordinates, and the jolt at the start made damping x 2 look 0.18 s slower there."""
    lap = _warm(car, oval, _scaled(ride, key, factor), rough, road=road_c)
    assert lap["lap_time_s"] > rough_again["lap_time_s"] + slower
    assert np.all(_load_scatter(lap) > scatter * _load_scatter(rough_again))
