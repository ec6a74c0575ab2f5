"""Admittance, dynamic stiffness and the exact rational function of networks."""

import numpy as np
import pytest

from inerter.errors import InputError
from inerter.model.networks import LAYOUTS, layout_expression, parse_network

# Table 5-11, suspension set-up 1, front axle (SI)
TYPE2 = dict(k_s=38000.0, c_s=1200.0, b_s=8.6, k_m=225000.0, k_m2=187000.0, c_m2=380.0, c_m3=300.0,
             k_i=1225e3, k_tm=225000.0)
W = 2 * np.pi * np.linspace(0.5, 40.0, 200)  # rig band [rad/s]


def normalised(num, den):
    """Strip leading zeros and divide by the leading denominator coefficient."""
    num = np.trim_zeros(np.asarray(num, float), "f")
    den = np.trim_zeros(np.asarray(den, float), "f")
    return num / den[0], den / den[0]


def random_values(net, rng, size=None):
    # log-uniform over the ranges of table 5-11: springs 1e4-1e6 N/m, dampers 1e2-1e4 N s/m, b 1-50 kg
    lo_hi = {"spring": (1e4, 1e6), "damper": (1e2, 1e4), "inerter": (1.0, 50.0)}
    out = {}
    for name, kind in net.kinds.items():
        lo, hi = lo_hi[kind]
        out[name] = np.exp(rng.uniform(np.log(lo), np.log(hi), size))
    return out


def test_series_of_two_springs_is_k1k2_over_sum():
    net = parse_network("series(k1, k2)")
    num, den = normalised(*net.rational({"k1": 3e4, "k2": 6e4}))
    # Y = k1 k2 / ((k1 + k2) s): exact polynomial algebra -> rounding only (1e-12)
    np.testing.assert_allclose(num, [2e4], rtol=1e-12)
    np.testing.assert_allclose(den, [1.0, 0.0], rtol=1e-12, atol=0)
    K = net.dynamic_stiffness(np.array([0.0, 10.0]), {"k1": 3e4, "k2": 6e4})
    np.testing.assert_allclose(K, 2e4, rtol=1e-12)


def test_parallel_is_sum_eq_5_5():
    net = parse_network(layout_expression("type1"))
    k, c, b = 38000.0, 1200.0, 8.6
    num, den = normalised(*net.rational({"k_s": k, "c_s": c, "b_s": b}))
    # eq. (5.5): G(s) = (b s^2 + c s + k) / s
    np.testing.assert_allclose(num, [b, c, k], rtol=1e-12)
    np.testing.assert_allclose(den, [1.0, 0.0], rtol=1e-12)
    s = 1j * W
    np.testing.assert_allclose(net.admittance(s, {"k_s": k, "c_s": c, "b_s": b}), k / s + c + b * s,
                               rtol=1e-12)


def test_series_spring_damper_is_maxwell():
    net = parse_network("series(c, k)")
    c, k = 1500.0, 2e5
    num, den = normalised(*net.rational({"c": c, "k": k}))
    # Maxwell element: Y = c k / (c s + k)
    np.testing.assert_allclose(num, [k], rtol=1e-12)
    np.testing.assert_allclose(den, [1.0, k / c], rtol=1e-12)
    K = net.dynamic_stiffness(np.array([0.0, 1e6]), {"c": c, "k": k})
    assert K[0] == 0  # no static stiffness
    np.testing.assert_allclose(K[1].real, k, rtol=1e-6)  # spring-like at high frequency


def test_bennett_reproduces_eq_4_15():
    net = parse_network(layout_expression("bennett"))
    ks, cs, ktm = 38000.0, 1200.0, 225000.0
    num, den = net.rational({"k_s": ks, "c_s": cs, "k_tm": ktm})
    # Hand derivation: Y = k_s/s + c k_tm/(c s + k_tm)
    #   = ((k_s + k_tm) c_s s + k_s k_tm) / (s (c_s s + k_tm)), the printed eq. (4.15)
    # (the thesis calls it K_dyn, but it is F/v: K_dyn = s times it, eq. 5.4)
    n_ref, d_ref = normalised([(ks + ktm) * cs, ks * ktm], [cs, ktm, 0.0])
    n, d = normalised(num, den)
    np.testing.assert_allclose(n, n_ref, rtol=1e-12)
    np.testing.assert_allclose(d, d_ref, rtol=1e-12)


def test_type2_closed_form_and_static_stiffness():
    net = parse_network(layout_expression("type2"))
    v = TYPE2
    s = 1j * W
    # hand-written nested formula of fig. 5-21
    y_damper = 1 / (1 / v["c_s"] + s / v["k_m"])
    y_inerter = 1 / (1 / (v["k_m2"] / s + v["c_m2"]) + 1 / (v["b_s"] * s + v["c_m3"]))
    y_ref = 1 / (s / v["k_i"] + 1 / (v["k_s"] / s + y_damper + y_inerter))
    np.testing.assert_allclose(net.admittance(s, v), y_ref, rtol=1e-12)
    num, den = net.rational(v)
    np.testing.assert_allclose(np.polyval(num, s) / np.polyval(den, s), y_ref, rtol=1e-9)
    # static: the damper and inerter branches carry no force at w = 0 -> k_i in series with k_s
    K0 = net.dynamic_stiffness(0.0, v)
    np.testing.assert_allclose(K0, v["k_i"] * v["k_s"] / (v["k_i"] + v["k_s"]), rtol=1e-12)


