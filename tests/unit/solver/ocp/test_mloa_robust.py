"""The start-speed test of a window's solution and the step back from it (mloa_robust)."""
import numpy as np
import pytest

import inerter.solver.ocp.mloa_robust as R
from inerter.model.vehicle.dynamics import IDX, STATE_NAMES


def _state(u=10.0):
    x = np.zeros(len(STATE_NAMES))
    x[IDX["u"]], x[IDX["v"]], x[IDX["r"]] = u, 0.5, 0.2
    x[IDX["omega_f"]], x[IDX["omega_r"]] = u / 0.33, u / 0.33
    x[IDX["z_s"]] = -0.01
    return x


def test_speed_perturbed_scales_speed_slips_and_spins_together():
    x = _state(20.0)
    xp = R.speed_perturbed(x, 2.0)
    k = 22.0 / 20.0
    for name in ("u", "v", "r", "omega_f", "omega_r"):
        assert xp[IDX[name]] == pytest.approx(k * x[IDX[name]], rel=1e-12)
    others = [i for n, i in IDX.items() if n not in ("u", "v", "r", "omega_f", "omega_r")]
    assert np.array_equal(xp[others], x[others])
    assert np.array_equal(x, _state(20.0))         # (a copy)


@pytest.fixture
def cliff(monkeypatch):
    """A toy lap: the car spins when decision * start speed exceeds 10.5 (a cliff at the limit)."""
    def sim(nlp, y, x, a, e, p, n_dec):
        spun = y[0] * x[IDX["u"]] > 10.5
        return np.full((3, e - a), np.nan if spun else 1.0)
    monkeypatch.setattr(R, "simulate_stretch", sim)


def _robust(y_w, cost):
    def evaluate(v):
        return (0.0, 0.0, cost(float(v[0])), -1.0, -1.0)
    y, note, c = R.robust_solution(None, np.array([0.0, 7.0]), np.array([0]), np.array([0.0]),
                                   np.array([y_w]), _state(10.0), 0, 50, 1, 2, evaluate)
    assert (np.isnan(c) if note == "" else c == cost(float(y[0])))     # the kept point's cost
    return y, note


def test_a_solution_that_survives_the_margin_stays(cliff):
    # 1.03 * 10.1 = 10.40 < 10.5: survives +0.1 m/s and -0.1 m/s
    y, note = _robust(1.03, lambda v: -v)
    assert y[0] == 1.03 and note == ""


def test_a_solution_on_the_cliff_steps_back_to_the_first_point_that_survives(cliff):
    # 1.04 * 10.1 = 10.50 > 10.5 spins; half of it (0.52) does not and costs less than the start
    y, note = _robust(1.04, lambda v: -v)
    assert y[0] == pytest.approx(0.52) and "stepped back to 0.5" in note


def test_no_point_that_survives_and_costs_less_keeps_the_start_point(cliff):
    y, note = _robust(1.04, lambda v: v)       # every step back costs more than the start
    assert y[0] == 0.0 and "kept the start point" in note


def test_when_the_start_point_spins_too_the_solution_stays(monkeypatch):
    def sim(nlp, y, x, a, e, p, n_dec):
        return np.full((3, e - a), np.nan)
    monkeypatch.setattr(R, "simulate_stretch", sim)
    y, note = _robust(1.04, lambda v: -v)
    assert y[0] == 1.04 and note == ""


def test_no_margin_or_no_steps_pass_without_simulating(monkeypatch):
    def sim(*args):
        raise AssertionError("simulated")
    monkeypatch.setattr(R, "simulate_stretch", sim)
    assert R.survives(None, np.zeros(2), _state(), 0, 10, 1, 2, margin=0.0)
    assert R.survives(None, np.zeros(2), _state(), 10, 10, 1, 2)
