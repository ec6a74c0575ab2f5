"""The road-to-load response estimate of a lap (fig. 6-33) against a known two-mode system."""

from __future__ import annotations

import numpy as np
from scipy import signal

from inerter.solver.ocp.lap_spectrum import load_response, peak_frequency


def test_response_peaks_at_the_modes_of_a_known_system_from_irregular_samples():
    # a load that responds to the road (band-limited to 30 Hz) through two lightly damped modes at
    # 3 and 15 Hz; the samples are irregular in time (a lap sampled in distance at a varying speed)
    rng = np.random.default_rng(3)
    fs = 1000.0
    t = np.arange(0.0, 120.0, 1.0 / fs)
    z = signal.lfilter(*signal.butter(4, 30.0, fs=fs), rng.standard_normal(t.size)) * 1e-3
    sys = None
    for f0, zeta, g in ((3.0, 0.15, 4e5), (15.0, 0.1, 6e5)):
        w0 = 2 * np.pi * f0
        s_ = signal.TransferFunction([g * w0 ** 2], [1.0, 2 * zeta * w0, w0 ** 2])
        sys = s_ if sys is None else signal.TransferFunction(
            np.polyadd(np.polymul(sys.num, s_.den), np.polymul(s_.num, sys.den)),
            np.polymul(sys.den, s_.den))
    _, load, _ = signal.lsim(sys, z, t)
    keep = np.sort(rng.choice(t.size, size=t.size // 5, replace=False))   # irregular sampling
    f, h, psd = load_response(t[keep], z[keep], load[keep] + 3000.0)
    # Welch resolution 200 Hz / 2048 = 0.1 Hz; resampling and the peaks' damping: within 0.4 Hz
    assert abs(peak_frequency(f, h, (1.5, 6.0)) - 3.0) < 0.4
    assert abs(peak_frequency(f, h, (8.0, 30.0)) - 15.0) < 0.4
    # the static mean load does not enter (means removed); the PSD is positive
    assert np.all(psd[1:] > 0)
    # between the modes the gain matches the system's |H| to 15 %: H1 is biased low by noise on
    # the input, and the linear resampling of a road with content near the mean sampling rate is
    # such noise (a 45 Hz road gave -15 %; the MLOA's road is averaged over the tyre contact)
    w, H = signal.freqresp(sys, 2 * np.pi * np.array([8.0]))
    i = np.argmin(abs(f - 8.0))
    assert abs(h[i] / abs(H[0]) - 1.0) < 0.15


def test_peak_frequency_is_nan_without_data_in_the_band():
    f = np.linspace(0, 10, 11)
    assert np.isnan(peak_frequency(f, np.full_like(f, np.nan), (2, 4)))


def test_a_response_still_rising_at_the_band_edge_has_no_peak_there():
    f = np.linspace(0.0, 20.0, 201)
    h = 1.0 + f ** 2 + 50.0 * np.exp(-((f - 3.0) / 0.5) ** 2)     # a body bump on a rising gain
    assert abs(peak_frequency(f, h, (1.0, 8.0)) - 3.0) < 0.15     # not 8 Hz, the band's largest
    assert np.isnan(peak_frequency(f, 1.0 + f ** 2, (1.0, 8.0)))   # no bump: no mode
    assert np.isnan(peak_frequency(f, 1.0 + f ** 2, (1.0, 20.0)))  # nor at the grid's end
    # an H1's wiggles (5 %) on a rising slope are not a mode; a 2x bump over them is
    wiggly = (1.0 + f ** 2) * (1.0 + 0.05 * np.sin(7.0 * f))
    assert np.isnan(peak_frequency(f, wiggly, (1.0, 8.0)))
    bump = wiggly * (1.0 + 3.0 * np.exp(-((f - 4.0) / 0.4) ** 2))
    assert abs(peak_frequency(f, bump, (1.0, 8.0)) - 4.0) < 0.3
