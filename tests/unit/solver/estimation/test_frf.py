"""Whole-record FRF estimation and the CPV sweep (eq. 4.12) against closed forms."""

from __future__ import annotations

import numpy as np
import pytest
from scipy import signal

from inerter.errors import InputError
from inerter.rig.format import CHANNELS, RigRun
from inerter.solver.estimation.frf import cpv_sweep, frequency_grid, frf_whole_record, run_frfs, swept_band

FS = 200.0
F0, F1, T = 0.5, 40.0, 60.0     # the thesis's sweep: 0.5 -> 40 Hz in 60 s (section 4.5.3)


# -- the sweep -----------------------------------------------------------------------------
def test_cpv_sweep_frequency_rate_and_constant_peak_velocity():
    sw = cpv_sweep(F0, F1, T, 0.02, 1000.0)
    assert sw.rate == pytest.approx((F1 / F0) ** (1 / T), rel=1e-12)
    np.testing.assert_allclose(sw.frequency, F0 * sw.rate ** sw.t, rtol=1e-12)   # eq. (4.12)
    # zero crossings of x in [t1, t2] = 2 * integral f dt = 2 f0 (k^t2 - k^t1) / ln k (+-1 crossing)
    t1, t2 = 10.0, 50.0
    m = (sw.t >= t1) & (sw.t < t2)
    crossings = np.count_nonzero(np.diff(np.signbit(sw.displacement[m])))
    expected = 2 * F0 * (sw.rate ** t2 - sw.rate ** t1) / np.log(sw.rate)
    assert abs(crossings - expected) <= 1
    # constant peak velocity 2 pi f0 a: the envelope sqrt(w0^2 + (ln k)^2 k^-2t) a differs from
    # w0 a by < 0.3 % for this sweep ((ln k / w0)^2 / 2 = 1e-3 / 2 at t = 0)
    v_peak = 2 * np.pi * F0 * 0.02
    for a, b in ((0, 5), (25, 30), (55, 60)):
        seg = (sw.t >= a) & (sw.t < b)
        assert np.abs(sw.velocity[seg]).max() == pytest.approx(v_peak, rel=3e-3)
    # displacement amplitude a k^-t (= a f0 / f): the first peak, at t ~ 1 / (4 f0), is a k^-0.5
    assert np.abs(sw.displacement).max() == pytest.approx(0.02 * sw.rate ** -0.5, rel=1e-3)


def test_cpv_sweep_derivatives_are_consistent():
    sw = cpv_sweep(F0, F1, 20.0, 0.02, 5000.0)
    dt = sw.t[1]
    # central differences are second order: error ~ (w dt)^2 / 6 ~ 4e-4 at 12.7 Hz (20 s sweep end)
    np.testing.assert_allclose(np.gradient(sw.displacement, dt)[1:-1], sw.velocity[1:-1],
                               atol=1e-3 * np.abs(sw.velocity).max())
    np.testing.assert_allclose(np.gradient(sw.velocity, dt)[1:-1], sw.acceleration[1:-1],
                               atol=1e-3 * np.abs(sw.acceleration).max())


# -- exactness on simulated linear systems -----------------------------------------------------
def _quarter_car():
    """2-DOF quarter car (SI): body acc, hub acc, dynamic tyre force, suspension travel from road x."""
    ms, mu, ks, cs, kt = 150.0, 15.0, 30e3, 1500.0, 150e3
    A = np.array([[0, 1, 0, 0], [-ks / ms, -cs / ms, ks / ms, cs / ms], [0, 0, 0, 1],
                  [ks / mu, cs / mu, -(ks + kt) / mu, -cs / mu]])
    B = np.array([[0], [0], [0], [kt / mu]])
    C = np.vstack([A[1], A[3], [0, 0, -kt, 0], [-1, 0, 1, 0]])
    D = np.array([[0], [kt / mu], [kt], [0]])
    return signal.StateSpace(A, B, C, D)


def _foh_frf(sys, f, fs):
    """The exact FRF of lsim's sampled data: lsim holds the input linear between samples (FOH)."""
    Ad, Bd, Cd, Dd, _ = signal.cont2discrete((sys.A, sys.B, sys.C, sys.D), 1 / fs, method="foh")
    n = Ad.shape[0]
    return np.stack([(Cd @ np.linalg.solve(z * np.eye(n) - Ad, Bd) + Dd)[:, 0]
                     for z in np.exp(2j * np.pi * f / fs)], axis=-1)


@pytest.fixture(scope="module")
def quarter_car_record():
    sys = _quarter_car()
    sw = cpv_sweep(F0, F1, T, 0.02, FS)
    x = np.concatenate([sw.displacement, np.zeros(int(2 * FS))])      # post back at rest for 2 s
    y = signal.lsim(sys, x, np.arange(x.size) / FS)[1].T
    return sys, x, y


