"""Lap-time tyres: Magic Formula (eq. 6.7-6.8), relaxation (eq. 6.9), friction ellipse; numpy == casadi."""

import math

import casadi as ca
import numpy as np
import pytest

from inerter.config import ConfigNode
from inerter.errors import InputError
from inerter.model.vehicle.tyre import (
    TYRES,
    FrictionEllipseTyre,
    PacejkaTyre,
    magic_formula,
    peak_slip_angle,
    transient_slip_rate,
)

COEF = dict(
    pCx1=1.65,
    pDx1=1.6,
    pDx2=-0.1,
    pKx1=20.0,
    pEx1=0.0,
    pCy1=1.3,
    pDy1=1.6,
    pDy2=-0.1,
    pKy1=25.0,
    pKy2=2.0,
    pEy1=-0.5,
    rBx1=12.35,
    rBx2=10.77,
    rCx1=1.092,
    rBy1=6.461,
    rBy2=4.196,
    rCy1=1.081,
)


def pac():
    return PacejkaTyre(fz0=1000.0, radius=0.26, **COEF)


def test_magic_formula_peak_is_D_and_slope_is_BCD():
    B, C, D, E = 10.0, 1.3, 1500.0, -0.5
    x = np.linspace(0, 1.0, 200001)
    y = magic_formula(x, B, C, D, E)
    # the sine reaches 1 for C > 1: the peak is D to the grid resolution
    assert y.max() == pytest.approx(D, rel=1e-9)
    # initial slope BCD (finite difference, step 1e-7: error O(h^2))
    h = 1e-7
    assert (magic_formula(h, B, C, D, E) - magic_formula(-h, B, C, D, E)) / (2 * h) == pytest.approx(
        B * C * D, rel=1e-6
    )


def test_pacejka_pure_peaks_follow_load_sensitivity():
    t = pac()
    for fz in (500.0, 1000.0, 2500.0):
        mux, muy = t.mu(fz)
        k = np.linspace(0, 0.5, 50001)
        a = np.linspace(0, 0.5, 50001)
        assert np.max(t.pure_fx(k, fz)) == pytest.approx(mux * fz, rel=1e-6)
        assert np.max(t.pure_fy(a, fz)) == pytest.approx(muy * fz, rel=1e-6)
        assert mux == pytest.approx(1.6 - 0.1 * (fz - 1000) / 1000)


def test_pacejka_combined_slip_weights_reduce_forces():
    t = pac()
    fz = 1200.0
    fx0, fy0 = t.forces(0.08, 0.0, fz)
    fx, fy = t.forces(0.08, 0.06, fz)
    assert abs(fx) < abs(fx0)  # G_xa < 1 with slip angle
    fx1, fy1 = t.forces(0.0, 0.06, fz)
    assert abs(fy) < abs(fy1)  # G_yk < 1 with slip ratio
    # odd symmetry of a tyre without shifts
    fxm, fym = t.forces(-0.08, -0.06, fz)
    assert fxm == pytest.approx(-fx) and fym == pytest.approx(-fy)


def test_pacejka_casadi_equals_numpy():
    t = pac()
    k, a, z = ca.SX.sym("k"), ca.SX.sym("a"), ca.SX.sym("z")
    fx, fy = t.forces(k, a, z)
    sk, sa = t.relaxation_lengths(z)
    f = ca.Function("f", [k, a, z], [fx, fy, sk, sa])
    for kk, aa, zz in [(0.05, 0.02, 800.0), (-0.1, 0.1, 2000.0), (0.0, -0.04, 1500.0)]:
        out = [float(o) for o in f(kk, aa, zz)]
        ref = [*t.forces(kk, aa, zz), *t.relaxation_lengths(zz)]
        np.testing.assert_allclose(out, ref, rtol=1e-12)  # same arithmetic, round-off only


def test_relaxation_lengths_grow_with_load_and_lag_is_first_order():
    t = pac()
    s1 = t.relaxation_lengths(500.0)[1]
    s2 = t.relaxation_lengths(1500.0)[1]
    assert 0 < s1 < s2
    # eq. (6.9) at constant speed: x' -> x with distance constant sigma; Euler in time with small dt
    v, sigma, x = 30.0, 0.4, 0.05
    xt, dt = 0.0, 1e-5
    n = int(round(sigma / v / dt))  # one relaxation length travelled
    for _ in range(n):
        xt += dt * transient_slip_rate(xt, x, v, sigma)
    assert xt == pytest.approx(x * (1 - math.exp(-1)), rel=1e-3)  # Euler error O(dt v / sigma) ~ 1e-3


