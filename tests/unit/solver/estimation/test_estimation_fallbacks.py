"""Sessions the thesis procedure does not fully cover: a sweep that stops below the tyre
damping band and no pitch or roll run.  Estimate must degrade visibly (flags, config values,
clear errors), never silently."""

from pathlib import Path

import pytest
from rig_sessions import short_config

from inerter.config.node import ConfigNode
from inerter.errors import AnalysisError, InputError
from inerter.parameters.params_file import write_params
from inerter.rig.format import write_rig
from inerter.rig.virtual import simulate_session
from inerter.rig.virtual_config import load_session
from inerter.solver.estimation.config import load_settings
from inerter.solver.estimation.pipeline import estimate


@pytest.fixture(scope="module")
def rig(tmp_path_factory):
    cfg = short_config(
        seed=9,
        duration="6 s",
        rates={"internal": "1000 Hz", "export": "50 Hz"},
        runs=[
            {"setup": "conventional", "mode": "heave", "amplitude": "20 mm"},
            {"setup": "setup1", "mode": "heave", "amplitude": "20 mm"},
        ],
    )
    cfg["sweep"]["f_end"] = "12 Hz"
    sess, _ = simulate_session(load_session(ConfigNode(cfg, "f.yaml")))
    return write_rig(tmp_path_factory.mktemp("fallback") / "rig.h5", sess, dtype="float32")


def test_damping_band_outside_sweep_is_flagged_and_inertias_come_from_config(rig, tmp_path):
    res = estimate([rig], load_settings(None))
    flags = {p["name"]: p["flags"] for p in res.report["parameters"] if p["stage"] == "tyre"}
    assert "outside_band" in flags["c_t"] and "outside_band" not in flags["k_t"]
    assert all(c is None for c in res.cars.values())  # no pitch/roll run: no complete car
    with pytest.raises(AnalysisError, match="pitch"):
        write_params(tmp_path / "p.h5", res, summary_json="{}")
    assert not (tmp_path / "p.h5").exists()
    node = ConfigNode({"pitch_inertia": "30 kg*m^2", "roll_inertia": "27 kg*m^2"}, "k.yaml")
    res = estimate([rig], load_settings(node))
    assert res.cars["setup1"].pitch_inertia == 30.0
    assert {p["name"]: p["flags"] for p in res.report["parameters"]}["roll_inertia"] == ["from_config"]


def test_missing_unsprung_masses_is_an_input_error(rig, tmp_path):
    import h5py

    bad = tmp_path / "no_mu.h5"
    bad.write_bytes(Path(rig).read_bytes())
    with h5py.File(bad, "r+") as h5:
        del h5["static/unsprung_mass_kg"]
    with pytest.raises(InputError, match="unsprung_mass"):
        estimate([bad], load_settings(None))
    node = ConfigNode({"unsprung_mass": {"front": "14 kg", "rear": "15 kg"}}, "u.yaml")
    assert estimate([bad], load_settings(node)).report["static"]["unsprung_mass"] == [14, 14, 15, 15]


def test_layout_without_inerters_fits_every_setup_on_its_own(rig):
    res = estimate([rig], load_settings(None, layout="bennett"))
    stages = {(p["setup"], p["stage"]) for p in res.report["parameters"] if p["name"] == "k_s"}
    assert stages == {("conventional", "1"), ("setup1", "12")}


def test_several_rig_files_are_merged_with_clashing_run_ids_prefixed(rig, tmp_path):
    other = tmp_path / "second.h5"
    other.write_bytes(Path(rig).read_bytes())
    rep = estimate([rig, other], load_settings(None)).report
    assert rep["n_runs"] == 4 and rep["rig_files"] == [str(rig), str(other)]
    runs = {r for p in rep["parameters"] for r in p["source_runs"]}
    assert "second:r01_conventional_heave_20mm" in runs and "r01_conventional_heave_20mm" in runs
