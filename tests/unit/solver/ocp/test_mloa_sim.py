"""StepMaps: stretches of any length chained from cached power-of-two RK4 maps."""

import casadi as ca
import numpy as np
import pytest

from inerter.solver.ocp.mloa_sim import MAX_CHUNK, StepMaps


def _step():
    """A nonlinear toy step with a state, a numeric and a decision input (not a car)."""
    x, pn, pd, h = ca.SX.sym("x", 2), ca.SX.sym("pn"), ca.SX.sym("pd"), ca.SX.sym("h")
    xn = ca.vertcat(x[0] + h * ca.sin(x[1] + pd), x[1] + h * (pn - 0.3 * x[0] ** 2 + pd * x[1]))
    return ca.Function("step", [x, pn, pd, h], [xn])


@pytest.mark.parametrize("n", [0, 1, 7, MAX_CHUNK - 1, MAX_CHUNK, 3 * MAX_CHUNK + 77])
def test_chunks_tile_the_stretch_with_powers_of_two_up_to_max_chunk(n):
    chunks = StepMaps.chunks(n)
    if n == 0:
        assert chunks == []
        return
    starts = [a for a, _ in chunks]
    ends = [b for _, b in chunks]
    assert starts == [0] + ends[:-1] and ends[-1] == n
    sizes = [b - a for a, b in chunks]
    assert all(s & (s - 1) == 0 and 0 < s <= MAX_CHUNK for s in sizes)
    assert sizes == sorted(sizes, reverse=True)       # full chunks, then the binary decomposition


def test_a_stretch_is_the_same_numbers_as_one_map_of_its_length():
    step = _step()
    rng = np.random.default_rng(3)
    n = 2 * MAX_CHUNK + 300
    pn, pd, h = rng.normal(size=(1, n)), 0.1 * rng.normal(size=(1, n)), rng.uniform(0.01, 0.02, n)
    x0 = np.array([0.2, -0.1])
    maps = StepMaps(step)
    X = maps(x0, pn, pd, h)
    ref = np.asarray(step.mapaccum(n)(x0, pn, pd, h))
    # bit for bit: every step is the same evaluation of ``step`` on the same inputs
    np.testing.assert_array_equal(X, ref)
    # a second stretch of another length reuses the maps built for the first
    built = set(maps._maps)
    maps(x0, pn[:, :MAX_CHUNK + 300], pd[:, :MAX_CHUNK + 300], h[:MAX_CHUNK + 300])
    assert set(maps._maps) == built
    assert maps(x0, pn[:, :0], pd[:, :0], h[:0]).shape == (2, 0)


def test_a_symbolic_stretch_has_the_gradient_of_one_map():
    step = _step()
    rng = np.random.default_rng(4)
    n = MAX_CHUNK + 45
    pn, h = rng.normal(size=(1, n)), rng.uniform(0.01, 0.02, n)
    u = ca.MX.sym("u", n)
    x0 = np.array([0.2, -0.1])
    J = []
    for X in (StepMaps(step)(x0, ca.DM(pn), u.T, h), step.mapaccum(n)(x0, pn, u.T, ca.DM(h).T)):
        cost = ca.sum2(X[0, :] ** 2) + X[1, -1]
        J.append(ca.Function("j", [u], [cost, ca.gradient(cost, u)]))
    u0 = 0.1 * rng.normal(size=n)
    (f1, g1), (f2, g2) = (J[0](u0), J[1](u0))
    # the same operations, chained: equal to rounding (the adjoint's sums may group differently)
    np.testing.assert_allclose(float(f1), float(f2), rtol=1e-14)
    np.testing.assert_allclose(np.asarray(g1), np.asarray(g2), rtol=1e-12, atol=1e-15)
