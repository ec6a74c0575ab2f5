"""The lateral limit while braking (``compute_ggv(trail_braking=True)``) against a closed form."""

import math

import numpy as np
import pytest
from lap_cars import simple_car
from scipy.optimize import brentq, minimize_scalar

from inerter.model.vehicle.envelope import compute_ggv
from inerter.model.vehicle.envelope_braking import N_BAND

G = 9.81


def _closed_form(car, v, front_share, mu=1.5):
    """``ay_lat(b)`` and the straight-line deceleration limit of a car with constant-mu ellipse
    tyres (exponent 2), no drag, an ideal brake split and a downforce of ClA 4 m^2 (rho 1.2)
    split ``front_share`` : 1 - ``front_share``, written out independently: axle loads from the
    force and pitch balances, F_zf = (m g l_r + m b h) / l + D_f and F_zr = m g + D - F_zf; the
    axles need m a_y l_r / l and m a_y l_f / l laterally and together m b longitudinally, within
    mu F_z on each (circle)."""
    m, l, lf, lr, h = car.mass, car.wheelbase, car.lf, car.lr, car.h_cog
    D = 0.5 * 1.2 * v**2 * 4.0

    def ay_lat(b):
        fzf = (m * G * lr + m * b * h) / l + front_share * D
        fzr = m * G + D - fzf
        a_lat = min(mu * fzf * l / (m * lr), mu * fzr * l / (m * lf))
        if a_lat <= 0:
            return 0.0

        def brake_left(ay):
            return (math.sqrt(max((mu * fzf) ** 2 - (m * ay * lr / l) ** 2, 0.0))
                    + math.sqrt(max((mu * fzr) ** 2 - (m * ay * lf / l) ** 2, 0.0)) - m * b)

        return a_lat if brake_left(a_lat) >= 0 else brentq(brake_left, 0.0, a_lat, xtol=1e-12)

    return ay_lat, mu * (G + D / m)


@pytest.fixture(scope="module")
def rear_downforce():
    # all the downforce on the rear axle: at a_x = 0 the front limits, braking lifts it
    car = simple_car(cl_a=4.0, balance=0.0)
    assert car.tyre_front.ellipse_exponent == 2 and car.aero.forces(1.0)[0] == 0.0
    return car, compute_ggv(car, v_max=70.0, trail_braking=True)


def test_the_band_matches_the_closed_form(rear_downforce):
    car, ggv = rear_downforce
    for v in (15.0, 30.0, 50.0, 65.0):
        ay_lat, b_top = _closed_form(car, v, 0.0)
        i = int(np.argmin(np.abs(ggv.v - v)))
        assert ggv.v[i] == pytest.approx(v)
        peak = minimize_scalar(lambda b, f=ay_lat: -f(b), bounds=(0.0, b_top), method="bounded",
                               options={"xatol": 1e-10})
        ay_brk = -peak.fun
        assert ay_lat(0.0) == pytest.approx(ggv.ay_max[i], rel=1e-7)    # the a_x = 0 limit
        # the envelope finds the peak (a kink where the front's and the rear's limits cross) on
        # 25 samples refined three times by 8: ~1e-3 of a 0.6 m/s^2 step in b, times the slope
        assert ggv.ay_brk[i] == pytest.approx(ay_brk, rel=1e-4)
        assert ggv.ay_brk[i] > 1.02 * ggv.ay_max[i]                      # the band exists
        # the middle of the band: the decelerations where ay_lat crosses it, each side of the peak
        j = N_BAND // 2
        ay = ggv.ay_max[i] + 0.5 * (ggv.ay_brk[i] - ggv.ay_max[i])
        b_lo = brentq(lambda b, f=ay_lat, a=ay: f(b) - a, 0.0, peak.x, xtol=1e-12)
        b_hi = brentq(lambda b, f=ay_lat, a=ay: f(b) - a, peak.x, b_top, xtol=1e-12)
        # bisection to ~1e-11 of the bracket; the tolerance is the band's own ay_brk error
        assert ggv.brk_min[i, j] == pytest.approx(b_lo, rel=2e-3, abs=2e-3)
        assert ggv.brk_max[i, j] == pytest.approx(b_hi, rel=2e-3, abs=2e-3)
        # the braking table: the largest deceleration that still holds a_y = frac ay_max
        for f in (0.5, 0.9, 1.0):
            jf = int(np.argmin(np.abs(ggv.frac - f)))
            a = ggv.frac[jf] * ggv.ay_max[i]
            exact = brentq(lambda b, f=ay_lat, a=a: f(b) - a, peak.x, b_top, xtol=1e-12)
            assert ggv.ax_brk[i, jf] == pytest.approx(exact, rel=1e-6)


