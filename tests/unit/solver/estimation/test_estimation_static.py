"""Static rig measurements (eq. 4.1-4.7) against fig. 4-25 and closed forms."""

import numpy as np
import pytest

from inerter.solver.estimation.static import (
    installation_ratio_from_test,
    regression_slope,
    sprung_summary,
    unsprung_mass_from_test,
    weight_summary,
)


def test_weight_summary_reproduces_fig_4_25_car_plus_ballast():
    # fig. 4-25 "Car + Ballast": 123, 121, 176, 200 kg -> 620 kg, 39.35 % front, 52.10 % cross,
    # 48.23 % left (printed to 2 decimals, so 0.01 % tolerance)
    s = weight_summary(np.array([123.0, 121.0, 176.0, 200.0]), wheelbase=1.565)
    assert s["total_mass"] == pytest.approx(620.0)
    assert s["long_wdist"] == pytest.approx(39.35, abs=0.01)
    assert s["diag_wdist"] == pytest.approx(52.10, abs=0.01)
    assert s["lat_wdist"] == pytest.approx(48.23, abs=0.01)
    # moment balance: front load share = b / wb (eq. 4.5 prints the product as b; see static.py)
    assert s["b"] == pytest.approx(0.39355 * 1.565, rel=1e-3)
    assert s["a"] + s["b"] == pytest.approx(1.565)  # eq. (4.6)


def test_sprung_summary_removes_unsprung_weight():
    s = sprung_summary(np.array([80.0, 80.0, 70.0, 70.0]), np.array([14.0, 14.0, 15.0, 15.0]), 1.5)
    assert s["sprung_mass"] == pytest.approx(300 - 58)
    assert s["b_sprung"] == pytest.approx(1.5 * 132 / 242)  # front share 132/242 of the sprung mass


def test_regressions_recover_slopes_with_honest_errors():
    rng = np.random.default_rng(3)
    a = np.sin(np.linspace(0, 40, 2000)) * 20.0
    force = 14.2 * a + 137.0 + rng.normal(0, 3.0, a.size)
    m, se = unsprung_mass_from_test(force, a)  # eq. (4.7)
    assert abs(m - 14.2) < 4 * se and se < 0.05
    x = np.linspace(-0.02, 0.02, 500)
    ir, se = installation_ratio_from_test(1.52 * x, x + rng.normal(0, 1e-5, x.size))
    assert ir == pytest.approx(1.52, rel=2e-3)
    m, se, r2 = regression_slope(np.ones(5), np.arange(5.0))
    assert not np.isfinite(m)
