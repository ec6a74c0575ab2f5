"""CLI: inerter refine --json equals the library; the refined file is a params file validate
reads; bad input exits 2 with one line and no artefact."""

import copy
import json

import h5py
import pytest
from rig_sessions import EXP_TYRE, small_type1_car
from typer.testing import CliRunner

from cli.main import app
from inerter.config.node import ConfigNode
from inerter.parameters.params_file import read_params
from inerter.rig.format import write_rig
from inerter.rig.virtual import simulate_session
from inerter.rig.virtual_config import load_session
from inerter.solver.estimation.config import load_settings
from inerter.solver.refine.command import load_refine_settings, refine

runner = CliRunner()


def _exponential_tyre_car():
    """The small type-1 test car with the Table 5-6-like exponential tyre (the undeclared effect)."""
    car = small_type1_car()
    car["car"]["tyre"] = copy.deepcopy(EXP_TYRE)
    return car


CFG = {
    "vehicle": "cli refine car",
    "seed": 9,
    "rates": {"internal": "600 Hz", "export": "60 Hz"},
    "sweep": {"f_start": "1 Hz", "f_end": "22 Hz", "duration": "12 s"},
    **_exponential_tyre_car(),
    "setups": [{"id": "s1", "inerter": True}],
    "runs": [
        {"setup": "s1", "mode": "heave", "amplitude": "5 mm"},
        {"setup": "s1", "mode": "heave", "amplitude": "15 mm"},
        {"setup": "s1", "mode": "pitch", "amplitude": "10 mm"},
        {"setup": "s1", "mode": "roll", "amplitude": "10 mm"},
    ],
}
REFINE_YAML = """# declared model: type 1 with a linear tyre; two candidates keep the test short
network: type1
tyre: linear
refine:
  candidates: [tyre_nonlinear, damper_top_mount]
  folds: 2
"""


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    d = tmp_path_factory.mktemp("cli_refine")
    sess, _ = simulate_session(load_session(ConfigNode(copy.deepcopy(CFG), "<test>")))
    rig = d / "rig.h5"
    write_rig(rig, sess, dtype="float32")
    cfg = d / "refine.yaml"
    cfg.write_text(REFINE_YAML)
    return d, rig, cfg


def test_refine_json_equals_library_and_feeds_validate(files):
    d, rig, cfg = files
    out = d / "refined.h5"
    r = runner.invoke(
        app, ["refine", str(cfg), str(rig), "-o", str(out), "--json", "--plots", str(d / "plots")]
    )
    assert r.exit_code == 0, r.output
    rep = json.loads(r.stdout)
    settings = load_settings(ConfigNode({"network": "type1", "tyre": "linear"}, "<t>"))
    rs = load_refine_settings(
        ConfigNode({"candidates": ["tyre_nonlinear", "damper_top_mount"], "folds": 2}, "<t>")
    )
    lib, _ = refine([str(rig)], settings, rs)
    assert rep["effects_added"] == lib["effects_added"] == ["tyre_nonlinear"]
    assert rep["error_before"] == pytest.approx(lib["error_before"], rel=1e-9)
    assert rep["error_after"] == pytest.approx(lib["error_after"], rel=1e-9)
    assert set(rep["table_after"]) == set(lib["table_after"])
    # a normal params file: exponential tyre in the cars, refine entries in the table
    pf = read_params(out)
    assert pf.car.corners["FL"].tyre.model == "exponential"
    assert any(p["stage"] == "refine" and p["name"] == "n" for p in pf.parameters)
    with h5py.File(out, "r") as h5:
        assert h5.attrs["schema"] == "inerter-params/1"
        assert json.loads(h5.attrs["summary"])["effects_added"] == ["tyre_nonlinear"]
    assert (d / "plots" / "refine_errors.png").stat().st_size > 1000
    v = runner.invoke(app, ["validate", str(out), str(rig), "-o", str(d / "val.h5"), "--json"])
    assert v.exit_code == 0, v.output
    assert json.loads(v.stdout)["n_runs"] == 4
    r2 = runner.invoke(app, ["refine", str(cfg), str(rig), "-o", str(out)])
    assert r2.exit_code == 2 and "--force" in r2.output


@pytest.mark.parametrize(
    "text,needle",
    [
        ("network: type1\nrefine:\n  candidates: [warp_drive]\n", "warp_drive"),
        ("network: type1\nrefine:\n  fold: 3\n", "refine.fold"),
        ("network: type1\nrefine:\n  folds: 1\n", "refine.folds"),
        ("netwrok: type1\n", "netwrok"),
    ],
)
def test_refine_bad_config(files, text, needle):
    d, rig, _ = files
    cfg = d / "bad.yaml"
    cfg.write_text(text)
    out = d / "bad.h5"
    r = runner.invoke(app, ["refine", str(cfg), str(rig), "-o", str(out)])
    assert r.exit_code == 2, r.output
    assert needle in r.output and "Traceback" not in r.output
    assert len(r.output.strip().splitlines()) == 1
    assert not out.exists()


def test_refine_bad_tyre_option(files):
    d, rig, _ = files
    r = runner.invoke(app, ["refine", str(rig), "--tyre", "square", "-o", str(d / "x.h5")])
    assert r.exit_code == 2 and "--tyre" in r.output and not (d / "x.h5").exists()
