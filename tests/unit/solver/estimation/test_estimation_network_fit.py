"""Network fit: recovery, standard errors that cover the truth, unidentifiability flagged.

The reference model is the type 2 dynamic stiffness written out by hand here (fig. 5-21),
independent of inerter.model.networks.
"""

import numpy as np
import pytest

from inerter.solver.estimation.network_fit import FitData, fit_network

TRUTH = dict(k_s=38000, c_s=1200, k_m=225000, k_i=1225e3, b_s=8.6, k_m2=187000, c_m2=380, c_m3=300)
CONV = ("k_s", "c_s", "k_m", "k_i")
INERTER = ("b_s", "k_m2", "c_m2", "c_m3")


def type2(omega, v):
    s = 1j * omega
    y = v["k_s"] / s + 1 / (s / v["k_m"] + 1 / v["c_s"])
    if "b_s" in v:
        y = y + 1 / (s / (v["k_m2"] + v["c_m2"] * s) + 1 / (v["b_s"] * s + v["c_m3"]))
    return s / (s / v["k_i"] + 1 / y)


def unit(omega, v):  # the unit without the series installation spring
    return 1 / (1 / type2(omega, v) - 1 / v["k_i"])


def _noisy(k, rng, rel=0.02):
    return k * (1 + rel * (rng.standard_normal(k.shape) + 1j * rng.standard_normal(k.shape)))


def _free(names, factor=2.0):
    return {n: (TRUTH[n] * factor, TRUTH[n] / 30, TRUTH[n] * 30) for n in names}


def test_conventional_stage_needs_both_travels_and_flags_otherwise():
    om = 2 * np.pi * np.linspace(1, 30, 300)
    conv = {k: TRUTH[k] for k in CONV}
    rng = np.random.default_rng(0)
    # wheel stiffness alone: series(k_i, k_s || (c_s - k_m)) is first order over first order,
    # 3 coefficients for 4 parameters -> structurally unidentifiable, must be flagged
    r = fit_network(
        [FitData(type2, om, _noisy(type2(om, conv), rng), np.ones(om.size))], _free(CONV), {}, n_starts=4
    )
    assert all("unidentifiable" in r.flags[n] for n in CONV)
    covered = 0
    for seed in range(4):
        rng = np.random.default_rng(seed)
        data = [
            FitData(type2, om, _noisy(type2(om, conv), rng), np.ones(om.size)),
            FitData(unit, om, _noisy(unit(om, conv), rng), np.ones(om.size)),
        ]
        r = fit_network(data, _free(CONV), {}, n_starts=4, seed=seed)
        for n in ("k_s", "c_s"):  # 2 % noise on 600 points: well inside 3 %
            assert r.values[n] == pytest.approx(TRUTH[n], rel=0.03)
        for n in CONV:  # 3-sigma coverage of a Gaussian estimate: count the misses
            covered += abs(r.values[n] - TRUTH[n]) < 3 * r.stderr[n]
    assert covered >= 15  # of 16 (one 3-sigma miss tolerated)


def test_inerter_stage_recovers_branch_with_conventional_fixed():
    om = 2 * np.pi * np.geomspace(1, 30, 200)
    fixed = {k: TRUTH[k] for k in CONV}
    rng = np.random.default_rng(7)
    data = [FitData(type2, om, _noisy(type2(om, TRUTH), rng), np.ones(om.size))]
    r = fit_network(data, _free(INERTER, 3.0), fixed, n_starts=6, seed=1)
    assert r.values["b_s"] == pytest.approx(8.6, rel=0.03)
    for n in INERTER:
        assert abs(r.values[n] - TRUTH[n]) < 4 * r.stderr[n] or r.flags[n]
    assert r.corr.shape == (4, 4) and np.allclose(np.diag(r.corr), 1.0)