def test_the_accessors_read_the_band(rear_downforce):
    _, ggv = rear_downforce
    i = int(np.argmin(np.abs(ggv.v - 30.0)))
    v, a0, a1 = ggv.v[i], ggv.ay_max[i], ggv.ay_brk[i]
    mid = a0 + 0.5 * (a1 - a0)
    assert ggv.accel(v, mid) == pytest.approx(-ggv.brk_min[i, N_BAND // 2], rel=1e-9)
    assert ggv.decel(v, mid) == pytest.approx(ggv.brk_max[i, N_BAND // 2], rel=1e-9)
    assert ggv.accel(v, -mid) == ggv.accel(v, mid)                 # either way round
    assert ggv.accel(v, 0.99 * a0) >= 0.0 > ggv.accel(v, 1.01 * a0 + 0.01 * a1)
    kappa = np.array([0.02])
    assert ggv.corner_speed(kappa, braking=True)[0] > ggv.corner_speed(kappa)[0]


def test_no_band_without_load_transfer():
    # weight and downforce split alike and no CoG height: braking moves no load, so the limit
    # while braking is the a_x = 0 one and the braking table is the plain (exact) ellipse
    car = simple_car(cl_a=4.0).replace(h_cog=0.0)
    plain = compute_ggv(car, v_max=60.0)
    tb = compute_ggv(car, v_max=60.0, trail_braking=True)
    np.testing.assert_allclose(tb.ay_brk, tb.ay_max, rtol=1e-8)
    np.testing.assert_allclose(tb.ax_brk, plain.ax_brk, rtol=1e-8, atol=1e-8)
    np.testing.assert_array_equal(tb.ay_max, plain.ay_max)
    np.testing.assert_array_equal(tb.ax_acc, plain.ax_acc)


def test_braking_keeps_the_rear_cornering():
    # weight and downforce split alike: at ay_max both axles saturate, so any braking unloads the
    # rear below its lateral need; the plain table ignores that (it only shares what is left)
    car = simple_car(cl_a=4.0)
    plain = compute_ggv(car, v_max=60.0)
    tb = compute_ggv(car, v_max=60.0, trail_braking=True)
    share = car.lr / car.wheelbase
    for v in (20.0, 40.0):
        ay_lat, b_top = _closed_form(car, v, share)
        i = int(np.argmin(np.abs(tb.v - v)))
        assert plain.ax_brk[i, -1] > 1.0 and tb.ax_brk[i, -1] == pytest.approx(0.0, abs=1e-6)
        for f, binds in ((0.5, False), (0.9, False), (0.99, True)):  # near ay_max the rear limits
            jf = int(np.argmin(np.abs(tb.frac - f)))
            a = tb.frac[jf] * tb.ay_max[i]
            exact = brentq(lambda b, f=ay_lat, a=a: f(b) - a, 0.0, b_top, xtol=1e-12)
            assert tb.ax_brk[i, jf] == pytest.approx(exact, rel=1e-6)
            assert (exact < 0.99 * plain.ax_brk[i, jf]) == binds


def test_front_downforce_leaves_no_band():
    # all the downforce on the front: the rear limits at a_x = 0, and braking unloads it
    car = simple_car(cl_a=4.0, balance=1.0)
    ggv = compute_ggv(car, v_max=60.0, trail_braking=True)
    fast = ggv.v > 10.0
    np.testing.assert_allclose(ggv.ay_brk[fast], ggv.ay_max[fast], rtol=1e-8)
    a = ggv.ay_limit(30.0)                            # above ay_max: the plain table's edge
    assert ggv.decel(30.0, 1.05 * a) == ggv.decel(30.0, a) and ggv.accel(30.0, 1.05 * a) == ggv.accel(30.0, a)
