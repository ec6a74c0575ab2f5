"""``inerter rig import``: --json equals the library report; every bad input is exit 2, one line,
no output file."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import h5py
import numpy as np
import pytest
import yaml
from typer.testing import CliRunner

from cli.main import app
from inerter.rig import read_rig
from inerter.rig.importer import import_rig

FIXTURES = Path(__file__).resolve().parents[1] / "fixtures" / "rig_csv"
CONFIG = FIXTURES / "rig_import.yaml"


@pytest.fixture(autouse=True)
def _quiet(monkeypatch):
    monkeypatch.setenv("INERTER_NO_PROGRESS", "1")


def _invoke(*args):
    return CliRunner().invoke(app, ["rig", "import", *map(str, args)])


def test_json_equals_library_and_file_reads_back(tmp_path):
    out = tmp_path / "session.h5"
    res = _invoke(CONFIG, "-o", out, "--json", "--plots", tmp_path / "plots")
    assert res.exit_code == 0, res.output
    rep = json.loads(res.stdout)
    lib = import_rig(CONFIG, tmp_path / "lib.h5")
    assert rep.pop("output") == str(out) and lib.pop("output") == str(tmp_path / "lib.h5")
    assert sorted(Path(p).name for p in rep.pop("plots")) == ["heave_20.png", "warp_4.png"]
    assert rep == lib
    s = read_rig(out)
    assert list(s.runs) == ["heave_20", "warp_4"] and s.sample_rate_hz == 50.0
    raw = np.loadtxt(FIXTURES / "heave_20.csv", delimiter=",", skiprows=3)
    np.testing.assert_allclose(s.runs["heave_20"].signals["actuator_disp"][0], raw[:, 1] * 1e-3, rtol=1e-14)
    with h5py.File(out) as h5:
        summary = json.loads(h5.attrs["summary"])
        assert summary["runs"]["warp_4"]["mode"] == "warp" and h5.attrs["config_text"] == CONFIG.read_text()
        assert set(json.loads(h5.attrs["inputs"])) == {str(CONFIG), str(FIXTURES / "heave_20.csv"),
                                                       str(FIXTURES / "warp_4.csv")}


def test_human_output_and_refusal_to_overwrite(tmp_path):
    out = tmp_path / "s.h5"
    assert _invoke(CONFIG, "-o", out).exit_code == 0
    res = _invoke(CONFIG, "-o", out)
    assert res.exit_code == 2 and "output exists; pass --force" in res.output
    assert _invoke(CONFIG, "-o", out, "--force").exit_code == 0


def _set(path, value):
    """Edit the config: path is a list of keys/indices; value None deletes the key."""
    def edit(cfg, _csv):
        node = cfg
        for k in path[:-1]:
            node = node[k]
        if value is None:
            del node[path[-1]]
        else:
            node[path[-1]] = value
    return edit


def _csv(name, fn):
    def edit(_cfg, folder):
        p = folder / name
        lines = p.read_text().splitlines()
        p.write_text("\n".join(fn(lines)) + "\n")
    return edit


def _cell(row, col, text):
    """Replace one cell (data row index, column index) of a fixture CSV (3 header lines)."""
    def fn(lines):
        cells = lines[3 + row].split(",")
        cells[col] = text
        lines[3 + row] = ",".join(cells)
        return lines
    return fn


BAD = {
    # id: (edit, phrase of the one-line message)
    "typo_key": (_set(["static", "wheelbse"], "1.6 m"), "static.wheelbse: unknown key"),
    "missing_static": (_set(["static", "track_rear"], None), "static.track_rear: missing required key"),
    "missing_quantity": (_set(["channels", "hub_acc"], None), "channels.hub_acc: missing required key"),
    "unknown_quantity": (_set(["channels", "wheel_acc"], {"unit": "g", "columns": ["a", "b", "c", "d"]}),
                         "channels.wheel_acc: unknown key"),
    "three_columns": (_set(["channels", "pad_load", "columns"], ["Load_FL", "Load_FR", "Load_RL"]),
                      "channels.pad_load.columns"),
    "mV_without_calibration": (_set(["channels", "hub_acc", "sensitivity"], None),
                               "channels.hub_acc.unit: 'mV' is not a m/s^2 quantity (expected a m/s^2 unit, "
                               "or a sensitivity such as '100 mV/g')"),
    "wrong_dimension_unit": (_set(["channels", "actuator_disp", "unit"], "N"), "is not a m quantity"),
    "bad_offset_unit": (_set(["channels", "body_acc", "offset"], "2.5 mm"), "channels.body_acc.offset"),
    "zero_scale": (_set(["channels", "strut_disp", "scale"], 0), "channels.strut_disp.scale"),
    "zero_sensitivity": (_set(["channels", "hub_acc", "sensitivity"], "0 mV/g"),
                         "channels.hub_acc.sensitivity: got '0 mV/g'"),
    "text_amplitude": (_set(["runs", 0, "amplitude"], "twenty"), "runs[0].amplitude: cannot parse"),
    "negative_f_start": (_set(["runs", 0, "f_start"], "-0.5 Hz"),
                         "runs[0].f_start: value -0.5 Hz out of range"),
    "bad_mode": (_set(["runs", 1, "mode"], "bounce"), "runs[1].mode: unknown value 'bounce'"),
    "unknown_setup": (_set(["runs", 1, "setup"], "stiff"), "runs[1].setup: unknown setup 'stiff'"),
    "bad_inerter_flag": (_set(["setups", "soft", "inerter_fitted"], "no"), "setups.soft.inerter_fitted"),
    "duplicate_run": (_set(["runs", 1, "id"], "heave_20"), "runs[1].id: duplicate run id"),
    "three_weights": (_set(["static", "corner_weight"], ["122 kg", "123 kg", "179 kg"]),
                      "static.corner_weight: got 3 values"),
    "no_runs": (_set(["runs"], []), "runs: no runs"),
    "missing_csv": (_set(["runs", 1, "file"], "warp_8.csv"), "warp_8.csv: file not found"),
    "missing_column": (_set(["channels", "hub_acc", "columns"], ["Hub_FL", "Hub_FR", "Hub_RL", "HubRR"]),
                       "missing column 'HubRR'"),
    "rate_disagrees": (_set(["sample_rate"], "100 Hz"), "time column gives 50 Hz but sample_rate is 100 Hz"),
    "no_rate": (_set(["sample_rate"], None), None),     # the time column suffices: not an error
    "rate_too_low": (_set(["runs", 0, "f_end"], "30 Hz"), "sample_rate: 50 Hz is below 2.5 x f_end_hz"),
    "wrong_phasing": (_set(["runs", 1, "mode"], "roll"), "column 'Act_RL' (actuator_disp_RL): correlation"),
    "short_record": (_set(["runs", 0, "duration"], "60 s"), "runs[0].file: 350 samples (7 s) do not cover"),
    "text_cell": (_csv("heave_20.csv", _cell(10, 5, "n/a")), "line 14, column 'Hub_FL'"),
    "nan_cell": (_csv("warp_4.csv", _cell(3, 2, "NaN")), "non-finite value 'NaN'"),
    "empty_cell": (_csv("warp_4.csv", _cell(5, 7, "")), "cell '' is not a number"),
    "ragged_row": (_csv("heave_20.csv", lambda ls: ls[:50] + [ls[50] + ",1.0"] + ls[51:]), "has 26 fields"),
    "jumping_time": (_csv("heave_20.csv", _cell(100, 0, "2.5")), "time column is not uniformly increasing"),
    "dead_channel": (_csv("warp_4.csv", lambda ls: ls[:3] + [",".join(
        c if j != 10 else "2500" for j, c in enumerate(ln.split(","))) for ln in ls[3:]]),
        "column 'Body_FR' (body_acc_FR): channel is constant"),
    "invalid_yaml": (lambda cfg, folder: (folder / "cfg.yaml").write_text("runs: [\n"), "invalid YAML"),
}


@pytest.mark.parametrize("case", sorted(BAD))
def test_bad_input_exit_2_one_line_no_file(tmp_path, case):
    edit, phrase = BAD[case]
    for f in FIXTURES.glob("*.csv"):
        shutil.copy(f, tmp_path / f.name)
    cfg = yaml.safe_load(CONFIG.read_text())
    cfg_path = tmp_path / "cfg.yaml"
    cfg_path.write_text(yaml.safe_dump(cfg, sort_keys=False))
    cfg = yaml.safe_load(cfg_path.read_text())
    edit(cfg, tmp_path)
    if case != "invalid_yaml":
        cfg_path.write_text(yaml.safe_dump(cfg, sort_keys=False))
    out = tmp_path / "out" / "session.h5"
    res = _invoke(cfg_path, "-o", out, "--json")
    if phrase is None:
        assert res.exit_code == 0, res.output
        return
    err = res.stderr.strip()
    assert res.exit_code == 2, res.output
    assert len(err.splitlines()) == 1 and err.startswith("error: ") and phrase in err, err
    assert "Traceback" not in res.output and res.stdout == ""
    assert not out.exists()
    assert not out.parent.exists() or not any(out.parent.iterdir())     # no temp file left either
