"""Driver models: preview geometry on a circle (closed form), preview errors, pure-pursuit
steering on a circle, pedal with yaw feedback, PID, eq. (6.39), registries."""

from __future__ import annotations

import numpy as np
import pytest

from inerter.errors import InputError
from inerter.model.vehicle.driver import (
    PEDAL_DRIVERS,
    STEERING_DRIVERS,
    PidSpeed,
    PreviewSteering,
    YawFeedbackPedal,
    curvature_speed,
    make_driver,
    preview_errors,
    preview_geometry,
)

R = 100.0


@pytest.fixture(scope="module")
def circle():
    from inerter.track.track import from_centreline
    th = np.linspace(0.0, 2 * np.pi, 720, endpoint=False)
    w = np.full(th.shape, 5.0)
    return from_centreline(R * np.sin(th), R * (1 - np.cos(th)), w, w, closed=True, smoothing_length=0.0)


def test_preview_geometry_on_a_circle_matches_the_closed_form(circle):
    s = np.array([0.0, 100.0, circle.length - 5.0])        # the last one wraps past the start
    lever = np.array([[5.0, 20.0, 40.0]] * 3)
    geo = preview_geometry(circle, s, lever)
    ang = lever / R
    # chord of a left-hand circle in the tangent frame: A = R sin(L/R), D = R (1 - cos(L/R))
    # (spline of 720 points: positions to ~1e-6 R)
    np.testing.assert_allclose(geo[..., 0], R * np.sin(ang), atol=1e-3)
    np.testing.assert_allclose(geo[..., 1], R * (1 - np.cos(ang)), atol=1e-3)
    np.testing.assert_allclose(geo[..., 2], np.sin(ang), atol=1e-5)
    np.testing.assert_allclose(geo[..., 3], np.cos(ang), atol=1e-5)


def test_preview_errors_on_a_straight():
    geo = [(L, 0.0, 0.0, 1.0) for L in (5.0, 10.0)]
    # on the line, along it: zero error; 1 m left of a line at 0.5 m: +0.5 at every point
    assert np.allclose(preview_errors(0.0, 0.0, [5.0, 10.0], geo, [0.0, 0.0]), 0.0)
    assert np.allclose(preview_errors(1.0, 0.0, [5.0, 10.0], geo, [0.5, 0.5]), 0.5)
    # heading 0.1 rad to the left: the points drift left by L sin(0.1)
    e = np.asarray(preview_errors(0.0, 0.1, [5.0, 10.0], geo, [0.0, 0.0]), float)
    np.testing.assert_allclose(e, [5 * np.sin(0.1), 10 * np.sin(0.1)], rtol=1e-12)


def test_pure_pursuit_steers_the_kinematic_angle_on_a_circle(circle):
    drv = PreviewSteering(term_limit=1.0, delta_max=1.0)
    wheelbase = 3.0
    lev = drv.levers(np.array([30.0]))
    geo = preview_geometry(circle, np.array([50.0]), lev)[0]
    errs = preview_errors(0.0, 0.0, lev[0], [tuple(g) for g in geo], [0.0] * len(lev[0]))
    delta = float(drv.steer(0.0, 0.0, errs, drv.gains(lev, wheelbase)[0]))
    # a car on a left-hand circle needs delta = l / R (small angles); pure pursuit gives
    # 2 l sin(L/2R)^2 ... / L^2 -> l/R (1 - (L/R)^2/12): 1 % at L = 30 m, R = 100 m; tanh adds < 1e-4
    assert delta == pytest.approx(wheelbase / R, rel=0.02)


def test_steering_saturates():
    drv = PreviewSteering(term_limit=0.1, delta_max=0.3)
    d = float(drv.steer(0.0, 0.0, [-100.0, -100.0, -100.0], [1.0, 1.0, 1.0]))
    # each term saturates at 0.1 rad, their sum 0.3 passes the total saturation 0.3 tanh(0.3/0.3)
    assert d == pytest.approx(0.3 * np.tanh(1.0), rel=1e-9)
    assert float(drv.steer(0.0, 0.0, [-1e3] * 10, [1.0] * 10)) < 0.3


def test_yaw_feedback_eases_the_pedal_and_never_flips_it():
    ped = YawFeedbackPedal(k_r=0.2, smoothing=1e-3)
    assert float(ped.pedal(0.8, 0.0)) == pytest.approx(0.8, abs=1e-3)
    assert float(ped.pedal(0.8, 1.0)) == pytest.approx(0.6, abs=2e-3)       # eq. (6.14): 0.8 - 0.2 |r|
    assert float(ped.pedal(-0.8, -1.0)) == pytest.approx(-0.6, abs=2e-3)    # brake eased the same way
    assert float(ped.pedal(0.1, 5.0)) == pytest.approx(0.0, abs=2e-3)       # eased to zero, not to brake
    assert float(ped.pedal(-0.1, 5.0)) == pytest.approx(0.0, abs=2e-3)


