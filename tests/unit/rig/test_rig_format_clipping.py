"""The clipped-channel test of the rig reader: fires on flat tops, never on clean sweeps."""

from __future__ import annotations

import functools

import numpy as np
import pytest
from scipy import signal

from inerter.rig.format import detect_clipping
from inerter.solver.estimation.frf import cpv_sweep


@functools.cache
def _responses(fs: float, f0: float, f1: float, duration: float) -> dict[str, np.ndarray]:
    """Sweep displacement, velocity, acceleration and two SDOF responses (body-like, hub-like)."""
    sw = cpv_sweep(f0, f1, duration, 0.02, fs)
    out = {"disp": sw.displacement, "vel": sw.velocity, "acc": sw.acceleration}
    for name, fn, z in (("body", 1.8, 0.1), ("hub", 13.0, 0.3)):
        w = 2 * np.pi * fn
        out[name] = signal.lsim(([2 * z * w, w * w], [1, 2 * z * w, w * w]), sw.acceleration, sw.t)[1]
    return out


CLEAN = [(200.0, 0.5, 40.0, 60.0), (1000.0, 0.1, 30.0, 30.0), (512.0, 1.0, 50.0, 20.0)]


@pytest.mark.parametrize("fs,f0,f1,duration", CLEAN)
def test_clean_sweeps_are_not_flagged(fs, f0, f1, duration):
    rng = np.random.default_rng(3)
    for name, x in _responses(fs, f0, f1, duration).items():
        span = np.ptp(x)
        variants = {
            "exact": x,
            "noisy": x + 1e-3 * span * rng.standard_normal(x.size),
            "offset": x + 50 * span,                                   # static load + dynamics
            "adc16": np.round(x / span * 65535) * span / 65535,          # 16-bit converter
            "adc12": np.round(x / span * 4095) * span / 4095,            # 12-bit converter
            "float32": x.astype(np.float32).astype(float),
        }
        for kind, v in variants.items():
            assert detect_clipping(v) is None, (name, kind)


@pytest.mark.parametrize("fs,f0,f1,duration", CLEAN)
@pytest.mark.parametrize("side", ["max", "min"])
def test_saturated_channels_are_flagged(fs, f0, f1, duration, side):
    rng = np.random.default_rng(4)
    for name, x in _responses(fs, f0, f1, duration).items():
        # 5 % of the range saturated: a rail the signal sits on, plus noise before the converter
        x = x + 1e-4 * np.ptp(x) * rng.standard_normal(x.size)
        if side == "max":
            y = np.minimum(x, x.max() - 0.05 * np.ptp(x))
        else:
            y = np.maximum(x, x.min() + 0.05 * np.ptp(x))
        assert detect_clipping(y) == side, name


def test_one_clipped_peak_is_enough():
    """Only the largest low-frequency peak of the displacement reaches the rail (1.5 % clipped)."""
    x = _responses(200.0, 0.5, 40.0, 60.0)["disp"]
    y = np.minimum(x, 0.985 * x.max())
    assert detect_clipping(y) == "max"


def test_constant_channel():
    assert detect_clipping(np.full(1000, 3.2)) == "constant"
