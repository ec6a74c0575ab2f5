"""Corner windows of a reference speed profile and the initial guess's corner search."""

from __future__ import annotations

import numpy as np

from inerter.solver.ocp.mloa_guess import PEAK_BAND, corner_windows


def test_corner_windows_run_from_the_braking_point_to_past_the_apex():
    # two corners: speed falls from 60 to 20 m/s towards s = 500 m and from 60 to 30 towards 1300 m
    s = np.linspace(0.0, 2000.0, 4001)
    v = 60.0 - 40.0 * np.exp(-((s - 500.0) / 80.0) ** 2) - 30.0 * np.exp(-((s - 1300.0) / 60.0) ** 2)
    w = corner_windows(s, v, 2000.0, before=30.0, after=100.0)
    assert len(w) == 2
    (a0, b0), (a1, b1) = w
    # each window ends `after` past its apex and starts `before` ahead of the preceding speed
    # maximum (the plateau between the corners, where the braking for the second one starts)
    assert s[b0] == np.float64(600.0) and s[b1] == np.float64(1400.0)
    # no prominent maximum before the first corner (the profile starts on the plateau): its
    # braking point is where the speed has fallen PEAK_BAND below the plateau, 40 exp(-x^2) =
    # 0.1 at x = sqrt(ln 400) (it was 300 m before the apex, which put the corner's factor on
    # the straight before it); the last node inside the band is at most one 0.5 m node early
    s_brake = 500.0 - 80.0 * np.sqrt(np.log(40.0 / PEAK_BAND))
    assert -0.5 <= s[a0] - (s_brake - 30.0) <= 0.0
    k_max = np.argmax(v[(s > 500) & (s < 1300)]) + np.searchsorted(s, 500.0, side="right")
    assert a1 >= b0 and abs(s[a1] - (s[k_max] - 30.0)) <= 0.5 + max(0.0, s[b0] - (s[k_max] - 30.0))
    # windows do not overlap and are in lap order
    assert a0 < b0 <= a1 < b1


def test_the_first_corner_after_the_line_brakes_where_its_straight_ends():
    # the lap starts on the straight (44.8 m/s at the line, rising to 45.3: less than the 1 m/s
    # prominence), the corner at 400 m; the straight up to its last 0.1 m/s is no part of it
    s = np.linspace(0.0, 1000.0, 2001)
    v = np.minimum(44.8 + 0.5 * s / 330.0, np.sqrt(20.0 ** 2 + 2.0 * 30.0 * np.abs(s - 400.0)))
    (a0, b0), = corner_windows(s, v, 1000.0, before=30.0, after=100.0)
    k_b = int(np.flatnonzero((s < 400.0) & (v >= v[s < 400.0].max() - PEAK_BAND))[-1])
    assert s[k_b] > 300.0                       # on the braking curve, not on the straight
    assert s[a0] == s[k_b] - 30.0 and s[b0] == 500.0


def test_no_corner_on_a_flat_profile():
    s = np.linspace(0.0, 1000.0, 1001)
    assert corner_windows(s, 50.0 + 0.3 * np.sin(s / 50.0), 1000.0) == []   # ripples below 1 m/s


def test_a_window_factor_ramps_in_from_the_factor_before_it():
    from inerter.solver.ocp.mloa_guess import ramped_factor
    s = np.array([100.0, 110.0, 115.0, 130.0, 200.0])
    f = ramped_factor(s, 100.0, 1.0, 0.7, 30.0)
    # no step at the window start (a step asks for full brake at once, mid-corner it spun the car)
    np.testing.assert_allclose(f, [1.0, 0.9, 0.85, 0.7, 0.7])
    # from an adjacent window's factor, up as well as down
    np.testing.assert_allclose(ramped_factor(s, 100.0, 0.8, 0.95, 30.0)[[0, 2, 4]], [0.8, 0.875, 0.95])


def test_a_back_off_brakes_earlier_instead_of_lifting_on_the_straight():
    from inerter.solver.ocp.mloa_guess import brake_not_lift

    # a straight accelerating at 4 m/s^2 to the braking point at 400 m, braking at 30 m/s^2 to
    # the apex at 30 m/s, then the exit; the trouble spot (off the track) at the apex
    s = np.arange(0.0, 800.0, 0.5)
    v_acc = np.sqrt(40.0**2 + 2 * 4.0 * s)
    s_b = 400.0
    v_b = np.sqrt(40.0**2 + 2 * 4.0 * s_b)
    s_apex = s_b + (v_b**2 - 30.0**2) / (2 * 30.0)
    v_brake = np.sqrt(np.maximum(v_b**2 - 2 * 30.0 * (s - s_b), 30.0**2))
    v_exit = np.sqrt(30.0**2 + 2 * 4.0 * np.maximum(s - s_apex, 0.0))
    v_ref = np.where(s <= s_b, v_acc, np.where(s <= s_apex, v_brake, v_exit))
    factor = np.ones_like(s)
    back = np.mod(s_apex - s, s[-1] + 0.5)
    window = (back <= 200.0) | (np.mod(s - s_apex, s[-1] + 0.5) <= 30.0)
    lowered = np.where(window, 0.93 * factor, factor)
    out = brake_not_lift(v_ref, factor, lowered, back, 200.0)
    from_b = s >= s_b - 0.25
    # from the braking point on, the back-off stands; outside the window nothing changes
    np.testing.assert_array_equal(out[from_b], lowered[from_b])
    np.testing.assert_array_equal(out[~window], factor[~window])
    # before it the straight is driven at the old reference, except the few metres of earlier
    # braking at the reference's own 30 m/s^2: (v_b^2 - (0.93 v_b)^2) / 60 = 9.7 m
    early = (v_b**2 - (0.93 * v_b) ** 2) / (2 * 30.0)
    straight = window & (s < s_b - early - 1.0)
    np.testing.assert_allclose(out[straight], 1.0)
    k = window & (s < s_b) & (s > s_b - early + 1.0)
    v_new = out * v_ref
    np.testing.assert_allclose(v_new[k], np.sqrt((0.93 * v_b) ** 2 + 2 * 30.0 * (s_b - s[k])), rtol=2e-3)
    assert np.all(v_new[window & (s < s_b)] >= 0.93 * v_ref[window & (s < s_b)] - 1e-9)
    # a stretch that is braking from its start (no straight in it) keeps the plain back-off
    back2 = np.mod(s_apex - s, s[-1] + 0.5)
    short = brake_not_lift(v_ref, factor, lowered, back2, 50.0)
    np.testing.assert_array_equal(short, lowered)
