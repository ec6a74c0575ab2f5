"""QSS lap time: closed forms on a circle, physical sanity, step-size convergence, boost budget."""

import math
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

from inerter.model.vehicle.aero import ConstantAero, RideHeightMapAero
from inerter.model.vehicle.car import load_car
from inerter.model.vehicle.envelope import compute_ggv
from inerter.model.vehicle.powertrain import Brakes, ConstantRolling, PowerCurveEngine
from inerter.model.vehicle.tyre import FrictionEllipseTyre
from inerter.solver.ocp.qss import QSSOptions, filter_curvature, qss_histories, solve_qss
from inerter.track.io import load_track

ROOT = Path(__file__).resolve().parents[4]
F1 = ROOT / "configs" / "cars" / "f1_shanghai.yaml"


def line_from_kappa(kappa, ds, closed=True):
    n = len(kappa)
    s = np.arange(n) * ds
    return SimpleNamespace(
        s=s, kappa=np.asarray(kappa, float), closed=closed, length=n * ds if closed else s[-1]
    )


def stadium(straight=800.0, radius=50.0, ds=5.0):
    """Two straights joined by two half circles, sampled every ~ds."""
    arc = math.pi * radius
    length = 2 * straight + 2 * arc
    n = int(round(length / ds))
    s = np.arange(n) * length / n
    u = np.mod(s, straight + arc)
    kappa = np.where(u < straight, 0.0, 1.0 / radius)
    return SimpleNamespace(s=s, kappa=kappa, closed=True, length=length)


def f1():
    return load_car(F1)[0]


def test_circle_beyond_top_speed_decays_to_a_periodic_lap():
    car = f1()
    R = 150.0  # cornering limit above what the power can sustain: the speed decays to steady state
    res = solve_qss(car, line_from_kappa(np.full(400, 1 / R), 2 * math.pi * R / 400))
    v_c = compute_ggv(car).corner_speed(np.array([1 / R]))[0]
    assert res["v"].max() < v_c
    assert res["v"][0] == pytest.approx(res["v"][-1], rel=1e-9)  # periodic


def test_circle_runs_at_the_envelope_cornering_speed():
    car = f1()
    R = 60.0  # slow enough for the engine to hold the cornering speed against drag
    ds = 2 * math.pi * R / 400
    res = solve_qss(car, line_from_kappa(np.full(400, 1 / R), ds))
    v_c = compute_ggv(car).corner_speed(np.array([1 / R]))[0]
    np.testing.assert_allclose(res["v"], v_c, rtol=1e-12)  # every sample at the limit
    assert res["lap_time_s"] == pytest.approx(2 * math.pi * R / v_c, rel=1e-12)


def test_circle_closed_form_with_downforce():
    # constant mu, downforce split like the weight, no drag: v^2/R = mu (g + rho v^2 ClA / (2 m))
    car = f1()
    tyre = FrictionEllipseTyre(fz0=3000.0, mu_x=1.6, mu_y=1.6)
    bal = car.lr / car.wheelbase
    car = car.replace(
        tyre_front=tyre,
        tyre_rear=tyre,
        aero=ConstantAero(0.0, 3 * bal, 3 * (1 - bal), 1.2),
        rolling=ConstantRolling(0.0),
    )
    R = 80.0
    v_exact = math.sqrt(1.6 * 9.81 * R / (1 - 1.6 * 1.2 * 3.0 * R / (2 * car.mass)))
    res = solve_qss(car, line_from_kappa(np.full(300, 1 / R), 2 * math.pi * R / 300))
    # linear interpolation of ay_max(v) - kappa v^2 on the 0.5 m/s grid: error ~ 1e-5 relative
    assert res["v"].mean() == pytest.approx(v_exact, rel=1e-4)


def test_physical_sanity_downforce_mass_power():
    line = stadium()
    car = f1()
    base = solve_qss(car, line)["lap_time_s"]
    a = car.aero
    more_df = car.replace(aero=ConstantAero(a.cd_a, 1.2 * a.cl_a_front, 1.2 * a.cl_a_rear, a.rho))
    assert solve_qss(more_df, line)["lap_time_s"] < base
    assert solve_qss(car.replace(mass=car.mass + 50.0), line)["lap_time_s"] > base
    e = car.engine
    more_p = car.replace(engine=PowerCurveEngine(1.1 * e.p_max, 1.1 * e.p_drop, e.n_begin, e.n_peak, e.n_end))
    assert solve_qss(more_p, line)["lap_time_s"] < base
    # braking: a rear-biased fixed distribution is slower than the ideal one
    assert solve_qss(car.replace(brakes=Brakes(bias=0.3)), line)["lap_time_s"] > base