@pytest.mark.parametrize("tail", [True, False], ids=["rest-tail", "cut-at-sweep-end"])
def test_exact_on_noise_free_quarter_car(quarter_car_record, tail):
    sys, x, y = quarter_car_record
    n = x.size if tail else int(T * FS)
    frf = frf_whole_record(x[:n], y[:, :n], FS, swept_band(F0, F1))
    ref = _foh_frf(sys, frf.freq, FS)
    ratio = frf.H / ref
    # the spec: < 0.5 % in magnitude and < 0.5 deg in phase over the band interior.  A record cut
    # while the rig still moves at 40 Hz leaks its end step into the lowest bins, where the hub
    # acceleration FRF is 1000x smaller than at the sweep end: up to ~0.75 % and 0.6 deg there,
    # so 1 % and 1 deg for that case.
    assert np.abs(np.abs(ratio) - 1).max() < (5e-3 if tail else 1e-2)
    assert np.degrees(np.abs(np.angle(ratio))).max() < (0.5 if tail else 1.0)
    if tail:   # rig at rest at both ends: Y = H X holds bin by bin, measured ~1e-7 (rounding)
        assert np.abs(ratio - 1).max() < 1e-5
    assert frf.coherence.min() > 0.999          # noise-free and linear: coherence ~ 1


def test_exact_against_sdof_closed_form():
    """SDOF base excitation, transmissibility (c s + k) / (m s^2 + c s + k), simulated at 10x the
    export rate so the continuous closed form applies (lsim's input hold error ~ (pi f / fs)^2 / 3
    < 1e-4 at 40 Hz), then decimated to 200 Hz as a rig would record it."""
    m, k, c = 150.0, 2.5e4, 1.2e3          # body mode 2.05 Hz, zeta 0.31
    up = 10
    sw = cpv_sweep(F0, F1, T, 0.02, FS * up)
    x = np.concatenate([sw.displacement, np.zeros(2 * int(FS) * up)])
    y = signal.lsim(([c, k], [m, c, k]), x, np.arange(x.size) / (FS * up))[1]
    frf = frf_whole_record(x[::up], y[::up], FS, swept_band(F0, F1))
    s = 2j * np.pi * frf.freq            # measured: 0.1 % and 0.06 deg (simulation, not estimator)
    ratio = frf.H / ((c * s + k) / (m * s * s + c * s + k))
    assert np.abs(np.abs(ratio) - 1).max() < 5e-3
    assert np.degrees(np.abs(np.angle(ratio))).max() < 0.5


def test_welch_short_segments_are_biased_where_whole_record_is_not(quarter_car_record):
    """Why a whole-record estimator: Welch's H1 with 5 s segments misses ~7 % at 1 Hz on this sweep."""
    sys, x, y = quarter_car_record
    f, pxy = signal.csd(x, y[0], FS, nperseg=1000)
    _, pxx = signal.welch(x, FS, nperseg=1000)
    at = np.argmin(np.abs(f - 1.0))
    welch_err = abs(abs(pxy[at] / pxx[at]) / abs(_foh_frf(sys, f[at:at + 1], FS)[0, 0]) - 1)
    ours = frf_whole_record(x, y[0], FS, (0.9, 1.1))
    ours_err = np.abs(np.abs(ours.H / _foh_frf(sys, ours.freq, FS)[0]) - 1).max()
    assert welch_err > 0.03 and ours_err < 5e-3, (welch_err, ours_err)


# -- noise, small amplitude ratios, coherence ---------------------------------------------------
def test_phase_right_at_amplitude_ratio_one_in_a_thousand_with_noise():
    """Thesis 5.5.1: peak timing gave wrong phases below ~10 % amplitude ratio.  Here an output
    1e-3 x a 2-pole response of the pad acceleration, plus noise of 10 % of its own RMS."""
    rng = np.random.default_rng(7)
    sw = cpv_sweep(F0, F1, T, 0.02, FS)
    w, z = 2 * np.pi * 11.0, 0.4
    sys = signal.StateSpace(*signal.tf2ss([1e-3 * w * w], [1, 2 * z * w, w * w]))
    acc = np.concatenate([sw.acceleration, np.zeros(int(2 * FS))])
    y0 = signal.lsim(sys, acc, np.arange(acc.size) / FS)[1]
    y = y0 + 0.1 * np.std(y0) * rng.standard_normal(y0.size)
    frf = frf_whole_record(acc + 0.01 * rng.standard_normal(acc.size), y, FS, swept_band(F0, F1))
    ref = _foh_frf(sys, frf.freq, FS)[0]
    assert np.abs(ref).max() < 1.5e-3            # amplitude ratio 1e-3 (1.35e-3 at the peak)
    err = np.degrees(np.abs(np.angle(frf.H / ref)))
    # errors are statistical and the standard error says how large: within 4 std everywhere
    # (a Gaussian error exceeds 4 std with probability 3e-4 per point; 74 points, fixed seed)
    assert np.all(np.abs(frf.H - ref) < 4 * frf.std)
    # no phase jumps anywhere; where the sweep's energy gives coherence > 0.98 (4-25 Hz, the
    # 10-12 Hz band of the thesis's wrong phases included) the phase error is a fraction of a
    # degree (median) and below 2 deg (the 4 std bound there is ~2.5 deg at 4 Hz)
    assert err.max() < 20.0
    mid = (frf.freq > 4) & (frf.freq < 25)
    assert frf.coherence[mid].min() > 0.98
    assert np.median(err[mid]) < 0.5 and err[mid].max() < 2.0


