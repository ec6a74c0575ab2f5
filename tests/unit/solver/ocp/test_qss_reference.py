"""QSS against the open TUM laptime-simulation (F1, racetrack-database Sakhir) and other circuits.

Reference (../shared/README.md): the TUM quasi-steady-state simulator with F1_Shanghai.ini on the
racetrack-database Sakhir raceline at 5 m steps gives 89.20 s with combustion power only and
88.39 s with the 120 kW boost and 4 MJ.  We run the same car (configs/cars/f1_shanghai.yaml) with
the same modelling assumptions (lateral feasibility checked at a_x = 0, curvature of an
interpolating spline smoothed over 10 m); docs/lts.md explains the remaining difference.
"""

from pathlib import Path

import pytest

from inerter.model.vehicle.car import load_car
from inerter.solver.ocp.qss import QSSOptions, solve_qss
from inerter.track.io import load_raceline

ROOT = Path(__file__).resolve().parents[4]
LINES = ROOT / ".." / "shared" / "tracks" / "racetrack-database" / "racelines"
pytestmark = pytest.mark.skipif(not LINES.is_dir(), reason="../shared racetrack-database not available")

TUM = QSSOptions(lateral_check="static", curvature_filter=10.0)


def lap(name, boost=False):
    car = load_car(ROOT / "configs" / "cars" / "f1_shanghai.yaml")[0]
    line = load_raceline(LINES / f"{name}.csv", smoothing_length=0.0, ds=5.0)
    opt = QSSOptions(**{**TUM.__dict__, "boost": boost})
    return solve_qss(car, line, opt), line


def test_f1_sakhir_within_two_percent_of_the_tum_simulator():
    res, line = lap("Sakhir")
    assert line.length == pytest.approx(5355.8, abs=0.5)
    # the acceptance band: 2 % of 89.20 s
    assert res["lap_time_s"] == pytest.approx(89.20, rel=0.02)
    assert res["solve_time_s"] < 1.0


def test_f1_sakhir_with_boost_within_two_percent():
    res, _ = lap("Sakhir", boost=True)
    assert res["lap_time_s"] == pytest.approx(88.39, rel=0.02)
    assert res["boost_energy_J"] <= 4e6


def test_other_circuits_plausible_and_ordered_like_f1():
    # No reference lap times: check the average speed is in the F1 range (170-260 km/h for a
    # 575 kW car of this period) and that the order matches the circuits' real F1 pole times
    # (2019: Spielberg 63.0 s < Budapest 74.6 s < Monza 79.3 s < Spa 102.7 s).
    times, avgs = {}, {}
    for name in ("Spielberg", "Budapest", "Monza", "Spa"):
        res, line = lap(name)
        avgs[name] = line.length / res["lap_time_s"] * 3.6
        assert 170.0 < avgs[name] < 260.0, (name, avgs[name])
        times[name] = res["lap_time_s"]
    assert times["Spielberg"] < times["Budapest"] < times["Monza"] < times["Spa"]
    # Monza, the low-downforce "temple of speed", has the highest average speed, Budapest the lowest
    assert max(avgs, key=avgs.get) == "Monza" and min(avgs, key=avgs.get) == "Budapest"
