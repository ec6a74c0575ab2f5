"""`inerter lts` through the CLI: --json equals the library, the artefact, plots, bad inputs exit 2."""

import json
import math
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

import inerter.solver.ocp.lap as lap_mod
from cli.main import app
from inerter.artefact import read_artefact
from inerter.solver.ocp.lap import read_lap, run_lts

ROOT = Path(__file__).resolve().parents[2]
CAR = ROOT / "configs" / "cars" / "f1_shanghai.yaml"


@pytest.fixture(autouse=True)
def _quiet(monkeypatch):
    monkeypatch.setenv("INERTER_NO_PROGRESS", "1")


def _line_csv(path: Path, a=500.0, b=250.0, n=600, nan=False):
    """A smooth closed superellipse (long straights, tight ends), ~5 m point spacing."""
    t = np.linspace(0, 2 * math.pi, n, endpoint=False)
    x = a * np.sign(np.cos(t)) * np.abs(np.cos(t)) ** 0.5
    y = b * np.sign(np.sin(t)) * np.abs(np.sin(t)) ** 0.5
    if nan:
        x[10] = np.nan
    rows = "\n".join(f"{xi:.6f},{yi:.6f}" for xi, yi in zip(x, y, strict=True))
    path.write_text("# x_m,y_m\n" + rows + "\n")
    return path


@pytest.fixture()
def cfg(tmp_path):
    _line_csv(tmp_path / "line.csv")
    p = tmp_path / "lts.yaml"
    p.write_text(
        f"car: {CAR}\nline: line.csv\nmethod: qss\nstep: 5 m\nsectors: [1000 m, 2000 m]\nseed: 3\n"
        "qss: {curvature_filter: 10 m}\n"
    )
    return p


def test_json_equals_library_and_artefact(cfg, tmp_path):
    out = tmp_path / "lap.h5"
    res = CliRunner().invoke(app, ["lts", str(cfg), "-o", str(out), "--json"])
    assert res.exit_code == 0, res.output
    rep = json.loads(res.stdout)
    lib = run_lts(cfg, output=tmp_path / "lap2.h5", progress=False)
    for key in (
        "lap_time_s",
        "sector_times_s",
        "sector_bounds_m",
        "converged",
        "method",
        "v_max_kmh",
        "line_length_m",
        "n_points",
    ):
        assert rep[key] == lib[key], key  # same code path and inputs: identical numbers
    assert rep["method"] == "qss" and rep["converged"] is True and "solve_time_s" in rep
    assert sum(rep["sector_times_s"]) == pytest.approx(rep["lap_time_s"], rel=1e-12)
    with read_artefact(out, "inerter-lap/1") as h5:
        assert json.loads(h5.attrs["summary"])["lap_time_s"] == rep["lap_time_s"]
        assert json.loads(h5.attrs["seeds"]) == {"road": 3}
    lap = read_lap(out)
    assert lap.lap_time_s == rep["lap_time_s"]
    for k in ("v", "t", "gear", "fz_fl", "alpha_fl", "kappa_rl", "cl_a", "h_front", "throttle", "brake"):
        assert k in lap.histories
    assert lap.histories["t"][-1] == pytest.approx(rep["lap_time_s"])
    assert lap.car["name"].startswith("F1") and lap.car["mass_kg"] == 733.0
    assert lap.car["tyres"]["rear"]["mu_y"] == 2.15 and lap.car["gearbox"]["ratios"][0] == 25.0
    # refuses to overwrite, --force overwrites
    again = CliRunner().invoke(app, ["lts", str(cfg), "-o", str(out)])
    assert again.exit_code == 2 and "--force" in again.stderr
    assert CliRunner().invoke(app, ["lts", str(cfg), "-o", str(out), "--force", "--json"]).exit_code == 0


