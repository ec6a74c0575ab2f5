"""Kriging surrogate: accurate on a smooth function, and the no-pickle round trip predicts identically."""

import numpy as np

from inerter.solver.optimiser.pipeline import lhs
from inerter.solver.optimiser.surrogate import KrigingSurrogate, validation_errors

LO, HI = np.array([750.0, 0.0]), np.array([4000.0, 45.0])


def smooth(X):
    """A damping/inertance-like response surface (RMS-like, positive, smooth)."""
    c, b = X[:, 0] / 1000.0, X[:, 1] / 45.0
    return np.sqrt(1.0 + (c - 2.2) ** 2) * (1.0 + 0.3 * b**2 - 0.2 * b)


def test_fit_accuracy_and_round_trip():
    X = lhs(LO, HI, 30, seed=3)
    sur = KrigingSurrogate(LO, HI).fit(X, smooth(X), n_start=2, seed=0)
    Xt = LO + np.random.default_rng(1).random((50, 2)) * (HI - LO)
    err = validation_errors(sur.predict(Xt), smooth(Xt))
    # A smooth 2-D function with 30 LHS points: Kriging interpolates to well below the
    # thesis' Table 7-3 level (0.33 % mean / 0.96 % max for J1); 0.5 % / 2 % leaves margin
    # for the corners of the box where the design is sparse.
    assert err["mean"] < 0.005 and err["max"] < 0.02 and err["n"] == 50
    back = KrigingSurrogate.from_tree(sur.to_tree())
    np.testing.assert_array_equal(back.predict(Xt), sur.predict(Xt))
    np.testing.assert_array_equal(back.theta, sur.theta)


def test_interpolates_training_points():
    X = lhs(LO, HI, 20, seed=4)
    y = smooth(X)
    sur = KrigingSurrogate(LO, HI).fit(X, y, n_start=2)
    np.testing.assert_allclose(sur.predict(X), y, rtol=1e-4)  # Kriging interpolates (nugget only)


def test_validation_errors_ignore_nan():
    e = validation_errors([1.1, np.nan, 2.0], [1.0, 1.0, 2.0])
    assert e["n"] == 2 and abs(e["max"] - 0.1) < 1e-12 and abs(e["mean"] - 0.05) < 1e-12


def test_too_few_valid_samples_is_analysis_error():
    import pytest

    from inerter.errors import AnalysisError

    X = lhs(LO, HI, 6, seed=1)
    y = smooth(X)
    y[1:] = np.nan                       # every evaluation but one failed
    with pytest.raises(AnalysisError, match="valid samples"):
        KrigingSurrogate(LO, HI).fit(X, y)
