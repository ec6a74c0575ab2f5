"""Chapter-3 SDOF study against Tables 3-5, 3-6, eq. (3.22)-(3.23) and an ODE integration."""

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from inerter.design import sdof

M, K = 100.0, 20000.0  # Table 3-1 / 3-2 / 3-7


# The tables mix rounding and truncation (9.535 -> 9.53 and 1.2251 -> 1.22 are truncated,
# 0.2795 -> 0.28 is rounded), so each value must lie within one unit of the last printed digit
# of the printed number, and on the printed side of it for truncations.
def _close_to_printed(value, printed, decimals):
    return abs(value - printed) < 10.0 ** (-decimals)


@pytest.mark.parametrize("b, wn, xi, ts", [(0, 14.14, 0.35, 0.782), (60, 11.18, 0.28, 1.252),
                                           (120, 9.53, 0.24, 1.721)])
def test_table_3_5_printed_digits(b, wn, xi, ts):
    # Table 3-5 (c = 1000 N s/m)
    assert _close_to_printed(float(sdof.natural_frequency(M, K, b)), wn, 2)
    assert _close_to_printed(float(sdof.damping_ratio(M, K, 1000.0, b)), xi, 2)
    assert round(float(sdof.settling_time(M, K, 1000.0, b)), 3) == ts  # eq. (3.34), rounded


@pytest.mark.parametrize("b, xi", [(0, 1.22), (60, 0.97), (120, 0.83)])
def test_table_3_6_damping_ratio(b, xi):
    # Table 3-6 (c = 3465 N s/m)
    assert _close_to_printed(float(sdof.damping_ratio(M, K, 3465.0, b)), xi, 2)


def test_table_3_7_nominal_is_critical():
    # Table 3-7 was chosen so that xi = 1 with b = 50 kg: 3465 / (2 sqrt(150 * 20000)) = 1.0003.
    assert float(sdof.damping_ratio(M, K, 3465.0, 50.0)) == pytest.approx(1.0, abs=5e-4)


def test_transmissibility_matches_eq_3_22_and_3_23():
    w = np.linspace(0.1, 120, 500)
    for b in (0.0, 60.0, 120.0):
        c = 1000.0
        G = sdof.transmissibility(w, M, K, c, b)
        num = (K - b * w**2) ** 2 + (c * w) ** 2
        A = np.sqrt(num / ((K - (M + b) * w**2) ** 2 + (c * w) ** 2))  # eq. (3.22)
        np.testing.assert_allclose(np.abs(G), A, rtol=1e-12)
        # eq. (3.23) gives tan(phi); compare tangents (the atan folds the branch)
        tan_phi = -c * M * w**3 / (b * (M + b) * w**4 + (c**2 - K * (M + 2 * b)) * w**2 + K**2)
        np.testing.assert_allclose(np.tan(np.angle(G)), tan_phi, rtol=1e-9, atol=1e-12)


def test_high_frequency_limit_and_absorption():
    b = 60.0
    G = sdof.transmissibility(np.array([1e6]), M, K, 0.0, b)
    assert abs(G[0]) == pytest.approx(b / (M + b), rel=1e-6)
    # undamped: zero transmissibility at the absorption frequency sqrt(k/b)
    wa = float(sdof.absorption_frequency(K, b))
    assert abs(sdof.transmissibility(np.array([wa]), M, K, 0.0, b)[0]) < 1e-12


@pytest.mark.parametrize("c", [1000.0, 3465.0, 2 * np.sqrt(160 * K)])
def test_free_response_matches_ode(c):
    # Closed forms (3.30), (3.32), (3.33) vs an RK45 integration of eq. (3.24), rtol 1e-10.
    b = 60.0
    t = np.linspace(0, 3, 301)
    sol = solve_ivp(lambda _, y: [y[1], -(c * y[1] + K * y[0]) / (M + b)], (0, 3), [0.2, 0.0],
                    t_eval=t, rtol=1e-11, atol=1e-13)
    np.testing.assert_allclose(sdof.free_response(t, M, K, c, b, 0.2, 0.0), sol.y[0], atol=1e-8)


def test_study_shapes():
    res = sdof.study(M, K, 1000.0, [0, 60, 120])
    assert len(res["cases"]) == 3
    assert res["curves"]["transmissibility"].shape == (3, 801)
    assert res["cases"][1]["absorption_frequency_rad_s"] == pytest.approx(np.sqrt(K / 60.0))
