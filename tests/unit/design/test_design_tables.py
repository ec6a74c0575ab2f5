"""Chapter-4 design numbers: Table 4-4 (ball screw), fig. 4-25 (weights), Table 4-6 (springs)."""

import numpy as np
import pytest

from inerter.design.ballscrew import ballscrew_inertance, flywheel_inertia
from inerter.design.springs import TABLE_4_6_FREQUENCIES, spring_table
from inerter.design.weights import weight_distribution
from inerter.errors import InputError


def test_ballscrew_table_4_4():
    lead = 0.016
    # 1.26 kg cm^2 -> 19.4 kg as printed (one decimal)
    assert round(float(ballscrew_inertance(1.26e-4, lead)), 1) == 19.4
    # the first row prints 8.6 kg; eq. (3.6) gives 9.7 kg (documented discrepancy)
    assert round(float(ballscrew_inertance(0.63e-4, lead)), 1) == 9.7
    assert float(flywheel_inertia(ballscrew_inertance(1e-4, lead), lead)) == pytest.approx(1e-4)


def test_weights_fig_4_25_car_only():
    r = weight_distribution([97.7, 95.7, 168, 173], wheelbase=1.6)
    assert r["total_kg"] == pytest.approx(534.4)
    # printed to two decimals: 36.19 % front, 50.65 % cross, 49.72 % left
    assert round(r["front_pct"], 2) == 36.19
    assert round(r["cross_pct"], 2) == 50.65
    assert round(r["left_pct"], 2) == 49.72
    assert r["a_m"] + r["b_m"] == pytest.approx(1.6)
    assert r["b_m"] == pytest.approx((1 - 0.3619) * 1.6, abs=1e-3)


def test_weights_reject_bad_input():
    with pytest.raises(InputError):
        weight_distribution([1, 2, 3])
    with pytest.raises(InputError):
        weight_distribution([1, 2, 3, float("nan")])


# Table 4-6 (rear corner 62.7 kg): wheel rate and the IR 1.5 / 1.67 / 1.89 spring rates [N/mm].
TABLE_4_6 = {
    1.5: (5.6, 12.5, 15.5, 19.9), 2.0: (9.9, 22.3, 27.6, 35.4), 2.5: (15.5, 34.8, 43.2, 55.3),
    3.0: (22.3, 50.1, 62.2, 79.6), 3.5: (30.3, 68.2, 84.6, 108.3), 4.0: (39.6, 89.1, 110.5, 141.5),
    5.0: (61.9, 139.3, 172.6, 221.1), 6.0: (89.1, 200.6, 248.6, 318.4),
}
TABLE_4_6_LBF_IN_IR15 = {1.5: 71.4, 2.0: 126.9, 3.0: 285.6, 4.0: 507.8, 6.0: 1142.5}


def test_springs_table_4_6():
    t = spring_table(62.7, sorted(TABLE_4_6), [1.5, 1.67, 1.89])
    for i, f in enumerate(sorted(TABLE_4_6)):
        kw, *ks = TABLE_4_6[f]
        # printed to 0.1 N/mm: allow rounding (0.05) plus 0.3 % of the value for the table's own
        # rounding of intermediate numbers
        assert t["wheel_rate_n_mm"][i] == pytest.approx(kw, abs=0.05 + 0.003 * kw)
        for j, k in enumerate(ks):
            assert t["spring_rate_n_mm"][i, j] == pytest.approx(k, abs=0.05 + 0.003 * k)


def test_springs_lbf_in_within_table_self_consistency():
    # The table's lb/in column agrees with its own N/mm column only to about 0.3 %.
    t = spring_table(62.7, sorted(TABLE_4_6_LBF_IN_IR15), [1.5])
    for i, f in enumerate(sorted(TABLE_4_6_LBF_IN_IR15)):
        assert t["spring_rate_lbf_in"][i, 0] == pytest.approx(TABLE_4_6_LBF_IN_IR15[f], rel=0.004)
    # and the exact conversion 1 N/mm = 5.710147 lbf/in
    np.testing.assert_allclose(t["spring_rate_lbf_in"] / t["spring_rate_n_mm"], 5.710147, rtol=1e-6)


def test_default_frequencies_are_table_rows():
    assert len(TABLE_4_6_FREQUENCIES) == 23
