"""Track from centreline points: curvature, heading, offsets, projection, validation."""

import numpy as np
import pytest

from inerter.errors import InputError
from inerter.track import Track, from_centreline


def circle(radius, n, ccw=True, width=5.0):
    th = np.linspace(0.0, 2 * np.pi, n, endpoint=False)
    sign = 1.0 if ccw else -1.0
    return radius * np.cos(th), sign * radius * np.sin(th), np.full(n, width), np.full(n, width)


@pytest.mark.parametrize("smoothing", [0.0, 20.0])
@pytest.mark.parametrize("ccw", [True, False])
def test_circle_curvature_is_one_over_radius(smoothing, ccw):
    r = 150.0
    tr = from_centreline(*circle(r, 300, ccw), smoothing_length=smoothing, ds=2.0)
    # 300 points 3.1 m apart: a cubic spline through them reproduces a circle to ~1e-5 relative;
    # the filter's gain at the lap wavelength 2 pi R is 1 - (20/942)^4 = 1 - 2e-7.  1e-4 is margin.
    sign = 1.0 if ccw else -1.0
    np.testing.assert_allclose(tr.kappa, sign / r, rtol=1e-4)
    assert tr.length == pytest.approx(2 * np.pi * r, rel=1e-5)
    assert tr.turning == pytest.approx(sign * 2 * np.pi, abs=1e-9)
    assert np.allclose(np.hypot(tr.x, tr.y), r, atol=1e-3)
    assert tr.closed and tr.s[0] == 0.0 and tr.s[-1] < tr.length


def test_open_arc_curvature_and_ends():
    r = 80.0
    th = np.linspace(0.0, np.pi / 2, 60)
    x, y = r * np.cos(th), r * np.sin(th)
    tr = from_centreline(x, y, np.full(60, 4.0), np.full(60, 4.0), closed=False, smoothing_length=15.0,
                         ds=1.0)
    assert tr.s[-1] == pytest.approx(tr.length)
    assert tr.length == pytest.approx(r * np.pi / 2, rel=1e-4)
    # the odd-reflection filter keeps the ends in place (within mm) and the curvature near 1/R
    assert np.hypot(tr.x[0] - x[0], tr.y[0] - y[0]) < 1e-2
    assert np.hypot(tr.x[-1] - x[-1], tr.y[-1] - y[-1]) < 1e-2
    inner = (tr.s > 20) & (tr.s < tr.length - 20)
    np.testing.assert_allclose(tr.kappa[inner], 1 / r, rtol=2e-3)


def test_offset_point_and_project_are_inverse():
    r = 100.0
    tr = from_centreline(*circle(r, 200), ds=1.0)
    s = np.array([3.3, 100.0, 400.7, 620.0])
    n = np.array([4.0, -2.5, 0.0, 1.0])
    x, y = tr.offset_point(s, n)
    # anticlockwise circle: left is towards the centre
    np.testing.assert_allclose(np.hypot(x, y), r - n, atol=1e-3)
    s2, n2 = tr.project(x, y)
    np.testing.assert_allclose(s2, s, atol=1e-3)
    np.testing.assert_allclose(n2, n, atol=1e-3)


def test_resample_keeps_geometry_and_wraps():
    tr = from_centreline(*circle(100.0, 200), ds=1.0)
    coarse = tr.resample(5.0)
    assert coarse.length == tr.length
    assert coarse.ds == pytest.approx(5.0, rel=0.01)
    np.testing.assert_allclose(coarse.kappa, 0.01, rtol=1e-4)
    x1, y1 = tr.position(tr.length + 10.0)
    x2, y2 = tr.position(10.0)
    assert x1 == pytest.approx(x2) and y1 == pytest.approx(y2)
    psi0 = tr.heading(0.0)
    assert tr.heading(tr.length / 2) == pytest.approx(psi0 + np.pi, abs=1e-4)


def test_follow_builds_track_along_line():
    r = 100.0
    tr = from_centreline(*circle(r, 200, width=6.0), ds=1.0)
    line = tr.follow(np.full(tr.n_points, 3.0))
    assert line.length == pytest.approx(2 * np.pi * (r - 3.0), rel=1e-4)
    np.testing.assert_allclose(line.w_left, 3.0, atol=1e-6)
    np.testing.assert_allclose(line.w_right, 9.0, atol=1e-6)


def test_dict_roundtrip():
    tr = from_centreline(*circle(50.0, 100), ds=2.0, name="c")
    back = Track.from_dict(tr.to_dict())
    assert back.name == "c" and back.length == tr.length
    np.testing.assert_array_equal(back.kappa, tr.kappa)


def test_repeated_closing_point_is_dropped():
    x, y, wl, wr = circle(60.0, 80)
    a = from_centreline(x, y, wl, wr)
    b = from_centreline(np.append(x, x[0]), np.append(y, y[0]), np.append(wl, 5), np.append(wr, 5))
    assert a.length == pytest.approx(b.length, rel=1e-12)


@pytest.mark.parametrize("field, mutate", [
    ("x", lambda p: p[0].__setitem__(3, np.nan)),
    ("w_left", lambda p: p[2].__setitem__(5, -1.0)),
])
def test_bad_points_raise_input_error(field, mutate):
    pts = [np.array(a) for a in circle(50.0, 40)]
    mutate(pts)
    with pytest.raises(InputError) as err:
        from_centreline(*pts, file="t.csv")
    assert str(err.value).startswith(f"t.csv: {field}:")


def test_too_few_points():
    with pytest.raises(InputError, match="at least 4 points"):
        from_centreline([0, 1, 2], [0, 1, 0], [1, 1, 1], [1, 1, 1])


def test_hdf5_roundtrip_through_write_tree(tmp_path):
    import h5py

    from inerter.artefact import read_tree, write_tree

    tr = from_centreline(*circle(50.0, 100), ds=2.0, name="c")
    with h5py.File(tmp_path / "t.h5", "w") as h5:
        write_tree(h5.create_group("track"), tr.to_dict())
    with h5py.File(tmp_path / "t.h5", "r") as h5:
        back = Track.from_dict(read_tree(h5["track"]))
    assert back.closed is True
    assert back.name == "c" and back.length == tr.length
    np.testing.assert_array_equal(back.x, tr.x)
