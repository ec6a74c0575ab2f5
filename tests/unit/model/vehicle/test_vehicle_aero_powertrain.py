"""Aero (eq. 6.11-6.12, maps of fig. 6-8), engine, gearbox (eq. 6.2-6.3), brakes (eq. 6.4-6.6)."""

import math

import casadi as ca
import numpy as np
import pytest

from inerter.config import ConfigNode
from inerter.errors import InputError
from inerter.model.vehicle.aero import AEROS, ConstantAero
from inerter.model.vehicle.powertrain import (
    ENGINES,
    Brakes,
    ConstantRolling,
    Gearbox,
    PowerCurveEngine,
    TorqueMapEngine,
    limiter_fade,
)


def test_constant_aero_closed_form():
    a = ConstantAero(cd_a=1.56, cl_a_front=2.2, cl_a_rear=2.68, rho=1.18)
    df, dr, d = a.forces(80.0)
    q = 0.5 * 1.18 * 80.0**2
    assert (df, dr, d) == pytest.approx((q * 2.2, q * 2.68, q * 1.56))  # eq. (6.11)-(6.12)
    b = AEROS.build(
        ConfigNode({"cd_a": "1.56 m^2", "cl_a": 4.88, "balance": 2.2 / 4.88, "rho": 1.18}, "c.yaml", "aero")
    )
    assert b.forces(80.0) == pytest.approx((df, dr, d))
    with pytest.raises(InputError, match="not both"):
        AEROS.build(ConfigNode({"cd_a": 1, "cl_a": 4, "balance": 0.4, "cl_a_front": 2}, "c.yaml", "aero"))


def _map_node(tmp_path=None, table=False):
    if table:
        p = tmp_path / "map.csv"
        rows = ["h_front,h_rear,cl,cd,balance"]
        for hf in (0.02, 0.04, 0.06):
            for hr in (0.03, 0.05, 0.07, 0.09):
                # planes are reproduced exactly by bilinear interpolation
                rows.append(f"{hf},{hr},{3 - 10 * hf - 5 * hr},{1.1 - 2 * hf},{0.45 + hf - hr}")
        p.write_text("\n".join(rows) + "\n")
        return ConfigNode({"model": "ride_height_map", "area": 1.0, "table": "map.csv"}, "c.yaml", "aero")
    return ConfigNode(
        {
            "model": "ride_height_map",
            "area": "1 m^2",
            "polynomial": {
                "h_front_ref": "40 mm",
                "h_rear_ref": "55 mm",
                "cl": [3.0, -8, -13, -60, 0, -100],
                "cd": [1.1, -1.5, -2.5, 0, 0, 0],
                "balance": [0.45, -2, 2, 0, 0, 0],
            },
        },
        "c.yaml",
        "aero",
    )


def test_ride_height_map_polynomial_and_table(tmp_path):
    poly = AEROS.build(_map_node())
    cl, bal, cd = poly.coefficients(0.04, 0.055)
    assert (cl, bal, cd) == pytest.approx((3.0, 0.45, 1.1))
    cl2, _, _ = poly.coefficients(0.03, 0.045)
    assert cl2 == pytest.approx(3.0 + 0.08 + 0.13 - 60e-4 - 100e-4)
    tab = AEROS.build(_map_node(tmp_path, table=True), base_dir=tmp_path)
    hf, hr = 0.033, 0.061
    cl, bal, cd = tab.coefficients(hf, hr)
    assert cl == pytest.approx(3 - 10 * hf - 5 * hr) and cd == pytest.approx(1.1 - 2 * hf)
    assert bal == pytest.approx(0.45 + hf - hr)
    # clamped outside the table
    assert tab.coefficients(0.0, 0.2)[0] == pytest.approx(3 - 10 * 0.02 - 5 * 0.09)
    for model in (poly, tab):
        a, b = ca.MX.sym("a"), ca.MX.sym("b")
        f = ca.Function("f", [a, b], list(model.forces(50.0, a, b)))
        np.testing.assert_allclose(
            [float(o) for o in f(0.031, 0.058)], model.forces(50.0, 0.031, 0.058), rtol=1e-12
        )