def test_plots_and_overrides(cfg, tmp_path):
    out = tmp_path / "lap.h5"
    gen = ROOT / "configs" / "cars" / "generic_formula.yaml"
    res = CliRunner().invoke(
        app,
        ["lts", str(cfg), "-o", str(out), "--car", str(gen), "--plots", str(tmp_path / "plots"), "--json"],
    )
    assert res.exit_code == 0, res.output
    rep = json.loads(res.stdout)
    assert rep["car"].startswith("generic")
    names = {Path(p).name for p in rep["plots"]}
    assert {
        "line_speed.png",
        "speed_gear.png",
        "controls.png",
        "ride_aero.png",
        "ggv.png",
        "tyre_loads.png",
        "slips.png",
    } <= names
    assert all(Path(p).stat().st_size > 1000 for p in rep["plots"])


def test_trail_braking_from_the_config(cfg, tmp_path):
    # qss.trail_braking: the envelope's limit while braking reaches the artefact, and the lap
    # (the same car and line) is the library's
    text = cfg.read_text().replace("curvature_filter: 10 m", "curvature_filter: 10 m, trail_braking: true")
    cfg.write_text(text)
    out = tmp_path / "tb.h5"
    res = CliRunner().invoke(app, ["lts", str(cfg), "-o", str(out), "--json"])
    assert res.exit_code == 0, res.output
    rep = json.loads(res.stdout)
    assert rep["lap_time_s"] == run_lts(cfg, output=tmp_path / "tb2.h5", progress=False)["lap_time_s"]
    lap = read_lap(out)
    assert np.all(lap.ggv["ay_brk"] >= lap.ggv["ay_max"]) and np.any(lap.ggv["ay_brk"] > lap.ggv["ay_max"])


@pytest.mark.parametrize(
    "edit, args, match",
    [
        (lambda t: t.replace("method: qss", "method: qss\nmethd: mloa"), [], "methd: unknown key"),
        (lambda t: t.replace("step: 5 m", "step: five"), [], "step: cannot parse 'five'"),
        (lambda t: t.replace("step: 5 m", "step: 500 m"), [], "step: value 500 m out of range"),
        (lambda t: t.replace("line: line.csv", "line: none.csv"), [], "line: file not found"),
        (lambda t: t.replace("line: line.csv", "line: nan.csv"), [], "nan.csv"),
        (
            lambda t: t.replace("curvature_filter: 10 m", "curvature_fltr: 10 m"),
            [],
            "qss.curvature_fltr: unknown key",
        ),
        (lambda t: t.replace("sectors: [1000 m, 2000 m]", "sectors: [2000 m, 1000 m]"), [], "sectors"),
        (
            lambda t: t.replace("curvature_filter: 10 m", "curvature_filter: 10 m, trail_braking: maybe"),
            [],
            "qss.trail_braking",
        ),
        (lambda t: t, ["--method", "foo"], "--method: unknown method 'foo'"),
        (lambda t: t, ["--method", "mloa"], "track"),
        (lambda t: t, ["--car", "nocar.yaml"], "nocar.yaml: --car: file not found"),
    ],
)
def test_bad_inputs_exit_2_with_one_line(cfg, tmp_path, edit, args, match):
    _line_csv(tmp_path / "nan.csv", nan=True)
    cfg.write_text(edit(cfg.read_text()))
    out = tmp_path / "bad.h5"
    res = CliRunner().invoke(app, ["lts", str(cfg), "-o", str(out), *args])
    assert res.exit_code == 2, res.output
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and match in lines[0] and "Traceback" not in res.output
    assert not out.exists()  # no partial artefact


