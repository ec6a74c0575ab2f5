"""Quasi-static heave rates from a ride parameter set (the car's ``ride:`` / ``--params``)."""

from pathlib import Path

import pytest

from inerter.model.vehicle.car import load_car
from inerter.model.vehicle.ride_link import heave_rates, load_ride, with_ride

ROOT = Path(__file__).resolve().parents[4]
RIDE = ROOT / "configs" / "cars" / "thesis_test_car.yaml"


def test_heave_rates_are_springs_in_series_with_tyres():
    ride = load_ride(RIDE)
    kf, kr = heave_rates(ride)
    for k, names in ((kf, ("FL", "FR")), (kr, ("RL", "RR"))):
        expect = 0.0
        for n in names:
            c = ride.corners[n]
            k_s = c.network.values["k_s"]  # wheel-frame spring (network_frame: wheel)
            if c.installation_stiffness is not None:
                k_s = 1 / (1 / k_s + 1 / c.installation_stiffness)
            k_t = ride.tyre(n).linearised()[0]
            expect += 1 / (1 / k_s + 1 / k_t)
        # the other branches (damper with top mount, inerter branch) carry no static load:
        # at 1e-9 rad/s their stiffness is ~1e-20 of the spring's
        assert k == pytest.approx(expect, rel=1e-12)


def test_with_ride_replaces_only_the_rates():
    car = load_car(ROOT / "configs" / "cars" / "generic_formula.yaml")[0]
    new, (kf, kr) = with_ride(car, RIDE)
    assert new.ride_height.heave_rate_front == kf and new.ride_height.heave_rate_rear == kr
    assert (new.ride_height.front, new.ride_height.rear) == (car.ride_height.front, car.ride_height.rear)
    f1 = load_car(ROOT / "configs" / "cars" / "f1_shanghai.yaml")[0]
    assert with_ride(f1, RIDE) == (f1, None)  # no ride heights: nothing to change
