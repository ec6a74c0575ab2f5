"""Modal weighting functions, eq. (7.5)-(7.8): closed form vs the thesis' IWN FFT route."""

import numpy as np

from inerter.objectives.weighting import iwn_modal_weights, modal_weights


def test_closed_form_limits():
    a, b, V = 1.2, 1.365, 70.0  # fig. 7-5: wb = 2.565 m at 70 m/s
    w = 2 * np.pi * np.array([1e-6, V / (2 * (a + b))])
    h, p = modal_weights(w, V, a, b)
    np.testing.assert_allclose(h + p, 1.0)
    assert h[0] > 0.999999  # slow undulations lift both axles: pure heave
    # at f = V / (2 wb) the rear is in antiphase: |Z_h| = |b - a| / wb, |P| = 1
    np.testing.assert_allclose(h[1], (abs(b - a) / (a + b)) / (abs(b - a) / (a + b) + 1.0), rtol=1e-12)


def test_iwn_fft_agrees_with_closed_form():
    a, b, V = 1.2, 1.365, 70.0
    f, h_fft, p_fft = iwn_modal_weights(V, a, b, length=6000.0, dx=0.02, seed=3)
    h, p = modal_weights(2 * np.pi * f, V, a, b)
    # Hann-windowed FFT of one 6 km realisation, 0.5 Hz bands: measured scatter 0.002 median,
    # 0.012 max (near the 27 Hz pitch notch, where the weight changes fastest); bounds x2.
    assert np.max(np.abs(h_fft - h)) < 0.025
    assert np.median(np.abs(h_fft - h)) < 0.005
    np.testing.assert_allclose(h_fft + p_fft, 1.0)