def test_a_bad_method_setting_is_refused_before_any_work(tmp_path, monkeypatch):
    # the method's settings are parsed at load, before the car, the track and the planned line

    def no_planning(*args, **kwargs):
        raise AssertionError("the line was planned before the settings were checked")

    monkeypatch.setattr(lap_mod, "planned_line", no_planning)
    text = (ROOT / "configs" / "lts" / "demo_bahrain_mloa.yaml").read_text()
    bad = tmp_path / "bad.yaml"
    bad.write_text(text.replace("mloa:", "mloa:\n  speed_driver: {model: pid, kp: -0.6}", 1)
                   .replace("../../tracks/", f"{ROOT / 'tracks'}/")
                   .replace("../cars/", f"{ROOT / 'configs' / 'cars'}/"))
    out = tmp_path / "bad.h5"
    res = CliRunner().invoke(app, ["lts", str(bad), "-o", str(out), "--json"])
    assert res.exit_code == 2, res.output
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and "mloa.speed_driver.kp: -0.6 out of range (expected >= 0)" in lines[0]
    assert not out.exists()


@pytest.mark.parametrize(
    "extra, match",
    [
        ([], "f1_shanghai.yaml: ride: the MLOA needs a suspension model"),
        (["--params", str(ROOT / "configs" / "cars" / "thesis_test_car.yaml")],
         "f1_shanghai.yaml: mass.yaw_inertia: not given"),
    ],
)
def test_a_car_the_mloa_cannot_drive_is_refused_before_any_work(tmp_path, monkeypatch, extra, match):
    # the TUM F1 car has neither a suspension nor a yaw inertia (its QSS needs neither): the MLOA
    # says which file lacks what, before planning a line or computing its QSS reference

    def no_planning(*args, **kwargs):
        raise AssertionError("the line was planned before the car was checked")

    monkeypatch.setattr(lap_mod, "planned_line", no_planning)
    out = tmp_path / "bad.h5"
    res = CliRunner().invoke(app, ["lts", str(ROOT / "configs" / "lts" / "demo_bahrain_mloa.yaml"),
                                   "--car", str(CAR), "-o", str(out), "--json", *extra])
    assert res.exit_code == 2, res.output
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and match in lines[0] and "Traceback" not in res.output
    assert not out.exists()


def test_params_of_the_wrong_schema_exit_2(cfg, tmp_path):
    lap = tmp_path / "lap.h5"
    assert CliRunner().invoke(app, ["lts", str(cfg), "-o", str(lap)]).exit_code == 0
    res = CliRunner().invoke(app, ["lts", str(cfg), "-o", str(tmp_path / "b.h5"), "--params", str(lap)])
    assert res.exit_code == 2 and "inerter-params/1" in res.stderr


def test_shipped_demo_config_runs(tmp_path):
    rep = run_lts(
        ROOT / "configs" / "lts" / "demo_bahrain_qss.yaml", output=tmp_path / "d.h5", progress=False
    )
    # tracks/bahrain.yaml: 5412 m centreline; the minimum-curvature line within it is a little longer
    assert rep["converged"] and rep["line"] == "min_curvature" and 5300 < rep["line_length_m"] < 5500
    # a ~150 km/h small formula car on a 5.4 km circuit: between 100 and 200 s
    assert 100.0 < rep["lap_time_s"] < 200.0


