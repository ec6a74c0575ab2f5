"""Import of the open racetrack-database (read from ../shared; skipped when absent)."""

from pathlib import Path

import numpy as np
import pytest

from inerter.errors import InputError
from inerter.track import characteristics, load_raceline, load_track
from inerter.track.io import read_columns

DB = Path(__file__).resolve().parents[3] / ".." / "shared" / "tracks" / "racetrack-database"
needs_db = pytest.mark.skipif(not (DB / "tracks" / "Sakhir.csv").exists(), reason="../shared absent")


@needs_db
def test_sakhir_as_documented():
    # the database README / shared notes: 1082 points, closed centreline 5405.7 m,
    # width 10.8-22.5 m (mean 13.4 m)
    cols = read_columns(DB / "tracks" / "Sakhir.csv", ("x_m", "y_m", "w_tr_right_m", "w_tr_left_m"))
    assert len(cols["x_m"]) == 1082
    tr = load_track(DB / "tracks" / "Sakhir.csv")
    # the polygon through the points is 5405.75 m; the 20 m smoothing moves the centreline by
    # centimetres in the corners, changing the length by < 0.1 m (checked at 0.5 m = 0.01 %)
    assert tr.length == pytest.approx(5405.7, abs=0.5)
    raw = cols["w_tr_left_m"] + cols["w_tr_right_m"]
    assert raw.min() == pytest.approx(10.8, abs=0.05) and raw.max() == pytest.approx(22.5, abs=0.05)
    # widths are interpolated linearly onto the new grid: within the points' range, same mean
    width = tr.w_left + tr.w_right
    assert raw.min() - 1e-9 <= width.min() and width.max() <= raw.max() + 1e-9
    assert width.mean() == pytest.approx(13.4, abs=0.05)
    assert tr.closed and tr.turning == pytest.approx(-2 * np.pi, abs=1e-9)  # clockwise circuit


def _spikes(track):
    fine = track.resample(1.0)
    return np.max(np.abs(fine.kappa)), np.max(np.abs(np.diff(fine.kappa)))


@needs_db
def test_curvature_has_no_spikes_on_every_circuit():
    # bounds: |kappa| < 0.2 1/m (no centreline radius under 5 m) and |dkappa/ds| < 0.03 1/m^2
    # (reaching a 10 m radius takes at least 3 m); unsmoothed polygons with 0.2 m noise reach
    # 0.05-0.09 1/m^2 (checked below), the smoothed real circuits 0.005-0.025.
    for path in sorted((DB / "tracks").glob("*.csv")):
        kmax, dk = _spikes(load_track(path))
        assert kmax < 0.2, path.name
        assert dk < 0.03, path.name


@needs_db
def test_smoothing_removes_gps_noise_spikes():
    cols = read_columns(DB / "tracks" / "Sakhir.csv", ("x_m", "y_m", "w_tr_right_m", "w_tr_left_m"))
    rng = np.random.default_rng(7)
    x = cols["x_m"] + rng.normal(0.0, 0.2, cols["x_m"].shape)
    y = cols["y_m"] + rng.normal(0.0, 0.2, cols["y_m"].shape)
    from inerter.track import from_centreline
    raw = from_centreline(x, y, cols["w_tr_left_m"], cols["w_tr_right_m"], smoothing_length=0.0)
    smooth = from_centreline(x, y, cols["w_tr_left_m"], cols["w_tr_right_m"])
    assert _spikes(raw)[1] > 0.04       # the test can fail: noise does make spikes
    assert _spikes(smooth)[1] < 0.03


@needs_db
def test_sakhir_raceline_within_track():
    tr = load_track(DB / "tracks" / "Sakhir.csv")
    line = load_raceline(DB / "racelines" / "Sakhir.csv", tr)
    # the shared notes give 5355.8 m for this line driven at 5 m steps
    assert line.length == pytest.approx(5355.8, abs=1.0)
    assert line.w_left.min() > 0 and line.w_right.min() > 0
    assert line.turning == pytest.approx(-2 * np.pi, abs=1e-9)
    # the minimum-curvature line is smoother than the centreline
    assert np.sum(line.kappa**2) * line.ds < np.sum(tr.kappa**2) * tr.ds


