"""J1-J3 kernels: modal decomposition, RMS of eq. (7.9), CoG shift of eq. (7.14), S1-S3 integrals."""

import numpy as np
import pytest

from inerter.config import ConfigNode
from inerter.errors import InputError
from inerter.objectives.criteria import cog_shift, modal, weighted_objectives, weighted_rms
from inerter.objectives.road import ISO8608_CLASSES, correlated_rms, make_road, spectrum_objectives


def test_modal_reconstructs_axle_inputs():
    a, b = 1.1, 1.5
    hf, hr = np.array([1.0 + 2j]), np.array([0.5 - 1j])
    heave, pitch = modal(hf, hr, a, b)
    # a road of heave z_h and pitch P lifts the axles by z_h + 2a/wb P and z_h - 2b/wb P
    zh, P = 0.3, 0.7
    zf, zr = zh + 2 * a / (a + b) * P, zh - 2 * b / (a + b) * P
    np.testing.assert_allclose(zh * heave + P * pitch, zf * hf + zr * hr)


def test_weighted_rms_eq_7_9():
    frf = np.array([3.0, 4j, -5.0])
    wf = np.array([1.0, 0.5, 0.0])
    assert weighted_rms(frf, wf) == pytest.approx(np.sqrt((9 + 4 + 0) / 3))


def test_cog_shift_is_the_linearised_exact_ratio():
    wf, wr, wb = 3000.0, 3500.0, 2.6
    a = wb * wr / (wf + wr)
    dF, dR = 12.0, -7.0  # small dynamic loads [N]
    exact = (1 - (wf + dF) / (wf + wr + dF + dR)) * wb - a  # eq. (7.14) with eq. (4.23)
    assert cog_shift(dF, dR, wf, wr, wb) == pytest.approx(exact, rel=5e-3)  # first order in dF/W


def test_weighted_objectives_shapes_and_axle_weights():
    n = 5
    rng = np.random.default_rng(0)
    frf = {
        k: (rng.standard_normal((2, n)) + 1j, rng.standard_normal((2, n)))
        for k in ("cpl_front", "cpl_rear", "rh_front", "rh_rear")
    }
    wh = np.full(n, 0.6)
    J = weighted_objectives(frf, wh, 1 - wh, a=1.2, b=1.3, w_front=3000, w_rear=3200)
    assert J.shape == (2, 3) and np.all(J > 0)
    J_front = weighted_objectives(
        frf, wh, 1 - wh, a=1.2, b=1.3, w_front=3000, w_rear=3200, q_front=1.0, q_rear=0.0
    )
    heave, pitch = modal(*frf["cpl_front"], 1.2, 1.3)
    np.testing.assert_allclose(J_front[:, 0], weighted_rms(heave, wh) + weighted_rms(pitch, 1 - wh))


def test_correlated_rms_closed_form():
    # H_F = H_R = 1 (the road itself at each axle, summed) on white PSD G0 over [f1, f2]:
    # sigma^2 = G0 * integral (2 + 2 cos(2 pi f tau)) df
    f = np.linspace(0.5, 20.0, 20001)
    G0, tau = 1e-6, 0.04
    s = correlated_rms(np.ones_like(f), np.ones_like(f), f, np.full_like(f, G0), tau)
    exact = G0 * (
        2 * (f[-1] - f[0])
        + (np.sin(2 * np.pi * f[-1] * tau) - np.sin(2 * np.pi * f[0] * tau)) / (np.pi * tau)
    )
    assert s == pytest.approx(np.sqrt(exact), rel=1e-7)  # trapezoid error O(df^2)


def test_iso8608_psd_and_classes():
    road = make_road(ConfigNode({"kind": "iso8608", "class": "C"}))
    assert ISO8608_CLASSES["C"] == pytest.approx(256e-6)  # ISO 8608 class C geometric mean
    V = 50.0
    # G(f) = G_d(n0) (f / (V n0))^-2 / V
    assert road.psd(np.array([5.0]), V)[0] == pytest.approx(256e-6 * (5.0 / (V * 0.1)) ** -2 / V)
    with pytest.raises(InputError, match="kind"):
        make_road(ConfigNode({"kind": "cobbles"}))
    with pytest.raises(InputError, match="colour"):
        make_road(ConfigNode({"kind": "iso8608", "class": "B", "colour": 1}))


def test_power_law_eq_4_10():
    road = make_road(ConfigNode({"kind": "power_law", "gf0": 2e-5, "n": 2.5}))
    assert road.psd(np.array([2.0]), 30.0)[0] == pytest.approx(2e-5 * 2.0**-2.5)


def test_spectrum_objectives_positive():
    f = np.linspace(0.5, 25, 300)
    rng = np.random.default_rng(1)
    frf = {
        k: (rng.standard_normal(300) + 1j, rng.standard_normal(300))
        for k in ("cpl_front", "cpl_rear", "rh_front", "rh_rear")
    }
    S = spectrum_objectives(frf, f, np.full(300, 1e-6), speed=40, a=1.2, b=1.3, w_front=3e3, w_rear=3.2e3)
    assert S.shape == (3,) and np.all(S > 0)
