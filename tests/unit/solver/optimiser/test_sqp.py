"""SQP refinement moves NSGA points onto the analytic front without worsening any objective."""

import numpy as np

from inerter.solver.optimiser.sqp import refine_front


def schaffer2d(X):
    """f1 = |x|^2, f2 = |x - (2, 0)|^2: the Pareto set is the segment y=0, 0<=x<=2."""
    return np.column_stack([(X**2).sum(1), ((X - [2.0, 0.0]) ** 2).sum(1)])


def test_points_reach_pareto_set():
    X0 = np.array([[0.5, 0.8], [1.0, -0.6], [1.5, 0.3]])
    F0 = schaffer2d(X0)
    X, F, improved = refine_front(schaffer2d, X0, F0, [-3, -3], [3, 3])
    assert improved.all()
    assert np.all(F <= F0)
    # on the Pareto set y = 0; SLSQP ftol 1e-9 gives |y| ~ 1e-4 or better
    assert np.abs(X[:, 1]).max() < 1e-3


def test_point_on_front_stays():
    X0 = np.array([[1.0, 0.0]])
    X, F, improved = refine_front(schaffer2d, X0, schaffer2d(X0), [-3, -3], [3, 3])
    np.testing.assert_allclose(X, X0, atol=1e-6)
    np.testing.assert_allclose(F, schaffer2d(X0), rtol=1e-8)
