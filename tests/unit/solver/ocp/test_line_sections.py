"""Level 1: crossing points, sections (fig. 6-17) and the racing-line blend (eq. 6.36-6.38)."""

from pathlib import Path

import casadi as ca
import numpy as np
import pytest

from inerter.errors import InputError
from inerter.solver.ocp.line import (
    blend_line,
    crossing_points,
    level1_lines,
    plan,
    section_weights,
    sections_from_crossings,
)
from inerter.track import load_track

ROOT = Path(__file__).resolve().parents[4]


def test_crossings_interpolated_and_in_touching_stretches():
    s = np.arange(0.0, 1000.0, 5.0)
    d = np.sin(2 * np.pi * s / 1000.0 * 2)            # zeros at 0, 250, 500, 750
    c = crossing_points(s, d, 1000.0, closed=True, tol=1e-3)
    np.testing.assert_allclose(c, [0.0, 250.0, 500.0, 750.0], atol=1e-2)
    # a stretch where both lines coincide (|d| <= tol): the crossing sits in its middle
    d2 = np.where((s > 200) & (s < 300), 0.0, d)
    c2 = crossing_points(s, d2, 1000.0, closed=True, tol=1e-3)
    assert c2[1] == pytest.approx(250.0, abs=2.5)
    # touching without changing side is no crossing
    d3 = np.abs(d)
    assert crossing_points(s, d3, 1000.0, closed=True, tol=1e-3).size == 0


def test_short_excursions_dropped_in_pairs():
    s = np.arange(0.0, 1000.0, 1.0)
    d = np.where(s < 500, 1.0, -1.0)
    d[100:120] = -1.0                                  # a 20 m blip to the other side
    c = crossing_points(s, d, 1000.0, closed=True, min_section=50.0)
    np.testing.assert_allclose(c, [499.5, 999.5], atol=1e-9)  # midway between the samples


def test_sections_and_weights_partition_of_unity():
    length = 1000.0
    secs = sections_from_crossings([200.0, 450.0, 800.0], length, closed=True)
    np.testing.assert_allclose(secs, [[-200.0, 200.0], [200.0, 450.0], [450.0, 800.0]])
    thesis = sections_from_crossings([200.0, 450.0, 800.0], length, closed=True, split_at_start=True)
    assert len(thesis) == 4                            # m = k + 1 (section 6.4.3)
    s = np.arange(0.0, length, 0.5)
    W = section_weights(secs, s, length, True, transition=40.0)
    np.testing.assert_allclose(W.sum(axis=1), 1.0, atol=1e-12)
    assert np.all(W >= 0)
    # away from boundaries a single section holds the point
    assert W[s == 300.0, 1] == 1.0 and W[s == 0.0, 0] == 1.0
    # at a boundary the weights are 1/2 and change smoothly (smoothstep slope 1.5 / transition)
    assert W[s == 450.0, 1] == pytest.approx(0.5)
    assert np.max(np.abs(np.diff(W, axis=0))) <= 1.5 / 40.0 * 0.5 + 1e-12


def test_blend_limits_and_casadi_equals_numpy():
    res = plan(load_track(ROOT / "tracks" / "chicane.yaml"))
    m = res.n_sections
    assert m >= 2
    np.testing.assert_allclose(res.blend_line(np.ones(m)), res.n_shortest, atol=1e-12)
    np.testing.assert_allclose(res.blend_line(0.0), res.n_min_curvature, atol=1e-12)
    eps = np.linspace(0.1, 0.9, m)
    n = blend_line(res, eps)
    assert np.all(n >= res.lower - 1e-9) and np.all(n <= res.upper + 1e-9)   # convex combination
    sym = ca.SX.sym("e", m)
    f = ca.Function("f", [sym], [res.blend_line(sym)])
    np.testing.assert_allclose(np.asarray(f(eps)).ravel(), n, atol=1e-12)
    np.testing.assert_allclose(np.asarray(res.casadi_function()(eps)).ravel(), n, atol=1e-12)
    # off-grid evaluation interpolates the same line
    s = res.track.s[3:40] + 1.0
    grid = np.interp(s, res.track.s, n)
    np.testing.assert_allclose(res.blend_line(eps, s), grid, atol=0.05)
    # at the crossing points the line is the same whatever the weights
    at = res.blend_line(np.ones(m), res.crossings) - res.blend_line(np.zeros(m), res.crossings)
    assert np.max(np.abs(at)) < 0.1
    with pytest.raises(InputError, match="section weights"):
        res.blend_line(np.ones(m + 1))


def test_line_track_and_level1_lines():
    tr = load_track(ROOT / "tracks" / "hairpin.yaml")
    res = plan(tr, ds=4.0)
    line = res.line_track(np.full(res.n_sections, 0.5))
    assert line.closed and line.length > 0
    assert np.all(line.w_left >= 1.0 - 1e-6) and np.all(line.w_right >= 1.0 - 1e-6)
    d = level1_lines(tr, ds=4.0)
    np.testing.assert_allclose(d["shortest"], res.n_shortest)
    np.testing.assert_allclose(d["min_curvature"], res.n_min_curvature)
    summary = res.summary()
    assert summary["sections"] == res.n_sections
    with pytest.raises(InputError, match="transition"):
        plan(tr, transition=0.0)
