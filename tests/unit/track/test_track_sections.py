"""Crossing points, sections (fig. 6-17) and section weights (eq. 6.38)."""

import numpy as np
import pytest

from inerter.track.sections import crossing_points, section_weights, sections_from_crossings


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
