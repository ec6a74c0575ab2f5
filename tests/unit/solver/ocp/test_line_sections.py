"""Level 1: sections of the shipped tracks and the racing-line blend (eq. 6.36-6.38)."""

from pathlib import Path

import casadi as ca
import numpy as np
import pytest

from inerter.errors import InputError
from inerter.solver.ocp.line import blend_line, level1_lines, plan
from inerter.track import load_track

ROOT = Path(__file__).resolve().parents[4]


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
