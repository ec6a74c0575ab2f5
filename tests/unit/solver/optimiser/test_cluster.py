"""Representative setups spread over a front: k-means and max-min, seeded and deterministic."""

import numpy as np
import pytest

from inerter.errors import InputError
from inerter.solver.optimiser.cluster import normalise, representatives


def front(n=200):
    t = np.linspace(0, 1, n)
    return np.column_stack([t, 1 - np.sqrt(t), 10 * (t - 0.5) ** 2])


@pytest.mark.parametrize("method", ["kmeans", "maxmin"])
def test_spread_over_the_front(method):
    F = front()
    idx = representatives(F, 10, method, seed=3)
    assert len(idx) == 10 and len(set(idx)) == 10
    assert np.all(np.diff(F[idx, 0]) > 0)  # sorted along J1
    Z = normalise(F)[idx]
    gaps = np.sqrt(((Z[:, None] - Z[None]) ** 2).sum(-1)) + np.eye(10) * 9
    # 10 points on a curve of normalised length ~2: neighbours ~0.2 apart; none closer than 0.05
    assert gaps.min() > 0.05
    # the front's span is covered: first/last representatives near the ends
    assert F[idx[0], 0] < 0.15 and F[idx[-1], 0] > 0.85


def test_kmeans_seeded_and_maxmin_deterministic():
    F = front()
    np.testing.assert_array_equal(representatives(F, 8, "kmeans", 5), representatives(F, 8, "kmeans", 5))
    np.testing.assert_array_equal(representatives(F, 8, "maxmin", 1), representatives(F, 8, "maxmin", 2))


def test_small_sets_and_unknown_method():
    F = front(4)
    np.testing.assert_array_equal(representatives(F, 10), np.arange(4))
    with pytest.raises(InputError, match="kmeans"):
        representatives(F, 2, "ward")
