"""CLI: ``inerter estimate`` --json equals the library; artefact, plots; bad input exits 2
with one line and leaves no file."""

import json
from pathlib import Path

import h5py
import numpy as np
import pytest
import yaml
from rig_sessions import short_config
from typer.testing import CliRunner

from cli.main import app
from inerter.config.node import ConfigNode, load_yaml
from inerter.parameters.params_file import read_params
from inerter.rig.format import write_rig
from inerter.rig.virtual import simulate_session
from inerter.rig.virtual_config import load_session
from inerter.solver.estimation.config import load_settings
from inerter.solver.estimation.pipeline import estimate

runner = CliRunner()
REPO = Path(__file__).resolve().parents[2]
RUNS = [
    {"setup": "conventional", "mode": "pitch", "amplitude": "20 mm", "duration": "6 s"},
    {"setup": "conventional", "mode": "roll", "amplitude": "20 mm", "duration": "6 s"},
    {"setup": "setup2", "mode": "heave", "amplitude": "20 mm", "duration": "6 s"},
]


@pytest.fixture(scope="module")
def rig(tmp_path_factory):
    d = tmp_path_factory.mktemp("cli_estimate")
    cfg = short_config(seed=8, runs=RUNS, rates={"internal": "1000 Hz", "export": "125 Hz"})
    sess, _ = simulate_session(load_session(ConfigNode(cfg, "e.yaml")))
    return d, write_rig(d / "rig.h5", sess, dtype="float32")


def test_json_equals_library_and_artefact(rig):
    d, path = rig
    cfg = REPO / "configs" / "estimate" / "thesis.yaml"
    out = d / "params.h5"
    r = runner.invoke(
        app, ["estimate", str(cfg), str(path), "-o", str(out), "--json", "--plots", str(d / "plots")]
    )
    assert r.exit_code == 0, r.output
    rep = json.loads(r.stdout)
    node, _ = load_yaml(cfg)
    lib = estimate([path], load_settings(node)).report
    assert len(rep["parameters"]) == len(lib["parameters"])
    for got, want in zip(rep["parameters"], lib["parameters"], strict=True):
        assert (got["name"], got["axle"], got["setup"], got["unit"]) == (
            want["name"],
            want["axle"],
            want["setup"],
            want["unit"],
        )
        assert got["value"] == pytest.approx(want["value"], rel=1e-9)
    names = {p["name"] for p in rep["parameters"]}
    assert {
        "k_s",
        "c_s",
        "k_m",
        "k_i",
        "b_s",
        "k_m2",
        "c_m2",
        "c_m3",
        "a",
        "d",
        "n",
        "pitch_inertia",
    } <= names
    pf = read_params(out)
    assert pf.summary["parameters"][0]["name"] == rep["parameters"][0]["name"]
    assert pf.car.corners["FL"].tyre.model == "exponential"
    assert sorted(p.name for p in (d / "plots").glob("*.png")) == [
        "coherence.png",
        "dynamic_stiffness_conventional.png",
        "dynamic_stiffness_setup2.png",
        "tyre.png",
    ]
    again = runner.invoke(app, ["estimate", str(path), "-o", str(out)])
    assert again.exit_code == 2 and "--force" in again.stderr


def test_no_config_defaults_to_type2_linear(rig):
    d, path = rig
    r = runner.invoke(app, ["estimate", str(path), "-o", str(d / "p_default.h5"), "--json"])
    assert r.exit_code == 0, r.output
    rep = json.loads(r.stdout)
    assert rep["tyre_model"] == "linear" and rep["installation_spring"] == "k_i"
    assert {p["name"] for p in rep["parameters"] if p["stage"] == "tyre"} == {"k_t", "c_t"}
    r = runner.invoke(app, ["estimate", str(path), "--layout", "type1", "-o", str(d / "p_t1.h5"), "--json"])
    assert r.exit_code == 0, r.output
    assert "b_s" in {p["name"] for p in json.loads(r.stdout)["parameters"]}


def _bad_config(d, change):
    cfg = yaml.safe_load((REPO / "configs" / "estimate" / "thesis.yaml").read_text())
    cfg.update(change)
    p = d / "bad.yaml"
    p.write_text(yaml.safe_dump(cfg))
    return p


def _damaged_rig(d, path, how):
    bad = d / f"bad_{how}.h5"
    bad.write_bytes(Path(path).read_bytes())
    with h5py.File(bad, "r+") as h5:
        g = h5["runs"][next(iter(h5["runs"]))]
        if how == "missing":
            del g["hub_acc_RL"]
        else:
            x = g["body_acc_FR"][()]
            x[100] = np.nan
            g["body_acc_FR"][...] = x
    return bad


@pytest.mark.parametrize(
    "case, needle",
    [
        ("unknown_key", "colour"),
        ("wrong_type", "fit.n_starts"),
        ("out_of_range", "liftoff_fraction"),
        ("missing_channel", "hub_acc_RL"),
        ("nan", "body_acc_FR"),
        ("wrong_schema", "schema"),
        ("bad_tyre", "--tyre"),
        ("bad_layout", "--layout"),
    ],
)
def test_bad_input_exits_2_with_one_line_and_no_file(rig, case, needle):
    d, path = rig
    out = d / f"out_{case}.h5"
    args = [str(path)]
    if case == "unknown_key":
        args = [str(_bad_config(d, {"colour": "red"})), str(path)]
    elif case == "wrong_type":
        args = [str(_bad_config(d, {"fit": {"n_starts": "many"}})), str(path)]
    elif case == "out_of_range":
        args = [str(_bad_config(d, {"liftoff_fraction": 2})), str(path)]
    elif case in ("missing_channel", "nan"):
        args = [str(_damaged_rig(d, path, "missing" if case == "missing_channel" else "nan"))]
    elif case == "wrong_schema":
        other = d / "other.h5"
        with h5py.File(other, "w") as h5:
            h5.attrs["schema"] = "inerter-params/1"
        args = [str(other)]
    elif case == "bad_tyre":
        args += ["--tyre", "radial"]
    elif case == "bad_layout":
        args += ["--layout", "series(k_s,"]
    r = runner.invoke(app, ["estimate", *args, "-o", str(out)])
    assert r.exit_code == 2, r.output
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and needle in lines[0], r.stderr
    assert not out.exists() and not list(d.glob(f".out_{case}.h5.*"))