def test_aero_table_errors(tmp_path):
    p = tmp_path / "map.csv"
    p.write_text("h_front,h_rear,cl,cd\n0.02,0.03,3,1\n")
    with pytest.raises(InputError, match="expected columns h_front,h_rear,cl,cd,balance"):
        AEROS.build(
            ConfigNode({"model": "ride_height_map", "area": 1.0, "table": "map.csv"}, "c.yaml", "aero"),
            base_dir=tmp_path,
        )
    with pytest.raises(InputError, match="file not found"):
        AEROS.build(
            ConfigNode({"model": "ride_height_map", "area": 1.0, "table": "no.csv"}, "c.yaml", "aero"),
            base_dir=tmp_path,
        )


def test_power_curve_through_its_three_points():
    e = PowerCurveEngine(575e3, 41e3, 10500 * math.pi / 30, 11400 * math.pi / 30, 12200 * math.pi / 30)
    w = np.array([10500, 11400, 12200]) * math.pi / 30
    np.testing.assert_allclose(e.full_power(w), [534e3, 575e3, 534e3], rtol=1e-12)
    h = 1e-3
    assert (e.full_power(w[1] + h) - e.full_power(w[1] - h)) / (2 * h) == pytest.approx(0.0, abs=1e-2)
    assert e.torque(0.5, w[1]) == pytest.approx(0.5 * 575e3 / w[1])
    x = ca.SX.sym("x")
    f = ca.Function("f", [x], [e.torque(1.0, x)])
    assert float(f(900.0)) == pytest.approx(e.torque(1.0, 900.0), rel=1e-12)


def test_torque_map_bilinear_and_power_limit():
    e = TorqueMapEngine(
        [0.0, 1.0], [100.0, 200.0, 300.0], [[0.0, 0.0, 0.0], [50.0, 80.0, 60.0]], power_limit=15e3
    )
    assert e.torque(1.0, 150.0) == pytest.approx(65.0)
    assert e.torque(0.5, 200.0) == pytest.approx(40.0)
    assert e.torque(1.0, 250.0) == pytest.approx(min(70.0, 15e3 / 250.0))
    assert e.limiter_band == 0.0 and e.torque(1.0, 301.0) == 0.0   # the rev limiter cuts above the table
    fade = TorqueMapEngine([0.0, 1.0], [100.0, 200.0, 300.0], [[0.0, 0.0, 0.0], [50.0, 80.0, 60.0]],
                           power_limit=15e3, limiter_band=3.0)
    # or fades the torque out over limiter_band above it (3 rad/s here)
    # (the table gives 60 at 300 rad/s, the power limit 50; half of 60 mid-band is below the limit)
    assert fade.torque(1.0, 300.0) == pytest.approx(50.0)
    assert fade.torque(1.0, 301.5) == pytest.approx(0.5 * 60.0)
    assert fade.torque(1.0, 303.0) == 0.0 and fade.torque(1.0, 400.0) == 0.0
    t, w = ca.MX.sym("t"), ca.MX.sym("w")
    f = ca.Function("f", [t, w], [e.torque(t, w)])
    assert float(f(0.7, 180.0)) == pytest.approx(e.torque(0.7, 180.0), rel=1e-12)
    with pytest.raises(InputError, match="torque"):
        ENGINES.build(
            ConfigNode(
                {"model": "torque_map", "throttle": [0, 1], "speed": [1, 2], "torque": [[1, 2]]},
                "c.yaml",
                "engine",
            )
        )


