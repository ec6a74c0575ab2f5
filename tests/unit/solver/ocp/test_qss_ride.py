"""qss-ride: QSS with the expected grip and aero of a car on a rough road (docs/lts.md)."""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np
import pytest

from inerter.model.vehicle.ride_link import with_ride
from inerter.solver.ocp import qss_ride as qr
from inerter.solver.ocp.lap import LapProblem, solve_lap
from inerter.solver.ocp.qss import QSSOptions, solve_qss
from inerter.track.road import RoadProfile, generate, iso8608

ROOT = Path(__file__).resolve().parents[4]
CAR = ROOT / "configs" / "cars" / "generic_formula.yaml"
RIDE = ROOT / "configs" / "cars" / "thesis_test_car.yaml"


@pytest.fixture(scope="module")
def setup():
    from inerter.model.vehicle.car import load_car
    from inerter.model.vehicle.ride_link import load_ride
    from inerter.track.track import from_centreline

    car, _ = load_car(CAR)
    ride = load_ride(RIDE)  # the thesis test car's suspension (tables 5-7..5-11)
    # an oval-ish closed line of ~2 km: two straights and two hairpins of 60 m radius
    th = np.linspace(0, 2 * np.pi, 400, endpoint=False)
    x = 600 * np.cos(th)
    y = 120 * np.sin(th)
    z = 0 * x
    line = from_centreline(x, y, z + 6, z + 6, closed=True, ds=5.0)
    return car, ride, line


def road(cls="B", length=2000.0, seed=3):
    g0, n, ref = iso8608(cls)
    return generate(length, g0=g0, waviness=n, seed=seed, omega_ref=ref, ds=0.1)


def test_zero_roughness_is_the_plain_qss(setup):
    car, ride, line = setup
    flat = RoadProfile(np.arange(20000) * 0.1, {"left": np.zeros(20000)}, 2000.0)
    grip = qr.ride_grip(ride, flat, 120.0)
    assert all(np.all(grip.sigma[k] == 0) for k in qr.SIGMA_KEYS)
    car_r, _ = with_ride(car, ride)
    plain = solve_qss(car_r, line, QSSOptions())
    rough0 = qr.solve_qss_ride(car_r, line, grip, QSSOptions())
    # same envelope up to the Gauss-Hermite weights' rounding (sum 1 - 1e-16)
    assert rough0["lap_time_s"] == pytest.approx(plain["lap_time_s"], rel=1e-9, abs=1e-9)
    np.testing.assert_allclose(rough0["v"], plain["v"], rtol=1e-9)