def test_friction_ellipse_potentials_and_envelope():
    t = FrictionEllipseTyre(fz0=3000.0, mu_x=1.65, mu_y=1.85, dmu_x_dfz=-5e-5, dmu_y_dfz=-5e-5)
    fz = 5000.0
    fxm, fym = t.peak_forces(fz)
    assert fxm == pytest.approx((1.65 - 5e-5 * 2000) * fz)
    assert fym == pytest.approx((1.85 - 5e-5 * 2000) * fz)
    fy = 0.6 * fym
    assert t.fx_remaining(fy, fz) == pytest.approx(fxm * math.sqrt(1 - 0.36))
    # at normalised slip 1 the slip-driven forces lie on the ellipse, in any direction
    for ang in np.linspace(0.1, 1.4, 5):
        kk = t.slip_ratio_peak * math.cos(ang)
        aa = math.atan(t.slip_angle_peak * math.sin(ang))
        fx, fy = t.forces(kk, aa, fz)
        assert t.usage(fx, fy, fz) == pytest.approx(1.0, rel=1e-9)
    k, a, z = ca.SX.sym("k"), ca.SX.sym("a"), ca.SX.sym("z")
    f = ca.Function("f", [k, a, z], list(t.forces(k, a, z)))
    np.testing.assert_allclose(
        [float(o) for o in f(0.03, 0.05, 4000.0)], t.forces(0.03, 0.05, 4000.0), rtol=1e-12
    )


def test_registry_builds_and_rejects():
    node = ConfigNode(
        {"model": "friction_ellipse", "fz0": "3 kN", "mu_x": 1.6, "mu_y": 1.8}, "car.yaml", "tyres.front"
    )
    t = TYRES.build(node)
    assert isinstance(t, FrictionEllipseTyre) and t.fz0 == 3000.0
    with pytest.raises(InputError, match="unknown tyre model 'magic'.*friction_ellipse, pacejka"):
        TYRES.build(ConfigNode({"model": "magic"}, "car.yaml", "tyres.front"))
    with pytest.raises(InputError, match="tyres.front.mu_z: unknown key"):
        TYRES.build(
            ConfigNode(
                {"model": "friction_ellipse", "fz0": 3000, "mu_x": 1.6, "mu_y": 1.8, "mu_z": 1},
                "car.yaml",
                "tyres.front",
            )
        )
    with pytest.raises(InputError, match="pDy1: missing required key"):
        TYRES.build(
            ConfigNode(
                {
                    "model": "pacejka",
                    "fz0": 1000,
                    "radius": 0.3,
                    **{k: v for k, v in COEF.items() if k != "pDy1"},
                },
                "car.yaml",
                "tyres.rear",
            )
        )


def test_pacejka_is_finite_at_zero_load_and_unchanged_above():
    # B = K / (C D) is computed with the load factored out: at fz = 0 (a lifted wheel) the forces
    # are 0, not 0/0; above, the values are those of the textbook form (rounding only)
    from pathlib import Path

    from inerter.model.vehicle.car import load_car
    cars = Path(__file__).resolve().parents[4] / "configs" / "cars"
    tyre = load_car(cars / "generic_formula.yaml")[0].tyre_front
    fx, fy = tyre.forces(np.array([0.05, 0.1]), np.array([0.05, 0.1]), np.array([0.0, 0.0]))
    assert np.all(np.isfinite(fx)) and np.all(np.isfinite(fy))
    assert np.allclose(fx, 0.0) and np.allclose(fy, 0.0)
    fz = np.array([200.0, 1000.0, 2500.0])
    alpha = np.array([0.03, 0.08, 0.15])
    d = (fz - tyre.fz0) / tyre.fz0
    muy = tyre.pDy1 + tyre.pDy2 * d
    D = muy * fz
    K = tyre.pKy1 * tyre.fz0 * np.sin(2 * np.arctan(fz / (tyre.pKy2 * tyre.fz0)))
    B = K / (tyre.pCy1 * D)
    fy_ref = D * np.sin(tyre.pCy1 * np.arctan(B * alpha))        # E = 0, no shifts (this tyre)
    np.testing.assert_allclose(tyre.pure_fy(alpha, fz), fy_ref, rtol=1e-12)