def test_rev_limiter_fade_is_continuous_with_a_continuous_slope():
    """1 up to the limit, 0 from limit + band, and C1 across both ends (a smoothstep): a lap
    that touches the limit has no jump in its drive torque, nor in the torque's slope."""
    w_max, band = 1518.4, 15.2
    w = np.linspace(w_max - 5.0, w_max + band + 5.0, 2001)
    f = limiter_fade(w, w_max, band)
    assert np.all(f[w <= w_max] == 1.0) and np.all(f[w >= w_max + band] == 0.0)
    assert np.all(np.diff(f) <= 0.0) and np.max(np.abs(np.diff(f))) < 2.0 * 1.5 * (w[1] - w[0]) / band
    slope = np.diff(f) / np.diff(w)     # the largest slope 1.5 / band mid-band, ~0 at both ends
    assert np.max(np.abs(slope)) == pytest.approx(1.5 / band, rel=1e-3)
    # next to either end the slope is a parabola's from 0 (~3 dw / band^2 over one grid interval
    # dw = band / 1200): under 1 % of the peak slope (a cut or a linear fade would give >= 100 %)
    assert abs(slope[np.searchsorted(w, w_max)]) < 0.01 * 1.5 / band
    assert abs(slope[np.searchsorted(w, w_max + band) - 2]) < 0.01 * 1.5 / band
    x = ca.SX.sym("w")
    F = ca.Function("F", [x], [limiter_fade(x, w_max, band), ca.jacobian(limiter_fade(x, w_max, band), x)])
    for wi in (w_max - 1.0, w_max + 0.3 * band, w_max + band + 1.0):
        val, d = (float(v) for v in F(wi))
        assert val == pytest.approx(float(limiter_fade(wi, w_max, band)), abs=1e-15)
        t = min(max((wi - w_max) / band, 0.0), 1.0)
        assert d == pytest.approx(-6.0 * t * (1.0 - t) / band, abs=1e-15)


def test_limiter_band_from_config_takes_units_and_refuses_negative():
    base = {"model": "torque_map", "throttle": [0, 1], "speed": ["1000 rpm", "14500 rpm"],
            "torque": [[0, 0], [60, 50]]}
    e = ENGINES.build(ConfigNode({**base, "limiter_band": "150 rpm"}, "c.yaml", "engine"))
    assert e.limiter_band == pytest.approx(150 * 2 * math.pi / 60)
    assert ENGINES.build(ConfigNode(base, "c.yaml", "engine")).limiter_band == 0.0    # the cut
    with pytest.raises(InputError, match="limiter_band"):
        ENGINES.build(ConfigNode({**base, "limiter_band": "-10 rpm"}, "c.yaml", "engine"))


def test_limiter_time_from_config_and_the_unlimited_map():
    base = {"model": "torque_map", "throttle": [0, 1], "speed": ["1000 rpm", "14500 rpm"],
            "torque": [[0, 0], [60, 50]]}
    e = ENGINES.build(ConfigNode({**base, "limiter_time": "30 ms"}, "c.yaml", "engine"))
    assert e.limiter_time == pytest.approx(0.03) and e.limiter_band == 0.0
    w_max = e.omega_max
    # the map's own limiter still cuts (the QSS's top speed); unlimited, the map holds its last value
    assert e.torque(1.0, w_max + 10.0) == 0.0
    assert e.torque(1.0, w_max + 10.0, limited=False) == pytest.approx(50.0)
    assert e.torque(1.0, 0.5 * w_max, limited=False) == pytest.approx(e.torque(1.0, 0.5 * w_max))
    assert ENGINES.build(ConfigNode(base, "c.yaml", "engine")).limiter_time == 0.0
    with pytest.raises(InputError, match="limiter_time"):
        ENGINES.build(ConfigNode({**base, "limiter_time": "-1 ms"}, "c.yaml", "engine"))
    with pytest.raises(InputError, match="limiter_time.*one limiter"):
        ENGINES.build(ConfigNode({**base, "limiter_time": "30 ms", "limiter_band": "150 rpm"},
                                 "c.yaml", "engine"))


