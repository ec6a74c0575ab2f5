"""Wheel loads when a wheel lifts, the rollover limit, and a higher CoG never being faster."""

from pathlib import Path

import casadi as ca
import numpy as np
import pytest
from lap_cars import simple_car

from inerter.model.vehicle.car import load_car
from inerter.model.vehicle.envelope import compute_ggv
from inerter.model.vehicle.loads import rollover_lateral, wheel_loads
from inerter.solver.ocp.qss import solve_qss
from inerter.track.io import load_track

ROOT = Path(__file__).resolve().parents[4]
CARS = ROOT / "configs" / "cars"
M, G, LF, LR, TF, TR = 700.0, 9.81, 1.9, 1.7, 1.6, 1.5


def _unlimited(h, lltd, df, dr, ax, ay):
    """The transfer without limits (the formula before wheels could lift)."""
    l = LF + LR
    af = M * G * LR / l + df - M * ax * h / l
    ar = M * G * LF / l + dr + M * ax * h / l
    dlf, dlr = lltd * M * ay * h / TF, (1 - lltd) * M * ay * h / TR
    return 0.5 * af - dlf, 0.5 * af + dlf, 0.5 * ar - dlr, 0.5 * ar + dlr


@pytest.mark.parametrize("h,ax,ay", [(0.3, 5.0, 12.0), (0.3, -30.0, 0.0), (0.9, 0.0, 15.0),
                                     (0.9, 0.0, -15.0), (0.6, -12.0, 20.0), (2.0, 20.0, -40.0)])
def test_the_loads_always_carry_the_weight_and_downforce(h, ax, ay):
    df, dr, lltd = 3000.0, 4000.0, 0.55
    loads = np.array(wheel_loads(M, G, LF, LR, h, TF, TR, lltd, df, dr, ax, ay))
    # each wheel at least the floor of 30 N; the sum the weight plus downforce up to the floors
    # added to wheels in the air (at most 4 x 30 N)
    assert np.all(loads >= 30.0)
    assert 0.0 <= loads.sum() - (M * G + df + dr) <= 4 * 30.0 + 1e-9
    fl, fr, rl, rr = loads
    roll = (fr - fl) * TF / 2 + (rr - rl) * TR / 2
    if np.all(np.array(_unlimited(h, lltd, df, dr, ax, ay)) >= 30.0):
        # no wheel lifts: the unlimited transfer's loads to the last bit
        assert tuple(loads) == tuple(_unlimited(h, lltd, df, dr, ax, ay))
    elif abs(ay) < rollover_lateral(M, G, LF, LR, h, TF, TR, df, dr, ax):
        # a wheel lifts but the car does not roll over: the whole moment m a_y h is reacted
        # (up to the floors' 30 N x track)
        assert roll == pytest.approx(M * ay * h, abs=30.0 * max(TF, TR))


def test_an_inner_wheel_in_the_air_moves_the_rest_of_the_moment_to_the_other_axle():
    h, lltd, ay = 0.6, 0.9, 9.0            # the front takes 90 %: its inner wheel lifts first
    fl, fr, rl, rr = wheel_loads(M, G, LF, LR, h, TF, TR, lltd, 0.0, 0.0, 0.0, ay)
    axle_f = M * G * LR / (LF + LR)
    assert fl == 30.0 and fr == pytest.approx(axle_f)              # all the front on the outer wheel
    assert (rr - rl) * TR / 2 == pytest.approx(M * ay * h - axle_f * TF / 2)   # the rest at the rear
    assert fl + fr < fl + fr + (lltd * M * ay * h / TF - 0.5 * axle_f)        # (no load from nowhere)


def test_wheel_loads_work_on_casadi_symbols():
    ay = ca.SX.sym("ay")
    f = ca.Function("f", [ay], [ca.vertcat(*wheel_loads(M, G, LF, LR, 0.6, TF, TR, 0.5, 0.0, 0.0, 0.0, ay))])
    for a in (0.0, 5.0, 12.0):
        np.testing.assert_allclose(np.array(f(a)).ravel(),
                                   wheel_loads(M, G, LF, LR, 0.6, TF, TR, 0.5, 0.0, 0.0, 0.0, a), rtol=1e-15)


