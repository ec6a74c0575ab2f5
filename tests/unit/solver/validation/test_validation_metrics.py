"""Eq. (5.11)/(5.12) kernels: closed forms."""

import numpy as np
import pytest

from inerter.solver.validation.metrics import acceleration_error, channel_error, force_error


def test_acceleration_error_closed_form():
    # |2 - 1| / |4| = 25 % at every point; complex values enter through |.| only
    assert acceleration_error([2.0, 2j], [1.0, 1j], [4.0, -4.0]) == pytest.approx(25.0, rel=1e-12)


def test_force_error_uses_run_amplitude_and_static_weight():
    # 10 N/m difference x 0.01 m input = 0.1 N over W0 g = 100 N -> 0.1 %
    assert force_error([20.0], [10.0], [0.01], 100.0) == pytest.approx(0.1, rel=1e-12)


def test_channel_error_band_mask_and_empty_band():
    h_exp = np.ones((4, 3), complex)
    h_sim = np.array([[1, 1, 2]] * 4, complex)
    kw = {
        "h_pad_acc": np.ones((4, 3)),
        "h_act": np.ones((4, 3)),
        "x_input": np.ones(3),
        "static_load": np.ones(4),
    }
    full = channel_error("body_acc", h_exp, h_sim, None, **kw)
    assert full == pytest.approx(np.full(4, 100 / 3))
    assert channel_error("body_acc", h_exp, h_sim, np.array([True, True, False]), **kw) == pytest.approx(
        np.zeros(4)
    )
    assert np.all(np.isnan(channel_error("pad_load", h_exp, h_sim, np.zeros(3, bool), **kw)))