def test_gearbox_shift_by_speed_and_casadi():
    gb = Gearbox([3.0, 2.0, 1.0], 2.0, [100.0, 100.0, 120.0], 0.9, [1.2, 1.1, 1.05])
    r = 0.3
    # gear k is left when omega = v/r*G_k reaches 100 rad/s: v = 100*0.3/6 = 5, 100*0.3/4 = 7.5 m/s
    v = np.array([1.0, 4.99, 5.01, 7.49, 7.51, 30.0])
    np.testing.assert_array_equal(gb.gear_index(v, r), [0, 0, 1, 1, 2, 2])
    x = ca.SX.sym("v")
    f = ca.Function("f", [x], list(gb.ratio_at_speed(x, r)))
    for vv, g in zip(v, gb.gear_index(v, r), strict=True):
        out = f(vv)
        assert float(out[0]) == gb.overall[g] and float(out[1]) == gb.mass_factors[g]
    with pytest.raises(InputError, match="decrease"):
        Gearbox.from_config(ConfigNode({"ratios": [1, 2], "shift_speed": 100}, "c.yaml", "gearbox"))


def test_gearbox_blended_shift_is_smooth_and_the_gear_away_from_its_shift_speeds():
    gb = Gearbox([3.0, 2.0, 1.0], 2.0, [100.0, 100.0, 120.0], 0.9, [1.2, 1.1, 1.05])
    r, blend = 0.3, 0.3
    x = ca.SX.sym("v")
    f = ca.Function("f", [x], [gb.ratio_at_speed(x, r, blend=blend)[0]])
    df = ca.Function("df", [x], [ca.jacobian(gb.ratio_at_speed(x, r, blend=blend)[0], x)])
    # shifts at 5 and 7.5 m/s; 1.5 m/s (5 blends) away, tanh(5) leaves 5e-5 of the other gear
    for vv, g in ((1.0, 0), (3.5, 0), (6.25, 1), (9.0, 2), (30.0, 2)):
        assert float(f(vv)) == pytest.approx(gb.overall[g], abs=1e-4 * gb.overall[0])
    # at a shift speed the ratio is half way between the two gears (the next shift, 8 blends
    # away, adds ~1e-8 relative)
    assert float(f(5.0)) == pytest.approx(0.5 * (gb.overall[0] + gb.overall[1]), rel=1e-6)
    # numpy and casadi agree, and the ratio is continuous: steps of 1 mm/s move it by at most
    # the slope's bound (gear gap / (2 blend)) x 1e-3, where the instantaneous shift jumps by the gap
    v = np.arange(4.0, 8.5, 1e-3)
    g_np = gb.ratio_at_speed(v, r, blend=blend)[0]
    np.testing.assert_allclose(g_np[::150], [float(f(vv)) for vv in v[::150]], rtol=1e-12)
    gap = gb.overall[0] - gb.overall[1]
    assert np.max(np.abs(np.diff(g_np))) <= gap / (2 * blend) * 1e-3 * 1.01
    assert float(df(5.0)) == pytest.approx(-gap / (2 * blend), rel=1e-6)   # d/dv of (1 - tanh)/2
    step = gb.ratio_at_speed(v, r)[0]
    assert np.max(np.abs(np.diff(step))) == pytest.approx(gap)


def test_brakes_bias_split_and_rolling():
    b = Brakes(max_torque=3000.0, bias=0.6)
    tf, tr = b.torques(-0.5)  # eq. (6.4)-(6.6)
    assert (tf, tr) == pytest.approx((900.0, 600.0))
    assert b.torques(0.3) == pytest.approx((0.0, 0.0))
    assert ConstantRolling(0.03).force(10000.0, 50.0) == pytest.approx(300.0)
    with pytest.raises(InputError, match="brakes.bias"):
        Brakes.from_config(ConfigNode({"bias": 1.5}, "c.yaml", "brakes"))


