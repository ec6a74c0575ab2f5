"""CLI: inerter validate --json equals the library; artefact; plots; bad input exits 2 with one line."""

import copy
import json

import h5py
import numpy as np
import pytest
from rig_sessions import small_type1_car
from typer.testing import CliRunner

from cli.main import app
from inerter.config.node import ConfigNode
from inerter.parameters.params_file import read_params, write_params
from inerter.rig.format import read_rig, write_rig
from inerter.rig.virtual import simulate_session
from inerter.rig.virtual_config import load_session
from inerter.solver.estimation.config import load_settings
from inerter.solver.estimation.pipeline import estimate
from inerter.solver.validation.compare import validate_session

runner = CliRunner()

CFG = {
    "vehicle": "cli validate car",
    "seed": 5,
    "rates": {"internal": "600 Hz", "export": "60 Hz"},
    "sweep": {"f_start": "1 Hz", "f_end": "20 Hz", "duration": "10 s"},
    **small_type1_car(),
    "setups": [{"id": "s1", "inerter": True}],
    "runs": [
        {"setup": "s1", "mode": "heave", "amplitude": "10 mm"},
        {"setup": "s1", "mode": "pitch", "amplitude": "10 mm"},
        {"setup": "s1", "mode": "roll", "amplitude": "10 mm"},
    ],
}


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    d = tmp_path_factory.mktemp("cli_validate")
    sess, _ = simulate_session(load_session(ConfigNode(copy.deepcopy(CFG), "<test>")))
    rig = d / "rig.h5"
    write_rig(rig, sess, dtype="float32")
    params = d / "params.h5"
    write_params(params, estimate([rig], load_settings(None, layout="type1")), summary_json="{}")
    return d, rig, params


def test_validate_json_equals_library(files):
    d, rig, params = files
    out = d / "val.h5"
    r = runner.invoke(
        app,
        [
            "validate",
            str(params),
            str(rig),
            "-o",
            str(out),
            "--band",
            "1,15",
            "--json",
            "--plots",
            str(d / "plots"),
        ],
    )
    assert r.exit_code == 0, r.output
    rep = json.loads(r.stdout)
    lib = validate_session(read_params(params), read_rig(rig), band=(1.0, 15.0)).report
    assert rep["overall_error_full"] == pytest.approx(lib["overall_error_full"], rel=1e-9)
    for row, vals in lib["table_band"].items():
        for run, v in vals.items():
            assert rep["table_band"][row][run] == pytest.approx(v, rel=1e-9)
    with h5py.File(out, "r") as h5:
        assert h5.attrs["schema"] == "inerter-validation/1"
        assert json.loads(h5.attrs["summary"])["overall_error_band"] == pytest.approx(
            rep["overall_error_band"]
        )
        g = h5["runs"][next(iter(rep["runs"]))]
        res = g["residual/body_acc"][()]
        assert np.allclose(res, g["simulated/body_acc"][()] - g["measured/body_acc"][()])
    assert len(list((d / "plots").glob("validate_*.png"))) == 3
    # refuse overwrite
    r2 = runner.invoke(app, ["validate", str(params), str(rig), "-o", str(out)])
    assert r2.exit_code == 2 and "--force" in r2.output
    # human table
    r3 = runner.invoke(app, ["validate", str(params), str(rig), "-o", str(out), "--force"])
    assert r3.exit_code == 0 and "overall error" in r3.output and "Hub" in r3.output


@pytest.mark.parametrize(
    "args,needle",
    [
        (["--band", "20,5"], "--band"),
        (["--band", "abc"], "--band"),
    ],
)
def test_validate_bad_band(files, args, needle):
    d, rig, params = files
    out = d / "bad.h5"
    r = runner.invoke(app, ["validate", str(params), str(rig), "-o", str(out), *args])
    assert r.exit_code == 2
    assert needle in r.output and "Traceback" not in r.output
    assert len(r.output.strip().splitlines()) == 1
    assert not out.exists()


def test_validate_wrong_files(files):
    d, rig, params = files
    out = d / "bad2.h5"
    r = runner.invoke(app, ["validate", str(rig), str(rig), "-o", str(out)])  # a rig file is no params file
    assert r.exit_code == 2 and "schema" in r.output and not out.exists()
    r = runner.invoke(app, ["validate", str(params), str(d / "missing.h5"), "-o", str(out)])
    assert r.exit_code == 2 and "missing.h5" in r.output and not out.exists()