@needs_db
def test_sakhir_characteristics_close_to_table_6_2():
    # real data, our documented corner definition: not asserted equal to the thesis's 15 corners
    # (T9 and T10 lie closer than the 30 m merge gap), but the main straight and corner split are
    c = characteristics(load_track(DB / "tracks" / "Sakhir.csv", ds=1.0))
    assert c["right_corners"] == 9
    assert c["longest_straight"] == pytest.approx(1090.0, rel=0.02)


def test_csv_errors_name_line_and_column(tmp_path):
    p = tmp_path / "t.csv"
    p.write_text("# x_m,y_m,w_tr_right_m,w_tr_left_m\n0,0,5,5\n1,0,5,5\n2,abc,5,5\n3,1,5,5\n4,2,5,5\n")
    with pytest.raises(InputError) as err:
        load_track(p)
    assert str(err.value).startswith(f"{p}: line 4: y_m:")
    p.write_text("# x_m,y_m,w_tr_left_m\n0,0,5\n1,0,5\n2,1,5\n3,1,5\n")
    with pytest.raises(InputError, match="missing column 'w_tr_right_m'"):
        load_track(p)
    p.write_text("# x_m,y_m,w_tr_right_m,w_tr_left_m\n0,0,5,5\n1,0,5,nan\n2,1,5,5\n3,1,5,5\n")
    with pytest.raises(InputError, match="line 3: w_tr_left_m"):
        load_track(p)
    with pytest.raises(InputError, match="unknown track file type"):
        load_track(tmp_path / "t.txt")
    with pytest.raises(InputError, match="file not found"):
        load_track(tmp_path / "missing.csv")


def test_a_plain_header_row_is_a_header(tmp_path):
    # pandas' to_csv writes "x_m,y_m" without the "#": same columns, found by name in any order;
    # a bad cell on a later line is still an error, and a header-less file keeps the default order
    p = tmp_path / "line.csv"
    p.write_text("y_m,x_m\n0,0\n0,1\n1,2\n1,3\n")
    cols = read_columns(p, ("x_m", "y_m"))
    assert cols["x_m"].tolist() == [0, 1, 2, 3] and cols["y_m"].tolist() == [0, 0, 1, 1]
    p.write_text("x_m,y_m\n0,0\n1,0\nx_m,y_m\n3,1\n4,1\n")
    with pytest.raises(InputError, match="line 4: x_m: 'x_m' is not a number"):
        read_columns(p, ("x_m", "y_m"))
    p.write_text("0,0\n1,0\n2,1\n3,1\n")
    assert read_columns(p, ("x_m", "y_m"))["y_m"].tolist() == [0, 0, 1, 1]
    p.write_text("x,y\n0,0\n1,0\n2,1\n3,1\n")
    with pytest.raises(InputError, match="missing column 'x_m'"):
        read_columns(p, ("x_m", "y_m"))


@needs_db
def test_every_raceline_lies_within_its_track():
    # load_raceline raises InputError for a point outside the track; the database's lines keep
    # at least 0.2 m from the smoothed limits
    for path in sorted((DB / "racelines").glob("*.csv")):
        line = load_raceline(path, load_track(DB / "tracks" / path.name))
        assert min(line.w_left.min(), line.w_right.min()) > 0.2, path.name
        turns = line.turning / (2 * np.pi)         # whole turns: +-1, 0 for figure-eight Suzuka
        assert abs(turns - round(turns)) < 1e-9 and round(abs(turns)) == (0 if path.stem == "Suzuka" else 1)


@needs_db
def test_ordered_projection_stays_on_its_branch_at_suzukas_crossover():
    tr = load_track(DB / "tracks" / "Suzuka.csv")
    cols = read_columns(DB / "racelines" / "Suzuka.csv", ("x_m", "y_m"))
    steps = {}
    for ordered in (False, True):
        s, n = tr.project(cols["x_m"], cols["y_m"], ordered=ordered)
        d = np.diff(s)
        steps[ordered] = (d + tr.length / 2) % tr.length - tr.length / 2
        x, y = tr.offset_point(s, n)
        assert np.max(np.hypot(x - cols["x_m"], y - cols["y_m"])) < 1e-4  # (s, n) reproduce the points
    # plain nearest-point projection jumps to the bridge's other branch (~2.4 km away) ...
    assert np.max(np.abs(steps[False])) > 1000.0
    # ... the ordered one progresses by about the 5 m point spacing
    assert 0.0 < steps[True].min() and steps[True].max() < 10.0
