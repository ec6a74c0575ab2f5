"""The tyre bank: fused, stacked and link-by-link evaluation agree; lift-off clipping."""

import math
from pathlib import Path

import numpy as np
import pytest

from inerter.model.ride import half_car, quarter_car
from inerter.model.ride.model import RideModel, Station, TyreLink
from inerter.model.ride.tyrebank import TyreBank, auto_substeps
from inerter.model.tyres import VerticalTyre, make_vertical_tyre
from inerter.parameters import CarParameters

ROOT = Path(__file__).resolve().parents[4]
THESIS_CAR = ROOT / "configs" / "cars" / "thesis_test_car.yaml"


class ScalarTyre(VerticalTyre):
    """A cubic tyre written with scalar math only (does not broadcast over parameters)."""

    name = "scalar-cubic"
    PARAMETERS = {"k": "N/m", "k3": "N/m^3", "c": "N*s/m"}

    def stiffness(self, x):
        return np.vectorize(lambda xi: self.k + self.k3 * xi * xi)(x)

    def damping(self, v):
        return np.full(np.shape(v), self.c)

    def force(self, x, v):
        f = np.vectorize(lambda xi, vi: float(self.k * xi + self.k3 * xi**3 + self.c * vi))
        return f(np.asarray(x, float), np.asarray(v, float))

    def linearised(self, x=0.0, v=0.0):
        return self.k, self.c


def _model(tyres, static):
    n = len(tyres)
    M = np.eye(n)[None] * 15.0
    links = [TyreLink(f"t{i}", i, i, t, 1.0, np.array([static[i]])) for i, t in enumerate(tyres)]
    sts = [Station(f"t{i}", i, np.zeros((1, n)), [], [i], np.array([15.0]), i, "") for i in range(n)]
    return RideModel(
        "quarter", tuple(f"u{i}" for i in range(n)), M, [], links, sts, tuple(f"p{i}" for i in range(n)), None
    )


def test_fused_stacked_and_loop_agree():
    front = make_vertical_tyre("exponential", dict(a=171e3, b=1250, k_t0=195e3, d=3850, n=45, c_t0=200))
    rear = make_vertical_tyre("exponential", dict(a=178e3, b=1200, k_t0=185e3, d=4100, n=50, c_t0=350))
    bank = TyreBank(_model([front, rear, front], [700.0, 750.0, 700.0]))
    assert bank._fused is not None
    rng = np.random.default_rng(3)
    x, v = rng.normal(scale=3e-3, size=(5, 3)), rng.normal(scale=0.1, size=(5, 3))
    want = np.stack([t.force(x[:, i], v[:, i]) for i, t in enumerate([front, rear, front])], axis=1)
    np.testing.assert_allclose(bank.force(x, v), want, rtol=1e-13)
    np.testing.assert_allclose(bank._fused(np.concatenate([x, v], axis=1)), want, rtol=1e-13)


def test_non_broadcasting_model_falls_back_to_links():
    t1, t2 = ScalarTyre(k=2e5, k3=1e9, c=300.0), ScalarTyre(k=2.5e5, k3=2e9, c=100.0)
    bank = TyreBank(_model([t1, t2], [700.0, 700.0]))
    assert bank._fused is None
    x, v = np.array([[1e-3, -2e-3]]), np.array([[0.1, 0.3]])
    want = np.array([[t1.force(1e-3, 0.1), t2.force(-2e-3, 0.3)]])
    np.testing.assert_allclose(bank.force(x, v), want, rtol=1e-13)


def test_correction_clips_at_lift_off():
    tyre = make_vertical_tyre("linear", {"k_t": 2e5, "c_t": 100.0})
    bank = TyreBank(_model([tyre], [500.0]))
    y = np.array([[-1e-3, 0.0], [-5e-3, 0.2]])  # [x, v]: 200 N unload (contact), 1020 N (lift-off)
    f = bank.correction_y(y, np.array([[500.0]]))
    lin = 2e5 * y[:, 0] + 100.0 * y[:, 1]
    np.testing.assert_allclose(f[:, 0], [0.0, -500.0 - lin[1]])  # total contact load 0, not negative
    assert math.isclose(lin[1] + f[1, 0], -500.0)


@pytest.mark.parametrize("build", [half_car, lambda c: quarter_car(c, "RL")])
def test_thesis_car_needs_no_substeps_at_1khz(build):
    car = CarParameters.load(THESIS_CAR)
    assert auto_substeps(build(car), 1e-3) == 1
    assert auto_substeps(build(car), 4e-3) > 1  # 250 Hz: the explicit correction needs help
