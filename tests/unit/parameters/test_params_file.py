"""inerter-params/1 round trip: cars per setup, parameter table, FRFs; schema checks."""


import h5py
import numpy as np
import pytest
from rig_sessions import short_config

from inerter.config.node import ConfigNode
from inerter.errors import InputError
from inerter.parameters.params_file import load_car, read_params, write_params
from inerter.rig.format import write_rig
from inerter.rig.virtual import simulate_session
from inerter.rig.virtual_config import load_session
from inerter.solver.estimation.config import load_settings
from inerter.solver.estimation.pipeline import estimate

RUNS = [
    {"setup": "conventional", "mode": "pitch", "amplitude": "20 mm", "duration": "6 s"},
    {"setup": "conventional", "mode": "roll", "amplitude": "20 mm", "duration": "6 s"},
    {"setup": "setup2", "mode": "heave", "amplitude": "20 mm", "duration": "6 s"},
]


@pytest.fixture(scope="module")
def result(tmp_path_factory):
    d = tmp_path_factory.mktemp("params")
    cfg = short_config(seed=5, runs=RUNS, rates={"internal": "1000 Hz", "export": "125 Hz"})
    sess, _ = simulate_session(load_session(ConfigNode(cfg, "p.yaml")))
    rig = write_rig(d / "rig.h5", sess, dtype="float32")
    res = estimate([rig], load_settings(None))
    path = write_params(d / "params.h5", res, summary_json='{"ok": true}')
    return res, path


def test_round_trip_cars_parameters_and_frfs(result):
    res, path = result
    pf = read_params(path, frf=True)
    assert pf.default_setup == "setup2"  # first setup with inerters
    assert set(pf.cars) == {"conventional", "setup2"}
    for sid, car in pf.cars.items():
        ref = res.cars[sid]
        for c in ("FL", "RR"):
            assert dict(car.corners[c].network.values) == pytest.approx(dict(ref.corners[c].network.values))
            assert car.corners[c].network.expression == ref.corners[c].network.expression
        assert car.pitch_inertia == ref.pitch_inertia and car.a == ref.a
    assert len(pf.parameters) == len(res.report["parameters"])
    for got, want in zip(pf.parameters, res.report["parameters"], strict=True):
        assert got["name"] == want["name"] and got["axle"] == want["axle"] and got["setup"] == want["setup"]
        assert got["value"] == pytest.approx(want["value"]) and got["flags"] == want["flags"]
        assert (got["stderr"] is None) == (want["stderr"] is None)
    b = pf.parameter("b_s", "rear")
    assert b["setup"] == "setup2" and b["unit"] == "kg"
    fr = pf.frf[res.frfs[0].run_id]
    assert np.allclose(fr["derived"]["k_wheel"], res.frfs[0].derived["k_wheel"])
    assert np.iscomplexobj(fr["channels"]["hub_acc"])
    conv = load_car(path, "conventional").corners["FL"]  # k_i is the installation stiffness
    assert conv.network.values.keys() == {"k_s", "c_s", "k_m"}
    assert conv.installation_stiffness == res.cars["conventional"].corners["FL"].installation_stiffness > 0
    with h5py.File(path) as h5:
        assert h5.attrs["summary"] == '{"ok": true}' and h5["fits"]["000"]["corr"].shape == (4, 4)


def test_unknown_setup_and_wrong_schema_are_input_errors(result, tmp_path):
    _, path = result
    with pytest.raises(InputError, match="no setup"):
        load_car(path, "setup9")
    other = tmp_path / "x.h5"
    with h5py.File(other, "w") as h5:
        h5.attrs["schema"] = "inerter-rig/1"
    with pytest.raises(InputError, match="schema"):
        read_params(other)