def test_coherence_tracks_signal_to_noise(quarter_car_record):
    """gamma^2 estimates S / (S + N) per band: compare with the known noise-free spectra."""
    sys, x, y = quarter_car_record
    rng = np.random.default_rng(11)
    y0 = y[3]                                              # suspension travel
    sigma = 0.5 * np.std(y0)
    frf = frf_whole_record(x, y0 + sigma * rng.standard_normal(y0.size), FS, swept_band(F0, F1))
    f = np.fft.rfftfreq(x.size, 1 / FS)
    S = np.abs(np.fft.rfft(y0 - y0.mean())) ** 2
    N = sigma ** 2 * x.size                               # white noise: flat DFT power
    theory = np.interp(frf.freq, f, np.convolve(S / (S + N), np.ones(9) / 9, "same"))
    assert frf.coherence.min() < 0.5 < frf.coherence.max()     # the test spans good and bad bands
    # per-band estimate from 9+ bins: sampling spread ~0.1 where g2 ~ 0.5, far less near 0 and 1
    assert np.median(np.abs(frf.coherence - theory)) < 0.03
    assert np.abs(frf.coherence - theory).max() < 0.25
    unrelated = frf_whole_record(x, rng.standard_normal(x.size), FS, swept_band(F0, F1))
    assert np.median(unrelated.coherence) < 0.2


def test_batch_over_outputs_equals_one_by_one(quarter_car_record):
    _, x, y = quarter_car_record
    batch = frf_whole_record(x, y, FS, (1.0, 20.0))
    for i in range(y.shape[0]):
        one = frf_whole_record(x, y[i], FS, (1.0, 20.0))
        np.testing.assert_allclose(batch.H[i], one.H, rtol=1e-10)
        np.testing.assert_allclose(batch.coherence[i], one.coherence, rtol=1e-10, atol=1e-12)


def test_grid_and_band_limits():
    g = frequency_grid(0.5, 40.0, 40)
    assert g[0] == pytest.approx(0.5) and g[-1] == pytest.approx(40.0)
    np.testing.assert_allclose(np.diff(np.log10(g)), np.log10(80) / (g.size - 1))
    x = np.random.default_rng(0).standard_normal(2000)
    with pytest.raises(ValueError, match="outside what a 10 s record"):
        frf_whole_record(x, x, FS, (0.2, 40.0))            # 0.1 Hz bins cannot resolve 0.2 Hz
    with pytest.raises(ValueError, match="outside"):
        frf_whole_record(x, x, FS, (1.0, 99.9))


def test_run_frfs_per_corner_against_own_post(quarter_car_record):
    sys, x, y = quarter_car_record
    signs = np.array([1.0, 1.0, -1.0, -1.0])                     # a pitch run
    sig = {q: np.outer(signs, x) for q in CHANNELS}
    sig["body_acc"] = np.outer(signs, y[0])
    sig["strut_disp"] = np.outer(signs * 0.6, -y[3])            # IR 1/0.6, compression positive
    run = RigRun(mode="pitch", amplitude_m=0.02, f_start_hz=F0, f_end_hz=F1, duration_s=T, setup="a",
                 signals=sig)
    frfs = run_frfs(run, FS, outputs=("body_acc", "strut_disp"))
    ref = _foh_frf(sys, frfs["body_acc"].freq, FS)
    assert frfs["body_acc"].H.shape == (4, frfs["body_acc"].freq.size)
    for c in range(4):        # the post's sign cancels: every corner sees the same FRF
        np.testing.assert_allclose(frfs["body_acc"].H[c], ref[0], rtol=5e-3)
        np.testing.assert_allclose(frfs["strut_disp"].H[c], -0.6 * ref[3], rtol=5e-3)
    short = RigRun(mode="heave", amplitude_m=0.02, f_start_hz=0.05, f_end_hz=F1, duration_s=T, setup="a",
                   signals={q: v[:, :2000] for q, v in sig.items()})
    with pytest.raises(InputError, match="outside what a 10 s record"):
        run_frfs(short, FS)


def test_run_frfs_extra_records_estimated_in_the_same_pass(quarter_car_record):
    _, x, y = quarter_car_record
    signs = np.array([1.0, -1.0, 1.0, -1.0])                     # a roll run
    sig = {q: np.outer(signs, x) for q in CHANNELS}
    sig["body_acc"] = np.outer(signs, y[0])
    run = RigRun(mode="roll", amplitude_m=0.02, f_start_hz=F0, f_end_hz=F1, duration_s=T, setup="a",
                 signals=sig)
    frfs = run_frfs(run, FS, outputs=("body_acc",), extra={"twice_body": 2.0 * sig["body_acc"]})
    assert set(frfs) == {"body_acc", "twice_body"}
    # linear in the output record: exactly twice the channel's FRF (rounding only)
    np.testing.assert_allclose(frfs["twice_body"].H, 2.0 * frfs["body_acc"].H, rtol=1e-12)
