"""Level 1: shortest-path and minimum-curvature lines (eq. 6.29-6.35) against closed forms."""

from pathlib import Path

import numpy as np
import pytest

from inerter.errors import AnalysisError, InputError
from inerter.solver.ocp.line import (
    minimum_curvature,
    offset_bounds,
    path_curvature,
    path_length,
    plan,
    shortest_path,
    solve_line,
)
from inerter.track import Track, from_centreline, load_raceline, load_track

ROOT = Path(__file__).resolve().parents[4]
SAKHIR = ROOT / ".." / "shared" / "tracks" / "racetrack-database" / "tracks" / "Sakhir.csv"


def ring(radius=100.0, width=6.0, n=126):
    """An exact annulus (the Track built from closed-form samples, no fitting)."""
    th = np.linspace(0.0, 2 * np.pi, n, endpoint=False)
    w = np.full(n, width)
    return Track(radius * th, radius * np.cos(th), radius * np.sin(th), th + np.pi / 2,
                 np.full(n, 1 / radius), w, w, 2 * np.pi * radius, True, "ring")


def ellipse(a=150.0, b=100.0, width=6.0, n=400):
    th = np.linspace(0.0, 2 * np.pi, n, endpoint=False)
    return from_centreline(a * np.cos(th), b * np.sin(th), np.full(n, width), np.full(n, width), ds=5.0)


def test_ring_closed_forms():
    # on an annulus (anticlockwise, left = inside) the shortest closed path is the inner limit,
    # n = w - half_width = +5, a polygon of N chords: length N 2 r sin(pi/N); the minimum-
    # curvature path is the outer limit n = -5 (every concentric circle turns by 2 pi/N per
    # point; the largest radius has the longest chords), curvature 1/(R + 5) to O(1/N^2)
    tr = ring()
    n_sp, st = shortest_path(tr, half_width=1.0)
    np.testing.assert_allclose(n_sp, 5.0, atol=1e-5)
    r = 95.0
    assert path_length(tr, n_sp) == pytest.approx(tr.n_points * 2 * r * np.sin(np.pi / tr.n_points), rel=1e-7)
    n_mcp, _ = minimum_curvature(tr, half_width=1.0)
    np.testing.assert_allclose(n_mcp, -5.0, atol=1e-5)
    # discrete curvature of a regular N-gon of radius r: (2 pi / N) / (2 r sin(pi / N))
    kap = path_curvature(tr, n_mcp)
    np.testing.assert_allclose(kap, (2 * np.pi / tr.n_points) / (2 * 105.0 * np.sin(np.pi / tr.n_points)),
                               rtol=1e-6)
    assert st["iterations"] > 0


def test_ellipse_min_curvature_lowers_peak_curvature():
    # a circle-like oval: the centreline's peak curvature is a / b^2 = 0.015 1/m
    tr = ellipse()
    lo, hi = offset_bounds(tr, 1.0)
    n_mcp, _ = minimum_curvature(tr)
    n_sp, _ = shortest_path(tr)
    zero = np.zeros(tr.n_points)
    k0, km = np.abs(path_curvature(tr, zero)), np.abs(path_curvature(tr, n_mcp))
    assert k0.max() == pytest.approx(150.0 / 100.0**2, rel=2e-3)
    assert km.max() < 0.95 * k0.max()          # 5 m either side buys ~10 % on the peak
    assert np.sum(km**2) < np.sum(k0**2)
    assert path_length(tr, n_sp) < path_length(tr, zero)
    for n in (n_sp, n_mcp):
        assert np.all(n >= lo - 1e-9) and np.all(n <= hi + 1e-9)


@pytest.mark.parametrize("name", ["oval", "hairpin", "chicane", "bahrain"])
def test_shipped_tracks_lines_within_limits(name):
    res = plan(load_track(ROOT / "tracks" / f"{name}.yaml"))
    tr, zero = res.track, np.zeros(res.track.n_points)
    for n in (res.n_shortest, res.n_min_curvature):
        assert np.all(n >= res.lower - 1e-9) and np.all(n <= res.upper + 1e-9)
    assert path_length(tr, res.n_shortest) < path_length(tr, zero) < path_length(tr, res.n_min_curvature)
    k0, km = path_curvature(tr, zero), path_curvature(tr, res.n_min_curvature)
    assert np.sum(km**2) < np.sum(k0**2)
    if name != "oval":
        # the oval's clothoid-entered 180 deg corners are already near the best line: there the
        # optimum spreads the turn (lower sum of squares) but not its peak
        assert np.max(np.abs(km)) < np.max(np.abs(k0))


@pytest.mark.skipif(not SAKHIR.exists(), reason="../shared absent")
def test_sakhir_solves():
    res = plan(load_track(SAKHIR))
    s = res.summary()
    assert s["shortest"]["length"] < s["centreline"]["length"] < s["min_curvature"]["length"]
    assert s["min_curvature"]["max_curvature"] < s["centreline"]["max_curvature"]
    assert res.n_sections >= 2
    # time is a benchmark (bench/bench_track.py), not asserted; iterations show a clean solve
    assert s["solver"]["shortest"]["iterations"] < 200
    assert s["solver"]["min_curvature"]["iterations"] < 200
    # an independent implementation of the same objective: the database's raceline (TUMFTM's
    # minimum-curvature optimiser, staying ~0.7 m from the edges, closer than our 1 m) has
    # sum(kappa^2) ds = 0.385 1/m on a 5 m grid; ours, with less room, must not be worse (2 %
    # allowance for the different centreline smoothing; measured 0.383)
    line = load_raceline(SAKHIR.parents[1] / "racelines" / "Sakhir.csv", res.track).resample(5.0)
    k_ref = path_curvature(line, np.zeros(line.n_points))
    k_ours = path_curvature(res.track, res.n_min_curvature)
    assert np.sum(k_ours**2) * res.track.ds < 1.02 * np.sum(k_ref**2) * line.ds


def test_narrow_track_and_no_convergence():
    tr = ring(width=0.8)
    with pytest.raises(InputError, match="half_width"):
        offset_bounds(tr, 1.0)
    with pytest.raises(AnalysisError, match="did not converge"):
        minimum_curvature(ellipse(), ipopt_options={"ipopt.max_iter": 1})
    with pytest.raises(InputError, match="min_curvature, shortest"):
        solve_line(ellipse(), "fastest")


def test_open_s_bend_symmetric_crossing():
    import yaml

    from inerter.config import ConfigNode
    from inerter.track import track_from_segments

    text = """
width: 12
closed: false
segments:
  - {type: straight, length: 150}
  - {type: clothoid, length: 20}
  - {type: arc, radius: 40, angle: 60 deg, turn: left}
  - {type: clothoid, length: 20}
  - {type: straight, length: 60}
  - {type: clothoid, length: 20}
  - {type: arc, radius: 40, angle: 60 deg, turn: right}
  - {type: clothoid, length: 20}
  - {type: straight, length: 150}
"""
    tr = track_from_segments(ConfigNode(yaml.safe_load(text), "s.yaml"))
    res = plan(tr)
    s = res.summary()
    assert s["shortest"]["length"] < s["centreline"]["length"]
    assert s["min_curvature"]["max_curvature"] < s["centreline"]["max_curvature"]
    # the layout is point-symmetric about its middle: the lines cross once, there
    assert res.crossings.size == 1 and res.crossings[0] == pytest.approx(tr.length / 2, abs=1.0)
    np.testing.assert_allclose(res.n_shortest, -res.n_shortest[::-1], atol=1e-4)