def test_loads_brakes_rolling_ride_heights_casadi_equal_numpy():
    from pathlib import Path

    from inerter.model.vehicle.car import load_car
    from inerter.model.vehicle.loads import aero_state, car_wheel_loads

    car = load_car(Path(__file__).resolve().parents[4] / "configs" / "cars" / "generic_formula.yaml")[0]
    v, ax, ay, u = (ca.SX.sym(n) for n in ("v", "ax", "ay", "u"))
    st = aero_state(car, v, ax)
    fz = car_wheel_loads(car, v, ax, ay, st)
    b = Brakes(max_torque=2000.0, bias=0.65)
    outs = [*fz, st["h_front"], st["h_rear"], st["drag"], *b.torques(u), car.rolling.force(fz[0] + fz[1], v)]
    f = ca.Function("f", [v, ax, ay, u], outs)
    args = (42.0, -8.0, 15.0, -0.7)
    sym = [float(o) for o in f(*args)]
    stn = aero_state(car, args[0], args[1])
    fzn = car_wheel_loads(car, args[0], args[1], args[2], stn)
    num = [
        *fzn,
        stn["h_front"],
        stn["h_rear"],
        stn["drag"],
        *b.torques(args[3]),
        car.rolling.force(fzn[0] + fzn[1], args[0]),
    ]
    np.testing.assert_allclose(sym, num, rtol=1e-12)  # same arithmetic: round-off only


def test_table2_numpy_and_casadi_paths_agree():
    from inerter.model.vehicle.tables import Table2

    t = Table2([0.0, 1.0, 3.0], [10.0, 20.0], [[0.0, 1.0], [2.0, 5.0], [4.0, 4.0]], "t")
    assert t(2.0, 15.0) == pytest.approx(0.5 * (3.5 + 4.0))  # bilinear by hand
    assert t(-1.0, 99.0) == pytest.approx(1.0)  # clamped to (0, 20)
    for sym in (ca.SX, ca.MX):
        x = sym.sym("x")
        f = ca.Function("f", [x], [t(x, 12.0)])  # symbol mixed with a float
        assert float(f(0.7)) == pytest.approx(t(0.7, 12.0), rel=1e-12)
    xv = ca.MX.sym("xv", 2)
    f = ca.Function("f", [xv], [t(xv, 18.0)])  # a column of points
    np.testing.assert_allclose(f([0.2, 2.5]).full().ravel(), t(np.array([0.2, 2.5]), 18.0), rtol=1e-12)
    with pytest.raises(ValueError, match="increase"):
        Table2([0.0, 0.0], [1.0, 2.0], [[1, 2], [3, 4]])


def test_spline_table_reproduces_a_cubic_and_matches_casadi(tmp_path):
    from inerter.model.vehicle.tables import Table2

    x, y = np.linspace(0.0, 1.0, 7), np.linspace(0.0, 2.0, 9)
    X, Y = np.meshgrid(x, y, indexing="ij")
    t = Table2(x, y, X**3 - 2 * X * Y + Y**2, "t", method="spline")
    # a cubic B-spline interpolant is exact for cubics only up to its end conditions: inside the
    # grid the error of this smooth cubic is below 1e-3 of its range (about 3)
    assert t(0.45, 1.1) == pytest.approx(0.45**3 - 2 * 0.45 * 1.1 + 1.1**2, abs=3e-3)
    s = ca.SX.sym("s")
    f = ca.Function("f", [s], [t(s, 0.7)])
    assert float(f(0.3)) == pytest.approx(t(0.3, 0.7), rel=1e-12)
    with pytest.raises(ValueError, match="4 breakpoints"):
        Table2([0, 1, 2], [0, 1, 2, 3], np.zeros((3, 4)), method="spline")
    # the aero map takes interpolation: spline
    rows = ["h_front,h_rear,cl,cd,balance"] + [f"{a},{b},{3 - 5 * a},{1.1},{0.45}" for a in x for b in y]
    (tmp_path / "m.csv").write_text("\n".join(rows) + "\n")
    node = ConfigNode(
        {"model": "ride_height_map", "area": 1.0, "table": "m.csv", "interpolation": "spline"},
        "c.yaml",
        "aero",
    )
    aero = AEROS.build(node, base_dir=tmp_path)
    assert aero.coefficients(0.5, 1.0)[0] == pytest.approx(0.5, rel=1e-9)  # linear data: exact
