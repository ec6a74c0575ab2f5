"""Distance-sampled MLOA inputs: the path stretch that sizes the RK4 steps."""

from __future__ import annotations

import numpy as np
import pytest
from lap_tracks import small_oval

from inerter.solver.ocp.mloa_inputs import path_stretch


class _Bend:
    """A centreline of constant curvature ``kappa`` [1/m], ``w_left``/``w_right`` wide [m]."""

    def __init__(self, kappa, w_left, w_right):
        self.k, self.wl, self.wr = kappa, w_left, w_right

    def curvature(self, s):
        return np.full_like(np.asarray(s, float), self.k)

    def widths(self, s):
        s = np.asarray(s, float)
        return np.full_like(s, self.wl), np.full_like(s, self.wr)


def test_path_stretch_is_the_outside_limit_of_a_corner():
    s = np.array([10.0])
    # left turn (kappa > 0): the outside is the right (n < 0); 1 - n kappa at n = -(w_right - margin)
    assert path_stretch(_Bend(0.1, 3.0, 8.0), s, margin=1.0)[0] == pytest.approx(1.0 + 0.1 * 7.0)
    # right turn: the outside is the left
    assert path_stretch(_Bend(-0.1, 3.0, 8.0), s, margin=1.0)[0] == pytest.approx(1.0 + 0.1 * 2.0)
    # straight, or limits narrower than the margin: the centreline distance is the path
    assert path_stretch(_Bend(0.0, 3.0, 8.0), s, 1.0)[0] == 1.0
    assert path_stretch(_Bend(0.1, 0.5, 0.5), s, 1.0)[0] == 1.0


def test_path_stretch_on_the_oval_is_one_on_the_straights_and_above_in_the_arcs():
    track = small_oval()                     # 30 m arcs, 9 m wide
    s = np.linspace(0.0, track.length, 2000, endpoint=False)
    st = path_stretch(track, s, margin=1.0)
    k = np.asarray(track.curvature(s))
    assert np.all(st >= 1.0)
    np.testing.assert_allclose(st[np.abs(k) < 1e-6], 1.0, atol=1e-5)
    arc = np.abs(k - 1.0 / 30.0) < 1e-4
    np.testing.assert_allclose(st[arc], 1.0 + 3.5 / 30.0, rtol=1e-3)