def test_peak_slip_angle_is_the_magic_formulas_closed_form_peak():
    """With E = 0 and no shifts, sin(C atan(B a)) peaks at a = tan(pi / 2C) / B, where
    B = K / (C D), K = pKy1 fz0 sin(2 atan(fz / (pKy2 fz0))), D = mu_y fz (eq. 6.7).  The grid
    (0.5 mrad) and its parabola find it to 2e-5 rad (the parabola's error is third order)."""
    coef = dict(COEF, pEy1=0.0)
    tyre = PacejkaTyre(fz0=1000.0, radius=0.26, **coef)
    fz = np.array([300.0, 1000.0, 2500.0])
    K = coef["pKy1"] * 1000.0 * np.sin(2.0 * np.arctan(fz / (coef["pKy2"] * 1000.0)))
    D = (coef["pDy1"] + coef["pDy2"] * (fz - 1000.0) / 1000.0) * fz
    B = K / (coef["pCy1"] * D)
    expected = np.tan(np.pi / (2.0 * coef["pCy1"])) / B
    np.testing.assert_allclose(peak_slip_angle(tyre, fz), expected, atol=2e-5)
    assert peak_slip_angle(tyre, 1000.0).shape == ()
    # a horizontal shift moves the two sides' peaks apart; the later one counts
    shifted = PacejkaTyre(fz0=1000.0, radius=0.26, **dict(coef, pHy1=0.01))
    assert float(peak_slip_angle(shifted, 1000.0)) == pytest.approx(expected[1] + 0.01, abs=2e-5)
    # no peak within the range: NaN, not the range's end
    assert np.isnan(peak_slip_angle(tyre, 1000.0, alpha_max=0.5 * expected[1]))


def test_peak_slip_angle_of_the_friction_ellipse_is_its_peak_parameter():
    """The ellipse tyre's slip curve peaks at tan(alpha) = slip_angle_peak (its normalised slip 1)."""
    tyre = FrictionEllipseTyre(fz0=3000.0, mu_x=1.6, mu_y=1.8, slip_angle_peak=math.radians(7.0))
    np.testing.assert_allclose(peak_slip_angle(tyre, [500.0, 4000.0]), math.atan(math.radians(7.0)),
                               atol=2e-5)


def test_combined_slip_and_relaxation_match_eq_6_8_and_6_9_as_written():
    """The tyre's algebraic forms (cos(atan z) = 1/sqrt(1+z^2), sin(2 atan x) = 2x/(1+x^2))
    against eq. (6.8)-(6.9) with the trigonometric compositions written out here."""
    coef = dict(COEF, rVy1=0.05, rVy4=3.0, rVy5=1.9, rVy6=8.0, pTx1=2.3657, pTx2=1.4112,
                pTx3=0.56626, pTy1=2.1439, pTy2=1.9829)
    t = PacejkaTyre(fz0=1000.0, radius=0.26, **coef)
    rng = np.random.default_rng(3)
    k = rng.uniform(-0.3, 0.3, 200)
    a = rng.uniform(-0.25, 0.25, 200)
    fz = rng.uniform(50.0, 4000.0, 200)
    fx0, fy0 = t.pure_fx(k, fz), t.pure_fy(a, fz)
    c = coef
    gxa = np.cos(c["rCx1"] * np.arctan(c["rBx1"] * np.cos(np.arctan(c["rBx2"] * k)) * a))
    gyk = np.cos(c["rCy1"] * np.arctan(c["rBy1"] * np.cos(np.arctan(c["rBy2"] * a)) * k))
    svyk = (t.mu(fz)[1] * fz * c["rVy1"] * np.cos(np.arctan(c["rVy4"] * a))
            * np.sin(c["rVy5"] * np.arctan(c["rVy6"] * k)))
    fx, fy = t.forces(k, a, fz)
    # the identities are exact: only round-off (a few ulp of each factor) separates the forms
    np.testing.assert_allclose(fx, gxa * fx0, rtol=1e-12, atol=1e-9)
    np.testing.assert_allclose(fy, gyk * fy0 + svyk, rtol=1e-12, atol=1e-9)
    sa = c["pTy1"] * np.sin(2.0 * np.arctan(fz / (c["pTy2"] * t.fz0))) * t.radius
    np.testing.assert_allclose(t.relaxation_lengths(fz)[1], sa, rtol=1e-12)
