"""CLI: sdof and design commands; --json equals the library, bad input exits 2 with one line."""

import json

import pytest
from typer.testing import CliRunner

from cli.main import app
from inerter.design.sdof import study
from inerter.design.weights import weight_distribution

runner = CliRunner()


def test_sdof_json_equals_api(tmp_path):
    r = runner.invoke(app, ["sdof", "--mass", "100", "--stiffness", "20 N/mm", "--damping", "1000",
                            "--inertance", "0,60,120", "--json", "-o", str(tmp_path / "s.h5"),
                            "--plots", str(tmp_path / "plots")])
    assert r.exit_code == 0, r.output
    rep = json.loads(r.stdout)
    api = study(100.0, 20000.0, 1000.0, [0, 60, 120])["cases"]
    for a, b in zip(rep["cases"], api, strict=True):
        assert a["damping_ratio"] == pytest.approx(b["damping_ratio"])
        assert a["settling_time_s"] == pytest.approx(b["settling_time_s"])
    assert (tmp_path / "plots" / "sdof_frf.png").stat().st_size > 1000
    # no overwrite without --force
    r2 = runner.invoke(app, ["sdof", "--mass", "100", "--stiffness", "20000", "--damping", "1000",
                             "-o", str(tmp_path / "s.h5")])
    assert r2.exit_code == 2 and "--force" in r2.output
    # show reads it back
    r3 = runner.invoke(app, ["show", str(tmp_path / "s.h5"), "--json"])
    assert r3.exit_code == 0
    assert json.loads(r3.stdout)["provenance"]["schema"] == "inerter-sdof/1"


@pytest.mark.parametrize("args", [
    ["sdof", "--mass", "100", "--stiffness", "20 N", "--damping", "1"],
    ["sdof", "--mass", "-1", "--stiffness", "20000", "--damping", "1"],
    ["design", "weights", "--corner-weights", "1,2,3"],
    ["design", "springs", "--corner-mass", "abc"],
])
def test_bad_input_exit_2_one_line(args):
    r = runner.invoke(app, args)
    assert r.exit_code == 2
    lines = [ln for ln in r.output.splitlines() if ln.strip()]
    assert len(lines) == 1 and lines[0].startswith("error:")
    assert "Traceback" not in r.output


def test_design_weights_json():
    r = runner.invoke(app, ["design", "weights", "--corner-weights", "97.7,95.7,168,173", "--json"])
    assert r.exit_code == 0
    assert json.loads(r.stdout) == pytest.approx(weight_distribution([97.7, 95.7, 168, 173]))


def test_design_springs_and_inerter_json():
    r = runner.invoke(app, ["design", "springs", "--corner-mass", "62.7", "--frequency", "3", "--json"])
    row = json.loads(r.stdout)["rows"][0]
    assert round(row["wheel_rate_n_mm"], 1) == 22.3 and round(row["spring_rate_n_mm"][0], 1) == 50.1
    r = runner.invoke(app, ["design", "inerter", "--inertia", "1.26 kg*cm^2", "--json"])
    assert round(json.loads(r.stdout)["cases"][0]["inertance_kg"], 1) == 19.4