def test_ride_height_map_downforce_is_faster_where_the_drag_it_brings_is_paid_back():
    # generic_formula.yaml's map: C_D rises as the car sinks (0.04 per 10 mm of both ends), and
    # C_L x 1.2 sinks it further.  On the Bahrain-like lap the grip wins (-1.2 s on the centreline);
    # on the hairpin circuit (a 19 m/s hairpin, the rest flat out at the 45 m/s top speed) the
    # drag does (+0.12 s; the MLOA bench sees the same sign).  With C_D held at its static value,
    # C_L x 1.2 is faster on both: the sign comes from the map's drag, not from the lap solver.
    # The margins (0.07-1.2 s) are far above the QSS's step noise (ms).
    car = load_car(ROOT / "configs" / "cars" / "generic_formula.yaml")[0]
    a = car.aero
    rh = car.ride_height

    def aero(factor, cd):
        return RideHeightMapAero(a.area, lambda hf, hr: factor * a.cl(hf, hr), cd, a.balance, rho=a.rho)

    def cd_static(hf, hr):
        return a.cd(rh.front, rh.rear) + 0.0 * hf

    tracks = {name: load_track(ROOT / "tracks" / name) for name in ("bahrain.yaml", "hairpin.yaml")}

    def lap(track, factor, cd):
        return solve_qss(car.replace(aero=aero(factor, cd)), tracks[track])["lap_time_s"]

    assert lap("bahrain.yaml", 1.2, a.cd) < lap("bahrain.yaml", 1.0, a.cd) - 0.5
    assert lap("hairpin.yaml", 1.2, a.cd) > lap("hairpin.yaml", 1.0, a.cd) + 0.05
    for track in ("bahrain.yaml", "hairpin.yaml"):
        assert lap(track, 1.2, cd_static) < lap(track, 1.0, cd_static) - 0.03


def test_step_size_convergence_is_first_order():
    car = f1()

    def smooth(ds, length=4000.0):  # smooth curvature: the grid error is the scheme's, not sampling
        n = int(round(length / ds))
        s = np.arange(n) * length / n
        return SimpleNamespace(
            s=s, kappa=0.02 * np.sin(3 * np.pi * s / length) ** 4, closed=True, length=length
        )

    t = [solve_qss(car, smooth(d))["lap_time_s"] for d in (4.0, 2.0, 1.0)]
    ratio = (t[0] - t[1]) / (t[1] - t[2])
    # explicit forward step: error ~ ds, so halving ds halves the change (ratio ~2)
    assert 1.5 < ratio < 2.6
    assert abs(t[0] - t[2]) / t[2] < 0.01


def test_open_line_starts_at_given_speed():
    car = f1()
    line = line_from_kappa(np.zeros(201), 5.0, closed=False)
    res = solve_qss(car, line, QSSOptions(v_start=20.0))
    assert res["v"][0] == pytest.approx(20.0)
    assert np.all(np.diff(res["v"]) > 0)  # full throttle on a straight
    assert res["t"][-1] == res["lap_time_s"]


def test_boost_respects_its_energy_budget_and_helps():
    car = f1()
    line = stadium()
    base = solve_qss(car, line)
    boosted = solve_qss(car, line, QSSOptions(boost=True))
    assert boosted["lap_time_s"] < base["lap_time_s"]
    assert 0 < boosted["boost_energy_J"] <= car.electric.energy


