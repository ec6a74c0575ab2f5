"""Segment-built circuits: integration against closed forms, closure, Table 6-2, bad input."""

from pathlib import Path

import numpy as np
import pytest
import yaml
from scipy.special import fresnel

from inerter.config import ConfigNode
from inerter.errors import InputError
from inerter.track import SegmentLayout, characteristics, find_corners, load_track, track_from_segments
from inerter.track.segments import integrate_pieces

TRACKS = Path(__file__).resolve().parents[3] / "tracks"


def layout(text):
    return ConfigNode(yaml.safe_load(text), "t.yaml")


def test_clothoid_matches_fresnel_integrals():
    # curvature rising linearly 0 -> 1/R over L: x, y are Fresnel integrals of s / sqrt(pi R L)
    r, length = 30.0, 60.0
    s, kap, psi, x, y = integrate_pieces(np.array([[length, 0.0, 1.0 / r]]), 0.0, 0.0, 0.0)
    a = np.sqrt(np.pi * r * length)
    fs, fc = fresnel(s / a)
    # Simpson on 0.25 m sub-steps: error ~ h^4 kappa'^2 ... far below a micrometre
    np.testing.assert_allclose(x, a * fc, atol=1e-7)
    np.testing.assert_allclose(y, a * fs, atol=1e-7)
    np.testing.assert_allclose(psi, s**2 / (2 * r * length), atol=1e-12)


def test_full_circle_arc_closes_exactly():
    tr = track_from_segments(layout(
        "width: 10\nds: 0.5\nsegments:\n  - {type: arc, radius: 50, angle: 360 deg, turn: left}\n"))
    np.testing.assert_allclose(tr.kappa, 1 / 50.0, rtol=1e-12)
    np.testing.assert_allclose(np.hypot(tr.x, tr.y - 50.0), 50.0, atol=1e-9)
    assert tr.length == pytest.approx(2 * np.pi * 50.0, rel=1e-12)


def test_closure_solve_closes_a_rough_layout():
    text = """
width: 12 m
segments:
  - {name: a, type: straight, length: 200 m}
  - {type: clothoid, length: 30 m}
  - {name: c1, type: arc, radius: 60 m, angle: 145 deg, turn: left}
  - {type: clothoid, length: 30 m}
  - {name: b, type: straight, length: 190 m}
  - {type: clothoid, length: 30 m}
  - {name: c2, type: arc, radius: 60 m, angle: 140 deg, turn: left}
  - {type: clothoid, length: 30 m}
closure: {adjust: [a.length, b.length, c1.angle, c2.angle], length: 1000 m}
"""
    lay = SegmentLayout(layout(text))
    assert np.max(np.abs(lay.closure_residuals(np.ones(4)))) > 5.0  # rough: 10 m off
    tr = lay.track()
    assert tr.length == pytest.approx(1000.0, abs=1e-6)
    # independent check on the output: one more step from the last sample along its heading
    # (second-order, with its curvature) lands on the first sample, with a whole turn
    h = tr.length - tr.s[-1]
    x_next = tr.x[-1] + h * np.cos(tr.psi[-1] + 0.5 * h * tr.kappa[-1])
    y_next = tr.y[-1] + h * np.sin(tr.psi[-1] + 0.5 * h * tr.kappa[-1])
    assert np.hypot(x_next - tr.x[0], y_next - tr.y[0]) < 1e-4
    assert tr.turning == pytest.approx(2 * np.pi, abs=1e-9)
    assert set(lay.adjusted) == {"a.length", "b.length", "c1.angle", "c2.angle"}