@pytest.mark.parametrize("name", list(LAYOUTS))
@pytest.mark.parametrize("inerter", [True, False])
def test_fast_path_matches_rational(name, inerter):
    net = parse_network(layout_expression(name, inerter))
    rng = np.random.default_rng(1)
    vals = random_values(net, rng, 16)
    s = 1j * W
    Y = net.admittance(s, vals)
    num, den = net.rational(vals)
    Yr = np.stack([np.polyval(num[i], s) / np.polyval(den[i], s) for i in range(16)])
    # coefficients span ~1e30; cancellation in polyval is the only error source: 1e-9 is ample
    np.testing.assert_allclose(Yr, Y, rtol=1e-9)
    np.testing.assert_allclose(net.dynamic_stiffness(W, vals), s * Y, rtol=1e-12)


@pytest.mark.parametrize("name", list(LAYOUTS))
def test_passivity_of_layouts(name):
    net = parse_network(layout_expression(name))
    rng = np.random.default_rng(7)
    vals = random_values(net, rng, 200)
    Y = net.admittance(1j * np.geomspace(0.1, 1e4, 300), vals)
    # positive real: Re Y(jw) >= 0; allow rounding of size 1e-12 |Y|
    assert np.all(Y.real >= -1e-12 * np.abs(Y))


def test_batch_broadcasting():
    net = parse_network(layout_expression("bennett"))
    ks = np.array([2e4, 3e4, 4e4])
    vals = {"k_s": ks, "c_s": 1000.0, "k_tm": 2e5}
    s = 1j * np.array([[1.0, 2.0], [3.0, 4.0]])
    Y = net.admittance(s, vals)
    assert Y.shape == (3, 2, 2)
    for i, k in enumerate(ks):
        np.testing.assert_allclose(Y[i], net.admittance(s, {**vals, "k_s": k}), rtol=1e-15)
    vals2 = {"k_s": ks[:, None], "c_s": np.array([1e3, 2e3]), "k_tm": 2e5}
    assert net.admittance(1j * W, vals2).shape == (3, 2, W.size)
    num, den = net.rational(vals2)
    assert num.shape[:2] == (3, 2) and den.shape == num.shape
    with pytest.raises(InputError, match="do not broadcast"):
        net.admittance(1j, {"k_s": ks, "c_s": np.ones(2), "k_tm": 1.0})


def test_zero_elements():
    net = parse_network(layout_expression("type1"))
    s = 1j * W
    with_zero = net.admittance(s, {"k_s": 3e4, "c_s": 1e3, "b_s": 0.0})
    np.testing.assert_allclose(with_zero, 3e4 / s + 1e3, rtol=1e-15)  # zero inerter absent in parallel
    maxwell = parse_network("series(c, k)")
    assert np.all(maxwell.admittance(s, {"c": 0.0, "k": 1e5}) == 0)  # zero damper disconnects
    num, den = maxwell.rational({"c": 0.0, "k": 1e5})
    assert not num.any() and den.any()
    # a batch mixing zero patterns equals element-wise evaluation
    net2 = parse_network(layout_expression("type2"))
    vals = {k: np.array([v, v, v]) for k, v in TYPE2.items()}
    vals["b_s"] = np.array([8.6, 0.0, 8.6])
    vals["k_m"] = np.array([2e5, 2e5, 0.0])
    num, den = net2.rational(vals)
    for i in range(3):
        single = {k: float(v[i]) for k, v in vals.items()}
        ref = net2.admittance(s, single)
        np.testing.assert_allclose(np.polyval(num[i], s) / np.polyval(den[i], s), ref, rtol=1e-9)


def test_value_errors():
    net = parse_network("parallel(k_s, c_s)")
    with pytest.raises(InputError, match="c_s: missing value"):
        net.admittance(1j, {"k_s": 1.0})
    with pytest.raises(InputError, match="k_s: value is not finite"):
        net.admittance(1j, {"k_s": np.nan, "c_s": 1.0})
    with pytest.raises(InputError, match="k_s"):
        net.admittance(1j, {"k_s": "stiff", "c_s": 1.0})
    assert net.units == {"k_s": "N/m", "c_s": "N*s/m"}


def test_admittance_at_s_zero_is_the_static_limit():
    # Y(0): a static spring path gives +inf, otherwise the DC damping (Maxwell: c); no warnings
    s = np.array([0.0, 1j])
    assert np.isposinf(parse_network("parallel(k, c)").admittance(s, {"k": 2.0, "c": 3.0})[0].real)
    y = parse_network("series(c, k)").admittance(s, {"c": 3.0, "k": 5.0})
    assert y[0] == 3.0 and y[1] == pytest.approx(15.0 / (3j + 5.0), rel=1e-15)
    assert parse_network("series(k, b)").admittance(0.0, {"k": 2.0, "b": 1.0}) == 0.0
    batch = parse_network("parallel(k, series(c, k2))").admittance(
        np.array([[0.0, 1j]]), {"k": np.array([0.0, 1.0]), "c": 1.0, "k2": 3.0})
    assert batch.shape == (2, 1, 2) and batch[0, 0, 0] == 1.0 and np.isposinf(batch[1, 0, 0].real)
