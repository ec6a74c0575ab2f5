"""MLOA grids: integration steps follow the speed, variable control grid, periodic interpolation,
section weights and crossing points."""

from __future__ import annotations

import numpy as np
import pytest

from inerter.solver.ocp import mloa_grid as grid

L = 1000.0
S = np.linspace(0.0, L, 1001)


def test_integration_grid_steps_follow_the_reference_speed():
    v = np.where(S < 500.0, 20.0, 60.0)
    nodes = grid.integration_grid(S, v, L, dt=0.005, ds_min=0.01, ds_max=1.0)
    h = np.diff(nodes)
    assert nodes[0] == 0.0 and nodes[-1] == pytest.approx(L, abs=1e-9)
    # equal time steps: 0.1 m at 20 m/s, 0.3 m at 60 m/s (within one step of rounding)
    assert np.median(h[nodes[:-1] < 400]) == pytest.approx(0.1, rel=0.01)
    assert np.median(h[nodes[:-1] > 600]) == pytest.approx(0.3, rel=0.01)
    capped = grid.integration_grid(S, v, L, 0.005, 0.01, 1.0, ds_cap=np.full_like(S, 0.05))
    assert np.max(np.diff(capped)) <= 0.05 * 1.001


def test_control_grid_is_dense_in_braking_zones_and_within_bounds():
    v = 60.0 - 40.0 * np.exp(-(((S - 600.0) / 60.0) ** 2))     # a braking zone into s = 600
    kappa = np.where(np.abs(S - 600.0) < 40.0, 0.02, 0.0)
    pts = grid.control_grid(S, v, kappa, L, 8.0, 80.0)
    gaps = np.diff(np.append(pts, L))
    assert pts[0] == 0.0 and np.all(gaps >= 8.0 * 0.5) and np.all(np.diff(pts) <= 80.0 + 1e-9)
    near = (pts > 500.0) & (pts < 620.0)
    assert np.max(np.diff(pts)[near[:-1]]) < 20.0 < np.max(np.diff(pts))


def test_interpolation_matrix_is_periodic_piecewise_linear():
    pts = np.array([0.0, 100.0, 300.0, 700.0])
    vals = np.array([1.0, 3.0, -1.0, 2.0])
    s = np.array([0.0, 50.0, 200.0, 699.0, 850.0, 1000.0])
    got = grid.interpolation_matrix(pts, s, L) @ vals
    expected = np.interp(s, np.append(pts, L), np.append(vals, vals[0]))
    np.testing.assert_allclose(got, expected, rtol=0, atol=1e-12)


def test_section_weights_partition_unity_and_crossings():
    bounds = np.array([0.0, 300.0, 650.0, L])
    W = grid.section_weights(bounds, S, L, ramp=20.0)
    np.testing.assert_allclose(W.sum(axis=1), 1.0)
    assert W[np.searchsorted(S, 150.0), 0] == 1.0 and W[np.searchsorted(S, 450.0), 1] == 1.0
    a = np.sin(2 * np.pi * S / L * 3)          # crosses zero 5 times inside the lap
    b = np.zeros_like(S)
    cross = grid.crossing_sections(a, b, S, L, min_length=10.0)
    np.testing.assert_allclose(cross[1:-1], L / 6 * np.arange(1, 6), atol=0.2)