def test_bahrain_matches_table_6_2():
    tr = load_track(TRACKS / "bahrain.yaml")
    c = characteristics(tr)
    # Table 6-2: 5412 m, 15 corners (9 right, 6 left), 4 straights, longest 1090 m, 18 m wide
    assert c["length"] == pytest.approx(5412.0, abs=1e-6)
    assert (c["corners"], c["right_corners"], c["left_corners"], c["straights"]) == (15, 9, 6, 4)
    # the measured straight runs into the clothoids until |kappa| reaches 1/500 1/m: 1087 m of
    # straight segments + ~3 m, on a 1 m grid
    assert c["longest_straight"] == pytest.approx(1090.0, abs=3.0)
    assert c["mean_width"] == pytest.approx(18.0)
    assert tr.turning == pytest.approx(-2 * np.pi, abs=1e-9)  # clockwise like the real circuit
    h = tr.length - tr.s[-1]
    gap = np.hypot(tr.x[-1] + h * np.cos(tr.psi[-1]) - tr.x[0], tr.y[-1] + h * np.sin(tr.psi[-1]) - tr.y[0])
    assert gap < 1e-4  # the last straight sample plus one step lands on the start
    corners = find_corners(tr)
    expected = "RLRRLRLRLLLRRRR"  # T1..T15 of the real circuit
    assert "".join(k.direction[0].upper() for k in corners) == expected


@pytest.mark.parametrize("name, dirs", [("oval", "LL"), ("hairpin", "RR"), ("chicane", "LLRL")])
def test_small_tracks_close(name, dirs):
    tr = load_track(TRACKS / f"{name}.yaml")
    assert tr.closed and abs(abs(tr.turning) - 2 * np.pi) < 1e-9
    assert "".join(c.direction[0].upper() for c in find_corners(tr)) == dirs


def test_corner_counter_on_s_bend_and_kink():
    text = """
width: 10
closed: false
ds: 0.1
segments:
  - {type: straight, length: 100}
  - {type: arc, radius: 50, angle: 60 deg, turn: left}
  - {type: straight, length: 100}
  - {type: arc, radius: 40, angle: 50 deg, turn: right}
  - {type: arc, radius: 45, angle: 40 deg, turn: left}
  - {type: straight, length: 100}
  - {type: arc, radius: 300, angle: 5 deg, turn: right}
  - {type: straight, length: 100}
"""
    tr = track_from_segments(layout(text))
    corners = find_corners(tr)
    # the 5 deg kink is below min_angle (15 deg): three corners, S-bend counted as two; the angle
    # sums kappa over the samples, so a curvature step costs up to one sample: 0.1 m / 40 m = 0.14 deg
    assert [c.direction for c in corners] == ["left", "right", "left"]
    np.testing.assert_allclose([abs(np.degrees(c.angle)) for c in corners], [60, 50, 40], atol=0.2)


@pytest.mark.parametrize("text, where", [
    ("width: 10\nsegments:\n  - {type: spiral, length: 10}\n", "segments[0].type"),
    ("width: 10\nsegments:\n  - {type: straight, length: 10, colour: red}\n", "segments[0].colour"),
    ("width: 10\nsegments:\n  - {type: arc, radius: -5, angle: 1, turn: left}\n", "segments[0].radius"),
    ("width: 10\nsegments:\n  - {type: arc, radius: 5, turn: left}\n", "segments[0].angle"),
    ("segments:\n  - {type: straight, length: 10}\n", "width"),
    ("width: 10\nsegments:\n  - {type: clothoid, length: 10}\n"
     "  - {type: arc, radius: 9, angle: 1, turn: left}\n  - {type: clothoid, length: 10}\n", "segments[0]"),
    ("width: 10\nsegments:\n  - {type: straight, length: 10}\nclosure: {adjust: [x.length]}\n",
     "closure.adjust"),
    ("width: 10\nsegments:\n  - {name: a, type: straight, length: 100}\n  - {type: arc, radius: 20, "
     "angle: 90 deg, turn: left}\nclosure: {adjust: [a.length]}\n", "closure.adjust"),
    # unit slips: a clothoid in parsecs ended in numpy's traceback, a width or ds in parsecs in a
    # line NLP that did not converge (exit 1; session 29)
    ("width: 10\nsegments:\n  - {type: clothoid, length: 20 parsec}\n", "segments[0].length"),
    ("width: 10 parsec\nsegments:\n  - {type: straight, length: 10}\n", "width"),
    ("width: 10\nds: 1 parsec\nsegments:\n  - {type: straight, length: 10}\n", "ds"),
    ("width: 10\nsegments:\n  - {type: arc, radius: 1 parsec, angle: 1, turn: left}\n", "segments[0].radius"),
])
def test_bad_layouts_name_the_field(text, where):
    with pytest.raises(InputError) as err:
        SegmentLayout(layout(text)).track()
    assert str(err.value).startswith(f"t.yaml: {where}:")
