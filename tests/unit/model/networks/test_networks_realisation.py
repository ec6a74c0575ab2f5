"""State-space realisation: x' = A x + B v, F = C x + D v + b_direct dv/dt."""

import numpy as np
import pytest

from inerter.errors import InputError
from inerter.model.networks import LAYOUTS, layout_expression, parse_network, realise

W = 2 * np.pi * np.geomspace(0.1, 100.0, 200)  # 200 frequencies [rad/s]
RANGES = {"spring": (1e4, 1e6), "damper": (1e2, 1e4), "inerter": (1.0, 50.0)}


def random_values(net, rng, size=None):
    out = {}
    for name, kind in net.kinds.items():
        lo, hi = RANGES[kind]
        out[name] = np.exp(rng.uniform(np.log(lo), np.log(hi), size))
    return out


def random_expression(rng, depth=0, counter=None):
    """A random series-parallel tree with 1-4 children per node and up to 3 levels."""
    counter = counter if counter is not None else [0]
    if depth >= 3 or (depth > 0 and rng.random() < 0.35):
        counter[0] += 1
        return f"{'kcb'[rng.integers(3)]}{counter[0]}"
    op = "series" if rng.random() < 0.5 else "parallel"
    kids = [random_expression(rng, depth + 1, counter) for _ in range(rng.integers(1, 5))]
    return f"{op}({', '.join(kids)})"


def rational_eval(net, vals, s):
    num, den = net.rational(vals)
    return np.polyval(num, s) / np.polyval(den, s)


@pytest.mark.parametrize("name", list(LAYOUTS))
@pytest.mark.parametrize("inerter", [True, False])
def test_realisation_matches_rational_function(name, inerter):
    net = parse_network(layout_expression(name, inerter))
    vals = random_values(net, np.random.default_rng(3))
    ss = realise(net, vals)
    s = 1j * W
    # independent paths (exact polynomial algebra vs. linear solves): rel. error < 1e-9
    ref = rational_eval(net, vals, s)
    np.testing.assert_allclose(ss.admittance(s), ref, rtol=1e-9)
    # minimal: the state count is the degree of the (s-cancelled) denominator
    num, den = net.rational(vals)
    assert ss.n == len(np.trim_zeros(den, "f")) - 1


def test_random_networks_realise_exactly():
    rng = np.random.default_rng(11)
    s = 1j * W
    for _ in range(40):
        net = parse_network(random_expression(rng))
        vals = random_values(net, rng, 3)
        ss = realise(net, vals)
        ref = net.admittance(s, vals)
        np.testing.assert_allclose(ss.admittance(s), ref, rtol=1e-9, err_msg=net.expression)
        assert np.all(ref.real >= -1e-12 * np.abs(ref)), net.expression  # passive: Re Y(jw) >= 0
        # passive networks: no unstable modes (rounding allowance 1e-9 of the spectral scale)
        if ss.n:
            eig = np.linalg.eigvals(ss.A)
            scale = np.max(np.abs(eig)) + 1.0
            assert np.all(eig.real <= 1e-9 * scale), net.expression


def test_type1_has_direct_inertance():
    net = parse_network(layout_expression("type1"))
    ss = realise(net, {"k_s": 38000.0, "c_s": 1200.0, "b_s": 8.6})
    # k || c || b: one spring-force state, D = c, the inerter goes to the mass matrix
    assert ss.n == 1
    assert ss.b_direct == pytest.approx(8.6, rel=1e-15)
    assert ss.D == pytest.approx(1200.0, rel=1e-15)
    assert (ss.A[0, 0], ss.B[0] * ss.C[0]) == (0.0, pytest.approx(38000.0))


def test_inerters_in_series_and_across():
    ss = realise(parse_network("series(b1, b2)"), {"b1": 4.0, "b2": 12.0})
    assert ss.n == 0 and ss.b_direct == pytest.approx(3.0, rel=1e-14)  # b1 b2 / (b1 + b2)
    net = parse_network("parallel(b0, series(k1, b1))")
    vals = {"b0": 5.0, "k1": 1e5, "b1": 2.0}
    ss = realise(net, vals)
    assert ss.b_direct == pytest.approx(5.0, rel=1e-15)
    np.testing.assert_allclose(ss.admittance(1j * W), net.admittance(1j * W, vals), rtol=1e-9)


def test_batch_shapes_and_mixed_zero_patterns():
    net = parse_network(layout_expression("type2"))
    vals = random_values(net, np.random.default_rng(5), (2, 3))
    vals["b_s"][0, 1] = 0.0     # inerter removed: the branch keeps c_m3 only
    vals["k_m2"][1, 2] = 0.0    # inerter top mount disconnected
    vals["k_i"][1, 0] = 0.0     # no force path at all
    ss = realise(net, vals)
    assert ss.A.shape == (2, 3, ss.n, ss.n) and ss.B.shape == (2, 3, ss.n)
    assert ss.D.shape == (2, 3) and ss.b_direct.shape == (2, 3)
    s = 1j * W
    np.testing.assert_allclose(ss.admittance(s), net.admittance(s, vals), rtol=1e-9, atol=1e-300)
    assert np.all(ss.admittance(s)[1, 0] == 0)
    scalar = realise(net, {k: float(v[0, 0]) for k, v in vals.items()})
    assert scalar.A.shape == (scalar.n, scalar.n) and scalar.D.shape == ()


def test_time_domain_maxwell_step():
    # velocity step v = 1 into series(c, k): F(t) = c (1 - exp(-k t / c)) -- closed form
    c, k = 1000.0, 1e5
    ss = realise(parse_network("series(c, k)"), {"c": c, "k": k})
    t = np.linspace(0, 0.05, 6)
    # exact discretisation of x' = A x + B (scalar or small n): x(t) = A^-1 (e^{At} - I) B
    from scipy.linalg import expm
    F = [ss.C @ np.linalg.solve(ss.A, (expm(ss.A * ti) - np.eye(ss.n)) @ ss.B) + ss.D for ti in t]
    np.testing.assert_allclose(F, c * (1 - np.exp(-k * t / c)), rtol=1e-12, atol=1e-9)


def test_realise_rejects_negative_values():
    with pytest.raises(InputError, match="c_s: negative damper value"):
        realise(parse_network("parallel(k_s, c_s)"), {"k_s": 1.0, "c_s": -2.0})


def test_empty_batch_keeps_structure():
    net = parse_network(layout_expression("type2"))
    ss = realise(net, {k: np.zeros(0) for k in net.parameters})
    assert ss.A.shape == (0, 5, 5) and ss.D.shape == (0,)
    assert ss.admittance(1j * W).shape == (0, W.size)
