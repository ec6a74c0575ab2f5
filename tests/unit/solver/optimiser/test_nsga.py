"""NSGA-II from a plain-data state: converges on ZDT1, and a resumed run equals an uninterrupted one."""

import numpy as np

from inerter.solver.optimiser.nsga import NsgaSettings, NsgaState, non_dominated, run_nsga


def zdt1(X):
    f1 = X[:, 0]
    g = 1.0 + 9.0 * X[:, 1:].mean(axis=1)
    return np.column_stack([f1, g * (1.0 - np.sqrt(f1 / g))])


def test_zdt1_front_reached():
    s = NsgaSettings(pop_size=40, generations=80, seed=3)
    st = run_nsga(zdt1, [0] * 3, [1] * 3, s)
    F = st.F[non_dominated(st.F)]
    # true front f2 = 1 - sqrt(f1); after 80 generations of 40 individuals on 3-D ZDT1 the
    # gap is ~1e-4 for most points (measured median 2e-5).  The extreme f1 = 0 point may sit on
    # the weakly-Pareto line f1 = 0 (f2 = g > 1), so the bound is on the 90th percentile.
    gap = F[:, 1] - (1.0 - np.sqrt(F[:, 0]))
    assert np.percentile(gap, 90) < 0.01
    assert np.ptp(F[:, 0]) > 0.8  # spread over the front
    assert st.generation == 80


def test_resume_equals_uninterrupted():
    s = NsgaSettings(pop_size=20, generations=12, seed=9)
    full = run_nsga(zdt1, [0] * 3, [1] * 3, s)
    saved = {}
    run_nsga(
        zdt1,
        [0] * 3,
        [1] * 3,
        NsgaSettings(pop_size=20, generations=5, seed=9),
        on_state=lambda st: saved.update(st.to_tree()),
    )
    resumed = run_nsga(zdt1, [0] * 3, [1] * 3, s, state=NsgaState.from_tree(saved))
    np.testing.assert_array_equal(resumed.X, full.X)
    np.testing.assert_array_equal(resumed.F, full.F)


def test_seed_changes_result():
    a = run_nsga(zdt1, [0] * 3, [1] * 3, NsgaSettings(pop_size=10, generations=2, seed=1))
    b = run_nsga(zdt1, [0] * 3, [1] * 3, NsgaSettings(pop_size=10, generations=2, seed=2))
    assert not np.array_equal(a.X, b.X)


def test_non_dominated():
    F = np.array([[1, 2], [2, 1], [2, 2], [1, 2], [0.5, 3]])
    np.testing.assert_array_equal(non_dominated(F), [True, True, False, False, True])
