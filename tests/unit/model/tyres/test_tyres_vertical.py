"""Vertical tyre models: linear and exponential (eq. 5.7-5.8), registry, units, presets."""

import numpy as np
import pytest

from inerter.config import ConfigNode
from inerter.errors import InputError
from inerter.model.tyres import (
    TYRE_PARAMETER_SETS,
    VERTICAL_TYRES,
    ExponentialTyre,
    make_vertical_tyre,
    tyre_preset,
)

FRONT = dict(a=171000.0, b=1250.0, k_t0=195000.0, d=3850.0, n=45.0, c_t0=200.0)  # table 5-6, SI


def test_registry_and_unknown_name():
    assert set(VERTICAL_TYRES) >= {"linear", "exponential"}
    with pytest.raises(InputError, match="unknown vertical tyre model 'pacejka'.*linear, exponential"):
        make_vertical_tyre("pacejka", {})


def test_linear_tyre():
    tyre = make_vertical_tyre("linear", {"k_t": "250 N/mm", "c_t": "0.1 N*s/mm"})  # table 5-4
    assert (tyre.k_t, tyre.c_t) == (pytest.approx(250e3), pytest.approx(100.0))
    x, v = np.array([0.0, 1e-3, -2e-3]), np.array([0.1, 0.0, -0.2])
    np.testing.assert_allclose(tyre.force(x, v), 250e3 * x + 100.0 * v, rtol=1e-15)
    assert tyre.linearised() == (pytest.approx(250e3), pytest.approx(100.0))


def test_exponential_equations():
    tyre = make_vertical_tyre("exponential", FRONT)
    x = np.array([-5e-3, -1e-4, 0.0, 8e-4, 3e-3])
    v = np.array([0.3, -0.01, 0.0, 0.022, -0.05])
    k = 171000.0 * np.exp(-1250.0 * np.abs(x)) + 195000.0  # eq. (5.7)
    c = 3850.0 * np.exp(-45.0 * np.abs(v)) + 200.0  # eq. (5.8)
    np.testing.assert_allclose(tyre.stiffness(x), k, rtol=1e-15)
    np.testing.assert_allclose(tyre.damping(v), c, rtol=1e-15)
    np.testing.assert_allclose(tyre.force(x, v), k * x + c * v, rtol=1e-15)
    # force is odd in (x, v) and broadcasts
    np.testing.assert_allclose(tyre.force(-x, -v), -tyre.force(x, v), rtol=1e-15)
    assert tyre.force(x[:, None], v[None, :]).shape == (5, 5)
    # limits: small signal a + k_t0, large deflection the floor k_t0
    assert tyre.linearised() == (pytest.approx(366000.0), pytest.approx(4050.0))
    assert tyre.stiffness(1.0) == pytest.approx(195000.0, rel=1e-12)
    assert tyre.linearised(x=8e-4, v=-0.022) == (pytest.approx(171000 / np.e + 195000),
                                                 pytest.approx(3850 * np.exp(-0.99) + 200))


def test_exponential_jacobian_matches_finite_differences():
    tyre = make_vertical_tyre("exponential", FRONT)
    x = np.array([-4e-3, -3e-4, 2e-4, 1.5e-3, 6e-3])
    v = np.array([-0.2, -0.01, 0.005, 0.04, 0.1])
    dfdx, dfdv = tyre.jacobian(x, v)
    h = 1e-8  # central differences: error O(h^2 F''') well below the 1e-6 relative tolerance
    np.testing.assert_allclose(dfdx, (tyre.force(x + h, v) - tyre.force(x - h, v)) / (2 * h), rtol=1e-6)
    np.testing.assert_allclose(dfdv, (tyre.force(x, v + h) - tyre.force(x, v - h)) / (2 * h), rtol=1e-6)


def test_unit_reading_of_table_5_6():
    # table 5-6 prints b = 1250 "mm^-1" and n = 45 "s/mm"; physical only as 1/m and s/m
    tyre = tyre_preset("thesis-table-5-6-front")
    assert tyre.as_dict() == FRONT
    assert 1.0 / tyre.b == pytest.approx(0.8e-3)       # 0.8 mm stiffness decay length
    assert 1.0 / tyre.n == pytest.approx(0.0222, abs=1e-4)  # 22 mm/s damping decay velocity
    rear = tyre_preset("thesis-table-5-6-rear")
    assert (rear.a, rear.b, rear.k_t0, rear.d, rear.n, rear.c_t0) == (178000, 1400, 185000, 4100, 50, 350)
    assert tyre_preset("thesis-table-5-8-rear").b == 1200.0  # table 5-8 prints 1200
    assert set(TYRE_PARAMETER_SETS) == {f"thesis-table-5-{t}-{a}" for t in (6, 8) for a in ("front", "rear")}
    # unit strings convert: "1.25 1/mm" is the same tyre
    same = make_vertical_tyre("exponential", {**FRONT, "b": "1.25 1/mm", "n": "0.045 s/mm", "a": "171 N/mm"})
    assert same.b == pytest.approx(1250.0) and same.n == pytest.approx(45.0)
    assert same.a == pytest.approx(171e3)


