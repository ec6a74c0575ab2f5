"""`inerter optimise` through the CLI: --json equals the library report, bad input exits 2, resume."""

import json
from pathlib import Path

import h5py
import numpy as np
import pytest
from typer.testing import CliRunner

from cli.main import app
from inerter.artefact import read_artefact, write_artefact, write_tree
from inerter.objectives.optimise import run_optimise
from inerter.parameters.car import CarParameters

ROOT = Path(__file__).resolve().parents[2]
CAR = ROOT / "configs" / "cars" / "thesis_test_car.yaml"

TINY = """
seed: 3
design:
  front.c_s: {design: [850 N*s/m, 3500 N*s/m], doe: [750 N*s/m, 4000 N*s/m]}
  rear.c_s:  {design: [850 N*s/m, 3500 N*s/m], doe: [750 N*s/m, 4000 N*s/m]}
  front.b_s: {design: [1 kg, 40 kg], doe: [0 kg, 45 kg]}
layouts:
  conventional: {inerter: false}
  inerter: {inerter: true}
objectives: {frequency: {points: 60}, road: {kind: iso8608, class: A}}
doe: {points: [12, 12, 14], validation: 6, kriging_starts: 1}
nsga: {population: 12, generations: 4}
sqp: {maxiter: 5}
"""


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    d = tmp_path_factory.mktemp("opt")
    car = CarParameters.load(CAR)
    params = d / "params.h5"
    write_artefact(params, "inerter-params/1", lambda h5: write_tree(h5.create_group("car"), car.to_tree()))
    cfg = d / "tiny.yaml"
    cfg.write_text(TINY)
    return d, params, cfg


def _strip(rep):
    rep = dict(rep)
    rep.pop("wall_time_s", None)
    rep.pop("output", None)
    return rep


def test_json_equals_library_and_artefact(files):
    d, params, cfg = files
    out = d / "pareto_cli.h5"
    res = CliRunner().invoke(
        app,
        ["optimise", str(cfg), "--params", str(params), "-o", str(out), "--json", "--plots", str(d / "pl")],
    )
    assert res.exit_code == 0, res.output
    cli_rep = json.loads(res.stdout)
    assert {p.name for p in (d / "pl").iterdir()} == {"pareto_3d.png", "pareto_2d.png"}
    assert cli_rep.pop("plots") == [str(d / "pl" / "pareto_3d.png"), str(d / "pl" / "pareto_2d.png")]
    lib_rep = run_optimise(cfg, params, d / "pareto_lib.h5")
    assert json.dumps(_strip(cli_rep), sort_keys=True) == json.dumps(
        _strip(json.loads(json.dumps(lib_rep))), sort_keys=True
    )
    assert cli_rep["layouts"]["conventional"]["variables"] == ["front.c_s", "rear.c_s"]  # b_s dropped
    assert cli_rep["layouts"]["inerter"]["variables"] == ["front.c_s", "rear.c_s", "front.b_s"]
    with read_artefact(out, "inerter-pareto/1") as h5:
        assert json.loads(h5.attrs["summary"])["objectives"] == ["J1", "J2", "J3"]
        g = h5["layouts/inerter/pareto"]
        X, V = g["X"][()], g["values"][()]
        assert V.shape == (len(X), 6) and np.all(np.isfinite(V))
        assert h5["layouts/inerter/surrogates/J3/X"].shape[0] == 14
        # the stored surrogate (training data + theta, no pickle) rebuilds to the same predictions
        from inerter.artefact import read_tree
        from inerter.solver.optimiser.surrogate import KrigingSurrogate

        sur = KrigingSurrogate.from_tree(read_tree(h5["layouts/inerter/surrogates/J2"]))
        val = h5["layouts/inerter/validation"]
        np.testing.assert_array_equal(sur.predict(val["X"][()]), val["predicted"][()][:, 1])
    assert not Path(str(out) + ".partial").exists()


def test_resume_after_kill_gives_same_file(files, tmp_path, monkeypatch):
    d, params, cfg = files
    from inerter.solver.optimiser import checkpoint as ck

    out = tmp_path / "p.h5"
    orig = ck.Checkpoint.record
    n = {"k": 0}

    def dying(self, batch, o):
        orig(self, batch, o)
        n["k"] += 1
        if n["k"] == 9:  # inside the inerter layout's DoE (chunks of 8 points)
            raise KeyboardInterrupt

    monkeypatch.setattr(ck.Checkpoint, "record", dying)
    res = CliRunner().invoke(app, ["optimise", str(cfg), "--params", str(params), "-o", str(out)])
    assert res.exit_code == 130 and not out.exists() and Path(str(out) + ".partial").exists()
    monkeypatch.setattr(ck.Checkpoint, "record", orig)
    res = CliRunner().invoke(app, ["optimise", str(cfg), "--params", str(params), "-o", str(out), "--resume"])
    assert res.exit_code == 0, res.output
    ref = d / "pareto_lib.h5"
    if not ref.exists():
        run_optimise(cfg, params, ref)
    with h5py.File(out) as a, h5py.File(ref) as b:
        for lay in ("conventional", "inerter"):
            for k in ("pareto/X", "pareto/values", "doe/values", "nsga/F"):
                np.testing.assert_array_equal(a[f"layouts/{lay}/{k}"][()], b[f"layouts/{lay}/{k}"][()])