def test_mloa_method_dispatches_with_the_qss_reference(cfg, tmp_path, monkeypatch):
    """--method mloa hands car, track, settings, ride and the QSS speed profile to solve_mloa."""
    import inerter.solver.ocp.mloa as mloa

    seen = {}

    def fake_solve(car, track, settings, ride=None, road=None, progress=True, *, lines=None, v_ref=None):
        seen.update(car=car, track=track, settings=settings, ride=ride, v_ref=v_ref)
        s = np.linspace(0.0, track.length, 50)
        return {
            "method": "mloa",
            "lap_time_s": 99.0,
            "converged": True,
            "solve_time_s": 1.5,
            "s": s,
            "histories": {"speed": np.full(50, 40.0), "v": np.full(50, 0.3)},
            "iterations": 7,
            "max_track_excess_m": -0.05,
            "within_track": True,
            "slip_limit_rad": 0.2,
            "polish": {"taken": True, "converged": True, "status": "converged", "iterations": 4,
                       "n_evaluations": 5, "carries": 0, "lap_before_s": 99.2, "lap_after_s": 99.0},
            "load_modes": {"freq_hz": np.array([10.0, 15.0, 20.0]), "vertical": np.ones((3, 2)),
                           "full": np.full((3, 2), 2.0),
                           "peaks_hz": {"linearised": {"body": [np.nan, 3.0], "hub": [15.0, 15.5],
                                                       "hub_full": [13.0, 13.5]},
                                        "spectrum": {"body": [3.5, 3.6], "hub": [12.9, 12.8]}}},
        }

    monkeypatch.setattr(mloa, "solve_mloa", fake_solve)
    # the F1 car has no suspension for a real MLOA: the load-time car check (tested on its own,
    # test_a_car_the_mloa_cannot_drive_is_refused_before_any_work) is not what this test is about
    monkeypatch.setattr(lap_mod, "_check_lap_car", lambda *args: None)
    _line_csv(tmp_path / "track.csv")
    txt = (tmp_path / "track.csv").read_text().replace("# x_m,y_m", "# x_m,y_m,w_tr_right_m,w_tr_left_m")
    lines = [ln + ",6.0,6.0" if not ln.startswith("#") and ln else ln for ln in txt.splitlines()]
    (tmp_path / "track.csv").write_text("\n".join(lines) + "\n")
    cfg.write_text(cfg.read_text() + "track: track.csv\n")
    res = CliRunner().invoke(
        app, ["lts", str(cfg), "-o", str(tmp_path / "m.h5"), "--method", "mloa", "--json"]
    )
    assert res.exit_code == 0, res.output
    rep = json.loads(res.stdout)
    assert rep["method"] == "mloa" and rep["lap_time_s"] == 99.0 and rep["iterations"] == 7
    assert rep["within_track"] is True and rep["max_track_excess_m"] == -0.05
    assert rep["slip_limit_rad"] == 0.2              # the bound the window NLPs used
    # what the whole-lap solve after the sweeps did, in the --json summary and the artefact
    assert rep["polish"]["lap_before_s"] == 99.2 and rep["polish"]["taken"] is True
    import h5py

    with h5py.File(tmp_path / "m.h5", "r") as h5:
        assert json.loads(h5.attrs["summary"])["polish"] == rep["polish"]
    assert seen["v_ref"][1].min() > 0 and rep["qss_lap_time_s"] > 0  # QSS profile as the reference
    assert seen["car"].name.startswith("F1")
    lap = read_lap(tmp_path / "m.h5")
    # the MLOA's "v" (lateral velocity) is kept as v_lateral; the lap's v is its speed
    assert lap.histories["v"][0] == 40.0 and lap.histories["v_lateral"][0] == 0.3
    assert rep["v_max_kmh"] == pytest.approx(144.0)
    # the tyre loads' modes (lap_linear.lap_load_modes) in the summary (NaN as null) and the
    # linearised FRFs in the artefact
    assert rep["tyre_load_peaks_hz"]["linearised"]["hub"] == [15.0, 15.5]
    assert rep["tyre_load_peaks_hz"]["linearised"]["body"][0] is None
    assert lap.info["tyre_load_peaks_hz"]["spectrum"]["hub"] == [12.9, 12.8]
    np.testing.assert_array_equal(lap.load_frf["full"], np.full((3, 2), 2.0))
    np.testing.assert_array_equal(lap.load_frf["freq_hz"], [10.0, 15.0, 20.0])
    human = CliRunner().invoke(app, ["lts", str(cfg), "-o", str(tmp_path / "m2.h5"), "--method", "mloa"])
    assert human.exit_code == 0, human.output
    assert "hub 15.0 / 15.5 (linearised" in human.output and "body 3.5 / 3.6" in human.output