def test_rollover_caps_the_lateral_limit_at_the_static_stability_factor():
    # no aero, mu 1.5: with h = 1.2 m and tracks ~1.5 m the car rolls over at ~0.6 g, long before
    # its tyres slide; the envelope's a_y limit is then the rollover limit g t_eff / (2 h)
    car = simple_car()
    high = car.replace(h_cog=1.2)
    ggv = compute_ggv(high, v_max=40.0)
    t_eff = (car.lr * car.track_front + car.lf * car.track_rear) / car.wheelbase
    ssf = 9.81 * t_eff / (2 * 1.2)
    assert ssf < 1.5 * 9.81
    np.testing.assert_allclose(ggv.ay_max, ssf, rtol=1e-6)     # bisection to ~1e-8 relative
    assert np.all(np.isfinite(ggv.ax_brk)) and np.all(np.isfinite(ggv.ax_acc))
    # the low car is not limited by it: mu g as before
    np.testing.assert_allclose(compute_ggv(car, v_max=40.0).ay_max, 1.5 * 9.81, rtol=1e-6)


def _generic_with_cog(h):
    car, _ = load_car(CARS / "generic_formula.yaml")
    return car.replace(h_cog=h)


def test_a_higher_cog_never_corners_or_brakes_harder():
    # the generic car (Pacejka tyres with load sensitivity, ride-height aero map): its lateral
    # and braking limits fall with the CoG height, past the heights where a wheel lifts (~0.4 m)
    # and where it would roll over; before the loads were limited, 0.6 m cornered harder than
    # 0.28 m and 1.0 m left NaN in the braking table
    tabs = [compute_ggv(_generic_with_cog(h), v_max=80.0) for h in (0.2, 0.28, 0.4, 0.6, 1.0)]
    for lo, hi in zip(tabs, tabs[1:], strict=False):
        assert np.all(hi.ay_max <= lo.ay_max * (1 + 1e-9))
        assert np.all(np.isfinite(hi.ax_brk))
        assert np.all(hi.ax_brk[:, 0] <= lo.ax_brk[:, 0] * (1 + 1e-9))


def test_a_higher_cog_gives_a_slower_qss_lap():
    # the physical sanity check of the QSS lap (the generic car on the Bahrain-like track's
    # centreline): before the loads were limited, 0.6 m was 3 s faster than 0.28 m there
    track = load_track(ROOT / "tracks" / "bahrain.yaml", ds=5.0)
    laps = [solve_qss(_generic_with_cog(h), track)["lap_time_s"] for h in (0.28, 0.45, 0.6, 1.0)]
    assert np.all(np.diff(laps) > 0.0), laps


def test_a_lifting_car_rises_no_higher_than_its_unloaded_axles():
    # the generic car's map with C_L -4 (lift): the heights rose without limit and the
    # polynomial map overflowed (warnings, a NaN-filled envelope); an axle's wheels carrying
    # nothing is as high as it goes
    from inerter.model.vehicle.aero import RideHeightMapAero, _Poly2
    from inerter.model.vehicle.loads import aero_state

    car = _generic_with_cog(0.28)
    cl = _Poly2([-4.0, -8.0, -13.0, -60.0, 0.0, -100.0], car.aero.cl.hf_ref, car.aero.cl.hr_ref)
    lift = car.replace(aero=RideHeightMapAero(car.aero.area, cl, car.aero.cd, car.aero.balance, car.aero.rho))
    st = aero_state(lift, np.array([10.0, 60.0, 120.0]))
    rh, l = lift.ride_height, lift.wheelbase
    top_f = rh.front + lift.mass * lift.gravity * lift.lr / l / rh.heave_rate_front
    assert np.all(st["h_front"] <= top_f + 1e-12) and np.all(np.isfinite(st["down_front"]))
    ggv = compute_ggv(lift, v_max=100.0)
    assert all(np.all(np.isfinite(a)) for a in ggv.tables().values())
    assert ggv.ay_max[-1] < ggv.ay_max[0]          # the lift takes grip away with speed