def test_pid_and_curvature_speed():
    pid = PidSpeed(kp=0.5, ki=0.0, saturation="tanh")
    assert float(pid.pedal(0.2, 0.0, 0.0)) == pytest.approx(np.tanh(0.1), rel=1e-12)
    assert float(pid.pedal(-100.0, 0.0, 0.0)) == pytest.approx(-1.0, abs=1e-9)
    v = curvature_speed(np.array([0.0, 0.01, -0.02]), 20.0, 80.0)
    np.testing.assert_allclose(v, [80.0, np.sqrt(2000.0), np.sqrt(1000.0)])   # eq. (6.39)


def test_pid_reference_moves_with_the_pedal_offset():
    assert PidSpeed(offset_speed=0.0).reference(20.0, 0.5) == 20.0      # eq. 6.39: V_ref alone
    assert PidSpeed(offset_speed=3.0).reference(20.0, 0.5) == pytest.approx(21.5, rel=1e-12)


def test_registries_name_the_valid_drivers():
    assert isinstance(make_driver(STEERING_DRIVERS, "preview"), PreviewSteering)
    assert isinstance(make_driver(PEDAL_DRIVERS, "yaw-feedback", k_r=0.05), YawFeedbackPedal)
    with pytest.raises(InputError, match="preview"):
        make_driver(STEERING_DRIVERS, "telepathic")


def test_pid_saturates_by_a_clip_and_stops_integrating_when_saturated():
    pid = PidSpeed(kp=0.6, ki=0.05, saturation="clip", anti_windup=True)
    # clip: identity inside [-1, 1], full pedal at a command of ~1 (tanh would give 0.76)
    assert float(pid.pedal(0.5, 0.0, 0.0)) == pytest.approx(0.3, abs=1e-3)
    assert float(pid.pedal(2.0, 0.0, 0.0)) == pytest.approx(1.0, abs=5e-3)
    assert float(pid.pedal(-10.0, 0.0, 0.0)) == pytest.approx(-1.0, abs=1e-3)
    assert float(PidSpeed(saturation="tanh").pedal(1.0 / 0.6, 0.0, 0.0)) == pytest.approx(np.tanh(1.0))
    # unsaturated: the integral integrates the error
    assert float(pid.integral_rate(0.5, 0.0, 0.0)) == pytest.approx(0.5, rel=1e-3)
    # full throttle (the car cannot reach the reference): the integral does not wind up ...
    assert abs(float(pid.integral_rate(1.0, 40.0, 0.0))) < 1e-3
    # ... but an error that pulls the pedal back unwinds it at the full rate
    assert float(pid.integral_rate(-1.0, 40.0, 0.0)) == pytest.approx(-1.0, rel=1e-3)
    assert abs(float(pid.integral_rate(-1.0, -40.0, 0.0))) < 1e-3
    # without anti-windup the integral integrates the error whatever the pedal (the pre-session-4 default)
    assert float(PidSpeed(anti_windup=False).integral_rate(1.0, 40.0, 0.0)) == 1.0
    assert PidSpeed().anti_windup and PidSpeed().saturation == "clip"


def test_line_holding_integral_adds_one_saturated_term():
    plain = PreviewSteering(term_limit=0.1)
    held = PreviewSteering(k_integral=0.02, term_limit=0.1, integral_limit=0.05)
    assert plain.n_states == 0 and held.n_states == 1
    errs, gains = [0.5, 0.5, 0.5], [0.01, 0.01, 0.01]
    base = float(held.steer(0.0, 0.0, errs, gains))
    assert float(plain.steer(0.0, 0.0, errs, gains)) == base
    # z = 1 m s left of the line: 0.02 rad more towards the right, through the total's tanh
    d = float(held.steer(0.0, 0.0, errs, gains, integral=1.0))
    total = 3 * 0.1 * np.tanh(0.005 / 0.1) + 0.05 * np.tanh(0.02 / 0.05)
    assert d == pytest.approx(-held.delta_max * np.tanh(total / held.delta_max), rel=1e-12)
    assert d < base
    # its own term saturates at integral_limit
    big = float(held.steer(0.0, 0.0, errs, gains, integral=1e6))
    total = 3 * 0.1 * np.tanh(0.005 / 0.1) + 0.05
    assert big == pytest.approx(-held.delta_max * np.tanh(total / held.delta_max), rel=1e-9)
    # without k_integral the state is ignored (no such state in the closed loop)
    assert float(plain.steer(0.0, 0.0, errs, gains, integral=5.0)) == base