def test_params_set_the_quasi_static_heave_rates(cfg, tmp_path):
    from inerter.artefact import write_artefact, write_tree
    from inerter.model.vehicle.ride_link import heave_rates
    from inerter.parameters.car import CarParameters

    ride = CarParameters.load(ROOT / "configs" / "cars" / "thesis_test_car.yaml")
    params = tmp_path / "params.h5"
    write_artefact(params, "inerter-params/1", lambda h5: write_tree(h5.create_group("car"), ride.to_tree()))
    gen = ROOT / "configs" / "cars" / "generic_formula.yaml"
    base = ["lts", str(cfg), "--car", str(gen), "--json"]
    r0 = CliRunner().invoke(app, [*base, "-o", str(tmp_path / "a.h5")])
    r1 = CliRunner().invoke(app, [*base, "-o", str(tmp_path / "b.h5"), "--params", str(params)])
    assert r0.exit_code == 0 and r1.exit_code == 0, r1.output
    a, b = json.loads(r0.stdout), json.loads(r1.stdout)
    assert "heave_rates_N_per_m" not in a
    assert b["heave_rates_N_per_m"] == pytest.approx(list(heave_rates(ride)), rel=1e-12)
    # different springs -> different quasi-static ride heights -> a different (map-aero) lap
    assert b["lap_time_s"] != a["lap_time_s"]
    assert str(params) in json.loads(read_artefact_inputs(tmp_path / "b.h5"))


def read_artefact_inputs(path):
    with read_artefact(path, "inerter-lap/1") as h5:
        return h5.attrs["inputs"]


def test_qss_ride_json_equals_library_and_sees_the_road(cfg, tmp_path):
    # qss-ride (docs/lts.md): the ride set of --params (a car ride YAML), the road of the config
    ride = ROOT / "configs" / "cars" / "thesis_test_car.yaml"
    gen = ROOT / "configs" / "cars" / "generic_formula.yaml"
    cfg.write_text(
        cfg.read_text().replace("method: qss", "method: qss-ride").replace("qss: {", "qss-ride: {dv: 1 m/s, ")
        + "road: {iso_class: C, ds: 0.1 m}\n"
    )
    out = tmp_path / "ride.h5"
    args = ["lts", str(cfg), "--car", str(gen), "--params", str(ride), "-o", str(out), "--json"]
    res = CliRunner().invoke(app, args)
    assert res.exit_code == 0, res.output
    rep = json.loads(res.stdout)
    lib = run_lts(cfg, output=tmp_path / "lib.h5", car=gen, params=ride, progress=False)
    for key in ("lap_time_s", "sector_times_s", "sigma_cpl_front_mean_N", "grip_factor_front_min"):
        assert rep[key] == pytest.approx(lib[key], rel=1e-12)
    assert rep["method"] == "qss-ride" and rep["sigma_cpl_front_mean_N"] > 0
    lap = read_lap(out)
    assert lap.method == "qss-ride" and lap.histories["sigma_rh_rear"].shape == lap.histories["s"].shape
    plain = run_lts(cfg, output=tmp_path / "plain.h5", car=gen, params=ride, method="qss", progress=False)
    assert rep["lap_time_s"] > plain["lap_time_s"]  # a rough road costs time
    bad = cfg.read_text().replace("qss-ride: {", "qss-ride: {tyre_nodes: 0, ")
    cfg.write_text(bad)
    res = CliRunner().invoke(app, ["lts", str(cfg), "--car", str(gen), "--params", str(ride),
                                   "-o", str(tmp_path / "bad.h5")])
    assert res.exit_code == 2 and "tyre_nodes" in res.stderr and len(res.stderr.strip().splitlines()) == 1
    assert not (tmp_path / "bad.h5").exists()


