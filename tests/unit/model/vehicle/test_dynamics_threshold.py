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


def _spin_up(band: float, tau: float, dt: float, v0: float = 12.0, seconds: float = 0.6):
    """Full throttle from ``v0`` in first gear without the torque caps, so the rear wheels spin
    up to the rev limit; RK4 at step ``dt``.  Returns (engine speed per step [rad/s], drive
    torque per step [N m], the limit [rad/s])."""
    car = load_car(CAR)[0]
    car.engine.limiter_band, car.engine.limiter_time = band, tau
    model = model_from_car(car, RIDE, threshold=None)
    x = ca.SX.sym("x", model.n_states)
    xdot, o = model.time_derivative(x, 0.0, 1.0, ca.DM.zeros(5))
    f = ca.Function("f", [x], [xdot, o["t_drive"]])
    xs, we, tq = static_state(model, v0), [], []
    for _ in range(int(seconds / dt)):
        k1 = np.asarray(f(xs)[0]).ravel()
        k2 = np.asarray(f(xs + 0.5 * dt * k1)[0]).ravel()
        k3 = np.asarray(f(xs + 0.5 * dt * k2)[0]).ravel()
        k4 = np.asarray(f(xs + dt * k3)[0]).ravel()
        xs = xs + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        g, _ = car.gearbox.ratio_at_speed(float(xs[IDX["u"]]), car.tyre_rear.radius)
        we.append(float(xs[IDX["omega_r"]]) * float(np.ravel(g)[0]))
        tq.append(float(f(xs)[1]))
    return np.array(we), np.array(tq), car.engine.omega_max


def _turns(x: np.ndarray) -> int:
    """How often the sequence turns (its step changes sign): chatter turns every step."""
    d = np.diff(x)
    return int(np.sum(np.sign(d[1:]) != np.sign(d[:-1])))


@pytest.mark.parametrize("dt", [2e-3, 1e-2])
def test_the_limiter_hold_keeps_a_spinning_engine_at_its_limit_without_chatter(dt):
    """The rev limiter as a governor (``engine.limiter_time``, powertrain.limiter_hold): the
    wheels spin up and the engine settles at its limit, from below, and stays there, at 2 ms
    and at the 10 ms a lap's RK4 step lasts at 23 m/s (0.23 m).  The drive torque is smooth
    (its step turns a few times at most while it settles), where the map's cut and the 145-rpm fade at
    10 ms chatter (session 27: the fade's slope, 1.5 T / band times the first gear's ratio squared
    over the wheels' inertia, ~1900 1/s, is ~19 per step, past RK4's 2.8)."""
    we, tq, lim = _spin_up(0.0, 0.03, dt)
    assert we.max() <= lim * (1 + 1e-4) and we[-1] >= lim * (1 - 1e-3)     # held at the limit
    # measured: the engine speed turns once (it settles), the torque over the second half 1 / 3
    # times in 150 / 30 steps; the cut turns 98 / 18 times, the fade at 10 ms 28 times in 30
    assert _turns(we) <= 2 and _turns(tq[len(tq) // 2:]) <= 4
    if dt == 1e-2:
        for band in (0.0, 145 * 2 * np.pi / 60):       # the cut and the fade: the torque chatters
            _, tq_other, _ = _spin_up(band, 0.0, dt)
            assert _turns(tq_other[len(tq_other) // 2:]) > 12


def test_limiter_hold_settles_at_the_rate_it_is_given():
    """While it holds, d omega / dt = (omega_lim - omega) / tau whatever the wheels' load."""
    from inerter.model.vehicle.powertrain import limiter_hold

    load, J, tau, w_lim = 850.0, 0.8, 0.03, 87.0
    for w in (80.0, 86.9, 90.0):
        t = limiter_hold(w, w_lim, load, J, tau)
        assert (t - load) / J == pytest.approx((w_lim - w) / tau, rel=1e-12)
