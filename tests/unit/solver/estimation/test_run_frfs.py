"""Per-run FRFs of estimate (inerter.solver.estimation.run_frfs): own-post references per corner,
FL-post phasing for the corner-combining quantities, independent-point counting."""

from __future__ import annotations

import numpy as np
import pytest
from scipy import signal

from inerter.rig.format import RigRun
from inerter.solver.estimation.frf import cpv_sweep
from inerter.solver.estimation.run_frfs import run_frfs

FS = 200.0
F0, F1, T = 0.3, 30.0, 20.0
MS, MU, KS, CS, KT = 150.0, 15.0, 30e3, 1500.0, 150e3   # quarter car [kg, kg, N/m, N s/m, N/m]
SIGNS = np.array([1.0, 1.0, -1.0, -1.0])                # a pitch run (rear posts in antiphase)


def _corner(x: np.ndarray) -> dict:
    """Channels of a linear quarter car on a post moving x(t) [m] (pad load: static + tyre force)."""
    A = np.array([[0, 1, 0, 0], [-KS / MS, -CS / MS, KS / MS, CS / MS], [0, 0, 0, 1],
                  [KS / MU, CS / MU, -(KS + KT) / MU, -CS / MU]])
    B = np.array([[0], [0], [0], [KT / MU]])
    C = np.vstack([A[1], A[3], [0, 0, -KT, 0], [-1, 0, 1, 0]])
    D = np.array([[0], [KT / MU], [KT], [0]])
    y = signal.lsim(signal.StateSpace(A, B, C, D), x, np.arange(x.size) / FS)[1].T
    pad_acc = np.gradient(np.gradient(x, 1 / FS), 1 / FS)
    return {"actuator_disp": x, "pad_acc": pad_acc, "pad_load": 1600.0 + y[2], "body_acc": y[0],
            "hub_acc": y[1], "strut_disp": y[3]}


def _run(fl_tracking_error: float) -> RigRun:
    sw = cpv_sweep(F0, F1, T, 0.01, FS)
    x = np.concatenate([sw.displacement, np.zeros(int(2 * FS))])       # post back at rest for 2 s
    err = signal.lfilter(*signal.butter(2, 10.0, fs=FS), np.random.default_rng(3).standard_normal(x.size))
    err *= signal.windows.tukey(x.size, 0.2)               # the post starts and ends at rest
    posts = SIGNS[:, None] * x
    posts[0] = posts[0] + fl_tracking_error * np.std(x) * err / np.std(err)   # FL post tracks badly
    per_corner = [_corner(p) for p in posts]
    sig = {q: np.stack([c[q] for c in per_corner]) for q in per_corner[0]}
    return RigRun(mode="pitch", amplitude_m=0.01, f_start_hz=F0, f_end_hz=F1, duration_s=T, setup="a",
                  signals=sig)


def _frfs(run: RigRun):
    return run_frfs("r", run, FS, np.full(4, MU), np.ones(4), np.full(4, 1600.0), (0.1, 100.0))


@pytest.fixture(scope="module")
def clean_and_fl_error():
    return _frfs(_run(0.0)), _frfs(_run(0.3))


def test_run_frfs_corner_quantities_use_own_post_not_fl(clean_and_fl_error):
    clean, noisy = clean_and_fl_error
    for fr in (clean, noisy):
        # antiphase corners: RL, RR see exactly FR's data negated, so against their own posts the
        # derived FRFs are the same numbers (the estimator is linear); against FL they flipped sign
        for q in ("x_tyre", "k_tyre", "k_wheel", "x_wheel"):
            fr_corner = np.broadcast_to(fr.derived[q][1], (2, fr.freq.size))
            np.testing.assert_allclose(fr.derived[q][2:], fr_corner, rtol=1e-9)
        # the FL post's own record is as linear as the others: its corner FRFs agree with FR's within
        # the estimator's noise-free accuracy (< 0.5 %, test_frf), tracking error or not.  k_t is a
        # ratio over the small difference x_tyre = x_post - x_hub, ill-conditioned where the tyre
        # barely deflects (< 0.05 per m of post below ~1.2 Hz): compared from 1.5 Hz up
        x_t = fr.derived["x_tyre"]
        np.testing.assert_allclose(x_t[0], x_t[1], atol=5e-3 * np.abs(x_t[1]).max())
        hi = fr.freq >= 1.5
        np.testing.assert_allclose(fr.derived["k_t"][0][hi], fr.derived["k_t"][1][hi], rtol=5e-3)
        assert fr.coherence["pad_load"].min() > 0.999            # noise-free and linear per own post
    # the FL tracking error does not leak into the other corners' FRFs or weights
    for q in ("x_tyre", "k_tyre", "k_wheel"):
        np.testing.assert_allclose(noisy.derived[q][1:], clean.derived[q][1:], rtol=1e-9)
    for q in ("k_tyre", "k_wheel", "k_unit"):
        np.testing.assert_allclose(noisy.weights[q][1:], clean.weights[q][1:], rtol=1e-9)
    # a pure-spring tyre (150 kN/m) comes out as itself where the tyre deflects (2-25 Hz): measured
    # within 2.2 %, the sampled (FOH) post against the double-integrated hub acceleration, an error
    # the small difference x_post - x_hub amplifies ~2.5x; 3 % allows for it
    band = (clean.freq >= 2.0) & (clean.freq <= 25.0)
    np.testing.assert_allclose(clean.derived["k_t"][:, band], KT, rtol=3e-2)


def test_run_frfs_channels_keep_the_fl_post_phasing(clean_and_fl_error):
    clean, noisy = clean_and_fl_error
    # against the FL post the rear corners of a pitch run are in antiphase with the front
    for q in ("body_acc", "pad_load", "actuator_disp"):
        np.testing.assert_allclose(clean.channels[q][2:], -clean.channels[q][[1, 1]], rtol=1e-6)
        np.testing.assert_allclose(clean.channels[q][0], clean.channels[q][1], rtol=5e-3)
    np.testing.assert_allclose(clean.channels["actuator_disp"], np.outer(SIGNS, np.ones(clean.freq.size)),
                               atol=1e-9)
    # pitch apparent mass eq. (5.1) per axle: front and rear have the same sign of force per
    # acceleration (it combines corners on one reference)
    m_dyn = clean.derived["apparent_mass"].real
    assert np.all(np.sign(m_dyn[0]) == np.sign(m_dyn[1]))
    assert noisy.channels["pad_load"].shape == (4, noisy.freq.size)


def test_run_frfs_independent_points_count_dft_bins_not_bins_behind_h(clean_and_fl_error):
    fr, _ = clean_and_fl_error
    g = fr.freq
    edges = np.sqrt(g[1:] * g[:-1])
    width = np.diff(np.concatenate([[g[0] ** 2 / edges[0]], edges, [g[-1] ** 2 / edges[-1]]]))
    df = 1.0 / (T + 2.0)                                    # the record's resolution [Hz]
    dense = width < df
    assert dense.sum() > 10                                  # the low band is denser than 1/T here
    # a grid cell narrower than a DFT bin counts its width in bins (the H there uses the degree + 1
    # nearest bins, shared with its neighbours, so dividing by those bins would undercount 5x)
    np.testing.assert_allclose(fr.n_independent[dense], width[dense] / df, rtol=1e-9)
    np.testing.assert_allclose(fr.n_independent[~dense], 1.0)
    # the dense part as a whole counts as many points as DFT bins it spans
    span = edges[dense.sum() - 1] - g[0] ** 2 / edges[0]
    assert fr.n_independent[dense].sum() == pytest.approx(span / df)
