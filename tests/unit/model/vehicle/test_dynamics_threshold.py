"""The driver at the threshold: brake and drive torques capped by what the tyres can take
(``CarParts.torque_caps``), so full pedal neither locks nor reverses a wheel, nor spins the rear."""

from __future__ import annotations

from pathlib import Path

import casadi as ca
import numpy as np
import pytest

from inerter.model.vehicle.car import load_car
from inerter.model.vehicle.dynamics import IDX, static_state
from inerter.solver.ocp.mloa_vehicle import model_from_car

ROOT = Path(__file__).resolve().parents[4]
CAR = ROOT / "configs" / "cars" / "generic_formula.yaml"
RIDE = ROOT / "configs" / "cars" / "thesis_test_car.yaml"


def _run(threshold, pedal: float, v0: float, seconds: float = 1.5, dt: float = 2e-3,
         keep_bias: bool = False, torques: list | None = None) -> np.ndarray:
    """Straight-line run at constant pedal (time-domain RK4 with a small step): state history
    (``torques``: appends the brake torques (front, rear) at every step)."""
    car = load_car(CAR)[0]
    model = model_from_car(car, RIDE, threshold=threshold, keep_bias=keep_bias)
    x = ca.SX.sym("x", model.n_states)
    xdot, o = model.time_derivative(x, 0.0, pedal, ca.DM.zeros(5))
    f = ca.Function("f", [x], [xdot])
    g = ca.Function("g", [x], [o["t_bf"], o["t_br"]])
    xs = static_state(model, v0)
    out = [xs]
    for _ in range(int(seconds / dt)):
        k1 = np.asarray(f(xs)).ravel()
        k2 = np.asarray(f(xs + 0.5 * dt * k1)).ravel()
        k3 = np.asarray(f(xs + 0.5 * dt * k2)).ravel()
        k4 = np.asarray(f(xs + dt * k3)).ravel()
        xs = xs + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        out.append(xs)
        if torques is not None:
            torques.append([float(v) for v in g(xs)])
        if xs[IDX["u"]] < 8.0:
            break
    return np.array(out)


def test_full_brake_at_the_threshold_keeps_the_wheels_rolling():
    X = _run(0.95, -1.0, 30.0)
    kf, kr = X[:, IDX["kappa_f"]], X[:, IDX["kappa_r"]]
    # the caps sit at 95 % of the tyres' peak force: the slip settles on the stable side of the
    # peak (the generic tyre peaks near 8-10 % slip), never near lock (-1) or beyond
    assert kf.min() > -0.2 and kr.min() > -0.2
    assert np.all(X[:, IDX["omega_f"]] > 0) and np.all(X[:, IDX["omega_r"]] > 0)
    # and it still brakes hard: mean deceleration over the first second above 1.2 g (slicks, mu 1.6)
    i1 = int(1.0 / 2e-3)
    assert (X[0, IDX["u"]] - X[i1, IDX["u"]]) / 1.0 > 1.2 * 9.81


def test_without_the_caps_full_brake_locks_the_wheels():
    # 2400 N m of brake torque on a 308 kg car: more than the tyres can hold at 30 m/s, so the
    # pedal of eq. (6.4) alone locks the wheels (the slip runs far past the peak)
    X = _run(None, -1.0, 30.0, seconds=0.5)
    assert min(X[:, IDX["kappa_f"]].min(), X[:, IDX["kappa_r"]].min()) < -0.5


@pytest.mark.parametrize("threshold", [0.95])
def test_full_throttle_at_the_threshold_does_not_spin_the_rear(threshold):
    X = _run(threshold, 1.0, 10.0, seconds=1.0)
    assert X[:, IDX["kappa_r"]].max() < 0.2
    assert X[-1, IDX["u"]] > 10.0 + 0.8 * 9.81 * 0.5   # it accelerates (> 0.8 g over the run)


def test_bias_keeping_threshold_brakes_in_the_bias_ratio_and_keeps_a_reserve():
    # brake_limit "bias": the pedal is eased until the first axle reaches its cap, so the front /
    # rear brake torques stay in the bias ratio (0.68 / 0.32 for this car) and brake less hard
    # than per-axle caps (which brake both axles at the threshold: ideal distribution)
    tq_bias, tq_axle = [], []
    Xb = _run(0.95, -1.0, 30.0, seconds=1.0, keep_bias=True, torques=tq_bias)
    Xa = _run(0.95, -1.0, 30.0, seconds=1.0, torques=tq_axle)
    tb = np.array(tq_bias)
    bias = load_car(CAR)[0].brakes.bias
    # (to 1 %: the per-axle caps still act after the pedal limit, smoothed over 20 N m on
    # torques of ~1-2 kN m; measured 0.3 %)
    np.testing.assert_allclose(tb[:, 0] / (tb[:, 0] + tb[:, 1]), bias, rtol=1e-2)
    ta = np.array(tq_axle)
    share_axle = ta[:, 0] / (ta[:, 0] + ta[:, 1])
    assert np.max(np.abs(share_axle - bias)) > 0.03, share_axle[[0, -1]]
    assert np.all(Xb[:, IDX["omega_f"]] > 0) and np.all(Xb[:, IDX["omega_r"]] > 0)
    i1 = len(Xb) - 1
    dv_bias = Xb[0, IDX["u"]] - Xb[i1, IDX["u"]]
    dv_axle = Xa[0, IDX["u"]] - Xa[i1, IDX["u"]]
    assert dv_bias < dv_axle                      # ideal braking is harder
    assert dv_bias > 0.8 * dv_axle and dv_bias / 1.0 > 1.0 * 9.81   # but not much (> 1 g)
