"""Estimation kernels against closed forms: describing function of eq. (5.7)-(5.8), tyre fits,
lift-off detection with eq. (4.12), eq. (4.23) linearisation, rigid-body apparent inertia."""

import numpy as np
import pytest

from inerter.solver.estimation.derived import body_moments, dynamic_weight_distribution
from inerter.solver.estimation.inertia import apparent_inertia
from inerter.solver.estimation.liftoff import detect_liftoff
from inerter.solver.estimation.tyre_fit import describing_exponential, fit_exponential_tyre, fit_linear_tyre


def test_describing_function_equals_first_fourier_harmonic():
    # first harmonic of F = (a e^{-b|x|} + k0) x over one cycle by a 4096-point FFT; the
    # 48-node Gauss rule is exact to ~1e-10 for these smooth integrands
    k0, a, b = 195000.0, 171000.0, 1250.0
    th = np.linspace(0, 2 * np.pi, 4096, endpoint=False)
    for X in (1e-4, 8e-4, 3e-3):
        x = X * np.sin(th)
        F = (a * np.exp(-b * np.abs(x)) + k0) * x
        b1 = 2 * np.mean(F * np.sin(th))
        assert describing_exponential(X, k0, a, b) == pytest.approx(b1 / X, rel=1e-9)


def test_exponential_fit_recovers_law_from_describing_data():
    rng = np.random.default_rng(2)
    X = np.geomspace(5e-5, 5e-3, 150)
    V = np.geomspace(2e-3, 0.2, 150)
    k = describing_exponential(X, 195000, 171000, 1250) * (1 + 0.005 * rng.standard_normal(X.size))
    c = describing_exponential(V, 200, 3850, 45) * (1 + 0.005 * rng.standard_normal(V.size))
    r = fit_exponential_tyre(X, k, np.ones(X.size), V, c, np.ones(V.size))
    for name, truth in (("k_t0", 195000), ("a", 171000), ("b", 1250), ("c_t0", 200), ("d", 3850), ("n", 45)):
        # 0.5 % noise on 150 points spread over two decades: each parameter to 3 %
        assert r["values"][name] == pytest.approx(truth, rel=0.03), name
        assert abs(r["values"][name] - truth) < 4 * r["stderr"][name] + 1e-9 * truth


def test_linear_tyre_fit_is_the_weighted_mean():
    r = fit_linear_tyre(None, [1.0, 2.0, 3.0], [1, 1, 2], None, [10.0, 20.0, 30.0], [1, 1, 1])
    assert r["values"]["k_t"] == pytest.approx(9 / 4) and r["values"]["c_t"] == pytest.approx(20.0)


def test_liftoff_detected_with_the_sweep_frequency_of_eq_4_12():
    t = np.linspace(0, 60, 6001)
    W = np.array([1500.0, 1500.0, 1600.0, 1600.0])
    load = np.tile(W[:, None], (1, t.size))
    hit = (t > 30) & (t < 32)
    load[2, hit] = 50.0  # RL drops to 3 % of static
    out = detect_liftoff(load, W, t, 0.5, 40.0, 60.0)
    k = 80 ** (1 / 60)
    assert out["lifted"] and out["corners"] == ["RL"]
    assert out["freq_range_hz"][0] == pytest.approx(0.5 * k**30.01, rel=1e-3)
    assert not detect_liftoff(load * 0 + W[:, None] * 0.5, W, t, 0.5, 40.0, 60.0)["lifted"]


def test_dynamic_weight_distribution_is_the_linearised_eq_4_23():
    WF, WR, dF, dR = 1500.0, 1600.0, 3.0, -2.0
    exact = 100 * (WF + dF) / (WF + WR + dF + dR) - 100 * WF / (WF + WR)
    assert dynamic_weight_distribution(dF, dR, WF, WR) == pytest.approx(exact, rel=1e-2)


def test_apparent_inertia_of_a_rigid_body_is_exact():
    a, b, tf, tr, m, jp, jr = 0.77, 0.8, 1.32, 1.21, 250.0, 30.5, 28.0
    l = np.array([a, a, -b, -b])
    y = np.array([tf / 2, -tf / 2, tr / 2, -tr / 2])
    z2, th2, ph2 = 0.3, 1.7, -0.9  # heave, pitch (nose down), roll accelerations
    acc = (z2 - l * th2 + y * ph2)[:, None] * np.ones((4, 3))
    # forces producing exactly these accelerations: least-norm split of (m z, J th, J ph)
    A = np.stack([np.ones(4), -l, y])
    F = np.linalg.lstsq(A, np.array([m * z2, jp * th2, jr * ph2]), rcond=None)[0][:, None] * np.ones((4, 3))
    assert body_moments(F, a, b, tf, tr)["pitch"] == pytest.approx(np.full(3, jp * th2))
    for mode, ref in (("heave", m), ("pitch", jp), ("roll", jr)):
        got = apparent_inertia(F, acc, mode, a=a, b=b, track_front=tf, track_rear=tr)
        assert np.allclose(got, ref)