@pytest.mark.parametrize(
    "edit,needle",
    [
        ("doe: {points: [12, 12, 14], validation: 6, kriging_starts: 1}", "doe.points"),
        ("  front.b_s: {design: [1 kg, 40 kg], doe: [0 kg, 45 kg]}", "front.b_s"),
        ("nsga: {population: 12, generations: 4}", "nsga.popsize"),
        ("objectives: {frequency: {points: 60}, road: {kind: iso8608, class: A}}", "objectives.road.class"),
    ],
)
def test_bad_config_one_line_exit_2(files, tmp_path, edit, needle):
    d, params, cfg = files
    bad_line = {
        "doe.points": "doe: {points: [12, 12], validation: 6}",
        "front.b_s": "  front.b_s: {design: [1 kg, 40 kg], doe: [2 kg, 45 kg]}",
        "nsga.popsize": "nsga: {popsize: 12}",
        "objectives.road.class": "objectives: {road: {kind: iso8608, class: Z}}",
    }[needle]
    p = tmp_path / "bad.yaml"
    p.write_text(TINY.replace(edit, bad_line))
    out = tmp_path / "o.h5"
    res = CliRunner().invoke(app, ["optimise", str(p), "--params", str(params), "-o", str(out)])
    assert res.exit_code == 2
    err = res.stderr.strip()
    assert len(err.splitlines()) == 1 and str(p) in err and needle in err and "Traceback" not in err
    assert not out.exists()


def test_bad_params_and_existing_output(files, tmp_path):
    d, params, cfg = files
    rig = tmp_path / "wrong.h5"
    write_artefact(rig, "inerter-lap/1", lambda h5: None)
    res = CliRunner().invoke(app, ["optimise", str(cfg), "--params", str(rig), "-o", str(tmp_path / "o.h5")])
    assert res.exit_code == 2 and "schema" in res.stderr and len(res.stderr.strip().splitlines()) == 1
    unknown = tmp_path / "unk.yaml"
    unknown.write_text(TINY.replace("front.b_s:", "front.x_s:"))
    res = CliRunner().invoke(
        app, ["optimise", str(unknown), "--params", str(params), "-o", str(tmp_path / "o.h5")]
    )
    assert res.exit_code == 2 and "design.front.x_s" in res.stderr
    exists = tmp_path / "exists.h5"
    exists.write_text("x")
    res = CliRunner().invoke(app, ["optimise", str(cfg), "--params", str(params), "-o", str(exists)])
    assert res.exit_code == 2 and "--force" in res.stderr


def test_spectrum_target(files, tmp_path):
    d, params, cfg = files
    p = tmp_path / "spec.yaml"
    p.write_text(
        TINY.replace("objectives: {", "objectives: {target: spectrum, ").replace(
            "  conventional: {inerter: false}\n", ""
        )
    )
    rep = run_optimise(p, params, tmp_path / "s.h5")
    assert rep["objectives"] == ["S1", "S2", "S3"] and list(rep["layouts"]) == ["inerter"]
    with read_artefact(tmp_path / "s.h5", "inerter-pareto/1") as h5:
        g = h5["layouts/inerter/pareto"]
        np.testing.assert_array_equal(g["F_true"][()], g["values"][()][:, 3:])
        assert set(h5["layouts/inerter/surrogates"]) == {"S1", "S2", "S3"}


def test_params_without_car_or_setup(files, tmp_path):
    d, params, cfg = files
    empty = tmp_path / "empty.h5"
    write_artefact(empty, "inerter-params/1", lambda h5: None)
    res = CliRunner().invoke(
        app, ["optimise", str(cfg), "--params", str(empty), "-o", str(tmp_path / "o.h5")]
    )
    assert res.exit_code == 2 and "no /car group" in res.stderr and str(empty) in res.stderr
    p = tmp_path / "setup.yaml"
    p.write_text(TINY.replace("seed: 3", "seed: 3\nsetup: B"))
    res = CliRunner().invoke(app, ["optimise", str(p), "--params", str(params), "-o", str(tmp_path / "o.h5")])
    assert res.exit_code == 2 and "setups/B/car" in res.stderr