def test_mloa_on_a_planned_line_takes_its_reference_on_its_own_lines(cfg, tmp_path, monkeypatch):
    """line: min_curvature with --method mloa: solve_mloa plans its own lines within its own
    limits and its reference is the QSS on their minimum-curvature line (none is handed in); the
    reported QSS lap is on that same line (docs/lts.md session 12)."""
    import inerter.solver.ocp.mloa as mloa
    from inerter.solver.ocp.mloa import MloaSettings
    from inerter.solver.ocp.mloa_inputs import default_lines, mcp_path
    from inerter.solver.ocp.qss import solve_qss

    seen = {}

    def fake_solve(car, track, settings, ride=None, road=None, progress=True, *, lines=None, v_ref=None):
        seen.update(car=car, track=track, lines=lines, v_ref=v_ref)
        return {"method": "mloa", "lap_time_s": 99.0, "converged": True, "solve_time_s": 1.5,
                "s": np.linspace(0.0, track.length, 50), "histories": {"speed": np.full(50, 40.0)}}

    monkeypatch.setattr(mloa, "solve_mloa", fake_solve)
    # the F1 car has no suspension for a real MLOA: the load-time car check (tested on its own,
    # test_a_car_the_mloa_cannot_drive_is_refused_before_any_work) is not what this test is about
    monkeypatch.setattr(lap_mod, "_check_lap_car", lambda *args: None)
    _line_csv(tmp_path / "track.csv")
    txt = (tmp_path / "track.csv").read_text().replace("# x_m,y_m", "# x_m,y_m,w_tr_right_m,w_tr_left_m")
    lines = [ln + ",6.0,6.0" if not ln.startswith("#") and ln else ln for ln in txt.splitlines()]
    (tmp_path / "track.csv").write_text("\n".join(lines) + "\n")
    cfg.write_text(cfg.read_text().replace("line: line.csv", "line: min_curvature") + "track: track.csv\n")
    res = CliRunner().invoke(app, ["lts", str(cfg), "-o", str(tmp_path / "m.h5"), "--method", "mloa",
                                   "--json"])
    assert res.exit_code == 0, res.output
    rep = json.loads(res.stdout)
    assert seen["v_ref"] is None and "min_curvature" in seen["lines"]
    own = default_lines(seen["track"], MloaSettings())
    np.testing.assert_allclose(seen["lines"]["min_curvature"], own["min_curvature"])
    qss = solve_qss(seen["car"], mcp_path(seen["track"], own))["lap_time_s"]
    assert rep["qss_lap_time_s"] == pytest.approx(qss)


def test_a_car_none_of_the_fixtures_has_gets_a_flying_lap_that_ends_as_it_starts(tmp_path):
    # the TUM F1 car with a yaw and a pitch inertia (its own config has none) on the shipped
    # hairpin, driven by the thesis test car's suspension.  Its whole-lap solve from the sweeps'
    # start ends 0.44 m/s faster than it starts; carrying the start to the end crept up by
    # 0.1-0.4 m/s per carry and the lap was reported unconverged (21.140 s, session 29).  The
    # solve that owns the start speed (session 30) ends it within 0.01 m/s of its start, 21.078 s
    car = tmp_path / "f1_inertias.yaml"
    car.write_text(CAR.read_text().replace("  total: 733 kg", "  total: 733 kg\n  yaw_inertia: 1000 kg*m^2\n"
                                                             "  pitch_inertia: 900 kg*m^2", 1))
    out = tmp_path / "lap.h5"
    res = CliRunner().invoke(app, ["lts", str(ROOT / "configs" / "lts" / "demo_bahrain_mloa.yaml"),
                                   "--car", str(car), "--track", str(ROOT / "tracks" / "hairpin.yaml"),
                                   "--params", str(ROOT / "configs" / "cars" / "thesis_test_car.yaml"),
                                   "-o", str(out), "--json"])
    assert res.exit_code == 0, res.output
    rep = json.loads(res.stdout)
    assert rep["converged"] and rep["within_track"]
    assert rep["polish"]["taken"] and rep["polish"]["carries"] == 0
    u = read_lap(out).histories["u"]
    # FLYING_TOL (0.1 m/s) is what "ends as it starts" means; the penalty holds ~0.01 m/s here
    assert abs(u[-1] - u[0]) <= 0.02
    # the band around our QSS on the same car, line and limits
    assert -0.03 <= rep["lap_time_s"] / rep["qss_lap_time_s"] - 1.0 <= 0.02