def test_config_node_and_errors():
    node = ConfigNode({"a": "171 N/mm", "b": 1250, "k_t0": 195000, "d": 3850, "n": 45, "c_t0": 200},
                      "car.yaml", "tyres.front")
    tyre = make_vertical_tyre("exponential", node)
    assert isinstance(tyre, ExponentialTyre) and tyre.a == pytest.approx(171e3)
    bad = ConfigNode({**FRONT, "a": -1.0}, "car.yaml", "tyres.front")
    with pytest.raises(InputError, match="car.yaml: tyres.front.a: value -1 N/m out of range"):
        make_vertical_tyre("exponential", bad)
    with pytest.raises(InputError, match="car.yaml: c_t0: missing parameter"):
        make_vertical_tyre("exponential", {k: v for k, v in FRONT.items() if k != "c_t0"}, file="car.yaml")
    with pytest.raises(InputError, match="k_t: unknown parameter"):
        make_vertical_tyre("exponential", {**FRONT, "k_t": 1.0})
    with pytest.raises(InputError, match="d: value -5 out of range"):
        ExponentialTyre(**{**FRONT, "d": -5.0})
    with pytest.raises(InputError, match="unknown tyre parameter set"):
        tyre_preset("f1-2024")


def test_table_5_6_typed_in_its_printed_units_is_refused():
    # 1250 "mm^-1" and 45 "s/mm" as printed would be a 0.8-micrometre decay length and a
    # 0.02 mm/s decay rate: a unit slip, refused by name at the load boundary, as a mapping, as
    # a config node and as keyword arguments; the ceilings themselves are accepted
    with pytest.raises(InputError, match=r"car.yaml: b: value 1.25e\+06 .*\(expected 0 to 100000 1/m\)"):
        make_vertical_tyre("exponential", {**FRONT, "b": "1250 1/mm"}, file="car.yaml")
    node = ConfigNode({**FRONT, "n": "45 s/mm"}, "car.yaml", "tyres.front")
    with pytest.raises(InputError, match=r"car.yaml: tyres.front.n: value 45000 s/m out of range"):
        make_vertical_tyre("exponential", node)
    with pytest.raises(InputError, match="n: value 20000 out of range"):
        ExponentialTyre(**{**FRONT, "n": 2e4})
    edge = ExponentialTyre(**{**FRONT, "b": 1e5, "n": 1e4})
    assert (edge.b, edge.n) == (1e5, 1e4)


def test_exponential_tangents_of_table_5_6():
    tyre = tyre_preset("thesis-table-5-6-front")
    dfdx, dfdv = tyre.jacobian(np.array([0.0, 2.0 / 1250.0]), np.array([0.0, 2.0 / 45.0]))
    # closed forms at 0 (a + k_t0, d + c_t0) and at the tangent minimum |x| = 2/b, |v| = 2/n
    np.testing.assert_allclose(dfdx, [366000.0, 195000.0 - 171000.0 * np.exp(-2)], rtol=1e-14)
    np.testing.assert_allclose(dfdv, [4050.0, 200.0 - 3850.0 * np.exp(-2)], rtol=1e-14)
    assert dfdv[1] < 0  # the published damping law has a falling band (documented)
    lin = make_vertical_tyre("linear", {"k_t": 2e5, "c_t": 300.0})
    kx, cv = lin.jacobian(np.zeros(3), 0.0)
    assert kx.shape == (3,) and np.all(kx == 2e5) and np.all(cv == 300.0)


@pytest.mark.parametrize("X", [0.0, 2e-4, 1e-3, 8e-3])
def test_harmonic_equivalent_matches_fourier_of_force(X):
    # independent check: first Fourier coefficients of F(X sin wt, X w cos wt) over one period
    tyre = tyre_preset("thesis-table-5-6-rear")
    w = 2 * np.pi * 12.0
    k_eq, c_eq = tyre.harmonic(X, X * w)
    if X == 0:
        assert (k_eq, c_eq) == (pytest.approx(tyre.linearised()[0]), pytest.approx(tyre.linearised()[1]))
        return
    th = 2 * np.pi * np.arange(4096) / 4096  # periodic trapezoid; |sin| kinks limit it to ~1e-7
    F = tyre.force(X * np.sin(th), X * w * np.cos(th))
    a1 = 2 * np.mean(F * np.sin(th))
    b1 = 2 * np.mean(F * np.cos(th))
    assert k_eq == pytest.approx(a1 / X, rel=1e-6)
    assert c_eq == pytest.approx(b1 / (X * w), rel=1e-6)
    lin = make_vertical_tyre("linear", {"k_t": 2e5, "c_t": 300.0})
    k_lin, c_lin = lin.harmonic([X, 2 * X], X * w)  # shapes follow x_amp and v_amp
    np.testing.assert_allclose(k_lin, [2e5, 2e5], rtol=1e-14)
    assert c_lin.shape == () and c_lin == pytest.approx(300.0, rel=1e-14)