def test_histories_are_consistent():
    car = load_car(ROOT / "configs" / "cars" / "generic_formula.yaml")[0]
    res = solve_qss(car, stadium(straight=300.0, radius=30.0))
    h = qss_histories(car, res)
    n = len(res["s"])
    assert all(len(v) == n for v in h.values())
    total = h["fz_fl"] + h["fz_fr"] + h["fz_rl"] + h["fz_rr"]
    np.testing.assert_allclose(total, car.mass * 9.81 + h["down_front"] + h["down_rear"], rtol=1e-9)
    assert np.all((h["throttle"] >= 0) & (h["throttle"] <= 1) & (h["brake"] >= 0) & (h["brake"] <= 1))
    assert np.all(h["h_front"] < car.ride_height.front + 1e-12)  # downforce only compresses
    assert set(np.unique(h["gear"])) <= set(range(1, 7))


def test_curvature_filter_is_a_centred_moving_average():
    k = np.zeros(20)
    k[10] = 3.0
    f = filter_curvature(k, 5.0, 10.0, closed=True)  # window 3
    np.testing.assert_allclose(f[9:12], 1.0)
    assert f.sum() == pytest.approx(3.0)


def test_raw_xy_points_are_a_line():
    # a circle given as points: curvature from the spline, the same lap as the exact circle
    R, n = 60.0, 240
    t = np.linspace(0, 2 * math.pi, n, endpoint=False)
    car = f1()
    res = solve_qss(car, (R * np.cos(t), R * np.sin(t)))
    v_c = compute_ggv(car).corner_speed(np.array([1 / R]))[0]
    # spline curvature of 240 points on a circle: relative error ~1e-6; length 2 pi R to 1e-6
    assert res["lap_time_s"] == pytest.approx(2 * math.pi * R / v_c, rel=1e-4)


def test_trail_braking_keeps_a_circle_at_its_steady_speed():
    # on a circle the car never brakes, so the limit while braking (a band above ay_max for this
    # car) must not lift the lap: the forward pass starts at the band's top and brakes down to
    # the a_x = 0 limit within the first of its two laps
    car = f1()
    R = 60.0
    line = line_from_kappa(np.full(400, 1 / R), 2 * math.pi * R / 400)
    ggv = compute_ggv(car, trail_braking=True)
    k = np.array([1 / R])
    assert ggv.corner_speed(k, braking=True)[0] > 1.01 * ggv.corner_speed(k)[0]
    plain = solve_qss(car, line)
    tb = solve_qss(car, line, QSSOptions(trail_braking=True))
    # it settles where v^2 / R meets ay_max(v) interpolated linearly in v (the band's edge);
    # corner_speed interpolates ay_max(v) - v^2 / R instead: 1.1e-5 apart on the 0.5 m/s grid
    np.testing.assert_allclose(tb["v"], plain["v"], rtol=1e-4)
    assert np.ptp(tb["v"]) < 1e-9 * tb["v"][0]                   # and stays there


def test_trail_braking_enters_corners_faster_and_within_the_band():
    car = f1()
    line = stadium(straight=400.0, radius=40.0, ds=2.0)
    opt = QSSOptions(trail_braking=True)
    res = solve_qss(car, line, opt)
    ggv = res["ggv"]
    v, k = res["v"], res["kappa"]
    ay = v**2 * np.abs(k)
    v_c = ggv.corner_speed(np.array([1 / 40.0]))[0]
    on_arc = k[:-1] > 0
    assert v[:-1][on_arc].max() > 1.01 * v_c          # above the a_x = 0 limit on the arcs
    assert v[:-1][on_arc].min() == pytest.approx(v_c, rel=1e-3)
    above = np.flatnonzero(ay[:-1] > ggv.ay_limit(v[:-1]) * (1 + 1e-9))
    assert len(above) > 10
    ds = np.diff(res["s"])
    for i in above:
        d = (v[i] ** 2 - v[i + 1] ** 2) / (2 * ds[i])          # the step's deceleration
        # between the least (forward pass, explicit) and the largest (backward pass, implicit at
        # the step's far end) deceleration that holds this a_y; 0.05 m/s^2 for that offset
        assert -ggv.accel(v[i], ay[i]) - 0.05 <= d <= ggv.decel(v[i], ay[i]) + 0.05, (i, v[i], ay[i], d)
    assert (res["limit"][:-1][above] == 0).all()               # cornering, while it brakes
    plain = solve_qss(car, line)
    assert res["lap_time_s"] == pytest.approx(plain["lap_time_s"], rel=0.02)
    assert res["lap_time_s"] != plain["lap_time_s"]
